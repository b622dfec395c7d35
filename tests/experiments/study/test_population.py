"""A study's ``[population]``: the same seed draws the same scenes, a larger Sobol count keeps
the first scenes (and their render keys), every value lies in its range and reaches the scene,
invalid points are redrawn deterministically and counted, and bad keys fail in one line."""

from __future__ import annotations

import math

import pytest

from experiments.study.plan import make_plan
from experiments.study.population import label_of, population_line, redraw_point, unit_points
from experiments.study.study_file import StudyError, study_from_dict
from scene.conventions import angles_of
from scene.loading import dump_toml, load_scene
from tests.experiments.study_fixtures import VARIANTS, W

RANGES = {"sun.elevation_deg": [15.0, 85.0], "pool.floor": [-3.0, -0.4],
          "water.waves.0.amplitude": [0.0, 0.06], "camera.distance": [3.0, 15.0],
          "water.absorption.0": [0.05, 1.0], "realtime.shadow_pcf": [0, 3],
          "pool.floor_material": ["tiles", "deck"]}


def _study(count=8, seed=0, design="sobol", ranges=None, **extra):
    table = {"count": count, "seed": seed, "base": "pool", "design": design,
             "ranges": dict(RANGES if ranges is None else ranges)}
    data = {"name": "population", "size": [W, W], "quality": "preview",
            "effects": ["fresnel", "shadows"], "population": table, **extra}
    return study_from_dict(data, "population.toml", known_variants=VARIANTS)


def _render_keys(study, label):
    return sorted((e.effect, e.variant, e.realtime, e.references)
                  for e in make_plan(study, VARIANTS).evaluations if e.scene == label)


def test_the_population_becomes_the_studys_scenes_labelled_in_order():
    study = _study(count=12)
    assert list(study.scenes) == [f"p{i:03d}" for i in range(12)]
    assert [d.index for d in study.population.draws.values()] == list(range(12))
    assert study.population.keys == tuple(RANGES)
    assert all(study.scenes[label].name == label for label in study.scenes)
    assert label_of(7, 64) == "p007" and label_of(999, 1000) == "p999"
    assert label_of(7, 1001) == "p0007"
    plan = make_plan(study, VARIANTS)
    assert {e.scene for e in plan.evaluations} == set(study.scenes)


def test_the_same_seed_draws_the_same_scenes_and_another_seed_others():
    first, again, other = _study(seed=4), _study(seed=4), _study(seed=5)
    assert first.scenes == again.scenes and first.population == again.population
    for label in first.scenes:
        assert first.population.draws[label].values != other.population.draws[label].values


def test_a_larger_sobol_count_keeps_the_first_scenes_and_their_render_keys():
    eight, twelve = _study(count=8), _study(count=12)
    for label in eight.scenes:
        assert twelve.scenes[label] == eight.scenes[label]
        assert twelve.population.draws[label] == eight.population.draws[label]
        assert _render_keys(twelve, label) == _render_keys(eight, label)
    assert len({str(d.values) for d in twelve.population.draws.values()}) == 12


def test_latin_hypercube_draws_other_scenes_for_another_count():
    eight, twelve = _study(count=8, design="lhs"), _study(count=12, design="lhs")
    assert eight.population.draws["p000"].values != twelve.population.draws["p000"].values
    assert _study(count=8, design="lhs").scenes == eight.scenes


