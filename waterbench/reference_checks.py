"""`waterbench reference bless | check`: keep the reference from regressing, by statistics.

``bless`` renders each scene (default: every shipped scene) with N seeds at a small size and
writes its blessed statistics (``experiments.runs.blessed``) to ``reference/blessed/<scene>.npz``.
``check`` tests a render directory (one seed, or a ``render reference --seeds K`` folder)
against a blessed file or a shipped scene's (``experiments.runs.reference_check``): one line
per buffer and test, the verdict, exit status 1 when any test fails, 0 when all pass.

Examples::

    waterbench reference bless --scene pool --seeds 16 --size 32x24 --quality preview
    waterbench render reference --scene pool --out out/new --size 32x24 --quality preview
    waterbench reference check out/new --against pool      # images in out/new/check
"""

from __future__ import annotations

from pathlib import Path

import typer

from experiments.measure.render_regression import DEFAULT_ALPHA, DEFAULT_TILE
from experiments.runs.blessed import (
    BLESSED_DIR,
    DEFAULT_QUALITY,
    DEFAULT_SEEDS,
    DEFAULT_SIZE,
    FIRST_SEED,
    bless_scene,
)
from experiments.runs.reference_check import check_render, report_lines, write_outputs
from scene.loading import load_scene, shipped_scenes
from waterbench.options import parse_reference_size

app = typer.Typer(no_args_is_help=True,
                  help="Bless the reference's statistics, or check a render against them.")


@app.command("bless")
def bless_command(
    scenes: list[str] = typer.Option([], "--scene", help="scene name or TOML file, repeatable "
                                     "(default: every shipped scene)"),
    seeds: int = typer.Option(DEFAULT_SEEDS, "--seeds", min=2,
                              help=f"renders per scene, seeds {FIRST_SEED} and up"),
    size: str = typer.Option("x".join(map(str, DEFAULT_SIZE)), "--size", help="WxH"),
    quality: str = typer.Option(DEFAULT_QUALITY, "--quality", help="preview|standard|paper"),
    tile: int = typer.Option(DEFAULT_TILE, "--tile", min=1, help="tile side (pixels)"),
    out: Path = typer.Option(BLESSED_DIR, "--out", help="folder of the blessed files"),
) -> None:
    """Render each scene with N seeds and write its blessed statistics."""
    chosen_size = parse_reference_size(size)
    loaded = [load_scene(name) for name in (scenes or list(shipped_scenes()))]
    for scene in loaded:
        path = bless_scene(scene, out, seeds=seeds, size=chosen_size, quality=quality,
                           tile=tile, on_render=lambda seed, meta, name=scene.name: typer.echo(
                               f"{name}: seed {seed}, {meta['total_ms'] / 1000:.1f}s"))
        typer.echo(f"{scene.name}: {seeds} seeds, {chosen_size[0]}x{chosen_size[1]} {quality} "
                   f"-> {path} ({path.stat().st_size / 1024:.0f} KiB)")


@app.command("check")
def check_command(
    render: Path = typer.Argument(..., help="a reference render directory or a --seeds set"),
    against: str = typer.Option(..., "--against", help="a blessed file or a shipped scene"),
    out: Path = typer.Option(None, "--out", help="folder of the images and check.json "
                             "(default RENDER/check)"),
    alpha: float = typer.Option(DEFAULT_ALPHA, "--alpha",
                                help="family-wise level of the whole check (shared by the "
                                "noisy buffers' tests)"),
    every: bool = typer.Option(False, "--all-images",
                               help="write the images of passing buffers too"),
) -> None:
    """Test a render against the blessed statistics; exit 1 when any test fails."""
    report = check_render(render, against, alpha)
    summary = write_outputs(report, out if out is not None else render / "check", every)
    for line in report_lines(report):
        typer.echo(line)
    typer.echo(f"details: {summary}")
    if not report.passed:
        raise typer.Exit(1)
