"""The optical effects the study compares (``EFFECTS``), and how each is compared.

Each ``Effect`` names the buffer it reads from both render directories (same file name on
both sides, see the render-directory contract), the mask that restricts it to where the effect
exists, and the metrics that apply. A comparison uses the pixels where *both* renderers' masks
are set (the real-time surface may cover slightly different pixels than the exact one).

Example::

    >>> from experiments.measure.effects import EFFECTS, compare_dirs
    >>> scores = compare_dirs(EFFECTS["fresnel"], "renders/rt", "renders/ref0")
    >>> sorted(scores)
    ['mae', 'rmse', 'ssim']
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from experiments.measure import metrics as m
from experiments.measure.render_dirs import read_buffer
from scene.errors import UserError


class MissingBufferError(UserError):
    """A render directory without a buffer an effect compares."""


IMAGE_METRICS = ("ssim", "psnr", "flip", "flip_hdr", "ciede2000", "relmse")
SCALAR_METRICS = ("mae", "rmse", "ssim")


@dataclass(frozen=True)
class Effect:
    name: str
    kind: str  # "geometry", "image" or "scalar"
    buffer: str  # file stem in both render directories
    mask: str | None  # file stem of the mask, None: every pixel
    metrics: tuple[str, ...]
    value_range: float = 1.0  # scalar maps: SSIM clamps to [0, value_range]
    metric_buffers: dict[str, str] = field(default_factory=dict)  # per-metric buffer override
    realtime_quantity: str = ""
    reference_quantity: str = ""

    def buffer_for(self, metric: str) -> str:
        return self.metric_buffers.get(metric, self.buffer)

    @property
    def primary_metric(self) -> str:
        return self.metrics[0]


EFFECTS = {e.name: e for e in (
    Effect("geometry", "geometry", "position", "water_mask", ("position_error", "normal_error"),
           metric_buffers={"position_error": "position", "normal_error": "normal"},
           realtime_quantity="water surface point (m) and normal behind the pixel: displaced "
                             "grid or tessellation, or the flat normal-mapped quad",
           reference_quantity="exact surface point (m) and analytic normal"),
    Effect("reflection", "image", "reflection", "water_mask", IMAGE_METRICS,
           realtime_quantity="radiance arriving along the reflected ray: the planar "
                             "reflection texture at the du/dv-perturbed lookup",
           reference_quantity="radiance arriving along the exact mirror ray (sun disk "
                              "included)"),
    Effect("refraction", "image", "refraction", "water_mask", IMAGE_METRICS,
           realtime_quantity="radiance arriving along the refracted ray, before absorption: "
                             "the refraction texture at the perturbed lookup",
           reference_quantity="radiance arriving along the exact Snell ray, before "
                              "absorption"),
    Effect("fresnel", "scalar", "fresnel", "water_mask", SCALAR_METRICS,
           realtime_quantity="reflectance R the composite applies (seed: 1 - dot(view, "
                             "normal))",
           reference_quantity="exact unpolarized Fresnel reflectance"),
    Effect("absorption", "scalar", "absorption", "water_mask", SCALAR_METRICS,
           realtime_quantity="transmittance the composite applies (murk: 1 - d from the two "
                             "depth buffers; Beer-Lambert: exp(-sigma_a l))",
           reference_quantity="exp(-sigma_a l) along the refracted path"),
    Effect("caustics", "scalar", "caustics", "caustic_mask", SCALAR_METRICS, value_range=4.0,
           realtime_quantity="E / E_sun the diffuse shading applies: caustic factor x "
                             "max(n.s, 0) x sun visibility",
           reference_quantity="light-traced E / E_sun of direct sun on the receiver"),
    Effect("shadows", "scalar", "shadows", "solid_mask",
           SCALAR_METRICS + ("false_shadow", "false_light"),
           realtime_quantity="sun visibility from the shadow map (0 on faces turned away)",
           reference_quantity="fraction of the sun's disk visible (shadow rays; 0 on faces "
                              "turned away)"),
    # FLIP first: the trapped light changes how bright the receivers seen through the water
    # are, not the image's structure, which the refraction variant's lookup sets (SSIM)
    Effect("trapping", "image", "refraction", "water_mask",
           ("flip",) + tuple(m for m in IMAGE_METRICS if m != "flip"),
           realtime_quantity="radiance arriving along the refracted ray, before absorption, "
                             "with the light the surface sends back down onto the receivers "
                             "under it (seed: none; the sky's ambient term as in the air)",
           reference_quantity="radiance arriving along the exact Snell ray, before "
                              "absorption (every bounce under the surface)"),
    Effect("composite", "image", "final", None, IMAGE_METRICS,
           realtime_quantity="radiance reaching the camera: the final image",
           reference_quantity="radiance reaching the camera: the full hybrid"),
)}

_SCALAR_FUNCTIONS = {"mae": m.mae, "rmse": m.rmse, "false_shadow": m.false_shadow,
                     "false_light": m.false_light}
_IMAGE_FUNCTIONS = {"psnr": m.psnr, "flip": m.flip, "flip_hdr": m.flip_hdr,
                    "ciede2000": m.ciede2000, "relmse": m.relmse, "ssim": m.ssim_image}
_GEOMETRY_FUNCTIONS = {"position_error": m.position_error, "normal_error": m.normal_error}


def compare(effect: Effect, test: dict[str, np.ndarray], reference: dict[str, np.ndarray],
            metric_names=None) -> dict[str, float]:
    """Scores of ``metric_names`` (default: all of the effect's) on in-memory buffers.

    ``test`` and ``reference`` map buffer stems (``"fresnel"``, ``"water_mask"``, ...) to
    arrays; only the ones the effect reads are needed.
    """
    names = tuple(metric_names) if metric_names is not None else effect.metrics
    unknown = [n for n in names if n not in effect.metrics]
    if unknown:
        raise ValueError(f"effect {effect.name} has no metric {', '.join(unknown)}")
    mask = effect_mask(effect, test, [reference])
    scores = {}
    for name in names:
        a = test[effect.buffer_for(name)]
        b = reference[effect.buffer_for(name)]
        if effect.kind == "geometry":
            scores[name] = _GEOMETRY_FUNCTIONS[name](a, b, mask)
        elif effect.kind == "image":
            scores[name] = _IMAGE_FUNCTIONS[name](as_rgb(a), as_rgb(b), mask)
        elif name == "ssim":
            scores[name] = m.ssim_scalar(a, b, mask, effect.value_range)
        else:
            scores[name] = _SCALAR_FUNCTIONS[name](a, b, mask)
    return scores


def effect_mask(effect: Effect, test: dict[str, np.ndarray],
                references: list[dict[str, np.ndarray]]) -> np.ndarray | None:
    """Where ``effect`` is compared: the pixels where the test's mask and every reference's
    are set; ``None`` (every pixel) for an effect without a mask."""
    if effect.mask is None:
        return None
    mask = np.asarray(test[effect.mask]) > 0.5
    for reference in references:
        mask = mask & (np.asarray(reference[effect.mask]) > 0.5)
    return mask[..., 0] if mask.ndim == 3 else mask


def buffers_needed(effect: Effect, metric_names=None) -> set[str]:
    names = tuple(metric_names) if metric_names is not None else effect.metrics
    stems = {effect.buffer_for(n) for n in names}
    if effect.mask is not None:
        stems.add(effect.mask)
    return stems


def load_buffers(render_dir, stems) -> dict[str, np.ndarray]:
    """Read the named EXR buffers of one render directory."""
    render_dir = Path(render_dir)
    missing = sorted(s for s in stems if not (render_dir / f"{s}.exr").is_file())
    if missing:
        raise MissingBufferError(f"{render_dir}: no {', '.join(m + '.exr' for m in missing)} "
                                 "(required by the render-directory contract)")
    return {stem: read_buffer(render_dir / f"{stem}.exr") for stem in stems}


def compare_dirs(effect: Effect, test_dir, reference_dir, metric_names=None) -> dict[str, float]:
    """Scores of one effect between two render directories."""
    stems = buffers_needed(effect, metric_names)
    return compare(effect, load_buffers(test_dir, stems), load_buffers(reference_dir, stems),
                   metric_names)


def as_rgb(image) -> np.ndarray:
    """An (H, W, 3) image of an (H, W) or (H, W, 3) buffer (a grey map repeated)."""
    image = np.asarray(image)
    if image.ndim == 2:
        return np.repeat(image[..., None], 3, axis=-1)
    return image
