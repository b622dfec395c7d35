"""Fixtures of the browser tests: one headless Chromium per session and ``open_page``.

``browser`` is the system's Chromium driven by Playwright (``tests/browser/chromium.py``),
launched once, at the first test that needs it. ``open_page(path)`` opens a local HTML file in
a fresh browser context of that test (viewport ``VIEWPORT``, default timeout
``TIMEOUT_MS``) and returns the Playwright ``Page``; it may be called again for more pages of
the same context. The context is offline: a request that is not ``file://`` is blocked. Every
console error, uncaught exception, failed or blocked request is recorded
(``tests/browser/page_problems.py``), and after the test body passes the test fails listing
them; ``open_page.problems.take()`` collects those a test provokes on purpose.

A test marked ``browser``, and any test that uses these fixtures, is skipped with the one-line
reason of ``browser_unusable()`` where Playwright or Chromium is missing.

Example::

    @pytest.mark.browser
    def test_title(open_page, tmp_path):
        page = open_page(write_report(tmp_path) / "index.html")
        assert page.title() == "Report"
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from tests.browser.chromium import browser_unusable, launch_options
from tests.browser.page_problems import PageProblems

if TYPE_CHECKING:
    from playwright.sync_api import Browser, BrowserContext, Page

VIEWPORT = {"width": 1280, "height": 800}
TIMEOUT_MS = 10_000
_OPENER = pytest.StashKey["PageOpener"]()


class PageOpener:
    """Opens local HTML files in one browser context whose problems it records."""

    def __init__(self, browser: Browser) -> None:
        self.problems = PageProblems()
        self._browser = browser
        self._context: BrowserContext | None = None
        self._pages: list[Page] = []

    def __call__(self, path: Path | str) -> Page:
        """A new page showing the local file ``path``, after its ``load`` event."""
        path = Path(path).resolve()
        if not path.is_file():
            raise FileNotFoundError(f"no page to open: {path}")
        page = self._ensure_context().new_page()
        self.problems.watch_page(page)
        self._pages.append(page)
        page.goto(path.as_uri())
        return page

    def check(self) -> None:
        """Fails the test when its pages reported problems, counting every event a page sent
        before this call: one evaluation per open page brings in the events queued ahead of it."""
        for page in self._pages:
            if not page.is_closed():
                page.evaluate("0")
        self.problems.check()

    def close(self) -> None:
        if self._context is not None:
            self._context.close()
            self._context = None

    def _ensure_context(self) -> BrowserContext:
        if self._context is None:
            self._context = self._browser.new_context(viewport=VIEWPORT)
            self._context.set_default_timeout(TIMEOUT_MS)
            self.problems.watch(self._context)
        return self._context


def pytest_runtest_setup(item):
    if item.get_closest_marker("browser"):
        reason = browser_unusable()
        if reason:
            pytest.skip(reason)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item):
    """After a test body that passed, fails the test when its pages reported problems."""
    outcome = yield
    opener = item.stash.get(_OPENER, None)
    if opener is not None:
        opener.check()
    return outcome


@pytest.fixture(scope="session")
def browser():
    """Headless Chromium for the whole session; skips the test where it cannot run."""
    reason = browser_unusable()
    if reason:
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright

    playwright = sync_playwright().start()
    try:
        launched = playwright.chromium.launch(**launch_options())
    except Exception:
        playwright.stop()
        raise
    yield launched
    launched.close()
    playwright.stop()


@pytest.fixture
def open_page(browser, request):
    """``open_page(path) -> Page`` for local files; the test fails on any page problem."""
    opener = PageOpener(browser)
    request.node.stash[_OPENER] = opener
    yield opener
    opener.close()
