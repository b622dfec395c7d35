"""Best's oracle rows on synthetic renders whose final images the composite twin makes exactly.

The references' final image is the physical composite of their own terms; the best render's
terms are the references' noise-free base with the refraction 60% and the reflection 50% too
bright, and the seed's with the transmittance 40% too low and the reflection 30% too bright.
Each real-time final image is its own terms through the twin of its own variants, so the twin
is exact: ``oracle:none`` equals ``seed`` and ``best+oracle:none`` equals ``best``.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from experiments.measure.composite_twin import NoTwinError, composite
from experiments.measure.effects import EFFECTS, compare, load_buffers
from experiments.measure.metrics import METRICS as METRIC_INFO
from experiments.measure.oracle import BUFFERS, TERMS
from experiments.report.budget_figures import composition_limit, largest_source, to_markdown
from experiments.report.web.index_page import budget_html
from experiments.runs.cache import render_dir
from experiments.study import budget, budget_oracle
from experiments.study.plan import make_plan
from experiments.study.study_file import study_from_dict
from realtime.variants import effect_variants
from tests.experiments.study_fixtures import STUDY, fill_cache, synthetic_buffers, write_render_dir

KNOWN = effect_variants()
METRICS = budget.METRICS_SHOWN


def with_exact_final(buffers: dict, variants: dict, job) -> dict:
    """``buffers`` with the final image the twin makes of their terms (water pixels only)."""
    final = composite(buffers["reflection"], buffers["refraction"], buffers["fresnel"],
                      buffers["absorption"], buffers["water_mask"], buffers["final"],
                      job.water_colour, variants.get("composite", "seed"),
                      variants.get("absorption", "seed"), ior=job.ior)
    return {**buffers, "final": final.astype(np.float32)}


def rewrite(plan, cache, key: str, buffers: dict, variants: dict, job, ms: float = 12.5):
    spec = plan.renders[key]
    write_render_dir(render_dir(cache, spec), with_exact_final(buffers, variants, job),
                     spec["renderer"], ms)


def distorted(**changes) -> dict:
    """The references' noise-free terms, each named term scaled or shifted as given."""
    buffers = synthetic_buffers()
    for term, (scale, shift) in changes.items():
        buffers[term] = np.clip(buffers[term] * scale + shift, 0.0, None).astype(np.float32)
    return buffers


@pytest.fixture(scope="module")
def scored_in_cache(tmp_path_factory):
    """(plan, job, rows as a table, render cache): one scene's budget rows on the renders
    above."""
    out = tmp_path_factory.mktemp("best_oracle")
    data = {**STUDY, "budget": True, "effects": ["fresnel"], "sweeps": [],
            "variants": {"fresnel": ["seed", "exact"]}}
    plan = make_plan(study_from_dict(data, "budget.toml", known_variants=KNOWN), KNOWN)
    job, = plan.budgets
    cache = out / "renders"
    fill_cache(plan, cache)
    for key in job.references:
        seed = plan.renders[key]["options"]["seed"]
        rewrite(plan, cache, key, synthetic_buffers(noise=0.002 * seed, seed=seed),
                {"composite": "physical", "absorption": "beer_lambert"}, job)
    configurations = dict(job.configurations)
    for name, changes in (("seed", {"absorption": (0.6, 0.0), "reflection": (1.3, 0.0)}),
                          ("best", {"refraction": (1.6, 0.0), "reflection": (1.5, 0.0)})):
        key = configurations[name]
        rewrite(plan, cache, key, distorted(**changes),
                plan.renders[key]["options"]["variants"], job)
    rows = budget.budget_rows(job, plan.renders, cache)
    budget.save_rows(out, job.key, rows)
    return plan, job, budget.collect([job], out), cache


@pytest.fixture(scope="module")
def scored(scored_in_cache):
    """(plan, job, rows as a table)."""
    return scored_in_cache[:3]


def scores_of(table, kind=None):
    chosen = table if kind is None else table[table.kind == kind]
    return chosen.set_index(["configuration", "metric"])


def test_best_oracle_rows_exist_for_every_term_and_metric(scored):
    plan, job, table = scored
    best = table[table.kind == budget.BEST_ORACLE]
    assert list(dict.fromkeys(best.configuration)) == (
        ["best+oracle:none"] + [f"best+oracle:{t}" for t in TERMS] + ["best+oracle:all"])
    assert len(best) == len(budget.BEST_ORACLES) * len(METRICS)
    assert set(best.scene) == {"pool"} and best.realtime_ms.isna().all()
    # computed from the best render the upgrades already make: no render of their own
    best_key = dict(job.configurations)["best"]
    assert (best.realtime_hash == best_key).all()
    assert set(job.renders) <= set(plan.renders)
    variants = plan.renders[best_key]["options"]["variants"]
    assert set(best.variants) == {json.dumps(
        {e: v for e, v in variants.items() if v != "seed"}, sort_keys=True)}
    for column in ("ci_low", "ci_high", "noise_floor"):
        assert best[column].notna().all(), column
    assert best.resolved.dtype == bool and best.seed_scores.str.len().gt(0).all()


def test_oracle_none_equals_its_base_where_the_twin_is_exact(scored):
    _, _, table = scored
    scores = scores_of(table)
    for base, start in (("seed", "oracle:none"), ("best", "best+oracle:none")):
        for metric in METRICS:
            assert scores.score[start, metric] == pytest.approx(
                scores.score[base, metric], rel=1e-5, abs=1e-6), (base, metric)
            assert scores.fall[start, metric] == 0.0


