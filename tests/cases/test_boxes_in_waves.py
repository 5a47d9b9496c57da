"""Floating boxes in waves (warpsph.cases.waves.boxes, issue 14 items 3 and 7), coarse, CPU.

- the two scenes build with the READMEs' boxes (mass, draft, inertia, G) and the paddles they name;
- the Ren box's free heave in still water: its natural period against hydrostatics with an added
  mass in a band derived below;
- a coarse, short Ren flume: the box heaves at the wave period, by about the wave's amplitude.
"""

import math

import numpy as np
import pytest
from scipy.optimize import curve_fit

from warpsph.cases.waves.boxes import (BOXES, BoxInWavesParams, box_constants, box_in_still_water, compare,
                                       hadzic_box_flume, harmonic_fit, measured_motions, ren2015_box_flume)
from warpsph.cases.waves.cli import cmd_waves_box
from warpsph.runtime.run import run


def _box_group(scene):
    return next(g for g in scene.wall_groups if g.name == "box")


@pytest.mark.parametrize("make, dx, box, cog, maker",
                         [(ren2015_box_flume, 0.05, "ren", (1.8, 0.40), "piston"),
                          (hadzic_box_flume, 0.025, "hadzic", (2.11, 0.40 - 0.034 + 0.025), "flap")],
                         ids=["ren", "hadzic"])
def test_scene_builds_the_readme_box(make, dx, box, cog, maker):
    scene = make(dx)
    p = scene.params
    # README: Ren 30 kg/m, draft 0.10 m, inertia 0.325 kg m^2/m; Hadzic 3.4 kg/m, draft 0.034 m
    expected = {"ren": (30.0, 0.10, 0.325), "hadzic": (3.4, 0.034, 3.4 * (0.1**2 + 0.05**2) / 12)}[box]
    assert (p.mass, p.draft, p.inertia) == pytest.approx(expected, rel=1e-12)
    assert p.cog0 == pytest.approx(cog) and p.maker == maker
    body = next(s for s in scene.components if s.factory == "RigidBodies").kwargs["bodies"][0]
    assert body["mass"] == pytest.approx(p.mass) and body["inertia"] == pytest.approx(p.inertia)
    assert tuple(body["free"]) == (1.0, 1.0, 1.0) and body["primary"]
    # the box is filled with particles and holds no water: no fluid within its outline
    g = _box_group(scene)
    bx = scene.wall_x[g.start:g.start + g.count, :2]
    w, hgt = BOXES[box]["width"], BOXES[box]["height"]
    keel = p.depth - p.draft
    assert bx[:, 0].min() > cog[0] - w / 2 and bx[:, 0].max() < cog[0] + w / 2
    assert bx[:, 1].min() > keel and bx[:, 1].max() < keel + hgt
    fx = scene.fluid_x[:, :2]
    inside = (np.abs(fx[:, 0] - cog[0]) < w / 2) & (fx[:, 1] > keel) & (fx[:, 1] < keel + hgt)
    assert not inside.any()
    # the water reaches the keel (within the lattice's 1.5 dx) and the still-water level beside the box
    below = np.abs(fx[:, 0] - cog[0]) < w / 2
    assert keel - 1.5 * dx < fx[below, 1].max() < keel
    beside = (np.abs(fx[:, 0] - cog[0]) > w / 2 + dx) & (np.abs(fx[:, 0] - cog[0]) < w / 2 + 4 * dx)
    assert fx[beside, 1].max() == pytest.approx(p.depth - 0.5 * dx, abs=0.01 * dx)


