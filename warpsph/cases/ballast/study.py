"""The paper's ballast study (sec. 3.2): cases x heights of G, the table and figs. 10 and 11.

``ws.sweeps.ballast(cases, Hs, ...)`` runs :func:`warpsph.scenes.ballast_ship` for every pair and
returns a :class:`BallastSweep`: ``table()`` (case, H, largest |roll|, capsize time, particles,
steps, wall time), ``plot_roll(path)`` (fig. 10: roll against time, three cases per panel, one
panel per H) and ``plot_snapshots(path)`` (fig. 11: the particles of chosen runs at chosen times).

The study's other parts have their own modules: the flume without the ship (:mod:`.flume`), the
heeled start in calm water (:mod:`.heel`) and the figures (:mod:`.plots`); their functions are
named here too, where :mod:`warpsph.sweeps` takes them from.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field

import numpy as np

from ...io.paths import per_run_paths
from ...parallel import executor_for
from ...runtime.provenance import provenance, read_result, write_result
from ...runtime.result import failed_outputs, failures_by_check
from ...runtime.resumable import run_resumable
from ...runtime.run import run
from ...runtime.sweep import sweep
from ...runtime.sweep import write_table as write_rows
from .batched import run_batched_ships
from .flume import run_flume  # noqa: F401 (named by warpsph.sweeps)
from .heel import heel_check  # noqa: F401 (named by warpsph.sweeps)
from .plots import plot_flume, plot_heel_check, plot_righting_levers, plot_roll, plot_snapshots  # noqa: F401
from .scene import ballast_ship

COLUMNS = ["case", "H", "max_roll_deg", "capsized_at", "final_roll_deg", "max_heave", "max_sway", "fluid_particles",
           "wall_particles", "steps", "wall_seconds", "steps_per_second", "device", "dx", "t_end", "health_failures",
           "health_checks"]


@dataclass
class BallastRun:
    """One run of the study (host data only, so that it crosses process boundaries)."""

    case: int
    H: float
    times: np.ndarray
    """Output times (s)."""
    roll: np.ndarray
    """Roll angle (rad, CCW positive)."""
    heave: np.ndarray
    """Heave of G (m from the start)."""
    sway: np.ndarray
    """Sway of G (m from the start)."""
    capsized_at: float | None
    """First time |roll| > 90 deg (s), or None."""
    stats: dict
    """The run's stats (particles, steps, wall_seconds, device...)."""
    snapshots: dict = field(default_factory=dict)
    """{t: {"fluid": (n, 2), "hull": (m, 2), "pose": (3,)}} at the snapshot times, when asked for."""

    @property
    def row(self) -> dict:
        s = self.stats
        wall = float(s.get("wall_seconds", float("nan")))
        return {"case": self.case, "H": self.H, "max_roll_deg": float(np.degrees(np.nanmax(np.abs(self.roll)))),
                "capsized_at": self.capsized_at, "final_roll_deg": float(np.degrees(self.roll[-1])),
                "max_heave": float(np.nanmax(np.abs(self.heave))), "max_sway": float(np.nanmax(np.abs(self.sway))),
                "fluid_particles": s.get("fluid_particles"), "wall_particles": s.get("wall_particles"),
                "steps": s.get("steps"), "wall_seconds": wall,
                "steps_per_second": (s.get("steps", 0) / wall) if wall > 0 else float("nan"),
                "device": s.get("device"), "dx": s.get("dx"), "t_end": float(self.times[-1]),
                "health_failures": failed_outputs(s), "health_checks": failures_by_check(s)}


class _Snapshots:
    """Frame writer that keeps the fluid and hull particle positions every ``dt`` seconds."""

    def __init__(self, dt: float):
        self.dt = dt
        self.frames: dict[float, dict] = {}

    def open(self, scene, solver):
        g = next(g for g in scene.wall_groups if g.name == "hull")
        self.n_fluid = scene.n_fluid
        self.hull = slice(scene.n_fluid + g.start, scene.n_fluid + g.start + g.count)

    def write(self, frame):
        x = frame.x
        q = frame.body_q
        # np.array copies the pose: on the CPU body_q's NumPy view is the live device memory
        self.frames[round(frame.t, 9)] = {"fluid": x[:self.n_fluid, :2].astype(np.float32),
                                          "hull": x[self.hull, :2].astype(np.float32),
                                          "pose": None if q is None else np.array(q[0], dtype=float)}

    def close(self):
        pass


