"""What drains the waves (issue 13 item 4): a standing wave's decay rate in a closed tank, coarse, CPU.

The tank of ``warpsph standing-wave`` (mode 1 for T = 1 s in 0.5 m of water, 23 mm, started flat
with the potential-flow velocities), dx = 0.04 m (12.5 layers, 228 fluid particles), c0 = 30 m/s,
3 s. Linear theory: the laminar rate is 0.0023 1/s; a scheme that keeps waves keeps its amplitude.

Measured 2026-12-16 (CPU, ``benchmarks/waves_decay.py --dx 0.04``, docs/validation/waves.md):
the package's default scheme (cubic spline, h = 1.3 dx, alpha = 0.01, delta = 0.1) decays at
gamma = 0.40 1/s (170 times the laminar rate); Wendland C2 at h = 2 dx with alpha = 0 (delta = 0.1
kept) at -0.03 1/s, no decay within the fit's resolution over three periods.
"""

from warpsph.cases.waves.standing import decay, standing_wave_tank
from warpsph.runtime.run import run


def _gamma(**physics):
    scene = standing_wave_tank(0.04, c0=30.0, **physics)
    res = run(scene, t_end=3.0, output_dt=0.025, device="cpu")
    fit = decay(res.times, res.series, scene.params)
    return fit["gamma"], fit["omega"] / scene.params.omega - 1.0


def test_the_package_scheme_decay_does_not_grow():
    # a regression bound on the package's default scheme (0.40 1/s), which the tanks and the ship
    # keep: it fails the bound of the next test by a factor 4
    gamma, omega_error = _gamma(kernel="cubic_spline", h_factor=1.3, alpha=0.01)
    assert gamma < 0.45
    assert abs(omega_error) < 0.07  # 12.5 layers: +5 % measured


def test_the_wave_scenes_scheme_keeps_the_standing_wave():
    # the wave scenes' default (Wendland C2 at h = 2 dx, alpha = 0: warpsph.cases.waves.scheme), the
    # bound that the package's scheme fails by a factor 4
    gamma, omega_error = _gamma()
    assert standing_wave_tank(0.04).physics.kernel == "wendland_c2"
    assert abs(gamma) < 0.1
    assert abs(omega_error) < 0.03  # -1.1 % measured
