"""Batched runs: several independent scenes of one kind advanced together in one set of launches.

A small scene (the paper's sloshing tank has about 6,000 particles) leaves a GPU idle: a step is
bound by launch latency, not arithmetic. :func:`combine` places the scenes side by side along x, far
enough apart that no neighbourhood reaches across, in one Scene; :func:`run_batch` runs it once and
splits the result back into one Result per scene, each with its own series.

All scenes of a batch share the solver's constants (dx, h, kernel, c0, equation of state,
viscosities, wall model): build them with the same physics (a common ``c0``). They share the time
step too: the batch takes the smallest stable dt of its members, so a member's trajectory differs
from its solo run by the usual effect of a smaller dt, well inside the scheme's error.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .scene import ComponentSpec, Scene, WallGroup

# keyword arguments of component specs by meaning, so that a spec can be moved into a batch
_GROUP_KEYS = {"group", "rotation", "body", "flap"}
_POINT_KEYS = {"pivot", "cog", "hinge"}
_NAME_KEYS = {"name", "prefix"}
_PLAIN = (int, float, bool, str, type(None))

SHARED = ("dim", "dx", "h", "kernel", "rho0", "c0", "eos", "gamma", "mu", "delta", "alpha_av", "boundary",
          "wall_pressure_floor")


def prefix(k: int) -> str:
    """Name prefix of member ``k`` of a batch: series "s3/moment" belong to the fourth scene."""
    return f"s{k}/"


def _relocate_spec(spec: ComponentSpec, pre: str, shift: np.ndarray, dim: int) -> ComponentSpec:
    # a component that knows its own positions (a damping zone's x range, a body's G) moves itself:
    # the generic rules below would pass its plain numbers through unshifted
    relocate = _component_relocator(spec)
    if relocate is not None:
        return ComponentSpec(spec.module, spec.factory, relocate(dict(spec.kwargs), pre, shift))
    kw = {}
    for key, val in spec.kwargs.items():
        if key in _GROUP_KEYS or key in _NAME_KEYS:
            kw[key] = None if val is None else pre + val
        elif key in _POINT_KEYS:
            p = np.asarray(val, dtype=float).copy()
            p[0] += shift[0]
            kw[key] = p
        elif isinstance(val, _PLAIN) or (isinstance(val, (tuple, list)) and all(isinstance(v, _PLAIN) for v in val)):
            kw[key] = val
        else:
            raise NotImplementedError(
                f"component {spec.module}.{spec.factory} has argument {key!r} that warpsph.batch cannot "
                "move into a batch; give the component a classmethod relocate(kwargs, prefix, shift)")
    return ComponentSpec(spec.module, spec.factory, kw)


def _component_relocator(spec: ComponentSpec):
    import importlib

    cls = getattr(importlib.import_module(spec.module), spec.factory)
    return getattr(cls, "relocate", None)


def combine(scenes: list[Scene], *, gap: float | None = None) -> Scene:
    """One Scene holding ``scenes`` side by side along x (member k's names prefixed ``s{k}/``)."""
    if len(scenes) < 1:
        raise ValueError("combine needs at least one scene")
    first = scenes[0]
    for k, sc in enumerate(scenes[1:], 1):
        for key in SHARED:
            a, b = getattr(first, key), getattr(sc, key)
            if not np.allclose(a, b) if isinstance(a, float) else a != b:
                raise ValueError(f"scene {k} has {key}={b!r} but scene 0 has {a!r}: a batch shares its solver "
                                 "constants; build every member with the same physics (pass a common c0)")
        if not np.allclose(sc.gravity, first.gravity):
            raise ValueError(f"scene {k} has another gravity than scene 0")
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
            groups.append(WallGroup(pre + g.name, n_wall + g.start, g.count, pieces))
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
        comps.extend(_relocate_spec(spec, pre, shift, sc.dim) for spec in sc.components)
        lo_s, hi_s = lo + shift, hi + shift
        lo_all = lo_s if lo_all is None else np.minimum(lo_all, lo_s)
        hi_all = hi_s if hi_all is None else np.maximum(hi_all, hi_s)
    params = dict(first.params)
    params["batch"] = {"members": len(scenes), "offsets": [o[0] for o in offsets],
                       "fluid_counts": [sc.n_fluid for sc in scenes],
                       "member_params": [sc.params for sc in scenes]}
    return dataclasses.replace(
        first,
        fluid_x=np.concatenate(fx), fluid_v=np.concatenate(fv), fluid_rho=np.concatenate(frho),
        fluid_mass=np.concatenate(fm), wall_x=np.concatenate(wx), wall_mass=np.concatenate(wm),
        wall_groups=groups, domain=(lo_all, hi_all), pressure_probes=pressure, elevation_probes=elevation,
        extent_probes=extent, components=comps, name=f"batch_of_{len(scenes)}_{first.name}", params=params,
    )


def split(result, scenes: list[Scene], t_ends: list[float] | None = None):
    """One Result per member of a batched run: its own series (prefix removed) up to its t_end."""
    from .run import Result

    out = []
    shared = {k: v for k, v in result.series.items() if not k.startswith("s") or "/" not in k}
    for k, sc in enumerate(scenes):
        pre = prefix(k)
        series = {key: v for key, v in shared.items() if key in ("t", "dt", "steps")}
        series.update({key[len(pre):]: v for key, v in result.series.items() if key.startswith(pre)})
        # positions along x come back in the member's own frame
        dx0 = result.scene.params["batch"]["offsets"][k]
        for name, (axis, _, _) in sc.extent_probes.items():
            if axis == 0 and name in series:
                series[name] = series[name] - dx0
        for key in list(series):
            if key.endswith(".x"):
                series[key] = series[key] - dx0
        keep = np.ones(len(result.times), bool) if t_ends is None else result.times <= t_ends[k] + 1e-12
        series = {key: np.asarray(v)[keep] for key, v in series.items()}
        stats = dict(result.stats)
        health = stats.get("health")
        if health and "member_failures" in health:
            # the member's own failures; the whole batch's stay under "batch_failures"
            health = {key: val for key, val in health.items() if key != "member_failures"}
            health["batch_failures"] = health["failures"]
            health["failures"] = result.stats["health"]["member_failures"][k]
            stats["health"] = health
        stats.update({"batch_members": len(scenes), "batch_particles": result.stats["particles"],
                      "particles": sc.n_particles, "fluid_particles": sc.n_fluid, "wall_particles": sc.n_wall})
        res = Result(times=result.times[keep], series=series, particles={}, stats=stats, scene=sc)
        roll = series.get("roll")
        if roll is not None:
            over = np.flatnonzero(np.abs(roll) > np.pi / 2)
            res.capsized_at = float(res.times[over[0]]) if len(over) else None
        out.append(res)
    return out


def run_batch(scenes: list[Scene], t_end, **run_kwargs):
    """Run ``scenes`` together; ``t_end`` a number or one per scene (the batch runs to the largest)."""
    from .run import run

    t_ends = list(t_end) if np.ndim(t_end) else [float(t_end)] * len(scenes)
    if len(t_ends) != len(scenes):
        raise ValueError(f"t_end has {len(t_ends)} values for {len(scenes)} scenes")
    combined = combine(scenes)
    res = run(combined, t_end=max(t_ends), **run_kwargs)
    return split(res, scenes, t_ends)
