"""Time tables on the host: the NumPy side of :mod:`warpsph.sim.kernels.tables` (no Warp code).

A table is ``n`` rows of six coefficients, row i holding q(t) = sum_k c[i, k] s^k with
s = (t - t0) / dt - i in [0, 1]: the quintic Hermite pieces that match q, q', q'' at both ends of
each interval, so that q is C2 and the device reads the rates a record's motion or a moving mass
needs without differencing samples. Before the table q holds its first value at rest, from its
end on its last value at rest. The motions of :mod:`warpsph.features.moving_walls.motion` and the
loads of :mod:`warpsph.features.rigid.loads` build their tables here.
"""

from __future__ import annotations

import numpy as np


def hermite_rows(q, dq, ddq, dt: float) -> np.ndarray:
    """(n - 1, 6) rows of the quintic pieces matching (q, q', q'') at n nodes ``dt`` apart."""
    q, dq, ddq = (np.asarray(a, dtype=float) for a in (q, dq, ddq))
    q0, q1 = q[:-1], q[1:]
    d0, d1 = dt * dq[:-1], dt * dq[1:]
    a0, a1 = dt * dt * ddq[:-1], dt * dt * ddq[1:]
    step = q1 - q0
    c3 = 10.0 * step - 6.0 * d0 - 4.0 * d1 - 1.5 * a0 + 0.5 * a1
    c4 = -15.0 * step + 8.0 * d0 + 7.0 * d1 + 1.5 * a0 - a1
    c5 = 6.0 * step - 3.0 * d0 - 3.0 * d1 - 0.5 * a0 + 0.5 * a1
    return np.stack([q0, d0, 0.5 * a0, c3, c4, c5], axis=1)


def evaluate_rows(rows: np.ndarray, t0: float, dt: float, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, q', q'') at times ``t``: the twin of :func:`warpsph.sim.kernels.tables.evaluate_table`."""
    t = np.asarray(t, dtype=float)
    n = rows.shape[0]
    u = (t - t0) / dt
    before, after = u < 0, u >= n
    i = np.clip(np.floor(u).astype(np.int64), 0, n - 1)
    s = np.where(before, 0.0, np.where(after, 1.0, u - i))
    c = rows[i]
    q = c[..., 0] + s * (c[..., 1] + s * (c[..., 2] + s * (c[..., 3] + s * (c[..., 4] + s * c[..., 5]))))
    dq = (c[..., 1] + s * (2 * c[..., 2] + s * (3 * c[..., 3] + s * (4 * c[..., 4] + s * 5 * c[..., 5])))) / dt
    ddq = (2 * c[..., 2] + s * (6 * c[..., 3] + s * (12 * c[..., 4] + s * 20 * c[..., 5]))) / (dt * dt)
    rest = before | after
    return q, np.where(rest, 0.0, dq), np.where(rest, 0.0, ddq)
