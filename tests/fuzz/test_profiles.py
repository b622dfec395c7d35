"""The generated tests' number of inputs follows the ``-m`` expression (``tests/conftest.py``)."""

from __future__ import annotations

import pytest
from hypothesis import settings

from tests.conftest import fuzz_profile


@pytest.mark.parametrize("expression, profile", [
    ("", "default"), ("slow", "thorough"), ("slow and not gl", "thorough"),
    ("gl or slow", "thorough"), ("not slow", "default"), ("gl", "default"),
    ("generated", "thorough"), ("slow or generated", "thorough"),
    ("generated and not gl", "thorough"), ("not generated", "default"),
    ("not slow and not generated", "default"),
])
def test_an_expression_that_selects_slow_or_generated_tests_picks_the_long_profile(expression,
                                                                                   profile):
    assert fuzz_profile(expression, None) == profile
    assert fuzz_profile(expression, "default") == "default"  # WATERBENCH_FUZZ wins


def test_the_profiles_run_25_and_1000_inputs():
    assert settings.get_profile("default").max_examples == 25
    assert settings.get_profile("thorough").max_examples == 1000
