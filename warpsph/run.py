"""``warpsph.run``: advance a scene to ``t_end`` and return its time series and final state."""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import SimulationError
from .scene import Scene


@dataclass
class Result:
    """What a run returns. Arrays are NumPy, in SI units."""

    times: np.ndarray
    """Output times (s), shape (outputs,)."""
    series: dict[str, np.ndarray]
    """Time series by name, each of shape (outputs,): probes, loads, budgets, component series."""
    particles: dict[str, np.ndarray]
    """Final state: ``x``, ``v`` (n, dim), ``rho``, ``p`` (n,), ``kind`` (0 fluid, 1 wall)."""
    stats: dict[str, Any]
    """particles, fluid_particles, wall_particles, steps, wall_seconds, setup_seconds, device, passes."""
    scene: Scene = field(repr=False, default=None)
    capsized_at: float | None = None
    """First time |roll| > 90 deg of a scene with a hull (s), else None."""

    def to_csv(self, path):
        """Write the series as CSV (one row per output time)."""
        from .io.csv import write_series

        write_series(path, self.series)


def _check_device(device: str):
    import warp as wp

    wp.config.quiet = True
    wp.init()
    names = [str(d) for d in wp.get_devices()]
    if device == "cuda" and any(n.startswith("cuda") for n in names):
        return wp.get_device("cuda:0")
    if device not in names:
        raise ValueError(f"device={device!r} is unknown here; available: {', '.join(names)}")
    return wp.get_device(device)


class _Progress:
    def __init__(self, enabled: bool, t_end: float):
        self.enabled = enabled
        self.t_end = t_end
        self.start = time.perf_counter()
        self.last = 0.0

    def update(self, t: float, steps: int, dt: float, force: bool = False):
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self.last < 0.5:
            return
        self.last = now
        el = now - self.start
        eta = el * (self.t_end - t) / t if t > 0 else float("nan")
        sys.stderr.write(f"\r  t = {t:.4f} / {self.t_end:.4f} s  steps {steps}  dt {dt:.2e} s  "
                         f"elapsed {el:.1f} s  eta {eta:.1f} s ")
        sys.stderr.flush()

    def close(self):
        if self.enabled:
            sys.stderr.write("\n")


