"""How much memory a render may plan to use: a fraction of what the machine has available
(``MemAvailable`` of ``/proc/meminfo``), or a number of MiB set in an environment variable.

The real-time texture estimate (``realtime.texture_memory``) and the reference's estimate
(``reference.memory``) both ask here, each with its own variable, fraction and error class,
and both refuse through ``within_budget``.

Example::

    budget = memory_budget("WATERBENCH_REFERENCE_MEMORY_MB", 0.9, 8192, ReferenceMemoryError)
"""

from __future__ import annotations

import os
from pathlib import Path

MIB = 1 << 20


def available_bytes() -> int | None:
    """``MemAvailable`` in bytes, or None where the kernel does not say."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def memory_budget(env: str, fraction: float, fallback_mib: int, error: type[Exception]) -> int:
    """Bytes: ``$env`` MiB when set (a positive number, else ``error``), else ``fraction`` of
    the available memory, else ``fallback_mib`` MiB."""
    value = os.environ.get(env)
    if value:
        try:
            megabytes = float(value)
        except ValueError:
            raise error(f"{env} must be a number of MiB, got {value!r}") from None
        if not megabytes > 0:
            raise error(f"{env} must be positive, got {value!r}")
        return int(megabytes * MIB)
    available = available_bytes()
    if available is None:
        return fallback_mib * MIB
    return int(available * fraction)


def within_budget(parts: dict[str, int], budget: int, refuse) -> int:
    """The total of an estimate's ``parts`` (bytes); above ``budget``, raises
    ``refuse(total, name, size)`` of its largest part (an exception naming what to lower)."""
    total = sum(parts.values())
    if total > budget:
        name, largest = max(parts.items(), key=lambda item: item[1])
        raise refuse(total, name, largest)
    return total
