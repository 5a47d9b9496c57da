"""One fluid particle at rest dx/2 above the floor of a closed box, at a density below rho0, for 1 s.

    python docs/results/drying_walls_cpu_2026-12-16/lone_particle.py FLOOR DENSITY_FRACTION...

FLOOR: on (floor_fluid_at_walls=True) or off. Prints the lowest and last height over dx.
(As run on 2026-12-16 the variants were switched by a temporary kernel field; "mode 0" is off,
"mode 2" is the floor as implemented.)
"""
import sys, numpy as np
import warpsph as ws
floored = sys.argv[1] == "on"
dx = 0.004
L, H = 0.1, 0.05
class Track:
    dt = 0.01
    def open(self, scene, solver): self.y = []
    def write(self, fr): self.y.append(float(fr.x[0, 1]))
    def close(self): pass
for frac in [float(a) for a in sys.argv[2:]] or [1.0, 0.9, 0.6]:
    b = ws.SceneBuilder(dim=2, dx=dx, c0=12.0, wall_pressure_floor=0.0, floor_fluid_at_walls=floored)
    b.add_fluid_box((L/2, 0.0), (L/2 + dx, dx))
    b.add_walls(box=((0.0, 0.0), (L, H)), name="tank")
    sc = b.build()
    sc = sc.replace(fluid_rho=sc.fluid_rho * frac)
    tr = Track()
    r = ws.run(sc, 1.0, output_dt=0.1, health="off", writers=[tr])
    y = np.array(tr.y) / dx
    k = r.particles["kind"] == 0
    print(f"floor_fluid_at_walls={floored} rho0x{frac}: y/dx min {y.min():.3f} last {y[-1]:.3f} mean(last half) {y[len(y)//2:].mean():.3f}; rho {r.particles['rho'][k][0]:.1f} p {r.particles['p'][k][0]:.1f}")
