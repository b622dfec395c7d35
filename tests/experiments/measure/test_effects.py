"""Effect definitions: which buffer, mask and metrics each effect compares."""

import numpy as np
import pytest

from experiments.measure.effects import EFFECTS, MissingBufferError, compare, compare_dirs

CONTRACT_BUFFERS = {"final", "water_mask", "reflection", "refraction", "fresnel", "absorption",
                    "caustics", "caustic_mask", "shadows", "solid_mask", "position", "normal"}


def test_every_effect_reads_contract_buffers_only():
    assert list(EFFECTS) == ["geometry", "reflection", "refraction", "fresnel", "absorption",
                             "caustics", "shadows", "trapping", "composite"]
    for effect in EFFECTS.values():
        stems = {effect.buffer_for(m) for m in effect.metrics} | {effect.mask} - {None}
        assert stems <= CONTRACT_BUFFERS, effect.name
    assert set(EFFECTS["shadows"].metrics) >= {"false_shadow", "false_light", "mae", "ssim"}
    assert set(EFFECTS["composite"].metrics) == {"ssim", "psnr", "flip", "flip_hdr",
                                                 "ciede2000", "relmse"}
    assert EFFECTS["geometry"].metrics == ("position_error", "normal_error")


def test_compare_dirs_known_offsets(render_dirs):
    fresnel = compare_dirs(EFFECTS["fresnel"], render_dirs["ref0"], render_dirs["ref0"])
    assert fresnel == {"mae": 0.0, "rmse": 0.0, "ssim": pytest.approx(1.0)}
    # the real-time side is offset by +0.05 with noise 0.01 (clipping aside)
    fresnel = compare_dirs(EFFECTS["fresnel"], render_dirs["rt"], render_dirs["ref0"])
    assert fresnel["mae"] == pytest.approx(0.05, abs=0.005)
    geometry = compare_dirs(EFFECTS["geometry"], render_dirs["rt"], render_dirs["ref0"])
    assert geometry["position_error"] == pytest.approx(0.05, abs=0.005)  # height only
    assert geometry["normal_error"] == pytest.approx(0.0, abs=1e-4)
    composite = compare_dirs(EFFECTS["composite"], render_dirs["rt"], render_dirs["ref0"])
    noise = compare_dirs(EFFECTS["composite"], render_dirs["ref1"], render_dirs["ref0"])
    for metric in ("flip", "flip_hdr", "ciede2000", "relmse"):
        assert composite[metric] > noise[metric] > 0.0, metric
    assert composite["ssim"] < noise["ssim"] < 1.0
    assert composite["psnr"] < noise["psnr"]


def test_comparison_uses_pixels_both_masks_cover():
    h, w = 20, 20
    reference = {"fresnel": np.zeros((h, w)), "water_mask": np.zeros((h, w))}
    test = {"fresnel": np.full((h, w), 0.5), "water_mask": np.zeros((h, w))}
    reference["water_mask"][:, :10] = 1.0
    test["water_mask"][:, 5:] = 1.0
    test["fresnel"][:, 5:10] = 0.1  # the only pixels both masks cover
    scores = compare(EFFECTS["fresnel"], test, reference, ["mae"])
    assert scores["mae"] == pytest.approx(0.1)


def test_caustics_ssim_uses_its_value_range():
    h, w = 32, 32
    mask = np.ones((h, w))
    a = 1.0 + np.sin(np.linspace(0, 9, h * w)).reshape(h, w) ** 2 * 2.0  # values up to 3
    scores = compare(EFFECTS["caustics"], {"caustics": a, "caustic_mask": mask},
                     {"caustics": a * 0.9, "caustic_mask": mask})
    assert 0.5 < scores["ssim"] < 1.0
    assert scores["mae"] == pytest.approx(np.mean(a) * 0.1)


def test_unknown_metric_for_an_effect_is_refused():
    with pytest.raises(ValueError, match="has no metric"):
        compare(EFFECTS["fresnel"], {}, {}, ["psnr"])


def test_a_missing_buffer_is_named(render_dirs):
    (render_dirs["rt"] / "caustics.exr").unlink()
    with pytest.raises(MissingBufferError, match="caustics.exr"):
        compare_dirs(EFFECTS["caustics"], render_dirs["rt"], render_dirs["ref0"])
