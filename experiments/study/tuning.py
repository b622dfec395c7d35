"""Tuned knobs in studies: fitted once per (scene, effect), cached like renders, resumable.

A study with ``tune = ["absorption", ...]`` gets, per scene, ``seed_tuned`` rows beside the
``seed`` rows: the same all-seed real-time render with the effect's knobs at their tuned
values (``experiments.study.tuner``). With ``tune_on = "pool"`` the knobs are fitted on that scene
alone and the same values are evaluated on every scene; without it each scene is fitted on
itself. ``OUT/tuning.json`` records, per scene and effect, the scene the knobs were fitted
on, the default and tuned knobs and scores (on the fitted scene) and the evaluations made;
the summary table's note names the fitted scene.

Cache: ``CACHE/tuning/<key>.json`` holds a finished tune, keyed by the scene label, effect,
the scene's ``realtime`` knobs, the reference render's key (which hashes the rest of the
resolved scene), the budget, the geometry and
the code of the real-time renderer and of the tuner. While a tune runs,
``CACHE/tuning/.<key>.known.json`` keeps every score rendered so far (rewritten atomically
every few renders and on Ctrl-C); a re-run replays them without rendering and goes on from
where the interrupted run stopped.

Example::

    >>> tuned = study_tunings(load_study("default"), "results/default/renders")
    >>> tuned["flat", "absorption"].knobs_tuned
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from experiments.measure import effects, metrics
from experiments.measure.effects import load_buffers
from experiments.runs.cache import (
    code_version,
    content_key,
    execute_render,
    modules_version,
    render_dir,
    render_spec,
)
from experiments.runs.progress import StudyProgress
from experiments.study import knobs, tuner
from experiments.study.tuner import (
    TuneResult,
    reference_buffers_needed,
    tune_knobs,
)
from scene.files import UnreadableFileError, read_json, write_json
from scene.loading import to_dict

TUNED_VARIANT = "seed_tuned"
TUNING_DIR = "tuning"


def tuner_code_version() -> str:
    """Hash of the real-time renderer and of the code that tunes and scores its knobs."""
    digest = hashlib.sha256(code_version("realtime").encode())
    digest.update(modules_version(tuner, knobs, effects, metrics).encode())
    return digest.hexdigest()[:16]


def reference_spec(scene, size, quality: str, seed: int, cache_dir) -> dict:
    """The reference render's spec, rendered into the cache unless it is there."""
    spec = render_spec("reference", scene, size, {"quality": quality, "seed": seed})
    execute_render({**spec, "label": f"{scene.name} seed {seed}"}, str(cache_dir))
    return spec


def reference_buffers(effect: str, spec: dict, cache_dir) -> dict:
    return load_buffers(render_dir(cache_dir, spec), reference_buffers_needed(effect))


def tuning_key(label: str, scene, effect: str, reference_key: str, evaluations: int,
               geometry: str) -> str:
    """The reference's key hashes the scene but not its ``realtime`` knobs (the reference
    ignores them): those, the tune's starting point, are hashed here."""
    return content_key([label, to_dict(scene.realtime), effect, reference_key, evaluations,
                        geometry, tuner_code_version()])


def cached_tune(label: str, scene, effect: str, ref_spec: dict, size, cache_dir, *,
                evaluations: int, geometry: str = "auto", on_evaluation=None) -> TuneResult:
    """The finished tune from the cache, or a tune (resumed from its scores so far)."""
    folder = Path(cache_dir) / TUNING_DIR
    key = tuning_key(label, scene, effect, ref_spec["key"], evaluations, geometry)
    done, known_path = folder / f"{key}.json", folder / f".{key}.known.json"
    try:
        return TuneResult.from_json(read_json(done))
    except (UnreadableFileError, TypeError):
        pass  # absent, or damaged: tuned again
    try:
        known = read_json(known_path)
    except UnreadableFileError:
        known = {}
    result = tune_knobs(scene, effect, reference_buffers(effect, ref_spec, cache_dir),
                        size=size, evaluations=evaluations, geometry=geometry,
                        on_evaluation=on_evaluation, known=known if isinstance(known, dict)
                        else {}, checkpoint=lambda memo: write_json(known_path, memo))
    result.fitted_on = label
    write_json(done, result.to_json())
    known_path.unlink(missing_ok=True)
    return result


def study_tunings(study, cache_dir, show_progress: bool = False) -> dict:
    """(scene label, effect) -> the ``TuneResult`` whose knobs that scene's ``seed_tuned``
    rows use (fitted on ``study.tune_on`` when set, else on the scene itself)."""
    if not study.tune:
        return {}
    labels = [study.tune_on] if study.tune_on else list(study.scenes)
    budget = study.tune_evaluations
    fitted = {}
    with StudyProgress(len(labels) * len(study.tune) * budget,
                       enabled=show_progress) as progress:
        for label in labels:
            scene, size = study.scenes[label], study.scene_size(label)
            current = [f"tuning {label}: reference seed {study.seeds[0]}"]
            progress.start(current[0])
            ref_spec = reference_spec(scene, size, study.quality, study.seeds[0], cache_dir)
            for effect in study.tune:
                calls = [0]

                def step(index, _knobs, _score, best, what=f"tuning {label} {effect}",
                         calls=calls, current=current):
                    calls[0] += 1
                    progress.finish(current[0])  # one evaluation done
                    current[0] = f"{what} {index}/{budget}, best {best:.4g}"
                    progress.start(current[0])

                result = cached_tune(label, scene, effect, ref_spec, size, cache_dir,
                                     evaluations=budget, geometry=study.geometry,
                                     on_evaluation=step)
                for _ in range(budget - calls[0]):  # cached, or converged early
                    progress.finish(current[0])
                fitted[label, effect] = result
            progress.running.clear()
    return {(label, effect): fitted[study.tune_on or label, effect]
            for label in study.scenes for effect in study.tune}


def write_tuning_summary(out_dir, tunings: dict) -> None:
    """``OUT/tuning.json``: one entry per (scene, effect) with the scene it was fitted on
    (removed when the study tunes nothing)."""
    if not tunings:
        (Path(out_dir) / "tuning.json").unlink(missing_ok=True)
        return
    entries = []
    for (label, effect), result in sorted(tunings.items()):
        entries.append({"scene": label, "effect": effect, "fitted_on": result.fitted_on,
                        "metric": result.metric, "knobs_default": result.knobs_default,
                        "knobs_tuned": result.knobs_tuned,
                        "score_default": result.score_default,
                        "score_tuned": result.score_tuned,
                        "evaluations": len(result.evaluations)})
    write_json(Path(out_dir) / "tuning.json", entries)


def read_tuning_summary(out_dir) -> list[dict]:
    path = Path(out_dir) / "tuning.json"
    return read_json(path) if path.is_file() else []


def tuning_note(entries: list[dict]) -> str:
    """One sentence for a table's note naming where the ``seed_tuned`` knobs were fitted."""
    if not entries:
        return ""
    effects = ", ".join(sorted({e["effect"] for e in entries}))
    if all(e["fitted_on"] == e["scene"] for e in entries):
        where = "each scene's knobs fitted on that scene (scored on the image they were fit to)"
    else:
        fitted = ", ".join(sorted({e["fitted_on"] for e in entries}))
        where = (f"knobs fitted on scene {fitted} and evaluated on every scene (on {fitted} "
                 "itself, scored on the image they were fit to)")
    return (f"{TUNED_VARIANT}: the seed with the knobs of {effects} tuned to each effect's "
            f"primary metric; {where}.")
