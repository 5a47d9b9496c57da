"""The paper's ship carrying ballast water in a wave tank (Yang et al. 2011, sec. 3.2), and its flume.

The paper gives a sketch only; the reference case is ``assets/ballast_ship.json`` (every number a
parameter: pass ``params={"hull": {"mass": 300.0}}`` to change one). The layout, from the left:

- a flap wave maker hinged at ``flap.hinge_height`` at x = 0, angle A r(t) sin(2 pi t / T);
- still water ``tank.water_depth`` deep over ``tank.length``, a damping zone over the last
  ``tank.damping_length`` (:mod:`warpsph.damping`);
- the hull, a closed rectangular section (outer ``beam`` x ``depth``, walls and deck ``wall``
  thick) centred at ``hull.centre_x``, floating upright and at rest at the draft of its total mass
  (hull + ballast water), G on the centre line ``H`` above the keel;
- ballast (case 2: one tank over the inner beam, ``tank_height`` high, ``water_depth`` of water;
  case 3: the same space split by bulkheads into ``tanks_case3`` equal tanks; case 1: none). The
  ballast water is fluid like the sea, enclosed by the hull's walls.
"""

from __future__ import annotations

import copy
import json
import math

from ..references import asset_path
from ..scene import Scene, SceneBuilder

CASES = (1, 2, 3)


def reference_params(overrides: dict | None = None) -> dict:
    """The reference case of ``assets/ballast_ship.json``, with ``overrides`` merged in (nested dicts)."""
    p = json.loads(asset_path("ballast_ship.json").read_text())

    def merge(dst, src, path):
        for k, v in src.items():
            if k not in dst:
                raise ValueError(f"params: {path + k!r} is not a parameter of the ballast ship "
                                 f"(known at this level: {sorted(dst)})")
            if isinstance(v, dict):
                merge(dst[k], v, path + k + ".")
            else:
                dst[k] = v

    if overrides:
        merge(p, copy.deepcopy(overrides), "")
    return p


def ballast_tanks(case: int, p: dict) -> dict:
    """Tanks and bulkheads of a case in hull coordinates (x from the centre line, y from the keel).

    Returns {"tanks": [(x0, x1, y0, y1)], "bulkheads": [(x0, x1, y0, y1)], "water_depth",
    "water_area" (m^2 per metre: the ballast water's volume)}.
    """
    if case not in CASES:
        raise ValueError(f"case={case!r} must be 1 (no ballast), 2 (one big tank) or 3 (small tanks)")
    hull, bal = p["hull"], p["ballast"]
    inner = 0.5 * hull["beam"] - hull["wall"]
    y0 = hull["wall"]
    y1 = y0 + bal["tank_height"]
    if case == 1:
        return {"tanks": [], "bulkheads": [], "water_depth": 0.0, "water_area": 0.0, "top": None}
    n = 1 if case == 2 else int(bal["tanks_case3"])
    if n < 1:
        raise ValueError(f"tanks_case3={n} must be at least 1")
    tb = bal["bulkhead_thickness"]
    width = (2 * inner - (n - 1) * tb) / n
    if width <= 0:
        raise ValueError(f"{n} tanks with bulkheads {tb} m thick do not fit the inner beam {2 * inner} m")
    tanks, heads = [], []
    for k in range(n):
        x0 = -inner + k * (width + tb)
        tanks.append((x0, x0 + width, y0, y1))
        if k < n - 1:
            heads.append((x0 + width, x0 + width + tb, y0, y1))
    d = bal["water_depth"]
    if not (0 < d <= bal["tank_height"]):
        raise ValueError(f"ballast water_depth={d} must lie in (0, tank_height={bal['tank_height']}] m")
    return {"tanks": tanks, "bulkheads": heads, "water_depth": d, "water_area": n * width * d,
            "top": (-inner, inner, y1, y1 + bal["tank_top_thickness"])}


