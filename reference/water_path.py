"""``WaterPathIntegrator``: the hybrid view's path tracer, written for one smooth absorbing water.

Mitsuba's ``volpath`` would render the hybrid scene correctly, but two of its random choices
dominate the noise of every water pixel: it picks reflection *or* refraction at the surface
(with probability F, a few per cent: the sky's reflection arrives in a handful of samples) and
it samples the purely absorbing medium by free-flight distances (each path is either absorbed
or not, so the transmittance comes as a coin flip). This integrator removes both, and changes
nothing else:

- **splitting at the first surface**: where the camera ray meets the water it follows *both*
  branches, the mirror ray with weight F and the Snell ray with weight (1 - F) (n_i / n_t)^2
  (radiance is squeezed into a smaller solid angle when it crosses into the denser medium; the
  camera sees it widened again on the way out), F the exact unpolarized Fresnel reflectance of
  ``reference.dielectric``; later crossings choose one branch with probability F, as usual;
- **analytic transmittance**: the water absorbs and does not scatter (albedo 0), so every segment
  inside it multiplies the path weight by exp(-sigma_a t) (``scene.optics.beer_lambert``),
  next-event rays inside it too;
- diffuse receivers as in Mitsuba's ``path``: their ``area`` emitters (all the sunlight that
  reaches them first, light-traced through the water or direct, as albedo / pi * E) and the
  sky are met by BSDF sampling and by emitter sampling, combined by the balance heuristic;
  the dielectric surface blocks shadow rays, so no straight emitter connection crosses it;
- Russian roulette on the path weight after ``rr_depth`` vertices, at most ``max_depth``.

The sun itself is no emitter of the hybrid scene (its light is in the receivers' emission and in
the glint of ``reference.terms``), so no sun path is counted twice. A path starts in the air,
or in the water when ``sample`` is given a medium (the decomposed terms start refracted rays
under the surface). Example::

    integrator = WaterPathIntegrator(handles.water, scene.water, max_depth=12)
    image = mi.render(handles.scene, integrator=integrator, spp=64, seed=0)
"""

from __future__ import annotations

import drjit as dr  # imported after reference.variant.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi

from reference.dielectric import interface
from reference.mitsuba_scene import RR_DEPTH
from scene.model import Water


def shape_key(shape) -> int:
    """The registry id of one Mitsuba shape, which ``si.shape`` compares to in a kernel."""
    return int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(shape))[0])


def _mis(a, b):
    """Balance heuristic weight of a sample of density a against one of density b."""
    return dr.detach(dr.select(a > 0.0, a / (a + b), 0.0))


