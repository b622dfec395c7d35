"""A stand-in for ``reference.render_reference`` in the viewer's reference-job tests: the
real-time buffers of the same scene, with the Fresnel reflectance raised by ``FRESNEL_OFFSET``,
written as a render directory. It runs in the job's spawned process like the real one.

``render_when_released`` renders only once the test creates ``RELEASE_FILE`` in the job's
folder (beside the render directory), so that the test decides how long the job runs."""

from __future__ import annotations

import time
from pathlib import Path

FRESNEL_OFFSET = 0.1
RELEASE_FILE = "release"
HOLD_SECONDS = 120  # a test that never releases its job fails instead of hanging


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


def render_when_released(scene, out_dir, *, size, quality, seed=0):
    release = Path(out_dir).parent / RELEASE_FILE
    deadline = time.monotonic() + HOLD_SECONDS
    while not release.exists():
        if time.monotonic() > deadline:
            raise TimeoutError(f"{release} never appeared")
        time.sleep(0.01)
    render(scene, out_dir, size=size, quality=quality, seed=seed)
