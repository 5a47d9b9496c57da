"""Damping zone: the fluid's velocity relaxes towards rest over a strip at the end of a wave tank.

Applied after the final kick of each step, implicitly (v <- v / (1 + dt beta(x))), so that it is
stable for any strength and dt. beta grows from 0 at x0 to beta_max at x1 as s^2, s = (x - x0) /
(x1 - x0), so that the coefficient and its slope are zero where the zone starts and an incoming
wave meets no sudden change of medium (which would reflect it).
"""

import warp as wp

from ...sim.kernels.params import DT


@wp.func
def damping_rate(x: float, x0: float, x1: float, beta_max: float):
    """beta(x) (1/s): 0 before x0, beta_max s^2 inside, beta_max beyond x1."""
    s = (x - x0) / (x1 - x0)
    if s <= 0.0:
        return 0.0
    s = wp.min(s, 1.0)
    return beta_max * s * s


@wp.kernel
def damp_velocities(
    x: wp.array(dtype=wp.vec3),
    clock: wp.array(dtype=wp.float64),
    x0: float,
    x1: float,
    beta_max: float,
    reach_lo: float,
    reach_hi: float,
    v: wp.array(dtype=wp.vec3),
):
    """Relax the velocity of fluid particle i towards zero at the rate beta(x_i), if reach_lo <= x_i <= reach_hi
    (a batch member's own x range: the rate beyond x1 must not reach the next member's fluid)."""
    i = wp.tid()
    xi = x[i][0]
    if xi < reach_lo or xi > reach_hi:
        return
    beta = damping_rate(xi, x0, x1, beta_max)
    if beta > 0.0:
        v[i] = v[i] / (1.0 + float(clock[DT]) * beta)
