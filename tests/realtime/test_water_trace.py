"""The grid path traces rays against the displaced water grid (lib/water_trace.glsl) instead of
rasterising the grid's triangles: the water points it finds, from the camera (water depth
pass) and from the sun (caustic map), are those the rasteriser keeps for the same grid.

Each test renders a frame, then rasterises the same displaced grid as the tessellation path
still does (water_position.frag.glsl with a depth test) and compares pixel by pixel."""

from __future__ import annotations

import numpy as np
import pytest

from scene import load_scene

pytestmark = pytest.mark.gl

SIZE = 96


def rasterised_water(frame, view_proj, size, solid_depth=None):
    """(positions (h, w, 4), depth (h, w)) of the displaced grid rasterised with view_proj;
    with ``solid_depth`` (a depth texture) the water is depth-tested against it first."""
    import moderngl

    from realtime.passes.base import water_stages
    from realtime.pipeline import read_texture

    ctx = frame.ctx
    colour = ctx.texture(size, 4, dtype="f4")
    depth = ctx.depth_texture(size)
    fbo = ctx.framebuffer(color_attachments=[colour], depth_attachment=depth)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    ctx.enable(moderngl.DEPTH_TEST)
    if solid_depth is not None:  # as the water depth pass did before it traced
        depth_only = ctx.framebuffer(depth_attachment=depth)
        depth_only.use()
        copy = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                              "fragment_shader": "depth_copy.frag.glsl"})
        vao = ctx.vertex_array(copy, [])
        solid_depth.use(location=0)
        copy["refraction_depth"].value = 0
        ctx.depth_func = "1"
        vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"
        vao.release()
        depth_only.release()
        fbo.use()
    program = frame.program(water_stages(frame, "water_position.frag.glsl"))
    frame.gpu.draw_water(program, {"view_proj": view_proj})
    ctx.finish()
    result = read_texture(colour), read_texture(depth)
    for gl_object in (fbo, colour, depth):
        gl_object.release()
    return result


@pytest.fixture(params=["pool", "ocean"])
def pipeline(request, gl):
    from realtime.pipeline import Pipeline
    from realtime.presets import resolve_preset

    built = Pipeline(gl, load_scene(request.param), (SIZE, SIZE), resolve_preset("seed"), "grid")
    built.render()
    yield built
    built.release()


def test_traced_water_points_are_the_rasterised_ones(pipeline):
    from realtime.pipeline import read_texture

    frame = pipeline.frame
    traced = read_texture(frame.textures["water_position"])
    traced_depth = read_texture(frame.textures["water_depth"])
    raster, raster_depth = rasterised_water(frame, frame.matrices["camera_view_proj"],
                                            frame.size, frame.textures["refraction_depth"])
    traced_water, raster_water = traced[..., 3] > 0.5, raster[..., 3] > 0.5
    assert raster_water.mean() > 0.2  # the view shows water
    # Pixels can differ only where an edge passes within rounding of the pixel's centre: the
    # waterline, or a crest seen edge-on at a grazing angle (the ocean's horizon), where the
    # rasteriser's snapped vertices and the ray can pick different crests.
    assert (traced_water != raster_water).mean() < 2e-3
    both = traced_water & raster_water
    gap = np.linalg.norm(traced[..., :3] - raster[..., :3], axis=-1)[both]
    assert np.percentile(gap, 99.9) < 2e-4, np.percentile(gap, 99.9)
    depth_gap = np.abs(traced_depth - raster_depth)[both]
    assert np.percentile(depth_gap, 99.9) < 2e-6, np.percentile(depth_gap, 99.9)


def test_traced_caustic_map_is_the_rasterised_one(pipeline):
    from realtime.pipeline import read_texture

    frame = pipeline.frame
    n = frame.gpu.scene.realtime.caustic_map_size
    traced = read_texture(frame.textures["caustic_map"])
    raster, _ = rasterised_water(frame, frame.matrices["caustic_view_proj"], (n, n))
    traced_water, raster_water = traced[..., 3] > 0.5, raster[..., 3] > 0.5
    assert raster_water.mean() > 0.5
    assert (traced_water != raster_water).mean() < 2e-3
    both = traced_water & raster_water
    # Channel 2 holds the height of the water point the sun sees (m).
    assert np.percentile(np.abs(traced[..., 2] - raster[..., 1])[both], 99.9) < 1e-4
