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
  inside it multiplies the path weight by exp(-sigma_a t) (``scene.optics.beer_lambert``);
- diffuse receivers in the air as in Mitsuba's ``path``: their ``area`` emitters (all the
  sunlight that reaches them first, light-traced through the water or direct, as albedo / pi *
  E) and the sky are met by BSDF sampling and by emitter sampling, combined by the balance
  heuristic; the dielectric surface blocks shadow rays, so no straight emitter connection
  crosses it. Under the water most emitted power (the sky, the sunlit deck) lies behind that
  surface, so an emitter sample there would almost always be blocked: diffuse vertices under
  the water sample the BSDF only, and the emission they meet counts with weight 1;
- Russian roulette after ``rr_depth`` vertices, at most ``max_depth``: a path survives with
  probability min(max(weight) / ``rr_weight``, 0.95) and is divided by it. Its weight is the
  share of its pixel's radiance it can still carry, so a path under the water that keeps a
  tenth or more of it (``RR_WEIGHT``) survives (bar the 5 % that bound its length), where
  roulette on the bare weight would kill those and multiply the survivors, the water's main
  source of noise;
- the camera ray's first intersection is traced once and shared by both branches of the split.

The sun itself is no emitter of the hybrid scene (its light is in the receivers' emission and in
the glint), so no sun path is counted twice. The glint (camera -> water mirror -> sun disk) is
the mirror branch of the split when ``sun`` is given: where that branch escapes the scene
inside the sun's disk it sees the disk's radiance, with weight R, from the same camera samples
as the rest of the view (in the halves of the view, so its noise is in theirs). A path starts
in the air, or in the water when ``sample`` is given a medium (the decomposed terms start
refracted rays under the surface). Example::

    integrator = WaterPathIntegrator(handles.water, scene.water, max_depth=12, sun=scene.sun)
    image = mi.render(handles.scene, integrator=integrator, spp=64, seed=0)
