"""The checks of a study file's values, shared by every key: each calls ``fail(key, message)``
(which raises the study's one-line error) when the value is not what the key takes.

Example::

    typed(data.get("budget", False), bool, "budget", fail)      # the value, or fail
    string_list(data.get("scenes"), "scenes", fail, allow_empty=False)
"""

from __future__ import annotations


def typed(value, kind, key, fail):
    """``value`` when it is a ``kind`` (a bool is no int here)."""
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        fail(key, f"expected {'a table' if kind is dict else f'a {kind.__name__}'}")
    return value


def string_list(value, key, fail, allow_empty=True) -> list[str]:
    """``value`` when it is a list of distinct strings (non-empty unless allowed)."""
    if value is None:
        fail(key, "missing")
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        fail(key, "expected a list of strings")
    if not value and not allow_empty:
        fail(key, "must not be empty")
    if len(set(value)) != len(value):
        fail(key, "contains a name twice")
    return value
