"""Walls under a prescribed motion: a tank rolling about an axis, a flap about its hinge, a piston.

A scene declares the motion with :func:`prescribed_rotation` (a sine with a smooth start), or with
:func:`driven_rotation` and :func:`driven_translation`, whose coordinate is a
:class:`~warpsph.features.moving_walls.motion.Motion` from a formula or a measured record
(:mod:`.motion`). This module holds no Warp code; the solver imports the component,
:mod:`warpsph.features.moving_walls.component`, and its kernels only for such a scene.
The walls' velocity and acceleration come from the motion's own rates, never from finite
differences of positions.
"""

from __future__ import annotations

import numpy as np

from ...scene import ComponentSpec
from .motion import Motion


def prescribed_rotation(group: str, *, pivot, amplitude: float, omega: float, phase: float = 0.0,
                        ramp_time: float = 0.0, start_time: float = 0.0, name: str | None = None,
                        side_wall_friction: float = 0.0) -> ComponentSpec:
    """Spec of a wall group rotating about ``pivot`` (x, y) with theta = A r(t) sin(omega t + phase).

    ``amplitude`` in rad, ``omega`` in rad/s, ``ramp_time`` (s) of the smooth start (0: none),
    ``start_time`` (s): the walls wait at theta = 0 until then and the motion runs in t - start_time. The
    group's particles are where the scene put them at theta = 0. Series (``name`` defaults to the
    group's): ``NAME.angle`` (rad) and ``NAME.moment`` (N m, per unit depth in 2D: the fluid's moment
    on the group about the pivot, positive counter-clockwise, paper eq. 16). ``side_wall_friction``
    as in :func:`driven_rotation`.
    """
    for key, val in (("amplitude", amplitude), ("omega", omega), ("phase", phase), ("ramp_time", ramp_time),
                     ("start_time", start_time)):
        if not np.isfinite(val):
            raise ValueError(f"{key}={val} must be finite")
    if omega < 0:
        raise ValueError(f"omega={omega} must not be negative (rad/s)")
    if ramp_time < 0:
        raise ValueError(f"ramp_time={ramp_time} must not be negative (s)")
    if start_time < 0:
        raise ValueError(f"start_time={start_time} must not be negative (s)")
    pivot = np.asarray(pivot, dtype=float).ravel()
    if pivot.shape != (2,):
        raise ValueError(f"pivot={pivot.tolist()} must be a 2D point (x, y)")
    kwargs = dict(group=group, pivot=pivot, amplitude=float(amplitude), omega=float(omega), phase=float(phase),
                  ramp_time=float(ramp_time), name=name or group)
    placement = dict(group="name", pivot="point", amplitude="fixed", omega="fixed", phase="fixed",
                     ramp_time="fixed", name="name")
    if start_time:
        # only when set: the specs of the scenes without a wait stay as they were
        kwargs["start_time"], placement["start_time"] = float(start_time), "fixed"
    _add_side_walls(kwargs, placement, side_wall_friction)
    return ComponentSpec("warpsph.features.moving_walls.component", "PrescribedRotation", kwargs,
                         placement=placement)


def rotation_angle(t, amplitude, omega, phase=0.0, ramp_time=0.0):
    """NumPy twin of the Warp function: (theta, theta', theta'') at times ``t``."""
    t = np.asarray(t, dtype=float)
    s, c = np.sin(omega * t + phase), np.cos(omega * t + phase)
    r, dr, ddr = np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    if ramp_time > 0:
        k = np.pi / ramp_time
        on = t < ramp_time
        r = np.where(on, 0.5 * (1 - np.cos(k * t)), 1.0)
        dr = np.where(on, 0.5 * k * np.sin(k * t), 0.0)
        ddr = np.where(on, 0.5 * k * k * np.cos(k * t), 0.0)
    th = amplitude * r * s
    dth = amplitude * (dr * s + r * omega * c)
    ddth = amplitude * (ddr * s + 2 * dr * omega * c - r * omega**2 * s)
    return th, dth, ddth


