"""Figures of the ballast study (matplotlib, loaded only when a figure is drawn).

- :func:`plot_roll`: fig. 10 of the paper, roll against time, one panel per H, the cases in each;
- :func:`plot_snapshots`: fig. 11, the particles near the hull of chosen runs at chosen times;
- :func:`plot_flume`: the elevation at the probes of the flume run against linear theory;
- :func:`plot_righting_levers`: the static GZ curves of every case;
- :func:`plot_heel_check`: abs(roll) of heel-check runs with the free roll of the static moment.

The runs they draw are :class:`warpsph.cases.ballast.study.BallastRun` (``plot_roll``,
``plot_snapshots``), the dict of :func:`warpsph.cases.ballast.flume.run_flume` and the rows of
:func:`warpsph.cases.ballast.heel.heel_check`.
"""

from __future__ import annotations

import math
import os

import numpy as np

from .analysis import free_roll, righting_lever
from .ship import reference_params, resolve_walls


def _pyplot():
    import matplotlib  # heavy, and only figures need it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


CASE_STYLE = {1: ("k", "case 1: no ballast"), 2: ("tab:red", "case 2: one big tank"),
              3: ("tab:blue", "case 3: four small tanks")}
"""Colour and legend of each case in the figures."""


def plot_roll(runs: list, path, *, title: str = "") -> str:
    """Fig. 10 of the paper: roll (deg) against t, one panel per H, the three cases in each
    (``runs``: :class:`warpsph.cases.ballast.study.BallastRun`)."""
    plt = _pyplot()
    Hs = sorted({r.H for r in runs})
    fig, axes = plt.subplots(len(Hs), 1, figsize=(7.0, 2.2 * len(Hs) + 0.4), sharex=True, squeeze=False)
    for ax, H in zip(axes[:, 0], Hs):
        for r in sorted((r for r in runs if abs(r.H - H) < 1e-9), key=lambda r: r.case):
            color, label = CASE_STYLE[r.case]
            ax.plot(r.times, np.degrees(r.roll), color=color, lw=1.2, label=label)
            if r.capsized_at is not None:
                ax.axvline(r.capsized_at, color=color, ls=":", lw=0.8)
        ax.axhline(90, color="0.6", lw=0.6, ls="--")
        ax.axhline(-90, color="0.6", lw=0.6, ls="--")
        ax.set_ylabel("roll (deg)")
        ax.set_title(f"H = {H:g} m", fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("t (s)")
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return str(path)


def plot_snapshots(runs: list, path, *, times=None, window: float = 1.3) -> str:
    """Fig. 11: the particles near the hull, one column per run (a
    :class:`warpsph.cases.ballast.study.BallastRun` with snapshots), one row per time; ballast water red."""
    plt = _pyplot()
    if times is None:
        common = sorted(set.intersection(*(set(r.snapshots) for r in runs))) if runs else []
        times = common[:: max(1, int(math.ceil(len(common) / 4)))][:4] if common else []
    if not times:
        raise ValueError("the runs hold no snapshots: pass snapshots={(case, H): dt} to ws.sweeps.ballast")
    fig, axes = plt.subplots(len(times), len(runs), figsize=(3.6 * len(runs), 2.3 * len(times)), squeeze=False)
    for j, r in enumerate(runs):
        for i, t in enumerate(times):
            ax = axes[i, j]
            snap = r.snapshots[min(r.snapshots, key=lambda s: abs(s - t))]
            f, hull, q = snap["fluid"], snap["hull"], snap["pose"]
            xc = float(q[0]) if q is not None else float(hull[:, 0].mean())
            inside = _inside_hull(f, hull)
            near = np.abs(f[:, 0] - xc) < window
            ax.scatter(f[near & ~inside, 0], f[near & ~inside, 1], s=0.6, c="tab:blue", lw=0)
            ax.scatter(f[near & inside, 0], f[near & inside, 1], s=1.2, c="tab:red", lw=0)
            ax.scatter(hull[:, 0], hull[:, 1], s=0.6, c="0.3", lw=0)
            roll = "" if q is None else f", roll {math.degrees(q[2]):.0f} deg"
            ax.set_title(f"case {r.case}, H = {r.H:g} m, t = {t:.1f} s{roll}", fontsize=8)
            ax.set_xlim(xc - window, xc + window)
            ax.set_ylim(0.0, 1.4)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return str(path)


def _inside_hull(fluid: np.ndarray, hull: np.ndarray) -> np.ndarray:
    # the hull's particles span its outline: fluid inside their convex hull is ballast water
    from matplotlib.path import Path  # heavy, and only figures need it
    from scipy.spatial import ConvexHull  # heavy, and only this figure needs it

    h = ConvexHull(hull)
    return Path(hull[h.vertices]).contains_points(fluid)


def plot_flume(flume: dict, path) -> str:
    """Elevation at each probe against time, with the linear wave height (Biesel) as a band."""
    plt = _pyplot()
    t = np.asarray(flume["times"])
    H = flume["theory"]["height"]
    fig, axes = plt.subplots(len(flume["probes"]), 1, figsize=(7, 1.8 * len(flume["probes"]) + 0.5), sharex=True,
                             squeeze=False)
    for ax, (name, pr) in zip(axes[:, 0], flume["probes"].items()):
        ax.plot(t, 1000 * np.asarray(pr["elevation"]), lw=1)
        ax.axhspan(-500 * H, 500 * H, color="0.85", zorder=0, label=f"linear theory H = {1000 * H:.1f} mm")
        ax.axvspan(*flume["window"], color="tab:green", alpha=0.08)
        ax.set_ylabel("elevation (mm)")
        ax.set_title(f"x = {pr['x']:g} m: measured H = {1000 * pr['height']:.1f} mm "
                     f"({pr['ratio_to_linear']:.2f} of linear)", fontsize=8, loc="left")
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return str(path)


def plot_righting_levers(path, *, Hs=(0.25, 0.375, 0.5, 0.625), cases=(1, 2, 3), params=None) -> str:
    """Static GZ curves (free ballast water, watertight hull) of every case, one panel per H;
    ``params``: the ship (a ShipSpec) or overrides of the reference."""
    plt = _pyplot()
    ang = np.radians(np.linspace(0.0, 90.0, 181))
    fig, axes = plt.subplots(1, len(Hs), figsize=(3.0 * len(Hs), 2.8), sharey=True, squeeze=False)
    for ax, H in zip(axes[0], Hs):
        for c in cases:
            color, label = CASE_STYLE[c]
            ax.plot(np.degrees(ang), 100 * righting_lever(c, H, ang, params=params), color=color, lw=1.2, label=label)
        ax.axhline(0, color="0.5", lw=0.6)
        ax.set_title(f"H = {H:g} m", fontsize=9)
        ax.set_xlabel("heel (deg)")
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("GZ (cm)")
    axes[0, 0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return str(path)


def plot_heel_check(rows: list[dict], series_dir: str, path, *, title: str = "") -> str:
    """abs(roll) (deg, log scale) of each heel-check run from its series CSV, with the free roll of
    the hydrostatic moment (dotted: I; dashed: I + added inertia + extra, with damping, when given),
    for the reference ship at each row's dx."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 3.8))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, r in enumerate(rows):
        data = np.genfromtxt(os.path.join(series_dir, f"heel{r['heel_deg']:g}deg.csv"), delimiter=",", names=True,
                             deletechars="")
        t, roll = data["t"], data["roll"]
        c = colors[k % len(colors)]
        ax.semilogy(t, np.degrees(np.abs(roll)) + 1e-4, color=c, lw=1.2, label=f"SPH, heel {r['heel_deg']:g} deg")
        if r["heel_deg"]:
            # rows written before the two-sided walls came (no "two_sided_walls") were built one-sided
            p, _, _ = resolve_walls(reference_params(), r["dx"], 1.3 * r["dx"], two_sided="two_sided_walls" in r)
            h0 = math.radians(r["heel_deg"])
            ax.semilogy(t, np.degrees(np.abs(free_roll(r["case"], r["H"], h0, t, r["inertia"], params=p))),
                        color=c, ls=":", lw=1.0)
            if r.get("extra_inertia") or r.get("damping"):
                x = free_roll(r["case"], r["H"], h0, t, r["inertia"] + r["added_inertia"] + r["extra_inertia"],
                              damping=r["damping"], params=p)
                ax.semilogy(t, np.degrees(np.abs(x)), color=c, ls="--", lw=1.0)
    ax.set_ylim(1e-2, 100)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("abs(roll) (deg)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(title or "dotted: hydrostatic free roll with I; dashed: with added inertia and damping", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return str(path)
