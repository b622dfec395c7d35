"""``waterbench view`` in a real X server: an ``Xvfb`` display started for the test, a GL 4.5
window opened by moderngl-window's pyglet backend, three frames, a clean exit."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

STARTUP_SECONDS = 10.0


def free_display() -> int:
    """A display number with no X socket or lock file."""
    for number in range(90, 200):
        if not Path(f"/tmp/.X11-unix/X{number}").exists() and \
                not Path(f"/tmp/.X{number}-lock").exists():
            return number
    pytest.skip("no free X display number between :90 and :199")


@pytest.fixture()
def x_display():
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (make setup installs it)")
    number = free_display()
    server = subprocess.Popen(["Xvfb", f":{number}", "-screen", "0", "640x480x24", "-nolisten",
                               "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + STARTUP_SECONDS
    while not Path(f"/tmp/.X11-unix/X{number}").exists():
        if server.poll() is not None or time.monotonic() > deadline:
            server.kill()
            reason = server.communicate()[1].decode(errors="replace").strip().splitlines()
            pytest.skip(f"Xvfb :{number} did not start ({reason[-1] if reason else 'timeout'})")
        time.sleep(0.05)
    yield f":{number}"
    server.terminate()
    server.communicate(timeout=10)  # waits, and closes the stderr pipe


@pytest.mark.gl
def test_view_opens_a_window_for_three_frames(x_display):
    env = {**os.environ, "DISPLAY": x_display}
    run = subprocess.run([sys.executable, "-m", "waterbench.cli", "view", "pool", "--frames",
                          "3", "--size", "96x96"], env=env, capture_output=True, text=True,
                         timeout=180)
    assert run.returncode == 0, run.stderr
    assert "window closed after 3 frames" in run.stdout


def test_every_key_of_the_key_map_has_a_window_key(x_display):
    code = ("from moderngl_window.context.pyglet.keys import Keys\n"
            "from viewer.keys import BY_NAME\n"
            "from viewer.window import key_codes\n"
            "missing = sorted(set(BY_NAME) - set(key_codes(Keys).values()))\n"
            "print(missing)\n"
            "raise SystemExit(1 if missing else 0)\n")
    run = subprocess.run([sys.executable, "-c", code], env={**os.environ, "DISPLAY": x_display},
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
