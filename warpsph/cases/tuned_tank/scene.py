"""SPHERIC test case 9 (CEHINAV, Bulian et al. 2010): a tank of liquid damping the free roll of a
structure pinned on an axis, excited by a mass moved along a rail through the axis.

The structure is a pinned rigid body (:meth:`warpsph.SceneBuilder.add_rigid_body` with ``pin``)
whose mechanics are the experiment's equation (assets/data/tuned_tank_spheric_tc9/README.md):

    (I0 + m xi^2) theta'' + 2 m xi xi' theta' - g S_G sin(theta) + m g xi cos(theta)
        = -K_df sign(theta') - B theta' + Q_fluid

declared as loads (:mod:`warpsph.features.rigid.loads`): ``restoring_moment(-g S_G)``,
``linear_damping(B)``, ``dry_friction(K_df)`` (sign smoothed) and ``moving_mass(m, xi(t))``.
The 2D section stands for the tank's 0.062 m width: every constant is divided by it (per metre),
so the fluid's moment per metre enters as Q_fluid / width. theta is counter-clockwise positive
and xi runs along the body's +x axis: with these signs the equation integrated from the record's
xi(t) follows the record's empty-tank roll (docs/validation/experiments.md (SPHERIC 9)).

Frame: the inner bottom-left corner of the tank at (0, 0) at theta = 0, the axis at
(length / 2, 0.470).
"""

from __future__ import annotations

import functools
import math
from typing import ClassVar
from dataclasses import dataclass

import numpy as np

from ...analysis.channel import side_wall_friction_rate, side_wall_inertia as channel_inertia
from ...features.rigid import loads as body_loads
from ...features.rigid.without_fluid import integrate
from ...references import data_path
from ...scene import Scene, SceneBuilder
from ...scene.geometry import rolled_domain
from ..params import CaseParams

RECORD = ("tuned_tank_spheric_tc9", "moving_mass_and_roll.txt")
"""The SPHERIC 9 record (:func:`warpsph.references.data_path`; time, xi and its rates in mm, mm/s, mm/s^2, raw xi,
roll empty, water, oil, glycerin in degrees)."""

LIQUIDS = {"water": (998.0, 8.94e-4), "oil": (990.0, 0.045), "glycerin": (1261.0, 0.934)}
"""The experiment's liquids at 19 C: density (kg/m^3) and dynamic viscosity (Pa s)."""

ROLL_COLUMNS = {None: 5, "water": 6, "oil": 7, "glycerin": 8}
"""Column of each measured roll in the record (None: the empty tank)."""

LENGTH, HEIGHT, WIDTH, FILL, AXIS_HEIGHT = 0.900, 0.508, 0.062, 0.092, 0.470
"""The tank (m): inner length, inner height, width across the 2D plane, liquid depth, axis above the bottom."""
I0, S_G, MASS, K_DF, B = 26.9, -29.2, 4.978, 0.540, 0.326
"""The structure: inertia about the axis (kg m^2), static moment (kg m, G below the axis), the moving
mass (kg), dry friction (N m), linear damping (N m s/rad)."""

STEPS_PER_SECOND = 1000.0
"""A rate (steps per second) for the run time an input implies in refusals: a round figure for scale,
not a measurement of any device."""


@dataclass(frozen=True)
class TunedTankParams(CaseParams):
    """What :func:`tuned_tank_spheric_tc9` built (``scene.params``)."""
    # a rolled tank whose waves hit the walls, as the sloshing tank's: its bound by analogy (not measured)
    health_bounds: ClassVar[dict[str, float]] = {"max_density_error": 0.10}

    liquid: str
    """"water", "oil" or "glycerin"."""
    rho: float
    """Density of the liquid (kg/m^3), the scene's rho0."""
    mu: float
    """Dynamic viscosity of the liquid (Pa s)."""
    length: float
    """Inner length of the tank (m)."""
    height: float
    """Inner height of the tank (m)."""
    width: float
    """Width of the tank across the 2D plane (m): the structure's constants are divided by it."""
    fill: float
    """Depth of the liquid at rest (m)."""
    pin: tuple[float, float]
    """The roll axis (m) in the scene frame."""
    inertia: float
    """I0, the structure's inertia about the axis (kg m^2, whole width)."""
    restoring: float
    """-g S_G, the structure's restoring moment per radian (N m/rad, whole width)."""
    damping: float
    """B (N m s/rad, whole width)."""
    friction: float
    """K_df (N m, whole width)."""
    friction_smoothing: float
    """Roll rate below which the friction's sign is smoothed (rad/s)."""
    moving_mass: float
    """m (kg)."""
    t_end: float
    """The end time the scene was checked for (s): the record covers it."""
    acoustic_dt: float
    """CFL h / c0 at rest (s)."""
    viscous_dt: float
    """0.125 h^2 rho / mu (s): the viscous limit of the time step."""
    side_wall_friction: float = 0.0
    """The drag of the walls across the plane on the liquid (1/s; 0: left out, ``side_walls=False``)."""
    side_wall_inertia: float = 0.0
    """The same walls' share of the liquid's flow inertia (Im kappa_c / omega_1; 0: not modelled)."""


