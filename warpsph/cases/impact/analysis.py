"""SPHERIC 10 numbers: the four impacts at sensor 1 and the pressure between them, simulated against
the measured record.

- :func:`ringing_filter`: a centred moving average over a window; over the period of the acoustic
  ringing of a weakly compressible impact it leaves the hydrodynamic pressure a sensor records (the
  idea of :func:`warpsph.analysis.dam_break.lobovsky_first_peak`'s ``smooth``).
- :func:`find_impacts`: per measured impact, the largest pressure within a window about its time.
- :func:`compare`: the impact times and peaks (raw and filtered) against the record's, whether each
  peak lies within the experiment's spread (one standard deviation, :data:`~.scene.PEAK_STD`), and
  the pressure between impacts: the mean of the wet plateau after each impact (the run-up standing
  on the sensor) and the rms difference of the two signals, both averaged over ``between_average``,
  over the stretches between impacts.
"""

from __future__ import annotations

import numpy as np

from .scene import IMPACTS, PEAK_STD

PLATEAU = (0.1, 0.4)
"""The wet plateau after an impact: from 0.1 to 0.4 s after its peak (s), where the record shows the
run-up standing on the sensor (0.5 to 0.8 kPa) before it falls back."""
IMPACT_WINDOW = 0.3
"""Half width (s) of the window about each measured impact time in which the peak is sought."""


def uniform(times, values, step: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``values`` on a uniform grid of ``step`` (s; default the median step) over ``times``, linearly
    interpolated (the record's rows are not evenly spaced)."""
    t = np.asarray(times, float)
    v = np.asarray(values, float)
    if step is None:
        step = float(np.median(np.diff(t)))
    if not step > 0:
        raise ValueError(f"step={step} must be a positive time step (s)")
    grid = t[0] + step * np.arange(int(np.floor((t[-1] - t[0]) / step + 1e-9)) + 1)
    return grid, np.interp(grid, t, v)


def ringing_filter(times, values, width: float) -> tuple[np.ndarray, np.ndarray]:
    """(grid, centred moving average of ``values`` over ``width`` s) on the series' uniform grid.

    A window of less than two steps returns the series unchanged (on its own times). The window is
    rounded to an even number k of steps and the average is the trapezoidal one over its k + 1
    samples (half weights at its ends), so that it is centred on a sample and a ringing of period
    ``width`` averages out exactly.
    """
    if not width >= 0:
        raise ValueError(f"width={width} must be a filter window of zero or more seconds")
    grid, v = uniform(times, values)
    step = grid[1] - grid[0] if len(grid) > 1 else 1.0
    k = 2 * int(round(0.5 * width / step))
    if k < 2:
        return np.asarray(times, float), np.asarray(values, float)
    weights = np.ones(k + 1)
    weights[[0, -1]] = 0.5
    pad = np.pad(v, k // 2, mode="edge")
    return grid, np.convolve(pad, weights / k, mode="valid")


def find_impacts(times, values, expected=tuple(t for t, _ in IMPACTS), *, window: float = IMPACT_WINDOW):
    """[(time s, peak Pa)] of the largest value within +-``window`` of each ``expected`` time; NaN
    where the series has no sample there."""
    t = np.asarray(times, float)
    v = np.asarray(values, float)
    out = []
    for te in expected:
        m = (t >= te - window) & (t <= te + window)
        if not m.any():
            out.append((float("nan"), float("nan")))
            continue
        k = int(np.argmax(np.where(m, v, -np.inf)))
        out.append((float(t[k]), float(v[k])))
    return out


def compare(times, p_sim, measured, *, smooth: float, between_average: float = 0.02,
            t_end: float | None = None) -> dict:
    """The simulated sensor series ``p_sim`` (Pa at ``times`` s) against ``measured`` = (times, Pa).

    ``smooth`` (s): the ringing filter's window for the filtered peaks. Impacts past ``t_end``
    (default the series' end) minus the plateau are left out. Returns ``impacts`` (one row per
    impact: measured and simulated time and peak, raw and filtered, ``dt`` = simulated - measured
    time of the filtered peak, ``peak_error`` of the filtered peak, ``within_spread``: within one
    standard deviation of the repeats; ``plateau_measured`` / ``plateau_sim``: the mean over
    :data:`PLATEAU` after each impact's own peak), and ``between``: rms of the difference of the two
    signals averaged over ``between_average`` s, over the stretches from 0.1 s after each impact to
    0.1 s before the next one (``between_rms``, Pa), with the measured rms there for scale.
    """
    t = np.asarray(times, float)
    p = np.asarray(p_sim, float)
    tm, pm = (np.asarray(a, float) for a in measured)
    end = float(t[-1]) if t_end is None else float(t_end)
    expected = [te for te, _ in IMPACTS if te + PLATEAU[1] <= end]
    if not expected:
        raise ValueError(f"the series ends at {end:g} s, before the first impact's plateau ends at "
                         f"{IMPACTS[0][0] + PLATEAU[1]:g} s: run to t_end >= {IMPACTS[0][0] + PLATEAU[1]:.2f} s")
    grid, pf = ringing_filter(t, p, smooth)
    raw = find_impacts(t, p, expected)
    filt = find_impacts(grid, pf, expected)
    meas = find_impacts(tm, pm, expected)
    rows = []
    for k, te in enumerate(expected):
        (t_m, p_m), (t_r, p_r), (t_f, p_f) = meas[k], raw[k], filt[k]
        plateau_m = _mean(tm, pm, t_m + PLATEAU[0], t_m + PLATEAU[1])
        plateau_s = _mean(t, p, t_f + PLATEAU[0], t_f + PLATEAU[1])
        rows.append(dict(impact=k + 1, t_measured=t_m, peak_measured=p_m, t_sim=t_f, peak_sim=p_f, t_sim_raw=t_r,
                         peak_sim_raw=p_r, dt=t_f - t_m, peak_error=p_f - p_m,
                         within_spread=bool(abs(p_f - p_m) <= PEAK_STD), plateau_measured=plateau_m,
                         plateau_sim=plateau_s, plateau_error=plateau_s - plateau_m))
    # between impacts: both signals averaged over bins of between_average seconds
    starts = [r["t_measured"] + 0.1 for r in rows]
    stops = [r["t_measured"] - 0.1 for r in rows[1:]] + [end]
    diffs, scale = [], []
    for a, b in zip(starts, stops):
        edges = np.arange(a, b, between_average)
        for lo in edges[:-1]:
            sm, ss = _mean(tm, pm, lo, lo + between_average), _mean(t, p, lo, lo + between_average)
            if np.isfinite(sm) and np.isfinite(ss):
                diffs.append(ss - sm)
                scale.append(sm)
    between = dict(between_rms=float(np.sqrt(np.mean(np.square(diffs)))) if diffs else float("nan"),
                   between_measured_rms=float(np.sqrt(np.mean(np.square(scale)))) if scale else float("nan"),
                   between_bias=float(np.mean(diffs)) if diffs else float("nan"), average=between_average)
    return dict(impacts=rows, between=between, smooth=smooth, peak_std=PEAK_STD)


def _mean(t, v, a, b) -> float:
    m = (t >= a) & (t < b)
    return float(v[m].mean()) if m.any() else float("nan")
