"""`waterbench render realtime` (the GLSL pipeline) and `waterbench render reference` (Mitsuba 3).

Examples::

    waterbench render realtime --scene pool --out out/pool --size 256x256 \\
        --variant fresnel=schlick --variant shadows=pcf --geometry grid
    waterbench render reference --scene pool --out out/ref --size 256x256 --quality preview
    waterbench render reference --scene pool --out out/seeds --size 32x24 --seeds 4

``--scene DIR/meta.json`` renders a render directory's scene again, with the options it was
made with (``experiments.runs.reproduce``); options given on the command line win.
"""

from __future__ import annotations

from pathlib import Path

import typer

import realtime
import reference
from experiments.runs.reproduce import record_scene, recorded_options
from experiments.runs.seed_renders import SEEDS_FILE, render_seeds, seed_dir_name
from realtime.presets import record_preset, resolve_preset
from realtime.texture_memory import check_fits
from scene.loading import load_scene, with_overrides
from waterbench.options import parse_reference_size, parse_size, parse_variants
from waterbench.overrides import apply_sets, set_option

app = typer.Typer(no_args_is_help=True, help="Render a scene with one renderer.")


@app.command("realtime")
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
    meta = realtime.render_realtime(loaded, out, size=chosen_size, variants=variants,
                                    geometry=geometry, warm_frames=warm_frames)
    meta = record_scene(out, loaded, chosen_size, {"variants": variants,
                                                   "geometry": geometry})
    if preset is not None:
        meta = record_preset(out, meta, preset)
    w, h = meta["size"]
    typer.echo(f"{meta['scene']}: {w}x{h} {meta['geometry']}: warm {meta['warm_ms']:.1f} ms "
               f"(median of {len(meta['warm_frames_ms'])} frames), cold "
               f"{meta['cold_ms']:.1f} ms (first frame, shader compilation included) "
               f"-> {out}")


@app.command("reference")
def render_reference_command(
    scene: str = typer.Option(..., "--scene", help="a shipped scene's name or a TOML file"),
    out: Path = typer.Option(..., "--out", help="render directory to write"),
    size: str = typer.Option(None, "--size", help="WxH, overrides camera.resolution"),
    quality: str = typer.Option(None, "--quality", help="preview|standard (default)|paper"),
    seed: int = typer.Option(None, "--seed", help="random seed (default 0)"),
    seeds: int = typer.Option(1, "--seeds", min=1,
                              help="with K > 1, seeds SEED..SEED+K-1 into OUT/seed-<n>/ and "
                                   "OUT/seeds.json"),
    sets: list[str] = set_option(),
) -> None:
    """Render the physically based reference (Mitsuba 3) of a scene (--scene
    DIR/meta.json renders a render directory's scene again, with its quality and seed)."""
    loaded = apply_sets(load_scene(scene), sets)
    recorded = recorded_options(scene)
    quality = quality or recorded.get("quality") or "standard"
    seed = seed if seed is not None else recorded.get("seed", 0)
    chosen_size = parse_reference_size(size) or loaded.camera.resolution
    if seeds > 1:
        render_seeds(loaded, out, size=chosen_size, quality=quality, first=seed, count=seeds,
                     on_render=lambda n, meta: typer.echo(
                         f"{out / seed_dir_name(n)}: seed {n}, "
                         f"{meta['total_ms'] / 1000:.1f}s"))
        typer.echo(f"{out}: {seeds} seeds {seed}..{seed + seeds - 1}, {chosen_size[0]}x"
                   f"{chosen_size[1]} {quality} -> {out / SEEDS_FILE}")
        return
    meta = reference.render_reference(loaded, out, size=chosen_size, quality=quality, seed=seed)
    meta = record_scene(out, loaded, chosen_size, {"quality": quality, "seed": seed})
    stages = ", ".join(f"{k} {v / 1000:.1f}s" for k, v in meta["timings"].items())
    typer.echo(f"{out}: {meta['size'][0]}x{meta['size'][1]} {meta['quality']} "
               f"({meta['backend']}), {meta['photons']} photons, {meta['spp']} spp, "
               f"{meta['total_ms'] / 1000:.1f}s ({stages})")
