"""Checkpoints: the full state of a run, written atomically, loaded without pickle.

A state is a tree of frozen dataclasses whose leaves are numpy arrays, ints, floats, bools,
strings or ``None``. :func:`save` flattens it to named arrays (``grains.position``, ...) in an
``.npz`` archive written to a temporary file in the same folder and renamed over the old
checkpoint, so a checkpoint on disk is always complete. :func:`load` rebuilds the tree from the
dataclass type given by the caller, reading with ``allow_pickle=False``.
"""

from __future__ import annotations

import dataclasses
import os
import tempfile
import typing
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

NONE = "__none__"


def _flatten(obj: Any, prefix: str, out: dict[str, np.ndarray]) -> None:
    if dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            _flatten(getattr(obj, f.name), f"{prefix}{f.name}.", out)
        return
    key = prefix[:-1]
    if obj is None:
        out[key] = np.array(NONE)
    elif isinstance(obj, np.ndarray | int | float | bool | str | np.generic):
        array = np.asarray(obj)
        if array.dtype == object:
            raise TypeError(f"checkpoint field '{key}' holds Python objects; use numeric arrays")
        out[key] = array
    else:
        raise TypeError(f"checkpoint field '{key}' has unsupported type {type(obj).__name__}")


def _build(cls: Any, prefix: str, arrays: Any) -> Any:
    hints = typing.get_type_hints(cls)
    values = {}
    for f in dataclasses.fields(cls):
        hint, key = hints[f.name], f"{prefix}{f.name}"
        options = [a for a in typing.get_args(hint) if a is not type(None)] or [hint]
        target = options[0]
        if key in arrays and arrays[key].dtype.kind == "U" and str(arrays[key]) == NONE:
            values[f.name] = None
        elif dataclasses.is_dataclass(target):
            values[f.name] = _build(target, f"{key}.", arrays)
        else:
            if key not in arrays:
                raise ValueError(
                    f"checkpoint has no field '{key}'; it was written by another version"
                )
            array = arrays[key]
            values[f.name] = target(array[()]) if target in (int, float, bool, str) else array
    return cls(**values)


def save(path: str | Path, state: Any, **metadata: str) -> None:
    """Write ``state`` (a dataclass tree) and string ``metadata`` atomically to ``path``."""
    path = Path(path)
    arrays: dict[str, np.ndarray] = {}
    _flatten(state, "state.", arrays)
    arrays.update({f"meta.{k}": np.array(v) for k, v in metadata.items()})
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def load(path: str | Path, cls: type) -> tuple[Any, dict[str, str]]:
    """Read a checkpoint written by :func:`save`: the state as ``cls`` and the metadata."""
    archive = _open(Path(path))
    with archive:
        members = _Members(archive)
        meta = {k.removeprefix("meta."): str(members[k]) for k in archive.files
                if k.startswith("meta.")}  # fmt: skip
        return _build(cls, "state.", members), meta


def metadata(path: str | Path) -> dict[str, str]:
    """The string metadata of a checkpoint, without reading its state."""
    archive = _open(Path(path))
    with archive:
        return {k.removeprefix("meta."): str(archive[k]) for k in archive.files
                if k.startswith("meta.")}  # fmt: skip


def _open(path: Path):
    if not path.exists():
        raise FileNotFoundError(f"no checkpoint at {path}")
    try:
        archive = np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as err:
        raise ValueError(f"{path} is not a readable checkpoint ({err})") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise ValueError(f"{path} is not a readable checkpoint (one array, not an archive)")
    return archive


class _Members:
    """The archive's arrays read on demand: only the members the state type names are
    decompressed (an extra member, however large, is never read)."""

    def __init__(self, archive):
        self._archive, self._names, self._read = archive, set(archive.files), {}

    def __contains__(self, key: str) -> bool:
        return key in self._names

    def __getitem__(self, key: str) -> np.ndarray:
        if key not in self._read:
            self._read[key] = self._archive[key]
        return self._read[key]
