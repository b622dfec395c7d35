"""`waterbench study run | figures | report | check | bless`.

- ``study run STUDY --out DIR [--executor local|dask] [--scheduler ADDRESS] [--workers N]
  [--dry-run]``: STUDY is a shipped study's name (smoke, default, paper) or a TOML file. Before
  it renders it prints how many renders are missing and about how long they take, from the
  wall times of the renders already cached (``experiments.runs.estimate``), and for a study
  with a ``[population]`` its size and how many invalid points were redrawn (for an
  ``[animation]`` its frames and references, and where ColorVideoVDP cannot run one line
  saying its JOD rows are left out and how to install the extra); ``--dry-run``
  prints that and stops, writing nothing. Its last lines name every (scene, effect, variant, metric)
  whose score is worse than the seed's beyond the noise floor (``experiments.measure.flags``), one
  line each, then every render that failed with the command that makes it again
  (``experiments.runs.failures``); with a failure it exits 1 once everything else is done.
- ``study figures DIR``: figures and tables from DIR's results and cached renders; when the
  results, the budget, ``study.json`` and the code of ``experiments`` are what the figures
  already there were made from (``figures/.made-from.json``), it says so and makes nothing.
- ``study report DIR [--out DIR/report]``: the supplemental web report
  (``experiments.report.web.build``), a folder that opens from ``file://``.
- ``study check DIR``: compare DIR's baseline scores with ``experiments/measure/thresholds.toml``; a
  bound whose score a failed render left out is named as not checked, and fails the check.
- ``study bless DIR``: rewrite the thresholds file from DIR's results (the only way it changes);
  refused while DIR has failed renders, whose bounds it would drop.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import typer

from experiments.measure import thresholds as th
from experiments.measure import video_metric
from experiments.measure.flags import flag_lines
from experiments.report.figures import make_figures
from experiments.runs import failures
from experiments.runs.cache import PACKAGE_ROOT
from experiments.runs.executors import EXECUTORS, ExecutorError
from experiments.study import runner
from experiments.study.animation import animation_line
from experiments.study.plan import make_plan
from experiments.study.population import population_line
from experiments.study.population_files import TABLES as POPULATION_TABLES
from experiments.study.results import read_results
from experiments.study.study_file import load_study
from scene.errors import UserError
from scene.files import UnreadableFileError, read_json, write_json

app = typer.Typer(no_args_is_help=True, help="Run error studies and make figures.")

FIGURES_STAMP = ".made-from.json"  # what the figures in OUT/figures were made from


@app.command("run")
def run(
    name: str = typer.Argument(..., help="a shipped study (smoke, default, paper) or a file"),
    out: Path = typer.Option(..., "--out", help="output directory"),
    executor: str = typer.Option("local", "--executor", help="local | dask"),
    scheduler: str = typer.Option(None, "--scheduler",
                                  help="dask scheduler address (default: a LocalCluster)"),
    workers: int = typer.Option(None, "--workers",
                                help="worker processes (default 1: each render uses every "
                                     "core; 0: render in this process)"),
    cache: Path = typer.Option(None, "--cache", help="render cache (default OUT/renders)"),
    progress: bool = typer.Option(True, "--progress/--no-progress"),
    dry_run: bool = typer.Option(False, "--dry-run",
                                 help="print what is missing and how long it would take; "
                                      "render and write nothing"),
) -> None:
    """Render what is not cached, compare, and write results.parquet / results.csv."""
    if executor not in EXECUTORS:
        raise ExecutorError(f"--executor must be one of {', '.join(EXECUTORS)}")
    if scheduler and executor != "dask":
        raise ExecutorError("--scheduler needs --executor dask")
    variants = runner.known_variants()
    spec = load_study(name, variants)
    if dry_run:
        return _dry_run(spec, out, cache, variants)

    def announce(plan, needed, cache_dir) -> None:
        typer.echo(_missing_line(spec, plan, needed, cache_dir))
        if spec.population is not None:
            typer.echo(population_line(spec.population))
        _echo_animation(spec)
        _echo_retries(out, needed)
        if getattr(spec, "tune", ()):
            typer.echo(_tuning_line(spec))

    summary = runner.run_study(spec, out, executor=executor, workers=workers,
                               scheduler=scheduler, cache_dir=cache, show_progress=progress,
                               variants=variants, announce=announce)
    typer.echo(f"study {spec.name}: {summary.renders_done} renders made, "
               f"{summary.renders_cached} reused; {summary.evaluations_done} comparisons "
               f"made, {summary.evaluations_cached} reused; {summary.wall_s:.1f} s")
    typer.echo(f"results: {out / 'results.parquet'} and {out / 'results.csv'} "
               f"({len(summary.table)} rows)")
    if spec.budget:
        typer.echo(f"error budget: {out / 'budget.parquet'} and {out / 'budget.csv'}")
    typer.echo(f"figures: run `waterbench study figures {out}`")
    for line in flag_lines(summary.table):  # improved variants worse than the seed
        typer.echo(line)
    if summary.failures:
        _report_failures(out, summary)
        raise typer.Exit(1)


def _report_failures(out: Path, summary) -> None:
    count = len(summary.failures)
    them = "them" if count != 1 else "it"
    typer.echo(f"{count} render{'s' if count != 1 else ''} failed; {summary.skipped} "
               f"comparisons and error budgets that need {them} were left out (the next "
               f"`waterbench study run` tries {them} again):")
    for line in failures.summary_lines(summary.failures):
        typer.echo(line)
    typer.echo(f"failures: {out / failures.CSV} and {out / failures.FOLDER}/")


def _echo_animation(spec) -> None:
    """Say what an ``[animation]`` renders, frames and seeds (before anything renders), and
    why its JOD rows are left out where ColorVideoVDP cannot run."""
    animation = getattr(spec, "animation", None)
    if animation is None:
        return
    typer.echo(animation_line(animation, spec.scenes, spec.quality, len(spec.seeds)))
    videos = [e for e in animation.effects if e in video_metric.VIDEO_EFFECTS]
    reason = video_metric.video_metric_unusable() if videos else None
    if reason is not None:
        typer.echo(f"the JOD rows of {', '.join(videos)} are left out: {reason}")


def _echo_retries(out: Path, needed) -> None:
    """Say how many of the missing renders failed before (they are tried again)."""
    again = set(failures.read_records(out)) & set(needed)
    if again:
        typer.echo(f"{len(again)} of them failed in an earlier run and are tried again "
                   f"({out / failures.CSV})")


def _missing_line(spec, plan, needed, cache_dir) -> str:
    from experiments.runs.estimate import describe, estimate_renders  # heavy: scipy (cost model)

    guess = estimate_renders([plan.renders[k] for k in needed], cache_dir)
    return f"study {spec.name}: {describe(guess, len(plan.renders))}"


def _dry_run(spec, out: Path, cache: Path | None, variants) -> None:
    plan = make_plan(spec, variants)
    cache_dir = Path(cache) if cache is not None else Path(out) / "renders"
    todo, budget_todo, needed = runner.renders_needed(plan, out, cache_dir)
    typer.echo(_missing_line(spec, plan, needed, cache_dir))
    if spec.population is not None:
        typer.echo(population_line(spec.population))
    _echo_animation(spec)
    _echo_retries(out, needed)
    typer.echo(f"{len(todo)} of {len(plan.evaluations)} comparisons and "
               f"{len(budget_todo)} of {len(plan.budgets)} error budgets to compute "
               "(dry run: nothing rendered or written)")
    if getattr(spec, "tune", ()):  # knobs are fitted by rendering, before the plan
        typer.echo(_tuning_line(spec))


def _tuning_line(spec) -> str:
    return (f"not counted: the tuning of {', '.join(spec.tune)} (up to "
            f"{spec.tune_evaluations} real-time renders each; tunings already cached are "
            "reused) and its seed_tuned comparisons")


@app.command("figures")
def figures(out: Path = typer.Argument(..., help="a study output directory")) -> None:
    """Crops, error maps, sweep plots and the summary table (PDF, PNG, Markdown, LaTeX)."""
    paths = _up_to_date_figures(out)
    if paths is not None:
        typer.echo(f"figures: {len(paths)} files in {out / 'figures'}, up to date "
                   f"(results and figure code unchanged since they were made)")
    else:
        paths = make_figures(out)
        write_json(out / "figures" / FIGURES_STAMP, {"inputs": _figure_inputs(out),
                                                     "files": [str(p) for p in paths]})
        typer.echo(f"figures: {len(paths)} files in {out / 'figures'}")
    typer.echo(f"summary table: {out / 'figures' / 'summary.md'} and "
               f"{out / 'figures' / 'summary.tex'}")
    typer.echo(f"paper table: {out / 'figures' / 'paper.md'} and "
               f"{out / 'figures' / 'paper.tex'}")
    if (out / "figures" / "budget.md").is_file():
        typer.echo(f"error budget: {out / 'figures' / 'budget.md'} and "
                   f"{out / 'figures' / 'budget.tex'}")
    if (out / "figures" / "population.md").is_file():
        typer.echo(f"population table: {out / 'figures' / 'population.md'} and "
                   f"{out / 'figures' / 'population.tex'}")


@app.command("report")
def report(
    out: Path = typer.Argument(..., help="a study output directory"),
    to: Path = typer.Option(None, "--out", help="the report folder (default: DIR/report)"),
) -> None:
    """The supplemental web report: every comparison, flipped, wiped, zoomed and exposed."""
    from experiments.report.web.build import build_report  # FLIP and the page code: only here

    summary = build_report(out, to)
    typer.echo(f"report: {summary.pages} comparison pages, {summary.size_bytes / 1e6:.1f} MB, "
               f"in {summary.seconds:.1f} s; open {summary.path / 'index.html'}")
    for line in summary.skipped:
        typer.echo(f"left out: {line}", err=True)


def _figure_inputs(out: Path) -> str:
    """Hash of everything the figures are made from: the study's results, budget and
    study.json (whose rows name the cached renders by content key) and the code of
    ``experiments``."""
    digest = hashlib.sha256()
    inputs = ("results.parquet", "budget.parquet", "study.json",
              *(f"{table}.parquet" for table in POPULATION_TABLES))
    for path in [out / name for name in inputs] \
            + sorted((PACKAGE_ROOT / "experiments").rglob("*.py")):
        digest.update(path.name.encode() + b"\0")
        digest.update(path.read_bytes() if path.is_file() else b"(none)")
    return digest.hexdigest()


def _up_to_date_figures(out: Path) -> list[Path] | None:
    """The figures already made from these very inputs, or None when they must be made."""
    try:
        stamp = read_json(out / "figures" / FIGURES_STAMP)
    except UnreadableFileError:
        return None
    if not isinstance(stamp, dict) or not isinstance(stamp.get("files"), list):
        return None
    paths = [Path(p) for p in stamp["files"] if isinstance(p, str)]
    if stamp.get("inputs") != _figure_inputs(out) or not all(p.is_file() for p in paths):
        return None
    return paths


@app.command("check")
def check(
    out: Path = typer.Argument(..., help="a study output directory"),
    thresholds: Path = typer.Option(None, "--thresholds", help="default: the shipped file"),
) -> None:
    """Exit 1 when a baseline score crosses its regression bound."""
    bounds = th.load_thresholds(thresholds or th.THRESHOLDS_PATH)
    table = read_results(out)
    violations = th.check(table, bounds)
    for violation in violations:
        typer.echo(f"FAIL {violation}")
    unchecked = _unchecked_bounds(out, bounds)
    for scene, effect, metric in unchecked:
        typer.echo(f"NOT CHECKED {scene} {effect} {metric}: a render it needs failed "
                   f"(see {out / 'failures.csv'})")
    typer.echo(f"{th.checked_count(table, bounds) - len(violations)} of "
               f"{th.checked_count(table, bounds)} bounds hold "
               f"(thresholds version {bounds.version})")
    if violations or unchecked:
        raise typer.Exit(1)


def _unchecked_bounds(out: Path, bounds) -> list[tuple[str, str, str]]:
    """The bounds whose baseline score a failed render left out of ``out``."""
    if not (out / "study.json").is_file():
        return []
    cells = failures.missing_cells(failures.study_failures(out))
    cells = cells[(cells.parameter == "") & (cells.variant == "seed")]
    return sorted({key for key in zip(cells.scene, cells.effect, cells.metric)
                   if key in bounds.bounds})


@app.command("bless")
def bless(
    out: Path = typer.Argument(..., help="a study output directory with results"),
    thresholds: Path = typer.Option(None, "--thresholds", help="default: the shipped file"),
    margin: float = typer.Option(0.15, "--margin", min=0.0,
                                 help="relative slack of a score without an interval"),
) -> None:
    """Rewrite the thresholds file from measured results (scene x effect x metric)."""
    table = read_results(out)
    failed = failures.study_failures(out)
    if failed:
        count = f"{len(failed)} render{'s' if len(failed) != 1 else ''}"
        raise UserError(f"{out}: {count} failed ({out / failures.CSV}); blessing now would "
                        "drop their bounds: run `waterbench study run` until they render, "
                        "then bless")
    study_name = read_json(out / "study.json")["name"]
    path = thresholds or th.THRESHOLDS_PATH
    version = th.bless(table, study_name, path, margin)
    typer.echo(f"blessed {path}: version {version}, "
               f"{len(th.load_thresholds(path).bounds)} bounds from study {study_name}")
