"""The viewer's camera: orbit around a target point or fly freely, and the TOML of a camera.

Angles are radians, lengths metres, in the scene's y-up frame (``scene.conventions``). ``yaw``
turns about +y (0 looks along -z), ``pitch`` is the elevation of the viewing direction
(negative looks down). In ``orbit`` mode the eye sits ``distance`` from ``target`` opposite the
viewing direction, dragging turns it around the target, WASD slides the target; in ``fly``
mode dragging turns the view about the eye and WASD moves the eye. Both modes keep the same
eye and viewing direction when switched, so toggling never jumps.

``camera_toml(camera)`` writes the ``[camera]`` section (position, target, up, fov_deg,
resolution, the keys of ``scene.model.Camera``) with floats in their shortest exact form, so
that pasting it into a scene file loads back the very same camera.

Example::

    rig = OrbitCamera.from_camera(scene.camera)
    rig.orbit(0.1, -0.05)            # radians
    rig.move(forward=1.0, seconds=0.016)
    position, target = rig.eye(), rig.look_at()
    print(camera_toml(scene.camera))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MODES = ("orbit", "fly")
PITCH_LIMIT = math.radians(89.0)  # never straight up or down, where yaw is undefined
MIN_DISTANCE = 0.05  # m


@dataclass
class OrbitCamera:
    target: np.ndarray  # m, the point the orbit turns around (and looked at)
    yaw: float
    pitch: float
    distance: float  # m from target to eye
    mode: str = "orbit"
    speed: float = 2.0  # m/s of WASD motion

    @classmethod
    def from_camera(cls, camera) -> OrbitCamera:
        eye = np.asarray(camera.position, np.float64)
        target = np.asarray(camera.target, np.float64)
        offset = target - eye
        distance = max(float(np.linalg.norm(offset)), MIN_DISTANCE)
        direction = offset / distance
        yaw = math.atan2(direction[0], -direction[2])
        pitch = math.asin(float(np.clip(direction[1], -1.0, 1.0)))
        speed = max(0.5, distance / 3.0)
        return cls(target, yaw, max(-PITCH_LIMIT, min(PITCH_LIMIT, pitch)), distance,
                   speed=speed)

    def direction(self) -> np.ndarray:
        """Unit viewing direction."""
        cp = math.cos(self.pitch)
        return np.array([cp * math.sin(self.yaw), math.sin(self.pitch),
                         -cp * math.cos(self.yaw)])

    def eye(self) -> np.ndarray:
        return self.target - self.distance * self.direction()

    def look_at(self) -> np.ndarray:
        return self.target.copy()

    def orbit(self, d_yaw: float, d_pitch: float) -> None:
        """Turn by these angles: around the target (orbit) or about the eye (fly)."""
        eye = self.eye()
        self.yaw = (self.yaw + d_yaw) % (2.0 * math.pi)
        self.pitch = max(-PITCH_LIMIT, min(PITCH_LIMIT, self.pitch + d_pitch))
        if self.mode == "fly":
            self.target = eye + self.distance * self.direction()

    def zoom(self, factor: float) -> None:
        """Orbit: scale the distance to the target; fly: move along the view by the same."""
        new_distance = max(MIN_DISTANCE, self.distance * factor)
        if self.mode == "fly":
            self.target = self.target + (self.distance - new_distance) * self.direction()
        else:
            self.distance = new_distance

    def move(self, forward: float = 0.0, right: float = 0.0, up: float = 0.0,
             seconds: float = 1.0) -> None:
        """WASD: move by ``speed * seconds`` along the horizontal view direction, its right
        and +y (the target and eye together, so the view direction stays)."""
        heading = np.array([math.sin(self.yaw), 0.0, -math.cos(self.yaw)])
        side = np.array([math.cos(self.yaw), 0.0, math.sin(self.yaw)])
        step = self.speed * seconds
        self.target = self.target + step * (forward * heading + right * side
                                            + up * np.array([0.0, 1.0, 0.0]))

    def toggle_mode(self) -> None:
        self.mode = MODES[(MODES.index(self.mode) + 1) % len(MODES)]


def number(value: float) -> str:
    """A float in its shortest form that reads back exactly (``repr``), always with a point."""
    text = repr(float(value))
    return text if any(c in text for c in ".en") else text + ".0"


def camera_toml(camera) -> str:
    """The ``[camera]`` section of a scene file for ``camera`` (a ``scene.model.Camera``)."""
    def vector(values) -> str:
        return "[" + ", ".join(number(v) for v in values) + "]"

    return "\n".join([
        "[camera]",
        f"position = {vector(camera.position)}",
        f"target = {vector(camera.target)}",
        f"up = {vector(camera.up)}",
        f"fov_deg = {number(camera.fov_deg)}",
        f"resolution = [{int(camera.resolution[0])}, {int(camera.resolution[1])}]",
    ])