def test_the_ren_flume_without_its_box_is_the_same_flume_with_the_water_filled_in():
    # the waves the box meets (benchmarks/ren_incident_wave.py): no body, a gauge at the box's x, the same
    # walls and paddle, and the box's displaced water (0.30 m x 0.10 m draft) there instead
    dx = 0.05
    with_box, without = ren2015_box_flume(dx), ren2015_box_flume(dx, box=False)
    assert not any(s.factory == "RigidBodies" for s in without.components)
    assert without.params.gauges == {"G1": 1.0, "GB": 1.8, "G3": 3.0}
    assert without.params.cog0 == with_box.params.cog0 and without.params.mass == with_box.params.mass
    flume = [g for g in with_box.wall_groups if g.name != "box"]
    assert sum(g.count for g in flume) == without.n_wall
    # the hole's lattice sites: 6 columns of 2 rows at dx = 0.05 m
    assert without.n_fluid - with_box.n_fluid == round(0.30 / dx) * round(0.10 / dx)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="dx"):
        hadzic_box_flume(0.03)
    with pytest.raises(ValueError, match="relative_density"):
        box_constants(0.1, 0.05, 1.2)
    with pytest.raises(ValueError, match="heave0"):
        box_in_still_water(0.025, heave0=0.15)
    # the command refuses an end time before the record's window, before building anything
    with pytest.raises(ValueError, match="t-end"):
        cmd_waves_box(["--experiment", "hadzic", "--t-end", "5", "--quiet"])


def test_box_heave_natural_period_against_hydrostatics():
    # The Ren box (B = 0.30 m, T = 0.10 m, 30 kg/m) released 2 cm above its Archimedes draft in 0.4 m of
    # still water, dx = 0.025 m (4 layers over the draft), damping zones at both ends.
    # Hydrostatics: the heave stiffness rho g B, so T_n = 2 pi sqrt((m + a33) / (rho g B)), T_dry = 0.634 s
    # without added mass. The band for a33 (derived, not measured here): a lower bound of half the
    # displaced mass rho B T and an upper one of twice it. Above: the infinite-frequency (double-body)
    # value, half the added mass of a 0.3 x 0.2 m rectangle moving broadside in open water, C_A = 1.45
    # times rho pi (B/2)^2 (tabulated added masses of rectangles, side ratio 0.67), is 1.7 rho B T; 2D
    # heave added masses of boxes near omega^2 B / 2g = 0.7 lie below it (hypothesis from strip-theory
    # curves, not computed here), and a wrong stiffness or mass (a factor 1.5) leaves the band.
    # Measured 2026-12-16 (CPU): T_n = 0.935 s (a33 = 1.17 rho B T), zeta = 0.14, equilibrium -19.7 mm; over
    # 1.8 s instead of 2 (2026-12-19): T_n = 0.937 s, equilibrium -19.8 mm.
    heave0 = 0.02
    scene = box_in_still_water(0.025, box="ren", heave0=heave0)
    p = scene.params
    assert p.heave_period_dry == pytest.approx(2 * math.pi * math.sqrt(30.0 / (1000 * 9.81 * 0.30)))
    res = run(scene, t_end=1.8, output_dt=0.01, device="cpu", progress=False)
    t, y = res.times, res.series["heave"]

    def damped(t, c, a, gamma, omega, phase):
        return c + a * np.exp(-gamma * t) * np.cos(omega * t + phase)

    (c, a, gamma, omega, _), _ = curve_fit(damped, t, y, p0=(-heave0, heave0, 1.0, 7.0, 0.0))
    period = 2 * math.pi / math.hypot(omega, gamma)
    low, high = p.heave_period_dry * math.sqrt(1.5), p.heave_period_dry * math.sqrt(3.0)
    assert low < period < high, (period, low, high)
    # it settles where Archimedes says (heave -heave0), and it falls straight: no sway, no roll
    assert c == pytest.approx(-heave0, abs=0.1 * heave0)
    assert gamma > 0
    assert np.abs(res.series["sway"]).max() < 0.01 * scene.dx and np.abs(res.series["roll"]).max() < 1e-3


