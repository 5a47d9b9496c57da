"""A linear model of the hull's roll coupled with the first sloshing mode of each ballast tank.

The free-surface correction of :func:`warpsph.cases.ballast.analysis.hydrostatics` assumes the
ballast water stays level while the hull heels (quasi-static). It sets the sign of the roll
stiffness, but not how fast an upright hull with negative GM leaves upright: the water must move
across its tank to shift its weight, and the tank's first sloshing period (2.1 s for case 2) is
longer than the time the quasi-static estimate gives for an e-folding (0.3 to 0.4 s).

Each tank's water is replaced by its classical equivalent mechanical model (a rectangular tank of
length L and depth h, per unit width; Graham and Rodriguez 1952, as in Ibrahim 2005, ch. 7): a
mass m1 = m 8 tanh(pi h/L) / (pi^3 h/L) on a lateral spring of frequency
w1^2 = (pi g / L) tanh(pi h / L), at h1 = h/2 - (L/pi) tanh(pi h / 2L) above the water's centroid,
and the rest of the water, m - m1, fixed to the hull at the height that keeps the water's centroid.
The hull, heeled by theta, with each sloshing mass displaced by x_k along its deck (hull frame):

    kinetic   1/2 I theta'^2 + sum 1/2 m1 (x_k' - z_k theta')^2
    potential 1/2 Delta g GM_solid' theta^2 + sum (1/2 m1 w1^2 x_k^2 + m1 g x_k theta)

with z_k the sloshing mass's height above G (negative below it), I the roll inertia of the hull,
its added inertia and the fixed water about G, and GM_solid' the frozen-water GM less the part of
the free-surface correction that the first modes do not carry (the higher modes, 1.4 % of it in
shallow water, taken as quasi-static). In the static limit x_k = -g theta / w1^2, and the stiffness
is Delta g GM with the free-surface correction whole: the model's statics are the hydrostatics'.

A linear conservative system with an indefinite stiffness always has a real growing mode (GM < 0
is unstable however the water moves); what the coupling changes is its rate. Damping of the roll
(``roll_damping``, N m s per metre) and of the sloshing (``tank_damping_ratio``, of critical) lower
it further. Not modelled: the hull's sway and heave (their coupling with roll through the sea),
the water's own rotational inertia, the nonlinear sloshing of a shallow tank at large heel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import CaseParams
from .analysis import added_roll_inertia, hydrostatics
from .ship import ShipSpec, ballast_tanks, ship_mass, ship_spec


@dataclass(frozen=True)
class SloshingMode(CaseParams):
    """The first sloshing mode of one ballast tank as a mass on a spring (SI, per metre of length)."""

    length: float
    """Tank length L across the ship (m)."""
    depth: float
    """Water depth h (m)."""
    mass: float
    """The tank's water (kg/m)."""
    sloshing_mass: float
    """m1 (kg/m)."""
    omega: float
    """w1 (rad/s); the first sloshing period is 2 pi / w1."""
    height: float
    """z1: height of the sloshing mass above G (m; negative below it)."""
    fixed_height: float
    """Height above G of the water that moves with the hull (m)."""
    moment_share: float
    """Share of the tank's static free-surface moment rho g L^3 / 12 that this mode carries."""


def first_sloshing_mode(length: float, depth: float, bottom_above_g: float, *, rho0: float = 1000.0,
                        g: float = 9.81) -> SloshingMode:
    """The first mode of a rectangular tank ``length`` x ``depth`` (m) whose floor is
    ``bottom_above_g`` (m) above G."""
    if not (length > 0 and depth > 0):
        raise ValueError(f"length={length}, depth={depth} must be positive (m)")
    m = rho0 * length * depth
    r = math.pi * depth / length
    m1 = m * 8.0 * math.tanh(r) / (math.pi ** 3 * depth / length)
    w1 = math.sqrt(math.pi * g / length * math.tanh(r))
    centroid = bottom_above_g + 0.5 * depth
    z1 = centroid + 0.5 * depth - length / math.pi * math.tanh(0.5 * r)
    z0 = (m * centroid - m1 * z1) / (m - m1)
    share = m1 * g / (w1 * w1) / (rho0 * length ** 3 / 12.0)
    return SloshingMode(length=length, depth=depth, mass=m, sloshing_mass=m1, omega=w1, height=z1, fixed_height=z0,
                        moment_share=share)


