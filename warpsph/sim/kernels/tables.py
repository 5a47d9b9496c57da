"""A time table on the device: (q, q', q'') of a piecewise quintic polynomial in float64.

A table is ``n`` rows of six coefficients, row i holding q(t) = sum_k c[i, k] s^k with
s = (t - t0) / dt - i in [0, 1] (the quintic Hermite pieces that match q, q', q'' at both ends of
each interval, so q is C2). Several tables share one 2D array: a table is its first row and its
row count. Before the table q holds its first value at rest, after it its last value at rest.

The host builds the rows (:func:`warpsph.tables.hermite_rows`, for the motions' tables of
:mod:`warpsph.features.moving_walls.motion`); the NumPy twin of
:func:`evaluate_table` is :func:`warpsph.tables.evaluate_rows`.
"""

import warp as wp


@wp.func
def evaluate_table(rows: wp.array2d(dtype=wp.float64), first: int, n: int, t0: wp.float64, dt: wp.float64,
                   t: wp.float64):
    """(q, q', q'') at time t of the table of ``n`` rows from row ``first``, spacing ``dt`` from ``t0`` (s)."""
    u = (t - t0) / dt
    moving = wp.float64(1.0)
    i = int(0)
    s = wp.float64(0.0)
    if u < wp.float64(0.0):
        moving = wp.float64(0.0)
    elif u >= wp.float64(n):
        i = n - 1
        s = wp.float64(1.0)
        moving = wp.float64(0.0)
    else:
        i = wp.min(int(u), n - 1)
        s = u - wp.float64(i)
    r = first + i
    c0 = rows[r, 0]
    c1 = rows[r, 1]
    c2 = rows[r, 2]
    c3 = rows[r, 3]
    c4 = rows[r, 4]
    c5 = rows[r, 5]
    q = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
    dq = (c1 + s * (wp.float64(2.0) * c2 + s * (wp.float64(3.0) * c3 + s * (wp.float64(4.0) * c4
                                                                          + s * wp.float64(5.0) * c5)))) / dt
    ddq = (wp.float64(2.0) * c2 + s * (wp.float64(6.0) * c3 + s * (wp.float64(12.0) * c4
                                                                  + s * wp.float64(20.0) * c5))) / (dt * dt)
    return wp.vec3d(q, moving * dq, moving * ddq)
