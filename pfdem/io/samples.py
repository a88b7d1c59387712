"""Sample files: grains a user gives instead of the generator's (``case_params.sample.file``).

A plain CSV file with a header line, lengths in metres, ``kind`` 0 (undissolvable) or 1
(dissolvable) — or the words ``undissolvable``, ``dissolvable``:

- **disks**, one row per grain: ``x, y, radius, kind``;
- **polygons**, one row per outline vertex, counter-clockwise, every grain with the same
  number of vertices: ``grain, x, y, kind`` (``kind`` repeated on each of a grain's rows).

e.g. the centres and radii of an image-derived packing, or another code's outlines. The box of
the oedometer is the grains' extent; :func:`pfdem.dem.sample.from_grains` loads them. The
file's SHA-256 is stored with the run (:func:`digest`), so a run names the exact grains it
started from.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pandas as pd

from pfdem.config import ConfigError
from pfdem.geometry import polygon
from pfdem.state import DISSOLVABLE, UNDISSOLVABLE, Given

KINDS = {
    "0": UNDISSOLVABLE,
    "1": DISSOLVABLE,
    "undissolvable": UNDISSOLVABLE,
    "dissolvable": DISSOLVABLE,
}
DISKS = ("x", "y", "radius", "kind")
POLYGONS = ("grain", "x", "y", "kind")


def digest(path: str | Path) -> str:
    """SHA-256 (hex) of the file at ``path``."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read(path: str | Path) -> Given:
    """The grains of the sample file at ``path``; a one-line :class:`ConfigError` for a file
    that is missing or not one of the two layouts of the module docstring."""
    where = f"sample file {path}"
    if not Path(path).is_file():
        raise ConfigError(f"no {where}")
    try:
        table = pd.read_csv(path, dtype=str, skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise ConfigError(f"{where} is not a CSV table: {str(err).splitlines()[0]}") from None
    columns = tuple(c.strip().lower() for c in table.columns)
    table.columns = columns
    if set(DISKS) <= set(columns):
        layout = DISKS
    elif set(POLYGONS) <= set(columns):
        layout = POLYGONS
    else:
        raise ConfigError(
            f"{where} needs the columns {', '.join(DISKS)} (disks) or "
            f"{', '.join(POLYGONS)} (polygons); it has {', '.join(columns)}"
        )
    if table.empty:
        raise ConfigError(f"{where} holds no grain")
    kind_text = table["kind"].str.strip().str.lower()
    unknown = sorted(set(kind_text) - set(KINDS))
    if unknown:
        raise ConfigError(
            f"{where}: unknown kind {unknown[0]!r}; use 0/1 or undissolvable/dissolvable"
        )
    kind = kind_text.map(KINDS).to_numpy(int)
    numbers = [c for c in layout if c != "kind"]
    try:
        values = table[numbers].astype(float).to_numpy()
    except ValueError as err:
        raise ConfigError(f"{where}: {err}") from None
    if not np.all(np.isfinite(values)):
        raise ConfigError(f"{where}: every {', '.join(numbers)} must be a finite number")
    if layout == DISKS:
        if np.any(values[:, 2] <= 0):
            raise ConfigError(f"{where}: row {int(np.argmin(values[:, 2])) + 2}: radius <= 0")
        return Given(kind=kind, position=values[:, :2], radius=values[:, 2])
    return _polygons(where, values, kind)


def _polygons(where: str, values: np.ndarray, kind: np.ndarray) -> Given:
    grain = values[:, 0]
    ids, counts = np.unique(grain, return_counts=True)
    if len(set(counts)) != 1:
        raise ConfigError(
            f"{where}: every grain needs the same number of vertices; they have "
            f"{counts.min()} to {counts.max()}"
        )
    if counts[0] < 3:
        raise ConfigError(f"{where}: a polygon needs at least 3 vertices")
    order = np.argsort(grain, kind="stable")
    outlines = values[order, 1:3].reshape(len(ids), counts[0], 2)
    kinds = kind[order].reshape(len(ids), counts[0])
    if np.any(kinds != kinds[:, :1]):
        raise ConfigError(f"{where}: a grain's rows must all have the same kind")
    area = polygon.area(outlines)
    if np.any(area <= 0):
        bad = int(ids[np.argmin(area)])
        raise ConfigError(f"{where}: grain {bad} is not counter-clockwise (area <= 0)")
    return Given(kind=kinds[:, 0], outlines=outlines)
