"""``warpsph.run``: advance a scene to ``t_end`` and return its time series and final state;
``warpsph.resume``: continue a run from its checkpoint.

A run, step by step (each piece in its own module of this package)::

    options     config.RunOptions: every keyword declared once, checked before anything is built
    build       Model, Solver, two States (sim); Measurements and Health checks; checkpointer
    writers     the CSV series file (recorder) and the frame writers (writers: USD, the user's)
    schedule    output times k * output_dt and each writer's frame times (schedule)
    loop        for each event: advance to it in blocks of steps, CUDA graphs on GPU, reordering
                between blocks (launcher); record at output times (recorder: measure, health
                checks, CSV, checkpoint); write frames at frame times (writers)
    result      series, final particles in the scene's order, stats (result)
"""

from __future__ import annotations

import dataclasses
import inspect
import time

import warp as wp

from ..config import RunOptions, fixed_run_options, make_run_options, run_options_doc
from ..errors import SimulationError
from ..scene import Scene
from ..sim.device import pick_device
from ..sim.health import Health, check_fixed_dt
from ..sim.measure import Measurements
from ..sim.model import Model
from ..sim.solver import Solver, default_threads
from . import checkpoint as checkpoints
from .launcher import Launcher
from .progress import Progress
from .provenance import provenance
from .recorder import Recorder
from .result import Result, assemble
from .schedule import Schedule
from .writers import FrameWriters, usd_writer


def _build(scene: Scene, opts: RunOptions, device):
    """The solver of ``scene`` on ``device`` and its two State buffers, the first at t = 0 with
    its forces evaluated."""
    tuning = dict(opts.tuning or {})
    model = Model(scene, device, cell_factor=tuning.pop("cell_factor", None))
    solver = Solver(model, cfl=opts.cfl, dt_max=opts.dt_max, dt_fixed=float(opts.dt or 0.0),
                    threads=int(opts.threads or default_threads(model.n, device)), **tuning)
    state_a = solver.make_state()
    state_b = solver.make_state()
    solver.initialize(state_a)
    return solver, state_a, state_b


def resolved_options(opts: RunOptions, solver, launcher) -> RunOptions:
    """``opts`` with the defaults that depend on the device as the run resolved them: the block,
    graphs, reordering and the tuning knobs (hash-grid cell factor, tiled passes)."""
    tuning = dict(opts.tuning or {})
    # the model keeps the cell (2 h cell_factor), not the factor
    tuning.update(cell_factor=round(solver.model.cell / (2.0 * solver.model.scene.h), 9), tiled=solver.tiled,
                  lanes=solver.lanes)
    return dataclasses.replace(opts, block=launcher.block, graph=launcher.use_graph,
                               reorder_every=launcher.reorder_every, threads=solver.threads, tuning=tuning)


