"""Reference data that warpsph's tests and benchmarks compare against (see SOURCES.md)."""

from __future__ import annotations

from importlib import resources

import numpy as np


def path(name: str):
    """Path of an asset file shipped with warpsph."""
    return resources.files(__name__).joinpath(name)


def load_csv(name: str) -> dict[str, np.ndarray]:
    """Columns of a CSV asset (comment lines start with '#')."""
    with resources.as_file(path(name)) as p:
        data = np.genfromtxt(p, delimiter=",", names=True, comments="#", dtype=float)
    return {k: np.asarray(data[k]) for k in data.dtype.names}
