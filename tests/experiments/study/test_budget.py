"""The error budget on a cache of known render directories: the study key, the plan's shared
renders, the rows, resume, and the table and figure."""

import pytest

from experiments.report.figures import make_figures
from experiments.study import budget, runner
from experiments.study.plan import make_plan
from experiments.study.study_file import StudyError, load_study, study_from_dict
from realtime.presets import PRESETS
from realtime.variants import effect_variants
from tests.experiments.study_fixtures import STUDY, fill_cache

KNOWN = effect_variants()
BEST = {e: v for e, v in PRESETS["best"].items() if v != "seed"}


def budget_study(**extra):
    data = {**STUDY, "budget": True, "variants": {"fresnel": ["seed", "exact"]}, **extra}
    return study_from_dict(data, "budget.toml", known_variants=KNOWN)


def test_the_budget_key_is_a_boolean_defaulting_to_false():
    assert not study_from_dict(dict(STUDY), "s.toml").budget
    assert budget_study().budget
    with pytest.raises(StudyError) as caught:
        study_from_dict({**STUDY, "budget": "yes"}, "s.toml")
    assert caught.value.key == "budget"
    assert load_study("default").budget


def test_no_budget_unless_asked():
    assert make_plan(study_from_dict(dict(STUDY), "s.toml"), KNOWN).budgets == ()


def test_the_plan_shares_single_effect_renders_with_the_variant_renders():
    plan = make_plan(budget_study(), KNOWN)
    job, = plan.budgets
    names = [name for name, _ in job.configurations]
    assert names == ["seed"] + [f"{e}={v}" for e, v in BEST.items()] + ["best"]
    configurations = dict(job.configurations)
    rendered = {(e.effect, e.variant): e.realtime for e in plan.evaluations if not e.parameter}
    assert configurations["seed"] == rendered[("composite", "seed")]
    if "fresnel" in BEST:
        assert configurations[f"fresnel={BEST['fresnel']}"] == rendered[("fresnel", "exact")]
    assert job.references == plan.evaluations[0].references
    assert set(job.renders) <= set(plan.renders)
    spec = plan.renders[configurations["best"]]
    assert spec["options"]["variants"] == {e: PRESETS["best"][e] for e in KNOWN}


def test_a_best_variant_that_does_not_exist_is_an_error():
    known = {effect: ["seed"] for effect in KNOWN}
    with pytest.raises(budget.BudgetError, match="best preset names"):
        make_plan(budget_study(variants={}), known)


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A budget study of one effect: the budget renders every configuration whatever the
    study's effects, and the figures hold one crops figure beside the budget's."""
    out = tmp_path_factory.mktemp("budget") / "out"
    study = budget_study(effects=["fresnel"], sweeps=[])
    fill_cache(make_plan(study, KNOWN), out / "renders")
    summary = runner.run_study(study, out, show_progress=False, variants=KNOWN)
    return study, out, summary


def test_budget_rows_cover_every_configuration_and_metric(finished):
    _, out, summary = finished
    assert summary.renders_done == 0 and summary.budgets_done == 1
    table = budget.read_budget(out)
    assert set(table.columns) == set(budget.COLUMNS)
    upgrades = table[table.kind == "upgrade"]
    assert set(upgrades.configuration) == {"seed", "best"} | {f"{e}={v}" for e, v in BEST.items()}
    assert set(table[table.kind == "oracle"].configuration) == set(budget.ORACLES)
    assert set(table[table.kind == "best_oracle"].configuration) == set(budget.BEST_ORACLES)
    assert set(table[table.kind == "composed"].configuration) == {"reference:composed"}
    assert len(table) == ((len(BEST) + 2 + len(budget.ORACLES) + len(budget.BEST_ORACLES) + 1)
                          * len(budget.METRICS_SHOWN))
    assert (upgrades.ratio_to_seed == 1.0).all()  # the known renders all take 12.5 ms
    seed = table[table.configuration == "seed"]
    assert (seed.fall == 0.0).all()
    assert (out / "budget.csv").is_file() and len(list((out / "budget_rows").iterdir())) == 1


def test_a_rerun_reuses_the_budget_rows(finished, monkeypatch):
    study, out, _ = finished

    def refuse(*_args):
        raise AssertionError("budget rows recomputed")

    monkeypatch.setattr(budget, "budget_rows", refuse)
    summary = runner.run_study(study, out, show_progress=False, variants=KNOWN)
    assert summary.budgets_done == 0 and summary.renders_done == 0
    assert len(budget.read_budget(out)) > 0


def test_budget_table_and_figure(finished):
    _, out, _ = finished
    make_figures(out)
    figures = out / "figures"
    markdown = (figures / "budget.md").read_text()
    latex = (figures / "budget.tex").read_text()
    assert "**pool**: " in markdown and r"\toprule" in latex
    for configuration in (["seed", "best", *budget.ORACLES, *budget.BEST_ORACLES]
                          + [f"{e}={v}" for e, v in BEST.items()]):
        assert f"| {configuration} |" in markdown, configuration
        tex = configuration.replace("_", r"\_").replace("=", " = ").replace(":", ": ")
        assert tex in latex, configuration
    assert (figures / "budget.pdf").is_file()
    assert (figures / "budget.png").read_bytes()[:4] == b"\x89PNG"
