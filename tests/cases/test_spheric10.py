"""SPHERIC 10 (sloshing impact): the tank follows the measured roll record with its sign, the sensor
rides on the left wall, bad input is refused before a run; the impact analysis on the record itself."""

import math

import numpy as np
import pytest

import warpsph as ws
from warpsph.cases.impact.analysis import compare, find_impacts, ringing_filter
from warpsph.cases.impact.scene import (IMPACTS, RECORD_SIGN, TC10, measured_pressure, measured_roll,
                                        sloshing_spheric_tc10)
from warpsph.cases.impact.series import face_points


def test_record_driven_roll_equals_the_record():
    # a short coarse run: the walls on the device and the roll series follow the record's samples
    scene = sloshing_spheric_tc10(0.03, t_end=0.5)
    res = ws.run(scene, t_end=0.5, device="cpu", output_dt=0.01, progress=False)
    t_rec, roll_rec = measured_roll()
    # output times fall on the record's 1 ms samples, which the interpolating spline passes through
    np.testing.assert_allclose(res.series["roll"], np.interp(res.times, t_rec, roll_rec), atol=1e-9)
    np.testing.assert_allclose(res.series["tank.angle"], RECORD_SIGN * res.series["roll"], atol=1e-12)
    # the wall particles at t_end are the scene's turned about the axis by the record's angle there
    wall = res.particles["kind"] == 1
    x_end = res.particles["x"][wall][:, :2]
    th = RECORD_SIGN * float(np.interp(0.5, t_rec, roll_rec))
    c, s = math.cos(th), math.sin(th)
    x0 = scene.wall_x[:, :2]
    turned = np.stack([c * x0[:, 0] - s * x0[:, 1], s * x0[:, 0] + c * x0[:, 1]], axis=1)
    np.testing.assert_allclose(x_end, turned, atol=2e-6)
    # the sign: at 0.5 s the record is +3.77 deg and the left wall (sensor 1's) is lowered, as the
    # measured pressure says (RECORD_SIGN); the README's reading would raise it
    assert roll_rec[500] > math.radians(3.5)
    left = x0[:, 0] < -0.5 * TC10["length"]
    drop = math.sin(math.radians(3.5)) * 0.5 * TC10["length"]
    assert x0[left, 1].mean() - x_end[left, 1].mean() > 0.9 * drop
    # the sensor rides on the left wall: its centre stays on the turned face
    p = face_points(scene.params.sensor_centre, 0.0, 1, th)[0, :2]
    np.testing.assert_allclose(p, [c * -0.45 - s * 0.093, s * -0.45 + c * 0.093], atol=1e-12)


def test_record_shorter_than_t_end_is_refused(tmp_path):
    t, roll = measured_roll()
    short = tmp_path / "short_roll.txt"
    keep = t <= 3.0
    np.savetxt(short, np.stack([t[keep], np.degrees(roll[keep])], axis=1), header="time_s roll_deg")
    with pytest.raises(ValueError, match="record ends at t = 3 s, before t_end = 4 s"):
        sloshing_spheric_tc10(0.02, t_end=4.0, record_path=str(short))
    assert sloshing_spheric_tc10(0.02, t_end=3.0, record_path=str(short)).params.record_end == 3.0
    with pytest.raises(ValueError, match="in degrees"):
        bad = tmp_path / "rad.txt"
        np.savetxt(bad, np.stack([t[keep], 60.0 * np.degrees(roll[keep])], axis=1))
        sloshing_spheric_tc10(0.02, record_path=str(bad))


def test_impact_analysis_finds_the_readme_impacts_in_the_record():
    tm, pm = measured_pressure()
    assert np.all(np.diff(tm) >= 0)
    found = find_impacts(tm, pm)
    for (t_f, p_f), (t_r, p_r) in zip(found, IMPACTS):
        assert abs(t_f - t_r) < 1e-3 and abs(p_f - p_r) < 1.0
    # the record against itself: no error anywhere
    out = compare(tm, pm, (tm, pm), smooth=0.0, t_end=8.35)
    assert all(abs(r["dt"]) < 1e-3 and r["within_spread"] for r in out["impacts"])
    assert out["between"]["between_rms"] == 0.0 and out["between"]["between_measured_rms"] > 100.0
    # the filter: a constant is kept, a ringing of the window's period averages out
    grid = np.arange(0.0, 1.0, 0.001)
    _, f = ringing_filter(grid, 5.0 + np.sin(2 * math.pi * grid / 0.02), 0.02)
    assert np.allclose(f[20:-20], 5.0, atol=0.02)


@pytest.mark.slow
def test_coarse_run_meets_the_first_impact_on_time():
    # 3 layers of water (dx = 0.03 m, 8400 steps): the first impact at sensor 1 within 0.05 s (3 % of
    # the roll period) of the record's 2.375 s, and the run-up standing on the sensor after it (the wet
    # plateau) within 30 % of the measured 0.72 kPa. Driven with the README's sign instead, the sensor
    # is dry from 2.3 to 2.9 s (docs/validation/experiments.md (SPHERIC 10)): no impact there at all.
    scene = sloshing_spheric_tc10(0.03, t_end=2.8)
    res = ws.run(scene, t_end=2.8, device="cpu", output_dt=0.001, progress=False)
    out = compare(res.times, res.series["p1"], measured_pressure(), smooth=4 * scene.params.fill / scene.c0,
                  t_end=2.8)
    first = out["impacts"][0]
    assert abs(first["dt"]) < 0.05, first
    assert first["peak_sim"] > 1000.0, first  # an impact, not the still level's 50 Pa
    assert abs(first["plateau_sim"] / first["plateau_measured"] - 1.0) < 0.3, first