def run(scene: Scene, t_end: float, *, _restart: dict | None = None, **options) -> Result:
    """Advance ``scene`` from t = 0 to ``t_end`` (s) and return its :class:`Result`.

    Args:
        scene: a scene from :class:`warpsph.SceneBuilder` or :mod:`warpsph.scenes`.
        t_end: end time (s).
        options: the run options, keyword only, each declared once (default, unit, meaning) in
            :class:`warpsph.config.RunOptions` and listed below; an unknown keyword is a TypeError
            naming it, a bad value a ValueError naming it.

    Raises:
        SimulationError: a health check failed with ``health="stop"``; its ``result`` holds the
            series up to the failure.

    Options:
    """
    opts = make_run_options(t_end=t_end, **options)
    if not isinstance(scene, Scene):
        raise TypeError("scene must be a warpsph Scene (from SceneBuilder.build() or warpsph.scenes)")
    if opts.dt is not None:
        check_fixed_dt(scene, opts.dt, cfl=opts.cfl, force=opts.force_dt)
    checkpoint_every = None
    if opts.checkpoint is not None:
        checkpoint_every = checkpoints.checkpoint_interval(opts.checkpoint_dt, opts.output_dt)
    device = pick_device(opts.device)
    usd = usd_writer(opts)

    setup_start = time.perf_counter()
    with wp.ScopedDevice(device):
        solver, state_a, state_b = _build(scene, opts, device)
        measure = Measurements(solver)
        health = Health(solver, mode=opts.health, max_density_error=opts.max_density_error, dt_floor=opts.dt_floor,
                        max_expansion=opts.max_expansion, max_mach=opts.max_mach, remove_lost=opts.remove_lost)
        saver = None
        if opts.checkpoint is not None:
            saver = checkpoints.Checkpointer(opts.checkpoint, checkpoint_every, scene, opts.saved(),
                                             fresh=_restart is None)
        recorder = Recorder(measure, health, saver)
        loop = recorder.restore(_restart, state_a, state_b) if _restart is not None else {}
        # the seconds the steps before the checkpoint took, in the sessions before this one
        earlier_seconds = float(loop.get("wall_seconds", 0.0))
        launcher = Launcher(solver, state_a, state_b, device=device, block=opts.block, graph=opts.graph,
                            reorder_every=opts.reorder_every, last_reorder=int(loop.get("last_reorder", 0)))
        recorder.open_csv(opts.csv)
        frames = FrameWriters(list(opts.writers or []) + ([usd] if usd else []))
        # a writer that cannot open must not leave the CSV, or the writers opened before it, open
        frames.open(scene, solver, on_error=recorder.close)
        setup_seconds = time.perf_counter() - setup_start
        # what made this run, built once: the scene's physics and the options as resolved on this device
        origin = provenance(device=device, scene=scene, options=resolved_options(opts, solver, launcher))

        def result() -> Result:
            return assemble(scene, solver, state_a, recorder.rows, device=device, health=health, dt_fixed=opts.dt,
                            resumed_from=None if _restart is None else float(_restart["meta"]["rows"][-1]["t"]),
                            wall_seconds=earlier_seconds + time.perf_counter() - start, setup_seconds=setup_seconds,
                            provenance=origin)

        def counters() -> dict:
            # what a checkpoint keeps of the loop: the launcher's counters and the stepping seconds so far
            return {**launcher.counters(), "wall_seconds": earlier_seconds + time.perf_counter() - start}

        progress = Progress(opts.progress, opts.t_end)
        start = time.perf_counter()
        try:
            if _restart is None:
                recorder.record(state_a, state_b, counters())
            frames.write(solver, state_a, recorder.rows)
            schedule = Schedule(opts.t_end, opts.output_dt, frames.dts, outputs_done=len(recorder.rows),
                                t_now=recorder.rows[-1]["t"])
            for event in schedule:
                launcher.advance_to(event.t, progress)
                if event.output:
                    recorder.record(state_a, state_b, counters())
                frames.write(solver, state_a, recorder.rows, event.frames)
        except SimulationError as err:
            err.result = result()
            raise
        finally:
            progress.close()
            recorder.close()
            frames.close()
        wp.synchronize_device(device)
        return result()


def _signature() -> inspect.Signature:
    """run()'s signature as help() and IDEs show it: scene, t_end, then every run option with its default."""
    P = inspect.Parameter
    params = [P("scene", P.POSITIONAL_OR_KEYWORD, annotation=Scene),
              P("t_end", P.POSITIONAL_OR_KEYWORD, annotation=float)]
    params += [P(f.name, P.KEYWORD_ONLY, default=f.default, annotation=f.type)
               for f in RunOptions.__dataclass_fields__.values() if f.name != "t_end"]
    return inspect.Signature(params, return_annotation=Result)


run.__signature__ = _signature()
if run.__doc__:  # None under python -OO
    run.__doc__ = inspect.cleandoc(run.__doc__) + "\n" + run_options_doc(indent="    ")


def resume(directory, *, t_end: float | None = None, at: float | None = None, **overrides) -> Result:
    """Continue a run from its checkpoint in ``directory`` (see :func:`run`'s ``checkpoint``).

    The resumed run takes exactly the steps the saved run would have taken, and returns the whole
    result, series from t = 0. ``t_end`` may extend the run; ``at`` picks the latest checkpoint at
    or before that time (default: the latest); ``overrides`` are other :func:`run` options
    (device, progress, csv, usd, checkpoint...), except those that decide the steps (the ``fixed``
    ones of :class:`warpsph.config.RunOptions`).
    """
    payload = checkpoints.load(directory, at=at)
    args = dict(payload["meta"]["run_args"])
    bad = sorted(k for k in overrides if k in fixed_run_options() and overrides[k] != args.get(k))
    if bad:
        raise ValueError(f"resume cannot change {bad}: they decide the time steps; start a new run instead")
    if t_end is not None:
        t_saved = payload["meta"]["rows"][-1]["t"]
        if not t_end > t_saved:
            raise ValueError(f"t_end={t_end} must lie after the checkpoint time {t_saved} s")
        args["t_end"] = t_end
    args.update(overrides)
    t_end = args.pop("t_end")
    return run(payload["scene"], t_end, _restart=payload, **args)
