"""Floating boxes in waves (issue 14 item 3): the simulated motions against the measured records.

    python benchmarks/boxes_in_waves.py --experiment ren --dx 0.04,0.03 --device cpu --out ren.json
    python benchmarks/boxes_in_waves.py --experiment hadzic --dx 0.025,0.02 --device cpu --out hadzic.json
    python benchmarks/boxes_in_waves.py --experiment ren --dx 0.01,0.005 --device cuda:0 --out ren_gpu.json

``ren`` (:func:`warpsph.cases.waves.boxes.ren2015_box_flume`): the box's surge, heave and roll over
the record's 1.91..8.98 s: first-harmonic amplitude and phase (T = 1.2 s), the surge's drift, the rms
error; ``hadzic`` (:func:`~warpsph.cases.waves.boxes.hadzic_box_flume`): heave, sway and roll over
6.3..8.1 s and the gauges N1, N2: rms and peak-to-peak ratios, the best lag, the rms error (all in
:func:`warpsph.cases.waves.boxes.compare`, which states the conventions assumed). The scheme is the
scenes' default (Wendland C2, h = 2 dx, alpha = 0) unless a physics flag changes it.

Prints a table and writes, as each run ends, ``<out>_dx<dx>.json`` (its rows, wall time, steps, device
and the ``provenance`` block of :mod:`warpsph.runtime.provenance`) beside ``<out>_dx<dx>.npz`` (the
simulated motions: t, sway, heave, roll, the gauges), then ``--out`` itself: the rows of every
finished dx of that name. A dx whose JSON is complete is not run again (``--force`` reruns it): the
same command resumes; with ``--checkpoint DIR`` a run cut short resumes too: each run saves its whole
state into ``DIR/<out name>_dx<dx>`` every ``--checkpoint-dt`` (default 1 s of simulated time), and
the same command run again after being killed continues it from its latest checkpoint
(:func:`warpsph.runtime.resumable.run_resumable`; its files are the uninterrupted run's but for the
wall times and the provenance). ``--plot FIG.png --series A.npz,B.npz`` runs nothing: it draws those
series over the measured records (roll counter-clockwise positive, the record times ``--roll-sign``).

    python benchmarks/boxes_in_waves.py --experiment ren --plot ren.png --series ren_dx0.04.npz,ren_dx0.03.npz
"""

from __future__ import annotations

import argparse
import glob
import math
import os
import time

import numpy as np

from warpsph.cases.waves.boxes import ROLL_SIGN, compare, hadzic_box_flume, ren2015_box_flume
from warpsph.config import add_physics_arguments, physics_from_args
from warpsph.runtime.provenance import provenance, read_result, write_result
from warpsph.runtime.resumable import add_checkpoint_arguments, checkpoint_dt_of, earlier_wall_seconds, run_resumable
from warpsph.runtime.run import run

SETUPS = {"ren": dict(scene=ren2015_box_flume, t_end=9.0, output_dt=0.02),
          "hadzic": dict(scene=hadzic_box_flume, t_end=8.2, output_dt=0.01)}
CHECKPOINT_EVERY = 1.0
"""Default simulated seconds between two checkpoints with --checkpoint (rounded to whole outputs)."""