def run(
    scene: Scene,
    t_end: float,
    *,
    device: str = "cpu",
    output_dt: float | None = None,
    progress: bool = False,
    csv: str | None = None,
    cfl: float = 0.25,
    dt_max: float = 1.0e-3,
    block: int | None = None,
    graph: bool | None = None,
    writers: list | None = None,
    usd: str | None = None,
    usd_dt: float | None = None,
    usd_options: dict | None = None,
) -> Result:
    """Advance ``scene`` from t = 0 to ``t_end`` (s).

    Args:
        scene: a scene from :class:`warpsph.SceneBuilder` or :mod:`warpsph.scenes`.
        t_end: end time (s).
        device: "cpu", "cuda" or "cuda:N".
        output_dt: interval of the recorded series (s); by default t_end / 100.
        progress: print progress on stderr.
        csv: path of a CSV file the series are streamed into (written as the run goes).
        cfl: acoustic CFL number.
        dt_max: largest time step (s).
        block: steps launched between two looks at the clock (default 2 on the CPU, 32 on CUDA).
        graph: capture blocks of steps as CUDA graphs (default: on CUDA).
        writers: frame writers (objects with ``dt``, ``open(scene, solver)``, ``write(frame)`` and
            ``close()``, such as the USD writer); each gets a :class:`Frame` every ``dt`` seconds.
        usd: path of a USD stage (.usd/.usdc binary, .usda text) the run is streamed into.
        usd_dt: interval of the USD frames (s); by default ``output_dt``.
        usd_options: more arguments of :class:`warpsph.io.usd.UsdWriter` (fluid_every, fluid_subset,
            color_by, color_range, ascii, flush_every).
    """
    if not (isinstance(t_end, (int, float)) and math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end={t_end!r} must be a positive end time in seconds")
    if output_dt is None:
        output_dt = t_end / 100.0
    if not (math.isfinite(output_dt) and output_dt > 0):
        raise ValueError(f"output_dt={output_dt!r} must be a positive interval in seconds")
    if not isinstance(scene, Scene):
        raise TypeError("scene must be a warpsph Scene (from SceneBuilder.build() or warpsph.scenes)")
    wp_device = _check_device(device)
    usd_writer = None
    if usd:
        from .io.usd import UsdWriter

        usd_writer = UsdWriter(usd, output_dt if usd_dt is None else usd_dt, **(usd_options or {}),
                               run_params=dict(t_end=t_end, device=device, output_dt=output_dt, cfl=cfl,
                                               dt_max=dt_max))

    import warp as wp

    from .measure import Measurements
    from .solver import Model, Solver

    setup_start = time.perf_counter()
    with wp.ScopedDevice(wp_device):
        model = Model(scene, wp_device)
        solver = Solver(model, cfl=cfl, dt_max=dt_max)
        state_a = solver.make_state()
        state_b = solver.make_state()
        solver.initialize(state_a)
        measure = Measurements(solver)
        writer = None
        if csv:
            from .io.csv import SeriesWriter

            writer = SeriesWriter(csv)
        rows: list[dict[str, float]] = []
        use_graph = wp_device.is_cuda if graph is None else (graph and wp_device.is_cuda)
        block = block or (32 if wp_device.is_cuda else 2)
        block += block % 2

        def steps(n_pairs: int):
            for _ in range(n_pairs):
                solver.step(state_a, state_b)
                solver.step(state_b, state_a)

        graphs: dict[int, Any] = {}

        def launch(n_pairs: int):
            if not use_graph:
                steps(n_pairs)
                return
            if n_pairs not in graphs:
                with wp.ScopedCapture(device=wp_device) as cap:
                    steps(n_pairs)
                graphs[n_pairs] = cap.graph
            wp.capture_launch(graphs[n_pairs])

        def record():
            row = measure.measure(state_a)
            rows.append(row)
            if writer:
                writer.write(row)
            if row["nonfinite"] > 0:
                raise SimulationError(
                    f"the run went unstable: {int(row['nonfinite'])} fluid particles have non-finite "
                    f"position, velocity or density at t = {row['t']:.6g} s (step {int(row['steps'])}); "
                    "reduce cfl or dt_max, raise c0, or switch on density diffusion (delta) and "
                    "artificial viscosity (alpha)",
                    time=row["t"], step=int(row["steps"]), what="nonfinite",
                    fix="smaller cfl, larger c0, delta > 0, alpha > 0")
            return row

        frame_writers = list(writers or []) + ([usd_writer] if usd_writer else [])
        for w in frame_writers:
            w.open(scene, solver)

        def write_frames(due):
            frame = Frame(solver, state_a, rows[-1] if rows else {})
            for w in due:
                w.write(frame)

        setup_seconds = time.perf_counter() - setup_start
        prog = _Progress(progress, t_end)
        start = time.perf_counter()
        try:
            record()
            write_frames(frame_writers)
            # events: output times k * output_dt and each writer's frame times j * writer.dt
            n_out = int(math.ceil(t_end / output_dt - 1e-9))
            k_out = 1
            k_w = [1] * len(frame_writers)
            while True:
                t_out = min(k_out * output_dt, t_end) if k_out <= n_out else math.inf
                t_w = [min(k * w.dt, t_end) if k * w.dt < t_end + 0.5 * w.dt else math.inf
                       for k, w in zip(k_w, frame_writers)]
                target = min([t_out] + t_w)
                if target == math.inf:
                    break
                wp.launch(_set_target_kernel(), dim=1, inputs=[solver.clock, wp.float64(target)])
                clock = solver.clock.numpy()
                while clock[0] < target:
                    n_steps = (target - clock[0]) / max(clock[2], 1e-30)
                    launch(block // 2 if n_steps >= block else 1)
                    clock = solver.clock.numpy()
                    prog.update(clock[0], int(solver.steps.numpy()[0]), clock[2])
                if t_out == target:
                    record()
                    k_out += 1
                due = [w for w, tw in zip(frame_writers, t_w) if tw == target]
                if due:
                    write_frames(due)
                    for i, tw in enumerate(t_w):
                        if tw == target:
                            k_w[i] += 1
        except SimulationError as err:
            err.result = _result(scene, rows, state_a, solver, wp_device, start, setup_seconds)
            raise
        finally:
            prog.close()
            if writer:
                writer.close()
            for w in frame_writers:
                w.close()
        wp.synchronize_device(wp_device)
        return _result(scene, rows, state_a, solver, wp_device, start, setup_seconds)


class Frame:
    """The state at one frame time, copied to the host on first access (NumPy, SI units)."""

    def __init__(self, solver, state, row: dict):
        self.solver = solver
        self.state = state
        self.series = dict(row)
        """The series row recorded at this time (or the latest one before it)."""
        self.t = float(solver.clock.numpy()[0])
        """Time (s)."""
        self._cache = {}

    def _get(self, key, fn):
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]

    @property
    def x(self):
        """Positions of all particles (n, 3), fluid first."""
        return self._get("x", lambda: self.state.x.numpy())

    @property
    def v(self):
        """Velocities of all particles (n, 3)."""
        return self._get("v", lambda: self.state.v.numpy())

    @property
    def rho(self):
        """Densities of all particles (n,)."""
        return self._get("rho", lambda: self.state.rho.numpy())

    @property
    def p(self):
        """Pressures of all particles at the last force evaluation (n,)."""
        return self._get("p", lambda: self.solver.p.numpy())

    @property
    def body_q(self):
        """Rigid-body poses (bodies, 3) as (x, y, roll), or None."""
        q = self.state.body_q
        return None if q is None else self._get("body_q", lambda: q.numpy())


def _set_target_kernel():
    from .kernels.integrate import set_target

    return set_target


def _result(scene, rows, state, solver, device, start, setup_seconds) -> Result:
    wall_seconds = time.perf_counter() - start
    keys = list(rows[0]) if rows else []
    series = {k: np.array([r.get(k, np.nan) for r in rows]) for k in keys}
    dim = scene.dim
    particles = {
        "x": state.x.numpy()[:, :dim].astype(np.float64),
        "v": state.v.numpy()[:, :dim].astype(np.float64),
        "rho": state.rho.numpy().astype(np.float64),
        "p": solver.p.numpy().astype(np.float64),
        "kind": solver.model.kind.numpy(),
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
                 scene=scene)
    for c in solver.components:
        hook = getattr(c, "finish_result", None)
        if hook:
            hook(res)
    return res
