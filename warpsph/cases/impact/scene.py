"""SPHERIC benchmark 10 (Souto-Iglesias, Botia-Vera et al. 2011): sloshing impacts in a rolling tank.

A closed tank 0.900 x 0.508 m holding 0.093 m of water rolls about the middle of its bottom line by
the measured (smoothed) roll record of the experiment (``assets/data/sloshing_spheric_tc10``); the
pressure of sensor 1, on the left wall at the still-water level, is recorded as a 4.5 mm sensor
measures it (:mod:`.series`).

Frames and signs. The tank frame has its origin at the middle of the bottom line, x to the right,
y up (the README's z), so the walls' inner faces are x = +-L/2, y = 0 and y = H, and the roll axis
is the origin. The walls turn counter-clockwise by a positive angle
(:func:`warpsph.features.moving_walls.spec.driven_rotation`) and are driven by :data:`RECORD_SIGN`
times the record's angle. The README reads a positive record angle as raising the LEFT wall (the
sensor's), i.e. clockwise, which would make the sign -1; the record of sensor 1 says the opposite
(see :data:`RECORD_SIGN`), so the sign here is +1: a positive angle lowers the sensor's wall. The
series ``roll`` is the record's angle (rad), so it compares with the file directly.
"""

from __future__ import annotations

import math
import os
from typing import ClassVar
from dataclasses import dataclass

import numpy as np

from ...analysis.channel import side_wall_friction_rate
from ...features.moving_walls.motion import read_record, record
from ...features.moving_walls.spec import driven_rotation
from ...references import data_path
from ...scene import ComponentSpec, Scene, SceneBuilder
from ...scene.geometry import rolled_domain
from ..params import CaseParams

FOLDER = "sloshing_spheric_tc10"
"""The experiment's folder of records (:func:`warpsph.references.data_path`)."""

RECORD_SIGN = 1.0
"""Counter-clockwise tank angle per unit of the record's angle: a positive angle lowers the left wall,
where sensor 1 is. The README says the opposite (positive raises the left wall, so -1); the measured
pressure refutes it. Over the quasi-static start (0.2 to 0.9 s, the record rising to +3.9 deg) sensor 1
is submerged ever deeper (its mean pressure rises from 10 to 340 Pa; the hydrostatic head of a wall
0.45 m from the axis lowered by 3.9 deg is 300 Pa), so the positive roll lowers its wall. Driven with
-1 (dx = 0.01 m, 2026-12-16, docs/results/spheric10_cpu_2026-12-16) the simulated sensor dries over that
start (0 Pa from 0.6 s), is wet from 1.4 to 2.2 s while the measured one is dry, and dry over the
first measured impact and its plateau (2.3 to 2.9 s): the wrong phase throughout. (Equivalently the
README's sign holds and the sensor is on the right wall: a mirror image, the same run.)"""

TC10 = dict(length=0.900, height=0.508, width=0.062, fill=0.093, sensor_height=0.093, sensor_size=0.0045,
            rho0=998.0, mu=8.94e-4, period=1.6366)
"""The experiment (README): inner tank (m), water depth (m), sensor 1's centre above the bottom and
its face (m), water at 19 C (kg/m^3, Pa s), the roll's period (s, 0.85 of the first mode's)."""

MAX_DENSITY_ERROR = 0.10
"""Health bound on the compression rho / rho0 - 1 of a run of this case (``run(..., max_density_error=...)``),
in place of the package's 5 %: an impact's water hammer rho0 c0 u compresses the water at the wall by
about u / c0, and the fronts and splashes meet the walls at up to 0.75 v_max. Measured (2026-12-16):
5.4 % at dx = 0.015 m, c0 = 33.4 m/s (the run-up at the right wall at 3.26 s, u = 2.5 m/s); 10.4 % at
dx = 0.01 m, c0 = 20.9 m/s (the third impact, u = 3.05 m/s). As the dam break's 8 %
(``DamBreakParams.health_bounds``)."""

IMPACTS = ((2.375, 3683.0), (4.067, 3890.0), (5.672, 2663.0), (7.303, 7148.0))
"""(time s, peak Pa) of the four impacts in the README's record of sensor 1."""
PEAK_STD = 700.0
"""Standard deviation (Pa) of the first impact's peak over the experiment's 100 repeats (README)."""


def side_wall_rate(*, rho: float = TC10["rho0"], mu: float = TC10["mu"]) -> float:
    """The drag (1/s) of the tank's front and back walls, ``TC10["width"]`` apart, on the water oscillating
    at the roll's frequency (:func:`warpsph.analysis.channel.side_wall_friction_rate`): 0.043 1/s for the
    experiment's water, whose Stokes layers (0.7 mm) are thin beside the width."""
    return side_wall_friction_rate(TC10["width"], mu / rho, 2.0 * math.pi / TC10["period"])


