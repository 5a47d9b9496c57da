"""The moving-wall components: wall groups under a prescribed rotation or translation (see :mod:`.spec`)."""

from __future__ import annotations

import warnings

import numpy as np
import warp as wp

from ...sim.component import Component, check_tank_holds_fluid
from . import kernels as motion_kernels
from .motion import HARMONIC, Motion


def _group(solver, group):
    groups = {g.name: g for g in solver.model.scene.wall_groups}
    if group not in groups:
        raise ValueError(f"wall group {group!r} not in the scene (groups: {sorted(groups)})")
    return groups[group]


def motion_params(motion: Motion, device) -> motion_kernels.MotionParams:
    """The device struct of ``motion`` (its table copied to ``device``)."""
    m = motion_kernels.MotionParams()
    m.kind = int(motion.kind)
    for key in ("amplitude", "omega", "phase", "amplitude2", "phase2", "ramp_time", "start", "t0", "dt"):
        setattr(m, key, wp.float64(getattr(motion, key)))
    m.coefficients = wp.array(np.ascontiguousarray(motion.coefficients, dtype=np.float64), dtype=wp.float64,
                              device=device)
    return m


class _Driven:
    """What the driven components share: the motion on the device, and its end."""

    def _drive(self, motion: Motion):
        self.motion = motion
        self.params = motion_params(motion, self.solver.model.device)
        self._warned_end = False

    def _check_end(self, t):
        if t > self.motion.end + 1e-9 and not self._warned_end:
            self._warned_end = True
            warnings.warn(f"{self.name}: t = {t:g} s is past the end of its record ({self.motion.end:g} s); the walls "
                          "hold their last position at rest", RuntimeWarning, stacklevel=2)


class DrivenRotation(_Driven, Component):
    """Rotates one wall group about a pivot by the angle of a :class:`Motion` (see :func:`driven_rotation`).

    Series ``NAME.angle`` (rad) and ``NAME.moment`` (N m per metre in 2D, about the pivot, CCW): what
    reads a rotation's moment (the sloshing tank's series) takes any rotation.
    """

    @property
    def moved_groups(self) -> list[str]:
        return [self.group.name]

    def __init__(self, solver, *, group, pivot, motion, name, side_wall_friction: float = 0.0):
        super().__init__(solver)
        sc = solver.model.scene
        g = _group(solver, group)
        self.group = g
        self.first = solver.model.n_fluid + g.start
        self.pivot = np.array([pivot[0], pivot[1], 0.0])
        r0 = sc.wall_x[g.start:g.start + g.count] - self.pivot
        self.body_r = wp.array(r0.astype(np.float32), dtype=wp.vec3, device=solver.model.device)
        """Offsets of the group's particles from the pivot at angle 0 (m), shape (count,)."""
        self.name = name
        self._drive(motion)
        self.passes = [f"driven_rotation({group}: {motion.source})"]
        self.side_wall_friction = float(side_wall_friction)
        """Drag rate of the walls across the plane on the fluid (1/s); 0: none."""
        if self.side_wall_friction:
            check_tank_holds_fluid(sc.fluid_x, sc.wall_x[g.start:g.start + g.count], f"the rotation {self.name!r}",
                                   "a batch of such tanks is not supported: run them one by one")
            self.passes.append(f"side_wall_friction({group}: {self.side_wall_friction:.4g} 1/s)")


    def kinematics(self, state):
        s = self.solver
        wp.launch(motion_kernels.rotate_walls, dim=self.group.count,
                  inputs=[self.body_r, self.first, wp.vec3(*self.pivot.astype(np.float32)), self.params, s.clock,
                          state.x, state.v, s.v_eval, state.a], device=s.model.device)

    def after_forces(self, state):
        if self.side_wall_friction:
            s = self.solver
            wp.launch(motion_kernels.drag_by_side_walls, dim=s.model.n_fluid,
                      inputs=[state.x, s.v_eval, wp.vec3(*self.pivot.astype(np.float32)), self.params, s.clock,
                              float(self.side_wall_friction), state.a], device=s.model.device)

    def side_wall_moment(self, state, t: float) -> float:
        """The moment (N m per metre, CCW about the pivot) of the side walls' drag on the tank: the
        reaction of kappa m (v - v_tank) on every fluid particle, at the state's velocities."""
        n = self.solver.model.n_fluid
        r = state.x.numpy()[:n, :2].astype(np.float64) - self.pivot[:2]
        v = state.v.numpy()[:n, :2].astype(np.float64)
        m = self.solver.model.mass.numpy()[:n].astype(np.float64)
        dth = float(self.motion.evaluate(t)[1])
        dv = v - dth * np.stack([-r[:, 1], r[:, 0]], axis=1)
        return float(self.side_wall_friction * np.sum(m * (r[:, 0] * dv[:, 1] - r[:, 1] * dv[:, 0])))

    def angle(self, t):
        self._check_end(t)
        return float(self.motion.evaluate(t)[0])

    def series(self, state) -> dict[str, float]:
        s = self.solver
        t = float(s.clock.numpy()[0])
        g = self.group
        f = s.wall_force.numpy()[g.start:g.start + g.count].astype(np.float64)
        x = state.x.numpy()[self.first:self.first + g.count].astype(np.float64) - self.pivot
        moment = float(np.sum(x[:, 0] * f[:, 1] - x[:, 1] * f[:, 0]))
        if self.side_wall_friction:
            moment += self.side_wall_moment(state, t)
        return {f"{self.name}.angle": self.angle(t), f"{self.name}.moment": moment}


