"""The wave model: a sum of "polysines" (directional and circular), with analytic gradients.

For wave i with amplitude A, wavelength lam (kappa = 2 pi / lam), speed c (omega = kappa c),
peak power k >= 1, phase speed psi and phase offset phi, at horizontal position p = (x, z):

    s(p)  = D . p                   (directional, unit D)   or   |p - C|   (circular, centre C)
    theta = kappa s(p) - omega t    (waves travel towards +s)
    m(t)  = (cos(psi t + phi) + 3) / 4          (fades the wave in and out, range [0.5, 1])
    W     = 2 A (((sin theta + 1) / 2)^k - 1/2) m(t)
    dW    = A k kappa ((sin theta + 1) / 2)^(k - 1) cos theta  grad(s)  m(t)

with grad(s) = D, or (p - C) / |p - C| for a circular wave (0 at its centre). The peak power
sharpens the crests (k = 1 is a plain sine of amplitude A). The water height is
``level + sum(W)`` and the normal ``normalize(-dW/dx, 1, -dW/dz)`` (y up).

The GLSL twin of this file is ``realtime/shaders/lib/waves.glsl``; a test holds them together.
All functions take and return plain float64 arrays that broadcast against each other.
"""

from __future__ import annotations

import numpy as np

from scene.model import Wave


def _phase_and_slope(wave: Wave, x: np.ndarray, z: np.ndarray):
    """Return s(p) and the two components of grad(s) for one wave."""
    if wave.kind == "directional":
        dx, dz = wave.direction
        s = dx * x + dz * z
        return s, np.full_like(s, dx), np.full_like(s, dz)
    cx, cz = wave.center
    rx, rz = x - cx, z - cz
    s = np.hypot(rx, rz)
    safe = np.where(s > 0.0, s, 1.0)
    return s, np.where(s > 0.0, rx / safe, 0.0), np.where(s > 0.0, rz / safe, 0.0)


def _modulation(wave: Wave, t: float) -> float:
    return (np.cos(wave.phase_speed * t + wave.phase_offset) + 3.0) / 4.0


def _theta(wave: Wave, s: np.ndarray, t: float) -> np.ndarray:
    kappa = 2.0 * np.pi / wave.wavelength
    return kappa * s - kappa * wave.speed * t


def wave_height(waves, x, z, t: float) -> np.ndarray:
    """Sum of W_i at (x, z) and time t, relative to the water level (metres)."""
    x, z = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(z, np.float64))
    total = np.zeros_like(x)
    for wave in waves:
        s, _, _ = _phase_and_slope(wave, x, z)
        crest = (np.sin(_theta(wave, s, t)) + 1.0) / 2.0
        total += 2.0 * wave.amplitude * (crest**wave.peak_power - 0.5) * _modulation(wave, t)
    return total


def wave_gradient(waves, x, z, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Analytic (dW/dx, dW/dz) of the summed waves."""
    x, z = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(z, np.float64))
    gx, gz = np.zeros_like(x), np.zeros_like(x)
    for wave in waves:
        s, sx, sz = _phase_and_slope(wave, x, z)
        theta = _theta(wave, s, t)
        crest = (np.sin(theta) + 1.0) / 2.0
        kappa = 2.0 * np.pi / wave.wavelength
        scale = (
            wave.amplitude * wave.peak_power * kappa
            * crest ** (wave.peak_power - 1.0) * np.cos(theta) * _modulation(wave, t)
        )
        gx += scale * sx
        gz += scale * sz
    return gx, gz


def surface_height(water, x, z) -> np.ndarray:
    """Absolute height y of the water surface of a ``Water`` at (x, z)."""
    return water.level + wave_height(water.waves, x, z, water.time)


def surface_normal(water, x, z) -> np.ndarray:
    """Unit normals (..., 3) of the water surface, pointing up."""
    gx, gz = wave_gradient(water.waves, x, z, water.time)
    n = np.stack([-gx, np.ones_like(gx), -gz], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)
