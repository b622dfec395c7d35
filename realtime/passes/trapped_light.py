"""Pass 0, trapped light (only with a variant that declares the need ``trapped_light``, the
``enclosure`` trapping; ``realtime.variants``): the irradiance that the still surface sends
back down onto the pool's floor and walls, solved once per scene in numpy
(``realtime.trapping``) and uploaded as one small float texture. The floor's patches come
first, then those of the -x, +x, -z and +z walls, each block row by row; ``trapped_block``
says where each block starts and how many rows and columns it has.

The light is that of the still surface, so it does not change from frame to frame: the pass
does its work in ``setup`` and nothing per frame."""

from __future__ import annotations

import numpy as np

from realtime.passes.base import Frame, Pass
from realtime.trapping import trapped_light
from realtime.variants import pipeline_needs


def trapped_light_atlas(light) -> tuple[np.ndarray, np.ndarray]:
    """(rows, width, 3) float32 texture of every block's indirect irradiance, and (5, 4) the
    blocks' (first row, rows, columns, 0)."""
    blocks = (light.floor_indirect,) + tuple(light.walls_indirect)
    width = max(b.shape[1] for b in blocks)
    atlas = np.zeros((sum(b.shape[0] for b in blocks), width, 3), np.float32)
    table, row = np.zeros((5, 4), np.float32), 0
    for i, block in enumerate(blocks):
        rows, cols = block.shape[:2]
        atlas[row:row + rows, :cols] = block
        table[i] = (row, rows, cols, 0)
        row += rows
    return atlas, table


class TrappedLightPass(Pass):
    name = "trapped_light"
    writes = ("trapped_light",)

    @classmethod
    def used(cls, variants: dict[str, str]) -> bool:
        return pipeline_needs(variants, "trapped_light")

    def setup(self, frame: Frame) -> None:
        import moderngl

        scene = frame.gpu.scene
        light = trapped_light(scene)
        atlas, table = trapped_light_atlas(light)
        # texture row 0 is the array's row 0 (texture coordinates address it directly)
        texture = frame.ctx.texture((atlas.shape[1], atlas.shape[0]), 3, atlas.tobytes(),
                                    dtype="f4")
        texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        texture.repeat_x = texture.repeat_y = False
        frame.textures["trapped_light"] = texture
        frame.matrices["trapped_block"] = table
        frame.matrices["trapped_heights"] = (light.floor, light.level)

    def run(self, frame: Frame) -> None:
        return None
