"""`waterbench compare RT_DIR REF_DIR [--effect E ...] [--noise REF1_DIR] [--json]`.

The per-effect scores of two render directories (for a scene rendered by hand with
``waterbench render``), computed as the study computes them (``experiments.measure.effects``): every
effect whose buffers both directories hold, or the effects named. With ``--noise`` (a second
reference render of the same scene with another seed) each metric also gets its noise floor,
the same metric between REF1_DIR and REF_DIR, and ``resolved`` says whether the score is
beyond it. The output is an aligned table on stdout, or with ``--json`` one JSON object::

    {"realtime": RT_DIR, "reference": REF_DIR, "noise": REF1_DIR or null,
     "scores": [{"effect", "metric", "score", "noise_floor", "resolved",
                 "higher_is_better", "unit"}, ...]}

where a NaN is ``null`` and an infinite score (PSNR of identical images) the string ``"inf"``.
``--set KEY=VALUE`` renders nothing: it checks that every directory was rendered with that
value (from the resolved scene in its ``meta.json``; ``realtime.*`` keys only on real-time
renders, which the reference ignores) and is a one-line error naming the directory and the
key when one was not; the JSON output lists the values checked under ``"set"``.
A missing directory, one that holds no buffers, a named effect whose buffers are missing and
buffers that cannot be compared (different sizes) are one-line errors with exit status 2.

Example::

    waterbench render realtime --scene pool --out out/rt --size 256x256
    waterbench render reference --scene pool --out out/ref0 --size 256x256 --seed 0
    waterbench render reference --scene pool --out out/ref1 --size 256x256 --seed 1
    waterbench compare out/rt out/ref0 --noise out/ref1 --effect fresnel --effect shadows
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer

from experiments.measure.effects import EFFECTS, buffers_needed, compare_dirs
from experiments.measure.flags import resolved
from experiments.measure.metrics import METRICS, MetricInputError
from experiments.measure.render_dirs import SizeMismatch, check_same_size
from experiments.report.tables import format_number
from scene.errors import UserError
from scene.files import read_json
from scene.loading import load_scene, with_overrides
from waterbench.overrides import parse_sets

app = typer.Typer()  # its one command joins the top level: `waterbench compare`

HEADER = ("effect", "metric", "score", "noise floor", "resolved", "better")


class CompareError(UserError):
    """Render directories that cannot be compared."""


def check_render_dir(path: Path, role: str) -> Path:
    path = Path(path)
    if not path.exists():
        raise CompareError(f"{role} {path}: no such directory")
    if not path.is_dir():
        raise CompareError(f"{role} {path}: not a directory")
    if not any(path.glob("*.exr")):
        raise CompareError(f"{role} {path}: not a render directory (no .exr buffers; "
                           "make one with `waterbench render`)")
    return path


def holds(path: Path, stems) -> bool:
    return all((path / f"{stem}.exr").is_file() for stem in stems)


def holds_all(dirs, stem: str) -> bool:
    return all((d / f"{stem}.exr").is_file() for d in dirs)


def choose_effects(effects: list[str], dirs: list[Path]) -> list[str]:
    """The effects named (checked), or every effect whose buffers all ``dirs`` hold."""
    unknown = [e for e in effects if e not in EFFECTS]
    if unknown:
        raise CompareError(f"unknown effect {unknown[0]!r} (effects: {', '.join(EFFECTS)})")
    if effects:
        return list(dict.fromkeys(effects))
    chosen = [name for name, effect in EFFECTS.items()
              if all(holds(d, buffers_needed(effect)) for d in dirs)]
    if not chosen:
        raise CompareError(f"{' and '.join(str(d) for d in dirs)} hold no effect's buffers in "
                           f"common (e.g. final.exr for composite, fresnel.exr and "
                           f"water_mask.exr for fresnel)")
    return chosen


def compare_render_dirs(rt_dir, ref_dir, effects=(), noise_dir=None) -> list[dict]:
    """One dict per (effect, metric): effect, metric, score, noise_floor (NaN without a noise
    directory), resolved (None without one), higher_is_better, unit."""
    rt = check_render_dir(rt_dir, "RT_DIR")
    ref = check_render_dir(ref_dir, "REF_DIR")
    noise = check_render_dir(noise_dir, "--noise") if noise_dir is not None else None
    dirs = [d for d in (rt, ref, noise) if d is not None]
    chosen = choose_effects(list(effects), dirs)
    for name in chosen:  # every buffer checked before any score is computed
        try:
            check_same_size(dirs, [s for s in buffers_needed(EFFECTS[name])
                                   if holds_all(dirs, s)])
        except SizeMismatch as error:
            raise CompareError(f"{name}: cannot compare: {error}") from None
    rows = []
    for name in chosen:
        effect = EFFECTS[name]
        try:
            scores = compare_dirs(effect, rt, ref)
            floors = compare_dirs(effect, noise, ref) if noise is not None else {}
        except MetricInputError as error:
            raise CompareError(f"{name}: cannot compare: {error}") from None
        for metric in effect.metrics:
            floor = floors.get(metric, math.nan)
            rows.append({
                "effect": name, "metric": metric, "score": scores[metric],
                "noise_floor": floor,
                "resolved": resolved(metric, scores[metric], floor) if noise else None,
                "higher_is_better": METRICS[metric].higher_is_better,
                "unit": METRICS[metric].unit,
            })
    return rows


def check_sets(items, dirs) -> dict:
    """``--set`` on compare: each render directory's recorded scene must have the values."""
    wanted = parse_sets(items)
    for directory in dirs:
        meta = Path(directory) / "meta.json"
        recorded = load_scene(meta)
        is_reference = read_json(meta).get("renderer") == "reference"
        for key, value in wanted.items():
            if is_reference and key.startswith("realtime."):
                continue
            if with_overrides(recorded, {key: value}, "--set") != recorded:
                raise CompareError(f"{directory}: --set {key}: this render was not made with "
                                   f"{key} = {value!r} (see {meta})")
    return wanted


