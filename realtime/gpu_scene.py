"""The scene on the GPU: vertex buffers of the shared meshes and the uniform values.

Solids come from ``scene.geometry.solid_meshes`` (interleaved position, normal, uv in metres,
material index); the water is either a vertex grid of ``realtime.grid_resolution`` quads per
side (displaced once per frame by the water surface pass into ``water_positions``) or
``realtime.patches``^2 quad patches for the tessellation stages (displaced in the evaluation
shader at every draw), both over the pool's interior (``scene.geometry.water_grid``).
``scene_uniforms`` packs materials, waves, sun, sky and knobs into the uniform names the
shaders declare.

Example::

    gpu = GpuScene(ctx, scene, geometry="grid")
    gpu.draw_solids(program, uniforms)
"""

from __future__ import annotations

import numpy as np

from realtime.errors import RenderError
from scene.geometry import solid_meshes, water_grid

MAX_WAVES = 16
MAX_MATERIALS = 32
TRIANGLES_PER_DRAW = 16384
GL_PRIMITIVE_RESTART_FIXED_INDEX = 0x8D69
PATTERN_CODES = {None: 0.0, "tiles": 1.0, "checker": 2.0}


def solid_vertices(scene) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(vertices (n, 9) float32, faces (m, 3) int32, material names by index)."""
    names = sorted(scene.materials)
    vertices, faces, offset = [], [], 0
    for mesh in solid_meshes(scene):
        index = np.full((len(mesh.positions), 1), names.index(mesh.material), np.float64)
        vertices.append(np.hstack([mesh.positions, mesh.normals, mesh.uvs, index]))
        faces.append(mesh.faces + offset)
        offset += len(mesh.positions)
    return (np.concatenate(vertices).astype(np.float32),
            np.concatenate(faces).astype(np.int32), names)


def water_grid_vertices(pool, resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """Grid path: ((r + 1)^2, 2) xz vertices and one triangle strip per row of quads (two
    triangles per quad, counter-clockwise from above), rows separated by the restart index -1."""
    x, z = water_grid(pool, resolution)
    xz = np.stack([x, z], -1).reshape(-1, 2).astype(np.float32)
    rows = np.arange(resolution)[:, None]
    columns = np.arange(resolution + 1)[None, :]
    top = rows * (resolution + 1) + columns
    strips = np.stack([top, top + resolution + 1], -1).reshape(resolution, -1)
    restart = np.full((resolution, 1), -1)
    return xz, np.hstack([strips, restart]).ravel().astype(np.int32)


def water_patch_vertices(pool, patches: int) -> np.ndarray:
    """Tessellation path: 4 corners per patch, (patches^2 * 4, 2), counter-clockwise in (x, z)."""
    x, z = water_grid(pool, patches)
    corners = [x[:-1, :-1], x[:-1, 1:], x[1:, 1:], x[1:, :-1]]
    zs = [z[:-1, :-1], z[:-1, 1:], z[1:, 1:], z[1:, :-1]]
    xz = np.stack([np.stack(corners, -1), np.stack(zs, -1)], -1)
    return xz.reshape(-1, 2).astype(np.float32)


def wave_uniforms(water) -> dict:
    if len(water.waves) > MAX_WAVES:
        raise RenderError(f"the real-time renderer takes at most {MAX_WAVES} waves, "
                          f"the scene has {len(water.waves)}")
    a, b, c = (np.zeros((MAX_WAVES, 4)) for _ in range(3))
    for i, w in enumerate(water.waves):
        kappa = 2.0 * np.pi / w.wavelength
        a[i] = (0.0 if w.kind == "directional" else 1.0, w.amplitude, kappa, kappa * w.speed)
        b[i] = (w.peak_power, w.phase_speed, w.phase_offset, 0.0)
        c[i] = (*w.direction, *w.center)
    return {"wave_count": len(water.waves), "wave_a": a, "wave_b": b, "wave_c": c,
            "water_time": water.time, "water_level": water.level}


def material_uniforms(scene, names: list[str]) -> dict:
    if len(names) > MAX_MATERIALS:
        raise RenderError(f"the real-time renderer takes at most {MAX_MATERIALS} materials")
    albedo, second, emission, phong = (np.zeros((MAX_MATERIALS, 4)) for _ in range(4))
    for i, name in enumerate(names):
        m = scene.materials[name]
        p = m.pattern
        albedo[i] = (*m.albedo, PATTERN_CODES[p.kind if p else None])
        second[i] = (*(p.second_albedo if p else m.albedo), p.tile_size if p else 1.0)
        emission[i] = (*m.emission, p.grout_width if p else 0.0)
        phong[i] = (m.specular, m.shininess, m.ambient, 0.0)
    return {"mat_albedo": albedo, "mat_second": second, "mat_emission": emission,
            "mat_phong": phong}


def scene_uniforms(scene, names: list[str]) -> dict:
    rt = scene.realtime
    values = {
        "sun_dir": scene.sun.direction, "sun_irradiance": scene.sun.irradiance,
        "sky_radiance": scene.sky.radiance, "water_ior": scene.water.ior,
        "water_absorption": scene.water.absorption,
        "pool_half": (scene.pool.size[0] / 2.0, scene.pool.size[1] / 2.0),
        "shadow_bias": rt.shadow_bias, "shadow_pcf": rt.shadow_pcf,
        "caustic_sigma": rt.caustic_sigma, "caustic_neighbourhood": rt.caustic_neighbourhood,
        "caustic_gain": rt.caustic_gain, "reflection_strength": rt.reflection_strength,
        "refraction_strength": rt.refraction_strength,
        "refraction_z_power": rt.refraction_z_power,
        "refraction_depth_strength": rt.refraction_depth_strength,
        "refraction_depth_power": rt.refraction_depth_power, "murk_z_power": rt.murk_z_power,
        "murk_z_scale": rt.murk_z_scale, "murk_power": rt.murk_power,
        "murk_depth": rt.murk_depth, "water_colour": rt.water_colour,
        "tessellation_level": float(rt.tessellation_level),
        "model": np.eye(4), "clip_level": -1e30,
    }
    values.update(wave_uniforms(scene.water))
    values.update(material_uniforms(scene, names))
    return values


def set_uniforms(program, values: dict) -> None:
    """Set every uniform the program uses; names it does not declare are skipped."""
    for name, value in values.items():
        if name not in program:
            continue
        member = program[name]
        if isinstance(value, np.ndarray) and value.shape == (4, 4):
            member.write(value.T.astype(np.float32).tobytes())
        elif isinstance(value, np.ndarray):
            member.write(value[: member.array_length].astype(np.float32).tobytes())
        elif isinstance(value, (tuple, list)):
            member.value = tuple(float(v) for v in value)
        else:
            member.value = value


class GpuScene:
    """Vertex buffers of one scene, and vertex arrays cached per program."""

    def __init__(self, ctx, scene, geometry: str):
        self.ctx, self.scene, self.geometry = ctx, scene, geometry
        vertices, faces, self.material_names = solid_vertices(scene)
        self.solid_vbo = ctx.buffer(vertices.tobytes())
        self.solid_ibo = ctx.buffer(faces.tobytes())
        # The same triangles last to first. Shading with depth test "equal" after a depth
        # pre-pass lets every fragment at the nearest depth through and the last one drawn
        # wins; in reverse order that is the first one in the usual order, the one a single
        # pass with "less" keeps (so ties between coplanar surfaces resolve the same way).
        self.solid_ibo_reversed = ctx.buffer(np.ascontiguousarray(faces[::-1]).tobytes())
        rt = scene.realtime
        if geometry == "tessellation":
            self.water_vbo = ctx.buffer(water_patch_vertices(scene.pool, rt.patches).tobytes())
            self.water_ibo = None
            self.water_triangles = 2 * rt.patches**2 * rt.tessellation_level**2
        else:
            xz, strips = water_grid_vertices(scene.pool, rt.grid_resolution)
            self.water_vbo = ctx.buffer(xz.tobytes())
            self.water_ibo = ctx.buffer(strips.tobytes())
            self.water_vertices = len(xz)
            self.water_positions = ctx.buffer(reserve=len(xz) * 12)
            self.water_triangles = 2 * rt.grid_resolution**2
        self.solid_triangles = len(faces)
        self.uniforms = scene_uniforms(scene, self.material_names)
        self._vaos: dict = {}

    def _vao(self, program, kind: str):
        key = (id(program), kind)
        if key not in self._vaos:
            if kind in ("solid", "solid_reversed"):
                content = [(self.solid_vbo, "3f 3f 2f 1f", "in_position", "in_normal",
                            "in_uv", "in_material")]
                ibo = self.solid_ibo if kind == "solid" else self.solid_ibo_reversed
                self._vaos[key] = self.ctx.vertex_array(program, content, ibo,
                                                        skip_errors=True)
            elif kind == "grid":
                self._vaos[key] = self.ctx.vertex_array(
                    program, [(self.water_positions, "3f", "in_position")], self.water_ibo)
            else:
                self._vaos[key] = self.ctx.vertex_array(
                    program, [(self.water_vbo, "2f", "in_xz")])
        return self._vaos[key]

    def draw_solids(self, program, uniforms: dict, reversed_order: bool = False) -> None:
        set_uniforms(program, {**self.uniforms, **uniforms})
        self._vao(program, "solid_reversed" if reversed_order else "solid").render()

    def draw_water(self, program, uniforms: dict) -> None:
        import moderngl

        set_uniforms(program, {**self.uniforms, **uniforms})
        if self.geometry == "tessellation":
            self.ctx.patch_vertices = 4
            vao = self._vao(program, "xz")
            # llvmpipe silently drops the end of large tessellated draws: draw in chunks.
            level = self.scene.realtime.tessellation_level
            count = self.scene.realtime.patches**2
            chunk = max(1, TRIANGLES_PER_DRAW // (2 * level * level))
            for first in range(0, count, chunk):
                n = min(chunk, count - first)
                vao.render(moderngl.PATCHES, vertices=4 * n, first=4 * first)
        else:
            self.ctx.enable_direct(GL_PRIMITIVE_RESTART_FIXED_INDEX)
            self._vao(program, "grid").render(moderngl.TRIANGLE_STRIP)
            self.ctx.disable_direct(GL_PRIMITIVE_RESTART_FIXED_INDEX)

    def release(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        buffers = [self.solid_vbo, self.solid_ibo, self.solid_ibo_reversed, self.water_vbo,
                   self.water_ibo, getattr(self, "water_positions", None)]
        for buf in buffers:
            if buf is not None:
                buf.release()
