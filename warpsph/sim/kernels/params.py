"""The physical and numerical constants every fluid pass reads, as one Warp struct."""

import warp as wp

LINEAR_EOS = wp.constant(0)
TAIT_EOS = wp.constant(1)

FLUID = wp.constant(0)
WALL = wp.constant(1)

# slots of the solver's clock, a float64 device array read by every kernel that needs the time
# (see kernels/integrate.py): t, dt of the step in progress, dt for the next step, output target
# time, smallest stable dt since the last health check
T = wp.constant(0)
DT = wp.constant(1)
DT_NEXT = wp.constant(2)
T_TARGET = wp.constant(3)
DT_MIN = wp.constant(4)


@wp.struct
class FluidParams:
    h: float
    """Smoothing length (m)."""
    support: float
    """Kernel support radius 2h (m)."""
    kernel: int
    """Kernel id (0 cubic spline, 1 Wendland C2)."""
    norm: float
    """Kernel normalisation constant alpha_d (1/m^dim)."""
    rho0: float
    """Reference density (kg/m^3)."""
    c0: float
    """Numerical speed of sound (m/s)."""
    eos: int
    """Equation of state: 0 linear P = c0^2 (rho - rho0) (paper eq. 10), 1 Tait."""
    gamma: float
    """Tait exponent."""
    mu: float
    """Dynamic viscosity of the Morris term (Pa s)."""
    delta: float
    """delta-SPH density diffusion coefficient (0 switches it off)."""
    alpha: float
    """Monaghan artificial viscosity coefficient (0 switches it off)."""
    gravity: wp.vec3
    """Gravitational acceleration (m/s^2)."""
    wall_pressure_floor: float
    """Smallest pressure a wall particle takes from the Adami extrapolation (Pa); -3e38: none."""
    floor_fluid_at_walls: wp.bool
    """Whether the fluid's own pressure is floored at ``wall_pressure_floor`` where it meets a wall (the
    fluid-wall pair terms and the walls' extrapolation), so that no tension acts across a wall."""
    wall_contact_accel: float
    """K = wall_contact c0^2 / dx (m/s^2), the contact acceleration of a fluid particle at distance 0
    (0: no contact repulsion)."""
    wall_contact_radius: float
    """r0 = wall_contact_distance dx (m), the range of the contact repulsion."""


@wp.func
def pressure_from_density(rho: float, prm: FluidParams):
    """Equation of state (Pa)."""
    if prm.eos == TAIT_EOS:
        b = prm.rho0 * prm.c0 * prm.c0 / prm.gamma
        return b * (wp.pow(rho / prm.rho0, prm.gamma) - 1.0)
    return prm.c0 * prm.c0 * (rho - prm.rho0)


@wp.func
def density_from_pressure(p: float, prm: FluidParams):
    """Inverse of the equation of state (kg/m^3)."""
    if prm.eos == TAIT_EOS:
        b = prm.rho0 * prm.c0 * prm.c0 / prm.gamma
        return prm.rho0 * wp.pow(wp.max(p / b + 1.0, 1.0e-3), 1.0 / prm.gamma)
    return prm.rho0 + p / (prm.c0 * prm.c0)


@wp.func
def sound_speed(rho: float, prm: FluidParams):
    """Local speed of sound sqrt(dP/drho) (m/s)."""
    if prm.eos == TAIT_EOS:
        return prm.c0 * wp.pow(rho / prm.rho0, 0.5 * (prm.gamma - 1.0))
    return prm.c0
