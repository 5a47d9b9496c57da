"""What drains the waves: the decay of a standing wave in a closed tank, one scheme change at a time.

    python benchmarks/waves_decay.py --dx 0.04,0.03 --variants base,alpha0,wendland --device cpu --out decay.json
    python benchmarks/waves_decay.py --list

The tank of ``warpsph standing-wave`` (:func:`warpsph.cases.waves.standing.standing_wave_tank`:
the first mode for T = 1 s in 0.5 m of water, 23 mm, started flat with the potential-flow
velocities). Each variant changes the physics or the run options of the base scheme (the package's
default with c0 = 30 m/s, the issue's set-up) in one place (see ``VARIANTS``). Per run:

- gamma (1/s): the amplitude decay of a e^(-gamma t) sin(w t + p) + c fitted at x = L/8 and 7L/8;
- gamma_E (1/s): half the decay rate of the mechanical energy KE + PE - PE(0) (the fluid's totals
  ``kinetic_energy``, ``potential_energy``), averaged over each period: it measures the same loss
  without the probes (a probe that misreads the surface changes gamma, not gamma_E);
- gamma_mode1 (1/s): the same fit to the first mode's amplitude, the elevation of 16 probes
  projected on cos(pi x / L); a2/a1: the second mode's rms over the last period over the first's
  (energy passed to other modes);
- noise: the share of the final kinetic energy that the tank's first 8 potential-flow modes do not
  hold (particle-scale disorder);
- the frequency error against linear theory, steps, wall time.

Prints one line per run and writes the rows as JSON (``--out``). On a GPU give ``--device cuda:0``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from warpsph.cases.waves.standing import decay, standing_wave_tank
from warpsph.errors import SimulationError
from warpsph.runtime.provenance import provenance, read_result, write_result
from warpsph.runtime.run import run

PACKAGE_SCHEME = dict(kernel="cubic_spline", h_factor=1.3, alpha=0.01)
"""The package's default scheme, named: the wave scenes default to another (``warpsph.cases.waves.scheme``)."""

BASE = dict(c0=30.0, **PACKAGE_SCHEME)
"""The base scheme: the package's defaults (cubic spline, h = 1.3 dx, delta = 0.1, alpha = 0.01,
Morris mu = 1e-3 Pa s, Adami walls) with the issue's c0."""

VARIANTS = {
    "base": ({}, {}),
    "alpha0": (dict(alpha=0.0), {}),
    "alpha0.02": (dict(alpha=0.02), {}),
    "delta0.02": (dict(delta=0.02), {}),
    "delta0": (dict(delta=0.0), {}),
    "alpha0_delta0.02": (dict(alpha=0.0, delta=0.02), {}),
    "paper": (dict(alpha=0.0, delta=0.0), {}),
    "mu0": (dict(mu=0.0), {}),
    "alpha0_mu0": (dict(alpha=0.0, mu=0.0), {}),
    "c0_60": (dict(c0=60.0), {}),
    "c0_15": (dict(c0=15.0), {}),
    "h1.5": (dict(h_factor=1.5), {}),
    "h2.0": (dict(h_factor=2.0), {}),
    "wendland": (dict(kernel="wendland_c2"), {}),
    "wendland_h2.0": (dict(kernel="wendland_c2", h_factor=2.0), {}),
    "wendland_h2.0_alpha0": (dict(kernel="wendland_c2", h_factor=2.0, alpha=0.0), {}),
    # the middle candidates of the default-scheme choice (docs/validation/waves.md, "Choosing the
    # default scheme"): a narrower support, 3 (h = 1.5 dx) or 3.4 dx (1.7 dx) instead of 4 dx
    "wendland_h1.5_alpha0": (dict(kernel="wendland_c2", h_factor=1.5, alpha=0.0), {}),
    "wendland_h1.7_alpha0": (dict(kernel="wendland_c2", h_factor=1.7, alpha=0.0), {}),
    "wendland_h2.0_alpha0_mu0": (dict(kernel="wendland_c2", h_factor=2.0, alpha=0.0, mu=0.0), {}),
    "wendland_h2.0_alpha0_delta0.02": (dict(kernel="wendland_c2", h_factor=2.0, alpha=0.0, delta=0.02), {}),
    "h2.0_alpha0": (dict(h_factor=2.0, alpha=0.0), {}),
    "cfl0.1": ({}, dict(cfl=0.1)),
    "alpha0_cfl0.1": (dict(alpha=0.0), dict(cfl=0.1)),
    "tait": (dict(eos="tait"), {}),
    "dynamic_walls": (dict(boundary="dynamic"), {}),
}
"""name: (physics changes on BASE, run-option changes)."""