class WaterPathIntegrator(mi.SamplingIntegrator):
    def __init__(self, water_shape, water: Water, *, max_depth: int, rr_depth: int = RR_DEPTH,
                 split_first: bool = True):
        super().__init__(mi.Properties())
        self.water_key = shape_key(water_shape)
        self.ior = float(water.ior)
        self.sigma = [float(s) for s in water.absorption]
        self.max_depth = int(max_depth)
        self.rr_depth = int(rr_depth)
        self.split_first = bool(split_first)

    def aov_names(self):
        return []

    def to_string(self):
        return f"WaterPathIntegrator[max_depth={self.max_depth}, ior={self.ior}]"

    def sample(self, scene, sampler, ray, medium=None, active=True):
        """Mitsuba's entry point: a path starts in the water when ``medium`` is given."""
        return self.radiance(scene, sampler, ray, medium is not None, active), active, []

    def radiance(self, scene, sampler, ray, in_water: bool, active=True):
        """Radiance (Color3f) along ``ray`` starting in the air or in the water."""
        ray = mi.Ray3f(ray)
        active = mi.Bool(active)
        in_water = mi.Bool(in_water)
        if self.split_first:
            # the Snell branch of the first water crossing (and every path that meets no water
            # first), then the mirror branch of the paths that met it
            refracted = self._trace(scene, sampler, ray, active, in_water, first="refract")
            mirrored = self._trace(scene, sampler, ray, active, in_water, first="reflect")
            return refracted + mirrored
        return self._trace(scene, sampler, ray, active, in_water, first="sample")

    @dr.syntax
    def _trace(self, scene, sampler, ray, active, in_water, first: str):
        """Radiance along ``ray``; ``first`` says what the first water vertex does: ``sample``
        a branch, take only the ``refract`` or only the ``reflect`` branch (weighted by its
        probability; with ``reflect`` a path whose first vertex is not water returns 0)."""
        ctx = mi.BSDFContext()
        sigma = mi.Color3f(self.sigma)
        radiance = mi.Color3f(0.0)
        weight = mi.Color3f(1.0)
        depth = mi.UInt32(0)
        prev_si = dr.zeros(mi.SurfaceInteraction3f)
        prev_pdf = mi.Float(1.0)
        prev_delta = mi.Bool(True)
        ray = mi.Ray3f(ray)
        active = mi.Bool(active)
        inside = mi.Bool(in_water)
        while dr.hint(active, max_iterations=self.max_depth, label="water_path"):
            si = scene.ray_intersect(ray, active)
            valid = active & si.is_valid()
            water = valid & (dr.reinterpret_array(mi.UInt32, si.shape) == self.water_key)
            if first == "reflect":
                active &= (depth > 0) | water
                valid &= active
                water &= active
            # the segment just travelled lay in the water: it absorbs, it does not scatter
            weight *= dr.exp(-sigma * dr.select(valid & inside, si.t, 0.0))

            # emission met by BSDF sampling (receivers' sunlight, the sky when escaping)
            ds = mi.DirectionSample3f(scene, si=si, ref=prev_si)
            em_pdf = scene.pdf_emitter_direction(prev_si, ds, active & ~prev_delta)
            mis = dr.select(prev_delta, 1.0, _mis(prev_pdf, em_pdf))
            emitted = ds.emitter.eval(si, active & ~water)
            radiance += dr.select(active & ~water, weight * mis * emitted, 0.0)

            go_on = valid & (depth + 1 < self.max_depth)
            diffuse = go_on & ~water

            # emitter sampling at diffuse vertices (the water surface blocks shadow rays)
            bsdf = si.bsdf(ray)
            ds_em, em_weight = scene.sample_emitter_direction(si, sampler.next_2d(), True,
                                                              diffuse)
            em_weight *= dr.exp(-sigma * dr.select(inside, ds_em.dist, 0.0))
            value, bsdf_pdf = bsdf.eval_pdf(ctx, si, si.to_local(ds_em.d), diffuse)
            mis_em = dr.select(ds_em.delta, 1.0, _mis(ds_em.pdf, bsdf_pdf))
            lit = diffuse & (ds_em.pdf > 0.0)
            radiance += dr.select(lit, weight * mis_em * value * em_weight, 0.0)
            bs, bsdf_weight = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d(),
                                          diffuse)

            # the water surface: exact Fresnel, total internal reflection included
            face = interface(ray.d, si.sh_frame.n, self.ior)
            u = sampler.next_1d(water)
            reflect = u < face.fresnel
            branch = dr.select(reflect, 1.0, face.radiance_scale)
            if first != "sample":
                at_first = depth == 0
                forced = mi.Bool(first == "reflect")
                reflect = dr.select(at_first, forced, reflect)
                branch = dr.select(at_first, dr.select(forced, face.fresnel,
                                                       (1.0 - face.fresnel)
                                                       * face.radiance_scale), branch)
            new_d = dr.select(water, dr.select(reflect, face.reflected, face.refracted),
                              si.to_world(bs.wo))
            weight *= dr.select(water, mi.Color3f(branch), bsdf_weight)
            inside = dr.select(water, dr.dot(new_d, si.n) < 0.0, inside)
            prev_si = si
            prev_pdf = bs.pdf
            prev_delta = water
            ray = si.spawn_ray(new_d)
            depth += 1

            # Russian roulette on the path weight
            survive = mi.Float(1.0)
            if depth >= self.rr_depth:
                survive = dr.minimum(dr.max(weight), 0.95)
            alive = sampler.next_1d(go_on) < survive
            weight = dr.select(alive, weight / dr.maximum(survive, 1e-8), 0.0)
            active = go_on & alive & (dr.max(weight) > 0.0)
        return radiance
