"""``warpsph ballast`` and ``warpsph ballast-sweep``: the ship carrying ballast water (paper 3.2)."""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import os
import sys

import numpy as np

from ...parallel import make_executor
from ...runtime.resumable import add_checkpoint_arguments, checkpoint_dt_of
from ...runtime.run import run
from ..commands import (add_common, add_health, command, emit, physics_args, physics_kwargs, positive_float,
                        prepare_outputs, progress_line, run_kwargs, scene_physics, summary, sweep_outputs)
from . import plots, study
from .analysis import hydrostatics, righting_lever
from .scene import ballast_ship
from .ship import FLUMES, ShipSpec, check_cog_height, resolve_walls

PHYSICS_DEFAULTS = scene_physics(ballast_ship)
"""The physics the ship's scene takes where the user gives none (shown in --help: its own keywords'
defaults); c0 is the reference's."""
OUTPUT_DT = 0.02
"""Default interval of the ship's series (s): 50 outputs per second, some 30 per roll period."""
CHECKPOINT_EVERY = 1.0
"""Default simulated seconds between two checkpoints of ``ballast-sweep --checkpoint`` (whole outputs)."""
CAPSIZE_NOTE = ("capsized_at: the first time (s) abs(roll) reaches 90 degrees, null when the hull did not capsize "
                "before --t-end (a longer run may still capsize)")


def check_heights(Hs, spec: ShipSpec | None = None) -> list[float]:
    """The heights of G (m above the keel) every ballast command takes, checked before anything is
    computed by the one check of the scene and the analysis (:func:`warpsph.cases.ballast.ship.check_cog_height`)."""
    spec = spec or ShipSpec.load()
    return [check_cog_height(H, spec, what="--H") for H in Hs]


def _heights(text: str) -> list[float]:
    try:
        return [float(h) for h in text.split(",") if h.strip()]
    except ValueError:
        raise ValueError(f"--Hs {text!r} must be a comma list of heights of G in m (e.g. 0.25,0.5)") from None


def _scene_kwargs(a) -> dict:
    kw = physics_kwargs(a)
    if kw.get("c0") is None:
        kw.pop("c0", None)  # the reference case's c0
    params = {}
    if a.flap_ramp is not None:
        params["flap"] = {"ramp_time": a.flap_ramp}
    if params:
        kw["params"] = params
    if not abs(a.heel_deg) < 90.0:
        raise ValueError(f"--heel-deg {a.heel_deg} must lie strictly between -90 and 90 (degrees)")
    kw["heel"] = math.radians(a.heel_deg)
    kw["flap"] = not a.no_flap
    kw["thicken_walls"] = a.thicken_walls
    kw["flume"] = a.flume
    kw["two_sided_walls"] = not a.one_sided_walls
    return kw


def _ship_args(p):
    g = p.add_argument_group("ship (defaults: assets/ballast_ship.json)")
    g.add_argument("--flap-ramp", type=float, default=None, help="ramp time of the flap in s (reference 1 s; 0: abrupt)")
    g.add_argument("--heel-deg", type=float, default=0.0,
                   help="initial heel of the hull about G in degrees, CCW positive like the roll series (default 0)")
    g.add_argument("--no-flap", action="store_true", help="calm water: the flap stays a fixed wall")
    g.add_argument("--one-sided-walls", action="store_true", help=(
        "build every wall between two waters one-sided, thickened to 4 layers at h = 1.3 dx (the ship of warpsph "
        "before 2026-12-19; default: thin walls two-sided, docs/walls.md)"))
    add_health(g, default="stop", what="of each run (a batch reruns its other ships after a stop)",
               count_note="and go on (the table's health_failures)")
    g.add_argument("--flume", choices=sorted(FLUMES), default="reference", help=(
        "reference: 0.5 m of water, the paper's figure; deep: 1 m of water, every case clear of the floor at any "
        "heel, the hull held until 1 s, the flap from 1.5 s (assets/ballast_flume_deep.json; its study runs "
        "--t-end 20)"))
    g.add_argument("--thicken-walls", action="store_true",
                   help="at a dx too coarse for the hull's walls (above 0.01 m at h = 1.3 dx), run the ship with the "
                        "walls thickened to what dx holds, another ship, reported in the JSON and CSV (default: refuse)")


