"""Suite-wide settings: the hypothesis profiles of the generated-input tests and their tally,
the ``gl`` fixture (the headless OpenGL context, or a skip) and the skip of the tests marked
``mitsuba`` where Mitsuba cannot run.

The tests marked ``generated`` (the fuzz tests of ``tests/fuzz``, the viewer's random key
sequences) run the ``thorough`` profile (1,000 inputs per fuzzed kind) when the ``-m``
expression asks for ``slow`` or ``generated`` tests, not negated (``make test-nightly``:
``pytest -m "slow or generated"``); otherwise (``make test``: ``pytest -m "not slow"``) they
run the ``default`` profile (25 inputs per kind), so that the suite stays fast.
``WATERBENCH_FUZZ=default|thorough`` overrides the choice. The terminal summary prints, per
kind, how many inputs were tried and which exit codes they got, and per renderer what the
generated scenes held and how they ended (``tests.fuzz.tally``).

A test marked ``mitsuba`` is skipped, with the one-line reason, when Mitsuba cannot run the
reference here: not installed, no usable libLLVM for its LLVM backend, or a backend that fails
to compile and run a kernel. The probe (``mitsuba_unusable``) runs once per session, at the
first such test, and costs Mitsuba's import and one tiny kernel.

``report_study`` is a small finished study on synthetic renders, with its web report built
(``tests.experiments.report.report_fixtures``), made once per session for the report's unit
and browser tests.
"""

from __future__ import annotations

import functools
import os
import re

import pytest
from hypothesis import HealthCheck, settings

from scene.errors import UserError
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


@pytest.fixture(scope="session")
def report_study(tmp_path_factory):
    """(the study's output directory, the ``ReportSummary`` of its report)."""
    from experiments.report.web.build import build_report
    from tests.experiments.report.report_fixtures import finished_study

    out = finished_study(tmp_path_factory.mktemp("report-study") / "out")
    return out, build_report(out)


@functools.cache
def mitsuba_unusable() -> str | None:
    """Why the reference cannot run on Mitsuba in this process (one line), or None where it
    can: the backend ``reference.backend`` chooses is activated and runs one small kernel."""
    try:
        from reference.backend import activate

        mi = activate()
        import drjit as dr

        doubled = mi.Float([1.0, 2.0]) * 2.0
        dr.eval(doubled)
        if doubled.numpy().tolist() != [2.0, 4.0]:
            return f"Mitsuba's {mi.variant()} backend computes wrong values"
    except (ImportError, UserError, RuntimeError) as error:
        first_line = (str(error).strip().splitlines() or [type(error).__name__])[0]
        return f"Mitsuba cannot run here: {first_line}"
    return None


def pytest_runtest_setup(item):
    if item.get_closest_marker("mitsuba"):
        reason = mitsuba_unusable()
        if reason:
            pytest.skip(reason)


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
