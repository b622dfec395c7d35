"""Exact and approximate optics of a smooth dielectric interface, in numpy.

Conventions: directions are unit vectors in arrays of shape (..., 3); ``incident`` points
*towards* the surface (along the travelling light), ``normal`` is on the incident side or the
other (the functions orient it themselves); ``eta`` is n_transmitted / n_incident (1.333 from
air into water, 1 / 1.333 from water into air). Angles of incidence are given by their cosine.

The GLSL twin of these helpers is ``realtime/shaders/lib/optics.glsl``.
"""

from __future__ import annotations

import numpy as np


def fresnel_dielectric(cos_incident, eta) -> np.ndarray:
    """Unpolarized Fresnel reflectance (mean of s and p) of a smooth dielectric.

    Returns 1 for total internal reflection (when sin(theta_t) = sin(theta_i) / eta > 1).
    """
    cos_i = np.clip(np.abs(np.asarray(cos_incident, np.float64)), 0.0, 1.0)
    eta = np.asarray(eta, np.float64)
    sin_t2 = (1.0 - cos_i**2) / eta**2
    total = sin_t2 >= 1.0
    # past the critical angle R is 1 and cos_t is 0, and so is cos_i at grazing incidence:
    # there cos_t is taken as 1 so that the formulas, whose value those lanes do not use,
    # divide by a positive number
    cos_t = np.where(total, 1.0, np.sqrt(np.clip(1.0 - sin_t2, 0.0, 1.0)))
    r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return np.where(total, 1.0, 0.5 * (r_s**2 + r_p**2))


def fresnel_schlick(cos_incident, eta) -> np.ndarray:
    """Schlick's approximation R0 + (1 - R0)(1 - cos)^5, using the cosine on the denser side
    when light leaves it (and 1 past the critical angle), as is usual."""
    cos_i = np.clip(np.abs(np.asarray(cos_incident, np.float64)), 0.0, 1.0)
    eta = np.asarray(eta, np.float64)
    r0 = ((eta - 1.0) / (eta + 1.0)) ** 2
    sin_t2 = (1.0 - cos_i**2) / eta**2
    cos_t = np.sqrt(np.clip(1.0 - sin_t2, 0.0, 1.0))
    cos = np.where(eta < 1.0, cos_t, cos_i)
    return np.where(sin_t2 >= 1.0, 1.0, r0 + (1.0 - r0) * (1.0 - cos) ** 5)


def fresnel_dot_product(view, normal) -> np.ndarray:
    """The report's factor F = dot(view, normal), clamped to [0, 1].

    ``view`` points from the surface to the eye. F weights the *refraction* and 1 - F the
    reflection, so 1 - F is the approximation's reflectance.
    """
    return np.clip(np.sum(np.asarray(view) * np.asarray(normal), axis=-1), 0.0, 1.0)


def reflect(incident, normal) -> np.ndarray:
    """Mirror direction of ``incident`` about the plane of ``normal``."""
    incident, normal = np.asarray(incident, np.float64), np.asarray(normal, np.float64)
    return incident - 2.0 * np.sum(incident * normal, axis=-1, keepdims=True) * normal


def refract(incident, normal, eta) -> tuple[np.ndarray, np.ndarray]:
    """Snell refraction. Returns (direction, total_internal_reflection mask).

    Where light is totally reflected the direction returned is the mirror direction.
    """
    incident, normal = np.asarray(incident, np.float64), np.asarray(normal, np.float64)
    cos_i = -np.sum(incident * normal, axis=-1, keepdims=True)
    normal = np.where(cos_i < 0.0, -normal, normal)
    cos_i = np.abs(cos_i)
    ratio = 1.0 / np.asarray(eta, np.float64)[..., None] if np.ndim(eta) else 1.0 / eta
    sin_t2 = ratio**2 * (1.0 - cos_i**2)
    total = sin_t2[..., 0] >= 1.0
    cos_t = np.sqrt(np.clip(1.0 - sin_t2, 0.0, 1.0))
    refracted = ratio * incident + (ratio * cos_i - cos_t) * normal
    mirrored = incident + 2.0 * cos_i * normal
    return np.where(total[..., None], mirrored, refracted), total


def beer_lambert(absorption, length) -> np.ndarray:
    """Transmittance exp(-sigma_a * l) per channel; ``absorption`` (3,) in 1/m, ``length`` in m."""
    length = np.asarray(length, np.float64)[..., None]
    return np.exp(-np.asarray(absorption, np.float64) * length)


def sun_disk_radiance(irradiance, angular_radius: float) -> np.ndarray:
    """Radiance of a sun disk of uniform radiance and half-angle ``angular_radius`` (rad)
    whose perpendicular irradiance is ``irradiance``: E = L pi sin^2(alpha)."""
    return np.asarray(irradiance, np.float64) / (np.pi * np.sin(angular_radius) ** 2)


def sun_disk_mean_cosine(angular_radius: float) -> float:
    """Mean cosine to the disk's centre over directions uniform (in solid angle) on the sun's
    disk, (1 + cos alpha) / 2: a sampler that weights such directions by E_sun cos must divide
    by it to deliver E_sun at normal incidence (0.27 % at a 6-degree sun, 5e-6 at the real
    one)."""
    return 0.5 * (1.0 + float(np.cos(angular_radius)))