def record_path() -> str:
    """The record's file (:func:`warpsph.references.data_path`: the package's copy, or ``$WARPSPH_DATA``'s)."""
    return data_path(*RECORD)


def read_record(path: str | None = None) -> np.ndarray:
    """The record as a float64 array (rows, 9), columns as in :data:`RECORD` (read once per path)."""
    return _read(path or record_path())


@functools.lru_cache(maxsize=2)
def _read(path: str) -> np.ndarray:
    data = np.loadtxt(path, skiprows=1)
    data.setflags(write=False)
    return data


def measured_roll(liquid: str | None, path: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(times (s), roll (rad)) measured with ``liquid`` (None: the empty tank)."""
    if liquid not in ROLL_COLUMNS:
        raise ValueError(f"liquid={liquid!r} must be one of {list(ROLL_COLUMNS)}")
    d = read_record(path)
    return d[:, 0].copy(), np.radians(d[:, ROLL_COLUMNS[liquid]])


def structure_loads(*, width: float = WIDTH, friction_smoothing: float = 1.0e-3, path: str | None = None, g: float = 9.81):
    """The experiment's mechanics as loads, per metre of a section standing for ``width`` (m)."""
    d = read_record(path)
    return [body_loads.restoring_moment(-g * S_G / width),
            body_loads.linear_damping(B / width),
            body_loads.dry_friction(K_DF / width, smoothing=friction_smoothing),
            body_loads.moving_mass(MASS / width, d[:, 0], d[:, 1] * 1e-3, dxi=d[:, 2] * 1e-3, ddxi=d[:, 3] * 1e-3,
                                   source="SPHERIC 9 record")]


def _outline(length, height):
    # counter-clockwise: with side="right" the wall layers grow outwards
    return np.array([(0.0, 0.0), (length, 0.0), (length, height), (0.0, height), (0.0, 0.0)])


def first_mode_frequency(fill: float = FILL, g: float = 9.81) -> float:
    """The tank's first sloshing mode at rest, omega_1 = sqrt(g k tanh(k fill)), k = pi / length (rad/s):
    3.26 rad/s at the experiment's fill, where the structure's own roll frequency lies too."""
    k = math.pi / LENGTH
    return math.sqrt(g * k * math.tanh(k * fill))


def side_wall_rate(liquid: str, *, fill: float = FILL, g: float = 9.81, rho: float | None = None,
                   mu: float | None = None) -> float:
    """The drag (1/s) of the tank's two walls across the plane, 0.062 m apart, on ``liquid`` sloshing
    at the first mode's frequency (:func:`warpsph.analysis.channel.side_wall_friction_rate`): about
    0.04 1/s for water, 0.33 for the oil, 2.4 for the glycerin (whose Stokes layers, 21 mm thick,
    fill two thirds of the width)."""
    rho0, mu0 = LIQUIDS[liquid]
    rho, mu = rho0 if rho is None else rho, mu0 if mu is None else mu
    return side_wall_friction_rate(WIDTH, mu / rho, first_mode_frequency(fill, g))


def side_wall_inertia_share(liquid: str, *, fill: float = FILL, g: float = 9.81, rho: float | None = None,
                            mu: float | None = None) -> float:
    """The same walls' share of the liquid's flow inertia at the first mode (Im kappa_c / omega_1,
    :func:`warpsph.analysis.channel.side_wall_inertia`): 0.012 for water, 0.084 for the oil, 0.20 for the
    glycerin."""
    rho0, mu0 = LIQUIDS[liquid]
    rho, mu = rho0 if rho is None else rho, mu0 if mu is None else mu
    return channel_inertia(WIDTH, mu / rho, first_mode_frequency(fill, g))


def tank_builder(liquid: str | None, dx: float, *, fill: float = FILL, friction_smoothing: float = 1.0e-3,
                 max_roll: float = math.radians(30.0), path: str | None = None, side_walls: bool = True,
                 side_wall_inertia: bool = False, **physics) -> SceneBuilder:
    """The builder of the tank with its liquid (``liquid`` None: no fluid; its bodies are then the
    mechanics alone, :func:`empty_tank_roll`). ``side_walls``: the liquid feels the two walls across
    the plane (:func:`side_wall_rate`)."""
    g = float(physics.get("gravity", 9.81))
    if liquid is not None:
        rho, mu = LIQUIDS[liquid]
        physics.setdefault("rho0", rho)
        physics.setdefault("mu", mu)
        if physics.get("c0") is None and physics.get("v_max") is None:
            # the fastest wall point at a roll rate of max_roll * omega_n, plus a bore of the liquid's depth
            omega_n = math.sqrt(-g * S_G / I0)
            r_max = math.hypot(0.5 * LENGTH, AXIS_HEIGHT)
            physics["v_max"] = max_roll * omega_n * r_max + 2.0 * math.sqrt(g * fill)
    b = SceneBuilder(dim=2, dx=dx, **physics)
    if liquid is not None:
        b.add_fluid_box((0.0, 0.0), (LENGTH, fill))
    pin = (0.5 * LENGTH, AXIS_HEIGHT)
    # G on the axis: the structure's weight is the restoring load -g S_G sin(theta), its inertia I0
    # about the axis; the mass of a pinned body acts only through its weight at G (here on the pin)
    kappa = share = 0.0
    if side_walls and liquid is not None:
        kappa = side_wall_rate(liquid, fill=fill, g=g, rho=float(b.physics.rho0), mu=float(b.physics.mu))
        if side_wall_inertia:
            share = side_wall_inertia_share(liquid, fill=fill, g=g, rho=float(b.physics.rho0), mu=float(b.physics.mu))
    elif side_wall_inertia:
        raise ValueError("side_wall_inertia=True needs side_walls=True (the two are one friction's two parts)")
    b.add_rigid_body(name="tank", polylines=[_outline(LENGTH, HEIGHT)], thickness=b.wall_layers * dx,
                     mass=1.0 / WIDTH, inertia=I0 / WIDTH, cog=pin, pin=pin, displace=False, primary=True,
                     loads=structure_loads(friction_smoothing=friction_smoothing, path=path, g=g),
                     side_wall_friction=kappa, side_wall_inertia=share)
    b.width = WIDTH
    b.name = "tuned_tank_spheric_tc9"
    return b


def tuned_tank_spheric_tc9(liquid: str | None = "water", dx: float = 0.01, *, t_end: float = 31.5,
                           fill: float = FILL, friction_smoothing: float = 1.0e-3, max_roll: float = math.radians(30.0),
                           max_steps: int = 10_000_000, cfl: float = 0.25, path: str | None = None,
                           side_walls: bool = True, side_wall_inertia: bool = False, **physics) -> Scene:
    """SPHERIC 9: the tank 0.900 x 0.508 m, ``fill`` (m) of ``liquid`` ("water", "oil", "glycerin"),
    rolling freely about the axis 0.470 m above its bottom under the moving mass of the record.

    ``t_end`` (s): the run's end, checked against the record (31.524 s) and against the steps it
    takes: with the viscous limit 0.125 h^2 rho / mu of the time step (glycerin), a run of more than
    ``max_steps`` steps at ``cfl`` (the run's) is refused, naming the step and the run time.
    ``max_roll`` (rad): the largest roll the domain box and the speed of sound are made for.
    ``friction_smoothing`` (rad/s): the dry friction's sign is tanh(theta' / smoothing).
    ``side_walls`` (default True): the two walls across the plane (0.062 m apart), which a 2D section
    leaves out, drag the liquid towards the tank's motion at :func:`side_wall_rate`
    (``params.side_wall_friction``). Measured on 2026-12-25 (docs/validation/experiments.md, SPHERIC 9):
    they take the glycerin's roll reduction from 76 % to 64 % (measured 54 %), the oil's from 67.6 %
    to 66.8 % (66.8 %), and leave the water's within half a point; False: the 2D section alone.
    ``side_wall_inertia`` (default False): the walls' share of the flow's inertia too
    (:func:`side_wall_inertia_share`, ``params.side_wall_inertia``). Measured on 2026-12-25: it takes the
    glycerin's reduction from 64.1 % to 65.6 %, away from the measured 54 % (docs/validation/experiments.md).
    ``physics`` goes to :class:`warpsph.SceneBuilder` (rho0 and mu default to the liquid's).
    ``liquid=None`` (the empty tank) has no fluid to simulate: :func:`empty_tank_roll` integrates
    its mechanics by the same kernels.

    Series: ``roll`` (rad), ``tank.moment`` (the fluid's moment about the axis, N m per metre; times
    the width 0.062 m it is Q_fluid), ``tank.external_moment``, ``tank.inertia`` (per metre).
    """
    if liquid is None:
        raise ValueError("liquid=None (the empty tank) has no fluid to simulate: integrate its mechanics with "
                         "warpsph.cases.tuned_tank.scene.empty_tank_roll (the same kernels, no fluid)")
    if liquid not in LIQUIDS:
        raise ValueError(f"liquid={liquid!r} must be one of {list(LIQUIDS)} (or None: the empty tank)")
    if not (isinstance(dx, (int, float)) and math.isfinite(dx) and 0 < dx <= fill / 3):
        raise ValueError(f"dx={dx!r} must be a positive particle spacing (m) of at most fill / 3 = {fill / 3:.4g} "
                         "(three particle layers of liquid)")
    for name, val in (("t_end", t_end), ("fill", fill), ("max_roll", max_roll), ("cfl", cfl)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
            raise ValueError(f"{name}={val!r} must be a positive number")
    if fill >= HEIGHT:
        raise ValueError(f"fill={fill} must be below the tank's height {HEIGHT} m")
    end = float(read_record(path)[-1, 0])
    if t_end > end + 1e-9:
        raise ValueError(f"t_end={t_end:g} s is past the end of the moving mass's record ({end:g} s): after it the "
                         f"mass would stand still; give t_end <= {end:g}")
    b = tank_builder(liquid, dx, fill=fill, friction_smoothing=friction_smoothing, max_roll=max_roll, path=path,
                     side_walls=side_walls, side_wall_inertia=side_wall_inertia, **physics)
    scene = b.build()
    rho, mu = float(b.physics.rho0), float(b.physics.mu)
    acoustic = cfl * scene.h / scene.c0
    viscous = 0.125 * scene.h ** 2 * rho / mu if mu > 0 else math.inf
    steps = t_end / min(acoustic, viscous)
    if steps > max_steps:
        limit = "the viscous limit 0.125 h^2 rho / mu" if viscous < acoustic else "the acoustic limit CFL h / c0"
        raise ValueError(
            f"{liquid} (mu = {mu:g} Pa s) at dx = {dx:g} m: {limit} makes the time step {min(acoustic, viscous):.3g} s "
            f"(acoustic {acoustic:.3g} s, viscous {viscous:.3g} s), {steps:,.0f} steps to t_end = {t_end:g} s, "
            f"more than max_steps = {max_steps:,}: at {STEPS_PER_SECOND:,.0f} steps/s that is "
            f"{steps / STEPS_PER_SECOND / 3600:.1f} hours. Coarsen dx (the viscous step grows as dx^2), shorten t_end "
            "or raise max_steps")
    pin = np.array([0.5 * LENGTH, AXIS_HEIGHT])
    lo, hi = rolled_domain(scene, pivot=pin, max_angle=max_roll, samples=31)
    g = float(b.physics.gravity)
    params = TunedTankParams(
        liquid=liquid, rho=rho, mu=mu, length=LENGTH, height=HEIGHT, width=WIDTH, fill=float(fill),
        pin=(float(pin[0]), float(pin[1])), inertia=I0, restoring=-g * S_G, damping=B, friction=K_DF,
        friction_smoothing=float(friction_smoothing), moving_mass=MASS, t_end=float(t_end), acoustic_dt=acoustic,
        viscous_dt=viscous, side_wall_friction=float(b.bodies[0].get("side_wall_friction", 0.0)),
        side_wall_inertia=float(b.bodies[0].get("side_wall_inertia", 0.0)))
    return scene.replace(domain=(lo, hi), params=params)


def empty_tank_roll(t_end: float = 31.5, *, dt: float = 1.0e-3, output_dt: float = 0.01,
                    friction_smoothing: float = 1.0e-3, device: str = "cpu", path: str | None = None):
    """The empty tank: the structure's equation with the record's xi(t), integrated by the rigid
    bodies' own kernels (:func:`warpsph.features.rigid.without_fluid.integrate`). Returns (times (s), roll (rad))."""
    end = float(read_record(path)[-1, 0])
    if not (math.isfinite(t_end) and 0 < t_end <= end + 1e-9):
        raise ValueError(f"t_end={t_end!r} must be positive and at most the record's end {end:g} s")
    b = tank_builder(None, 0.02, friction_smoothing=friction_smoothing, path=path)
    times, q, _ = integrate(b.bodies, t_end, dt=dt, output_dt=output_dt, gravity=b.g, device=device)
    return times, q[:, 0, 2]