def ship_mass(case: int, p: dict, rho0: float = 1000.0) -> dict:
    """Masses (kg per metre): hull, ballast water, total; the upright draft T = total / (rho0 beam)."""
    tanks = ballast_tanks(case, p)
    ballast = rho0 * tanks["water_area"]
    total = p["hull"]["mass"] + ballast
    return {"hull": p["hull"]["mass"], "ballast": ballast, "total": total,
            "draft": total / (rho0 * p["hull"]["beam"])}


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


def resolve_walls(p: dict, dx: float, h: float):
    """Walls wet on both sides (hull walls round the tanks, bulkheads) thick enough to separate the waters.

    A wall particle draws its pressure from the fluid within 2h of it. In a thin wall it would also
    draw from the water on the other side, mixing the sea pressure into the ballast tank's floor, or
    the deep side of one tank into the shallow side of the next when the ship heels. Such walls get
    :func:`separating_layers` layers: 4 at h = 1.3 dx, i.e. 0.04 m at dx = 0.01 m (the hull's 0.04 m
    walls are kept; the reference's 0.02 m bulkheads become 0.04 m). Returns (params,
    {name: (given, used)} of the walls changed).
    """
    q = copy.deepcopy(p)
    least = separating_layers(dx, h) * dx
    changed = {}
    for sect, key in (("hull", "wall"), ("ballast", "bulkhead_thickness")):
        if q[sect][key] < least - 1e-12:
            changed[f"{sect}.{key}"] = (q[sect][key], least)
            q[sect][key] = least
    return q, changed


def _rect(x0, x1, y0, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]


def _flume(b: SceneBuilder, p: dict, hull_box=None):
    tank, flap = p["tank"], p["flap"]
    from ..damping import damping_zone
    from ..motion import prescribed_rotation

    L, depth, height = tank["length"], tank["water_depth"], tank["height"]
    if not (L > tank["damping_length"] > 0):
        raise ValueError(f"damping_length={tank['damping_length']} must lie in (0, length={L}) m")
    back = b.wall_layers * b.dx
    if hull_box is None:
        b.add_fluid_box((0.0, 0.0), (L, depth), surface=depth)
    else:
        # the sea round the hull in three blocks, each filled exactly, so that the water sits dx/2
        # from every face of the hull (keel included) and the start is in hydrostatic balance
        x0, x1, keel = hull_box
        b.add_fluid_box((0.0, 0.0), (x0, depth), surface=depth)
        b.add_fluid_box((x0, 0.0), (x1, keel), surface=depth)
        b.add_fluid_box((x1, 0.0), (L, depth), surface=depth)
    b.add_walls(polyline=[(-back, 0.0), (L, 0.0), (L, height)], side="right", name="tank")
    hinge = float(flap["hinge_height"])
    b.add_walls(polyline=[(0.0, 0.0), (0.0, height)], side="left", name="flap")
    b.add_component(prescribed_rotation("flap", pivot=(0.0, hinge), amplitude=math.radians(flap["amplitude_deg"]),
                                        omega=2 * math.pi / flap["period"], ramp_time=flap["ramp_time"]))
    b.add_component(damping_zone(L - tank["damping_length"], L, beta_max=tank["damping_rate"], name="beach"))


def _builder(dx, p, c0, physics):
    dx = p["numerics"]["dx"] if dx is None else dx
    c0 = p["numerics"]["c0"] if c0 is None else c0
    return SceneBuilder(dim=2, dx=dx, c0=c0, **physics), dx


