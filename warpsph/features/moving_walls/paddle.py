"""Wave makers: a flap or a piston paddle, its motion from a formula or a record, checked before a run.

A :class:`WaveMaker` is what a flume needs to make waves: which paddle (``"flap"`` hinged at any
height, ``"piston"``), and its motion: a regular wave given by its height, the stroke or the paddle's
amplitude (through the linear transfer function of :mod:`warpsph.analysis.wavemaker`, with
Madsen's second-order correction for a piston as an option), or a measured record
(:func:`warpsph.features.moving_walls.motion.record`). :meth:`WaveMaker.add_to` lays the paddle's
wall particles at the flume's left end and declares its motion; any flume (the wave flume case, a
ship's tank) takes the same object.

Sign convention: the paddle's coordinate is positive into the water (+x): a piston's displacement,
a flap's angle with its top moving towards +x (clockwise seen with x along the flume and z up).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ...analysis.wavemaker import MAKERS, RegularWave, regular_wave
from .motion import Motion, harmonic
from .spec import driven_rotation, driven_translation


@dataclass(frozen=True)
class WaveMaker:
    """A flap or piston and its motion (see the module docstring); SI units, angles in rad."""

    kind: str
    """"flap" or "piston"."""
    period: float | None = None
    """Regular waves: T (s)."""
    height: float | None = None
    """Regular waves: the wave height H (m) to make, by linear theory."""
    stroke: float | None = None
    """Regular waves: the stroke S (m) at the still-water level (crest to trough of the paddle)."""
    amplitude: float | None = None
    """Regular waves: the paddle's amplitude, m (piston) or rad (flap); negative: the paddle first moves
    away from the water (the same wave half a period later), the motion then exactly -|amplitude| r(t)
    sin(omega t)."""
    hinge_height: float = 0.0
    """Flap: height of the hinge above the bed (m; negative: below the bed)."""
    ramp_time: float | None = None
    """Regular waves: smooth start over this time (s; default two periods, 0: none)."""
    second_order: bool = False
    """Piston, regular waves: add Madsen's (1971) second-harmonic paddle motion."""
    record: Motion | None = None
    """A measured motion instead of a regular wave: angle (rad, into the water positive) or displacement (m)."""
    start_time: float = 0.0
    """Regular waves: the paddle waits at rest until this time (s), then the ramp and the wave run in
    t - start_time (a ship's flume lets the sea settle round a held hull first)."""

    def __post_init__(self):
        if self.kind not in MAKERS:
            raise ValueError(f"kind={self.kind!r} must be one of {MAKERS}")
        if self.kind == "piston" and self.hinge_height != 0.0:
            raise ValueError("a piston has no hinge: leave hinge_height at 0")
        given = [v is not None for v in (self.height, self.stroke, self.amplitude)]
        if self.record is not None:
            if any(given) or self.period is not None:
                raise ValueError("a recorded motion takes no period, height, stroke or amplitude")
            unit = "rad" if self.kind == "flap" else "m"
            if self.record.unit != unit:
                raise ValueError(f"a {self.kind}'s record is in {unit}, this one in {self.record.unit}")
        elif self.period is None or sum(given) != 1:
            raise ValueError("a regular-wave maker needs its period and one of height, stroke or amplitude")
        if not (math.isfinite(self.start_time) and self.start_time >= 0.0):
            raise ValueError(f"start_time={self.start_time!r} must be a time >= 0 (s)")
        if self.start_time and self.record is not None:
            raise ValueError("start_time is for regular waves: a record starts where its own times say")
        if self.second_order and (self.kind != "piston" or self.record is not None):
            raise ValueError("second_order is Madsen's correction of a piston's regular waves only")

    def theory(self, depth: float, *, g: float = 9.81) -> RegularWave | None:
        """The regular wave of linear theory in ``depth`` (m); None for a recorded motion."""
        if self.record is not None:
            return None
        amplitude = None if self.amplitude is None else abs(self.amplitude)
        return regular_wave(self.kind, self.period, depth, height=self.height, stroke=self.stroke,
                            amplitude=amplitude, hinge_height=self.hinge_height,
                            second_order=self.second_order, g=g)

    def motion(self, depth: float, *, g: float = 9.81) -> Motion:
        """The paddle's coordinate q(t) (rad or m, into the water positive) in ``depth`` (m)."""
        if self.record is not None:
            return self.record
        w = self.theory(depth, g=g)
        ramp = 2.0 * self.period if self.ramp_time is None else self.ramp_time
        unit = "rad" if self.kind == "flap" else "m"
        # an amplitude given is the motion's as given (its sign kept, not rebuilt through the stroke)
        a1 = w.paddle_amplitude if self.amplitude is None else float(self.amplitude)
        return harmonic(a1, period=self.period, ramp_time=ramp,
                        amplitude2=w.second_order_amplitude, unit=unit, start=float(self.start_time))

    def reach(self, depth: float, wall_height: float, *, g: float = 9.81) -> tuple[float, float]:
        """How far (m) the paddle's face goes behind and ahead of its rest position, over the motion."""
        q = self.motion(depth, g=g).evaluate(_times(self.motion(depth, g=g)))[0]
        if self.kind == "piston":
            return float(max(-q.min(), 0.0)), float(max(q.max(), 0.0))
        arm = wall_height - self.hinge_height
        return float(arm * max(math.sin(-q.min()), 0.0)), float(arm * max(math.sin(q.max()), 0.0))

    def check(self, depth: float, wall_height: float, *, g: float = 9.81) -> None:
        """ValueError if the paddle cannot make this motion in ``depth`` (m) with walls ``wall_height``
        (m) high; a warning if the regular wave breaks (Miche)."""
        if not self.hinge_height < depth:
            raise ValueError(f"the flap's hinge at {self.hinge_height:g} m is not below the still-water level "
                             f"({depth:g} m): a flap hinged above the water moves none below its hinge")
        if not wall_height > depth:
            raise ValueError(f"the paddle ({wall_height:g} m high) must stand above the water ({depth:g} m)")
        motion = self.motion(depth, g=g)
        q, _, ddq = motion.evaluate(_times(motion))
        w = self.theory(depth, g=g)
        crest = 0.5 * w.height if w is not None else 0.0
        if self.kind == "flap":
            if not np.abs(q).max() < 0.5 * math.pi:
                raise ValueError(f"the flap's angle reaches {math.degrees(np.abs(q).max()):.1f} deg: it must stay "
                                 "below 90 deg")
            arm = depth - self.hinge_height
            top = self.hinge_height + (wall_height - self.hinge_height) * math.cos(float(np.abs(q).max()))
            if top < depth + crest:
                raise ValueError(f"at its largest angle the flap's top comes down to {top:.3g} m, below the crest "
                                 f"(still water {depth:g} m + {crest:.3g} m): the water would pour over the paddle; "
                                 "raise the walls or lower the stroke")
        else:
            arm = 1.0
        # retreating faster than g, the paddle leaves the water behind: a gap opens at its face
        retreat = float(max(-ddq.min(), 0.0)) * arm
        if retreat > g:
            raise ValueError(f"the paddle's face at the still-water level accelerates away from the water at "
                             f"{retreat:.3g} m/s^2, more than g = {g:g} m/s^2: the water cannot follow it and the "
                             "paddle would leave the water; lower the stroke or lengthen the period or ramp")
        if w is not None:
            if w.breaks:
                warnings.warn(f"the {self.kind}'s wave H = {w.height:.4g} m is above the Miche limit "
                              f"{w.miche_height:.4g} m (T = {w.period:g} s, h = {depth:g} m): it breaks",
                              RuntimeWarning, stacklevel=2)
            if self.second_order and w.ursell > 8.0 * math.pi**2 / 3.0:
                warnings.warn(f"Ursell number H L^2/h^3 = {w.ursell:.3g} is above Madsen's 8 pi^2/3 = 26.3: his "
                              "second-order correction is outside its range", RuntimeWarning, stacklevel=2)

    def add_to(self, builder, *, depth: float, wall_height: float, x: float = 0.0, name: str = "paddle") -> Motion:
        """Lay the paddle's wet face at ``x`` (m, water on its right) from the bed to ``wall_height``
        (m) in ``builder``, and declare its motion; returns the motion.

        Wall groups: ``name`` (the moving paddle); for a flap hinged above the bed, ``name + "_base"``:
        the fixed wall below the hinge. The flume's floor is the caller's; it must reach
        :meth:`reach` behind ``x`` plus the wall layers.
        """
        g = builder.g
        self.check(depth, wall_height, g=g)
        motion = self.motion(depth, g=g)
        if self.kind == "piston":
            lay_paddle(builder, hinge_height=0.0, wall_height=wall_height, x=x, name=name)
            builder.add_component(driven_translation(name, motion, direction=(1.0, 0.0), name=name))
            return motion
        l = self.hinge_height
        lay_paddle(builder, hinge_height=l, wall_height=wall_height, x=x, name=name)
        # the kernel's angle is counter-clockwise (so is the series NAME.angle); the flap's, into the
        # water, is clockwise
        flipped = _negated(motion)
        builder.add_component(driven_rotation(name, flipped, pivot=(x, l), name=name))
        return motion


