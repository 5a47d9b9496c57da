"""Resonant sloshing: jets that reach the lid must not be drawn into it.

Under a lid the Adami extrapolation p_f + rho (g - a_w) . r turns negative beside a splash, and a
negative wall pressure pulls the splash into the wall, where it stays trapped and compressed
(docs/validation/sloshing.md). With ``wall_pressure_floor=0`` the walls only push.
"""

import numpy as np
import pytest

import warpsph as ws


@pytest.mark.slow
@pytest.mark.parametrize("floor", [0.0])
def test_resonant_sloshing_keeps_particles_out_of_the_lid(floor):
    # dx = 0.005 m (6 layers of water), two periods: the jets reach the lid, and the plain walls fail
    # here as at 0.004. Measured (CPU, this run): floored walls, no health failure and 4.9 % largest
    # compression (2026-12-21, the fluid's tension kept, the default; 3.4 % with floor_fluid_at_walls,
    # 2026-12-19); plain walls (wall_pressure_floor=None): 2 outputs
    # with particles in the wall and up to 42 % compression, the first failure at the lid at t = 2.59 s
    scene = ws.scenes.sloshing_tank(4.0, dx=0.005, wall_pressure_floor=floor)
    period = 2 * np.pi / 4.0
    res = ws.run(scene, t_end=2 * period, output_dt=period / 40, health="count")
    failures = (res.stats.get("health") or {}).get("failures", {})
    assert failures.get("crossed_wall", 0) == 0, failures
    assert np.nanmax(res.series["max_density_error"]) < 0.10
