"""seed_tuned rows in the summary table: right after the seed, with a note saying where the
knobs were fitted."""

from experiments.report.tables import summary_table, to_latex, to_markdown
from tests.experiments.results_fixtures import result_row, results_table

ENTRY = {"effect": "shadows", "metric": "mae", "knobs_default": {"shadow_bias": 0.002},
         "knobs_tuned": {"shadow_bias": 0.01}, "score_default": 0.004, "score_tuned": 0.001,
         "evaluations": 20}


def tuned_table():
    rows = []
    for scene in ("pool", "flat"):
        for variant, score in (("pcf", 0.003), ("seed_tuned", 0.001), ("seed", 0.004)):
            rows.append(result_row(scene=scene, effect="shadows", variant=variant,
                                   metric="mae", score=score, noise_floor=0.0001))
    return results_table(rows)


def test_seed_tuned_follows_the_seed():
    table = summary_table(tuned_table())
    assert list(table[table.scene == "pool"].variant) == ["seed", "seed_tuned", "pcf"]


def test_the_note_names_the_scene_the_knobs_were_fitted_on():
    tuning = [{**ENTRY, "scene": scene, "fitted_on": "pool"} for scene in ("pool", "flat")]
    table = summary_table(tuned_table(), tuning)
    for text in (to_markdown(table), to_latex(table)):
        assert "fitted on scene pool and evaluated on every scene" in text


def test_the_note_says_when_each_scene_was_fitted_on_itself():
    tuning = [{**ENTRY, "scene": scene, "fitted_on": scene} for scene in ("pool", "flat")]
    markdown = to_markdown(summary_table(tuned_table(), tuning))
    assert "fitted on that scene (scored on the image they were fit to)" in markdown
    assert "fitted on" not in to_markdown(summary_table(tuned_table()))  # no tuning: no note
