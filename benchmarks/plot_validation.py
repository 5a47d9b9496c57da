"""The figure of docs/validation.md: error against wall time, from the convergence results in docs/results.

    python benchmarks/plot_validation.py
"""

import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

R = "docs/results"
SOURCES = {
    "cpu": [f"{R}/convergence_dambreak_cpu/results.csv", f"{R}/convergence_lobovsky_cpu/results.csv",
            f"{R}/convergence_hydrostatic_cpu/results.csv"],
    "H200": [f"{R}/gpu_h200_2026-12-13/convergence_dambreak/results.csv",
             f"{R}/gpu_h200_2026-12-13/convergence_hydrostatic/results.csv"],
}
METRICS = [("martin_moyce", "front_rms_martin_moyce", "front vs Martin & Moyce (RMS)"),
           ("martin_moyce", "front_rms_martin_moyce_delay_fitted", "front vs Martin & Moyce, start delay fitted"),
           ("martin_moyce", "front_rms_koshizuka_oka", "front vs Koshizuka & Oka (RMS)"),
           ("lobovsky", "p2_peak_error", "first peak at sensor 2 vs median"),
           ("hydrostatic", "bottom_pressure_error", "hydrostatic bottom pressure")]


def main():
    fig, ax = plt.subplots(figsize=(7, 5))
    for (case, key, label), colour in zip(METRICS, ["C0", "C1", "C2", "C3", "C4"]):
        for dev, marker, style in (("cpu", "s", "--"), ("H200", "o", "-")):
            pts = []
            for path in SOURCES[dev]:
                if os.path.exists(path):
                    # Lobovsky rows count only when made with the ringing-period average (p2_peak_raw present)
                    pts += [(float(r["wall_s"]), abs(float(r[key])), r["resolution"]) for r in csv.DictReader(open(path))
                            if r["case"] == case and r.get(key) and (case != "lobovsky" or r.get("p2_peak_raw"))]
            pts.sort()
            if pts:
                ax.loglog([p[0] for p in pts], [p[1] for p in pts], style, marker=marker, color=colour,
                          label=f"{label} ({dev})")
                for p in pts:
                    ax.annotate(p[2], (p[0], p[1]), fontsize=6, color=colour)
    ax.set_xlabel("wall time of the run (s)")
    ax.set_ylabel("relative error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, loc="lower left")
    ax.set_title("error against run time (numbers: particles across a or H)", fontsize=9)
    fig.tight_layout()
    fig.savefig("docs/figures/validation_error_vs_time.png", dpi=120)


if __name__ == "__main__":
    main()
