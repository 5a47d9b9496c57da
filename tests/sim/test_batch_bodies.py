"""Batched scenes with rigid bodies: each member's bodies move under their own member's fluid.

A member of a batch sits shifted along x: its float32 positions round differently from its solo
run's, so the two agree to that rounding only. Placed alone exactly where the batch puts it
(``combine([scene], offset=...)``), at the same fixed dt, its run is the member's bit for bit:
nothing of the other members reaches it (neighbour sums, body loads, contact, time step).
"""

import math

import numpy as np
import pytest

import warpsph as ws
from warpsph.errors import SimulationError
from warpsph.runtime import batch
from warpsph.scene.batch import combine

BODY_SERIES = ("roll", "heave", "sway", "box.x", "box.y", "box.roll", "box.omega", "box.fx", "box.fy", "box.moment")
DT = 2.0e-4
"""A fixed time step, below both members' stability limit (cfl h / c0 = 2.6e-4 s): the batch and the
solo runs take the same steps (with the adaptive one the batch takes the smaller of its members')."""


def _box_scene(roll: float, draft: float):
    # equilibrium draft of 20 kg/m over 0.24 m: 0.083 m; member 0 heeled and low, member 1 upright and high
    return ws.scenes.boxes_in_tank(0.02, boxes=[dict(name="box", x=0.4, draft=draft, width=0.24, height=0.16,
                                                     mass=20.0, roll=roll, primary=True)],
                                   tank_length=0.8, depth=0.2, c0=20.0)


def test_batched_bodies_equal_their_solo_runs():
    scenes = [_box_scene(0.15, 0.09), _box_scene(0.0, 0.07)]
    kw = dict(output_dt=0.01, dt=DT, device="cpu", progress=False)
    both = combine(scenes)
    members = batch.run_batch(scenes, 0.06, **kw)
    for k, (scene, res) in enumerate(zip(scenes, members)):
        # the same scene alone, where the batch put it: bit for bit
        placed = batch.split(ws.run(combine([scene], offset=both.batch.offsets[k]), 0.06, **kw), [scene])[0]
        for key in BODY_SERIES:
            np.testing.assert_array_equal(res.series[key], placed.series[key], err_msg=f"member {k} {key}")
        # and in its own frame: the same to float32 rounding of positions near x = 1 m (ulp 1.2e-7 m),
        # of the loads to that of the densities (relative 1e-7, times c0^2 / (g depth) in the pressure)
        solo = ws.run(scene, 0.06, **kw)
        np.testing.assert_array_equal(res.times, solo.times)
        for key in ("roll", "heave", "sway", "box.x", "box.y"):
            np.testing.assert_allclose(res.series[key], solo.series[key], rtol=0, atol=1e-6, err_msg=key)
        weight = 20.0 * 9.81
        for key in ("box.fx", "box.fy"):
            np.testing.assert_allclose(res.series[key], solo.series[key], rtol=0, atol=1e-4 * weight, err_msg=key)
        assert res.capsized_at is None and res.stats["body_capsized_at"] == {"box": None}
        assert res.stats["health"]["failures"] == {}
    # the members really move, each its own way: the heeled box rights itself, the high one sinks
    assert members[0].series["roll"][-1] < 0.15 - 0.005
    assert members[1].series["heave"][-1] < -0.002 and np.max(np.abs(members[1].series["roll"])) < 1e-5


def test_a_failing_member_stops_the_batch_and_is_named():
    calm = _box_scene(0.0, 0.083)
    squeezed = calm.replace(fluid_rho=calm.fluid_rho * 1.2)
    with pytest.raises(SimulationError, match=r"batch member\(s\) \[1\] of 2") as err:
        batch.run_batch([calm, squeezed], 0.01, dt=DT, device="cpu", output_dt=0.005, progress=False)
    assert err.value.members == [1]
    good, bad = err.value.results
    assert good.stats["health"]["failures"] == {} and bad.stats["health"]["failures"].get("density")
    assert len(good.series["roll"]) == len(good.times) >= 1


def test_batched_ships_split_with_their_own_capsize_and_compartments():
    # case 1 at H = 0.625 heeled 80 degrees capsizes in about 0.22 s; case 2 at H = 0.25 stays upright
    ships = [ws.scenes.ballast_ship(case=1, H=0.625, dx=0.04, thicken_walls=True, heel=math.radians(80), flap=False),
             ws.scenes.ballast_ship(case=2, H=0.25, dx=0.04, thicken_walls=True)]
    kw = dict(output_dt=0.025, dt=4e-4, device="cpu", progress=False)
    both = combine(ships)
    # each member its damping zone, the second its flap (the wave flumes' WaveMaker); one component moves both hulls
    assert sorted(c.factory for c in both.components) == ["DampingZone", "DampingZone", "DrivenRotation", "RigidBodies"]
    # each hull its two-sided walls (2 layers at this dx), its face planes as they were in its own scene
    for k, ship in enumerate(ships):
        hull = next(g for g in ship.wall_groups if g.name == "hull")
        joined = next(g for g in both.wall_groups if g.name == f"s{k}/hull")
        assert hull.sides is not None and np.any(hull.sides[:, 6] != 0)
        np.testing.assert_array_equal(joined.sides, hull.sides)
    hulls = next(c for c in both.components if c.factory == "RigidBodies").kwargs["bodies"]
    assert [b["name"] for b in hulls] == ["s0/hull", "s1/hull"]
    assert hulls[1]["cog"][0] == pytest.approx(ships[1].params.cog0[0] + both.batch.offsets[1])
    first, second = batch.run_batch(ships, 0.25, **kw)
    solo = ws.run(ships[0], 0.25, **kw)
    np.testing.assert_allclose(first.series["roll"], solo.series["roll"], rtol=0, atol=1e-5)
    assert first.capsized_at is not None and abs(first.capsized_at - solo.capsized_at) <= kw["dt"] + 1e-12
    assert second.capsized_at is None and np.max(np.abs(second.series["roll"])) < 1e-3
    # each member's compartments: case 1 has the hull's void only, case 2 its tank and the void above
    assert sorted(k for k in first.series if k.startswith("mass.")) == ["mass.hull.cavity0", "mass.open"]
    assert sorted(k for k in second.series if k.startswith("mass.")) == ["mass.hull.cavity0", "mass.hull.cavity1",
                                                                         "mass.open"]
    ballast = second.series["mass.hull.cavity0"]
    assert ballast[0] > 0 and np.all(ballast == ballast[0])  # no ballast water leaves the tank
    assert first.stats["health"]["failures"] == {} and second.stats["health"]["failures"] == {}


