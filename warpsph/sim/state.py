"""State: what evolves in time, as device arrays; the solver keeps two and steps from one to the other."""

from __future__ import annotations

import numpy as np
import warp as wp

from ..scene import Scene
from .model import Model, _floats, _vec3


class State:
    """What evolves in time. Fluid particles first, then walls; shape (n,) unless stated."""

    def __init__(self, model: Model, scene: Scene):
        d = model.device
        self.x = _vec3(np.concatenate([scene.fluid_x, scene.wall_x]), d)
        """Positions (m)."""
        self.x_lo = wp.zeros(model.n_fluid, dtype=wp.vec3, device=d)
        """The fluid's positions' remainder below float32 (m), shape (n_fluid,): the true position is
        x + x_lo. The drift adds each step's v dt to it (compensated summation), so that a slow
        particle far from the origin, whose step is below the spacing of float32 there (7.6e-6 m at
        100 m), still moves; kernels read x alone."""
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
