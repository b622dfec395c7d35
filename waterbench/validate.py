"""`waterbench validate reference`: the hybrid reference against Mitsuba's plain volpath.

    waterbench validate reference --scene flat --size 48x48 --spp 4096
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import typer

from scene.loading import load_scene, with_overrides
from waterbench.options import parse_reference_size

app = typer.Typer(no_args_is_help=True, help="Check a renderer against ground truth.")


@app.command("reference")
def validate_reference_command(
    scene: str = typer.Option(..., "--scene"),
    size: str = typer.Option("48x48", "--size", help="WxH (keep it small)"),
    spp: int = typer.Option(4096, "--spp", help="samples per pixel of the plain render"),
    quality: str = typer.Option("preview", "--quality", help="quality of the hybrid"),
    sun_radius: float = typer.Option(None, "--sun-radius",
                                     help="sun angular radius (deg) for both renders"),
    out: Path = typer.Option(None, "--out", help="where to keep the renders"),
) -> None:
    """Compare the hybrid reference with Mitsuba's plain volpath and an intersectable sun."""
    from reference.validation import validate  # heavy: scipy and Mitsuba's scene building

    loaded = load_scene(scene)
    if sun_radius is not None:
        loaded = with_overrides(loaded, {"sun.angular_radius_deg": sun_radius},
                                "--sun-radius")
    with tempfile.TemporaryDirectory() as tmp:
        report = validate(loaded, out or tmp, size=parse_reference_size(size), plain_spp=spp,
                          quality=quality)
    typer.echo(f"{report['scene']} {size}: hybrid {report['hybrid_spp']} spp + "
               f"{report['photons']} photons vs plain volpath {spp} spp")
    for name, r in report["regions"].items():
        typer.echo(f"  {name:6s} {r['pixels']:6d} px  mean hybrid {r['mean_hybrid']:.4f} "
                   f"plain {r['mean_plain']:.4f}  rms diff {r['rms_difference']:.4f}  "
                   f"rms noise {r['rms_noise']:.4f}  ratio {r['ratio']:.2f}  "
                   f"mean diff {r['mean_difference_in_sigma']:+.1f} sigma")
