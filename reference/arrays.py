"""numpy arrays handed to Dr.Jit in memory aligned to 64 bytes, so that kernels read them with
the same code in every run.

Dr.Jit does not copy a numpy array it is given: it reads numpy's own memory, and compiles a
load from it as aligned (``align 64``) or not (``align 1``) by where that memory happens to
start. numpy only promises 16 bytes, so the same render would compile different kernels from
run to run, and Dr.Jit's on-disk kernel cache (keyed by the code) would miss. Every numpy array the
reference gives Dr.Jit goes through here: a copy that starts on a 64-byte boundary. (Packet
gathers, which Dr.Jit also chooses by alignment, are off: ``reference.backend``.) Example::

    origin = floats(points[:, 0])          # mi.Float over an aligned float32 copy
    texture = tensor(image)                # mi.TensorXf, the same
"""

from __future__ import annotations

import numpy as np

ALIGNMENT = 64  # bytes


def aligned(values, dtype) -> np.ndarray:
    """A C-contiguous copy of ``values`` as ``dtype`` whose first byte is on a 64-byte boundary."""
    values = np.asarray(values, dtype)
    raw = np.empty(values.nbytes + ALIGNMENT, np.uint8)
    start = (-raw.ctypes.data) % ALIGNMENT
    out = raw[start:start + values.nbytes].view(dtype).reshape(values.shape)
    out[...] = values
    return out


def floats(values):
    """``mi.Float`` of the values, flattened."""
    import mitsuba as mi

    return mi.Float(aligned(np.ravel(values), np.float32))


def uints(values):
    """``mi.UInt32`` of the values, flattened."""
    import mitsuba as mi

    return mi.UInt32(aligned(np.ravel(values), np.uint32))


def bools(values):
    """``mi.Bool`` of the values, flattened."""
    import mitsuba as mi

    return mi.Bool(aligned(np.ravel(values), np.bool_))


def tensor(values):
    """``mi.TensorXf`` of the values, shape kept."""
    import mitsuba as mi

    return mi.TensorXf(aligned(values, np.float32))
