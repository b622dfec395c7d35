"""Which comparisons a report shows: one per scene x effect at the scene's own settings, one per
sweep point, and one per scene's error budget, each with its images and scores.

A ``Comparison`` holds the real-time images (``Entry``: one per variant or preset, seed first,
in the results' order; each with the rows of its scores) and the reference they are compared
with (seed 0's render, the one every study figure shows). An entry whose render is not in the
cache (a failed render) is left out and named in ``missing``; rows that name no render (an
animation's temporal scores) show no image, but their scores stay beside the entry's.
``page_name`` is the file of its page under ``OUT/report/pages/``.

Example::

    >>> for comparison in comparisons(read_results("results/smoke"), Path("renders")):
    ...     print(comparison.page_name, [e.label for e in comparison.entries])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from experiments.measure.effects import EFFECTS
from experiments.study.budget import UPGRADE

BUDGET_EFFECT = "composite"  # the budget compares final images


@dataclass(frozen=True)
class Entry:
    label: str  # what the toolbar shows: the variant, or a budget configuration
    variant: str
    realtime_hash: str
    reference_hash: str
    rows: pd.DataFrame  # the entry's score rows (one per metric)


@dataclass
class Comparison:
    scene: str
    effect: str
    parameter: str = ""  # "" at the scene's own settings
    value: str = ""
    budget: bool = False  # the error budget's upgrades of one scene
    entries: list[Entry] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)  # entries without a render

    @property
    def reference_hash(self) -> str:
        return self.entries[0].reference_hash

    @property
    def page_name(self) -> str:
        return page_name(self.scene, self.effect, self.parameter, self.value, self.budget)

    @property
    def title(self) -> str:
        if self.budget:
            return f"{self.scene}: error budget (composite)"
        where = f" at {self.parameter} = {self.value}" if self.parameter else ""
        return f"{self.scene}: {self.effect}{where}"


def slug(text: str) -> str:
    """A file-name-safe form of ``text``: letters, digits, ``.``, ``-`` and ``_``."""
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in str(text))


def page_name(scene: str, effect: str, parameter: str = "", value: str = "",
              budget: bool = False) -> str:
    if budget:
        return f"{slug(scene)}--budget.html"
    if parameter:
        return f"{slug(scene)}--{slug(effect)}--{slug(parameter)}={slug(value)}.html"
    return f"{slug(scene)}--{slug(effect)}.html"


def has_renders(cache_dir: Path, realtime_hash: str, reference_hash: str) -> bool:
    return ((cache_dir / f"realtime-{realtime_hash}").is_dir()
            and (cache_dir / f"reference-{reference_hash}").is_dir())


def comparisons(table: pd.DataFrame, cache_dir: Path) -> list[Comparison]:
    """Every scene x effect (baseline, then each sweep point) with at least one image."""
    effect_order = {name: i for i, name in enumerate(EFFECTS)}
    found = []
    groups = table.groupby(["scene", "effect", "parameter", "value"], sort=False)
    for (scene, effect, parameter, value), rows in groups:
        comparison = Comparison(scene, effect, parameter, value)
        _add_entries(comparison, rows, "variant", cache_dir)
        if comparison.entries:
            found.append(comparison)
    found.sort(key=lambda c: (c.parameter != "", c.scene, effect_order.get(c.effect, 99),
                              c.parameter, _number_first(c.value)))
    return found


def budget_comparisons(budget: pd.DataFrame | None, cache_dir: Path) -> list[Comparison]:
    """Per scene of the error budget: the final image of every upgrade configuration."""
    if budget is None or budget.empty:
        return []
    found = []
    upgrades = budget[budget.kind == UPGRADE]
    for scene, rows in upgrades.groupby("scene", sort=True):
        comparison = Comparison(scene, BUDGET_EFFECT, budget=True)
        _add_entries(comparison, rows, "configuration", cache_dir)
        if comparison.entries:
            found.append(comparison)
    return found


def _add_entries(comparison: Comparison, rows: pd.DataFrame, by: str, cache_dir: Path) -> None:
    """One entry per value of the column ``by`` (a variant, a budget configuration) whose
    renders are cached, in the rows' order; the others are named in ``missing``."""
    for label, chosen in rows.groupby(by, sort=False):
        rendered = chosen[chosen.realtime_hash.astype(str) != ""]
        if rendered.empty:  # a temporal score names no single render: no image to show
            continue
        first = rendered.iloc[0]
        if has_renders(cache_dir, first.realtime_hash, first.reference_hash):
            comparison.entries.append(Entry(label, label, first.realtime_hash,
                                            first.reference_hash, chosen))
        else:
            comparison.missing.append(label)


def _number_first(value: str) -> tuple:
    """Sweep values in numeric order where they are numbers, else by name."""
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, value)