@command("ballast", "ship carrying ballast water in waves (paper 3.2): roll, heave, sway, capsize time")
def cmd_ballast(argv):
    p = argparse.ArgumentParser(prog="warpsph ballast", description=(
        "One run of the paper's 2D ship in the flap wave tank: case 1 (no ballast), 2 (one big tank) or 3 "
        "(four small tanks), G at --H m above the keel. Prints the largest roll and the capsize time; --csv "
        f"writes the series (roll in rad, heave, sway, hull loads, wave probes). {CAPSIZE_NOTE}."))
    p.add_argument("--case", type=int, choices=[1, 2, 3], required=True)
    p.add_argument("--H", type=float, required=True,
                   help="height of G above the keel in m, below the deck (paper: 0.25 to 0.625)")
    add_common(p, t_end=10.0, dx=0.01, output_dt_help=f"default {OUTPUT_DT}")
    _ship_args(p)
    physics_args(p, defaults=PHYSICS_DEFAULTS)
    a = p.parse_args(argv)
    check_heights([a.H])
    scene = ballast_ship(case=a.case, H=a.H, dx=a.dx, **_scene_kwargs(a))
    kw = run_kwargs(a)
    kw["health"] = a.health
    if kw.get("output_dt") is None:
        kw["output_dt"] = OUTPUT_DT
    res = run(scene, t_end=a.t_end, **kw)
    roll = res.series["roll"]
    summary(res, {"case": a.case, "H": a.H, "heel_deg": a.heel_deg, "flap": not a.no_flap,
                  "hydrostatic_moment0": scene.params.hydrostatic_moment0,
                  "moment0": float(res.series["hull.moment"][0]), "max_abs_roll_deg": float(np.degrees(np.max(np.abs(roll)))),
                  "final_roll_deg": float(np.degrees(roll[-1])), "capsized_at": res.capsized_at,
                  "capsized_at_means": CAPSIZE_NOTE, **scene.params.report()})


