"""The paper's ship carrying ballast water in a wave tank (Yang et al. 2011, sec. 3.2), and its flume.

The paper gives a sketch only; the reference case is ``assets/ballast_ship.json``, read as a
:class:`warpsph.cases.ballast.ship.ShipSpec` (every number a parameter: pass
``params={"hull": {"mass": 300.0}}`` to change one). The layout, from the left:

- a flap wave maker hinged at ``flap.hinge_height`` at x = 0, angle A r(t) sin(2 pi t / T), built as the
  wave flumes' paddle (:class:`warpsph.features.moving_walls.paddle.WaveMaker`, ``ballast_ship(maker=...)``
  for another);
- still water ``tank.water_depth`` deep over ``tank.length``, a damping zone over the last
  ``tank.damping_length`` (:mod:`warpsph.features.damping`);
- the hull, a closed rectangular section (outer ``beam`` x ``depth``, walls and deck ``wall``
  thick) centred at ``hull.centre_x``, floating upright and at rest at the draft of its total mass
  (hull + ballast water), G on the centre line ``H`` above the keel;
- ballast (case 2: one tank over the inner beam, ``tank_height`` high, ``water_depth`` of water;
  case 3: the same space split by bulkheads into ``tanks_case3`` equal tanks; case 1: none). The
  ballast water is fluid like the sea, enclosed by the hull's walls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...analysis.polygons import box, level_for_area
from ...features.damping.spec import damping_zone
from ...features.moving_walls.paddle import WaveMaker, lay_paddle
from ...scene import Scene, SceneBuilder, geometry
from ..params import CaseParams
from .analysis import Hydrostatics, hydrostatics, righting_lever
from ...scene.geometry import two_sided_thickness
from .ship import (FlapSpec, ShipMass, ShipSpec, TankSpec, ballast_tanks, check_cog_height, resolve_walls,
                   separating_layers, ship_mass, ship_spec, smallest_dx_for_hull_walls)


@dataclass(frozen=True)
class BallastShipParams(CaseParams):
    """What :func:`ballast_ship` built (``scene.params``): the ship, its masses and hydrostatics, the start."""

    case: int
    """1 (no ballast), 2 (one big tank) or 3 (small tanks)."""
    H: float
    """Height of the hull's G above the keel (m)."""
    heel: float
    """Initial heel about G (rad, CCW positive like the series ``roll``)."""
    flap: bool
    """Whether the flap makes waves (False: calm water, the flap a fixed wall)."""
    ship: ShipSpec
    """The ship as built: the reference with the overrides, walls wet on both sides thickened."""
    thickened_walls: dict[str, tuple[float, float]]
    """{"section.name": (given, used)} of the walls thickened for the resolution (m): the bulkheads
    whenever dx cannot hold them, the hull's walls only when asked (``thicken_walls=True``)."""
    two_sided_walls: tuple[str, ...]
    """The walls ("hull.wall", "ballast.bulkhead_thickness") built with the two-sided treatment
    (docs/walls.md): those thinner than a one-sided wall between two waters needs at this dx."""
    masses: ShipMass
    """Hull, ballast water and total mass (kg/m), upright draft (m)."""
    hydrostatics: Hydrostatics
    """Small-angle stability of the case (:func:`warpsph.cases.ballast.analysis.hydrostatics`)."""
    keel: float
    """Height of the keel above the tank floor floating upright (m): water depth - draft."""
    cog0: tuple[float, float]
    """G at the start (x, y) (m)."""
    ballast_laid: float
    """Mass of the ballast water laid as particles (kg/m)."""
    hydrostatic_moment0: float
    """Static fluid moment about G at the initial heel, -Delta g GZ(heel) (N m/m, CCW); 0 upright."""
    probes: tuple[float, ...]
    """x of the free-surface elevation probes ``eta_X`` (m from the flap)."""
    wall_pressure_floor: float | None
    """Smallest wall pressure of the Adami extrapolation (Pa); None: none."""
    wave_maker: str = ""
    """The wave maker that moved ("flap: harmonic ..."; a ``maker`` given to :func:`ballast_ship` in
    place of the spec's flap says so here); "": calm water."""

    def report(self) -> dict:
        """What every report of a run states about the ship as built (the JSON summary of ``warpsph
        ballast``, the notes of the series CSV; USD stages carry the whole of ``scene.params``): the
        walls thickened for the resolution, the thicknesses used (m) and the hydrostatics they give."""
        h = self.hydrostatics
        return {"thickened_walls": {k: [float(a), float(b)] for k, (a, b) in self.thickened_walls.items()},
                "two_sided_walls": list(self.two_sided_walls), "hull_wall": self.ship.hull.wall, "bulkhead_thickness": self.ship.ballast.bulkhead_thickness,
                "draft": h.draft, "KG": h.KG, "GM": h.GM, "GM_solid": h.GM_solid}


