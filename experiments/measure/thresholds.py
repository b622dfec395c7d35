"""Regression thresholds: one versioned TOML file of scene x effect x metric -> bound.

The file (``experiments/measure/thresholds.toml``) looks like::

    version = 2            # incremented by every bless
    study = "smoke"        # the study whose baseline rows the bounds were measured on
    margin = 0.15          # relative slack added when blessing

    [pool.caustics]
    ssim = { min = 0.61 }  # higher is better: the score must stay >= min
    mae = { max = 0.09 }   # lower is better: the score must stay <= max

Only the baseline rows of the ``seed`` variant are checked. ``check`` never writes; only
``bless`` (``waterbench study bless``) rewrites the file, from measured results.

Example::

    >>> failures = check(read_results("results/smoke"), load_thresholds())
    >>> [str(f) for f in failures]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import tomli_w

from experiments.measure.metrics import METRICS
from scene.errors import UserError
from scene.files import write_text
from scene.tomlfile import read_toml

THRESHOLDS_PATH = Path(__file__).resolve().parent / "thresholds.toml"
ABSOLUTE_SLACK = 1e-3
HEADER = ("# Regression bounds, scene x effect x metric. Rewritten only by "
          "`waterbench study bless`;\n# `min` for metrics where higher is better, `max` "
          "otherwise.\n")


class ThresholdError(UserError):
    """A thresholds file that cannot be read: names the file and the key."""


@dataclass(frozen=True)
class Thresholds:
    version: int
    study: str
    margin: float
    bounds: dict[tuple[str, str, str], tuple[str, float]]  # (scene, effect, metric) -> kind


@dataclass(frozen=True)
class Violation:
    scene: str
    effect: str
    metric: str
    score: float
    kind: str
    bound: float

    def __str__(self) -> str:
        relation = "<" if self.kind == "min" else ">"
        return (f"{self.scene} {self.effect} {self.metric}: {self.score:.6g} {relation} "
                f"{self.kind} bound {self.bound:.6g}")


def load_thresholds(path=THRESHOLDS_PATH) -> Thresholds:
    """Read and check a thresholds file; anything wrong is one ``ThresholdError`` naming the
    file and the key (``pool.caustics.ssim``), never a traceback."""
    path = Path(path)

    def fail(key, message):
        raise ThresholdError(f"{path}: {key}: {message}") from None

    data = read_toml(path, fail)
    version = _header_value(data, "version", int, 0, fail)
    study = _header_value(data, "study", str, "", fail)
    margin = _header_value(data, "margin", float, 0.1, fail)
    bounds = {}
    for scene, effects in data.items():
        if scene in ("version", "study", "margin"):
            continue
        if not isinstance(effects, dict):
            fail(scene, "expected a table of effects ([scene.effect] sections)")
        for effect, metrics in effects.items():
            if not isinstance(metrics, dict):
                fail(f"{scene}.{effect}", "expected a table of metric bounds")
            for metric, bound in metrics.items():
                key = f"{scene}.{effect}.{metric}"
                if metric not in METRICS or not isinstance(bound, dict) or len(bound) != 1:
                    fail(key, "expected { min = x } or { max = x } for a known metric")
                kind, value = next(iter(bound.items()))
                expected = "min" if METRICS[metric].higher_is_better else "max"
                if kind != expected or not _finite_number(value):
                    fail(key, f"expected {{ {expected} = finite number }}")
                bounds[(scene, effect, metric)] = (kind, float(value))
    return Thresholds(version, study, margin, bounds)


def _finite_number(value) -> bool:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def _header_value(data: dict, key: str, kind, default, fail):
    value = data.get(key, default)
    if kind is float and _finite_number(value) and value >= 0:
        return float(value)
    if kind is int and isinstance(value, int) and not isinstance(value, bool) \
            and 0 <= value < 2**31:
        return value
    if kind is str and isinstance(value, str):
        return value
    fail(key, {float: "expected a finite number >= 0", int: "expected an integer >= 0",
               str: "expected a string"}[kind])


def baseline(table: pd.DataFrame) -> pd.DataFrame:
    return table[(table.parameter == "") & (table.variant == "seed")]


def check(table: pd.DataFrame, thresholds: Thresholds) -> list[Violation]:
    """Every baseline score that crosses its bound (a NaN score crosses every bound)."""
    failures = []
    for row in baseline(table).itertuples():
        bound = thresholds.bounds.get((row.scene, row.effect, row.metric))
        if bound is None:
            continue
        kind, value = bound
        score = float(row.score)
        ok = score >= value if kind == "min" else score <= value
        if not ok or math.isnan(score):
            failures.append(Violation(row.scene, row.effect, row.metric, score, kind, value))
    return failures


def checked_count(table: pd.DataFrame, thresholds: Thresholds) -> int:
    keys = zip(baseline(table).scene, baseline(table).effect, baseline(table).metric)
    return sum(1 for key in keys if key in thresholds.bounds)


def bound_for(metric: str, score: float, margin: float) -> tuple[str, float]:
    slack = margin * abs(score) + ABSOLUTE_SLACK
    if METRICS[metric].higher_is_better:
        return "min", score - slack
    return "max", score + slack


def bless(table: pd.DataFrame, study: str, path=THRESHOLDS_PATH,
          margin: float = 0.15) -> int:
    """Rewrite the thresholds file from the baseline rows of ``table``; returns the new
    version. Non-finite scores (PSNR of identical images) get no bound."""
    path = Path(path)
    previous = load_thresholds(path).version if path.is_file() else 0
    lines = [HEADER + tomli_w.dumps({"version": previous + 1, "study": study,
                                     "margin": margin}).rstrip()]
    groups = baseline(table).sort_values(["scene", "effect", "metric"]).groupby(
        ["scene", "effect"], sort=True)
    for (scene, effect), rows in groups:
        lines.append(f"\n[{scene}.{effect}]")
        for row in rows.drop_duplicates("metric").itertuples():
            score = float(row.score)
            if math.isfinite(score):
                kind, value = bound_for(row.metric, score, margin)
                lines.append(f"{row.metric} = {{ {kind} = {float(f'{value:.6g}')!r} }}")
    text = "\n".join(lines) + "\n"
    write_text(path, text)
    return previous + 1
