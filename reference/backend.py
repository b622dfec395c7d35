"""Choose and activate the Mitsuba backend, and find a libLLVM that Dr.Jit can use.

A backend is one of Mitsuba's builds of its renderer (Mitsuba calls them variants):
``cuda_ad_rgb``, ``llvm_ad_rgb`` or ``scalar_rgb``. Order: ``WATERBENCH_MITSUBA_BACKEND`` (or
``WATERBENCH_MITSUBA_VARIANT``, or the ``backend`` argument) when given, else ``cuda_ad_rgb``
where a CUDA device exists, else ``llvm_ad_rgb``, else ``scalar_rgb``. The LLVM back end needs
libLLVM >= 16 (LLVM 15 aborts Dr.Jit's JIT with "Cannot select"; Debian's ``libllvm19``
works); ``DRJIT_LIBLLVM_PATH`` is set to it *before* drjit is imported, unless the user has set
it already. Example::

    from reference.backend import activate
    mi = activate()            # the mitsuba module, backend set (cached per process)
"""

from __future__ import annotations

import glob
import os
import re
from pathlib import Path

from reference.errors import BackendError, LLVMError

ENV_BACKEND = ("WATERBENCH_MITSUBA_BACKEND", "WATERBENCH_MITSUBA_VARIANT")  # first set wins
MIN_LLVM_MAJOR = 16
SUPPORTED = ("cuda_ad_rgb", "llvm_ad_rgb", "scalar_rgb")
LLVM_GLOBS = ("/usr/lib/x86_64-linux-gnu/libLLVM*.so*", "/usr/lib/aarch64-linux-gnu/libLLVM*.so*",
              "/usr/lib/llvm-*/lib/libLLVM*.so*", "/usr/local/lib/libLLVM*.so*",
              "/usr/lib64/libLLVM*.so*")
INSTALL_HINT = "install Debian's libllvm19 (apt-get install libllvm19)"

_active_backend: str | None = None


def llvm_major(path: str) -> int | None:
    """LLVM major version from a library file name (libLLVM-19.so, libLLVM.so.19.1, ...)."""
    name = Path(path).name
    match = re.search(r"libLLVM-(\d+)", name) or re.search(r"libLLVM\.so\.(\d+)", name)
    return int(match.group(1)) if match else None


def choose_libllvm(candidates: list[str], preset: str | None = None) -> str:
    """The newest usable libLLVM among ``candidates`` (or the user's ``preset`` path).

    Raises ``LLVMError`` naming libllvm19 when only too-old versions (or none) exist.
    """
    if preset:
        if not Path(preset).exists():
            raise LLVMError(f"DRJIT_LIBLLVM_PATH={preset} does not exist; {INSTALL_HINT}")
        major = llvm_major(preset)
        if major is not None and major < MIN_LLVM_MAJOR:
            raise LLVMError(f"DRJIT_LIBLLVM_PATH={preset} is LLVM {major}, too old for Dr.Jit "
                            f"(needs >= {MIN_LLVM_MAJOR}); {INSTALL_HINT}")
        return preset
    found = [(llvm_major(c), c) for c in candidates if Path(c).exists()]
    found = [(m, c) for m, c in found if m is not None]
    usable = sorted((m, c) for m, c in found if m >= MIN_LLVM_MAJOR)
    if usable:
        return usable[-1][1]
    if found:
        versions = ", ".join(str(m) for m in sorted({m for m, _ in found}))
        raise LLVMError(f"only LLVM {versions} found, too old for Dr.Jit "
                        f"(needs >= {MIN_LLVM_MAJOR}); {INSTALL_HINT}")
    raise LLVMError(f"no libLLVM found for Dr.Jit's LLVM back end; {INSTALL_HINT}")


def system_libllvm() -> list[str]:
    return sorted({p for pattern in LLVM_GLOBS for p in glob.glob(pattern)})


def prepare_llvm() -> str:
    """Point Dr.Jit at a usable libLLVM (before drjit is imported) and return its path."""
    path = choose_libllvm(system_libllvm(), os.environ.get("DRJIT_LIBLLVM_PATH"))
    os.environ["DRJIT_LIBLLVM_PATH"] = path
    return path


def _cuda_available() -> bool:
    if not (Path("/dev/nvidia0").exists() or Path("/dev/nvidiactl").exists()):
        return False
    import drjit as dr

    return bool(dr.has_backend(dr.JitBackend.CUDA))


def requested_backend() -> str | None:
    """The backend named by the environment (``ENV_BACKEND``), or None."""
    return next((os.environ[name] for name in ENV_BACKEND if os.environ.get(name)), None)


def choose_backend(requested: str | None = None) -> str:
    """The Mitsuba backend to use (no Mitsuba state is changed)."""
    requested = requested or requested_backend()
    if requested:
        if requested not in SUPPORTED:
            raise BackendError(f"Mitsuba backend {requested!r} is not supported; "
                               f"use one of {', '.join(SUPPORTED)}")
        if requested == "llvm_ad_rgb":
            prepare_llvm()
        return requested
    if _cuda_available():
        return "cuda_ad_rgb"
    try:
        prepare_llvm()
    except LLVMError:
        if os.environ.get("DRJIT_LIBLLVM_PATH"):
            raise
        if any(llvm_major(c) for c in system_libllvm()):
            raise
        return "scalar_rgb"
    return "llvm_ad_rgb"


def activate(requested: str | None = None):
    """Set the Mitsuba backend once per process and return the ``mitsuba`` module.

    The reference's tracers are vectorised, so ``scalar_rgb`` is refused with a clear line.
    """
    global _active_backend
    name = (choose_backend(requested) if (_active_backend is None or requested)
            else _active_backend)
    if name == "scalar_rgb":
        raise BackendError(f"the reference needs a vectorised Mitsuba backend (llvm_ad_rgb or "
                           f"cuda_ad_rgb), and only scalar_rgb is usable here; {INSTALL_HINT}")
    import mitsuba as mi

    built = mi.variants()
    if name not in built:
        raise BackendError(f"this Mitsuba build has no backend {name!r}; it has "
                           f"{', '.join(built)}")
    if mi.variant() != name:
        mi.set_variant(name)
    stable_kernels()
    _active_backend = name
    return mi


def stable_kernels() -> None:
    """Make a kernel's code, hence its hash in Dr.Jit's on-disk kernel cache, the same in every
    process, so that a process reuses the kernels an earlier one compiled. Dr.Jit turns a
    gather of 2, 4 or 8 neighbouring values into one packet load only when the source array is
    64-byte aligned, and arrays made from numpy keep numpy's memory, whose alignment changes
    from run to run; with packet loads off every gather compiles to the same code. Plain loads
    depend on the alignment too, which ``reference.arrays`` fixes. Dr.Jit's flags are per
    thread: this holds in the thread that called ``activate``."""
    import drjit as dr

    dr.set_flag(dr.JitFlag.PacketOps, False)
