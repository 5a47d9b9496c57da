"""Error against run time at several resolutions: the hydrostatic tank and the dam breaks.

    python benchmarks/convergence.py --case hydrostatic --device cpu --out out/conv_hydro
    python benchmarks/convergence.py --case dambreak --device cuda:0 --resolutions 25,50,100,200 --out out/conv_db

For each resolution it prints and writes (``--out``: results.csv, results.md, error_vs_time.png):
dx, particles, steps, wall seconds, device and the errors against the references:
- hydrostatic: bottom-pressure error against rho g H (mean over the second half of the run);
- dambreak: RMS relative error of the surge front against Martin & Moyce (1952) and Koshizuka &
  Oka (1996) up to T = 2.5 (raw, and with the experiment's start delay fitted), and the first
  pressure peak at Lobovsky et al.'s (2014) sensor 2 against their 2.5-97.5 % band.

--tiled on|off: the neighbour passes tiled or a thread per particle (default auto: the solver's
choice). benchmarks/plot_convergence.py draws several of these results (devices) in one figure.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import time

import numpy as np

import warpsph as ws

METRICS = {
    "hydrostatic": [("hydrostatic", "bottom_pressure_error", "bottom pressure vs rho g H")],
    "dambreak": [("martin_moyce", "front_rms_martin_moyce", "front RMS vs Martin & Moyce"),
                 ("martin_moyce", "front_rms_martin_moyce_delay_fitted",
                  "front RMS vs Martin & Moyce, start delay fitted"),
                 ("martin_moyce", "front_rms_koshizuka_oka", "front RMS vs Koshizuka & Oka"),
                 ("lobovsky", "p2_peak_error", "first peak, sensor 2 vs median")],
}
"""By --case: the (row case, column, label) of each relative error drawn against wall time."""


def run_hydrostatic(n_depth: int, device: str, t_end: float, tuning: dict | None = None):
    depth = 0.2
    scene = ws.scenes.hydrostatic_tank(dx=depth / n_depth, depth=depth, length=2 * depth)
    res = ws.run(scene, t_end=t_end, device=device, output_dt=t_end / 40, tuning=tuning)
    exact = scene.params.p_bottom_exact
    pb = res.series["bottom_pressure"][res.times >= 0.5 * t_end]
    return scene, res, {"bottom_pressure_error": float(abs(np.mean(pb) / exact - 1.0)),
                        "bottom_pressure_spread": float((pb.max() - pb.min()) / exact)}


def run_martin_moyce(resolution: int, device: str, tuning: dict | None = None):
    scene = ws.scenes.dam_break(resolution=resolution)
    ts = scene.params.time_scale
    res = ws.run(scene, t_end=2.6 / ts, device=device, output_dt=0.02 / ts, health="count", tuning=tuning)
    T, Z = res.times * ts, res.series["front"] / scene.params.a
    out = {}
    for ref in ("martin_moyce", "koshizuka_oka"):
        raw = ws.analysis.front_error(T, Z, reference=ref)
        fit = ws.analysis.front_error(T, Z, reference=ref, fit_delay=True)
        out[f"front_rms_{ref}"] = raw.rms
        out[f"front_max_{ref}"] = raw.max_abs
        out[f"front_rms_{ref}_delay_fitted"] = fit.rms
        out[f"delay_{ref}"] = fit.delay
    return scene, res, out


def run_lobovsky(resolution: int, device: str, tuning: dict | None = None):
    scene = ws.scenes.dam_break(case="lobovsky", resolution=resolution)
    ts = scene.params.time_scale
    # sample the impact finely: the sensor of Lobovsky et al. recorded at 20 kHz
    res = ws.run(scene, t_end=3.5 / ts, device=device, output_dt=0.005 / ts, health="count", tuning=tuning)
    p_nd = res.series["p2"] / (scene.rho0 * 9.81 * scene.params.H)
    pk = ws.analysis.lobovsky_first_peak(res.times * ts, p_nd)
    # averaged over the acoustic ringing period of the weakly compressible impact (docstring of
    # lobovsky_first_peak), the signal compares with the sensor's
    sm = ws.analysis.lobovsky_first_peak(res.times * ts, p_nd, smooth=0.05)
    return scene, res, {"p2_peak_raw": pk.p_sim, "p2_peak": sm.p_sim, "p2_peak_t": sm.t_sim,
                        "p2_median": pk.p_median, "p2_band_low": pk.p_low, "p2_band_high": pk.p_high,
                        "p2_in_band": sm.inside_band, "p2_peak_error": sm.rel_error}


def row(case, resolution, scene, res, errors):
    return {"case": case, "resolution": resolution, "dx": scene.dx, "particles": scene.n_particles,
            "fluid": scene.n_fluid, "steps": res.stats["steps"], "wall_s": round(res.stats["wall_seconds"], 3),
            "particle_steps_per_s": scene.n_particles * res.stats["steps"] / res.stats["wall_seconds"],
            "device": res.stats["device"], **errors}


def write(rows, out):
    os.makedirs(out, exist_ok=True)
    keys = sorted({k for r in rows for k in r}, key=lambda k: list(rows[0]).index(k) if k in rows[0] else 99)
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            f.write("| " + " | ".join(fmt(r.get(k, "")) for k in keys) + " |\n")
    with open(os.path.join(out, "meta.json"), "w") as f:
        json.dump({"command": " ".join(sys.argv), "date": time.strftime("%Y-%m-%d"),
                   "device": sorted({r["device"] for r in rows}), "warpsph": ws.__version__}, f, indent=2)


def fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def plot(rows, out, metrics):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4))
    for case, key, label in metrics:
        rs = [r for r in rows if r["case"] == case and key in r]
        if rs:
            ax.loglog([r["wall_s"] for r in rs], [max(abs(r[key]), 1e-6) for r in rs], "o-", label=label)
            for r in rs:
                ax.annotate(str(r["resolution"]), (r["wall_s"], max(abs(r[key]), 1e-6)), fontsize=7)
    ax.set_xlabel(f"wall time (s), {rows[0]['device']}")
    ax.set_ylabel("relative error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "error_vs_time.png"), dpi=120)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--case", choices=["hydrostatic", "dambreak"], required=True)
    p.add_argument("--device", default="cpu")
    p.add_argument("--resolutions", default=None,
                   help="particles across the water depth (hydrostatic) or the column width a / height H (dambreak)")
    p.add_argument("--t-end", type=float, default=1.0, help="hydrostatic run length (s)")
    p.add_argument("--no-lobovsky", action="store_true", help="dambreak: skip the Lobovsky pressure runs")
    p.add_argument("--no-martin-moyce", action="store_true", help="dambreak: skip the Martin & Moyce front runs")
    p.add_argument("--out", default="out/convergence")
    p.add_argument("--tiled", choices=["auto", "on", "off"], default="auto",
                   help="neighbour passes: the solver's choice (default), tiled, or a thread per particle")
    a = p.parse_args(argv)
    tuning = None if a.tiled == "auto" else {"tiled": a.tiled == "on"}
    default = "10,20,40" if a.case == "hydrostatic" else "20,40,80"
    resolutions = [int(v) for v in (a.resolutions or default).split(",")]
    rows = []
    for n in resolutions:
        if a.case == "hydrostatic":
            rows.append(row("hydrostatic", n, *run_hydrostatic(n, a.device, a.t_end, tuning)))
        else:
            if not a.no_martin_moyce:
                rows.append(row("martin_moyce", n, *run_martin_moyce(n, a.device, tuning)))
            if not a.no_lobovsky:
                rows.append(row("lobovsky", n, *run_lobovsky(n, a.device, tuning)))
        print(json.dumps(rows[-1], default=fmt), flush=True)
        write(rows, a.out)
    plot(rows, a.out, METRICS[a.case])
    print(open(os.path.join(a.out, "results.md")).read())


if __name__ == "__main__":
    main()
