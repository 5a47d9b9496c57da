"""One ship in the deep flume, alone and moved far along x: does a batch member's place change its run?

A batch lays its members side by side along x (``warpsph.scene.batch.combine``), so the twelfth
ship of a 12-ship batch at dx 0.02 m sits 100 m from the origin, where float32 positions are
7.6e-6 m apart, against 4.8e-7 m at the first ship's place. On 2026-12-25 the water level of the
batched deep-flume studies fell with the member's index, in steps where the members' x crossed
16, 32 and 64 m. This runs one scene at each ``--offsets`` (m, the shift of its domain's start,
``combine([scene], offset=...)``) and prints the water level at the gauges and the roll: if the
place matters, the same scene gives another run.

    python benchmarks/batch_offset.py --dx 0.02 --t-end 5 --offsets 0,70 --out docs/results/batch_offset_cpu_2026-12-25/offsets.json

``--scene sloshing``: the paper's anti-roll tank rolled at ``--omega`` (the GPU's batched sweeps lay
their tanks up to 12 m along x), its moment's first harmonic A1 and phase lag alpha1 over
``--periods`` periods (the first left out) at each offset.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

import warpsph as ws
from warpsph.runtime.provenance import provenance, write_result
from warpsph.scene.batch import combine


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scene", choices=("ship", "sloshing"), default="ship",
                   help="the deep-flume ship (default) or the paper's sloshing tank")
    p.add_argument("--omega", type=float, default=4.0, help="sloshing: roll frequency (rad/s, default 4)")
    p.add_argument("--periods", type=float, default=5.0, help="sloshing: run length in roll periods (default 5)")
    p.add_argument("--case", type=int, default=2)
    p.add_argument("--H", type=float, default=0.5)
    p.add_argument("--dx", type=float, default=0.02)
    p.add_argument("--t-end", type=float, default=5.0)
    p.add_argument("--output-dt", type=float, default=0.05)
    p.add_argument("--offsets", default="0,70", help="comma list of x shifts (m) of the scene's domain start")
    p.add_argument("--device", default="cpu")
    p.add_argument("--out", default=None, help="JSON file of the rows (with provenance)")
    a = p.parse_args(argv)
    if a.scene == "sloshing":
        return sloshing(a)
    base = ws.scenes.ballast_ship(case=a.case, H=a.H, dx=a.dx, flume="deep")
    rows = []
    for off in (float(v) for v in a.offsets.split(",") if v.strip()):
        scene = combine([base], offset=off)
        start = time.perf_counter()
        res = ws.run(scene, t_end=a.t_end, output_dt=a.output_dt, device=a.device, health="count")
        wall = time.perf_counter() - start
        keys = {k.split("/", 1)[-1]: k for k in res.series}
        t = np.asarray(res.times)
        row = dict(offset=off, x_max=float(np.max(np.abs(scene.fluid_x[:, 0]))),
                   float32_spacing=float(np.spacing(np.float32(np.max(np.abs(scene.fluid_x[:, 0]))))),
                   wall_seconds=wall, steps=int(res.stats.get("steps", 0)),
                   health=res.stats.get("health"), times=t.tolist())
        for name in ("eta_2", "eta_3", "roll", "heave"):
            if name in keys:
                row[name] = np.asarray(res.series[keys[name]], dtype=float).tolist()
        rows.append(row)
        eta = np.asarray(row["eta_2"])
        sys.stderr.write(f"offset {off:7.2f} m (x up to {row['x_max']:.1f} m, float32 spacing {row['float32_spacing']:.2g} m): "
                         f"eta_2 at {t[-1]:.2f} s {eta[-1]:.4f} m, mean over the last second "
                         f"{eta[t >= t[-1] - 1.0].mean():.4f} m, roll {math.degrees(row['roll'][-1]):.3f} deg, "
                         f"{wall:.0f} s\n")
    doc = dict(case=a.case, H=a.H, dx=a.dx, t_end=a.t_end, output_dt=a.output_dt, rows=rows)
    if a.out:
        write_result(a.out, doc, provenance=provenance(device=a.device))
    else:
        print(json.dumps({k: v for k, v in doc.items() if k != "rows"}, indent=1))


def sloshing(a):
    """The sloshing tank at each offset: A1 (N m per metre) and alpha1 (deg) of its moment."""
    from warpsph.analysis.sloshing import fit_moment

    base = ws.scenes.sloshing_tank(a.omega, dx=a.dx)
    period = base.params.period
    t_end = a.periods * period
    rows = []
    for off in (float(v) for v in a.offsets.split(",") if v.strip()):
        scene = combine([base], offset=off)
        start = time.perf_counter()
        res = ws.run(scene, t_end=t_end, output_dt=period / 40, device=a.device, health="count")
        wall = time.perf_counter() - start
        key = next(k for k in res.series if k.split("/", 1)[-1] == "moment")
        fit = fit_moment(res.times, res.series[key], a.omega, skip_periods=1.0)
        x_max = float(np.max(np.abs(scene.fluid_x[:, 0])))
        row = dict(offset=off, x_max=x_max, float32_spacing=float(np.spacing(np.float32(x_max))), wall_seconds=wall,
                   steps=int(res.stats.get("steps", 0)), health=res.stats.get("health"), A1=fit.amplitude,
                   alpha1_deg=math.degrees(fit.phase_lag), times=np.asarray(res.times).tolist(),
                   moment=np.asarray(res.series[key], dtype=float).tolist())
        rows.append(row)
        sys.stderr.write(f"offset {off:7.2f} m (x up to {x_max:.1f} m, float32 spacing {row['float32_spacing']:.2g} m): "
                         f"A1 {fit.amplitude:.4f} N m, alpha1 {row['alpha1_deg']:.2f} deg, {wall:.0f} s\n")
    doc = dict(scene="sloshing", omega=a.omega, dx=a.dx, periods=a.periods, t_end=t_end, rows=rows)
    if a.out:
        write_result(a.out, doc, provenance=provenance(device=a.device))
    return 0


if __name__ == "__main__":
    main()
