"""Random key sequences through the headless viewer: a ``ViewerSession`` on a ``LiveView``,
played by ``viewer.headless.play`` as ``waterbench view --headless`` plays it.

The state machine starts from either preset and takes steps of three kinds: any key of the key
map (the reference key ``t`` with the stand-in renderer of ``fake_reference``, waited for as
the headless player waits), an effect's key pressed up to as many times as it has variants,
and frames with no key. After every step each frame drawn (HUD, help or comparison included)
is finite display RGB in [0, 1] of the frame's size (three frames wide while the comparison is
shown), the variants are those the keys asked for and the HUD's line names each of them.

How many sequences it plays follows the ``-m`` expression like the fuzz tests (marked
``generated``, ``tests/conftest.py``): a handful in ``make test``, many under ``pytest -m
generated`` (``make test-nightly``).
``test_every_key_of_the_key_map_draws_a_frame`` presses every key once, in the table's order,
so that the plain run covers each key whatever the sequences drew.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import (
    RuleBasedStateMachine,
    initialize,
    invariant,
    precondition,
    rule,
    run_state_machine_as_test,
)

from realtime.presets import PRESETS
from realtime.variants import EFFECTS, SEED, effect_variants
from tests.conftest import fuzz_profile
from tests.viewer.tiny_view import TINY_SIZE, end_session, tiny_session
from viewer import hud
from viewer.headless import play
from viewer.keys import BY_NAME, EFFECT_KEYS, KEYS
from viewer.live import VIEWS
from viewer.session import PRESET_ORDER

VARIANTS = effect_variants()
RUNS = {"default": (5, 12), "thorough": (60, 30)}  # profile -> (sequences, steps in each)


def check_frame(session, image) -> None:
    width, height = TINY_SIZE
    shown_width = 3 * width if session.comparison is not None else width
    assert image.shape == (height, shown_width, 3)
    assert np.isfinite(image).all()
    assert image.min() >= 0.0 and image.max() <= 1.0


class ViewerMachine(RuleBasedStateMachine):
    def __init__(self, live, folder):
        super().__init__()
        self.live, self.folder = live, folder
        self.session = None
        self.printed: list[str] = []
        self.expected: dict[str, str] = {}

    @initialize(preset=st.sampled_from(PRESET_ORDER))
    def open_session(self, preset):
        self.session = tiny_session(self.live, preset, echo=self.printed.append)
        self.expected = dict(PRESETS[preset])

    def play(self, keys, frames: int) -> int:
        """Play ``frames`` frames applying ``keys``; each frame is checked as it is drawn."""
        drawn = []

        def on_frame(index, image):
            check_frame(self.session, image)
            drawn.append(index)

        play(self.session, frames, self.folder, keys, on_frame=on_frame)
        return len(drawn)

    def follow(self, name: str) -> None:
        """What the key does to the variants."""
        key = BY_NAME[name]
        if key.action == "cycle_variant":
            names = VARIANTS[key.argument]
            current = names.index(self.expected[key.argument])
            self.expected[key.argument] = names[(current + 1) % len(names)]
        elif key.action == "toggle_preset":
            self.expected = dict(PRESETS["best" if self.expected == PRESETS["seed"] else "seed"])

    @precondition(lambda self: not self.session.quit_requested)
    @rule(name=st.sampled_from([key.name for key in KEYS]))
    def press(self, name):
        printed = len(self.printed)
        drawn = self.play([name], 1)
        self.follow(name)
        action = BY_NAME[name].action
        assert drawn == (0 if action == "quit" else 1)
        if action == "reference":
            assert self.session.comparison is not None
        if action == "close_comparison":
            assert self.session.comparison is None
        if action == "print_camera":
            assert self.printed[printed].startswith("[camera]\n")

    @precondition(lambda self: not self.session.quit_requested)
    @rule(effect=st.sampled_from(EFFECTS), data=st.data())
    def cycle(self, effect, data):
        presses = data.draw(st.integers(1, len(VARIANTS[effect])), label="presses")
        assert self.play([EFFECT_KEYS[effect]] * presses, presses) == presses
        for _ in range(presses):
            self.follow(EFFECT_KEYS[effect])

    @rule(frames=st.integers(1, 3))
    def let_time_pass(self, frames):
        before = self.session.time
        assert self.play([], frames) == frames
        assert (self.session.time == before) == self.session.paused

    @invariant()
    def variants_are_the_keys_and_the_hud_names_them(self):
        if self.session is None:
            return
        assert self.live.variants == self.expected
        assert self.session.view in VIEWS
        line = hud.variant_line(self.session)
        if self.session.preset() is None:
            for effect, variant in self.expected.items():
                assert (f"{hud.SHORT_EFFECT[effect]}={variant}" in line) == (variant != SEED)

    def teardown(self):
        if self.session is not None:
            end_session(self.session)


@pytest.mark.gl
@pytest.mark.generated  # a handful of sequences in make test, many in the nightly run
def test_random_key_sequences_keep_the_viewer_drawing(tiny_live, tmp_path, pytestconfig):
    profile = fuzz_profile(pytestconfig.getoption("markexpr"), os.environ.get("WATERBENCH_FUZZ"))
    sequences, steps = RUNS[profile]
    chosen = settings(settings.get_profile(profile), max_examples=sequences,
                      stateful_step_count=steps)
    run_state_machine_as_test(lambda: ViewerMachine(tiny_live, tmp_path), settings=chosen)


@pytest.mark.gl
def test_every_key_of_the_key_map_draws_a_frame(tiny_live, tmp_path):
    quits = [key.name for key in KEYS if key.action == "quit"]
    names = [key.name for key in KEYS if key.action != "quit"] + quits  # quit ends the run
    session = tiny_session(tiny_live)
    drawn = []

    def on_frame(index, image):
        check_frame(session, image)
        drawn.append(names[index])

    try:
        play(session, len(names), tmp_path, names, on_frame=on_frame)
        assert session.quit_requested
    finally:
        end_session(session)
    assert drawn == names[:-len(quits)]
