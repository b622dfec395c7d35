"""Where the browser tests find Chromium, why they cannot run, and how they launch it.

The tests drive the system's Chromium (Debian's ``chromium`` package, which ``make setup``
installs) through Playwright, never a browser that Playwright downloads. ``chromium_path()``
is ``$WATERBENCH_CHROMIUM`` when set, else Debian's browser binary
``/usr/lib/chromium/chromium`` (``/usr/bin/chromium`` is a launcher script that adds flags of
its own before it runs that binary), else ``chromium`` on PATH. ``browser_unusable()`` gives the
one-line reason the browser tests are skipped (Playwright not installed, no Chromium), or None.
``launch_options()`` are the keyword arguments of ``playwright.chromium.launch``: headless, and
Chromium's sandbox on except as root, where Chromium refuses to start with it.

Example::

    reason = browser_unusable()      # None where the tests can run
    browser = playwright.chromium.launch(**launch_options())
"""

from __future__ import annotations

import functools
import importlib.util
import os
import shutil
from pathlib import Path

CHROMIUM_ENV = "WATERBENCH_CHROMIUM"
DEBIAN_CHROMIUM = Path("/usr/lib/chromium/chromium")


def chromium_path() -> Path | None:
    """The Chromium executable the tests launch, or None where there is none."""
    chosen = os.environ.get(CHROMIUM_ENV)
    if chosen:
        candidates = [Path(chosen)]
    else:
        on_path = shutil.which("chromium")
        candidates = [DEBIAN_CHROMIUM] + ([Path(on_path)] if on_path else [])
    return next((c for c in candidates if c.is_file() and os.access(c, os.X_OK)), None)


@functools.cache
def browser_unusable() -> str | None:
    """Why the browser tests cannot run in this process (one line), or None where they can."""
    if importlib.util.find_spec("playwright") is None:
        return "Playwright is not installed (make setup installs the [test] extra)"
    if chromium_path() is None:
        chosen = os.environ.get(CHROMIUM_ENV)
        where = (f"${CHROMIUM_ENV}={chosen} is not an executable" if chosen
                 else f"neither {DEBIAN_CHROMIUM} nor chromium on PATH")
        return f"Chromium not found: {where} (make setup installs Debian's chromium)"
    return None


def launch_options() -> dict:
    """Keyword arguments of ``BrowserType.launch`` for the system's Chromium, headless."""
    return {"executable_path": str(chromium_path()), "headless": True,
            "chromium_sandbox": os.geteuid() != 0}
