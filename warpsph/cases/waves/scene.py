"""A 2D wave flume: a flap or piston wave maker at the left end, still water, a damping zone, probes.

The layout, from the left: the paddle's wet face at x = 0 (a
:class:`warpsph.features.moving_walls.paddle.WaveMaker`: a flap hinged at any height or a piston,
driven by a regular wave through linear wave-maker theory or by a measured record); water ``depth``
deep over ``length``; a damping zone (:func:`warpsph.features.damping.damping_zone`) over the last
``damping_length``, ending at the vertical wall at x = ``length``; free-surface elevation probes
``eta_X`` at X m from the paddle's rest face. The floor reaches behind the paddle as far as the
paddle goes, plus the wall layers, so that the water never finds a gap under it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...features.damping.spec import damping_zone
from ...features.moving_walls.paddle import WaveMaker
from ...scene import Scene, SceneBuilder
from ..params import CaseParams
from .scheme import wave_physics


@dataclass(frozen=True)
class WaveFlumeParams(CaseParams):
    """What :func:`wave_flume` built (``scene.params``); lengths in m, times in s."""

    maker: str
    """"flap" or "piston"."""
    depth: float
    """Still-water depth (m)."""
    length: float
    """From the paddle's rest face to the far wall (m)."""
    wall_height: float
    """Height of the paddle and the flume's walls (m)."""
    hinge_height: float
    """Flap: the hinge above the bed (m; negative below it); piston: 0."""
    damping_x0: float
    """Where the damping zone starts (m from the paddle); equal to ``length`` without one."""
    damping_rate: float
    """The damping zone's rate at the far wall (1/s); 0 without one."""
    probes: tuple
    """x of the elevation probes ``eta_X`` (m from the paddle's rest face)."""
    period: float
    """Regular waves: T (s); NaN for a record."""
    ramp_time: float
    """Regular waves: the smooth start (s); NaN for a record."""
    wave_height: float
    """Regular waves: H (m) of linear theory; NaN for a record."""
    stroke: float
    """Regular waves: S (m) at the still-water level; NaN for a record."""
    wavelength: float
    """Regular waves: L (m); NaN for a record."""
    group_velocity: float
    """Regular waves: c_g (m/s); NaN for a record."""
    second_order_amplitude: float
    """Piston: Madsen's second-harmonic paddle amplitude (m), 0 when not used."""
    record_end: float
    """Recorded motion: the record's last time (s); inf for regular waves."""


def wave_flume(dx: float = 0.02, *, maker: WaveMaker, depth: float = 0.5, length: float = 6.0,
               wall_height: float | None = None, damping_length: float | None = None, damping_rate: float = 10.0,
               probes=(1.0, 2.0, 3.0), **physics) -> Scene:
    """The flume of the module docstring with the wave maker ``maker`` (``warpsph.features.moving_walls.paddle``).

    ``dx`` (m); ``depth``, ``length`` (m); ``wall_height`` (m, default 2 ``depth``); ``damping_length``
    (m, default 1.5 wavelengths for regular waves, a third of ``length`` for a record; 0: no damping
    zone, a reflecting end wall), ``damping_rate`` (1/s) reached at the far wall; ``probes``: x of
    the elevation probes (m from the paddle). ``physics`` goes to :class:`warpsph.SceneBuilder`
    over the wave scenes' scheme (:data:`warpsph.cases.waves.scheme.WAVE_SCHEME`: Wendland C2,
    h = 2 dx, no artificial viscosity);
    without ``c0`` or ``v_max`` the largest speed expected is the long-wave speed sqrt(g h), so c0 =
    10 sqrt(g h) (a density change g h / c0^2 = 1 % at the bed).

    Series: ``eta_X`` (m, the free-surface height above the bed at x = X), the paddle's
    ``paddle.displacement`` and ``paddle.force`` (piston) or ``paddle.angle`` (rad, counter-clockwise:
    negative with the top into the water) and ``paddle.moment`` (flap). ``scene.params`` is a
    :class:`WaveFlumeParams`, with linear theory's wave (:meth:`WaveMaker.theory`).
    """
    physics = wave_physics(physics)
    if not isinstance(maker, WaveMaker):
        raise ValueError(f"maker={maker!r} must be a WaveMaker: warpsph.features.moving_walls.paddle.flap(...) or "
                         "piston(...)")
    for key, val in (("dx", dx), ("depth", depth), ("length", length), ("damping_rate", damping_rate)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
            raise ValueError(f"{key}={val!r} must be positive (m, 1/s)")
    wall_height = 2.0 * depth if wall_height is None else float(wall_height)
    if depth < 4 * dx:
        raise ValueError(f"depth={depth} m holds fewer than 4 particle layers at dx={dx} m")
    g = float(physics.get("gravity", 9.81))
    wave = maker.theory(depth, g=g)
    if damping_length is None:
        damping_length = 1.5 * wave.wavelength if wave is not None else length / 3.0
    if not (0.0 <= damping_length < length):
        raise ValueError(f"damping_length={damping_length} m must lie in [0, length={length}) m")
    probes = tuple(float(p) for p in probes)
    behind, ahead = maker.reach(depth, wall_height, g=g)
    for p in probes:
        if not (ahead + dx <= p <= length - dx):
            raise ValueError(f"probe at x = {p:g} m must lie between the paddle's furthest reach "
                             f"({ahead:.3g} m) and the far wall ({length:g} m)")
    if ahead >= length - damping_length - dx:
        raise ValueError(f"the paddle reaches {ahead:.3g} m into the flume, into the damping zone or the far wall")
    if physics.get("c0") is None and physics.get("v_max") is None:
        physics["v_max"] = math.sqrt(g * depth)
    b = SceneBuilder(dim=2, dx=dx, **physics)
    back = behind + b.wall_layers * dx
    b.add_fluid_box((0.0, 0.0), (length, depth), surface=depth)
    b.add_walls(polyline=[(-back, 0.0), (length, 0.0), (length, wall_height)], side="right", name="flume")
    motion = maker.add_to(b, depth=depth, wall_height=wall_height, x=0.0, name="paddle")
    if damping_length > 0:
        b.add_component(damping_zone(length - damping_length, length, beta_max=damping_rate, name="beach"))
    for p in probes:
        b.add_elevation_probe(f"eta_{p:g}", p)
    b.name = f"wave_flume_{maker.kind}"
    nan = float("nan")
    params = WaveFlumeParams(
        maker=maker.kind, depth=float(depth), length=float(length), wall_height=wall_height,
        hinge_height=float(maker.hinge_height), damping_x0=float(length - damping_length),
        damping_rate=float(damping_rate) if damping_length > 0 else 0.0, probes=probes,
        period=wave.period if wave else nan, ramp_time=motion.ramp_time if wave else nan,
        wave_height=wave.height if wave else nan, stroke=wave.stroke if wave else nan,
        wavelength=wave.wavelength if wave else nan, group_velocity=wave.group_velocity if wave else nan,
        second_order_amplitude=wave.second_order_amplitude if wave else 0.0, record_end=motion.end)
    return b.build().replace(params=params)


# the floating boxes' flumes live in .boxes; named here so that warpsph.scenes finds every scene of
# this case in its scene module
from .boxes import box_in_still_water, hadzic_box_flume, ren2015_box_flume  # noqa: E402,F401
