"""Motion sources: a prescribed coordinate q(t) with its rates q'(t), q''(t), from a formula or a record.

A :class:`Motion` is one scalar coordinate: an angle (rad) for a wall group rotating about a pivot,
a displacement (m) for one translating along a direction (:mod:`.spec`). It comes from

- a formula, :func:`harmonic`: q = r(t) a1 sin(omega t + p1) + r(t)^2 a2 sin(2 omega t + p2), with
  the smooth ramp r(t) = (1 - cos(pi t / T_r)) / 2 for t < T_r and 1 after (the ramp of
  :func:`warpsph.features.moving_walls.spec.prescribed_rotation`). The second harmonic is ramped
  with r^2, as it is of second order in the first's amplitude (a wave maker's second-order
  correction, :func:`warpsph.analysis.wavemaker.piston_second_order`). The kernel evaluates it
  in closed form;
- a record, :func:`record`: samples (t_j, q_j) of a measured motion. q', q'' come from a smooth
  spline through (or, given the record's noise, near) the samples (scipy: an interpolating quintic
  spline, or a quintic smoothing spline), never from finite differences of the raw samples. The
  spline is sampled on the host onto a uniform table of (q, q', q'') and joined piecewise by the
  quintic Hermite polynomials that match all three at both ends of each interval: q is C2, and q',
  q'' are the exact derivatives of the q the walls follow. The device evaluates the table inside
  the step (no host reads: CUDA graphs).

Outside a record: before its first sample the motion holds the first value at rest; after its last
sample (:attr:`Motion.end`) it holds the last value at rest (a jump in velocity unless the record
ends at rest, which :meth:`Motion.covers` and the component's warning report).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ...tables import evaluate_rows, hermite_rows

HARMONIC = 0
TABLE = 1

MAX_TABLE_INTERVALS = 400_000
"""Largest table a record is sampled onto (3.2 MB of float64 coefficients): about 11 minutes at the
0.25 ms of a 1 kHz record."""


@dataclass(frozen=True)
class Motion:
    """A prescribed coordinate q(t): its formula's parameters or its table (host data, SI units)."""

    kind: int
    """:data:`HARMONIC` or :data:`TABLE`."""
    unit: str
    """Unit of q: "rad" or "m"."""
    amplitude: float = 0.0
    """a1, first harmonic (unit of q)."""
    omega: float = 0.0
    """omega (rad/s)."""
    phase: float = 0.0
    """p1 (rad)."""
    amplitude2: float = 0.0
    """a2, second harmonic at 2 omega (unit of q)."""
    phase2: float = 0.0
    """p2 (rad)."""
    ramp_time: float = 0.0
    """T_r (s) of the smooth start (0: none)."""
    start: float = 0.0
    """Time (s) at which a formula starts: before it q = 0 at rest, after it the formula (its ramp
    included) runs in t - start (a flap that waits while the water settles)."""
    t0: float = 0.0
    """Time of the table's first node (s)."""
    dt: float = 1.0
    """Spacing of the table's nodes (s)."""
    coefficients: np.ndarray = field(default_factory=lambda: np.zeros((1, 6)))
    """Table: (n, 6) float64, interval i holds q(t) = sum_k c[i, k] s^k, s = (t - t0) / dt - i in [0, 1]."""
    end: float = math.inf
    """Time (s) after which the motion holds its last value at rest (inf: never)."""
    source: str = ""
    """What the motion was made from, for the run's report."""

    def evaluate(self, t):
        """(q, q', q'') at times ``t`` (s), arrays of t's shape; the NumPy twin of the kernel."""
        t = np.asarray(t, dtype=float)
        if self.kind == HARMONIC:
            return _harmonic(t, self)
        return evaluate_rows(self.coefficients, self.t0, self.dt, t)

    def covers(self, t_end: float) -> None:
        """ValueError if a run to ``t_end`` (s) would go past the end of the record."""
        if t_end > self.end + 1e-12:
            raise ValueError(f"the motion's record ends at t = {self.end:g} s, before t_end = {t_end:g} s: after its "
                             "end the walls would hold their last position at rest; shorten the run or give a "
                             f"longer record ({self.source})")

    def extremes(self, t_end: float | None = None) -> tuple[float, float, float]:
        """Largest |q|, |q'|, |q''| over [0, t_end] (default: the record, or the ramp and two periods)."""
        if t_end is None:
            t_end = self.end if math.isfinite(self.end) else (self.start + self.ramp_time
                                                               + 4.0 * math.pi / max(self.omega, 1e-9))
        dt = self.dt / 4.0 if self.kind == TABLE else 2.0 * math.pi / max(self.omega, 1e-9) / 400.0
        t = np.linspace(0.0, t_end, int(min(max(t_end / dt, 100), 2_000_000)) + 1)
        q, dq, ddq = self.evaluate(t)
        return float(np.abs(q).max()), float(np.abs(dq).max()), float(np.abs(ddq).max())


