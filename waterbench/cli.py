"""The ``waterbench`` command line: one Typer app, its groups filled by one module each.

Every error a user can cause (``scene.errors.UserError`` and its subclasses) is printed as one
line on stderr with exit status 2; an interruption exits 130 after what was finished is kept.
"""

from __future__ import annotations

import sys

import click
import typer

from scene.errors import UserError

app = typer.Typer(no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
                  help="Measure real-time water optics against a physically based reference.")
scene_app = typer.Typer(no_args_is_help=True, help="Check and show scene files.")
render_app = typer.Typer(no_args_is_help=True, help="Render a scene with one renderer.")
bench_app = typer.Typer(no_args_is_help=True, help="Print speed benchmarks.")
validate_app = typer.Typer(no_args_is_help=True, help="Check a renderer against ground truth.")
study_app = typer.Typer(no_args_is_help=True, help="Run error studies and make figures.")
for group, name in ((scene_app, "scene"), (render_app, "render"), (bench_app, "bench"),
                    (validate_app, "validate"), (study_app, "study")):
    app.add_typer(group, name=name)


def _register_commands() -> None:
    from waterbench import (
        commands_compare,
        commands_scene,
        commands_tune,
        commands_video,
        commands_view,
    )

    commands_scene.register(app, scene_app)
    commands_compare.register(app)
    commands_video.register(app)
    commands_tune.register(app)
    commands_view.register(app)
    for module_name in ("commands_realtime", "commands_reference", "commands_study"):
        try:
            module = __import__(f"waterbench.{module_name}", fromlist=["register"])
        except ModuleNotFoundError as error:
            if error.name != f"waterbench.{module_name}":
                raise
            continue
        module.register(render=render_app, bench=bench_app, validate=validate_app,
                        study=study_app)


_register_commands()


def main(argv: list[str] | None = None) -> int:
    try:
        status = app(args=argv, standalone_mode=False, prog_name="waterbench")
    except UserError as error:
        print(f"waterbench: error: {error}", file=sys.stderr)
        return 2
    except click.exceptions.Exit as done:
        return done.exit_code
    except click.exceptions.Abort:
        print("waterbench: interrupted", file=sys.stderr)
        return 130
    except click.ClickException as error:
        error.show()
        return 2
    except KeyboardInterrupt:
        print("waterbench: interrupted; finished work is kept", file=sys.stderr)
        return 130
    if status == 130:  # typer turns Ctrl-C into Exit(130)
        print("waterbench: interrupted; finished work is kept", file=sys.stderr)
    return status if type(status) is int else 0  # a command's typer.Exit(code)


if __name__ == "__main__":
    sys.exit(main())
