"""SPHERIC 9's numbers: the roll amplitude, its reduction by the liquid against the empty tank, and
the error of a roll record against the measured one.

The benchmark's figure is one minus the ratio of the roll amplitude with liquid to the amplitude
empty (the record: 75 % for water, 54 % for glycerin over the whole 31.5 s; the README quotes about
76 % and 57 %). Here the amplitude is the largest |roll| over a window, and the reduction of a run
shorter than the record is compared with the record's over the same window.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .scene import measured_roll


def roll_amplitude(times, roll, *, t_from: float = 0.0, t_to: float = math.inf) -> float:
    """Largest |roll| (rad) over t_from <= t <= t_to (s)."""
    t = np.asarray(times, dtype=float)
    r = np.asarray(roll, dtype=float)
    mask = (t >= t_from) & (t <= t_to)
    if not mask.any():
        raise ValueError(f"no sample between t = {t_from:g} and {t_to:g} s")
    return float(np.max(np.abs(r[mask])))


def reduction(amplitude_liquid: float, amplitude_empty: float) -> float:
    """1 - amplitude with liquid / amplitude empty (the benchmark's figure, a fraction)."""
    if not amplitude_empty > 0:
        raise ValueError(f"amplitude_empty={amplitude_empty!r} must be positive")
    return 1.0 - amplitude_liquid / amplitude_empty


@dataclass(frozen=True)
class RollComparison:
    """A roll record against the measured one over [0, t_end] (angles in rad)."""

    liquid: str | None
    """The liquid (None: the empty tank)."""
    t_end: float
    """End of the window compared (s)."""
    amplitude: float
    """Largest |roll| of the run (rad)."""
    amplitude_measured: float
    """Largest |roll| measured over the same window (rad)."""
    amplitude_error: float
    """amplitude / amplitude_measured - 1."""
    rms_error: float
    """rms of roll - measured roll at the run's times (rad)."""
    rms_relative: float
    """rms_error over the rms of the measured roll."""

    def as_dict(self) -> dict:
        return asdict(self)


def compare_roll(times, roll, liquid: str | None, *, path: str | None = None) -> RollComparison:
    """The run's roll (rad) at ``times`` (s) against the record measured with ``liquid``."""
    t = np.asarray(times, dtype=float)
    r = np.asarray(roll, dtype=float)
    tm, rm = measured_roll(liquid, path)
    keep = t <= tm[-1]
    t, r = t[keep], r[keep]
    ref = np.interp(t, tm, rm)
    t_end = float(t[-1])
    a = roll_amplitude(t, r)
    am = roll_amplitude(tm, rm, t_to=t_end)
    rms = float(np.sqrt(np.mean((r - ref) ** 2)))
    return RollComparison(liquid=liquid, t_end=t_end, amplitude=a, amplitude_measured=am,
                          amplitude_error=a / am - 1.0, rms_error=rms,
                          rms_relative=rms / float(np.sqrt(np.mean(ref ** 2))))


def measured_reduction(liquid: str, *, t_to: float = math.inf, path: str | None = None) -> float:
    """The record's reduction of the amplitude by ``liquid`` over [0, t_to] (s)."""
    te, re = measured_roll(None, path)
    tl, rl = measured_roll(liquid, path)
    return reduction(roll_amplitude(tl, rl, t_to=t_to), roll_amplitude(te, re, t_to=t_to))
