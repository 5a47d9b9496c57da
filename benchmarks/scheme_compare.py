"""The default scheme against its candidates on the validations: errors, cost, the ship's walls.

    python benchmarks/scheme_compare.py --device cpu --cases mm20,lobovsky20,hydrostatic20 \
        --schemes current,wendland_h2_a0,wendland_h1.5_a0 --out docs/results/scheme_default_cpu_2026-12-16/dambreak.json
    python benchmarks/scheme_compare.py --cases sloshing2,sloshing4,sloshing8 --sloshing-dx 0.006 --out slosh.json
    python benchmarks/scheme_compare.py --cases ship --schemes all --out ship.json    # no simulation

Cases (``--cases``, comma list; ``--list`` prints them and the schemes):

- ``mmN``: the Martin & Moyce dam break at a/dx = N (``ws.scenes.dam_break``) to T = 2.6: RMS and
  largest relative error of the front against Martin & Moyce, raw and with the experiment's start
  delay fitted, against Koshizuka & Oka, and the RMS / largest error of the column height at the
  back wall against Martin & Moyce's (benchmarks/convergence.py and tests/cases/test_dam_break.py);
- ``lobovskyN``: Lobovsky et al.'s dam break at H/dx = N to t sqrt(g/H) = 3.5: sensor 2's first
  peak, averaged over 0.05 (the acoustic ringing), against the experiments' median and band;
- ``hydrostaticN``: the hydrostatic tank, N particles across 0.2 m, ``--hydro-t-end`` s: the mean
  bottom pressure over the second half against rho g H, and its spread;
- ``sloshingW``: the paper's tank rolling at W rad/s, ``--sloshing-dx``, ``--periods`` periods
  (``warpsph.cases.sloshing.study.run_sloshing``): A1, alpha1 (eq. 17), B, varpi (eq. 18);
- ``ship``: no simulation. The ballast ship's walls wet on both sides as a run builds them
  (``resolve_walls``) at ``--ship-dx`` for each scheme's h, and the hydrostatics (draft, GM,
  the free-surface correction) of that geometry against the ship as drawn.

Per simulated run also the cost: steps, wall seconds, the mean time step, the wall seconds per
simulated second and per step, and the mean neighbours per fluid particle (all particles within
2h, counted at the end of the run with a k-d tree). Prints one line per run and a table at the end;
writes the rows as JSON (``--out``) with the command, device and date.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time

import numpy as np

import warpsph as ws

SCHEMES = {
    # spelled out, so that the rows keep their meaning when the package's defaults change
    "current": dict(kernel="cubic_spline", h_factor=1.3, alpha=0.01, delta=0.1),
    "wendland_h2_a0": dict(kernel="wendland_c2", h_factor=2.0, alpha=0.0, delta=0.1),
    "wendland_h1.7_a0": dict(kernel="wendland_c2", h_factor=1.7, alpha=0.0, delta=0.1),
    "wendland_h1.5_a0": dict(kernel="wendland_c2", h_factor=1.5, alpha=0.0, delta=0.1),
    "wendland_h2_a0.01": dict(kernel="wendland_c2", h_factor=2.0, alpha=0.01, delta=0.1),
    "wendland_h1.5_a0.01": dict(kernel="wendland_c2", h_factor=1.5, alpha=0.01, delta=0.1),
    "paper": dict(kernel="cubic_spline", h_factor=1.3, alpha=0.0, delta=0.0),
}
"""name: the physics options of the scheme (the rest are the package's: linear EOS, Morris
mu = 1e-3 Pa s, Adami walls, c0 from each scene). ``current``: today's default; ``paper``: the
paper's plain scheme (its cubic spline, no density diffusion, no artificial viscosity)."""

CASES = ("mmN", "lobovskyN", "hydrostaticN", "sloshingW", "ship")


def neighbours_per_fluid(res, h: float) -> float:
    """Mean number of particles (fluid and wall, itself left out) within 2h of a fluid particle
    at the end of the run."""
    from scipy.spatial import cKDTree

    x = np.asarray(res.particles["x"], float)
    kind = np.asarray(res.particles["kind"])
    x = x[:, :2] if np.allclose(x[:, 2:], 0.0) else x
    tree = cKDTree(x)
    counts = tree.query_ball_point(x[kind == 0], r=2.0 * h, return_length=True)
    return float(np.mean(counts) - 1.0)


