"""External loads on a rigid body, declared in the scene: ``add_rigid_body(..., loads=[...])``.

Each function returns a :class:`warpsph.scene.bodies.BodyLoad` (host data); the device evaluates
its ``@wp.func`` (:mod:`.kernels`) in the body-acceleration kernel, inside the step and its CUDA
graph. Values are per metre of length in 2D, like the body's mass and inertia (divide a 3D
experiment's constants by the width the 2D section stands for). Angles in rad, ``dof`` one of
"x" (sway, N), "y" (heave, N), "roll" (N m, counter-clockwise positive, about G, or about the pin
of a pinned body).

- :func:`restoring_moment`: M = -k sin(roll), a weight hung below the axis (k = g |S_G|);
- :func:`spring`: F = -k (q - rest) on one degree of freedom;
- :func:`linear_damping`: F = -c q';
- :func:`dry_friction`: F = -K tanh(q' / s), Coulomb friction with its sign smoothed below |q'| = s;
- :func:`moving_mass`: a mass on a rail through the pin moved by a record xi(t): inertia m xi^2,
  moment -2 m xi xi' roll' + m g_y xi cos(roll) (g_y = -g);
- :func:`custom`: a ``@wp.func`` of your own (a mooring line, a motor), with the signature given in
  :mod:`.kernels`, and up to four parameters: no change to the solver.
"""

from __future__ import annotations

import math

import numpy as np

from ...scene.bodies import LOAD_PARAMS, BodyLoad
from ...tables import evaluate_rows, hermite_rows  # noqa: F401 (evaluate_rows: the twin, named here for users)

_FUNCS = "warpsph.features.rigid.kernels"
_DOF = {"x": 0, "y": 1, "roll": 2}


def _finite(name, value, *, positive=False, nonneg=False):
    if not (isinstance(value, (int, float, np.floating, np.integer)) and math.isfinite(value)):
        raise ValueError(f"{name}={value!r} must be a finite number")
    if positive and not value > 0:
        raise ValueError(f"{name}={value!r} must be positive")
    if nonneg and value < 0:
        raise ValueError(f"{name}={value!r} must not be negative")
    return float(value)


def _dof(dof):
    if dof not in _DOF:
        raise ValueError(f"dof={dof!r} must be one of {tuple(_DOF)}")
    return float(_DOF[dof])


def restoring_moment(stiffness: float) -> BodyLoad:
    """M = -``stiffness`` sin(roll) (N m per rad, per metre): a weight below the roll axis."""
    k = _finite("stiffness", stiffness, nonneg=True)
    return BodyLoad("restoring_moment", (k,), f"{_FUNCS}:restoring_moment_load", label=f"restoring {k:g} N m")


def spring(stiffness: float, *, rest: float = 0.0, dof: str = "roll") -> BodyLoad:
    """F = -``stiffness`` (q - ``rest``) on ``dof`` (N/m or N m/rad, per metre; rest in m or rad)."""
    k = _finite("stiffness", stiffness, nonneg=True)
    return BodyLoad("spring", (k, _finite("rest", rest), _dof(dof)), f"{_FUNCS}:spring_load",
                    label=f"spring {k:g} on {dof}")


def linear_damping(coefficient: float, *, dof: str = "roll") -> BodyLoad:
    """F = -``coefficient`` q' on ``dof`` (N s/m or N m s/rad, per metre)."""
    c = _finite("coefficient", coefficient, nonneg=True)
    return BodyLoad("linear_damping", (c, _dof(dof)), f"{_FUNCS}:linear_damping_load", label=f"damping {c:g} on {dof}")


def dry_friction(force: float, *, smoothing: float = 1.0e-3, dof: str = "roll") -> BodyLoad:
    """F = -``force`` tanh(q' / ``smoothing``) on ``dof``: Coulomb friction (N or N m, per metre)
    whose sign is smoothed over rates below ``smoothing`` (m/s or rad/s), so the step stays smooth."""
    k = _finite("force", force, nonneg=True)
    s = _finite("smoothing", smoothing, positive=True)
    return BodyLoad("dry_friction", (k, s, _dof(dof)), f"{_FUNCS}:dry_friction_load", label=f"dry friction {k:g}")


