"""Lazy, cache-aware access to numba for navfw's compiled kernels.

numba is imported only when a kernel is first needed (never by `navfw --help` or `navfw list`).
Compiled code is cached on disk so only the first run after install pays for compilation:
next to the kernel module (`navfw/__pycache__`) when navfw runs from a checkout (an editable
install) and that directory is writable, otherwise in `$XDG_CACHE_HOME/navfw/numba` (default
`~/.cache/navfw/numba`). `NUMBA_CACHE_DIR`, when set, always wins.

A copy installed in site-packages never gets numba files: pip does not know them, so
`pip uninstall` (and the uninstall step of a later `pip install -e .`) left
site-packages/navfw/grid/__pycache__/*.nbi behind, and that leftover folder, an implicit
namespace package, shadowed the editable install: every navfw command failed with
"ImportError: cannot import name '__version__' from 'navfw' (unknown location)".
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path
from types import ModuleType

from navfw.interrupts import held_interrupts

_PACKAGE_DIR = Path(__file__).resolve().parent


def user_cache_dir() -> Path:
    """navfw's per-user numba cache directory ($XDG_CACHE_HOME/navfw/numba)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "navfw" / "numba"


def _writable_dir(path: Path) -> bool:
    """Whether `path` exists (or can be created) and a file can be written in it."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
        return True
    except OSError:
        return False


def _installed_copy() -> bool:
    """Whether this navfw is a copy installed into an environment's site-packages."""
    import sysconfig

    for key in ("purelib", "platlib"):
        try:
            if _PACKAGE_DIR.is_relative_to(Path(sysconfig.get_paths()[key]).resolve()):
                return True
        except (KeyError, OSError):
            continue
    return any(part in ("site-packages", "dist-packages") for part in _PACKAGE_DIR.parts)


def _in_tree_writable() -> bool:
    if _installed_copy():
        return False
    pycache = _PACKAGE_DIR / "__pycache__"
    if pycache.is_dir():
        return os.access(pycache, os.W_OK | os.X_OK)
    return os.access(_PACKAGE_DIR, os.W_OK | os.X_OK)


def choose_cache_dir() -> Path | None:
    """Where compiled kernels will be cached, or None when no writable place exists.

    Returns the in-tree `__pycache__` when writable (numba's default), else the user cache
    dir, else a per-user temporary directory.
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    if _in_tree_writable():
        return _PACKAGE_DIR / "__pycache__"
    for candidate in (user_cache_dir(), Path(tempfile.gettempdir()) / f"navfw-numba-{os.getuid()}"):
        if _writable_dir(candidate):
            return candidate
    return None


_CACHE_DIR: Path | None = None
_CONFIGURED = False


def import_numba() -> ModuleType:
    """Import numba with its cache directory set as described in the module docstring."""
    global _CACHE_DIR, _CONFIGURED
    if not _CONFIGURED:
        _CACHE_DIR = choose_cache_dir()
        if _CACHE_DIR is not None and _CACHE_DIR != _PACKAGE_DIR / "__pycache__" \
                and not os.environ.get("NUMBA_CACHE_DIR"):
            os.environ["NUMBA_CACHE_DIR"] = str(_CACHE_DIR)
            if "numba" in sys.modules:   # imported before us: its config is already read
                sys.modules["numba"].config.CACHE_DIR = str(_CACHE_DIR)
        _CONFIGURED = True
        with held_interrupts():        # numpy.random's Cython set-up can lose a Ctrl-C
            import numba

        _listen_to_compiles()
        return numba
    import numba

    return numba


def _listen_to_compiles() -> None:
    """Count numba's compilations on navfw.compile_clock (the planning clock skips them)."""
    from numba.core import event

    from navfw import compile_clock

    class _CompileListener(event.Listener):
        def on_start(self, ev):
            compile_clock.compile_started()

        def on_end(self, ev):
            compile_clock.compile_ended()

    event.register("numba:compile", _CompileListener())


def cache_enabled() -> bool:
    """Whether kernels can be cached on disk (a writable cache location exists)."""
    import_numba()
    return _CACHE_DIR is not None


def cache_dir() -> Path | None:
    """The directory compiled kernels are cached in (after `import_numba`)."""
    import_numba()
    return _CACHE_DIR
