"""Health checks of a run, on the device, at every output time.

One pass over the fluid particles (:mod:`warpsph.kernels.health`) reduces:

- ``nonfinite``: particles with a non-finite position, velocity or density;
- ``density``: the largest compression rho / rho0 - 1 beyond ``max_density_error``;
- ``expansion``: the largest expansion 1 - rho / rho0 beyond ``max_expansion``, among the particles
  with a full neighbourhood (Shepard sum of the lattice volumes over fluid and walls at least
  :data:`FULL_SHEPARD_SUM`): a splash or a thinning jet legitimately loses density, the bulk does not;
- ``speed``: the largest Mach number |v| / c0 beyond ``max_mach`` (WCSPH is weakly compressible
  only while the flow is slow against c0: compressions grow as Mach^2, water hammer as Mach);
- ``left_domain``: particles outside the scene's domain box (its walls' outer bounds at t = 0)
  expanded by ``margin`` (default one kernel support 2h);
- ``crossed_wall``: particles inside the solid of a wall group (its convex pieces, moved rigidly
  with the group) by more than half a particle spacing, as deep as the first wall layer: such a
  particle has certainly passed the wet face and is leaking through the wall (shallower excursions,
  up to about dx / 4, occur at free jets and splashes touching a wall without any leak);
- ``crossed_compartment``: particles whose compartment (the open region, or a cavity of a wall group:
  a ballast tank, a hull's void, a closed tank's inside; :mod:`warpsph.sim.compartments`) changed
  since the last output: such a particle went through a wall between two outputs, where the check
  ``crossed_wall`` may never see it. Each output also records the fluid mass of every compartment
  (series ``mass.<compartment>``) and the number of particles that changed (``compartment_changes``);
- ``dt_collapse``: the stable time step computed in any step since the last check fell below
  ``dt_floor`` (default :data:`DT_FLOOR_FRACTION` of the acoustic step cfl h / c0 at rest).

The bounds are run options (:class:`warpsph.config.RunOptions`); their defaults were chosen from
the runs of ``benchmarks/health_bounds.py`` (docs/stability.md, "Health checks"): the validation
runs pass them with margin, the stress cases fail them. ``result.stats["health"]["bounds"]`` states
the bounds a run used. A failure (:class:`warpsph.SimulationError`) names the check (``what``), the
bound, the value, the first offending particle and the time; its ``bound`` and ``value``
attributes hold the two numbers.

With ``remove_lost``, particles that left the domain are removed instead: parked at rest, beyond
the domain (see :func:`warpsph.kernels.health.park_outside`), counted in the series
``particles_lost`` and in ``result.stats["particles_lost"]``; they keep their mass in the budgets.
Under ``health="count"`` they are parked the same way, and each output that loses particles counts one
'left_domain' failure (a parked particle is not counted again).
"""

from __future__ import annotations

import numpy as np
import warp as wp

from ..config import RunOptions
from ..errors import SimulationError
from ..scene.batch import prefix
from .compartments import Compartments
from .kernels import health as health_kernels

MODES = RunOptions.__dataclass_fields__["health"].metadata["choices"]
"""The health modes (declared with the run options, warpsph.config.RunOptions)."""
BOUNDS = {"max_density_error": 0.03, "max_expansion": 0.05, "max_mach": 0.3}
"""The default bounds of the checks (fractions; Mach |v| / c0) where the run gives none and the scene's
case has none of its own (:func:`case_bounds`). Chosen from ``benchmarks/health_bounds.py``
(docs/stability.md): the validation runs without impacts on walls (the tank at rest, the ship, the
wave flume) stay below a third of each; every validation run below 0.55 of the Mach and expansion
bounds."""
def case_bounds(scene) -> dict[str, float]:
    """The bounds a scene's case declares in place of :data:`BOUNDS` (``health_bounds`` of its params: the
    flows that hit walls, see warpsph.cases.params.CaseParams), {} for a scene of no case."""
    return dict(getattr(scene.params, "health_bounds", None) or {})


def default_bounds(scene) -> dict[str, float]:
    """The bounds a run of ``scene`` checks where it is given none: :data:`BOUNDS` with the case's own."""
    return {**BOUNDS, **case_bounds(scene)}

