"""Diagnosis runs: sloshing omega, dx; frames of the fluid in the tank frame every --fdt s."""
import argparse, json, math, time
import numpy as np
import warpsph as ws

ap = argparse.ArgumentParser()
ap.add_argument("--omega", type=float, default=2.0)
ap.add_argument("--dx", type=float, default=0.006)
ap.add_argument("--t-end", type=float, default=1.95)
ap.add_argument("--fdt", type=float, default=0.005)
ap.add_argument("--t-from", type=float, default=0.0)
ap.add_argument("--floor", type=int, default=1)
ap.add_argument("--out", required=True)
ap.add_argument("--output-dt", type=float, default=None)
ap.add_argument("--h-factor", type=float, default=None)
a = ap.parse_args()

extra = {} if a.h_factor is None else {"h_factor": a.h_factor}
scene = ws.scenes.sloshing_tank(a.omega, dx=a.dx, floor_fluid_at_walls=bool(a.floor), **extra)
nf = scene.n_fluid
w0 = np.asarray(scene.wall_x)[:, :2].astype(np.float64)


class Rec:
    def __init__(self, dt):
        self.dt = dt
        self.frames = []

    def open(self, scene, solver):
        pass

    def write(self, fr):
        if fr.t < a.t_from - 1e-9:
            return
        x = fr.x[:, :2].astype(np.float64)
        xw = x[nf:]
        # rigid fit current = R x0 + t
        c0, c1 = w0.mean(0), xw.mean(0)
        H = (w0 - c0).T @ (xw - c1)
        U, S, Vt = np.linalg.svd(H)
        R = Vt.T @ U.T
        xt = (x[:nf] - c1) @ R + c0  # R^T (x - c1) + c0
        vt = fr.v[:nf, :2].astype(np.float64) @ R
        self.frames.append(dict(t=fr.t, x=xt.astype(np.float32), v=vt.astype(np.float32),
                                rho=fr.rho[:nf].astype(np.float32), p=fr.p[:nf].astype(np.float32),
                                pw=fr.p[nf:].astype(np.float32),
                                angle=math.atan2(R[1, 0], R[0, 0])))

    def close(self):
        pass


rec = Rec(a.fdt)
period = scene.params.period
odt = a.output_dt or period / 40
t0 = time.perf_counter()
res = ws.run(scene, a.t_end, device="cpu", output_dt=odt, health="count", writers=[rec])
wall = time.perf_counter() - t0
F = rec.frames
np.savez_compressed(a.out, t=np.array([f["t"] for f in F]), x=np.stack([f["x"] for f in F]),
                    v=np.stack([f["v"] for f in F]), rho=np.stack([f["rho"] for f in F]),
                    p=np.stack([f["p"] for f in F]), pw=np.stack([f["pw"] for f in F]),
                    angle=np.array([f["angle"] for f in F]), wall0=w0,
                    st=res.times, in_wall=res.series.get("particles_in_wall"),
                    comp=res.series["max_compression"], moment=res.series["moment"])
h = res.stats.get("health") or {}
print(json.dumps(dict(wall=wall, steps=res.stats["steps"], c0=scene.c0, failures=h.get("failures"),
                      first=h.get("first_failure"), nf=nf, nw=scene.n_wall,
                      in_wall_t=[float(t) for t, n in zip(res.times, np.nan_to_num(res.series["particles_in_wall"])) if n > 0],
                      comp_fail_t=[float(t) for t, c in zip(res.times, res.series["max_compression"]) if c > 0.1])))
