"""``warpsph`` command line: the command tree, built from the cases' commands.

Every command prints a JSON summary on stdout and progress on stderr; ``--csv`` writes the time
series. Angles on the command line are in degrees only where a flag says so.
"""

from __future__ import annotations

import contextlib
import os
import sys
import traceback

# each case's cli module registers its commands (in this order in --help)
from .cases.hydrostatic import cli as _hydrostatic  # noqa: F401
from .cases.dam_break import cli as _dam_break  # noqa: F401
from .cases.sloshing import cli as _sloshing  # noqa: F401
from .cases.ballast import cli as _ballast  # noqa: F401
from .cases.waves import cli as _waves  # noqa: F401
from .cases.impact import cli as _impact  # noqa: F401
from .cases.tuned_tank import cli as _tuned_tank  # noqa: F401
from .cases.commands import COMMANDS, set_output_stream, summary
from .errors import SimulationError
from .version import __version__


EXIT_BAD_INPUT = 2
"""Exit status of a command refused for bad input (the message names the option and the fix)."""
EXIT_INTERNAL = 1
"""Exit status of an unexpected failure (a bug): one line, the traceback with --debug."""
EXIT_UNSTABLE = 3
"""Exit status of a run stopped by a health check (its report on stderr, the outputs so far kept)."""


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    argv = [a for a in argv if a != "--debug"]
    if not argv or argv[0] in ("-h", "--help"):
        print("usage: warpsph COMMAND [options] [--debug]   (warpsph COMMAND --help for the options)\n")
        print("weakly-compressible SPH of free-surface water and floating bodies, on Warp\n\ncommands:")
        for name, (_, help) in COMMANDS.items():
            print(f"  {name:20s} {help}")
        print("\nEvery command prints one JSON document on stdout (NaN as null); progress and messages go to stderr,\n"
              "--quiet silences the progress. Exit status: 0 done, 2 bad input (refused before the run, the message\n"
              "says the fix), 3 a run stopped by a health check (its partial summary on stdout), 1 an internal\n"
              "error. --debug shows the traceback of an error. docs/newcomer.md: each command at a coarse setting.")
        return 0
    if argv[0] in ("--version", "-V"):
        print(__version__)
        return 0
    name = argv[0]
    if name not in COMMANDS:
        print(f"warpsph: error: unknown command {name!r}; see warpsph --help", file=sys.stderr)
        return EXIT_BAD_INPUT
    if "-h" in argv[1:] or "--help" in argv[1:]:
        # the command's help is what the user asked for: on stdout, not redirected
        try:
            COMMANDS[name][0](argv[1:])
        except SystemExit as done:
            return done.code or 0
        return 0
    with _json_on_stdout():
        try:
            COMMANDS[name][0](argv[1:])
        except SimulationError as err:
            if debug:
                traceback.print_exc()
            print(f"warpsph {name}: stopped: {err}", file=sys.stderr)
            if err.result is not None:
                summary(err.result, {"stopped": True, "stopped_at": err.time, "what": err.what, "where": err.where,
                                     "fix": err.fix})
            return EXIT_UNSTABLE
        except (ValueError, TypeError, OSError) as err:
            if debug:
                traceback.print_exc()
            print(f"warpsph {name}: error: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except Exception as err:  # a bug, not the user's input: one line, the traceback with --debug
            if debug:
                raise
            print(f"warpsph {name}: internal error: {type(err).__name__}: {err} (run again with --debug for the "
                  "traceback, and report it)", file=sys.stderr)
            return EXIT_INTERNAL
    return 0


@contextlib.contextmanager
def _json_on_stdout():
    """While a command runs, everything printed goes to stderr but its JSON result, so that
    stdout is one JSON document (Warp prints its messages with print() and from C)."""
    out = sys.stdout
    saved_fd = None
    try:
        fd = out.fileno()
    except (AttributeError, OSError, ValueError):
        fd = None  # a captured stream (tests): Python-level redirection is enough
    if fd is not None:
        out.flush()
        saved_fd = os.dup(fd)
        out = os.fdopen(saved_fd, "w", closefd=False)
        os.dup2(sys.stderr.fileno(), fd)
    set_output_stream(out)
    previous = sys.stdout
    sys.stdout = sys.stderr
    try:
        yield
    finally:
        sys.stdout = previous
        set_output_stream(None)
        if saved_fd is not None:
            out.flush()
            os.dup2(saved_fd, fd)
            os.close(saved_fd)


if __name__ == "__main__":
    sys.exit(main())