@dataclass(frozen=True)
class BallastFlumeParams(CaseParams):
    """What :func:`wave_flume` built (``scene.params``): the ship's wave tank without the ship."""

    tank: TankSpec
    """The tank: length, still-water depth, height, damping zone."""
    flap: FlapSpec
    """The flap wave maker."""
    probes: tuple[float, ...]
    """x of the free-surface elevation probes ``eta_X`` (m from the flap)."""
    wave_maker: str = ""
    """The wave maker that moved (as :attr:`BallastShipParams.wave_maker`)."""


def _rect(x0, x1, y0, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]


def _flume(b: SceneBuilder, p: ShipSpec, hull_box=None, *, sea_where=None, flap_moves: bool = True,
           maker: WaveMaker | None = None) -> str:
    """The tank, its sea, the wave maker at x = 0 (``maker``, default the flap of ``p``) and the damping
    zone into ``b``; returns the wave maker's description ("" when it does not move)."""
    tank = p.tank
    L, depth, height = tank.length, tank.water_depth, tank.height
    if not (L > tank.damping_length > 0):
        raise ValueError(f"damping_length={tank.damping_length} must lie in (0, length={L}) m")
    if maker is None:
        maker = p.flap.maker()
    elif not isinstance(maker, WaveMaker):
        raise ValueError(f"maker={maker!r} must be a WaveMaker: warpsph.features.moving_walls.paddle.flap(...) or "
                         "piston(...)")
    moves = flap_moves and maker is not None
    back = b.wall_layers * b.dx
    if moves and maker.kind == "piston":
        # a piston's face goes behind x = 0: the floor reaches under it (a flap turns above its hinge)
        back += maker.reach(depth, height, g=b.g)[0]
    if sea_where is not None:
        # a heeled hull does not follow the lattice: one block, the particles in or near the hull dropped
        b.add_fluid_box((0.0, 0.0), (L, depth), surface=depth, where=sea_where)
    elif hull_box is None:
        b.add_fluid_box((0.0, 0.0), (L, depth), surface=depth)
    else:
        # the sea round the hull in three blocks, each filled exactly, so that the water sits dx/2
        # from every face of the hull (keel included) and the start is in hydrostatic balance
        x0, x1, keel = hull_box
        b.add_fluid_box((0.0, 0.0), (x0, depth), surface=depth)
        b.add_fluid_box((x0, 0.0), (x1, keel), surface=depth)
        b.add_fluid_box((x1, 0.0), (L, depth), surface=depth)
    b.add_walls(polyline=[(-back, 0.0), (L, 0.0), (L, height)], side="right", name="tank")
    if moves:
        # the wave flumes' paddle: walls "flap" (and "flap_base" below a hinge above the floor), its motion
        motion = maker.add_to(b, depth=depth, wall_height=height, x=0.0, name="flap")
        described = f"{maker.kind}: {motion.source}"
    else:
        # calm water: the same paddle walls, at rest
        hinge = float(p.flap.hinge_height if maker is None else maker.hinge_height)
        lay_paddle(b, hinge_height=hinge, wall_height=height, x=0.0, name="flap")
        described = ""
    b.add_component(damping_zone(L - tank.damping_length, L, beta_max=tank.damping_rate, name="beach"))
    return described


