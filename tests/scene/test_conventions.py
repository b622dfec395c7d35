"""The angle convention of ``scene.conventions``: closed forms and round trips."""

import math

import pytest

from scene.conventions import angles_of, direction_from_angles

ANGLES = [(e, a) for e in (-60.0, -5.0, 0.0, 15.0, 45.0, 89.0) for a in
          (-170.0, -90.0, -30.0, 0.0, 10.0, 90.0, 135.0, 180.0)]


@pytest.mark.parametrize("elevation, azimuth", ANGLES)
def test_direction_is_the_closed_form(elevation, azimuth):
    e, a = math.radians(elevation), math.radians(azimuth)
    expected = (math.cos(e) * math.cos(a), math.sin(e), math.cos(e) * math.sin(a))
    assert direction_from_angles(elevation, azimuth) == pytest.approx(expected, abs=1e-15)
    assert math.hypot(*direction_from_angles(elevation, azimuth)) == pytest.approx(1.0)


@pytest.mark.parametrize("elevation, azimuth", ANGLES)
def test_angles_of_a_direction_give_it_back(elevation, azimuth):
    for length in (1.0, 0.01, 250.0):
        vector = [length * v for v in direction_from_angles(elevation, azimuth)]
        got_elevation, got_azimuth = angles_of(vector)
        assert got_elevation == pytest.approx(elevation, abs=1e-9)
        turn = (got_azimuth - azimuth + 180.0) % 360.0 - 180.0  # the same angle, mod 360
        assert turn == pytest.approx(0.0, abs=1e-9)
        assert -180.0 < got_azimuth <= 180.0


def test_axes_name_the_convention():
    assert angles_of((1.0, 0.0, 0.0)) == (0.0, 0.0)  # azimuth 0 is +x
    assert angles_of((0.0, 0.0, 2.0)) == (0.0, 90.0)  # turning from +x towards +z
    assert angles_of((0.0, -3.0, 0.0))[0] == -90.0
    assert angles_of((0.0, 1.0, 0.0)) == (90.0, 0.0)  # a vertical direction: azimuth 0
    assert angles_of((1.0, 1.0, 0.0))[0] == pytest.approx(45.0)
