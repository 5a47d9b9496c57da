"""SPHERIC 10, sloshing impact: sensor 1's pressure in the rolled tank against the measured record.

    python benchmarks/spheric10.py --device cpu --dx 0.015,0.01 --out docs/results/spheric10_cpu_2026-12-16
    python benchmarks/spheric10.py --device cuda:0 --dx 0.004,0.002,0.001 --out docs/results/spheric10_gpu_DATE

Per resolution (:func:`warpsph.cases.impact.scene.sloshing_spheric_tc10`, rolled by the measured record):
the time and peak of each of the four impacts (the raw peak, sampled every ``--output-dt``, and the
peak after the ringing filter of ``--smooth`` seconds), the wet plateau after each impact and the rms
difference between impacts (:func:`warpsph.cases.impact.analysis.compare`). Prints a table; writes
``spheric10_dxDX.json`` per resolution as it ends (the rows, run time, device, command, and the
``provenance`` block of :mod:`warpsph.runtime.provenance`), its series ``spheric10_dxDX_series.npz``
and ``spheric10_series.npz`` (t and p1 of every resolution, float32, every 2 ms, for the figure;
``--plot`` draws it beside the measured record into ``spheric10_overlay.png``). A resolution whose
JSON in ``--out`` is complete is not run again (``--force`` reruns it): the same command resumes. ``--record-sign -1`` runs the README's reading of the roll's sign.
The records: the package's own (``assets/data``), or ``$WARPSPH_DATA``.
"""

from __future__ import annotations

import argparse
import datetime
import glob
import json
import os
import sys

import numpy as np

from warpsph.cases.impact.analysis import compare, ringing_filter
from warpsph.cases.impact.scene import (IMPACTS, MAX_DENSITY_ERROR, RECORD_SIGN, measured_pressure,
                                        sloshing_spheric_tc10)
from warpsph.runtime.provenance import read_result, write_result
from warpsph.runtime.run import run


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dx", default="0.01", help="comma list of particle spacings in m (default 0.01)")
    p.add_argument("--device", default="cpu")
    p.add_argument("--t-end", type=float, default=8.0, help="end time in s (default 8: the four impacts and the "
                   "last plateau; the record ends at 8.35 s)")
    p.add_argument("--output-dt", type=float, default=0.001, help="sensor sampling interval in s (default 0.001)")
    p.add_argument("--smooth", type=float, default=None, help="ringing filter window in s (default 4 fill / c0, "
                   "the acoustic period of the water layer)")
    p.add_argument("--record-sign", type=float, default=RECORD_SIGN, help="counter-clockwise angle per unit of the "
                   "record's (default +1, warpsph.cases.impact.scene.RECORD_SIGN; -1: the README's reading)")
    p.add_argument("--out", default=None, help="folder for the JSON files, the .npz and the figure")
    p.add_argument("--side-walls", action="store_true", help="the water feels the tank's front and back walls "
                   "(0.062 m apart) as a drag towards the tank's motion (default: the 2D section alone)")
    p.add_argument("--reorder-every", type=int, default=None, help="sort the fluid by grid cell every this many "
                   "steps (default: the device's; another cadence changes only the order of the sums: a probe of "
                   "a run's own spread)")
    p.add_argument("--tag", default="", help="suffix of the output names (e.g. _sign-1)")
    p.add_argument("--progress", action="store_true", help="print each run's progress line on stderr")
    p.add_argument("--force", action="store_true", help="run every dx again, even those whose result file in --out "
                   "is complete (default: skip them, so that the same command run again resumes)")
    p.add_argument("--plot", action="store_true", help="draw the overlay figure (needs --out)")
    p.add_argument("--reanalyse", default=None, metavar="NPZ", help="run nothing: the table of this script's series "
                   "file (p1 every 2 ms) with the ringing filter of --smooth (required)")
    p.add_argument("--plot-only", default=None, metavar="NPZ,...", help="run nothing: draw the overlay of these "
                   "series files (this script's .npz) into --out")
    p.add_argument("--health", choices=("stop", "count"), default="stop",
                   help="stop at the first health failure (default) or count them (recorded in each dx's file)")
    for key, typ in (("kernel", str), ("h-factor", float), ("alpha", float), ("delta", float), ("c0", float)):
        p.add_argument(f"--{key}", type=typ, default=None, help="physics option (default: the package's)")
    a = p.parse_args(argv)
    physics = {k: getattr(a, k.replace("-", "_")) for k in ("kernel", "h_factor", "alpha", "delta", "c0")
               if getattr(a, k.replace("-", "_")) is not None}
    dxs = [float(v) for v in a.dx.split(",") if v.strip()]
    if a.out:
        os.makedirs(a.out, exist_ok=True)
    measured = measured_pressure()
    if a.reanalyse:
        if a.smooth is None:
            raise SystemExit("--reanalyse needs --smooth (s)")
        saved = np.load(a.reanalyse)
        for key in sorted(k for k in saved if k.startswith("t_dx")):
            t, p1 = saved[key].astype(float), saved["p1_" + key[2:]].astype(float)
            t_end = float(t[-1])
            cmp = compare(t, p1, measured, smooth=a.smooth, t_end=t_end)
            print_table([dict(dx=float(key[4:]), wall_s=float("nan"), comparison=cmp)])
        return
    if a.plot_only:
        series = {}
        for path in a.plot_only.split(","):
            series.update(dict(np.load(path)))
        found = sorted({float(k[len("t_dx"):]) for k in series if k.startswith("t_dx")}, reverse=True)
        plot(series, measured, found, os.path.join(a.out or ".", f"spheric10_overlay{a.tag}.png"))
        return
    series, table = {}, []
    for dx in dxs:
        key = f"dx{dx:g}"
        path = os.path.join(a.out, f"spheric10_{key}{a.tag}.json") if a.out else None
        series_path = os.path.join(a.out, f"spheric10_{key}{a.tag}_series.npz") if a.out else None
        done = read_result(path) if path and not a.force else None
        if done is not None and os.path.exists(series_path):
            # finished by an earlier call of the same command: keep it, run nothing
            table.append(done)
            series.update(dict(np.load(series_path)))
            print(f"dx {dx:g} m: done ({path}), skipped", file=sys.stderr)
            continue
        scene = sloshing_spheric_tc10(dx, t_end=a.t_end, record_sign=a.record_sign, side_walls=a.side_walls,
                                      **physics)
        smooth = 4.0 * scene.params.fill / scene.c0 if a.smooth is None else a.smooth
        res = run(scene, t_end=a.t_end, output_dt=a.output_dt, device=a.device, progress=a.progress,
                  max_density_error=MAX_DENSITY_ERROR, health=a.health,
                  **({} if a.reorder_every is None else {"reorder_every": a.reorder_every}))
        t, p1 = res.times, res.series["p1"]
        cmp = compare(t, p1, measured, smooth=smooth, t_end=a.t_end) if a.t_end >= IMPACTS[0][0] + 0.4 else None
        command = [os.path.basename(sys.executable), "benchmarks/spheric10.py"] + list(argv or sys.argv[1:])
        doc = dict(command=" ".join(command),
                   date=datetime.date.today().isoformat(), device=res.stats["device"], dx=dx, h=scene.h, c0=scene.c0,
                   fluid=scene.n_fluid, walls=len(scene.wall_x), steps=res.stats["steps"],
                   wall_s=res.stats["wall_seconds"], t_end=a.t_end, output_dt=a.output_dt, smooth=smooth,
                   record_sign=a.record_sign, reorder_every=a.reorder_every, side_wall_friction=scene.params.side_wall_friction, physics=physics, health=res.stats.get("health"), health_mode=a.health,
                   comparison=cmp)
        table.append(doc)
        g, pf = ringing_filter(t, p1, smooth)
        run_series = {f"t_{key}": t[::2].astype(np.float32), f"p1_{key}": p1[::2].astype(np.float32),
                      f"p1_filtered_{key}": np.interp(t[::2], g, pf).astype(np.float32)}
        series.update(run_series)
        if a.out:
            # the series first: the JSON, written last and whole, marks the run finished
            np.savez_compressed(series_path, **run_series)
            write_result(path, doc, provenance=res.provenance)
        print(f"dx {dx:g} m: {scene.n_fluid} fluid particles, {res.stats['steps']} steps, "
              f"{res.stats['wall_seconds']:.0f} s on {res.stats['device']}, c0 {scene.c0:.1f} m/s, "
              f"filter {1e3 * smooth:.1f} ms", file=sys.stderr)
    print_table(table)
    if a.out:
        # every finished resolution in OUT (other calls' too: a campaign runs one per call)
        for f in glob.glob(os.path.join(a.out, f"spheric10_dx*{a.tag}_series.npz")):
            if read_result(f[:-len("_series.npz")] + ".json") is not None:
                series.update({k: v for k, v in np.load(f).items() if k not in series})
        np.savez_compressed(os.path.join(a.out, f"spheric10_series{a.tag}.npz"), **series)
        if a.plot:
            plot(series, measured, dxs, os.path.join(a.out, f"spheric10_overlay{a.tag}.png"))