def _builder(dx, p: ShipSpec, c0, physics):
    dx = p.numerics.dx if dx is None else dx
    c0 = p.numerics.c0 if c0 is None else c0
    return SceneBuilder(dim=2, dx=dx, c0=c0, **physics), dx


def _to_hull_frame(x: np.ndarray, cog, heel: float) -> np.ndarray:
    """Points (n, >=2) in the frame of a hull heeled by ``heel`` about ``cog``: offsets from G, upright."""
    c, s = math.cos(heel), math.sin(heel)
    d = x[:, :2] - np.asarray(cog, dtype=float)
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)


def box_distance(q: np.ndarray, lo, hi) -> np.ndarray:
    """Signed distance (m) of points q (n, 2) from the faces of the box lo-hi: negative inside."""
    d = np.maximum(np.asarray(lo, float) - q, q - np.asarray(hi, float))
    return np.linalg.norm(np.maximum(d, 0.0), axis=1) + np.minimum(d.max(axis=1), 0.0)


def _earth(poly: np.ndarray, cog, heel: float) -> np.ndarray:
    c, s = math.cos(heel), math.sin(heel)
    return np.asarray(cog, float) + poly @ np.array([[c, -s], [s, c]]).T


def heeled_cog_height(p: ShipSpec, H: float, heel: float, total_mass: float, depth: float,
                      rho0: float = 1000.0) -> float:
    """Height (m) of G above the floor at which the hull, heeled by ``heel`` about G, displaces its
    total mass (kg/m) below the still-water level ``depth`` (Archimedes at the initial heel)."""
    hull = p.hull
    poly = _earth(box(-0.5 * hull.beam, 0.5 * hull.beam, -H, hull.depth - H), (0.0, 0.0), heel)
    return depth - level_for_area(poly, total_mass / rho0)


def _level_tank_water(b: SceneBuilder, tank, cog, heel: float, area: float, H: float) -> float:
    """Ballast water of one tilted tank, its free surface horizontal, ``area`` m^2 of it; returns its mass.

    The lattice is the tank's own (turned with the hull, dx/2 from every tank face as upright); of
    it the particles lowest in the earth frame are kept, as many as hold the tank's water volume to
    within half a particle: a level surface, stair-stepped at the particle scale.
    """
    x0, x1, y0, y1 = tank
    lo = (cog[0] + x0, cog[1] - H + y0)
    hi = (cog[0] + x1, cog[1] - H + y1)
    pts, vol = geometry.fluid_box(lo, hi, b.dx)
    y = _earth(pts - np.asarray(cog), cog, heel)[:, 1]
    n = int(round(area / vol[0]))
    if not 0 < n <= len(y):
        raise ValueError(f"ballast water of {area:.4g} m^2 does not fit a tank of {len(y)} particles")
    ys = np.sort(y)
    cut = ys[n - 1] + 0.5 * (ys[n] - ys[n - 1]) if n < len(ys) else ys[-1] + b.dx
    level = level_for_area(_earth(box(x0, x1, y0 - H, y1 - H), cog, heel), area)
    b.add_fluid_box(lo, hi, surface=level, rotation=(cog, heel), where=lambda x: x[:, 1] < cut)
    return float(b.rho0 * n * vol[0])


SEA_BAND_LAYERS = 3
"""Rows of sea laid on the heeled hull's own lattice round its faces (they cover the wall particles'
reach: the first wall layer is dx/2 inside the face, its kernel reaches 2h = 2.6 dx)."""


