"""Time integration: kick-drift-kick (velocity Verlet) with the time step chosen on the device.

One force evaluation per step. ``clock`` is a float64 array on the device:
``[t, dt of the step in progress, dt for the next step, output target time, smallest stable dt
since the last health check]``. The host
sets the target between blocks of steps; every kernel reads dt from the clock, so a block of steps
runs (and is captured as a CUDA graph) without the host ever seeing dt.
"""

import warp as wp

from .params import DT, DT_MIN, DT_NEXT, T, T_TARGET, FluidParams, pressure_from_density, sound_speed


@wp.kernel
def begin_step(clock: wp.array(dtype=wp.float64), steps: wp.array(dtype=wp.int32)):
    """Clip the stable dt to the output target and advance the clock to the end of the step.

    A step that reaches the target lands on it exactly; once there, steps have dt = 0 and change
    nothing, so that a block of steps may overshoot the target harmlessly.
    """
    t = clock[T]
    target = clock[T_TARGET]
    dt = clock[DT_NEXT]
    t_new = t + dt
    if dt >= target - t:
        dt = wp.max(target - t, wp.float64(0.0))
        t_new = wp.max(target, t)
    clock[DT] = dt
    clock[T] = t_new
    if dt > wp.float64(0.0):
        steps[0] = steps[0] + 1


@wp.kernel
def set_target(clock: wp.array(dtype=wp.float64), target: wp.float64):
    """Set the time at which the next block of steps must stop (an output time)."""
    clock[T_TARGET] = target


@wp.kernel
def equation_of_state(rho: wp.array(dtype=float), prm: FluidParams, p: wp.array(dtype=float)):
    """Pressure of particle i from its density."""
    i = wp.tid()
    p[i] = pressure_from_density(rho[i], prm)


@wp.func
def drift(x: wp.vec3, x_lo: wp.vec3, step: wp.vec3):
    """(x, x_lo) after adding ``step`` to the position x + x_lo, compensated (Knuth's TwoSum per
    component): x holds the float32 sum, x_lo what it could not hold, so that steps far below x's
    spacing add up instead of being rounded away."""
    d = step + x_lo
    s = x + d
    xs = s - d
    ds = s - xs
    lo = (x - xs) + (d - ds)
    return s, lo


@wp.kernel
def kick_drift(
    x_in: wp.array(dtype=wp.vec3),
    x_lo_in: wp.array(dtype=wp.vec3),
    v_in: wp.array(dtype=wp.vec3),
    rho_in: wp.array(dtype=float),
    a_in: wp.array(dtype=wp.vec3),
    drho_in: wp.array(dtype=float),
    clock: wp.array(dtype=wp.float64),
    prm: FluidParams,
    x_out: wp.array(dtype=wp.vec3),
    x_lo_out: wp.array(dtype=wp.vec3),
    v_half: wp.array(dtype=wp.vec3),
    rho_half: wp.array(dtype=float),
    v_eval: wp.array(dtype=wp.vec3),
    rho_eval: wp.array(dtype=float),
    p: wp.array(dtype=float),
    first: int,
):
    """First half kick and full drift of fluid particle i = first + tid (compensated, :func:`drift`);
    predicts v and rho at the step's end."""
    i = first + wp.tid()
    dt = float(clock[DT])
    a = a_in[i]
    vh = v_in[i] + (0.5 * dt) * a
    x_new, lo_new = drift(x_in[i], x_lo_in[i], dt * vh)
    x_out[i] = x_new
    x_lo_out[i] = lo_new
    v_half[i] = vh
    v_eval[i] = vh + (0.5 * dt) * a
    rh = rho_in[i] + (0.5 * dt) * drho_in[i]
    rho_half[i] = rh
    re = rh + (0.5 * dt) * drho_in[i]
    rho_eval[i] = re
    p[i] = pressure_from_density(re, prm)


