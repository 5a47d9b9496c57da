"""Positions far from the origin: the drift is compensated (``State.x_lo``), so a step far below the
spacing of float32 there still moves a particle, and a scene run far along x runs as at its own place.

Before the compensation (2026-12-25) a deep-flume ship moved 70 m along x lost water level and heeled
to 30 deg in 4 s where it stays upright at its own place (benchmarks/batch_offset.py): at 70 m float32
positions are 7.6e-6 m apart, and a slow particle's step of a few micrometres was rounded away.
"""

import numpy as np
import pytest
import warp as wp

from warpsph.runtime.stepping import Stepper
from warpsph.scene import SceneBuilder
from warpsph.scene.batch import combine

DX = 0.02


def lone_particle(x0: float, u: float):
    """One fluid particle at (x0, 0.5) moving at u along x, no gravity, walls far below: nothing acts on it."""
    b = SceneBuilder(dim=2, dx=DX, gravity=0.0, c0=10.0)
    b.add_fluid_box((x0 - 0.5 * DX, 0.5 - 0.5 * DX), (x0 + 0.5 * DX, 0.5 + 0.5 * DX))
    b.add_walls(box=((x0 - 1.0, 0.0), (x0 + 1.0, 2.0)))
    sc = b.build()
    assert sc.n_fluid == 1
    v = np.zeros_like(sc.fluid_v)
    v[0, 0] = u
    return sc.replace(fluid_v=v)


@pytest.mark.parametrize("x0", [0.25, 100.0])
def test_a_slow_particle_far_from_the_origin_moves_at_its_speed(x0):
    u = 1.0e-3  # a step of about 7e-7 m: a tenth of float32's spacing at 100 m
    st = Stepper(lone_particle(x0, u))
    start = float(st.state.x.numpy()[0, 0]) + float(st.state.x_lo.numpy()[0, 0])
    while st.t < 1.0:
        st.step(200)
    x = float(st.state.x.numpy()[0, 0]) + float(st.state.x_lo.numpy()[0, 0])
    steps = int(st.solver.steps.numpy()[0])
    assert steps > 1000 and u * st.t / steps < 0.2 * float(np.spacing(np.float32(100.0)))
    # the drift's own rounding, not the float32 spacing at x0 (which is 7.6e-6 m at 100 m)
    assert x - start == pytest.approx(u * st.t, rel=1e-3)


def still_water(offset: float):
    """A tank of still water (0.4 x 0.2 m at dx 0.02, hydrostatic start), shifted ``offset`` m along x."""
    b = SceneBuilder(dim=2, dx=DX, c0=10.0)
    b.add_fluid_box((0.0, 0.0), (0.4, 0.2))
    b.add_walls(box=((0.0, 0.0), (0.4, 0.4)))
    return combine([b.build()], offset=offset)


def test_still_water_far_along_x_settles_as_at_its_own_place():
    runs = {}
    for offset in (0.0, 100.0):
        st = Stepper(still_water(offset))
        while st.t < 0.5:
            st.step(200)
        n = st.solver.model.n_fluid
        x = st.state.x.numpy()[:n].astype(np.float64) + st.state.x_lo.numpy()[:n]
        runs[offset] = (x[:, 0] - offset, x[:, 1], np.linalg.norm(st.state.v.numpy()[:n], axis=1))
    (x0, y0, v0), (x1, y1, v1) = runs[0.0], runs[100.0]
    # the same particles in the same places to a few float32 spacings at 100 m (7.6e-6 m), against the
    # millimetres a settling tank moves them
    assert np.abs(x1 - x0).max() < 2e-4 and np.abs(y1 - y0).max() < 2e-4
    assert abs(v1.max() - v0.max()) < 0.05 * v0.max() + 1e-3