def _heeled_sea(b: SceneBuilder, p: ShipSpec, cog, heel: float, H: float, flap_moves: bool,
                maker: WaveMaker | None = None) -> str:
    """The sea round a heeled hull: a band of ``SEA_BAND_LAYERS`` rows on the hull's lattice (the
    first row dx/2 from each face, as upright), the rest on the tank's lattice.

    The tank's lattice keeps the particles at least dx/4 beyond the band (in the max-norm of the
    hull frame, so no two particles come closer than 3/4 dx); the band keeps the particles below
    the still-water level and dx/2 above the floor. Both are at hydrostatic pressure under the
    level. The seam is where the two lattices beat: gaps of 0 to dx (a quarter row of water lost on
    average) and pairs 3/4 dx apart. It starts an acoustic transient that shakes the hull for about
    0.3 s (vertical load 0.9 to 1.4 times the weight at dx = 0.04 m; a gap of dx/2 gave 2.1 times,
    and no gap, pairs dx/2 apart, 1.3 times); the fluid moment about G at t = 0 is the hydrostatic
    one within 12 % at dx = 0.04 m and 4 % at dx = 0.02 m (docs/validation/ballast.md).
    """
    dx = b.dx
    depth = p.tank.water_depth
    half, top = 0.5 * p.hull.beam, p.hull.depth - H
    w = SEA_BAND_LAYERS * dx

    def cheb(x):
        q = _to_hull_frame(x, cog, heel)
        return np.maximum(np.maximum(-half - q[:, 0], q[:, 0] - half), np.maximum(-H - q[:, 1], q[:, 1] - top))

    def open_sea(x):
        return cheb(x) >= w + 0.25 * dx - 1e-9

    def band(x):
        return (x[:, 1] < depth) & (x[:, 1] >= 0.5 * dx - 1e-9)

    described = _flume(b, p, sea_where=open_sea, flap_moves=flap_moves, maker=maker)
    cx, cy = cog
    # the band in the hull frame (upright about G), as three boxes fitted to the faces
    for lo, hi in (((-half - w, -H - w), (-half, top)), ((half, -H - w), (half + w, top)),
                   ((-half, -H - w), (half, -H))):
        lo_e, hi_e = (cx + lo[0], cy + lo[1]), (cx + hi[0], cy + hi[1])
        pts, _ = geometry.fluid_box(lo_e, hi_e, dx)
        pts = _earth(pts - np.asarray(cog), cog, heel)
        if band(pts).any():
            b.add_fluid_box(lo_e, hi_e, surface=depth, rotation=(cog, heel), where=band)
    return described


