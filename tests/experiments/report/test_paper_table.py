"""The paper table (one row per scene and configuration, one column per effect's primary
metric with its noise floor) and the worse-than-seed mark in both tables."""

from experiments.report.paper_table import (
    SEED_LABEL,
    caption,
    paper_cells,
    to_paper_latex,
    to_paper_markdown,
)
from experiments.report.tables import summary_table, to_latex, to_markdown
from tests.experiments.results_fixtures import result_row, results_table


def baseline_table():
    rows = []
    for scene in ("pool", "ocean"):
        rows += [
            result_row(scene=scene, effect="geometry", metric="position_error", score=0.002,
                       noise_floor=0.0001),
            result_row(scene=scene, effect="geometry", metric="normal_error", score=2.0),
            result_row(scene=scene, effect="fresnel", metric="mae", score=0.05,
                       noise_floor=0.001),
            result_row(scene=scene, effect="fresnel", metric="rmse", score=0.07),
            result_row(scene=scene, effect="fresnel", variant="schlick", metric="mae",
                       score=0.0005, noise_floor=0.001),  # within the floor: *
            result_row(scene=scene, effect="shadows", metric="mae", score=0.0043,
                       noise_floor=0.001),
            result_row(scene=scene, effect="shadows", metric="false_light", score=0.3),
            result_row(scene=scene, effect="shadows", variant="pcf", metric="mae",
                       score=0.045, noise_floor=0.001),  # worse than seed: dagger
            result_row(scene=scene, effect="composite", metric="ssim", score=0.9,
                       noise_floor=0.99),
            result_row(scene=scene, effect="composite", metric="ssim", score=0.5,
                       noise_floor=0.99, parameter="water.level", value="0.1"),  # a sweep
        ]
    return results_table(rows)


def test_one_row_per_scene_and_configuration_one_column_per_effect():
    markdown = to_paper_markdown(paper_cells(baseline_table()))
    lines = markdown.splitlines()
    assert lines[0] == ("| scene | configuration | geometry: position error (m) \u2193 | "
                        "fresnel: MAE \u2193 | shadows: MAE \u2193 | composite: SSIM \u2191 |")
    body = [line for line in lines[2:] if line.startswith("| ")]
    assert [line.split(" | ")[:2] for line in body] == [
        [f"| {s}", c] for s in ("ocean", "pool")
        for c in (SEED_LABEL, "schlick (fresnel)", "pcf (shadows)")]
    seed = body[0].split(" | ")
    assert seed[2:] == ["0.0020 (0.0001)", "0.0500 (0.0010)", "0.0043 (0.0010)",
                        "0.9000 (0.9900) |"]
    assert body[1].split(" | ")[2:] == ["-", "0.0005* (0.0010)", "-", "- |"]
    assert body[2].split(" | ")[4] == "0.0450\u2020 (0.0010)"


def test_caption_names_each_metric_and_direction():
    text = caption(paper_cells(baseline_table()))
    for part in ("geometry: position error (m) \u2193", "fresnel: MAE \u2193",
                 "shadows: MAE \u2193", "composite: SSIM \u2191", "noise floor",
                 "*: the score's interval does not lie beyond the floor's",
                 "\u2020: worse than the seed"):
        assert part in text


def test_latex_cells_hold_the_floor_on_a_second_line():
    latex = to_paper_latex(paper_cells(baseline_table()))
    assert latex.splitlines()[0].startswith("% Needs \\usepackage{booktabs} and "
                                            "\\usepackage{makecell}")
    assert "\\makecell{0.0020\\\\ {\\scriptsize (0.0001)}}" in latex
    assert "\\makecell{0.0450$^\\dagger$\\\\ {\\scriptsize (0.0010)}}" in latex
    assert "\\makecell{0.0005$^*$\\\\" in latex
    assert "\\makecell{geometry\\\\ position error (m) $\\downarrow$}" in latex
    assert "$\\uparrow$" in latex.split("\\caption{")[1]
    assert latex.count("\\midrule") == 2 and "\\begin{tabular}{llcccc}" in latex
    assert "\u2020" not in latex and "\u2193" not in latex


def test_summary_tables_mark_worse_than_seed():
    table = summary_table(baseline_table())
    pcf = table[(table.variant == "pcf") & (table.scene == "pool")].iloc[0]
    assert pcf["mae"] == "0.0450\u2020"
    seed = table[(table.variant == "seed") & (table.effect == "shadows")].iloc[0]
    assert seed["mae"] == "0.0043"
    assert "\u2020 marks a variant" in to_markdown(table)
    assert "0.0450$^\\dagger$" in to_latex(table)