def energy_decay(times, series, *, period: float, t_start: float = 0.0) -> float:
    """Half the decay rate (1/s) of the mechanical energy KE + PE - PE(0), from its per-period means
    (the exchange between KE and PE averages out over a period). NaN with fewer than two periods."""
    t = np.asarray(times, dtype=float)
    e = np.asarray(series["kinetic_energy"], float) + np.asarray(series["potential_energy"], float)
    e = e - e[0] + series["kinetic_energy"][0]  # PE(0) is the still water's; the wave's energy starts as KE
    n = int(math.floor((t[-1] - t_start) / period + 1e-9))
    if n < 2:
        return float("nan")
    mids, means = [], []
    for j in range(n):
        m = (t >= t_start + j * period) & (t < t_start + (j + 1) * period)
        mids.append(t_start + (j + 0.5) * period)
        means.append(np.mean(e[m]))
    means = np.array(means)
    if np.any(means <= 0):
        return float("nan")
    return float(-0.5 * np.polyfit(mids, np.log(means), 1)[0])


MODAL_PROBES = 16
"""Elevation probes spread evenly along the tank for the modal projection (:func:`mode_amplitudes`)."""


def mode_amplitudes(series, prm, *, modes=(1, 2, 3, 4)) -> dict[int, np.ndarray]:
    """{n: a_n(t)} (m): the elevation's projection (2/L) int eta cos(n pi x / L) dx on the tank's
    standing modes, by the midpoint rule over the evenly spread probes. Each probe's reading at t = 0
    (a flat surface) is taken off: next to the walls the probes read a few mm low."""
    L = prm.length
    xs = [(j + 0.5) * L / MODAL_PROBES for j in range(MODAL_PROBES)]
    eta = np.stack([np.asarray(series[f"eta_{x:.4g}"], float) for x in xs])
    eta = eta - eta[:, :1]
    out = {}
    for n in modes:
        w = 2.0 * np.cos(n * math.pi * np.array(xs) / L) / MODAL_PROBES
        out[n] = w @ eta
    return out


def fit_decay(t, a, omega_guess: float, amp_guess: float) -> tuple[float, float]:
    """(gamma 1/s, omega rad/s) of a e^(-gamma t) sin(w t + p) + c fitted to a(t)."""
    from scipy.optimize import curve_fit

    def model(tt, A, gamma, w, p, c):
        return A * np.exp(-gamma * tt) * np.sin(w * tt + p) + c

    (A, gamma, w, p, c), _ = curve_fit(model, t, a, p0=(amp_guess, 0.1, omega_guess, 0.0, 0.0), maxfev=20000)
    return float(gamma), float(w)


def velocity_noise(res, prm) -> float:
    """Fraction of the fluid's final kinetic energy that the smooth potential flows of the tank's
    first 8 modes (and a uniform drift) do not hold: the particle-scale disorder's share."""
    kind = res.particles["kind"]
    x = res.particles["x"][kind == 0]
    v = res.particles["v"][kind == 0]
    cols = [np.concatenate([np.ones(len(x)), np.zeros(len(x))]), np.concatenate([np.zeros(len(x)), np.ones(len(x))])]
    for n in range(1, 9):
        k = n * math.pi / prm.length
        # grad of cosh(k y) cos(k x) / cosh(k h), the closed tank's n-th mode (no flow through the walls)
        s = 1.0 / math.cosh(k * prm.depth)
        cols.append(np.concatenate([-k * s * np.cosh(k * x[:, 1]) * np.sin(k * x[:, 0]),
                                    k * s * np.sinh(k * x[:, 1]) * np.cos(k * x[:, 0])]))
    A = np.stack(cols, axis=1)
    b = np.concatenate([v[:, 0], v[:, 1]])
    c, *_ = np.linalg.lstsq(A, b, rcond=None)
    resid = b - A @ c
    return float(np.sum(resid**2) / max(np.sum(b**2), 1e-300))


