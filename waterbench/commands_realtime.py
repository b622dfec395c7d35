"""`waterbench render realtime` and `waterbench bench realtime` (the GLSL pipeline).

Examples::

    waterbench render realtime --scene pool --out out/pool --size 256x256 \\
        --variant fresnel=schlick --variant shadows=pcf --geometry grid
    waterbench bench realtime --sizes 256,512 --levels 4,8 --repeats 3
"""

from __future__ import annotations

import typer

from scene.errors import UserError
from waterbench.overrides import apply_sets, set_option


class OptionError(UserError):
    """A command-line option with a malformed value."""


def parse_size(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() and int(p) > 0 for p in parts):
        raise OptionError(f"--size must look like 512x512, got {text!r}")
    return int(parts[0]), int(parts[1])


def parse_variants(items: list[str]) -> dict[str, str]:
    result = {}
    for item in items:
        effect, sep, name = item.partition("=")
        if not sep or not effect or not name:
            raise OptionError(f"--variant must look like EFFECT=NAME, got {item!r}")
        result[effect.strip()] = name.strip()
    return result


def parse_ints(text: str, option: str) -> tuple[int, ...]:
    try:
        values = tuple(int(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise OptionError(f"{option} must be integers separated by commas, got {text!r}") from None
    if any(v <= 0 for v in values):
        raise OptionError(f"{option} must be positive, got {text!r}")
    return values


def register(render, bench, validate, study) -> None:
    @render.command("realtime")
    def render_realtime_command(
        scene: str = typer.Option(..., "--scene", help="shipped scene name or TOML file"),
        out: str = typer.Option(..., "--out", help="render directory to write"),
        size: str = typer.Option(None, "--size", help="WxH, overrides the camera's"),
        time: float = typer.Option(None, "--time", help="water time t (s)"),
        variant: list[str] = typer.Option([], "--variant", help="EFFECT=NAME, repeatable"),
        geometry: str = typer.Option(None, "--geometry", help="auto (default), tessellation "
                                     "or grid"),
        preset: str = typer.Option(None, "--preset",
                                   help="seed | best (realtime/presets.py); --variant wins"),
        warm_frames: int = typer.Option(5, "--warm-frames", min=1,
                                        help="warm frames timed after the cold one"),
        sets: list[str] = set_option(),
    ) -> None:
        """Render a scene with the real-time GLSL pipeline (--scene DIR/meta.json renders a
        render directory's scene again, with its variants and geometry)."""
        from experiments.runs.reproduce import record_scene, recorded_options
        from realtime import render_realtime
        from realtime.presets import record_preset, resolve_preset
        from realtime.texture_memory import check_fits
        from scene.loading import load_scene, with_overrides

        loaded = load_scene(scene)
        if time is not None:
            loaded = with_overrides(loaded, {"water.time": time}, source="--time")
        loaded = apply_sets(loaded, sets)
        recorded = recorded_options(scene)
        variants = resolve_preset(preset, parse_variants(variant))
        if not variant and preset is None and isinstance(recorded.get("variants"), dict):
            variants = recorded["variants"]
        geometry = geometry or recorded.get("geometry") or "auto"
        chosen_size = parse_size(size) or loaded.camera.resolution
        check_fits(loaded, chosen_size)
        meta = render_realtime(loaded, out, size=chosen_size,
                               variants=variants, geometry=geometry,
                               warm_frames=warm_frames)
        meta = record_scene(out, loaded, chosen_size, {"variants": variants,
                                                       "geometry": geometry})
        if preset is not None:
            meta = record_preset(out, meta, preset)
        w, h = meta["size"]
        typer.echo(f"{meta['scene']}: {w}x{h} {meta['geometry']}: warm {meta['warm_ms']:.1f} ms "
                   f"(median of {len(meta['warm_frames_ms'])} frames), cold "
                   f"{meta['cold_ms']:.1f} ms (first frame, shader compilation included) "
                   f"-> {out}")

    @bench.command("realtime")
    def bench_realtime_command(
        scene: str = typer.Option("pool", "--scene", help="shipped scene name or TOML file"),
        sizes: str = typer.Option("256,512,1024", "--sizes", help="grid path sizes (pixels)"),
        levels: str = typer.Option("4,8,16", "--levels", help="tessellation levels"),
        level_size: int = typer.Option(512, "--level-size", help="size of tessellation runs"),
        repeats: int = typer.Option(5, "--repeats", min=1, help="timed frames per case"),
        warmup: int = typer.Option(2, "--warmup", min=0, help="untimed frames first"),
        preset: str = typer.Option(None, "--preset",
                                   help="also time this preset (e.g. best) beside the seed"),
    ) -> None:
        """Median frame time of the whole pipeline and of each pass."""
        from realtime.bench import (
            format_interleaved,
            format_rows,
            interleaved_totals,
            run_bench,
        )
        from realtime.presets import resolve_preset
        from scene.loading import load_scene

        presets = ("seed",)
        if preset is not None and preset != "seed":
            resolve_preset(preset)  # an unknown name is a one-line error before any work
            presets += (preset,)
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
