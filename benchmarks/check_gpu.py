"""The GPU path's equivalence checks, in one device call: CUDA graphs, tiled neighbour passes, cell
reordering and the rigid-body coupling give the same series as the plain path (and as the CPU).

The CPU test suite never runs CUDA graphs, the tiled passes on a GPU, or the reordering that is on
by default on CUDA. Run this after any change to the kernels, the solver or the run loop:

    python benchmarks/check_gpu.py --device cuda:0 --out docs/results/<date-device>/check_gpu.json

Each check runs one short scene several ways and compares every series with the reference way:
- ``graph``: CUDA graphs on against off (same kernels, same order: bit-identical expected);
- ``tiled``: tiled against one-thread-per-particle passes (sums in another order: rounding);
- ``reorder``: fluid sorted by cell every few steps, one reorder landing right before an output,
  against no reordering (rounding; before the reorder fix an output after a reorder mixed indices);
- ``cpu``: the CUDA run against the CPU run (float32 on both; rounding grown over the run).
"Rounding" is judged against each series' own scale: the largest difference over the run, divided
by the series' largest magnitude, must stay below ``--tol`` (default 1e-3); the table prints it.
Exit status 1 when a check fails. Prints a table; ``--out`` writes the raw numbers as JSON.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import sys
import time

import numpy as np

import warpsph as ws

SKIP = {"t", "steps", "dt", "min_stable_dt"}


def compare(ref, other) -> tuple[float, str]:
    """Largest relative difference over the common series (scaled by each series' magnitude), and
    the series where it is."""
    worst, where = 0.0, ""
    n = min(len(ref.times), len(other.times))
    for key, a in ref.series.items():
        if key in SKIP or key not in other.series:
            continue
        a = np.asarray(a[:n], float)
        b = np.asarray(other.series[key][:n], float)
        ok = np.isfinite(a) & np.isfinite(b)
        if not ok.any():
            continue
        scale = max(float(np.max(np.abs(a[ok]))), 1e-30)
        d = float(np.max(np.abs(a[ok] - b[ok]))) / scale
        if d > worst:
            worst, where = d, key
    return worst, where


def scenes(quick: bool):
    dx_tank = 0.006 if quick else 0.004
    yield "sloshing", ws.scenes.sloshing_tank(4.0, dx=dx_tank), dict(t_end=0.2, output_dt=0.01)
    yield "ballast", ws.scenes.ballast_ship(case=2, H=0.5, dx=0.04, thicken_walls=True), dict(t_end=0.2, output_dt=0.02)
    yield "dam_break_3d", ws.scenes.dam_break(resolution=8, dim=3), dict(t_end=0.1, output_dt=0.01)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cuda:0", help="the CUDA device to check (default cuda:0)")
    p.add_argument("--tol", type=float, default=1e-3, help="largest relative difference for 'rounding' (default 1e-3)")
    p.add_argument("--quick", action="store_true", help="coarser scenes (a smoke test)")
    p.add_argument("--no-cpu", action="store_true", help="skip the comparison with the CPU")
    p.add_argument("--out", default=None, help="write the raw results here (JSON)")
    a = p.parse_args(argv)
    import warp as wp

    wp.config.quiet = True
    wp.init()
    if not wp.get_device(a.device).is_cuda:
        p.error(f"--device={a.device} is not a CUDA device: this script checks the GPU path")
    rows = []
    failed = False
    for name, scene, kw in scenes(a.quick):
        t_end, out_dt = kw["t_end"], kw["output_dt"]
        plain = dict(graph=False, reorder_every=0, tuning={"tiled": False})
        ways = {
            "plain": plain,
            "graph": dict(plain, graph=True),
            "tiled": dict(plain, tuning={"tiled": True}),
            # an odd cadence that puts reorders right before some outputs
            "reorder": dict(plain, reorder_every=37),
            "default": {},
        }
        results = {}
        for way, extra in ways.items():
            start = time.perf_counter()
            results[way] = ws.run(scene, t_end=t_end, output_dt=out_dt, device=a.device, **extra)
            results[way].stats["check_seconds"] = time.perf_counter() - start
        if not a.no_cpu:
            results["cpu"] = ws.run(scene, t_end=t_end, output_dt=out_dt, device="cpu")
        ref = results["plain"]
        for way in results:
            if way == "plain":
                continue
            d, where = compare(ref, results[way])
            exact = way == "graph"
            ok = d == 0.0 if exact else d <= a.tol
            failed |= not ok
            rows.append(dict(scene=name, way=way, particles=scene.n_particles, steps=results[way].stats["steps"],
                             steps_ref=ref.stats["steps"], max_rel_diff=d, series=where,
                             expected="bit-identical" if exact else f"<= {a.tol:g}", ok=bool(ok),
                             passes=results[way].stats["passes"]))
    print(f"{'scene':14s} {'way':8s} {'particles':>9s} {'steps':>7s} {'max rel diff':>12s}  {'series':24s} expected        ok")
    for r in rows:
        print(f"{r['scene']:14s} {r['way']:8s} {r['particles']:9d} {r['steps']:7d} {r['max_rel_diff']:12.3e}  "
              f"{r['series'][:24]:24s} {r['expected']:15s} {'yes' if r['ok'] else 'NO'}")
    if a.out:
        dev = wp.get_device(a.device)
        with open(a.out, "w") as f:
            json.dump({"command": "python " + " ".join([sys.argv[0]] + list(argv if argv is not None else sys.argv[1:])),
                       "device": f"{a.device} ({dev.name})", "warp": wp.config.version,
                       "date": datetime.date.today().isoformat(), "tol": a.tol, "rows": rows}, f, indent=1,
                      default=lambda v: None if isinstance(v, float) and not math.isfinite(v) else str(v))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