def anti_roll_tank_physics(dx: float) -> dict:
    """The physics the sloshing tank (:func:`warpsph.cases.sloshing.scene.sloshing_tank`) runs with at its
    natural frequency, spelled out: the package's scheme, the tank's speed of sound (its c0 at
    omega_n), its wall pressure floor and contact floor."""
    from warpsph.cases.sloshing.scene import natural_frequency, sloshing_tank

    omega_n = natural_frequency(ANTI_ROLL["length"], ANTI_ROLL["depth"])
    scene = sloshing_tank(omega_n, dx, length=ANTI_ROLL["length"], height=ANTI_ROLL["wall_height"],
                          fill=ANTI_ROLL["depth"])
    return dict(PACKAGE_SCHEME, c0=float(scene.c0), wall_pressure_floor=scene.params.wall_pressure_floor,
                fluid_wall_repulsion=float(scene.physics.fluid_wall_repulsion))


ANTI_ROLL = dict(period=None, length=0.64, depth=0.03, wall_height=0.14, amplitude=0.003)
"""``--case anti-roll``: the paper's anti-roll tank at rest (64 cm long, 3 cm of water, 14 cm high), its
first sloshing mode started at a = 3 mm (a / h = 0.1; linear period 2.37 s). Shallow (kh = 0.15): the
Stokes layer on the bed dominates the laminar rate (0.019 1/s), and at this amplitude the mode also
passes energy to its harmonics (Ursell number a L^2 / h^3 = 46), which is physics, not loss: the
mode's decay is an upper bound on the scheme's dissipation, the same for both schemes."""


def run_variant(name: str, dx: float, *, device: str, t_end: float | None, case: str = "standing") -> dict:
    """One standing-wave run of variant ``name``: ``case`` "standing" (the deep tank of
    ``warpsph standing-wave``, c0 = 30 m/s, the base scheme) or "anti-roll" (:data:`ANTI_ROLL`, the
    sloshing tank's own physics, :func:`anti_roll_tank_physics`). ``t_end`` None: 3 s for the deep tank,
    four periods for the anti-roll tank."""
    physics, run_opts = VARIANTS[name]
    if case == "anti-roll":
        geometry = {k: v for k, v in ANTI_ROLL.items()}
        kw = {**anti_roll_tank_physics(dx), **physics}
    else:
        geometry = dict(period=1.0)
        kw = {**BASE, **physics}
    tank = standing_wave_tank(dx, **geometry, **kw)
    L = tank.params.length
    period = 2.0 * math.pi / tank.params.omega
    if t_end is None:
        t_end = 4.0 * period if case == "anti-roll" else 3.0
    probes = tank.params.probes + tuple((j + 0.5) * L / MODAL_PROBES for j in range(MODAL_PROBES))
    scene = standing_wave_tank(dx, probes=probes, **geometry, **kw)
    prm = scene.params
    row = dict(case=case, variant=name, dx=dx, physics=kw, run=run_opts, fluid=scene.n_fluid, h=scene.h,
               c0=scene.c0, layers=prm.depth / dx, device=device, t_end=t_end, length=L, depth=prm.depth,
               amplitude=prm.amplitude, omega_linear=prm.omega)
    t0 = time.perf_counter()
    try:
        res = run(scene, t_end=t_end, output_dt=period / 40.0, device=device, **run_opts)
    except SimulationError as exc:
        row.update(failed=str(exc).splitlines()[0], wall_s=time.perf_counter() - t0)
        return row
    fit = decay(res.times, res.series, dataclasses.replace(prm, probes=prm.probes[:2]))
    modes = mode_amplitudes(res.series, prm)
    gamma1, omega1 = fit_decay(res.times, modes[1], prm.omega, prm.amplitude)
    late = res.times > res.times[-1] - period
    row.update(gamma_mode1=gamma1, omega_error_mode1=omega1 / prm.omega - 1.0,
               mode_rms_last_period={n: float(np.sqrt(np.mean(a[late] ** 2))) for n, a in modes.items()},
               noise_ke_fraction=velocity_noise(res, prm),
               ke_final=float(res.series["kinetic_energy"][-1]), ke_start=float(res.series["kinetic_energy"][0]))
    row.update(gamma=fit["gamma"], gamma_probes=[r["gamma"] for r in fit["probes"].values()],
               omega_error=fit["omega"] / prm.omega - 1.0, gamma_E=energy_decay(res.times, res.series, period=period),
               laminar=prm.laminar_rate, steps=res.stats["steps"], wall_s=res.stats["wall_seconds"],
               device_name=res.stats["device"], health=res.stats.get("health"))
    if case == "anti-roll":
        # the first mode's amplitude over time, for a later look at the decay's shape (a few hundred samples)
        row.update(series=dict(t=[float(v) for v in res.times], a1=[float(v) for v in modes[1]],
                               a2=[float(v) for v in modes[2]]), provenance=res.provenance)
    return row


