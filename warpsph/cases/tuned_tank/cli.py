"""``warpsph tuned-tank``: SPHERIC 9, the free roll of a structure damped by a tank of liquid."""

from __future__ import annotations

import argparse
import csv
import math

from ...runtime.run import run
from ..commands import (add_common, add_health, command, emit, physics_args, physics_kwargs, prepare_outputs,
                        run_kwargs, summary)
from . import analysis
from .scene import LIQUIDS, empty_tank_roll, tuned_tank_spheric_tc9


def _comparison(c: analysis.RollComparison) -> dict:
    return {"amplitude_deg": math.degrees(c.amplitude), "amplitude_measured_deg": math.degrees(c.amplitude_measured),
            "amplitude_error": c.amplitude_error, "rms_error_deg": math.degrees(c.rms_error),
            "rms_relative": c.rms_relative}


@command("tuned-tank", "SPHERIC 9: free roll damped by a tank of liquid; roll and its reduction against the record")
def cmd_tuned_tank(argv):
    p = argparse.ArgumentParser(prog="warpsph tuned-tank", description=(
        "SPHERIC test case 9 (CEHINAV): the structure rolls freely about its axis under the record's moving mass, "
        "its tank holding 0.092 m of liquid. Prints the roll amplitude against the measured one and the reduction "
        "of the amplitude against the empty tank (the mechanics alone, integrated by the same kernels) and against "
        "the record's over the same time. --liquid none: the mechanics alone against the empty-tank record."))
    p.add_argument("--liquid", choices=[*LIQUIDS, "none"], default="water", help="the tank's liquid (default water)")
    p.add_argument("--mechanics-dt", type=float, default=1.0e-3,
                   help="time step of the mechanics alone (the empty tank) in s (default 0.001)")
    add_common(p, t_end=31.5, dx=0.01, output_dt_help="default 0.01 s")
    add_health(p, default="stop", count_note="and go on (the JSON summary's health)")
    water = dict(zip(("rho0", "mu"), LIQUIDS["water"]))
    physics_args(p, defaults=water, notes={k: "for water, the liquid's own for the others" for k in water})
    p.add_argument("--side-walls", action=argparse.BooleanOptionalAction, default=True,
                   help="the drag of the two walls across the plane, 0.062 m apart, on the liquid (default on; "
                        "--no-side-walls: the 2D section alone)")
    a = p.parse_args(argv)
    liquid = None if a.liquid == "none" else a.liquid
    output_dt = a.output_dt or 0.01
    if liquid is None:
        if a.usd:
            raise ValueError("--usd with --liquid none: the mechanics alone have no particles to write")
        prepare_outputs(a)
        times, roll = empty_tank_roll(a.t_end, dt=a.mechanics_dt, output_dt=output_dt, device=a.device)
        if a.csv:
            with open(a.csv, "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(["time", "roll"])
                w.writerows(zip(times.tolist(), roll.tolist()))
        emit({"liquid": None, "t_end": a.t_end, "mechanics_dt": a.mechanics_dt, "csv": a.csv,
              **_comparison(analysis.compare_roll(times, roll, None))})
        return
    scene = tuned_tank_spheric_tc9(liquid, a.dx, t_end=a.t_end, cfl=a.cfl, side_walls=a.side_walls,
                                   **physics_kwargs(a))
    kw = run_kwargs(a)
    kw["output_dt"] = output_dt
    kw["health"] = a.health
    res = run(scene, t_end=a.t_end, **kw)
    cmp = analysis.compare_roll(res.times, res.series["roll"], liquid)
    te, re = empty_tank_roll(cmp.t_end, dt=a.mechanics_dt, output_dt=output_dt, device=a.device)
    empty = analysis.roll_amplitude(te, re)
    summary(res, {"liquid": liquid, "t_end": a.t_end, "side_wall_friction": scene.params.side_wall_friction,
                  **_comparison(cmp),
                  "empty_amplitude_deg": math.degrees(empty),
                  "reduction": analysis.reduction(cmp.amplitude, empty),
                  "reduction_measured": analysis.measured_reduction(liquid, t_to=cmp.t_end),
                  "viscous_dt": scene.params.viscous_dt, "acoustic_dt": scene.params.acoustic_dt})
