"""The population tables on synthetic results, designs and budgets built in memory (no renders)."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.stats import qmc

from experiments.study import sensitivity
from experiments.study.population_tables import (
    LARGEST_SOURCE_COLUMNS,
    NO_SOURCE,
    SUMMARY_COLUMNS,
    PopulationDesignError,
    design_path,
    largest_source_table,
    population_table,
    read_design,
    summary_table,
    write_population_tables,
)
from experiments.study.sensitivity import COLUMNS as SENSITIVITY_COLUMNS
from experiments.study.sensitivity import METHODS, encoded_design, sensitivity_table
from tests.experiments.results_fixtures import result_row, results_table

KEYS = ("sun.elevation_deg", "pool.floor", "realtime.shadow_culling")
CHOICES = ("back", "front", "none")


def make_design(count: int) -> pd.DataFrame:
    """A design as the study writes it: label, index, redraws, then the drawn keys."""
    unit = qmc.Sobol(3, scramble=True, seed=0).random_base2(6)[:count]  # a prefix
    return pd.DataFrame({
        "label": [f"p{i:03d}" for i in range(count)], "index": range(count),
        "redraws": 0, KEYS[0]: 15.0 + 70.0 * unit[:, 0], KEYS[1]: -3.0 + 2.6 * unit[:, 1],
        KEYS[2]: [CHOICES[int(u * 3)] for u in unit[:, 2]]})


def make_results(design: pd.DataFrame, shift: float = -0.05) -> pd.DataFrame:
    """Fresnel seed and schlick rows per scene: the seed's MAE rises with the sun's elevation
    alone; schlick lowers it by ``-shift`` (well beyond the floor); SSIM follows. Also a sweep
    row and a scene outside the population, which the population leaves out."""
    rng = np.random.default_rng(7)
    rows = []
    for label, elevation in zip(design.label, design[KEYS[0]]):
        seed = 0.1 + 0.004 * elevation + rng.normal(0.0, 0.002)
        for variant, mae in (("seed", seed), ("schlick", seed + shift)):
            rows.append(result_row(scene=label, variant=variant, score=mae, noise_floor=0.005))
            rows.append(result_row(scene=label, variant=variant, metric="ssim",
                                   score=1.0 - mae, noise_floor=0.995))
    rows.append(result_row(scene="p000", parameter="water.ior", value="1.4", score=9.0))
    rows.append(result_row(scene="pool", score=9.0))
    return results_table(rows)


def write_study(out, count: int = 24, budget: pd.DataFrame | None = None) -> pd.DataFrame:
    design = make_design(count)
    design_path(out).parent.mkdir(parents=True)
    design.to_csv(design_path(out), index=False)
    make_results(design).to_parquet(out / "results.parquet", index=False)
    if budget is not None:
        budget.to_parquet(out / "budget.parquet", index=False)
    return design


def summary_of(design, results=None):
    population = population_table(make_results(design) if results is None else results,
                                  design, list(KEYS))
    return population, summary_table(population).set_index(["variant", "metric"])


def test_nothing_is_written_without_a_design(tmp_path):
    make_results(make_design(4)).to_parquet(tmp_path / "results.parquet", index=False)
    assert write_population_tables(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.parquet"]


def test_the_four_tables_are_written_as_parquet_and_csv(tmp_path, monkeypatch):
    monkeypatch.setattr(sensitivity, "DELTA_RESAMPLES", 10)  # SALib's intervals, quicker
    design = write_study(tmp_path, budget=budget_table())
    paths = write_population_tables(tmp_path)
    names = ("population", "population_summary", "largest_source", "sensitivity")
    assert paths == [tmp_path / f"{n}.{e}" for n in names for e in ("parquet", "csv")]
    for name in names:
        parquet = pd.read_parquet(tmp_path / f"{name}.parquet")
        csv = pd.read_csv(tmp_path / f"{name}.csv")
        assert list(parquet.columns) == list(csv.columns) and len(parquet) == len(csv) > 0
    population = pd.read_parquet(tmp_path / "population.parquet")
    assert len(population) == 4 * len(design)
    indices = pd.read_parquet(tmp_path / "sensitivity.parquet")
    assert list(indices.columns) == list(SENSITIVITY_COLUMNS)
    assert len(indices) == 2 * len(KEYS) * len(METHODS)  # seed, schlick x fresnel's mae
    assert set(indices.metric) == {"mae"}
    assert not list(tmp_path.glob("**/*.part"))


def test_population_rows_carry_their_drawn_values():
    design = make_design(8)
    population, _ = summary_of(design)
    assert set(population.scene) == set(design.label)
    assert (population.parameter == "").all()
    assert list(population.columns[-3:]) == list(KEYS)
    row = population[population.scene == "p005"].iloc[0]
    drawn = design.set_index("label").loc["p005"]
    assert row[KEYS[0]] == drawn[KEYS[0]] and row[KEYS[2]] == drawn[KEYS[2]]


def test_summary_columns_n_and_the_paired_statistics():
    population, summary = summary_of(make_design(32))
    assert list(summary_table(population).columns) == list(SUMMARY_COLUMNS)
    assert (summary.n == 32).all()
    variant = summary.loc[("schlick", "mae")]
    assert variant.diff_median == pytest.approx(-0.05)
    assert variant.diff_ci_low == pytest.approx(-0.05) and variant.diff_ci_high == pytest.approx(
        -0.05)
    assert (variant.better, variant.worse, variant.neither) == (1.0, 0.0, 0.0)
    assert variant.p_value < 1e-6 and variant.n_paired == 32
    ssim = summary.loc[("schlick", "ssim")]
    assert ssim.higher_is_better and ssim.diff_median == pytest.approx(0.05)
    assert ssim.better == 1.0
    seed = summary.loc[("seed", "mae")]
    assert seed.mean_ci_low <= seed["mean"] <= seed.mean_ci_high
    assert seed.ci_low <= seed["median"] <= seed.ci_high


def test_seed_rows_have_nan_in_the_difference_and_test_columns():
    _, summary = summary_of(make_design(8))
    seed = summary.loc[("seed", "mae")]
    for column in ("diff_median", "diff_ci_low", "diff_ci_high", "better", "worse", "neither",
                   "p_value"):
        assert math.isnan(seed[column]), column


def test_a_difference_within_the_floor_is_neither():
    design = make_design(16)
    _, summary = summary_of(design, make_results(design, shift=0.001))
    variant = summary.loc[("schlick", "mae")]
    assert (variant.better, variant.worse, variant.neither) == (0.0, 0.0, 1.0)


def test_a_failed_render_is_a_missing_row_that_n_does_not_count():
    design = make_design(16)
    results = make_results(design)
    gone = (results.scene == "p003") & (results.variant == "schlick")  # its render failed
    gone |= (results.scene == "p007") & (results.variant == "seed") & (results.metric == "mae")
    _, summary = summary_of(design, results[~gone])
    assert summary.loc[("schlick", "mae"), "n"] == 15
    assert summary.loc[("schlick", "mae"), "n_paired"] == 14
    assert summary.loc[("seed", "mae"), "n"] == 15
    assert summary.loc[("schlick", "ssim"), "n_paired"] == 15
    assert summary.loc[("schlick", "mae"), "better"] == 1.0


def test_the_parameter_that_drives_the_error_has_the_largest_sensitivity(monkeypatch):
    monkeypatch.setattr(sensitivity, "DELTA_RESAMPLES", 10)  # SALib's intervals, quicker
    design = make_design(48)
    population = population_table(make_results(design), design, list(KEYS))
    table = sensitivity_table(population[population.variant == "seed"], design, KEYS)
    assert len(table) == len(KEYS) * len(METHODS)
    for method in METHODS:
        rows = table[table.method == method].set_index("parameter")
        assert rows.estimate.abs().idxmax() == KEYS[0], method
        driver = rows.loc[KEYS[0]]
        assert driver.ci_low <= driver.estimate <= driver.ci_high
    spearman = table[table.method == "spearman"].set_index("parameter")
    assert spearman.loc[KEYS[0], "estimate"] > 0.9 and spearman.loc[KEYS[0], "ci_low"] > 0.8
    assert (table.n == 48).all()


def test_a_choice_parameter_is_encoded_as_the_index_of_its_value():
    design = make_design(8)
    encoded = encoded_design(design, KEYS)
    assert list(encoded.index) == list(design.label)
    expected = [CHOICES.index(v) for v in design[KEYS[2]]]
    assert encoded[KEYS[2]].tolist() == expected
    assert encoded[KEYS[0]].tolist() == design[KEYS[0]].tolist()


def test_too_few_scenes_leave_the_salib_indices_nan():
    design = make_design(8)
    population = population_table(make_results(design), design, list(KEYS))
    table = sensitivity_table(population[population.variant == "seed"], design, KEYS)
    assert table[table.method != "spearman"].estimate.isna().all()
    assert table[table.method == "spearman"].estimate.notna().all()


def budget_rows(scene, kind, falls: dict, metric="flip") -> list[dict]:
    return [{"scene": scene, "kind": kind, "configuration": configuration, "metric": metric,
             "fall": fall} for configuration, fall in falls.items()]


def budget_table() -> pd.DataFrame:
    """Upgrades and oracles of four scenes: fresnel lowers FLIP most in p000 and p001, shadows
    in p002, nothing in p003; the aggregate configurations (larger falls) do not count."""
    rows = []
    upgrades = {"p000": (0.03, 0.01), "p001": (0.02, -0.01), "p002": (0.01, 0.05),
                "p003": (-0.01, 0.0)}
    for scene, (fresnel, shadows) in upgrades.items():
        rows += budget_rows(scene, "upgrade", {"seed": 0.0, "seed_tuned": 0.5,
                                               "fresnel=schlick": fresnel,
                                               "shadows=pcf": shadows, "best": 0.9})
        rows += budget_rows(scene, "oracle", {"oracle:none": 0.0, "oracle:fresnel": 0.02,
                                              "oracle:reflection": 0.04, "oracle:all": 0.9})
    rows += budget_rows("pool", "upgrade", {"shadows=pcf": 1.0})  # not in the population
    rows += budget_rows("p000", "upgrade", {"fresnel=schlick": 0.1, "shadows=pcf": 0.1},
                        metric="ssim")  # a tie credits both
    return pd.DataFrame(rows)


def test_largest_source_counts_single_effect_configurations():
    table = largest_source_table(budget_table(), [f"p{i:03d}" for i in range(4)])
    assert list(table.columns) == list(LARGEST_SOURCE_COLUMNS)
    flip = table[(table.kind == "upgrade") & (table.metric == "flip")].set_index("effect")
    assert flip["count"].to_dict() == {"fresnel": 2, "shadows": 1, NO_SOURCE: 1}
    assert flip.fraction.to_dict() == {"fresnel": 0.5, "shadows": 0.25, NO_SOURCE: 0.25}
    assert (flip.n == 4).all() and flip.loc["fresnel", "configuration"] == "fresnel=schlick"
    oracle = table[table.kind == "oracle"].set_index("effect")
    assert oracle["count"].to_dict() == {"fresnel": 0, "reflection": 4, NO_SOURCE: 0}
    tie = table[table.metric == "ssim"].set_index("effect")
    assert tie["count"].to_dict() == {"fresnel": 1, "shadows": 1, NO_SOURCE: 0}
    assert (tie.n == 1).all()


def test_no_budget_gives_an_empty_largest_source_table():
    assert list(largest_source_table(None, ["p000"]).columns) == list(LARGEST_SOURCE_COLUMNS)


def test_a_design_without_its_columns_is_a_clear_error(tmp_path):
    design_path(tmp_path).parent.mkdir(parents=True)
    design_path(tmp_path).write_text("name,value\np000,1\n")
    with pytest.raises(PopulationDesignError, match="column label: missing"):
        read_design(tmp_path)
    design_path(tmp_path).write_bytes(b"")
    with pytest.raises(PopulationDesignError, match="not a readable design"):
        read_design(tmp_path)