@command("ballast-sweep", "the paper's ballast study: table (case x H) and figs. 10 and 11", kind="sweep")
def cmd_ballast_sweep(argv):
    p = argparse.ArgumentParser(prog="warpsph ballast-sweep", description=(
        "Runs cases x H of the ballast ship; writes ballast_table.csv, ballast_fig10.png (roll against time), "
        "ballast_fig11.png (cases 2 and 3 at the largest H) and per-run series and stats under --out. "
        f"Progress: a line per run on stderr. {CAPSIZE_NOTE}."))
    p.add_argument("--cases", default="1,2,3", help="comma-separated cases (default 1,2,3)")
    p.add_argument("--Hs", default="0.25,0.375,0.5,0.625", help="comma-separated heights of G in m")
    p.add_argument("--out", default="ballast_out", help="output directory (default ballast_out)")
    p.add_argument("--jobs", "--workers", type=int, default=1, help=(
        "runs at once, one Dask worker process each, spread over the host's GPUs with --device cuda "
        "(default 1: in this process; needs warpsph[distributed])"))
    p.add_argument("--scheduler", default=None, metavar="ADDRESS", help=(
        "run on the Dask cluster at ADDRESS (tcp://host:8786): one run per worker, its device from the "
        "worker's WARPSPH_DEVICE"))
    p.add_argument("--batch", type=int, default=0, metavar="N", help=(
        "run N ships at once as one batched scene, one set of launches per step (fills a GPU that one ship leaves "
        "idle; each ship's series, health and capsize time its own; not with --jobs, --scheduler or --usd); "
        "default 0: one by one"))
    p.add_argument("--snapshot-dt", type=float, default=2.0, help="fig. 11 snapshot interval in s (default 2)")
    p.add_argument("--time-budget", type=float, default=None, help="start no run after this many seconds")
    p.add_argument("--force", action="store_true", help="run again the runs whose stats and series are complete "
                   "under OUT/runs (default: read them back, so that the same command resumes a sweep)")
    add_common(p, t_end=10.0, dx=0.01, kind="sweep", output_dt_help=f"default {OUTPUT_DT}",
               csv_help="the table, a row per run as it ends (default OUT/ballast_table.csv)", usd_fields="{case}, {H}")
    _ship_args(p)
    add_checkpoint_arguments(p, every=CHECKPOINT_EVERY, output_dt=f"--output-dt, default {OUTPUT_DT} s",
                             runs="DIR/case<C>_H<H>", note="Not with --batch. A resumed run's USD stage and fig. 11 "
                             "snapshots start at the resume time")
    physics_args(p, defaults=PHYSICS_DEFAULTS)
    a = p.parse_args(argv)

    try:
        cases = [int(c) for c in a.cases.split(",")]
    except ValueError:
        raise ValueError(f"--cases {a.cases!r} must be a comma list of 1, 2 and 3") from None
    Hs = check_heights(_heights(a.Hs))
    table = a.csv or os.path.join(a.out, "ballast_table.csv")
    usd = sweep_outputs(a)
    scene_kwargs = _scene_kwargs(a)
    done = []

    def echo(row):
        done.append(row)
        progress_line(len(done), len(cases) * len(Hs), json.dumps(row, default=float), quiet=a.quiet)

    snaps = {(c, max(Hs)): a.snapshot_dt for c in (2, 3) if c in cases}
    if a.scheduler and a.jobs > 1:
        raise ValueError("--jobs and --scheduler exclude each other: the cluster at --scheduler has its own workers")
    if a.batch < 0:
        raise ValueError(f"--batch {a.batch} must be a number of ships run together (0 or 1: one by one)")
    if a.batch > 1 and a.checkpoint:
        raise ValueError(f"--batch {a.batch} excludes --checkpoint: a batched run has no checkpoints; run the ships "
                         "one by one to checkpoint them")
    if a.batch > 1 and (a.scheduler or a.jobs > 1):
        raise ValueError(f"--batch {a.batch} excludes --jobs and --scheduler: a batch runs its ships together in this "
                         "process; give one of them")
    checkpointing = {}
    if a.checkpoint:
        checkpointing = dict(checkpoint=a.checkpoint,
                             checkpoint_dt=checkpoint_dt_of(a, a.output_dt or OUTPUT_DT, CHECKPOINT_EVERY))
    executor = None
    if a.scheduler or a.jobs > 1:
        executor = make_executor(a.scheduler or a.jobs, device=a.device)
    try:
        sweep = study.ballast(cases, Hs, dx=a.dx, device=a.device, t_end=a.t_end, output_dt=a.output_dt or OUTPUT_DT,
                              csv=table, series_dir=os.path.join(a.out, "runs"), scene_kwargs=scene_kwargs,
                              snapshots=snaps, executor=executor, echo=echo, time_budget=a.time_budget, cfl=a.cfl,
                              progress=not a.quiet, batch=a.batch if a.batch > 1 else 0, health=a.health,
                              resume=not a.force, **usd, **checkpointing)
    finally:
        if executor:
            executor.close()
    figures = []
    if sweep.runs:  # (every run failed: the table and the failures below are all there is)
        figures.append(sweep.plot_roll(os.path.join(a.out, "ballast_fig10.png"), title=f"dx = {a.dx} m, {a.device}"))
    # (runs read back from an earlier call keep no snapshots)
    if all(any(r.case == c and r.H == max(Hs) and r.snapshots for r in sweep.runs) for c in (2, 3)):
        figures.append(sweep.plot_snapshots(os.path.join(a.out, "ballast_fig11.png"),
                                            runs=((2, max(Hs)), (3, max(Hs)))))
    # the table for the reader on stderr, the result as JSON on stdout
    print(study.format_table(sweep.table()), file=sys.stderr)
    if sweep.skipped:
        print(f"skipped (time budget): {sweep.skipped}", file=sys.stderr)
    for f in sweep.failures:
        print(f"FAILED case {f.task['case']}, H = {f.task['H']:g} after {f.attempts} attempt(s): {f.error}",
              file=sys.stderr)
    emit({"runs": sweep.table(), "csv": table, "figures": figures, "capsized_at_means": CAPSIZE_NOTE,
          "skipped": sweep.skipped, "failed": [(f.task["case"], f.task["H"]) for f in sweep.failures]})
    if sweep.failures:
        raise SystemExit(1)


