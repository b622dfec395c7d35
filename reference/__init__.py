"""The physically based reference on Mitsuba 3 / Dr.Jit.

Entry point: ``render_reference(scene, out_dir, *, size=None, quality="standard", seed=0)``
(see ``reference.render``). Mitsuba is imported only when a render starts, after
``reference.backend`` has chosen the Mitsuba backend. Importing this package already points
Dr.Jit at a usable libLLVM (``DRJIT_LIBLLVM_PATH``) when one exists, so that code importing
drjit right after it gets the right back end; a missing or too-old LLVM is reported when a
render starts.
"""

from reference.backend import prepare_llvm
from reference.errors import LLVMError
from reference.render import render_reference as _render

try:
    prepare_llvm()
except LLVMError:
    pass


def render_reference(scene, out_dir, *, size=None, quality="standard", seed=0, backend=None):
    return _render(scene, out_dir, size=size, quality=quality, seed=seed, backend=backend)


__all__ = ["render_reference"]
