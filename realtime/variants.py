"""The effects, their variants and what each variant needs: one GLSL file per variant, which
declares its needs in its first lines.

Each variant is a file ``realtime/shaders/variants/<effect>/<name>.glsl`` that defines the
effect's function (for example ``float reflectance(vec3 view, vec3 normal, float eta)`` for
``fresnel``); ``seed`` is the 2014 report's technique. The file opens with its declarations,
one ``//! key: value`` line each, before anything else (none when it needs nothing)::

    //! needs: photon_map          what it reads that only some pipelines make (``NEEDS``)
    //! twin: murk_multiply        absorption and composite: the numpy twin's name

``needs`` lists entries of ``NEEDS``, comma-separated: the pipeline runs (or draws) a need's
pass only when a chosen variant declares it. No variant writes a buffer of its own: the
textures only some pipelines hold are those a need's pass writes (``photon_depth`` and
``photon_irradiance``, ``trapped_light``). ``twin`` names the formula of
``experiments/measure/composite_twin.py`` that recomputes the variant's shader function in
numpy (``TWIN_EFFECTS`` take one). An unknown key or need, a repeated key, a twin on another
effect or a declaration after the first lines raises ``VariantError`` naming the file and line.

Adding a variant takes one file:

- its GLSL, with ``//! needs:`` naming every need whose uniforms it reads (``needs_read`` finds
  them in the text; the registry tests fail for one read and not declared, or declared and not
  read);
- for an absorption or composite variant, ``//! twin:`` naming an existing twin (a new formula
  is a new function in composite_twin's table, which its test holds to the shader);
- then ``--variant effect=name``, the viewer's keys and every study with ``variants = "all"``
  (the paper study) pick it up; a study that lists names (the default study) lists it too, and
  the tests fail for a shipped variant that no shipped study measures.

``resolve_variants`` fills in ``seed`` for every effect not named.

Example::

    effect_variants()["fresnel"]                 # ["seed", "exact", "schlick"]
    resolve_variants({"shadows": "pcf"})         # every effect -> variant
    variant("caustics", "area_ratio").needs      # ("photon_map",)
    pipeline_needs({"caustics": "area_ratio"}, "photon_map")   # True
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from realtime.errors import VariantError
from realtime.glsl import SHADER_DIR, expand_source

EFFECTS = ("geometry", "reflection", "refraction", "fresnel", "absorption", "caustics",
           "shadows", "trapping", "composite")
SEED = "seed"
VARIANTS_DIR = SHADER_DIR / "variants"


@dataclass(frozen=True)
class Need:
    """Something a variant's shader reads that only the pipelines of variants declaring it
    make: the pass that makes it and the GLSL names (uniforms) through which it is read."""

    made_by: str  # the pass's name (realtime.passes)
    glsl_names: tuple[str, ...]
    about: str


NEEDS = {
    "caustic_map": Need("caustic_map", ("caustic_map",),
                        "the caustic map drawn: the refracted sun direction behind each texel "
                        "of the sun's view of the water (otherwise the pass leaves it undrawn)"),
    "photon_map": Need("photon_caustics",
                       ("photon_depth", "photon_irradiance", "photon_view_proj", "photon_dir",
                        "photon_depth_per_metre", "photon_texel_metres", "photon_texel_area",
                        "photon_map_texels"),
                       "the photon map: the receivers' depth and irradiance along still "
                       "water's refracted sun direction, and its projection"),
    "trapped_light": Need("trapped_light", ("trapped_light", "trapped_block", "trapped_heights"),
                          "the trapped-light atlas: the indirect irradiance of the pool's floor "
                          "and walls under the still surface"),
}
TWIN_EFFECTS = ("absorption", "composite")  # the final pass's terms composite_twin recomputes
DECLARATION_KEYS = ("needs", "twin")
_MARK = "//!"
_DECLARATION = re.compile(r"//!\s*(\w+)\s*:(.*)")
_NAME = re.compile(r"\w+")
_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)


@dataclass(frozen=True)
class Variant:
    """One variant file and what it declares."""

    effect: str
    name: str
    path: Path
    needs: tuple[str, ...] = ()  # keys of NEEDS, in the order declared
    twin: str | None = None  # composite_twin's formula (TWIN_EFFECTS only)


def effect_variants() -> dict[str, list[str]]:
    """Effect name -> its variant names, ``seed`` first, then by name."""
    result = {}
    for effect in EFFECTS:
        names = sorted(p.stem for p in (VARIANTS_DIR / effect).glob("*.glsl"))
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


def variant_path(effect: str, name: str) -> Path:
    return VARIANTS_DIR / effect / f"{name}.glsl"


def variant(effect: str, name: str) -> Variant:
    """The declaration of one variant; ``VariantError`` for an unknown or malformed one."""
    resolve_variants({effect: name})
    return read_variant(effect, variant_path(effect, name))


def variant_registry() -> dict[str, dict[str, Variant]]:
    """Effect -> variant name -> its declaration, every shipped variant (``seed`` first)."""
    return {effect: {name: variant(effect, name) for name in names}
            for effect, names in effect_variants().items()}


def variant_needs(variants: dict[str, str] | None) -> frozenset[str]:
    """The needs of a variant set (unnamed effects at ``seed``): every chosen variant's."""
    return frozenset(need for effect, name in resolve_variants(variants).items()
                     for need in read_variant(effect, variant_path(effect, name)).needs)


