"""The ballast study's runs in batches: several (case, H) ships advanced together as one scene.

A ship at the reference dx = 0.01 m has some 40,000 particles: a step leaves most of a GPU idle.
:func:`run_batched_ships` builds the ships of several (case, H) pairs, joins them side by side
(:func:`warpsph.scene.batch.combine`: each member keeps its flap, damping zone, hull and ballast
tanks, its series, health and capsize time) and runs them with one set of launches per step
(:func:`warpsph.runtime.batch.run_batch`); :func:`warpsph.cases.ballast.study.run_ballast_batch`
makes the study's records of them. ``ws.sweeps.ballast(..., batch=N)`` and ``warpsph ballast-sweep
--batch N`` run the study this way.

The members share one time step, the smallest any of them needs, and one speed of sound (the
reference's, the same for every case; a ``c0`` of the user's is taken by all). With a fixed ``dt``
a member's series are its solo run's to float32 rounding of the positions; with the adaptive one
they differ from it by the effect of a slightly smaller dt (tests/sim/test_batch_bodies.py).

A failed health check stops the batch (``health="stop"``, the default): the members whose own
particles failed are listed as failures of the sweep, and the others run again as a batch without
them, from the start, so that each finished member is a whole run; a failed member's series up to
the stop are written to ``series_dir`` all the same. Under ``health="count"`` (``--health count``)
every member runs to the end and counts its own failures (the table's ``health_failures``).
"""

from __future__ import annotations

import os

import numpy as np

from ...errors import SimulationError
from ...io.csv import SeriesWriter, scene_notes
from ...parallel.executors import Failure
from ...runtime import batch as batch_runs
from ...scene.batch import prefix
from .scene import ballast_ship


class MemberSnapshots:
    """Frame writer that keeps the fluid and hull particles of member ``member`` of a batch every
    ``dt`` seconds, in the member's own frame (what :class:`warpsph.cases.ballast.study._Snapshots`
    keeps of a solo run)."""

    def __init__(self, dt: float, member: int):
        self.dt = dt
        self.member = member
        self.frames: dict[float, dict] = {}

    def open(self, scene, solver):
        k = self.member
        name = prefix(k) + "hull"
        g = next(g for g in scene.wall_groups if g.name == name)
        first = int(sum(scene.batch.fluid_counts[:k]))
        self.fluid = slice(first, first + scene.batch.fluid_counts[k])
        self.hull = slice(scene.n_fluid + g.start, scene.n_fluid + g.start + g.count)
        self.shift = np.array([scene.batch.offsets[k], 0.0])
        bodies = next(c for c in solver.components if name in getattr(c, "names", ()))
        self.body = bodies.names.index(name)

    def write(self, frame):
        x = frame.x
        q = frame.body_q
        pose = None
        if q is not None:
            pose = np.array(q[self.body], dtype=float)  # a copy: on the CPU it is a view of the device memory
            pose[0] -= float(self.shift[0])
        self.frames[round(frame.t, 9)] = {"fluid": (x[self.fluid, :2] - self.shift).astype(np.float32),
                                          "hull": (x[self.hull, :2] - self.shift).astype(np.float32), "pose": pose}

    def close(self):
        pass


def _scenes(pairs, dx, scene_kwargs):
    sk = dict(scene_kwargs or {})
    scenes = [ballast_ship(case=c, H=h, dx=dx, **sk) for c, h in pairs]
    if sk.get("c0") is None and len({sc.c0 for sc in scenes}) > 1:
        # one solver for all: the largest speed of sound any member would take alone
        sk["c0"] = max(sc.c0 for sc in scenes)
        scenes = [ballast_ship(case=c, H=h, dx=dx, **sk) for c, h in pairs]
    return scenes


def run_batched_ships(pairs, dx: float | None = None, device: str = "cpu", *, t_end: float = 10.0,
                      output_dt: float = 0.02, scene_kwargs: dict | None = None, series_dir: str | None = None,
                      snapshots: dict | None = None, **run_kwargs):
    """The ships of ``pairs`` [(case, H), ...] as one batched run; returns (members, failures).

    ``members``: (case, H, scene, :class:`warpsph.Result`, snapshots) of each member that finished, in
    the order of ``pairs``; ``failures``: a :class:`warpsph.parallel.Failure` per member whose own
    health check failed (see the module docstring). ``series_dir``: each member's series
    ``case<C>_H<H>.csv`` there, with the scene's notes, as a solo run writes it. ``snapshots``:
    {(case, H): dt} members whose particles are kept (fig. 11). Other keywords go to :func:`warpsph.run`.
    :func:`warpsph.cases.ballast.study.run_ballast_batch` makes the study's records of them.
    """
    pairs = [(int(c), float(h)) for c, h in pairs]
    if run_kwargs.get("usd"):
        raise ValueError(f"usd={run_kwargs['usd']!r} with a batch: a stage per run needs one run per ship; "
                         "leave batch off to write the stages")
    if run_kwargs.get("csv"):
        raise ValueError("csv= of one run does not apply to a batch: give series_dir for each member's series")
    snapshots = {(int(c), float(h)): float(dt) for (c, h), dt in (snapshots or {}).items()}
    extra = list(run_kwargs.pop("writers", None) or [])
    done, failures = {}, []
    todo = list(pairs)
    while todo:
        scenes = _scenes(todo, dx, scene_kwargs)
        writers = {}
        for k, (c, h) in enumerate(todo):
            dt = next((d for (cc, hh), d in snapshots.items() if cc == c and abs(hh - h) < 1e-9), None)
            if dt:
                writers[k] = MemberSnapshots(dt, k)
        try:
            results = batch_runs.run_batch(scenes, t_end, device=device, output_dt=output_dt,
                                           writers=extra + list(writers.values()), **run_kwargs)
        except SimulationError as err:
            failed = getattr(err, "members", None)
            if not failed:
                raise
            for k in failed:
                c, h = todo[k]
                if series_dir and getattr(err, "results", None):
                    # its series up to the stop, as a solo run that stops keeps its CSV
                    _write_series(os.path.join(series_dir, f"case{c}_H{h:g}.csv"), err.results[k].series, scenes[k])
                failures.append(Failure(task={"case": c, "H": h, "dx": dx, "batch": len(todo)},
                                        error=f"SimulationError: {err}", attempts=1))
            # the others again, from the start, without the failed ones
            todo = [p for k, p in enumerate(todo) if k not in failed]
            continue
        for k, ((c, h), scene, res) in enumerate(zip(todo, scenes, results)):
            res.stats["device"] = f"{res.stats.get('device')} (batch of {len(todo)})"
            if series_dir:
                _write_series(os.path.join(series_dir, f"case{c}_H{h:g}.csv"), res.series, scene)
            done[(c, h)] = (c, h, scene, res, writers[k].frames if k in writers else {})
        todo = []
    return [done[p] for p in pairs if p in done], failures


def _write_series(path, series: dict, scene):
    """A member's series as the CSV of a solo run (the scene's notes after the header)."""
    out = SeriesWriter(path, notes=scene_notes(scene))
    try:
        keys = list(series)
        for i in range(len(series["t"])):
            out.write({k: series[k][i] for k in keys})
    finally:
        out.close()