def test_every_drawn_value_lies_in_its_range_and_reaches_its_scene():
    study = _study(count=32)
    pcf_values, materials = set(), set()
    for label, draw in study.population.draws.items():
        values, scene = draw.values, study.scenes[label]
        for key, (low, high) in [(k, v) for k, v in RANGES.items() if k != "pool.floor_material"]:
            assert low <= values[key] <= high, (label, key)
        assert isinstance(values["realtime.shadow_pcf"], int)
        assert isinstance(values["sun.elevation_deg"], float)
        pcf_values.add(values["realtime.shadow_pcf"])
        materials.add(values["pool.floor_material"])
        assert scene.pool.floor == values["pool.floor"]
        assert scene.pool.floor_material == values["pool.floor_material"]
        assert scene.realtime.shadow_pcf == values["realtime.shadow_pcf"]
        assert scene.water.waves[0].amplitude == values["water.waves.0.amplitude"]
        assert scene.water.absorption[0] == values["water.absorption.0"]
        # the derived keys: the sun's elevation and the eye's distance to its target
        assert angles_of(scene.sun.direction)[0] == pytest.approx(values["sun.elevation_deg"])
        assert math.dist(scene.camera.position, scene.camera.target) == pytest.approx(
            values["camera.distance"])
    assert pcf_values == {0, 1, 2, 3} and materials == {"tiles", "deck"}  # both ends reached


def test_keys_not_drawn_keep_the_base_scenes_values_and_the_study_overrides():
    study = _study(count=4, overrides={"realtime.shadow_bias": 0.01})
    base = load_scene("pool")
    for scene in study.scenes.values():
        assert scene.realtime.shadow_bias == 0.01
        assert scene.water.waves[1:] == base.water.waves[1:]
        assert scene.objects == base.objects and scene.camera.fov_deg == base.camera.fov_deg


# the pool's floor is 1.6 m below the water and its other waves add 0.023 m: a first wave
# above 1.577 m sends the troughs through the floor, so about half the points are redrawn
REDRAWN = {"water.waves.0.amplitude": [0.0, 3.0], "sun.azimuth_deg": [0.0, 360.0]}


def test_an_invalid_point_is_redrawn_deterministically_and_counted():
    study = _study(count=16, seed=2, ranges=REDRAWN)
    population = study.population
    redrawn = {label: d for label, d in population.draws.items() if d.redraws}
    assert redrawn and len(redrawn) < 16
    assert population.redraws == sum(d.redraws for d in redrawn.values())
    for draw in redrawn.values():
        assert draw.values["water.waves.0.amplitude"] < 1.577
        unit = redraw_point(2, draw.index, draw.redraws, 2)
        assert draw.values == {"water.waves.0.amplitude": 3.0 * unit[0],
                               "sun.azimuth_deg": 360.0 * unit[1]}
        assert 3.0 * unit_points("sobol", 2, 16, 2)[draw.index][0] > 1.57  # refused points
        for attempt in range(1, draw.redraws):
            assert 3.0 * redraw_point(2, draw.index, attempt, 2)[0] > 1.57
    # the redraws depend on neither the count nor the other points
    larger = _study(count=24, seed=2, ranges=REDRAWN).population
    assert all(larger.draws[label] == draw for label, draw in population.draws.items())
    redraws = population.redraws
    assert population_line(population) == (
        f"population: 16 scenes drawn around pool (sobol, seed 2, 2 parameters); "
        f"{redraws} redraw{'s' if redraws != 1 else ''} of invalid points")


def test_a_point_that_stays_invalid_fails_in_one_line():
    # each range alone suits the pool, but together the troughs always reach the floor
    ranges = {"pool.floor": [-0.3, -0.2], "water.waves.0.amplitude": [0.5, 0.6]}
    with pytest.raises(StudyError) as caught:
        _study(count=2, ranges=ranges)
    assert caught.value.key == "population.ranges" and "\n" not in str(caught.value)
    assert "scene p000 (point 0) is invalid after 100 redraws; the last: water.waves:" \
        in str(caught.value)


def test_a_study_may_have_scenes_and_a_population_with_sweeps_and_tuning_on_them():
    study = _study(count=3, scenes=["flat"], tune=["shadows"], tune_on="p001",
                   sweeps=[{"parameter": "realtime.shadow_bias", "values": [0.01],
                            "scenes": ["p002", "flat"]}])
    assert list(study.scenes) == ["flat", "p000", "p001", "p002"]
    assert study.tune_on == "p001" and study.sweeps[0].scenes == ("p002", "flat")
    assert study.population.count == 3
    plan = make_plan(study, VARIANTS)
    swept = {e.scene for e in plan.evaluations if e.parameter}
    assert swept == {"p002", "flat"}
    assert _study(count=3, scenes=[]).population.count == 3