def run_ballast(case: int, H: float, dx: float | None = None, device: str = "cpu", *, t_end: float = 10.0,
                output_dt: float = 0.02, scene_kwargs: dict | None = None, series_csv: str | None = None,
                snapshot_dt: float | None = None, stats_json: str | None = None, checkpoint: str | None = None,
                checkpoint_dt: float | None = None, **run_kwargs) -> BallastRun:
    """One ballast-ship run; ``snapshot_dt`` keeps particle snapshots, ``stats_json`` writes the row and stats.
    ``checkpoint``: the run's checkpoint folder, saved every ``checkpoint_dt`` s of simulated time (a
    whole multiple of ``output_dt``): a run killed and started again continues from its latest checkpoint
    (:func:`warpsph.runtime.resumable.run_resumable`; its snapshots then start at the resume time)."""

    scene = ballast_ship(case=case, H=H, dx=dx, **(scene_kwargs or {}))
    writers = [_Snapshots(snapshot_dt)] if snapshot_dt else []
    kw = dict(device=device, output_dt=output_dt, csv=series_csv, writers=writers, **run_kwargs)
    if checkpoint:
        res = run_resumable(scene, t_end, checkpoint=checkpoint, checkpoint_dt=checkpoint_dt, **kw)
    else:
        res = run(scene, t_end=t_end, **kw)
    record = _record(case, H, scene, res, writers[0].frames if writers else {})
    if stats_json:
        write_result(stats_json, {"row": record.row, "stats": record.stats}, provenance=res.provenance)
    return record


def _record(case: int, H: float, scene, res, snapshots: dict) -> BallastRun:
    """The host record of a finished run: its series, and its stats with the ship's hydrostatics."""
    stats = {k: v for k, v in res.stats.items() if isinstance(v, (int, float, str, list, dict, type(None)))}
    stats["hydrostatics"] = dataclasses.asdict(scene.params.hydrostatics)
    stats["thickened_walls"] = dict(scene.params.thickened_walls)
    return BallastRun(case=int(case), H=float(H), times=res.times, roll=res.series["roll"], heave=res.series["heave"],
                      sway=res.series["sway"], capsized_at=res.capsized_at, stats=stats, snapshots=snapshots)


def load_ballast(stem: str) -> BallastRun | None:
    """The run finished earlier whose stats are ``<stem>.json`` (complete, with its provenance) and
    series ``<stem>.csv``, as a :class:`BallastRun` without snapshots; None when it is not done."""
    done = read_result(stem + ".json")
    if done is None or not os.path.exists(stem + ".csv"):
        return None
    series = np.genfromtxt(stem + ".csv", delimiter=",", names=True, comments="#")
    row = done["row"]
    return BallastRun(case=int(row["case"]), H=float(row["H"]), times=series["t"], roll=series["roll"],
                      heave=series["heave"], sway=series["sway"], capsized_at=row["capsized_at"], stats=done["stats"])


def run_ballast_batch(pairs, dx: float | None = None, device: str = "cpu", *, series_dir: str | None = None,
                      **kwargs) -> tuple[list[BallastRun], list]:
    """Several (case, H) ships as one batched run (:func:`warpsph.cases.ballast.batched.run_batched_ships`,
    same keywords): (a :class:`BallastRun` per member that finished, the failures of the others).
    ``series_dir``: each member's series and stats as :func:`ballast` writes a solo run's."""
    members, failures = run_batched_ships(pairs, dx, device, series_dir=series_dir, **kwargs)
    runs = []
    for c, h, scene, res, frames in members:
        record = _record(c, h, scene, res, frames)
        if series_dir:
            # a batch's member carries no provenance of its own: its scene's and the device's then
            write_result(os.path.join(series_dir, f"case{c}_H{h:g}.json"),
                         {"row": record.row, "stats": record.stats},
                         provenance=res.provenance or provenance(device=device, scene=scene,
                                                                 extra={"batch": len(pairs)}))
        runs.append(record)
    return runs, failures


def _run_job(kwargs: dict) -> BallastRun:
    # module-level so that process pools can pickle it
    return run_ballast(**kwargs)


