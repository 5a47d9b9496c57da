"""Prescribed rigid motion of wall particles: rotation about a pivot, translation along a direction.

:func:`rotate_walls` (the sloshing tank, the ballast flap, a rolled tank) and :func:`translate_walls`
(a piston) take the coordinate from a :class:`MotionParams` (a formula or a table of quintic pieces,
:mod:`.motion`), evaluated in float64.
Velocity and acceleration of every wall particle come from the motion's own q', q'', not from
finite differences, as the Adami wall pressure needs the wall's acceleration.
"""

import warp as wp

from ...sim.kernels.params import T
from ...sim.kernels.tables import evaluate_table


HARMONIC = wp.constant(0)
TABLE = wp.constant(1)


@wp.struct
class MotionParams:
    """A :class:`warpsph.features.moving_walls.motion.Motion` on the device."""

    kind: int
    """0: harmonic formula, 1: table."""
    amplitude: wp.float64
    omega: wp.float64
    phase: wp.float64
    amplitude2: wp.float64
    phase2: wp.float64
    ramp_time: wp.float64
    start: wp.float64
    """Time (s) before which a formula's q = 0 at rest; it runs in t - start after it."""
    t0: wp.float64
    """Time of the table's first node (s)."""
    dt: wp.float64
    """Spacing of the table's nodes (s)."""
    coefficients: wp.array2d(dtype=wp.float64)
    """(n, 6): interval i holds q = sum_k c[i, k] s^k, s in [0, 1] (a (1, 6) placeholder for a formula)."""


@wp.func
def harmonic_state(t: wp.float64, m: MotionParams):
    """(q, q', q'') of q = r a1 sin(w t + p1) + r^2 a2 sin(2 w t + p2) (see motion.py)."""
    one = wp.float64(1.0)
    zero = wp.float64(0.0)
    half = wp.float64(0.5)
    two = wp.float64(2.0)
    r = one
    dr = zero
    ddr = zero
    if m.ramp_time > zero and t < m.ramp_time:
        k = wp.float64(wp.pi) / m.ramp_time
        r = half * (one - wp.cos(k * t))
        dr = half * k * wp.sin(k * t)
        ddr = half * k * k * wp.cos(k * t)
    w = m.omega
    s1 = wp.sin(w * t + m.phase)
    c1 = wp.cos(w * t + m.phase)
    s2 = wp.sin(two * w * t + m.phase2)
    c2 = wp.cos(two * w * t + m.phase2)
    R = r * r
    dR = two * r * dr
    ddR = two * (dr * dr + r * ddr)
    a1 = m.amplitude
    a2 = m.amplitude2
    q = a1 * r * s1 + a2 * R * s2
    dq = a1 * (dr * s1 + r * w * c1) + a2 * (dR * s2 + two * w * R * c2)
    ddq = a1 * (ddr * s1 + two * dr * w * c1 - r * w * w * s1) + a2 * (
        ddR * s2 + wp.float64(4.0) * w * dR * c2 - wp.float64(4.0) * w * w * R * s2)
    return wp.vec3d(q, dq, ddq)


@wp.func
def table_state(t: wp.float64, m: MotionParams):
    """(q, q', q'') of the quintic piece holding t; the end values at rest outside the table."""
    return evaluate_table(m.coefficients, 0, m.coefficients.shape[0], m.t0, m.dt, t)


@wp.func
def motion_state(t: wp.float64, m: MotionParams):
    """(q, q', q'') of the motion at time t, in float64."""
    if m.kind == TABLE:
        return table_state(t, m)
    if t < m.start:
        return wp.vec3d(wp.float64(0.0), wp.float64(0.0), wp.float64(0.0))
    return harmonic_state(t - m.start, m)


@wp.kernel
def rotate_walls(
    body_r: wp.array(dtype=wp.vec3),
    first: int,
    pivot: wp.vec3,
    motion: MotionParams,
    clock: wp.array(dtype=wp.float64),
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    v_eval: wp.array(dtype=wp.vec3),
    a: wp.array(dtype=wp.vec3),
):
    """Position, velocity and acceleration of wall particle first + tid at the clock's time, rotated
    about ``pivot`` by the angle (rad, counter-clockwise) of ``motion``.

    ``body_r`` is the particle's offset from the pivot at angle 0. The angle and its rates are
    evaluated in float64 (a tank's angle over many periods keeps its phase), the rotation in float32.
    """
    k = wp.tid()
    w = first + k
    ang = motion_state(clock[T], motion)
    th = float(ang[0])
    dth = float(ang[1])
    ddth = float(ang[2])
    r0 = body_r[k]
    c = wp.cos(th)
    s = wp.sin(th)
    r = wp.vec3(c * r0[0] - s * r0[1], s * r0[0] + c * r0[1], r0[2])
    vel = wp.vec3(-dth * r[1], dth * r[0], 0.0)
    acc = wp.vec3(-ddth * r[1] - dth * dth * r[0], ddth * r[0] - dth * dth * r[1], 0.0)
    x[w] = pivot + r
    v[w] = vel
    v_eval[w] = vel
    a[w] = acc


@wp.kernel
def translate_walls(
    x0: wp.array(dtype=wp.vec3),
    first: int,
    direction: wp.vec3,
    motion: MotionParams,
    clock: wp.array(dtype=wp.float64),
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    v_eval: wp.array(dtype=wp.vec3),
    a: wp.array(dtype=wp.vec3),
):
    """Wall particle first + tid at x0 + q d, velocity q' d, acceleration q'' d (d a unit vector)."""
    k = wp.tid()
    w = first + k
    st = motion_state(clock[T], motion)
    vel = float(st[1]) * direction
    x[w] = x0[k] + float(st[0]) * direction
    v[w] = vel
    v_eval[w] = vel
    a[w] = float(st[2]) * direction


@wp.kernel
def drag_by_side_walls(
    x: wp.array(dtype=wp.vec3),
    v_eval: wp.array(dtype=wp.vec3),
    pivot: wp.vec3,
    motion: MotionParams,
    clock: wp.array(dtype=wp.float64),
    kappa: float,
    a: wp.array(dtype=wp.vec3),
):
    """The walls beside a rotating tank's 2D section drag fluid particle tid towards the tank's
    rigid velocity at its place: a -= kappa (v - theta' e_z x (x - pivot)). The tank's motion is
    prescribed, so the reaction changes nothing in the run (the moment series adds it)."""
    i = wp.tid()
    dth = float(motion_state(clock[T], motion)[1])
    r = x[i] - pivot
    v_wall = wp.vec3(-dth * r[1], dth * r[0], 0.0)
    a[i] = a[i] - kappa * (v_eval[i] - v_wall)