def print_table(table):
    print("dx (m)  run (s)  impact  t_meas  t_sim   dt (s)  peak_meas  peak_sim_raw  peak_sim_filt  in 1 sd  "
          "plateau_meas  plateau_sim")
    for doc in table:
        for r in (doc["comparison"] or {}).get("impacts", []):
            print(f"{doc['dx']:<7g} {doc['wall_s']:7.0f}  {r['impact']:6d}  {r['t_measured']:6.3f}  {r['t_sim']:6.3f} "
                  f"{r['dt']:+7.3f}  {r['peak_measured']:9.0f}  {r['peak_sim_raw']:12.0f}  {r['peak_sim']:13.0f}  "
                  f"{str(r['within_spread']):7s}  {r['plateau_measured']:12.0f}  {r['plateau_sim']:11.0f}")
        if doc["comparison"]:
            b = doc["comparison"]["between"]
            print(f"{doc['dx']:<7g} between impacts: rms difference {b['between_rms']:.0f} Pa (measured rms "
                  f"{b['between_measured_rms']:.0f} Pa, mean difference {b['between_bias']:+.0f} Pa)")


def plot(series, measured, dxs, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tm, pm = measured
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), dpi=90, sharey=False)
    for ax, (lo, hi) in zip(axes, ((0.0, 8.35), (2.2, 3.0))):
        m = (tm >= lo) & (tm <= hi)
        ax.plot(tm[m], pm[m] / 1e3, color="k", lw=0.8, label="measured (sensor 1)")
        for dx in dxs:
            t = series[f"t_dx{dx:g}"]
            s = (t >= lo) & (t <= hi)
            ax.plot(t[s], series[f"p1_filtered_dx{dx:g}"][s] / 1e3, lw=0.9, label=f"SPH dx {1e3 * dx:g} mm (filtered)")
        ax.set_xlim(lo, hi)
        ax.set_ylabel("p (kPa)")
    axes[0].legend(fontsize=7, loc="upper left")
    axes[1].set_xlabel("t (s)")
    axes[0].set_title("SPHERIC 10, sensor 1 (left wall, still-water level), 2D WCSPH without air", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)


if __name__ == "__main__":
    main()
