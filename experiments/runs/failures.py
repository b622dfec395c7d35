"""Renders that failed in a study run: one record each, the command that makes it again, and
the table cells it leaves empty.

A render that raises (a renderer's refusal such as ``reference output final has 138 NaN or
infinite values``, or any other error of that one render) does not stop the study: the
runner records it, skips the comparisons and error budgets that need it and goes on. In the
study folder ``OUT``::

    OUT/failures/<key>.json   the record: key, renderer, scene, label (the render's settings),
                              reason (one line), command, the comparisons (with their metrics)
                              and error budgets it left out; a traceback when the error was
                              not a user error
    OUT/failures/<key>.toml   the render's resolved scene, for the command
    OUT/failures.csv          one line per failure: key, renderer, scene, label, reason, command
    OUT/study.json            ``failures``: the same records

Every file is written atomically. A record is not a cache entry: the next ``study run`` renders
it again and removes the record when the render succeeds. The command is a ``waterbench render
realtime|reference`` line with the render's scene file, size and options; it writes into
``OUT/failures/<key>/``.

Example::

    >>> record = record_failure("results/x", spec, error, "pool", evaluations, budgets)
    >>> print(record["command"])
    waterbench render reference --scene .../failures/<key>.toml --out ... --quality preview --seed 0
"""

from __future__ import annotations

import shlex
import traceback
from pathlib import Path

import pandas as pd
import tomli_w

from experiments.runs.cache import RenderFailed
from scene.errors import UserError
from scene.files import atomic_write, read_json, write_json, write_text

FOLDER = "failures"
CSV = "failures.csv"
CSV_COLUMNS = ("key", "renderer", "scene", "label", "reason", "command")
CELL_COLUMNS = ("scene", "effect", "variant", "parameter", "value", "metric")
FAILED_MARK = "failed"  # the text of a table cell whose render failed
FAILED_NOTE = (f"{FAILED_MARK}: not measured, a render it needs failed (failures.csv names it "
               "and the command that makes it again; the next study run tries it again).")
REASON_CHARS = 300


def folder(out_dir) -> Path:
    return Path(out_dir) / FOLDER


def record_path(out_dir, key: str) -> Path:
    return folder(out_dir) / f"{key}.json"


def reason_of(error: Exception) -> str:
    """The error in one line: the renderer's own message, or the error's type and message."""
    text = error.reason if isinstance(error, RenderFailed) else str(error)
    if not isinstance(error, UserError):
        text = f"{type(error).__name__}: {text}"
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    line = lines[0] if lines else type(error).__name__
    return line if len(line) <= REASON_CHARS else line[:REASON_CHARS - 3] + "..."


def reproduce_command(spec: dict, scene_file: Path, out: Path) -> str:
    """The ``waterbench render`` line that makes the render of ``spec`` into ``out``."""
    width, height = spec["size"]
    args = ["waterbench", "render", spec["renderer"], "--scene", str(scene_file),
            "--out", str(out), "--size", f"{width}x{height}"]
    options = spec["options"]
    if spec["renderer"] == "realtime":
        args += ["--geometry", str(options["geometry"])]
        for effect, name in sorted(options["variants"].items()):
            if name != "seed":  # every effect the command is not told about is at seed
                args += ["--variant", f"{effect}={name}"]
    else:
        args += ["--quality", str(options["quality"]), "--seed", str(options["seed"])]
    return shlex.join(args)


