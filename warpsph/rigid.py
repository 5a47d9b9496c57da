"""Free rigid bodies made of wall particles: hulls, boxes, with ballast tanks inside (paper sec. 2.3).

A scene declares a body with :meth:`warpsph.SceneBuilder.add_rigid_body`; the solver imports this
module only then. Mass, centre of gravity G and moment of inertia about G are the user's, not
derived from the particles (the paper prescribes them for its ship). The fluid load is summed over
the body's particles (eqs. 14 and 15) every step in float64 and in a fixed order; gravity acts on
the body's own mass only (ballast water is fluid and loads the body through its tank walls).

Integration follows the fluid's kick-drift-kick (see :mod:`warpsph.kernels.rigid`):

    begin_step     half kick with the last acceleration, drift of the pose (state_out.body_q),
                   half-step velocity in state_out.body_qd, predicted end-of-step velocity
    kinematics     wall particles' x, v (and v_eval), a from the predicted motion
    after_forces   fluid load and new accelerations (locked degrees of freedom stay at zero)
    end_step       second half kick, capsize watch (|roll| > pi/2)

Series per body NAME: ``NAME.x``, ``NAME.y`` (m, position of G), ``NAME.roll`` (rad, CCW positive,
0 upright), ``NAME.omega`` (rad/s), ``NAME.fx``, ``NAME.fy`` (N per metre in 2D) and
``NAME.moment`` (N m per metre, about G, CCW positive): the fluid's load at the last evaluation.
The body marked ``primary`` also gives ``roll``, ``heave`` (y_G - y_G(0)) and ``sway``
(x_G - x_G(0)), and sets ``Result.capsized_at``.
"""

from __future__ import annotations

import math

import numpy as np
import warp as wp

from . import geometry
from .kernels import rigid as rigid_kernels
from .solver import Component

DOFS = ("x", "y", "roll")
"""Degrees of freedom of a 2D body: sway (x), heave (y), roll (about z)."""

LOAD_CHUNK = 64
"""Particles per partial sum of the body loads (fixed-order two-level reduction)."""


def _rotate(p: np.ndarray, centre: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    d = p - centre
    return centre + np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], axis=1)


def body_particles(polylines, dx: float, thickness, side, cog, roll: float = 0.0):
    """Wall particles of a body given upright by its polylines, placed at ``roll`` about ``cog``.

    ``thickness`` and ``side`` are one value or one per polyline (see :func:`geometry.polyline_walls`).
    Returns (positions (n, 2) at the initial pose, volumes (n,), body-frame offsets from G (n, 2),
    solid pieces at the initial pose, outlines of the closed polylines at the initial pose).
    """
    if isinstance(polylines, np.ndarray) and polylines.ndim == 2:
        polylines = [polylines]
    lines = [np.asarray(p, dtype=float) for p in polylines]
    if not lines:
        raise ValueError("polylines=[] must hold at least one polyline of (x, y) points")
    for k, p in enumerate(lines):
        if p.ndim != 2 or p.shape[1] != 2 or len(p) < 2:
            raise ValueError(f"polylines[{k}] must be a sequence of at least two (x, y) points")
    n = len(lines)
    thick = list(thickness) if isinstance(thickness, (list, tuple, np.ndarray)) else [thickness] * n
    sides = list(side) if isinstance(side, (list, tuple)) else [side] * n
    if len(thick) != n or len(sides) != n:
        raise ValueError(f"thickness and side must be one value or one per polyline ({n} polylines)")
    for t in thick:
        if not (t is not None and np.isfinite(t) and t > 0):
            raise ValueError(f"thickness={t!r} must be a positive wall thickness in metres")
    cog = np.asarray(cog, dtype=float).ravel()
    if cog.shape != (2,) or not np.all(np.isfinite(cog)):
        raise ValueError(f"cog={cog.tolist()} must be a finite 2D point (x, y)")
    pts, pieces, outlines = [], [], []
    for p, t, sd in zip(lines, thick, sides):
        q, _ = geometry.polyline_walls(p, dx, t, sd)
        pts.append(q)
        pieces.extend(geometry.polyline_pieces(p, t, sd))
        if np.allclose(p[0], p[-1]) and len(p) >= 4:
            outlines.append(p)
    pts = geometry.remove_duplicates(np.concatenate(pts), 0.6 * dx)
    offsets = pts - cog
    placed = _rotate(pts, cog, roll)
    pieces = [_rotate(pc, cog, roll) for pc in pieces]
    outlines = [_rotate(o, cog, roll) for o in outlines]
    return placed, np.full(len(placed), dx * dx), offsets, pieces, outlines


def displaced_fluid(fluid_x: np.ndarray, wall_x: np.ndarray, outlines, clearance: float) -> np.ndarray:
    """Mask of fluid points inside a closed outline or nearer than ``clearance`` to a wall particle."""
    from matplotlib.path import Path
    from scipy.spatial import cKDTree

    hit = np.zeros(len(fluid_x), bool)
    for o in outlines:
        hit |= Path(o).contains_points(fluid_x[:, :2])
    if len(wall_x):
        dist, _ = cKDTree(wall_x[:, :2]).query(fluid_x[:, :2], k=1)
        hit |= dist < clearance
    return hit


