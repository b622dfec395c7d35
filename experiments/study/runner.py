"""Run a study: render what is not cached, compare what is not compared, write the results.

Layout of an output directory ``OUT``::

    OUT/study.json                the study's name and source, for ``study figures``
    OUT/renders/<renderer>-<key>/ cached render directories (see ``experiments.runs.cache``)
    OUT/rows/<key>.json           one evaluation's rows, written atomically when computed
    OUT/results.parquet, .csv     every row of the current plan (rewritten atomically)
    OUT/budget_rows/<key>.json    one scene's error budget (``experiments.study.budget``)
    OUT/budget.parquet, .csv      the budget rows of the current plan, when the study asks
    OUT/tuning.json               the seed_tuned knobs per scene and effect (study ``tune``)
    OUT/population/               a population's scene files and design.csv
                                  (``experiments.study.population_files``), written first
    OUT/population.parquet, .csv  and population_summary, largest_source, sensitivity: its
                                  statistics from the results and the budget
                                  (``experiments.study.population_tables``), written last
    OUT/failures/, failures.csv   the renders that failed (``experiments.runs.failures``)

One run at a time holds ``OUT/.lock`` (``experiments.runs.lock.StudyLock``: the owner's pid and
host; a second ``study run`` on the same folder fails at once naming it, and a lock left by a
killed run is recovered). Before anything renders, every real-time render is checked against
the texture-memory budget (``realtime.texture_memory``) and every reference render against
the reference's memory estimate (``reference.memory``).

Re-running computes only what changed: a render whose key exists is reused and an evaluation
whose rows exist is not recomputed (an animation's frames are ordinary renders and
evaluations; its temporal rows are computed once every frame is rendered,
``experiments.study.animation_rows``). An interruption (Ctrl-C) keeps every finished render and
row and writes the results of what is done.

A render that fails does not stop the run: it is recorded (``experiments.runs.failures``, and under
``failures`` in ``study.json``), the evaluations and error budgets that need it are skipped and
every other render, evaluation and budget is made. The next run tries it again.

Example::

    >>> summary = run_study(load_study("smoke"), "results/smoke", workers=1)
    >>> summary.table.head()
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

import realtime
from experiments.measure.video_metric import JOD
from experiments.runs import failures
from experiments.runs.cache import clean_partials, is_cached
from experiments.runs.executors import run_renders
from experiments.runs.lock import StudyLock
from experiments.runs.progress import StudyProgress
from experiments.study import budget, results
from experiments.study.animation_rows import evaluate_temporal
from experiments.study.evaluation_rows import evaluate
from experiments.study.plan import Plan, TemporalEvaluation, make_plan
from experiments.study.population_files import population_dir, write_population_files
from experiments.study.study_file import Study
from experiments.study.tuning import study_tunings, write_tuning_summary
from experiments.study.video_rows import evaluate_video
from realtime.texture_memory import check_spec_fits
from reference.memory import check_spec_fits as check_reference_fits
from scene.files import write_json


@dataclass
class RunSummary:
    out_dir: Path
    cache_dir: Path
    table: pd.DataFrame
    renders_done: int
    renders_cached: int
    evaluations_done: int
    evaluations_cached: int
    wall_s: float
    budgets_done: int = 0  # scenes whose error budget was computed (not reused)
    failures: tuple[dict, ...] = ()  # records of the failed renders (experiments.runs.failures)
    skipped: int = 0  # evaluations and error budgets left out because a render failed


def known_variants() -> dict[str, list[str]]:
    return realtime.effect_variants()


def run_study(study: Study, out_dir, *, executor: str = "local", workers: int | None = None,
              scheduler: str | None = None, cache_dir=None, show_progress: bool = True,
              variants: dict[str, list[str]] | None = None, announce=None) -> RunSummary:
    """``announce(plan, missing render keys, cache_dir)``, when given, is called once the
    plan is made and before anything renders (tuning included: that plan has no seed_tuned
    comparisons yet)."""
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    with StudyLock(out_dir):
        return _run_study(study, out_dir, executor=executor, workers=workers,
                          scheduler=scheduler, cache_dir=cache_dir, show_progress=show_progress,
                          variants=variants, announce=announce)


def _run_study(study: Study, out_dir, *, executor, workers, scheduler, cache_dir,
               show_progress, variants, announce) -> RunSummary:
    start = time.perf_counter()
    out_dir = Path(out_dir)
    cache_dir = Path(cache_dir) if cache_dir is not None else out_dir / "renders"
    out_dir.mkdir(parents=True, exist_ok=True)
    cache_dir.mkdir(parents=True, exist_ok=True)
    clean_partials(cache_dir)
    for folder in (out_dir, out_dir / "rows", out_dir / "budget_rows", out_dir / "figures",
                   population_dir(out_dir)):
        for tmp in folder.glob(".*.part"):  # files a killed write left (scene.images)
            tmp.unlink(missing_ok=True)
    records = failures.read_records(out_dir)  # earlier runs' failures: tried again below
    write_study_info(out_dir, study, cache_dir, records)
    write_population_files(out_dir, study)
    known = variants if variants is not None else known_variants()
    plan = make_plan(study, known)
    if announce is not None:  # e.g. how many renders are missing: said before tuning renders
        announce(plan, renders_needed(plan, out_dir, cache_dir)[2], cache_dir)
    tunings = study_tunings(study, cache_dir, show_progress)  # seed_tuned knobs, cached
    write_tuning_summary(out_dir, tunings)
    if tunings:  # the seed_tuned comparisons join the plan
        plan = make_plan(study, known, tunings)
    todo, budget_todo, needed = renders_needed(plan, out_dir, cache_dir)
    budgets_missing = len(budget_todo)
    all_budgets = list(budget_todo)
    cached = len(({k for e in plan.evaluations for k in e.renders}
                  | {k for job in plan.budgets for k in job.renders}) - set(needed))
    for key in needed:  # refuse what would not fit before rendering anything
        if plan.renders[key]["renderer"] == "realtime":
            check_spec_fits(plan.renders[key])
        else:
            check_reference_fits(plan.renders[key])
    ready = {k for k in plan.renders if k not in needed}
    waiting = list(todo)
    evaluated = failed = skipped = skipped_budgets = 0

    with StudyProgress(len(needed) + len(todo) + len(budget_todo),
                       enabled=show_progress) as progress:
        def evaluate_ready():
            nonlocal evaluated
            for evaluation in [e for e in waiting
                               if set(e.renders) <= ready]:
                progress.start(f"comparing {evaluation.scene} {evaluation.effect}")
                rows = evaluator(evaluation)(plan, evaluation, cache_dir)
                results.save_rows(out_dir, evaluation.key, rows)
                waiting.remove(evaluation)
                evaluated += 1
                progress.finish(f"comparing {evaluation.scene} {evaluation.effect}")
            for job in [b for b in budget_todo if set(b.renders) <= ready]:
                progress.start(f"error budget {job.scene}")
                budget.save_rows(out_dir, job.key, budget.budget_rows(job, plan.renders,
                                                                      cache_dir))
                budget_todo.remove(job)
                progress.finish(f"error budget {job.scene}")

        def on_done(key, _meta):
            ready.add(key)
            if records.pop(key, None) is not None:  # it failed before and worked now
                failures.record_path(out_dir, key).unlink(missing_ok=True)
            progress.finish(plan.label(key))
            evaluate_ready()

        def on_failed(key, error):
            nonlocal failed, skipped, skipped_budgets
            # everything of this run that needs it, also what another failure skipped already
            blocked = [e for e in todo if key in e.renders]
            blocked_budgets = [b for b in all_budgets if key in b.renders]
            scene = next(x.scene for x in blocked + blocked_budgets)
            records[key] = failures.record_failure(out_dir, plan.renders[key], error, scene,
                                                   blocked, blocked_budgets)
            left_out = [e for e in blocked if e in waiting]
            left_out_budgets = [b for b in blocked_budgets if b in budget_todo]
            for item in left_out:
                waiting.remove(item)
            for item in left_out_budgets:
                budget_todo.remove(item)
            failed += 1
            skipped += len(left_out) + len(left_out_budgets)
            skipped_budgets += len(left_out_budgets)
            progress.fail(plan.label(key), skipped=len(left_out) + len(left_out_budgets))

        try:
            evaluate_ready()
            run_renders(executor, [plan.renders[k] for k in needed], cache_dir,
                        workers=workers, scheduler=scheduler,
                        on_start=lambda key: progress.start(plan.label(key)), on_done=on_done,
                        on_failed=on_failed)
        finally:
            table = collect(plan, out_dir)
            budget.collect(plan.budgets, out_dir)
            # a record stays while its render is still wanted and not made (an interrupted
            # run keeps those it did not reach)
            records = {k: r for k, r in records.items()
                       if k in needed and not is_cached(cache_dir, plan.renders[k])}
            shown = write_study_info(out_dir, study, cache_dir, records)
    if study.population is not None:  # its statistics, from the results just written (an
        # interrupted run leaves them to the next, which recomputes them from its results)
        from experiments.study import population_tables  # heavy: scipy.stats, SALib

        population_tables.write_population_tables(out_dir)
    return RunSummary(out_dir, cache_dir, table, len(needed) - failed, cached, evaluated,
                      len(plan.evaluations) - len(todo), time.perf_counter() - start,
                      budgets_missing - len(budget_todo) - skipped_budgets, tuple(shown),
                      skipped)


def evaluator(evaluation):
    """The function that computes an evaluation's rows: a frame's or a still comparison's,
    an animation's flicker or its video (JOD) score."""
    if not isinstance(evaluation, TemporalEvaluation):
        return evaluate
    return evaluate_video if JOD in evaluation.metrics else evaluate_temporal


