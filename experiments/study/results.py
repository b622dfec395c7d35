"""Results in long format: one row per (scene, effect, variant, sweep point, metric).

Columns: study, scene, effect, variant, parameter, value, time, metric; score, ci_low, ci_high,
seed_scores, seeds; noise_floor, noise_floor_ci_low, noise_floor_ci_high, noise_floor_exact;
debiased_score, debiased_ci_low, debiased_ci_high; resolved, worse_than_seed,
higher_is_better; realtime_ms, realtime_cold_ms, reference_s; realtime_hash, reference_hash
(seed 0's), noise_hash (the second seed's), reference_hashes (every seed's); versions (JSON of
package versions). The statistical columns over the K reference seeds are those of
``experiments.study.evaluation_rows``; ``resolved`` and ``worse_than_seed`` follow the one rule
of ``experiments.measure.flags``. ``parameter`` is "" (and ``value`` "") on baseline rows;
``value`` is a string (numbers as JSON) so that sweeps over strings (``realtime.shadow_culling``)
fit. ``time`` is an animation frame's ``water.time`` (s) on the rows of that frame
(``parameter = "water.time"``) and NaN on every other row, the temporal ``flicker`` rows
(``parameter = "animation"``, ``experiments.study.animation``) included; those name no single
render, so their hash columns are "". ``realtime_ms`` is the real-time render's median warm
frame time and ``realtime_cold_ms`` its first frame with pipeline construction and shader
compilation (``realtime.render``). ``worse_than_seed`` (``experiments.measure.flags``) is
computed over the whole table when it is written: a non-seed variant whose error exceeds the
seed's at the same scene, effect, metric and sweep point, by the paired test over the seeds.

Rows of each evaluation are written to ``OUT/rows/<key>.json`` atomically as soon as they are
computed, so an interrupted run keeps them; ``results.parquet`` and ``results.csv`` are then
rewritten atomically from the rows of the current plan.

Example::

    >>> table = read_results("results/smoke")
    >>> table[table.metric == "ssim"][["scene", "effect", "score", "noise_floor"]]
"""

from __future__ import annotations

import functools
import importlib.metadata
import json
from pathlib import Path

import pandas as pd

from experiments.measure.flags import is_resolved, worse_than_seed
from experiments.measure.metrics import METRICS
from experiments.measure.seed_scores import NoiseFloor, SeedScore
from experiments.measure.seed_statistics import format_values
from scene.errors import UserError
from scene.files import atomic_write, read_json, write_json

COLUMNS = ("study", "scene", "effect", "variant", "parameter", "value", "time", "metric", "score",
           "ci_low", "ci_high", "seed_scores", "seeds", "noise_floor", "noise_floor_ci_low",
           "noise_floor_ci_high", "noise_floor_exact", "debiased_score", "debiased_ci_low",
           "debiased_ci_high", "resolved", "worse_than_seed", "higher_is_better", "realtime_ms",
           "realtime_cold_ms", "reference_s", "realtime_hash", "reference_hash", "noise_hash",
           "reference_hashes", "versions")
FLOAT_COLUMNS = ("time", "score", "ci_low", "ci_high", "noise_floor", "noise_floor_ci_low",
                 "noise_floor_ci_high", "debiased_score", "debiased_ci_low", "debiased_ci_high",
                 "realtime_ms", "realtime_cold_ms", "reference_s")
_PACKAGES = ("waterbench", "numpy", "mitsuba", "drjit", "moderngl", "scikit-image",
             "flip-evaluator", "colour-science", "OpenEXR", "cvvdp", "torch")  # the last
# two: the [video] extra's ColorVideoVDP (the jod rows), None where it is not installed


@functools.lru_cache(maxsize=1)
def package_versions() -> str:
    versions = {}
    for name in _PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return json.dumps(versions, sort_keys=True)


