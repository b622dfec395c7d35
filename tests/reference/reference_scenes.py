"""Small scenes built in code for the reference tests, and the hybrid scene a render makes of
one."""

from __future__ import annotations

from scene.loading import load_scene, scene_from_dict, to_dict


def small_pool(waves: bool = True, absorption=(0.0, 0.0, 0.0), sun_radius_deg: float = 0.267):
    """A 2 m pool, 0.6 m deep, seen from close by; one gentle wave when ``waves``."""
    data = to_dict(load_scene("flat"))
    data["name"] = "small_pool"
    data["pool"].update(size=[2.0, 2.0], floor=-0.6, rim=0.1, deck_width=0.6)
    data["camera"].update(position=[0.0, 1.6, 2.2], target=[0.0, -0.4, 0.0], fov_deg=50.0,
                          resolution=[32, 32])
    data["sun"]["angular_radius_deg"] = sun_radius_deg
    data["water"]["absorption"] = list(absorption)
    data["water"]["waves"] = [{"kind": "directional", "amplitude": 0.02, "wavelength": 0.7,
                               "speed": 0.5, "direction": [1.0, 0.4]}] if waves else []
    return scene_from_dict(data, "small_pool")


def hybrid_scene(scene, size, quality):
    """The hybrid scene of ``render_reference`` with one photon half as its emission."""
    from reference.backend import activate

    activate()
    from reference import light_tracer
    from reference.direct_light import direct_irradiance
    from reference.emission import emission_textures
    from reference.mitsuba_scene import build_scene
    from reference.parts import TexelGrid, albedo_texture, has_pattern, receiver_parts

    q = quality
    parts = receiver_parts(scene)
    cgrids = {p.name: TexelGrid.for_part(p, q.caustic_texels_per_metre) for p in parts}
    egrids = {p.name: TexelGrid.for_part(p, q.albedo_texels_per_metre) for p in parts}
    albedos = {p.name: albedo_texture(scene, p, egrids[p.name]) for p in parts
               if has_pattern(scene, p)}
    common = dict(size=size, spp=q.spp, max_depth=q.max_depth,
                  water_resolution=q.water_resolution, albedo_textures=albedos)
    tracer = build_scene(scene, parts, "tracer", **common)
    caustics = light_tracer.trace_caustics(scene, tracer, parts, cgrids, photons=q.photons)
    direct = {p.name: direct_irradiance(scene, tracer, p, egrids[p.name], rays=4)
              for p in parts}
    emit = emission_textures(scene, parts, cgrids, egrids, albedos, caustics.relative, direct)
    return build_scene(scene, parts, "hybrid", emission_textures=emit, **common)
