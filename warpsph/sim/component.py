"""The interface of feature components: moving walls, rigid bodies, damping zones, a case's series.

A scene declares a feature with a :class:`warpsph.scene.ComponentSpec`; the solver imports the
spec's module and builds the component (``spec.make(solver)``) only for scenes that hold it, so
Warp never compiles the kernels of features a scene does not use. Every hook a component may
implement is declared here, with what it may do; the solver calls them in the order of
:mod:`warpsph.sim.solver`'s step.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .state import State

if TYPE_CHECKING:  # annotations only: the solver imports this module
    from .solver import Solver


class Component:
    """Base of feature components; every hook does nothing here.

    The step hooks (``initialize`` to ``end_step``) are called with device arrays only, inside
    the step loop and so inside CUDA graphs: they launch kernels and never read device data back.
    ``series``, ``checkpoint_arrays`` and ``finish_result`` run on the host at output times or at
    the end of a run.
    """

    needs_wall_forces: bool = False
    """True when :meth:`after_forces` reads ``solver.wall_force`` (the fluid's load on every wall
    particle), so that the solver computes it every step, not only at output times."""

    def __init__(self, solver: Solver):
        self.solver = solver
        self.passes: list[str] = [type(self).__name__]
        """Names of the passes this component adds, for the run report (``result.stats["passes"]``)."""

    @property
    def moved_groups(self) -> list[str]:
        """Names of the wall groups whose motion this component sets (a rolling tank, a flap, a
        body); frame writers attach its ``NAME.*`` series to those groups."""
        return []

    @property
    def primary_group(self) -> str | None:
        """The wall group that the unprefixed body series of a run ("roll", "heave", "sway",
        "moment"...) describe, if this component writes them (the primary rigid body, the sloshing
        tank); None otherwise."""
        return None

    # -- inside the step (device only) --------------------------------------------------------------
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

    # -- on the host ---------------------------------------------------------------------------------
    def series(self, state: State) -> dict[str, float]:
        """Output-time values by series name (may read device data)."""
        return {}

    def checkpoint_arrays(self) -> dict:
        """The component's own device arrays a restart needs (name -> wp.array), beyond the State's
        (body_q and body_qd are saved with the State); :func:`warpsph.resume` copies them back."""
        return {}

    def finish_result(self, result):
        """Complete the :class:`warpsph.Result` of a finished (or stopped) run with what this
        component owns (the rigid bodies set ``result.capsized_at``)."""


def check_tank_holds_fluid(fluid_x, solid_x, what: str, hint: str) -> None:
    """Refuse a 2D tank's side-wall drag, which acts on all the scene's fluid, when some fluid (``fluid_x``,
    shape (n, 3) or (n, 2)) lies outside the box of the tank's own particles ``solid_x`` (m): ``what``
    names the tank in the error, ``hint`` says what to do."""
    pts = np.asarray(solid_x, dtype=float)[:, :2]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    fx = np.asarray(fluid_x, dtype=float)[:, :2]
    outside = np.any((fx < lo) | (fx > hi), axis=1)
    if outside.any():
        raise ValueError(f"side_wall_friction of {what}: {int(outside.sum())} fluid particles lie outside its extent "
                         f"{lo.round(4).tolist()}..{hi.round(4).tolist()} m (e.g. at {fx[outside][0].round(4).tolist()}); "
                         f"the drag acts on all the scene's fluid, so the tank must hold all of it ({hint})")
