"""Suite-wide settings: the hypothesis profiles of the generated-input tests and their tally,
and the ``gl`` fixture (the headless OpenGL context, or a skip).

The tests marked ``generated`` (the fuzz tests of ``tests/fuzz``, the viewer's random key
sequences) run the ``thorough`` profile (1,000 inputs per fuzzed kind) when the ``-m``
expression asks for ``slow`` or ``generated`` tests, not negated (``make test-nightly``:
``pytest -m "slow or generated"``); otherwise (``make test``: ``pytest -m "not slow"``) they
run the ``default`` profile (25 inputs per kind), so that the suite stays fast.
``WATERBENCH_FUZZ=default|thorough`` overrides the choice. The terminal summary prints, per
kind, how many inputs were tried and which exit codes they got, and per renderer what the
generated scenes held and how they ended (``tests.fuzz.tally``).
"""

from __future__ import annotations

import os
import re

import pytest
from hypothesis import HealthCheck, settings

from tests.fuzz.tally import FUZZ_TALLY, SCENE_TALLY

settings.register_profile("default", max_examples=25, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
settings.register_profile("thorough", max_examples=1000, deadline=None,
                          suppress_health_check=list(HealthCheck))
# "slow" or "generated" in the -m expression, not negated ("-m slow", "-m 'slow or generated'",
# "-m 'generated and not gl'")
_ASKS_FOR_THOROUGH = re.compile(r"(?<!not )\b(slow|generated)\b")


def fuzz_profile(mark_expression: str, override: str | None) -> str:
    """The hypothesis profile of this run: ``override`` if given, else ``thorough`` when the
    ``-m`` expression selects slow or generated tests, else ``default``."""
    if override:
        return override
    return "thorough" if _ASKS_FOR_THOROUGH.search(mark_expression or "") else "default"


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
    if FUZZ_TALLY:
        terminalreporter.section("fuzzed inputs")
        for kind, codes in sorted(FUZZ_TALLY.items()):
            shown = ", ".join(f"exit {code}: {n}" for code, n in sorted(codes.items()))
            terminalreporter.write_line(f"{kind}: {sum(codes.values())} inputs ({shown})")
    if SCENE_TALLY:
        terminalreporter.section("generated scenes")
        for renderer, labels in sorted(SCENE_TALLY.items()):
            shown = ", ".join(f"{label}: {n}" for label, n in sorted(labels.items())
                              if label != "scenes")
            terminalreporter.write_line(f"{renderer}: {labels['scenes']} scenes ({shown})")
