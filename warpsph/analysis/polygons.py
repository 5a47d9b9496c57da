"""Convex polygons (counter-clockwise, (n, 2) arrays in metres) for the statics of tilted liquid:
a rectangle, its part below a level, area and centroid, and the level that holds a given area.
Used by the sloshing tank's static moment and the ballast ship's hydrostatics."""

from __future__ import annotations

import numpy as np


def box(x0, x1, y0, y1) -> np.ndarray:
    """The rectangle [x0, x1] x [y0, y1], counter-clockwise from (x0, y0)."""
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def clip_below(poly: np.ndarray, level: float) -> np.ndarray:
    """The part of a convex polygon with y <= level (Sutherland-Hodgman against one line)."""
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        ina, inb = a[1] <= level, b[1] <= level
        if ina:
            out.append(a)
        if ina != inb:
            s = (level - a[1]) / (b[1] - a[1])
            out.append(a + s * (b - a))
    return np.array(out) if out else np.zeros((0, 2))


def area_centroid(poly: np.ndarray):
    """(area (m^2), centroid (2,)) of a polygon; (0, 0) for fewer than three vertices."""
    if len(poly) < 3:
        return 0.0, np.zeros(2)
    x, y = poly[:, 0], poly[:, 1]
    xs, ys = np.roll(x, -1), np.roll(y, -1)
    cross = x * ys - xs * y
    a = 0.5 * cross.sum()
    if abs(a) < 1e-300:
        return 0.0, poly.mean(axis=0)
    cx = ((x + xs) * cross).sum() / (6 * a)
    cy = ((y + ys) * cross).sum() / (6 * a)
    return a, np.array([cx, cy])


def level_for_area(poly: np.ndarray, area: float) -> float:
    """The height y below which the polygon holds ``area`` (its top if the area exceeds it)."""
    lo, hi = poly[:, 1].min(), poly[:, 1].max()
    full, _ = area_centroid(poly)
    if area >= full:
        return hi
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if area_centroid(clip_below(poly, mid))[0] < area:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