def score_columns(metric: str, score: SeedScore, floor: NoiseFloor) -> dict:
    """The columns of a result row that a score over the reference seeds and its noise floor
    fill: the mean, its interval and the per-seed values, the floor with its interval, the
    debiased score, and the one rule's ``resolved``."""
    return {
        "metric": metric, "score": score.score, "ci_low": score.low, "ci_high": score.high,
        "seed_scores": format_values(score.per_seed), "seeds": len(score.per_seed),
        "noise_floor": floor.value, "noise_floor_ci_low": floor.low,
        "noise_floor_ci_high": floor.high, "noise_floor_exact": floor.exact,
        "debiased_score": score.debiased, "debiased_ci_low": score.debiased_low,
        "debiased_ci_high": score.debiased_high,
        "resolved": bool(is_resolved(metric, score.score, score.low, score.high, floor.value,
                                     floor.low, floor.high)),
        "higher_is_better": METRICS[metric].higher_is_better,
    }


def rows_dir(out_dir) -> Path:
    return Path(out_dir) / "rows"


def rows_path(out_dir, key: str) -> Path:
    return rows_dir(out_dir) / f"{key}.json"


def has_rows(out_dir, key: str) -> bool:
    return rows_path(out_dir, key).is_file()


def save_rows(out_dir, key: str, rows: list[dict]) -> None:
    """Store one evaluation's rows (atomically; JSON keeps inf and NaN scores)."""
    write_json(rows_path(out_dir, key), rows)


def load_rows(out_dir, key: str) -> list[dict]:
    return read_json(rows_path(out_dir, key))


def write_table(out_dir, name: str, table: pd.DataFrame) -> list[Path]:
    """Write ``OUT/<name>.parquet`` and ``OUT/<name>.csv``, each atomically; their paths."""
    parquet, csv = Path(out_dir) / f"{name}.parquet", Path(out_dir) / f"{name}.csv"
    atomic_write(parquet, lambda tmp: table.to_parquet(tmp, index=False))
    atomic_write(csv, lambda tmp: table.to_csv(tmp, index=False))
    return [parquet, csv]


def as_flags(column: pd.Series) -> pd.Series:
    """A column of booleans, with ``False`` where a row has none."""
    return column.astype("boolean").fillna(False).astype(bool)


def as_text(column: pd.Series) -> pd.Series:
    """A column of strings, with ``""`` where a row has none."""
    return column.astype(object).where(column.notna(), "").astype(str)


def write_results(out_dir, rows: list[dict]) -> pd.DataFrame:
    """Write ``results.parquet`` and ``results.csv`` (each atomically); returns the table."""
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    for column in FLOAT_COLUMNS:
        table[column] = table[column].astype("float64")
    for column in ("resolved", "higher_is_better", "noise_floor_exact"):
        table[column] = as_flags(table[column])
    table["seeds"] = table["seeds"].fillna(0).astype("int64")
    table["seed_scores"] = as_text(table["seed_scores"])
    table["reference_hashes"] = as_text(table["reference_hashes"])
    table["worse_than_seed"] = worse_than_seed(table)
    write_table(out_dir, "results", table)
    return table


def read_results(out_dir) -> pd.DataFrame:
    path = Path(out_dir) / "results.parquet"
    if not path.is_file():
        raise UserError(f"{path}: no results here; run `waterbench study run` first")
    try:
        table = pd.read_parquet(path)
    except (OSError, ValueError, RuntimeError) as error:  # truncated or not parquet
        raise UserError(f"{path}: not a readable results table ({str(error)[:120]}); run "
                        "`waterbench study run` again to rewrite it") from None
    missing = [c for c in ("scene", "effect", "variant", "metric", "score", "parameter",
                           "value") if c not in table]
    if missing:
        raise UserError(f"{path}: column {missing[0]}: missing (not a waterbench results "
                        "table)")
    table["parameter"] = table["parameter"].fillna("")
    table["value"] = table["value"].fillna("")
    for column in FLOAT_COLUMNS:  # results written before the column existed
        if column not in table:
            table[column] = float("nan")
    for column, empty in (("seed_scores", ""), ("reference_hashes", ""), ("seeds", 0),
                          ("noise_floor_exact", False)):
        if column not in table:
            table[column] = empty
    if "worse_than_seed" not in table:
        table["worse_than_seed"] = worse_than_seed(table)
    return table
