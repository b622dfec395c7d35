"""ColorVideoVDP (JOD) of a real-time frame sequence against each reference seed's sequence.

ColorVideoVDP (Mantiuk et al., SIGGRAPH 2024; PyPI ``cvvdp``, imported as ``pycvvdp``) models
how visible the differences between two videos are to a person looking at a display, flicker
and temporal masking included, and gives one number in JOD (just-objectionable-difference)
units: 10 for identical videos, lower the more visible the differences (one JOD: 75% of
observers prefer the better video). It needs PyTorch, so it comes with the optional ``[video]``
extra (``pip install -e ".[video]"``, about 6 GB and 3 minutes with PyPI's torch); where it is
missing, ``video_metric_unusable()`` says so in one line and the study leaves its rows out.

**What it sees.** Frames t_0 .. t_{n-1} of one image effect (``VIDEO_EFFECTS``): the real-time
buffer A_i and K reference seeds B_i^(k). Each is tone-mapped with the project's one curve
(``scene.images.tonemap``: display values in [0, 1], sRGB-encoded), as the study's LDR metrics
see images, and shown on the ``standard_fhd`` display model (a 24-inch Full HD monitor of 200
cd/m^2 in an office, seen from 0.6 m). This, not cvvdp's HDR path, because the renders are
in scene units (W/m^2-like) with no stated mapping to cd/m^2: an HDR display model would need
an exposure in nits chosen here, and the score would depend on it; the tone-mapped images are
what the PNGs, the videos and the LDR metrics already show. The values go in as float32, not
8-bit, so that no quantisation step hides or adds a difference the other metrics see.
Pixels outside the effect's mask in frame i (``effects.effect_mask``: where the real-time
render and every seed have it) are black on every side, so that only the masked pixels differ;
the composite has no mask.

**Numbers.** Per seed k, J_k = JOD(A, B^(k)) over the whole sequence (frame rate the
animation's); the score is their mean with Student's t interval
(``seed_statistics.mean_interval``). The noise floor is the mean over pairs j < k of
JOD(B^(k), B^(j)) (the k-th seed's sequence scored against the j-th's, as the still floors),
with the jackknife interval over seeds (``seed_statistics.pair_mean_interval``); *exact* (10)
when every seed's sequence is the same (an analytic reference term). Higher is better: on the
flags' error scale a JOD is 10 - JOD (``experiments.measure.flags``), so a score is resolved
when its interval lies below the floor's. No debiased value: JOD is no squared error.

Example::

    >>> result = jod_of_sequences(test, references, fps=12.0)   # (F, H, W, 3), (K, F, H, W, 3)
    >>> result.seeds.score, result.floor.value
"""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.util
import warnings

import numpy as np

from experiments.measure.effects import EFFECTS, Effect, as_rgb, effect_mask
from experiments.measure.seed_scores import NoiseFloor, SeedScore, clipped
from experiments.measure.seed_statistics import mean_interval, pair_mean_interval, seed_pairs
from experiments.measure.temporal import SequenceScore
from scene.images import tonemap

JOD = "jod"  # the metric name of the video rows
IDENTICAL = 10.0  # the JOD of two identical videos
DISPLAY = "standard_fhd"  # cvvdp's display model (its vvdp_data/display_models.json)
PACKAGE = "cvvdp"  # on PyPI; pinned in pyproject.toml's [video] extra
INSTALL = 'pip install -e ".[video]"'
# torch threads of a call. A study compares while its renders use every core; beside them two
# threads took 5-8 s for 24 frames of 128x128 on 2 cores, one thread 1.1 s.
THREADS = 1
# The effects whose buffer is a colour image a person could be shown: a radiance picture.
# Scalar maps (Fresnel R, transmittance, E / E_sun, visibility) have no display encoding: any
# mapping to luminance (a gain, a clip) would set their JOD; what they do to the picture is in
# the composite's JOD, and the flicker score measures them in their own units.
VIDEO_EFFECTS = tuple(name for name, effect in EFFECTS.items() if effect.kind == "image")


@functools.lru_cache(maxsize=1)
def video_metric_unusable() -> str | None:
    """One line saying why ColorVideoVDP cannot run here, or None where it runs."""
    for module, package in (("torch", "torch"), ("pycvvdp", PACKAGE)):
        if importlib.util.find_spec(module) is None:
            return (f"ColorVideoVDP cannot run: {package} is not installed; install the "
                    f"[video] extra (cvvdp and torch, about 6 GB): {INSTALL}")
    try:
        _metric()
    # a broken torch install fails in several ways: a missing shared library, a bad wheel
    except (ImportError, OSError, RuntimeError) as error:
        first = str(error).strip().splitlines()[0][:120] if str(error).strip() else ""
        return (f"ColorVideoVDP cannot run: cvvdp does not load ({type(error).__name__}: "
                f"{first}); reinstall the [video] extra: {INSTALL}")
    return None


