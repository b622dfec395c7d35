"""Helpers of the table and figure tests: results tables built in memory (no rendering)."""

from __future__ import annotations

import pandas as pd

from experiments.measure.flags import resolved, worse_than_seed
from experiments.measure.metrics import METRICS
from experiments.study.results import COLUMNS


def result_row(scene="pool", effect="fresnel", variant="seed", metric="mae", score=0.1,
               noise_floor=0.01, parameter="", value="") -> dict:
    """One results row with every column of ``experiments.study.results.COLUMNS``."""
    return {
        "study": "synthetic", "scene": scene, "effect": effect, "variant": variant,
        "parameter": parameter, "value": value, "metric": metric, "score": float(score),
        "noise_floor": float(noise_floor), "resolved": resolved(metric, score, noise_floor),
        "worse_than_seed": False, "higher_is_better": METRICS[metric].higher_is_better,
        "realtime_ms": 10.0, "realtime_cold_ms": 100.0, "reference_s": 2.0,
        "realtime_hash": "rt", "reference_hash": "ref", "noise_hash": "noise",
        "versions": "{}",
    }


def results_table(rows: list[dict]) -> pd.DataFrame:
    """A results table as ``experiments.study.results.write_results`` makes it (flags included)."""
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    table["worse_than_seed"] = worse_than_seed(table)
    return table
