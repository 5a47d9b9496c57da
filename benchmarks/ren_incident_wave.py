"""The waves the Ren (2015) box meets: its flume run without the box (issue 25 item 8).

    python benchmarks/ren_incident_wave.py --dx 0.02,0.014,0.01 --device cpu --out docs/results/convergence_cpu/ren_incident

Hypothesis under test: the box heaves 1.12 to 1.25 times the measured first harmonic (dx 0.01 to
0.02 m, docs/validation/experiments.md) because the flume makes waves higher than the experiment's
H = 0.10 m. It would be wrong if, at the same dx, the wave where the box's centre would be (gauge
``GB``, 1.8 m from the piston) had the nominal height. The flume is
:func:`warpsph.cases.waves.boxes.ren2015_box_flume` with ``box=False`` (the same scheme, paddle and
beach; the box's water filled in), run to 9 s (the record's window 1.91..8.98 s, as the box runs).

Per gauge (G1 at 1.0 m, GB at 1.8 m, G3 at 3.0 m) over the record's window: twice the first harmonic's
amplitude ``H1`` (m, T = 1.2 s, :func:`warpsph.analysis.harmonics.fit_harmonics`) and the mean
crest-to-trough height ``H`` (m) over the window's whole periods, each over the nominal 0.10 m; and,
from the box run at the same dx where its series file exists (``--box-runs``), the same at G1 and
G3 with the box there. Writes ``<out>/ren_flume_dx<dx>.json`` per dx (with provenance) as each run
ends; a dx whose file is complete is skipped.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

from warpsph.analysis.harmonics import fit_harmonics
from warpsph.analysis.waves import wave_height
from warpsph.cases.waves.boxes import ren2015_box_flume
from warpsph.runtime.provenance import read_result, write_result
from warpsph.runtime.run import run

WINDOW = (1.91, 8.98)
"""The Ren record's window (s), the one :func:`warpsph.cases.waves.boxes.compare` uses."""
T_END = 9.0
OUTPUT_DT = 0.02


def heights(t, eta, *, period: float, nominal: float, window=WINDOW) -> dict:
    """H1 and H (m) of an elevation series (m about the still level) over ``window``, and their ratios to
    ``nominal``."""
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    t0, t1 = window
    n = int(math.floor((t1 - t0) / period + 1e-9))
    t1 = t0 + n * period
    m = (t >= t0) & (t <= t1)
    ok = m & np.isfinite(eta)  # a dry probe reads NaN
    h1 = 2.0 * fit_harmonics(t[ok], eta[ok], 2.0 * math.pi / period).amplitude(0)
    h = wave_height(t, eta, period, t_start=t0, t_end=t1)
    return dict(H1=h1, H=float(h), H1_ratio=h1 / nominal, H_ratio=float(h) / nominal, periods=n,
                window=(t0, t1))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dx", default="0.02", help="comma list of particle spacings (m)")
    p.add_argument("--device", default="cpu")
    p.add_argument("--out", required=True, help="folder of the result files")
    p.add_argument("--box-runs", default="docs/results/convergence_cpu/ren",
                   help="folder of the box runs' series (ren_dx<dx>.npz) to compare G1 and G3 with the box there")
    p.add_argument("--health", choices=("stop", "count"), default="count")
    p.add_argument("--progress", action="store_true")
    a = p.parse_args(argv)
    try:
        dxs = [float(v) for v in a.dx.split(",") if v]
    except ValueError:
        p.error(f"--dx {a.dx!r}: give a comma list of spacings in m")
    scenes = [(dx, ren2015_box_flume(dx, box=False)) for dx in dxs]  # all checked before the first run
    print(f"{'dx':>6s} {'gauge':>5s} {'H1 (m)':>8s} {'H1/0.10':>8s} {'H (m)':>8s} {'H/0.10':>7s}  with the box: H1/0.10",
          flush=True)
    for dx, scene in scenes:
        path = os.path.join(a.out, f"ren_flume_dx{dx:g}.json")
        if read_result(path) is not None:
            print(f"{dx:6g} done already: {path}", flush=True)
            continue
        prm = scene.params
        res = run(scene, t_end=T_END, output_dt=OUTPUT_DT, device=a.device, progress=a.progress, health=a.health)
        gauges = {}
        for name, x in prm.gauges.items():
            gauges[name] = dict(x=x, **heights(res.times, np.asarray(res.series[f"eta_{x:g}"]) - prm.depth,
                                                period=prm.period, nominal=prm.wave_height))
        with_box = {}
        npz = os.path.join(a.box_runs, f"ren_dx{dx:g}.npz")
        if os.path.exists(npz):
            z = np.load(npz)
            for name in ("G1", "G3"):
                if name in z:
                    with_box[name] = heights(z["t"], z[name], period=prm.period, nominal=prm.wave_height)
        for name, g in gauges.items():
            wb = with_box.get(name)
            print(f"{dx:6g} {name:>5s} {g['H1']:8.4f} {g['H1_ratio']:8.3f} {g['H']:8.4f} {g['H_ratio']:7.3f}  "
                  f"{wb['H1_ratio']:.3f}" if wb else
                  f"{dx:6g} {name:>5s} {g['H1']:8.4f} {g['H1_ratio']:8.3f} {g['H']:8.4f} {g['H_ratio']:7.3f}  -",
                  flush=True)
        write_result(path, dict(dx=dx, fluid=scene.n_fluid, nominal_height=prm.wave_height, period=prm.period,
                                window=WINDOW, t_end=T_END, gauges=gauges, with_box=with_box,
                                box_runs=npz if with_box else None, steps=res.stats["steps"],
                                wall_s=res.stats["wall_seconds"], device=res.stats["device"],
                                health=res.stats.get("health"),
                                series=dict(t=[float(v) for v in res.times],
                                            **{n: [float(v) - prm.depth for v in res.series[f"eta_{x:g}"]]
                                               for n, x in prm.gauges.items()})),
                     provenance=res.provenance)
    return 0


if __name__ == "__main__":
    sys.exit(main())
