"""The wave flume (warpsph.cases.waves): a coarse piston's first waves against linear theory, a
record-driven paddle against the formula it was sampled from, the command, and the checks before a run.

The flume of these tests (CPU, coarse): 0.2 m of water, T = 0.8 s (kh = 1.43, L = 0.89 m), H = 0.04 m
(2 dx at dx = 0.02 m, 10 particle layers over the depth), c0 = 10 m/s, 1.8 m long with 0.8 m of damping.
"""

import json
import math

import numpy as np
import pytest

from warpsph.cases.waves.analysis import probe_heights, probe_windows
from warpsph.cases.waves.cli import cmd_waves
from warpsph.cases.waves.scene import wave_flume
from warpsph.features.moving_walls import record
from warpsph.features.moving_walls.paddle import WaveMaker, flap, piston
from warpsph.runtime.run import run

FLUME = dict(depth=0.2, length=1.8, damping_length=0.8, c0=10.0)
PERIOD, HEIGHT = 0.8, 0.04


def test_coarse_piston_first_waves_match_linear_theory(capsys):
    # through the command, as a user runs it: three full-height periods at 2 depths from the paddle
    cmd_waves(["--maker", "piston", "--depth", "0.2", "--length", "1.8", "--damping-length", "0.8",
               "--period", str(PERIOD), "--wave-height", str(HEIGHT), "--ramp-time", str(PERIOD),
               "--probes", "0.4", "--dx", "0.02", "--c0", "10", "--t-end", "4.2", "--output-dt", "0.02", "--quiet"])
    text = capsys.readouterr().out
    out = json.loads(text[text.index("\n{") + 1:] if not text.startswith("{") else text)  # after Warp's load lines
    row = out["probes"][0]
    assert row["periods"] == 3 and row["H_linear"] == pytest.approx(HEIGHT)
    # measured 2026-12-16 (CPU) with the wave scenes' scheme (Wendland C2, h = 2 dx, alpha = 0):
    # H = 1.019 and 2 a1 = 1.006 of linear theory over these three periods (the first alone: 1.058
    # and 1.030, the ramped front's overshoot); with the package's scheme 0.916 and 0.876 over the
    # first period, its dissipation (docs/validation/waves.md). A wrong transfer function, sign or
    # paddle speed moves these by far more
    assert 0.95 < row["ratio"] < 1.06
    assert 0.97 < row["ratio1"] < 1.03
    assert out["flume"]["maker"] == "piston" and out["flume"]["wave_height"] == pytest.approx(HEIGHT)


def test_record_driven_piston_equals_the_formula_driven_one():
    # the formula's displacement sampled at 1 kHz (as a measured record would be) drives the same
    # flume: the paddle follows the same motion (to 1e-7 of its acceleration: the ramp ends on a
    # zero of the sine, so the formula's q'' has no step) and the SPH series agree to float32 rounding
    # grown over the run: measured (CPU) 6e-5 H in elevation, 4e-4 of the peak paddle force
    formula = piston(period=PERIOD, height=HEIGHT, ramp_time=PERIOD)
    motion = formula.motion(FLUME["depth"])
    ts = np.arange(0.0, 1.6 + 5e-4, 1e-3)
    recorded = WaveMaker("piston", record=record(ts, motion.evaluate(ts)[0], unit="m"))
    t_end = 1.2
    res = {}
    for key, maker in (("formula", formula), ("record", recorded)):
        scene = wave_flume(0.02, maker=maker, probes=(0.2, 0.4), **FLUME)
        res[key] = run(scene, t_end=t_end, device="cpu", output_dt=0.02, progress=False)
    a, b = res["formula"].series, res["record"].series
    np.testing.assert_allclose(b["paddle.displacement"], a["paddle.displacement"], rtol=0, atol=1e-9)
    for name in ("eta_0.2", "eta_0.4"):
        assert np.nanmax(np.abs(a[name] - FLUME["depth"])) > 0.25 * HEIGHT  # the waves have arrived
        assert np.nanmax(np.abs(a[name] - b[name])) < 1e-3 * HEIGHT, name
    force = np.abs(a["paddle.force"]).max()
    assert np.abs(a["paddle.force"] - b["paddle.force"]).max() < 3e-3 * force


