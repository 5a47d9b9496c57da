"""Rigid bodies of wall particles in 2D (paper eqs. 11 to 15): sway, heave and roll.

A body's pose is q = (x_G, y_G, roll) and its velocity qd = (u_G, v_G, omega), float64. Each body
particle keeps its offset r0 from G in the body frame (the body upright, roll = 0). The body is
integrated with the same kick-drift-kick as the fluid, one force evaluation per step:

    drift_bodies        qd_half = qd + dt/2 qdd; q += dt qd_half; qd_pred = qd_half + dt/2 qdd
    place_body_walls    wall x, v, a from q, qd_pred and qdd (eq. 13 and its derivative)
    sum_body_loads      fixed-order float64 partial sums of eqs. 14 and 15 over chunks of particles
    drag_by_side_walls  (a body with side-wall friction) the fluid's drag, its reaction in more chunks
    body_accelerations  qdd = (F/M + g, J/I), zero on locked degrees of freedom
    kick_bodies         qd = qd_half + dt/2 qdd; first time of |roll| > pi/2

Bodies with a pin or external loads take the kernel :func:`loaded_body_accelerations` makes
instead of ``body_accelerations``: the same sums, plus the weight's moment about the pin and each
declared load, whose ``@wp.func`` is chosen when the kernel is generated (``wp.static``), so the
loads run inside the step (and its CUDA graph) and scenes without them run the plain kernel. A
load function has the signature

    load(l: int, t: float64, q: vec3d, qd: vec3d, gravity_y: float64,
         prm: array2d(float64), rows: array2d(float64)) -> vec4d

with ``l`` the load's row of ``prm`` (its parameters, then its table's first row, row count, t0
and dt in columns 4 to 7; the tables' rows in ``rows``), q and qd the body's pose and predicted
velocity at time t (the origin of its frame: G, or the pin; x in the body's own scene's frame,
also when the scene is a member of a batch), and it returns (F_x, F_y, moment
about the origin, added moment of inertia about the origin): N, N, N m, kg m^2, per metre in 2D.

The load sums run in a fixed order (each chunk in particle order, then the chunks in order), so a
run gives the same body motion bit for bit every time, on any device.
"""

import warp as wp

from ...sim.kernels.params import DT, FLUID, T
from ...sim.kernels.tables import evaluate_table


@wp.kernel
def drift_bodies(
    q_in: wp.array(dtype=wp.vec3d),
    qd_in: wp.array(dtype=wp.vec3d),
    qdd: wp.array(dtype=wp.vec3d),
    clock: wp.array(dtype=wp.float64),
    q_out: wp.array(dtype=wp.vec3d),
    qd_half: wp.array(dtype=wp.vec3d),
    qd_pred: wp.array(dtype=wp.vec3d),
):
    """First half kick and drift of body b; predicts its velocity at the step's end."""
    b = wp.tid()
    dt = clock[DT]
    half = wp.float64(0.5) * dt
    vh = qd_in[b] + half * qdd[b]
    q_out[b] = q_in[b] + dt * vh
    qd_half[b] = vh
    qd_pred[b] = vh + half * qdd[b]


