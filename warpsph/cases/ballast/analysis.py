"""Hydrostatics of the ballast ship (small and large heel) and its roll records.

- :func:`hydrostatics`: upright draft, KB, BM, KG, free-surface correction and GM (m) of a case.
- :func:`righting_lever`: the static GZ curve at large heel, the ballast water's surface level in
  every tank (it meets the tank top once the tank is tilted far enough), the hull watertight.
- :func:`capsize_time`: first time |roll| > 90 deg in a record.

The free-surface correction is the classical one: a tank of free-surface width b (per metre of
length) lowers GM by rho b^3 / 12 / Delta, whatever the tank's height, as long as its water
neither meets the top nor bares the bottom.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...analysis.polygons import area_centroid, box, clip_below, level_for_area
from ..params import CaseParams
from .ship import ShipSpec, ballast_tanks, check_cog_height, ship_mass, ship_spec


@dataclass(frozen=True)
class Hydrostatics(CaseParams):
    """Upright small-angle stability of a ballast case (lengths in m, masses in kg per metre)."""

    case: int
    H: float
    """Height of the hull's G above the keel."""
    mass: float
    """Total mass: hull + ballast water."""
    ballast: float
    """Mass of ballast water."""
    draft: float
    """Upright draft T = mass / (rho0 B)."""
    KB: float
    """Centre of buoyancy above the keel, T/2."""
    BM: float
    """Metacentric radius B^2 / (12 T)."""
    KG: float
    """Centre of gravity of hull and (frozen) ballast water above the keel."""
    FSC: float
    """Free-surface correction sum(rho b^3 / 12) / mass."""
    GM_solid: float
    """KB + BM - KG: GM with the ballast water frozen."""
    GM: float
    """GM_solid - FSC: GM with the ballast water free."""


def hydrostatics(case: int, H: float, *, params: ShipSpec | dict | None = None, rho0: float = 1000.0) -> Hydrostatics:
    """Small-angle stability of the ballast ship (see module docstring). ``params``: the ship (a
    :class:`warpsph.cases.ballast.ship.ShipSpec`), or overrides of the reference case (nested dicts)."""

    p = ship_spec(params)
    H = check_cog_height(H, p)
    m = ship_mass(case, p, rho0)
    tanks = ballast_tanks(case, p)
    B = p.hull.beam
    T = m.draft
    kg_b = (tanks.tanks[0][2] + 0.5 * tanks.water_depth) if tanks.tanks else 0.0
    KG = (m.hull * H + m.ballast * kg_b) / m.total
    fsc = sum(rho0 * (x1 - x0) ** 3 / 12.0 for (x0, x1, _, _) in tanks.tanks) / m.total
    KB, BM = 0.5 * T, B * B / (12.0 * T)
    return Hydrostatics(case=case, H=float(H), mass=m.total, ballast=m.ballast, draft=T, KB=KB, BM=BM, KG=KG,
                        FSC=fsc, GM_solid=KB + BM - KG, GM=KB + BM - KG - fsc)


def righting_lever(case: int, H: float, angles, *, params: ShipSpec | dict | None = None, rho0: float = 1000.0,
                   frozen: bool = False) -> np.ndarray:
    """GZ (m) at each heel angle (rad, CCW): the static righting moment over (mass g), positive righting.

    The hull section (watertight, deck included) sinks until it displaces the total mass; the
    ballast water of each tank keeps its area with a horizontal surface inside the tilted tank
    (``frozen``: it turns with the hull instead). ``params`` as for :func:`hydrostatics`.
    """

    p = ship_spec(params)
    H = check_cog_height(H, p)
    m = ship_mass(case, p, rho0)
    tanks = ballast_tanks(case, p)
    B, D = p.hull.beam, p.hull.depth
    hull = box(-0.5 * B, 0.5 * B, -H, D - H)  # about G
    depth = tanks.water_depth
    gz = []
    for th in np.atleast_1d(np.asarray(angles, dtype=float)):
        c, s = math.cos(th), math.sin(th)
        rot = np.array([[c, -s], [s, c]])
        poly = hull @ rot.T
        level = level_for_area(poly, m.total / rho0)
        _, cb = area_centroid(clip_below(poly, level))
        moment = m.total * cb[0]  # buoyancy (mass units x g) at B, about G
        for (x0, x1, y0, y1) in tanks.tanks:
            tank = box(x0, x1, y0 - H, y1 - H) @ rot.T
            area = (x1 - x0) * depth
            if frozen:
                water = box(x0, x1, y0 - H, y0 - H + depth) @ rot.T
            else:
                water = clip_below(tank, level_for_area(tank, area))
            _, cw = area_centroid(water)
            moment -= rho0 * area * cw[0]
        # CCW heel: a righting moment is clockwise (negative); GZ > 0 rights the ship
        gz.append(-moment / m.total * (1.0 if th >= 0 else -1.0))
    return np.array(gz)


