"""The fuzz tests' tally: per kind of input, how many inputs got which exit code (printed at the
end of the run by ``tests/conftest.py``)."""

from __future__ import annotations

import collections

FUZZ_TALLY: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)

# Per renderer, how many generated scenes (tests/scene_strategies.py) were tried, what they held
# (tests/scene_features.py) and how each ended: rendered, or refused with the key named.
SCENE_TALLY: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