def find_rotation(solver, name: str) -> DrivenRotation:
    """The scene's rotation named ``name`` (a :class:`DrivenRotation` or :class:`PrescribedRotation`),
    for a component that reads its angle or moment (ValueError naming the declarations otherwise)."""
    found = [c for c in solver.components if isinstance(c, DrivenRotation) and c.name == name]
    if not found:
        raise ValueError(f"no rotation named {name!r} in the scene: declare warpsph.features.moving_walls.spec."
                         "prescribed_rotation(..., name=...) or driven_rotation(..., name=...) before the component "
                         "that reads it")
    return found[0]


class RotationReader(Component):
    """A component that reads the angle or the moment of the scene's rotation named ``rotation`` (a
    case's own series of a rolled tank): it finds the rotation on first use, after every component
    is built, and its primary wall group is the rotation's."""

    def __init__(self, solver, *, rotation: str):
        super().__init__(solver)
        self.rotation = rotation
        """The ``name`` of the rotation read."""
        self._source = None

    @property
    def source(self) -> DrivenRotation:
        """The rotation read (:func:`find_rotation`)."""
        if self._source is None:
            self._source = find_rotation(self.solver, self.rotation)
        return self._source

    @property
    def primary_group(self) -> str | None:
        return self.source.group.name


class PrescribedRotation(DrivenRotation):
    """A :class:`DrivenRotation` by theta = A r(t) sin(omega t + phase) (see :func:`prescribed_rotation`)."""

    def __init__(self, solver, *, group, pivot, amplitude, omega, phase, ramp_time, name, start_time=0.0,
                 side_wall_friction=0.0):
        motion = Motion(HARMONIC, "rad", amplitude=float(amplitude), omega=float(omega), phase=float(phase),
                        ramp_time=float(ramp_time), start=float(start_time),
                        source=f"harmonic {amplitude:g} rad at {omega:g} rad/s"
                        + (f" from t = {start_time:g} s" if start_time else ""))
        super().__init__(solver, group=group, pivot=pivot, motion=motion, name=name,
                         side_wall_friction=side_wall_friction)
        self.amplitude, self.omega, self.phase, self.ramp_time = amplitude, omega, phase, ramp_time
        self.passes[0] = f"prescribed_rotation({group})"


class DrivenTranslation(_Driven, Component):
    """Translates one wall group along a direction by the displacement of a :class:`Motion`
    (see :func:`driven_translation`)."""

    @property
    def moved_groups(self) -> list[str]:
        return [self.group.name]

    def __init__(self, solver, *, group, direction, motion, name):
        super().__init__(solver)
        sc = solver.model.scene
        g = _group(solver, group)
        self.group, self.name = g, name
        self.first = solver.model.n_fluid + g.start
        self.direction = np.array([direction[0], direction[1], 0.0 if len(direction) < 3 else direction[2]])
        self.x0 = wp.array(sc.wall_x[g.start:g.start + g.count].astype(np.float32), dtype=wp.vec3,
                           device=solver.model.device)
        """Positions of the group's particles at q = 0 (m), shape (count,)."""
        self._drive(motion)
        self.passes = [f"driven_translation({group}: {motion.source})"]

    def kinematics(self, state):
        s = self.solver
        wp.launch(motion_kernels.translate_walls, dim=self.group.count,
                  inputs=[self.x0, self.first, wp.vec3(*self.direction.astype(np.float32)), self.params, s.clock,
                          state.x, state.v, s.v_eval, state.a], device=s.model.device)

    def series(self, state) -> dict[str, float]:
        s = self.solver
        t = float(s.clock.numpy()[0])
        self._check_end(t)
        g = self.group
        f = s.wall_force.numpy()[g.start:g.start + g.count].astype(np.float64)
        force = float(np.sum(f[:, :3] @ self.direction))
        return {f"{self.name}.displacement": float(self.motion.evaluate(t)[0]), f"{self.name}.force": force}