def check_body(name, mass, inertia, dofs):
    """Validate the user's body constants; returns the lock mask (1 free, 0 locked) per DOF."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"name={name!r} must be a non-empty string (it names the body's series)")
    if not (np.isfinite(mass) and mass > 0):
        raise ValueError(f"mass={mass!r} must be a positive body mass (kg, per metre of length in 2D)")
    if not (np.isfinite(inertia) and inertia > 0):
        raise ValueError(f"inertia={inertia!r} must be a positive moment of inertia about G (kg m^2 per metre)")
    dofs = tuple(dofs)
    bad = [d for d in dofs if d not in DOFS]
    if bad:
        raise ValueError(f"dofs={dofs!r}: {bad} unknown; use a subset of {DOFS} (empty: the body is held fixed)")
    return [1.0 if d in dofs else 0.0 for d in DOFS]


class RigidBodies(Component):
    """All free rigid bodies of a scene (one component, one launch per pass for every body)."""

    needs_wall_forces = True

    @classmethod
    def relocate(cls, kwargs: dict, prefix: str, shift):
        """Refuses: a batch would hold one RigidBodies per member, and a State has one body slot."""
        raise NotImplementedError("warpsph.batch cannot combine scenes with rigid bodies yet (one body state "
                                  "per solver): run them one by one, or several processes with an executor")

    def __init__(self, solver, *, bodies: list[dict]):
        super().__init__(solver)
        m = solver.model
        sc = m.scene
        d = m.device
        groups = {g.name: g for g in sc.wall_groups}
        self.bodies = bodies
        self.names = [b["name"] for b in bodies]
        r_all, body_of, wall_index, start, count = [], [], [], [], []
        for k, b in enumerate(bodies):
            if b["name"] not in groups:
                raise ValueError(f"rigid body {b['name']!r} has no wall group of that name in the scene")
            g = groups[b["name"]]
            r = np.asarray(b["offsets"], dtype=float)
            if len(r) != g.count:
                raise ValueError(f"rigid body {b['name']!r}: {len(r)} body offsets for {g.count} wall particles")
            start.append(len(wall_index))
            count.append(g.count)
            r_all.append(np.pad(r, ((0, 0), (0, 1))))
            body_of.append(np.full(g.count, k))
            wall_index.append(np.arange(g.start, g.start + g.count))
        nb = len(bodies)
        self.n_bodies = nb
        self.n_particles = int(sum(count))
        self.body_r = wp.array(np.concatenate(r_all).astype(np.float32), dtype=wp.vec3, device=d)
        """Offsets of the body particles from their body's G, body frame (m), shape (body particles,)."""
        self.body_of = wp.array(np.concatenate(body_of).astype(np.int32), dtype=wp.int32, device=d)
        """Body index of each body particle, shape (body particles,)."""
        self.wall_index = wp.array(np.concatenate(wall_index).astype(np.int32), dtype=wp.int32, device=d)
        """Wall-particle index of each body particle, shape (body particles,)."""
        self.body_start = wp.array(np.array(start, np.int32), dtype=wp.int32, device=d)
        """First body particle of each body, shape (bodies,)."""
        self.body_count = wp.array(np.array(count, np.int32), dtype=wp.int32, device=d)
        """Number of particles of each body, shape (bodies,)."""
        self.max_chunks = max(1, int(math.ceil(max(count) / LOAD_CHUNK)))
        self.partial = wp.zeros(nb * self.max_chunks, dtype=wp.vec3d, device=d)
        """Fixed-order partial sums (F_x, F_y, J) per body and chunk (N, N m; per metre in 2D)."""
        self.mass = wp.array(np.array([b["mass"] for b in bodies], np.float64), dtype=wp.float64, device=d)
        """Body mass (kg per metre), shape (bodies,)."""
        self.inertia = wp.array(np.array([b["inertia"] for b in bodies], np.float64), dtype=wp.float64, device=d)
        """Moment of inertia about G (kg m^2 per metre), shape (bodies,)."""
        self.free = wp.array(np.array([b["free"] for b in bodies], np.float64), dtype=wp.vec3d, device=d)
        """1 for a free, 0 for a locked degree of freedom (x, y, roll), shape (bodies,)."""
        self.q0 = np.array([[b["cog"][0], b["cog"][1], b["roll"]] for b in bodies], dtype=np.float64)
        self.qdd = wp.zeros(nb, dtype=wp.vec3d, device=d)
        """Latest body acceleration (m/s^2, m/s^2, rad/s^2), shape (bodies,); one copy, read in
        begin_step and written in after_forces of the same step."""
        self.qd_pred = wp.zeros(nb, dtype=wp.vec3d, device=d)
        """Predicted end-of-step body velocity (m/s, m/s, rad/s), shape (bodies,)."""
        self.loads = wp.zeros(nb, dtype=wp.vec3d, device=d)
        """Fluid load (F_x, F_y in N/m, moment about G in N m/m) at the last evaluation, shape (bodies,)."""
        self.capsize_time = wp.array(np.full(nb, -1.0), dtype=wp.float64, device=d)
        """First time |roll| > pi/2 (s), -1 until then, shape (bodies,)."""
        owner = np.full(max(m.n_wall, 1), -1, dtype=np.int32)
        for k, b in enumerate(bodies):
            g = groups[b["name"]]
            owner[g.start:g.start + g.count] = k
        self.owner = wp.array(owner, dtype=wp.int32, device=d)
        """Body index of every wall particle (-1 for walls of no body), shape (n_wall,)."""
        # contact between solids: as stiff as the water (rho0 c0^2 per particle spacing of face)
        # and damped with the water's acoustic impedance rho0 c0
        face = sc.dx ** (sc.dim - 1)
        self.contact_reach = float(sc.dx)
        self.contact_stiffness = float(sc.rho0 * sc.c0 ** 2 * face / sc.dx)
        self.contact_damping = float(sc.rho0 * sc.c0 * face)
        self.gravity_y = float(sc.gravity[1])
        self.primary = next((k for k, b in enumerate(bodies) if b.get("primary")), None)
        self.passes = ["rigid_bodies(" + ", ".join(self.names) + ")", "wall_contact"]

    def init_state(self, state):
        d = self.solver.model.device
        state.body_q = wp.array(self.q0, dtype=wp.vec3d, device=d)
        state.body_qd = wp.zeros(self.n_bodies, dtype=wp.vec3d, device=d)

    def _launch(self, kernel, dim, inputs):
        wp.launch(kernel, dim=dim, inputs=inputs, device=self.solver.model.device)

    def initialize(self, state):
        wp.copy(self.qd_pred, state.body_qd)
        self.qdd.zero_()

    def begin_step(self, state_in, state_out):
        self._launch(rigid_kernels.drift_bodies, self.n_bodies,
                     [state_in.body_q, state_in.body_qd, self.qdd, self.solver.clock,
                      state_out.body_q, state_out.body_qd, self.qd_pred])

    def kinematics(self, state):
        s = self.solver
        self._launch(rigid_kernels.place_body_walls, self.n_particles,
                     [self.body_r, self.body_of, self.wall_index, s.model.n_fluid, state.body_q, self.qd_pred,
                      self.qdd, state.x, state.v, s.v_eval, state.a])

    def after_forces(self, state):
        s = self.solver
        self._launch(rigid_kernels.add_wall_contact, self.n_particles,
                     [s.grid.id, state.x, s.v_eval, s.model.kind, s.model.n_fluid, self.wall_index, self.body_of,
                      self.owner, self.contact_reach, self.contact_stiffness, self.contact_damping, s.wall_force])
        self._launch(rigid_kernels.sum_body_loads, self.n_bodies * self.max_chunks,
                     [s.wall_force, state.x, s.model.n_fluid, self.wall_index, self.body_start, self.body_count,
                      state.body_q, LOAD_CHUNK, self.max_chunks, self.partial])
        self._launch(rigid_kernels.body_accelerations, self.n_bodies,
                     [self.partial, self.max_chunks, self.mass, self.inertia, self.free,
                      wp.float64(self.gravity_y), self.loads, self.qdd])

    def end_step(self, state):
        self._launch(rigid_kernels.kick_bodies, self.n_bodies,
                     [self.qdd, state.body_q, self.solver.clock, state.body_qd, self.capsize_time])

    def series(self, state) -> dict[str, float]:
        q = state.body_q.numpy()
        qd = state.body_qd.numpy()
        f = self.loads.numpy()
        out = {}
        for k, name in enumerate(self.names):
            out[f"{name}.x"] = float(q[k, 0])
            out[f"{name}.y"] = float(q[k, 1])
            out[f"{name}.roll"] = float(q[k, 2])
            out[f"{name}.omega"] = float(qd[k, 2])
            out[f"{name}.fx"] = float(f[k, 0])
            out[f"{name}.fy"] = float(f[k, 1])
            out[f"{name}.moment"] = float(f[k, 2])
        if self.primary is not None:
            k = self.primary
            out["roll"] = float(q[k, 2])
            out["heave"] = float(q[k, 1] - self.q0[k, 1])
            out["sway"] = float(q[k, 0] - self.q0[k, 0])
        return out

    def checkpoint_arrays(self) -> dict:
        # the pose and velocity are in the State; these are the rest a restart needs to continue exactly
        return {"qdd": self.qdd, "qd_pred": self.qd_pred, "loads": self.loads, "capsize_time": self.capsize_time}

    def capsize_times(self) -> dict[str, float | None]:
        """First time each body's |roll| passed 90 degrees (s), or None (reads the device)."""
        t = self.capsize_time.numpy()
        return {n: (float(v) if v >= 0 else None) for n, v in zip(self.names, t)}

    def finish_result(self, result):
        times = self.capsize_times()
        result.stats["body_capsized_at"] = times
        if self.primary is not None:
            result.capsized_at = times[self.names[self.primary]]
