"""The variant keys and the HUD's effect names come from the effect table
(``realtime.variants.EFFECTS``): every effect has a key and a short name, more effects than
digits get ``shift+`` and ``ctrl+`` keys, and pressing an effect's key cycles through all its
variants with the HUD drawn."""

from __future__ import annotations

import numpy as np
import pytest

from realtime.variants import EFFECTS, SEED, effect_variants
from tests.viewer.tiny_view import TINY_OVERRIDES, TINY_SIZE, end_session, tiny_session
from viewer import hud
from viewer.keys import (
    EFFECT_KEYS,
    KEYS,
    check_keys,
    compact_help_lines,
    help_lines,
    key_spans,
    variant_keys,
)
from viewer.window import key_codes, pressed_name
from waterbench.cli import main


def test_every_effect_of_the_table_has_a_key_and_a_hud_name():
    assert [key.argument for key in KEYS if key.action == "cycle_variant"] == list(EFFECTS)
    assert list(EFFECT_KEYS) == list(EFFECTS)
    assert check_keys(EFFECT_KEYS.values()) == list(EFFECT_KEYS.values())
    assert [EFFECT_KEYS[effect] for effect in EFFECTS[:9]] == list("123456789")
    helps = dict(line.split(None, 1) for line in help_lines())
    for effect, name in EFFECT_KEYS.items():
        assert helps[name] == f"next {effect} variant"
    variant_line = next(line for line in compact_help_lines() if "next variant of" in line)
    assert variant_line.split()[-len(EFFECTS):] == list(EFFECTS)
    assert list(hud.SHORT_EFFECT) == list(EFFECTS)
    assert len(set(hud.SHORT_EFFECT.values())) == len(EFFECTS)
    for effect, short in hud.SHORT_EFFECT.items():
        assert effect.startswith(short) and len(short) >= min(4, len(effect))


def test_effects_beyond_the_digits_get_modifier_keys_and_distinct_short_names():
    many = [f"effect{i:02d}" for i in range(30)]
    names = [key.name for key in variant_keys(many)]
    assert names[:10] == list("1234567890")
    assert names[10:12] == ["shift+1", "shift+2"] and names[19] == "shift+0"
    assert names[20] == "ctrl+1" and names[29] == "ctrl+0"
    assert len(set(names)) == len(names)
    assert key_spans(variant_keys(many[:13])) == "1-0, shift+1-shift+3"
    with pytest.raises(ValueError, match="no variant key for effect 31"):
        variant_keys([*many, "one more"])
    tenth = (*EFFECTS, "spray")
    assert variant_keys(tenth)[-1].name == "0"
    assert [k.name for k in variant_keys(tenth)[:-1]] == list(EFFECT_KEYS.values())
    assert hud.short_names(tenth)["spray"] == "spra"
    assert hud.short_names(("shadow", "shadows", "fog", "reflection", "refraction")) == {
        "shadow": "shadow", "shadows": "shadows", "fog": "fog", "reflection": "refl",
        "refraction": "refr"}


class FakeKeys:
    NUMBER_1, NUMBER_2, EQUAL = 101, 102, 61


class Modifiers:
    def __init__(self, shift=False, ctrl=False):
        self.shift, self.ctrl, self.alt = shift, ctrl, False


def test_a_window_key_with_a_modifier_is_the_modifier_key_where_the_map_has_one():
    codes = key_codes(FakeKeys, ["1", "shift+1", "ctrl+1", "2", "="])
    assert sorted(codes.values()) == sorted(["1", "shift+1", "ctrl+1", "2", "="])
    assert pressed_name(codes, 101, Modifiers()) == "1"
    assert pressed_name(codes, 101, Modifiers(shift=True)) == "shift+1"
    assert pressed_name(codes, 101, Modifiers(ctrl=True)) == "ctrl+1"
    assert pressed_name(codes, 101, Modifiers(shift=True, ctrl=True)) == "ctrl+1"
    assert pressed_name(codes, 102, Modifiers(shift=True)) == "2"
    assert pressed_name(codes, 61, Modifiers(shift=True)) == "="
    assert pressed_name(codes, 999, Modifiers()) is None


@pytest.mark.gl
def test_each_effect_key_cycles_through_all_its_variants_with_the_hud(tiny_live):
    variants = effect_variants()
    session = tiny_session(tiny_live)
    try:
        for effect in EFFECTS:
            seen = []
            for _ in variants[effect]:
                session.press(EFFECT_KEYS[effect])
                seen.append(session.live.variants[effect])
                frame = session.frame()  # HUD on: the variant line names the effect
                assert frame.shape == (*TINY_SIZE[::-1], 3)
                assert np.isfinite(frame).all()
                if seen[-1] != SEED and session.preset() is None:
                    assert f"{hud.SHORT_EFFECT[effect]}={seen[-1]}" in hud.variant_line(session)
            assert seen == variants[effect][1:] + [SEED]
            assert set(session.live.variants.values()) == {SEED}
    finally:
        end_session(session)


@pytest.mark.gl
def test_every_effect_key_on_the_command_line(tmp_path):
    sets = [arg for key, value in TINY_OVERRIDES.items() for arg in ("--set", f"{key}={value}")]
    frames = len(EFFECT_KEYS) + 1
    code = main(["view", "pool", "--headless", "--frames", str(frames), "--size", "48x32",
                 "--keys", ",".join(EFFECT_KEYS.values()), "--out", str(tmp_path), *sets])
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"frame_{i:04d}.png"
                                                          for i in range(frames)]