def harmonic(amplitude: float, *, omega: float | None = None, period: float | None = None, phase: float = 0.0,
             ramp_time: float = 0.0, amplitude2: float = 0.0, phase2: float = 0.0, unit: str = "rad",
             start: float = 0.0) -> Motion:
    """q = r(t) a1 sin(omega t + p1) + r(t)^2 a2 sin(2 omega t + p2) (see the module docstring).

    ``amplitude`` a1 and ``amplitude2`` a2 in the unit of q (``unit``: "rad" or "m"); ``omega``
    (rad/s) or ``period`` (s); phases in rad; ``ramp_time`` (s) of the smooth start, 0 for none;
    ``start`` (s): q = 0 at rest before it, the formula in t - start after it.
    """
    _check_unit(unit)
    if (omega is None) == (period is None):
        raise ValueError("give the motion's omega (rad/s) or its period (s), one of them")
    if period is not None:
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"period={period} must be a positive time (s)")
        omega = 2.0 * math.pi / period
    for key, val in (("amplitude", amplitude), ("omega", omega), ("phase", phase), ("ramp_time", ramp_time),
                     ("amplitude2", amplitude2), ("phase2", phase2), ("start", start)):
        if not (isinstance(val, (int, float)) and math.isfinite(val)):
            raise ValueError(f"{key}={val!r} must be a finite number")
    if not omega > 0:
        raise ValueError(f"omega={omega} must be a positive frequency (rad/s)")
    if ramp_time < 0:
        raise ValueError(f"ramp_time={ramp_time} must not be negative (s)")
    if start < 0:
        raise ValueError(f"start={start} must not be negative (s)")
    text = f"harmonic a1={amplitude:g} {unit}, omega={omega:g} rad/s" + (f", a2={amplitude2:g}" if amplitude2 else "")
    return Motion(HARMONIC, unit, amplitude=float(amplitude), omega=float(omega), phase=float(phase),
                  amplitude2=float(amplitude2), phase2=float(phase2), ramp_time=float(ramp_time),
                  start=float(start), source=text + (f", from t = {start:g} s" if start else ""))


def record(times, values, *, unit: str = "rad", noise: float | None = None, zero_at_start: bool = True,
           time_shift: float = 0.0, table_dt: float | None = None, source: str = "record") -> Motion:
    """The motion of a measured record: samples ``values`` (unit of q) at ``times`` (s).

    ``times`` must rise strictly, both arrays be finite and hold at least 6 samples. ``noise``:
    None, the spline interpolates the samples (a clean record, e.g. a formula's samples); else the
    rms (unit of q) of the record's measurement noise, and a quintic smoothing spline passes within
    it (residual sum of squares n noise^2), so that q'' is not the noise's. ``zero_at_start``:
    q is measured from the first sample (the walls start where the scene put them). ``time_shift``
    (s): the run's time t is the record's time t + time_shift (skip a quiet start). ``table_dt`` (s):
    spacing of the device table (default a quarter of the median sample spacing).
    """
    from scipy.interpolate import UnivariateSpline, make_interp_spline

    _check_unit(unit)
    t = np.asarray(times, dtype=float).ravel()
    q = np.asarray(values, dtype=float).ravel()
    if t.shape != q.shape:
        raise ValueError(f"times ({t.size}) and values ({q.size}) of the record must have the same length")
    if t.size < 6:
        raise ValueError(f"the record holds {t.size} samples: a quintic spline needs at least 6")
    bad = ~(np.isfinite(t) & np.isfinite(q))
    if bad.any():
        j = int(np.argmax(bad))
        raise ValueError(f"the record has {int(bad.sum())} NaN or infinite sample(s), the first at index {j} "
                         f"(t={t[j]!r}, value={q[j]!r}): remove or fill them before using it ({source})")
    steps = np.diff(t)
    if not (steps > 0).all():
        j = int(np.argmax(~(steps > 0)))
        raise ValueError(f"the record's times must rise strictly: t[{j}] = {t[j]:g} s and t[{j + 1}] = {t[j + 1]:g} s "
                         f"({source})")
    if noise is not None and not (math.isfinite(noise) and noise >= 0):
        raise ValueError(f"noise={noise} must be the record's rms noise, zero or more (unit of q)")
    if not math.isfinite(time_shift):
        raise ValueError(f"time_shift={time_shift} must be finite (s)")
    if zero_at_start:
        q = q - q[0]
    if noise:
        spline = UnivariateSpline(t, q, k=5, s=t.size * noise**2)
    else:
        spline = make_interp_spline(t, q, k=5)
    span = t[-1] - t[0]
    dt = float(np.median(steps)) / 4.0 if table_dt is None else float(table_dt)
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"table_dt={table_dt} must be a positive time step (s)")
    n = max(int(math.ceil(span / dt - 1e-9)), 1)
    if n > MAX_TABLE_INTERVALS:
        raise ValueError(f"a table of {n} intervals (table_dt={dt:g} s over {span:g} s) is more than "
                         f"{MAX_TABLE_INTERVALS}: give a larger table_dt")
    nodes = t[0] + span * np.arange(n + 1) / n
    vals = [np.asarray(spline(nodes, nu), dtype=float) for nu in (0, 1, 2)]
    coeffs = hermite_rows(*vals, span / n)
    return Motion(TABLE, unit, t0=float(t[0] - time_shift), dt=span / n, coefficients=coeffs,
                  end=float(t[-1] - time_shift),
                  source=f"{source}: {t.size} samples over {t[0]:g}..{t[-1]:g} s"
                         + (f", smoothed to {noise:g} {unit} rms" if noise else ""))


