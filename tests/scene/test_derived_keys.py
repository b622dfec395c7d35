"""The derived override keys of ``scene.derived_keys`` against closed forms: each sets the angle
or distance it names, keeps the others, and refuses a value it cannot take naming the key."""

import math

import numpy as np
import pytest

from scene.conventions import angles_of
from scene.errors import SceneError
from scene.loading import DERIVED_KEYS, load_scene, with_overrides


def _closed_form(elevation_deg, azimuth_deg):
    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    return np.array([math.cos(e) * math.cos(a), math.sin(e), math.cos(e) * math.sin(a)])


def _eye_offset(scene):
    return np.array(scene.camera.position) - np.array(scene.camera.target)


def test_the_derived_keys_are_the_ones_documented():
    assert set(DERIVED_KEYS) == {"camera.distance", "camera.elevation_deg",
                                 "camera.azimuth_deg", "sun.elevation_deg", "sun.azimuth_deg"}


@pytest.mark.parametrize("elevation", [0.5, 15.0, 42.0, 85.0, 90.0])
def test_sun_elevation_sets_the_direction_and_keeps_its_azimuth(elevation):
    scene = load_scene("pool")
    _, azimuth = angles_of(scene.sun.direction)
    sun = with_overrides(scene, {"sun.elevation_deg": elevation}).sun
    assert np.allclose(sun.direction, _closed_form(elevation, azimuth), atol=1e-12)
    assert angles_of(sun.direction)[0] == pytest.approx(elevation, abs=1e-9)
    assert sun.irradiance == scene.sun.irradiance


@pytest.mark.parametrize("azimuth", [-120.0, 0.0, 33.0, 200.0])
def test_sun_azimuth_sets_the_direction_and_keeps_its_elevation(azimuth):
    scene = load_scene("pool")
    elevation, _ = angles_of(scene.sun.direction)
    sun = with_overrides(scene, {"sun.azimuth_deg": azimuth}).sun
    assert np.allclose(sun.direction, _closed_form(elevation, azimuth), atol=1e-12)


def test_sun_angles_together_are_the_closed_form_in_either_order():
    scene = load_scene("pool")
    one = with_overrides(scene, {"sun.elevation_deg": 25.0, "sun.azimuth_deg": 140.0})
    other = with_overrides(scene, {"sun.azimuth_deg": 140.0, "sun.elevation_deg": 25.0})
    assert np.allclose(one.sun.direction, _closed_form(25.0, 140.0), atol=1e-12)
    assert np.allclose(other.sun.direction, one.sun.direction, atol=1e-12)


@pytest.mark.parametrize("elevation", [12.0, 30.0, 75.0, 89.5])
def test_camera_elevation_keeps_the_distance_azimuth_and_target(elevation):
    scene = load_scene("flat")
    before = _eye_offset(scene)
    _, azimuth = angles_of(before)
    moved = with_overrides(scene, {"camera.elevation_deg": elevation})
    assert moved.camera.target == scene.camera.target
    expected = np.linalg.norm(before) * _closed_form(elevation, azimuth)
    assert np.allclose(_eye_offset(moved), expected, atol=1e-9)


def test_camera_azimuth_turns_the_eye_about_the_target():
    scene = load_scene("pool")
    before = _eye_offset(scene)
    elevation, _ = angles_of(before)
    moved = with_overrides(scene, {"camera.azimuth_deg": 60.0, "camera.elevation_deg": 35.0})
    expected = np.linalg.norm(before) * _closed_form(35.0, 60.0)
    assert np.allclose(_eye_offset(moved), expected, atol=1e-9)
    turned = with_overrides(scene, {"camera.azimuth_deg": 60.0})
    assert angles_of(_eye_offset(turned)) == pytest.approx((elevation, 60.0), abs=1e-9)


def test_camera_distance_keeps_the_angles_set_before_it():
    scene = load_scene("pool")
    moved = with_overrides(scene, {"camera.elevation_deg": 40.0, "camera.distance": 11.0})
    assert np.linalg.norm(_eye_offset(moved)) == pytest.approx(11.0)
    assert angles_of(_eye_offset(moved))[0] == pytest.approx(40.0, abs=1e-9)


def test_a_vertical_sun_keeps_the_azimuth_it_was_given():
    scene = load_scene("pool")
    high = with_overrides(scene, {"sun.azimuth_deg": 70.0, "sun.elevation_deg": 90.0})
    low = with_overrides(high, {"sun.elevation_deg": 20.0})
    assert np.allclose(low.sun.direction, _closed_form(20.0, 70.0), atol=1e-9)


@pytest.mark.parametrize("key, bad", [
    ("sun.elevation_deg", 0.0), ("sun.elevation_deg", -5.0), ("sun.elevation_deg", 90.5),
    ("sun.elevation_deg", "high"), ("sun.elevation_deg", True),
    ("sun.azimuth_deg", float("inf")), ("sun.azimuth_deg", None),
    ("camera.elevation_deg", 90.0), ("camera.elevation_deg", -90.0),
    ("camera.elevation_deg", float("nan")), ("camera.azimuth_deg", "north"),
    ("camera.azimuth_deg", 10 ** 400), ("camera.distance", 0.0),
])
def test_a_value_a_derived_key_cannot_take_is_refused_naming_it(key, bad):
    with pytest.raises(SceneError) as caught:
        with_overrides(load_scene("pool"), {key: bad}, "study.toml")
    assert caught.value.key == key and "\n" not in str(caught.value)
    assert str(caught.value).startswith(f"study.toml: {key}: expected ")


def test_a_derived_key_after_a_broken_field_names_itself():
    with pytest.raises(SceneError, match="camera.elevation_deg: needs camera.position"):
        with_overrides(load_scene("pool"), {"camera.position": "up there",
                                            "camera.elevation_deg": 30.0})
    with pytest.raises(SceneError, match="sun.elevation_deg: needs sun.direction, which is "
                                         "the zero vector"):
        with_overrides(load_scene("pool"), {"sun.direction": [0, 0, 0],
                                            "sun.elevation_deg": 30.0})