def _plate_scene(**body):
    """Still water in a box on the left, a plate far from it on the right (no fluid load on it)."""
    b = ws.SceneBuilder(dim=2, dx=0.05)
    b.add_fluid_box((0.0, 0.0), (0.25, 0.25))
    b.add_walls(box=((0.0, 0.0), (0.25, 0.3)), name="box")
    outline = [(1.0, 0.2), (1.2, 0.2), (1.2, 0.4), (1.0, 0.4), (1.0, 0.2)]
    b.add_rigid_body(name="plate", polylines=[outline], thickness=0.05, mass=2.0, inertia=0.01, primary=True, **body)
    return b.build()


def test_pins_and_loads_stay_in_their_members_frame():
    # a spring on x pulls towards a rest position of the member's own frame, and a pin stays where its
    # member put it: both members follow their closed forms as they would alone
    from warpsph.features.rigid import loads

    k_x, m = 200.0, 2.0
    sprung = _plate_scene(cog=(1.1, 0.3), dofs=("x",), loads=[loads.spring(k_x, rest=1.12, dof="x")])
    pinned = _plate_scene(cog=(1.1, 0.25), pin=(1.1, 0.3), roll=0.02, loads=[loads.spring(0.5)])
    first, second = batch.run_batch([sprung, pinned], 0.3, output_dt=0.025, device="cpu", progress=False)
    t = first.times
    x_exact = 1.12 - 0.02 * np.cos(math.sqrt(k_x / m) * t)
    np.testing.assert_allclose(first.series["plate.x"], x_exact, rtol=0, atol=2e-5)
    solo = ws.run(pinned, 0.3, output_dt=0.025, device="cpu", progress=False)
    np.testing.assert_allclose(second.series["roll"], solo.series["roll"], rtol=0, atol=1e-9)
    gx, gy = second.series["plate.x"], second.series["plate.y"]
    np.testing.assert_allclose(np.hypot(gx - 1.1, gy - 0.3), 0.05, rtol=0, atol=1e-9)


def test_batched_ballast_sweep_gives_the_solo_rows(tmp_path):
    kw = dict(dx=0.04, t_end=0.05, output_dt=0.025, dt=4e-4, scene_kwargs=dict(thicken_walls=True), progress=False)
    sweep = ws.sweeps.ballast([1, 2], [0.4], batch=2, series_dir=str(tmp_path), **kw)
    assert sorted((r.case, r.H) for r in sweep.runs) == [(1, 0.4), (2, 0.4)] and sweep.failures == []
    assert all(r.row["device"] == "cpu (batch of 2)" for r in sweep.runs)
    solo = ws.sweeps.run_ballast(2, 0.4, **kw)
    np.testing.assert_allclose(sweep.run_at(2, 0.4).roll, solo.roll, rtol=0, atol=1e-6)
    series = tmp_path / "case2_H0.4.csv"
    header = series.read_text().splitlines()[:2]
    assert "roll" in header[0].split(",") and "mass.hull.cavity0" in header[0].split(",")
    assert header[1].startswith("# scene:") and (tmp_path / "case2_H0.4.json").exists()
    with pytest.raises(ValueError, match="batch=2 with executor"):
        ws.sweeps.ballast([1, 2], [0.4], batch=2, executor=2, **kw)


def test_batched_ballast_sweep_counts_or_keeps_the_series_of_failed_members(tmp_path):
    # a compression bound no run can meet (1e-7 of rho0): under health="count" every member runs to the
    # end with its failures in the table; under "stop" every member fails, and each one's series up to the
    # stop is still written
    kw = dict(dx=0.04, t_end=0.05, output_dt=0.025, dt=4e-4, scene_kwargs=dict(thicken_walls=True), progress=False,
              max_density_error=1e-7)
    counted = ws.sweeps.ballast([1, 2], [0.4], batch=2, health="count", **kw)
    assert counted.failures == [] and len(counted.runs) == 2
    for r in counted.runs:
        assert r.row["t_end"] == pytest.approx(0.05)
        assert r.row["health_failures"] >= 1 and r.stats["health"]["failures"].get("density", 0) >= 1
        # the table names the checks that failed and how often, and they add up to the total
        checks = dict(item.split(":") for item in r.row["health_checks"].split())
        assert int(checks["density"]) >= 1 and sum(map(int, checks.values())) == r.row["health_failures"]
    stopped = ws.sweeps.ballast([1, 2], [0.4], batch=2, series_dir=str(tmp_path), **kw)
    assert stopped.runs == [] and sorted((f.task["case"], f.task["H"]) for f in stopped.failures) == [(1, 0.4), (2, 0.4)]
    for c in (1, 2):
        lines = [ln for ln in (tmp_path / f"case{c}_H0.4.csv").read_text().splitlines() if not ln.startswith("#")]
        assert lines[0].startswith("t,") and len(lines) >= 2  # the header and the rows up to the stop
