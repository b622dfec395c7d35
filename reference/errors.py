"""Errors of the reference renderer a user can fix; each is one line and the CLI exits 2.

- ``LLVMError``: Dr.Jit's LLVM back end has no usable libLLVM (missing, or too old: LLVM 15
  aborts the JIT with "Cannot select"); the message names the package to install.
- ``BackendError``: a Mitsuba backend (``reference.backend``) that this Mitsuba build lacks,
  that is not supported, or that cannot run the reference.
- ``NonFiniteOutputError``: a render produced NaN or infinity in one of its outputs.
"""

from __future__ import annotations

from scene.errors import UserError


class ReferenceUserError(UserError):
    """Base of the reference renderer's user errors."""


class LLVMError(ReferenceUserError):
    pass


class BackendError(ReferenceUserError):
    pass


class NonFiniteOutputError(ReferenceUserError):
    pass