def pipeline_needs(variants: dict[str, str] | None, need: str) -> bool:
    """Whether a pipeline with these variants makes ``need`` (a key of ``NEEDS``)."""
    if need not in NEEDS:
        raise KeyError(f"unknown need {need!r}; needs are {', '.join(NEEDS)}")
    return need in variant_needs(variants)


def needs_read(path: Path) -> frozenset[str]:
    """The needs whose GLSL names a variant file's code reads (its ``#include "..."`` files
    expanded, comments left out): what its ``//! needs:`` must declare."""
    code = _COMMENT.sub(" ", expand_source(Path(path).read_text(), {}))
    identifiers = set(_NAME.findall(code))
    return frozenset(need for need, spec in NEEDS.items()
                     if identifiers.intersection(spec.glsl_names))


def read_variant(effect: str, path: Path) -> Variant:
    """Parse the declarations at the top of one variant file."""
    path = Path(path)
    declared: dict[str, str] = {}
    opening = True  # still in the file's first lines, where declarations go
    for number, line in enumerate(path.read_text().splitlines(), 1):
        stripped = line.strip()
        if not stripped.startswith(_MARK):
            opening = False
            continue
        where = f"{path}:{number}"
        if not opening:
            raise VariantError(f"{where}: a {_MARK} declaration must come before anything "
                               "else in the file")
        key, value = _declaration(effect, stripped, where)
        if key in declared:
            raise VariantError(f"{where}: {key} is declared twice")
        declared[key] = value
    needs = tuple(n.strip() for n in declared["needs"].split(",")) if "needs" in declared else ()
    return Variant(effect, path.stem, path, needs, declared.get("twin"))


def _declaration(effect: str, line: str, where: str) -> tuple[str, str]:
    """(key, value) of one declaration line, checked."""
    match = _DECLARATION.fullmatch(line)
    if match is None:
        raise VariantError(f"{where}: expected '{_MARK} key: value', got {line!r}")
    key, value = match.group(1), match.group(2).strip()
    if key not in DECLARATION_KEYS:
        raise VariantError(f"{where}: unknown declaration {key!r}; declarations are "
                           f"{', '.join(DECLARATION_KEYS)}")
    if key == "twin" and effect not in TWIN_EFFECTS:
        raise VariantError(f"{where}: only {' and '.join(TWIN_EFFECTS)} variants have a numpy "
                           f"twin, not {effect}")
    names = [n.strip() for n in value.split(",")]
    if not all(_NAME.fullmatch(n) for n in names) or key == "twin" and len(names) != 1:
        expected = "one twin name" if key == "twin" else "need names separated by commas"
        raise VariantError(f"{where}: expected {expected}, got {value!r}")
    if key == "needs":
        for name in names:
            if name not in NEEDS:
                raise VariantError(f"{where}: unknown need {name!r}; needs are "
                                   f"{', '.join(NEEDS)}")
        if len(set(names)) != len(names):
            raise VariantError(f"{where}: a need is named twice in {value!r}")
    return key, value
