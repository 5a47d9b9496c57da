"""The damping-zone component: relaxes the fluid velocity over a strip (see :mod:`.spec`)."""

from __future__ import annotations

import warp as wp

from ...sim.component import Component
from . import kernels as damping_kernels

UNBOUNDED = 1.0e30
"""The bound (m) of a zone whose reach is not given: all the fluid."""


class DampingZone(Component):
    """Relaxes the fluid velocity towards rest over a strip (see :func:`damping_zone`)."""

    def __init__(self, solver, *, x0, x1, beta_max, name, reach=None):
        super().__init__(solver)
        self.x0, self.x1, self.beta_max, self.name = x0, x1, beta_max, name
        self.reach = (-UNBOUNDED, UNBOUNDED) if reach is None else (float(reach[0]), float(reach[1]))
        """x range (lo, hi) of the fluid the zone acts on (m); a batch member's own (see :func:`damping_zone`)."""
        where = "" if reach is None else f", fluid in {self.reach[0]:g}..{self.reach[1]:g} m"
        self.passes = [f"damping_zone({name}: {x0:g}..{x1:g} m{where})"]

    def end_step(self, state):
        s = self.solver
        if s.model.n_fluid:
            wp.launch(damping_kernels.damp_velocities, dim=s.model.n_fluid,
                      inputs=[state.x, s.clock, self.x0, self.x1, self.beta_max, self.reach[0], self.reach[1],
                              state.v], device=s.model.device)