@dataclass(frozen=True)
class CoupledRoll(CaseParams):
    """The coupled model of a case (SI, per metre of length)."""

    case: int
    H: float
    GM: float
    """Free-surface GM of the hydrostatics (m)."""
    GM_solid: float
    """GM with the ballast water frozen (m)."""
    inertia: float
    """Roll inertia about G of the hull, its added inertia and the fixed water (kg m^2/m)."""
    modes: tuple[SloshingMode, ...]
    growth_rate: float
    """Largest real part of the eigenvalues (1/s); positive: the upright hull leaves upright as exp(rate t)."""
    quasi_static_rate: float
    """sqrt(Delta g |GM| / I') with the water level at every instant and I' the same inertia with
    the sloshing masses added as fixed: what the free-surface correction alone predicts (1/s)."""
    eigenvalues: tuple[complex, ...]
    """All eigenvalues of the linear system (1/s)."""


def coupled_roll(case: int, H: float, *, params: ShipSpec | dict | None = None, hull_inertia: float | None = None,
                 added_inertia: float | None = None, roll_damping: float = 0.0, tank_damping_ratio: float = 0.0,
                 rho0: float = 1000.0, g: float = 9.81) -> CoupledRoll:
    """The roll of ``case`` with G ``H`` m above the keel, coupled with its tanks' first sloshing modes.

    ``hull_inertia`` (kg m^2/m, default the ship's net inertia about G), ``added_inertia`` (default
    :func:`warpsph.cases.ballast.analysis.added_roll_inertia`), ``roll_damping`` (N m s/m) and
    ``tank_damping_ratio`` (of critical) as in the module docstring.
    """
    p = ship_spec(params)
    hs = hydrostatics(case, H, params=p, rho0=rho0)
    mass = ship_mass(case, p, rho0)
    tanks = ballast_tanks(case, p)
    if roll_damping < 0 or tank_damping_ratio < 0:
        raise ValueError(f"roll_damping={roll_damping}, tank_damping_ratio={tank_damping_ratio} must not be negative")
    modes = tuple(first_sloshing_mode(x1 - x0, tanks.water_depth, y0 - H, rho0=rho0, g=g)
                  for (x0, x1, y0, _) in tanks.tanks)
    inertia = (p.hull.inertia if hull_inertia is None else hull_inertia)
    inertia += added_roll_inertia(hs, rho0) if added_inertia is None else added_inertia
    inertia += sum((md.mass - md.sloshing_mass) * md.fixed_height ** 2 for md in modes)
    # the higher modes' part of the free-surface correction, taken as quasi-static
    rest = sum((1.0 - md.moment_share) * rho0 * md.length ** 3 / 12.0 for md in modes)
    k_roll = mass.total * g * hs.GM_solid - g * rest
    n = 1 + len(modes)
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    M[0, 0] = inertia + sum(md.sloshing_mass * md.height ** 2 for md in modes)
    K[0, 0] = k_roll
    C[0, 0] = roll_damping
    for k, md in enumerate(modes, start=1):
        M[0, k] = M[k, 0] = -md.sloshing_mass * md.height
        M[k, k] = md.sloshing_mass
        K[0, k] = K[k, 0] = md.sloshing_mass * g
        K[k, k] = md.sloshing_mass * md.omega ** 2
        C[k, k] = 2.0 * tank_damping_ratio * md.sloshing_mass * md.omega
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    eig = np.linalg.eigvals(A)
    # the same hull with the water level at every instant: I' lambda^2 + c lambda = Delta g |GM|
    frozen = M[0, 0]
    k_free = -mass.total * g * hs.GM
    quasi = (-roll_damping + math.sqrt(roll_damping ** 2 + 4.0 * frozen * k_free)) / (2.0 * frozen) if k_free > 0 else 0.0
    return CoupledRoll(case=case, H=float(H), GM=hs.GM, GM_solid=hs.GM_solid, inertia=float(inertia), modes=modes,
                       growth_rate=float(eig.real.max()), quasi_static_rate=float(quasi),
                       eigenvalues=tuple(complex(e) for e in sorted(eig, key=lambda e: -e.real)))
