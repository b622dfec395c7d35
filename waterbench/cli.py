"""The ``waterbench`` command line: one Typer app per module, joined here.

The top-level commands (``scenes``, ``compare``, ``video``, ``tune``, ``view``) are each their
module's Typer app added without a name, which puts its command at the top level; the groups
(``scene``, ``render``, ``bench``, ``validate``, ``study``, ``reference``) are their modules'
apps added under their names. Every error a user can cause (``scene.errors.UserError`` and
its subclasses) is printed as one line on stderr with exit status 2; an interruption exits 130
after what was finished is kept.
"""

from __future__ import annotations

import sys

import typer

from scene.errors import UserError
from waterbench import (
    bench,
    compare,
    reference_checks,
    render,
    scenes,
    study,
    tune,
    validate,
    video,
    view,
)

app = typer.Typer(no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
                  help="Measure real-time water optics against a physically based reference.")
TOP_LEVEL = (scenes.listing_app, compare.app, video.app, tune.app, view.app)
GROUPS = {"scene": scenes.app, "render": render.app, "bench": bench.app,
          "validate": validate.app, "study": study.app, "reference": reference_checks.app}
for command_app in TOP_LEVEL:
    app.add_typer(command_app)
for group_name, group_app in GROUPS.items():
    app.add_typer(group_app, name=group_name)


def main(argv: list[str] | None = None) -> int:
    try:
        status = app(args=argv, standalone_mode=False, prog_name="waterbench")
    except UserError as error:
        print(f"waterbench: error: {error}", file=sys.stderr)
        return 2
    except typer.Exit as done:
        return done.exit_code
    except typer.Abort:
        print("waterbench: interrupted", file=sys.stderr)
        return 130
    except typer.TyperException as error:  # a usage error (typer's own copy of click's)
        error.show()
        return error.exit_code
    except KeyboardInterrupt:
        print("waterbench: interrupted; finished work is kept", file=sys.stderr)
        return 130
    if status == 130:  # typer turns Ctrl-C into Exit(130)
        print("waterbench: interrupted; finished work is kept", file=sys.stderr)
    return status if type(status) is int else 0  # a command's typer.Exit(code)


if __name__ == "__main__":
    sys.exit(main())
