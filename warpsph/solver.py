"""Model (static device data), State (what evolves, double-buffered) and the WCSPH solver.

The solver assembles its passes from what the scene declares: the boundary pass of its wall model,
the fused fluid pass, and the passes of each feature component (moving walls, rigid bodies...),
whose modules are imported only when a scene uses them.

One step (kick-drift-kick, one force evaluation)::

    begin_step          clock: dt = min(stable dt, time to the next output), t += dt
    kick_drift          fluid: v += dt/2 a, x += dt v, rho += dt/2 drho; predict v, rho at t + dt
    kinematics          components: wall positions, velocities, accelerations at t + dt
    grid build          hash grid over all particles
    boundary            walls: Adami pressure extrapolation (or dynamic boundary density)
    continuity_and_momentum   fluid: a, drho at t + dt
    [wall_forces]       walls: fluid load on every wall particle (when a component needs it)
    after_forces        components (rigid bodies integrate here)
    kick                fluid: v += dt/2 a, rho += dt/2 drho; largest speeds
    stable_time_step    clock: next dt from the CFL, force and viscous limits
"""

from __future__ import annotations

import importlib
import os

import numpy as np
import warp as wp

from .kernels import fluid as fluid_kernels
from .kernels import integrate
from .kernels import walls as wall_kernels
from .kernels.params import LINEAR_EOS, TAIT_EOS, FluidParams
from .kernels import normalisation
from .geometry import grid_dims
from .scene import Scene


def _vec3(a: np.ndarray, device) -> wp.array:
    return wp.array(np.ascontiguousarray(a, dtype=np.float32), dtype=wp.vec3, device=device)


def _floats(a: np.ndarray, device) -> wp.array:
    return wp.array(np.ascontiguousarray(a, dtype=np.float32), dtype=float, device=device)


class Model:
    """Static data of a scene on a device: particle masses and kinds, constants, the hash grid."""

    def __init__(self, scene: Scene, device, *, cell_factor: float | None = None):
        self.scene = scene
        self.device = wp.get_device(device)
        self.dim = scene.dim
        self.n_fluid = scene.n_fluid
        """Number of fluid particles; they come first in every particle array."""
        self.n_wall = scene.n_wall
        """Number of wall particles, after the fluid."""
        self.n = self.n_fluid + self.n_wall
        self.mass = _floats(np.concatenate([scene.fluid_mass, scene.wall_mass]), self.device)
        """Particle mass (kg; kg per metre of depth in 2D), shape (n,)."""
        kind = np.concatenate([np.full(self.n_fluid, 0), np.full(self.n_wall, 1)]).astype(np.int32)
        self.kind = wp.array(kind, dtype=wp.int32, device=self.device)
        """Particle kind, 0 fluid or 1 wall, shape (n,)."""
        prm = FluidParams()
        prm.h = scene.h
        prm.support = 2.0 * scene.h
        prm.kernel = scene.kernel
        prm.alpha = normalisation(scene.kernel, scene.dim, scene.h)
        prm.rho0 = scene.rho0
        prm.c0 = scene.c0
        prm.eos = TAIT_EOS if scene.eos == "tait" else LINEAR_EOS
        prm.gamma = scene.gamma
        prm.mu = scene.mu
        prm.delta = scene.delta
        prm.alpha_av = scene.alpha_av
        prm.gravity = wp.vec3(*scene.gravity.astype(np.float32))
        floor = getattr(scene, "wall_pressure_floor", None)
        prm.wall_pressure_floor = -3.0e38 if floor is None else float(floor)
        self.params = prm
        """Constants of the fluid passes (:class:`warpsph.kernels.params.FluidParams`)."""
        lo, hi = scene.domain
        if cell_factor is None:
            # measured on the GPU (docs/performance.md): cells of h beat cells of 2h by 5-20 % in 2D,
            # no gain in 3D; the CPU keeps cells of 2h (not measured there)
            cell_factor = 0.5 if (scene.dim == 2 and self.device.is_cuda) else 1.0
        if not (0.2 <= cell_factor <= 2.0):
            raise ValueError(f"cell_factor={cell_factor} must lie in 0.2..2 (hash-grid cell / kernel support)")
        cell = 2.0 * scene.h * cell_factor
        self.grid_dims = grid_dims(lo, hi, cell, scene.dim)
        self.cell = cell