def ballast_ship(case: int = 1, H: float = 0.5, dx: float | None = None, *, params: dict | None = None,
                 c0: float | None = None, probes=(2.0, 2.5, 3.0), **physics) -> Scene:
    """The paper's 2D ship in the flap wave tank, ``case`` 1, 2 or 3, G ``H`` m above the keel.

    ``dx`` (m, default the reference 0.01), ``c0`` (m/s, default the reference's), ``params``:
    overrides of ``assets/ballast_ship.json``; ``probes``: x of the free-surface elevation probes
    ``eta_X`` (m from the flap); ``physics`` goes to :class:`warpsph.SceneBuilder`. The hull is the
    rigid body "hull" (primary): series ``roll`` (rad, CCW), ``heave``, ``sway`` (m from the start),
    ``hull.x`` ... ``hull.moment``; ``Result.capsized_at``. ``scene.params`` holds the masses, the
    draft and the hydrostatics of :func:`warpsph.analysis.ballast.hydrostatics`.
    """
    p = reference_params(params)
    if not (isinstance(H, (int, float)) and math.isfinite(H)):
        raise ValueError(f"H={H!r} must be the height of G above the keel in metres")
    hull = p["hull"]
    if not (0 < H < hull["depth"]):
        raise ValueError(f"H={H} must lie inside the hull, between the keel and the deck (0..{hull['depth']} m)")
    b, dx = _builder(dx, p, c0, physics)
    p, thickened = resolve_walls(p, b.dx, b.h)
    hull = p["hull"]
    tanks = ballast_tanks(case, p)
    masses = ship_mass(case, p, b.rho0)
    depth = p["tank"]["water_depth"]
    keel = depth - masses["draft"]
    if keel < 2 * dx:
        raise ValueError(f"the hull's draft {masses['draft']:.3f} m leaves less than 2 dx of water under the keel")
    xc = float(hull["centre_x"])
    half = 0.5 * hull["beam"]
    if not (half + 2 * dx < xc < p["tank"]["length"] - p["tank"]["damping_length"] - half):
        raise ValueError(f"hull centre_x={xc} must keep the hull between the flap and the damping zone")
    _flume(b, p, hull_box=(xc - half, xc + half, keel))
    lines = [_rect(xc - half, xc + half, keel, keel + hull["depth"])]
    thick, sides = [hull["wall"]], ["left"]
    if tanks["top"] is not None:
        x0, x1, y1, _ = tanks["top"]
        lines.append([(xc + x0, keel + y1), (xc + x1, keel + y1)])
        thick.append(p["ballast"]["tank_top_thickness"])
        sides.append("left")
    for (x0, x1, y0, y1) in tanks["bulkheads"]:
        lines.append([(xc + x0, keel + y0), (xc + x0, keel + y1)])
        thick.append(x1 - x0)
        sides.append("right")
    b.add_rigid_body(name="hull", polylines=lines, thickness=thick, side=sides, mass=hull["mass"],
                     inertia=hull["inertia"], cog=(xc, keel + H), dofs=("x", "y", "roll"), primary=True)
    for (x0, x1, y0, y1) in tanks["tanks"]:
        top = keel + y0 + tanks["water_depth"]
        b.add_fluid_box((xc + x0, keel + y0), (xc + x1, top), surface=top)
    for x in probes:
        b.add_elevation_probe(f"eta_{x:g}", float(x))
    from ..analysis.ballast import hydrostatics

    b.name = f"ballast_ship_case{case}_H{H:g}"
    b.params = {"case": case, "H": float(H), "dx": dx, "keel": keel, "masses": masses, "reference": p,
                "thickened_walls": thickened,
                "hydrostatics": hydrostatics(case, H, params=p, rho0=b.rho0).__dict__,
                "probes": list(probes)}
    return b.build()


def wave_flume(dx: float | None = None, *, params: dict | None = None, c0: float | None = None,
               probes=(2.0, 2.5, 3.0), **physics) -> Scene:
    """The ballast ship's wave tank without the ship: flap, still water, damping zone, probes ``eta_X``."""
    p = reference_params(params)
    b, dx = _builder(dx, p, c0, physics)
    _flume(b, p)
    for x in probes:
        b.add_elevation_probe(f"eta_{x:g}", float(x))
    b.name = "wave_flume"
    b.params = {"dx": dx, "reference": p, "probes": list(probes)}
    return b.build()