def _add_side_walls(kwargs: dict, placement: dict, side_wall_friction) -> None:
    """Adds a rotation's side-wall friction to its spec's arguments, only when set (the specs of the
    scenes without it stay as they were)."""
    if isinstance(side_wall_friction, bool) or not (isinstance(side_wall_friction, (int, float))
                                                    and np.isfinite(side_wall_friction) and side_wall_friction >= 0):
        raise ValueError(f"side_wall_friction={side_wall_friction!r} must be a rate >= 0 in 1/s (0: no side walls; "
                         "warpsph.analysis.channel.side_wall_friction_rate gives it)")
    if side_wall_friction:
        kwargs["side_wall_friction"], placement["side_wall_friction"] = float(side_wall_friction), "fixed"


def driven_rotation(group: str, motion: Motion, *, pivot, name: str | None = None,
                    side_wall_friction: float = 0.0) -> ComponentSpec:
    """Spec of a wall group rotating about ``pivot`` (x, y) by the angle ``motion`` (rad, counter-clockwise).

    The group's particles are where the scene put them at angle 0. Series as
    :func:`prescribed_rotation`: ``NAME.angle`` (rad) and ``NAME.moment`` (N m per metre in 2D, CCW).

    ``side_wall_friction`` (1/s, default 0: none): the group is a tank whose 2D section stands for a
    narrow one, and the two walls across the plane drag all of the scene's fluid towards the tank's
    rigid motion, a = -kappa (v - v_tank(x)) (as ``SceneBuilder.add_rigid_body(side_wall_friction=...)``
    for a free tank; :func:`warpsph.analysis.channel.side_wall_friction_rate` gives kappa). The
    tank must hold all the fluid; ``NAME.moment`` then includes the drag's reaction.
    """
    if not isinstance(motion, Motion) or motion.unit != "rad":
        raise ValueError(f"motion={motion!r} must be a Motion of an angle (unit 'rad'): motion.harmonic(..., "
                         "unit='rad') or motion.record(..., unit='rad')")
    pivot = np.asarray(pivot, dtype=float).ravel()
    if pivot.shape != (2,) or not np.isfinite(pivot).all():
        raise ValueError(f"pivot={pivot.tolist()} must be a finite 2D point (x, y)")
    kwargs = dict(group=group, pivot=pivot, motion=motion, name=name or group)
    placement = dict(group="name", pivot="point", motion="fixed", name="name")
    _add_side_walls(kwargs, placement, side_wall_friction)
    return ComponentSpec("warpsph.features.moving_walls.component", "DrivenRotation", kwargs, placement=placement)


def driven_translation(group: str, motion: Motion, *, direction=(1.0, 0.0), name: str | None = None) -> ComponentSpec:
    """Spec of a wall group translating by ``motion`` (m) along the unit vector ``direction`` (x, y).

    The group's particles are where the scene put them at displacement 0. Series ``NAME.displacement``
    (m) and ``NAME.force`` (N per metre in 2D: the fluid's load on the group along ``direction``).
    """
    if not isinstance(motion, Motion) or motion.unit != "m":
        raise ValueError(f"motion={motion!r} must be a Motion of a displacement (unit 'm'): motion.harmonic(..., "
                         "unit='m') or motion.record(..., unit='m')")
    d = np.asarray(direction, dtype=float).ravel()
    if d.shape != (2,) or not np.isfinite(d).all() or not np.hypot(*d) > 0:
        raise ValueError(f"direction={d.tolist()} must be a non-zero 2D vector (x, y)")
    return ComponentSpec("warpsph.features.moving_walls.component", "DrivenTranslation",
                         dict(group=group, direction=d / np.hypot(*d), motion=motion, name=name or group),
                         placement=dict(group="name", direction="fixed", motion="fixed", name="name"))
