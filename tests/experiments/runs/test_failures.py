"""A study survives a failed render: the other renders, comparisons and budgets are made, the
failure is recorded with the command that makes it again, `study run` exits 1 with a summary,
the tables mark the missing cells, and the next run retries it and clears the record.
(The dask executor: test_dask_concurrency.py.)"""

from __future__ import annotations

import functools
import json
import shlex

import pytest
import tomli_w

from experiments.runs import executors, failures
from experiments.runs.cache import RenderFailed, render_spec
from experiments.study.plan import make_plan
from experiments.study.results import read_results
from experiments.study.runner import run_study
from experiments.study.study_file import study_from_dict
from scene.loading import load_scene
from tests.experiments.counting_renderers import FAILURE, read_log, synthetic_execute_render
from tests.experiments.failure_checks import (
    FAILING_STUDY,
    KNOWN,
    check_failed_run,
    failing_keys,
    failing_names,
)
from waterbench.cli import main


def _use(monkeypatch, log, fail=(), interrupt=()):
    monkeypatch.setattr(executors, "execute_render", functools.partial(
        synthetic_execute_render, log=str(log), fail=tuple(fail), interrupt=tuple(interrupt)))


def _study():
    return study_from_dict(FAILING_STUDY, "failing.toml", known_variants=KNOWN)


def test_a_render_failing_in_a_worker_process_leaves_the_rest_done(tmp_path, monkeypatch):
    study = _study()
    plan = make_plan(study, KNOWN)
    log = tmp_path / "renders.log"
    _use(monkeypatch, log, failing_names(plan))
    out = tmp_path / "out"
    summary = run_study(study, out, workers=2, show_progress=False, variants=KNOWN)
    check_failed_run(out, plan, log, summary)


def _text(out, name):
    return (out / "figures" / name).read_text()


def _tables(out) -> dict[str, str]:
    """The summary, paper and budget tables (Markdown) of ``out``, as ``study figures``
    makes them, without drawing the figures."""
    from experiments.report import budget_figures, paper_table, tables
    from experiments.study import budget

    found = failures.study_failures(out)
    missing = failures.missing_cells(found)
    results = read_results(out)
    return {"summary": tables.to_markdown(tables.summary_table(results, missing=missing)),
            "paper": paper_table.to_paper_markdown(paper_table.paper_cells(results, missing)),
            "budget": budget_figures.to_markdown(budget.read_budget(out),
                                                 failures.missing_budgets(found))}


def test_study_run_exits_1_with_a_summary_and_the_next_run_retries(tmp_path, monkeypatch,
                                                                   capsys):
    study_file = tmp_path / "failing.toml"
    study_file.write_text(tomli_w.dumps(FAILING_STUDY))
    plan = make_plan(_study(), KNOWN)
    keys = failing_keys(plan)
    out, log = tmp_path / "out", tmp_path / "renders.log"
    monkeypatch.setattr("experiments.study.runner.known_variants", lambda: KNOWN)
    _use(monkeypatch, log, failing_names(plan))
    run = ["study", "run", str(study_file), "--out", str(out), "--workers", "0",
           "--no-progress"]
    assert main(run) == 1
    printed = capsys.readouterr().out.splitlines()
    start = printed.index(next(line for line in printed if "renders failed" in line))
    assert printed[start].startswith("3 renders failed; 3 comparisons and error budgets")
    summary = printed[start + 1:start + 7]
    records = {r["key"]: r for r in json.loads((out / "study.json").read_text())["failures"]}
    for label, key in keys.items():
        line = summary.index(f"FAILED realtime {label}: realtime {FAILURE}")
        assert summary[line + 1] == f"  reproduce: {records[key]['command']}"
    assert printed[start + 7] == f"failures: {out / 'failures.csv'} and {out / 'failures'}/"
    check_failed_run(out, plan, log)
    assert all("failed" in text for text in _tables(out).values())

    assert main(run + ["--dry-run"]) == 0  # a record is not a cache entry
    assert "3 of them failed in an earlier run and are tried again" in capsys.readouterr().out
    _use(monkeypatch, log)  # the failure is gone
    assert main(run) == 0
    again = capsys.readouterr().out
    assert "3 of them failed in an earlier run" in again
    assert "FAILED" not in again and "3 renders made" in again
    made = [name for name, _ in read_log(log)]
    assert len(made) == len(plan.renders) + 3 and set(made[-3:]) == set(failing_names(plan))
    assert json.loads((out / "study.json").read_text())["failures"] == []
    assert not (out / "failures").exists() and not (out / "failures.csv").exists()
    for name, text in _tables(out).items():
        assert "failed" not in text, name
    assert "exact (fresnel)" in _tables(out)["paper"]


def test_figures_mark_what_a_failed_render_left_out(tmp_path, monkeypatch):
    plan = make_plan(_study(), KNOWN)
    out = tmp_path / "out"
    _use(monkeypatch, tmp_path / "renders.log", failing_names(plan))
    run_study(_study(), out, workers=0, show_progress=False, variants=KNOWN)
    assert main(["study", "figures", str(out)]) == 0
    summary_md, paper_md = _text(out, "summary.md"), _text(out, "paper.md")
    exact = _row(summary_md, "| pool | fresnel | exact |")
    assert exact[3:] and {cell for cell in exact[3:] if cell} == {"failed"}
    assert "failed" not in _row(summary_md, "| pool | fresnel | seed |")
    assert failures.FAILED_NOTE in summary_md and failures.FAILED_NOTE in _text(out,
                                                                               "summary.tex")
    assert _row(paper_md, "| pool | exact (fresnel) |")[2] == "failed"
    assert "failed" not in _row(paper_md, "| pool | seed (all effects) |")
    assert failures.FAILED_NOTE in paper_md
    assert "failed" in _text(out, "paper.tex") and "failed" in _text(out, "budget.tex")
    assert "## pool\n\nfailed" in _text(out, "budget.md")
    names = {p.name for p in (out / "figures").iterdir()}
    assert {"crops_fresnel.png", "crops_composite.png",
            "sweep_realtime_caustic_map_size.png"} <= names  # all its points failed
    assert "budget.png" not in names  # no budget row to draw