def ballast_ship(case: int = 1, H: float = 0.5, dx: float | None = None, *, heel: float = 0.0, flap: bool = True,
                 wall_pressure_floor: float | None = 0.0, params: ShipSpec | dict | None = None,
                 c0: float | None = None, thicken_walls: bool = False,
                 probes=(2.0, 2.5, 3.0), flume: str = "reference", two_sided_walls: bool = True,
                 maker: WaveMaker | None = None, **physics) -> Scene:
    """The paper's 2D ship in the flap wave tank, ``case`` 1, 2 or 3, G ``H`` m above the keel.

    ``dx`` (m, default the reference 0.01), ``c0`` (m/s, default the reference's), ``params``:
    overrides of ``assets/ballast_ship.json`` (nested dicts) or a whole
    :class:`warpsph.cases.ballast.ship.ShipSpec`; ``probes``: x of the free-surface elevation probes
    ``eta_X`` (m from the flap); ``maker``: a wave maker in place of the spec's flap (the wave flumes'
    :class:`warpsph.features.moving_walls.paddle.WaveMaker`: a flap of another motion, a piston, a
    measured record; ``scene.params.wave_maker`` names it); ``physics`` goes to
    :class:`warpsph.SceneBuilder`. ``flume``:
    "reference" (0.5 m of water, the paper's figure) or "deep" (1 m of water, where every case can
    roll through 90 deg clear of the floor; the hull held until ``hull.release_time``, the flap
    started at ``flap.start_time``: ``assets/ballast_flume_deep.json``), ``params`` on top of it.

    Walls wet on both sides (the hull's, the bulkheads) thinner than a one-sided wall between two
    waters needs (:func:`warpsph.cases.ballast.ship.separating_layers`, 4 layers at h = 1.3 dx) are
    built two-sided, each side's wall state from its own water (docs/walls.md), which holds them
    down to 2 layers at h = 1.3 dx (:func:`warpsph.cases.ballast.ship.resolve_walls`). A ``dx`` too
    coarse even for that for the hull's walls (``hull.wall``, 0.04 m: dx above 0.0216 m) is refused
    with a ValueError naming the largest dx that holds them, because thicker walls make another
    ship; ``thicken_walls=True`` builds that other ship, and every report carries it
    (``scene.params.thickened_walls``, :meth:`BallastShipParams.report`). Bulkheads too thin for
    ``dx`` are always thickened (the reference's 0.02 m become 0.04 m at dx = 0.02 m; at dx =
    0.01 m they stand, two-sided) and listed in ``thickened_walls``. With ``boundary="dynamic"``
    (no two-sided treatment) or ``two_sided_walls=False`` (CLI ``--one-sided-walls``: the ship as
    warpsph built it before 2026-12-19, for reproducing earlier results) every such wall needs the
    one-sided layers.

    ``heel`` (rad, CCW positive like the series ``roll``, abs(heel) < pi/2): the hull starts
    rotated by ``heel`` about G, at rest, G at the height where it displaces its mass (Archimedes at
    that heel) and at ``hull.centre_x``. The sea is then one lattice block with the particles inside
    the heeled hull or nearer than dx/2 to its faces dropped, its surface at rest and level; the
    ballast water of each tank is laid with its free surface horizontal in the tilted tank
    (:func:`_level_tank_water`). ``heel=0`` gives the upright layout (the sea in three blocks, dx/2
    from every face). ``flap=False`` (or ``params={"flap": {"amplitude_deg": 0}}``): calm water, the
    flap a fixed wall. ``wall_pressure_floor`` (Pa, default 0; None: plain Adami extrapolation): see
    :class:`warpsph.SceneBuilder`; under the deck and the tank tops the extrapolated wall pressure
    turns negative beside a splash and pulls it into the wall (docs/validation/sloshing.md).

    The hull is the rigid body "hull" (primary): series ``roll`` (rad, CCW), ``heave``, ``sway``
    (m from the start), ``hull.x`` ... ``hull.moment``; ``Result.capsized_at``. ``scene.params`` is a
    :class:`BallastShipParams`: the ship as built, the masses and draft, the hydrostatics of
    :func:`warpsph.cases.ballast.analysis.hydrostatics`, the initial pose and ``hydrostatic_moment0``:
    the static fluid moment about G at the initial heel, -Delta g GZ(heel) (N m per metre, CCW), from
    :func:`warpsph.cases.ballast.analysis.righting_lever`.
    """
    p = ship_spec(params, flume=flume)
    if not (isinstance(H, (int, float)) and math.isfinite(H)):
        raise ValueError(f"H={H!r} must be the height of G above the keel in metres")
    if isinstance(heel, bool) or not (isinstance(heel, (int, float)) and math.isfinite(heel)):
        raise ValueError(f"heel={heel!r} must be a finite initial roll in radians (math.radians(deg))")
    if not abs(heel) < 0.5 * math.pi:
        raise ValueError(f"heel={heel} rad must satisfy abs(heel) < pi/2 (a hull on its side or beyond is not an "
                         "initial heel; angles are in radians: math.radians(deg))")
    if not isinstance(flap, bool):
        raise ValueError(f"flap={flap!r} must be True (the flap makes waves) or False (calm water, fixed flap)")
    H = check_cog_height(H, p)
    if not isinstance(thicken_walls, bool):
        raise ValueError(f"thicken_walls={thicken_walls!r} must be True (thicken the hull's walls to what dx can "
                         "hold) or False (refuse a dx that cannot hold them)")
    ballast_tanks(case, p)  # a wrong case is named before any question of resolution
    b, dx = _builder(dx, p, c0, dict(physics, wall_pressure_floor=wall_pressure_floor))
    drawn = p
    if not isinstance(two_sided_walls, bool):
        raise ValueError(f"two_sided_walls={two_sided_walls!r} must be True (thin walls between two waters two-sided) "
                         "or False (every such wall one-sided, thickened to separate the waters)")
    two_ok = two_sided_walls and b.physics.boundary == "adami"
    p, thickened, sided = resolve_walls(p, b.dx, b.h, two_sided=two_ok)
    if "hull.wall" in thickened and not thicken_walls:
        raise ValueError(_thin_hull_message(case, H, drawn, p, b, two_ok))
    hull, tank = p.hull, p.tank
    tanks = ballast_tanks(case, p)
    masses = ship_mass(case, p, b.rho0)
    depth = tank.water_depth
    keel = depth - masses.draft
    if keel < 2 * dx:
        raise ValueError(f"the hull's draft {masses.draft:.3f} m leaves less than 2 dx of water under the keel")
    xc = float(hull.centre_x)
    half = 0.5 * hull.beam
    if not (half + 2 * dx < xc < tank.length - tank.damping_length - half):
        raise ValueError(f"hull centre_x={xc} must keep the hull between the flap and the damping zone")
    if heel == 0.0:
        cog = (xc, keel + H)
        described = _flume(b, p, hull_box=(xc - half, xc + half, keel), flap_moves=flap, maker=maker)
    else:
        cog = (xc, heeled_cog_height(p, H, heel, masses.total, depth, b.rho0))
        outline = _earth(box(-half, half, -H, hull.depth - H), cog, heel)
        if outline[:, 1].min() < 2 * dx:
            raise ValueError(f"heel={heel:.4g} rad puts the hull's bilge {outline[:, 1].min():.3f} m above the tank "
                             f"floor, less than 2 dx: use a smaller heel or more water (params tank.water_depth)")
        if not (outline[:, 0].min() > 2 * dx and outline[:, 0].max() < tank.length - tank.damping_length):
            raise ValueError(f"heel={heel:.4g} rad: the heeled hull leaves the space between the flap and the damping "
                             "zone; move hull.centre_x")
        described = _heeled_sea(b, p, cog, heel, H, flap, maker)
    lines = [_rect(xc - half, xc + half, keel, keel + hull.depth)]
    thick, sides, two_sided = [hull.wall], ["left"], [sided["hull.wall"]]
    if tanks.top is not None:
        # the tank top has ballast below and the dry void above: one-sided
        x0, x1, y1, _ = tanks.top
        lines.append([(xc + x0, keel + y1), (xc + x1, keel + y1)])
        thick.append(p.ballast.tank_top_thickness)
        sides.append("left")
        two_sided.append(False)
    for (x0, x1, y0, y1) in tanks.bulkheads:
        lines.append([(xc + x0, keel + y0), (xc + x0, keel + y1)])
        thick.append(x1 - x0)
        sides.append("right")
        two_sided.append(sided["ballast.bulkhead_thickness"])
    if heel != 0.0:
        # the polylines are given upright about the upright G; the body places them at the heel about G
        shift = np.array([0.0, cog[1] - (keel + H)])
        lines = [(np.asarray(line, float) + shift).tolist() for line in lines]
    b.add_rigid_body(name="hull", polylines=lines, thickness=thick, side=sides, mass=hull.mass,
                     inertia=hull.inertia, cog=cog, dofs=("x", "y", "roll"), roll=float(heel), primary=True,
                     release_time=hull.release_time, two_sided=two_sided if any(two_sided) else False)
    ballast_laid = 0.0
    for inside in tanks.tanks:
        x0, x1, y0, y1 = inside
        if heel == 0.0:
            top = keel + y0 + tanks.water_depth
            b.add_fluid_box((xc + x0, keel + y0), (xc + x1, top), surface=top)
            ballast_laid += b.rho0 * (x1 - x0) * tanks.water_depth
        else:
            ballast_laid += _level_tank_water(b, inside, cog, heel, (x1 - x0) * tanks.water_depth, H)
    for x in probes:
        b.add_elevation_probe(f"eta_{x:g}", float(x))

    gz = float(righting_lever(case, H, [heel], params=p, rho0=b.rho0)[0]) if heel != 0.0 else 0.0
    b.name = f"ballast_ship_case{case}_H{H:g}" + (f"_heel{math.degrees(heel):.3g}deg" if heel else "")
    params = BallastShipParams(
        case=case, H=float(H), heel=float(heel), flap=bool(described), ship=p,
        thickened_walls=thickened, two_sided_walls=tuple(k for k, v in sided.items() if v and
                                                         (k == "hull.wall" or tanks.bulkheads)), masses=masses, hydrostatics=hydrostatics(case, H, params=p, rho0=b.rho0),
        keel=keel, cog0=(float(cog[0]), float(cog[1])), ballast_laid=ballast_laid,
        hydrostatic_moment0=-gz * masses.total * b.g * math.copysign(1.0, heel) if heel else 0.0,
        probes=tuple(float(x) for x in probes), wall_pressure_floor=wall_pressure_floor, wave_maker=described)
    return b.build().replace(params=params)


