"""What a run returns: :class:`Result`, and its assembly from the solver at the end of a run."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..scene import Scene


@dataclass
class Result:
    """What a run returns. Arrays are NumPy, in SI units."""

    times: np.ndarray
    """Output times (s), shape (outputs,)."""
    series: dict[str, np.ndarray]
    """Time series by name, each of shape (outputs,): probes, loads, budgets, component series."""
    particles: dict[str, np.ndarray]
    """Final state in the scene's particle order: ``x``, ``v`` (n, dim), ``rho``, ``p`` (n,),
    ``kind`` (0 fluid, 1 wall)."""
    stats: dict[str, Any]
    """particles, fluid_particles, wall_particles, steps, wall_seconds (s spent stepping; a resumed
    run's include those of its earlier sessions up to its checkpoint), setup_seconds, device, passes."""
    scene: Scene = field(repr=False, default=None)
    capsized_at: float | None = None
    """First time |roll| > 90 deg of a scene with a hull (s), else None."""
    provenance: dict | None = None
    """What made this run (:func:`warpsph.runtime.provenance.provenance`): commit, versions, device,
    date, command, the scene's physics and parameters, the run options as resolved."""

    def to_csv(self, path):
        """Write the series as CSV (one row per output time)."""
        from ..io.csv import write_series  # the CSV writer loads only when asked for

        write_series(path, self.series)


def failed_outputs(stats: dict) -> int:
    """The outputs of a run that failed a health check, summed over the checks (a table's
    ``health_failures``; each check's count is in ``stats["health"]["failures"]``)."""
    return int(sum(((stats.get("health") or {}).get("failures") or {}).values()))


def failures_by_check(stats: dict) -> str:
    """The failed outputs of a run by check, ``"crossed_wall:25 density:3"`` ("" for none): what a
    table's ``health_failures`` is made of."""
    failures = (stats.get("health") or {}).get("failures") or {}
    return " ".join(f"{k}:{int(v)}" for k, v in sorted(failures.items()) if v)


def scene_order(solver) -> np.ndarray:
    """Memory index of each scene particle (n,), int64: the fluid may have been sorted by grid cell
    (:mod:`warpsph.sim.reorder`, ``solver.fluid_ids`` holds each slot's scene index); walls keep
    their order. ``array[scene_order(solver)]`` puts a solver array back in the scene's order."""
    m = solver.model
    order = np.arange(m.n)
    order[:m.n_fluid] = np.argsort(solver.fluid_ids.numpy())
    return order


def assemble(scene, solver, state, rows: list[dict], *, device, health, dt_fixed, resumed_from,
             wall_seconds: float, setup_seconds: float, provenance: dict | None = None) -> Result:
    """The :class:`Result` of a run that ended (or stopped) with ``state`` after recording ``rows``.

    ``health``: the run's :class:`warpsph.sim.health.Health`; ``dt_fixed``: the fixed dt (s) or
    None; ``resumed_from``: the checkpoint time (s) of a resumed run, else None; the seconds spent
    stepping and setting up, for the stats; ``provenance``: the run's record of what made it. The
    components finish their own parts.
    """
    keys = list(rows[0]) if rows else []
    series = {k: np.array([r.get(k, np.nan) for r in rows]) for k in keys}
    dim = scene.dim
    order = scene_order(solver)
    particles = {
        "x": state.x.numpy()[order, :dim].astype(np.float64),
        "v": state.v.numpy()[order, :dim].astype(np.float64),
        "rho": state.rho.numpy()[order].astype(np.float64),
        "p": solver.p.numpy()[order].astype(np.float64),
        "kind": solver.model.kind.numpy()[order],
    }
    stats = {
        "particles": scene.n_particles,
        "fluid_particles": scene.n_fluid,
        "wall_particles": scene.n_wall,
        "steps": int(solver.steps.numpy()[0]),
        "wall_seconds": wall_seconds,
        "setup_seconds": setup_seconds,
        "device": str(device) + (f" ({device.name})" if device.is_cuda else ""),
        "passes": list(solver.passes),
        "dx": scene.dx,
        "c0": scene.c0,
    }
    res = Result(times=series.get("t", np.array([])), series=series, particles=particles, stats=stats,
                 scene=scene, provenance=provenance)
    for c in solver.components:
        c.finish_result(res)
    res.stats["particles_lost"] = int(res.series["particles_lost"][-1]) if len(res.times) else 0
    res.stats["health"] = health.stats()
    res.stats["dt_fixed"] = dt_fixed
    res.stats["resumed_from"] = resumed_from
    return res
