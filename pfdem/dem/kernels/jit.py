"""How the kernels are compiled and cached: numba's options, and the stamp that keeps the cache
whole across modules.

numpy's error model: a division by zero gives inf/NaN (caught by the finiteness check of
:func:`~pfdem.dem.kernels.step.advance`) instead of a test before every division. Every kernel
is cached on disk (``cache=True``); ``inlined`` ones are inlined into their callers by numba,
``parallel`` ones are the small stages whose only parallel loop is over chunks.

numba checks a cached kernel against the source file of its own function only, but a kernel
holds the compiled code of the kernels it calls, which live in other modules: an edit of
``law.py`` alone would leave ``step.advance`` running the old law from the cache. So the
cache is kept as a whole: :func:`stamp` hashes the source of every module of the package, the
folder of the cache keeps the stamp it was filled under (``kernels.stamp``), and
:func:`refresh`, called when the package is imported (before any kernel is loaded or
compiled), removes every cached kernel of the package from a folder whose stamp differs.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable
from pathlib import Path
from types import ModuleType

from numba import njit
from numba.core.dispatcher import Dispatcher

compiled = njit(cache=True, error_model="numpy")
inlined = njit(cache=True, error_model="numpy", inline="always")
parallel = njit(cache=True, error_model="numpy", parallel=True)

HERE = Path(__file__).resolve().parent
"""The folder of the kernel modules, whose sources :func:`stamp` hashes."""

STAMP = "kernels.stamp"
"""The file beside the cached kernels that holds the stamp they were compiled under."""


def stamp() -> str:
    """Hash of the source of every kernel module (names and bytes, in name order), 16 hex."""
    digest = hashlib.sha256()
    for path in sorted(HERE.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def cache_folders(modules: Iterable[ModuleType]) -> list[Path]:
    """The folders numba caches the kernels of ``modules`` in, as its own locators chose them
    (beside the sources, under ``NUMBA_CACHE_DIR``, or the user's cache)."""
    folders = set()
    for module in modules:
        for value in vars(module).values():
            if isinstance(value, Dispatcher):
                path = getattr(value, "_cache", None) and value._cache.cache_path
                if path:
                    folders.add(Path(path))
    return sorted(folders)


def cache_files(folder: Path) -> list[Path]:
    """The index (.nbi) and data (.nbc) files of the kernel modules' functions in ``folder``."""
    return [f for path in HERE.glob("*.py") for f in folder.glob(f"{path.stem}.*.nb[ci]")]


def refresh(folders: Iterable[Path]) -> list[Path]:
    """Remove the cached kernels from every folder whose stamp is not :func:`stamp`, and
    store the stamp there; returns the files removed."""
    current, removed = stamp(), []
    for folder in folders:
        mark = folder / STAMP
        try:
            if mark.read_text() == current:
                continue
        except OSError:
            pass
        for path in cache_files(folder):
            try:
                path.unlink()
                removed.append(path)
            except FileNotFoundError:  # another process removed it first
                pass
        try:  # written whole (a process reading it sees the old stamp or the new)
            folder.mkdir(parents=True, exist_ok=True)
            part = folder / f"{STAMP}.{os.getpid()}"
            part.write_text(current)
            os.replace(part, mark)
        except OSError:  # a read-only cache, which numba does not write to either
            pass
    return removed


def cached(folders: Iterable[Path]) -> bool:
    """Whether any of ``folders`` holds a cached kernel (an index file)."""
    return any(path.suffix == ".nbi" for folder in folders for path in cache_files(folder))
