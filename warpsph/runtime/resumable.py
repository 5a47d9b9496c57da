"""Runs that outlive their process: :func:`run_resumable` continues a run from its checkpoint folder
when the folder holds a checkpoint of that same run, else starts the run there, with checkpoints.

A run longer than a session (a campaign job cut short at the session's end and started again by the
same command) runs as ``run_resumable(scene, t_end, checkpoint=folder, checkpoint_dt=...)``: the first
call starts it and saves its whole state every ``checkpoint_dt`` seconds of simulated time
(:mod:`warpsph.runtime.checkpoint`); a call after the process was killed continues from the latest
complete checkpoint, losing at most ``checkpoint_dt`` of simulated time, and returns the whole
result, series from t = 0. On the CPU that result is bitwise the uninterrupted run's
(``tests/sim/test_resumable.py``), its health counts included.

"The same run" is checked before anything is resumed: the checkpoint's scene (``scene.pkl``) must
equal ``scene`` in every field and array (:func:`first_difference`; another dx, liquid, wave or
physics option is another scene), and its run options that decide the time steps (the ``fixed`` ones
of :class:`warpsph.config.RunOptions`: output_dt, cfl, dt_max, the health bounds...) this call's. A
folder holding another run's checkpoints is refused with a ValueError naming the folder, the first
difference and the fix (delete the folder), never resumed. The other options are this call's
(device, progress, csv, health mode, tuning, checkpoint_dt): the run goes on as this call asks.
``t_end`` may lie after the checkpoint's (the run is extended) or before it (the latest checkpoint at
or before ``t_end`` is taken).

When the run finishes its checkpoints stay in the folder (the latest at ``t_end`` when ``t_end`` is a
whole multiple of ``checkpoint_dt``), so that a call again, say after a kill between the run's end and
the caller's result file, returns the result at once; the caller decides when to delete them
(``benchmarks/campaign.py`` does once a job's result file is complete). A new run of another scene
needs another folder, or the old one deleted.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import numbers
import os
import pickle
import shlex
import warnings

import numpy as np

from ..config import fixed_run_options, make_run_options
from ..version import __version__
from . import checkpoint as checkpoints
from .provenance import git_state
from .result import Result
from .run import run

_MISSING = object()


def checkpoint_dt_near(seconds: float, output_dt: float) -> float:
    """The whole multiple of ``output_dt`` (s) nearest ``seconds`` (s), at least ``output_dt``: a valid
    ``checkpoint_dt`` (checkpoints are taken at output times)."""
    if not (output_dt > 0 and math.isfinite(output_dt) and seconds > 0 and math.isfinite(seconds)):
        raise ValueError(f"checkpoint_dt_near({seconds!r}, {output_dt!r}): both must be positive seconds")
    return max(1, round(seconds / output_dt)) * output_dt


def _brief(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def first_difference(saved, given, path: str = "scene") -> str | None:
    """Where ``saved`` and ``given`` first differ, in words (``"scene.dx: 0.01 in the checkpoint, 0.02
    here"``), or None when they are equal: dataclasses field by field, dicts, lists and tuples item by
    item, NumPy arrays by shape, dtype and values (NaN equal to NaN), numbers by value, other objects
    by their attributes or ``==``."""
    if isinstance(saved, np.ndarray) or isinstance(given, np.ndarray):
        a, b = np.asarray(saved), np.asarray(given)
        if a.shape != b.shape:
            return f"{path}: shape {a.shape} in the checkpoint, {b.shape} here"
        if a.dtype != b.dtype:
            return f"{path}: dtype {a.dtype} in the checkpoint, {b.dtype} here"
        try:
            same = np.array_equal(a, b, equal_nan=True)
        except TypeError:  # NaN has no meaning for this dtype
            same = np.array_equal(a, b)
        if same:
            return None
        if a.dtype.kind in "biufc":
            equal = a == b
            if a.dtype.kind in "fc":
                equal |= np.isnan(a) & np.isnan(b)
            return f"{path}: {int(np.count_nonzero(~equal))} of {a.size} values differ"
        return f"{path}: the values differ"
    number = (numbers.Number, np.generic)
    if isinstance(saved, number) and isinstance(given, number):
        if saved == given or (saved != saved and given != given):  # (NaN == NaN here)
            return None
        return f"{path}: {_brief(saved)} in the checkpoint, {_brief(given)} here"
    if type(saved) is not type(given):
        return f"{path}: a {type(saved).__name__} in the checkpoint, a {type(given).__name__} here"
    if dataclasses.is_dataclass(saved) and not isinstance(saved, type):
        for f in dataclasses.fields(saved):
            a, b = getattr(saved, f.name, _MISSING), getattr(given, f.name, _MISSING)
            if a is _MISSING or b is _MISSING:
                return f"{path}.{f.name}: missing {'in the checkpoint' if a is _MISSING else 'here'}"
            diff = first_difference(a, b, f"{path}.{f.name}")
            if diff:
                return diff
        return None
    if isinstance(saved, dict):
        only = sorted(map(str, set(saved) ^ set(given)))
        if only:
            return f"{path}: keys {only} in only one of the checkpoint and here"
        for k in saved:
            diff = first_difference(saved[k], given[k], f"{path}[{k!r}]")
            if diff:
                return diff
        return None
    if isinstance(saved, (list, tuple)):
        if len(saved) != len(given):
            return f"{path}: {len(saved)} items in the checkpoint, {len(given)} here"
        for i, (a, b) in enumerate(zip(saved, given)):
            diff = first_difference(a, b, f"{path}[{i}]")
            if diff:
                return diff
        return None
    if hasattr(saved, "__dict__") and not callable(saved):
        return first_difference(vars(saved), vars(given), path)
    try:
        same = bool(saved == given)
    except Exception:  # noqa: BLE001 (an object without a meaningful ==: not the same)
        same = False
    return None if same else f"{path}: {_brief(saved)} in the checkpoint, {_brief(given)} here"


def other_run(folder, scene, options) -> str | None:
    """Why the checkpoints in ``folder`` are not of the run of ``scene`` with ``options`` (a
    :class:`warpsph.config.RunOptions`), in words, or None when they are (the latest checkpoint's
    scene and its fixed run options are compared)."""
    folder = os.fspath(folder)
    files = checkpoints.checkpoint_files(folder)
    if not files:
        return None
    try:
        with open(os.path.join(folder, "scene.pkl"), "rb") as f:
            saved_scene = pickle.load(f)
    except Exception as err:  # noqa: BLE001 (missing, or written by another version of warpsph)
        return f"its scene.pkl cannot be read ({type(err).__name__}: {err})"
    diff = first_difference(saved_scene, scene)
    if diff:
        return f"another scene: {diff}"
    try:
        meta = checkpoints.read_meta(files[-1])
    except Exception as err:  # noqa: BLE001 (a file of another format)
        return f"its latest checkpoint cannot be read ({type(err).__name__}: {err})"
    saved = meta.get("run_args", {})
    for name in fixed_run_options():
        a, b = saved.get(name, _MISSING), getattr(options, name)
        if a is _MISSING or first_difference(a, b, name):
            shown = "none" if a is _MISSING else _brief(a)
            return f"other run options: {name} = {shown} in the checkpoint, {_brief(b)} here"
    return None


def run_resumable(scene, t_end: float, *, checkpoint, checkpoint_dt: float, **options) -> Result:
    """Run ``scene`` to ``t_end`` (s) with checkpoints in the folder ``checkpoint`` every
    ``checkpoint_dt`` seconds of simulated time (a whole multiple of ``output_dt``), resuming from the
    latest of them when the folder already holds this run's (see the module docstring).

    Args:
        scene: the :class:`warpsph.Scene` to run.
        t_end: end time of the run (s, from t = 0).
        checkpoint: the folder of the run's checkpoints (created; one folder per run).
        checkpoint_dt: simulated seconds between two checkpoints, a whole multiple of ``output_dt``
            (:func:`checkpoint_dt_near` gives one): at most this much simulated time is run again
            after a kill.
        options: the other keywords of :func:`warpsph.run` (output_dt, device, progress, csv,
            health...).

    Returns:
        The run's :class:`warpsph.Result`, series from t = 0, as the uninterrupted run's:
        ``stats["resumed_from"]`` stays None and ``stats["wall_seconds"]`` counts the stepping of the
        earlier sessions up to the checkpoint. ``result.provenance["checkpoint"]`` says how it ran:
        ``folder``, ``checkpoint_dt`` (s), ``resumed_from`` (the checkpoint's time, s, or None for a
        run started afresh), ``earlier_wall_seconds`` (s of stepping before this call, 0 afresh) and
        ``started`` (the commit, warpsph version and date of the call that started the run, from the
        folder's ``started.json``; a resume at another commit warns).

    Raises:
        ValueError: ``checkpoint`` holds checkpoints of another run (another scene or other fixed
            options), or only from after ``t_end``: the message names the folder and the fix.
    """
    if not checkpoint:
        raise ValueError(f"checkpoint={checkpoint!r}: give the folder of the run's checkpoints")
    folder = os.fspath(checkpoint)
    kwargs = dict(options, checkpoint=folder, checkpoint_dt=checkpoint_dt)
    opts = make_run_options(t_end=t_end, **kwargs)  # every option checked before anything is read
    checkpoints.checkpoint_interval(opts.checkpoint_dt, opts.output_dt)
    fix = f"delete it (rm -r {shlex.quote(folder)}) to start this run afresh there, or give another checkpoint folder"
    payload = None
    if checkpoints.checkpoint_files(folder):
        why = other_run(folder, scene, opts)
        if why:
            raise ValueError(f"checkpoint folder {folder!r} holds the checkpoints of another run ({why}): {fix}")
        payload = _latest_on_the_way(folder, t_end, opts.output_dt)
        if payload is None:
            raise ValueError(f"checkpoint folder {folder!r} holds this run's checkpoints only after t_end = {t_end:g} "
                             f"s (a longer run): {fix}")
    if payload is None:
        started = _write_started(folder)
        res = run(scene, t_end, **kwargs)
        resumed_from, earlier = None, 0.0
    else:
        started = _read_started(folder)
        resumed_from = float(payload["meta"]["rows"][-1]["t"])
        earlier = float(payload["meta"].get("loop", {}).get("wall_seconds", 0.0))
        res = run(scene, t_end, _restart=payload, **kwargs)
    res.stats["resumed_from"] = None
    res.provenance = {**(res.provenance or {}),
                      "checkpoint": {"folder": folder, "checkpoint_dt": float(checkpoint_dt),
                                     "resumed_from": resumed_from, "earlier_wall_seconds": earlier,
                                     "started": started}}
    return res


def _latest_on_the_way(folder: str, t_end: float, output_dt: float) -> dict | None:
    """The latest checkpoint in ``folder`` that the run to ``t_end`` passes through: at or before
    ``t_end``, at an output time k output_dt or at ``t_end`` itself (not the clipped last output of a
    run that ended between two output times, which a longer run never records); None if there is none."""
    at = t_end
    while True:
        try:
            payload = checkpoints.load(folder, at=at)
        except ValueError:
            return None
        t = float(payload["meta"]["rows"][-1]["t"])
        k = round(t / output_dt)
        if abs(k * output_dt - t) <= 1e-9 * max(t, output_dt) or abs(t - t_end) <= 1e-12 * t_end:
            return payload
        at = t - 0.5 * output_dt


STARTED = "started.json"
"""The file of a checkpoint folder that records what started its run: the commit (and whether the
tracked files differed from it), the warpsph version, the date."""


def _write_started(folder: str) -> dict:
    commit, dirty = git_state()
    started = {"commit": commit, "dirty": dirty, "warpsph": __version__,
               "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")}
    os.makedirs(folder, exist_ok=True)
    tmp = os.path.join(folder, STARTED + ".tmp")
    with open(tmp, "w") as f:
        json.dump(started, f)
    os.replace(tmp, os.path.join(folder, STARTED))
    return started


def _read_started(folder: str) -> dict | None:
    """What started the run being resumed (None when not recorded); a warning when it was another commit
    of the package: the steps before the checkpoint were that code's."""
    try:
        with open(os.path.join(folder, STARTED)) as f:
            started = json.load(f)
    except (OSError, ValueError):
        return None
    commit, _ = git_state()
    if started.get("commit") != commit:
        warnings.warn(f"resuming the run in {folder!r}, started on {started.get('date')} at commit "
                      f"{started.get('commit')}, at commit {commit}: where the two differ in the numerics, the run "
                      "before the checkpoint and after it are not of the same code (delete the folder to start "
                      "afresh)", RuntimeWarning, stacklevel=3)
    return started


def earlier_wall_seconds(result: Result) -> float:
    """Seconds (wall time) the stepping of ``result``'s run took in the sessions before the one that
    finished it (0 for a run of one session, or one not made by :func:`run_resumable`): what a tool
    adds to its own measured time to report the run's."""
    return float(((result.provenance or {}).get("checkpoint") or {}).get("earlier_wall_seconds") or 0.0)


def add_checkpoint_arguments(parser, *, every: float, output_dt: str, runs: str, note: str = ""):
    """``--checkpoint DIR`` and ``--checkpoint-dt S`` for a tool whose runs may be cut short. ``every``:
    the default interval (s of simulated time), rounded to a whole multiple of the output interval,
    which ``output_dt`` names ("--output-dt, default 0.02 s"); ``runs``: each run's folder
    ("DIR/case<C>_H<H>"); ``note``: a sentence more for the help of ``--checkpoint``."""
    g = parser.add_argument_group("checkpoints (resume a run cut short)")
    g.add_argument("--checkpoint", default=None, metavar="DIR", help=(
        f"save each run's whole state into {runs} every --checkpoint-dt and, when the tool is run again after "
        "being killed, continue the run from its latest checkpoint there (its results as the uninterrupted run's; "
        "a folder holding another run's checkpoints is refused: delete it). The checkpoints stay when the run "
        f"ends: delete DIR once the results are safe.{' ' + note if note else ''}").replace("%", "%%"))
    g.add_argument("--checkpoint-dt", type=float, default=None, metavar="S", help=(
        f"simulated seconds between two checkpoints, a whole multiple of the output interval ({output_dt}); "
        f"default {every:g} s, rounded to such a multiple").replace("%", "%%"))
    return g


def checkpoint_dt_of(args, output_dt: float, every: float) -> float:
    """The ``checkpoint_dt`` of a tool's parsed ``args`` (:func:`add_checkpoint_arguments`): its
    ``--checkpoint-dt`` (checked by the run), else ``every`` rounded to a whole multiple of ``output_dt``."""
    given = getattr(args, "checkpoint_dt", None)
    return float(given) if given is not None else checkpoint_dt_near(every, output_dt)
