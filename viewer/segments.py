"""The demonstration video's walk-through as one table of plain data, and its bookkeeping.

``SEGMENTS`` lists the techniques of the 2014 report in the order the report builds them up:
plain Phong solids, the displaced waves (against the normal-mapped quad), the planar reflection,
the du/dv refraction, the Fresnel weight, the murk, the caustic map, the caustics it puts on the
receivers, the shadow map with its acne / peter-panning trade-off, the final image, and the
closing comparison with the physically based reference. Each segment has a caption (the
technique's name and one line of what it does), a share of the video's length and one or more
steps; a step names what is drawn: a ``LiveView`` view (``viewer.live.VIEWS``) or ``solids``
(the scene shaded without its water), the variants (a preset and per-effect names) and scene
overrides (``--set`` keys). ``Orbit`` is the camera's slow move: degrees of azimuth about the
scene camera's look-at, relative to the scene's own camera, over the segment.

Example::

    chosen = choose_segments("phong,fresnel")      # Segment objects, table order
    frame_counts(chosen, 48)                       # [24, 24]
    camera_on_orbit(scene.camera, Orbit(0, 30), 0.5)   # (position, look_at) half-way
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scene.errors import UserError

SOLIDS = "solids"  # the scene shaded without its water: the plain Phong view
COMPARISON = "comparison"  # the closing real-time | reference | error segment


class SegmentError(UserError):
    """A ``--segments`` list naming no or unknown segments, or too few frames for them."""


@dataclass(frozen=True)
class Orbit:
    """Azimuth (degrees, about the vertical through the look-at, relative to the scene's
    camera) at the segment's start and end; ``distance_scale`` scales the eye's distance."""

    start_deg: float = 0.0
    end_deg: float = 0.0
    distance_scale: float = 1.0


@dataclass(frozen=True)
class Step:
    label: str  # third caption line ("" for none)
    view: str = "final"
    preset: str = "seed"
    variants: tuple[tuple[str, str], ...] = ()  # (effect, variant) on top of the preset
    sets: tuple[tuple[str, object], ...] = ()  # (scene key, value) overrides
    still_water: bool = False  # every wave's amplitude 0: the water plane at rest


@dataclass(frozen=True)
class Segment:
    name: str
    title: str  # the technique's name
    line: str  # what it does, in one line
    steps: tuple[Step, ...]
    orbit: Orbit
    share: float  # relative length


WIREFRAME_GRID = 48  # a coarser water grid, whose edges stay apart on screen
# The shadow steps: bias as a fraction of the sun's depth range (the scene's default 0.002).
ACNE_BIAS, LARGE_BIAS = 0.0, 0.05

SEGMENTS: tuple[Segment, ...] = (
    Segment("phong", "Phong shading",
            "diffuse + specular sun and ambient sky on the solids; water off, no shadows",
            (Step("", SOLIDS, still_water=True, sets=(("realtime.shadow_bias", 1.0),)),),
            Orbit(-20, -5), 1.0),
    Segment("waves", "Displaced waves",
            "a sum of polysines moves the water grid's vertices (tessellation on a GPU)",
            (Step(f"the displaced grid ({WIREFRAME_GRID} quads per side, to see its edges)",
                  "wireframe", sets=(("realtime.grid_resolution", WIREFRAME_GRID),)),
             Step("displaced grid, shaded", "final"),
             Step("contrast: normal map on a flat quad (geometry=normal_map)", "final",
                  variants=(("geometry", "normal_map"),))),
            Orbit(-5, 10), 1.5),
    Segment("reflection", "Planar reflection",
            "scene mirrored about the water plane, looked up with a du/dv offset from grad W",
            (Step("", "reflection"),), Orbit(10, 25), 1.0),
    Segment("refraction", "Refraction with du/dv",
            "scene without water, looked up at an offset of grad W scaled by a power of depth",
            (Step("", "refraction"),), Orbit(25, 40), 1.0),
    Segment("fresnel", "Fresnel weight",
            "R = 1 - dot(view, normal) blends reflection (R) and refraction (1 - R)",
            (Step("the report's R", "fresnel"),
             Step("contrast: exact Fresnel (fresnel=exact)", "fresnel",
                  variants=(("fresnel", "exact"),))),
            Orbit(40, 55), 1.0),
    Segment("murk", "Murk",
            "refraction (1 - d) + water colour d, d from the two depth buffers' difference",
            (Step("transmittance 1 - d", "absorption"), Step("in the final image", "final")),
            Orbit(55, 70), 1.0),
    Segment("caustic_map", "Caustic map",
            "the water seen from the sun: refracted light direction and coverage per texel",
            (Step("", "caustic_map"),), Orbit(70, 70), 0.7),
    Segment("caustics", "Caustics on the receivers",
            "Gaussian match of the stored directions with the direction to each receiver",
            (Step("E / E_sun under water", "caustics"),
             Step("in the final image", "final")),
            Orbit(70, 90), 1.2),
    Segment("shadows", "Shadow map",
            "depth from the sun; a point is lit if it is no deeper than the map, less a bias",
            (Step("the shadow map", "shadow_map"),
             Step(f"bias {ACNE_BIAS:g}: acne on lit surfaces", "shadows",
                  sets=(("realtime.shadow_bias", ACNE_BIAS),)),
             Step("the scene's bias, back faces culled", "shadows"),
             Step(f"bias {LARGE_BIAS:g}: peter-panning, shadows detach", "shadows",
                  sets=(("realtime.shadow_bias", LARGE_BIAS),)),
             Step("front faces culled instead", "shadows",
                  sets=(("realtime.shadow_culling", "front"),))),
            Orbit(90, 110), 2.0),
    Segment("final", "Final image",
            "every technique composed: the report's seed, then the best preset",
            (Step("the report's techniques (seed)", "final"),
             Step("best preset", "final", preset="best")),
            Orbit(110, 140), 1.5),
    Segment(COMPARISON, "Real-time | reference | error",
            "the seed against the physically based reference (preview), and the scores",
            (), Orbit(0, 0), 1.6),
)


def segment_names() -> tuple[str, ...]:
    return tuple(segment.name for segment in SEGMENTS)


def choose_segments(text: str | None, *, reference: bool = True) -> list[Segment]:
    """The segments named in ``text`` ("name,name"; None: all), in table order; without the
    reference the comparison is left out."""
    names = segment_names()
    if text is None:
        chosen = list(SEGMENTS)
    else:
        wanted = [part.strip() for part in text.split(",") if part.strip()]
        unknown = [name for name in wanted if name not in names]
        if unknown or not wanted:
            what = f"unknown segment {unknown[0]!r}" if unknown else "no segment named"
            raise SegmentError(f"--segments: {what}; segments are {', '.join(names)}")
        chosen = [segment for segment in SEGMENTS if segment.name in wanted]
    if not reference:
        chosen = [segment for segment in chosen if segment.name != COMPARISON]
        if not chosen:
            raise SegmentError("--segments comparison needs the reference; drop "
                               "--no-reference or choose other segments")
    return chosen


def split_frames(weights, total: int) -> list[int]:
    """``total`` frames split in proportion to ``weights`` (largest remainders)."""
    weights = [float(w) for w in weights]
    exact = [total * w / sum(weights) for w in weights]
    counts = [math.floor(x) for x in exact]
    by_remainder = sorted(range(len(exact)), key=lambda i: counts[i] - exact[i])
    for i in by_remainder[: total - sum(counts)]:
        counts[i] += 1
    return counts


def frame_counts(segments, total: int) -> list[int]:
    """Frames per segment by share; every segment gets at least one."""
    if total < len(segments):
        raise SegmentError(f"--seconds x --fps gives {total} frames, fewer than the "
                           f"{len(segments)} segments chosen; give more seconds or frames "
                           "per second, or fewer --segments")
    counts = split_frames([s.share for s in segments], total - len(segments))
    return [count + 1 for count in counts]


def camera_on_orbit(camera, orbit: Orbit, fraction: float):
    """(eye position, look-at) at ``fraction`` (0..1) of the orbit around the camera's
    target: the eye turns about the vertical through the target, keeping its height."""
    azimuth = math.radians(orbit.start_deg + (orbit.end_deg - orbit.start_deg) * fraction)
    target = tuple(float(v) for v in camera.target)
    dx, dy, dz = (float(p) - t for p, t in zip(camera.position, target))
    cos_a, sin_a = math.cos(azimuth), math.sin(azimuth)
    scale = orbit.distance_scale
    position = (target[0] + scale * (cos_a * dx + sin_a * dz), target[1] + scale * dy,
                target[2] + scale * (-sin_a * dx + cos_a * dz))
    return position, target
