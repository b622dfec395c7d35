"""The composite twin's formulas and the oracle's term replacement, on known arrays."""

import numpy as np
import pytest

from experiments.measure import composite_twin as twin
from experiments.measure.effects import EFFECTS, compare
from experiments.measure.oracle import (
    TERMS,
    both_water,
    improvement,
    oracle_composite,
    replace_terms,
)

H, W = 24, 32
WATER_COLOUR = (0.02, 0.08, 0.1)
IOR = 1.333
METRICS = ("ssim", "flip", "ciede2000")


def terms(seed: int, water_rows: int = 12) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    mask = np.zeros((H, W), np.float32)
    mask[water_rows:] = 1.0
    return {"reflection": rng.uniform(0.2, 1.5, (H, W, 3)),
            "refraction": rng.uniform(0.05, 0.8, (H, W, 3)),
            "fresnel": rng.uniform(0.0, 1.0, (H, W)),
            "absorption": rng.uniform(0.3, 1.0, (H, W, 3)),
            "water_mask": mask, "final": rng.uniform(0.1, 1.0, (H, W, 3))}


def scores(image, reference):
    return compare(EFFECTS["composite"], {"final": image}, {"final": reference}, METRICS)


def test_the_formulas_of_the_shipped_shaders():
    refl, refr = np.full((1, 1, 3), 2.0), np.full((1, 1, 3), 0.5)
    r, t = np.full((1, 1), 0.25), np.full((1, 1, 3), 0.6)
    colour = np.array(WATER_COLOUR)
    murky = 0.5 * 0.6 + colour * 0.4
    np.testing.assert_allclose(twin.water_shading(refl, refr, r, t, WATER_COLOUR, ior=IOR)[0, 0],
                               0.75 * murky + 0.25 * 2.0)
    np.testing.assert_allclose(
        twin.water_shading(refl, refr, r, t, WATER_COLOUR, absorption_variant="beer_lambert",
                           ior=IOR)[0, 0], 0.75 * 0.3 + 0.25 * 2.0)
    # composite physical: what crosses the surface from below is scaled by 1 / eta^2
    np.testing.assert_allclose(
        twin.water_shading(refl, refr, r, t, WATER_COLOUR, "physical", ior=IOR)[0, 0],
        0.75 * murky / IOR**2 + 0.25 * 2.0)


def test_a_variant_without_twin_is_named():
    data = terms(0)
    with pytest.raises(twin.NoTwinError, match="absorption variant 'fog'"):
        twin.composite(data["reflection"], data["refraction"], data["fresnel"],
                       data["absorption"], data["water_mask"], data["final"], WATER_COLOUR,
                       absorption_variant="fog", ior=IOR)


def test_the_twin_keeps_the_background_off_water():
    data = terms(1)
    image = oracle_composite(data, data, (), WATER_COLOUR, ior=IOR)
    np.testing.assert_array_equal(image[:12], data["final"][:12])
    assert not np.allclose(image[12:], data["final"][12:])


@pytest.mark.parametrize("names", [(t,) for t in TERMS] + [TERMS])
def test_replacing_a_term_with_itself_leaves_the_score_unchanged(names):
    realtime, reference = terms(2), terms(3)
    own = oracle_composite(realtime, realtime, (), WATER_COLOUR, ior=IOR)
    same = oracle_composite(realtime, realtime, names, WATER_COLOUR, ior=IOR)
    np.testing.assert_array_equal(same, own)
    assert scores(same, reference["final"]) == scores(own, reference["final"])


def test_replacing_every_term_with_the_truth_gives_zero_error():
    """Where the twin is the true formula, the oracle with all four terms is the truth."""
    truth, realtime = terms(4), terms(5)
    background = truth["final"]
    realtime["final"] = background  # the solids agree; only the water terms differ
    truth_image = twin.composite(truth["reflection"], truth["refraction"], truth["fresnel"],
                                 truth["absorption"], truth["water_mask"], background,
                                 WATER_COLOUR, ior=IOR)
    before = scores(oracle_composite(realtime, truth, (), WATER_COLOUR, ior=IOR), truth_image)
    after = scores(oracle_composite(realtime, truth, TERMS, WATER_COLOUR, ior=IOR), truth_image)
    assert after["ssim"] == pytest.approx(1.0) and before["ssim"] < 0.99
    assert after["flip"] == pytest.approx(0.0, abs=1e-7) and before["flip"] > 0.01
    assert after["ciede2000"] == pytest.approx(0.0, abs=1e-6) and before["ciede2000"] > 0.1
    for term in TERMS:  # each term alone helps
        alone = scores(oracle_composite(realtime, truth, (term,), WATER_COLOUR, ior=IOR),
                       truth_image)
        assert improvement(before["flip"], alone["flip"], False) > 0, term


def test_terms_are_replaced_only_where_both_renderers_see_water():
    realtime, reference = terms(6, water_rows=10), terms(7, water_rows=14)
    mask = both_water(realtime["water_mask"], reference["water_mask"])
    assert mask.sum() == (H - 14) * W
    replaced = replace_terms(realtime, reference, ("fresnel", "absorption"), mask)
    np.testing.assert_array_equal(replaced["fresnel"][14:, :, 0], reference["fresnel"][14:])
    np.testing.assert_array_equal(replaced["fresnel"][:14, :, 0], realtime["fresnel"][:14])
    np.testing.assert_array_equal(replaced["reflection"], realtime["reflection"])
    with pytest.raises(ValueError, match="no oracle term"):
        replace_terms(realtime, reference, ("caustics",), mask)


def test_improvement_is_positive_when_the_error_falls():
    assert improvement(0.2, 0.1, higher_is_better=False) == pytest.approx(0.1)
    assert improvement(0.6, 0.7, higher_is_better=True) == pytest.approx(0.1)
    assert improvement(0.1, 0.2, higher_is_better=False) < 0
