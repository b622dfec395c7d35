"""`waterbench view SCENE`: the interactive viewer, in a window or headless.

    waterbench view pool                                  # a window (needs an X display)
    waterbench view pool --preset best --variant fresnel=schlick --size 384x384 --time 2
    waterbench view pool --headless --frames 30 --out out/view --keys "1,v,v,space,c"
    waterbench view --help-keys

The window uses moderngl-window's pyglet backend (OpenGL 4.5); ``--frames N`` closes it after N
frames. Headless plays N frames through EGL with the same session, key handler and HUD and
writes ``frame_0000.png``... into ``--out``; ``--keys`` applies one key per frame, in order.
An unknown key, a bad option and a missing display are one-line errors (exit 2).
"""

from __future__ import annotations

import typer

from realtime.context import get_context
from realtime.presets import resolve_preset
from realtime.texture_memory import check_fits
from reference.quality import preset as quality_preset
from scene.errors import UserError
from scene.loading import load_scene, with_overrides
from viewer.headless import play
from viewer.keys import help_text, parse_keys
from viewer.live import LiveView
from viewer.session import ViewerSession
from viewer.window import run_window
from waterbench.options import parse_size, parse_variants
from waterbench.overrides import apply_sets, set_option

app = typer.Typer()  # its one command joins the top level: `waterbench view`

DEFAULT_SIZE = "256x256"
KEYS_HELP = ("Keys (--keys applies one per frame, in order; full map: --help-keys): WASD/QE "
             "move, arrows turn, =/- zoom, tab orbit/fly, space pause, . step, [ ] speed, the "
             "digits cycle each effect's variant, p seed/best, v/b/f/F1-F10 views, g wireframe, "
             "c print the camera's TOML, t reference of this frame, x close it, h help, u HUD, "
             "escape quit.")


class ViewOptionError(UserError):
    """A ``waterbench view`` option that cannot be used as given."""


def build_session(ctx, scene_name: str, *, size: str, preset: str | None, variant: list[str],
                  sets: list[str], time: float | None, geometry: str, show_hud: bool,
                  quality: str, reference_renderer: str | None = None):
    """The scene with its overrides, a LiveView on ``ctx`` and the session around it."""
    loaded = load_scene(scene_name)
    if time is not None:
        loaded = with_overrides(loaded, {"water.time": time}, source="--time")
    loaded = apply_sets(loaded, sets)
    variants = resolve_preset(preset, parse_variants(variant))
    chosen_size = parse_size(size)
    check_fits(loaded, chosen_size)
    quality_preset(quality)  # an unknown quality fails now, not when the key is pressed
    live = LiveView(ctx, loaded, chosen_size, variants, geometry)
    return ViewerSession(live, loaded, show_hud=show_hud, reference_quality=quality,
                         reference_renderer=reference_renderer)


@app.command("view", help=__doc__.split("\n\n")[0] + "\n\n" + KEYS_HELP)
def view(
    scene: str = typer.Argument(None, help="shipped scene name or TOML file"),
    size: str = typer.Option(DEFAULT_SIZE, "--size", help="WxH of the rendered view"),
    preset: str = typer.Option(None, "--preset", help="seed | best; --variant wins"),
    variant: list[str] = typer.Option([], "--variant", help="EFFECT=NAME, repeatable"),
    time: float = typer.Option(None, "--time", help="water time t (s) to start at"),
    geometry: str = typer.Option("auto", "--geometry", help="auto, tessellation or grid"),
    headless: bool = typer.Option(False, "--headless", help="no window: EGL, PNG frames"),
    frames: int = typer.Option(None, "--frames", min=1,
                               help="frames to play (headless: required; window: quit "
                                    "after N)"),
    out: str = typer.Option(None, "--out", help="headless: folder of frame_NNNN.png"),
    keys: str = typer.Option(None, "--keys", help="headless: comma-separated key names, "
                             "one applied per frame in order (see --help-keys)"),
    no_hud: bool = typer.Option(False, "--no-hud", help="start with the HUD off"),
    quality: str = typer.Option("preview", "--quality",
                                help="reference on demand (key t): preview|standard|paper"),
    help_keys: bool = typer.Option(False, "--help-keys", help="print the key map and exit"),
    sets: list[str] = set_option(),
) -> None:
    if help_keys:
        typer.echo(help_text())
        return
    if scene is None:
        raise ViewOptionError("view needs a SCENE (a shipped scene's name or a TOML file)")
    scripted = parse_keys(keys)
    options = dict(size=size, preset=preset, variant=variant, sets=sets, time=time,
                   geometry=geometry, show_hud=not no_hud, quality=quality)
    if headless:
        run_headless(scene, options, frames, out, scripted)
    else:
        if out is not None or keys is not None:
            raise ViewOptionError("--out and --keys are for --headless runs")
        drawn = run_window(lambda ctx: build_session(ctx, scene, **options),
                           parse_size(size), frames)
        typer.echo(f"window closed after {drawn} frames")


def run_headless(scene: str, options: dict, frames: int | None, out: str | None,
                 keys: list[str]) -> None:
    if frames is None or out is None:
        raise ViewOptionError("--headless needs --frames N and --out DIR")
    session = build_session(get_context(), scene, **options)
    try:
        frame_ms = play(session, frames, out, keys)
    finally:
        session.close()
    typer.echo(f"{frames} frames -> {out}: {frame_time_summary(frame_ms)} at {options['size']}")


def frame_time_summary(frame_ms: list[float]) -> str:
    """The HUD's ms figures: the mean of the warm frames and the first (cold) frame."""
    if not frame_ms:
        return "no live frames drawn"
    if len(frame_ms) == 1:
        return f"one frame (cold, shaders compiled) {frame_ms[0]:.1f} ms"
    warm = frame_ms[1:]
    return (f"mean frame time {sum(warm) / len(warm):.1f} ms over {len(warm)} warm frames "
            f"(first, cold frame {frame_ms[0]:.1f} ms)")

