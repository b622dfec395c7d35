"""Named variant sets: ``seed`` (the 2014 report's techniques) and ``best``.

``PRESETS`` is the one table. A variant of an effect enters ``best`` when, on the default
study's four scenes (128x128, preview reference), its own effect's primary metric is better
than the seed's beyond the noise floor on at least one scene and worse beyond it on none, and
the composite FLIP of that variant alone is not worse than the seed's beyond the noise floor on
any scene; of two such variants the better on the primary metric wins. A composite variant,
whose quantity is the final image itself, is judged the same way on the final image with every
other effect at ``best``. The comments give the numbers (seed -> variant, per scene: flat,
ocean, pond, pool)::

    waterbench study run default --out results/default

The error budget (``figures/budget.md``) then shows what each choice buys the composite, and
where the seed's errors had cancelled.

Example::

    resolve_preset("best", {"shadows": "pcf"})   # every effect -> variant, explicit names win
"""

from __future__ import annotations

from realtime.errors import VariantError
from realtime.variants import EFFECTS, SEED, resolve_variants

PRESETS: dict[str, dict[str, str]] = {
    "seed": {effect: SEED for effect in EFFECTS},
    "best": {
        # normal_map: position error 0 -> 0.0369 m (pool), 0.0211 -> 1.00 m (ocean), normal
        # error 0.056 -> 1.35 deg (pool): worse. The displaced grid stays.
        "geometry": SEED,
        # raymarch: reflection SSIM 0.9992 -> 0.9992, 0.779 -> 0.781, 0.531 -> 0.581, but
        # 0.948 -> 0.942 on the pool (floor 0.995): worse there. The planar texture stays.
        "reflection": SEED,
        # raymarch: refraction SSIM 0.251 -> 0.560, 0.268 -> 0.261 (floor 0.651), 0.218 ->
        # 0.321, 0.255 -> 0.512; composite FLIP 0.105 -> 0.079, 0.325 -> 0.325, 0.369 ->
        # 0.369, 0.165 -> 0.166. snell: SSIM 0.508, 0.260, 0.289, 0.473, relMSE worse than the
        # seed's on ocean, pond and pool (its locally flat bottom fails at grazing views).
        # water_depth: SSIM 0.251, 0.215, 0.233, 0.245.
        "refraction": "raymarch",
        # exact: MAE 0.426 -> 2e-8, 0.486 -> 0.0103, 0.397 -> 0.0012, 0.435 -> 0.0003, floor 0
        # (schlick 0.0071, 0.0185, 0.0096, 0.0093). Composite FLIP 0.105 -> 0.123 (floor 0.025)
        # on flat, where the seed's too-high R hid the missing 1/eta^2; 0.325 -> 0.145 ocean.
        "fresnel": "exact",
        # beer_lambert_refracted: MAE 0.281 -> 0, 0.232 -> 0.0154, 0.346 -> 0.0041, 0.058 ->
        # 0.0017, floor 0 (beer_lambert, the straight view ray: 0, 0.165, 0.116, 0.046;
        # linear_depth 0.285, 0.232, 0.326, 0.058); composite FLIP 0.105 -> 0.119 (floor
        # 0.025), 0.325 -> 0.325, 0.369 -> 0.366, 0.165 -> 0.157.
        "absorption": "beer_lambert_refracted",
        # area_ratio: MAE 0.044 -> 0.020 (floor 0.027), 0.039 -> 0.018 (0.018), 0.193 ->
        # 0.046 (0.014), 0.200 -> 0.057 (0.028); composite FLIP 0.105 -> 0.106, 0.325 ->
        # 0.325, 0.369 -> 0.369, 0.165 -> 0.172 (floor 0.027).
        "caustics": "area_ratio",
        # pcf (receiver-plane bias): MAE 0.0062 -> 0.0004 (floor 0.0002), 0.0061 -> 0.0061,
        # 0.00034 -> 0.00038 (floor 0.00024), 0.0041 -> 0.00085 (floor 0.00027).
        "shadows": "pcf",
        # enclosure (the pool's cavity as a radiosity enclosure): FLIP of the refraction
        # buffer 0.279 -> 0.213 (floor 0.036), 0.477 -> 0.354 (0.080), 0.384 -> 0.388 (0.044),
        # 0.435 -> 0.353 (0.051); composite FLIP 0.105 -> 0.104, 0.325 -> 0.325, 0.369 ->
        # 0.367, 0.165 -> 0.157.
        "trapping": "enclosure",
        # physical (1/eta^2 on what crosses the surface), the other effects at best: composite
        # FLIP 0.201 -> 0.040, 0.088 -> 0.049, 0.216 -> 0.075, 0.199 -> 0.081 (floors 0.025,
        # 0.014, 0.020, 0.027). Alone, with the seed's too-high R, flat gets worse: 0.105 ->
        # 0.173.
        "composite": "physical",
    },
}


def preset_names() -> tuple[str, ...]:
    return tuple(PRESETS)


def resolve_preset(name: str | None, overrides: dict[str, str] | None = None) -> dict[str, str]:
    """Every effect -> its variant: the preset's (``seed`` when ``name`` is None), then each
    explicit ``overrides`` entry on top. Unknown presets, effects or variants raise
    ``VariantError``."""
    if name is not None and name not in PRESETS:
        raise VariantError(f"unknown preset {name!r}; presets are {', '.join(PRESETS)}")
    chosen = dict(PRESETS[name or SEED])
    chosen.update(overrides or {})
    return resolve_variants(chosen)


def record_preset(out_dir, meta: dict, name: str) -> dict:
    """Add the preset's name to a written render directory's ``meta.json``; returns the meta."""
    from pathlib import Path

    from scene.images import write_json

    meta = {**meta, "preset": name}
    write_json(Path(out_dir) / "meta.json", meta)
    return meta