def timed_run(scene, **kwargs):
    """``ws.run`` and the CPU seconds the process spent in it (on a shared machine the wall time
    counts the other jobs too; Warp's CPU kernels run on the calling thread)."""
    start = time.process_time()
    res = ws.run(scene, **kwargs)
    return res, time.process_time() - start


def cost(scene, res, t_end: float, cpu_s: float) -> dict:
    steps = int(res.stats["steps"])
    wall = float(res.stats["wall_seconds"])
    return {"cpu_s": cpu_s, "cpu_per_sim_s": cpu_s / t_end, "cpu_per_step_ms": 1e3 * cpu_s / steps,
            "particles": scene.n_particles, "fluid": scene.n_fluid, "dx": scene.dx, "h": scene.h,
            "c0": float(scene.c0), "steps": steps, "t_end": t_end, "dt_mean": t_end / steps, "wall_s": wall,
            "wall_per_sim_s": wall / t_end, "wall_per_step_ms": 1e3 * wall / steps,
            "neighbours": neighbours_per_fluid(res, scene.h), "device": res.stats["device"],
            "health_failures": int(sum((res.stats.get("health") or {}).get("failures", {}).values())),
            "health_by_check": {k: int(v) for k, v in ((res.stats.get("health") or {}).get("failures", {})).items()},
            "health_first_failure": str((res.stats.get("health") or {}).get("first_failure")),
            "max_density_error": float(np.nanmax(res.series["max_density_error"]))}


def run_martin_moyce(n: int, physics: dict, device: str) -> dict:
    scene = ws.scenes.dam_break(resolution=n, **physics)
    ts = scene.params.time_scale
    t_end = 2.6 / ts
    res, cpu_s = timed_run(scene, t_end=t_end, device=device, output_dt=0.02 / ts, health="count")
    T, Z = res.times * ts, res.series["front"] / scene.params.a
    out = {}
    for ref in ("martin_moyce", "koshizuka_oka"):
        raw = ws.analysis.front_error(T, Z, reference=ref)
        fit = ws.analysis.front_error(T, Z, reference=ref, fit_delay=True)
        out.update({f"front_rms_{ref}": raw.rms, f"front_max_{ref}": raw.max_abs,
                    f"front_rms_{ref}_delay_fitted": fit.rms, f"front_max_{ref}_delay_fitted": fit.max_abs,
                    f"delay_{ref}": fit.delay})
    raw = ws.analysis.front_error(T, Z, reference="martin_moyce")
    late = raw.T >= 1.9
    out["front_max_martin_moyce_T1.9"] = float(np.max(np.abs(raw.rel_error[late])))
    # the column at the back wall, as tests/cases/test_dam_break.py compares it
    ref = ws.references.martin_moyce_height()
    tau = T / math.sqrt(2.0)
    keep = ref["tau"] <= tau[-1]
    sim = np.interp(ref["tau"][keep], tau, res.series["column_height"] / scene.params.H)
    rel = sim / ref["eta"][keep] - 1.0
    out.update(height_rms=float(np.sqrt(np.mean(rel ** 2))), height_max=float(np.max(np.abs(rel))))
    return {**out, **cost(scene, res, t_end, cpu_s)}


def run_lobovsky(n: int, physics: dict, device: str) -> dict:
    scene = ws.scenes.dam_break(case="lobovsky", resolution=n, **physics)
    ts = scene.params.time_scale
    t_end = 3.5 / ts
    res, cpu_s = timed_run(scene, t_end=t_end, device=device, output_dt=0.005 / ts, health="count")
    p_nd = res.series["p2"] / (scene.rho0 * 9.81 * scene.params.H)
    raw = ws.analysis.lobovsky_first_peak(res.times * ts, p_nd)
    sm = ws.analysis.lobovsky_first_peak(res.times * ts, p_nd, smooth=0.05)
    return {"p2_peak_raw": raw.p_sim, "p2_peak": sm.p_sim, "p2_peak_t": sm.t_sim, "p2_median": raw.p_median,
            "p2_band": [raw.p_low, raw.p_high], "p2_in_band": bool(sm.inside_band), "p2_peak_error": sm.rel_error,
            **cost(scene, res, t_end, cpu_s)}


