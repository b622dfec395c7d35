"""Option values shared by several commands: sizes (``--size WxH``), ``--variant EFFECT=NAME``
and comma-separated integers (``--sizes 256,512``). A malformed value is a one-line error.

The real-time commands (``render realtime``, ``view``, ``video``, ``tune``) read ``--size`` with
``parse_size``; the reference commands (``render reference``, ``bench reference``, ``validate
reference``) with ``parse_reference_size``, which also bounds each side.
"""

from __future__ import annotations

from scene.errors import UserError

MAX_REFERENCE_SIDE = 16384


class OptionError(UserError):
    """A command-line option with a malformed value."""


class SizeError(UserError):
    """A reference ``--size`` that is no WxH or out of bounds."""


def parse_size(text: str | None) -> tuple[int, int] | None:
    """"WxH" (two positive integers) -> (w, h); None stays None."""
    if text is None:
        return None
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() and int(p) > 0 for p in parts):
        raise OptionError(f"--size must look like 512x512, got {text!r}")
    return int(parts[0]), int(parts[1])


def parse_reference_size(text: str | None) -> tuple[int, int] | None:
    """"WxH" -> (w, h), each side between 1 and ``MAX_REFERENCE_SIDE``; None stays None."""
    if text is None:
        return None
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise SizeError(f"--size must look like 512x512, got {text!r}") from None
    if not (1 <= w <= MAX_REFERENCE_SIDE and 1 <= h <= MAX_REFERENCE_SIDE):
        raise SizeError(f"--size must be between 1x1 and {MAX_REFERENCE_SIDE}x"
                        f"{MAX_REFERENCE_SIDE}, got {text!r}")
    return w, h


def parse_variants(items: list[str]) -> dict[str, str]:
    """``["fresnel=schlick", ...]`` -> ``{"fresnel": "schlick", ...}``."""
    result = {}
    for item in items:
        effect, sep, name = item.partition("=")
        if not sep or not effect or not name:
            raise OptionError(f"--variant must look like EFFECT=NAME, got {item!r}")
        result[effect.strip()] = name.strip()
    return result


def parse_ints(text: str, option: str) -> tuple[int, ...]:
    """``"256,512"`` -> ``(256, 512)``, every value positive."""
    try:
        values = tuple(int(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise OptionError(f"{option} must be integers separated by commas, got {text!r}") from None
    if any(v <= 0 for v in values):
        raise OptionError(f"{option} must be positive, got {text!r}")
    return values