def format_table(rows: list[dict]) -> str:
    """The rows as an aligned plain-text table."""
    cells = [HEADER] + [(
        r["effect"], r["metric"] + (f" ({r['unit']})" if r["unit"] else ""),
        format_number(r["score"]),
        "-" if math.isnan(r["noise_floor"]) else format_number(r["noise_floor"]),
        "-" if r["resolved"] is None else ("yes" if r["resolved"] else "no"),
        "higher" if r["higher_is_better"] else "lower") for r in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(HEADER))]
    numeric = {2, 3}
    return "\n".join("  ".join(c.rjust(w) if i in numeric else c.ljust(w)
                               for i, (c, w) in enumerate(zip(row, widths))).rstrip()
                     for row in cells)


def json_number(value: float):
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def to_json(rows: list[dict], rt_dir, ref_dir, noise_dir=None) -> str:
    scores = [{**r, "score": json_number(r["score"]),
               "noise_floor": json_number(r["noise_floor"])} for r in rows]
    return json.dumps({"realtime": str(rt_dir), "reference": str(ref_dir),
                       "noise": None if noise_dir is None else str(noise_dir),
                       "scores": scores}, indent=2, allow_nan=False)


@app.command("compare")
def compare(
    rt_dir: Path = typer.Argument(..., help="real-time render directory"),
    ref_dir: Path = typer.Argument(..., help="reference render directory"),
    effect: list[str] = typer.Option([], "--effect", help="effect to compare, repeatable "
                                                          "(default: every one both hold)"),
    noise: Path = typer.Option(None, "--noise",
                               help="a second reference seed: adds the noise floor"),
    as_json: bool = typer.Option(False, "--json", help="print JSON instead of a table"),
    sets: list[str] = typer.Option([], "--set", metavar="KEY=VALUE",
                                   help="check that every directory was rendered with this "
                                        "scene value (renders nothing); repeatable"),
) -> None:
    """Per-effect scores of a real-time render against a reference render."""
    for directory, role in ((rt_dir, "RT_DIR"), (ref_dir, "REF_DIR"), (noise, "--noise")):
        if directory is not None:
            check_render_dir(directory, role)
    checked = check_sets(sets, [d for d in (rt_dir, ref_dir, noise) if d is not None]) \
        if sets else {}  # before any score is computed
    rows = compare_render_dirs(rt_dir, ref_dir, effect, noise)
    if as_json:
        data = json.loads(to_json(rows, rt_dir, ref_dir, noise))
        data["set"] = checked
        typer.echo(json.dumps(data, indent=2, allow_nan=False, default=str))
    else:
        typer.echo(format_table(rows))
