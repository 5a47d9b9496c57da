"""One fluid particle at rest dx/2 above the floor of a closed 10 x 5 cm box (the set-up of
tests/sim/test_drying_wall.py: dx 0.004, c0 12 m/s, walls floored at 0), at a given density, with
the wall contact repulsion at several strengths: its height over dx (wet face 0, first wall layer
-0.5) every 0.01 s.

    python docs/results/drying_walls_cpu_2026-12-22/lone.py --contact 0,0.1,0.3,1 --density 1000,600 --t 1.0 --out OUT.json
"""
import argparse, datetime, json, sys

import numpy as np

import warpsph as ws

DX = 0.004


class Track:
    dt = 0.01

    def open(self, scene, solver):
        self.y, self.rho = [], []

    def write(self, frame):
        self.y.append(float(frame.x[0, 1]) / DX)
        self.rho.append(float(frame.rho[0]))

    def close(self):
        pass


def scene(density, contact, r0, x0, y0):
    b = ws.SceneBuilder(dim=2, dx=DX, c0=12.0, wall_pressure_floor=0.0, wall_contact=contact,
                        wall_contact_distance=r0)
    b.add_fluid_box((x0, 0.0), (x0 + DX, DX))
    b.add_walls(box=((0.0, 0.0), (0.1, 0.05)), name="tank")
    sc = b.build()
    assert sc.n_fluid == 1
    x = sc.fluid_x.copy()
    x[0, 1] = y0 * DX
    return sc.replace(fluid_rho=np.full(1, density), fluid_x=x)


ap = argparse.ArgumentParser()
ap.add_argument("--contact", default="0,0.1,0.3,1")
ap.add_argument("--density", default="1000,600")
ap.add_argument("--r0", type=float, default=0.75)
ap.add_argument("--x0", type=float, default=0.05, help="left edge of the particle's cell (m)")
ap.add_argument("--y0", type=float, default=0.5, help="start height over dx (0.5: resting on the face)")
ap.add_argument("--t", type=float, default=1.0)
ap.add_argument("--out", required=True)
a = ap.parse_args()
rows = []
for rho in [float(v) for v in a.density.split(",")]:
    for k in [float(v) for v in a.contact.split(",")]:
        tr = Track()
        sc = scene(rho, k, a.r0, a.x0, a.y0)
        res = ws.run(sc, a.t, output_dt=0.1, health="count", writers=[tr])
        y = np.array(tr.y)
        fails = dict((res.stats.get("health") or {}).get("failures", {}))
        rows.append(dict(density=rho, y0=a.y0, x0=a.x0, wall_contact=k, r0=a.r0, lowest=float(y.min()), final=float(y[-1]),
                         final_rho=tr.rho[-1], mean_last_half=float(y[len(y) // 2:].mean()), failures=fails,
                         y=[round(v, 4) for v in y[::5]]))
        print(rho, k, f"lowest {y.min():.3f} final {y[-1]:.3f} rho {tr.rho[-1]:.1f}", fails, flush=True)
json.dump(dict(command="python " + " ".join(sys.argv), device="cpu", date=datetime.date.today().isoformat(),
               dx=DX, c0=12.0, rows=rows), open(a.out, "w"), indent=1)