def test_flume_layout_and_theory():
    scene = wave_flume(0.02, maker=flap(period=1.0, amplitude=math.radians(2.5), hinge_height=0.1), depth=0.5,
                       length=4.0, probes=(1.0, 2.0))
    p = scene.params
    names = [g.name for g in scene.wall_groups]
    assert names == ["flume", "paddle_base", "paddle"]
    assert p.maker == "flap" and p.hinge_height == 0.1
    # Biesel for a flap hinged 0.1 m above the bed: S = 2 (h - l) tan A
    assert p.stroke == pytest.approx(2 * 0.4 * math.tan(math.radians(2.5)))
    assert p.damping_x0 == pytest.approx(4.0 - 1.5 * p.wavelength)
    assert set(scene.elevation_probes) == {"eta_1", "eta_2"}
    w = probe_windows(p, 10.0)
    assert w[1.0][0] == pytest.approx(2.0 + 1.0 / p.group_velocity + 0.5)
    # the floor reaches behind the paddle's furthest retreat plus the wall layers
    paddle = next(g for g in scene.wall_groups if g.name == "paddle")
    assert scene.wall_x[:, 0].min() < scene.wall_x[paddle.start:paddle.start + paddle.count, 0].min()


def test_bad_flumes_are_refused_before_the_run(tmp_path):
    with pytest.raises(ValueError, match="below the still-water level"):
        wave_flume(0.02, maker=flap(period=1.0, height=0.03, hinge_height=0.55), depth=0.5)
    with pytest.raises(ValueError, match="must be a WaveMaker"):
        wave_flume(0.02, maker="piston")
    with pytest.raises(ValueError, match="probe at x"):
        wave_flume(0.02, maker=piston(period=1.0, height=0.03), depth=0.5, probes=(0.0,))
    t = np.linspace(0.0, 2.0, 81)
    np.savetxt(tmp_path / "short.txt", np.stack([t, 0.01 * np.sin(t)], axis=1))
    with pytest.raises(ValueError, match="ends at t = 2 s"):
        cmd_waves(["--maker", "piston", "--record", str(tmp_path / "short.txt"), "--t-end", "3", "--depth", "0.2",
                   "--length", "1.5", "--probes", "0.5", "--quiet"])


def test_rows_of_a_known_sine():
    # probe_heights on a synthetic elevation: the linear wave at its theory's height and phase lag k x
    scene = wave_flume(0.02, maker=piston(period=PERIOD, height=HEIGHT, ramp_time=PERIOD), probes=(0.4, 0.6), **FLUME)
    p = scene.params
    k = 2 * math.pi / p.wavelength
    t = np.arange(0.0, 6.0, 0.01)
    series = {f"eta_{x:g}": p.depth + 0.5 * HEIGHT * np.cos(2 * math.pi / PERIOD * t - k * x) for x in p.probes}
    rows = probe_heights(t, series, p)
    for r in rows:
        assert r["ratio"] == pytest.approx(1.0, abs=0.01) and r["ratio1"] == pytest.approx(1.0, abs=1e-6)
    lag = (rows[1]["phase"] - rows[0]["phase"]) % (2 * math.pi)  # eta = a cos(w t - k x): phase k x
    assert lag == pytest.approx(k * 0.2, abs=1e-6)



