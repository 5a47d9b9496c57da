"""A campaign of validation runs on the CPU: a plan of jobs run as subprocesses, a few at a time,
each job one run of a benchmark tool that writes its own result file, resumable.

    setsid nohup python3 benchmarks/campaign.py --plan issue25 --jobs 2 > /tmp/campaign.log 2>&1 &
    python3 benchmarks/campaign.py --plan issue25 --list        # the jobs, their estimates, done or not

A job is done when its result file is complete (:func:`warpsph.runtime.provenance.read_result`:
it parses and carries its provenance block); the tools write that file last and whole, so a job
cut short by the end of a session is simply run again by the next call of the same command, and
the tools themselves skip what is already there. Jobs start in the plan's order, at most ``--jobs``
at a time. Each job's stdout and stderr go to ``<its study folder>/logs/<job>.log`` (the tools'
progress lines, which rewrite themselves twice a second, kept once every ``--progress-every``
seconds); each finished job appends a line to ``<root>/campaign_status.jsonl`` (job, return code,
start, end, seconds, whether its result file is complete). Each running job holds a lock
(``<study>/logs/<job>.lock``), so that drivers started side by side (another ``--only``, say)
never run one job twice, and ``--jobs`` counts the jobs that every driver of the root runs. Results go to ``<root>/<study>/`` (``--root``, default docs/results/convergence_cpu).

A job estimated at :data:`CHECKPOINT_FROM_MIN` minutes or more, of a tool that takes ``--checkpoint``
(:data:`CHECKPOINTED`: SPHERIC 9, the boxes in waves, the ship's ``ballast-sweep``), runs with
``--checkpoint .campaign_checkpoints/<job>`` (:data:`CHECKPOINT_ROOT`, at the repository's root, ignored
by git): its run saves its whole state every simulated second or so, and a job cut short by the end of a
session continues from its latest checkpoint when the next session runs it again, instead of from t = 0
(:func:`warpsph.runtime.resumable.run_resumable`: the result as the uninterrupted run's). The job's
checkpoint folder is deleted once its result file is complete.
"""

from __future__ import annotations

import argparse
import datetime
import fcntl
import json
import os
import shutil
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from warpsph.runtime.provenance import read_result

REPO = Path(__file__).resolve().parents[1]
PY = "python3"
CHECKPOINT_ROOT = ".campaign_checkpoints"
"""Folder of the jobs' checkpoints, relative to the repository's root (in .gitignore): one per job."""
CHECKPOINT_FROM_MIN = 30.0
"""Jobs estimated at this many minutes or more run with checkpoints (when their tool takes them)."""
CHECKPOINTED = ("benchmarks/spheric9.py", "benchmarks/boxes_in_waves.py", "ballast-sweep")
"""The tools (a script, or a warpsph command) that take ``--checkpoint DIR``."""


@dataclass
class Job:
    """One run: ``args`` (the command, from the repository's root), the ``result`` file it writes
    (relative to the campaign's root), its study (the folder of its results and log), and the
    estimated minutes on one unloaded core (issue 25's table), for the listing."""

    name: str
    study: str
    args: list[str]
    result: str
    estimate_min: float
    note: str = ""
    env: dict = field(default_factory=dict)


def _g(x: float) -> str:
    return f"{x:g}"


TANK_CANDIDATES = {
    "wendland_h2_a0": ["--kernel", "wendland_c2", "--h-factor", "2", "--alpha", "0"],
    "wendland_h2_a0.01": ["--kernel", "wendland_c2", "--h-factor", "2", "--alpha", "0.01"],
    "wendland_h1.5_a0": ["--kernel", "wendland_c2", "--h-factor", "1.5", "--alpha", "0"],
}
"""Issue 25 item 7's schemes for the tanks (tag: the physics flags), beside the tanks' default."""


