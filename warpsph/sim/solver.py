"""The WCSPH solver: advances a :class:`~warpsph.sim.state.State` of a :class:`~warpsph.sim.model.Model`.

The solver assembles its passes from what the scene declares: the passes of its wall model
(:mod:`warpsph.sim.boundary`: the walls' state, the fluid pass and the wall loads), and the passes
of each feature component (moving walls, rigid bodies...), whose modules are imported only when a
scene uses them.

One step (kick-drift-kick, one force evaluation)::

    begin_step          clock: dt = min(stable dt, time to the next output), t += dt
    kick_drift          fluid: v += dt/2 a, x += dt v, rho += dt/2 drho; predict v, rho at t + dt
    kinematics          components: wall positions, velocities, accelerations at t + dt
    grid build          hash grid over all particles
    eval_walls          wall model: the walls' state (Adami pressure extrapolation, or dynamic
                        boundary density); with walls wet on both sides, a state per side
    eval_fluid          wall model: the fused fluid pass, a, drho at t + dt (continuity_and_momentum)
    [eval_loads]        wall model: fluid load on every wall particle (when a component needs it)
    after_forces        components (rigid bodies integrate here)
    kick                fluid: v += dt/2 a, rho += dt/2 drho; largest speeds
    stable_time_step    clock: next dt from the CFL, force and viscous limits
"""

from __future__ import annotations

import importlib
import os
from functools import partial

import numpy as np
import warp as wp

from .boundary import BoundaryModel, boundary_model
from .component import Component
from .kernels import fluid as fluid_kernels
from .kernels import integrate
from .kernels.neighbours import NeighbourGrid, NeighbourPass, Particles
from .model import Model
from .reorder import CellReorder
from .state import State


class NeighbourLaunch:
    """A neighbour pass as a solver runs it (plain or tiled): ``launch(dim, state, own)``, where
    ``own`` is the pass's own argument; ``name`` is its name in the run report."""

    def __init__(self, solver: Solver, neighbour_pass: NeighbourPass, tiled: bool):
        self.solver = solver
        self.kernel = neighbour_pass.kernel(tiled)
        self.tiled = tiled
        self.name = neighbour_pass.plain.key + (" (tiled)" if tiled else "")

    def __call__(self, dim: int, state: State, own):
        s = self.solver
        if self.tiled:
            s.launch_tiled(self.kernel, dim, [s.neighbour_grid, s.particles(state), s.model.params, own])
        else:
            s.launch_parts(self.kernel, dim,
                           lambda first, k: [s.neighbour_grid, s.particles(state, first), s.model.params, own])


def default_threads(n_particles: int, device) -> int:
    """The CPU threads a run of ``n_particles`` takes when it is given none: ``$WARPSPH_THREADS`` when
    set (a machine running several jobs at once gives each job 1), else one per core of this process
    from :data:`Solver.THREADS_FROM` particles, else 1; 1 on CUDA."""
    if wp.get_device(device).is_cuda:
        return 1
    env = os.environ.get("WARPSPH_THREADS")
    if env:
        if not env.isdigit() or int(env) < 1:
            raise ValueError(f"WARPSPH_THREADS={env!r} must be a whole number >= 1 (the CPU threads of a run)")
        return int(env)
    if n_particles < Solver.THREADS_FROM:
        return 1
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


