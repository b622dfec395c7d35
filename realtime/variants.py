"""The effects and their variants: one GLSL file per variant, found by listing a folder.

Each effect's variant is a file ``realtime/shaders/variants/<effect>/<variant>.glsl`` that
defines the effect's function (for example ``float reflectance(vec3 view, vec3 normal, float
eta)`` for ``fresnel``); ``seed`` is the 2014 report's technique. Adding a variant is adding a
file. ``resolve_variants`` fills in ``seed`` for every effect not named.

Example::

    effect_variants()["fresnel"]        # ["seed", "exact", "schlick"]
    resolve_variants({"shadows": "pcf"})  # every effect -> variant
"""

from __future__ import annotations

from realtime.errors import VariantError
from realtime.glsl import SHADER_DIR

EFFECTS = ("geometry", "reflection", "refraction", "fresnel", "absorption", "caustics",
           "shadows", "trapping", "composite")
SEED = "seed"


def effect_variants() -> dict[str, list[str]]:
    """Effect name -> its variant names, ``seed`` first."""
    result = {}
    for effect in EFFECTS:
        names = sorted(p.stem for p in (SHADER_DIR / "variants" / effect).glob("*.glsl"))
        result[effect] = [SEED] + [n for n in names if n != SEED]
    return result


def resolve_variants(variants: dict[str, str] | None) -> dict[str, str]:
    """Every effect -> its variant; raises ``VariantError`` for an unknown name."""
    known = effect_variants()
    chosen = {effect: SEED for effect in EFFECTS}
    for effect, name in (variants or {}).items():
        if effect not in known:
            raise VariantError(f"unknown effect {effect!r}; effects are {', '.join(EFFECTS)}")
        if name not in known[effect]:
            raise VariantError(f"unknown variant {name!r} of {effect}; "
                               f"variants are {', '.join(known[effect])}")
        chosen[effect] = name
    return chosen
