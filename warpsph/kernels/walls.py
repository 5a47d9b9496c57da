"""Wall boundary conditions of boundary particles, and the fluid's load on every wall particle.

Default: the generalised wall boundary of Adami, Hu and Adams (2012). Each wall particle takes a
pressure extrapolated from the fluid around it, including the wall's own acceleration a_w
(rolling tanks, hulls), a density from the inverse equation of state, and for the no-slip viscous
term the mirrored velocity 2 u_w - u_fluid.

Option: dynamic boundary particles (Crespo et al. 2007, as in DualSPHysics): wall particles carry
a density that evolves with the continuity equation of the fluid around them, and push the fluid
away through the equation of state.
"""

import warp as wp

from .fluid import pair_acceleration
from .params import FLUID, FluidParams, density_from_pressure, pressure_from_density
from .smoothing import kernel_derivative, kernel_value


@wp.kernel
def wall_pressure(
    grid: wp.uint64,
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    rho: wp.array(dtype=float),
    p: wp.array(dtype=float),
    kind: wp.array(dtype=wp.int32),
    accel: wp.array(dtype=wp.vec3),
    n_fluid: int,
    prm: FluidParams,
    wall_viscous_v: wp.array(dtype=wp.vec3),
):
    """Adami et al. (2012): pressure, density and no-slip velocity of wall particle n_fluid + tid."""
    k = wp.tid()
    w = n_fluid + k
    xw = x[w]
    support2 = prm.support * prm.support
    sum_w = float(0.0)
    sum_p = float(0.0)
    sum_rho_r = wp.vec3(0.0)
    sum_v = wp.vec3(0.0)
    query = wp.hash_grid_query(grid, xw, prm.support)
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if kind[j] != FLUID:
            continue
        r = xw - x[j]
        r2 = wp.dot(r, r)
        if r2 >= support2:
            continue
        wgt = kernel_value(wp.sqrt(r2), prm.h, prm.kernel, prm.alpha)
        sum_w += wgt
        sum_p += p[j] * wgt
        sum_rho_r += (rho[j] * wgt) * r
        sum_v += wgt * v[j]
    vw = v[w]
    pw = float(0.0)
    v_mirror = vw
    if sum_w > 0.0:
        pw = (sum_p + wp.dot(prm.gravity - accel[w], sum_rho_r)) / sum_w
        v_mirror = 2.0 * vw - sum_v / sum_w
    p[w] = pw
    rho[w] = density_from_pressure(pw, prm)
    wall_viscous_v[k] = v_mirror


@wp.kernel
def dynamic_wall_density_rate(
    grid: wp.uint64,
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    mass: wp.array(dtype=float),
    kind: wp.array(dtype=wp.int32),
    n_fluid: int,
    prm: FluidParams,
    drho: wp.array(dtype=float),
):
    """Crespo et al. (2007): d(rho)/dt of wall particle n_fluid + tid from the fluid around it."""
    k = wp.tid()
    w = n_fluid + k
    xw = x[w]
    vw = v[w]
    support2 = prm.support * prm.support
    d = float(0.0)
    query = wp.hash_grid_query(grid, xw, prm.support)
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if kind[j] != FLUID:
            continue
        r = xw - x[j]
        r2 = wp.dot(r, r)
        if r2 >= support2 or r2 < 1.0e-20:
            continue
        dist = wp.sqrt(r2)
        grad_w = r * (kernel_derivative(dist, prm.h, prm.kernel, prm.alpha) / dist)
        d += mass[j] * wp.dot(vw - v[j], grad_w)
    drho[w] = d


@wp.kernel
def dynamic_wall_state(
    rho_in: wp.array(dtype=float),
    drho: wp.array(dtype=float),
    clock: wp.array(dtype=wp.float64),
    v: wp.array(dtype=wp.vec3),
    n_fluid: int,
    prm: FluidParams,
    rho_out: wp.array(dtype=float),
    rho_eval: wp.array(dtype=float),
    p: wp.array(dtype=float),
    wall_viscous_v: wp.array(dtype=wp.vec3),
):
    """Advance the density of dynamic wall particles (never below rho0) and set their pressure."""
    k = wp.tid()
    w = n_fluid + k
    # clock[1] is the step's dt (see kernels/integrate.py)
    r = wp.max(rho_in[w] + float(clock[1]) * drho[w], prm.rho0)
    rho_out[w] = r
    rho_eval[w] = r
    p[w] = pressure_from_density(r, prm)
    wall_viscous_v[k] = v[w]


@wp.kernel
def wall_forces(
    grid: wp.uint64,
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    rho: wp.array(dtype=float),
    p: wp.array(dtype=float),
    mass: wp.array(dtype=float),
    kind: wp.array(dtype=wp.int32),
    wall_viscous_v: wp.array(dtype=wp.vec3),
    n_fluid: int,
    prm: FluidParams,
    force: wp.array(dtype=wp.vec3),
):
    """Force of the fluid on wall particle n_fluid + tid (N, per unit depth in 2D).

    The pair terms are those of :func:`continuity_and_momentum` with the fluid particle as "a", so
    the load on the walls balances the fluid's momentum to rounding.
    """
    k = wp.tid()
    w = n_fluid + k
    xw = x[w]
    vw = v[w]
    vw_viscous = wall_viscous_v[k]
    rho_w = rho[w]
    p_w = p[w]
    mw = mass[w]
    support2 = prm.support * prm.support
    f = wp.vec3(0.0)
    query = wp.hash_grid_query(grid, xw, prm.support)
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if kind[j] != FLUID:
            continue
        r = x[j] - xw
        r2 = wp.dot(r, r)
        if r2 >= support2 or r2 < 1.0e-20:
            continue
        dist = wp.sqrt(r2)
        grad_w = r * (kernel_derivative(dist, prm.h, prm.kernel, prm.alpha) / dist)
        acc = pair_acceleration(r, dist, grad_w, v[j], vw, vw_viscous, rho[j], rho_w, p[j], p_w, prm)
        f -= (mass[j] * mw) * acc
    force[k] = f