BAD = [
    ({"colour": 1}, "population.colour"),
    ({"count": 0}, "population.count"),
    ({"count": "8"}, "population.count"),
    ({"count": None}, "population.count"),
    ({"seed": -1}, "population.seed"),
    ({"seed": 1.5}, "population.seed"),
    ({"base": None}, "population.base"),
    ({"base": "nowhere"}, "population.base"),
    ({"design": "random"}, "population.design"),
    ({"ranges": None}, "population.ranges"),
    ({"ranges": {}}, "population.ranges"),
    ({"ranges": {"pool.floor": 3.0}}, 'population.ranges."pool.floor"'),
    ({"ranges": {"pool.floor": []}}, 'population.ranges."pool.floor"'),
    ({"ranges": {"pool.floor": [-1.0, -2.0]}}, 'population.ranges."pool.floor"'),
    ({"ranges": {"pool.floor": [-1.0, float("inf")]}}, 'population.ranges."pool.floor"'),
    ({"ranges": {"pool.floor": [-1.0, True]}}, 'population.ranges."pool.floor"[1]'),
    ({"ranges": {"pool.floor": [-1e308, 1e308]}}, 'population.ranges."pool.floor"'),
    ({"ranges": {"pool.floor": [0, 10 ** 400]}}, 'population.ranges."pool.floor"'),
    ({"ranges": {"pool.floor": [1, 2, 10 ** 400]}}, 'population.ranges."pool.floor"[2]'),
    ({"ranges": {"pool.floor": [[1, 2]]}}, 'population.ranges."pool.floor"[0]'),
    ({"ranges": {"pool.floor": ["deep", "shallow"]}}, 'population.ranges."pool.floor"'),
    ({"ranges": {"pool.flor": [-3.0, -1.0]}}, 'population.ranges."pool.flor"'),
    ({"ranges": {"sun.elevation_deg": [-20.0, -5.0]}}, 'population.ranges."sun.elevation_deg"'),
    ({"ranges": {"pool.floor_material": ["tiles", "marble"]}},
     'population.ranges."pool.floor_material"'),
    ({"ranges": {"camera.fov_deg": [30.0, 60.0]}}, 'population.ranges."camera.fov_deg"'),
]


@pytest.mark.parametrize(("change", "key"), BAD)
def test_a_bad_population_is_one_study_error_naming_its_key(change, key):
    table = {"count": 4, "base": "pool", "ranges": {"sun.elevation_deg": [20.0, 60.0]}}
    table.update(change)
    table = {k: v for k, v in table.items() if v is not None}
    data = {"population": table, "overrides": {"camera.fov_deg": 40.0}}
    with pytest.raises(StudyError) as caught:
        study_from_dict(data, "bad.toml", known_variants=VARIANTS)
    assert caught.value.key == key, str(caught.value)
    assert str(caught.value).startswith(f"bad.toml: {key}: ") and "\n" not in str(caught.value)


def test_the_population_and_scenes_keys_are_checked_in_the_study():
    with pytest.raises(StudyError) as caught:
        study_from_dict({"population": "many"}, "bad.toml")
    assert caught.value.key == "population"
    with pytest.raises(StudyError) as caught:
        study_from_dict({"effects": ["fresnel"]}, "bad.toml")
    assert caught.value.key == "scenes"  # without a population, scenes are still required


def test_a_label_that_is_also_a_scene_is_refused(tmp_path):
    (tmp_path / "p001.toml").write_text(dump_toml(load_scene("flat")))
    data = {"scenes": ["p001.toml"], "population": {"count": 4, "base": "pool", "ranges": {
        "sun.elevation_deg": [20.0, 60.0]}}}
    with pytest.raises(StudyError, match="population: the label p001 is also a scene"):
        study_from_dict(data, "study.toml", tmp_path, known_variants=VARIANTS)
