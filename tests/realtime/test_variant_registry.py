"""The variant registry (realtime/variants.py): every shipped variant file parses, declares
exactly the needs its GLSL reads and, for absorption and composite, a numpy twin; the passes
that make a need run for exactly the variants that declare it; a malformed declaration fails
with its file and line named."""

import numpy as np
import pytest

from realtime.errors import VariantError
from realtime.variants import (
    EFFECTS,
    NEEDS,
    SEED,
    TWIN_EFFECTS,
    effect_variants,
    needs_read,
    pipeline_needs,
    read_variant,
    resolve_variants,
    variant,
    variant_needs,
    variant_registry,
)
from scene.errors import UserError

SHIPPED = [(effect, name) for effect, names in effect_variants().items() for name in names]


def test_the_registry_holds_every_variant_file_seed_first():
    registry = variant_registry()
    assert tuple(registry) == EFFECTS
    for effect, names in effect_variants().items():
        assert list(registry[effect]) == names and names[0] == SEED
        for name, declared in registry[effect].items():
            assert (declared.effect, declared.name) == (effect, name)
            assert declared.path.name == f"{name}.glsl" and declared.path.parent.name == effect


@pytest.mark.parametrize(("effect", "name"), SHIPPED)
def test_a_variant_declares_exactly_the_needs_its_glsl_reads(effect, name):
    declared = variant(effect, name)
    read = needs_read(declared.path)
    undeclared = sorted(read - set(declared.needs))
    assert not undeclared, (f"{declared.path} reads {', '.join(undeclared)} without declaring it: "
                            f"add '//! needs: {', '.join(sorted(read))}' as its first line")
    unread = sorted(set(declared.needs) - read)
    assert not unread, f"{declared.path} declares needs its code never reads: {unread}"


@pytest.mark.parametrize(("effect", "name"), [(e, n) for e, n in SHIPPED if e in TWIN_EFFECTS])
def test_absorption_and_composite_variants_name_their_numpy_twin(effect, name):
    declared = variant(effect, name)
    assert declared.twin, (f"{declared.path} declares no numpy twin: add '//! twin: <name>' "
                           "(a twin of experiments/measure/composite_twin.py)")


def test_a_variant_that_reads_a_need_without_declaring_it_is_found(tmp_path):
    shipped = variant("caustics", "area_ratio")
    copy = tmp_path / "area_ratio.glsl"
    copy.write_text(shipped.path.read_text().replace("//! needs: photon_map\n", ""))
    assert read_variant("caustics", copy).needs == ()
    assert needs_read(copy) == {"photon_map"}


def test_needs_are_read_through_includes_and_not_from_comments(tmp_path):
    path = tmp_path / "probe.glsl"
    path.write_text('#include "lib/photon_map.glsl"\nvec3 f() { return vec3(0.0); }\n')
    assert needs_read(path) == {"photon_map"}
    path.write_text("uniform sampler2D trapped_light;\n")
    assert needs_read(path) == {"trapped_light"}
    path.write_text("// trapped_light\n/* caustic_map\n photon_depth */\nfloat g();\n")
    assert needs_read(path) == set()


def test_the_needs_of_a_variant_set_are_its_variants_needs():
    assert variant_needs(None) == {"caustic_map"}
    assert variant_needs({"caustics": "area_ratio", "trapping": "enclosure"}) == {
        "photon_map", "trapped_light"}
    assert pipeline_needs({"caustics": "area_ratio"}, "photon_map")
    assert not pipeline_needs({"caustics": "area_ratio"}, "caustic_map")
    with pytest.raises(KeyError, match="unknown need 'photon_mop'"):
        pipeline_needs(None, "photon_mop")


@pytest.mark.parametrize(("effect", "name"), SHIPPED)
def test_a_needs_pass_runs_exactly_for_the_variants_that_declare_it(effect, name):
    from realtime.pipeline import PASSES

    chosen = resolve_variants({effect: name})
    passes = {cls.name: cls for cls in PASSES}
    for need, spec in NEEDS.items():
        made_by = passes[spec.made_by]
        if "used" in vars(made_by):  # a pass of its own, not in every pipeline
            assert made_by.used(chosen) == (need in variant_needs(chosen)), need
    optional = {cls.name for cls in PASSES if "used" in vars(cls)}
    assert optional <= {spec.made_by for spec in NEEDS.values()}


@pytest.mark.gl
def test_the_caustic_map_is_drawn_only_for_variants_that_need_it(gl):
    from realtime.pipeline import Pipeline, read_texture
    from scene.loading import load_scene

    scene = load_scene("pool")
    drawn = {}
    for name in ("seed", "area_ratio"):
        pipeline = Pipeline(gl, scene, (24, 24), resolve_variants({"caustics": name}), "grid")
        pipeline.render()
        drawn[name] = bool(np.any(read_texture(pipeline.frame.textures["caustic_map"])))
        pipeline.release()
    assert drawn == {"seed": True, "area_ratio": False}


@pytest.mark.parametrize(("effect", "text", "line", "message"), [
    ("caustics", "//! needs: photon_mop\n", 1, "unknown need 'photon_mop'"),
    ("caustics", "//! need: photon_map\n", 1, "unknown declaration 'need'"),
    ("caustics", "//! needs photon_map\n", 1, "expected '//! key: value'"),
    ("caustics", "//! needs:\n", 1, "expected need names separated by commas"),
    ("caustics", "//! needs: photon_map trapped_light\n", 1, "separated by commas"),
    ("caustics", "//! needs: photon_map, photon_map\n", 1, "named twice"),
    ("caustics", "//! needs: photon_map\n//! needs: caustic_map\n", 2, "declared twice"),
    ("caustics", "// prose first\n//! needs: photon_map\n", 2, "must come before"),
    ("fresnel", "//! twin: mix\n", 1, "only absorption and composite variants"),
    ("absorption", "//! twin: murk_multiply, mix\n", 1, "expected one twin name"),
])
def test_a_malformed_declaration_names_file_and_line(tmp_path, effect, text, line, message):
    path = tmp_path / "broken.glsl"
    path.write_text(text + "float f() { return 0.0; }\n")
    with pytest.raises(VariantError, match=message) as caught:
        read_variant(effect, path)
    assert str(caught.value).startswith(f"{path}:{line}: ")
    assert isinstance(caught.value, UserError) and "\n" not in str(caught.value)


def test_declarations_parse_into_the_variant(tmp_path):
    path = tmp_path / "both.glsl"
    path.write_text("//! needs: trapped_light, photon_map\n//! twin: murk_multiply\n"
                    "// prose: not a declaration\nvec3 f() { return vec3(0.0); }\n")
    declared = read_variant("absorption", path)
    assert (declared.effect, declared.name, declared.path) == ("absorption", "both", path)
    assert declared.needs == ("trapped_light", "photon_map")
    assert declared.twin == "murk_multiply"


def test_an_unknown_variant_is_a_variant_error():
    with pytest.raises(VariantError, match="unknown variant 'sparkly' of fresnel"):
        variant("fresnel", "sparkly")
