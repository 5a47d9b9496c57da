"""A standing wave in a closed tank, started from its linear shape: the decay that measures what drains waves.

At t = 0 the surface is flat and the water moves with the potential flow of the first (or
``mode``-th) standing wave of linear theory at its fastest,

    u = -(a w / sinh kh) cosh(k y) sin(k x),   v = (a w / sinh kh) sinh(k y) cos(k x)

(y above the bed, k = mode pi / L, w^2 = g k tanh kh), so that the wave that follows is
eta = a cos(k x) sin(w t): the pressure at t = 0 is hydrostatic (the dynamic pressure -rho phi_t is
zero at that phase), the builder's start. Without dissipation its amplitude would stay a; the
laminar rate of :func:`warpsph.analysis.waves.standing_wave_damping` is what real water loses.
:func:`decay` fits a e^(-gamma t) sin(w t + p) + c to the elevation of each probe.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...analysis.waves import standing_wave_damping, wavenumber
from ...scene import Scene, SceneBuilder
from ..params import CaseParams
from .scheme import wave_physics


@dataclass(frozen=True)
class StandingWaveParams(CaseParams):
    """What :func:`standing_wave_tank` built (``scene.params``); SI units."""

    length: float
    """Tank length (m): ``mode`` half wavelengths."""
    depth: float
    """Still-water depth (m)."""
    amplitude: float
    """a (m), the wave's elevation amplitude at the end walls."""
    mode: int
    k: float
    """Wavenumber (1/m)."""
    omega: float
    """Linear frequency (rad/s)."""
    laminar_rate: float
    """Laminar amplitude decay rate (1/s) for the Morris viscosity mu / rho0."""
    probes: tuple
    """x of the elevation probes ``eta_X`` (m)."""


def standing_wave_tank(dx: float = 0.02, *, period: float | None = 1.0, depth: float = 0.5,
                       amplitude: float = 0.023, mode: int = 1, length: float | None = None,
                       wall_height: float | None = None, probes: tuple | None = None, **physics) -> Scene:
    """The tank of the module docstring, ``mode`` half wavelengths of the wave of ``period`` (s) long,
    or, with ``length`` (m) given (and ``period=None``), a tank that long and its own mode's period:
    ``standing_wave_tank(dx, period=None, length=0.64, depth=0.03, amplitude=0.003)`` is the first
    sloshing mode of the paper's anti-roll tank at rest.

    ``wall_height`` (m): the side walls' height above the bed (default twice the depth).
    ``probes``: x (m) of the elevation probes (default L/8 and 7L/8, where cos(k x) = +-0.92 for
    mode 1). ``physics`` goes to :class:`warpsph.SceneBuilder` over the wave scenes' scheme
    (:data:`warpsph.cases.waves.scheme.WAVE_SCHEME`; c0 defaults to 10 sqrt(g h) as in
    :func:`warpsph.cases.waves.scene.wave_flume`).
    """
    if (period is None) == (length is None):
        raise ValueError(f"give the wave's period (s) or the tank's length (m), not both: period={period}, "
                         f"length={length}")
    for name, val in (("period", period), ("length", length), ("depth", depth), ("wall_height", wall_height)):
        if val is not None and not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
            raise ValueError(f"{name}={val!r} must be positive (s for the period, m for the lengths)")
    if not (isinstance(mode, int) and mode >= 1):
        raise ValueError(f"mode={mode!r} must be a whole number of half wavelengths, 1 or more")
    wall_height = 2.0 * depth if wall_height is None else float(wall_height)
    if wall_height <= depth + abs(amplitude):
        raise ValueError(f"wall_height={wall_height} m must stand above the wave's crest, depth + amplitude = "
                         f"{depth + abs(amplitude):g} m")
    physics = wave_physics(physics)
    g = float(physics.get("gravity", 9.81))
    if length is None:
        k = wavenumber(2 * math.pi / period, depth, g)
        length = mode * math.pi / k
    else:
        length = float(length)
        k = mode * math.pi / length
    if physics.get("c0") is None and physics.get("v_max") is None:
        physics["v_max"] = math.sqrt(g * depth)
    b = SceneBuilder(dim=2, dx=dx, **physics)
    b.add_fluid_box((0.0, 0.0), (length, depth))
    b.add_walls(box=((0.0, 0.0), (length, wall_height)), name="tank")
    probes = tuple(float(p) for p in (probes or (length / 8, 7 * length / 8)))
    for p in probes:
        b.add_elevation_probe(f"eta_{p:.4g}", p)
    b.name = f"standing_wave_mode{mode}"
    omega = math.sqrt(g * k * math.tanh(k * depth))
    scene = b.build()
    x, y = scene.fluid_x[:, 0], scene.fluid_x[:, 1]
    s = amplitude * omega / math.sinh(k * depth)
    v = np.zeros_like(scene.fluid_v)
    v[:, 0] = -s * np.cosh(k * y) * np.sin(k * x)
    v[:, 1] = s * np.sinh(k * y) * np.cos(k * x)
    nu = scene.physics.mu / scene.physics.rho0
    params = StandingWaveParams(length=length, depth=depth, amplitude=amplitude, mode=mode, k=k, omega=omega,
                                laminar_rate=standing_wave_damping(length, depth, nu=nu, mode=mode, g=g),
                                probes=probes)
    return scene.replace(fluid_v=v, params=params)


def decay(times, series, params: StandingWaveParams, *, t_start: float = 0.0) -> dict:
    """Per probe: the fitted decay rate ``gamma`` (1/s), frequency ``omega`` (rad/s) and amplitude
    (m) of eta - h = a e^(-gamma t) sin(w t + p) + c over t >= ``t_start``; and their means."""
    from scipy.optimize import curve_fit

    t = np.asarray(times, dtype=float)
    out = {}
    for x in params.probes:
        e = np.asarray(series[f"eta_{x:.4g}"], dtype=float) - params.depth
        m = (t >= t_start) & np.isfinite(e)

        def model(tt, a, gamma, w, p, c):
            return a * np.exp(-gamma * tt) * np.sin(w * tt + p) + c

        guess = (params.amplitude * math.copysign(1.0, math.cos(params.k * x)), 0.1, params.omega, 0.0, 0.0)
        (a, gamma, w, p, c), _ = curve_fit(model, t[m], e[m], p0=guess, maxfev=20000)
        out[x] = dict(amplitude=float(abs(a)), gamma=float(gamma), omega=float(w))
    rows = list(out.values())
    return dict(probes=out, gamma=float(np.mean([r["gamma"] for r in rows])),
                omega=float(np.mean([r["omega"] for r in rows])), omega_linear=params.omega,
                laminar_rate=params.laminar_rate)
