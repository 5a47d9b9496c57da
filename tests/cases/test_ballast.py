"""The ballast ship (paper sec. 3.2): hydrostatics, the scene's initial balance, capsize detection."""

import json

import numpy as np
import pytest

import warpsph as ws
from warpsph.cases.ballast.analysis import capsize_time, hydrostatics, righting_lever
from warpsph.cases.ballast.ship import ballast_tanks, reference_params, resolve_walls, ship_mass
from warpsph.cases.floating.scene import boxes_in_tank

# a short tank and thick inner walls, so that dx = 2 cm keeps two layers in every wall
COARSE = {"tank": {"length": 5.0, "damping_length": 1.0}, "hull": {"centre_x": 2.2},
          "ballast": {"tank_top_thickness": 0.04}}


@pytest.mark.parametrize("case", [1, 2, 3])
@pytest.mark.parametrize("H", [0.25, 0.5, 0.625])
def test_gz_slope_is_the_metacentric_height(case, H):
    # the large-angle GZ computed from clipped polygons must start with slope GM (free water) and
    # GM_solid (frozen water): KB + BM - KG - rho b^3 / 12 / Delta
    h = hydrostatics(case, H)
    eps = 1e-5
    assert righting_lever(case, H, [eps])[0] / eps == pytest.approx(h.GM, abs=2e-4)
    assert righting_lever(case, H, [eps], frozen=True)[0] / eps == pytest.approx(h.GM_solid, abs=2e-4)


def test_reference_geometry():
    p = reference_params()
    t3 = ballast_tanks(3, p)
    assert len(t3.tanks) == 4 and len(t3.bulkheads) == 3
    widths = [x1 - x0 for (x0, x1, _, _) in t3.tanks]
    assert np.allclose(widths, (1.1 - 2 * 0.04 - 3 * 0.02) / 4)
    assert ship_mass(2, p).ballast == pytest.approx(1000 * 1.02 * 0.1)
    assert ship_mass(1, p).draft == pytest.approx(250 / 1100)


def test_bad_parameters_raise():
    with pytest.raises(ValueError, match="case"):
        ws.scenes.ballast_ship(case=4, H=0.5, dx=0.05, thicken_walls=True)
    with pytest.raises(ValueError, match="H="):
        ws.scenes.ballast_ship(case=1, H=0.9, dx=0.05, thicken_walls=True)
    with pytest.raises(ValueError, match="not a parameter"):
        ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True, params={"hull": {"weight": 3}})


@pytest.mark.parametrize("case", [2, 3])
def test_ship_starts_in_balance(case):
    scene = ws.scenes.ballast_ship(case=case, H=0.5, dx=0.02, thicken_walls=True, params=COARSE)
    keel = scene.params.keel
    xc = 2.2
    fx = scene.fluid_x
    inside = (np.abs(fx[:, 0] - xc) < 0.55) & (fx[:, 1] > keel)
    masses = scene.params.masses
    # the hull's 0.04 m walls, 2 layers at dx = 0.02 m, stand: two-sided, each side's wall state
    # from its own water (a one-sided wall between two waters would need 4 layers)
    assert "hull.wall" not in scene.params.thickened_walls and "hull.wall" in scene.params.two_sided_walls
    # the ballast water is fluid particles of the right mass, enclosed by the hull
    assert scene.fluid_mass[inside].sum() == pytest.approx(masses.ballast, rel=1e-9)
    res = ws.run(scene, t_end=0.004, output_dt=0.002)
    # at rest the sea carries the whole ship and the ballast water presses on the tank floor: the
    # fluid's net load on the hull walls is the hull's own weight
    fy = res.series["hull.fy"][0]
    assert fy == pytest.approx(masses.hull * 9.81, rel=0.03)
    assert abs(res.series["hull.moment"][0]) < 0.01 * masses.hull * 9.81 * 0.55
    assert res.capsized_at is None


def test_capsize_is_detected_and_the_run_carries_on():
    # G high above a narrow box: GM = 0.04 + 0.06 - 0.16 = -0.06 m, it must capsize (c0 = 20 m/s:
    # the box spins at up to 8 rad/s, its corners at 1.3 m/s)
    width, height, draft, kg = 0.24, 0.2, 0.08, 0.16
    mass = 1000 * width * draft
    scene = boxes_in_tank(0.02, boxes=[dict(name="box", x=0.6, draft=draft, width=width, height=height, mass=mass,
                                            kg=kg, roll=0.1, primary=True)], tank_length=1.2, depth=0.3, c0=20.0)
    assert scene.params.boxes[0].gm == pytest.approx(-0.06)
    # cfl 0.2: at the default 0.25 a particle crosses half a spacing into the spinning box after the capsize
    # in 1 of 11 orders of the sums (2026-12-25, reorder cadences) before the compensated drift and in 7 of 11
    # after it, a knife-edge event; at 0.2 in none of 8
    res = ws.run(scene, t_end=1.0, output_dt=0.01, cfl=0.2)
    assert res.capsized_at is not None
    assert res.times[-1] == pytest.approx(1.0)
    from_series = capsize_time(res.times, res.series["roll"])
    assert from_series is not None and abs(res.capsized_at - from_series) <= 0.011
    assert res.stats["body_capsized_at"]["box"] == res.capsized_at


