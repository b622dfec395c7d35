"""Hypothesis strategy of random scenes over the space the loader accepts, as TOML-ready dicts.

``scene_dicts()`` draws one scene as the data a TOML file holds; ``load_drawn(data, folder)``
writes it as a file and loads it with ``scene.loading.load_scene``, so every check of a file
applies. Each draw covers, independently:

- the pool: tiny to large, shallow to deep, water at the rim or below it, with or without a
  deck, thin or thick walls; materials with and without patterns (tiles, checker);
- objects of each kind (sphere, cylinder, box), none or several: crossing the still surface,
  under water, resting on the floor, floating in the air, touching or cutting a wall,
  overlapping another object, standing on the deck;
- the water: clear to murky, index of refraction 1 to 3; no waves, one or up to
  ``max_waves``, directional and circular (centres on the pool's grid, its corners or
  anywhere), calm to steep (tiny wavelengths, peak powers up to 64), the amplitudes adding up
  to anything short of the pool's depth;
- the sun from the zenith to a fraction of a degree above the horizon, any azimuth and disk;
- the camera high above the pool, low over the crests, close to a wall, over the deck or
  outside the pool's block, looking at the pool, across it or straight down; a vertical field
  of view from 0.5 to 179 degrees; images of 1 to 40 pixels per side, mostly 8 or more;
- every real-time knob within its range, the costly sizes (maps, grids, patches) kept small
  enough for a render of a fraction of a second.

Most draws are valid by construction: heights are placed relative to the floor, the level and
the highest crest the waves can reach. A few go past a rule of ``scene.renderable`` on purpose
(amplitudes that reach the floor, an eye at or under the crest, an up hint along a straight
down view), and a camera may land inside an object: the loader refuses those with one
``SceneError`` naming the key (``tests.scene_features.REFUSAL_KEYS``). ``scene_features``
names what a drawn scene holds, for the tally of a run.

Example::

    @given(scene_dicts(max_waves=16))
    def test_something(data):
        with tempfile.TemporaryDirectory() as folder:
            scene = load_drawn(data, Path(folder))   # a Scene, or the SceneError it raised
"""

from __future__ import annotations

import math
from pathlib import Path

import tomli_w
from hypothesis import strategies as st

from scene.errors import SceneError
from scene.loading import load_scene

KINDS = ("sphere", "cylinder", "box")


def load_drawn(data: dict, folder: Path):
    """The drawn scene written to ``folder/drawn.toml`` and loaded from there: the ``Scene``,
    or the ``SceneError`` the loader raised."""
    path = folder / "drawn.toml"
    path.write_text(tomli_w.dumps(data))
    try:
        return load_scene(path)
    except SceneError as error:
        return error


def _between(low: float, high: float):
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def _log(low: float, high: float):
    """Floats spread evenly in log scale over [low, high] (both positive)."""
    return _between(math.log(low), math.log(high)).map(lambda e: min(max(math.exp(e), low),
                                                                      high))


def _rgb(low: float, high: float):
    return st.lists(_between(low, high), min_size=3, max_size=3)


def _material():
    pattern = st.fixed_dictionaries({
        "kind": st.sampled_from(("tiles", "checker")), "tile_size": _log(0.005, 3.0),
        "grout_width": _between(0.0, 0.5), "second_albedo": _rgb(0.0, 1.0)})
    emission = st.one_of(st.just([0.0, 0.0, 0.0]), _rgb(0.0, 5.0))
    return st.fixed_dictionaries({"albedo": _rgb(0.0, 1.0)}, optional={
        "pattern": pattern, "emission": emission, "specular": _between(0.0, 4.0),
        "shininess": _between(1.0, 1000.0), "ambient": _between(0.0, 3.0)})