def lay_paddle(builder, *, hinge_height: float, wall_height: float, x: float = 0.0, name: str = "paddle") -> None:
    """The paddle's wall particles at rest: its wet face at ``x`` (m, water on its right) from the bed,
    or from a hinge ``hinge_height`` (m) above it, to ``wall_height`` (m), group ``name``; below a hinge
    above the bed the fixed wall ``name + "_base"``. What :meth:`WaveMaker.add_to` lays; a flume whose
    paddle stands still (a ship's tank in calm water) lays the same walls."""
    if hinge_height > 0:
        builder.add_walls(polyline=[(x, 0.0), (x, hinge_height)], side="left", name=name + "_base")
    builder.add_walls(polyline=[(x, max(hinge_height, 0.0)), (x, wall_height)], side="left", name=name)


def flap(*, period=None, height=None, stroke=None, amplitude=None, hinge_height=0.0, ramp_time=None,
         record=None, start_time=0.0) -> WaveMaker:
    """A flap wave maker (see :class:`WaveMaker`)."""
    return WaveMaker("flap", period=period, height=height, stroke=stroke, amplitude=amplitude,
                     hinge_height=hinge_height, ramp_time=ramp_time, record=record, start_time=start_time)


def piston(*, period=None, height=None, stroke=None, amplitude=None, ramp_time=None, second_order=False,
           record=None, start_time=0.0) -> WaveMaker:
    """A piston wave maker (see :class:`WaveMaker`)."""
    return WaveMaker("piston", period=period, height=height, stroke=stroke, amplitude=amplitude,
                     ramp_time=ramp_time, second_order=second_order, record=record, start_time=start_time)


def _times(motion: Motion) -> np.ndarray:
    if math.isfinite(motion.end):
        return np.linspace(min(motion.t0, 0.0), motion.end, int(min((motion.end - min(motion.t0, 0.0)) / motion.dt * 2,
                                                                   2_000_000)) + 2)
    period = 2.0 * math.pi / motion.omega
    return np.linspace(0.0, motion.start + motion.ramp_time + 2.0 * period, 2001)


def _negated(m: Motion) -> Motion:
    return replace(m, amplitude=-m.amplitude, amplitude2=-m.amplitude2, coefficients=-m.coefficients,
                   source=m.source + " (clockwise)")
