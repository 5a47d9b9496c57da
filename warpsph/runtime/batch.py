"""Batched runs: run several scenes as one (:func:`warpsph.scene.batch.combine`) and split the
result back into one :class:`Result` per member, each with its own series, health counts and
capsize time (the primary rigid body of each member sets its ``capsized_at``).

A failed health check stops the whole batch under ``health="stop"`` (one set of launches, one
time step): :func:`run_batch` raises the :class:`warpsph.SimulationError` with ``results``, one
Result per member up to the failure, and ``members``, the members whose own particles failed (a
collapse of the shared time step is every member's). Under ``health="count"`` the others go on,
each counting only its own failures; a member that blows up still shrinks the shared time step.
"""

from __future__ import annotations

import numpy as np

from ..errors import SimulationError
from ..scene import Scene
from ..scene.batch import combine, prefix
from .result import Result
from .run import run


def split(result, scenes: list[Scene], t_ends: list[float] | None = None):
    """One Result per member of a batched run: its own series (prefix removed) up to its t_end."""
    out = []
    shared = {k: v for k, v in result.series.items() if not k.startswith("s") or "/" not in k}
    for k, sc in enumerate(scenes):
        pre = prefix(k)
        series = {key: v for key, v in shared.items() if key in ("t", "dt", "steps")}
        series.update({key[len(pre):]: v for key, v in result.series.items() if key.startswith(pre)})
        # positions along x come back in the member's own frame
        dx0 = result.scene.batch.offsets[k]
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
        if "body_capsized_at" in stats:
            stats["body_capsized_at"] = {name[len(pre):]: t for name, t in stats["body_capsized_at"].items()
                                         if name.startswith(pre)}
        capsized_at = stats.pop("member_capsized_at", {}).get(pre)
        if capsized_at is not None and t_ends is not None and capsized_at > t_ends[k] + 1e-12:
            capsized_at = None  # after this member's own end: its solo run would not have seen it
        out.append(Result(times=result.times[keep], series=series, particles={}, stats=stats, scene=sc,
                          capsized_at=capsized_at))
    return out


def failed_members(results: list[Result]) -> list[int]:
    """The members of a split batch whose own particles failed a health check (a collapse of the
    shared time step alone names every member)."""
    own = [k for k, r in enumerate(results)
           if set((r.stats.get("health") or {}).get("failures") or {}) - {"dt_collapse"}]
    return own or [k for k, r in enumerate(results) if (r.stats.get("health") or {}).get("failures")]


def run_batch(scenes: list[Scene], t_end, **run_kwargs):
    """Run ``scenes`` together; ``t_end`` a number or one per scene (the batch runs to the largest)."""
    t_ends = list(t_end) if np.ndim(t_end) else [float(t_end)] * len(scenes)
    if len(t_ends) != len(scenes):
        raise ValueError(f"t_end has {len(t_ends)} values for {len(scenes)} scenes")
    combined = combine(scenes)
    try:
        res = run(combined, t_end=max(t_ends), **run_kwargs)
    except SimulationError as err:
        if err.result is None:
            raise
        err.results = split(err.result, scenes, t_ends)
        err.members = failed_members(err.results)
        err.args = (f"batch member(s) {err.members} of {len(scenes)}: {err}",)
        raise
    return split(res, scenes, t_ends)
