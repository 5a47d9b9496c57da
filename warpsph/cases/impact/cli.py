"""``warpsph spheric10``: SPHERIC benchmark 10, the sloshing impacts at sensor 1 against the record."""

from __future__ import annotations

import argparse

from ...runtime.run import run
from ..commands import (add_common, add_health, command, physics_args, physics_kwargs, positive_float, refuse_short_run,
                        run_kwargs, scene_physics, summary)
from .analysis import PLATEAU, compare
from .scene import IMPACTS, MAX_DENSITY_ERROR, TC10, measured_pressure, sloshing_spheric_tc10

T_END = 8.0
"""Default end time (s): past the fourth impact's plateau; the roll record ends at 8.35 s."""
PHYSICS = scene_physics(sloshing_spheric_tc10, rho0=TC10["rho0"], mu=TC10["mu"])
"""The physics the scene takes where the user gives none (shown in --help): the water of the
experiment (19 C) and the scene's own keywords' defaults (wall_pressure_floor)."""


@command("spheric10", "SPHERIC 10 sloshing impact: sensor 1's impacts and pressure against the measured record")
def cmd_spheric10(argv):
    p = argparse.ArgumentParser(prog="warpsph spheric10", description=(
        "SPHERIC benchmark 10: a 0.9 x 0.508 m tank with 93 mm of water rolled by the measured record (2D). "
        "Prints, for each of the four impacts at sensor 1 (left wall, still-water level, 4.5 mm face), the "
        "simulated time and peak (raw and filtered over the acoustic ringing) against the record's, the wet "
        "plateau after it, and the rms difference between impacts. An end time past the roll record, or too "
        "short for the first impact's plateau, is refused."))
    add_common(p, t_end=T_END, dx=0.004, output_dt_help="default 0.001 s: the impacts last milliseconds")
    add_health(p, default="stop", count_note="and go on (the JSON summary's health)")
    physics_args(p, defaults=PHYSICS)
    p.add_argument("--smooth", type=float, default=None,
                   help="window of the ringing filter in s (default 4 fill / c0: the quarter-wave period of the "
                        "still water layer)")
    p.add_argument("--record", default=None, metavar="FILE",
                   help="roll record (time s, angle deg; default the experiment's roll_angle.txt)")
    p.add_argument("--sensor-points", type=int, default=5, help="points averaged over the sensor's face (default 5)")
    p.add_argument("--sensor-size", type=positive_float, default=TC10["sensor_size"],
                   help=f"width of the sensor's face in m (default {TC10['sensor_size']})")
    p.add_argument("--side-walls", action="store_true",
                   help="the water feels the tank's front and back walls (0.062 m apart) as a drag towards the "
                        "tank's motion (default: the 2D section alone)")
    a = p.parse_args(argv)
    refuse_short_run(a.t_end, IMPACTS[0][0] + PLATEAU[1], what="the first impact and its plateau")
    scene = sloshing_spheric_tc10(a.dx, t_end=a.t_end, record_path=a.record, sensor_points=a.sensor_points,
                                  sensor_size=a.sensor_size, side_walls=a.side_walls,
                                  **physics_kwargs(a, defaults=PHYSICS))
    kw = run_kwargs(a)
    if kw.get("output_dt") is None:
        kw["output_dt"] = 0.001
    kw.setdefault("max_density_error", MAX_DENSITY_ERROR)
    kw["health"] = a.health
    res = run(scene, t_end=a.t_end, **kw)
    smooth = 4.0 * scene.params.fill / scene.c0 if a.smooth is None else a.smooth
    cmp = compare(res.times, res.series["p1"], measured_pressure(), smooth=smooth, t_end=a.t_end)
    summary(res, dict(t_end=a.t_end, **cmp))
