"""SPHERIC 9 (tuned liquid damper): the mechanics alone against the measured empty-tank roll, water
lowering the roll at coarse dx, and the refusals of bad input."""

import math

import numpy as np
import pytest

import warpsph as ws
from warpsph.cases.tuned_tank import analysis
from warpsph.cases.tuned_tank.scene import empty_tank_roll, measured_roll, tuned_tank_spheric_tc9


def test_mechanics_alone_follow_the_empty_tank_record():
    # the structure's equation, by the rigid bodies' kernels, from the record's xi(t); the roll grows
    # to 13 deg in 10 s (near resonance: any error in inertia, restoring moment or the moving mass's
    # terms shifts the phase and the growth)
    t, roll = empty_tank_roll(10.0, dt=1.0e-3, output_dt=0.01)
    c = analysis.compare_roll(t, roll, None)
    assert c.amplitude_measured > math.radians(12.0)
    assert abs(c.amplitude_error) < 0.03
    assert c.rms_relative < 0.05
    # the moving mass drives it: without its weight's moment the tank would stay level
    tm, rm = measured_roll(None)
    assert np.corrcoef(roll, np.interp(t, tm, rm))[0, 1] > 0.998


@pytest.mark.slow
def test_water_lowers_the_roll_at_coarse_dx():
    # about 23,500 steps of 673 particles (dx = 0.02 m: 20.6 % on 2026-12-16); measured over the first 5 s: 6.4 deg empty, 4.5 deg with water (a reduction of 29 %)
    t_end = 5.0
    scene = tuned_tank_spheric_tc9("water", 0.02, t_end=t_end)
    res = ws.run(scene, t_end=t_end, output_dt=0.02, device="cpu", progress=False)
    te, re = empty_tank_roll(t_end)
    red = analysis.reduction(analysis.roll_amplitude(res.times, res.series["roll"]), analysis.roll_amplitude(te, re))
    assert red > 0.15
    assert analysis.measured_reduction("water", t_to=t_end) == pytest.approx(0.29, abs=0.01)


def test_bad_input_is_refused_before_the_run():
    with pytest.raises(ValueError, match="past the end of the moving mass's record"):
        tuned_tank_spheric_tc9("water", 0.02, t_end=40.0)
    # glycerin's own step is acoustic (0.125 h^2 rho / mu = 0.03 s at dx = 0.01 m); a liquid 20,000 times
    # more viscous makes it 1.3e-6 s: 24 million steps, refused
    with pytest.raises(ValueError, match=r"viscous limit .* 1.33e-06 s .* steps .* hours"):
        tuned_tank_spheric_tc9("glycerin", 0.01, t_end=31.5, mu=2.0e4)
    assert tuned_tank_spheric_tc9("glycerin", 0.01, t_end=31.5).params.viscous_dt > 100 * 1.0e-4
    with pytest.raises(ValueError, match="empty_tank_roll"):
        tuned_tank_spheric_tc9(None)
    with pytest.raises(ValueError, match="liquid='honey'"):
        tuned_tank_spheric_tc9("honey")
    with pytest.raises(ValueError, match="dx"):
        tuned_tank_spheric_tc9("water", 0.05)
