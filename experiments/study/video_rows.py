"""The video rows of an animation: one ``jod`` row per scene, image effect and variant.

ColorVideoVDP's JOD (``experiments.measure.video_metric``) of the real-time frame sequence
against each reference seed's (the k-th seed of every frame, at the animation's frame rate),
with the noise floor between pairs of seeds; higher is better, 10 = identical. ``seed_scores``
holds the per-seed JODs, so that ``worse_than_seed`` pairs a variant with the seed by seeds
as for every other row, on the error scale 10 - JOD; ``resolved`` is the one rule of
``experiments.measure.flags``; no debiased value (NaN). ``parameter`` and ``value`` are those
of the ``flicker`` row of the same frames (``experiments.study.animation_rows``, whose timing
columns these rows share); ``time`` is NaN and the hash columns are "".

The plan holds these evaluations only where cvvdp runs (``experiments.study.plan``), under
keys of their own that include cvvdp's version, so that installing the extra later adds the
rows without recomputing anything else, and a new cvvdp recomputes them.
"""

from __future__ import annotations

from experiments.measure.effects import EFFECTS, load_buffers
from experiments.measure.video_metric import (
    JOD,
    effect_sequences,
    jod_of_sequences,
)
from experiments.runs.cache import render_dir
from experiments.study.animation_rows import sequence_row, temporal_stems
from experiments.study.plan import Plan, TemporalEvaluation


def evaluate_video(plan: Plan, evaluation: TemporalEvaluation, cache_dir) -> list[dict]:
    """The ``jod`` row of one scene, image effect and variant."""
    effect = EFFECTS[evaluation.effect]
    stems = temporal_stems(evaluation.effect)

    def buffers(key):
        return load_buffers(render_dir(cache_dir, plan.renders[key]), stems)

    frames = [(buffers(frame.realtime), [buffers(key) for key in frame.references])
              for frame in evaluation.frames]
    test, references = effect_sequences(effect, frames)
    del frames
    score = jod_of_sequences(test, references, plan.study.animation.fps)
    return [sequence_row(plan, evaluation, cache_dir, JOD, score)]
