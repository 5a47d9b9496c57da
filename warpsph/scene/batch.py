"""Batched runs: several independent scenes of one kind advanced together in one set of launches.

A small scene (the paper's sloshing tank has about 6,000 particles) leaves a GPU idle: a step is
bound by launch latency, not arithmetic. :func:`combine` places the scenes side by side along x, far
enough apart that no neighbourhood reaches across, in one Scene; :func:`warpsph.runtime.batch.run_batch`
runs it once and splits the result back into one Result per scene, each with its own series.

All scenes of a batch share the solver's constants (dx, h, kernel, c0, equation of state,
viscosities, wall model): build them with the same physics (a common ``c0``). They share the time
step too: the batch takes the smallest stable dt of its members, so a member's trajectory differs
from its solo run by the usual effect of a smaller dt, well inside the scheme's error; at one fixed
dt it is its solo run's to the float32 rounding of its shifted positions.

Components move with their member by the placement each declares for its arguments
(:attr:`warpsph.scene.ComponentSpec.placement`): flaps and rolling tanks, damping zones, and the
rigid bodies, whose specs of every member join one (:func:`merge_bodies`; see
:func:`warpsph.scene.scene.relocate_bodies` for what moves). A component with no placement is refused.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from ..config import physics_names
from .scene import BatchLayout, ComponentSpec, Scene, WallGroup

SHARED = ("dim", "dx", "h", "c0")
"""What every member of a batch shares besides its physics options: one solver, one set of kernel
constants. Every option of :class:`warpsph.config.PhysicsOptions` must agree too, but those that
only choose c0 (``c0``, ``v_max``, ``c0_factor``: the resolved ``c0`` is compared instead)."""
FAR_ROUNDING = 1.0e-3
"""The spacing of float32 positions, as a fraction of dx, beyond which a batch warns: the forces see positions
rounded by that much. (The drift itself keeps what float32 cannot, ``State.x_lo``: before it did, a slow
particle's step was rounded away far from the origin, and the deep-flume ships' levels fell in steps at 16, 32
and 64 m.) Tested on 2026-12-25: 12 ships at dx 0.02 m in one batch reaching 110 m (3.8e-4 of dx) ran as each
alone at its own place (docs/validation/ballast.md)."""

_C0_CHOICE = ("c0", "v_max", "c0_factor")


def prefix(k: int) -> str:
    """Name prefix of member ``k`` of a batch: series "s3/moment" belong to the fourth scene."""
    return f"s{k}/"


def merge_bodies(specs: list[ComponentSpec]) -> list[ComponentSpec]:
    """The members' specs with every spec of one feature that takes a list of bodies (placement
    "bodies", the rigid bodies) joined into one, in the place of the first: one component moves
    all the bodies of a batch (one launch per pass, and one ``state.body_q`` for all of them)."""
    out, first = [], {}
    for spec in specs:
        keys = [k for k, how in (spec.placement or {}).items() if how == "bodies"]
        if not keys:
            out.append(spec)
            continue
        what = (spec.module, spec.factory)
        if what not in first:
            first[what] = len(out)
            out.append(dataclasses.replace(spec, kwargs=dict(spec.kwargs)))
            continue
        joined = out[first[what]]
        for key, val in spec.kwargs.items():
            if key in keys:
                joined.kwargs[key] = list(joined.kwargs[key]) + list(val)
            elif not _same(joined.kwargs.get(key), val):
                raise ValueError(f"component {spec.module}.{spec.factory}: the members give {key}={val!r} and "
                                 f"{joined.kwargs.get(key)!r}; a batch joins their bodies into one component, "
                                 "which needs the other arguments equal")
    return out


def _same(a, b) -> bool:
    try:
        return bool(np.all(np.asarray(a) == np.asarray(b)))
    except (TypeError, ValueError):
        return a == b


def combine(scenes: list[Scene], *, gap: float | None = None, offset: float | None = None) -> Scene:
    """One Scene holding ``scenes`` side by side along x (member k's names prefixed ``s{k}/``).

    ``gap`` (m): free space between two members' domains (default 4 h + 2 dx, more than the
    kernel support 2h). ``offset`` (m): shift along x of the first member (default: its domain
    begins at x = 0); ``combine([scene], offset=batch.batch.offsets[k])`` places ``scene`` exactly
    where member k of ``batch`` sits (run at one fixed dt, it gives the member's series bit for bit
    on the CPU: tests/sim/test_batch_bodies.py).
    Rigid bodies of every member join one component (:func:`merge_bodies`).
    """
    if len(scenes) < 1:
        raise ValueError("combine needs at least one scene")
    first = scenes[0]
    for k, sc in enumerate(scenes[1:], 1):
        pairs = [(key, getattr(first, key), getattr(sc, key)) for key in SHARED]
        pairs += [(key, getattr(first.physics, key), getattr(sc.physics, key)) for key in physics_names()
                  if key not in _C0_CHOICE]
        for key, a, b in pairs:
            if not np.allclose(a, b) if isinstance(a, float) else a != b:
                raise ValueError(f"scene {k} has {key}={b!r} but scene 0 has {a!r}: a batch shares its solver "
                                 "constants; build every member with the same physics (pass a common c0)")
    gap = 4.0 * first.h + 2.0 * first.dx if gap is None else gap
    if gap <= 2.0 * first.h:
        raise ValueError(f"gap={gap} must exceed the kernel support 2h = {2 * first.h} so that scenes never meet")
    fx, fv, frho, fm, wx, wm, groups, comps = [], [], [], [], [], [], [], []
    pressure, elevation, extent = {}, {}, {}
    cursor = 0.0
    n_wall = 0
    lo_all, hi_all = None, None
    offsets = []
    for k, sc in enumerate(scenes):
        lo, hi = sc.domain
        shift = np.zeros(3)
        shift[0] = cursor - lo[0]
        if k == 0 and offset is not None:
            shift[0] = float(offset)
            cursor = shift[0] + lo[0]
        offsets.append(shift.copy())
        cursor += (hi[0] - lo[0]) + gap
        pre = prefix(k)
        fx.append(sc.fluid_x + shift)
        fv.append(sc.fluid_v)
        frho.append(sc.fluid_rho)
        fm.append(sc.fluid_mass)
        wx.append(sc.wall_x + shift)
        wm.append(sc.wall_mass)
        for g in sc.wall_groups:
            pieces = []
            for piece in g.pieces:
                p = np.array(piece, dtype=float)
                p[..., 0] += shift[0]
                pieces.append(p)
            groups.append(WallGroup(pre + g.name, n_wall + g.start, g.count, pieces, sides=g.sides))
        n_wall += sc.n_wall
        for name, pt in sc.pressure_probes.items():
            pressure[pre + name] = pt + shift
        for name, x in sc.elevation_probes.items():
            elevation[pre + name] = x + shift[0]
        for name, (axis, elo, ehi) in sc.extent_probes.items():
            elo, ehi = elo.copy(), ehi.copy()
            if abs(elo[0]) < 1e37:
                elo[0] += shift[0]
            if abs(ehi[0]) < 1e37:
                ehi[0] += shift[0]
            else:
                ehi[0] = cursor - gap  # stay inside this member
            if abs(elo[0]) >= 1e37:
                elo[0] = shift[0] + lo[0]
            extent[pre + name] = (axis, elo, ehi)
        lo_s, hi_s = lo + shift, hi + shift
        # the member's own x range, to the middle of the gaps on either side: what a component that
        # acts on a region without an end (placement "span") may reach
        span = (float(lo_s[0]) - 0.5 * gap, float(hi_s[0]) + 0.5 * gap)
        comps.extend(spec.relocated(pre, shift, span) for spec in sc.components)
        lo_all = lo_s if lo_all is None else np.minimum(lo_all, lo_s)
        hi_all = hi_s if hi_all is None else np.maximum(hi_all, hi_s)
    comps = merge_bodies(comps)
    far = max(abs(float(lo_all[0])), abs(float(hi_all[0])))
    spacing = float(np.spacing(np.float32(far)))
    if spacing > FAR_ROUNDING * first.dx:
        warnings.warn(
            f"this batch reaches x = {far:.1f} m, where float32 positions are {spacing:.2g} m apart, "
            f"{spacing / first.dx:.1e} of dx = {first.dx:g} m: the forces there see positions rounded by more than "
            f"{FAR_ROUNDING:g} of dx (tested clean to 3.8e-4: 12 deep-flume ships at dx 0.02 m reaching 110 m). Batch "
            "fewer members (or shorter scenes)", stacklevel=2)
    layout = BatchLayout(members=len(scenes), offsets=[float(o[0]) for o in offsets],
                         fluid_counts=[sc.n_fluid for sc in scenes], member_params=[sc.params for sc in scenes])
    return dataclasses.replace(
        first,
        fluid_x=np.concatenate(fx), fluid_v=np.concatenate(fv), fluid_rho=np.concatenate(frho),
        fluid_mass=np.concatenate(fm), wall_x=np.concatenate(wx), wall_mass=np.concatenate(wm),
        wall_groups=groups, domain=(lo_all, hi_all), pressure_probes=pressure, elevation_probes=elevation,
        extent_probes=extent, components=comps, name=f"batch_of_{len(scenes)}_{first.name}", batch=layout,
    )
