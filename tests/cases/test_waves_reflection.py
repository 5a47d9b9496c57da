"""The damping zone's reflection, measured with three probes (issue 13 items 3 and 7), coarse, CPU.

A piston flume of 0.2 m of water, T = 0.8 s (L = 0.89 m), H = 0.04 m, dx = 0.025 m (8 layers),
c0 = 10 m/s, Wendland C2 at h = 2 dx without artificial viscosity (the scheme that keeps the waves'
height along the flume, docs/validation/waves.md; with the default scheme the reflected wave loses
a third of its height on its way back and the measured coefficient would flatter the zone). Three
probes at Mansard and Funke's spacings (:func:`warpsph.cases.waves.reflection.reflection_flume`),
over the period after the reflected wave is back. With the zone (1.5 L, 10 1/s at the wall) against
the bare wall.
"""

import pytest

from warpsph.cases.waves.reflection import measured_reflection, reflection_flume, reflection_window
from warpsph.features.moving_walls.paddle import piston
from warpsph.runtime.run import run

SCHEME = dict(kernel="wendland_c2", h_factor=2.0, alpha=0.0, c0=10.0)


def _reflection(zone):
    scene = reflection_flume(0.025, maker=piston(period=0.8, height=0.04), depth=0.2, damping_lengths=zone, **SCHEME)
    # one period: measured 2026-12-19 (CPU), bare wall 0.654 (0.663 over two periods), zone 4.7 % (4.5 %),
    # its reflected height 0.055 of the bare wall's (0.048), incident 20.05 mm (19.94 mm)
    window = reflection_window(scene.params, periods=1)
    # at the bare wall the doubled wave's run-up may poke a particle into the wall (measured at dx =
    # 0.02 m, t = 7.8 s): the reference counts its health failures instead of stopping
    res = run(scene, t_end=window[1], output_dt=0.02, device="cpu", health="count" if zone == 0 else "stop")
    return measured_reflection(res.times, res.series, scene.params, window=window)


def test_damping_zone_lowers_the_reflected_height():
    bare, damped = _reflection(0.0), _reflection(1.5)
    # the bare wall reflects most of the wave: the method sees it
    assert bare.coefficient > 0.5  # 0.70 measured at dx = 0.02 m: the steep standing wave at the wall loses some
    assert bare.conditioning > 0.3 and damped.conditioning > 0.3
    # the target of issue 13: below 10 %; measured at dx = 0.02 m (benchmarks/waves_reflection.py): 1.3 %
    assert damped.coefficient < 0.1
    assert damped.reflected < 0.1 * bare.reflected
    # the incident wave is the same wave in both flumes, near linear theory's 20 mm amplitude
    assert damped.incident == pytest.approx(0.02, rel=0.15)
