"""Checkpoint and restart: save the whole state of a run at output times and continue it exactly.

``ws.run(scene, t_end, checkpoint="dir", checkpoint_dt=...)`` writes into ``dir``:

- ``scene.pkl``: the :class:`warpsph.Scene` (NumPy data, pickled once);
- ``checkpoint_KKKKKK.npz``: at the output time of index K, every device array a step reads: both
  State buffers (x, v, rho, a, drho, body_q, body_qd), the solver's clock (t, dt, next dt, target,
  smallest dt), step count, evaluation arrays (v_eval, rho_eval, p, wall state, maxima), the
  arrays each component lists in :meth:`warpsph.solver.Component.checkpoint_arrays`, the health
  checks' removed-particle flags, plus the series rows so far, the run loop's counters and the run's
  options (as JSON: the ``saved`` ones of :class:`warpsph.config.RunOptions`), the health checks'
  counts so far (:meth:`warpsph.sim.health.Health.host_state`) and the seconds spent stepping.

Checkpoints are taken only at output times (``checkpoint_dt`` must be a whole multiple of
``output_dt``), because an extra event time would shorten the step that lands on it and change the
trajectory. Each file is written under a temporary name and renamed, so a crash while saving
leaves the previous checkpoint intact (and the temporary file is no checkpoint:
:func:`checkpoint_files`); the ``keep`` latest are kept.

``ws.resume("dir")`` rebuilds the run from the latest checkpoint and continues: on the CPU the
result is bitwise identical to the uninterrupted run (``tests/sim/test_checkpoint.py``). Frame writers
(USD) given to the resumed run start a new file at the resume time. Checkpoints are pickles and
NumPy files: load only directories you wrote yourself.

A resume continues where and how the run ran: with its ``device`` (as asked: "cpu", "cuda:1",
"auto") and its ``tuning`` knobs (hash-grid cell, tiled passes), both saved, since the knobs change
the summation order and so the rounding. Either may be changed (``ws.resume(dir, device="cuda")``):
a run moved to another device continues from the same state, but no longer bitwise like the
uninterrupted run, and that device's own defaults (blocks, graphs, reordering) apply. A checkpoint
whose device this machine lacks (a GPU run resumed on a laptop) resumes on ``"auto"``, with a
warning naming both.
"""

from __future__ import annotations

import glob
import json
import math
import os
import pickle
import re
import warnings

import numpy as np
import warp as wp

from ..config import fixed_run_options
from ..sim.device import pick_device

STATE_ARRAYS = ("x", "x_lo", "v", "rho", "a", "drho", "body_q", "body_qd")
OPTIONAL = ("state_a.x_lo", "state_b.x_lo")
"""Arrays a checkpoint written before they existed lacks: they restore as zeros (the positions' remainder
came with 2026-12-25's compensated drift; before it the remainder was dropped every step, i.e. zero)."""
SOLVER_ARRAYS = ("clock", "steps", "v_eval", "rho_eval", "p", "wall_viscous_v", "wall_force", "maxima",
                 "fluid_ids")
FIXED_ARGS = fixed_run_options()
"""The run options a resume may not change: they decide the steps taken (declared in RunOptions)."""
_NAME = re.compile(r"checkpoint_\d{6}\.npz")


def checkpoint_files(directory) -> list[str]:
    """The complete checkpoint files in ``directory``, oldest first (none: []). A file a killed
    save left under its temporary name is not one."""
    directory = str(directory)
    return sorted(p for p in glob.glob(os.path.join(directory, "checkpoint_*.npz"))
                  if _NAME.fullmatch(os.path.basename(p)))


def checkpoint_interval(checkpoint_dt, output_dt) -> int:
    """Number of output intervals between two checkpoints; ValueError unless a whole multiple."""
    if checkpoint_dt is None:
        raise ValueError("checkpoint_dt is needed with checkpoint=...: the interval (s) between two "
                         "checkpoints, a whole multiple of output_dt")
    if not (isinstance(checkpoint_dt, (int, float)) and math.isfinite(checkpoint_dt) and checkpoint_dt > 0):
        raise ValueError(f"checkpoint_dt={checkpoint_dt!r} must be a positive interval in seconds")
    k = round(checkpoint_dt / output_dt)
    if k < 1 or abs(k * output_dt - checkpoint_dt) > 1e-9 * checkpoint_dt:
        raise ValueError(f"checkpoint_dt={checkpoint_dt} must be a whole multiple of output_dt={output_dt}: "
                         "checkpoints are taken at output times so that they do not change the time steps; "
                         f"use checkpoint_dt={max(k, 1) * output_dt:.6g}")
    return int(k)


