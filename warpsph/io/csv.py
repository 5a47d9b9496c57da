"""CSV output of time series, streamed row by row so that a stopped run keeps what it wrote.

A series file may carry notes: lines ``# name: value`` (value as JSON) right after the header row,
saying what was run (:func:`scene_notes`: the scene's name, dx, c0 and, when its ``scene.params``
has a ``report()`` method, what the case reports about itself, such as the ballast ship's
thickened walls and their GM). After the header, so that a reader that takes the first line for
the column names and skips ``#`` comments (NumPy's ``genfromtxt(..., names=True)``, pandas'
``read_csv(comment="#")``) reads the series as before; :func:`read_notes` reads them.
"""

from __future__ import annotations

import csv as _csv
import json

import numpy as np


NOTE = "# "
"""The start of a note line."""


def scene_notes(scene) -> dict:
    """The notes of a series CSV of ``scene`` (see the module docstring)."""
    notes = {"scene": scene.name, "dx": float(scene.dx), "c0": float(scene.c0)}
    report = getattr(scene.params, "report", None)
    if callable(report):
        notes.update(report())
    return notes


class SeriesWriter:
    """Appends one row per output time; the header is the first row's keys, followed by the
    ``notes`` (a dict of JSON values, one line ``# name: value`` each)."""

    def __init__(self, path, notes: dict | None = None):
        self.path = path
        self.notes = dict(notes or {})
        self._file = open(path, "w", newline="")
        self._writer = None
        self._keys = None

    def write(self, row: dict[str, float]):
        if self._writer is None:
            self._keys = list(row)
            self._writer = _csv.writer(self._file)
            self._writer.writerow(self._keys)
            for name, value in self.notes.items():
                self._file.write(f"{NOTE}{name}: {json.dumps(value)}\n")
        self._writer.writerow([repr(float(row.get(k, float("nan")))) for k in self._keys])
        self._file.flush()

    def close(self):
        if not self._file.closed:
            self._file.close()


def write_series(path, series: dict[str, np.ndarray]):
    """Write a dict of equal-length arrays as CSV."""
    keys = list(series)
    with open(path, "w", newline="") as f:
        w = _csv.writer(f)
        w.writerow(keys)
        for row in zip(*(series[k] for k in keys)):
            w.writerow([repr(float(v)) for v in row])


def read_notes(path) -> dict:
    """The notes (``# name: value`` lines after the header row) of a series CSV."""
    notes = {}
    with open(path) as f:
        f.readline()
        for line in f:
            if not line.startswith(NOTE):
                break
            name, _, value = line[len(NOTE):].partition(": ")
            notes[name] = json.loads(value)
    return notes


def read_series(path) -> dict[str, np.ndarray]:
    """Read a CSV written by :class:`SeriesWriter` or :func:`write_series` (its notes, comments, skipped)."""
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="", dtype=float)
    data = np.atleast_1d(data)
    return {k: np.asarray(data[k]) for k in data.dtype.names}
