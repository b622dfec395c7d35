"""The one headless OpenGL 4.5 core context of the process (moderngl on EGL), created lazily.

``get_context()`` returns the cached context; every render in the process shares it (a fresh
process, e.g. a dask worker, makes its own). Mesa's EGL state does not survive ``fork`` (a
child forked after its parent rendered would hang), so such a child gets a ``ContextError``
asking for ``spawn`` (dask's default). Without a usable context ``get_context`` raises
``ContextError`` with the reason and the fix in one line. ``is_software(ctx)`` tells llvmpipe
and other CPU rasterisers apart, which decides the water geometry path and the timing method.

Example::

    ctx = get_context()
    print(renderer_string(ctx))   # "llvmpipe (LLVM 15.0.6, 256 bits)"
"""

from __future__ import annotations

import os

from realtime.errors import ContextError

REQUIRED_VERSION = 450
_FIX = ("install the Debian packages libegl1 libegl-mesa0 libgl1-mesa-dri "
        "(or a GPU driver with EGL) and run again")
_context = None
_forked = False


def _after_fork_in_child() -> None:
    global _context, _forked
    _context, _forked = None, True


def get_context():
    """The process's cached moderngl context (GL >= 4.5 core, EGL, no window)."""
    global _context
    if _forked:
        raise ContextError("this process was forked after its parent used OpenGL, which Mesa's "
                           "EGL does not survive; start worker processes with 'spawn'")
    if _context is None:
        try:
            import moderngl

            _context = moderngl.create_standalone_context(require=REQUIRED_VERSION,
                                                          backend="egl")
        except Exception as error:  # moderngl raises plain Exceptions from the loader
            reason = " ".join(str(error).split()) or type(error).__name__
            raise ContextError(f"no headless OpenGL 4.5 context ({reason}); {_FIX}") from None
        if _context.version_code < REQUIRED_VERSION:
            version = _context.version_code
            _context = None
            raise ContextError(f"OpenGL {version / 100:.1f} is too old, 4.5 is needed; {_FIX}")
        os.register_at_fork(after_in_child=_after_fork_in_child)
    return _context


def renderer_string(ctx) -> str:
    return str(ctx.info.get("GL_RENDERER", "unknown"))


def is_software(ctx) -> bool:
    """True for CPU rasterisers (llvmpipe, softpipe, swrast), where tessellation is slow."""
    name = renderer_string(ctx).lower()
    return any(word in name for word in ("llvmpipe", "softpipe", "swrast", "software"))
