"""Frame-time benchmark of the real-time pipeline: median milliseconds per pass and in total after
warm-up frames, for the grid path at several sizes and the tessellation path at several levels
(and per configuration: ``--preset best`` times the best preset beside the seed in the same
run, ``--variant EFFECT=NAME`` changes one effect of it), next to the cold time (pipeline
construction plus the first frame, shader compilation included). The GPU-side work is timed as
in ``realtime.pipeline`` (GL timer queries on a GPU, CPU clock after ``finish()`` on software
rasterisers); medians as in ``realtime.render``. ``cpu_ms`` is the median processor time of as
many further warm frames, summed over the process's threads (a software rasteriser's threads
are the process's; on a GPU it is only the driver's side): unlike the frame time it hardly
moves when other processes share the cores, so it compares runs on a busy machine. On an idle
machine a software rasteriser's frame time lies between it divided by the rasteriser's thread
count and it.

Example::

    rows = run_bench(load_scene("pool"), sizes=(256, 512), levels=(4, 8), repeats=3)
    print(format_rows(rows))
    configurations = {"seed": resolve_preset("seed"),
                      "best+reflection=raymarch_fallback":
                          resolve_preset("best", {"reflection": "raymarch_fallback"})}
    print(format_interleaved(interleaved_totals(load_scene("pool"), 512, configurations), 512))
"""

from __future__ import annotations

import statistics
import time

from realtime.context import get_context, renderer_string
from realtime.pipeline import Pipeline
from realtime.presets import resolve_preset
from realtime.render import median_timings, timed_run
from scene.loading import with_overrides


def cpu_frame_ms(pipeline, frames: int) -> float:
    """Median processor time (ms, all threads of this process) of ``frames`` warm frames."""
    times = []
    for _ in range(frames):
        pipeline.ctx.finish()
        start = time.process_time()
        pipeline.render()
        times.append((time.process_time() - start) * 1e3)
    return statistics.median(times)


def configuration_label(preset: str, overrides: dict[str, str] | None = None) -> str:
    """``best``, or ``best+reflection=raymarch_fallback`` for a preset with overrides."""
    return "+".join([preset] + [f"{e}={v}" for e, v in sorted((overrides or {}).items())])


def configurations_of(presets) -> dict:
    """Preset name -> every effect's variant (an unknown preset raises ``VariantError``)."""
    return {name: resolve_preset(name) for name in presets}


def bench_case(scene, size: int, geometry: str, repeats: int, warmup: int,
               preset: str = "seed", variants: dict[str, str] | None = None) -> dict:
    """Median timings (ms) at size x size of ``repeats`` frames after the cold frame and
    ``warmup`` untimed frames; ``cold_ms`` is construction plus the cold frame. ``variants``
    (every effect's) default to the preset's; ``preset`` labels the row."""
    chosen = variants if variants is not None else resolve_preset(preset)
    run = timed_run(get_context(), scene, (size, size), chosen, geometry,
                    repeats, untimed=warmup, read=lambda pipeline: cpu_frame_ms(pipeline, repeats))
    return {"geometry": geometry, "size": size, "triangles": run["water_triangles"],
            "timings": median_timings(run["warm"]), "cpu_ms": run["read"],
            "cold_ms": run["setup_ms"] + run["cold"]["total"], "preset": preset}


def run_bench(scene, *, sizes=(256, 512, 1024), levels=(4, 8, 16), level_size=512,
              repeats=5, warmup=2, presets=("seed",)) -> list[dict]:
    """Every case once per configuration, the configurations of a case next to each other.
    ``presets``: preset names, or label -> every effect's variant (``configurations_of``)."""
    chosen = presets if isinstance(presets, dict) else configurations_of(presets)
    rows = [bench_case(scene, size, "grid", repeats, warmup, label, variants)
            for size in sizes for label, variants in chosen.items()]
    for level in levels:
        tessellated = with_overrides(scene, {"realtime.tessellation_level": level})
        for label, variants in chosen.items():
            row = bench_case(tessellated, level_size, "tessellation", repeats, warmup, label,
                             variants)
            row["level"] = level
            rows.append(row)
    return rows


def interleaved_totals(scene, size: int, presets, frames: int = 10, warmup: int = 2) -> dict:
    """Median total frame time (ms) of each preset's grid pipeline at size x size, their
    frames drawn in turn in one process (so that a busy machine slows every preset alike and
    their ratio holds where the separate medians of ``run_bench`` drift). ``presets``: preset
    names, or label -> every effect's variant (``configurations_of``)."""
    chosen = presets if isinstance(presets, dict) else configurations_of(presets)
    ctx = get_context()
    pipelines = {}
    try:
        for name, variants in chosen.items():
            pipelines[name] = Pipeline(ctx, scene, (size, size), variants, "grid")
        totals: dict[str, list[float]] = {name: [] for name in chosen}
        for frame in range(warmup + frames):
            for name, pipeline in pipelines.items():
                total = pipeline.render()["total"]
                if frame >= warmup:
                    totals[name].append(total)
    finally:
        for pipeline in pipelines.values():
            pipeline.release()
    return {name: statistics.median(values) for name, values in totals.items()}


def format_interleaved(totals: dict, size: int) -> str:
    base = totals.get("seed")
    parts = [f"{name} {ms:.1f} ms" + (f" ({ms / base:.2f}x seed)" if base and name != "seed"
                                      else "") for name, ms in totals.items()]
    return f"interleaved frames at {size}^2 (grid, one process): " + ", ".join(parts)


def format_rows(rows: list[dict]) -> str:
    """A plain-text table: one line per case, total first, then every pass."""
    lines = [f"renderer: {renderer_string(get_context())}"]
    width = max([5] + [len(row.get("preset", "seed")) for row in rows])
    for row in rows:
        t = row["timings"]
        case = (f"{row['geometry']:12s} level {row['level']:2d}" if "level" in row
                else f"{row['geometry']:12s}         ")
        passes = "  ".join(f"{k} {v:7.1f}" for k, v in t.items() if k != "total")
        lines.append(f"{row.get('preset', 'seed'):{width}s} {case} {row['size']:5d}^2 "
                     f"{row['triangles']:8d} water triangles  "
                     f"total {t['total']:8.1f} ms (cold {row['cold_ms']:8.1f}, "
                     f"cpu {row['cpu_ms']:8.1f}) | {passes}")
    return "\n".join(lines)