def issue25(root: str) -> list[Job]:
    """Issue 25 on the CPU, cheap first so that each study has three resolutions early (the brief's
    order): SPHERIC 10, SPHERIC 9 water, the Ren box, the Hadzic box, SPHERIC 9 oil and glycerin,
    the sloshing sweep at dx 0.002 (omega 1..5 first), the deep-flume ship study."""
    jobs = []
    d = f"{root}/spheric10"
    for dx, est in ((0.008, 3), (0.005, 9), (0.0035, 21)):
        jobs.append(Job(f"spheric10_dx{_g(dx)}", "spheric10",
                        [PY, "benchmarks/spheric10.py", "--device", "cpu", "--dx", _g(dx), "--health", "count",
                         "--progress", "--out", d],
                        f"spheric10/spheric10_dx{_g(dx)}.json", est))

    def spheric9(liquid, dxs):
        # the 2D section alone: the runs made before the side walls became the default (2026-12-25)
        d9 = f"{root}/spheric9"
        for dx, est in dxs:
            jobs.append(Job(f"spheric9_{liquid}_dx{_g(dx)}", "spheric9",
                            [PY, "benchmarks/spheric9.py", "--device", "cpu", "--liquid", liquid, "--dx", _g(dx),
                             "--t-end", "31.5", "--health", "count", "--progress", "--no-side-walls", "--out", d9],
                            f"spheric9/spheric9_{liquid}_dx{_g(dx)}.json", est))

    spheric9("water", ((0.01, 8), (0.007, 17)))
    # the default run's first failure at dx 0.01 (2026-12-22) was a splash of the run-up crossing the tank's
    # wall at 2.1 m/s; the same run with the walls' contact floor, to see what the floor does to the roll
    jobs.append(Job("spheric9_water_dx0.01_wc0.01", "spheric9",
                    [PY, "benchmarks/spheric9.py", "--device", "cpu", "--liquid", "water", "--dx", "0.01", "--t-end",
                     "31.5", "--health", "count", "--fluid-wall-repulsion", "0.01", "--tag", "_wc0.01", "--progress",
                     "--no-side-walls",
                     "--out", f"{root}/spheric9"], "spheric9/spheric9_water_dx0.01_wc0.01.json", 8))
    # item 7, one scheme or two: the tanks with the wave scenes' scheme and two middle candidates beside their
    # default (cubic spline, h = 1.3 dx, alpha = 0.01), SPHERIC 10 at dx 0.008 and SPHERIC 9 water at dx 0.01
    # each. "wendland_h2_a0": the wave scheme; "_a0.01": its kernel with the tanks' artificial viscosity (alpha
    # 0.01 drains only 2 nu k^2 = 0.006 1/s from the anti-roll tank's long first mode at dx 0.004); "h1.5_a0":
    # a support whose kernel gradient peaks nearer (1 dx against 1.33 dx), without artificial viscosity
    for tag, flags in TANK_CANDIDATES.items():
        jobs.append(Job(f"spheric10_dx0.008_{tag}", "spheric10",
                        [PY, "benchmarks/spheric10.py", "--device", "cpu", "--dx", "0.008", "--health", "count",
                         "--progress", "--out", f"{root}/spheric10"] + flags + ["--tag", f"_{tag}"],
                        f"spheric10/spheric10_dx0.008_{tag}.json", 8))
        jobs.append(Job(f"spheric9_water_dx0.01_{tag}", "spheric9",
                        [PY, "benchmarks/spheric9.py", "--device", "cpu", "--liquid", "water", "--dx", "0.01",
                         "--t-end", "31.5", "--health", "count", "--progress", "--no-side-walls", "--out",
                         f"{root}/spheric9"] + flags + ["--tag", f"_{tag}"],
                        f"spheric9/spheric9_water_dx0.01_{tag}.json", 20))
    # item 8, the later plateaus 43-123 % high and the later impacts early: is it the front and back walls, 0.062 m
    # apart, that the 2D section leaves out (they damp the sloshing)? The same runs with their drag (--side-walls)
    for dx, est in ((0.008, 8), (0.005, 30)):
        jobs.append(Job(f"spheric10_dx{_g(dx)}_side_walls", "spheric10",
                        [PY, "benchmarks/spheric10.py", "--device", "cpu", "--dx", _g(dx), "--health", "count",
                         "--progress", "--side-walls", "--tag", "_side_walls", "--out", f"{root}/spheric10"],
                        f"spheric10/spheric10_dx{_g(dx)}_side_walls.json", est))
    # ... and how far a run moves under round-off alone (the fluid sorted by cell every 128 steps: the sums in
    # another order), with and without the walls, so that the walls' change can be told from a run's own spread
    for tag, flags in (("reorder128", []), ("side_walls_reorder128", ["--side-walls"])):
        jobs.append(Job(f"spheric10_dx0.008_{tag}", "spheric10",
                        [PY, "benchmarks/spheric10.py", "--device", "cpu", "--dx", "0.008", "--health", "count",
                         "--progress", "--reorder-every", "128", *flags, "--tag", f"_{tag}", "--out",
                         f"{root}/spheric10"], f"spheric10/spheric10_dx0.008_{tag}.json", 8))
    # item 8, the first peak: is it held down by the artificial compressibility? c0 twice the scene's 33.4 m/s
    jobs.append(Job("spheric10_dx0.008_c0_66.8", "spheric10",
                    [PY, "benchmarks/spheric10.py", "--device", "cpu", "--dx", "0.008", "--health", "count",
                     "--progress", "--out", f"{root}/spheric10", "--c0", "66.8", "--tag", "_c0_66.8"],
                    "spheric10/spheric10_dx0.008_c0_66.8.json", 6))
    # the Ren box at dx 0.007 (2026-12-25, session 4): its heave's three finest (1.246, 1.162, 1.124) extrapolate to
    # 1.09 times the measured (Richardson, order 2.2); a fourth resolution tests the estimate (about 45,000 fluid
    # particles; an hour or more: checkpointed)
    for experiment, dxs in (("ren", ((0.02, 3), (0.014, 8), (0.01, 20), (0.007, 60))),
                            ("hadzic", ((0.0125, 12), (0.008, 41)))):
        out = f"{root}/{experiment}/{experiment}.json"
        for dx, est in dxs:
            jobs.append(Job(f"{experiment}_dx{_g(dx)}", experiment,
                            [PY, "benchmarks/boxes_in_waves.py", "--experiment", experiment, "--device", "cpu",
                             "--dx", _g(dx), "--health", "count", "--progress", "--out", out],
                            f"{experiment}/{experiment}_dx{_g(dx)}.json", est))
    # item 3's decision on the walls' contact floor for the body scenes: the Ren box with it, at the resolutions
    # where the plain walls' rows exist (at dx 0.04 the floor brought the roll from 2.59 to 1.40 times the measured)
    for dx, est in ((0.02, 3), (0.014, 8)):
        jobs.append(Job(f"ren_contact0.01_dx{_g(dx)}", "ren",
                        [PY, "benchmarks/boxes_in_waves.py", "--experiment", "ren", "--device", "cpu", "--dx", _g(dx),
                         "--health", "count", "--fluid-wall-repulsion", "0.01", "--progress",
                         "--out", f"{root}/ren/ren_contact0.01.json"],
                        f"ren/ren_contact0.01_dx{_g(dx)}.json", est))
    # item 8, the Ren box's heave (1.12 to 1.25 times the measured): are the flume's waves too high? The flume
    # without the box, the wave's height where the box would be (benchmarks/ren_incident_wave.py)
    for dx, est in ((0.02, 3), (0.014, 8), (0.01, 20)):
        jobs.append(Job(f"ren_incident_dx{_g(dx)}", "ren_incident",
                        [PY, "benchmarks/ren_incident_wave.py", "--dx", _g(dx), "--device", "cpu", "--progress",
                         "--out", f"{root}/ren_incident", "--box-runs", f"{root}/ren"],
                        f"ren_incident/ren_flume_dx{_g(dx)}.json", est))
    for liquid in ("oil", "glycerin"):
        spheric9(liquid, ((0.01, 8),))
    # item 8, SPHERIC 9's glycerin (reduction 76 % against 54 %): the 2D section leaves out the two walls across
    # the plane, 0.062 m apart, whose Stokes layers fill two thirds of the width for the glycerin (a third of a
    # millimetre's share for the water): the same runs with their drag (--side-walls), the scene's default since;
    # item 1's resolutions with them (dx 0.007 ran on an H200 on 2026-12-25: the CPU's are its cross-check)
    for liquid in ("glycerin", "oil", "water"):
        for dx, est in ((0.01, 17), (0.005, 60), (0.007, 30), (0.014, 6)):
            jobs.append(Job(f"spheric9_{liquid}_dx{_g(dx)}_side_walls", "spheric9",
                            [PY, "benchmarks/spheric9.py", "--device", "cpu", "--liquid", liquid, "--dx", _g(dx),
                             "--t-end", "31.5", "--health", "count", "--progress", "--side-walls", "--tag",
                             "_side_walls", "--out", f"{root}/spheric9"],
                            f"spheric9/spheric9_{liquid}_dx{_g(dx)}_side_walls.json", est))
    # item 8, what is left of the glycerin's gap (10 points with the side walls' drag): the same walls' share of the
    # flow's inertia (Im kappa_c / omega_1: 0.20 for the glycerin, 0.084 for the oil), which lowers the liquid's
    # sloshing frequency by 1 / sqrt(1 + share) and so detunes the damper
    for liquid in ("glycerin", "oil", "water"):
        jobs.append(Job(f"spheric9_{liquid}_dx0.01_side_wall_inertia", "spheric9",
                        [PY, "benchmarks/spheric9.py", "--device", "cpu", "--liquid", liquid, "--dx", "0.01",
                         "--t-end", "31.5", "--health", "count", "--progress", "--side-walls", "--side-wall-inertia",
                         "--tag", "_side_wall_inertia", "--out", f"{root}/spheric9"],
                        f"spheric9/spheric9_{liquid}_dx0.01_side_wall_inertia.json", 17))
    slosh = "sloshing_dx0.002"
    omegas = [1.0 + 0.25 * k for k in range(17)] + [5.25 + 0.25 * k for k in range(19)]
    for w in omegas:
        jobs.append(Job(f"sloshing_omega{_g(w)}_dx0.002", slosh,
                        [PY, "benchmarks/sloshing_gpu.py", "--device", "cpu", "--dx", "0.002", "--omega", _g(w),
                         "--periods", "5", "--skip", "timing,convergence", "--budget-s", "1e9", "--no-figures",
                         "--progress", "--out", f"{root}/{slosh}"],
                        f"{slosh}/runs/sweep_omega{_g(w)}_dx0.002.json", max(12.0, 48.0 / w),
                        note="the tank's defaults (wall_contact 0.01); 12 min at omega 4, a run's cost grows with "
                             "its 5 periods (48 min at omega 1)"))
    # item 7 in the tank itself: the first sloshing mode of the paper's tank at rest, free, with each scheme
    # (benchmarks/waves_decay.py --case anti-roll), and the forced sweep around resonance with the wave scheme
    for variant in ("base", "wendland_h2.0_alpha0", "wendland_h2.0", "wendland_h1.5_alpha0"):
        for dx, est in ((0.006, 1), (0.004, 4), (0.002, 20)):
            jobs.append(Job(f"tank_scheme_decay_{variant}_dx{_g(dx)}", "anti_roll_decay",
                            [PY, "benchmarks/waves_decay.py", "--case", "anti-roll", "--dx", _g(dx), "--variants",
                             variant, "--device", "cpu", "--out", f"{root}/anti_roll_decay"],
                            f"anti_roll_decay/anti_roll_{variant}_dx{_g(dx)}.json", est))
    wave_sweep = "sloshing_wave_scheme_dx0.004"
    for w in (2.0, 3.0, 3.5, 3.75, 4.0, 4.25, 4.5, 5.0, 6.0, 8.0):
        jobs.append(Job(f"tank_scheme_sweep_omega{_g(w)}_dx0.004", wave_sweep,
                        [PY, "benchmarks/sloshing_gpu.py", "--device", "cpu", "--dx", "0.004", "--omega", _g(w),
                         "--periods", "5", "--skip", "timing,convergence", "--budget-s", "1e9", "--no-figures",
                         "--progress", "--out", f"{root}/{wave_sweep}"] + TANK_CANDIDATES["wendland_h2_a0"],
                        f"{wave_sweep}/runs/sweep_omega{_g(w)}_dx0.004.json", 2,
                        note="the wave scenes' scheme on the tank (its other defaults kept)"))
    # the forced tank around its crossing with the two candidates that might hold a violent tank's walls: Wendland C2
    # at h = 2 dx with alpha 0.01 (SPHERIC 10: 8 outputs with a particle inside a wall against alpha 0's 3,512) and
    # at h = 1.5 dx with alpha 0 (its kernel's gradient peaks nearer: 1 dx against 1.33 dx)
    for tag, flags in (("a0.01", TANK_CANDIDATES["wendland_h2_a0.01"]), ("h1.5_a0", TANK_CANDIDATES["wendland_h1.5_a0"])):
        study = f"sloshing_wendland_{tag}_dx0.004"
        for w in (3.5, 3.75, 4.0, 4.25, 4.5):
            jobs.append(Job(f"tank_scheme_sweep_{tag}_omega{_g(w)}_dx0.004", study,
                            [PY, "benchmarks/sloshing_gpu.py", "--device", "cpu", "--dx", "0.004", "--omega", _g(w),
                             "--periods", "5", "--skip", "timing,convergence", "--budget-s", "1e9", "--no-figures",
                             "--progress", "--out", f"{root}/{study}"] + flags,
                            f"{study}/runs/sweep_omega{_g(w)}_dx0.004.json", 2))
    # the GPU's batched sloshing sweeps lay their tanks up to about 12 m along x: one tank alone at its own place,
    # at 11 m and at 30 m (benchmarks/batch_offset.py), off resonance and at it, so that a member's place can be
    # told from the run's own spread (A1 +- 3 % at omega 4, dx 0.004, benchmarks/resonant_ensemble.py)
    for w in (2.0, 4.0, 8.0):
        jobs.append(Job(f"batch_offset_sloshing_omega{_g(w)}_dx0.004", "batch_offset",
                        [PY, "benchmarks/batch_offset.py", "--scene", "sloshing", "--omega", _g(w), "--dx", "0.004",
                         "--periods", "5", "--offsets", "0,11,30", "--out",
                         f"{root}/batch_offset/sloshing_omega{_g(w)}_dx0.004.json"],
                        f"batch_offset/sloshing_omega{_g(w)}_dx0.004.json", 8))
    # ... those three ran at the commit before the compensated drift (0b42dc4, from a worktree of 0e2d001: the
    # question is what the GPU's sweeps, made before it, carry); omega 2 again after it, where A1 grew by 0.7 and
    # 1.5 % at 11 and 30 m before, to see the trend go
    # (and omega 8, where A1 moved by -2.5 and +5.4 %)
    for w in (2.0, 8.0):
        jobs.append(Job(f"batch_offset_sloshing_omega{_g(w)}_dx0.004_compensated", "batch_offset",
                        [PY, "benchmarks/batch_offset.py", "--scene", "sloshing", "--omega", _g(w), "--dx", "0.004",
                         "--periods", "5", "--offsets", "0,11,30", "--out",
                         f"{root}/batch_offset/sloshing_omega{_g(w)}_dx0.004_compensated.json"],
                        f"batch_offset/sloshing_omega{_g(w)}_dx0.004_compensated.json", 8))
    # the estimates measured (2026-12-25: dx 0.02 ran 4.5 s of its 20 in 850 s beside two other jobs), not the
    # issue's table's 22 and 61 min: the jobs of 30 min or more get checkpoints and resume across sessions
    for dx, Hs, est in ((0.02, (0.25, 0.375, 0.5, 0.625), 35), (0.014, (0.5, 0.625), 100)):
        study = f"ship_deep_dx{_g(dx)}"
        for H in Hs:
            for case in (1, 2, 3):
                jobs.append(Job(f"ship_deep_case{case}_H{_g(H)}_dx{_g(dx)}", study,
                                [PY, "-m", "warpsph", "ballast-sweep", "--flume", "deep", "--cases", str(case),
                                 "--Hs", _g(H), "--dx", _g(dx), "--t-end", "20", "--health", "count", "--device", "cpu",
                                 "--out", f"{root}/{study}"],
                                f"{study}/runs/case{case}_H{_g(H)}.json", est, note="two-sided walls (the default)"))
    return prioritised(jobs, ISSUE25_FIRST)