"""

from __future__ import annotations

import math

import drjit as dr  # imported after reference.backend.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi

from reference.dielectric import interface
from reference.mitsuba_scene import RR_DEPTH, RR_WEIGHT
from scene.model import Sun, Water
from scene.optics import sun_disk_radiance


def shape_key(shape) -> int:
    """The registry id of one Mitsuba shape, which ``si.shape`` compares to in a kernel."""
    return int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(shape))[0])


def _start(ray, active, in_water) -> tuple:
    """A path's state before its first vertex: (radiance, weight, depth, previous interaction,
    its BSDF pdf, whether it sampled no emitter (a water vertex, or a diffuse one under the
    water), in the water, ray, active)."""
    return (mi.Color3f(0.0), mi.Color3f(1.0), mi.UInt32(0), dr.zeros(mi.SurfaceInteraction3f),
            mi.Float(1.0), mi.Bool(True), mi.Bool(in_water), mi.Ray3f(ray), mi.Bool(active))


def _mis(a, b):
    """Balance heuristic weight of a sample of density a against one of density b."""
    return dr.detach(dr.select(a > 0.0, a / (a + b), 0.0))


class WaterPathIntegrator(mi.SamplingIntegrator):
    def __init__(self, water_shape, water: Water, *, max_depth: int, rr_depth: int = RR_DEPTH,
                 rr_weight: float = RR_WEIGHT, split_first: bool = True, sun: Sun | None = None):
        super().__init__(mi.Properties())
        self.water_key = shape_key(water_shape)
        self.ior = float(water.ior)
        self.sigma = [float(s) for s in water.absorption]
        self.max_depth = int(max_depth)
        self.rr_depth = int(rr_depth)
        self.rr_weight = float(rr_weight)
        self.split_first = bool(split_first)
        # the glint needs the split (its mirror branch); as (direction, cos alpha, radiance),
        # plain floats (Dr.Jit values made here would change the kernels' hashes)
        self.sun = None
        if sun is not None and self.split_first:
            self.sun = ([float(c) for c in sun.direction], float(math.cos(sun.angular_radius)),
                        [float(c) for c in sun_disk_radiance(sun.irradiance,
                                                             sun.angular_radius)])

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
        first_hit = scene.ray_intersect(ray, active)  # shared by both branches of the split
        if self.split_first:
            # the Snell branch of the first water crossing (and every path that meets no water
            # first), then the mirror branch of the paths that met it
            refracted = self._trace(scene, sampler, ray, first_hit, active, in_water, "refract")
            mirrored = self._trace(scene, sampler, ray, first_hit, active, in_water, "reflect")
            return refracted + mirrored
        return self._trace(scene, sampler, ray, first_hit, active, in_water, "sample")

    @dr.syntax
    def _trace(self, scene, sampler, ray, first_hit, active, in_water, first: str):
        """Radiance along ``ray``, whose first intersection is ``first_hit``; ``first`` says
        what the first water vertex does: ``sample`` a branch, take only the ``refract`` or
        only the ``reflect`` branch (weighted by its probability; with ``reflect`` a path whose
        first vertex is not water returns 0)."""
        (radiance, weight, depth, prev_si, prev_pdf, no_nee, inside, ray,
         active) = _start(ray, active, in_water)
        while dr.hint(active, max_iterations=self.max_depth, label="water_path"):
            # the first vertex is the shared first hit (no lane traces at depth 0)
            si = scene.ray_intersect(ray, active & (depth > 0))
            si = dr.select(depth == 0, first_hit, si)
            (radiance, weight, depth, prev_si, prev_pdf, no_nee, inside, ray,
             active) = self._vertex(scene, sampler, si, (radiance, weight, depth, prev_si,
                                                         prev_pdf, no_nee, inside,
                                                         ray, active), first)
        return radiance

    def _vertex(self, scene, sampler, si, path: tuple, branch_rule: str) -> tuple:
        """One vertex of ``path`` (the tuple of ``_start``) at its intersection ``si``:
        emission met, emitter sampling, the next direction and Russian roulette; returns the
        path's new state."""
        ctx = mi.BSDFContext()
        sigma = mi.Color3f(self.sigma)
        radiance, weight, depth, prev_si, prev_pdf, no_nee, inside, ray, active = path
        valid = active & si.is_valid()
        water = valid & (dr.reinterpret_array(mi.UInt32, si.shape) == self.water_key)
        if branch_rule == "reflect":
            active &= (depth > 0) | water
            valid &= active
            water &= active
        # the segment just travelled lay in the water: it absorbs, it does not scatter
        weight = weight * dr.exp(-sigma * dr.select(valid & inside, si.t, 0.0))

        # emission met by BSDF sampling (receivers' sunlight, the sky when escaping), weighted
        # against emitter sampling where the previous vertex did that (``no_nee``: it did not)
        ds = mi.DirectionSample3f(scene, si=si, ref=prev_si)
        emitted = ds.emitter.eval(si, active & ~water)
        # the emitter's density is asked for only where the hit emits: a part's emitter whose
        # texture is all zero in this photon half (lit in the other half only) has no density,
        # Mitsuba's texture pdf being texel value / texture sum = 0 / 0 there, and a zero
        # emission needs no weight
        em_pdf = scene.pdf_emitter_direction(prev_si, ds,
                                             active & ~no_nee & (dr.max(emitted) > 0.0))
        mis = dr.select(no_nee, 1.0, _mis(prev_pdf, em_pdf))
        radiance = radiance + dr.select(active & ~water, weight * mis * emitted, 0.0)
        if self.sun is not None and branch_rule == "reflect":
            # the glint: the mirror branch of the first crossing that escapes inside the sun's
            # disk sees the sun (no emitter of the hybrid scene), with weight R
            sun_dir, cos_alpha, sun_radiance = self.sun
            glint = (active & ~valid & (depth == 1)
                     & (dr.dot(ray.d, mi.Vector3f(sun_dir)) >= cos_alpha))
            radiance += dr.select(glint, weight * mi.Color3f(sun_radiance), 0.0)

        go_on = valid & (depth + 1 < self.max_depth)
        diffuse = go_on & ~water
        # emitter sampling at diffuse vertices in the air only: the water surface blocks
        # shadow rays, and most of the emitters' power (the deck, the sky) lies above it, so
        # under water almost every shadow ray would be blocked; there the emission is met by
        # BSDF sampling alone (with weight 1, see ``no_nee`` above)
        nee = diffuse & ~inside

        bsdf = si.bsdf(ray)
        ds_em, em_weight = scene.sample_emitter_direction(si, sampler.next_2d(), True, nee)
        value, bsdf_pdf = bsdf.eval_pdf(ctx, si, si.to_local(ds_em.d), nee)
        mis_em = dr.select(ds_em.delta, 1.0, _mis(ds_em.pdf, bsdf_pdf))
        lit = nee & (ds_em.pdf > 0.0)
        radiance += dr.select(lit, weight * mis_em * value * em_weight, 0.0)
        bs, bsdf_weight = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d(), diffuse)

        # the water surface: exact Fresnel, total internal reflection included
        face = interface(ray.d, si.sh_frame.n, self.ior)
        reflect = sampler.next_1d(water) < face.fresnel
        branch = dr.select(reflect, 1.0, face.radiance_scale)
        if branch_rule != "sample":
            at_first = depth == 0
            forced = mi.Bool(branch_rule == "reflect")
            reflect = dr.select(at_first, forced, reflect)
            branch = dr.select(at_first, dr.select(forced, face.fresnel,
                                                   (1.0 - face.fresnel) * face.radiance_scale),
                               branch)
        new_d = dr.select(water, dr.select(reflect, face.reflected, face.refracted),
                          si.to_world(bs.wo))
        weight *= dr.select(water, mi.Color3f(branch), bsdf_weight)
        inside = dr.select(water, dr.dot(new_d, si.n) < 0.0, inside)
        depth = depth + 1

        # Russian roulette on the path weight
        survive = dr.select(depth >= self.rr_depth,
                            dr.minimum(dr.max(weight) / self.rr_weight, 0.95), 1.0)
        alive = sampler.next_1d(go_on) < survive
        weight = dr.select(alive, weight / dr.maximum(survive, 1e-8), 0.0)
        active = go_on & alive & (dr.max(weight) > 0.0)
        return (radiance, weight, depth, si, bs.pdf, water | ~nee, inside, si.spawn_ray(new_d),
                active)
