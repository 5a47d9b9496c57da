"""Write the reference series that tests/sim/test_bitwise.py compares every run against.

The three runs (a hydrostatic tank, a sloshing tank, a ballast ship in waves, CPU, coarse) were
recorded before the package was reorganised (issue "One house") and recorded again on 2026-12-16,
after three changes meant to change the numbers: the harmonic rotation evaluated in float64 (one
rotation kernel), the fluid's pressure floored where it meets a floored wall (drying walls) and the
health series max_expansion and max_mach; and again on 2026-12-25 for the compensated drift of the
fluid's positions (``State.x_lo``: the series moved by 1e-4 of their size or less). A refactor must leave every series and the final
particle state bit-identical. Rerun this script only when a change is meant to change the numbers,
and say so in the commit.

    python tests/data/make_bitwise_reference.py
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np


def runs():
    import warpsph as ws

    yield "hydrostatic", ws.scenes.hydrostatic_tank(0.02), dict(t_end=0.1, output_dt=0.02)
    # floor_fluid_at_walls=True and fluid_wall_repulsion=0 (then wall_contact): the defaults when the series were recorded (off
    # since 2026-12-21; the tank's contact floor on since 2026-12-22)
    yield "sloshing", ws.scenes.sloshing_tank(4.0, dx=0.008, floor_fluid_at_walls=True, fluid_wall_repulsion=0.0), \
        dict(t_end=0.06, output_dt=0.02)
    # the ship as it was recorded: one-sided walls thickened to 4 layers (two-sided walls, added
    # since, build another ship; tests/sim/test_two_sided_walls.py checks them)
    yield "ballast", ws.scenes.ballast_ship(case=3, H=0.5, dx=0.04, thicken_walls=True, two_sided_walls=False,
                                            floor_fluid_at_walls=True), \
        dict(t_end=0.06, output_dt=0.02)


def record():
    import warp as wp

    import warpsph as ws

    out = {"warp_version": np.array(wp.config.version)}
    for name, scene, kw in runs():
        res = ws.run(scene, device="cpu", **kw)
        for key, val in res.series.items():
            out[f"{name}/series/{key}"] = np.asarray(val)
        for key in ("x", "v", "rho", "p"):
            out[f"{name}/particles/{key}"] = res.particles[key]
    return out


if __name__ == "__main__":
    path = pathlib.Path(__file__).with_name("bitwise_reference.npz")
    data = record()
    np.savez_compressed(path, **data)
    print(f"wrote {path} ({path.stat().st_size / 1e3:.0f} kB, {len(data)} arrays)", file=sys.stderr)
