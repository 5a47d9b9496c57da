"""The ballast ship started heeled (issue 4): layout, t = 0 hydrostatic moment, righting, calm water."""

import math

import numpy as np
import pytest

import warpsph as ws
from warpsph.cases.ballast.analysis import hydrostatics, roll_period
from warpsph.analysis.polygons import area_centroid, box, clip_below, level_for_area
from warpsph.cases.ballast.scene import _to_hull_frame, box_distance
from warpsph.cases.ballast.ship import ballast_tanks

pytestmark = pytest.mark.slow  # every test here runs a case or a sweep

DX = 0.04


def _hull_particles(scene):
    g = next(g for g in scene.wall_groups if g.name == "hull")
    return scene.wall_x[g.start:g.start + g.count, :2]


def test_heeled_layout_keeps_off_the_walls_and_levels_the_ballast():
    heel = math.radians(4.0)
    scene = ws.scenes.ballast_ship(case=2, H=0.5, dx=DX, thicken_walls=True, heel=heel, flap=False)
    p = scene.params.ship
    H, half, depth = 0.5, 0.5 * p.hull.beam, p.hull.depth
    cog = scene.params.cog0
    fx = scene.fluid_x[:, :2]
    q = _to_hull_frame(fx, cog, heel)
    d_hull = box_distance(q, (-half, -H), (half, depth - H))
    sea, inside = d_hull > 0, d_hull < 0
    # no sea particle nearer than dx/2 to the heeled hull's outer faces (brute force over the particles)
    assert d_hull[sea].min() >= 0.5 * DX - 1e-9
    # nor any fluid particle nearer than 3/4 dx to a wall particle (the lattice seam's closest pairs)
    from scipy.spatial import cKDTree

    dist, _ = cKDTree(scene.wall_x[:, :2]).query(fx, k=1)
    assert dist.min() >= 0.75 * DX - 1e-9
    # the hull's wall particles are the upright hull turned by the heel about G
    hq = _to_hull_frame(_hull_particles(scene), cog, heel)
    assert hq[:, 0].min() == pytest.approx(-half + 0.5 * DX, abs=1e-9)
    assert hq[:, 1].min() == pytest.approx(-H + 0.5 * DX, abs=1e-9)
    # the ballast water has its mass and a level surface: its centroid is that of the tank clipped
    # by a horizontal line (water turned with the hull would sit (b^2 tan(heel) / 12 d) = 1.5 dx
    # further up the slope)
    tank = next(iter(ballast_tanks(2, p).tanks))
    x0, x1, y0, y1 = tank
    area = (x1 - x0) * p.ballast.water_depth
    # (to within half a particle: the tank's lattice is cut by a level line)
    assert scene.fluid_mass[inside].sum() == pytest.approx(1000.0 * area, abs=0.5 * scene.fluid_mass[inside].max())
    c, s = math.cos(heel), math.sin(heel)
    poly = np.asarray(cog) + box(x0, x1, y0 - H, y1 - H) @ np.array([[c, -s], [s, c]]).T
    _, centroid = area_centroid(clip_below(poly, level_for_area(poly, area)))
    assert np.allclose(fx[inside].mean(axis=0), centroid, atol=0.3 * DX)
    # the hull floats at Archimedes' height for its heel: a wall-sided section keeps its immersed
    # area when turned about the waterline's centre, so turned about G, G must sink by (H - T)(1 - cos)
    upright = ws.scenes.ballast_ship(case=2, H=0.5, dx=DX, thicken_walls=True, flap=False).params.cog0[1]
    T = scene.params.masses.draft
    assert upright - cog[1] == pytest.approx((H - T) * (1 - c), abs=1e-7)


@pytest.mark.parametrize("H, heel_deg", [(0.625, 3.0), (0.25, 3.0), (0.625, -3.0)])
def test_heeled_start_has_the_hydrostatic_moment(H, heel_deg):
    # t = 0: the sea and the ballast at hydrostatic pressure round the heeled hull give the static
    # moment -Delta g GZ(heel) about G: upsetting (same sign as the heel) for GM = -0.068 m,
    # righting for GM = +0.307 m. Measured 7.6 of 8.6 N m and -39.4 of -39.5 N m at dx = 0.04 m.
    heel = math.radians(heel_deg)
    scene = ws.scenes.ballast_ship(case=1, H=H, dx=DX, thicken_walls=True, heel=heel, flap=False)
    res = ws.run(scene, t_end=1e-4, output_dt=1e-4)
    m0, ref = res.series["hull.moment"][0], scene.params.hydrostatic_moment0
    gm = hydrostatics(1, H).GM
    assert math.copysign(1.0, ref) == -math.copysign(1.0, gm * heel)
    assert m0 == pytest.approx(ref, rel=0.25)
    # and the vertical load is still the hull's weight
    assert res.series["hull.fy"][0] == pytest.approx(250.0 * 9.81, rel=0.03)


