"""What ``waterbench tune`` writes: the tuned knobs as TOML, the whole run as JSON, its path.

In ``OUT``:

- ``knobs.toml``: a ``[realtime]`` section, the scene's own knobs with the tuned ones set. It
  replaces the scene file's ``[realtime]`` section (a TOML file holds a section once), and
  ``waterbench scene check`` accepts the file that results;
- ``tune.json``: the scene, effect, metric, the score at the default knobs and at the tuned
  ones, the knob boxes, the budget and every evaluation in order (knobs, score, error), and
  the noise floor when one was measured;
- ``path.png``: the error at each evaluation and the best so far (log axis when it spans a
  decade).

Example::

    >>> paths = write_outputs(result, scene, "out/tune-flat")
    >>> sorted(p.name for p in paths)
    ['knobs.toml', 'path.png', 'tune.json']
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import tomli_w

from experiments.study.tuner import TuneResult
from scene.files import atomic_write, write_json, write_text
from scene.loading import to_dict


def knobs_fragment(result: TuneResult, scene) -> str:
    """The ``[realtime]`` section of ``scene`` with the tuned knobs, commented."""
    section = to_dict(scene.realtime)
    section.update(result.knobs_tuned)
    changed = ", ".join(f"{name} = {value}" for name, value in result.knobs_tuned.items())
    header = (f"# waterbench tune: {result.effect} of scene {result.scene}, {result.metric} "
              f"{result.score_default:.6g} at the defaults, {result.score_tuned:.6g} tuned "
              f"({len(result.evaluations)} evaluations)\n# tuned: {changed}\n"
              "# Replaces the scene file's [realtime] section.\n")
    return header + tomli_w.dumps({"realtime": section})


def write_outputs(result: TuneResult, scene, out_dir, figure: bool = True) -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "tune.json"]
    write_json(paths[0], result.to_json())
    if result.complete:
        paths.append(out_dir / "knobs.toml")
        write_text(paths[-1], knobs_fragment(result, scene))
    if figure and result.evaluations:
        paths.append(path_figure(result, out_dir / "path.png"))
    return paths


def path_figure(result: TuneResult, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    errors = np.array([entry["error"] for entry in result.evaluations], float)
    index = np.arange(1, len(errors) + 1)
    figure, axes = plt.subplots(figsize=(5.0, 3.0))
    axes.plot(index, errors, ".", color="0.6", markersize=3, label="evaluation")
    axes.plot(index, np.minimum.accumulate(errors), color="C0", label="best so far")
    positive = errors[errors > 0]
    if positive.size and positive.max() / positive.min() > 10:
        axes.set_yscale("log")
    error_name = f"1 - {result.metric}" if result.higher_is_better else result.metric
    axes.set_xlabel("evaluation")
    axes.set_ylabel(f"{result.effect} error ({error_name})")
    axes.set_title(f"tune {result.scene} {result.effect}", fontsize=9)
    axes.legend(fontsize=7)
    figure.tight_layout()
    atomic_write(path, lambda tmp: figure.savefig(tmp, format="png", dpi=120))
    plt.close(figure)
    return path
