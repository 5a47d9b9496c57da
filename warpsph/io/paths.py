"""Output paths checked before a run starts: a missing folder is created, an unwritable place is
refused with one line naming the option, so that no run ends in a traceback after minutes."""

from __future__ import annotations

import os


def prepare_file(path, *, what: str = "output") -> str:
    """Make sure a file can be written at ``path``: create its missing folders; ValueError naming
    ``what`` (the option, e.g. "--csv") when the place cannot be written. Returns the path."""
    path = os.fspath(path)
    if not path:
        raise ValueError(f"{what}: the path is empty")
    if os.path.isdir(path):
        raise ValueError(f"{what}={path!r} is a folder: give a file name")
    folder = os.path.dirname(os.path.abspath(path))
    _make_folder(folder, what, path)
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise ValueError(f"{what}={path!r} exists and cannot be overwritten: choose another path or fix its permissions")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{what}={path!r}: the folder {folder!r} is not writable: choose another path")
    return path


def prepare_folder(path, *, what: str = "output folder") -> str:
    """Make sure files can be written into the folder ``path`` (created if missing)."""
    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise ValueError(f"{what}={path!r} is a file: give a folder")
    _make_folder(os.path.abspath(path), what, path)
    if not os.access(path, os.W_OK):
        raise ValueError(f"{what}={path!r} is not writable: choose another folder")
    return path


def _make_folder(folder: str, what: str, path: str):
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as err:
        raise ValueError(f"{what}={path!r}: cannot create the folder {folder!r} ({err.strerror}): "
                         "choose another path") from None


def per_run_paths(pattern, runs: list[tuple[str, dict]], *, what: str = "--usd", suffix: str = ".usdc",
                  thing: str = "USD stage") -> list[str]:
    """One output path per run of a sweep from ``pattern``, checked before the first run.

    ``runs``: (stem, fields) of each run, e.g. ("omega_4", {"omega": 4.0}). ``pattern`` is either a
    folder (one that exists, or a path ending in a separator), into which each run writes
    ``<stem><suffix>``, or a file path whose ``{field}`` placeholders (``str.format``: ``{omega}``,
    ``{omega:g}``) each run fills in. ValueError naming ``what`` when a placeholder is unknown, when
    two runs would write the same file (the later would overwrite the earlier: ``thing`` says what
    a file holds) or when a place cannot be written; missing folders are created."""
    pattern = os.fspath(pattern)
    if not pattern:
        raise ValueError(f"{what}: the path is empty")
    if pattern.endswith((os.sep, "/")) or os.path.isdir(pattern):
        paths = [os.path.join(pattern, stem + suffix) for stem, _ in runs]
    else:
        try:
            paths = [pattern.format(**fields) for _, fields in runs]
        except (KeyError, IndexError, ValueError) as err:
            names = ", ".join("{" + k + "}" for k in (runs[0][1] if runs else {}))
            raise ValueError(f"{what}={pattern!r}: cannot fill in the run's fields ({err!r}); the fields are "
                             f"{names}") from None
    if len(set(paths)) < len(paths):
        names = ", ".join("{" + k + "}" for k in (runs[0][1] if runs else {}))
        raise ValueError(f"{what}={pattern!r} names one file for {len(paths)} runs: a sweep writes no {thing} "
                         f"shared by its runs (each would overwrite the one before); put the run's fields ({names}) "
                         f"in the path or give a folder ending in '/' (a file per run)")
    for path in paths:
        prepare_file(path, what=what)
    return paths
