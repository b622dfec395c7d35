"""`waterbench tune --scene S --effect E [--knobs K1,K2] [--out DIR] ...`.

Tunes the knobs of one effect's seed technique (``experiments.study.knobs``: which knobs, their
boxes) to its primary metric against the reference (``experiments.study.tuner``), which is rendered
once into the render cache (``--cache``, default ``OUT/renders``; a study's cache works, so that
its reference is found there). The real-time side is re-rendered at each of at most
``--evaluations`` points, the first at the scene's own knobs. Writes ``knobs.toml``, ``tune.json``
and ``path.png`` in ``OUT`` (``experiments.report.tuning_outputs``) and prints the score before and
after and the tuned knobs. ``--noise`` also renders the reference's second seed and records the
metric's noise floor (the same metric between the two seeds).

A bad scene, an unknown knob, a knob of another effect or an effect without knobs is one line
on stderr and exit status 2; Ctrl-C exits 130 and keeps ``tune.json`` with the evaluations
made so far (``"complete": false``).

Example::

    waterbench tune --scene flat --effect absorption --out out/tune-flat --size 128x128
    waterbench tune --scene pool --effect caustics --knobs caustic_sigma,caustic_gain \\
        --evaluations 60 --cache results/default/renders --out out/tune-pool
"""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from experiments.measure.effects import EFFECTS, compare
from experiments.report.tables import format_number
from experiments.report.tuning_outputs import write_outputs
from experiments.study.study_file import QUALITIES
from experiments.study.tuner import DEFAULT_EVALUATIONS, TuneError, check_knobs, tune_knobs
from experiments.study.tuning import reference_buffers, reference_spec
from scene.files import write_json
from scene.loading import load_scene
from waterbench.options import parse_size
from waterbench.overrides import apply_sets, set_option

app = typer.Typer()  # its one command joins the top level: `waterbench tune`

DEFAULT_SIZE = "128x128"


def parse_knobs(text: str | None) -> list[str] | None:
    if not text:
        return None
    return [name.strip() for name in text.split(",") if name.strip()]


@app.command("tune")
def tune(
    scene: str = typer.Option(..., "--scene", help="a shipped scene's name or a TOML file"),
    effect: str = typer.Option(..., "--effect", help="the effect whose knobs are tuned"),
    knobs: str = typer.Option(None, "--knobs",
                              help="comma-separated knob names (default: the effect's)"),
    out: Path = typer.Option(Path("tune"), "--out", help="output directory"),
    size: str = typer.Option(DEFAULT_SIZE, "--size", help="WxH of both renders"),
    quality: str = typer.Option("preview", "--quality",
                                help="reference quality: preview | standard | paper"),
    seed: int = typer.Option(0, "--seed", min=0, help="the reference's seed"),
    evaluations: int = typer.Option(DEFAULT_EVALUATIONS, "--evaluations", min=1,
                                    help="real-time renders at most"),
    cache: Path = typer.Option(None, "--cache", help="render cache (default OUT/renders)"),
    geometry: str = typer.Option("auto", "--geometry", help="auto | tessellation | grid"),
    noise: bool = typer.Option(False, "--noise/--no-noise",
                               help="also render reference seed+1 for the noise floor"),
    progress: bool = typer.Option(True, "--progress/--no-progress"),
    sets: list[str] = set_option(),
) -> None:
    """Tune one effect's seed knobs to its primary metric against the reference."""
    if effect not in EFFECTS:
        raise TuneError(f"--effect: unknown effect {effect!r} (known: {', '.join(EFFECTS)})")
    names = parse_knobs(knobs)
    check_knobs(effect, names)
    if quality not in QUALITIES:
        raise TuneError(f"--quality must be one of {', '.join(QUALITIES)}")
    loaded = apply_sets(load_scene(scene), sets)
    chosen_size = parse_size(size)
    cache_dir = cache if cache is not None else out / "renders"
    typer.echo(f"reference {loaded.name} {chosen_size[0]}x{chosen_size[1]} {quality} "
               f"seed {seed} (cache {cache_dir})", err=True)
    spec = reference_spec(loaded, chosen_size, quality, seed, cache_dir)
    result = None
    with _Bar(evaluations, f"tune {loaded.name} {effect}", progress) as bar:
        try:
            result = tune_knobs(loaded, effect, reference_buffers(effect, spec, cache_dir),
                                size=chosen_size, knobs=names, evaluations=evaluations,
                                geometry=geometry, on_evaluation=bar.step)
        except KeyboardInterrupt:
            _keep_partial(bar.seen, loaded, effect, out)
            raise
    if noise:
        result.noise_floor = noise_floor(loaded, effect, spec, chosen_size, quality,
                                         seed + 1, cache_dir)
    for path in write_outputs(result, loaded, out):
        typer.echo(f"wrote {path}")
    floor = "" if result.noise_floor is None else \
        f" (noise floor {format_number(result.noise_floor)})"
    typer.echo(f"{loaded.name} {effect} {result.metric}: default "
               f"{format_number(result.score_default)}, tuned "
               f"{format_number(result.score_tuned)}{floor}, "
               f"{len(result.evaluations)} evaluations in {result.wall_s:.1f} s")
    for name, value in result.knobs_tuned.items():
        typer.echo(f"  {name} = {value}  (default {result.knobs_default[name]})")


def noise_floor(scene, effect, spec, size, quality, seed, cache_dir) -> float:
    """The effect's primary metric between reference seeds ``seed`` and the one of ``spec``."""
    other = reference_spec(scene, size, quality, seed, cache_dir)
    metric = EFFECTS[effect].primary_metric
    return compare(EFFECTS[effect], reference_buffers(effect, other, cache_dir),
                   reference_buffers(effect, spec, cache_dir), [metric])[metric]


def _keep_partial(seen: list, scene, effect: str, out: Path) -> None:
    write_json(out / "tune.json", {"scene": scene.name, "effect": effect, "complete": False,
                                   "evaluations": seen})


class _Bar:
    """A rich progress bar over the evaluations (stderr), remembering what it was shown."""

    def __init__(self, total: int, label: str, enabled: bool):
        self.total, self.label, self.enabled = total, label, enabled
        self.seen: list[dict] = []
        self._progress = None

    def __enter__(self):
        if self.enabled:
            self._progress = Progress(TextColumn("{task.description}"), BarColumn(),
                                      MofNCompleteColumn(), TimeElapsedColumn(),
                                      TextColumn("eta"), TimeRemainingColumn(),
                                      console=Console(stderr=True))
            self._progress.__enter__()
            self._task = self._progress.add_task(self.label, total=self.total)
        return self

    def __exit__(self, *exc):
        if self._progress is not None:
            self._progress.update(self._task, completed=self.total)
            self._progress.__exit__(*exc)
        return False

    def step(self, index, knobs, score, best) -> None:
        self.seen.append({"knobs": knobs, "score": score})
        if self._progress is not None:
            self._progress.update(self._task, completed=index,
                                  description=f"{self.label} best {best:.4g}")
