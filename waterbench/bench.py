"""`waterbench bench realtime | reference | study`: speed benchmarks.

    waterbench bench realtime --sizes 256,512 --levels 4,8 --repeats 3
    waterbench bench realtime --sizes 512 --preset best --variant reflection=raymarch_fallback
    waterbench bench reference --scene pool
    waterbench bench study default --out results/default --repeats 3

``bench study`` times a fully cached study in fresh processes (``waterbench.study_timing``).
"""

from __future__ import annotations

import statistics
import tempfile
from pathlib import Path

import numpy as np
import typer

import reference
from experiments.measure.metrics import ssim_image
from experiments.measure.seed_statistics import pair_mean_interval, seed_pairs
from experiments.study.runner import known_variants
from experiments.study.study_file import load_study
from realtime.bench import (
    configuration_label,
    format_interleaved,
    format_rows,
    interleaved_totals,
    run_bench,
)
from realtime.presets import resolve_preset
from scene.images import read_exr
from scene.loading import load_scene
from waterbench.options import OptionError, parse_ints, parse_reference_size, parse_variants
from waterbench.study_timing import cached_study_seconds, waterbench_seconds

app = typer.Typer(no_args_is_help=True, help="Print speed benchmarks.")


@app.command("realtime")
def bench_realtime_command(
    scene: str = typer.Option("pool", "--scene", help="shipped scene name or TOML file"),
    sizes: str = typer.Option("256,512,1024", "--sizes", help="grid path sizes (pixels)"),
    levels: str = typer.Option("4,8,16", "--levels", help="tessellation levels"),
    level_size: int = typer.Option(512, "--level-size", help="size of tessellation runs"),
    repeats: int = typer.Option(5, "--repeats", min=1, help="timed frames per case"),
    warmup: int = typer.Option(2, "--warmup", min=0, help="untimed frames first"),
    preset: str = typer.Option(None, "--preset",
                               help="also time this preset (e.g. best) beside the seed"),
    variant: list[str] = typer.Option([], "--variant",
                                      help="EFFECT=NAME on top of --preset, repeatable"),
) -> None:
    """Median frame time of the whole pipeline and of each pass."""
    overrides = parse_variants(variant)
    if overrides and preset is None:
        raise OptionError("--variant changes the configuration --preset names: give --preset")
    presets = {"seed": resolve_preset("seed")}
    if preset is not None and (preset != "seed" or overrides):
        # an unknown preset, effect or variant is a one-line error before any work
        presets[configuration_label(preset, overrides)] = resolve_preset(preset, overrides)
    loaded = load_scene(scene)
    rows = run_bench(loaded, sizes=parse_ints(sizes, "--sizes"),
                     levels=parse_ints(levels, "--levels") if levels else (),
                     level_size=level_size, repeats=repeats, warmup=warmup,
                     presets=presets)
    typer.echo(format_rows(rows))
    if len(presets) > 1:
        for size in parse_ints(sizes, "--sizes"):
            typer.echo(format_interleaved(
                interleaved_totals(loaded, size, presets, frames=2 * repeats,
                                   warmup=warmup), size))