@dataclass
class BallastSweep:
    """What :func:`ballast` returns: the runs, in the order they ended."""

    runs: list[BallastRun]
    skipped: list[tuple[int, float]] = field(default_factory=list)
    """(case, H) pairs not run (time budget)."""
    failures: list = field(default_factory=list)
    """:class:`warpsph.parallel.Failure` of each run that failed on a worker after its retries."""

    def table(self) -> list[dict]:
        """One row per run, by H then case."""
        return [r.row for r in sorted(self.runs, key=lambda r: (r.H, r.case))]

    def run_at(self, case: int, H: float) -> BallastRun:
        for r in self.runs:
            if r.case == case and abs(r.H - H) < 1e-9:
                return r
        raise KeyError(f"no run for case {case}, H = {H}")

    def write_table(self, path):
        write_table(path, self.table())

    def plot_roll(self, path, *, title: str = "") -> str:
        """Fig. 10: roll (deg) against time, the cases in each panel, one panel per H."""
        return plot_roll(self.runs, path, title=title)

    def plot_snapshots(self, path, *, runs=((2, 0.625), (3, 0.625)), times=None) -> str:
        """Fig. 11: particles of ``runs`` (case, H) at ``times`` (default: every snapshot, up to 4)."""
        return plot_snapshots([self.run_at(c, h) for c, h in runs], path, times=times)


