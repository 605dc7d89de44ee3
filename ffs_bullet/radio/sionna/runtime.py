"""Getting Sionna RT to run: the LLVM library Dr.Jit needs, its kernel cache, and clear errors.

Dr.Jit's CPU backend loads the LLVM shared library named by ``DRJIT_LIBLLVM_PATH``, else the first
it finds in the system's library folders, which may be an LLVM it cannot use (Debian 12 has 14 and
15; Dr.Jit 1.x needs a newer one). When the variable is unset, :func:`import_sionna` sets it to
Debian's LLVM 19 (package ``libllvm19``) if that is installed, and points Dr.Jit's kernel cache
(``DRJIT_CACHE_DIR``, default ``~/.drjit``) into the user's cache folder. Both only when unset, and
only before Dr.Jit is first imported, which is when it reads them.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from ...cache import cache_dir
from ...errors import InputError

#: Where Debian and Ubuntu put LLVM 19's shared library (package libllvm19).
LLVM_LIBRARIES = (
    "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1",
    "/usr/lib/aarch64-linux-gnu/libLLVM.so.19.1",
    "/usr/lib/llvm-19/lib/libLLVM.so.1",
    "/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
    "/usr/lib/aarch64-linux-gnu/libLLVM-19.so",
)
INSTALL_HINT = "pip install 'ffs-bullet[rt]' (or pip install -e '.[rt]' in a checkout)"
LLVM_HINT = "apt-get install libllvm19 (Debian), or set DRJIT_LIBLLVM_PATH to an LLVM >= 16 shared library"


def llvm_library() -> str | None:
    """The first of :data:`LLVM_LIBRARIES` that exists, or ``None``."""
    return next((path for path in LLVM_LIBRARIES if Path(path).is_file()), None)


def prepare_environment(environ=os.environ) -> None:
    """Set ``DRJIT_LIBLLVM_PATH`` and ``DRJIT_CACHE_DIR`` where unset (module docstring)."""
    if not environ.get("DRJIT_LIBLLVM_PATH"):
        found = llvm_library()
        if found:
            environ["DRJIT_LIBLLVM_PATH"] = found
    if not environ.get("DRJIT_CACHE_DIR"):
        environ["DRJIT_CACHE_DIR"] = str(cache_dir("drjit"))


def sionna_version() -> str:
    """The installed sionna-rt's version (without importing it), or an InputError naming what to install."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("sionna-rt")
    except PackageNotFoundError:
        raise InputError(f"the sionna engine needs sionna-rt, which is not installed: {INSTALL_HINT}",
                         key="--radio-engine") from None


def import_sionna():
    """``sionna.rt``, ready to trace on this machine, or an InputError naming what to install."""
    if "drjit" not in sys.modules:
        prepare_environment()
    sionna_version()
    try:
        import drjit
        import mitsuba
    except ModuleNotFoundError as exc:
        raise InputError(f"the sionna engine needs sionna-rt ({exc.name} is missing): {INSTALL_HINT}",
                         key="--radio-engine") from None
    if not (drjit.has_backend(drjit.JitBackend.LLVM) or drjit.has_backend(drjit.JitBackend.CUDA)):
        where = os.environ.get("DRJIT_LIBLLVM_PATH") or "none found"
        raise InputError(f"Dr.Jit cannot load an LLVM library (DRJIT_LIBLLVM_PATH: {where}): {LLVM_HINT}",
                         key="--radio-engine")
    import sionna.rt as rt

    assert mitsuba.variant() is not None
    return rt


def available() -> tuple[bool, str]:
    """Whether the sionna engine can run here, and if not why (for tests that skip)."""
    try:
        import_sionna()
    except InputError as exc:
        return False, str(exc)
    return True, ""
