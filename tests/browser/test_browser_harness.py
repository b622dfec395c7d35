"""The browser harness itself (``tests/browser/conftest.py``, ``page_problems.py``,
``page_tools.py``) on tiny pages written into ``tmp_path``: pixels read back exactly, the
offline rule, problems failing a test, keys, wheel and drags reaching the page."""

import socket
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.browser.chromium import CHROMIUM_ENV, chromium_path
from tests.browser.page_tools import (
    canvas_rgba,
    drag,
    element_rgba,
    press_keys,
    save_screenshot,
    scroll_wheel,
)

pytestmark = pytest.mark.browser
ROOT = Path(__file__).resolve().parents[2]
RED, GREEN, BLUE, WHITE = (255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255), (255,) * 4
# An 8x6 canvas shown at 80x60 CSS pixels: red, green, blue and white quadrants, and the key
# last pressed filling it (r: red, ArrowRight: green).
QUADRANTS = """<!doctype html><body style="margin:0">
<canvas id="c" width="8" height="6" style="width:80px;height:60px;image-rendering:pixelated">
</canvas><script>
const context = document.getElementById("c").getContext("2d");
[["#f00", 0, 0], ["#0f0", 4, 0], ["#00f", 0, 3], ["#fff", 4, 3]].forEach(([colour, x, y]) => {
    context.fillStyle = colour;
    context.fillRect(x, y, 4, 3);
});
addEventListener("keydown", event => {
    context.fillStyle = {r: "#f00", ArrowRight: "#0f0"}[event.key] || "#000";
    context.fillRect(0, 0, 8, 6);
    document.body.dataset.lastKey = event.key;
});
</script></body>"""


def write_page(folder: Path, body: str, name: str = "page.html") -> Path:
    path = folder / name
    path.write_text(body)
    return path


