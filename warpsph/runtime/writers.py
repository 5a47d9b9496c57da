"""What a run writes as it goes: frames for the frame writers (USD and the user's own).

A frame writer is any object with ``dt`` (its frame interval, s), ``open(scene, solver)``,
``write(frame)`` and ``close()``; it gets a :class:`Frame` at t = 0 (or at the resume time) and
every ``dt`` seconds. The CSV series file is written by :mod:`.recorder`.
"""

from __future__ import annotations

import numpy as np

from ..config import RunOptions
from .result import scene_order


class Frame:
    """The state at one frame time, in the scene's particle order, copied to the host on first
    access (NumPy, SI units).

    Row k of every array is particle k of the scene (fluid first, then walls) even when the solver
    has sorted its fluid by grid cell (``reorder_every``), so that a writer may address particles
    by scene index (a USD stage's ids, a fluid subset) at every frame.
    """

    def __init__(self, solver, state, row: dict):
        self.solver = solver
        self.state = state
        """The solver's State (device arrays, in the solver's memory order)."""
        self.series = dict(row)
        """The series row recorded at this time (or the latest one before it)."""
        self.t = float(solver.clock.numpy()[0])
        """Time (s)."""
        self._cache = {}

    def _get(self, key, arr):
        if key not in self._cache:
            if "order" not in self._cache:
                self._cache["order"] = scene_order(self.solver)
            self._cache[key] = arr.numpy()[self._cache["order"]]
        return self._cache[key]

    @property
    def x(self):
        """Positions of all particles (n, 3), float32, m."""
        return self._get("x", self.state.x)

    @property
    def v(self):
        """Velocities of all particles (n, 3), float32, m/s."""
        return self._get("v", self.state.v)

    @property
    def rho(self):
        """Densities of all particles (n,), float32, kg/m^3."""
        return self._get("rho", self.state.rho)

    @property
    def p(self):
        """Pressures of all particles at the last force evaluation (n,), float32, Pa."""
        return self._get("p", self.solver.p)

    @property
    def ids(self):
        """Scene index of every row (n,), int32: 0 .. n - 1, the rows being in the scene's order."""
        return np.arange(self.solver.model.n, dtype=np.int32)

    @property
    def body_q(self):
        """Rigid-body poses (bodies, 3) as (x, y, roll) in m and rad, float64, or None."""
        q = self.state.body_q
        if q is None:
            return None
        if "body_q" not in self._cache:
            self._cache["body_q"] = q.numpy()
        return self._cache["body_q"]


def usd_writer(opts: RunOptions):
    """The USD frame writer a run's options ask for (``usd``), or None; made before anything is
    built, so that a bad path or USD option fails at once."""
    if not opts.usd:
        return None
    from ..io.usd import UsdWriter  # pxr loads only for runs that write USD

    # the stage records the options that describe the run (those a checkpoint saves) and where it ran
    run_params = opts.saved()
    return UsdWriter(opts.usd, opts.output_dt if opts.usd_dt is None else opts.usd_dt, **(opts.usd_options or {}),
                     run_params=run_params)


class FrameWriters:
    """The frame writers of a run, opened and closed together."""

    def __init__(self, writers: list):
        self.writers = list(writers)

    @property
    def dts(self) -> list[float]:
        """Frame interval of each writer (s)."""
        return [w.dt for w in self.writers]

    def open(self, scene, solver, *, on_error=None):
        """Open every writer; if one cannot open, close those opened before it, call ``on_error``
        (the run closes its CSV file there) and raise."""
        opened = []
        try:
            for w in self.writers:
                w.open(scene, solver)
                opened.append(w)
        except BaseException:
            if on_error is not None:
                on_error()
            for w in opened:
                w.close()
            raise

    def write(self, solver, state, rows: list[dict], due: list[int] | None = None):
        """Give the writers ``due`` (indices; None: all) the frame of ``state`` with the latest row."""
        writers = self.writers if due is None else [self.writers[i] for i in due]
        if not writers:
            return
        frame = Frame(solver, state, rows[-1] if rows else {})
        for w in writers:
            w.write(frame)

    def close(self):
        for w in self.writers:
            w.close()
