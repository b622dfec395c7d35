"""Errors of the real-time renderer that a user can fix (the command line exits 2 on them)."""

from scene.errors import UserError


class ContextError(UserError):
    """No usable headless OpenGL 4.5 context."""


class VariantError(UserError):
    """An effect or variant name that does not exist."""


class RenderError(UserError):
    """A render that produced unusable values (NaN or infinity) or was asked for a bad size."""