class Solver:
    """Advances a :class:`State` of a :class:`Model`.

    Args:
        model: the scene's static data.
        cfl: acoustic CFL number (dt <= cfl h / (c + |u|)).
        dt_max: largest time step allowed (s).
        dt_fixed: a fixed time step (s) instead of the adaptive one (0: adaptive); the stable limit is
            still computed every step and its minimum kept in clock[4] for the health checks.
        tiled: neighbour passes with one tile of ``lanes`` threads per particle, its lanes splitting
            the neighbour cells (default: on CUDA for scenes under ``TILED_BELOW`` particles, where a
            thread per particle leaves the GPU idle). Same terms; results agree to rounding.
        lanes: threads per tile of the tiled passes.
        threads: CPU threads of the particle passes (1: one launch each). With more, each of the
            step's particle passes (kick_drift, the neighbour passes, kick) is launched as that many
            launches over contiguous parts of its particles, on a pool of threads at once (a Warp CPU
            launch releases the GIL); each particle is written by one thread and the kick's maxima are
            kept per thread and folded after, so the answer is the same to the bit. CPU only; the
            launches come from Python (no recorded replay).
        boundary: the wall model's class (a :class:`warpsph.sim.boundary.BoundaryModel`); default
            the one the scene's ``boundary`` option names (:data:`warpsph.sim.boundary.MODELS`).
            Give one to run a model that has no name yet (CONTRIBUTING.md, "A new boundary model").
    """

    THREADS_FROM = 5_000
    """Particle count from which CPU runs split their particle passes over a thread per core by default
    (:func:`default_threads`; measured 2026-12-25 on 2 cores: SPHERIC 9's 1,684 particles ran slower on
    2 threads than replayed on one, the sloshing tank's 7,176 1.39 times faster, 45,720 1.80 times:
    docs/performance.md, "CPU")."""

    TILED_BELOW = 200_000
    """Particle count under which CUDA runs use the tiled neighbour passes (set by measurement,
    docs/performance.md)."""

    def __init__(self, model: Model, *, cfl: float = 0.25, dt_max: float = 1.0e-3, dt_fixed: float = 0.0,
                 tiled: bool | None = None, lanes: int = 32, boundary: type[BoundaryModel] | None = None,
                 threads: int = 1):
        if not (0.0 < cfl <= 1.0):
            raise ValueError(f"cfl={cfl} must lie in (0, 1]; 0.25 is usual")
        if not (isinstance(threads, int) and threads >= 1):
            raise ValueError(f"threads={threads!r} must be a whole number >= 1 (the CPU threads of the particle passes)")
        if threads > 1 and model.device.is_cuda:
            raise ValueError(f"threads={threads}: threads split the CPU's launches; on {model.device} give threads=1")
        self.model = model
        self.cfl = float(cfl)
        self.dt_max = float(dt_max)
        self.dt_fixed = float(dt_fixed)
        d = model.device
        n, nw = model.n, model.n_wall
        self.clock = wp.array(np.array([0.0, 0.0, 1.0e-6, 0.0, np.inf]), dtype=wp.float64, device=d)
        """[t, dt of the step, dt of the next step, output target, smallest stable dt since the last
        health check] (s), float64."""
        self.steps = wp.zeros(1, dtype=wp.int32, device=d)
        """Number of steps taken."""
        self.v_eval = wp.zeros(n, dtype=wp.vec3, device=d)
        """Velocities at which the forces are evaluated (m/s)."""
        self.rho_eval = wp.zeros(n, dtype=float, device=d)
        """Densities at which the forces are evaluated (kg/m^3)."""
        self.p = wp.zeros(n, dtype=float, device=d)
        """Pressures at which the forces are evaluated (Pa)."""
        self.wall_viscous_v = wp.zeros(max(nw, 1), dtype=wp.vec3, device=d)
        """No-slip (mirrored) velocity of each wall particle (m/s), shape (n_wall,)."""
        self.wall_force = wp.zeros(max(nw, 1), dtype=wp.vec3, device=d)
        """Force of the fluid on each wall particle (N; N/m in 2D), shape (n_wall,)."""
        self.maxima = wp.zeros(2, dtype=float, device=d)
        self.threads = threads
        """CPU threads of the particle passes (1: one launch each)."""
        self._pool = None
        self._maxima_parts = [self.maxima]
        """The kick's maxima of each thread (the first is the step's own), shape (2,) each."""
        if threads > 1:
            import concurrent.futures

            self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=threads - 1,
                                                               thread_name_prefix="warpsph-pass")
            self._maxima_parts += [wp.zeros(2, dtype=float, device=d) for _ in range(threads - 1)]
        self.tiled = (d.is_cuda and model.n < self.TILED_BELOW) if tiled is None else bool(tiled)
        self.lanes = int(lanes)
        self.grid = wp.HashGrid(*model.grid_dims, device=d)
        self.grid.reserve(n)
        self._structs: dict = {}
        """Kernel argument structs by (kind, id of the State they point into): (State, struct), made once each."""
        self.neighbour_grid = NeighbourGrid()
        """The hash grid as the neighbour passes read it."""
        self.neighbour_grid.id = self.grid.id
        self.neighbour_grid.cell = model.cell
        self.neighbour_grid.dims = wp.vec3i(*model.grid_dims)
        self.boundary: BoundaryModel = (boundary or boundary_model(model.scene.boundary))(self)
        """The wall model (:mod:`warpsph.sim.boundary`): the walls' state, the fluid pass, the wall loads."""
        # the kick's kernel and launch, chosen here once by device
        if d.is_cuda:
            tiles = (model.n_fluid + integrate.KICK_TILE - 1) // integrate.KICK_TILE
            self._kick_pass = partial(self.launch_tiled, integrate.kick_tiled, tiles, lanes=integrate.KICK_TILE)
        else:
            self._kick_pass = None  # launch_parts, each thread's maxima its own
        self.components: list[Component] = [self._make_component(spec) for spec in model.scene.components]
        """The scene's feature components, in the order the scene declared them."""
        if model.wall_sides is not None:
            self._check_two_sided_moves()
        self.fluid_ids = wp.array(np.arange(model.n_fluid, dtype=np.int32), dtype=wp.int32, device=d)
        """Original index of each fluid particle (the order changes when particles are reordered)."""
        self._reorder = None
        self.wall_forces_every_step = any(c.needs_wall_forces for c in self.components)
        self.passes = ["hash_grid", *self.boundary.passes]
        """Names of the passes of a step, in order, for the run report (``result.stats["passes"]``)."""
        if self.wall_forces_every_step:
            self.passes.extend(self.boundary.load_passes)
        self.passes.extend(["kick_drift_kick", "stable_time_step"])
        for c in self.components:
            self.passes.extend(c.passes)

    def _check_two_sided_moves(self):
        sided = {g.name for g in self.model.scene.wall_groups if g.sides is not None}
        for c in self.components:
            moved = sorted(set(c.moved_groups) & sided)
            if moved and not getattr(c, "turns_wall_planes", False):
                raise NotImplementedError(
                    f"wall groups {moved} are wet on both sides and moved by {type(c).__name__}, which does not turn "
                    "their face planes: two-sided walls may be fixed or belong to a rigid body")

    def _make_component(self, spec) -> Component:
        # the feature's module (and its Warp kernels) loads only for scenes that declare it
        cls = getattr(importlib.import_module(spec.module), spec.factory)
        if not (isinstance(cls, type) and issubclass(cls, Component)):
            raise TypeError(f"{spec.module}.{spec.factory} must be a subclass of warpsph.sim.component.Component")
        return cls(self, **spec.kwargs)

    def make_state(self) -> State:
        """A new State of the model at t = 0, with the arrays the wall model and the components add to it."""
        state = State(self.model, self.model.scene)
        self.boundary.init_state(state)
        for c in self.components:
            c.init_state(state)
        return state

    def reorder(self, state: State):
        """Sort the fluid particles of ``state`` by grid cell (see :mod:`warpsph.sim.reorder`)."""
        if self._reorder is None:
            self._reorder = CellReorder(self)
        self._reorder.apply(state)

    # -- the pieces of a step ---------------------------------------------------------------------
    def launch(self, kernel, dim: int, inputs: list):
        """Launch ``kernel`` over ``dim`` threads on the solver's device (none when ``dim`` is 0)."""
        if dim > 0:
            wp.launch(kernel, dim=dim, inputs=inputs, device=self.model.device)

    def launch_parts(self, kernel, dim: int, inputs_of):
        """Launch ``kernel`` over ``dim`` items as :attr:`threads` launches at once over contiguous
        parts (one launch when threads is 1). ``inputs_of(first, k)`` gives the inputs of part k,
        whose items start at ``first``; the kernel's item is its first plus its thread index."""
        if dim <= 0:
            return
        k_parts = min(self.threads, dim)
        if k_parts == 1:
            wp.launch(kernel, dim=dim, inputs=inputs_of(0, 0), device=self.model.device)
            return
        cut = [dim * k // k_parts for k in range(k_parts + 1)]
        d = self.model.device
        futures = [self._pool.submit(wp.launch, kernel, dim=cut[k + 1] - cut[k], inputs=inputs_of(cut[k], k),
                                     device=d) for k in range(1, k_parts)]
        wp.launch(kernel, dim=cut[1], inputs=inputs_of(0, 0), device=d)
        for f in futures:
            f.result()

    def launch_tiled(self, kernel, dim: int, inputs: list, *, lanes: int | None = None):
        """Launch the tiled ``kernel`` over ``dim`` tiles of ``lanes`` threads (default: the solver's)."""
        if dim > 0:
            wp.launch_tiled(kernel, dim=[dim], inputs=inputs, block_dim=self.lanes if lanes is None else lanes,
                            device=self.model.device)

    def neighbour_launch(self, neighbour_pass: NeighbourPass, *, tiled: bool | None = None) -> NeighbourLaunch:
        """A neighbour pass (:func:`warpsph.sim.kernels.neighbours.neighbour_pass`) in the form this
        solver runs it: tiled when the solver's passes are (``tiled=None``), or as ``tiled`` says."""
        return NeighbourLaunch(self, neighbour_pass, self.tiled if tiled is None else bool(tiled))

    def particles(self, state: State, first: int = 0) -> Particles:
        """The particle arrays of the force evaluation at ``state``'s positions, for a launch whose
        items start at ``first`` (made once per State and first: its arrays keep their addresses, so
        the struct stays valid)."""
        key = ("particles", id(state), first)
        if key in self._structs:
            return self._structs[key][1]
        m = self.model
        p = Particles()
        p.x = state.x
        p.v = self.v_eval
        p.rho = self.rho_eval
        p.p = self.p
        p.mass = m.mass
        p.kind = m.kind
        p.wall_viscous_v = self.wall_viscous_v
        p.n_fluid = m.n_fluid
        p.first = int(first)
        self._structs[key] = (state, p)  # holding the State keeps its id from being reused
        return p

    def _kick(self, state: State):
        m = self.model
        if self._kick_pass is not None:  # CUDA: one tiled launch
            self._kick_pass([state.a, state.drho, self.clock, m.params, m.n_fluid, state.v, state.rho, self.maxima, 0])
            return
        parts = self._maxima_parts
        self.launch_parts(integrate.kick, m.n_fluid, lambda first, k: [state.a, state.drho, self.clock, m.params,
                                                                       m.n_fluid, state.v, state.rho, parts[k], first])
        for k in range(1, min(self.threads, m.n_fluid)):
            wp.launch(integrate.fold_maxima, dim=1, inputs=[parts[k], self.maxima], device=m.device)

    def _forces(self, state_out: State):
        key = ("rates", id(state_out))
        if key not in self._structs:
            rates = fluid_kernels.FluidRates()
            rates.accel = state_out.a
            rates.drho = state_out.drho
            self._structs[key] = (state_out, rates)
        self.boundary.eval_fluid(state_out, self._structs[key][1])

    def compute_wall_forces(self, state: State):
        """Fluid load on every wall particle (``wall_force``), from the inputs of the last force
        evaluation, as the wall model reports it."""
        self.boundary.eval_loads(state, self.wall_force)

    def build_grid(self, state: State):
        """Build the solver's hash grid over the particles of ``state``.

        A run builds this grid and no other (the health checks and the reorder reuse it): Warp's CUDA
        ``HashGrid.build`` copies a grid's descriptor to the device from one static host variable
        that every grid of the process shares (``hash_grid_update_device_impl`` in Warp's
        ``native/hashgrid.cpp``, 1.20.1), and a CUDA graph replays that copy from the variable as it
        is at replay time. A second grid built between two replays therefore handed this grid its
        cells: every neighbour pass of the next block read the other grid's cell lists, as old as
        the last output (docs/performance.md, "CUDA graphs"). The launcher builds this grid once
        before each replay as well, so that a grid built elsewhere in the process does no harm.
        """
        self.grid.build(state.x, self.model.cell)

    def _evaluate(self, state_in: State, state_out: State):
        for c in self.components:
            c.kinematics(state_out)
        self.build_grid(state_out)
        if self.model.n_wall:
            self.boundary.eval_walls(state_in, state_out)
        self._forces(state_out)
        if self.wall_forces_every_step:
            self.compute_wall_forces(state_out)
        for c in self.components:
            c.after_forces(state_out)

    def initialize(self, state: State):
        """Evaluate the forces of the initial state and the first stable time step."""
        m = self.model
        wp.copy(self.v_eval, state.v)
        wp.copy(self.rho_eval, state.rho)
        self.launch(integrate.equation_of_state, m.n_fluid, [state.rho, m.params, self.p])
        for c in self.components:
            c.initialize(state)
        self._evaluate(state, state)
        self._kick(state)
        self._finish_step()

    def _finish_step(self):
        wp.launch(integrate.stable_time_step, dim=1,
                  inputs=[self.maxima, self.model.params, self.cfl, self.dt_max, self.dt_fixed, self.clock],
                  device=self.model.device)

    def step(self, state_in: State, state_out: State):
        """One time step from ``state_in`` to ``state_out``; dt is chosen on the device."""
        m = self.model
        wp.launch(integrate.begin_step, dim=1, inputs=[self.clock, self.steps], device=m.device)
        self.launch_parts(integrate.kick_drift, m.n_fluid,
                          lambda first, k: [state_in.x, state_in.x_lo, state_in.v, state_in.rho, state_in.a,
                                            state_in.drho, self.clock, m.params, state_out.x, state_out.x_lo,
                                            state_out.v, state_out.rho,
                                            self.v_eval, self.rho_eval, self.p, first])
        for c in self.components:
            c.begin_step(state_in, state_out)
        self._evaluate(state_in, state_out)
        self._kick(state_out)
        for c in self.components:
            c.end_step(state_out)
        self._finish_step()