@command("ballast-hydrostatics", "the ballast ship's stability: GM with and without free surfaces, GZ curves",
         kind="table")
def cmd_ballast_hydrostatics(argv):
    p = argparse.ArgumentParser(prog="warpsph ballast-hydrostatics", description=(
        "Small-angle stability (draft, KG, free-surface correction, GM) of every case and H of the reference "
        "ship, the angles where GZ changes sign, and with --plot the static GZ curves. No simulation: the "
        "hydrostatics are computed on the host (a row per case and H on stderr as it is done)."))
    p.add_argument("--Hs", default="0.25,0.375,0.5,0.625", help="comma-separated heights of G in m, below the deck")
    p.add_argument("--plot", default=None, metavar="PNG", help="write the GZ curves")
    p.add_argument("--dx", type=positive_float, default=None,
                   help="the geometry as a run at this dx builds it (walls wet on both sides thickened, h = 1.3 dx; "
                        "default: the geometry as drawn)")
    p.add_argument("--heel-step", type=positive_float, default=0.5,
                   help="step of the heel angles of the GZ curves in degrees, 0 to 90 (default 0.5)")
    p.add_argument("--csv", default=None, help="write the table (one row per H and case) to this CSV file")
    p.add_argument("--device", default="cpu",
                   help="taken for a command line like the others': this command runs no simulation and computes "
                        "on the host whatever the device")
    p.add_argument("--quiet", action="store_true", help="no rows on stderr")
    a = p.parse_args(argv)
    prepare_outputs(a)
    prm, changed = ShipSpec.load(), {}
    if a.dx:
        prm, changed, sided = resolve_walls(prm, a.dx, 1.3 * a.dx)
        if not a.quiet:
            print(f"dx = {a.dx} m: walls changed {changed}, two-sided {[k for k, v in sided.items() if v]}",
                  file=sys.stderr)
    Hs = check_heights(_heights(a.Hs), prm)
    ang = np.radians(np.arange(0.0, 90.0 + 1e-9, a.heel_step))
    if not a.quiet:
        # the table for the reader on stderr, row by row as it is done; the same numbers as JSON on stdout
        print("| H (m) | case | draft (m) | KG (m) | FSC (m) | GM frozen (m) | GM free (m) | GZ > 0 for heel (deg) | "
              "max GZ (cm) at (deg) |\n|---|---|---|---|---|---|---|---|---|", file=sys.stderr, flush=True)
    rows = []
    for H in Hs:
        for c in (1, 2, 3):
            h = hydrostatics(c, H, params=prm)
            gz = righting_lever(c, H, ang, params=prm)
            pos = ang[1:][gz[1:] > 0]
            span = "none" if len(pos) == 0 else f"{math.degrees(pos.min()):.1f} to {math.degrees(pos.max()):.1f}"
            k = int(np.argmax(gz))
            if not a.quiet:
                print(f"| {H:g} | {c} | {h.draft:.3f} | {h.KG:.3f} | {h.FSC:.3f} | {h.GM_solid:.3f} | {h.GM:.3f} | "
                      f"{span} | {100 * gz[k]:.1f} at {math.degrees(ang[k]):.0f} |", file=sys.stderr, flush=True)
            rows.append(dict(dataclasses.asdict(h), gz_positive_deg=None if len(pos) == 0 else
                             [math.degrees(pos.min()), math.degrees(pos.max())],
                             max_gz=float(gz[k]), max_gz_heel_deg=math.degrees(ang[k])))
    doc = {"dx": a.dx, "walls_changed": changed, "heel_step_deg": a.heel_step, "rows": rows}
    if a.csv:
        _write_rows(a.csv, rows)
        doc["csv"] = a.csv
    if a.plot:
        doc["plot"] = plots.plot_righting_levers(a.plot, Hs=Hs, params=prm)
    emit(doc)


def _write_rows(path: str, rows: list[dict]):
    """The hydrostatics table as CSV (the GZ > 0 span as two columns, degrees)."""
    flat = []
    for r in rows:
        r = dict(r)
        span = r.pop("gz_positive_deg")
        r["gz_positive_from_deg"], r["gz_positive_to_deg"] = span if span else (None, None)
        flat.append(r)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(flat[0]))
        w.writeheader()
        w.writerows(flat)
