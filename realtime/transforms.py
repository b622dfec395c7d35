"""Camera and light matrices (numpy float64, column vectors: clip = M @ [x, y, z, 1]).

OpenGL conventions: the camera looks along -z in eye space, clip depth in [-1, 1].
``camera_matrices`` gives the scene camera; ``sun_matrices`` an orthographic view along the
sun's rays fitted around a set of points; ``mirror_y`` reflects about the plane y = level.

Example::

    view, proj, near, far = camera_matrices(scene.camera, (512, 512), bounds)
"""

from __future__ import annotations

import math

import numpy as np


def look_at(eye, target, up) -> np.ndarray:
    eye, target, up = (np.asarray(v, np.float64) for v in (eye, target, up))
    forward = target - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = right, true_up, -forward
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_y: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / math.tan(fov_y / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def orthographic(left, right, bottom, top, near, far) -> np.ndarray:
    m = np.eye(4)
    m[0, 0], m[1, 1], m[2, 2] = 2 / (right - left), 2 / (top - bottom), -2 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m


def mirror_y(level: float) -> np.ndarray:
    """Reflection about the horizontal plane y = level."""
    m = np.eye(4)
    m[1, 1], m[1, 3] = -1.0, 2.0 * level
    return m


def camera_matrices(camera, size, bounds: np.ndarray):
    """(view, projection, near, far) for a camera; near/far enclose the (8, 3) ``bounds``."""
    view = look_at(camera.position, camera.target, camera.up)
    corners = np.c_[bounds, np.ones(len(bounds))] @ view.T
    far = max(float(-corners[:, 2].min()) * 1.05, 1.0)
    near = max(far * 1e-4, 0.01)
    proj = perspective(camera.fov, size[0] / size[1], near, far)
    return view, proj, near, far


def sun_matrices(direction, points: np.ndarray) -> np.ndarray:
    """Orthographic view-projection looking down the sun's rays, tight around ``points``."""
    d = np.asarray(direction, np.float64)
    centre = points.mean(axis=0)
    up = (0.0, 0.0, 1.0) if abs(d[1]) > 0.99 else (0.0, 1.0, 0.0)
    view = look_at(centre + d, centre, up)
    p = np.c_[points, np.ones(len(points))] @ view.T
    lo, hi = p[:, :3].min(axis=0), p[:, :3].max(axis=0)
    pad = 1e-3 * float(np.max(hi - lo))
    proj = orthographic(lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad,
                        -hi[2] - pad, -lo[2] + pad)
    return proj @ view


def box_corners(lo, hi) -> np.ndarray:
    lo, hi = np.asarray(lo, np.float64), np.asarray(hi, np.float64)
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                     for z in (lo[2], hi[2])])
