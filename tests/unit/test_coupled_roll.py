"""The coupled hull-tank roll model against its exact limits."""

import math

import pytest

from warpsph.cases.ballast.analysis import added_roll_inertia, hydrostatics
from warpsph.cases.ballast.coupled import coupled_roll, first_sloshing_mode
from warpsph.cases.ballast.ship import ship_spec


def test_first_mode_is_the_linear_sloshing_mode():
    m = first_sloshing_mode(1.02, 0.1, -0.4)
    k = math.pi / 1.02
    assert m.omega ** 2 == pytest.approx(9.81 * k * math.tanh(k * 0.1), rel=1e-12)
    # the first mode carries 96 / pi^4 of the static free-surface moment at any depth
    assert m.moment_share == pytest.approx(96.0 / math.pi ** 4, rel=1e-12)
    assert first_sloshing_mode(0.24, 0.1, -0.4).moment_share == pytest.approx(96.0 / math.pi ** 4, rel=1e-12)
    # the fixed and sloshing masses keep the water's centroid
    z = (m.sloshing_mass * m.height + (m.mass - m.sloshing_mass) * m.fixed_height) / m.mass
    assert z == pytest.approx(-0.4 + 0.05, abs=1e-12)


@pytest.mark.parametrize("case", [1, 2, 3])
@pytest.mark.parametrize("H", [0.25, 0.375, 0.5, 0.625])
def test_upright_hull_grows_exactly_when_free_surface_gm_is_negative(case, H):
    r = coupled_roll(case, H)
    if r.GM < 0:
        assert r.growth_rate > 0.1
    else:
        assert r.growth_rate == pytest.approx(0.0, abs=1e-9)


def test_without_ballast_the_model_is_the_one_degree_roll():
    H = 0.625
    hs = hydrostatics(1, H)
    p = ship_spec()
    inertia = p.hull.inertia + added_roll_inertia(hs)
    r = coupled_roll(1, H)
    assert r.growth_rate == pytest.approx(math.sqrt(hs.mass * 9.81 * -hs.GM / inertia), rel=1e-10)
    assert r.quasi_static_rate == pytest.approx(r.growth_rate, rel=1e-10)


def test_water_inertia_slows_but_does_not_stop_the_big_tank():
    # case 2 at H = 0.375 m: the free surface makes GM negative; the water, moving across its tank
    # at its own frequency, slows the growth below the quasi-static rate but cannot stop it
    r = coupled_roll(2, 0.375)
    assert r.GM < 0 < r.GM_solid
    assert 0.5 * r.quasi_static_rate < r.growth_rate < r.quasi_static_rate
