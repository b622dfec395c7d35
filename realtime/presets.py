"""Named variant sets: ``seed`` (the 2014 report's techniques) and ``best``.

``PRESETS`` is the one table. A variant of an effect enters ``best`` when, on the default
study's four scenes (128x128, preview reference), its own effect's primary metric is better
than the seed's beyond the noise floor on at least one scene and worse beyond it on none, and
the composite FLIP of that variant alone is not worse than the seed's beyond the noise floor on
any scene; of two such variants the better on the primary metric wins. ``best`` has about
twice the seed's frame time at 512x512 already (the interleaved line of ``waterbench bench
realtime --sizes 512 --preset best``), so a variant whose cost would take it well past that
(``--variant EFFECT=NAME`` times best with it) stays out, whatever its scores. A composite variant,
whose quantity is the final image itself, is judged the same way on the final image with every
other effect at ``best``. The scores behind each choice come from the default study
(``waterbench study run default --out results/default``) and are tabled in the README
("Presets"); its error budget (``figures/budget.md``) shows what each choice buys the
composite, and where the seed's errors cancel.

Example::

    resolve_preset("best", {"shadows": "pcf"})   # every effect -> variant, explicit names win
"""

from __future__ import annotations

from realtime.errors import VariantError
from realtime.variants import EFFECTS, SEED, resolve_variants
from scene.files import write_json

PRESETS: dict[str, dict[str, str]] = {
    "seed": {effect: SEED for effect in EFFECTS},
    "best": {
        # normal_map (a flat quad): worse position and normal errors; the displaced grid stays
        "geometry": SEED,
        # the planar texture, and the water where the mirror ray meets it again: better on
        # the ocean and the pond, worse on none. raymarch helps the pond but is worse on the
        # pool; raymarch_fallback (planar_reentry with the screen-space march) is better
        # still on the pool, but its march costs more frame time than best has (README,
        # "Presets")
        "reflection": "planar_reentry",
        "refraction": "raymarch",
        "fresnel": "exact",
        # along the refracted ray, not the straight view ray (beer_lambert)
        "absorption": "beer_lambert_refracted",
        "caustics": "area_ratio",
        # receiver-plane bias
        "shadows": "pcf",
        # the pool's cavity as a radiosity enclosure under the still surface
        "trapping": "enclosure",
        # 1/eta^2 on what crosses the surface; judged with every other effect at best, since
        # alone, beside the seed's too-high R, it makes the flat scene worse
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


    meta = {**meta, "preset": name}
    write_json(Path(out_dir) / "meta.json", meta)
    return meta