@wp.kernel
def place_body_walls(
    body_r: wp.array(dtype=wp.vec3),
    body_of: wp.array(dtype=wp.int32),
    wall_index: wp.array(dtype=wp.int32),
    n_fluid: int,
    q: wp.array(dtype=wp.vec3d),
    qd: wp.array(dtype=wp.vec3d),
    qdd: wp.array(dtype=wp.vec3d),
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    v_eval: wp.array(dtype=wp.vec3),
    a: wp.array(dtype=wp.vec3),
):
    """Position, velocity (eq. 13) and acceleration of body particle k from its body's motion.

    The acceleration (translation + angular acceleration x r - omega^2 r) is what the Adami wall
    pressure needs; it uses the body's latest acceleration, as the fluid's drift does.
    """
    k = wp.tid()
    b = body_of[k]
    w = n_fluid + wall_index[k]
    qb = q[b]
    vb = qd[b]
    ab = qdd[b]
    th = qb[2]
    c = wp.cos(th)
    s = wp.sin(th)
    r0 = body_r[k]
    rx = c * wp.float64(r0[0]) - s * wp.float64(r0[1])
    ry = s * wp.float64(r0[0]) + c * wp.float64(r0[1])
    om = vb[2]
    al = ab[2]
    x[w] = wp.vec3(float(qb[0] + rx), float(qb[1] + ry), r0[2])
    vel = wp.vec3(float(vb[0] - om * ry), float(vb[1] + om * rx), 0.0)
    v[w] = vel
    v_eval[w] = vel
    a[w] = wp.vec3(float(ab[0] - al * ry - om * om * rx), float(ab[1] + al * rx - om * om * ry), 0.0)


@wp.kernel
def sum_body_loads(
    wall_force: wp.array(dtype=wp.vec3),
    x: wp.array(dtype=wp.vec3),
    n_fluid: int,
    wall_index: wp.array(dtype=wp.int32),
    body_start: wp.array(dtype=wp.int32),
    body_count: wp.array(dtype=wp.int32),
    q: wp.array(dtype=wp.vec3d),
    chunk: int,
    max_chunks: int,
    partial: wp.array(dtype=wp.vec3d),
):
    """Partial sums (F_x, F_y, J about G) of one chunk of one body's particles, in particle order."""
    tid = wp.tid()
    b = tid // max_chunks
    c = tid - b * max_chunks
    lo = c * chunk
    hi = wp.min(lo + chunk, body_count[b])
    gx = q[b][0]
    gy = q[b][1]
    acc = wp.vec3d(wp.float64(0.0), wp.float64(0.0), wp.float64(0.0))
    for k in range(lo, hi):
        w = wall_index[body_start[b] + k]
        f = wall_force[w]
        xw = x[n_fluid + w]
        fx = wp.float64(f[0])
        fy = wp.float64(f[1])
        rx = wp.float64(xw[0]) - gx
        ry = wp.float64(xw[1]) - gy
        acc = acc + wp.vec3d(fx, fy, rx * fy - ry * fx)
    partial[tid] = acc


@wp.kernel
def drag_by_side_walls(
    x: wp.array(dtype=wp.vec3),
    v_eval: wp.array(dtype=wp.vec3),
    mass: wp.array(dtype=float),
    n_fluid: int,
    b: int,
    kappa: wp.float64,
    share: wp.float64,
    q: wp.array(dtype=wp.vec3d),
    qd: wp.array(dtype=wp.vec3d),
    qdd: wp.array(dtype=wp.vec3d),
    chunk: int,
    first_slot: int,
    a: wp.array(dtype=wp.vec3),
    partial: wp.array(dtype=wp.vec3d),
):
    """The walls beside body b's 2D section drag one chunk of fluid particles, in particle order:
    a -= kappa (v - v_b(x)), with v_b the body's rigid velocity at x; with their share of the flow's
    inertia m_a = ``share`` > 0, a = (a - kappa (v - v_b) + m_a a_b(x)) / (1 + m_a) instead, a_b the
    body's rigid acceleration at x from ``qdd`` (the step before's). The reaction (F_x, F_y, J about
    the frame's origin) goes to the chunk's slot ``first_slot + chunk index`` of ``partial``, summed
    with the body's wall-particle chunks in a fixed order."""
    c = wp.tid()
    lo = c * chunk
    hi = wp.min(lo + chunk, n_fluid)
    qb = q[b]
    vb = qd[b]
    ab = qdd[b]
    one = wp.float64(1.0)
    acc = wp.vec3d(wp.float64(0.0), wp.float64(0.0), wp.float64(0.0))
    for i in range(lo, hi):
        rx = wp.float64(x[i][0]) - qb[0]
        ry = wp.float64(x[i][1]) - qb[1]
        dvx = wp.float64(v_eval[i][0]) - (vb[0] - vb[2] * ry)
        dvy = wp.float64(v_eval[i][1]) - (vb[1] + vb[2] * rx)
        if share > wp.float64(0.0):
            ax = wp.float64(a[i][0])
            ay = wp.float64(a[i][1])
            abx = ab[0] - ab[2] * ry - vb[2] * vb[2] * rx
            aby = ab[1] + ab[2] * rx - vb[2] * vb[2] * ry
            nx = (ax - kappa * dvx + share * abx) / (one + share)
            ny = (ay - kappa * dvy + share * aby) / (one + share)
            a[i] = wp.vec3(float(nx), float(ny), a[i][2])
            m = wp.float64(mass[i])
            fx = m * (ax - nx)
            fy = m * (ay - ny)
            acc = acc + wp.vec3d(fx, fy, rx * fy - ry * fx)
        else:
            a[i] = a[i] - wp.vec3(float(kappa * dvx), float(kappa * dvy), 0.0)
            m = wp.float64(mass[i]) * kappa
            acc = acc + wp.vec3d(m * dvx, m * dvy, m * (rx * dvy - ry * dvx))
    partial[first_slot + c] = acc


