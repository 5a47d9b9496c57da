"""Damping zones (sponge layers) that absorb waves at the ends of a wave tank.

A scene declares one with :func:`damping_zone`; the solver imports this module only then. Over the
strip between ``x0`` and ``x1`` the fluid velocity is relaxed towards rest after every step,

    dv/dt = -beta(x) v,   beta = beta_max ((x - x0) / (x1 - x0))^2,

integrated implicitly (see :mod:`warpsph.kernels.damping`). The quadratic growth keeps the change
of medium gradual: a wave entering the zone is damped over several wavelengths instead of being
reflected by a sudden step in beta. ``x1 < x0`` makes a zone at the left end of a tank. A zone of
a few wavelengths with beta_max a few times the wave frequency absorbs most of a linear wave; the
docs (``docs/validation/ballast.md``) give the reflection measured at the paper's settings.
"""

from __future__ import annotations

import math

import warp as wp

from .kernels import damping as damping_kernels
from .scene import ComponentSpec
from .solver import Component


def damping_zone(x0: float, x1: float, *, beta_max: float = 10.0, name: str = "damping") -> ComponentSpec:
    """Spec of a damping zone from ``x0`` (no damping) to ``x1`` (rate ``beta_max`` in 1/s) and beyond."""
    for key, val in (("x0", x0), ("x1", x1), ("beta_max", beta_max)):
        if not math.isfinite(val):
            raise ValueError(f"{key}={val} must be finite")
    if x0 == x1:
        raise ValueError(f"x0={x0} and x1={x1} must differ: the zone needs a length over which to grow")
    if not beta_max > 0:
        raise ValueError(f"beta_max={beta_max} must be a positive relaxation rate (1/s)")
    return ComponentSpec("warpsph.damping", "DampingZone",
                         dict(x0=float(x0), x1=float(x1), beta_max=float(beta_max), name=name))


class DampingZone(Component):
    """Relaxes the fluid velocity towards rest over a strip (see :func:`damping_zone`)."""

    def __init__(self, solver, *, x0, x1, beta_max, name):
        super().__init__(solver)
        self.x0, self.x1, self.beta_max, self.name = x0, x1, beta_max, name
        self.passes = [f"damping_zone({name}: {x0:g}..{x1:g} m)"]

    @classmethod
    def relocate(cls, kwargs: dict, prefix: str, shift):
        """The spec's keywords for a copy of the scene moved by ``shift`` (m) into a batch."""
        return dict(kwargs, x0=kwargs["x0"] + float(shift[0]), x1=kwargs["x1"] + float(shift[0]),
                    name=prefix + kwargs["name"])

    def end_step(self, state):
        s = self.solver
        if s.model.n_fluid:
            wp.launch(damping_kernels.damp_velocities, dim=s.model.n_fluid,
                      inputs=[state.x, s.clock, self.x0, self.x1, self.beta_max, state.v], device=s.model.device)
