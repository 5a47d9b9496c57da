"""The paper's figs. 4 to 8 end to end: forced-roll sloshing of the anti-roll tank (section 3.1).

    python examples/sloshing_sweep.py --device cuda:0 --dx 0.002 --batch 10 --out out/sloshing
    python examples/sloshing_sweep.py --device cpu --dx 0.005 --omega 1:10:1 --out out/sloshing_cpu

Fig. 4: moment at omega = 1.0 rad/s with its eq. 17 fit; fig. 5: at omega = 8.21 rad/s with the
eq. 17 and eq. 18 fits; figs. 6-8: phase lag, amplitude and second frequency against omega from
a sweep (5 periods per frequency, the first left out of the fits). Writes OUT/sweep.csv (row by
row), OUT/series/, OUT/fig4_*.png ... OUT/fig8_*.png and prints a table.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import shutil
import sys
from concurrent.futures import ProcessPoolExecutor

from warpsph import sweeps


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu", help="cpu, cuda or cuda:N")
    p.add_argument("--dx", type=float, default=0.002, help="particle spacing in m (0.002: the paper's)")
    p.add_argument("--omega", default="1:10:0.25", help="sweep frequencies, start:stop:step or a list (rad/s)")
    p.add_argument("--periods", type=float, default=5.0, help="roll periods per run (default 5, the paper's)")
    p.add_argument("--workers", type=int, default=1, help="runs at a time, one process each")
    p.add_argument("--batch", type=int, default=0,
                   help="frequencies batched this many to a launch on one device (0: one run at a time); "
                        "10 ran the paper's sweep in 285 s on an H100")
    p.add_argument("--time-budget", type=float, default=None, help="start no sweep run after this many s")
    p.add_argument("--out", default="out/sloshing", help="output folder")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    series = os.path.join(a.out, "series")

    # figs. 4 and 5: the two frequencies the paper shows in time
    figs = {}
    for fig, w in (("fig4", 1.0), ("fig5", 8.21)):
        r = sweeps.run_sloshing(w, a.dx, a.device, periods=a.periods,
                                series_csv=os.path.join(a.out, f"{fig}_series_omega{w:g}.csv"))
        fits = [r.fit1] if fig == "fig4" else [r.fit1, r.fit2]
        figs[fig] = sweeps.plot_moment_fit(r.times, r.moment, fits, os.path.join(a.out, f"{fig}_moment_omega{w:g}.png"),
                                           title=f"omega = {w:g} rad/s, dx = {a.dx:g} m, {r.row['device']}")
        print(f"{fig}: omega {w:g}  A1 {r.row['amplitude_1']:.4f} N m  alpha1 {math.degrees(r.row['phase_lag_1']):.1f} deg"
              f"  (eq. 18: A2 {r.row['amplitude_2']:.4f}, B {r.row['second_amplitude']:.4f} N m, "
              f"varpi {r.row['second_omega']:.2f} rad/s)  residual 17: {r.row['relative_residual_1']:.3f}, "
              f"18: {r.row['relative_residual_2']:.3f}  [{r.row['wall_seconds']:.1f} s]", flush=True)

    # figs. 6 to 8: the sweep
    executor = None
    if a.workers > 1:
        executor = ProcessPoolExecutor(max_workers=a.workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        sw = sweeps.sloshing(a.omega, a.dx, a.device, periods=a.periods, csv=os.path.join(a.out, "sweep.csv"),
                             series_dir=series, executor=executor, time_budget=a.time_budget,
                             coverage_first=a.time_budget is not None, batch=a.batch or False,
                             echo=lambda r: print(f"  omega {r['omega']:6.3f}  A1 {r.get('amplitude_1', math.nan):8.4f} N m  "
                                                  f"alpha1 {math.degrees(r.get('phase_lag_1', math.nan)):7.1f} deg  "
                                                  f"varpi {r.get('second_omega', math.nan):6.2f} rad/s  "
                                                  f"[{r['wall_seconds']:.1f} s] {r['error']}", flush=True))
    finally:
        if executor:
            executor.shutdown(wait=True, cancel_futures=True)
    paths = sw.plot(a.out, prefix="sweep")
    for src, fig in zip(paths, ("fig6_phase", "fig7_amplitude", "fig8_second_omega")):
        dst = os.path.join(a.out, f"{fig}.png")
        shutil.copyfile(src, dst)
        figs[fig] = dst
    print(f"first natural frequency (linear theory): {sw.natural_omega:.3f} rad/s")
    if sw.skipped:
        print(f"not run (time budget): {sw.skipped}")
    for k, v in figs.items():
        print(f"{k}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