@wp.func
def fluid_load(partial: wp.array(dtype=wp.vec3d), max_chunks: int, b: int):
    """The fluid's load (F_x, F_y, J) on body b: its chunks' partial sums added in a fixed order."""
    f = wp.vec3d(wp.float64(0.0), wp.float64(0.0), wp.float64(0.0))
    for c in range(max_chunks):
        f = f + partial[b * max_chunks + c]
    return f


@wp.func
def held_or_free(free: wp.vec3d, t: wp.float64, release: wp.float64):
    """The free-DOF mask, or zeros while the body is held (t before its release time): a body
    starting at rest then stays exactly where the scene put it, its load still summed."""
    if t < release:
        return wp.vec3d(wp.float64(0.0), wp.float64(0.0), wp.float64(0.0))
    return free


@wp.kernel
def body_accelerations(
    partial: wp.array(dtype=wp.vec3d),
    max_chunks: int,
    mass: wp.array(dtype=wp.float64),
    inertia: wp.array(dtype=wp.float64),
    free: wp.array(dtype=wp.vec3d),
    gravity_y: wp.float64,
    clock: wp.array(dtype=wp.float64),
    release: wp.array(dtype=wp.float64),
    loads: wp.array(dtype=wp.vec3d),
    qdd: wp.array(dtype=wp.vec3d),
):
    """Fluid load of body b (chunks summed in order) and its acceleration (eqs. 11 and 12); none
    before the body's release time."""
    b = wp.tid()
    f = fluid_load(partial, max_chunks, b)
    loads[b] = f
    m = mass[b]
    fr = held_or_free(free[b], clock[T], release[b])
    qdd[b] = wp.vec3d(fr[0] * f[0] / m, fr[1] * (f[1] / m + gravity_y), fr[2] * f[2] / inertia[b])


@wp.kernel
def kick_bodies(
    qdd: wp.array(dtype=wp.vec3d),
    q: wp.array(dtype=wp.vec3d),
    clock: wp.array(dtype=wp.float64),
    qd: wp.array(dtype=wp.vec3d),
    capsize_time: wp.array(dtype=wp.float64),
):
    """Second half kick of body b; records the first time its roll passes 90 degrees."""
    b = wp.tid()
    qd[b] = qd[b] + (wp.float64(0.5) * clock[DT]) * qdd[b]
    if capsize_time[b] < wp.float64(0.0) and wp.abs(q[b][2]) > wp.float64(0.5 * wp.pi):
        capsize_time[b] = clock[T]