ISSUE25_FIRST = [
    # 2026-12-25: three resolutions of each experiment first; then the sloshing tank where the issue sets
    # its convergence target (omega 2, 4, 8: the GPU ran the whole sweep at dx 0.002 on 2026-12-22, so the
    # CPU's rows are its cross-check); then the finest runs; the deep-flume ship at dx 0.014 before its
    # dx 0.02 rows (the GPU ran all 12 at dx 0.02 on 2026-12-22)
    "ren_dx0.02", "ren_dx0.014", "ren_dx0.01", "hadzic_dx0.0125", "spheric10_dx0.005", "spheric9_water_dx0.01",
    "spheric9_water_dx0.01_wc0.01", "spheric10_dx0.008_wendland_h2_a0", "spheric9_water_dx0.01_wendland_h2_a0",
    "ren_contact0.01_dx0.02", "sloshing_omega4_dx0.002", "spheric10_dx0.0035", "spheric9_water_dx0.007",
    # item 7's tank runs (started 2026-12-25 beside the two running jobs, by a second driver: --only tank_scheme);
    # their dx 0.002 and 0.001 decays ran on an H200 the same day (docs/results/gpu_h200_2026-12-25), so the CPU's
    # dx 0.002 decays come last, a cross-check
    "tank_scheme_decay_base_dx0.006", "tank_scheme_decay_wendland_h2.0_alpha0_dx0.006",
    "tank_scheme_decay_base_dx0.004", "tank_scheme_decay_wendland_h2.0_alpha0_dx0.004", "spheric10_dx0.008_c0_66.8",
    "tank_scheme_decay_wendland_h2.0_dx0.006", "tank_scheme_decay_wendland_h2.0_dx0.004",
    "spheric10_dx0.008_wendland_h2_a0.01", "ren_incident_dx0.02", "ren_incident_dx0.014",
    "spheric9_water_dx0.01_wendland_h2_a0.01",
    "tank_scheme_sweep_a0.01_omega4_dx0.004", "tank_scheme_sweep_h1.5_a0_omega4_dx0.004",
    "tank_scheme_decay_wendland_h1.5_alpha0_dx0.006", "tank_scheme_decay_wendland_h1.5_alpha0_dx0.004",
    "tank_scheme_sweep_a0.01_omega3.75_dx0.004", "tank_scheme_sweep_a0.01_omega4.25_dx0.004",
    "tank_scheme_sweep_h1.5_a0_omega3.75_dx0.004", "tank_scheme_sweep_h1.5_a0_omega4.25_dx0.004",
    "spheric10_dx0.008_wendland_h1.5_a0", "spheric9_water_dx0.01_wendland_h1.5_a0",
    "tank_scheme_sweep_omega4_dx0.004", "tank_scheme_sweep_omega3.5_dx0.004", "tank_scheme_sweep_omega3.75_dx0.004",
    "tank_scheme_sweep_omega4.25_dx0.004",
    # item 1's other liquids before the cross-checks: their first resolution
    "spheric9_oil_dx0.01", "spheric9_glycerin_dx0.01", "hadzic_dx0.008",
    # 2026-12-25: the GPUs' batched ship studies are withdrawn (batched damping zones, e305b98), so the CPU's
    # unbatched dx 0.02 runs at the two heights where the ships heel or capsize come first
    "ship_deep_case2_H0.5_dx0.02",
    # 2026-12-25, session 3: the side walls' drag on SPHERIC 9's liquids (item 8's glycerin hypothesis)
    "spheric9_glycerin_dx0.01_side_walls", "spheric9_oil_dx0.01_side_walls", "spheric9_water_dx0.01_side_walls",
    "ship_deep_case1_H0.625_dx0.02", "ship_deep_case2_H0.625_dx0.02",
    # 2026-12-25, session 4: SPHERIC 9's third resolution with the side walls (a coarse one, minutes each), then
    # the sloshing tank's convergence points and SPHERIC 9's finest before the ships, which a GPU runs one per
    # process far faster than the CPU (each CPU ship is about an hour beside another job)
    "spheric9_glycerin_dx0.014_side_walls", "spheric9_oil_dx0.014_side_walls", "spheric9_water_dx0.014_side_walls",
    # the sloshing tank at omega 1, dx 0.002, alone: the GPU's batched sweep (before the compensated drift) failed
    # 379 of its outputs there (crossed_wall, single particles on the dry end of the bottom)
    "spheric10_dx0.008_side_walls", "sloshing_omega1_dx0.002", "spheric10_dx0.005_side_walls", "sloshing_omega2_dx0.002",
    "sloshing_omega8_dx0.002", "batch_offset_sloshing_omega2_dx0.004_compensated",
    "spheric9_glycerin_dx0.005_side_walls", "spheric9_oil_dx0.005_side_walls", "spheric9_water_dx0.005_side_walls",
    "tank_scheme_sweep_omega2_dx0.004", "tank_scheme_sweep_omega8_dx0.004", "ren_incident_dx0.01",
    # 2026-12-25, session 4: the ships ran alone on an H100 after the compensated drift (all 12 at dx 0.02, the six
    # at 0.014), so the CPU's remaining ships are cross-checks and follow everything else in the plan's order
]
"""Jobs of :func:`issue25` that start first, in this order; the others follow in the plan's order."""