def test_standing_wave_tank_starts_with_the_linear_potential_flow():
    from warpsph.cases.waves.standing import standing_wave_tank

    scene = standing_wave_tank(0.04, period=1.0, depth=0.5, amplitude=0.02)
    p = scene.params
    assert p.length == pytest.approx(math.pi / p.k) and p.omega == pytest.approx(2 * math.pi)
    # the surface's vertical speed is a w cos(k x) (eta = a cos(k x) sin(w t)); u vanishes at the walls
    top = scene.fluid_x[:, 1] > p.depth - 0.04
    y, x = scene.fluid_x[top, 1], scene.fluid_x[top, 0]
    v_surface = scene.fluid_v[top, 1] * math.sinh(p.k * p.depth) / np.sinh(p.k * y)
    np.testing.assert_allclose(v_surface, p.amplitude * p.omega * np.cos(p.k * x), rtol=1e-9, atol=1e-12)
    # no flow through the walls: u small beside the end walls, v beside the bed
    u, v = scene.fluid_v[:, 0], scene.fluid_v[:, 1]
    near_end = (scene.fluid_x[:, 0] < 0.04) | (scene.fluid_x[:, 0] > p.length - 0.04)
    assert np.abs(u[near_end]).max() < 0.1 * np.abs(u).max()
    assert np.abs(v[scene.fluid_x[:, 1] < 0.04]).max() < 0.1 * np.abs(v).max()
    assert 1e-3 < p.laminar_rate < 4e-3


def test_a_standing_wave_tank_of_a_given_length_is_the_sloshing_tanks_first_mode():
    # the paper's anti-roll tank at rest (64 cm, 3 cm of water): its first mode's frequency is the one
    # the sloshing study calls natural (2.65 rad/s), and the laminar rate that of the formula at that length
    from warpsph.analysis.waves import standing_wave_damping
    from warpsph.cases.sloshing.scene import natural_frequency
    from warpsph.cases.waves.standing import standing_wave_tank

    scene = standing_wave_tank(0.006, period=None, length=0.64, depth=0.03, amplitude=0.003, wall_height=0.14)
    p = scene.params
    assert p.length == 0.64 and p.k == pytest.approx(math.pi / 0.64)
    assert p.omega == pytest.approx(natural_frequency(0.64, 0.03), rel=1e-12)
    assert p.laminar_rate == pytest.approx(standing_wave_damping(0.64, 0.03, nu=1e-6), rel=1e-9)
    assert scene.wall_x[:, 1].max() > 0.14 - 1e-9  # the walls stand as high as asked
    with pytest.raises(ValueError, match="not both"):
        standing_wave_tank(0.006, period=1.0, length=0.64)
    with pytest.raises(ValueError, match="wall_height"):
        standing_wave_tank(0.006, period=None, length=0.64, depth=0.03, amplitude=0.003, wall_height=0.031)


@pytest.mark.parametrize("dx", [0.02, 0.04])
def test_the_experiments_flumes_fill_their_depth_from_the_bed(dx):
    # the lattice's rows fit the depth (0.31 m at dx = 0.02 m: 16 rows of 0.019375 m), so the first
    # lies 0.484 dx up: kept, not dropped as by a half-dx test, which left a row's gap under the water
    from warpsph.cases.waves.experiments import ciemito_flume, hadzic_flume
    for make in (ciemito_flume, hadzic_flume):
        scene = make(dx)
        scene = scene[0] if isinstance(scene, tuple) else scene
        flat = scene.fluid_x[:, 0] < 1.0
        lowest = scene.fluid_x[flat, 1].min() / dx
        assert 0.45 < lowest < 0.55, (make.__name__, lowest)
    # over the beach too: each column's first particle half a row off the slope (a staircase cut of
    # one lattice left it 0.55 to 1.44 dx off, and the rows fell into the gaps at the start)
    scene = hadzic_flume(dx)
    scene = scene[0] if isinstance(scene, tuple) else scene
    x, y = scene.fluid_x[:, 0], scene.fluid_x[:, 1]
    for xc in np.unique(x[(x > 4.2) & (x < 6.0)]):
        bed = 0.1 * (xc - 4.0)
        gap = (y[x == xc].min() - bed) / dx
        assert 0.42 < gap < 0.58, (xc, gap)