def run_hydrostatic(n: int, physics: dict, device: str, t_end: float) -> dict:
    depth = 0.2
    scene = ws.scenes.hydrostatic_tank(dx=depth / n, depth=depth, length=2 * depth, **physics)
    res, cpu_s = timed_run(scene, t_end=t_end, device=device, output_dt=t_end / 40, health="count")
    exact = scene.params.p_bottom_exact
    pb = res.series["bottom_pressure"][res.times >= 0.5 * t_end]
    return {"bottom_pressure_error": float(np.mean(pb) / exact - 1.0),
            "bottom_pressure_spread": float((pb.max() - pb.min()) / exact), **cost(scene, res, t_end, cpu_s)}


def run_sloshing(omega: float, physics: dict, device: str, dx: float, periods: float) -> dict:
    from warpsph.cases.sloshing.study import run_sloshing as run_one

    start = time.process_time()
    r = run_one(omega, dx, device, periods=periods, scene_kwargs=physics)
    cpu_s = time.process_time() - start
    scene = ws.scenes.sloshing_tank(omega, dx, **physics)
    row = r.row
    out = {k: row.get(k) for k in ("amplitude_1", "phase_lag_1", "relative_residual_1", "amplitude_2",
                                    "phase_lag_2", "second_amplitude", "second_omega", "relative_residual_2",
                                    "error")}
    out["phase_lag_1_deg"] = None if out["phase_lag_1"] is None else math.degrees(out["phase_lag_1"])
    t_end = periods * 2.0 * math.pi / omega
    steps, wall = int(row["steps"]), float(row["wall_seconds"])
    # the neighbour count needs the final particles, which the sweep's row does not keep: a
    # short run of the same scene (its lattice at rest in the tank) gives it
    short = ws.run(scene, t_end=20 * (t_end / steps), device=device)
    return {**out, "cpu_s": cpu_s, "cpu_per_sim_s": cpu_s / t_end, "cpu_per_step_ms": 1e3 * cpu_s / steps,
            "particles": scene.n_particles, "fluid": scene.n_fluid, "dx": dx, "h": scene.h,
            "c0": float(scene.c0), "steps": steps, "t_end": t_end, "dt_mean": t_end / steps, "wall_s": wall,
            "wall_per_sim_s": wall / t_end, "wall_per_step_ms": 1e3 * wall / steps,
            "neighbours": neighbours_per_fluid(short, scene.h), "device": row["device"],
            "health_failures": row["health_failures"], "max_density_error": row["max_density_error"]}


def ship_walls(physics: dict, dx: float) -> dict:
    """The walls a run at ``dx`` builds for the scheme's h, and the hydrostatics they give."""
    from warpsph.cases.ballast.analysis import hydrostatics
    from warpsph.cases.ballast.ship import ShipSpec, resolve_walls, separating_layers

    hf = ws.config.PhysicsOptions(**physics).smoothing_factor()
    drawn = ShipSpec.load()
    built, changed, _ = resolve_walls(drawn, dx, hf * dx)
    rows = []
    for H in (0.25, 0.375, 0.5, 0.625):
        for case in (1, 2, 3):
            a, b = hydrostatics(case, H, params=drawn), hydrostatics(case, H, params=built)
            rows.append({"H": H, "case": case, "ballast_drawn": a.ballast, "ballast_built": b.ballast,
                         "draft_drawn": a.draft, "draft_built": b.draft, "FSC_drawn": a.FSC, "FSC_built": b.FSC,
                         "GM_drawn": a.GM, "GM_built": b.GM})
    return {"dx": dx, "h": hf * dx, "support": 2 * hf * dx, "separating_layers": separating_layers(dx, hf * dx),
            "box_wall_layers": int(math.ceil(2.0 * hf - 1e-9)),
            "walls_changed": {k: list(v) for k, v in changed.items()}, "hydrostatics": rows}


