"""`waterbench validate reference | footprint`: the hybrid reference against Mitsuba's plain
volpath, and its per-pixel terms against their pixel-footprint average.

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

import reference
from experiments.measure.effects import EFFECTS, load_buffers
from experiments.measure.footprint import FOOTPRINT_EFFECTS, MASKS, footprint_rows
from reference.memory import check_fits
from scene.files import write_json
from scene.loading import load_scene, with_overrides
from waterbench.options import MAX_REFERENCE_SIDE, OptionError, parse_reference_size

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


@app.command("footprint")
def validate_footprint_command(
    scene: str = typer.Option(..., "--scene"),
    size: str = typer.Option("64x64", "--size", help="WxH of the centre-sampled renders"),
    factor: int = typer.Option(2, "--factor",
                               help="the footprint render has factor x factor pixels per pixel"
                                    " (2 or more)"),
    quality: str = typer.Option("preview", "--quality", help="quality of every render"),
    out: Path = typer.Option(None, "--out", help="where to keep the renders and "
                             "footprint.json"),
) -> None:
    """Score the reference's centre-sampled terms against their pixel-footprint average (a
    render factor times larger, box-averaged), beside the seed-to-seed floor."""
    if factor < 2:
        raise OptionError(f"--factor must be 2 or more (a footprint of one pixel is its "
                          f"centre), got {factor}")
    width, height = parse_reference_size(size)
    # the large render's size and memory are refused before any render is made
    big = (width * factor, height * factor)
    if max(big) > MAX_REFERENCE_SIDE:
        raise OptionError(f"--size {size} times --factor {factor} is {big[0]}x{big[1]}, above "
                          f"the largest reference, {MAX_REFERENCE_SIDE}x{MAX_REFERENCE_SIDE}")
    loaded = load_scene(scene)
    check_fits(loaded, big, quality)
    stems = tuple(EFFECTS[name].buffer for name in FOOTPRINT_EFFECTS) + MASKS
    with tempfile.TemporaryDirectory() as tmp:
        out_dir = Path(out or tmp)
        renders = {}
        for name, render_size, seed in (("seed-0", (width, height), 0),
                                        ("seed-1", (width, height), 1),
                                        ("footprint", big, 2)):
            reference.render_reference(loaded, out_dir / name, size=render_size,
                                       quality=quality, seed=seed)
            renders[name] = load_buffers(out_dir / name, stems)
        rows = footprint_rows([renders["seed-0"], renders["seed-1"]], renders["footprint"],
                              factor)
        write_json(out_dir / "footprint.json", {"scene": loaded.name, "size": [width, height],
                                                "factor": factor, "quality": quality,
                                                "rows": rows})
    typer.echo(f"{loaded.name} {width}x{height} {quality}: centre-sampled terms (seed 0) "
               f"against their {factor}x{factor} footprint average (seed 2), beside seed 1 "
               f"against seed 0")
    for row in rows:
        typer.echo(f"  {row['effect']:10s} {row['metric']:5s} centre vs footprint "
                   f"{row['centre_vs_footprint']:8.4f}   seed floor {row['seed_floor']:8.4f}")