def write_study_info(out_dir, study: Study, cache_dir: Path, records: dict) -> list[dict]:
    """``OUT/study.json`` (name, source, cache, failures) and the failure files; returns the
    failure records in order."""
    shown = failures.write_summary(out_dir, records)
    write_json(Path(out_dir) / "study.json", {
        "name": study.name, "source": study.source, "cache_dir": str(cache_dir.resolve()),
        "failures": shown})
    return shown


def renders_needed(plan: Plan, out_dir, cache_dir):
    """(evaluations without rows, budgets without rows, keys of the renders they need that
    are not cached) for the plan in ``out_dir``."""
    todo = [e for e in plan.evaluations if not results.has_rows(out_dir, e.key)]
    budget_todo = [b for b in plan.budgets if not budget.has_rows(out_dir, b.key)]
    needed = []
    for evaluation in todo:
        for key in evaluation.renders:
            if key not in needed and not is_cached(cache_dir, plan.renders[key]):
                needed.append(key)
    for key in [k for job in budget_todo for k in job.renders]:
        if key not in needed and not is_cached(cache_dir, plan.renders[key]):
            needed.append(key)
    return todo, budget_todo, needed


def collect(plan: Plan, out_dir) -> pd.DataFrame:
    """Write results.parquet / .csv from the rows of the plan's finished evaluations."""
    rows = []
    for evaluation in plan.evaluations:
        if results.has_rows(out_dir, evaluation.key):
            rows.extend(results.load_rows(out_dir, evaluation.key))
    return results.write_results(out_dir, rows)