def run_case(case: str, scheme: str, a) -> dict:
    physics = SCHEMES[scheme]
    m = re.fullmatch(r"(mm|lobovsky|hydrostatic|sloshing)([0-9.]+)", case)
    if case == "ship":
        return {"ship": [ship_walls(physics, dx) for dx in a.ship_dx]}
    if not m:
        raise ValueError(f"case={case!r} must be one of {', '.join(CASES)} (N a resolution, W rad/s)")
    kind, val = m.group(1), m.group(2)
    try:
        if kind == "mm":
            return run_martin_moyce(int(val), physics, a.device)
        if kind == "lobovsky":
            return run_lobovsky(int(val), physics, a.device)
        if kind == "hydrostatic":
            return run_hydrostatic(int(val), physics, a.device, a.hydro_t_end)
        return run_sloshing(float(val), physics, a.device, a.sloshing_dx, a.periods)
    except ws.errors.SimulationError as err:
        return {"error": str(err).split(";")[0]}


HEADLINE = {
    "mm": ["front_rms_martin_moyce", "front_rms_martin_moyce_delay_fitted", "delay_martin_moyce",
           "front_rms_koshizuka_oka", "front_max_martin_moyce_T1.9", "height_rms", "height_max"],
    "lobovsky": ["p2_peak_raw", "p2_peak", "p2_peak_t", "p2_peak_error"],
    "hydrostatic": ["bottom_pressure_error", "bottom_pressure_spread"],
    "sloshing": ["amplitude_1", "phase_lag_1_deg", "second_amplitude", "second_omega", "relative_residual_1"],
}
COST = ["particles", "steps", "dt_mean", "neighbours", "cpu_s", "cpu_per_step_ms", "cpu_per_sim_s", "wall_s",
        "max_density_error", "health_failures"]


MARKDOWN = {
    "mm": [("front RMS vs M&M", "front_rms_martin_moyce", "%"), ("max", "front_max_martin_moyce", "%"),
           ("RMS, delay fitted", "front_rms_martin_moyce_delay_fitted", "%"), ("delay", "delay_martin_moyce", ""),
           ("RMS vs K&O", "front_rms_koshizuka_oka", "%"), ("max from T = 1.9", "front_max_martin_moyce_T1.9", "%"),
           ("height RMS", "height_rms", "%"), ("height max", "height_max", "%")],
    "lobovsky": [("raw peak", "p2_peak_raw", ""), ("peak averaged over 0.05", "p2_peak", ""),
                 ("at t sqrt(g/H)", "p2_peak_t", ""), ("vs median 1.87", "p2_peak_error", "+%")],
    "hydrostatic": [("bottom pressure error", "bottom_pressure_error", "+%"),
                    ("spread", "bottom_pressure_spread", "%")],
    "sloshing": [("A1 (N m)", "amplitude_1", ""), ("alpha1 (deg)", "phase_lag_1_deg", ""),
                 ("res. 17", "relative_residual_1", ""), ("B (N m)", "second_amplitude", ""),
                 ("varpi (rad/s)", "second_omega", "")],
}
MARKDOWN_COST = [("particles", "particles", ""), ("steps", "steps", ""), ("dt (s)", "dt_mean", ""),
                 ("neighbours", "neighbours", ""), ("CPU s", "cpu_s", ""), ("CPU ms / step", "cpu_per_step_ms", ""),
                 ("CPU s / sim s", "cpu_per_sim_s", ""), ("max compression", "max_density_error", "%"),
                 ("health failures", "health_failures", "")]
"""The columns of ``--markdown``: (header, key, how: "%" a percentage, "+%" a signed one)."""


