"""The paper's ship as numbers: :class:`ShipSpec`, the reference case of ``assets/ballast_ship.json``
as typed sections (tank, flap, hull, ballast, numerics), its tanks, masses and the wall thicknesses a
resolution can hold. Host side only; the scene and the analysis both read it.

A spec is frozen: change a number with nested overrides, ``ShipSpec.load({"hull": {"mass": 300.0}})``
or ``spec.merged({...})``, or with :func:`dataclasses.replace` on a section.
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers
import pathlib
from dataclasses import dataclass, field

from ...features.moving_walls.paddle import WaveMaker, flap
from ...references import asset_path
from ...scene.geometry import TWO_SIDED_MARGIN, two_sided_thickness
from ..params import CaseParams

CASES = (1, 2, 3)

NOTES = "notes"
"""The key of the JSON sections that documents them (read, not kept: the fields' docstrings say it)."""


@dataclass(frozen=True)
class TankSpec(CaseParams):
    """The flap wave tank."""

    length: float
    """Length of the water from the flap (x = 0) to the far wall (m)."""
    water_depth: float
    """Depth of the still water (m)."""
    height: float
    """Height of the tank's walls (m); room for a capsizing hull."""
    damping_length: float
    """Length of the damping zone at the far end (m)."""
    damping_rate: float
    """Relaxation rate of the damping zone at the far wall (1/s); it grows as s^2 over the zone."""


@dataclass(frozen=True)
class FlapSpec(CaseParams):
    """The flap wave maker at x = 0: angle A r(t) sin(2 pi t / T)."""

    hinge_height: float
    """Height of the hinge above the floor (m)."""
    amplitude_deg: float
    """Amplitude A (degrees); 0: the flap is a fixed wall."""
    period: float
    """Period T (s)."""
    ramp_time: float
    """Duration of the (1 - cos) ramp r(t) (s); 0: abrupt."""
    start_time: float = 0.0
    """Time the flap starts (s): it waits upright until then, and r and the sine run in t - start_time."""

    def maker(self) -> WaveMaker | None:
        """The flap as the wave flumes' :class:`warpsph.features.moving_walls.paddle.WaveMaker` (the same
        object, checks and motion as ``ws.scenes.wave_flume``); None when it does not move
        (``amplitude_deg`` 0). The paddle's angle is positive into the water (clockwise), this spec's
        counter-clockwise like the series ``flap.angle``: hence the sign."""
        if self.amplitude_deg == 0:
            return None
        return flap(period=self.period, amplitude=-math.radians(self.amplitude_deg), hinge_height=self.hinge_height,
                    ramp_time=self.ramp_time, start_time=self.start_time)


@dataclass(frozen=True)
class HullSpec(CaseParams):
    """The hull: a closed, watertight rectangular section; G on the centre line at H above the keel."""

    centre_x: float
    """x of the centre line at the start (m from the flap)."""
    beam: float
    """Outer beam (m)."""
    depth: float
    """Outer depth, keel to deck (m)."""
    wall: float
    """Thickness of the walls and the deck (m)."""
    mass: float
    """Net mass without ballast water (kg/m)."""
    inertia: float
    """Net moment of inertia about G without ballast water (kg m^2/m)."""
    release_time: float = 0.0
    """Time the hull is released (s): it is held at its start pose, at rest, until then while the
    water round it settles (the seam of the heeled lattices, the start's acoustic transient)."""


@dataclass(frozen=True)
class BallastSpec(CaseParams):
    """The ballast tanks: they fill the inner beam above the hull's bottom (case 2 one tank, case 3
    the same space split by ``tanks_case3 - 1`` bulkheads into equal tanks, the same water depth)."""

    tank_height: float
    """Inner height of the tanks (m)."""
    water_depth: float
    """Depth of the ballast water in every tank (m)."""
    tank_top_thickness: float
    """Thickness of the tanks' top (m)."""
    bulkhead_thickness: float
    """Thickness of the bulkheads between the tanks of case 3 (m)."""
    tanks_case3: int
    """Number of tanks of case 3."""


@dataclass(frozen=True)
class NumericsSpec(CaseParams):
    """The reference resolution and run of the study."""

    dx: float
    """Particle spacing (m)."""
    c0: float
    """Speed of sound (m/s)."""
    t_end: float
    """Duration of a run (s)."""
    output_dt: float
    """Output interval (s)."""


@dataclass(frozen=True)
class ShipSpec(CaseParams):
    """The ballast ship in its wave tank (Yang et al. 2011, sec. 3.2): every number of the case."""

    tank: TankSpec
    flap: FlapSpec
    hull: HullSpec
    ballast: BallastSpec
    numerics: NumericsSpec
    H_values: tuple[float, ...]
    """The heights of G above the keel of the paper's study (m)."""
    source: str = field(default="", repr=False)
    """Where the numbers come from."""

    @classmethod
    def load(cls, overrides: dict | None = None, *, path=None) -> ShipSpec:
        """The reference case of ``assets/ballast_ship.json`` (or of the JSON file ``path``), with
        ``overrides`` (nested dicts, e.g. ``{"hull": {"mass": 300.0}}``) in place of its values."""
        file = asset_path("ballast_ship.json") if path is None else pathlib.Path(path)
        return _build(cls, json.loads(file.read_text()), str(file)).merged(overrides)

    def merged(self, overrides: dict | None) -> ShipSpec:
        """A copy with ``overrides`` (nested dicts) in place of its values; ValueError naming an
        unknown parameter."""
        return _merge(self, overrides or {}, "") if overrides else self


SECTIONS = {"tank": TankSpec, "flap": FlapSpec, "hull": HullSpec, "ballast": BallastSpec, "numerics": NumericsSpec}
"""The sections of a :class:`ShipSpec`, by field name."""


def _value(f: dataclasses.Field, value, where: str):
    """``value`` as the type the field ``f`` declares (float, int, str or a tuple of floats)."""
    kind = str(f.type)
    if kind == "str":
        return str(value)
    if kind.startswith("tuple"):
        try:
            return tuple(_number(v, where) for v in value)
        except TypeError:
            raise ValueError(f"params: {where}={value!r} must be a list of numbers") from None
    number = _number(value, where)
    if kind == "int":
        if number != int(number):
            raise ValueError(f"params: {where}={value!r} must be a whole number")
        return int(number)
    return number


def _number(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ValueError(f"params: {where}={value!r} must be a finite number")
    return float(value)


def _unknown(key: str, cls, where: str):
    known = sorted(f.name for f in dataclasses.fields(cls))
    return ValueError(f"params: {where + key!r} is not a parameter of the ballast ship (known at this level: {known})")


def _build(cls, data: dict, origin: str, where: str = ""):
    """``cls`` (a spec or one of its sections) from its JSON dict ``data``."""
    names = {f.name for f in dataclasses.fields(cls)}
    for key in data:
        if key not in names and key != NOTES:
            raise _unknown(key, cls, where)
    kw = {}
    for f in dataclasses.fields(cls):
        if f.name not in data:
            if f.default is not dataclasses.MISSING:
                continue
            raise ValueError(f"{origin}: {where + f.name!r} is missing")
        if cls is ShipSpec and f.name in SECTIONS:
            kw[f.name] = _build(SECTIONS[f.name], data[f.name], origin, f"{where}{f.name}.")
        else:
            kw[f.name] = _value(f, data[f.name], where + f.name)
    return cls(**kw)


def _merge(spec, overrides: dict, where: str):
    """A copy of ``spec`` (a spec or a section) with the nested ``overrides`` in place."""
    if not isinstance(overrides, dict):
        raise ValueError(f"params: {where[:-1]!r} must be a dict of its parameters, not {overrides!r}")
    fields = {f.name: f for f in dataclasses.fields(spec)}
    changes = {}
    for key, val in overrides.items():
        if key == NOTES:
            continue
        if key not in fields:
            raise _unknown(key, type(spec), where)
        if isinstance(spec, ShipSpec) and key in SECTIONS:
            section = getattr(spec, key)
            changes[key] = val if isinstance(val, SECTIONS[key]) else _merge(section, val, f"{where}{key}.")
        else:
            changes[key] = _value(fields[key], val, where + key)
    return dataclasses.replace(spec, **changes)


def reference_params(overrides: dict | None = None) -> ShipSpec:
    """The reference case of ``assets/ballast_ship.json`` with ``overrides`` (:meth:`ShipSpec.load`)."""
    return ShipSpec.load(overrides)


FLUMES = {"reference": None, "deep": "ballast_flume_deep.json"}
"""The flumes the ship sails in, as overrides of the reference case: "reference" (0.5 m of water,
the paper's figure) and "deep" (1 m of water, the hull held until the sea settles; the asset's
"source" says why each number)."""


def flume_overrides(flume: str) -> dict:
    """The overrides of ``assets/ballast_ship.json`` that make the flume ``flume`` (a key of :data:`FLUMES`)."""
    if flume not in FLUMES:
        raise ValueError(f"flume={flume!r} is not a flume of the ballast study: use one of {sorted(FLUMES)}")
    if FLUMES[flume] is None:
        return {}
    data = json.loads(asset_path(FLUMES[flume]).read_text())
    return {k: v for k, v in data.items() if k in SECTIONS}


def _nested(base: dict, top: dict) -> dict:
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in base.items()}
    for k, v in top.items():
        out[k] = {**out[k], **v} if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def ship_spec(params: ShipSpec | dict | None = None, *, flume: str = "reference") -> ShipSpec:
    """``params`` itself when it is a :class:`ShipSpec`, else the reference case in ``flume`` (a key
    of :data:`FLUMES`) with ``params`` as overrides (nested dicts) on top."""
    if isinstance(params, ShipSpec):
        if flume != "reference":
            raise ValueError(f"flume={flume!r} with a whole ShipSpec as params: the spec already says its flume; "
                             "pass overrides (a dict) instead, or leave flume out")
        return params
    return ShipSpec.load(_nested(flume_overrides(flume), params or {}))


@dataclass(frozen=True)
class BallastLayout(CaseParams):
    """Tanks and bulkheads of a case in hull coordinates (x from the centre line, y from the keel; m)."""

    tanks: tuple[tuple[float, float, float, float], ...]
    """Each tank's inside (x0, x1, y0, y1) (m)."""
    bulkheads: tuple[tuple[float, float, float, float], ...]
    """Each bulkhead between two tanks (x0, x1, y0, y1) (m)."""
    water_depth: float
    """Depth of the ballast water in every tank (m); 0 without ballast."""
    water_area: float
    """Area of the ballast water (m^2 per metre: its volume)."""
    top: tuple[float, float, float, float] | None
    """The tanks' top plate (x0, x1, y0, y1) (m); None without ballast."""


def ballast_tanks(case: int, p: ShipSpec) -> BallastLayout:
    """The tanks of ``case`` (1 none, 2 one big tank, 3 ``tanks_case3`` small tanks) of the ship ``p``."""
    if case not in CASES:
        raise ValueError(f"case={case!r} must be 1 (no ballast), 2 (one big tank) or 3 (small tanks)")
    hull, bal = p.hull, p.ballast
    inner = 0.5 * hull.beam - hull.wall
    y0 = hull.wall
    y1 = y0 + bal.tank_height
    if case == 1:
        return BallastLayout(tanks=(), bulkheads=(), water_depth=0.0, water_area=0.0, top=None)
    n = 1 if case == 2 else bal.tanks_case3
    if n < 1:
        raise ValueError(f"tanks_case3={n} must be at least 1")
    tb = bal.bulkhead_thickness
    width = (2 * inner - (n - 1) * tb) / n
    if width <= 0:
        raise ValueError(f"{n} tanks with bulkheads {tb} m thick do not fit the inner beam {2 * inner} m")
    tanks, heads = [], []
    for k in range(n):
        x0 = -inner + k * (width + tb)
        tanks.append((x0, x0 + width, y0, y1))
        if k < n - 1:
            heads.append((x0 + width, x0 + width + tb, y0, y1))
    d = bal.water_depth
    if not (0 < d <= bal.tank_height):
        raise ValueError(f"ballast water_depth={d} must lie in (0, tank_height={bal.tank_height}] m")
    return BallastLayout(tanks=tuple(tanks), bulkheads=tuple(heads), water_depth=d, water_area=n * width * d,
                         top=(-inner, inner, y1, y1 + bal.tank_top_thickness))


@dataclass(frozen=True)
class ShipMass(CaseParams):
    """Masses of a case (kg per metre) and its upright draft."""

    hull: float
    """The hull's net mass (kg/m)."""
    ballast: float
    """The ballast water's mass (kg/m)."""
    total: float
    """Hull and ballast water (kg/m)."""
    draft: float
    """Upright draft T = total / (rho0 beam) (m)."""


def ship_mass(case: int, p: ShipSpec, rho0: float = 1000.0) -> ShipMass:
    """Masses (kg per metre) of ``case`` of the ship ``p``: hull, ballast water, total, and the draft."""
    ballast = rho0 * ballast_tanks(case, p).water_area
    total = p.hull.mass + ballast
    return ShipMass(hull=p.hull.mass, ballast=ballast, total=total, draft=total / (rho0 * p.hull.beam))


def separating_layers(dx: float, h: float) -> int:
    """Fewest layers of a wall wet on both sides such that no wall particle sees both waters.

    Layer k (0 at face A) sits (k + 1/2) dx from face A; the nearest water on side A is (k + 1) dx
    away and on side B (n - k) dx. A wall particle draws its pressure from the fluid within 2h
    (Adami et al. 2012), so no layer may have both distances below 2h.
    """
    s = 2.0 * h / dx
    n = 1
    while any(k + 1 < s and n - k < s for k in range(n)):
        n += 1
    return n


def two_sided_holds(thickness: float, dx: float, h: float) -> bool:
    """Whether a wall ``thickness`` (m) thick separates two waters under the two-sided treatment
    (``add_walls(..., two_sided=True)``): its first rows of water, thickness + dx apart, stay out
    of each other's kernel reach (:func:`warpsph.scene.geometry.two_sided_thickness`)."""
    return thickness + dx >= 2.0 * h + TWO_SIDED_MARGIN * dx - 1e-9


def resolve_walls(p: ShipSpec, dx: float, h: float, *, two_sided: bool = True
                  ) -> tuple[ShipSpec, dict[str, tuple[float, float]], dict[str, bool]]:
    """The walls wet on both sides (hull walls between the sea and the tanks, bulkheads) as ``dx``
    and ``h`` can hold them, and which of them take the two-sided treatment.

    A wall particle draws its pressure from the fluid within 2h of it. A one-sided wall between two
    waters needs :func:`separating_layers` layers (4 at h = 1.3 dx) so that no particle draws on
    both; thinner walls are made two-sided (each side's state from its own water, docs/walls.md),
    which needs only the two waters' first rows out of each other's reach (2 layers at h = 1.3 dx:
    :func:`two_sided_holds`); a wall thinner still is thickened to
    :func:`warpsph.scene.geometry.two_sided_thickness`. ``two_sided=False`` (or a scheme without
    the treatment, ``boundary="dynamic"``): the one-sided rule alone, every thinner wall thickened
    to :func:`separating_layers` layers. At h = 1.3 dx: dx = 0.01 m keeps every wall of the
    reference (the bulkheads two-sided), dx = 0.02 m keeps the hull's 0.04 m walls (two-sided) and
    thickens the 0.02 m bulkheads to 0.04 m. Returns (a changed copy of ``p``,
    {"section.name": (given, used)} of the walls thickened (m), {"section.name": two-sided}).
    """
    one_sided = separating_layers(dx, h) * dx
    least = two_sided_thickness(dx, h) if two_sided else one_sided
    hull, ballast = p.hull, p.ballast
    changed, sided = {}, {}
    for key, value in (("hull.wall", hull.wall), ("ballast.bulkhead_thickness", ballast.bulkhead_thickness)):
        used = value
        if value < one_sided - 1e-12 and not (two_sided and two_sided_holds(value, dx, h)):
            used = least
            changed[key] = (value, used)
        sided[key] = bool(two_sided and used < one_sided - 1e-12)
    if "hull.wall" in changed:
        hull = dataclasses.replace(hull, wall=changed["hull.wall"][1])
    if "ballast.bulkhead_thickness" in changed:
        ballast = dataclasses.replace(ballast, bulkhead_thickness=changed["ballast.bulkhead_thickness"][1])
    return dataclasses.replace(p, hull=hull, ballast=ballast), changed, sided


def smallest_dx_for_hull_walls(p: ShipSpec, h_factor: float, *, two_sided: bool = True) -> float:
    """The largest dx (m) at which the hull's walls keep their thickness ``hull.wall`` (h = h_factor dx):
    under the two-sided treatment wall + dx >= 2h + a margin; one-sided, :func:`separating_layers`
    layers (a number that depends on h / dx only)."""
    if two_sided:
        return p.hull.wall / (2.0 * h_factor + TWO_SIDED_MARGIN - 1.0)
    return p.hull.wall / separating_layers(1.0, h_factor)


def check_cog_height(H, spec: ShipSpec, *, what: str = "H") -> float:
    """The height of G above the keel (m), checked: inside the hull, between the keel and the deck
    (ValueError naming ``what`` otherwise). The one check of the scene, the analysis and the CLI."""
    deck = spec.hull.depth
    if isinstance(H, bool) or not (isinstance(H, (int, float)) and math.isfinite(H) and 0.0 < H < deck):
        raise ValueError(f"{what}={H!r}: G must lie inside the hull, between the keel and the deck "
                         f"(0 < {what} < {deck:g} m)")
    return float(H)