def ballast(cases=(1, 2, 3), Hs=(0.25, 0.375, 0.5, 0.625), dx: float | None = None, device: str = "cpu", *,
            t_end: float = 10.0, output_dt: float = 0.02, csv: str | None = None, series_dir: str | None = None,
            scene_kwargs: dict | None = None, snapshots: dict | None = None, executor=None, echo=None,
            time_budget: float | None = None, usd: str | None = None, batch: int = 0, resume: bool = False,
            checkpoint: str | None = None, checkpoint_dt: float | None = None, **run_kwargs) -> BallastSweep:
    """The ballast ship for every case in ``cases`` and every H in ``Hs`` (m).

    ``dx`` (m, default the reference 0.01); ``scene_kwargs`` go to
    :func:`warpsph.scenes.ballast_ship` (params, c0...); other keywords go to :func:`warpsph.run`.
    ``csv``: the table, a row written as each run ends. ``series_dir``: each run's series as
    ``case<C>_H<H>.csv`` and its stats as ``case<C>_H<H>.json``. ``snapshots``: {(case, H): dt} runs
    whose particles are kept every dt seconds (fig. 11). ``executor``: runs concurrently (e.g. a
    process pool; on one GPU several small runs share the device), or anything
    :func:`warpsph.parallel.make_executor` takes (workers, ``"local"``, a Dask address): one run
    per device, failed runs retried then listed in ``failures``. ``time_budget`` (s): start no run
    after this much wall time. ``usd``: one USD stage per run, a folder (``case<C>_H<H>.usdc``
    there) or a path pattern with ``{case}`` and ``{H}`` (``"out/ship_{case}_{H:g}.usdc"``), every
    path checked before the first run; ``usd_dt`` and ``usd_options`` go to each run.
    ``batch``: run that many ships at once as one batched scene
    (:func:`run_ballast_batch`: one set of launches per step, for a
    GPU that one ship leaves idle; each member's series, health and capsize time its own; a member
    whose health check fails is listed in ``failures``); 0 or 1: one by one. Not with ``executor``
    or ``usd``. ``resume``: a run whose stats in ``series_dir`` are complete (with their provenance)
    and whose series are there is read back instead of run again (without its snapshots), so that
    the same sweep run again goes on where it stopped. ``checkpoint``: a folder holding one checkpoint
    folder per run, ``case<C>_H<H>``, saved every ``checkpoint_dt`` s of simulated time (a whole multiple of
    ``output_dt``), so that a run cut short (the process killed) continues from its latest checkpoint when
    the sweep is run again (:func:`run_ballast`); the checkpoints stay when the runs end. Not with ``batch``.
    """
    if isinstance(batch, bool) or not isinstance(batch, int) or batch < 0:
        raise ValueError(f"batch={batch!r} must be a number of ships run together (0 or 1: one by one)")
    if batch > 1 and checkpoint:
        raise ValueError(f"batch={batch} with checkpoint={checkpoint!r}: a batched run has no checkpoints; run the "
                         "ships one by one (batch=0) to checkpoint them")
    if checkpoint and not checkpoint_dt:
        raise ValueError(f"checkpoint={checkpoint!r} needs checkpoint_dt: the interval (s) between two checkpoints, "
                         f"a whole multiple of output_dt = {output_dt:g} s")
    if batch > 1 and (executor is not None or usd):
        raise ValueError(f"batch={batch} with {'executor' if executor is not None else 'usd'}: a batch runs its ships "
                         "in this process as one scene (no stage per ship); leave one of them out")
    cases = [int(c) for c in np.atleast_1d(cases)]
    Hs = [float(h) for h in np.atleast_1d(Hs)]
    for c in cases:
        if c not in (1, 2, 3):
            raise ValueError(f"cases={cases}: {c} is not a ballast case (1, 2 or 3)")
    if not Hs or any(not (math.isfinite(h) and h > 0) for h in Hs):
        raise ValueError(f"Hs={Hs} must be one or more positive heights of G above the keel (m)")
    if series_dir:
        os.makedirs(series_dir, exist_ok=True)
    snapshots = {(int(c), float(h)): float(dt) for (c, h), dt in (snapshots or {}).items()}
    pairs_named = [(f"case{c}_H{h:g}", {"case": c, "H": h}) for h in Hs for c in cases]
    stages = dict(zip([(c, h) for h in Hs for c in cases], per_run_paths(usd, pairs_named))) if usd else {}

    def job(c, h):
        stem = os.path.join(series_dir, f"case{c}_H{h:g}") if series_dir else None
        return dict(case=c, H=h, dx=dx, device=device, t_end=t_end, output_dt=output_dt, scene_kwargs=scene_kwargs,
                    series_csv=stem + ".csv" if stem else None, stats_json=stem + ".json" if stem else None,
                    snapshot_dt=next((dt for (cc, hh), dt in snapshots.items() if cc == c and abs(hh - h) < 1e-9),
                                     None), **({"usd": stages[(c, h)]} if stages else {}),
                    **({"checkpoint": os.path.join(checkpoint, f"case{c}_H{h:g}"), "checkpoint_dt": checkpoint_dt}
                       if checkpoint else {}), **run_kwargs)

    # the runs whose outcome the paper states most sharply first, so a cut-short sweep keeps them
    pairs = sorted(((c, h) for h in Hs for c in cases), key=lambda p: (-p[1], p[0]))
    runs = []

    def done(r: BallastRun):
        runs.append(r)
        if echo:
            echo(r.row)

    def finished(task):
        c, h = task["case"], task["H"]
        earlier = load_ballast(os.path.join(series_dir, f"case{c}_H{h:g}"))
        if earlier is not None:
            r = earlier.row
            if (dx is not None and abs(r["dx"] - dx) > 1e-12) or abs(r["t_end"] - t_end) > output_dt:
                raise ValueError(f"series_dir={series_dir!r} holds case {c}, H = {h:g} run at dx = {r['dx']:g} m to "
                                 f"{r['t_end']:g} s, not dx = {dx} m to {t_end:g} s: give another folder, or "
                                 "resume=False to run it again")
        return earlier

    def run_group(tasks):
        return run_ballast_batch([(t["case"], t["H"]) for t in tasks], dx, device, t_end=t_end, output_dt=output_dt,
                                 scene_kwargs=scene_kwargs, series_dir=series_dir, snapshots=snapshots, **run_kwargs)

    with executor_for(executor, device=device) as ex:
        report = sweep(_run_job, [job(c, h) for c, h in pairs], executor=ex,
                       run_group=run_group if batch > 1 else None, batch=batch,
                       finished=finished if resume and series_dir else None, time_budget=time_budget,
                       on_record=done, table=csv, columns=COLUMNS, what="ballast run")
    return BallastSweep(runs=runs, skipped=sorted((t["case"], t["H"]) for t in report.not_run),
                        failures=report.failures)


def write_table(path, rows: list[dict]):
    """The study's table as CSV, written whole to a temporary name and renamed."""
    write_rows(path, rows, COLUMNS)


def format_table(rows: list[dict]) -> str:
    """The table as Markdown: case x H, largest |roll| and capsize time."""
    lines = ["| H (m) | case | largest abs(roll) (deg) | capsized at (s) | particles (fluid + wall) | steps | wall time (s) "
             "| health failures (outputs) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        cap = "-" if r["capsized_at"] is None else f"{r['capsized_at']:.2f}"
        lines.append(f"| {r['H']:g} | {r['case']} | {r['max_roll_deg']:.1f} | {cap} | "
                     f"{r['fluid_particles']} + {r['wall_particles']} | {r['steps']} | {r['wall_seconds']:.1f} "
                     f"| {r.get('health_failures', 0)} |")
    return "\n".join(lines)
