"""How fast an upright-unstable ballast ship leaves a small heel, against the coupled hull-tank model.

Case --case at H = --H in calm water (the flap fixed), in a short deep flume (1 m of water, so that
the hull never reaches the floor; --flume reference: the reference flume's 0.5 m), started heeled by each of --heels degrees and held there for
--hold s while the water settles (the seam of the heeled lattices), then released for --free s.
For each heel: the growth rate of abs(roll) after the release (least-squares slope of ln abs(roll)
from the release until abs(roll) reaches 4 times the start or the run ends), against the rates
of :func:`warpsph.cases.ballast.coupled.coupled_roll` for the ship as built at this dx (the
quasi-static free-surface rate and the coupled one). A growth from small heels much slower than
from large ones, at rates the coupled model does not give, points at what the particles cannot
resolve: the ballast surface's tilt across the tank, L sin(heel), against dx.

    python benchmarks/ballast_small_heel.py --device cpu --dx 0.02 --heels 0.25,0.5,1,2 --out DIR

Writes DIR/small_heel.json (command, device, date, one row per heel with its series) and prints a table.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import sys
import time

import numpy as np

import warpsph as ws
from warpsph.errors import SimulationError
from warpsph.cases.ballast.coupled import coupled_roll
from warpsph.cases.ballast.ship import ballast_tanks


def fit_rate(t, roll, t0, heel0):
    """Slope of ln abs(roll) from t0 until abs(roll) first reaches 4 heel0 (or the end)."""
    r = np.abs(roll)
    sel = t >= t0
    top = np.flatnonzero(sel & (r >= 4 * heel0))
    end = top[0] if len(top) else len(t) - 1
    k = np.flatnonzero(sel)[0]
    if end - k < 4:
        return None, float(t[end])
    a, _ = np.polyfit(t[k:end + 1], np.log(np.maximum(r[k:end + 1], 1e-12)), 1)
    return float(a), float(t[end])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--dx", type=float, default=0.02)
    p.add_argument("--case", type=int, default=2, choices=[1, 2, 3])
    p.add_argument("--H", type=float, default=0.5)
    p.add_argument("--heels", default="0.25,0.5,1,2", help="initial heels in degrees")
    p.add_argument("--hold", type=float, default=1.0, help="time held at the heel before the release (s)")
    p.add_argument("--one-sided-walls", action="store_true",
                   help="the ship as built before two-sided walls (hull walls 0.08 m at dx 0.02 m)")
    p.add_argument("--flume", default="deep", choices=["deep", "reference"],
                   help="deep (1 m of water, default) or reference (0.5 m: 0.18 m under the keel of case 2)")
    p.add_argument("--free", type=float, default=3.0, help="time after the release (s)")
    p.add_argument("--damping", type=float, default=70.7, help="roll damping for the model (N m s/m, docs/validation/ballast.md)")
    p.add_argument("--out", required=True)
    p.add_argument("--append", action="store_true", help="keep the rows already in OUT/small_heel.json")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    # a shorter flume than the study's: calm water needs no wave run-up, only room round the hull
    params = {"tank": {"length": 6.0, "damping_length": 1.0}, "hull": {"centre_x": 3.0, "release_time": a.hold}}
    rows = []
    print(f"{'heel deg':>8s} {'rate 1/s':>9s} {'window s':>12s} {'tilt/dx':>7s} {'model qs':>8s} {'model':>7s} "
          f"{'model+damp':>10s} {'wall s':>7s}", flush=True)
    path = os.path.join(a.out, "small_heel.json")
    if a.append and os.path.exists(path):
        with open(path) as f:
            rows = json.load(f)["rows"]
    for deg in (float(v) for v in a.heels.split(",")):
        heel = math.radians(deg)
        scene = ws.scenes.ballast_ship(a.case, a.H, dx=a.dx, heel=heel, flap=False, flume=a.flume, params=params,
                                       thicken_walls=True, two_sided_walls=not a.one_sided_walls)
        ship = scene.params.ship
        t0 = time.perf_counter()
        stopped = ""
        try:
            res = ws.run(scene, t_end=a.hold + a.free, device=a.device, output_dt=0.02)
        except SimulationError as err:
            # a hull heeled far enough splashes its ballast into the tank top; the growth fit needs
            # only the record up to 4 times the start, which the output written so far holds
            if err.result is None:
                raise
            res, stopped = err.result, str(err).split(";")[0]
        wall = time.perf_counter() - t0
        t, roll = res.times, res.series["roll"]
        rate, t_hi = fit_rate(t, roll, a.hold, heel)
        plain = coupled_roll(a.case, a.H, params=ship)
        damped = coupled_roll(a.case, a.H, params=ship, roll_damping=a.damping, tank_damping_ratio=0.05)
        tank = ballast_tanks(a.case, ship).tanks
        tilt = (tank[0][1] - tank[0][0]) * math.sin(heel) if tank else 0.0
        row = {"command": "python " + " ".join([sys.argv[0]] + (argv or sys.argv[1:])), "heel_deg": deg, "rate": rate, "window": [a.hold, t_hi], "surface_tilt_m": tilt, "tilt_over_dx": tilt / a.dx,
               "GM_as_built": plain.GM, "model_quasi_static_rate": plain.quasi_static_rate,
               "model_rate": plain.growth_rate, "model_rate_damped": damped.growth_rate,
               "roll_at_release": float(np.interp(a.hold, t, roll)), "max_abs_roll_deg": float(np.degrees(np.abs(roll).max())),
               "stopped": stopped, "fluid_particles": res.stats.get("fluid_particles"), "steps": res.stats.get("steps"), "wall_s": wall,
               "times": t.tolist(), "roll": roll.tolist()}
        rows.append(row)
        print(f"{deg:8.2f} {rate if rate is not None else float('nan'):9.3f} {a.hold:5.2f}-{t_hi:5.2f} "
              f"{tilt / a.dx:7.2f} {plain.quasi_static_rate:8.3f} {plain.growth_rate:7.3f} {damped.growth_rate:10.3f} "
              f"{wall:7.1f}", flush=True)
        with open(path, "w") as f:
            json.dump({"command": "python " + " ".join([sys.argv[0]] + (argv or sys.argv[1:])),
                       "device": res.stats.get("device"), "date": datetime.date.today().isoformat(),
                       "case": a.case, "H": a.H, "dx": a.dx, "flume": a.flume, "params": params, "rows": rows}, f,
                      indent=1)


if __name__ == "__main__":
    main()