def _thin_hull_message(case: int, H: float, drawn: ShipSpec, built: ShipSpec, b: SceneBuilder,
                       two_sided: bool) -> str:
    """Why a dx that cannot hold the hull's walls is refused, and the two ways out."""
    ratio = b.h / b.dx
    layers = round(two_sided_thickness(b.dx, b.h) / b.dx) if two_sided else separating_layers(b.dx, b.h)
    how = "two-sided (docs/walls.md)" if two_sided else "one-sided (boundary='dynamic')"
    gm_drawn = hydrostatics(case, H, params=drawn, rho0=b.rho0).GM
    gm_built = hydrostatics(case, H, params=built, rho0=b.rho0).GM
    return (f"dx={b.dx:g} m cannot hold the hull's walls: hull.wall = {drawn.hull.wall:g} m, wet on both sides, needs "
            f"{layers} particle layers {how} at h = {ratio:g} dx, so they would become {built.hull.wall:g} m thick, another "
            f"ship (case {case}, H = {H:g} m: GM {gm_built:.3f} m instead of {gm_drawn:.3f} m); use "
            f"dx <= {smallest_dx_for_hull_walls(drawn, ratio, two_sided=two_sided):.4g} m, or pass thicken_walls=True "
            "(CLI --thicken-walls) "
            f"to run the ship with {built.hull.wall:g} m walls")


def wave_flume(dx: float | None = None, *, params: ShipSpec | dict | None = None, c0: float | None = None,
               probes=(2.0, 2.5, 3.0), flume: str = "reference", maker: WaveMaker | None = None, **physics) -> Scene:
    """The ballast ship's wave tank without the ship: flap, still water, damping zone, probes ``eta_X``.

    ``dx``, ``c0``, ``params``, ``flume``, ``maker`` as for :func:`ballast_ship`; ``scene.params`` is a
    :class:`BallastFlumeParams`.
    """
    p = ship_spec(params, flume=flume)
    b, dx = _builder(dx, p, c0, physics)
    described = _flume(b, p, maker=maker)
    for x in probes:
        b.add_elevation_probe(f"eta_{x:g}", float(x))
    b.name = "wave_flume"
    params = BallastFlumeParams(tank=p.tank, flap=p.flap, probes=tuple(float(x) for x in probes), wave_maker=described)
    return b.build().replace(params=params)
