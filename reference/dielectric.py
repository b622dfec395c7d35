"""The water's surface as a smooth dielectric interface, in Dr.Jit (exact unpolarized Fresnel).

One formula for the light tracer, the view integrator and the glint, the same as
``scene.optics.fresnel_dielectric`` in numpy (a test holds them together). A ray of unit
direction ``d`` meets the surface with shading normal ``n`` (pointing into the air); ``ior`` is
the water's index (the air's is 1). Entering (d . n < 0) the relative index is 1 / ior, leaving
it is ior. Past the critical angle (sin^2 theta_t >= 1) all light is reflected. Radiance that
crosses into a medium of index n_t from one of n_i is scaled by (n_t / n_i)^2 (it is squeezed
into a smaller solid angle): ``radiance_scale`` is that factor for a *camera-side* path, whose
radiance flows the other way, (n_i / n_t)^2. Example::

    face = interface(ray.d, shading_normal, 1.333)
    new_d = dr.select(u < face.fresnel, face.reflected, face.refracted)
"""

from __future__ import annotations

from dataclasses import dataclass

import drjit as dr  # imported after reference.backend.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi


@dataclass
class Interface:
    fresnel: mi.Float  # exact unpolarized reflectance, 1 under total internal reflection
    reflected: mi.Vector3f  # mirror direction (unit)
    refracted: mi.Vector3f  # Snell direction (unit; meaningless under total reflection)
    entering: mi.Bool  # the ray comes from the air
    radiance_scale: mi.Float  # (n_i / n_t)^2 for the refracted branch of a camera path


def interface(d: mi.Vector3f, n: mi.Vector3f, ior: float) -> Interface:
    cos_i = -dr.dot(d, n)
    entering = cos_i > 0.0
    n_f = mi.Vector3f(dr.select(entering, n, -n))  # normal on the incident side
    c = dr.abs(cos_i)
    ratio = dr.select(entering, 1.0 / ior, ior)  # n_i / n_t
    sin_t2 = ratio * ratio * (1.0 - c * c)
    cos_t = dr.safe_sqrt(1.0 - sin_t2)
    eta = 1.0 / ratio
    r_s = (c - eta * cos_t) / (c + eta * cos_t)
    r_p = (eta * c - cos_t) / (eta * c + cos_t)
    fresnel = dr.select(sin_t2 >= 1.0, 1.0, 0.5 * (r_s * r_s + r_p * r_p))
    reflected = dr.normalize(d + 2.0 * c * n_f)
    refracted = dr.normalize(ratio * d + (ratio * c - cos_t) * n_f)
    return Interface(fresnel, reflected, refracted, entering, ratio * ratio)