def measured_roll(path: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(times s, roll angle rad) of the record, in its own sign (positive: the left wall down, :data:`RECORD_SIGN`)."""
    return read_record(path or data_path(FOLDER, "roll_angle.txt"), scale=math.pi / 180.0)


def measured_pressure(path: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(times s, pressure Pa) of sensor 1, sorted by time (the file's rows are not)."""
    t, p = read_record(path or data_path(FOLDER, "pressure_sensor1.txt"))
    order = np.argsort(t, kind="stable")
    return t[order], p[order]


@dataclass(frozen=True)
class Spheric10Params(CaseParams):
    """What :func:`sloshing_spheric_tc10` built (``scene.params``); SI units, tank frame of the module docstring."""
    health_bounds: ClassVar[dict[str, float]] = {"max_density_error": MAX_DENSITY_ERROR}

    length: float
    """Inner length of the tank (m)."""
    height: float
    """Inner height of the tank (m)."""
    width: float
    """Width of the tank across the 2D plane (m); the experiment's 0.062 m (not used by the 2D run)."""
    fill: float
    """Depth of the water at rest (m)."""
    sensor_centre: tuple[float, float]
    """Sensor 1's centre on the left wall's face (x, y) in the tank frame at zero roll (m)."""
    record_sign: float
    """Counter-clockwise tank angle per unit of the record's angle (:data:`RECORD_SIGN`)."""
    sensor_size: float
    """Width of the sensor's face (m)."""
    sensor_points: int
    """Points over the face whose Shepard-interpolated pressures are averaged (:mod:`.series`)."""
    record: str
    """The roll record the tank follows (path)."""
    record_end: float
    """Last time of the record (s): a run must end by then."""
    roll_max: float
    """Largest |roll| of the record (rad)."""
    roll_rate_max: float
    """Largest |roll rate| of the record's spline (rad/s)."""
    wall_pressure_floor: float | None
    """Smallest wall pressure of the Adami extrapolation (Pa); None: none."""
    side_wall_friction: float = 0.0
    """Drag rate of the front and back walls on the water (1/s, :func:`side_wall_rate`); 0: the 2D section alone."""


def sloshing_spheric_tc10(dx: float = 0.004, *, t_end: float | None = None, record_path: str | None = None,
                          record_sign: float = RECORD_SIGN,
                          fill: float = TC10["fill"], sensor_height: float = TC10["sensor_height"],
                          sensor_size: float = TC10["sensor_size"], sensor_points: int = 5,
                          fall_height: float = TC10["height"], wall_pressure_floor: float | None = 0.0,
                          side_walls: bool = False, **physics) -> Scene:
    """The SPHERIC 10 tank of the module docstring, rolled by the measured record.

    ``t_end`` (s): the end of the run this scene is for; a record that ends before it is refused
    (after its end the walls would stop dead). ``record_path``: a roll record of the same form as
    the experiment's ``roll_angle.txt`` (time s, angle deg; default that file). ``record_sign``: the
    counter-clockwise angle per unit of the record's (default :data:`RECORD_SIGN`, +1; -1 is the
    README's reading).
    ``sensor_height`` (m above the bottom), ``sensor_size`` (m) and ``sensor_points``: sensor 1's
    face on the left wall, sampled at that many points (see :mod:`.series`).

    Physics: water at 19 C (rho0 = 998 kg/m^3, mu = 8.94e-4 Pa s) unless given; unless ``c0`` or
    ``v_max`` is given, v_max = (largest roll rate) x (farthest wall point from the axis) +
    sqrt(2 g ``fall_height``) (water falling through the tank's height, 3.16 m/s), c0 = 10 v_max = 33.3
    m/s. The bore's front speed 2 sqrt(g fill) of the sloshing tank (1.9 m/s, c0 = 20.9 m/s) is exceeded
    at the impacts: at dx = 0.01 m a particle met the left wall at 3.05 m/s at the third impact and
    the water there was compressed by 10.4 % (2026-12-16, docs/validation/experiments.md (SPHERIC 10)).
    ``wall_pressure_floor`` (Pa, default 0): as in :func:`warpsph.scenes.sloshing_tank`, walls only push.
    ``side_walls``: the water feels the front and back walls, 0.062 m apart, as a drag towards the
    tank's motion (:func:`side_wall_rate`; off by default: the 2D section alone).
    ``physics`` goes to :class:`warpsph.SceneBuilder`.

    Series: ``roll`` (rad, the record's convention), ``p1`` (Pa, sensor 1 averaged over its face),
    ``p1_centre`` (Pa, at its centre), ``tank.angle`` (rad, counter-clockwise) and ``tank.moment``.
    ``scene.params`` is a :class:`Spheric10Params`.
    """
    length, height = TC10["length"], TC10["height"]
    if not (isinstance(dx, (int, float)) and math.isfinite(dx) and dx > 0):
        raise ValueError(f"dx={dx!r} must be a positive particle spacing (m)")
    for name, val in (("fill", fill), ("sensor_height", sensor_height), ("sensor_size", sensor_size)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
            raise ValueError(f"{name}={val!r} must be a positive length (m)")
    if fill >= height:
        raise ValueError(f"fill={fill} must be below the tank height {height} m")
    if fill < 2 * dx:
        raise ValueError(f"fill={fill} m holds fewer than 2 particle layers at dx={dx}: use dx <= {fill / 2:g}")
    if not sensor_height + 0.5 * sensor_size < height:
        raise ValueError(f"sensor_height={sensor_height} m: the sensor's face must lie on the wall, below the lid "
                         f"at {height} m")
    if not (isinstance(sensor_points, int) and sensor_points >= 1):
        raise ValueError(f"sensor_points={sensor_points!r} must be a whole number, 1 or more")
    if not (isinstance(fall_height, (int, float)) and math.isfinite(fall_height) and fall_height > 0):
        raise ValueError(f"fall_height={fall_height!r} must be a positive height (m)")
    path = record_path or data_path(FOLDER, "roll_angle.txt")
    t_rec, roll = measured_roll(path)
    # the record starts at rest at 0 deg; zero_at_start keeps the walls where the scene puts them
    if record_sign not in (1.0, -1.0):
        raise ValueError(f"record_sign={record_sign!r} must be +1 or -1 (the counter-clockwise angle per unit of the "
                         "record's angle)")
    motion = record(t_rec, record_sign * roll, unit="rad", source=f"SPHERIC 10 roll ({os.path.basename(path)})")
    if t_end is not None:
        if not (isinstance(t_end, (int, float)) and math.isfinite(t_end) and t_end > 0):
            raise ValueError(f"t_end={t_end!r} must be a positive end time (s)")
        motion.covers(t_end)
    q_max, dq_max, _ = motion.extremes()
    if not q_max < math.pi / 4:
        raise ValueError(f"the record rolls the tank by {math.degrees(q_max):.1f} deg: is it in degrees (time s, "
                         f"angle deg)? ({path})")
    physics.setdefault("rho0", TC10["rho0"])
    physics.setdefault("mu", TC10["mu"])
    g = float(physics.get("gravity", 9.81))
    r_max = math.hypot(0.5 * length, height)
    if physics.get("c0") is None and physics.get("v_max") is None:
        physics["v_max"] = dq_max * r_max + math.sqrt(2.0 * g * fall_height)
    b = SceneBuilder(dim=2, dx=dx, wall_pressure_floor=wall_pressure_floor, **physics)
    b.add_fluid_box((-0.5 * length, 0.0), (0.5 * length, fill))
    b.add_walls(box=((-0.5 * length, 0.0), (0.5 * length, height)), name="tank")
    kappa = side_wall_rate(rho=float(b.physics.rho0), mu=float(b.physics.mu)) if side_walls else 0.0
    b.add_component(driven_rotation("tank", motion, pivot=(0.0, 0.0), name="tank", side_wall_friction=kappa))
    centre = (-0.5 * length, float(sensor_height))
    b.add_component(ComponentSpec("warpsph.cases.impact.series", "SensorSeries",
                                  dict(rotation="tank", centre=centre, size=float(sensor_size),
                                       points=int(sensor_points), record_sign=float(record_sign)),
                                  placement=None))
    b.width = TC10["width"]
    b.name = "sloshing_spheric_tc10"
    scene = b.build()
    params = Spheric10Params(length=length, height=height, width=TC10["width"], fill=float(fill),
                             sensor_centre=centre, record_sign=float(record_sign), sensor_size=float(sensor_size),
                             sensor_points=int(sensor_points),
                             record=path, record_end=motion.end, roll_max=q_max, roll_rate_max=dq_max,
                             wall_pressure_floor=wall_pressure_floor, side_wall_friction=kappa)
    return scene.replace(domain=rolled_domain(scene, pivot=(0.0, 0.0), max_angle=q_max), params=params)

