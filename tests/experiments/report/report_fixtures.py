"""A small finished study with every part a report shows, built from synthetic renders.

``REPORT_STUDY`` measures every effect at the pool's own values, fresnel with two variants and
the best preset, one caustic-map size, and the error budget; ``finished_study(out)`` fills its
render cache with known arrays (``study_fixtures.fill_cache``) and runs it, so that a report is
built from results whose numbers the tests know.
"""

from __future__ import annotations

from pathlib import Path

from experiments.study import runner
from experiments.study.plan import make_plan
from experiments.study.study_file import study_from_dict
from realtime.variants import effect_variants
from tests.experiments.study_fixtures import STUDY, fill_cache

KNOWN = effect_variants()  # the budget and the preset need every variant
REPORT_STUDY = {**STUDY, "name": "report", "variants": {"fresnel": ["seed", "exact", "schlick"]},
                "presets": ["best"], "budget": True}


def finished_study(out: Path) -> Path:
    """``out`` with the results of ``REPORT_STUDY`` run on synthetic renders."""
    study = study_from_dict(dict(REPORT_STUDY), "report.toml", known_variants=KNOWN)
    plan = make_plan(study, KNOWN)
    fill_cache(plan, out / "renders")
    runner.run_study(study, out, show_progress=False, variants=KNOWN)
    return out
