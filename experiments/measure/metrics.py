"""Image and map metrics, each computed only on the pixels of a mask.

Every function takes plain numpy arrays: ``test`` (the real-time buffer), ``reference`` (the
reference term), both (H, W) or (H, W, 3) float, and ``mask`` (H, W) bool (``None``: every
pixel). Radiance images are linear; the LDR metrics tone-map them with the project's one curve
(``scene.images.tonemap``). Library calls as in DESIGN.md: SSIM and PSNR from scikit-image,
FLIP from ``flip_evaluator``, CIEDE2000 from colour-science.

Example::

    >>> a = np.random.default_rng(0).random((32, 32, 3))
    >>> ssim_image(a, a)
    1.0

``METRICS`` names each metric, says whether a higher score is better, and is what effects,
studies, thresholds and tables refer to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scene.images import tonemap

RELMSE_EPSILON = 0.01  # relMSE = mean((x - r)^2 / (r^2 + eps))
SHADOW_LIT_LEVEL = 0.5  # visibility above this counts as lit for the acne / peter-panning rates
SSIM_BORDER = 5  # half the Gaussian window (sigma 1.5, truncated at 3.5 sigma)


@dataclass(frozen=True)
class MetricInfo:
    name: str
    higher_is_better: bool
    unit: str
    description: str
    valid: tuple[float, float] = (0.0, math.inf)  # every value the metric can take


METRICS = {m.name: m for m in (
    MetricInfo("position_error", False, "m", "mean distance between surface points"),
    MetricInfo("normal_error", False, "deg", "mean angle between surface normals"),
    MetricInfo("mae", False, "", "mean absolute error"),
    MetricInfo("rmse", False, "", "root-mean-square error"),
    MetricInfo("ssim", True, "", "structural similarity, mean under the mask", (-1.0, 1.0)),
    MetricInfo("psnr", True, "dB", "peak signal-to-noise ratio of the tone-mapped images",
               (-math.inf, math.inf)),
    MetricInfo("flip", False, "", "LDR FLIP of the tone-mapped images, mean under the mask"),
    MetricInfo("flip_hdr", False, "", "HDR FLIP of the linear images, mean under the mask"),
    MetricInfo("ciede2000", False, "", "mean CIEDE2000 colour difference"),
    MetricInfo("relmse", False, "", "relative mean-square error of linear radiance"),
    MetricInfo("false_shadow", False, "", "fraction of truly lit pixels shown shadowed (acne)"),
    MetricInfo("false_light", False, "", "fraction of truly shadowed pixels shown lit "
                                         "(peter-panning)"),
    # of an animation, not of one frame pair: experiments.measure.temporal computes it
    MetricInfo("flicker", False, "", "RMS error of the frame-to-frame difference under the "
                                     "mask (temporal)"),
    # of an animation too: experiments.measure.video_metric (ColorVideoVDP), 10 = identical
    MetricInfo("jod", True, "", "ColorVideoVDP quality of the tone-mapped frame sequence "
                                "(temporal)", (-math.inf, 10.0)),
)}


class MetricInputError(ValueError):
    """Arrays a metric cannot compare (shape mismatch, NaN, empty mask); a bug upstream."""


def _check(test, reference, mask):
    test = np.asarray(test, np.float64)
    reference = np.asarray(reference, np.float64)
    if test.shape != reference.shape:
        raise MetricInputError(f"shapes differ: {test.shape} vs {reference.shape}")
    if not (np.isfinite(test).all() and np.isfinite(reference).all()):
        raise MetricInputError("images contain NaN or infinity")
    if mask is None:
        mask = np.ones(test.shape[:2], bool)
    mask = np.asarray(mask, bool)
    if mask.shape != test.shape[:2]:
        raise MetricInputError(f"mask shape {mask.shape} does not match {test.shape[:2]}")
    return test, reference, mask


def _masked_mean(values, mask) -> float:
    if not mask.any():
        return math.nan
    return float(np.mean(values[mask]))


def mae(test, reference, mask=None) -> float:
    test, reference, mask = _check(test, reference, mask)
    return _masked_mean(np.abs(test - reference).reshape(*mask.shape, -1).mean(-1), mask)


def rmse(test, reference, mask=None) -> float:
    from skimage.metrics import mean_squared_error

    test, reference, mask = _check(test, reference, mask)
    if not mask.any():
        return math.nan
    return math.sqrt(mean_squared_error(reference[mask], test[mask]))


def _ssim(test01, reference01, mask, data_range: float) -> float:
    from skimage.metrics import structural_similarity

    if not mask.any():
        return math.nan
    # Outside the mask both images are zeroed, so no foreign pixel leaks into the windows.
    keep = mask if test01.ndim == 2 else mask[..., None]
    test01 = np.where(keep, test01, 0.0)
    reference01 = np.where(keep, reference01, 0.0)
    channel_axis = -1 if test01.ndim == 3 else None
    _, ssim_map = structural_similarity(
        reference01, test01, data_range=data_range, channel_axis=channel_axis,
        gaussian_weights=True, sigma=1.5, use_sample_covariance=False, full=True)
    if ssim_map.ndim == 3:
        ssim_map = ssim_map.mean(-1)
    # Like scikit-image's mean SSIM, leave out the border a window does not fit in.
    inner = np.zeros_like(mask)
    inner[SSIM_BORDER:-SSIM_BORDER or None, SSIM_BORDER:-SSIM_BORDER or None] = True
    return _masked_mean(ssim_map, mask & inner)


def ssim_image(test, reference, mask=None, exposure: float = 1.0) -> float:
    """SSIM of two linear radiance images after the tone map (clamped to [0, 1])."""
    test, reference, mask = _check(test, reference, mask)
    return _ssim(tonemap(test, exposure), tonemap(reference, exposure), mask, 1.0)


def ssim_scalar(test, reference, mask=None, value_range: float = 1.0) -> float:
    """SSIM of two scalar maps whose meaningful values lie in [0, value_range]."""
    test, reference, mask = _check(test, reference, mask)
    clip = lambda x: np.clip(x, 0.0, value_range)  # noqa: E731
    return _ssim(clip(test), clip(reference), mask, value_range)


def psnr(test, reference, mask=None, exposure: float = 1.0) -> float:
    """PSNR (dB) of the tone-mapped images on the masked pixels; inf when they agree exactly."""
    from skimage.metrics import peak_signal_noise_ratio

    test, reference, mask = _check(test, reference, mask)
    if not mask.any():
        return math.nan
    a, b = tonemap(reference, exposure)[mask], tonemap(test, exposure)[mask]
    if np.array_equal(a, b):
        return math.inf
    return float(peak_signal_noise_ratio(a, b, data_range=1.0))


def _flip_input(image) -> np.ndarray:
    image = np.ascontiguousarray(image, np.float32)
    if image.ndim == 2:
        image = np.repeat(image[..., None], 3, axis=-1)
    if image.ndim != 3 or image.shape[2] != 3 or min(image.shape[:2]) < 1:
        raise MetricInputError(f"FLIP needs an (H, W, 3) image, got {image.shape}")
    return image


def flip(test, reference, mask=None, exposure: float = 1.0) -> float:
    """LDR FLIP of the tone-mapped images, mean of the error map under the mask."""
    import flip_evaluator

    test, reference, mask = _check(test, reference, mask)
    if not mask.any():
        return math.nan
    ref, tst = _flip_input(tonemap(reference, exposure)), _flip_input(tonemap(test, exposure))
    error_map, _, _ = flip_evaluator.evaluate(ref, tst, "LDR", applyMagma=False)
    return _masked_mean(np.asarray(error_map).reshape(mask.shape), mask)


def flip_hdr(test, reference, mask=None) -> float:
    """HDR FLIP of linear radiance, mean under the mask.

    FLIP picks its exposure range from the reference; for an all-black reference (where it
    would exit the process) a stated range of -2..2 stops is passed instead.
    """
    import flip_evaluator

    test, reference, mask = _check(test, reference, mask)
    if not mask.any():
        return math.nan
    ref = _flip_input(np.clip(reference, 0.0, None))
    tst = _flip_input(np.clip(test, 0.0, None))
    luminance = ref @ np.array([0.2126, 0.7152, 0.0722], np.float32)
    parameters = {}
    if not luminance.max() > np.median(luminance):
        parameters = {"startExposure": -2.0, "stopExposure": 2.0, "numExposures": 3}
    error_map, _, _ = flip_evaluator.evaluate(ref, tst, "HDR", applyMagma=False,
                                              parameters=parameters)
    return _masked_mean(np.asarray(error_map).reshape(mask.shape), mask)


def ciede2000_exposure(reference, mask=None) -> float:
    """The stated exposure of the CIEDE2000 metric: the reference's 99th-percentile
    luminance (under the mask) maps to Y = 1; 1 when the reference is black."""
    reference = np.asarray(reference, np.float64)
    luminance = reference @ np.array([0.2126, 0.7152, 0.0722])
    values = luminance[mask] if mask is not None and np.any(mask) else luminance.ravel()
    top = float(np.percentile(values, 99.0)) if values.size else 0.0
    return 1.0 / top if top > 0.0 else 1.0


def _colour():
    """colour-science, imported without its side effect: on import it turns on numpy's 1.13
    legacy printing, under which ``str`` of a float64 keeps 12 digits, and so every CSV that
    pandas writes afterwards would lose precision."""
    options = np.get_printoptions()
    import colour

    np.set_printoptions(**options)
    return colour


def ciede2000(test, reference, mask=None, exposure: float | None = None) -> float:
    """Mean CIEDE2000 between linear sRGB images scaled by ``exposure`` into XYZ ~ [0, 1]."""
    colour = _colour()

    test, reference, mask = _check(test, reference, mask)
    if not mask.any():
        return math.nan
    if exposure is None:
        exposure = ciede2000_exposure(reference, mask)

    def lab(rgb):
        xyz = colour.sRGB_to_XYZ(np.clip(rgb[mask], 0.0, None) * exposure,
                                 apply_cctf_decoding=False)
        return colour.XYZ_to_Lab(xyz)

    return float(np.mean(colour.delta_E(lab(test), lab(reference), method="CIE 2000")))


def relative_squared_errors(test, reference) -> np.ndarray:
    """Per pixel, (a - b)^2 / (b^2 + eps) averaged over the channels: relMSE's map."""
    test, reference = np.asarray(test, np.float64), np.asarray(reference, np.float64)
    per_element = (test - reference) ** 2 / (reference ** 2 + RELMSE_EPSILON)
    return per_element.reshape(*test.shape[:2], -1).mean(-1)


