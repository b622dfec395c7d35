"""The displaced water grid as the traced shaders read it (``lib/water_trace.glsl``): the grid
path's vertex buffer bound as a shader storage buffer, and the grid's layout and height bound
as uniforms. Passes that find water points by tracing rays (the caustic map, the water depth)
call ``bind_water_grid`` before their full-screen draw; the tessellation path rasterises
instead (``traces_water``).

Units: metres. ``water_slab`` bounds the displacement: every wave's W_i lies within
+-A_i m_i(t) <= A_i, so the sum within the sum of the amplitudes (plus a millimetre, so that
rounding never puts a vertex outside it).

Example::

    if traces_water(frame):
        set_uniforms(program, {**frame.gpu.uniforms, **bind_water_grid(frame)})
"""

from __future__ import annotations

SLAB_MARGIN_M = 1e-3
WATER_GRID_BINDING = 0  # the storage-buffer binding lib/water_trace.glsl declares


def traces_water(frame) -> bool:
    """Whether water points are traced (grid path) rather than rasterised (tessellation)."""
    return frame.gpu.geometry == "grid"


def bind_water_grid(frame) -> dict:
    """Bind the displaced grid's vertex buffer and return the uniforms describing it."""
    scene = frame.gpu.scene
    cells = scene.realtime.grid_resolution
    hx, hz = scene.pool.size[0] / 2.0, scene.pool.size[1] / 2.0
    frame.gpu.water_positions.bind_to_storage_buffer(WATER_GRID_BINDING)
    return {"water_grid_cells": cells, "water_grid_origin": (-hx, -hz),
            "water_grid_step": (2.0 * hx / cells, 2.0 * hz / cells),
            "water_slab": sum(abs(w.amplitude) for w in scene.water.waves) + SLAB_MARGIN_M}
