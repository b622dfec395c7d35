"""Suite-wide settings: the hypothesis profiles of the fuzz tests and their tally, and the
``gl`` fixture (the headless OpenGL context, or a skip).

The fuzz tests (``tests/fuzz``, marked ``slow``) run the ``thorough`` profile, 1,000 generated
inputs per kind, when the ``-m`` expression asks for slow tests (``pytest -m slow tests/fuzz``);
without one (``make test``) they run the ``default`` profile, 25 inputs per kind, so that the
suite stays fast. ``WATERBENCH_FUZZ=default|thorough`` overrides the choice. The terminal
summary prints, per kind, how many inputs were tried and which exit codes they got.
"""

from __future__ import annotations

import os
import re

import pytest
from hypothesis import HealthCheck, settings

from tests.fuzz.tally import FUZZ_TALLY

settings.register_profile("default", max_examples=25, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
settings.register_profile("thorough", max_examples=1000, deadline=None,
                          suppress_health_check=list(HealthCheck))
# "slow" in the -m expression, not negated ("-m slow", "-m 'slow and not gl'")
_ASKS_FOR_SLOW = re.compile(r"(?<!not )\bslow\b")


def fuzz_profile(mark_expression: str, override: str | None) -> str:
    """The hypothesis profile of this run: ``override`` if given, else ``thorough`` when the
    ``-m`` expression selects slow tests, else ``default``."""
    if override:
        return override
    return "thorough" if _ASKS_FOR_SLOW.search(mark_expression or "") else "default"


def pytest_configure(config):
    settings.load_profile(fuzz_profile(config.getoption("markexpr", ""),
                                       os.environ.get("WATERBENCH_FUZZ")))


@pytest.fixture(scope="session")
def gl():
    """The headless OpenGL 4.5 context; skips the test where none can be made."""
    from realtime.context import get_context
    from realtime.errors import ContextError

    try:
        return get_context()
    except ContextError as error:
        pytest.skip(str(error))


def pytest_terminal_summary(terminalreporter):
    if not FUZZ_TALLY:
        return
    terminalreporter.section("fuzzed inputs")
    for kind, codes in sorted(FUZZ_TALLY.items()):
        shown = ", ".join(f"exit {code}: {n}" for code, n in sorted(codes.items()))
        terminalreporter.write_line(f"{kind}: {sum(codes.values())} inputs ({shown})")
