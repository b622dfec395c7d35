"""Regression thresholds: one versioned TOML file of scene x effect x metric -> bound.

The file (``experiments/measure/thresholds.toml``) looks like::

    version = 2            # incremented by every bless
    study = "smoke"        # the study whose baseline rows the bounds were measured on
    margin = 0.15          # relative slack of a score blessed without an interval

    [pool.caustics]
    # higher is better: the score must stay >= min; the blessed score and its 95% interval
    ssim = { min = 0.61, score = 0.63, ci = [0.62, 0.64] }
    mae = { max = 0.09 }   # lower is better: the score must stay <= max

Each bound comes from the reference's noise, not from a fixed fraction: ``bless`` puts it
``NOISE_MARGIN`` half-widths of the blessed score's 95% interval (over the reference seeds)
beyond the score. A new run of the same code, with the same number of seeds, has an interval
of about the same width, and the difference of two such independent means has a 95%
half-width sqrt(2) times either's; so the same code crosses the bound with a probability of
about 2.5%, and a change worse than that shows. ``ABSOLUTE_SLACK`` is added for the last digits
that a different CPU may change; a score without an interval (a study of one seed pair, an old
table) falls back on the relative ``margin``.

Only the baseline rows of the ``seed`` variant are checked. ``check`` never writes; only
``bless`` (``waterbench study bless``) rewrites the file, from measured results. A violation
names the new score with its interval and the blessed score with its own.

Example::

    >>> failures = check(read_results("results/smoke"), load_thresholds())
    >>> [str(f) for f in failures]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
import tomli_w

from experiments.measure.metrics import METRICS
from scene.errors import UserError
from scene.files import write_text
from scene.tomlfile import read_toml

THRESHOLDS_PATH = Path(__file__).resolve().parent / "thresholds.toml"
ABSOLUTE_SLACK = 1e-4
NOISE_MARGIN = math.sqrt(2.0)  # half-widths of the blessed interval between score and bound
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
    # the blessed (score, ci_low, ci_high) of each bound, where the file records them
    blessed: dict[tuple[str, str, str], tuple[float, float, float]] = field(
        default_factory=dict)


@dataclass(frozen=True)
class Violation:
    scene: str
    effect: str
    metric: str
    score: float
    kind: str
    bound: float
    ci: tuple[float, float] = (math.nan, math.nan)  # the new score's interval
    blessed: tuple[float, float, float] | None = None  # the blessed score and interval

    def __str__(self) -> str:
        relation = "<" if self.kind == "min" else ">"
        text = (f"{self.scene} {self.effect} {self.metric}: {self.score:.6g}"
                f"{_interval_text(*self.ci)} {relation} {self.kind} bound {self.bound:.6g}")
        if self.blessed is not None:
            text += f" (blessed {self.blessed[0]:.6g}{_interval_text(*self.blessed[1:])})"
        return text


def _interval_text(low: float, high: float) -> str:
    if math.isnan(low) or math.isnan(high):
        return ""
    return f" [{low:.6g}, {high:.6g}]"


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
    bounds, blessed = {}, {}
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
                kinds = [k for k in ("min", "max") if isinstance(bound, dict) and k in bound]
                if (metric not in METRICS or not isinstance(bound, dict) or len(kinds) != 1
                        or set(bound) - {"min", "max", "score", "ci"}):
                    fail(key, "expected { min = x } or { max = x } for a known metric (with "
                              "optional score = x, ci = [low, high])")
                kind, value = kinds[0], bound[kinds[0]]
                expected = "min" if METRICS[metric].higher_is_better else "max"
                if kind != expected or not _finite_number(value):
                    fail(key, f"expected {{ {expected} = finite number }}")
                bounds[(scene, effect, metric)] = (kind, float(value))
                if "score" in bound:
                    blessed[(scene, effect, metric)] = _blessed(bound, key, fail)
    return Thresholds(version, study, margin, bounds, blessed)


def _blessed(bound: dict, key: str, fail) -> tuple[float, float, float]:
    """The recorded (score, ci_low, ci_high) of a bound."""
    score, ci = bound["score"], bound.get("ci", [math.nan, math.nan])
    if not _finite_number(score):
        fail(key, "expected score = finite number")
    if (not isinstance(ci, list) or len(ci) != 2
            or not all(_finite_number(v) or v != v for v in ci)):
        fail(key, "expected ci = [low, high], two numbers")
    return float(score), float(ci[0]), float(ci[1])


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
            ci = (float(getattr(row, "ci_low", math.nan)),
                  float(getattr(row, "ci_high", math.nan)))
            failures.append(Violation(row.scene, row.effect, row.metric, score, kind, value, ci,
                                      thresholds.blessed.get((row.scene, row.effect,
                                                              row.metric))))
    return failures


def checked_count(table: pd.DataFrame, thresholds: Thresholds) -> int:
    keys = zip(baseline(table).scene, baseline(table).effect, baseline(table).metric)
    return sum(1 for key in keys if key in thresholds.bounds)


def bound_for(metric: str, score: float, margin: float, low: float = math.nan,
              high: float = math.nan) -> tuple[str, float]:
    """The bound of a blessed score: ``NOISE_MARGIN`` half-widths of its interval beyond it
    (the relative ``margin`` where it has no interval), plus ``ABSOLUTE_SLACK``."""
    if math.isfinite(low) and math.isfinite(high):
        slack = NOISE_MARGIN * max(score - low, high - score, 0.0) + ABSOLUTE_SLACK
    else:
        slack = margin * abs(score) + ABSOLUTE_SLACK
    if METRICS[metric].higher_is_better:
        return "min", score - slack
    return "max", score + slack


def _short(value: float) -> str:
    """A number with eight significant digits, as TOML reads it back."""
    return repr(float(f"{value:.8g}"))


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
            if not math.isfinite(score):
                continue
            low = float(getattr(row, "ci_low", math.nan))
            high = float(getattr(row, "ci_high", math.nan))
            kind, value = bound_for(row.metric, score, margin, low, high)
            entry = f"{kind} = {_short(value)}, score = {_short(score)}"
            if math.isfinite(low) and math.isfinite(high):
                entry += f", ci = [{_short(low)}, {_short(high)}]"
            lines.append(f"{row.metric} = {{ {entry} }}")
    text = "\n".join(lines) + "\n"
    write_text(path, text)
    return previous + 1
