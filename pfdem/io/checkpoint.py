"""Checkpoints: the full state of a run, written atomically, loaded without pickle.

A state is a tree of frozen dataclasses whose leaves are numpy arrays, ints, floats, bools,
strings or ``None``. :func:`save` flattens it to named arrays (``grains.position``, ...) in an
``.npz`` archive written to a temporary file in the same folder and renamed over the old
checkpoint, so a checkpoint on disk is always complete. :func:`load` rebuilds the tree from the
dataclass type given by the caller, reading with ``allow_pickle=False``, and checks every
member against its field before anything uses it: a scalar field takes a 0-d member of its
kind; an array field whose comment documents its shape and kind, as in :mod:`pfdem.state`
(``position: np.ndarray  # (G, 2) m``, ``kind: np.ndarray  # (G,) int``), takes a member of
that many dimensions, those fixed sizes and that kind (``int``, ``bool``, else real), and the
members of one dataclass that name the same size (G) agree on it.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import os
import re
import tempfile
import typing
import zipfile
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

NONE = "__none__"


class CheckpointError(ValueError):
    """A checkpoint that cannot be read or does not hold the state it is read as."""


# a documented array field: ``name: np.ndarray  # (G, 2) unit ...``, ``# (C,) int ...``
_DOCUMENTED = re.compile(r"^\s+(\w+)\s*:[^#]*#\s*\(([^()]*)\)\s*(\w*)")
# numpy kinds each documented or scalar kind accepts
_KINDS = {"int": "iu", "bool": "b", "real": "fiu", int: "iu", bool: "b", float: "fiu", str: "U"}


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


@functools.cache
def _documented(cls: type) -> dict[str, tuple[tuple[int | str, ...], str]]:
    """The array fields of ``cls`` whose comment gives a shape: name → (dims, kind), a dim a
    fixed size or a symbol (G, V, C, G₀ ...), kind 'int', 'bool' or 'real'."""
    try:
        lines = inspect.getsource(cls).splitlines()
    except (OSError, TypeError):  # defined where no source is kept: nothing to check against
        return {}
    hints, names = typing.get_type_hints(cls), {f.name for f in dataclasses.fields(cls)}
    found = {}
    for line in lines:
        match = _DOCUMENTED.match(line)
        if not match or match[1] not in names:
            continue
        options = [a for a in typing.get_args(hints[match[1]]) if a is not type(None)]
        if (options or [hints[match[1]]])[0] is not np.ndarray:
            continue
        dims = [d.strip() for d in match[2].split(",") if d.strip()]
        if all(re.fullmatch(r"\w+", d) for d in dims):
            kind = match[3] if match[3] in ("int", "bool") else "real"
            found[match[1]] = (tuple(int(d) if d.isdigit() else d for d in dims), kind)
    return found


def _shape(shape: tuple) -> str:
    return "(" + ", ".join(map(str, shape)) + ("," if len(shape) == 1 else "") + ")"


def _check_arrays(cls: type, prefix: str, values: dict[str, Any]) -> None:
    """Every documented array member of one ``cls`` instance has its kind, dimensions and
    fixed sizes, and the members naming one size agree on it (the most common value among
    them is the size)."""
    documented = {
        n: spec for n, spec in _documented(cls).items() if isinstance(values.get(n), np.ndarray)
    }
    sizes: dict[str, Counter] = {}
    for name, (dims, kind) in documented.items():
        array = values[name]
        if array.dtype.kind not in _KINDS[kind]:
            raise CheckpointError(
                f"checkpoint member '{prefix}{name}' has shape {_shape(array.shape)} of "
                f"{array.dtype}, expected {_shape(dims)} of {kind}"
            )
        if array.ndim == len(dims):
            for d, n in zip(dims, array.shape, strict=True):
                if isinstance(d, str):
                    sizes.setdefault(d, Counter())[n] += 1
    size = {d: count.most_common(1)[0][0] for d, count in sizes.items()}
    for name, (dims, _) in documented.items():
        shape = values[name].shape
        want = tuple(size.get(d, d) for d in dims)
        if shape == want:
            continue
        message = (
            f"checkpoint member '{prefix}{name}' has shape {_shape(shape)}, expected "
            f"{_shape(want)} = {_shape(dims)}"
        )
        if len(shape) == len(dims) and all(
            n == w for n, w, d in zip(shape, want, dims, strict=True) if isinstance(d, int)
        ):
            differ = [d for n, w, d in zip(shape, want, dims, strict=True) if n != w]
            message += ": " + ", ".join(f"{d} = {size[d]}" for d in differ)
            message += f" in the other members of '{prefix[:-1]}'"
        raise CheckpointError(message)


def _scalar(key: str, target: type, array: np.ndarray) -> Any:
    if array.ndim != 0 or array.dtype.kind not in _KINDS[target]:
        raise CheckpointError(
            f"checkpoint member '{key}' has shape {_shape(array.shape)} of {array.dtype}, "
            f"expected one {target.__name__}"
        )
    return target(array[()])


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
                raise CheckpointError(
                    f"checkpoint has no field '{key}'; it was written by another version"
                )
            array = arrays[key]
            values[f.name] = _scalar(key, target, array) if target in _KINDS else array
    _check_arrays(cls, prefix, values)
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
        meta = {
            k.removeprefix("meta."): str(members[k]) for k in archive.files if k.startswith("meta.")
        }
        return _build(cls, "state.", members), meta


def metadata(path: str | Path) -> dict[str, str]:
    """The string metadata of a checkpoint, without reading its state."""
    archive = _open(Path(path))
    with archive:
        return {
            k.removeprefix("meta."): str(archive[k]) for k in archive.files if k.startswith("meta.")
        }


def _open(path: Path):
    if not path.exists():
        raise FileNotFoundError(f"no checkpoint at {path}")
    try:
        archive = np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as err:
        raise CheckpointError(f"{path} is not a readable checkpoint ({err})") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise CheckpointError(f"{path} is not a readable checkpoint (one array, not an archive)")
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
            try:
                self._read[key] = self._archive[key]
            except (OSError, ValueError, zipfile.BadZipFile, EOFError) as err:
                raise CheckpointError(f"checkpoint member '{key}' cannot be read ({err})") from None
        return self._read[key]