FIXES = {
    "nonfinite": "reduce cfl (or a fixed dt), raise c0, or switch on density diffusion (delta = 0.1) "
                 "and artificial viscosity (alpha = 0.01)",
    "density": "raise c0 (c0_factor 10 or more times the largest speed), reduce cfl or a fixed dt, or switch "
               "on density diffusion (delta = 0.1); raise max_density_error only if the compression is physical",
    "expansion": "raise c0 (c0_factor 10 or more times the largest speed), switch on density diffusion (delta = "
                 "0.1), or use a wall_pressure_floor of 0 (walls that pull water away); raise max_expansion only "
                 "if the water really is under tension",
    "speed": "raise c0 (c0 or v_max: c0_factor times the largest speed the flow reaches), or reduce cfl or a "
             "fixed dt if the speed comes from a blow-up",
    "left_domain": "reduce cfl or a fixed dt, raise c0, make the walls higher (a closed tank), or pass "
                   "remove_lost=True to drop particles that leave",
    "crossed_wall": "use more wall layers (wall_layers), a finer dx, a smaller cfl or fixed dt, or a larger c0",
    "crossed_compartment": "use more wall layers (wall_layers) or thicker walls, a finer dx, a smaller cfl or fixed "
                           "dt, or a larger c0; if the two regions are meant to be joined, make the opening between "
                           "them wider than dx",
    "dt_collapse": "reduce cfl, raise c0 or switch on artificial viscosity (alpha); a collapsing time step "
                   "means the run is blowing up",
}


FULL_SHEPARD_SUM = 0.95
"""Shepard sum sum_j V W_ij (V = dx^dim, fluid and walls) from which a particle's neighbourhood counts
as full for the expansion check: 1 in the bulk and beside walls, about 0.5 to 0.8 in the first row
under a free surface."""
DT_FLOOR_FRACTION = 0.25
"""Default ``dt_floor`` over the acoustic step cfl h / c0 at rest."""


def check_options(*, health: str, max_density_error: float, dt_floor: float | None, max_expansion: float = 1.0,
                  max_mach: float = 1.0):
    """ValueError naming the option, for the health options of :func:`warpsph.run`."""
    if health not in MODES:
        raise ValueError(f"health={health!r} must be one of {MODES}")
    for name, val in (("max_density_error", max_density_error), ("max_expansion", max_expansion)):
        if not (isinstance(val, (int, float)) and np.isfinite(val) and val > 0):
            raise ValueError(f"{name}={val!r} must be a positive fraction (0.05 is 5 %)")
    if not (isinstance(max_mach, (int, float)) and np.isfinite(max_mach) and max_mach > 0):
        raise ValueError(f"max_mach={max_mach!r} must be a positive Mach number |v| / c0 (0.3 is 30 % of c0)")
    if dt_floor is not None and not (isinstance(dt_floor, (int, float)) and np.isfinite(dt_floor) and dt_floor >= 0):
        raise ValueError(f"dt_floor={dt_floor!r} must be a non-negative time step in seconds (None: "
                         f"{DT_FLOOR_FRACTION:g} cfl h / c0)")