class State:
    """What evolves in time. Fluid particles first, then walls; shape (n,) unless stated."""

    def __init__(self, model: Model, scene: Scene):
        d = model.device
        self.x = _vec3(np.concatenate([scene.fluid_x, scene.wall_x]), d)
        """Positions (m)."""
        self.v = _vec3(np.concatenate([scene.fluid_v, np.zeros((model.n_wall, 3))]), d)
        """Velocities (m/s); for walls the wall's own velocity."""
        rho_w = np.full(model.n_wall, scene.rho0)
        self.rho = _floats(np.concatenate([scene.fluid_rho, rho_w]), d)
        """Densities (kg/m^3)."""
        self.a = wp.zeros(model.n, dtype=wp.vec3, device=d)
        """Accelerations dv/dt (m/s^2); for walls the wall's own acceleration."""
        self.drho = wp.zeros(model.n, dtype=float, device=d)
        """Density rates d(rho)/dt (kg/m^3/s)."""
        self.body_q = None
        """Rigid-body poses (x, y, roll) as float64, shape (bodies, 3), when the scene has bodies."""
        self.body_qd = None
        """Rigid-body velocities (u, v, omega) as float64, shape (bodies, 3), when the scene has bodies."""

    def assign(self, other: "State"):
        """Copy every array of ``other`` into this state."""
        for name in ("x", "v", "rho", "a", "drho", "body_q", "body_qd"):
            src = getattr(other, name)
            if src is not None:
                wp.copy(getattr(self, name), src)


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
    """

    TILED_BELOW = 200_000
    """Particle count under which CUDA runs use the tiled neighbour passes (set by measurement,
    docs/performance.md)."""

    def __init__(self, model: Model, *, cfl: float = 0.25, dt_max: float = 1.0e-3, dt_fixed: float = 0.0,
                 tiled: bool | None = None, lanes: int = 32):
        if not (0.0 < cfl <= 1.0):
            raise ValueError(f"cfl={cfl} must lie in (0, 1]; 0.25 is usual")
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
        if tiled is None and os.environ.get("WARPSPH_TILED") in ("0", "1"):
            tiled = os.environ["WARPSPH_TILED"] == "1"  # a benchmark's override of the default
        self.tiled = (d.is_cuda and model.n < self.TILED_BELOW) if tiled is None else bool(tiled)
        self.lanes = int(lanes)
        self._dims = wp.vec3i(*model.grid_dims)
        self.grid = wp.HashGrid(*model.grid_dims, device=d)
        self.grid.reserve(n)
        self.passes = ["hash_grid", "continuity_and_momentum", "kick_drift_kick", "stable_time_step"]
        self.passes.insert(1, "wall_pressure" if model.scene.boundary == "adami" else "dynamic_wall_density")
        self.components = []
        for spec in model.scene.components:
            module = importlib.import_module(spec.module)
            self.components.append(getattr(module, spec.factory)(self, **spec.kwargs))
        for c in self.components:
            self.passes.extend(getattr(c, "passes", [c.__class__.__name__]))
        self.fluid_ids = wp.array(np.arange(model.n_fluid, dtype=np.int32), dtype=wp.int32, device=d)
        """Original index of each fluid particle (the order changes when particles are reordered)."""
        self._reorder = None
        self.wall_forces_every_step = any(getattr(c, "needs_wall_forces", False) for c in self.components)
        if self.wall_forces_every_step:
            self.passes.insert(3, "wall_forces")
        if self.tiled:
            self.passes = [p + " (tiled)" if p in ("continuity_and_momentum", "wall_pressure", "wall_forces") else p
                           for p in self.passes]

    def make_state(self) -> State:
        """A new State of the model at t = 0, with the arrays the components add to it."""
        state = State(self.model, self.model.scene)
        for c in self.components:
            c.init_state(state)
        return state

    def reorder(self, state: State):
        """Sort the fluid particles of ``state`` by grid cell (outside CUDA graphs, between blocks).

        Only ``state``'s fluid part is permuted: the other buffer's fluid arrays are all outputs of
        the next step. ``fluid_ids`` follows the permutation.
        """
        from .kernels import reorder as rk

        m = self.model
        nf = m.n_fluid
        if nf < 2:
            return
        d = m.device
        if self._reorder is None:
            lo = m.scene.domain[0] - 2.0 * m.cell
            self._reorder = {
                "keys": wp.zeros(2 * nf, dtype=wp.int32, device=d),
                "order": wp.zeros(2 * nf, dtype=wp.int32, device=d),
                "v3": wp.zeros(nf, dtype=wp.vec3, device=d),
                "f": wp.zeros(nf, dtype=float, device=d),
                "i": wp.zeros(nf, dtype=wp.int32, device=d),
                "lo": wp.vec3(*np.asarray(lo, dtype=np.float32)),
            }
            if m.grid_dims[0] * m.grid_dims[1] * m.grid_dims[2] >= 2**31:
                raise ValueError("grid too large to reorder by cell")
        r = self._reorder
        wp.launch(rk.cell_keys, dim=nf, inputs=[state.x, r["lo"], 1.0 / m.cell, wp.vec3i(*m.grid_dims),
                                                 r["keys"], r["order"]], device=d)
        wp.utils.radix_sort_pairs(r["keys"], r["order"], nf)
        order = r["order"]
        for arr in (state.x, state.v, state.a):
            wp.launch(rk.gather_vec3, dim=nf, inputs=[arr, order, r["v3"]], device=d)
            wp.copy(arr, r["v3"], count=nf)
        for arr in (state.rho, state.drho, m.mass):
            wp.launch(rk.gather_float, dim=nf, inputs=[arr, order, r["f"]], device=d)
            wp.copy(arr, r["f"], count=nf)
        wp.launch(rk.gather_int, dim=nf, inputs=[self.fluid_ids, order, r["i"]], device=d)
        wp.copy(self.fluid_ids, r["i"], count=nf)

    # -- the pieces of a step ---------------------------------------------------------------------
    def _launch(self, kernel, dim, inputs):
        if dim > 0:
            wp.launch(kernel, dim=dim, inputs=inputs, device=self.model.device)

    def _launch_tiled(self, kernel, dim, inputs):
        if dim > 0:
            wp.launch_tiled(kernel, dim=[dim], inputs=inputs, block_dim=self.lanes, device=self.model.device)

    def _kick(self, state: State):
        m = self.model
        if m.device.is_cuda:
            tiles = (m.n_fluid + integrate.KICK_TILE - 1) // integrate.KICK_TILE
            wp.launch_tiled(integrate.kick_tiled, dim=[tiles], block_dim=256, device=m.device,
                            inputs=[state.a, state.drho, self.clock, m.params, m.n_fluid, state.v, state.rho,
                                    self.maxima])
        else:
            self._launch(integrate.kick, m.n_fluid,
                         [state.a, state.drho, self.clock, m.params, state.v, state.rho, self.maxima])

    def _boundary(self, state_in: State, state_out: State):
        m = self.model
        if m.n_wall == 0:
            return
        if m.scene.boundary == "adami":
            args = [state_out.x, self.v_eval, self.rho_eval, self.p, m.kind, state_out.a, m.n_fluid, m.params,
                    self.wall_viscous_v]
            if self.tiled:
                self._launch_tiled(wall_kernels.wall_pressure_tiled, m.n_wall, [self.grid.id, m.cell, self._dims] + args)
            else:
                self._launch(wall_kernels.wall_pressure, m.n_wall, [self.grid.id] + args)
        else:
            self._launch(wall_kernels.dynamic_wall_density_rate, m.n_wall,
                         [self.grid.id, state_out.x, self.v_eval, m.mass, m.kind, m.n_fluid, m.params,
                          state_out.drho])
            self._launch(wall_kernels.dynamic_wall_state, m.n_wall,
                         [state_in.rho, state_out.drho, self.clock, self.v_eval, m.n_fluid, m.params,
                          state_out.rho, self.rho_eval, self.p, self.wall_viscous_v])

    def _forces(self, state_out: State):
        m = self.model
        args = [state_out.x, self.v_eval, self.rho_eval, self.p, m.mass, m.kind, self.wall_viscous_v, m.n_fluid,
                m.params, state_out.a, state_out.drho]
        if self.tiled:
            self._launch_tiled(fluid_kernels.continuity_and_momentum_tiled, m.n_fluid,
                               [self.grid.id, m.cell, self._dims] + args)
        else:
            self._launch(fluid_kernels.continuity_and_momentum, m.n_fluid, [self.grid.id] + args)

    def compute_wall_forces(self, state: State):
        """Fluid load on every wall particle, from the inputs of the last force evaluation."""
        m = self.model
        args = [state.x, self.v_eval, self.rho_eval, self.p, m.mass, m.kind, self.wall_viscous_v, m.n_fluid,
                m.params, self.wall_force]
        if self.tiled:
            self._launch_tiled(wall_kernels.wall_forces_tiled, m.n_wall, [self.grid.id, m.cell, self._dims] + args)
        else:
            self._launch(wall_kernels.wall_forces, m.n_wall, [self.grid.id] + args)

    def _evaluate(self, state_in: State, state_out: State):
        m = self.model
        for c in self.components:
            c.kinematics(state_out)
        self.grid.build(state_out.x, m.cell)
        self._boundary(state_in, state_out)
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
        self._launch(integrate.equation_of_state, m.n_fluid, [state.rho, m.params, self.p])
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
        self._launch(integrate.kick_drift, m.n_fluid,
                     [state_in.x, state_in.v, state_in.rho, state_in.a, state_in.drho, self.clock, m.params,
                      state_out.x, state_out.v, state_out.rho, self.v_eval, self.rho_eval, self.p])
        for c in self.components:
            c.begin_step(state_in, state_out)
        self._evaluate(state_in, state_out)
        self._kick(state_out)
        for c in self.components:
            c.end_step(state_out)
        self._finish_step()


class Component:
    """Base of feature components; every hook is optional and does nothing here.

    Hooks are called with device arrays only, inside the step loop (and so inside CUDA graphs):
    they must launch kernels, not read device data back.
    """

    passes: list[str] = []
    needs_wall_forces = False

    def __init__(self, solver: Solver):
        self.solver = solver

    def init_state(self, state: State):
        """Add this component's arrays to a new State (e.g. state.body_q); called for both buffers."""

    def initialize(self, state: State):
        """Before the first force evaluation (t = 0)."""

    def begin_step(self, state_in: State, state_out: State):
        """After the fluid drift, before the kinematics."""

    def kinematics(self, state: State):
        """Set wall positions (state.x), velocities (solver.v_eval and state.v), accelerations (state.a)."""

    def after_forces(self, state: State):
        """After the fluid forces (and the wall loads, with ``needs_wall_forces``)."""

    def end_step(self, state: State):
        """After the final kick of the fluid."""

    def series(self, state: State) -> dict[str, float]:
        """Output-time values (host side; may read device data)."""
        return {}

    def checkpoint_arrays(self) -> dict:
        """The component's own device arrays a restart needs (name -> wp.array), beyond the State's
        (body_q and body_qd are saved with the State); :func:`warpsph.resume` copies them back."""
        return {}
