"""The fluid's equations: continuity (paper eq. 8) and momentum (eq. 9) in one fused pass.

Each fluid particle walks its neighbours once and accumulates both d(rho)/dt and d(u)/dt.
Wall particles take part as neighbours with the state the boundary pass gave them (pressure and
density extrapolated from the fluid, the wall's own velocity, and the mirrored velocity of the
no-slip condition).
"""

import warp as wp

from .params import FLUID, FluidParams, sound_speed
from .smoothing import kernel_derivative


@wp.func
def pair_acceleration(
    r: wp.vec3,
    dist: float,
    grad_w: wp.vec3,
    va: wp.vec3,
    vb: wp.vec3,
    vb_viscous: wp.vec3,
    rho_a: float,
    rho_b: float,
    p_a: float,
    p_b: float,
    prm: FluidParams,
):
    """Acceleration of particle a due to particle b, per unit mass of b (m^-1 s^-2 kg^-1 m^3...).

    The force of b on a is m_a m_b times this; the same call, arguments unchanged, gives the force
    of a on b with the opposite sign, which is how wall loads are computed (Newton's third law holds
    to rounding).
    """
    acc = -(p_a / (rho_a * rho_a) + p_b / (rho_b * rho_b)) * grad_w
    eps = 0.01 * prm.h * prm.h
    if prm.mu > 0.0:
        # Morris et al. (1997) laminar viscosity, the last term of paper eq. 9 with mu_a = mu_b.
        acc = acc + (2.0 * prm.mu * wp.dot(r, grad_w) / (rho_a * rho_b * (dist * dist + eps))) * (va - vb_viscous)
    if prm.alpha_av > 0.0:
        vr = wp.dot(va - vb, r)
        if vr < 0.0:
            mu_ab = prm.h * vr / (dist * dist + eps)
            c_mean = 0.5 * (sound_speed(rho_a, prm) + sound_speed(rho_b, prm))
            acc = acc + (prm.alpha_av * c_mean * mu_ab / (0.5 * (rho_a + rho_b))) * grad_w
    return acc


@wp.kernel
def continuity_and_momentum(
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
    accel: wp.array(dtype=wp.vec3),
    drho: wp.array(dtype=float),
):
    """d(u)/dt and d(rho)/dt of every fluid particle (thread i is fluid particle i)."""
    i = wp.tid()
    xi = x[i]
    vi = v[i]
    rho_i = rho[i]
    p_i = p[i]
    a = prm.gravity
    d = float(0.0)
    diffusion = float(0.0)
    support2 = prm.support * prm.support
    eps = 0.01 * prm.h * prm.h
    # Fourtakas et al. (2019): diffuse only the non-hydrostatic part of the density.
    hydro = prm.rho0 / (prm.c0 * prm.c0)

    query = wp.hash_grid_query(grid, xi, prm.support)
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j == i:
            continue
        r = xi - x[j]
        r2 = wp.dot(r, r)
        if r2 >= support2 or r2 < 1.0e-20:
            continue
        dist = wp.sqrt(r2)
        grad_w = r * (kernel_derivative(dist, prm.h, prm.kernel, prm.alpha) / dist)
        mj = mass[j]
        rho_j = rho[j]
        vj = v[j]
        vj_viscous = vj
        if kind[j] != FLUID:
            vj_viscous = wall_viscous_v[j - n_fluid]
        d += mj * wp.dot(vi - vj, grad_w)
        a += mj * pair_acceleration(r, dist, grad_w, vi, vj, vj_viscous, rho_i, rho_j, p_i, p[j], prm)
        if prm.delta > 0.0 and kind[j] == FLUID:
            drho_dyn = rho_i - rho_j - hydro * wp.dot(prm.gravity, r)
            diffusion += (mj / rho_j) * drho_dyn * wp.dot(r, grad_w) / (r2 + eps)

    accel[i] = a
    drho[i] = d + 2.0 * prm.delta * prm.h * prm.c0 * diffusion