@wp.kernel
def add_wall_contact(
    grid: wp.uint64,
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    kind: wp.array(dtype=wp.int32),
    n_fluid: int,
    wall_index: wp.array(dtype=wp.int32),
    body_of: wp.array(dtype=wp.int32),
    owner: wp.array(dtype=wp.int32),
    reach: float,
    stiffness: float,
    damping: float,
    force: wp.array(dtype=wp.vec3),
):
    """Contact of body particle tid with the wall particles of other groups (floors, other bodies).

    Wall particles of two solids sit ``reach`` = dx apart when their faces touch; closer than that
    a body particle is pushed back by stiffness (reach - d) minus damping times the approach speed
    (never pulled), added to its entry of ``force`` before the body's loads are summed. Without it
    a hull rolling onto the floor of a shallow flume passes through it.
    """
    p = wp.tid()
    w = wall_index[p]
    i = n_fluid + w
    xi = x[i]
    vi = v[i]
    me = body_of[p]
    f = wp.vec3(0.0)
    for j in wp.hash_grid_query(grid, xi, reach):
        if kind[j] == FLUID or owner[j - n_fluid] == me:
            continue
        r = xi - x[j]
        d = wp.length(r)
        if d >= reach or d < 1.0e-12:
            continue
        n = r / d
        push = stiffness * (reach - d) - damping * wp.dot(vi - v[j], n)
        if push > 0.0:
            f += push * n
    force[w] = force[w] + f


@wp.func
def on_dof(dof: wp.float64, value: wp.float64):
    """(F_x, F_y, moment, 0) with ``value`` on degree of freedom ``dof`` (0 x, 1 y, 2 roll)."""
    d = int(dof)
    one = wp.float64(1.0)
    zero = wp.float64(0.0)
    return wp.vec4d(wp.where(d == 0, one, zero) * value, wp.where(d == 1, one, zero) * value,
                    wp.where(d == 2, one, zero) * value, zero)


@wp.func
def restoring_moment_load(l: int, t: wp.float64, q: wp.vec3d, qd: wp.vec3d, gravity_y: wp.float64,
                          prm: wp.array2d(dtype=wp.float64), rows: wp.array2d(dtype=wp.float64)):
    """M = -k sin(roll): a weight below the axis (k = g |S_G|, N m/rad)."""
    zero = wp.float64(0.0)
    return wp.vec4d(zero, zero, -prm[l, 0] * wp.sin(q[2]), zero)


@wp.func
def spring_load(l: int, t: wp.float64, q: wp.vec3d, qd: wp.vec3d, gravity_y: wp.float64,
                prm: wp.array2d(dtype=wp.float64), rows: wp.array2d(dtype=wp.float64)):
    """F = -k (q_d - rest) on degree of freedom d (params k, rest, d)."""
    d = int(prm[l, 2])
    return on_dof(prm[l, 2], -prm[l, 0] * (q[d] - prm[l, 1]))


@wp.func
def linear_damping_load(l: int, t: wp.float64, q: wp.vec3d, qd: wp.vec3d, gravity_y: wp.float64,
                        prm: wp.array2d(dtype=wp.float64), rows: wp.array2d(dtype=wp.float64)):
    """F = -c qd_d on degree of freedom d (params c, d)."""
    d = int(prm[l, 1])
    return on_dof(prm[l, 1], -prm[l, 0] * qd[d])


@wp.func
def dry_friction_load(l: int, t: wp.float64, q: wp.vec3d, qd: wp.vec3d, gravity_y: wp.float64,
                      prm: wp.array2d(dtype=wp.float64), rows: wp.array2d(dtype=wp.float64)):
    """F = -K tanh(qd_d / s): Coulomb friction K with its sign smoothed over rates below s (params K, s, d)."""
    d = int(prm[l, 2])
    return on_dof(prm[l, 2], -prm[l, 0] * wp.tanh(qd[d] / prm[l, 1]))