class Health:
    """Device health checks of a solver's fluid; see the module docstring for what they test.

    Args:
        solver: the :class:`warpsph.solver.Solver`.
        mode: "stop" (raise :class:`warpsph.SimulationError` on the first failure), "count" (go on,
            counting failures in ``result.stats["health"]``) or "off".
        max_density_error: bound on the compression rho / rho0 - 1 of any fluid particle.
        max_expansion: bound on the expansion 1 - rho / rho0 of a fluid particle with a full neighbourhood.
        max_mach: bound on |v| / c0 of any fluid particle.
            (These three: None takes :func:`default_bounds` of the scene.)
        dt_floor: smallest stable time step allowed (s; None: ``DT_FLOOR_FRACTION`` cfl h / c0).
        remove_lost: park the particles that leave the domain instead of failing.
        margin: how far (m) beyond the domain box a particle counts as lost (default 2h).
    """

    def __init__(self, solver, *, mode: str = "stop", max_density_error: float | None = None,
                 max_expansion: float | None = None, max_mach: float | None = None,
                 dt_floor: float | None = None, remove_lost: bool = False, margin: float | None = None):
        self.solver = solver
        m = solver.model
        sc = m.scene
        d = m.device
        given = {"max_density_error": max_density_error, "max_expansion": max_expansion, "max_mach": max_mach}
        self.given = sorted(k for k, v in given.items() if v is not None)
        """The bounds the run was given; the others are :func:`default_bounds` of the scene."""
        bounds = {**default_bounds(sc), **{k: v for k, v in given.items() if v is not None}}
        max_density_error, max_expansion, max_mach = (bounds[k] for k in given)
        check_options(health=mode, max_density_error=max_density_error, dt_floor=dt_floor,
                      max_expansion=max_expansion, max_mach=max_mach)
        self.mode = mode
        self.max_density_error = float(max_density_error)
        self.max_expansion = float(max_expansion)
        self.max_mach = float(max_mach)
        self.dt_floor = float(DT_FLOOR_FRACTION * solver.cfl * sc.h / sc.c0 if dt_floor is None else dt_floor)
        self.remove_lost = bool(remove_lost)
        self.park_lost = self.remove_lost or mode == "count"
        """Whether the particles that leave the domain are parked (see the module): with ``remove_lost``,
        and under "count", where each output that loses particles still counts a 'left_domain' failure.
        Left to fall outside the domain, one lost particle sets the stable step for the rest of a run
        (SPHERIC 9 water at dx 0.007, 2026-12-25: from t = 14 s the step followed cfl h / (c0 + g (t -
        14 s)) down to a sixth, three times the steps, and 'speed' and 'dt_collapse' failed at every
        output after)."""
        self.margin = float(2.0 * sc.h if margin is None else margin)
        if not self.margin >= 0:
            raise ValueError(f"margin={margin} must not be negative (m)")
        lo, hi = (np.asarray(b, float) for b in sc.domain)
        self.lo = lo - self.margin
        """Lower corner of the box outside which a fluid particle is lost (m), shape (3,)."""
        self.hi = hi + self.margin
        """Upper corner of that box (m), shape (3,)."""
        self.depth = 0.5 * sc.dx
        """How deep inside a wall's solid (m) a fluid particle counts as having crossed the wall."""
        n = max(m.n_fluid, 1)
        self.parked = wp.zeros(n, dtype=wp.int32, device=d)
        """Per fluid particle, by scene index: 0 active, k + 1 removed into parking slot k, shape (n_fluid,)."""
        self.counts = wp.zeros(4, dtype=wp.int32, device=d)
        """[non-finite, outside, in a wall, removed so far], int32, shape (4,)."""
        self.first = wp.zeros(6, dtype=wp.int32, device=d)
        """First offending particle of each check [non-finite, outside, in wall, densest, fastest, most
        expanded], shape (6,)."""
        self.max_dev = wp.zeros(4, dtype=float, device=d)
        """Of the active fluid: largest |rho / rho0 - 1|, largest rho / rho0 - 1, largest |v| (m/s), largest
        1 - rho / rho0 of a full neighbourhood, shape (4,)."""
        self.full = wp.zeros(n, dtype=wp.int32, device=d)
        """Per fluid particle (memory order): 1 if its neighbourhood is full at this check, shape (n_fluid,)."""
        # the solid pieces of every wall group, flattened, in each group's frame at t = 0
        first, count, group, verts = [], [], [], []
        ref_a, ref_b = [], []
        for gi, g in enumerate(sc.wall_groups):
            pts = sc.wall_x[g.start:g.start + g.count]
            a = 0
            b = int(np.argmax(np.sum((pts - pts[0]) ** 2, axis=1))) if g.count else 0
            ref_a.append(m.n_fluid + g.start + a)
            ref_b.append(m.n_fluid + g.start + b)
            for piece in g.pieces:
                pc = np.asarray(piece, float)
                first.append(len(verts))
                count.append(len(pc))
                group.append(gi)
                for vtx in pc:
                    verts.append(np.pad(vtx, (0, 3 - len(vtx))))
        self.n_pieces = len(first)
        ng = max(len(sc.wall_groups), 1)
        ref_a = (ref_a or [0])
        ref_b = (ref_b or [0])
        x0 = np.concatenate([sc.fluid_x, sc.wall_x])
        self.piece_first = wp.array(np.array(first or [0], np.int32), dtype=wp.int32, device=d)
        self.piece_count = wp.array(np.array(count or [0], np.int32), dtype=wp.int32, device=d)
        self.piece_group = wp.array(np.array(group or [0], np.int32), dtype=wp.int32, device=d)
        self.verts = wp.array(np.array(verts or [np.zeros(3)], np.float32), dtype=wp.vec3, device=d)
        self.ref_a = wp.array(np.array(ref_a, np.int32), dtype=wp.int32, device=d)
        self.ref_b = wp.array(np.array(ref_b, np.int32), dtype=wp.int32, device=d)
        self.ref_a0 = wp.array(x0[ref_a].astype(np.float32), dtype=wp.vec3, device=d)
        self.ref_b0 = wp.array(x0[ref_b].astype(np.float32), dtype=wp.vec3, device=d)
        self.rotation = wp.zeros(ng, dtype=wp.vec3, device=d)
        """Rotation (cos, sin, 0) of each wall group since t = 0, shape (groups,)."""
        self.failures: dict[str, int] = {}
        """Number of output times at which each check failed."""
        counts_per_member = list(sc.batch.fluid_counts) if sc.batch is not None else [m.n_fluid]
        self.n_members = len(counts_per_member)
        self.member = wp.array(np.repeat(np.arange(self.n_members, dtype=np.int32), counts_per_member), dtype=wp.int32,
                               device=d) if m.n_fluid else wp.zeros(1, dtype=wp.int32, device=d)
        """Batch member of each fluid particle, by scene index (0 outside a batch), shape (n_fluid,)."""
        self.member_counts = wp.zeros((self.n_members, 3), dtype=wp.int32, device=d)
        """Per member: [non-finite, outside, in a wall] at this check, int32, shape (members, 3)."""
        self.member_dev = wp.zeros((self.n_members, 3), dtype=float, device=d)
        """Per member at this check: largest compression rho / rho0 - 1, largest |v| (m/s), largest
        expansion 1 - rho / rho0 of a full neighbourhood, shape (members, 3)."""
        self.member_failures: list[dict[str, int]] = [{} for _ in range(self.n_members)]
        """Per batch member: number of output times at which each check failed for its own particles."""
        self.first_failure: str | None = None
        self.compartments = Compartments(sc, d, self.member)
        """Each fluid particle's compartment and the mass of each (:class:`warpsph.sim.compartments.Compartments`)."""
        x_lo = self.lo.copy()
        # parking row: below and left of the lost-particle box, slots 3h apart along -x
        self.parking = np.array([x_lo[0] - 4.0 * sc.h, x_lo[1] - 4.0 * sc.h, x_lo[2] if m.dim == 3 else 0.0])
        self.spacing = 3.0 * sc.h

    def checkpoint_arrays(self) -> dict:
        return {"health.parked": self.parked, "health.counts": self.counts,
                "health.compartment": self.compartments.current}

    def host_state(self) -> dict:
        """What the checks count on the host (JSON values): the failed outputs by check, the first
        failure's message and each batch member's failures. A checkpoint saves it, so that a resumed
        run goes on counting from there (``result.stats["health"]`` as the uninterrupted run's)."""
        return {"failures": dict(self.failures), "first_failure": self.first_failure,
                "member_failures": [dict(f) for f in self.member_failures]}

    def restore_host_state(self, saved: dict | None):
        """Take back :meth:`host_state` from a checkpoint (None, from a checkpoint written before it
        was saved: the counts start afresh)."""
        if not saved:
            return
        self.failures = {str(k): int(v) for k, v in saved.get("failures", {}).items()}
        self.first_failure = saved.get("first_failure")
        members = saved.get("member_failures") or []
        if len(members) == self.n_members:
            self.member_failures = [{str(k): int(v) for k, v in f.items()} for f in members]

    def check(self, state, row: dict) -> SimulationError | None:
        """Run the checks on ``state``; add the health series to ``row``; return the failure, if any."""
        s = self.solver
        m = s.model
        d = m.device
        if self.mode == "off" or m.n_fluid == 0:
            row["particles_lost"] = 0.0
            return None
        self.counts.assign(np.array([0, 0, 0, self.counts.numpy()[3]], np.int32))
        big = np.iinfo(np.int32).max
        self.first.fill_(big)
        self.max_dev.fill_(-1.0e30)
        self.member_counts.zero_()
        self.member_dev.fill_(-1.0e30)
        if self.n_pieces and m.dim == 2:
            wp.launch(health_kernels.wall_group_poses, dim=self.rotation.shape[0],
                      inputs=[state.x, self.ref_a, self.ref_b, self.ref_a0, self.ref_b0, self.rotation], device=d)
        lo, hi = wp.vec3(*self.lo.astype(np.float32)), wp.vec3(*self.hi.astype(np.float32))
        wp.launch(health_kernels.check_fluid, dim=m.n_fluid,
                  inputs=[state.x, state.v, state.rho, s.fluid_ids, self.parked, m.params, lo, hi, m.dim,
                          self.piece_first, self.piece_count, self.piece_group, self.verts, self.n_pieces,
                          self.ref_a, self.ref_a0, self.rotation, float(self.depth), self.counts, self.first,
                          self.max_dev, self.member, self.member_counts, self.member_dev], device=d)
        # the solver's own grid, rebuilt here: a second grid would corrupt CUDA graph replays
        # (Solver.build_grid)
        s.build_grid(state)
        wp.launch(health_kernels.measure_expansion, dim=m.n_fluid,
                  inputs=[s.grid.id, state.x, state.v, state.rho, s.fluid_ids, self.parked, m.params,
                          float(m.scene.dx ** m.dim), FULL_SHEPARD_SUM, self.member, self.full, self.max_dev,
                          self.member_dev], device=d)
        wp.launch(health_kernels.locate_extremes, dim=m.n_fluid,
                  inputs=[state.x, state.v, state.rho, s.fluid_ids, self.parked, self.full, m.params, self.max_dev,
                          self.first], device=d)
        counts = self.counts.numpy()
        first = self.first.numpy()
        newly_lost = int(counts[1])
        if self.park_lost:
            # park the new ones; those parked before drift under gravity between checks: reset them too
            if counts[1] > 0 or counts[3] > 0:
                wp.launch(health_kernels.park_outside, dim=m.n_fluid,
                          inputs=[lo, hi, m.dim, wp.vec3(*self.parking.astype(np.float32)), float(self.spacing),
                                  m.params, state.x, state.x_lo, state.v, state.rho, state.a, state.drho,
                                  s.fluid_ids,
                                  self.parked, self.counts], device=d)
                counts = self.counts.numpy()
            lost = int(counts[3])
        else:
            lost = int(counts[1])
        n_moved, i_moved, member_moved = self.compartments.update(m, state, s.fluid_ids, self.parked, self.ref_a,
                                                                  self.ref_a0, self.rotation, row)
        clock = s.clock.numpy()
        dt_min = float(clock[4])
        s.clock.assign(np.concatenate([clock[:4], [np.inf]]))
        i_dense, i_fast, i_expanded = int(first[3]), int(first[4]), int(first[5])
        dev = self.max_dev.numpy()
        compression, mach, expansion = float(dev[1]), float(dev[2] / m.scene.c0), max(float(dev[3]), 0.0)
        row["max_compression"] = compression
        row["max_expansion"] = expansion
        row["max_mach"] = mach
        row["particles_lost"] = float(lost)
        row["particles_in_wall"] = float(counts[2])
        row["min_stable_dt"] = dt_min
        t, step = row["t"], int(row["steps"])
        # every failed check, most specific cause first: a particle inside a wall is also compressed
        found = []
        if counts[0] > 0:
            found.append(("nonfinite", int(first[0]),
                          f"{int(counts[0])} fluid particles have a non-finite position, velocity or density", 0, int(counts[0])))
        if counts[2] > 0:
            i = int(first[2])
            found.append(("crossed_wall", i, f"{int(counts[2])} fluid particles crossed into a wall "
                                             f"(more than dx/2 inside the solid of {self._group_near(state, i)})",
                          0, int(counts[2])))
        if n_moved > 0:
            _, _, group = self.compartments.crossing(int(s.fluid_ids.numpy()[i_moved]))
            through = f"wall group {group!r}" if group else "a wall"
            found.append(("crossed_compartment", i_moved, f"{n_moved} fluid particles changed compartment since the "
                                                          f"last output (the first through the walls of {through})",
                          0, n_moved))
        if compression > self.max_density_error:
            found.append(("density", i_dense, f"the fluid is compressed by {100 * compression:.3g} % (rho / rho0 - 1), "
                                              f"beyond max_density_error = {100 * self.max_density_error:.3g} %",
                          self.max_density_error, compression))
        if expansion > self.max_expansion:
            found.append(("expansion", i_expanded, f"the bulk of the fluid is expanded by {100 * expansion:.3g} % "
                                                   f"(1 - rho / rho0, a particle with a full neighbourhood), beyond "
                                                   f"max_expansion = {100 * self.max_expansion:.3g} %",
                          self.max_expansion, expansion))
        if mach > self.max_mach:
            found.append(("speed", i_fast, f"a fluid particle moves at Mach {mach:.3g} (|v| = {float(dev[2]):.3g} m/s, "
                                           f"c0 = {m.scene.c0:.3g} m/s), beyond max_mach = {self.max_mach:.3g}",
                          self.max_mach, mach))
        if newly_lost > 0 and not self.remove_lost:
            found.append(("left_domain", int(first[1]),
                          f"{newly_lost} fluid particles left the domain box "
                          f"{self.lo[:m.dim].round(4).tolist()} - {self.hi[:m.dim].round(4).tolist()} m", 0,
                          newly_lost))
        if dt_min < self.dt_floor:
            found.append(("dt_collapse", None, f"the stable time step collapsed to {dt_min:.3g} s, below "
                                               f"dt_floor = {self.dt_floor:.3g} s, since the last output",
                          self.dt_floor, dt_min))
        if self.n_members > 1:
            self._count_members(row, found, dt_min, member_moved)
        if not found:
            return None
        for what, *_ in found:
            self.failures[what] = self.failures.get(what, 0) + 1
        what, i, text, bound, value = found[0]
        also = "; ".join(f[2] for f in found[1:])
        fail = self._error(what, t, step, i, state, text, also)
        fail.bound, fail.value = bound, value
        if self.first_failure is None:
            self.first_failure = str(fail)
        return fail if self.mode == "stop" else None

    def _count_members(self, row: dict, found: list, dt_min: float, moved):
        """Each batch member's own failures at this check, and its health series "s{k}/..."."""
        mc = self.member_counts.numpy()
        dev = self.member_dev.numpy()
        c0 = self.solver.model.scene.c0
        for k in range(self.n_members):
            pre = prefix(k)
            row[pre + "max_compression"] = float(dev[k, 0])
            row[pre + "max_mach"] = float(dev[k, 1] / c0)
            row[pre + "max_expansion"] = max(float(dev[k, 2]), 0.0)
            row[pre + "particles_in_wall"] = float(mc[k, 2])
            own = []
            if mc[k, 0] > 0:
                own.append("nonfinite")
            if mc[k, 2] > 0:
                own.append("crossed_wall")
            if moved[k] > 0:
                own.append("crossed_compartment")
            if dev[k, 0] > self.max_density_error:
                own.append("density")
            if dev[k, 2] > self.max_expansion:
                own.append("expansion")
            if dev[k, 1] / c0 > self.max_mach:
                own.append("speed")
            if mc[k, 1] > 0 and not self.remove_lost:
                own.append("left_domain")
            if dt_min < self.dt_floor:
                own.append("dt_collapse")  # one time step for the whole batch: every member's
            for what in own:
                self.member_failures[k][what] = self.member_failures[k].get(what, 0) + 1

    def _group_near(self, state, i: int) -> str:
        m = self.solver.model
        sc = m.scene
        xw = state.x.numpy()[m.n_fluid:].astype(np.float64)
        xi = state.x.numpy()[i].astype(np.float64)
        k = int(np.argmin(np.sum((xw - xi) ** 2, axis=1)))
        for g in sc.wall_groups:
            if g.start <= k < g.start + g.count:
                return f"wall group {g.name!r}"
        return "a wall"

    def _error(self, what, t, step, i, state, text, also="") -> SimulationError:
        m = self.solver.model
        where = ""
        if i is not None:
            pos = state.x.numpy()[i][:m.dim].astype(np.float64)
            vel = state.v.numpy()[i][:m.dim].astype(np.float64)
            scene_index = int(self.solver.fluid_ids.numpy()[i])
            where = f"fluid particle {scene_index} at x = {np.array2string(pos, precision=4)} m, v = " \
                    f"{np.array2string(vel, precision=3)} m/s"
            if what == "crossed_wall":
                where += f", in {self._group_near(state, i)}"
            elif what == "crossed_compartment":
                a, b, group = self.compartments.crossing(scene_index)
                where += f", moved from compartment {a!r} into {b!r}" + (f" through wall group {group!r}" if group else "")
        fix = FIXES[what]
        dt_fixed = self.solver.dt_fixed
        if dt_fixed > 0:
            lim = stability_limit(m.scene, cfl=self.solver.cfl)["limit"]
            if dt_fixed > lim:
                # a forced fixed dt beyond the limit is the first suspect, whatever check failed
                fix = (f"reduce the fixed dt = {dt_fixed:.3g} s, {dt_fixed / lim:.3g} times the stability limit "
                       f"{lim:.3g} s (or leave dt=None); else " + fix)
        msg = f"{text} at t = {t:.6g} s (step {step})"
        if where:
            msg += f"; first: {where}"
        if also:
            msg += f"; also: {also}"
        msg += f"; likely fix: {fix}"
        return SimulationError(msg, time=t, step=step, what=what, where=where, fix=fix)

    def bounds(self) -> dict[str, float]:
        """The bounds of the checks this run uses, by option name (dt_floor in s, the others fractions)."""
        return {"max_density_error": self.max_density_error, "max_expansion": self.max_expansion,
                "max_mach": self.max_mach, "dt_floor": self.dt_floor,
                "from": f"given: {', '.join(self.given) or 'none'}; others the defaults of "
                        + (f"case {self.solver.model.scene.params.case_name!r}" if case_bounds(self.solver.model.scene)
                           else "every scene") + " (warpsph.sim.health.default_bounds)"}

    def stats(self) -> dict:
        """Summary for ``result.stats``."""
        out = {"mode": self.mode, "failures": dict(self.failures), "first_failure": self.first_failure,
               "bounds": self.bounds(),
               # the keys of before the bounds were gathered, kept for the readers of older summaries
               "max_density_error": self.max_density_error, "dt_floor": self.dt_floor}
        if self.n_members > 1:
            out["member_failures"] = [dict(f) for f in self.member_failures]
        return out