def prioritised(jobs: list[Job], first: list[str]) -> list[Job]:
    """``jobs`` with those named in ``first`` moved to the front, in the order of ``first``."""
    by_name = {j.name: j for j in jobs}
    twice = sorted({n for n in first if first.count(n) > 1})
    if twice:
        raise ValueError(f"the priority list names jobs twice: {twice}")
    unknown = [n for n in first if n not in by_name]
    if unknown:
        raise ValueError(f"the priority list names jobs the plan does not have: {unknown}")
    head = [by_name[n] for n in first]
    return head + [j for j in jobs if j.name not in set(first)]


def smoke(root: str) -> list[Job]:
    """Every job type of issue25 at a tiny size and a short t_end, to prove the per-run files, the
    provenance and the resume (run it twice: the second call runs nothing)."""
    return [
        Job("spheric10", "spheric10", [PY, "benchmarks/spheric10.py", "--dx", "0.03", "--t-end", "0.3", "--progress",
                                       "--out", f"{root}/spheric10"], "spheric10/spheric10_dx0.03.json", 0.1),
        Job("spheric9", "spheric9", [PY, "benchmarks/spheric9.py", "--dx", "0.03", "--t-end", "0.5", "--liquid", "oil",
                                     "--progress", "--out", f"{root}/spheric9"], "spheric9/spheric9_oil_dx0.03.json", 0.1),
        Job("ren", "ren", [PY, "benchmarks/boxes_in_waves.py", "--experiment", "ren", "--dx", "0.05", "--t-end", "2.5",
                           "--health", "count", "--progress", "--out", f"{root}/ren/ren.json"], "ren/ren_dx0.05.json",
            0.2),
        Job("sloshing", "sloshing", [PY, "benchmarks/sloshing_gpu.py", "--device", "cpu", "--dx", "0.01", "--omega",
                                     "8", "--periods", "2", "--skip", "timing,convergence", "--no-figures",
                                     "--progress", "--out", f"{root}/sloshing"],
            "sloshing/runs/sweep_omega8_dx0.01.json", 0.1),
        Job("ship", "ship", [PY, "-m", "warpsph", "ballast-sweep", "--flume", "deep", "--cases", "2", "--Hs", "0.625",
                             "--dx", "0.02", "--t-end", "0.04", "--health", "count", "--out", f"{root}/ship"],
            "ship/runs/case2_H0.625.json", 0.2),
        Job("decay", "decay", [PY, "benchmarks/waves_decay.py", "--case", "anti-roll", "--dx", "0.01", "--t-end", "0.5",
                               "--variants", "base", "--out", f"{root}/decay"], "decay/anti_roll_base_dx0.01.json", 0.1),
    ]