@app.command("reference")
def bench_reference_command(
    scene: str = typer.Option("pool", "--scene"),
    photons: int = typer.Option(1 << 24, "--photons", help="photon paths to time"),
    size: str = typer.Option("128x128", "--size", help="WxH of the timed render"),
    quality: str = typer.Option("preview", "--quality", help="quality of the timed render"),
    seeds: int = typer.Option(1, "--seeds", min=1,
                              help="renders with seeds 0..N-1; with 2 or more, the "
                                   "seed-to-seed SSIM and mean radiance of seeds 0 and 1; "
                                   "with 3 or more, the SSIM's mean over all pairs too"),
) -> None:
    """Print light-tracer photon paths/s and the per-stage times of one render."""
    from reference.bench import photon_throughput  # heavy: scipy and Mitsuba's scene building

    loaded = load_scene(scene)
    rate = photon_throughput(loaded, photons=photons)
    typer.echo(f"light tracer: {rate['photons']} photon paths in {rate['seconds']:.2f}s = "
               f"{rate['paths_per_second'] / 1e6:.2f} M paths/s "
               f"(water mesh {rate['water_triangles']} triangles)")
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(seeds):
            out = Path(tmp) / f"seed{seed}"
            meta = reference.render_reference(loaded, out, size=parse_reference_size(size),
                                              quality=quality, seed=seed)
            typer.echo(f"render, seed {seed}:")
            for stage, ms in meta["timings"].items():
                typer.echo(f"  {stage:18s} {ms / 1000:8.2f} s")
            typer.echo(f"  {'total':18s} {meta['total_ms'] / 1000:8.2f} s "
                       f"({meta['size'][0]}x{meta['size'][1]} {quality})")
        if seeds >= 2:
            typer.echo(seed_to_seed_line(Path(tmp) / "seed0", Path(tmp) / "seed1"))
        if seeds >= 3:
            typer.echo(pair_mean_line([Path(tmp) / f"seed{seed}" for seed in range(seeds)]))


def seed_to_seed_line(first: Path, second: Path) -> str:
    """The reference's own noise: composite SSIM of two seeds (all pixels and the water)
    and the mean radiance of each, as the study's noise floor measures it."""
    a, b = read_exr(first / "final.exr"), read_exr(second / "final.exr")
    water = read_exr(first / "water_mask.exr") > 0.5
    # summed in float64: a float32 mean of a 512^2 render drifts in the fourth decimal
    means = [", ".join(f"{v:.5f}" for v in img.reshape(-1, 3).astype(np.float64).mean(0))
             for img in (a, b)]
    return (f"seed 0 vs 1: composite SSIM {ssim_image(a, b):.4f}, on the water "
            f"{ssim_image(a, b, water):.4f}; mean radiance (r, g, b) {means[0]} vs "
            f"{means[1]}")


def pair_mean_line(dirs: list[Path]) -> str:
    """The composite SSIM of every pair of seeds i < j, as its mean over the K(K-1)/2 pairs
    with the 95% jackknife interval over seeds (``seed_statistics.pair_mean_interval``)."""
    images = [read_exr(d / "final.exr") for d in dirs]
    pairs = {(i, j): ssim_image(images[i], images[j]) for i, j in seed_pairs(len(dirs))}
    mean, low, high = pair_mean_interval(pairs, len(dirs))
    return (f"seed to seed over {len(pairs)} pairs of {len(dirs)} seeds: composite SSIM "
            f"{mean:.4f} (95% interval {low:.4f} .. {high:.4f})")


@app.command("study")
def bench_study_command(
    study: str = typer.Argument("default", help="a shipped study's name or a study file"),
    out: Path = typer.Option(Path("results/default"), "--out", help="the study's folder"),
    repeats: int = typer.Option(3, "--repeats", min=1, help="timed fully cached passes"),
    paper_cache: Path = typer.Option(None, "--paper-cache",
                                     help="render cache the paper estimate is made from "
                                          "(default OUT/renders)"),
) -> None:
    """Time a fully cached study (run and figures, as `make study` runs them)."""
    load_study(study, known_variants())  # a bad study file: its one line, before any work
    typer.echo(f"filling the cache of {out} where renders are missing:")
    fill = waterbench_seconds("study", "run", study, "--out", str(out), "--no-progress",
                              quiet=False)
    fill += waterbench_seconds("study", "figures", str(out), quiet=True)
    totals = cached_study_seconds(study, out, repeats)
    typer.echo(f"study {study}, first pass (cache filled where needed) {fill:.1f} s; "
               f"fully cached: {statistics.median(totals):.1f} s median of {repeats} "
               f"(study run + study figures, fresh processes: "
               f"{', '.join(f'{t:.1f}' for t in totals)} s)")
    cache = paper_cache if paper_cache is not None else out / "renders"
    typer.echo(f"paper study, estimated from the renders cached in {cache}:")
    waterbench_seconds("study", "run", "paper", "--out", str(out.parent / "paper-estimate"),
                       "--cache", str(cache), "--dry-run", quiet=False)