def stability_limit(scene, *, cfl: float = 0.25) -> dict[str, float]:
    """Stable time-step limits (s) of a scene's initial state, as the solver computes them.

    ``acoustic`` cfl h / (c + |u|) with c the largest speed of sound of the initial densities and
    |u| the largest initial speed; ``force`` 0.25 sqrt(h / g) (the fluid at rest feels g);
    ``viscous`` 0.125 h^2 rho0 / mu; ``limit`` their minimum.
    """
    h = scene.h
    rho = np.asarray(scene.fluid_rho, float)
    if scene.eos == "tait":
        c = scene.c0 * float(np.max((rho / scene.rho0) ** (0.5 * (scene.gamma - 1.0)))) if len(rho) else scene.c0
    else:
        c = scene.c0
    u = float(np.max(np.linalg.norm(scene.fluid_v, axis=1))) if len(rho) else 0.0
    g = float(np.linalg.norm(scene.gravity))
    out = {"acoustic": cfl * h / (c + u),
           "force": 0.25 * np.sqrt(h / g) if g > 0 else np.inf,
           "viscous": 0.125 * h * h * scene.rho0 / scene.mu if scene.mu > 0 else np.inf}
    out["limit"] = float(min(out.values()))
    return out


def check_fixed_dt(scene, dt, *, cfl: float = 0.25, force: bool = False) -> float:
    """Refuse (ValueError), or with ``force`` warn about, a fixed dt beyond the stability limit."""
    import warnings

    if not (isinstance(dt, (int, float)) and np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt={dt!r} must be a positive fixed time step in seconds (or None: adaptive)")
    lim = stability_limit(scene, cfl=cfl)
    if dt > lim["limit"]:
        text = (f"dt={dt:.4g} s exceeds the stability limit {lim['limit']:.4g} s of this scene by "
                f"{dt / lim['limit']:.3g} times (acoustic cfl h / (c0 + |u|) = {lim['acoustic']:.4g} s with "
                f"cfl={cfl}, force 0.25 sqrt(h / g) = {lim['force']:.4g} s, viscous 0.125 h^2 / nu = "
                f"{lim['viscous']:.4g} s)")
        if not force:
            raise ValueError(text + f": use dt <= {lim['limit']:.4g} s, leave dt=None for the adaptive step, "
                             "or pass force_dt=True to run anyway")
        warnings.warn(text + "; running anyway (force_dt=True): the health checks will stop a blow-up",
                      RuntimeWarning, stacklevel=3)
    return lim["limit"]
