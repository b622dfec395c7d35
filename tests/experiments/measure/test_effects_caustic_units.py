"""Both renderers' caustics buffer is E / E_sun of direct sun on the receiver: the closed form.

Calm clear water, sun 30 degrees above the horizon (incidence 60 degrees), the camera looking
straight down at the middle of the floor, far from the walls' shadows. Through a flat surface
the floor receives E / E_sun = cos(theta_i) (1 - F(theta_i)) = 0.4702: the refracted beam
keeps its horizontal footprint and loses the reflected fraction. The real-time shading lights
that floor with E_sun cos(theta_i) times a caustic factor of 1 (still water), so its buffer is
0.500 and the study's caustics MAE is the report's error, F cos(theta_i) = 0.0298, within the
reference's noise floor.
"""

import numpy as np
import pytest
import tomli_w

from experiments.study.results import read_results
from scene.images import read_exr
from tests.calm_water import REALTIME_E_OVER_E_SUN as REALTIME_CLOSED_FORM
from tests.calm_water import REFERENCE_E_OVER_E_SUN as REFERENCE_CLOSED_FORM
from tests.calm_water import calm_clear_data
from waterbench.cli import main

pytestmark = [pytest.mark.gl, pytest.mark.mitsuba, pytest.mark.slow]


@pytest.fixture(scope="module")
def study_out(tmp_path_factory):
    root = tmp_path_factory.mktemp("calm")
    (root / "calm_clear.toml").write_text(tomli_w.dumps(calm_clear_data(32)))
    study = {"name": "calm_caustics", "scenes": ["calm_clear.toml"], "effects": ["caustics"],
             "size": [32, 32], "quality": "preview"}
    (root / "study.toml").write_text(tomli_w.dumps(study))
    out = root / "out"
    assert main(["study", "run", str(root / "study.toml"), "--out", str(out),
                 "--no-progress"]) == 0
    return out


def render_dirs(out):
    table = read_results(out)
    row = table[(table.effect == "caustics") & (table.metric == "mae")].iloc[0]
    renders = out / "renders"
    return (row, renders / f"realtime-{row.realtime_hash}",
            renders / f"reference-{row.reference_hash}", renders / f"reference-{row.noise_hash}")


def test_the_closed_forms():
    assert REFERENCE_CLOSED_FORM == pytest.approx(0.4702, abs=1e-4)
    assert REALTIME_CLOSED_FORM - REFERENCE_CLOSED_FORM == pytest.approx(0.0298, abs=1e-4)


def test_realtime_caustics_are_the_irradiance_its_shading_applies(study_out):
    _, rt, _, _ = render_dirs(study_out)
    mask = read_exr(rt / "caustic_mask.exr") > 0.5
    assert mask.mean() > 0.99  # the whole view is open, lit floor under water
    caustics = read_exr(rt / "caustics.exr")[mask]
    assert np.abs(caustics - REALTIME_CLOSED_FORM).max() <= 0.005


def test_reference_caustics_match_the_closed_form_within_their_noise(study_out):
    _, _, ref, _ = render_dirs(study_out)
    mask = read_exr(ref / "caustic_mask.exr") > 0.5
    assert mask.mean() > 0.99
    caustics = read_exr(ref / "caustics.exr")[mask]
    sigma = float(np.sqrt(np.mean(read_exr(ref / "caustics_sigma.exr")[mask] ** 2)))
    assert sigma < 0.05  # the preview's photon noise per pixel
    # Per pixel within 5 standard errors; the mean within 3 standard errors of a mean over a
    # quarter as many independent values (a pixel bilinearly mixes neighbouring photon texels).
    assert (np.abs(caustics - REFERENCE_CLOSED_FORM) <= 5 * sigma).mean() > 0.99
    assert abs(caustics.mean() - REFERENCE_CLOSED_FORM) <= 3 * sigma / np.sqrt(len(caustics) / 4)


def test_study_caustics_error_is_the_reports_fresnel_loss(study_out):
    row, _, _, _ = render_dirs(study_out)
    expected = REALTIME_CLOSED_FORM - REFERENCE_CLOSED_FORM
    assert abs(row.score - expected) <= row.noise_floor + 0.005
