"""The heel check: the ship started heeled in calm water, its growth or righting against the
hydrostatics (docs/validation/ballast.md)."""

from __future__ import annotations

import json
import math
import os

import numpy as np

from ...errors import SimulationError
from ...runtime.run import run
from .analysis import (added_roll_inertia, capsize_time, fit_growth_rate, free_roll, instability_rate,
                       lowest_hull_point, roll_hydrodynamics, roll_period, zero_crossings)
from .scene import ballast_ship


def heel_check(case: int = 1, H: float = 0.625, heels=(0.0,), dx: float | None = None, device: str = "cpu", *,
               t_end: float = 3.0, extra_inertia: float = 0.0, damping: float = 0.0, output_dt: float = 0.01,
               flap: bool = False, series_dir: str | None = None, scene_kwargs: dict | None = None, echo=None,
               reuse: bool = False, **run_kwargs) -> list[dict]:
    """The ship started heeled by each of ``heels`` (rad), calm water by default: growth or righting.

    For every heel: the fluid moment about G at t = 0 against the hydrostatic -Delta g GZ(heel);
    the times abs(roll) takes to reach 2 and 4 times the start against those of a hull starting
    from rest, heel cosh(lambda t): arccosh(2) / lambda and arccosh(4) / lambda, lambda =
    sqrt(Delta g abs(GM) / I) without and with the added inertia of
    :func:`warpsph.cases.ballast.analysis.added_roll_inertia`; the slope of ln abs(roll) from twice the
    start to 20 deg or the grounding (lowest hull corner within dx of the floor), whichever first;
    for GM > 0 the zero crossings and the period against 2 pi sqrt(I / (Delta g GM)). Returns one
    dict per heel (host data); ``series_dir`` gets each run's series as ``heel<D>deg.csv``; with
    ``reuse`` a series already there is analysed again instead of run (the stats then lack the run's
    wall time). The free-roll columns integrate I theta'' = -Delta g GZ(theta) from the start
    (:func:`warpsph.cases.ballast.analysis.free_roll`) with I, I + the added inertia, and I + the added
    inertia + ``extra_inertia`` (default 0; kg m^2 per metre) with the linear roll damping ``damping``
    (N m s per metre): e.g. those a GM > 0 control measured. ``regression``: the added inertia,
    damping and steady moment of :func:`warpsph.cases.ballast.analysis.roll_hydrodynamics` from the record
    (meaningful for an oscillating, GM > 0 hull).

    A run that stops on a health check (:class:`warpsph.SimulationError`) keeps its output: the row
    analyses the partial result up to the stop, and ``row["stopped"]`` is ``{"t", "step", "what",
    "reason"}`` (None for a run that reached ``t_end``); the note is also saved beside the series as
    ``heel<D>deg.stopped.json`` for ``reuse``, which marks a series without that note but ending
    before ``t_end`` as stopped for an unknown reason.
    """
    if series_dir:
        os.makedirs(series_dir, exist_ok=True)
    rows = []
    for heel in np.atleast_1d(heels):
        heel = float(heel)
        scene = ballast_ship(case=case, H=H, dx=dx, heel=heel, flap=flap, **(scene_kwargs or {}))
        csv = os.path.join(series_dir, f"heel{math.degrees(heel):g}deg.csv") if series_dir else None
        if reuse and csv and os.path.exists(csv):
            record = _reused(scene, csv, device=device, t_end=t_end, output_dt=output_dt)
        else:
            record = _run(scene, csv, device=device, t_end=t_end, output_dt=output_dt, **run_kwargs)
        row = _analyse(scene, *record, extra_inertia=extra_inertia, damping=damping)
        rows.append(row)
        if echo:
            echo(row)
    return rows


def _stop_note(csv: str | None) -> str | None:
    return csv[:-4] + ".stopped.json" if csv else None


def _reused(scene, csv: str, *, device: str, t_end: float, output_dt: float):
    """(series, times, stats, capsized_at, stopped) of a series written by an earlier run."""
    data = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
    series = {k: np.atleast_1d(np.asarray(data[k])) for k in data.dtype.names}
    t = series["t"]
    stats = {"particles": scene.n_particles, "steps": int(series["steps"][-1]), "wall_seconds": None,
             "device": f"{device} (series reused)"}
    stopped = None
    if os.path.exists(_stop_note(csv)):
        with open(_stop_note(csv)) as f:
            stopped = json.load(f)
    elif t[-1] < t_end - 0.5 * output_dt:
        # a series cut short is a run that stopped; the reason went to the run's log only
        stopped = {"t": float(t[-1]), "step": int(series["steps"][-1]), "what": "",
                   "reason": f"the series ends before t_end = {t_end:g} s (reason not saved with it)"}
    return series, t, stats, capsize_time(t, series["roll"]), stopped