@wp.func
def moving_mass_load(l: int, t: wp.float64, q: wp.vec3d, qd: wp.vec3d, gravity_y: wp.float64,
                     prm: wp.array2d(dtype=wp.float64), rows: wp.array2d(dtype=wp.float64)):
    """A point mass m at xi(t) on a rail through the pin along the body's x axis.

    Its inertia m xi^2 joins the body's; the rate of that inertia gives -2 m xi xi' roll', and its
    weight the moment m g_y xi cos(roll). Its push along the rail passes through the pin: no moment.
    """
    m = prm[l, 0]
    s = evaluate_table(rows, int(prm[l, 4]), int(prm[l, 5]), prm[l, 6], prm[l, 7], t)
    xi = s[0]
    moment = -wp.float64(2.0) * m * xi * s[1] * qd[2] + m * gravity_y * xi * wp.cos(q[2])
    zero = wp.float64(0.0)
    return wp.vec4d(zero, zero, moment, m * xi * xi)


_LOADED = {}


def loaded_body_accelerations(functions: tuple) -> wp.Kernel:
    """The acceleration kernel of bodies with pins or loads; ``functions`` the distinct load
    functions, in the order of the load table's groups (one kernel per tuple, cached)."""
    key = tuple(f.key if hasattr(f, "key") else str(f) for f in functions)
    if key in _LOADED:
        return _LOADED[key]
    n_functions = len(functions)

    @wp.kernel(module="unique")
    def loaded_accelerations(
        partial: wp.array(dtype=wp.vec3d),
        max_chunks: int,
        mass: wp.array(dtype=wp.float64),
        inertia: wp.array(dtype=wp.float64),
        free: wp.array(dtype=wp.vec3d),
        cog_offset: wp.array(dtype=wp.vec2d),
        frame_x: wp.array(dtype=wp.float64),
        gravity_y: wp.float64,
        clock: wp.array(dtype=wp.float64),
        q: wp.array(dtype=wp.vec3d),
        qd: wp.array(dtype=wp.vec3d),
        release: wp.array(dtype=wp.float64),
        load_body: wp.array(dtype=wp.int32),
        group_first: wp.array(dtype=wp.int32),
        group_count: wp.array(dtype=wp.int32),
        prm: wp.array2d(dtype=wp.float64),
        rows: wp.array2d(dtype=wp.float64),
        loads: wp.array(dtype=wp.vec3d),
        external: wp.array(dtype=wp.vec4d),
        qdd: wp.array(dtype=wp.vec3d),
    ):
        b = wp.tid()
        f = fluid_load(partial, max_chunks, b)
        loads[b] = f
        m = mass[b]
        qb = q[b]
        vb = qd[b]
        r = cog_offset[b]
        # the weight at G about the frame's origin (zero for a free body, whose origin is G)
        arm_x = wp.cos(qb[2]) * r[0] - wp.sin(qb[2]) * r[1]
        zero = wp.float64(0.0)
        ext = wp.vec4d(zero, zero, m * gravity_y * arm_x, zero)
        t = clock[T]
        # the loads see the pose in the body's own scene's frame (a batch member sits frame_x along x)
        q_own = wp.vec3d(qb[0] - frame_x[b], qb[1], qb[2])
        for k in range(wp.static(n_functions)):
            first = group_first[k]
            for l in range(first, first + group_count[k]):
                if load_body[l] == b:
                    ext = ext + wp.static(functions[k])(l, t, q_own, vb, gravity_y, prm, rows)
        external[b] = ext
        fr = held_or_free(free[b], t, release[b])
        qdd[b] = wp.vec3d(fr[0] * (f[0] + ext[0]) / m, fr[1] * ((f[1] + ext[1]) / m + gravity_y),
                          fr[2] * (f[2] + ext[2]) / (inertia[b] + ext[3]))

    _LOADED[key] = loaded_accelerations
    return loaded_accelerations


@wp.kernel
def advance_clock(clock: wp.array(dtype=wp.float64)):
    """t += dt (the bodies integrated without a fluid: :func:`warpsph.features.rigid.without_fluid.integrate`)."""
    clock[T] = clock[T] + clock[DT]