def test_sweep_writes_its_table_and_each_run_s_stats(tmp_path):
    # one short run through the study (what ballast-sweep does): the table row, the run's series and
    # its stats with the hydrostatics of the ship as built (walls thickened at dx = 0.05 m to 2
    # layers, the least of a two-sided wall)
    csv = tmp_path / "table.csv"
    sweep = ws.sweeps.ballast([1], [0.5], dx=0.05, t_end=0.02, output_dt=0.01, csv=str(csv),
                              series_dir=str(tmp_path / "runs"), scene_kwargs={"thicken_walls": True})
    (row,) = sweep.table()
    assert (row["case"], row["H"], row["steps"]) == (1, 0.5, sweep.runs[0].stats["steps"])
    assert csv.read_text().splitlines()[0].startswith("case,H,max_roll_deg")
    stats = json.loads((tmp_path / "runs" / "case1_H0.5.json").read_text())["stats"]
    wide, _, _ = resolve_walls(reference_params(), 0.05, 1.3 * 0.05)
    assert stats["hydrostatics"]["GM"] == pytest.approx(hydrostatics(1, 0.5, params=wide).GM, rel=1e-12)
    assert stats["thickened_walls"]["hull.wall"] == [0.04, pytest.approx(0.1)]
    assert (tmp_path / "runs" / "case1_H0.5.csv").exists()


def test_a_dx_too_coarse_for_the_hull_walls_is_refused_unless_thickened(tmp_path, capsys):
    from warpsph.cases.ballast.cli import cmd_ballast
    from warpsph.cases.ballast.ship import smallest_dx_for_hull_walls
    from warpsph.io.csv import read_notes, read_series

    # two-sided, the 0.04 m walls need wall + dx >= 2h + dx/4 at h = 1.3 dx: dx <= 0.04 / 1.85; one-sided
    # (4 layers) dx <= 0.01 m; at dx = 0.04 m they would become 2 layers, 0.08 m
    spec = reference_params()
    assert smallest_dx_for_hull_walls(spec, 1.3) == pytest.approx(0.04 / 1.85)
    assert smallest_dx_for_hull_walls(spec, 1.3, two_sided=False) == pytest.approx(0.01)
    assert "hull.wall" not in resolve_walls(spec, 0.02, 0.026)[1]
    assert "hull.wall" in resolve_walls(spec, 0.02, 0.026, two_sided=False)[1]
    drawn = hydrostatics(2, 0.5, params=spec).GM
    thick = hydrostatics(2, 0.5, params=resolve_walls(spec, 0.04, 0.052)[0]).GM
    with pytest.raises(ValueError, match=r"dx <= 0\.02162 m, or pass thicken_walls=True") as info:
        ws.scenes.ballast_ship(case=2, H=0.5, dx=0.04)
    assert "0.08 m" in str(info.value) and f"GM {thick:.3f} m instead of {drawn:.3f} m" in str(info.value)
    with pytest.raises(ValueError, match="--thicken-walls"):
        cmd_ballast(["--case", "2", "--H", "0.5", "--dx", "0.04", "--t-end", "0.01"])
    # asked for: the JSON summary and the series CSV carry the thickened ship and the GM it gives
    csv = tmp_path / "ship.csv"
    cmd_ballast(["--case", "2", "--H", "0.5", "--dx", "0.04", "--thicken-walls", "--t-end", "0.02", "--output-dt",
                 "0.01", "--csv", str(csv), "--quiet"])
    out = json.loads(capsys.readouterr().out)
    notes = read_notes(csv)
    for doc in (out, notes):
        assert doc["thickened_walls"]["hull.wall"] == [0.04, pytest.approx(0.08)]
        assert doc["hull_wall"] == pytest.approx(0.08) and "hull.wall" in doc["two_sided_walls"]
        assert doc["GM"] == pytest.approx(thick, rel=1e-12)
    assert notes["scene"] == "ballast_ship_case2_H0.5" and notes["dx"] == 0.04
    series = read_series(csv)
    np.testing.assert_allclose(series["t"], [0.0, 0.01, 0.02])
