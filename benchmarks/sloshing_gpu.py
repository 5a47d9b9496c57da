"""Sloshing tank (paper section 3.1) on one device, unattended, within a wall-time budget.

    python benchmarks/sloshing_gpu.py --device cuda:0 --out OUT

(a) timing: omega = 4 rad/s, dx = 0.002 m (the paper's 4,800 fluid particles), 5 periods, alone;
(c) convergence: dx in --conv-dx x omega in --conv-omega, 5 periods each, one at a time; the cells
    at the sweep's dx come from the sweep ((a) is reused for its own cell);
(b) sweep: omega over --omega at --dx, 5 periods each, the convergence frequencies first, then the
    rest coarse grid first, until the budget (--budget-s, total for the script) runs out.
Writes OUT/timing.json, OUT/convergence.csv, OUT/sweep.csv, OUT/series/*.csv, OUT/*.png and prints
the tables. Each sweep run writes OUT/runs/sweep_omega<W>_dx<DX>.json as it ends (its row and the
``provenance`` block of :mod:`warpsph.runtime.provenance`); OUT/sweep.csv is the table of every such
file, and a frequency whose file is complete is not run again (``--force`` reruns it), so the same
command resumes a sweep. Try it on the CPU at a tiny size:

    python benchmarks/sloshing_gpu.py --device cpu --dx 0.01 --conv-dx 0.01,0.0075 --conv-omega 8 \\
        --omega 8:10:1 --periods 2 --out /tmp/slosh_bench

--tiled on|off: the neighbour passes tiled or a thread per particle (default auto: the solver's
choice), e.g. off where benchmarks/check_tiled.py finds that the tiled passes disagree.
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from warpsph import sweeps
from warpsph.config import add_physics_arguments, physics_from_args
from warpsph.cases.sloshing.study import COLUMNS
from warpsph.runtime.provenance import provenance, read_result, write_result


def write_sweep_table(runs_dir, path):
    """The sweep's table (sweep.csv) from every complete result file in ``runs_dir``, by omega: the
    runs of earlier calls too, so that a resumed sweep's table holds all of them. Written whole to a
    temporary name and renamed (two calls may end at once)."""
    import csv
    import glob

    found = [read_result(f) for f in glob.glob(os.path.join(runs_dir, "sweep_omega*.json"))]
    rows = sorted((d for d in found if d is not None), key=lambda d: (d["dx"], d["omega"]))
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=COLUMNS + ["total_seconds"], extrasaction="ignore")
        wr.writeheader()
        for row in rows:
            wr.writerow({k: ("" if v is None else v) for k, v in row.items()})
    os.replace(tmp, path)
    # the table and the series beside it are companions of the run files, which carry the provenance
    companion = os.path.join(os.path.dirname(path), "provenance.json")
    if not os.path.exists(companion):
        import json
        with open(companion, "w") as f:
            json.dump(dict(recorded=True, companion_of=[os.path.relpath(os.path.join(runs_dir, "sweep_omega<omega>_dx<dx>.json"),
                                                                        os.path.dirname(path))],
                           note="sweep.csv and series/ are the rows and series of the runs whose JSON files carry "
                                "their provenance (one per frequency, written by benchmarks/sloshing_gpu.py)"), f, indent=1)


def _print_row(prefix, r):
    print(f"{prefix} omega {r['omega']:6.3f}  dx {r['dx']:.4f}  nf {int(r['fluid_particles']):6d}  "
          f"steps {int(r['steps']):8d}  wall {r['wall_seconds']:8.2f} s  "
          f"A1 {r.get('amplitude_1', math.nan):8.4f} N m  alpha1 {math.degrees(r.get('phase_lag_1', math.nan)):7.1f} deg  "
          f"A2 {r.get('amplitude_2', math.nan):8.4f}  B {r.get('second_amplitude', math.nan):8.4f}  "
          f"varpi {r.get('second_omega', math.nan):6.2f}  {r['device']} {r.get('error', '')}", flush=True)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cuda:0")
    p.add_argument("--out", required=True)
    p.add_argument("--dx", type=float, default=0.002, help="spacing of the timing run and the sweep (m)")
    p.add_argument("--timing-omega", type=float, default=4.0)
    p.add_argument("--omega", default="1:10:0.25", help="sweep frequencies (rad/s)")
    p.add_argument("--conv-dx", default="0.004,0.003,0.002")
    p.add_argument("--conv-omega", default="2,4,8")
    p.add_argument("--periods", type=float, default=5.0)
    p.add_argument("--workers", type=int, default=1,
                   help="sweep runs at a time, one process each (1: clean per-run wall times)")
    p.add_argument("--batch", type=int, default=0,
                   help="sweep frequencies batched this many to a launch (warpsph.runtime.batch; 0: one run at a time)")
    p.add_argument("--budget-s", type=float, default=290.0, help="wall-time budget of the whole script (s)")
    p.add_argument("--skip", default="", help="comma list of stages to leave out: timing,convergence,sweep")
    p.add_argument("--progress", action="store_true", help="print each run's progress line on stderr")
    p.add_argument("--force", action="store_true", help="run again the sweep frequencies whose result file "
                   "(OUT/runs/) is complete (default: skip them, so that the same command resumes)")
    p.add_argument("--no-figures", action="store_true", help="draw no sweep figures (a call per frequency)")
    p.add_argument("--tiled", choices=["auto", "on", "off"], default="auto",
                   help="neighbour passes: the solver's choice (default), tiled, or a thread per particle")
    add_physics_arguments(p)  # the package's physics flags (--fluid-wall-repulsion, --delta...): the tank's defaults unless given
    a = p.parse_args(argv)
    tuning = None if a.tiled == "auto" else {"tiled": a.tiled == "on"}
    scene_kwargs = physics_from_args(a)
    os.makedirs(a.out, exist_ok=True)
    series_dir = os.path.join(a.out, "series")
    os.makedirs(series_dir, exist_ok=True)
    skip = {s.strip() for s in a.skip.split(",") if s.strip()}
    runs_dir = os.path.join(a.out, "runs")

    def run_path(omega):
        """The result file of the sweep's run at ``omega``: its row and provenance."""
        return os.path.join(runs_dir, f"sweep_omega{omega:g}_dx{a.dx:g}.json")
    t0 = time.perf_counter()
    runs = {}

    def one(omega, dx, tag):
        path = os.path.join(series_dir, f"{tag}_omega{omega:g}_dx{dx:g}.csv")
        r = sweeps.run_sloshing(omega, dx, a.device, periods=a.periods, series_csv=path, tuning=tuning,
                                scene_kwargs=scene_kwargs)
        runs[(omega, dx)] = r
        return r

    # (a) the timing run; it also compiles every kernel before any worker process starts
    if "timing" not in skip:
        r = one(a.timing_omega, a.dx, "timing")
        _print_row("timing", r.row)
        write_result(os.path.join(a.out, "timing.json"), r.row, provenance=r.provenance)
        sweeps.plot_moment_fit(r.times, r.moment, [r.fit1, r.fit2], os.path.join(a.out, "timing_fit.png"),
                               title=f"omega = {a.timing_omega:g} rad/s, dx = {a.dx:g} m, {r.row['device']}")

    conv_dx = [float(v) for v in a.conv_dx.split(",")]
    conv_w = [float(v) for v in a.conv_omega.split(",")]
    # (c) convergence at the spacings other than the sweep's, one run at a time
    if "convergence" not in skip:
        for w in conv_w:
            for dx in conv_dx:
                if dx == a.dx and "sweep" not in skip:
                    continue  # the sweep runs these first
                if (w, dx) in runs:
                    continue
                if time.perf_counter() - t0 > a.budget_s:
                    print(f"convergence omega {w:g} dx {dx:g}: skipped, budget spent", flush=True)
                    continue
                _print_row("conv  ", one(w, dx, "conv").row)

    # (b) the sweep at --dx with what is left of the budget: the convergence frequencies first,
    # then the rest coarse grid first, so that a sweep cut short still spans the range
    if "sweep" not in skip:
        left = a.budget_s - (time.perf_counter() - t0)
        sw = None
        if left <= 0:
            print("sweep: skipped, budget spent", flush=True)
        else:
            grid = sweeps.parse_omegas(a.omega)
            first = [w for w in grid if any(abs(w - c) < 1e-9 for c in conv_w) and (w, a.dx) not in runs]
            rest = [w for w in grid[sweeps.coverage_order(grid)] if w not in first]
            # the frequencies whose result file is complete were run by an earlier call: skip them
            done = [w for w in first + rest if not a.force and read_result(run_path(w)) is not None]
            first = [w for w in first if w not in done]
            rest = [w for w in rest if w not in done]
            for w in done:
                print(f"sweep  omega {w:6.3f}  dx {a.dx:.4f}  done ({run_path(w)}), skipped", flush=True)
            executor = None
            if a.workers > 1:
                executor = ProcessPoolExecutor(max_workers=a.workers, mp_context=multiprocessing.get_context("spawn"))
            ts = time.perf_counter()

            def finished(record):
                # a batch's members carry no provenance of their own: the call's then
                origin = record.provenance or provenance(device=a.device, extra={"batch": a.batch})
                write_result(run_path(record.row["omega"]), record.row, provenance=origin)
                write_sweep_table(runs_dir, os.path.join(a.out, "sweep.csv"))

            try:
                if first + rest:
                    sw = sweeps.sloshing(np.array(first + rest), a.dx, a.device, periods=a.periods, csv=None,
                                         series_dir=os.path.join(series_dir, "sweep"), executor=executor,
                                         time_budget=left, batch=a.batch or False,
                                         echo=lambda row: _print_row("sweep ", row), on_run=finished,
                                         tuning=tuning, scene_kwargs=scene_kwargs, progress=a.progress)
            finally:
                if executor:
                    executor.shutdown(wait=True, cancel_futures=True)
            write_sweep_table(runs_dir, os.path.join(a.out, "sweep.csv"))
        if sw is not None:
            sweep_wall = time.perf_counter() - ts
            for r in sw.runs:
                runs.setdefault((r.row["omega"], a.dx), r)
            figs = sw.plot(a.out, prefix="sweep", fit_omegas=[1.0, 8.0]) if sw.runs and not a.no_figures else []
            print(json.dumps({"physics": scene_kwargs,
                              "sweep_runs": len(sw.runs), "sweep_skipped": sw.skipped, "sweep_wall_seconds": sweep_wall,
                              "workers": a.workers, "batch": a.batch, "natural_omega": sw.natural_omega, "figures": figs}), flush=True)

    # the convergence table, from the runs above (none when the stage was skipped: a sweep run alone
    # must not overwrite an earlier table with its own cells)
    rows = [runs[(w, dx)].row for w in conv_w for dx in conv_dx if (w, dx) in runs] if "convergence" not in skip else []
    if rows:
        import csv

        with open(os.path.join(a.out, "convergence.csv"), "w", newline="") as f:
            wr = csv.DictWriter(f, fieldnames=COLUMNS + ["total_seconds"], extrasaction="ignore")
            wr.writeheader()
            for row in rows:
                wr.writerow(row)
        plot_convergence(rows, os.path.join(a.out, "convergence.png"))
        print("convergence table (wall times: one run at a time when workers = 1)")
        for row in rows:
            _print_row("conv  ", row)
    print(f"total {time.perf_counter() - t0:.1f} s", flush=True)
    return 0


def plot_convergence(rows: list[dict], path):
    """A1 (N m) and alpha1 (deg) against dx (m), one line per omega, from sweep rows (``run.row``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 2, figsize=(8, 3.2), dpi=110)
    for k, w in enumerate(sorted({r["omega"] for r in rows})):
        rs = sorted((r for r in rows if r["omega"] == w), key=lambda r: r["dx"])
        dx = [r["dx"] for r in rs]
        axs[0].plot(dx, [r.get("amplitude_1", math.nan) for r in rs], f"C{k}o-", label=f"omega = {w:g}")
        axs[1].plot(dx, [math.degrees(r.get("phase_lag_1", math.nan)) for r in rs], f"C{k}o-", label=f"omega = {w:g}")
    axs[0].set_ylabel("A1 (N m)")
    axs[1].set_ylabel("alpha1 (deg)")
    for ax in axs:
        ax.set_xlabel("dx (m)")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
