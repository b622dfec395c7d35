"""`waterbench scenes`, `waterbench scene check FILE`, `waterbench scene show NAME|FILE`.

``app`` is the ``scene`` group; ``listing_app`` holds the top-level ``scenes`` command.
"""

from __future__ import annotations

import typer

from scene.loading import dump_toml, load_scene, shipped_scenes

app = typer.Typer(no_args_is_help=True, help="Check and show scene files.")
listing_app = typer.Typer()


@listing_app.command("scenes")
def scenes() -> None:
    """List the shipped scenes."""
    for name, path in shipped_scenes().items():
        typer.echo(f"{name:10s} {load_scene(path).description}")


@app.command("check")
def check(file: str = typer.Argument(..., help="a scene TOML file or a shipped name")) -> None:
    """Validate a scene file; exits 2 with the offending key if it is wrong."""
    scene = load_scene(file)
    typer.echo(f"ok: {scene.name} ({len(scene.water.waves)} waves, "
               f"{len(scene.objects)} objects)")


@app.command("show")
def show(name: str = typer.Argument(..., help="a shipped scene's name or a TOML file")) -> None:
    """Print the fully resolved scene (every default filled in) as TOML."""
    typer.echo(dump_toml(load_scene(name)), nl=False)
