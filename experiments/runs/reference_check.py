"""Check a reference render (one seed, or a ``--seeds K`` set) against a blessed file.

``check_render`` refuses, with one ``CheckRefused`` line, a render that cannot be compared:
another scene (name or ``blessed.scene_hash``), size or quality, seeds among the blessed ones (a
render the blessed set already holds proves nothing), a buffer the blessed file holds that the
render lacks. A blessed file of another reference ``code_version`` is a note: the statistics
decide. Then every blessed buffer gets both tests of ``experiments.measure.render_regression``;
the render passes when every test passes. ``alpha`` is the family-wise level of the whole check:
the noisy buffers' tests (two per buffer whose blessed variance is not 0 everywhere) share it by
Sidak's rule, so that a new seed of the same code fails the check with a probability of about
``alpha``, however many buffers there are; an analytic buffer's exact comparison cannot fail by
chance and takes no share. ``write_outputs`` writes, for every failing buffer (every buffer with
``every=True``), ``OUT/<buffer>/``: ``error_mask.png`` (white: failed pixels; dark red: failed
tiles; enlarged to about 256 pixels), ``p_values.exr`` (per pixel and channel),
``tile_p_values.exr`` (each tile's p-value on its pixels), ``render.exr`` (the mean of the
render's seeds), ``blessed_mean.exr`` and ``blessed_variance.exr``; and ``OUT/check.json``.

Example::

    >>> report = check_render("out/ref", "reference/blessed/pool.npz")
    >>> write_outputs(report, "out/ref/check")
    >>> report.passed
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from experiments.measure.hypothesis import sidak
from experiments.measure.render_regression import (
    DEFAULT_ALPHA,
    Verdict,
    pixel_test,
    tile_means,
    tile_test,
)
from experiments.runs.blessed import (
    Blessed,
    read_blessed,
    render_meta,
    resolve_blessed,
    scene_hash,
    stack_buffers,
)
from experiments.runs.cache import code_version
from experiments.runs.seed_renders import seed_dirs
from scene.errors import UserError
from scene.files import write_json
from scene.images import write_display_png, write_exr

MASK_SIDE = 256  # pixels of the enlarged error mask's longer side, about
IMAGE_FILES = ("blessed_mean.exr", "blessed_variance.exr", "error_mask.png", "p_values.exr",
               "render.exr", "tile_p_values.exr")


class CheckRefused(UserError):
    """A render that cannot be compared with the blessed file."""


@dataclass(frozen=True)
class BufferCheck:
    name: str
    pixel: Verdict
    tile: Verdict
    render_mean: np.ndarray  # (h, w, C)

    @property
    def passed(self) -> bool:
        return self.pixel.passed and self.tile.passed


@dataclass
class CheckReport:
    render: Path
    blessed_path: Path
    blessed: Blessed
    seeds: list[int]
    alpha: float
    buffers: list[BufferCheck]
    notes: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(b.passed for b in self.buffers)


def _refuse_mismatch(meta: dict, directory: Path, blessed: Blessed, source: Path) -> None:
    expected = blessed.meta
    for key, found, wanted in (
            ("scene", meta.get("scene"), expected["scene"]),
            ("size", list(meta.get("size") or ()), list(expected["size"])),
            ("quality", meta.get("quality"), expected["quality"])):
        if found != wanted:
            show = (lambda v: "x".join(map(str, v))) if key == "size" else str
            raise CheckRefused(f"{directory}: {key} {show(found)}, but {source} was blessed "
                               f"with {key} {show(wanted)}")
    if scene_hash(meta["resolved_scene"]) != expected["scene_hash"]:
        raise CheckRefused(f"{directory}: its scene {meta['scene']} differs from the one "
                           f"{source} was blessed with; re-bless after an intended change "
                           f"(`waterbench reference bless --scene {expected['scene']}`)")


def check_render(render, blessed_file, alpha: float = DEFAULT_ALPHA) -> CheckReport:
    """Both tests of every blessed buffer for the render (set) ``render``."""
    if not 0.0 < alpha < 1.0:
        raise CheckRefused(f"--alpha must lie between 0 and 1, not {alpha}")
    source = resolve_blessed(blessed_file)
    blessed = read_blessed(source)
    runs = seed_dirs(render)
    for _, directory in runs:
        _refuse_mismatch(render_meta(directory), directory, blessed, source)
    seeds = [seed for seed, _ in runs]
    shared = sorted(set(seeds) & set(blessed.meta["seeds"]))
    if shared:
        raise CheckRefused(f"{render}: seed {shared[0]} is one of the blessed seeds of "
                           f"{source}; render other seeds")
    notes = []
    if blessed.meta["code_version"] != code_version("reference"):
        notes.append(f"{source} was blessed with reference code {blessed.meta['code_version']}"
                     f", this is {code_version('reference')}: the statistics decide")
    dirs = [directory for _, directory in runs]
    for name in blessed.meta["buffers"]:
        if not (dirs[0] / f"{name}.exr").is_file():
            raise CheckRefused(f"{dirs[0]}: no {name}.exr, which {source} holds")
    samples = stack_buffers(dirs, blessed.meta["buffers"])
    tile = int(blessed.meta["tile"])
    noisy = sum(1 for name in samples if np.any(blessed.buffers[name].variance > 0.0))
    each = sidak(alpha, 2 * max(noisy, 1))  # the level of each test of the family
    checks = []
    for name, sample in samples.items():
        expected = blessed.buffers[name]
        if sample.shape[1:] != expected.mean.shape:
            raise CheckRefused(f"{dirs[0] / (name + '.exr')}: shape {sample.shape[1:]}, but "
                               f"{source} holds {expected.mean.shape}")
        checks.append(BufferCheck(
            name=name,
            pixel=pixel_test(sample, expected.mean, expected.variance, expected.count, each),
            tile=tile_test(tile_means(sample, tile), expected.tiles, each),
            render_mean=sample.mean(0)))
    return CheckReport(render=Path(render), blessed_path=source, blessed=blessed,
                       seeds=seeds, alpha=alpha, buffers=checks, notes=notes)


def report_lines(report: CheckReport) -> list[str]:
    """One line per buffer and test, then the verdict."""
    lines = [f"note: {note}" for note in report.notes]
    width = max((len(b.name) for b in report.buffers), default=0)
    for check in report.buffers:
        for result in (check.pixel, check.tile):
            lines.append(
                f"{check.name:{width}s} {result.test:5s} {result.method:6s} "
                f"{'pass' if result.passed else 'FAIL'}  passed {result.pass_fraction:7.2%}"
                f" of {result.p_values.size}, worst p {result.worst_p:.2e} (level "
                f"{result.level:.2e})")
    failed = [b.name for b in report.buffers if not b.passed]
    lines.append(f"{report.render}: " + (f"FAIL ({', '.join(failed)})" if failed else
                                        f"pass ({len(report.buffers)} buffers, seeds "
                                        f"{', '.join(map(str, report.seeds))})"))
    return lines


def _squeeze(image: np.ndarray) -> np.ndarray:
    return image[..., 0] if image.shape[-1] == 1 else image


def _error_mask(check: BufferCheck, tile: int) -> np.ndarray:
    h, w = check.render_mean.shape[:2]
    tiles = check.tile.failed.any(-1).repeat(tile, 0).repeat(tile, 1)[:h, :w]
    mask = np.zeros((h, w, 3))
    mask[tiles] = (0.5, 0.0, 0.0)
    mask[check.pixel.failed.any(-1)] = 1.0
    scale = max(1, MASK_SIDE // max(h, w))
    return mask.repeat(scale, 0).repeat(scale, 1)


def write_outputs(report: CheckReport, out, every: bool = False) -> Path:
    """The images of every failing buffer (every buffer when ``every``) and ``check.json``
    under ``out``; returns the path of ``check.json``."""
    out = Path(out)
    tile = int(report.blessed.meta["tile"])
    summary = {"render": str(report.render), "blessed": str(report.blessed_path),
               "blessed_meta": report.blessed.meta, "seeds": report.seeds,
               "alpha": report.alpha, "passed": report.passed, "notes": report.notes,
               "buffers": {}}
    for check in report.buffers:
        folder = out / check.name
        for name in IMAGE_FILES:  # an earlier check's images of this buffer
            (folder / name).unlink(missing_ok=True)
        files = []
        if every or not check.passed:
            expected = report.blessed.buffers[check.name]
            h, w = check.render_mean.shape[:2]
            tile_p = check.tile.p_values.repeat(tile, 0).repeat(tile, 1)[:h, :w]
            images = {"p_values.exr": check.pixel.p_values, "tile_p_values.exr": tile_p,
                      "render.exr": check.render_mean, "blessed_mean.exr": expected.mean,
                      "blessed_variance.exr": expected.variance}
            for name, image in images.items():
                write_exr(folder / name, _squeeze(np.asarray(image, np.float32)))
            write_display_png(folder / "error_mask.png", _error_mask(check, tile))
            files = list(IMAGE_FILES)
        summary["buffers"][check.name] = {"passed": check.passed,
                                          "pixel": check.pixel.summary(),
                                          "tile": check.tile.summary(),
                                          "files": [f"{check.name}/{f}" for f in files]}
    write_json(out / "check.json", summary)
    return out / "check.json"
