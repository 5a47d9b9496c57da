"""Cost of the USD writer for the paper's ballast run: file size and host seconds of its frames.

    python benchmarks/usd_writer_cost.py --out docs/results/usd_writer_cost

Writes the frames the paper's run would write (ballast ship, dx = 0.01 m, 10 s at 50 frames/s =
501 frames of every particle) from the scene's own particles, displaced a little every frame so
that USD cannot share samples between frames, with the default writer settings. The writer's
work is host work (pxr), the same whichever device runs the solver, so its share of a GPU run is
writer seconds / (GPU run seconds + writer seconds), with the GPU run measured separately.
"""

import argparse
import json
import os
import time

import numpy as np

import warpsph as ws
from warpsph.io.usd import UsdWriter


class _Frame:
    def __init__(self, t, x, v, rho, p, series):
        self.t, self.x, self.v, self.rho, self.p, self.series = t, x, v, rho, p, series
        self.ids = np.arange(len(x), dtype=np.int32)
        self.body_q = None


class _Solver:
    components = []


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True)
    p.add_argument("--dx", type=float, default=0.01)
    p.add_argument("--frames", type=int, default=501)
    p.add_argument("--usd-dt", type=float, default=0.02)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    scene = ws.scenes.ballast_ship(case=2, H=0.5, dx=a.dx)
    n = scene.n_particles
    rng = np.random.default_rng(0)
    x = np.concatenate([scene.fluid_x, scene.wall_x]).astype(np.float32)
    path = os.path.join(a.out, "ballast_frames.usd")
    w = UsdWriter(path, a.usd_dt)
    w.open(scene, _Solver())
    t0 = time.perf_counter()
    for k in range(a.frames):
        x[: scene.n_fluid] += rng.normal(scale=1e-4, size=(scene.n_fluid, 3)).astype(np.float32)
        v = rng.normal(size=(n, 3)).astype(np.float32)
        w.write(_Frame(k * a.usd_dt, x, v, rng.random(n, dtype=np.float32) + 1000.0,
                       rng.random(n, dtype=np.float32), {"t": k * a.usd_dt}))
    w.close()
    seconds = time.perf_counter() - t0
    res = {"scene": scene.name, "dx": a.dx, "particles": n, "fluid_particles": scene.n_fluid,
           "frames": a.frames, "writer_seconds": seconds, "file_bytes": os.path.getsize(path),
           "date": time.strftime("%Y-%m-%d"), "host": "development machine CPU (pxr)"}
    os.remove(path)
    with open(os.path.join(a.out, "usd_writer_cost.json"), "w") as f:
        json.dump(res, f, indent=2)
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
