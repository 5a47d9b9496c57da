"""What a run does at every output time: measure, check, keep the row, stream it, checkpoint."""

from __future__ import annotations

from . import checkpoint as checkpoints


class Recorder:
    """Records the series of a run, one row per output time.

    Args:
        measure: the :class:`warpsph.sim.measure.Measurements` of the solver.
        health: its :class:`warpsph.sim.health.Health` checks.
        saver: a :class:`warpsph.runtime.checkpoint.Checkpointer`, or None.
    """

    def __init__(self, measure, health, saver=None):
        self.measure = measure
        self.health = health
        self.saver = saver
        self.solver = measure.solver
        self.rows: list[dict[str, float]] = []
        """The series so far, one dict per output time (SI units)."""
        self.csv = None

    def restore(self, payload: dict, state_a, state_b) -> dict:
        """Continue from a checkpoint: copy its arrays into the run, take its rows; returns the
        run loop's counters it saved."""
        self.rows, loop = checkpoints.restore(payload, self.solver, state_a, state_b, self.health)
        return loop

    def open_csv(self, path: str | None):
        """Stream the series into the CSV file ``path`` (None: none), starting with the rows so far."""
        if not path:
            return
        from ..io.csv import SeriesWriter, scene_notes  # the CSV writer loads only when asked for

        self.csv = SeriesWriter(path, notes=scene_notes(self.solver.model.scene))
        for row in self.rows:
            self.csv.write(row)

    def record(self, state_a, state_b, loop: dict) -> dict[str, float]:
        """Measure and check ``state_a`` (the latest state); raise the health checks' failure
        after the row is kept and written; then checkpoint when due (``loop``: the launcher's counters)."""
        row = self.measure.measure(state_a)
        failure = self.health.check(state_a, row)
        self.rows.append(row)
        if self.csv:
            self.csv.write(row)
        if failure is not None:
            raise failure
        if self.saver is not None:
            self.saver.maybe_save(len(self.rows) - 1, self.solver, state_a, state_b, self.health, self.rows,
                                  loop=loop)
        return row

    def close(self):
        if self.csv:
            self.csv.close()