def video_metric_version() -> str:
    """The installed cvvdp's version ("" where none is): part of the rows' cache key."""
    try:
        return importlib.metadata.version(PACKAGE)
    except importlib.metadata.PackageNotFoundError:
        return ""


@functools.lru_cache(maxsize=1)
def _metric():
    """One cvvdp metric on the CPU for the process (building it reads its data files)."""
    with warnings.catch_warnings():  # the library's own deprecation notices, not ours
        warnings.simplefilter("ignore")
        import pycvvdp
        import torch

        return pycvvdp.cvvdp(display_name=DISPLAY, device=torch.device("cpu"), quiet=True)


def _sequence(frames) -> np.ndarray:
    frames = np.ascontiguousarray(frames, np.float32)
    if frames.ndim != 4 or frames.shape[-1] != 3 or frames.shape[0] < 2:
        raise ValueError(f"a video is (frames >= 2, height, width, 3), got {frames.shape}")
    if not np.isfinite(frames).all():
        raise ValueError("a video's display values contain NaN or infinity")
    return frames


def jod(test_frames, reference_frames, fps: float) -> float:
    """JOD of one video of display values in [0, 1], (F, H, W, 3), against another."""
    import torch  # only where the video extra is installed

    test, reference = _sequence(test_frames), _sequence(reference_frames)
    if test.shape != reference.shape:
        raise ValueError(f"videos {test.shape} and {reference.shape} differ in shape")
    if np.array_equal(test, reference):  # cvvdp gives exactly 10 too; this skips the call
        return IDENTICAL
    threads = torch.get_num_threads()
    torch.set_num_threads(THREADS)
    try:
        with warnings.catch_warnings(), torch.no_grad():
            warnings.simplefilter("ignore")
            value, _ = _metric().predict(test, reference, dim_order="FHWC",
                                         frames_per_second=float(fps))
    finally:
        torch.set_num_threads(threads)
    return min(float(value), IDENTICAL)


def jod_of_sequences(test_frames, reference_frames, fps: float) -> SequenceScore:
    """The score and floor of the module's docstring: ``test_frames`` (F, H, W, 3) and
    ``reference_frames`` (K, F, H, W, 3), K >= 2, display values in [0, 1]."""
    references = np.asarray(reference_frames, np.float32)
    seeds = references.shape[0] if references.ndim == 5 else 0
    if seeds < 2:
        raise ValueError(f"reference sequences must be (K >= 2, F, H, W, 3), got "
                         f"{references.shape}")
    per_seed = tuple(jod(test_frames, references[k], fps) for k in range(seeds))
    score, low, high = mean_interval(per_seed)
    pairs = {(j, k): jod(references[k], references[j], fps) for j, k in seed_pairs(seeds)}
    floor, floor_low, floor_high = pair_mean_interval(pairs, seeds)
    exact = all(np.array_equal(references[j], references[k]) for j, k in seed_pairs(seeds))
    return SequenceScore(SeedScore(per_seed, score, *clipped(JOD, low, high)),
                         NoiseFloor(floor, *clipped(JOD, floor_low, floor_high), exact,
                                    len(pairs)))


def display_values(effect: Effect, buffers: dict, mask) -> np.ndarray:
    """An image effect's buffer as the video shows it: tone-mapped, black outside ``mask``
    (None: every pixel), float32 (H, W, 3)."""
    image = np.asarray(buffers[effect.buffer], np.float64)
    shown = tonemap(as_rgb(image))
    if mask is not None:
        shown = np.where(mask[..., None], shown, 0.0)
    return shown.astype(np.float32)


def effect_sequences(effect: Effect, frames) -> tuple[np.ndarray, np.ndarray]:
    """(test (F, H, W, 3), references (K, F, H, W, 3)) of ``frames``: per frame the real-time
    buffers and the K seeds' (stem -> array, as ``effects.load_buffers`` reads them)."""
    if effect.kind != "image":
        raise ValueError(f"{effect.name} is a {effect.kind} effect; the video metric compares "
                         f"images ({', '.join(VIDEO_EFFECTS)})")
    tests, references = [], []
    for test, seeds in frames:
        mask = effect_mask(effect, test, list(seeds))
        tests.append(display_values(effect, test, mask))
        references.append([display_values(effect, seed, mask) for seed in seeds])
    return np.stack(tests), np.stack(references, axis=1)
