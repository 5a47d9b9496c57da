"""Published reference data (in ``assets/``), loaded as NumPy arrays."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def asset_path(name: str) -> Path:
    """Path of a reference file, installed (``warpsph.assets``) or in a source checkout (``assets/``)."""
    try:
        from importlib import resources

        p = resources.files("warpsph.assets").joinpath(name)
        if p.is_file():
            return Path(str(p))
    except ModuleNotFoundError:
        pass
    p = Path(__file__).resolve().parent.parent / "assets" / name
    if not p.is_file():
        raise FileNotFoundError(f"reference data {name!r} not found (looked in warpsph.assets and {p.parent})")
    return p


def load_csv(name: str) -> dict[str, np.ndarray]:
    """Columns of a reference CSV by header name (lines starting with '#' are its source notes)."""
    lines = [ln.strip() for ln in asset_path(name).read_text().splitlines()]
    lines = [ln for ln in lines if ln and not ln.startswith("#")]
    header = [h.strip() for h in lines[0].split(",")]
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {k: rows[:, i] for i, k in enumerate(header)}


def martin_moyce_front() -> dict[str, np.ndarray]:
    """Martin & Moyce (1952), n^2 = 2: ``T`` = t sqrt(2g/a), ``Z`` = x_front / a."""
    return load_csv("martin_moyce_1952_front.csv")


def martin_moyce_height() -> dict[str, np.ndarray]:
    """Martin & Moyce (1952), n^2 = 2: ``tau`` = t sqrt(g/a), ``eta`` = column height / 2a."""
    return load_csv("martin_moyce_1952_height.csv")


def koshizuka_oka_front() -> dict[str, np.ndarray]:
    """Koshizuka & Oka (1996): ``T`` = t sqrt(2g/L), ``Z`` = x_front / L."""
    return load_csv("koshizuka_oka_1996_front.csv")


def lobovsky_sensor2() -> dict[str, np.ndarray]:
    """Lobovsky et al. (2014), H = 0.3 m, sensor 2: ``t_nd`` = t sqrt(g/H); ``p2_5``, ``median``,
    ``p97_5`` are percentiles of p / (rho g H)."""
    return load_csv("lobovsky_2014_H300_sensor2.csv")