@wp.func
def kick_particle(i: int, dt: float, a: wp.array(dtype=wp.vec3), drho: wp.array(dtype=float), prm: FluidParams,
                  v: wp.array(dtype=wp.vec3), rho: wp.array(dtype=float)):
    """Second half kick of fluid particle i; its signal speed c + |u| (m/s) and |a| (m/s^2)."""
    vn = v[i] + (0.5 * dt) * a[i]
    rn = rho[i] + (0.5 * dt) * drho[i]
    v[i] = vn
    rho[i] = rn
    return wp.vec2(sound_speed(rn, prm) + wp.length(vn), wp.length(a[i]))


KICK_TILE = wp.constant(256)
"""Fluid particles per tile of the tiled kick (its block_dim)."""


def _kick(tiled: bool) -> wp.Kernel:
    @wp.kernel(name="kick_tiled" if tiled else "kick", module=__name__)
    def kernel(
        a: wp.array(dtype=wp.vec3),
        drho: wp.array(dtype=float),
        clock: wp.array(dtype=wp.float64),
        prm: FluidParams,
        n_fluid: int,
        v: wp.array(dtype=wp.vec3),
        rho: wp.array(dtype=float),
        maxima: wp.array(dtype=float),
        first: int,
    ):
        dt = float(clock[DT])
        if wp.static(tiled):
            # the maxima reduced per tile first: millions of atomics on the same two addresses
            # serialise on a GPU, one per tile do not
            tile, lane = wp.tid()
            m = wp.vec2(0.0)
            k = lane
            while k < KICK_TILE:
                i = first + tile * KICK_TILE + k
                if i < n_fluid:
                    m = wp.max(m, kick_particle(i, dt, a, drho, prm, v, rho))
                k += wp.block_dim()
            speed = wp.tile_max(wp.tile(m[0]))
            acc = wp.tile_max(wp.tile(m[1]))
            if lane == 0:
                wp.atomic_max(maxima, 0, speed[0])
                wp.atomic_max(maxima, 1, acc[0])
        else:
            m = kick_particle(first + wp.tid(), dt, a, drho, prm, v, rho)
            wp.atomic_max(maxima, 0, m[0])
            wp.atomic_max(maxima, 1, m[1])

    return kernel


kick = _kick(False)
"""Second half kick of fluid particle first + tid (dim = n_fluid, or a thread's part of it); records the
largest signal speed c + |u| in maxima[0] and acceleration in maxima[1]."""
kick_tiled = _kick(True)
""":data:`kick` over tiles of KICK_TILE fluid particles (``wp.launch_tiled``, dim = [tiles],
block_dim = KICK_TILE); the same maxima. For CUDA: on the CPU the plain kick serves."""


@wp.kernel
def fold_maxima(part: wp.array(dtype=float), maxima: wp.array(dtype=float)):
    """Fold one thread's kick maxima into the step's and reset them (the maximum is the same in any order)."""
    maxima[0] = wp.max(maxima[0], part[0])
    maxima[1] = wp.max(maxima[1], part[1])
    part[0] = 0.0
    part[1] = 0.0


@wp.kernel
def stable_time_step(
    maxima: wp.array(dtype=float),
    prm: FluidParams,
    cfl: float,
    dt_max: float,
    dt_fixed: float,
    clock: wp.array(dtype=wp.float64),
):
    """dt = min(CFL h / (c + |u|), 0.25 sqrt(h / |a|), 0.125 h^2 / nu, dt_max); resets the maxima.

    With ``dt_fixed`` > 0 the next step takes dt_fixed instead; either way clock[4] keeps the
    smallest stable dt computed since the health checks last reset it.
    """
    dt = dt_max
    if maxima[0] > 0.0:
        dt = wp.min(dt, cfl * prm.h / maxima[0])
    if maxima[1] > 0.0:
        dt = wp.min(dt, 0.25 * wp.sqrt(prm.h / maxima[1]))
    if prm.mu > 0.0:
        dt = wp.min(dt, 0.125 * prm.h * prm.h * prm.rho0 / prm.mu)
    clock[DT_MIN] = wp.min(clock[DT_MIN], wp.float64(dt))
    if dt_fixed > 0.0:
        dt = dt_fixed
    clock[DT_NEXT] = wp.float64(dt)
    maxima[0] = 0.0
    maxima[1] = 0.0
