"""Translate a ``scene.Scene`` into Mitsuba 3 scenes (the Mitsuba backend must be active).

Three flavours share one geometry:
- ``hybrid``: receivers are ``diffuse`` with their pattern as a bitmap and an ``area`` emitter of
  radiance albedo/pi * E, E all the sunlight that reaches them first (direct, and light-traced
  through or off the water); the sun itself is no emitter, so no sun path is counted twice;
  the constant sky is a ``constant`` emitter; ``reference.water_path`` renders it.
- ``plain``: the same without the caustic emitters, with an intersectable sun: a far sphere of
  the scene's angular radius and radiance E_sun / (pi sin^2 alpha) (plus the sky it hides),
  for Mitsuba's ``volpath`` alone (the validation).
- ``solids``: the receivers only (no water, no emitters), for straight rays that ignore water.
- ``tracer``: the water and all receivers merged into one mesh (for the light tracer, whose
  rays then meet two shapes instead of one per part), plus the tracer's own queries: a grid
  walk over the water mesh (``reference.heightfield``) and a scene of the receivers alone.

The water is a heightfield mesh from ``scene.geometry.water_mesh`` with the analytic normals,
a ``dielectric`` (ext_ior 1, int_ior = water.ior) whose interior is a ``homogeneous`` medium
(albedo 0, sigma_t = sigma_a). The water volume is closed by the surface above and the pool's
opaque floor and walls around it, so every path inside the water meets either. Example::

    mi_scene, handles = build_scene(scene, parts, "hybrid", size=(256, 256), spp=64, ...)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from reference.arrays import floats, uints
from reference.parts import Part
from scene.geometry import water_mesh
from scene.model import Scene
from scene.optics import sun_disk_radiance

SUN_DISTANCE = 5000.0  # m, the plain render's sun sphere
RR_DEPTH = 6  # paths start (unbiased) Russian roulette after this many bounces
# ... and survive with probability min(max(weight) / RR_WEIGHT, 0.95): a path still carrying
# a tenth of its pixel's radiance or more is kept (bar the 5 % that bounds its length)
RR_WEIGHT = 0.1


@dataclass
class Handles:
    """Mitsuba objects the reference needs after loading."""

    scene: object
    water: object | None = None
    medium: object | None = None
    parts: dict[str, object] = field(default_factory=dict)
    receivers: object | None = None  # tracer flavour: all parts in one mesh
    face_part: np.ndarray | None = None  # tracer flavour: part index of each face
    water_grid: object | None = None  # tracer flavour: reference.heightfield.WaterGrid
    receiver_scene: object | None = None  # tracer flavour: the receivers alone


def make_mesh(mi, name: str, positions, normals, uvs, faces, props):
    """A Mitsuba mesh from numpy buffers; the vertex normals are kept as given."""
    mesh = mi.Mesh(name, len(positions), len(faces), props=props, has_vertex_normals=True,
                   has_vertex_texcoords=True)
    params = mi.traverse(mesh)
    params["vertex_positions"] = floats(positions)
    params["vertex_normals"] = floats(normals)
    params["vertex_texcoords"] = floats(uvs)
    params["faces"] = uints(faces)
    params.update()
    return mesh


def bitmap(mi, image: np.ndarray, filter_type: str) -> dict:
    return {"type": "bitmap", "bitmap": mi.Bitmap(np.ascontiguousarray(image, np.float32)),
            "raw": True, "filter_type": filter_type, "wrap_mode": "clamp"}


def sensor_dict(scene: Scene, size: tuple[int, int], spp: int, crop=None) -> dict:
    """The camera; ``crop`` (x, y, width, height) renders only that rectangle of the image."""
    import mitsuba as mi

    cam = scene.camera
    film = {"type": "hdrfilm", "width": int(size[0]), "height": int(size[1]),
            "rfilter": {"type": "box"}, "pixel_format": "rgb"}
    if crop is not None:
        film.update(crop_offset_x=int(crop[0]), crop_offset_y=int(crop[1]),
                    crop_width=int(crop[2]), crop_height=int(crop[3]))
    return {
        "type": "perspective", "fov": cam.fov_deg, "fov_axis": "y",
        "near_clip": 1e-3, "far_clip": 1e5,
        "to_world": mi.ScalarTransform4f().look_at(origin=list(cam.position),
                                                   target=list(cam.target), up=list(cam.up)),
        "film": film,
        # stratified over each pixel and, dimension by dimension, over the path's choices
        "sampler": {"type": "multijitter", "sample_count": int(spp)},
    }


def multijitter_count(n: int) -> int:
    """The samples the ``multijitter`` sampler takes when asked for ``n`` (at least 1): a grid
    of floor(sqrt n) x ceil(n / floor(sqrt n)) strata, so 32 becomes 35 and 36 stays 36."""
    rows = max(1, math.isqrt(max(1, int(n))))
    return rows * -(-max(1, int(n)) // rows)


def half_samples(spp: int) -> int:
    """Camera samples per pixel of each half of a view asked for ``spp`` in all: ``spp / 2``
    rounded up, then up to a count the stratified sampler takes whole (``multijitter_count``),
    so that both halves together draw at least ``spp``."""
    return multijitter_count(-(-max(1, int(spp)) // 2))


def medium_dict(scene: Scene) -> dict | None:
    sigma = [float(s) for s in scene.water.absorption]
    if max(sigma) <= 0.0:
        return None
    # Mitsuba reads an "rgb" value as a reflectance in [0, 1]: the coefficients go in as
    # their shares of the largest, which becomes the medium's scale (1/m)
    largest = max(sigma)
    return {"type": "homogeneous", "albedo": 0.0, "scale": largest,
            "sigma_t": {"type": "rgb", "value": [s / largest for s in sigma]}}


def build_scene(scene: Scene, parts: list[Part], flavour: str, *, size, spp: int,
                max_depth: int, water_resolution: int, albedo_textures: dict[str, np.ndarray],
                emission_textures: dict[str, np.ndarray] | None = None,
                water_geometry=None) -> Handles:
    """Load one flavour (``hybrid``, ``plain`` or ``solids``) of the scene into Mitsuba.

    ``albedo_textures`` maps part names to (h, w, 3) albedo images (parts without a pattern
    may be missing: their constant albedo is used); ``emission_textures`` maps part names to
    (h, w, 3) emitted radiance (hybrid only); ``water_geometry`` is the water's
    ``scene.geometry.water_mesh`` at ``water_resolution`` when the caller has it already.
    """
    import mitsuba as mi

    handles = Handles(scene=None)
    items: dict[str, object] = {"type": "scene"}
    if flavour == "tracer":
        merged = merge_parts(parts)
        props = mi.Properties()
        props["bsdf"] = mi.load_dict({"type": "diffuse"})
        handles.receivers = make_mesh(mi, "receivers", *merged[:4], props)
        handles.face_part = merged[4]
        items["receivers"] = handles.receivers
    for part in parts if flavour != "tracer" else []:
        material = scene.material(part.material)
        if part.name in albedo_textures:
            reflectance = bitmap(mi, albedo_textures[part.name], "nearest")
        else:
            reflectance = {"type": "rgb", "value": list(material.albedo)}
        props = mi.Properties()
        props["bsdf"] = mi.load_dict({"type": "diffuse", "reflectance": reflectance})
        emission, power = None, 0.0
        if flavour != "solids" and emission_textures and part.name in emission_textures:
            texture = emission_textures[part.name]
            emission = bitmap(mi, texture, "bilinear")
            power = float(np.mean(texture)) * math.pi * part_area(part)
        elif flavour != "solids" and max(material.emission) > 0.0:
            emission = {"type": "rgb", "value": list(material.emission)}
            power = float(np.mean(material.emission)) * math.pi * part_area(part)
        if emission is not None:
            props["emitter"] = mi.load_dict({"type": "area", "radiance": emission,
                                             "sampling_weight": stable_weight(power)})
        mesh = make_mesh(mi, part.name, part.positions, part.normals, part.normalised_uvs(),
                         part.faces, props)
        handles.parts[part.name] = mesh
        items[part.name] = mesh
    if flavour != "solids":
        water = water_geometry
        if water is None:
            water = water_mesh(scene.water, scene.pool, water_resolution)
        props = mi.Properties()
        props["bsdf"] = mi.load_dict({"type": "dielectric", "int_ior": float(scene.water.ior),
                                      "ext_ior": 1.0})
        medium = medium_dict(scene)
        if medium is not None:
            handles.medium = mi.load_dict(medium)
            props["interior"] = handles.medium
        handles.water = make_mesh(mi, "water", water.positions, water.normals, water.uvs,
                                  water.faces, props)
        items["water"] = handles.water
        area = sum(part_area(p) for p in parts)
        items["sky"] = {"type": "constant",
                        "radiance": {"type": "rgb", "value": list(scene.sky.radiance)},
                        "sampling_weight": stable_weight(math.pi * area
                                                         * float(np.mean(scene.sky.radiance)))}
        weight = max(float(np.mean(scene.sun.irradiance)) * scene.sun.direction[1] * area, 1e-6)
        if flavour == "plain":
            items["sun"] = sun_dict(scene, weight)
        items["integrator"] = {"type": "volpath", "max_depth": int(max_depth), "rr_depth": RR_DEPTH}
        items["sensor"] = sensor_dict(scene, size, spp)
    handles.scene = mi.load_dict(items)
    if flavour == "tracer":
        from reference.heightfield import WaterGrid  # heavy: Dr.Jit

        handles.water_grid = WaterGrid.build(handles.water)
        handles.receiver_scene = mi.load_dict({"type": "scene",
                                               "receivers": handles.receivers})
    return handles


def stable_weight(power: float) -> float:
    """An emitter sampling weight rounded to a power of two: weights end up in the compiled
    kernels, so rounding lets renders of the same scene reuse them across runs and seeds."""
    return float(2.0 ** round(math.log2(max(power, 1e-6))))


def merge_parts(parts: list[Part]):
    """All parts in one mesh (positions, normals, normalised uvs, faces, part index per face),
    so that the light tracer's rays meet two shapes, not one per part."""
    positions, normals, uvs, faces, owner, offset = [], [], [], [], [], 0
    for i, part in enumerate(parts):
        positions.append(part.positions)
        normals.append(part.normals)
        uvs.append(part.normalised_uvs())
        faces.append(part.faces + offset)
        owner.append(np.full(len(part.faces), i, np.uint32))
        offset += len(part.positions)
    return (np.concatenate(positions), np.concatenate(normals), np.concatenate(uvs),
            np.concatenate(faces), np.concatenate(owner))


def part_area(part: Part) -> float:
    p = part.positions[part.faces]
    return float(0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=-1)
                 .sum())


def sun_dict(scene: Scene, weight: float) -> dict:
    """The plain render's sun: a far sphere of the sun's angular radius. The sphere hides the
    sky behind it, which the hybrid's sky (constant in every direction) does not, so its
    radiance carries the sky's too: both renders then see the same sky and the same sun."""
    sun = scene.sun
    direction = np.asarray(sun.direction, np.float64)
    alpha = sun.angular_radius
    radiance = [float(e) for e in sun_disk_radiance(sun.irradiance, alpha)
                + np.asarray(scene.sky.radiance, np.float64)]
    return {"type": "sphere", "center": list(direction * SUN_DISTANCE),
            "radius": SUN_DISTANCE * math.sin(alpha),
            "emitter": {"type": "area", "sampling_weight": weight,
                        "radiance": {"type": "rgb", "value": radiance}}}