def test_stable_hull_started_heeled_rights_itself_in_calm_water():
    # GM = 0.307 m (case 1, H = 0.25 m): from 3 deg at rest the hull must swing back through upright.
    # Without added inertia it would cross at T/4 = 0.33 s; the water moving with the hull (added
    # inertia, positive) can only delay the crossing (0.54 s measured at dx = 0.04 m); 1 s = 3 T/4
    # allows an effective inertia up to 9 I. A hull without righting moment never crosses.
    heel = math.radians(3.0)
    scene = ws.scenes.ballast_ship(case=1, H=0.25, dx=DX, thicken_walls=True, heel=heel, flap=False)
    assert scene.components and not any(c.module == "warpsph.features.moving_walls.component" for c in scene.components)
    res = ws.run(scene, t_end=1.0, output_dt=0.01)
    t, roll = res.times, res.series["roll"]
    quarter = 0.25 * roll_period(hydrostatics(1, 0.25), 32.55)
    crossing = t[np.argmax(roll < 0)]
    assert roll.min() < 0, "the hull did not right itself"
    assert quarter < crossing < 1.0
    # it swings through to the other side (the roll is not overdamped)
    assert roll.min() < -0.3 * heel


def test_heel_and_flap_bad_input():
    with pytest.raises(ValueError, match="heel="):
        ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True, heel=math.pi / 2)
    with pytest.raises(ValueError, match="heel="):
        ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True, heel=30.0)  # degrees by mistake
    with pytest.raises(ValueError, match="heel="):
        ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True, heel=float("nan"))
    with pytest.raises(ValueError, match="heel=.*floor"):
        ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True, heel=math.radians(60))
    with pytest.raises(ValueError, match="flap="):
        ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True, flap="off")


def test_calm_water_and_wall_pressure_floor_defaults():
    moving = ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True)
    assert any(c.module == "warpsph.features.moving_walls.component" for c in moving.components)
    assert moving.wall_pressure_floor == 0.0
    still = ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True, params={"flap": {"amplitude_deg": 0.0}},
                                   wall_pressure_floor=None)
    assert not any(c.module == "warpsph.features.moving_walls.component" for c in still.components)
    assert still.wall_pressure_floor is None
    # the flap is still a wall
    assert any(g.name == "flap" and g.count > 0 for g in still.wall_groups)


def test_growth_fit_and_free_roll_against_closed_forms():
    from warpsph.cases.ballast.analysis import fit_growth_rate, free_roll, instability_rate, zero_crossings

    t = np.linspace(0.0, 3.0, 301)
    fit = fit_growth_rate(t, -1e-3 * np.exp(1.7 * t), lo=2e-3, hi=0.1)
    assert fit["rate"] == pytest.approx(1.7, rel=1e-9)
    # the window runs from the first point at or above lo to the first at or above hi
    assert fit["t0"] == pytest.approx(t[np.argmax(1e-3 * np.exp(1.7 * t) >= 2e-3)])
    assert fit["roll1"] >= 0.1 > 1e-3 * np.exp(1.7 * (fit["t1"] - 0.01))
    assert fit_growth_rate(t, 1e-3 * np.exp(-t), lo=2e-3, hi=0.1) is None
    # small heel: the static moment is linear, -Delta g GM theta, so the free roll from rest is
    # theta0 cosh(lambda t) for GM < 0 and theta0 cos(omega t) for GM > 0
    h = hydrostatics(1, 0.625)
    lam = instability_rate(h, 32.55)
    for start in (1e-4, -1e-4):
        th = free_roll(1, 0.625, start, t[:101], 32.55)
        assert np.allclose(th, start * np.cosh(lam * t[:101]), rtol=2e-3)
    h = hydrostatics(1, 0.25)
    th = free_roll(1, 0.25, 1e-4, t, 32.55)
    period = roll_period(h, 32.55)
    assert np.allclose(zero_crossings(t, th)[:4], period * (0.25 + 0.5 * np.arange(4)), rtol=2e-3)
    assert np.nanmax(np.abs(th)) <= 1e-4 * (1 + 1e-6)


def test_heel_check_keeps_a_run_that_stops(tmp_path):
    # A run that fails a health check keeps its output (the standard for unstable runs): here a
    # compression bound of 1.5 % that the heeled start's acoustic transient passes (1.7 % at 0.04 s
    # at dx = 0.04 m, against 0.5 % hydrostatic at t = 0) stops it, and the heel check analyses the
    # part it reached instead of raising; reusing the saved series gives the same row.
    from warpsph.cases.ballast.heel import heel_check

    kw = dict(t_end=0.1, output_dt=0.01, series_dir=str(tmp_path), scene_kwargs={"thicken_walls": True})
    live = heel_check(1, 0.625, [math.radians(5.0)], DX, "cpu", max_density_error=0.015, **kw)[0]
    st = live["stopped"]
    assert st is not None and st["what"] == "density"
    assert 0.0 < st["t"] < 0.1 and live["t_end"] == pytest.approx(st["t"])
    series = np.genfromtxt(tmp_path / "heel5deg.csv", delimiter=",", names=True, deletechars="")
    # the series runs to the failing output, whose compression is past the bound, and none before it is
    assert series["t"][-1] == pytest.approx(st["t"])
    assert series["max_compression"][-1] > 0.015 >= series["max_compression"][:-1].max()
    again = heel_check(1, 0.625, [math.radians(5.0)], DX, "cpu", reuse=True, **kw)[0]
    assert again["stopped"] == st
    for k in ("moment0", "max_abs_roll_deg", "t_end", "steps"):
        assert again[k] == live[k]
    # without the note, a reused series that ends early is still marked stopped
    (tmp_path / "heel5deg.stopped.json").unlink()
    bare = heel_check(1, 0.625, [math.radians(5.0)], DX, "cpu", reuse=True, **kw)[0]
    assert bare["stopped"]["t"] == pytest.approx(st["t"]) and "reason not saved" in bare["stopped"]["reason"]
