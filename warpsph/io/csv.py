"""CSV output of time series, streamed row by row so that a stopped run keeps what it wrote."""

from __future__ import annotations

import csv as _csv

import numpy as np


class SeriesWriter:
    """Appends one row per output time; the header is the first row's keys."""

    def __init__(self, path):
        self.path = path
        self._file = open(path, "w", newline="")
        self._writer = None
        self._keys = None

    def write(self, row: dict[str, float]):
        if self._writer is None:
            self._keys = list(row)
            self._writer = _csv.writer(self._file)
            self._writer.writerow(self._keys)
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


def read_series(path) -> dict[str, np.ndarray]:
    """Read a CSV written by :class:`SeriesWriter` or :func:`write_series`."""
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="", dtype=float)
    data = np.atleast_1d(data)
    return {k: np.asarray(data[k]) for k in data.dtype.names}
