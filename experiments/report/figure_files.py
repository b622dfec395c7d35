"""Figures on disk: matplotlib set up for print, and each figure saved as PDF and PNG.

``print_style()`` selects the non-interactive backend and embeds TrueType fonts (Type 42) at 8 pt,
as journals ask; ``save_figure(figure, stem)`` writes ``stem.pdf`` and ``stem.png`` atomically and
closes the figure. matplotlib is imported inside them: the study's command line loads this
package without drawing anything.
"""

from __future__ import annotations

from pathlib import Path

from scene.files import atomic_write


def print_style() -> None:
    """The Agg backend and print fonts, before any figure is made."""
    import matplotlib  # heavy: only when figures are drawn

    matplotlib.use("Agg")
    matplotlib.rcParams.update({"pdf.fonttype": 42, "ps.fonttype": 42, "font.size": 8})


def save_figure(figure, stem: Path) -> list[Path]:
    """``stem``.pdf and .png, each written atomically; closes the figure."""
    import matplotlib.pyplot as plt  # heavy: only when figures are drawn

    paths = []
    try:
        for suffix in (".pdf", ".png"):
            path = stem.with_suffix(suffix)
            atomic_write(path, lambda tmp, s=suffix: figure.savefig(tmp, format=s[1:], dpi=150,
                                                                bbox_inches="tight"))
            paths.append(path)
    finally:
        plt.close(figure)
    return paths
