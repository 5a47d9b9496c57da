"""SPHERIC 9 (tuned liquid damper): the mechanics alone against the empty-tank record, then the
liquid at each resolution: roll amplitude against the measured one, its reduction against the
empty tank (simulated and measured over the same time), the rms error of the roll, the run time.

    python benchmarks/spheric9.py --device cpu --dx 0.02,0.01 --liquid water --t-end 10 \
        --out docs/results/spheric9_cpu_2026-12-16

Prints a table on stderr and writes, as each run ends, OUT/spheric9_<liquid>_dx<dx>.json (its row,
the mechanics' row and the ``provenance`` block of :mod:`warpsph.runtime.provenance`) beside
OUT/roll_<liquid>_dx<dx>.csv (the roll and the fluid's moment every output), then OUT/spheric9.json
(the rows of every finished run in OUT, with this call's provenance). A run whose JSON in OUT is complete is not run
again (``--force`` reruns it): the same command resumes.

With ``--checkpoint DIR`` each run saves its whole state into ``DIR/<liquid>_dx<dx><tag>`` every
``--checkpoint-dt`` (default 0.5 s of simulated time, 25 outputs), and the same command run again after
being killed continues it from there (:func:`warpsph.runtime.resumable.run_resumable`): its files are
the uninterrupted run's, but for the wall times and the provenance (which says where it resumed).
"""

from __future__ import annotations

import argparse
import datetime
import glob
import json
import math
import os
import platform
import sys
import time

import numpy as np

import warpsph as ws
from warpsph import config
from warpsph.cases.tuned_tank import analysis
from warpsph.runtime.provenance import provenance, read_result, write_result
from warpsph.runtime.resumable import add_checkpoint_arguments, checkpoint_dt_of, earlier_wall_seconds, run_resumable
from warpsph.cases.tuned_tank.scene import empty_tank_roll, tuned_tank_spheric_tc9