PLANS = {"issue25": issue25, "smoke": smoke}


def checkpoint_folder(job: Job) -> str | None:
    """The job's ``--checkpoint`` folder (relative to the repository's root), None when it runs without."""
    return job.args[job.args.index("--checkpoint") + 1] if "--checkpoint" in job.args else None


def with_checkpoints(jobs: list[Job], folder: str = CHECKPOINT_ROOT) -> list[Job]:
    """``jobs`` with ``--checkpoint <folder>/<job name>`` added to those estimated at
    :data:`CHECKPOINT_FROM_MIN` minutes or more whose tool takes it (:data:`CHECKPOINTED`)."""
    out = []
    for j in jobs:
        if j.estimate_min >= CHECKPOINT_FROM_MIN and any(t in j.args for t in CHECKPOINTED) \
                and checkpoint_folder(j) is None:
            j = replace(j, args=[*j.args, "--checkpoint", f"{folder}/{j.name}"])
        out.append(j)
    return out


class LogPump(threading.Thread):
    """Copies a job's output into its log: whole lines as they come, the progress line (rewritten
    after each carriage return) once every ``every`` seconds."""

    def __init__(self, stream, log, every: float):
        super().__init__(daemon=True)
        self.stream, self.log, self.every = stream, log, every
        self.last = 0.0

    def run(self):
        buf = b""
        while chunk := os.read(self.stream.fileno(), 65536):
            buf += chunk
            while True:
                cut = min((i for i in (buf.find(b"\n"), buf.find(b"\r")) if i >= 0), default=-1)
                if cut < 0:
                    break
                piece, sep, buf = buf[:cut], buf[cut:cut + 1], buf[cut + 1:]
                if sep == b"\r":  # a progress line that the next one overwrites
                    now = time.monotonic()
                    if piece.strip() and now - self.last >= self.every:
                        self.last = now
                        self._write(piece)
                elif piece.strip():
                    self._write(piece)
        if buf.strip():
            self._write(buf)

    def _write(self, piece: bytes):
        self.log.write(piece.rstrip() + b"\n")
        self.log.flush()


