"""The ``seed`` and ``best`` presets: one table, every entry a shipped variant, explicit
``--variant`` names win over the preset."""

import pytest

from realtime.errors import VariantError
from realtime.presets import PRESETS, resolve_preset
from realtime.variants import EFFECTS, effect_variants
from scene.files import read_json
from waterbench.cli import main


def test_every_preset_names_a_shipped_variant_of_every_effect():
    known = effect_variants()
    for name, table in PRESETS.items():
        assert set(table) == set(EFFECTS), name
        for effect, variant in table.items():
            assert variant in known[effect], (name, effect, variant)
    assert set(PRESETS["seed"].values()) == {"seed"}
    assert resolve_preset(None) == PRESETS["seed"]


def test_explicit_variants_win_over_the_preset():
    chosen = resolve_preset("best", {"fresnel": "schlick"})
    assert chosen["fresnel"] == "schlick"
    assert {e: v for e, v in chosen.items() if e != "fresnel"} == {
        e: v for e, v in PRESETS["best"].items() if e != "fresnel"}


def test_unknown_presets_and_variants_are_refused():
    with pytest.raises(VariantError, match="unknown preset 'fastest'"):
        resolve_preset("fastest")
    with pytest.raises(VariantError, match="unknown variant"):
        resolve_preset("best", {"fresnel": "bogus"})


@pytest.mark.gl
def test_render_with_a_preset_records_it(gl, tmp_path, capsys):
    out = tmp_path / "render"
    assert main(["render", "realtime", "--scene", "pool", "--out", str(out), "--size", "32x24",
                 "--preset", "best", "--variant", "shadows=pcf", "--warm-frames", "1"]) == 0
    meta = read_json(out / "meta.json")
    assert meta["preset"] == "best"
    assert meta["variants"] == {**PRESETS["best"], "shadows": "pcf"}
    assert main(["render", "realtime", "--scene", "pool", "--out", str(tmp_path / "x"),
                 "--preset", "fastest"]) == 2
    assert "unknown preset" in capsys.readouterr().err