def read_record(path, *, time_column: int = 0, value_column: int = 1, scale: float = 1.0):
    """(times, values * scale) from the numeric rows of a whitespace- or comma-separated text file.

    Lines that do not parse as numbers (headers, citations) are skipped; latin-1 text is read.
    """
    rows = []
    with open(path, encoding="latin-1") as fh:
        for line in fh:
            parts = line.replace(",", " ").split()
            if len(parts) <= max(time_column, value_column):
                continue
            try:
                rows.append((float(parts[time_column]), float(parts[value_column])))
            except ValueError:
                continue
    if not rows:
        raise ValueError(f"{path}: no numeric rows with columns {time_column} and {value_column}")
    a = np.array(rows)
    return a[:, 0], a[:, 1] * scale


def ramp(t, ramp_time: float):
    """(r, r', r'') of the smooth start at times ``t``."""
    if ramp_time <= 0:
        return np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    k = math.pi / ramp_time
    on = t < ramp_time
    return (np.where(on, 0.5 * (1 - np.cos(k * t)), 1.0), np.where(on, 0.5 * k * np.sin(k * t), 0.0),
            np.where(on, 0.5 * k * k * np.cos(k * t), 0.0))


def _harmonic(t, m: Motion):
    if m.start:
        waiting = t < m.start
        q, dq, ddq = _harmonic(np.maximum(t - m.start, 0.0), replace(m, start=0.0))
        return np.where(waiting, 0.0, q), np.where(waiting, 0.0, dq), np.where(waiting, 0.0, ddq)
    r, dr, ddr = ramp(t, m.ramp_time)
    w = m.omega
    s1, c1 = np.sin(w * t + m.phase), np.cos(w * t + m.phase)
    s2, c2 = np.sin(2 * w * t + m.phase2), np.cos(2 * w * t + m.phase2)
    # second harmonic ramped with R = r^2: R' = 2 r r', R'' = 2 (r'^2 + r r'')
    R, dR, ddR = r * r, 2 * r * dr, 2 * (dr * dr + r * ddr)
    a1, a2 = m.amplitude, m.amplitude2
    q = a1 * r * s1 + a2 * R * s2
    dq = a1 * (dr * s1 + r * w * c1) + a2 * (dR * s2 + 2 * w * R * c2)
    ddq = a1 * (ddr * s1 + 2 * dr * w * c1 - r * w * w * s1) + a2 * (ddR * s2 + 4 * w * dR * c2 - 4 * w * w * R * s2)
    return q, dq, ddq


def _check_unit(unit):
    if unit not in ("rad", "m"):
        raise ValueError(f"unit={unit!r} must be 'rad' (a rotation's angle) or 'm' (a translation's displacement)")
