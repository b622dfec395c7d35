"""`waterbench validate reference`: the hybrid reference against Mitsuba's plain volpath.

Each renderer makes independent batches (the hybrid ``--seeds`` ordinary renders, the plain
volpath ``--batches`` renders sharing ``--spp``), and Welch's t-test compares the batch means
of each region (all pixels, the water's, the rest) and channel; Sidak over those tests keeps
the family-wise level at ``--alpha``. One line per region gives the means, t, the degrees of
freedom, p and agree/differ; validation.json in ``--out`` keeps every number. The exit status
is 1 when any region differs, 0 when all agree, so the command can gate a change::

    waterbench validate reference --scene flat --size 48x48 --spp 4096 --seeds 4 --batches 8
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import typer

from scene.files import write_json
from scene.loading import load_scene, with_overrides
from waterbench.options import OptionError, parse_reference_size

app = typer.Typer(no_args_is_help=True, help="Check a renderer against ground truth.")


def check_counts(spp: int, seeds: int, batches: int, alpha: float) -> None:
    """A one-line error for counts the test cannot use."""
    if spp < 1:
        raise OptionError(f"--spp must be positive, got {spp}")
    if seeds < 2 or batches < 2:
        raise OptionError(f"--seeds and --batches must be 2 or more (a spread needs two "
                          f"values), got {seeds} and {batches}")
    if not 0.0 < alpha < 1.0:
        raise OptionError(f"--alpha must lie between 0 and 1, got {alpha}")


def _values(values, spec: str) -> str:
    return " ".join(format(v, spec) for v in values)


def region_line(name: str, region: dict) -> str:
    """One region's means, t, degrees of freedom and p per channel, and its verdict."""
    verdict = "agree" if region["agree"] else "DIFFER"
    return (f"  {name:6s} {region['pixels']:6d} px  mean hybrid "
            f"{_values(region['mean_hybrid'], '.4f')}  plain {_values(region['mean_plain'], '.4f')}"
            f"  t {_values(region['t'], '+.2f')}  dof {_values(region['dof'], '.1f')}"
            f"  p {_values(region['p'], '.2g')}  ratio {region['ratio']:.2f}  {verdict}")


@app.command("reference")
def validate_reference_command(
    scene: str = typer.Option(..., "--scene"),
    size: str = typer.Option("48x48", "--size", help="WxH (keep it small)"),
    spp: int = typer.Option(4096, "--spp", help="samples per pixel of the plain render, "
                            "shared by its batches"),
    seeds: int = typer.Option(4, "--seeds", help="independent hybrid renders (2 or more)"),
    batches: int = typer.Option(8, "--batches",
                                help="independent plain renders of spp / batches samples"),
    alpha: float = typer.Option(0.01, "--alpha", help="family-wise level over all tests"),
    quality: str = typer.Option("preview", "--quality", help="quality of the hybrid"),
    sun_radius: float = typer.Option(None, "--sun-radius",
                                     help="sun angular radius (deg) for both renders"),
    out: Path = typer.Option(None, "--out", help="where to keep the renders and "
                             "validation.json"),
) -> None:
    """Compare the hybrid reference with Mitsuba's plain volpath and an intersectable sun;
    exit 1 when a region differs."""
    check_counts(spp, seeds, batches, alpha)
    image_size = parse_reference_size(size)
    from experiments.measure.validation_tests import region_tests  # heavy: scipy
    from reference.validation import render_validation  # heavy: Mitsuba's scene building

    loaded = load_scene(scene)
    if sun_radius is not None:
        loaded = with_overrides(loaded, {"sun.angular_radius_deg": sun_radius},
                                "--sun-radius")
    with tempfile.TemporaryDirectory() as tmp:
        out_dir = Path(out or tmp)
        renders = render_validation(loaded, out_dir, size=image_size,
                                    plain_spp=spp, seeds=seeds, batches=batches,
                                    quality=quality)
        report = {"scene": loaded.name, "size": list(image_size),
                  "hybrid_spp": renders.hybrid_spp, "photons": renders.photons,
                  "plain_spp": renders.plain_spp,
                  **region_tests(renders.hybrid, renders.plain, renders.regions(), alpha=alpha)}
        write_json(out_dir / "validation.json", report)
    typer.echo(f"{report['scene']} {size}: hybrid {seeds} seeds x {renders.hybrid_spp} spp + "
               f"{renders.photons} photons vs plain volpath {batches} batches, "
               f"{renders.plain_spp} spp in all")
    typer.echo(f"  Welch's t-test of the batch means per region and channel (R G B); Sidak "
               f"level {report['level']:.3g} per test for alpha {alpha:g} over "
               f"{report['tests']} tests")
    for name, region in report["regions"].items():
        typer.echo(region_line(name, region))
    differing = [name for name, region in report["regions"].items() if not region["agree"]]
    if differing:
        typer.echo(f"the renderers differ in: {', '.join(differing)}")
        raise typer.Exit(1)
    typer.echo("the renderers agree in every region")
