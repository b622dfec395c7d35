"""Figures and tables of a population, from population tables built in memory."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from experiments.report import population_figures as pf
from experiments.report import population_table as pt
from experiments.report.figures import make_figures
from experiments.report.tables import format_number
from experiments.study.population_tables import (
    LARGEST_SOURCE_COLUMNS,
    NO_SOURCE,
    SUMMARY_COLUMNS,
    write_population_tables,
)
from experiments.study.sensitivity import COLUMNS as SENSITIVITY_COLUMNS
from scene.files import write_json
from tests.experiments.results_fixtures import result_row, results_table

KEYS = ("sun.elevation_deg", "pool.floor", "sky.name")  # the drawn keys, a choice last
METRICS = {"composite": ("ssim", "flip"), "fresnel": ("mae", "rmse")}
VARIANTS = {"composite": ("seed", "preset:best"), "fresnel": ("seed", "schlick", "preset:best")}
FIGURES = [f"population_{kind}_{effect}" for kind in ("ecdf", "diff", "params")
           for effect in ("composite", "fresnel")] + ["population_sensitivity"]
TABLES = [f"{name}.{suffix}" for name in ("population", "largest_source", "sensitivity")
          for suffix in ("md", "tex")]


def population(count: int = 6, skip=()) -> pd.DataFrame:
    """Results rows of ``count`` scenes at their drawn values, one column per drawn key;
    ``skip``: (scene, variant) pairs left out, as a failed render leaves them."""
    rng = np.random.default_rng(1)
    rows, drawn = [], []
    for index in range(count):
        scene = f"p{index:03d}"
        elevation, floor = 15.0 + 70.0 * rng.random(), -3.0 + 2.6 * rng.random()
        drawn.append((elevation, floor, ("clear", "overcast")[index % 2]))
        for effect, variants in VARIANTS.items():
            for offset, variant in enumerate(variants):
                if (scene, variant) in skip:
                    continue
                for metric in METRICS[effect]:
                    error = 0.002 * elevation + 0.01 * offset * (1 if effect == "fresnel" else -1)
                    score = 1.0 - error if metric == "ssim" else error
                    rows.append(result_row(scene=scene, effect=effect, variant=variant,
                                           metric=metric, score=score, noise_floor=0.01
                                           if metric != "ssim" else 0.995))
    table = results_table(rows)
    by_scene = dict(zip((f"p{i:03d}" for i in range(count)), drawn))
    for position, key in enumerate(KEYS):
        table[key] = [by_scene[s][position] for s in table.scene]
    return table


def summary(table: pd.DataFrame, p_values=None) -> pd.DataFrame:
    """One row per effect x variant x metric in the shared columns, with numbers that
    differ from each other (so that a table cell names the row it came from)."""
    p_values = p_values or {}
    rows = []
    for (effect, variant, metric), group in table.groupby(["effect", "variant", "metric"]):
        scores = group.set_index("scene").score
        seed = table[(table.effect == effect) & (table.metric == metric)
                     & (table.variant == "seed")].set_index("scene").score
        diff = (scores - seed).dropna() if variant != "seed" else pd.Series(dtype=float)
        median = float(scores.median())
        row = {"effect": effect, "variant": variant, "metric": metric,
               "higher_is_better": metric == "ssim", "n": len(scores), "n_paired": len(diff),
               "mean": float(scores.mean()), "mean_ci_low": float(scores.mean()) - 0.002,
               "mean_ci_high": float(scores.mean()) + 0.002, "median": median,
               "ci_low": median - 0.0031, "ci_high": median + 0.0047}
        if variant == "seed":
            row |= dict.fromkeys(("diff_median", "diff_ci_low", "diff_ci_high", "better",
                                  "worse", "neither", "p_value"), np.nan)
        else:
            middle = float(diff.median())
            row |= {"diff_median": middle, "diff_ci_low": middle - 0.001,
                    "diff_ci_high": middle + 0.001, "better": 0.5, "worse": 0.25,
                    "neither": 0.25, "p_value": p_values.get((effect, variant), 0.01)}
        rows.append(row)
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


def largest() -> pd.DataFrame:
    return pd.DataFrame({"kind": ["oracle", "oracle", "oracle", "upgrade"], "metric": ["flip"] * 4,
                         "effect": [NO_SOURCE, "fresnel", "refraction", "fresnel"],
                         "configuration": ["", "oracle:fresnel", "oracle:refraction",
                                           "fresnel=schlick"],
                         "count": [0, 2, 4, 6], "fraction": [0.0, 1 / 3, 2 / 3, 1.0],
                         "n": [6] * 4}, columns=list(LARGEST_SOURCE_COLUMNS))


def sensitivity() -> pd.DataFrame:
    rows = []
    for effect, metric in (("composite", "ssim"), ("fresnel", "mae")):
        for variant in VARIANTS[effect]:
            for key, strength in zip(KEYS, (0.9, 0.1, 0.3)):
                for method, value in (("spearman", -strength), ("delta", strength / 2),
                                      ("S1", strength / 3)):
                    rows.append({"effect": effect, "variant": variant, "metric": metric,
                                 "parameter": key, "method": method, "estimate": value,
                                 "ci_low": value - 0.05, "ci_high": value + 0.05, "n": 6})
    return pd.DataFrame(rows, columns=list(SENSITIVITY_COLUMNS))


def tables(table=None, summary_rows=None) -> pt.PopulationTables:
    table = population() if table is None else table
    return pt.PopulationTables(table, summary(table) if summary_rows is None else summary_rows,
                               largest(), sensitivity())


def cells(line: str) -> list[str]:
    """The cells of one Markdown table row."""
    return line.strip("| ").split(" | ")


def write_tables(out, chosen: pt.PopulationTables) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name, frame in ((pt.POPULATION, chosen.population), (pt.SUMMARY, chosen.summary),
                        (pt.LARGEST, chosen.largest), (pt.SENSITIVITY, chosen.sensitivity)):
        frame.to_parquet(out / name)


def test_every_population_figure_and_table_is_written(tmp_path):
    write_tables(tmp_path, tables())
    paths = pf.population_figures(tmp_path, tmp_path / "figures")
    names = {p.name for p in paths}
    assert names == set(TABLES) | {f"{s}.{x}" for s in FIGURES for x in ("pdf", "png")}
    assert all(p.is_file() for p in paths)
    assert (tmp_path / "figures" / "population_ecdf_fresnel.png").read_bytes()[:4] == b"\x89PNG"
    pdf = (tmp_path / "figures" / "population_params_composite.pdf").read_bytes()
    assert b"/FontFile2" in pdf and b"/Type3" not in pdf
    assert "not drawn" not in (tmp_path / "figures" / "population.md").read_text()


def test_the_paper_table_cells_are_the_summarys_numbers():
    chosen = tables()
    rows = chosen.summary.copy()
    markdown = pt.to_population_markdown(rows, pt.scene_count(chosen))
    lines = markdown.splitlines()
    assert lines[0] == "| effect | metric | seed | best preset | schlick |"
    assert lines[2].startswith("| composite | SSIM \u2191 |")  # the composite first
    assert lines[3].startswith("| fresnel | MAE \u2193 |")
    assert "over 6 random scenes" in markdown
    for row in rows[rows.metric.isin(["ssim", "mae"])].itertuples():
        text = (f"{format_number(row.median)}{pt.SIGNS.get(pt.significant_sign(row), '')} "
                f"[{format_number(row.ci_low)}, {format_number(row.ci_high)}]")
        line = lines[2] if row.effect == "composite" else lines[3]
        assert text in cells(line)
    assert lines[2].endswith(f" | {pt.NOT_MEASURED} |")  # the composite has no schlick
    # schlick is worse by 0.01 MAE on every scene; the preset raises composite SSIM by 0.01
    assert "\u207a" in cells(lines[3])[4] and "\u207b" not in lines[3]
    assert "\u207a" in cells(lines[2])[3]
    assert "\u207a" not in cells(lines[2])[2]  # seed: no difference to mark
    latex = pt.to_population_latex(rows, 6)
    assert "\\toprule" in latex and "$^{+}$" in latex and "over 6 random scenes" in latex
    assert "95\\% CI" in latex and "$p < 0.05$" in latex  # no LaTeX comment in the caption
    median = rows[(rows.effect == "fresnel") & (rows.variant == "seed")
                  & (rows.metric == "mae")]["median"].iloc[0]
    assert f"\\makecell{{{format_number(median)}\\\\" in latex


@pytest.mark.parametrize(("p_value", "ci_low", "marked"), [
    (0.01, 0.009, True), (0.2, 0.009, False), (0.01, -0.0005, False)])
def test_a_difference_is_marked_only_when_its_ci_excludes_0_and_p_is_small(
        p_value, ci_low, marked):
    rows = summary(population(), {("fresnel", "schlick"): p_value})
    rows.loc[(rows.variant == "schlick") & (rows.metric == "mae"), "diff_ci_low"] = ci_low
    cell = cells(pt.to_population_markdown(rows, 6).splitlines()[3])[4]
    assert ("\u207a" in cell) == marked


def test_a_missing_variant_and_a_failed_render_are_shown_not_fatal(tmp_path):
    table = population(skip={("p002", "schlick"), ("p003", "schlick")})
    rows = summary(table)
    extra = rows[rows.variant == "schlick"].assign(variant="exact")  # not in the population
    write_tables(tmp_path, tables(table, pd.concat([rows, extra], ignore_index=True)))
    paths = pf.population_figures(tmp_path, tmp_path / "figures")
    assert {f"{s}.pdf" for s in FIGURES} <= {p.name for p in paths}
    fresnel = (tmp_path / "figures" / "population.md").read_text().splitlines()[3]
    assert "(n=4)" in fresnel and "(n=6)" not in fresnel


def test_one_scene_gives_a_note_instead_of_each_figure(tmp_path):
    table = population(count=1)
    write_tables(tmp_path, tables(table))
    paths = pf.population_figures(tmp_path, tmp_path / "figures")
    assert not [p for p in paths if p.suffix == ".pdf" and "sensitivity" not in p.name]
    markdown = (tmp_path / "figures" / "population.md").read_text()
    for stem in FIGURES[:-1]:
        assert f"{stem}: not drawn, 1 scene measured (at least 2 needed)." in markdown


def test_without_seed_or_tables_the_figures_say_why():
    table = population()
    no_seed = table[~((table.effect == "fresnel") & (table.variant == "seed"))]
    reason = pf.difference_figure(no_seed, summary(table), "fresnel", "mae")
    assert reason == "no seed scores to pair the variants with"
    assert pf.sensitivity_figure(None, table) == "no sensitivity table"


def _study_dir(out):
    """A study output directory with results and no renders (no crops are drawn)."""
    out.mkdir(parents=True)
    table = population()
    table[[c for c in table.columns if c not in KEYS]].to_parquet(out / "results.parquet")
    write_json(out / "study.json", {"cache_dir": str(out / "renders")})
    return table


def test_make_figures_writes_population_outputs_only_for_a_population(tmp_path):
    _study_dir(tmp_path / "plain")
    names = {p.name for p in make_figures(tmp_path / "plain")}
    assert "paper.md" in names and not [n for n in names if n.startswith(
        ("population", "largest_source", "sensitivity"))]
    assert not list((tmp_path / "plain" / "figures").glob("population*"))
    table = _study_dir(tmp_path / "drawn")
    write_tables(tmp_path / "drawn", tables(table))
    names = {p.name for p in make_figures(tmp_path / "drawn")}
    assert set(TABLES) | {f"{s}.png" for s in FIGURES} <= names


def test_best_variant_and_binned_median():
    rows = summary(population())
    assert pf.best_variant(rows, "composite", "ssim") == "preset:best"  # higher SSIM
    assert pf.best_variant(rows, "fresnel", "mae") == "schlick"  # lower MAE than the preset
    assert pf.best_variant(rows[rows.variant == "seed"], "fresnel", "mae") is None
    x = np.array([0.0, 0.1, 0.2, 0.9, 1.0, 1.0])
    centres, medians = pf.binned_median(x, np.array([1.0, 2, 9, 5, 7, 8]), bins=4)
    assert list(centres) == [0.125, 0.875] and list(medians) == [2.0, 7.0]


def test_largest_source_and_sensitivity_tables():
    lines = pt.largest_markdown(largest()).splitlines()
    assert lines[2] == "| upgrade | flip | fresnel | fresnel=schlick | 6 of 6 | 100% |"
    assert lines[3:6] == ["| oracle | flip | refraction | oracle:refraction | 4 of 6 | 67% |",
                          "| oracle | flip | fresnel | oracle:fresnel | 2 of 6 | 33% |",
                          f"| oracle | flip | {NO_SOURCE} |  | 0 of 6 | 0% |"]
    assert "67\\%" in pt.largest_latex(largest())
    rows = pt.sensitivity_rows(sensitivity())
    composite_seed = [r for r in rows if r[:2] == ["composite", "seed"]]
    assert [r[3] for r in composite_seed] == ["sun.elevation_deg", "sky.name", "pool.floor"]
    assert composite_seed[0][4:] == ["-0.9000 [-0.9500, -0.8500]", "0.4500 [0.4000, 0.5000]",
                                     "0.3000 [0.2500, 0.3500]"]
    assert rows[0][0] == "composite" and "sun.elevation\\_deg" in pt.sensitivity_latex(
        sensitivity())


def test_figures_of_the_tables_the_study_writes(tmp_path):
    """The report reads what ``write_population_tables`` writes from results and a design."""
    out = tmp_path / "out"
    table = _study_dir(out)
    scenes = table.drop_duplicates("scene")
    design = pd.DataFrame({"label": scenes.scene, "index": range(len(scenes)), "redraws": 0})
    design = pd.concat([design.reset_index(drop=True),
                        scenes[list(KEYS)].reset_index(drop=True)], axis=1)
    (out / "population").mkdir()
    design.to_csv(out / "population" / "design.csv", index=False)
    write_population_tables(out)
    paths = pf.population_figures(out, out / "figures")
    assert {f"{s}.png" for s in FIGURES} | {"population.md", "sensitivity.md"} <= {
        p.name for p in paths}
    written = pd.read_parquet(out / pt.SUMMARY)
    seed = written[(written.effect == "fresnel") & (written.variant == "seed")
                   & (written.metric == "mae")].iloc[0]
    line = (out / "figures" / "population.md").read_text().splitlines()[3]
    assert cells(line)[2] == (f"{format_number(seed['median'])} [{format_number(seed.ci_low)}, "
                              f"{format_number(seed.ci_high)}]")
