"""GLSL sources: a tiny ``#include`` preprocessor and a per-context program cache.

Shaders live in ``realtime/shaders``. Two directives are expanded, each file at most once per
program (later includes of the same file are dropped):

- ``#include "lib/waves.glsl"``: a file relative to ``realtime/shaders``;
- ``#include <variant:fresnel>``: the selected variant of an effect,
  ``realtime/shaders/variants/fresnel/<name>.glsl``.

A program can also be built for constants that one scene fixes (``constants``, for example
``{"WAVE_COUNT": 3}``): each becomes a ``#define`` after the ``#version`` line, and a shader
tests it with ``#ifdef`` (lib/waves.glsl says why it wants one).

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


def preprocess(name: str, variants: dict[str, str], constants: dict | None = None) -> str:
    """The source of the shader file ``name`` with every include expanded, and a ``#define``
    for each of ``constants`` after its ``#version`` line."""
    return with_constants(expand_source((SHADER_DIR / name).read_text(), variants),
                          constants or {})


def with_constants(text: str, constants: dict) -> str:
    """``text`` with ``#define NAME value`` after its ``#version`` line for each constant whose
    name it holds (a program that reads none is the same program for every value)."""
    constants = {name: value for name, value in constants.items()
                 if re.search(rf"\b{name}\b", text)}
    if not constants:
        return text
    version, _, rest = text.partition("\n")
    if not version.startswith("#version"):
        raise ValueError("a shader built with constants must open with its #version line")
    defines = "".join(f"#define {name} {value}\n" for name, value in sorted(constants.items()))
    return f"{version}\n{defines}{rest}"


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


def get_program(ctx, stages: dict[str, str], variants: dict[str, str], varyings=(),
                constants: dict | None = None):
    """A compiled program (cached per context, its stages' expanded sources and varyings: the
    same source is compiled once, whatever the variants or constants that made it)."""
    sources = {stage: preprocess(name, variants, constants or {})
               for stage, name in stages.items()}
    key = (id(ctx), tuple(sorted(sources.items())), tuple(varyings))
    if key not in _programs:
        if varyings:
            sources["varyings"] = list(varyings)
        _programs[key] = ctx.program(**sources)
    return _programs[key]