def relmse(test, reference, mask=None) -> float:
    test, reference, mask = _check(test, reference, mask)
    return _masked_mean(relative_squared_errors(test, reference), mask)


def position_error(test, reference, mask=None) -> float:
    """Mean Euclidean distance (m) between (H, W, 3) position buffers."""
    test, reference, mask = _check(test, reference, mask)
    return _masked_mean(np.linalg.norm(test - reference, axis=-1), mask)


def normal_error(test, reference, mask=None) -> float:
    """Mean angle (degrees) between (H, W, 3) normal buffers (normalised here)."""
    test, reference, mask = _check(test, reference, mask)
    return _masked_mean(normal_angles(test, reference), mask)


def normal_angles(test, reference) -> np.ndarray:
    """Per pixel, the angle (degrees) between (H, W, 3) normals (normalised here): the map
    whose masked mean is the normal error."""

    def unit(n):
        n = np.asarray(n, np.float64)
        length = np.linalg.norm(n, axis=-1, keepdims=True)
        return n / np.where(length > 0.0, length, 1.0)

    a, b = unit(test), unit(reference)
    # atan2(|a x b|, a . b) is accurate for small angles, and exactly 0 for equal normals
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1),
                                 np.sum(a * b, axis=-1)))


def false_shadow(test, reference, mask=None) -> float:
    """Of the pixels the reference sees lit, the fraction the test shows shadowed (acne)."""
    test, reference, mask = _check(test, reference, mask)
    lit = mask & (reference > SHADOW_LIT_LEVEL)
    return _masked_mean(test <= SHADOW_LIT_LEVEL, lit) if lit.any() else 0.0


def false_light(test, reference, mask=None) -> float:
    """Of the pixels the reference sees shadowed, the fraction the test shows lit."""
    test, reference, mask = _check(test, reference, mask)
    dark = mask & (reference <= SHADOW_LIT_LEVEL)
    return _masked_mean(test > SHADOW_LIT_LEVEL, dark) if dark.any() else 0.0

