"""The paper's studies as sweeps: :func:`sloshing` (moment against roll frequency, section 3.1)
and :func:`ballast` (the ship's three cases at four heights of G, section 3.2), with their tables
and figures. They live with their cases (:mod:`warpsph.cases.sloshing`, :mod:`warpsph.cases.ballast`);
this module names them.
"""

from .cases.ballast.flume import run_flume
from .cases.ballast.heel import heel_check
from .cases.ballast.plots import plot_flume, plot_heel_check, plot_righting_levers
from .cases.ballast.study import BallastRun, BallastSweep, ballast, format_table, run_ballast, run_ballast_batch
from .cases.sloshing.plots import plot_moment_fit, plot_sloshing_sweep
from .cases.sloshing.study import (COLUMNS, SloshingRun, SloshingSweep, coverage_order, parse_omegas, read_sloshing_table,
                                   run_sloshing, run_sloshing_batch, sloshing)

__all__ = ["COLUMNS", "BallastRun", "BallastSweep", "SloshingRun", "SloshingSweep", "ballast", "coverage_order",
           "format_table", "heel_check", "parse_omegas", "plot_flume", "plot_heel_check", "plot_moment_fit",
           "plot_righting_levers", "plot_sloshing_sweep", "read_sloshing_table", "run_ballast",
           "run_ballast_batch", "run_flume", "run_sloshing", "run_sloshing_batch", "sloshing"]