def capsize_time(times, roll, limit: float = 0.5 * math.pi) -> float | None:
    """First time (s) |roll| exceeds ``limit`` (rad) in a record, linearly interpolated; None if never."""
    t = np.asarray(times, dtype=float)
    r = np.abs(np.asarray(roll, dtype=float))
    over = np.flatnonzero(r > limit)
    if len(over) == 0:
        return None
    k = int(over[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (limit - r[k - 1]) / (r[k] - r[k - 1]) * (t[k] - t[k - 1]))


# -- roll records: instability growth and natural period ---------------------------------------------
def added_roll_inertia(h: Hydrostatics, rho0: float = 1000.0) -> float:
    """Estimate of the roll added inertia about G (kg m^2 per metre): the roll about G sways the
    immersed section on the lever KG - T/2, with the sway added mass of a plate of the draft's depth,
    rho pi T^2 / 2 (docs/validation/ballast.md)."""
    return rho0 * math.pi * h.draft ** 2 / 2.0 * (h.KG - 0.5 * h.draft) ** 2


def instability_rate(h: Hydrostatics, inertia: float, g: float = 9.81) -> float:
    """Growth rate lambda = sqrt(Delta g abs(GM) / I) (1/s) of the roll of an upright hull with GM < 0
    (roll ~ exp(lambda t) near upright); 0 for GM >= 0. ``inertia`` about G (kg m^2 per metre)."""
    if not inertia > 0:
        raise ValueError(f"inertia={inertia!r} must be a positive moment of inertia (kg m^2 per metre)")
    return math.sqrt(h.mass * g * -h.GM / inertia) if h.GM < 0 else 0.0


def roll_period(h: Hydrostatics, inertia: float, g: float = 9.81) -> float:
    """Small-angle natural roll period 2 pi sqrt(I / (Delta g GM)) (s); inf for GM <= 0."""
    if not inertia > 0:
        raise ValueError(f"inertia={inertia!r} must be a positive moment of inertia (kg m^2 per metre)")
    return 2.0 * math.pi * math.sqrt(inertia / (h.mass * g * h.GM)) if h.GM > 0 else math.inf


def fit_growth_rate(times, roll, *, lo: float, hi: float, t_min: float = 0.0) -> dict | None:
    """Exponential growth rate (1/s) of abs(roll): least-squares slope of ln abs(roll) against t over
    the window from the last time after ``t_min`` that abs(roll) is below ``lo`` (rad) to the first
    time after that it reaches ``hi`` (rad). Returns {"rate", "t0", "t1", "roll0", "roll1",
    "rms_log_residual", "points"} or None when the record never climbs from lo to hi."""
    t = np.asarray(times, dtype=float)
    r = np.abs(np.asarray(roll, dtype=float))
    if not (0 < lo < hi):
        raise ValueError(f"lo={lo}, hi={hi} must satisfy 0 < lo < hi (rad)")
    after = t >= t_min
    top = np.flatnonzero(after & (r >= hi))
    if len(top) == 0:
        return None
    k1 = int(top[0])
    below = np.flatnonzero(after[:k1] & (r[:k1] < lo))
    k0 = int(below[-1]) + 1 if len(below) else int(np.flatnonzero(after)[0])
    if k1 - k0 < 3:
        return None
    tt, lr = t[k0:k1 + 1], np.log(r[k0:k1 + 1])
    a, b = np.polyfit(tt, lr, 1)
    res = lr - (a * tt + b)
    return {"rate": float(a), "t0": float(tt[0]), "t1": float(tt[-1]), "roll0": float(r[k0]), "roll1": float(r[k1]),
            "rms_log_residual": float(np.sqrt(np.mean(res ** 2))), "points": int(k1 - k0 + 1)}


def zero_crossings(times, roll) -> np.ndarray:
    """Times (s) at which the roll changes sign, linearly interpolated."""
    t = np.asarray(times, dtype=float)
    r = np.asarray(roll, dtype=float)
    k = np.flatnonzero(np.sign(r[:-1]) * np.sign(r[1:]) < 0)
    return t[k] - r[k] * (t[k + 1] - t[k]) / (r[k + 1] - r[k])


def lowest_hull_point(y_cog, roll, H: float, beam: float, depth: float) -> np.ndarray:
    """Height (m) of the lowest corner of the rectangular hull (``beam`` x ``depth``, G ``H`` above
    the keel on the centre line) for series of G's height and the roll (rad)."""
    y = np.asarray(y_cog, dtype=float)
    th = np.asarray(roll, dtype=float)
    c, s = np.cos(th), np.sin(th)
    lows = [y + s * x + c * z for x in (-0.5 * beam, 0.5 * beam) for z in (-H, depth - H)]
    return np.min(lows, axis=0)


def floor_clearance(case: int, *, params: ShipSpec | dict | None = None, flume: str = "reference",
                    rho0: float = 1000.0, step_deg: float = 1.0) -> tuple[float, float]:
    """Least height (m) of the hull's lowest point above the tank floor over every heel from 0 to 180
    deg, the hull floating freely in still water at each (Archimedes at that heel; the ballast's
    shift changes the heel it settles at, not the draft at a given heel), and the heel (rad) where
    it occurs. Negative: a hull rolling through that heel would ground. Independent of H: at a given
    heel the floating pose depends only on the hull's outline and total mass.
    """
    p = ship_spec(params, flume=flume)
    m = ship_mass(case, p, rho0)
    half, depth = 0.5 * p.hull.beam, p.hull.depth
    outline = box(-half, half, 0.0, depth)
    worst, where = math.inf, 0.0
    for heel in np.radians(np.arange(0.0, 180.0 + 1e-9, step_deg)):
        c, s = math.cos(heel), math.sin(heel)
        turned = outline @ np.array([[c, -s], [s, c]]).T
        # the still-water level above the turned outline's lowest point that displaces the mass
        low = float(turned[:, 1].min())
        clearance = p.tank.water_depth - (level_for_area(turned, m.total / rho0) - low)
        if clearance < worst:
            worst, where = clearance, float(heel)
    return worst, where


def _signed_gz_table(case, H, p, rho0):
    table = np.radians(np.linspace(-80.0, 80.0, 321))
    # righting_lever is positive when it rights on either side; the moment's sign follows the heel
    return table, righting_lever(case, H, table, params=p, rho0=rho0) * np.sign(table)


def free_roll(case: int, H: float, heel0: float, times, inertia: float, *, damping: float = 0.0,
              params: ShipSpec | dict | None = None, rho0: float = 1000.0, g: float = 9.81) -> np.ndarray:
    """Roll (rad) at ``times`` of the hull released at rest from ``heel0`` (rad) and moved by its static
    moment: I theta'' + c theta' = -Delta g GZ(theta) (:func:`righting_lever`, ballast water level),
    no sway or heave; ``inertia`` I (kg m^2 per metre) the roll inertia, added inertia included;
    ``damping`` c (N m s per metre) a linear roll damping. Stops following (NaN) past 80 deg."""
    from scipy.integrate import solve_ivp  # scipy is slow to import: loaded only by the roll analyses

    p = ship_spec(params)
    mass = ship_mass(case, p, rho0).total
    table, gz = _signed_gz_table(case, H, p, rho0)

    def rhs(_t, y):
        return [y[1], (-mass * g * np.interp(y[0], table, gz) - damping * y[1]) / inertia]

    t = np.asarray(times, dtype=float)
    out = np.full(len(t), np.nan)
    far = lambda _t, y: abs(y[0]) - table[-1]  # noqa: E731
    far.terminal = True
    sol = solve_ivp(rhs, (t[0], t[-1]), [heel0, 0.0], t_eval=t, events=far, rtol=1e-9, atol=1e-12, max_step=0.01)
    out[:len(sol.t)] = sol.y[0]
    return out


def roll_hydrodynamics(case: int, H: float, times, roll, inertia: float, *, t_min: float = 0.3,
                       max_roll: float = math.radians(20.0), params: ShipSpec | dict | None = None,
                       rho0: float = 1000.0,
                       g: float = 9.81, window: int = 15) -> dict:
    """Added inertia, damping and a steady moment of the fluid from a roll record, by least squares.

    The body obeys I theta'' = M_fluid; the model is M_fluid = -Delta g GZ(theta) - I_a theta'' -
    c theta' + M_b (the static moment of :func:`righting_lever`, then the water's inertia, a linear
    damping and a steady moment). theta' and theta'' are Savitzky-Golay derivatives (``window``
    points, cubic) of the record from ``t_min`` until abs(roll) first exceeds ``max_roll``. Returns
    {"added_inertia" (kg m^2/m), "damping" (N m s/m), "moment" (N m/m), "residual" (rms over the rms of
    the fitted quantity), "t0", "t1"}. Well posed for an oscillation; for a pure exponential theta,
    theta' and theta'' are proportional and the three terms cannot be told apart.
    """
    from scipy.signal import savgol_filter  # scipy is slow to import: loaded only by the roll analyses

    p = ship_spec(params)
    t = np.asarray(times, dtype=float)
    r = np.asarray(roll, dtype=float)
    dt = float(t[1] - t[0])
    th = savgol_filter(r, window, 3)
    om = savgol_filter(r, window, 3, deriv=1, delta=dt)
    al = savgol_filter(r, window, 3, deriv=2, delta=dt)
    table, gz = _signed_gz_table(case, H, p, rho0)
    static = -ship_mass(case, p, rho0).total * g * np.interp(th, table, gz)
    over = np.flatnonzero((t >= t_min) & (np.abs(r) > max_roll))
    sel = (t >= t_min) & (t < (t[over[0]] if len(over) else np.inf))
    if sel.sum() < 10:
        raise ValueError(f"the record holds fewer than 10 outputs after t_min={t_min} s below max_roll")
    A = np.stack([-al[sel], -om[sel], np.ones(int(sel.sum()))], axis=1)
    y = inertia * al[sel] - static[sel]
    (ia, c, mb), *_ = np.linalg.lstsq(A, y, rcond=None)
    res = y - A @ np.array([ia, c, mb])
    return {"added_inertia": float(ia), "damping": float(c), "moment": float(mb),
            "residual": float(np.sqrt(np.mean(res ** 2)) / np.sqrt(np.mean(y ** 2))),
            "t0": float(t[sel][0]), "t1": float(t[sel][-1])}