def _device_arrays(solver, state_a, state_b, health) -> dict[str, wp.array]:
    out = {}
    for tag, st in (("a", state_a), ("b", state_b)):
        for name in STATE_ARRAYS:
            arr = getattr(st, name, None)
            if arr is not None:
                out[f"state_{tag}.{name}"] = arr
    for name in SOLVER_ARRAYS:
        if getattr(solver, name, None) is not None:
            out[f"solver.{name}"] = getattr(solver, name)
    # the fluid's masses follow the particles when the solver reorders them by grid cell
    out["model.mass"] = solver.model.mass
    for i, c in enumerate(solver.components):
        for name, arr in c.checkpoint_arrays().items():
            out[f"component{i}.{name}"] = arr
    out.update(health.checkpoint_arrays())
    return out


class Checkpointer:
    """Saves a run every ``every`` output intervals into ``directory`` (the ``keep`` latest stay)."""

    def __init__(self, directory, every: int, scene, run_args: dict, *, keep: int = 2, fresh: bool = True):
        self.directory = str(directory)
        self.every = int(every)
        self.keep = int(keep)
        self.run_args = dict(run_args)
        os.makedirs(self.directory, exist_ok=True)
        if fresh:
            # a new run: the checkpoints of an earlier run in this directory are not its own
            for old in glob.glob(os.path.join(self.directory, "checkpoint_*.npz")):
                os.remove(old)
        tmp = os.path.join(self.directory, "scene.pkl.tmp")
        with open(tmp, "wb") as f:
            pickle.dump(scene, f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, os.path.join(self.directory, "scene.pkl"))

    def maybe_save(self, k: int, solver, state_a, state_b, health, rows, loop: dict | None = None):
        """Save at output index ``k`` when it is a checkpoint time; ``loop``: the run loop's own
        counters (JSON numbers)."""
        if k == 0 or k % self.every:
            return
        arrays = {name: arr.numpy() for name, arr in _device_arrays(solver, state_a, state_b, health).items()}
        meta = {"rows": rows, "run_args": self.run_args, "output_index": k, "loop": dict(loop or {}),
                "health": health.host_state()}
        arrays["meta.json"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
        path = os.path.join(self.directory, f"checkpoint_{k:06d}.npz")
        tmp = path + ".tmp.npz"
        np.savez(tmp, **arrays)
        os.replace(tmp, path)
        saved = checkpoint_files(self.directory)
        for old in saved[:-self.keep]:
            os.remove(old)


def read_meta(path) -> dict:
    """The JSON part of the checkpoint file ``path``: its series rows so far, the run's saved options
    (``run_args``), the output index, the run loop's counters and the health checks' counts."""
    with np.load(path) as data:
        return json.loads(bytes(data["meta.json"]).decode())


def load(directory, *, at: float | None = None) -> dict:
    """The latest checkpoint in ``directory`` (at or before time ``at``, when given), with its scene."""
    directory = str(directory)
    files = checkpoint_files(directory)
    if not files:
        raise ValueError(f"no checkpoint in {directory!r}: run with checkpoint={directory!r} and checkpoint_dt first")
    chosen = None
    for path in reversed(files):
        with np.load(path) as data:
            meta = json.loads(bytes(data["meta.json"]).decode())
            t = meta["rows"][-1]["t"]
            if at is None or t <= at * (1 + 1e-12):
                chosen = {k: data[k] for k in data.files if k != "meta.json"}
                chosen["meta"] = meta
                break
    if chosen is None:
        raise ValueError(f"at={at}: no checkpoint in {directory!r} at or before that time")
    with open(os.path.join(directory, "scene.pkl"), "rb") as f:
        chosen["scene"] = pickle.load(f)
    args = chosen["meta"]["run_args"]
    if not _available(args.get("device", "cpu")):
        # the run's device is not on this machine: continue on the best one here, and say so once built
        chosen["meta"]["device_missing"] = args["device"]
        args["device"] = "auto"
    return chosen


def _available(device: str) -> bool:
    """Whether ``device`` (as a run names it) exists on this machine."""
    try:
        pick_device(device)
    except ValueError:
        return False
    return True


def restore(payload: dict, solver, state_a, state_b, health) -> tuple[list[dict], dict]:
    """Copy a checkpoint's arrays back into a freshly built run; returns the series rows so far
    and the run loop's counters."""
    targets = _device_arrays(solver, state_a, state_b, health)
    missing = [k for k in targets if k not in payload and k not in OPTIONAL]
    if missing:
        raise ValueError(f"the checkpoint lacks {missing}: it was written by a different scene or version")
    for name, arr in targets.items():
        if name not in payload:  # one of OPTIONAL
            arr.zero_()
            continue
        src = payload[name]
        if src.shape[0] != arr.shape[0]:
            raise ValueError(f"checkpoint array {name} has {src.shape[0]} entries, the run {arr.shape[0]}")
        arr.assign(src)
    health.restore_host_state(payload["meta"].get("health"))
    missing_device = payload["meta"].get("device_missing")
    if missing_device:
        warnings.warn(f"the checkpoint's run ran on device={missing_device!r}, which this machine lacks: it resumes "
                      f"on {solver.model.device} (pass device=... to choose); the result is no longer bitwise "
                      "that of the uninterrupted run", stacklevel=2)
    return [dict(r) for r in payload["meta"]["rows"]], dict(payload["meta"].get("loop", {}))
