"""A small study in which chosen renders fail, and what every executor must leave after it.

``FAILING_STUDY`` measures fresnel (seed, exact) and the composite at the pool's own values and
at one caustic-map size, with an error budget. ``FAILING_LABELS`` names three of its renders:
the fresnel=exact one (which the budget shares), the sweep point and the budget's all-best
render. With them failing, the seed comparisons must still be made, the other two
comparisons and the budget left out, and the failures recorded (``check_failed_run``).
"""

from __future__ import annotations

import json

import pandas as pd

from experiments.runs.failures import CSV, CSV_COLUMNS, record_path
from realtime.variants import effect_variants
from scene.loading import load_scene
from tests.experiments.counting_renderers import FAILURE, read_log
from tests.experiments.study_fixtures import STUDY

KNOWN = effect_variants()  # the budget needs the best preset's variants

FAILING_STUDY = {**STUDY, "name": "failing", "effects": ["fresnel", "composite"],
                 "variants": {"fresnel": ["seed", "exact"]}, "budget": True,
                 "sweeps": [{"parameter": "realtime.caustic_map_size", "values": [64],
                             "effects": ["composite"]}]}
FAILING_LABELS = ("pool fresnel=exact", "pool realtime.caustic_map_size=64", "pool best")
MEASURED = {("fresnel", "seed", ""), ("composite", "seed", "")}  # (effect, variant, parameter)
LEFT_OUT = {("fresnel", "exact", ""), ("composite", "seed", "realtime.caustic_map_size")}


def failing_keys(plan) -> dict[str, str]:
    """Label -> render key of the renders ``FAILING_LABELS`` names."""
    keys = {spec["label"]: key for key, spec in plan.renders.items()}
    return {label: keys[label] for label in FAILING_LABELS}


def failing_names(plan) -> list[str]:
    """The cache names (``<renderer>-<key>``) of the failing renders."""
    return [f"realtime-{key}" for key in failing_keys(plan).values()]


def check_failed_run(out, plan, log, summary=None) -> None:
    """Everything else made and measured, the failures recorded in every place (and said
    so in ``summary``, the ``RunSummary``, where the run gave one)."""
    keys = failing_keys(plan)
    made = read_log(log)
    planned = {f"{s['renderer']}-{key}" for key, s in plan.renders.items()}
    assert sorted(name for name, _ in made) == sorted(planned), made  # each tried once
    assert {name for name, status in made if status == "failed"} == set(failing_names(plan))

    table = pd.read_parquet(out / "results.parquet")
    assert set(zip(table.effect, table.variant, table.parameter)) == MEASURED
    assert len(table) == sum(len(e.metrics) for e in plan.evaluations
                             if (e.effect, e.variant, e.parameter) in MEASURED)
    assert table.score.notna().all()
    assert pd.read_parquet(out / "budget.parquet").empty
    info = json.loads((out / "study.json").read_text())
    if summary is not None:
        assert summary.renders_done == len(planned) - len(keys)
        assert summary.skipped == len(LEFT_OUT) + 1 and summary.budgets_done == 0
        assert len(summary.table) == len(table)
        assert info["failures"] == list(summary.failures)

    records = {r["key"]: r for r in info["failures"]}
    assert set(records) == set(keys.values())
    for label, key in keys.items():
        record, spec = records[key], plan.renders[key]
        assert (record["renderer"], record["scene"], record["label"]) == ("realtime", "pool",
                                                                            label)
        assert record["reason"] == f"realtime {FAILURE}" and record["error"] == "RenderFailed"
        assert record["command"].startswith(
            f"waterbench render realtime --scene {out.resolve()}/failures/{key}.toml "
            f"--out {out.resolve()}/failures/{key} --size 48x40 --geometry auto")
        scene = load_scene(out / "failures" / f"{key}.toml")
        assert list(scene.camera.resolution) == spec["size"]
        assert json.loads(record_path(out, key).read_text()) == record
    left_out = {(e["effect"], e["variant"], e["parameter"])
                for r in records.values() for e in r["evaluations"]}
    assert left_out == LEFT_OUT
    assert records[keys["pool best"]]["budgets"] == ["pool"]
    assert records[keys["pool realtime.caustic_map_size=64"]]["budgets"] == []
    assert "--variant fresnel=exact" in records[keys["pool fresnel=exact"]]["command"]

    csv = pd.read_csv(out / CSV)
    assert list(csv.columns) == list(CSV_COLUMNS) and set(csv.key) == set(keys.values())
    assert not [p for p in out.rglob("*") if p.name.endswith(".part")]
    assert not list((out / "renders" / ".partial").iterdir())
    assert not (out / ".lock").exists()
