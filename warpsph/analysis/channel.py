"""Oscillating flow between two plates: the friction of the walls beside a 2D section.

A 2D model of a tank stands for a section of a tank of width b (across the plane). The two walls
beside the section, which the model leaves out, each carry a Stokes layer of thickness
sqrt(2 nu / omega): negligible for water in SPHERIC 9's 0.062 m tank (0.7 mm), a third of the width
for its glycerin (20 mm). The exact solution of the flow driven between two plates by a pressure
gradient oscillating at omega gives the walls' friction per unit mass as a complex multiple of the
mean velocity, -kappa_c u_mean (Womersley's solution for plates):

    z = (b / 2) sqrt(i omega / nu),   F = 1 - tanh(z) / z,   kappa_c = i omega (1 / F - 1).

Its real part is the rate (1/s) at which the walls take the flow's energy; the imaginary part
over omega is the walls' share in the flow's inertia (the liquid their layers hold back), which
lowers the sloshing frequency by a factor 1 / sqrt(1 + Im kappa_c / omega). Limits: thin layers give Re kappa_c = (2 / b) sqrt(nu omega / 2), thick ones the
Hele-Shaw value 12 nu / b^2.
"""

from __future__ import annotations

import cmath
import math


def side_wall_friction(width: float, nu: float, omega: float) -> complex:
    """kappa_c (1/s) of the flow between plates ``width`` (m) apart, kinematic viscosity ``nu``
    (m^2/s), angular frequency ``omega`` (rad/s); see the module."""
    for name, val in (("width", width), ("nu", nu), ("omega", omega)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
            raise ValueError(f"{name}={val!r} must be a positive number (SI)")
    z = 0.5 * width * cmath.sqrt(1j * omega / nu)
    if abs(z) < 1.0e-3:
        # tanh(z)/z loses its digits to cancellation: the series' first terms
        return complex(12.0 * nu / width ** 2, omega / 5.0)
    f = 1.0 - cmath.tanh(z) / z
    return 1j * omega * (1.0 / f - 1.0)


def side_wall_friction_rate(width: float, nu: float, omega: float) -> float:
    """Re kappa_c (1/s): the side walls' friction as a linear drag on the section's flow."""
    return side_wall_friction(width, nu, omega).real


def side_wall_inertia(width: float, nu: float, omega: float) -> float:
    """Im kappa_c / omega: the side walls' share in the section's flow inertia (dimensionless; 0.012 for
    water, 0.20 for glycerin in SPHERIC 9's tank at its first mode)."""
    return side_wall_friction(width, nu, omega).imag / omega