def quadrant_image(height: int, width: int) -> np.ndarray:
    image = np.empty((height, width, 4), dtype=np.uint8)
    image[: height // 2, : width // 2] = RED
    image[: height // 2, width // 2:] = GREEN
    image[height // 2:, : width // 2] = BLUE
    image[height // 2:, width // 2:] = WHITE
    return image


def test_a_canvas_drawn_by_a_script_reads_back_exactly(open_page, tmp_path):
    page = open_page(write_page(tmp_path, QUADRANTS))
    canvas = page.locator("#c")
    np.testing.assert_array_equal(canvas_rgba(canvas), quadrant_image(6, 8))
    np.testing.assert_array_equal(element_rgba(canvas), quadrant_image(60, 80))


def test_a_key_press_changes_the_canvas(open_page, tmp_path):
    page = open_page(write_page(tmp_path, QUADRANTS))
    canvas = page.locator("#c")
    for key, colour in [("r", RED), ("ArrowRight", GREEN)]:
        press_keys(page, key)
        page.wait_for_function("key => document.body.dataset.lastKey === key", arg=key)
        assert (canvas_rgba(canvas) == colour).all(), key


def test_wheel_and_drag_reach_the_element(open_page, tmp_path):
    page = open_page(write_page(tmp_path, """<body style="margin:0; height:3000px">
    <div id="pad" style="margin-top:1500px; width:200px; height:200px; background:#ccc"></div>
    <script>
    const pad = document.getElementById("pad"), seen = document.body.dataset;
    let start = null;
    pad.addEventListener("wheel", event => {
        event.preventDefault();
        seen.wheel = `${event.deltaX},${event.deltaY}`;
    }, {passive: false});
    pad.addEventListener("pointerdown", event => { start = [event.clientX, event.clientY]; });
    addEventListener("pointerup", event => {
        seen.drag = `${event.clientX - start[0]},${event.clientY - start[1]}`;
    });
    </script></body>"""))
    pad = page.locator("#pad")
    scroll_wheel(pad, 120, delta_x=-40)
    page.wait_for_function("() => document.body.dataset.wheel === '-40,120'")
    drag(pad, 40, -30)
    page.wait_for_function("() => document.body.dataset.drag === '40,-30'")


def test_a_screenshot_is_saved_to_a_path(open_page, tmp_path):
    page = open_page(write_page(tmp_path, QUADRANTS))
    path = save_screenshot(page.locator("#c"), tmp_path / "shots" / "canvas.png")
    with Image.open(path) as saved:
        np.testing.assert_array_equal(np.asarray(saved.convert("RGBA")), quadrant_image(60, 80))


def test_console_errors_and_uncaught_exceptions_are_recorded(open_page, tmp_path):
    page = open_page(write_page(tmp_path, "<p>quiet</p>"))
    with page.expect_console_message(lambda message: message.type == "error"):
        page.evaluate("console.error('boom', 42)")
    with page.expect_event("pageerror"):
        page.evaluate("setTimeout(() => { throw new Error('later'); })")
    problems = open_page.problems.take()
    assert len(problems) == 2, problems
    assert problems[0].startswith("console.error (") and problems[0].endswith("boom 42")
    assert problems[1].startswith("uncaught") and "later" in problems[1], problems
    open_page.check()  # nothing left after take()
    page.evaluate("console.error('again')")
    with pytest.raises(pytest.fail.Exception, match="console.error.*again"):
        open_page.check()


def test_requests_that_are_not_file_urls_are_blocked_and_reported(open_page, tmp_path):
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen()
        server.setblocking(False)
        origin = f"127.0.0.1:{server.getsockname()[1]}"
        write_page(tmp_path, "console.log('local script ran')", "local.js")
        page = open_page(write_page(tmp_path, f"""<script src="local.js"></script>
        <img src="http://{origin}/picture.png"><script src="missing.js"></script><script>
        const seen = document.body.dataset;
        fetch("http://{origin}/data.json").catch(() => {{ seen.fetch = "failed"; }});
        new WebSocket("ws://{origin}/live").onclose = () => {{ seen.socket = "closed"; }};
        </script>"""))
        page.wait_for_function("() => document.body.dataset.fetch === 'failed'")
        page.wait_for_function("() => document.body.dataset.socket === 'closed'")
        with pytest.raises(BlockingIOError):
            server.accept()  # nothing reached the network
    problems = open_page.problems.take()
    blocked = sorted(p.rsplit(" ", 1)[1] for p in problems if p.startswith("blocked"))
    assert blocked == [f"http://{origin}/data.json", f"http://{origin}/picture.png",
                       f"ws://{origin}/live"], problems
    missing = [p for p in problems if "missing.js" in p]
    assert missing and all("ERR_FILE_NOT_FOUND" in p for p in missing), problems
    assert len(problems) == len(blocked) + len(missing), problems


def test_opening_a_file_that_does_not_exist_is_an_error(open_page, tmp_path):
    with pytest.raises(FileNotFoundError, match="no page to open"):
        open_page(tmp_path / "nowhere.html")


def test_the_chromium_variable_chooses_the_browser(monkeypatch, tmp_path):
    found = chromium_path()
    monkeypatch.setenv(CHROMIUM_ENV, str(tmp_path / "no-chromium"))
    assert chromium_path() is None
    monkeypatch.setenv(CHROMIUM_ENV, str(found))
    assert chromium_path() == found


# A test module outside tests/browser that loads this folder's conftest as a plugin: three
# tests whose pages are fine, or whose problem is taken, pass; two fail on their page's problem.
PROVOKED = textwrap.dedent('''
    import pytest

    def page(tmp_path, script):
        path = tmp_path / "page.html"
        path.write_text(f"<script>{script}</script>")
        return path

    def test_console_error(open_page, tmp_path):
        open_page(page(tmp_path, "console.error('provoked')"))

    def test_uncaught(open_page, tmp_path):
        open_page(page(tmp_path, "null.field"))

    def test_clean(open_page, tmp_path):
        assert open_page(page(tmp_path, "console.log('fine')")).title() == ""

    def test_taken(open_page, tmp_path):
        open_page(page(tmp_path, "console.error('expected')"))
        assert "expected" in open_page.problems.take()[0]

    @pytest.mark.browser
    def test_marked_only():
        pass
''')


def run_provoked(tmp_path: Path, env_extra: dict) -> subprocess.CompletedProcess:
    test_file = tmp_path / "test_provoked_problems.py"
    test_file.write_text(PROVOKED)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "PYTHONPATH": str(ROOT), **env_extra}
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-rfs", "-p", "no:cacheprovider",
                           "-p", "tests.browser.conftest", "-c", str(ROOT / "pyproject.toml"),
                           "--rootdir", str(ROOT), str(test_file)],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)


def test_a_page_problem_fails_the_test_that_opened_the_page(tmp_path):
    done = run_provoked(tmp_path, {})
    assert "2 failed, 3 passed" in done.stdout, done.stdout + done.stderr
    failed = [line for line in done.stdout.splitlines() if line.startswith("FAILED")]
    assert len(failed) == 2, done.stdout
    assert "test_console_error - Failed: the browser" in failed[0], done.stdout
    assert "test_uncaught - Failed: the browser" in failed[1], done.stdout
    assert "page.html:1): provoked" in done.stdout, done.stdout
    assert "uncaught TypeError: Cannot read properties of null" in done.stdout, done.stdout


def test_browser_tests_skip_with_the_reason_where_chromium_is_missing(tmp_path):
    done = run_provoked(tmp_path, {CHROMIUM_ENV: str(tmp_path / "no-chromium")})
    assert done.returncode == 0 and "5 skipped" in done.stdout, done.stdout + done.stderr
    skips = [line for line in done.stdout.splitlines() if line.startswith("SKIPPED")]
    assert skips and all("Chromium not found" in line for line in skips), done.stdout
