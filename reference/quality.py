"""Quality presets of the reference: samples, photons, mesh and texture resolutions.

``preview`` is for tests and the default study, ``standard`` for single renders, ``paper`` for
figures: each step up spends more samples, photons and resolution for less noise. Any field
can be overridden with ``dataclasses.replace``. Example::

    q = preset("preview")
    q.spp, q.photons            # (16, 4194304)
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from reference.errors import ReferenceUserError


@dataclass(frozen=True)
class Quality:
    name: str
    spp: int  # samples per pixel of the view (two halves of spp / 2 rounded up, then up to a
    # whole grid of strata, floor(sqrt n) x ceil(n / floor(sqrt n)): 36 per half is 6 x 6)
    term_spp: int  # samples per pixel of the reflection and refraction terms (two halves)
    photons: int  # light-traced sun paths
    water_resolution: int  # quads per side of the water mesh
    caustic_texels_per_metre: float
    albedo_texels_per_metre: float
    shadow_rays: int  # per pixel, over the sun's disk
    max_depth: int  # path length of the view and of the terms' paths
    max_bounces: int = 8  # specular interactions of a photon
    # camera samples per pixel (two halves) added where the view is noisiest
    # (reference.adaptive): the rectangle of the highest relative error of the first pass
    adaptive_spp: int = 0
    max_texture_side: int = 2048

    def as_dict(self) -> dict:
        return asdict(self)


PRESETS = {
    "preview": Quality("preview", spp=16, term_spp=16, photons=1 << 22, water_resolution=256,
                       caustic_texels_per_metre=16.0, albedo_texels_per_metre=64.0,
                       shadow_rays=4, max_depth=16),
    "standard": Quality("standard", spp=72, term_spp=24, photons=1 << 26,
                        water_resolution=1024, caustic_texels_per_metre=32.0,
                        albedo_texels_per_metre=128.0, shadow_rays=8, max_depth=12,
                        adaptive_spp=32),
    "paper": Quality("paper", spp=512, term_spp=256, photons=1 << 28, water_resolution=2048,
                     caustic_texels_per_metre=96.0, albedo_texels_per_metre=256.0,
                     shadow_rays=32, max_depth=24),
}


def preset(name: str) -> Quality:
    if name not in PRESETS:
        raise ReferenceUserError(f"unknown quality {name!r}; use one of {', '.join(PRESETS)}")
    return PRESETS[name]
