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

A body with a pin (``add_rigid_body(..., pin=(x, y))``) has its frame's origin on the pin: its pose
``body_q`` is (pin x, pin y, roll), its offsets are from the pin, its inertia is about the pin and
the fluid's moment is taken about the pin; only roll is free. Bodies with a pin or external loads
(:mod:`.loads`) use the acceleration kernel generated for their loads
(:func:`.kernels.loaded_body_accelerations`), the others the plain one.

Series per body NAME: ``NAME.x``, ``NAME.y`` (m, position of G), ``NAME.roll`` (rad, CCW positive,
0 upright), ``NAME.omega`` (rad/s), ``NAME.fx``, ``NAME.fy`` (N per metre in 2D) and
``NAME.moment`` (N m per metre, about G, or about the pin of a pinned body, CCW positive): the
fluid's load at the last evaluation. A body with a pin or loads adds ``NAME.external_moment``
(N m per metre: the declared loads and, for a pinned body, its weight, about the same point) and
``NAME.inertia`` (kg m^2 per metre, about the same point, a moving mass's included).
The body marked ``primary`` also gives ``roll``, ``heave`` (y_G - y_G(0)) and ``sway``
(x_G - x_G(0)), and sets ``Result.capsized_at``.

In a batch (:func:`warpsph.scene.batch.combine`) the bodies of every member are moved by this one
component; each body carries its member's prefix (``member``, "s<k>/") and shift (``frame_x``):
the primary body of each member writes "s<k>/roll", "s<k>/heave", "s<k>/sway", its capsize time
goes to ``result.stats["member_capsized_at"]`` (which :func:`warpsph.runtime.batch.split` turns
into each member's ``capsized_at``), and the loads see the pose in the member's frame. A body's
wall contact reaches one dx, far less than the gap between members, so it only ever meets its own
member's walls and bodies.
"""

from __future__ import annotations

import importlib
import math
import warnings

import numpy as np
import warp as wp

from ...sim.component import Component, check_tank_holds_fluid
from . import kernels as rigid_kernels

LOAD_CHUNK = 64
"""Particles per partial sum of the body loads (fixed-order two-level reduction)."""


def load_function(path: str):
    """The ``@wp.func`` a load names as "package.module:name" (ValueError if there is none)."""
    module, _, name = path.partition(":")
    try:
        fn = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as err:
        raise ValueError(f"load function {path!r} cannot be found ({err}): name a @wp.func as "
                         "'package.module:name'") from None
    if not isinstance(fn, wp.Function):
        raise ValueError(f"load function {path!r} is not a @wp.func")
    return fn


class BodyLoads:
    """The device side of the bodies' pins and external loads: the constants of
    :func:`.kernels.loaded_body_accelerations` and the kernel itself (host data from the scene)."""

    def __init__(self, bodies: list[dict], device):
        entries = [(k, ld) for k, b in enumerate(bodies) for ld in b.get("loads", ())]
        paths = sorted({ld.function for _, ld in entries})
        # loads grouped by function: the kernel unrolls one loop per distinct function
        entries.sort(key=lambda e: paths.index(e[1].function))
        self.functions = tuple(load_function(p) for p in paths)
        self.kernel = rigid_kernels.loaded_body_accelerations(self.functions)
        n = max(len(entries), 1)
        prm = np.zeros((n, 8))
        body = np.full(n, -1, np.int32)
        tables = [np.zeros((1, 6))]
        first_row = 1
        for l, (k, ld) in enumerate(entries):
            body[l] = k
            prm[l, :len(ld.params)] = ld.params
            if ld.rows is not None:
                rows = np.asarray(ld.rows, dtype=float)
                prm[l, 4:8] = (first_row, len(rows), ld.t0, ld.dt)
                tables.append(rows)
                first_row += len(rows)
        first = [next(l for l, e in enumerate(entries) if e[1].function == p) for p in paths]
        count = [sum(1 for e in entries if e[1].function == p) for p in paths]
        self.ends = {k: min((ld.end for ld in b.get("loads", ())), default=math.inf) for k, b in enumerate(bodies)}
        self.load_body = wp.array(body, dtype=wp.int32, device=device)
        """Body of each load, grouped by function, shape (loads,)."""
        self.group_first = wp.array(np.array(first or [0], np.int32), dtype=wp.int32, device=device)
        """First load of each distinct load function, shape (functions,)."""
        self.group_count = wp.array(np.array(count or [0], np.int32), dtype=wp.int32, device=device)
        """Loads of each distinct load function, shape (functions,)."""
        self.params = wp.array(prm, dtype=wp.float64, device=device)
        """Each load's parameters (columns 0-3, SI) and table (first row, rows, t0 in s, dt in s), shape (loads, 8)."""
        self.rows = wp.array(np.concatenate(tables), dtype=wp.float64, device=device)
        """The loads' time tables, quintic rows (:mod:`warpsph.sim.kernels.tables`), shape (rows, 6)."""
        self.cog_offset = wp.array(np.array([b.get("cog_offset", (0.0, 0.0)) for b in bodies], np.float64),
                                   dtype=wp.vec2d, device=device)
        """G from the frame's origin in the body frame (m): zero for a free body, G - pin for a pinned one,
        shape (bodies,)."""
        self.frame_x = wp.array(np.array([b.get("frame_x", 0.0) for b in bodies], np.float64), dtype=wp.float64,
                                device=device)
        """Shift along x (m) of each body's batch member (0 outside a batch): the loads see the pose
        less this, in the member's own frame, shape (bodies,)."""
        self.release = wp.array(np.array([b.get("release_time", 0.0) for b in bodies], np.float64),
                                dtype=wp.float64, device=device)
        """Time each body is released (s): before it the body is held where the scene put it, shape (bodies,)."""
        self.external = wp.zeros(len(bodies), dtype=wp.vec4d, device=device)
        """Declared loads and a pinned body's weight (F_x, F_y in N/m, moment in N m/m, added inertia in
        kg m^2/m) at the last evaluation, shape (bodies,)."""

    def inputs(self, partial, max_chunks, mass, inertia, free, gravity_y, clock, q, qd, fluid_loads, qdd):
        return [partial, max_chunks, mass, inertia, free, self.cog_offset, self.frame_x, wp.float64(gravity_y), clock,
                q, qd, self.release, self.load_body, self.group_first, self.group_count, self.params, self.rows, fluid_loads,
                self.external, qdd]


class RigidBodies(Component):
    """All free rigid bodies of a scene (one component, one launch per pass for every body)."""

    needs_wall_forces = True
    turns_wall_planes = True
    """Two-sided body walls' face planes turn with the body (warpsph.sim.boundary.AdamiWalls.turn_wall_planes)."""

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
            start.append(int(sum(count)))  # first body particle of this body (earlier bodies' particles before it)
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
        self.side_walls = self.side_wall_body(bodies, sc)
        """(body index, kappa in 1/s, the walls' share of the flow's inertia) of the body whose side walls
        drag the fluid, or None."""
        self.fluid_chunks = int(math.ceil(m.n_fluid / LOAD_CHUNK)) if self.side_walls else 0
        # a body's slots: its particles' chunks, then (side-wall friction) the fluid's reaction chunks
        self.stride = self.max_chunks + self.fluid_chunks
        self.partial = wp.zeros(nb * self.stride, dtype=wp.vec3d, device=d)
        """Fixed-order partial sums (F_x, F_y, J) per body and slot (N, N m; per metre in 2D), shape
        (bodies * stride,)."""
        self.mass = wp.array(np.array([b["mass"] for b in bodies], np.float64), dtype=wp.float64, device=d)
        """Body mass (kg per metre), shape (bodies,)."""
        self.inertia = wp.array(np.array([b["inertia"] for b in bodies], np.float64), dtype=wp.float64, device=d)
        """Moment of inertia about G (kg m^2 per metre), shape (bodies,)."""
        self.free = wp.array(np.array([b["free"] for b in bodies], np.float64), dtype=wp.vec3d, device=d)
        """1 for a free, 0 for a locked degree of freedom (x, y, roll), shape (bodies,)."""
        self.release = wp.array(np.array([b.get("release_time", 0.0) for b in bodies], np.float64),
                                dtype=wp.float64, device=d)
        """Time each body is released (s, 0: from the start); before it the body is held where the
        scene put it (its load still reported), shape (bodies,)."""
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
        # contact needs wall particles of two owners (a body and a floor, or two bodies): a body alone in
        # walls of its own (the tuned tank) has nothing to touch, and its step skips the pass (100 us of
        # 1.2 ms a step on the CPU for SPHERIC 9 at dx 0.01)
        self.has_contact = self.needs_contact(owner[:m.n_wall])
        self.gravity_y = float(sc.gravity[1])
        self.members = [b.get("member", "") for b in bodies]
        """Batch member prefix of each body ("" outside a batch)."""
        self.primaries: dict[str, int] = {}
        """The primary body of each member, by member prefix ("" outside a batch)."""
        for k, b in enumerate(bodies):
            if b.get("primary"):
                self.primaries.setdefault(self.members[k], k)
        self.primary = next(iter(self.primaries.values()), None)
        self.passes = ["rigid_bodies(" + ", ".join(self.names) + ")"] + (["wall_contact"] if self.has_contact else [])
        if self.side_walls:
            k, kappa, share = self.side_walls
            self.passes.append(f"side_wall_friction({self.names[k]}: {kappa:.4g} 1/s"
                               + (f", inertia {share:.4g}" if share else "") + ")")
        self.extra = None
        """The pins' and external loads' device side (:class:`BodyLoads`), None when no body has any."""
        if any(b.get("pin") is not None or b.get("loads") for b in bodies):
            self.extra = BodyLoads(bodies, d)
            self.passes.append("body_loads")
        self._warned_end = False
        self._planes = None
        """The face planes of the body particles wet on both sides, which the wall model turns with the bodies."""
        if m.wall_sides is not None:
            self._planes = solver.boundary.body_wall_planes(self.wall_index.numpy(), self.body_of.numpy(),
                                                            self.q0[:, 2])

    @staticmethod
    def side_wall_body(bodies: list[dict], scene) -> tuple[int, float] | None:
        """(index, kappa, inertia share) of the body with side-wall friction, None if none; refuses two
        such bodies and fluid that the body does not hold (the drag acts on all the scene's fluid)."""
        found = [(k, float(b["side_wall_friction"])) for k, b in enumerate(bodies) if b.get("side_wall_friction")]
        if not found:
            return None
        if len(found) > 1:
            raise ValueError("side_wall_friction: bodies " + ", ".join(repr(bodies[k]["name"]) for k, _ in found)
                             + " have it; it acts on all the scene's fluid, so one body at most may (a batch of "
                             "such tanks is not supported: run them one by one)")
        k, kappa = found[0]
        b = bodies[k]
        c, s_ = math.cos(b["roll"]), math.sin(b["roll"])
        r = np.asarray(b["offsets"], dtype=float)[:, :2]
        pts = np.asarray(b["cog"], dtype=float) + np.stack([c * r[:, 0] - s_ * r[:, 1], s_ * r[:, 0] + c * r[:, 1]], 1)
        check_tank_holds_fluid(scene.fluid_x, pts, f"rigid body {b['name']!r}", "a tank, not a hull in a sea")
        return k, kappa, float(b.get("side_wall_inertia", 0.0))

    @staticmethod
    def needs_contact(owner: np.ndarray) -> bool:
        """Whether solids can touch: wall particles of two owners (bodies, or a body and walls of
        none), ``owner`` the body index of every wall particle (-1: no body)."""
        return len(np.unique(owner)) > 1

    @property
    def moved_groups(self) -> list[str]:
        return list(self.names)

    @property
    def primary_group(self) -> str | None:
        return None if self.primary is None else self.names[self.primary]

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
        if self._planes is not None:
            s.boundary.turn_wall_planes(self._planes, state)

    def after_forces(self, state):
        s = self.solver
        if self.has_contact:
            self._launch(rigid_kernels.add_wall_contact, self.n_particles,
                         [s.grid.id, state.x, s.v_eval, s.model.kind, s.model.n_fluid, self.wall_index, self.body_of,
                          self.owner, self.contact_reach, self.contact_stiffness, self.contact_damping,
                          s.wall_force])
        # every slot of every body, the fluid's too: sum_body_loads zeroes the slots past a body's particles
        self._launch(rigid_kernels.sum_body_loads, self.n_bodies * self.stride,
                     [s.wall_force, state.x, s.model.n_fluid, self.wall_index, self.body_start, self.body_count,
                      state.body_q, LOAD_CHUNK, self.stride, self.partial])
        if self.side_walls:
            k, kappa, share = self.side_walls
            self._launch(rigid_kernels.drag_by_side_walls, self.fluid_chunks,
                         [state.x, s.v_eval, s.model.mass, s.model.n_fluid, k, wp.float64(kappa), wp.float64(share),
                          state.body_q, self.qd_pred, self.qdd, LOAD_CHUNK, k * self.stride + self.max_chunks, state.a,
                          self.partial])
        if self.extra is None:
            self._launch(rigid_kernels.body_accelerations, self.n_bodies,
                         [self.partial, self.stride, self.mass, self.inertia, self.free,
                          wp.float64(self.gravity_y), s.clock, self.release, self.loads, self.qdd])
        else:
            self._launch(self.extra.kernel, self.n_bodies,
                         self.extra.inputs(self.partial, self.stride, self.mass, self.inertia, self.free,
                                           self.gravity_y, s.clock, state.body_q, self.qd_pred, self.loads, self.qdd))

    def end_step(self, state):
        self._launch(rigid_kernels.kick_bodies, self.n_bodies,
                     [self.qdd, state.body_q, self.solver.clock, state.body_qd, self.capsize_time])

    def series(self, state) -> dict[str, float]:
        q = state.body_q.numpy()
        qd = state.body_qd.numpy()
        f = self.loads.numpy()
        g = self.centres(q)
        g0 = self.centres(self.q0)
        out = {}
        for k, name in enumerate(self.names):
            out[f"{name}.x"] = float(g[k, 0])
            out[f"{name}.y"] = float(g[k, 1])
            out[f"{name}.roll"] = float(q[k, 2])
            out[f"{name}.omega"] = float(qd[k, 2])
            out[f"{name}.fx"] = float(f[k, 0])
            out[f"{name}.fy"] = float(f[k, 1])
            out[f"{name}.moment"] = float(f[k, 2])
        if self.extra is not None:
            e = self.extra.external.numpy()
            for k, name in enumerate(self.names):
                out[f"{name}.external_moment"] = float(e[k, 2])
                out[f"{name}.inertia"] = float(self.bodies[k]["inertia"] + e[k, 3])
            t = float(self.solver.clock.numpy()[0])
            late = [n for k, n in enumerate(self.names) if t > self.extra.ends[k] + 1e-9]
            if late and not self._warned_end:
                self._warned_end = True
                warnings.warn(f"rigid bodies {late}: t = {t:g} s is past the end of a load's record; it holds its "
                              "last value", RuntimeWarning, stacklevel=2)
        for pre, k in self.primaries.items():
            out[pre + "roll"] = float(q[k, 2])
            out[pre + "heave"] = float(g[k, 1] - g0[k, 1])
            out[pre + "sway"] = float(g[k, 0] - g0[k, 0])
        return out

    def centres(self, q: np.ndarray) -> np.ndarray:
        """Positions of G (bodies, 2) (m) from the poses ``q`` (bodies, 3): the frame's origin, plus the
        turned offset of G for a pinned body."""
        out = np.array(q[:, :2], dtype=float)
        for k, b in enumerate(self.bodies):
            rx, ry = b.get("cog_offset", (0.0, 0.0))
            c, s_ = math.cos(q[k, 2]), math.sin(q[k, 2])
            out[k] += (c * rx - s_ * ry, s_ * rx + c * ry)
        return out

    def checkpoint_arrays(self) -> dict:
        # the pose and velocity are in the State; these are the rest a restart needs to continue exactly
        arrays = {"qdd": self.qdd, "qd_pred": self.qd_pred, "loads": self.loads, "capsize_time": self.capsize_time}
        if self.extra is not None:
            arrays["external"] = self.extra.external
        return arrays

    def capsize_times(self) -> dict[str, float | None]:
        """First time each body's |roll| passed 90 degrees (s), or None (reads the device)."""
        t = self.capsize_time.numpy()
        return {n: (float(v) if v >= 0 else None) for n, v in zip(self.names, t)}

    def finish_result(self, result):
        times = self.capsize_times()
        result.stats["body_capsized_at"] = times
        if "" in self.primaries:
            result.capsized_at = times[self.names[self.primaries[""]]]
        members = {pre: times[self.names[k]] for pre, k in self.primaries.items() if pre}
        if members:
            result.stats["member_capsized_at"] = members