def _floats(text):
    return [float(v) for v in text.split(",") if v.strip()]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--experiment", choices=sorted(SETUPS), default="ren")
    p.add_argument("--dx", type=_floats, default=[0.04], help="particle spacings in m, a comma list")
    p.add_argument("--device", default="cpu")
    p.add_argument("--t-end", type=float, default=None, help="end time in s (default: the record's end)")
    p.add_argument("--roll-sign", type=float, default=None,
                   help="factor turning the record's roll counter-clockwise positive (default ROLL_SIGN)")
    p.add_argument("--time-shift", type=float, default=0.0, help="record time = run time + this (s, default 0)")
    p.add_argument("--health", choices=("stop", "count"), default="stop",
                   help="stop at the first health failure (default) or count them (result.stats['health'])")
    p.add_argument("--out", default=None, help="JSON file of the rows (and .npz series beside it)")
    p.add_argument("--progress", action="store_true", help="print each run's progress line on stderr")
    p.add_argument("--force", action="store_true", help="run again a dx whose result file beside --out is complete "
                   "(default: skip it)")
    add_checkpoint_arguments(p, every=CHECKPOINT_EVERY, output_dt="0.02 s for ren, 0.01 s for hadzic",
                             runs="DIR/<--out's name>_dx<dx>")
    add_physics_arguments(p)  # the package's physics flags (--kernel, --fluid-wall-repulsion...): the scene's unless given
    p.add_argument("--plot", default=None, help="draw --series over the records into this PNG (no run)")
    p.add_argument("--series", default=None, help="comma list of .npz files this tool wrote, for --plot")
    a = p.parse_args(argv)
    if a.plot:
        if not a.series:
            p.error("--plot needs --series A.npz[,B.npz...]")
        plot(a.experiment, a.series.split(","), a.plot, roll_sign=a.roll_sign, time_shift=a.time_shift)
        return
    if a.out and not a.out.endswith(".json"):
        p.error(f"--out {a.out}: give a .json file name")
    physics = physics_from_args(a)
    setup = SETUPS[a.experiment]
    roll_sign = ROLL_SIGN[a.experiment] if a.roll_sign is None else a.roll_sign
    t_end = setup["t_end"] if a.t_end is None else a.t_end
    scenes = [(dx, setup["scene"](dx, **physics)) for dx in a.dx]  # every scene checked before the first run
    runs = []
    stem = a.out[:-len(".json")] if a.out else None
    for dx, scene in scenes:
        path = f"{stem}_dx{dx:g}.json" if a.out else None
        done = read_result(path) if path and not a.force else None
        if done is not None and os.path.exists(f"{stem}_dx{dx:g}.npz"):
            runs.append(done["run"])  # finished by an earlier call of the same command
            print(f"{a.experiment}: dx {dx} m done ({path}), skipped", flush=True)
            continue
        t_start = time.time()
        options = dict(output_dt=setup["output_dt"], device=a.device, progress=a.progress, health=a.health)
        if a.checkpoint:
            name = f"{os.path.basename(stem) if stem else a.experiment}_dx{dx:g}"
            res = run_resumable(scene, t_end, checkpoint=os.path.join(a.checkpoint, name),
                                checkpoint_dt=checkpoint_dt_of(a, setup["output_dt"], CHECKPOINT_EVERY), **options)
        else:
            res = run(scene, t_end=t_end, **options)
        rows = compare(res.times, res.series, scene.params, roll_sign=a.roll_sign, time_shift=a.time_shift)
        runs.append(dict(dx=dx, fluid=scene.n_fluid, walls=scene.n_wall, h=scene.h, c0=scene.c0,
                         steps=res.stats["steps"], wall_s=res.stats["wall_seconds"], device=res.stats["device"],
                         total_s=time.time() - t_start + earlier_wall_seconds(res), capsized_at=res.capsized_at,
                         health=res.stats.get("health"),
                         rows=rows))
        print(f"{a.experiment}: dx {dx} m, {scene.n_fluid} fluid particles, {res.stats['steps']} steps, "
              f"{res.stats['wall_seconds']:.0f} s on {res.stats['device']}; health {res.stats.get('health')}",
              flush=True)
        print("motion  rms ratio  p-p ratio  amp ratio  phase (deg)  lag (s)  corr   error   mean sim / meas"
              "    drift sim / meas (m)")
        for r in rows:
            print(f"{r['motion']:6s} {r['rms_ratio']:10.3f} {r['range_ratio']:10.3f} "
                  f"{r.get('amplitude_ratio', float('nan')):10.3f} {r.get('phase_deg', float('nan')):+11.1f} "
                  f"{r['lag']:+8.3f} {r['correlation']:+6.2f} {r['error']:7.3f}   "
                  f"{r['mean_sim']:+.4f} / {r['mean_measured']:+.4f}   "
                  f"{r.get('drift_sim', float('nan')):+.3f} / {r.get('drift_measured', float('nan')):+.3f}", flush=True)
        if a.out:
            data = dict(t=res.times, **{k: res.series[k] for k in ("sway", "heave", "roll")})
            for name, x in scene.params.gauges.items():
                data[name] = res.series[f"eta_{x:g}"] - scene.params.depth
            # the series first: the run's JSON, written last and whole, marks it finished
            os.makedirs(os.path.dirname(os.path.abspath(stem)), exist_ok=True)
            np.savez_compressed(f"{stem}_dx{dx:g}.npz", **{k: np.asarray(v, np.float32) for k, v in data.items()})
            write_result(path, dict(experiment=a.experiment, physics=physics or "the scene's default", t_end=t_end,
                                    roll_sign=roll_sign, time_shift=a.time_shift, run=runs[-1]),
                         provenance=res.provenance)
    if a.out:
        # the index of every finished dx of this --out (other calls' too: a campaign runs one per call)
        found = [read_result(f) for f in sorted(glob.glob(f"{glob.escape(stem)}_dx*.json"))]
        every = sorted((d["run"] for d in found if d is not None), key=lambda r: -r["dx"])
        out = dict(experiment=a.experiment, physics=physics or "the scene's default", t_end=t_end,
                   roll_sign=roll_sign, time_shift=a.time_shift, date=time.strftime("%Y-%m-%d"), runs=every)
        write_result(a.out, out, provenance=provenance(device=a.device, extra={"index_of": f"{stem}_dx<dx>.json"}))


def plot(experiment, paths, out, *, roll_sign=None, time_shift=0.0):
    """Simulated motions (each .npz of ``paths``) over the measured records, one panel per motion."""
    import os

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from warpsph.cases.waves.boxes import measured_motions

    sign = ROLL_SIGN[experiment] if roll_sign is None else roll_sign
    rec = measured_motions(experiment)
    names = ["surge", "heave", "roll"] if experiment == "ren" else ["N1", "N2", "sway", "heave", "roll"]
    fig, axes = plt.subplots(len(names), 1, figsize=(7.0, 1.6 * len(names)), sharex=True)
    t0, t1 = (1.5, 9.0) if experiment == "ren" else (5.0, 8.2)
    for ax, name in zip(axes, names):
        tm, ym = rec[name]
        scale = (math.degrees(1.0) * (sign if name == "roll" else 1.0)) if name == "roll" else 1.0
        ax.plot(tm, ym * scale, "k.", ms=2.5, label="measured")
        for path in paths:
            d = np.load(path)
            key = "sway" if name == "surge" else name
            ax.plot(d["t"] + time_shift, d[key] * (math.degrees(1.0) if name == "roll" else 1.0), lw=1.0,
                    label=os.path.basename(path)[: -len(".npz")])
        ax.set_ylabel(name + (" (deg)" if name == "roll" else " (m)"), fontsize=8)
        ax.set_xlim(t0, t1)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=6, ncol=3, loc="upper left")
    axes[-1].set_xlabel("t (s)", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main()