def markdown(paths) -> str:
    """Markdown tables (one per kind of case) of the rows of the JSON files ``paths``."""
    rows = [r for path in paths for r in json.load(open(path))["rows"]]
    text = []
    for kind, cols in MARKDOWN.items():
        rs = [r for r in rows if re.match(r"[a-z]+", r["case"]).group(0) == kind]
        if not rs:
            continue
        cols = cols + MARKDOWN_COST
        text.append("| case | scheme | " + " | ".join(c[0] for c in cols) + " |")
        text.append("|---|---|" + "---|" * len(cols))
        for r in rs:
            cells = []
            for _, key, how in cols:
                v = r.get(key)
                if v is None or (isinstance(v, float) and not math.isfinite(v)):
                    cells.append("-" if not r.get("error") else "failed")
                elif how == "%":
                    cells.append(f"{100 * v:.1f} %")
                elif how == "+%":
                    cells.append(f"{100 * v:+.1f} %")
                elif isinstance(v, float):
                    cells.append(f"{v:.3g}" if abs(v) < 1e4 else f"{v:.0f}")
                else:
                    cells.append(str(v))
            text.append(f"| {r['case']} | {r['scheme']} | " + " | ".join(cells) + " |")
        text.append("")
    return "\n".join(text)


def fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--cases", default="mm20,lobovsky20,hydrostatic20", help="comma list (see above)")
    p.add_argument("--schemes", default="current,wendland_h2_a0", help="comma list of SCHEMES names, or 'all'")
    p.add_argument("--sloshing-dx", type=float, default=0.006, help="particle spacing of the sloshing runs (m)")
    p.add_argument("--periods", type=float, default=5.0, help="roll periods of a sloshing run (the first is left out)")
    p.add_argument("--hydro-t-end", type=float, default=1.0, help="length of the hydrostatic runs (s)")
    p.add_argument("--ship-dx", default="0.01,0.02", help="comma list of spacings for the ship's walls (m)")
    p.add_argument("--out", default=None, help="JSON file of the rows")
    p.add_argument("--list", action="store_true", help="print the cases and schemes and exit")
    p.add_argument("--markdown", nargs="+", default=None, metavar="JSON",
                   help="print the rows of these result files as markdown tables and exit (no run)")
    a = p.parse_args(argv)
    if a.markdown:
        print(markdown(a.markdown))
        return
    if a.list:
        print("cases:", ", ".join(CASES))
        for k, v in SCHEMES.items():
            print(f"  {k}: {v}")
        return
    schemes = list(SCHEMES) if a.schemes == "all" else [s.strip() for s in a.schemes.split(",") if s.strip()]
    for s in schemes:
        if s not in SCHEMES:
            raise SystemExit(f"--schemes: {s!r} is not one of {', '.join(SCHEMES)}")
    a.ship_dx = [float(v) for v in a.ship_dx.split(",")]
    cases = [c.strip() for c in a.cases.split(",") if c.strip()]
    for c in cases:  # refused before the first (long) run
        if c != "ship" and not re.fullmatch(r"(mm|lobovsky|hydrostatic)[0-9]+|sloshing[0-9.]+", c):
            raise SystemExit(f"--cases: {c!r} must be one of {', '.join(CASES)} (N a resolution, W rad/s)")
    rows = []
    doc = {"command": " ".join(["python", "benchmarks/scheme_compare.py", *sys.argv[1:]]),
           "device": a.device, "date": time.strftime("%Y-%m-%d"), "warpsph": ws.__version__,
           "schemes": {s: SCHEMES[s] for s in schemes}, "rows": rows}
    for case in cases:
        for s in schemes:
            start = time.perf_counter()
            r = {"case": case, "scheme": s, **run_case(case, s, a), "total_s": time.perf_counter() - start}
            rows.append(r)
            print(json.dumps({k: v for k, v in r.items() if k != "ship"}, default=fmt), flush=True)
            if a.out:
                with open(a.out, "w") as f:
                    json.dump(doc, f, indent=1, default=float)
    for r in rows:
        kind = re.match(r"[a-z]+", r["case"]).group(0)
        if kind == "ship":
            for w in r["ship"]:
                print(f"ship {r['scheme']}: dx {w['dx']} h {w['h']:.4g} support {w['support']:.4g} m, "
                      f"separating layers {w['separating_layers']}, walls changed {w['walls_changed']}")
            continue
        keys = HEADLINE[kind] + COST
        print(f"| {r['case']} | {r['scheme']} | " + " | ".join(f"{k} {fmt(r.get(k))}" for k in keys) + " |")


if __name__ == "__main__":
    main()