@st.composite
def _realtime(draw) -> dict:
    """Every knob, each set or left at its default, but the sizes of the maps and grids, which
    are always drawn, from their lower bound up to sizes that a tiny image renders quickly
    (the tessellated water up to 256 vertices per side: patches times level)."""
    sizes = {"caustic_map_size": st.integers(4, 512), "photon_grid": st.integers(2, 192),
             "photon_map_size": st.integers(4, 512), "shadow_map_size": st.integers(4, 2048),
             "grid_resolution": st.integers(2, 256)}
    knobs = {
        "reflection_strength": _between(0.0, 1.0), "refraction_strength": _between(0.0, 1.0),
        "refraction_z_power": _log(1e-3, 5000.0), "refraction_depth_strength":
        _between(0.0, 1.0), "refraction_depth_power": _between(0.0, 4.0),
        "murk_z_power": _log(1e-3, 5000.0), "murk_z_scale": _log(1e-3, 10.0),
        "murk_power": _log(1e-3, 4.0), "murk_depth": _log(1e-3, 100.0),
        "water_colour": _rgb(0.0, 1.0), "caustic_sigma": _log(1e-4, 1.0),
        "caustic_neighbourhood": st.integers(0, 16), "caustic_gain": _between(0.0, 4.0),
        "shadow_bias": _between(0.0, 0.1),
        "shadow_culling": st.sampled_from(("front", "back", "none")),
        "shadow_pcf": st.integers(0, 8)}
    knobs = draw(st.fixed_dictionaries(sizes, optional=knobs))
    knobs["patches"] = draw(st.integers(1, 64))
    knobs["tessellation_level"] = draw(st.integers(1, min(64, 256 // knobs["patches"])))
    return knobs


@st.composite
def _waves(draw, depth: float, half_size, max_waves: int) -> list[dict]:
    if draw(_rarely()):
        return []
    count = draw(st.one_of(st.just(1), st.integers(1, max_waves)))
    # the share of the depth the amplitudes add up to: gentle or large, rarely none, or the
    # whole depth or more, which the loader refuses
    rare = draw(st.sampled_from((0.0, 1.0))) if draw(_rarely(8)) else None
    share = draw(st.one_of(_between(0.0, 0.1), _between(0.1, 0.98)) if rare is None else
                 st.just(0.0) if rare == 0.0 else _between(1.0, 1.2))
    weights = draw(st.lists(_between(0.01, 1.0), min_size=count, max_size=count))
    waves = []
    for weight in weights:
        wave = {"kind": draw(st.sampled_from(("directional", "circular"))),
                "amplitude": depth * share * weight / sum(weights),
                "wavelength": draw(_log(0.01, 30.0)),
                "speed": draw(_between(-3.0, 3.0)),
                "peak_power": draw(st.one_of(st.just(1.0), _between(1.0, 64.0))),
                "phase_speed": draw(_between(-3.0, 3.0)),
                "phase_offset": draw(_between(-7.0, 7.0))}
        if wave["kind"] == "directional":
            angle = draw(_between(0.0, 2.0 * math.pi))
            length = draw(st.one_of(st.just(1.0), _log(1e-3, 1e3)))
            wave["direction"] = [length * math.cos(angle), length * math.sin(angle)]
        else:
            # on a vertex of every even water grid, on a corner of the pool, or anywhere
            wave["center"] = draw(st.one_of(
                st.just([0.0, 0.0]), st.just(list(half_size)),
                st.lists(_between(-20.0, 20.0), min_size=2, max_size=2)))
        waves.append(wave)
    return waves


def _rarely(one_in: int = 12):
    """True in about one draw of ``one_in``: a residue of a wide range, which hypothesis draws
    nearly uniformly (in a narrow one it favours the ends)."""
    return st.integers(0, 1 << 16).map(lambda n: n % one_in == 1)


@st.composite
def _object(draw, pool: dict, level: float, crest: float, materials, others) -> dict:
    kind = draw(st.sampled_from(KINDS))
    hx, hz = pool["size"][0] / 2.0, pool["size"][1] / 2.0
    floor, rim = pool["floor"], pool["rim"]
    scale = draw(_log(0.002, 0.05) if draw(_rarely()) else
                 _log(0.05, max(0.06, min(hx, hz, 3.0))))
    if kind == "box":
        size = [scale * draw(_log(0.2, 5.0)) for _ in range(3)]
        half = [s / 2.0 for s in size]
    else:
        radius = scale
        height = scale * draw(_log(0.2, 10.0))
        half = [radius, (radius if kind == "sphere" else height / 2.0), radius]
    # vertical place of the object's middle: crossing the still surface in every other draw
    where = "crossing" if draw(st.booleans()) else draw(
        st.sampled_from(("under", "floor", "air", "deck", "anywhere")))
    if where == "crossing":
        middle = level + half[1] * draw(_between(-0.9, 0.9))
    elif where == "under":
        middle = draw(_between(floor, level)) - half[1] * draw(_between(0.0, 1.0))
    elif where == "floor":
        middle = floor + half[1]
    elif where == "air":
        middle = crest + half[1] + draw(_between(0.0, 2.0))
    elif where == "deck":
        middle = rim + half[1]
    else:
        middle = draw(_between(floor - 1.0, rim + 2.0))
    # horizontal place: anywhere in the pool, touching or cutting a wall, on another object
    spot = draw(st.sampled_from(("pool", "wall", "cut", "overlap", "deck")))
    x = draw(_between(-hx, hx))
    z = draw(_between(-hz, hz))
    side = draw(st.sampled_from((-1.0, 1.0)))
    if spot == "wall":
        x = side * (hx - half[0])
    elif spot == "cut":
        x = side * hx
    elif spot == "overlap" and others:
        other = draw(st.sampled_from(others))["center"]
        x, z = other[0] + draw(_between(-0.3, 0.3)), other[2] + draw(_between(-0.3, 0.3))
    elif spot == "deck":
        x = side * (hx + half[0] + draw(_between(0.0, 1.0)))
    obj = {"kind": kind, "center": [x, middle, z], "material": draw(st.sampled_from(materials))}
    if kind == "box":
        obj["size"] = size
    else:
        obj["radius"] = radius
    if kind == "cylinder":  # its centre is the centre of its base
        obj["height"] = height
        obj["center"][1] = middle - height / 2.0
    return obj


@st.composite
def _camera(draw, pool: dict, level: float, crest: float, block) -> dict:
    hx, hz = pool["size"][0] / 2.0, pool["size"][1] / 2.0
    ox, oz = block
    floor, rim = pool["floor"], pool["rim"]
    mode = draw(st.sampled_from(("high", "low", "wall", "deck", "outside")))
    if draw(_rarely(16)):
        mode = "crest"
    x, z = draw(_between(-hx, hx)), draw(_between(-hz, hz))
    if mode == "high":
        y = crest + draw(_log(1.0, 40.0))
    elif mode == "low":
        y = crest + draw(_log(1e-3, 0.3))
    elif mode == "wall":
        x = draw(st.sampled_from((-1.0, 1.0))) * (hx - draw(_log(1e-3, 0.1)))
        y = max(crest, rim) + draw(_log(1e-3, 2.0))
    elif mode == "deck":
        x = draw(st.sampled_from((-1.0, 1.0))) * draw(_between(hx, ox))
        y = rim + draw(_log(1e-3, 3.0))
    elif mode == "outside":
        x = draw(st.sampled_from((-1.0, 1.0))) * (ox + draw(_log(1e-3, 30.0)))
        y = floor + draw(_log(1e-3, 10.0)) + draw(_between(0.0, rim - floor))
    else:  # at the crest or just under it, over the water: refused
        y = crest - draw(_between(0.0, 0.1))
    position = [x, y, z]
    aim = draw(st.sampled_from(("centre", "pool", "across", "down")))
    up = [0.0, 1.0, 0.0]
    if aim == "centre":
        target = [0.0, level, 0.0]
    elif aim == "pool":
        target = [draw(_between(-hx, hx)), draw(_between(floor, rim)), draw(_between(-hz, hz))]
    elif aim == "across":
        angle = draw(_between(0.0, 2.0 * math.pi))
        target = [x + 50.0 * math.cos(angle), y + draw(_between(-5.0, 5.0)),
                  z + 50.0 * math.sin(angle)]
    else:
        target = [x, y - draw(_log(0.1, 20.0)), z]
    if target == position:
        target[1] -= 1.0
    if math.hypot(target[0] - x, target[2] - z) < 1e-6 and not draw(_rarely()):
        up = [0.0, 0.0, -1.0]  # a vertical view: the default up hint would lie along it
    elif draw(_rarely()):  # any up hint, or one along the view (refused)
        along = [t - p for t, p in zip(target, position)]
        up = draw(st.one_of(st.just(along), st.lists(_between(-1.0, 1.0), min_size=3,
                                                      max_size=3).filter(any)))
    sides = [draw(st.integers(1, 7) if draw(_rarely()) else st.integers(8, 40))
             for _ in range(2)]
    return {"position": position, "target": target, "up": up,
            "fov_deg": draw(st.one_of(_between(20.0, 90.0), _between(0.5, 179.0))),
            "resolution": sides}


@st.composite
def scene_dicts(draw, *, max_waves: int) -> dict:
    """One scene as the data of a TOML file (see the module's docstring)."""
    level = draw(st.one_of(st.just(0.0), _between(-2.0, 2.0)))
    depth = draw(st.one_of(_log(0.02, 0.3), _log(0.3, 3.0), _log(3.0, 12.0)))
    ring = draw(st.one_of(st.just(0.0), _log(1e-3, 6.0)))
    thickness = draw(st.one_of(st.just(0.3), _log(1e-3, 1.0)))
    names = [f"m{i}" for i in range(draw(st.integers(1, 4)))]
    pool = {"size": [draw(st.one_of(_log(0.05, 0.5), _log(0.5, 12.0), _log(12.0, 30.0)))
                     for _ in range(2)],
            "floor": level - depth, "rim": level + draw(st.one_of(st.just(0.0),
                                                                   _log(1e-3, 1.0))),
            "deck_width": ring, "wall_thickness": thickness,
            "floor_material": draw(st.sampled_from(names)),
            "wall_material": draw(st.sampled_from(names)),
            "deck_material": draw(st.sampled_from(names))}
    half_size = (pool["size"][0] / 2.0, pool["size"][1] / 2.0)
    waves = draw(_waves(depth, half_size, max_waves))
    crest = level + sum(w["amplitude"] for w in waves)
    objects = []
    for _ in range(draw(st.integers(0, 4))):
        objects.append(draw(_object(pool, level, crest, names, objects)))
    elevation = 90.0 if draw(_rarely()) else draw(st.one_of(
        _between(45.0, 90.0), _between(10.0, 45.0), _log(0.01, 10.0)))
    azimuth = draw(_between(0.0, 2.0 * math.pi))
    e = math.radians(elevation)
    direction = [math.cos(e) * math.cos(azimuth), math.sin(e), math.cos(e) * math.sin(azimuth)]
    sun = {"direction": [0.0, 1.0, 0.0] if elevation == 90.0 else direction,
           "irradiance": draw(_rgb(0.0, 10.0)),
           "angular_radius_deg": draw(st.one_of(st.just(0.267), _between(0.01, 10.0)))}
    ring_width = max(ring, thickness)
    block = (pool["size"][0] / 2.0 + ring_width, pool["size"][1] / 2.0 + ring_width)
    absorption = draw(st.one_of(st.just([0.0, 0.0, 0.0]), _rgb(0.0, 0.2), _rgb(0.2, 20.0)))
    return {
        "name": "drawn", "camera": draw(_camera(pool, level, crest, block)), "sun": sun,
        "sky": {"radiance": draw(_rgb(0.0, 3.0))},
        "materials": {name: draw(_material()) for name in names},
        "pool": pool, "objects": objects, "realtime": draw(_realtime()),
        "water": {"ior": draw(st.one_of(st.just(1.333), _between(1.0, 3.0))),
                  "absorption": absorption, "level": level,
                  "time": draw(st.one_of(st.just(0.0), _between(-50.0, 50.0))),
                  "waves": waves},
    }
