"""A stand-in for ``reference.render_reference`` in the viewer's reference-job tests: the
real-time buffers of the same scene, with the Fresnel reflectance raised by ``FRESNEL_OFFSET``,
written as a render directory. It runs in the job's spawned process like the real one."""

from __future__ import annotations

from pathlib import Path

FRESNEL_OFFSET = 0.1


def render(scene, out_dir, *, size, quality, seed=0):
    from realtime.render import render_buffers
    from scene.images import write_exr

    if quality == "fail":
        raise ValueError("a renderer that was asked to fail")
    buffers, _ = render_buffers(scene, size=size, warm_frames=1)
    buffers["fresnel"] = buffers["fresnel"] + FRESNEL_OFFSET
    out = Path(out_dir)
    for name, image in buffers.items():
        write_exr(out / f"{name}.exr", image)