def _run(scene, csv: str | None, *, device: str, t_end: float, output_dt: float, **run_kwargs):
    """(series, times, stats, capsized_at, stopped) of a run of ``scene``, kept when a health check stops it."""
    note = _stop_note(csv)
    stopped = None
    try:
        res = run(scene, t_end=t_end, device=device, output_dt=output_dt, csv=csv, **run_kwargs)
    except SimulationError as err:
        # a run that went unstable keeps its output: analyse what it reached, say where it stopped
        if err.result is None or len(err.result.times) < 2:
            raise
        res = err.result
        stopped = {"t": float(err.time if err.time is not None else res.times[-1]),
                   "step": err.step, "what": err.what, "reason": str(err)}
        if note:
            with open(note, "w") as f:
                json.dump(stopped, f, indent=2)
    else:
        if note and os.path.exists(note):
            os.remove(note)  # a stale note of an earlier run of the same heel
    return res.series, res.times, res.stats, res.capsized_at, stopped


def _analyse(scene, series: dict, t: np.ndarray, stats: dict, capsized_at, stopped, *, extra_inertia: float,
             damping: float) -> dict:
    """The heel check's row of one run (see :func:`heel_check`)."""
    prm = scene.params
    case, H, heel, p = prm.case, prm.H, prm.heel, prm.ship
    roll = series["roll"]
    h = prm.hydrostatics
    inertia = float(p.hull.inertia)
    i_add = added_roll_inertia(h, scene.rho0)
    g = float(-scene.gravity[1])
    lam = instability_rate(h, inertia, g)
    lam_add = instability_rate(h, inertia + i_add, g)
    low = lowest_hull_point(series["hull.y"], roll, H, p.hull.beam, p.hull.depth)
    grounded = np.flatnonzero(low < scene.dx)
    t_ground = float(t[grounded[0]]) if len(grounded) else None
    row = {"case": case, "H": float(H), "heel_deg": math.degrees(heel), "dx": scene.dx, "t_end": float(t[-1]),
           "two_sided_walls": list(prm.two_sided_walls),
           "GM": h.GM, "inertia": inertia, "added_inertia": i_add, "lambda": lam, "lambda_added": lam_add,
           "moment0": float(series["hull.moment"][0]), "hydrostatic_moment0": prm.hydrostatic_moment0,
           "linear_moment0": -h.mass * g * h.GM * math.sin(heel),
           "fy0_over_weight": float(series["hull.fy"][0] / (p.hull.mass * g)),
           "max_abs_roll_deg": float(np.degrees(np.max(np.abs(roll)))), "final_roll_deg": float(np.degrees(roll[-1])),
           "t_ground": t_ground, "roll_at_ground_deg": float(np.degrees(roll[grounded[0]])) if len(grounded) else None,
           "capsized_at": capsized_at, "particles": stats["particles"], "steps": stats["steps"],
           "wall_seconds": stats["wall_seconds"], "device": stats["device"], "stopped": stopped,
           "extra_inertia": extra_inertia, "damping": damping}
    try:
        row["regression"] = roll_hydrodynamics(case, H, t, roll, inertia, params=p, rho0=scene.rho0, g=g)
    except ValueError:
        row["regression"] = None
    if heel != 0.0:
        a0 = abs(heel)
        free = {"": free_roll(case, H, heel, t, inertia, params=p, rho0=scene.rho0, g=g),
                "_added": free_roll(case, H, heel, t, inertia + i_add, params=p, rho0=scene.rho0, g=g)}
        if extra_inertia or damping:
            free["_extra"] = free_roll(case, H, heel, t, inertia + i_add + extra_inertia, damping=damping,
                                       params=p, rho0=scene.rho0, g=g)

        def first(x, level):
            hit = np.flatnonzero(np.abs(x) >= level)
            return float(t[hit[0]]) if len(hit) else None

        for k in (2, 4):
            row[f"t_{k}x"] = first(roll, k * a0)
            row[f"t_{k}x_predicted"] = math.acosh(k) / lam if lam > 0 else None
            row[f"t_{k}x_predicted_added"] = math.acosh(k) / lam_add if lam_add > 0 else None
            for tag, x in free.items():
                row[f"t_{k}x_free{tag}"] = first(x, k * a0)
        if h.GM > 0:
            for tag, x in free.items():
                zc = zero_crossings(t, x)
                row[f"first_upright_free{tag}"] = float(zc[0]) if len(zc) else None
    # fit up to 20 deg, the grounding or the largest roll reached, whichever is least
    reached = np.abs(roll[:grounded[0] + 1]) if t_ground is not None else np.abs(roll)
    hi = min(math.radians(20.0), 0.95 * float(np.max(reached)))
    lo = 2.0 * abs(heel) if heel else math.radians(0.1)
    row["fit"] = fit_growth_rate(t, roll, lo=lo, hi=hi) if hi > lo else None
    if heel != 0.0:
        for tag, x in free.items():
            ok = np.isfinite(x)
            f = fit_growth_rate(t[ok], x[ok], lo=lo, hi=hi) if hi > lo else None
            row[f"rate_free{tag}"] = None if f is None else f["rate"]
    if h.GM > 0:
        zc = zero_crossings(t, roll)
        row["zero_crossings"] = zc.tolist()
        row["period"] = float(2.0 * np.mean(np.diff(zc))) if len(zc) >= 2 else None
        row["period_predicted"] = roll_period(h, inertia, g)
        row["period_predicted_added"] = roll_period(h, inertia + i_add, g)
    return row
