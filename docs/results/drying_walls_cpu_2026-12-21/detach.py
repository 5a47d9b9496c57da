"""Controlled test: one particle touching the lid (dx/2 below its wet face) at rho0, at rest; gravity
pulls it away. Prediction of the explanation (floored): it falls freely and keeps rho = rho0 - S_lid
(the lid's kernel sum at dx/2, 236.7 kg/m^3 at h = 1.3 dx), i.e. about 763 kg/m^3; tension variant:
the tension of the lost sum holds it at the lid."""
import json, sys
import numpy as np
import warpsph as ws
DX = 0.004
class Track:
    dt = 0.005
    def open(self, scene, solver): self.rows = []
    def write(self, fr): self.rows.append((fr.t, float(fr.x[0, 1]), float(fr.v[0, 1]), float(fr.rho[0]), float(fr.p[0])))
    def close(self): pass
out = {}
for floored in (True, False):
    b = ws.SceneBuilder(dim=2, dx=DX, c0=12.0, wall_pressure_floor=0.0, floor_fluid_at_walls=floored)
    b.add_fluid_box((0.05, 0.05 - DX), (0.05 + DX, 0.05))
    b.add_walls(box=((0.0, 0.0), (0.1, 0.05)), name="tank")
    sc = b.build(); assert sc.n_fluid == 1, sc.n_fluid
    tr = Track()
    ws.run(sc, 0.15, output_dt=0.05, health="off", writers=[tr])
    out["floored" if floored else "tension"] = tr.rows
    print("floored" if floored else "tension")
    for t, y, v, r, p in tr.rows[::3]:
        print(f"  t={t:.3f} gap below lid face/dx={(0.05 - y)/DX:.3f} vy={v:+.3f} rho={r:.1f} p={p:.0f}")
json.dump(dict(command="python /tmp/drying/detach.py", device="cpu", date="2026-12-21", dx=DX, c0=12.0, h_factor=1.3,
               columns=["t_s", "y_m", "vy_m_s", "rho", "p_Pa"], runs=out), open(sys.argv[1], "w"), indent=0)