def custom(function: str, params=(), *, label: str = "") -> BodyLoad:
    """A load of your own: ``function`` the "package.module:name" of a ``@wp.func`` with the
    signature of :mod:`.kernels` (it reads its ``params`` from ``prm[l, 0..3]``)."""
    if not isinstance(function, str) or ":" not in function:
        raise ValueError(f"function={function!r} must name a @wp.func as 'package.module:name'")
    params = tuple(params)
    if len(params) > LOAD_PARAMS:
        raise ValueError(f"params={params!r}: at most {LOAD_PARAMS} parameters")
    for k, v in enumerate(params):
        _finite(f"params[{k}]", v)
    return BodyLoad("custom", tuple(float(v) for v in params), function, label=label or function)


def moving_mass(mass: float, times, xi, *, dxi=None, ddxi=None, table_dt: float | None = None,
                source: str = "record") -> BodyLoad:
    """A point ``mass`` (kg per metre) on a rail through the pin, along the body's x axis, at
    ``xi`` (m) at ``times`` (s): a measured record.

    With ``dxi`` and ``ddxi`` (m/s, m/s^2, e.g. a record smoothed by its authors, at evenly spaced
    times) the table takes them as they are; without, a quintic spline interpolates ``xi`` and
    gives them, sampled every ``table_dt`` (default the median sample spacing). The pinned body
    only: its weight's moment and inertia are taken about the pin.
    """
    from scipy.interpolate import make_interp_spline

    m = _finite("mass", mass, positive=True)
    t = np.asarray(times, dtype=float).ravel()
    q = np.asarray(xi, dtype=float).ravel()
    if t.shape != q.shape or t.size < 6:
        raise ValueError(f"times ({t.size}) and xi ({q.size}) must have the same length, at least 6 samples")
    for name, arr in (("times", t), ("xi", q)):
        if not np.all(np.isfinite(arr)):
            j = int(np.argmax(~np.isfinite(arr)))
            raise ValueError(f"{name} of the moving mass holds NaN or infinite values (the first at index {j}) "
                             f"({source})")
    steps = np.diff(t)
    if not np.all(steps > 0):
        raise ValueError(f"times of the moving mass must rise strictly ({source})")
    if (dxi is None) != (ddxi is None):
        raise ValueError("give both dxi and ddxi, or neither (a spline then gives them)")
    if dxi is not None:
        dq = np.asarray(dxi, dtype=float).ravel()
        ddq = np.asarray(ddxi, dtype=float).ravel()
        if dq.shape != t.shape or ddq.shape != t.shape or not (np.all(np.isfinite(dq)) and np.all(np.isfinite(ddq))):
            raise ValueError(f"dxi and ddxi must be finite, one per sample of times ({t.size}) ({source})")
        h = (t[-1] - t[0]) / (t.size - 1)
        if np.max(np.abs(steps - h)) > 1e-6 * h + 1e-12:
            raise ValueError(f"with dxi and ddxi the times must be evenly spaced ({source}); leave them out and a "
                             "spline resamples the record")
        nodes, vals = t, (q, dq, ddq)
    else:
        h = float(np.median(steps)) if table_dt is None else _finite("table_dt", table_dt, positive=True)
        n = max(int(math.ceil((t[-1] - t[0]) / h - 1e-9)), 1)
        nodes = t[0] + (t[-1] - t[0]) * np.arange(n + 1) / n
        h = (t[-1] - t[0]) / n
        spline = make_interp_spline(t, q, k=5)
        vals = tuple(np.asarray(spline(nodes, nu), dtype=float) for nu in (0, 1, 2))
    rows = hermite_rows(*vals, h)
    return BodyLoad("moving_mass", (m,), f"{_FUNCS}:moving_mass_load", rows=rows, t0=float(nodes[0]), dt=float(h),
                    end=float(nodes[-1]), label=f"moving mass {m:g} kg ({source})")