FLUMES = {
    # the paper's flume (docs/validation/ballast.md): flap hinged on the bed, 0.5 m of water, T = 1 s, 2.5 deg
    "paper": dict(maker=("flap", dict(period=1.0, amplitude=math.radians(2.5))), depth=0.5, length=6.0,
                  probes=(1.0, 2.0, 3.0), t_end=8.0),
    # the coarse piston flume of docs/validation/waves.md (CPU): 0.3 m of water, T = 1 s, H = 0.04 m
    "coarse": dict(maker=("piston", dict(period=1.0, height=0.04)), depth=0.3, length=4.0,
                   probes=(0.5, 1.0, 1.5), t_end=6.0),
}
"""Progressive-wave flumes of ``--case flume-paper`` / ``flume-coarse``; c0 is the flume's default
(10 sqrt(g h)) unless a variant sets it."""


def run_flume(flume: str, name: str, dx: float, *, device: str, t_end: float | None = None) -> dict:
    """One flume run of variant ``name``: H / H_linear per probe (before reflections) and the slope
    of ln H along the probes (1/m)."""
    from warpsph.cases.waves.analysis import height_decay, probe_heights
    from warpsph.cases.waves.scene import wave_flume
    from warpsph.features.moving_walls.paddle import WaveMaker

    f = FLUMES[flume]
    physics, run_opts = VARIANTS[name]
    kind, mk = f["maker"]
    maker = WaveMaker(kind, **mk)
    physics = {**PACKAGE_SCHEME, **physics}  # variants change the package's scheme, as for the standing wave
    scene = wave_flume(dx, maker=maker, depth=f["depth"], length=f["length"], probes=f["probes"], **physics)
    t_end = f["t_end"] if t_end is None else t_end
    row = dict(case=f"flume-{flume}", variant=name, dx=dx, physics=physics, run=run_opts, fluid=scene.n_fluid,
               h=scene.h, c0=scene.c0, layers=f["depth"] / dx, device=device, t_end=t_end)
    try:
        res = run(scene, t_end=t_end, output_dt=maker.period / 40.0, device=device, **run_opts)
    except SimulationError as exc:
        row.update(failed=str(exc).splitlines()[0])
        return row
    rows = probe_heights(res.times, res.series, scene.params, t_end=t_end)
    row.update(probes=rows, height_decay_per_m=height_decay(rows), steps=res.stats["steps"],
               wall_s=res.stats["wall_seconds"], device_name=res.stats["device"])
    return row


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dx", default="0.04", help="comma list of particle spacings (m)")
    p.add_argument("--variants", default="base,alpha0", help="comma list of VARIANTS names, or 'all'")
    p.add_argument("--t-end", type=float, default=None, help="run length (s; default 3 s for the standing wave, "
                   "four periods for the anti-roll tank, a flume's own)")
    p.add_argument("--device", default="cpu")
    p.add_argument("--out", default=None, help="JSON file of the rows; with --case anti-roll a folder, one result "
                   "file (with provenance) per run, anti_roll_<variant>_dx<dx>.json, the runs already there skipped")
    p.add_argument("--list", action="store_true", help="print the variants and exit")
    p.add_argument("--case", default="standing", choices=["standing", "anti-roll", "flume-paper", "flume-coarse"],
                   help="standing wave in the deep tank (default), the paper's anti-roll tank at rest (ANTI_ROLL), "
                   "or a progressive wave along a flume (FLUMES)")
    a = p.parse_args(argv)
    if a.list:
        for k, (ph, ro) in VARIANTS.items():
            print(f"{k:24s} physics {ph} run {ro}")
        return
    names = list(VARIANTS) if a.variants == "all" else [v for v in a.variants.split(",") if v]
    for n in names:
        if n not in VARIANTS:
            sys.exit(f"unknown variant {n!r}; --list shows them")
    rows = []
    if a.case.startswith("flume-"):
        flume = a.case.split("-")[1]
        print(f"{'variant':24s} {'dx':>6s} {'fluid':>6s}  H/H_linear per probe   dlnH/dx  steps  wall s", flush=True)
        for dx in (float(v) for v in a.dx.split(",")):
            for n in names:
                r = run_flume(flume, n, dx, device=a.device, t_end=a.t_end)
                rows.append(r)
                if "failed" in r:
                    print(f"{n:24s} {dx:6.3f} {r['fluid']:6d}  failed: {r['failed'][:60]}", flush=True)
                else:
                    ratios = " ".join(f"{p['ratio']:.3f}" for p in r["probes"])
                    print(f"{n:24s} {dx:6.3f} {r['fluid']:6d}  {ratios:22s} {r['height_decay_per_m']:+7.3f} "
                          f"{r['steps']:6d} {r['wall_s']:7.1f}", flush=True)
                if a.out:
                    with open(a.out, "w") as f:
                        json.dump(rows, f, indent=1)
        return
    print(f"{'variant':24s} {'dx':>6s} {'fluid':>6s} {'gamma':>7s} {'g_mode1':>7s} {'gamma_E':>7s} {'w err':>7s} "
          f"{'a2/a1':>6s} {'noise':>6s} {'steps':>6s} {'wall s':>7s}", flush=True)
    if a.t_end is not None and a.t_end <= 0:
        p.error(f"--t-end {a.t_end} must be positive (s)")
    for dx in (float(v) for v in a.dx.split(",")):
        for n in names:
            path = Path(a.out) / f"anti_roll_{n}_dx{dx:g}.json" if a.case == "anti-roll" and a.out else None
            if path is not None and read_result(path) is not None:
                print(f"{n:24s} {dx:6.3f} done already: {path}", flush=True)
                continue
            r = run_variant(n, dx, device=a.device, t_end=a.t_end, case=a.case)
            if path is not None:
                prov = r.pop("provenance", None) or provenance(device=a.device, command=sys.argv)
                write_result(path, r, provenance=prov)
            rows.append(r)
            if "failed" in r:
                print(f"{n:24s} {dx:6.3f} {r['fluid']:6d}  failed: {r['failed'][:60]}", flush=True)
            else:
                m = r["mode_rms_last_period"]
                print(f"{n:24s} {dx:6.3f} {r['fluid']:6d} {r['gamma']:7.3f} {r['gamma_mode1']:7.3f} "
                      f"{r['gamma_E']:7.3f} {100 * r['omega_error']:+6.1f}% {m[2] / m[1]:6.3f} "
                      f"{r['noise_ke_fraction']:6.3f} {r['steps']:6d} {r['wall_s']:7.1f}", flush=True)
            if a.out and a.case != "anti-roll":
                with open(a.out, "w") as f:
                    json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