def test_best_oracle_falls_name_what_best_gets_wrong(scored):
    _, _, table = scored
    best = scores_of(table, budget.BEST_ORACLE)
    for metric in METRICS:
        refraction = best.fall["best+oracle:refraction", metric]
        reflection = best.fall["best+oracle:reflection", metric]
        assert refraction > reflection > 0, metric  # both too bright, refraction the most
        for exact in ("fresnel", "absorption"):  # only the seeds' noise changes
            assert abs(best.fall[f"best+oracle:{exact}", metric]) < 0.01 * reflection, (
                exact, metric)
        assert best.fall["best+oracle:all", metric] > refraction, metric
    # all four terms from the reference: best's formula is the references' own, so what is
    # left is the seeds' noise
    assert best.score["best+oracle:all", "flip"] < 1.5 * best.noise_floor["best+oracle:all",
                                                                           "flip"]


def test_the_seeds_oracle_falls_keep_their_own_baseline(scored):
    """The seed's too-low transmittance hides its formula's missing 1/eta^2: the reference's
    transmittance alone raises its error, while on best (whose transmittance is right) it
    changes nothing; the seed's reflection is its largest source."""
    _, _, table = scored
    seed = scores_of(table, budget.ORACLE)
    for metric in METRICS:
        assert seed.fall["oracle:absorption", metric] < 0, metric
        assert seed.fall["oracle:reflection", metric] > 0, metric


def test_the_seed_and_best_have_their_own_largest_source(scored):
    _, _, table = scored
    seed = largest_source(table, "pool")
    best = largest_source(table, "pool", kind=budget.BEST_ORACLE)
    assert seed.startswith("**pool**: the seed's largest error source is **reflection**")
    assert best.startswith("**pool**: best's largest error source is **refraction**: the "
                           "reference's refraction lowers best's composite FLIP from ")
    assert "best's composite formula itself" in best
    markdown = to_markdown(table)
    assert seed in markdown and best in markdown
    assert markdown.index(seed) < markdown.index(best) < markdown.index("| best+oracle:none |")
    html = budget_html(table, {})
    assert html.count("<p>**pool**: ") == 3 and 'data-configuration="best+oracle:all"' in html
    limit = composition_limit(table, "pool")
    assert limit.startswith("**pool**: the reference's own terms, water mask and solids")
    assert limit in markdown and markdown.index(best) < markdown.index(limit)
    assert 'data-configuration="reference:composed"' in html


def reference_buffers(plan, job, cache) -> list[dict]:
    return [load_buffers(render_dir(cache, plan.renders[key]), BUFFERS)
            for key in job.references]


def test_composed_references_score_as_their_own_seeds_where_the_terms_make_the_final(
        scored_in_cache):
    """The references' finals are their terms composed by best's formula, so composing seed
    k + 1's terms gives seed k + 1's final: the row is the mean over k of seed k + 1's final
    scored against seed k's."""
    plan, job, table, cache = scored_in_cache
    composed = table[table.kind == budget.COMPOSED].set_index("metric")
    assert list(composed.configuration.unique()) == ["reference:composed"]
    assert (composed.realtime_hash == "").all() and composed.realtime_ms.isna().all()
    assert set(composed.variants) == {json.dumps({"absorption": "beer_lambert_refracted",
                                                  "composite": "physical"}, sort_keys=True)}
    references = reference_buffers(plan, job, cache)
    count = len(references)
    for metric in METRICS:
        expected = np.mean([compare(EFFECTS["composite"], references[(k + 1) % count],
                                    references[k], (metric,))[metric] for k in range(count)])
        # (float32 files: the composed image rounds apart from the stored final)
        assert composed.score[metric] == pytest.approx(expected, rel=1e-4, abs=1e-7), metric
        best = table[(table.configuration == "best") & (table.metric == metric)].score.iloc[0]
        higher_is_better = METRIC_INFO[metric].higher_is_better
        assert composed.fall[metric] == pytest.approx(
            expected - best if higher_is_better else best - expected, rel=1e-4, abs=1e-7)


def test_a_best_variant_without_a_composite_twin_is_a_planning_error(monkeypatch):
    def no_twin(effect, name):
        raise NoTwinError(f"the {effect} variant {name!r} declares no numpy twin")

    monkeypatch.setattr(budget_oracle, "twin_of", no_twin)
    data = {**STUDY, "budget": True, "variants": {"fresnel": ["seed", "exact"]}}
    with pytest.raises(budget.BudgetError, match="composite twin: the composite variant"):
        make_plan(study_from_dict(data, "budget.toml", known_variants=KNOWN), KNOWN)


def test_the_oracle_code_is_in_the_budget_key_and_in_no_render_key(monkeypatch, tmp_path):
    data = {**STUDY, "budget": True, "variants": {"fresnel": ["seed", "exact"]}}
    study = study_from_dict(data, "budget.toml", known_variants=KNOWN)
    before = make_plan(study, KNOWN)
    edited = tmp_path / "budget_oracle.py"
    edited.write_text(Path(budget_oracle.__file__).read_text() + "# an edit\n")
    monkeypatch.setattr(budget_oracle, "__file__", str(edited))
    after = make_plan(study, KNOWN)
    assert set(after.renders) == set(before.renders)
    assert after.budgets[0].key != before.budgets[0].key