def lock_path(root: Path, job: Job) -> Path:
    return root / job.study / "logs" / f"{job.name}.lock"


def take_lock(root: Path, job: Job):
    """The job's lock, held (an open file: closing it releases the lock), or None when another
    process holds it."""
    path = lock_path(root, job)
    path.parent.mkdir(parents=True, exist_ok=True)
    f = open(path, "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        return None
    f.write(f"{os.getpid()}\n")
    f.flush()
    return f


def held_elsewhere(root: Path, job: Job) -> bool:
    """Whether another process holds the job's lock (it is running there)."""
    if not lock_path(root, job).exists():
        return False
    f = take_lock(root, job)
    if f is None:
        return True
    f.close()
    return False


def now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--plan", choices=sorted(PLANS), required=True)
    p.add_argument("--jobs", type=int, default=2, help="jobs at a time (default 2: the machine's two cores)")
    p.add_argument("--root", default="docs/results/convergence_cpu", help="folder of the studies' results")
    p.add_argument("--only", default=None, help="run only the jobs whose name contains this text (a comma list: "
                   "any of them)")
    p.add_argument("--list", action="store_true", help="list the jobs (done or not, estimate) and run nothing")
    p.add_argument("--progress-every", type=float, default=60.0, help="seconds between the progress lines kept in "
                   "a log (default 60)")
    a = p.parse_args(argv)
    if a.jobs < 1:
        p.error(f"--jobs {a.jobs} must be 1 or more")
    os.chdir(REPO)
    root = Path(a.root)
    plan = with_checkpoints(PLANS[a.plan](a.root))
    wanted = None if a.only is None else [w for w in a.only.split(",") if w]
    jobs = [j for j in plan if wanted is None or any(w in j.name for w in wanted)]
    if a.list:
        total = 0.0
        for j in jobs:
            done = read_result(root / j.result) is not None
            total += 0 if done else j.estimate_min
            print(f"{'done' if done else 'todo'}  {j.estimate_min:5.0f} min  {j.name:36s} {' '.join(j.args[1:])}")
        print(f"{sum(read_result(root / j.result) is None for j in jobs)} of {len(jobs)} jobs to run, about "
              f"{total:.0f} min on one unloaded core ({total / max(a.jobs, 1) / 60:.1f} h at --jobs {a.jobs}, before "
              "the slowdown of two jobs sharing the machine)")
        return 0
    root.mkdir(parents=True, exist_ok=True)
    status = root / "campaign_status.jsonl"
    todo = [j for j in jobs if read_result(root / j.result) is None]
    print(f"{now()} plan {a.plan}: {len(jobs) - len(todo)} of {len(jobs)} jobs done, {len(todo)} to run, "
          f"{a.jobs} at a time", flush=True)
    running: list[tuple[Job, subprocess.Popen, LogPump, float, str]] = []
    while todo or running:
        # the jobs that other drivers of the root run, whatever their --only
        elsewhere = sum(held_elsewhere(root, j) for j in plan if j not in [r[0] for r in running])
        for job in list(todo):
            if len(running) + elsewhere >= a.jobs:
                break
            if read_result(root / job.result) is not None:  # finished meanwhile (by hand, say)
                todo.remove(job)
                continue
            lock = take_lock(root, job)
            if lock is None:  # another driver runs it: leave it to that one
                continue
            todo.remove(job)
            log_dir = root / job.study / "logs"
            log = open(log_dir / f"{job.name}.log", "ab")
            log.write(f"=== {now()} {' '.join(job.args)}\n".encode())
            log.flush()
            # one thread per job: --jobs jobs share the cores (warpsph.sim.solver.default_threads)
            env = {**os.environ, "PYTHONUNBUFFERED": "1", "WARPSPH_THREADS": "1", **job.env}
            proc = subprocess.Popen(job.args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                                    stdin=subprocess.DEVNULL)
            pump = LogPump(proc.stdout, log, a.progress_every)
            pump.start()
            pump.job_lock = lock
            running.append((job, proc, pump, time.time(), now()))
            print(f"{now()} start {job.name} (pid {proc.pid}, estimate {job.estimate_min:g} min)", flush=True)
        time.sleep(5.0)
        for item in list(running):
            job, proc, pump, t0, started = item
            rc = proc.poll()
            if rc is None:
                continue
            pump.join(timeout=30)
            pump.log.write(f"=== {now()} exit {rc}\n".encode())
            pump.log.close()
            pump.job_lock.close()  # releases the job's lock
            running.remove(item)
            complete = read_result(root / job.result) is not None
            if complete and checkpoint_folder(job):
                # the job's result is whole: its checkpoints are of no more use
                shutil.rmtree(REPO / checkpoint_folder(job), ignore_errors=True)
            line = dict(job=job.name, study=job.study, rc=rc, started=started, ended=now(),
                        seconds=round(time.time() - t0, 1), result=job.result, complete=complete,
                        command=" ".join(job.args))
            with open(status, "a") as f:
                f.write(json.dumps(line) + "\n")
            print(f"{now()} end {job.name}: rc {rc}, {line['seconds']:.0f} s, result "
                  f"{'complete' if complete else 'MISSING'}", flush=True)
    print(f"{now()} plan {a.plan}: nothing left to run", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
