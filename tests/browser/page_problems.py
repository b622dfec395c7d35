"""What went wrong in a browser context while a test drove it, and the offline rule.

``PageProblems.watch(context)`` makes a Playwright ``BrowserContext`` offline: every request
that is not ``file://`` is aborted before it leaves the browser and recorded (``data:`` and
``blob:`` URLs never become requests), and so is every WebSocket. ``watch_page(page)`` records
a page's ``console.error`` messages, uncaught exceptions, failed requests and a crash. Each
problem is one line of text. ``take()`` returns the problems so far and forgets them, for a test
that provokes one on purpose; ``check()`` fails the test, listing them, when any are left.

Example::

    problems = PageProblems()
    problems.watch(context)
    page = context.new_page()
    problems.watch_page(page)
    page.goto(uri)
    problems.check()    # pytest.fail("...console.error (file:///...:3): boom") when one was logged
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from playwright.sync_api import (
        BrowserContext,
        ConsoleMessage,
        Error,
        Page,
        Request,
        Route,
        WebSocketRoute,
    )

ALLOWED_SCHEME = "file://"  # the only requests a report page may make


class PageProblems:
    """The problems of one browser context, one line each, in the order they happened."""

    def __init__(self) -> None:
        self._lines: list[str] = []
        self._blocked: set[str] = set()

    def watch(self, context: BrowserContext) -> None:
        """Blocks and records every request of ``context`` that is not ``file://``."""
        context.route("**/*", self._route)
        context.route_web_socket("**/*", self._web_socket)

    def watch_page(self, page: Page) -> None:
        """Records ``page``'s console errors, uncaught exceptions, failed requests and crash."""
        page.on("console", self._console)
        page.on("pageerror", self._uncaught)
        page.on("requestfailed", self._request_failed)
        page.on("crash", lambda _: self._lines.append(f"page crashed: {page.url}"))

    def take(self) -> list[str]:
        """The problems recorded so far; they are forgotten, so ``check`` passes after it."""
        taken, self._lines = self._lines, []
        return taken

    def check(self) -> None:
        """Fails the running test when any problem is recorded, listing them all."""
        if self._lines:
            shown = "\n  ".join(self.take())
            pytest.fail(f"the browser reported problems:\n  {shown}", pytrace=False)

    def _route(self, route: Route) -> None:
        url = route.request.url
        if url.startswith(ALLOWED_SCHEME):
            route.continue_()
            return
        self._blocked.add(url)
        self._lines.append(f"blocked request (the tests are offline, only file://): {url}")
        route.abort("blockedbyclient")

    def _web_socket(self, socket: WebSocketRoute) -> None:
        self._lines.append(f"blocked WebSocket (the tests are offline): {socket.url}")
        socket.close()

    def _console(self, message: ConsoleMessage) -> None:
        if message.type != "error":
            return
        where = message.location.get("url", "")
        if where in self._blocked:
            return  # the browser's own "Failed to load resource" for a request blocked above
        line = message.location.get("lineNumber")
        at = f"{where}:{line + 1}" if where and line is not None else where or "?"
        self._lines.append(f"console.error ({at}): {message.text}")

    def _uncaught(self, error: Error) -> None:
        lines = (line.strip() for line in (error.stack or "").splitlines())
        frames = [line for line in lines if line.startswith("at ")]
        where = f" ({frames[0]})" if frames else ""
        self._lines.append(f"uncaught {error.name}: {error.message}{where}")

    def _request_failed(self, request: Request) -> None:
        if request.url not in self._blocked:
            self._lines.append(f"request failed ({request.failure}): {request.url}")
