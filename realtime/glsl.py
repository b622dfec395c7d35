"""GLSL sources: a tiny ``#include`` preprocessor and a per-context program cache.

Shaders live in ``realtime/shaders``. Two directives are expanded, each file at most once per
program (later includes of the same file are dropped):

- ``#include "lib/waves.glsl"``: a file relative to ``realtime/shaders``;
- ``#include <variant:fresnel>``: the selected variant of an effect,
  ``realtime/shaders/variants/fresnel/<name>.glsl``.

Example::

    source = preprocess("final_water.frag.glsl", {"fresnel": "schlick"})
    program = get_program(ctx, {"vertex_shader": "water_grid.vert.glsl",
                                "fragment_shader": "final_water.frag.glsl"}, variants)
"""

from __future__ import annotations

import re
from pathlib import Path

SHADER_DIR = Path(__file__).resolve().parent / "shaders"
_DIRECTIVE = re.compile(r'^[ \t]*#include[ \t]+(?:"([^"]+)"|<variant:(\w+)>)[ \t]*$', re.M)
_programs: dict = {}


def preprocess(name: str, variants: dict[str, str]) -> str:
    """The source of the shader file ``name`` with every include expanded."""
    return expand_source((SHADER_DIR / name).read_text(), variants)


def expand_source(text: str, variants: dict[str, str]) -> str:
    """GLSL source text with every include expanded (each file at most once)."""
    seen: set[Path] = set()

    def replace(match: re.Match) -> str:
        if match.group(1):
            path = SHADER_DIR / match.group(1)
        else:
            effect = match.group(2)
            path = SHADER_DIR / "variants" / effect / f"{variants[effect]}.glsl"
        if path in seen:
            return ""
        seen.add(path)
        return _DIRECTIVE.sub(replace, path.read_text())

    return _DIRECTIVE.sub(replace, text)


def get_program(ctx, stages: dict[str, str], variants: dict[str, str], varyings=()):
    """A compiled program (cached per context, stage files, variants and varyings)."""
    key = (id(ctx), tuple(sorted(stages.items())), tuple(sorted(variants.items())),
           tuple(varyings))
    if key not in _programs:
        sources = {stage: preprocess(name, variants) for stage, name in stages.items()}
        if varyings:
            sources["varyings"] = list(varyings)
        _programs[key] = ctx.program(**sources)
    return _programs[key]
