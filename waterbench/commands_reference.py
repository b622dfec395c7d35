"""`waterbench render reference`, `waterbench bench reference`, `waterbench validate reference`.

    waterbench render reference --scene pool --out out/ref --size 256x256 --quality preview
    waterbench bench reference --scene pool
    waterbench validate reference --scene flat --size 48x48 --spp 4096
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import typer

from scene.errors import UserError
from scene.loading import load_scene, with_overrides
from waterbench.overrides import apply_sets, set_option


class SizeError(UserError):
    pass


def parse_size(text: str | None) -> tuple[int, int] | None:
    """"WxH" -> (w, h); None stays None."""
    if text is None:
        return None
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise SizeError(f"--size must look like 512x512, got {text!r}") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise SizeError(f"--size must be between 1x1 and 16384x16384, got {text!r}")
    return w, h


def register(render: typer.Typer, bench: typer.Typer, validate: typer.Typer,
             study: typer.Typer) -> None:
    @render.command("reference")
    def render_reference_cmd(
        scene: str = typer.Option(..., "--scene", help="a shipped scene's name or a TOML file"),
        out: Path = typer.Option(..., "--out", help="render directory to write"),
        size: str = typer.Option(None, "--size", help="WxH, overrides camera.resolution"),
        quality: str = typer.Option(None, "--quality", help="preview|standard (default)|paper"),
        seed: int = typer.Option(None, "--seed", help="random seed (default 0)"),
        sets: list[str] = set_option(),
    ) -> None:
        """Render the physically based reference (Mitsuba 3) of a scene (--scene
        DIR/meta.json renders a render directory's scene again, with its quality and seed)."""
        from experiments.runs.reproduce import record_scene, recorded_options
        from reference import render_reference

        loaded = apply_sets(load_scene(scene), sets)
        recorded = recorded_options(scene)
        quality = quality or recorded.get("quality") or "standard"
        seed = seed if seed is not None else recorded.get("seed", 0)
        chosen_size = parse_size(size) or loaded.camera.resolution
        meta = render_reference(loaded, out, size=chosen_size, quality=quality, seed=seed)
        meta = record_scene(out, loaded, chosen_size, {"quality": quality, "seed": seed})
        stages = ", ".join(f"{k} {v / 1000:.1f}s" for k, v in meta["timings"].items())
        typer.echo(f"{out}: {meta['size'][0]}x{meta['size'][1]} {meta['quality']} "
                   f"({meta['variant']}), {meta['photons']} photons, {meta['spp']} spp, "
                   f"{meta['total_ms'] / 1000:.1f}s ({stages})")

    @bench.command("reference")
    def bench_reference_cmd(
        scene: str = typer.Option("pool", "--scene"),
        photons: int = typer.Option(1 << 24, "--photons", help="photon paths to time"),
        size: str = typer.Option("128x128", "--size", help="WxH of the timed render"),
        quality: str = typer.Option("preview", "--quality", help="quality of the timed render"),
        seeds: int = typer.Option(1, "--seeds", min=1,
                                  help="renders with seeds 0..N-1; with 2 or more, the "
                                       "seed-to-seed SSIM and mean radiance of seeds 0 and 1"),
    ) -> None:
        """Print light-tracer photon paths/s and the per-stage times of one render."""
        from reference import render_reference
        from reference.bench import photon_throughput

        loaded = load_scene(scene)
        rate = photon_throughput(loaded, photons=photons)
        typer.echo(f"light tracer: {rate['photons']} photon paths in {rate['seconds']:.2f}s = "
                   f"{rate['paths_per_second'] / 1e6:.2f} M paths/s "
                   f"(water mesh {rate['water_triangles']} triangles)")
        with tempfile.TemporaryDirectory() as tmp:
            for seed in range(seeds):
                out = Path(tmp) / f"seed{seed}"
                meta = render_reference(loaded, out, size=parse_size(size), quality=quality,
                                        seed=seed)
                typer.echo(f"render, seed {seed}:")
                for stage, ms in meta["timings"].items():
                    typer.echo(f"  {stage:18s} {ms / 1000:8.2f} s")
                typer.echo(f"  {'total':18s} {meta['total_ms'] / 1000:8.2f} s "
                           f"({meta['size'][0]}x{meta['size'][1]} {quality})")
            if seeds >= 2:
                typer.echo(seed_to_seed_line(Path(tmp) / "seed0", Path(tmp) / "seed1"))

    @validate.command("reference")
    def validate_reference_cmd(
        scene: str = typer.Option(..., "--scene"),
        size: str = typer.Option("48x48", "--size", help="WxH (keep it small)"),
        spp: int = typer.Option(4096, "--spp", help="samples per pixel of the plain render"),
        quality: str = typer.Option("preview", "--quality", help="quality of the hybrid"),
        sun_radius: float = typer.Option(None, "--sun-radius",
                                         help="sun angular radius (deg) for both renders"),
        out: Path = typer.Option(None, "--out", help="where to keep the renders"),
    ) -> None:
        """Compare the hybrid reference with Mitsuba's plain volpath and an intersectable sun."""
        from reference.validation import validate as run_validation

        loaded = load_scene(scene)
        if sun_radius is not None:
            loaded = with_overrides(loaded, {"sun.angular_radius_deg": sun_radius},
                                    "--sun-radius")
        with tempfile.TemporaryDirectory() as tmp:
            report = run_validation(loaded, out or tmp, size=parse_size(size), plain_spp=spp,
                                    quality=quality)
        typer.echo(f"{report['scene']} {size}: hybrid {report['hybrid_spp']} spp + "
                   f"{report['photons']} photons vs plain volpath {spp} spp")
        for name, r in report["regions"].items():
            typer.echo(f"  {name:6s} {r['pixels']:6d} px  mean hybrid {r['mean_hybrid']:.4f} "
                       f"plain {r['mean_plain']:.4f}  rms diff {r['rms_difference']:.4f}  "
                       f"rms noise {r['rms_noise']:.4f}  ratio {r['ratio']:.2f}  "
                       f"mean diff {r['mean_difference_in_sigma']:+.1f} sigma")


def seed_to_seed_line(first: Path, second: Path) -> str:
    """The reference's own noise: composite SSIM of two seeds (all pixels and the water)
    and the mean radiance of each, as the study's noise floor measures it."""
    import numpy as np

    from experiments.measure.metrics import ssim_image
    from scene.images import read_exr

    a, b = read_exr(first / "final.exr"), read_exr(second / "final.exr")
    water = read_exr(first / "water_mask.exr") > 0.5
    # summed in float64: a float32 mean of a 512^2 render was off by 3.4e-4
    means = [", ".join(f"{v:.5f}" for v in img.reshape(-1, 3).astype(np.float64).mean(0))
             for img in (a, b)]
    return (f"seed 0 vs 1: composite SSIM {ssim_image(a, b):.4f}, on the water "
            f"{ssim_image(a, b, water):.4f}; mean radiance (r, g, b) {means[0]} vs "
            f"{means[1]}")