CHECKPOINT_EVERY = 0.5
"""Default simulated seconds between two checkpoints with --checkpoint (rounded to whole outputs)."""


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--dx", default="0.02,0.01", help="comma list of particle spacings (m)")
    p.add_argument("--liquid", default="water", help="comma list of water, oil, glycerin")
    p.add_argument("--t-end", type=float, default=31.5, help="end time (s, at most 31.5: the record)")
    p.add_argument("--output-dt", type=float, default=0.02)
    p.add_argument("--out", default=None, help="folder for spheric9.json and the roll records")
    p.add_argument("--progress", action="store_true", help="print each run's progress line on stderr")
    p.add_argument("--force", action="store_true", help="run again the runs whose result file in --out is complete "
                   "(default: skip them)")
    p.add_argument("--health", choices=("stop", "count"), default="stop",
                   help="stop at the first health failure (default) or count them (recorded in each run's row)")
    p.add_argument("--tag", default="", help="suffix of the output names (e.g. _wc0.01 for a physics variant)")
    p.add_argument("--side-walls", action=argparse.BooleanOptionalAction, default=True,
                   help="the two walls across the plane (0.062 m apart) drag the liquid (the scene's default since "
                        "2026-12-25: warpsph.cases.tuned_tank.scene.side_wall_rate); each row records the rate, "
                        "side_wall_friction (1/s, 0 with --no-side-walls)")
    p.add_argument("--side-wall-inertia", action="store_true",
                   help="with the side walls, their share of the flow's inertia too (Im kappa_c / omega_1: "
                        "warpsph.cases.tuned_tank.scene.side_wall_inertia_share; recorded as side_wall_inertia)")
    add_checkpoint_arguments(p, every=CHECKPOINT_EVERY, output_dt="--output-dt", runs="DIR/<liquid>_dx<dx><tag>")
    config.add_physics_arguments(p)
    a = p.parse_args(argv)
    physics = config.physics_from_args(a)
    dxs = [float(v) for v in a.dx.split(",") if v.strip()]
    liquids = [v.strip() for v in a.liquid.split(",") if v.strip()]
    # every scene is built (and so checked: record length, viscous step) before the first run
    scenes = {(liq, dx): tuned_tank_spheric_tc9(liq, dx, t_end=a.t_end, side_walls=a.side_walls,
                                                side_wall_inertia=a.side_wall_inertia, **physics)
              for liq in liquids for dx in dxs}
    if a.out:
        os.makedirs(a.out, exist_ok=True)
    t0 = time.perf_counter()
    te, re = empty_tank_roll(a.t_end, output_dt=0.01, device=a.device)
    mech = analysis.compare_roll(te, re, None)
    rows = []
    sys.stderr.write(f"mechanics alone (empty tank) to {a.t_end:g} s: amplitude {math.degrees(mech.amplitude):.2f} deg "
                     f"(measured {math.degrees(mech.amplitude_measured):.2f}), rms error "
                     f"{math.degrees(mech.rms_error):.3f} deg, {time.perf_counter() - t0:.1f} s\n")
    sys.stderr.write(f"{'liquid':9s} {'dx m':>7s} {'fluid':>6s} {'steps':>8s} {'amp deg':>8s} {'meas deg':>8s} "
                     f"{'red':>6s} {'red meas':>8s} {'rms deg':>8s} {'wall s':>8s}\n")
    mechanics = {"t_end": a.t_end, "dt": 1.0e-3, "amplitude_deg": math.degrees(mech.amplitude),
                 "amplitude_measured_deg": math.degrees(mech.amplitude_measured),
                 "amplitude_error": mech.amplitude_error, "rms_error_deg": math.degrees(mech.rms_error),
                 "rms_relative": mech.rms_relative}
    for (liq, dx), scene in scenes.items():
        path = os.path.join(a.out, f"spheric9_{liq}_dx{dx:g}{a.tag}.json") if a.out else None
        done = read_result(path) if path and not a.force else None
        if done is not None and os.path.exists(os.path.join(a.out, f"roll_{liq}_dx{dx:g}{a.tag}.csv")):
            rows.append(done["run"])  # finished by an earlier call of the same command
            sys.stderr.write(f"{liq:9s} {dx:7.4f} done ({path}), skipped\n")
            continue
        start = time.perf_counter()
        options = dict(output_dt=a.output_dt, device=a.device, progress=a.progress, health=a.health)
        if a.checkpoint:
            res = run_resumable(scene, a.t_end, checkpoint=os.path.join(a.checkpoint, f"{liq}_dx{dx:g}{a.tag}"),
                                checkpoint_dt=checkpoint_dt_of(a, a.output_dt, CHECKPOINT_EVERY), **options)
        else:
            res = ws.run(scene, t_end=a.t_end, **options)
        # (a run resumed from its checkpoint: with the stepping of the sessions before this one)
        wall = time.perf_counter() - start + earlier_wall_seconds(res)
        cmp = analysis.compare_roll(res.times, res.series["roll"], liq)
        empty = analysis.roll_amplitude(te, re, t_to=cmp.t_end)
        row = dict(liquid=liq, dx=dx, fluid_particles=int(len(scene.fluid_x)), wall_particles=int(len(scene.wall_x)),
                   steps=int(res.stats.get("steps", 0)), wall_seconds=wall, t_end=cmp.t_end,
                   amplitude_deg=math.degrees(cmp.amplitude), amplitude_measured_deg=math.degrees(cmp.amplitude_measured),
                   amplitude_error=cmp.amplitude_error, rms_error_deg=math.degrees(cmp.rms_error),
                   rms_relative=cmp.rms_relative, empty_amplitude_deg=math.degrees(empty),
                   reduction=analysis.reduction(cmp.amplitude, empty),
                   reduction_measured=analysis.measured_reduction(liq, t_to=cmp.t_end),
                   viscous_dt=scene.params.viscous_dt, acoustic_dt=scene.params.acoustic_dt,
                   health_failures=res.stats.get("health_failures"), health=res.stats.get("health"),
                   particles_lost=res.stats.get("particles_lost"),
                   health_mode=a.health, tag=a.tag, device=res.stats["device"], physics=physics,
                   side_wall_friction=scene.params.side_wall_friction,
                   side_wall_inertia=scene.params.side_wall_inertia)
        rows.append(row)
        sys.stderr.write(f"{liq:9s} {dx:7.4f} {row['fluid_particles']:6d} {row['steps']:8d} {row['amplitude_deg']:8.2f} "
                         f"{row['amplitude_measured_deg']:8.2f} {row['reduction']:6.3f} {row['reduction_measured']:8.3f} "
                         f"{row['rms_error_deg']:8.3f} {wall:8.1f}\n")
        if a.out:
            # the series first: the JSON, written last and whole, marks the run finished
            np.savetxt(os.path.join(a.out, f"roll_{liq}_dx{dx:g}{a.tag}.csv"),
                       np.c_[res.times, res.series["roll"], res.series["tank.moment"]], delimiter=",",
                       header="time_s,roll_rad,fluid_moment_Nm_per_m", comments="", fmt="%.6g")
            write_result(path, {"run": row, "mechanics": mechanics}, provenance=res.provenance)
    doc = {"command": "python benchmarks/spheric9.py " + " ".join(argv if argv is not None else sys.argv[1:]),
           "device": a.device, "host": platform.processor() or platform.machine(),
           "date": datetime.date.today().isoformat(), "warpsph": ws.__version__,
           "mechanics": mechanics, "runs": rows}
    if a.out:
        # the index of every finished run in OUT (other calls' too: a campaign runs one per call)
        found = [read_result(f) for f in sorted(glob.glob(os.path.join(a.out, "spheric9_*_dx*.json")))]
        runs = sorted((d["run"] for d in found if d is not None), key=lambda r: (r["liquid"], -r["dx"]))
        write_result(os.path.join(a.out, "spheric9.json"), {**doc, "runs": runs},
                     provenance=provenance(device=a.device, extra={"index_of": "spheric9_<liquid>_dx<dx>.json"}))
    print(json.dumps(doc, indent=2))


if __name__ == "__main__":
    main()
