"""``viewer.segments``: the walk-through table is coherent (every view exists, every override is
a valid scene key, every caption fits the default frame), ``--segments`` names are checked,
frames are split by share and the camera orbits its look-at."""

from __future__ import annotations

import math

import pytest

from scene.loading import load_scene
from viewer.live import VIEWS
from viewer.segments import (
    COMPARISON,
    SEGMENTS,
    SOLIDS,
    Orbit,
    SegmentError,
    camera_on_orbit,
    choose_segments,
    frame_counts,
    segment_names,
    split_frames,
)
from viewer.text import font, font_size_for
from viewer.video import DEFAULT_SIZE, step_scene, step_variants


def test_every_step_draws_a_known_view_with_valid_variants_and_overrides():
    scene = load_scene("pool")
    for segment in SEGMENTS:
        assert segment.share > 0
        assert segment.steps or segment.name == COMPARISON
        for step in segment.steps:
            assert step.view in VIEWS + (SOLIDS,), (segment.name, step.view)
            step_variants(step)  # an unknown preset, effect or variant raises
            changed = step_scene(scene, step)
            for key, value in step.sets:
                section, name = key.split(".")
                assert getattr(getattr(changed, section), name) == value


def test_the_plain_phong_step_stills_the_water_and_the_shadows():
    phong = choose_segments("phong")[0].steps[0]
    scene = step_scene(load_scene("pool"), phong)
    assert all(wave.amplitude == 0.0 for wave in scene.water.waves)
    assert scene.realtime.shadow_bias >= 1.0  # beyond every depth: nothing in shadow


def test_captions_fit_the_default_frame():
    width, height = DEFAULT_SIZE
    face = font(font_size_for(height))
    for segment in SEGMENTS:
        for text in [segment.title, segment.line] + [s.label for s in segment.steps]:
            assert face.getlength(text) < width - 24, text


def test_segments_are_chosen_in_table_order():
    chosen = choose_segments("fresnel, phong")
    assert [s.name for s in chosen] == ["phong", "fresnel"]
    assert [s.name for s in choose_segments(None)] == list(segment_names())
    assert COMPARISON not in [s.name for s in choose_segments(None, reference=False)]


@pytest.mark.parametrize("text", ["phong,nonsense", "", " , "])
def test_unknown_or_no_segment_is_one_line_listing_the_names(text):
    with pytest.raises(SegmentError) as error:
        choose_segments(text)
    message = str(error.value)
    assert "\n" not in message and all(name in message for name in segment_names())


def test_comparison_alone_without_reference_is_refused():
    with pytest.raises(SegmentError, match="--no-reference"):
        choose_segments("comparison", reference=False)


def test_frames_are_split_by_share_with_one_each_at_least():
    assert split_frames([1, 1, 2], 8) == [2, 2, 4]
    assert sum(split_frames([0.7, 1.3, 2.0], 11)) == 11
    counts = frame_counts(SEGMENTS, 200)
    assert sum(counts) == 200 and min(counts) >= 1
    by_name = dict(zip(segment_names(), counts))
    assert by_name["shadows"] > by_name["reflection"]  # share 2.0 against 1.0
    with pytest.raises(SegmentError, match="fewer than"):
        frame_counts(SEGMENTS, len(SEGMENTS) - 1)


def test_the_camera_turns_about_the_look_at_keeping_height_and_distance():
    camera = load_scene("pool").camera
    start, target = camera_on_orbit(camera, Orbit(0, 90), 0.0)
    assert start == pytest.approx(camera.position) and target == pytest.approx(camera.target)
    end, _ = camera_on_orbit(camera, Orbit(0, 90), 1.0)
    offset = [a - b for a, b in zip(camera.position, camera.target)]
    turned = [a - b for a, b in zip(end, camera.target)]
    assert turned[1] == pytest.approx(offset[1])
    assert math.hypot(turned[0], turned[2]) == pytest.approx(math.hypot(offset[0], offset[2]))
    # a quarter turn: the horizontal offsets are perpendicular
    assert turned[0] * offset[0] + turned[2] * offset[2] == pytest.approx(0.0, abs=1e-9)
    far, _ = camera_on_orbit(camera, Orbit(0, 0, distance_scale=2.0), 0.5)
    assert math.dist(far, camera.target) == pytest.approx(2 * math.dist(camera.position,
                                                                        camera.target))