def test_coarse_ren_box_heaves_at_the_wave_period():
    # dx = 0.05 m (2 layers over the draft, H = 2 dx): the first four periods at the box (1.8 m from the
    # piston; the waves reach it after about 1.5 s). Heave over 2.0..4.4 s (two periods).
    # At this resolution a fluid particle under the rising keel crosses into the box (t = 2.6 s, as at dx
    # 0.04 and 0.03 m in the benchmark): the run counts its health failures instead of stopping. (With
    # wall_pressure_floor=0 the same run had none: the Adami extrapolation's suction under the keel is
    # the suspect; docs/validation/experiments.md (boxes in waves).)
    scene = ren2015_box_flume(0.05)
    res = run(scene, t_end=4.4, output_dt=0.02, device="cpu", progress=False, health="count")
    t, y = res.times, res.series["heave"]
    m = t >= 2.0
    # the period: the best of a scan of single-harmonic fits (the heave's own period, not imposed)
    periods = np.arange(0.8, 1.8, 0.01)
    resid = [harmonic_fit(t[m], y[m], T, harmonics=1)["rms_residual"] for T in periods]
    best = periods[int(np.argmin(resid))]
    assert best == pytest.approx(1.2, rel=0.1)
    fit = harmonic_fit(t[m], y[m], 1.2)
    # the measured first harmonic over 3..9 s is 39 mm (README record); long waves (L = 1.9 m, 6 box widths)
    # lift a box of natural period 0.9 s by about their amplitude, 50 mm: between half and 1.5 times it
    tm, hm = measured_motions("ren")["heave"]
    measured = harmonic_fit(tm[tm > 3.0], hm[tm > 3.0], 1.2)["amplitude"]
    assert 0.5 * measured < fit["amplitude"] < 1.5 * measured, (fit["amplitude"], measured)
    # compare() fits the same harmonics on the record's own window (its samples within 2.0..4.4 s)
    rows = {r["motion"]: r for r in compare(res.times, res.series, scene.params, window=(2.0, 4.4))}
    grid = np.arange(*rows["heave"]["window"], 0.005)
    assert rows["heave"]["amplitude_sim"] == pytest.approx(harmonic_fit(grid, np.interp(grid, t, y), 1.2)["amplitude"],
                                                           rel=1e-9)


def test_harmonic_fit_and_compare_on_known_signals():
    # a drifting surge with a first and second harmonic: the fit returns what made it
    t = np.arange(2.0, 9.0, 0.01)
    w = 2 * math.pi / 1.2
    y = 0.3 + 0.1 * (t - 0.5 * (t[0] + t[-1])) + 0.04 * np.cos(w * t - 0.7) + 0.005 * np.cos(2 * w * t)
    f = harmonic_fit(t, y, 1.2)
    assert (f["mean"], f["drift_rate"], f["amplitude"], f["phase"], f["amplitude2"]) == pytest.approx(
        (0.3, 0.1, 0.04, 0.7, 0.005), abs=1e-9)
    # the Hadzic records compared with themselves (sampled at 0.01 s): ratios 1, no lag, near-zero error;
    # and the roll negated (the other sign convention) correlates at -1
    m = measured_motions("hadzic")
    ts = np.arange(0.0, 8.2, 0.01)
    series = {"sway": np.interp(ts, *m["sway"]), "heave": np.interp(ts, *m["heave"]),
              "roll": np.interp(ts, *m["roll"]), "eta_1.16": np.interp(ts, *m["N1"]) + 0.4,
              "eta_2.66": np.interp(ts, *m["N2"]) + 0.4}
    params = BoxInWavesParams(
        experiment="hadzic", maker="flap", depth=0.4, x_offset=0.0, gauges={"N1": 1.16, "N2": 2.66},
        period=math.nan, wave_height=math.nan, record_end=10.9, box_width=0.1, box_height=0.05,
        relative_density=0.68, mass=3.4, inertia=3.54e-3, kg=0.025, draft=0.034, cog0=(2.11, 0.391), gm=0.0165,
        heave_period_dry=0.37, roll_period_dry=0.5)
    rows = {r["motion"]: r for r in compare(ts, series, params)}
    assert set(rows) == {"N1", "N2", "heave", "roll", "sway"}
    for r in rows.values():
        assert r["rms_ratio"] == pytest.approx(1.0, abs=0.01) and abs(r["lag"]) <= 0.02 + 1e-9 and r["error"] < 0.06
    flipped = {r["motion"]: r for r in compare(ts, series, params, roll_sign=-1.0)}
    assert flipped["roll"]["correlation"] < -0.99