def _row(markdown: str, start: str) -> list[str]:
    """The cells of the Markdown table row that starts with ``start``."""
    line = next(line for line in markdown.splitlines() if line.startswith(start))
    return [cell.strip() for cell in line.strip("|").split("|")]


def test_ctrl_c_after_a_failure_keeps_the_record_and_what_is_done(tmp_path, monkeypatch):
    study = _study()
    plan = make_plan(study, KNOWN)
    keys = failing_keys(plan)
    out, log = tmp_path / "out", tmp_path / "renders.log"
    _use(monkeypatch, log, fail=[f"realtime-{keys['pool fresnel=exact']}"],
         interrupt=[f"realtime-{keys['pool best']}"])
    with pytest.raises(KeyboardInterrupt):
        run_study(study, out, workers=0, show_progress=False, variants=KNOWN)
    info = json.loads((out / "study.json").read_text())
    assert [r["key"] for r in info["failures"]] == [keys["pool fresnel=exact"]]
    assert failures.record_path(out, keys["pool fresnel=exact"]).is_file()
    table = read_results(out)  # what was done before Ctrl-C is in the results
    assert {("fresnel", "seed"), ("composite", "seed")} <= set(zip(table.effect, table.variant))
    assert ("fresnel", "exact") not in set(zip(table.effect, table.variant))
    assert not [p for p in out.rglob("*") if p.name.endswith(".part")]

    _use(monkeypatch, log)
    summary = run_study(study, out, workers=0, show_progress=False, variants=KNOWN)
    assert not summary.failures and not (out / "failures").exists()
    assert ("fresnel", "exact") in set(zip(summary.table.effect, summary.table.variant))
    assert summary.budgets_done == 1


def test_check_and_bless_do_not_pass_over_a_failed_seed_render(tmp_path, monkeypatch, capsys):
    study = _study()
    plan = make_plan(study, KNOWN)
    seed = next(key for key, spec in plan.renders.items() if spec["label"] == "pool")
    out = tmp_path / "out"
    _use(monkeypatch, tmp_path / "renders.log", [f"realtime-{seed}"])
    run_study(study, out, workers=0, show_progress=False, variants=KNOWN)
    bounds = tmp_path / "thresholds.toml"
    bounds.write_text('version = 1\nstudy = "failing"\nmargin = 0.15\n\n[pool.fresnel]\n'
                      'mae = { max = 1.0 }\n')
    before = bounds.read_text()
    assert main(["study", "check", str(out), "--thresholds", str(bounds)]) == 1
    printed = capsys.readouterr().out
    assert "NOT CHECKED pool fresnel mae: a render it needs failed" in printed, printed
    assert main(["study", "bless", str(out), "--thresholds", str(bounds)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "1 render failed" in err[0], err
    assert bounds.read_text() == before


@pytest.mark.parametrize("renderer, options", [
    ("realtime", {"variants": {**{e: "seed" for e in KNOWN}, "fresnel": "exact",
                               "shadows": "pcf"}, "geometry": "grid"}),
    ("reference", {"quality": "preview", "seed": 1})])
def test_the_reproduce_command_makes_the_same_render(tmp_path, monkeypatch, renderer,
                                                     options):
    import realtime
    import reference

    scene = load_scene("pool")
    spec = {**render_spec(renderer, scene, (24, 16), options), "label": "pool x"}
    record = failures.record_failure(tmp_path, spec, RenderFailed("x: why", "why"), "pool",
                                     [], [])
    assert record["reason"] == "why" and "traceback" not in record
    made = []

    def fake(scene, out, *, size, **kwargs):
        from scene.files import write_json

        made.append((scene, size, kwargs))
        write_json(f"{out}/meta.json", {
            "scene": scene.name, "size": list(size), "geometry": "grid", "warm_ms": 1.0,
            "warm_frames_ms": [1.0], "cold_ms": 1.0, "timings": {}, "quality": "preview",
            "backend": "llvm_ad_rgb", "photons": 1, "spp": 1, "total_ms": 1.0})
        return {}

    monkeypatch.setattr(realtime, "render_realtime", fake)
    monkeypatch.setattr(reference, "render_reference", fake)
    args = shlex.split(record["command"])
    assert args[:3] == ["waterbench", "render", renderer]
    assert main(args[1:]) == 0
    (loaded, size, kwargs), = made
    again = {k: kwargs[k] for k in spec["options"]}
    assert render_spec(renderer, loaded, size, again)["key"] == spec["key"]


def test_an_unexpected_error_keeps_its_type_and_traceback(tmp_path):
    spec = {**render_spec("reference", load_scene("pool"), (8, 8),
                          {"quality": "preview", "seed": 0}), "label": "pool seed 0"}
    try:
        raise RuntimeError("drjit: out of memory\nmore detail")
    except RuntimeError as error:
        record = failures.record_failure(tmp_path, spec, error, "pool", [], [])
    assert record["reason"] == "RuntimeError: drjit: out of memory"
    assert "Traceback" in record["traceback"] and "more detail" in record["traceback"]


def test_progress_counts_a_failure_and_what_it_left_out():
    from experiments.runs.progress import StudyProgress

    with StudyProgress(5, enabled=False) as progress:
        progress.start("realtime pool")
        progress.fail("realtime pool", skipped=2)
        assert progress._describe() == "2 left | waiting | 1 failed"