def record_failure(out_dir, spec: dict, error: Exception, scene: str, evaluations,
                   budgets) -> dict:
    """Write the record of one failed render (and its scene file); returns the record.
    ``evaluations`` (``experiments.study.plan.Evaluation``) and ``budgets`` (``BudgetJob``) are
    the comparisons and error budgets left out for it."""
    key = spec["key"]
    here = folder(out_dir).resolve()
    scene_file = here / f"{key}.toml"
    write_text(scene_file, tomli_w.dumps(spec["scene"]))
    record = {
        "key": key, "renderer": spec["renderer"], "scene": scene,
        "label": spec.get("label", key[:8]), "size": list(spec["size"]),
        "options": spec["options"], "reason": reason_of(error), "error": type(error).__name__,
        "command": reproduce_command(spec, scene_file, here / key),
        "evaluations": [{"scene": e.scene, "effect": e.effect, "variant": e.variant,
                         "parameter": e.parameter, "value": e.value,
                         "metrics": list(e.metrics)} for e in evaluations],
        "budgets": sorted({job.scene for job in budgets}),
    }
    if not isinstance(error, UserError):  # not a refusal: keep where it came from
        record["traceback"] = "".join(traceback.format_exception(error))
    write_json(record_path(out_dir, key), record)
    return record


def read_records(out_dir) -> dict[str, dict]:
    """The records in ``OUT/failures`` by render key (an unreadable one is left out)."""
    records = {}
    for path in sorted(folder(out_dir).glob("*.json")) if folder(out_dir).is_dir() else ():
        try:
            record = read_json(path)
        except UserError:
            continue
        if isinstance(record, dict) and record.get("key") == path.stem:
            records[path.stem] = record
    return records


def write_summary(out_dir, records: dict[str, dict]) -> list[dict]:
    """Make ``OUT/failures`` hold exactly ``records`` and ``OUT/failures.csv`` list them (no
    CSV when there are none); returns the records in label order."""
    out_dir = Path(out_dir)
    for path in folder(out_dir).glob("*.*") if folder(out_dir).is_dir() else ():
        if path.suffix in (".json", ".toml") and path.stem not in records:
            path.unlink(missing_ok=True)
    if folder(out_dir).is_dir() and not any(folder(out_dir).iterdir()):
        folder(out_dir).rmdir()
    ordered = sorted(records.values(), key=lambda r: (r["renderer"], r["label"], r["key"]))
    if ordered:
        table = pd.DataFrame([{c: r.get(c, "") for c in CSV_COLUMNS} for r in ordered],
                             columns=list(CSV_COLUMNS))
        atomic_write(out_dir / CSV, lambda tmp: table.to_csv(tmp, index=False))
    else:
        (out_dir / CSV).unlink(missing_ok=True)
    return ordered


def summary_lines(records: list[dict]) -> list[str]:
    """What ``study run`` prints of its failures: one line each and its command."""
    lines = []
    for record in records:
        lines.append(f"FAILED {record['renderer']} {record['label']}: {record['reason']}")
        lines.append(f"  reproduce: {record['command']}")
    return lines


def study_failures(out_dir) -> list[dict]:
    """The ``failures`` of ``OUT/study.json`` (none in a folder written before they were)."""
    path = Path(out_dir) / "study.json"
    info = read_json(path)
    failures = info.get("failures", []) if isinstance(info, dict) else []
    if not isinstance(failures, list) or not all(
            isinstance(f, dict) and isinstance(f.get("evaluations", []), list)
            and all(isinstance(e, dict) for e in f.get("evaluations", []))
            and isinstance(f.get("budgets", []), list) for f in failures):
        raise UserError(f"{path}: failures: not a list of failure records (run `waterbench "
                        "study run` again to rewrite it)")
    return failures


def missing_cells(failures: list[dict]) -> pd.DataFrame:
    """One row per (scene, effect, variant, parameter, value, metric) that a failed render
    left unmeasured."""
    rows = [{"scene": str(e.get("scene", "")), "effect": str(e.get("effect", "")),
             "variant": str(e.get("variant", "")), "parameter": str(e.get("parameter", "")),
             "value": str(e.get("value", "")), "metric": str(metric)}
            for failure in failures for e in failure.get("evaluations", [])
            for metric in (e.get("metrics") or [])]
    return pd.DataFrame(rows, columns=list(CELL_COLUMNS)).drop_duplicates().reset_index(
        drop=True)


def missing_budgets(failures: list[dict]) -> list[str]:
    """The scenes whose error budget a failed render left out."""
    return sorted({str(scene) for failure in failures for scene in failure.get("budgets", [])})
