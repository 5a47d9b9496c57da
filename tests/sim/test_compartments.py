"""Compartments: the closed regions bounded by walls are found and named as documented, each keeps
its fluid mass exactly while no particle goes through a wall, and a particle that does is a
health failure naming the wall group (warpsph.sim.compartments)."""

import math

import numpy as np
import pytest
import warp as wp

import warpsph as ws
from warpsph.sim import Model, Solver
from warpsph.sim.compartments import find_compartments
from warpsph.sim.health import Health

DX = 0.02


def nested_boxes():
    """A closed tank holding a closed box (with water) and an open-top cup (with water)."""
    b = ws.SceneBuilder(dim=2, dx=DX)
    b.add_walls(box=((0.0, 0.0), (0.8, 0.5)), name="tank")
    b.add_walls(box=((0.25, 0.15), (0.35, 0.25)), name="box")
    b.add_walls(box=((0.5, 0.1), (0.6, 0.2)), open_top=True, name="cup")
    b.add_fluid_box((0.0, 0.0), (0.12, 0.3))
    b.add_fluid_box((0.25, 0.15), (0.35, 0.21))
    b.add_fluid_box((0.5, 0.1), (0.6, 0.18))
    return b.build()


def checked_solver(scene, **options):
    wp.init()
    solver = Solver(Model(scene, "cpu"))
    state = solver.make_state()
    solver.initialize(state)
    return solver, state, Health(solver, **options)


def move(state, i, x):
    xs = state.x.numpy()
    xs[i, :len(x)] = x
    state.x.assign(xs)


def masses(scene, where):
    return float(scene.fluid_mass[where(scene.fluid_x)].sum())


def test_nested_boxes_are_found_and_named():
    scene = nested_boxes()
    lay = find_compartments(scene)
    # the cup is open at the top: its inside is part of the tank's, and it has no cavity of its own
    assert lay.names == ["open", "tank.cavity0", "box.cavity0"]
    assert lay.groups == [None, "tank", "box"]
    # each group's own cavity: the box's inside 0.1 x 0.1 m, the tank's whole inside (the box within it
    # is the smaller cavity, which holds the particles inside both)
    assert lay.size[2] == pytest.approx(0.01, rel=0.05)
    assert lay.size[1] == pytest.approx(0.8 * 0.5, rel=0.02)
    np.testing.assert_allclose(lay.centroid[2, :2], [0.3, 0.2], atol=DX / 4)
    # at the first output each region holds the water laid in it
    solver, state, health = checked_solver(scene)
    row = {"t": 0.0, "steps": 0.0}
    assert health.check(state, row) is None
    in_box = lambda x: (x[:, 0] > 0.2) & (x[:, 0] < 0.4)
    assert row["mass.box.cavity0"] == pytest.approx(masses(scene, in_box), rel=1e-6)
    assert row["mass.tank.cavity0"] == pytest.approx(masses(scene, lambda x: ~in_box(x)), rel=1e-6)
    assert row["mass.open"] == 0.0 and row["compartment_changes"] == 0.0


# The ship tests below pin the coarse one-sided ship (walls thickened to 4 layers) whose tank masses
# and roll they state; the default two-sided ship is checked in tests/sim/test_batch_bodies.py.
def test_ballast_ship_tanks_are_named_left_to_right_and_the_void_last():
    scene = ws.scenes.ballast_ship(case=3, H=0.625, dx=0.04, thicken_walls=True, two_sided_walls=False)
    lay = find_compartments(scene)
    assert lay.names == ["open"] + [f"hull.cavity{k}" for k in range(5)]
    tanks, void = lay.centroid[1:5], lay.centroid[5]
    assert np.all(np.diff(tanks[:, 0]) > 0) and np.ptp(tanks[:, 1]) < 1e-9
    assert void[1] > tanks[:, 1].max() and lay.size[5] > 2 * lay.size[1:5].sum()
    # the flume and the flap close nothing in: the sea is the open region


def test_particle_through_a_wall_is_crossed_compartment():
    scene = nested_boxes()
    solver, state, health = checked_solver(scene)
    assert health.check(state, {"t": 0.0, "steps": 0.0}) is None
    # over the cup's rim into the tank's water: the same compartment, no failure
    i_cup = int(np.flatnonzero(scene.fluid_x[:, 0] > 0.45)[0])
    move(state, i_cup, (0.06, 0.35))
    row = {"t": 0.1, "steps": 10.0}
    assert health.check(state, row) is None and row["compartment_changes"] == 0
    # reordering the particles in memory changes nobody's compartment
    solver.reorder(state)
    assert health.check(state, {"t": 0.15, "steps": 15.0}) is None
    # from the tank's water into the closed box, between two outputs, clear of its walls
    slot = int(np.flatnonzero(solver.fluid_ids.numpy() == 3)[0])
    move(state, slot, (0.3, 0.235))
    row = {"t": 0.2, "steps": 20.0}
    err = health.check(state, row)
    assert err is not None and err.what == "crossed_compartment"
    assert err.time == 0.2 and err.step == 20
    assert "fluid particle 3 at x = [0.3" in err.where
    assert "from compartment 'tank.cavity0' into 'box.cavity0' through wall group 'box'" in err.where
    assert "wall group 'box'" in str(err) and "wall_layers" in err.fix
    assert row["compartment_changes"] == 1
    assert row["mass.box.cavity0"] == pytest.approx(masses(scene, lambda x: (x[:, 0] > 0.2) & (x[:, 0] < 0.4))
                                                    + scene.fluid_mass[3], rel=1e-6)
    # counted, not stopped; once in, it stays: no change at the next output
    solver, state, health = checked_solver(scene, mode="count")
    health.check(state, {"t": 0.0, "steps": 0.0})
    move(state, 3, (0.3, 0.235))
    assert health.check(state, {"t": 0.2, "steps": 20.0}) is None
    row = {"t": 0.3, "steps": 30.0}
    assert health.check(state, row) is None and row["compartment_changes"] == 0
    assert health.failures == {"crossed_compartment": 1}


def test_parked_particles_are_ignored():
    scene = nested_boxes()
    solver, state, health = checked_solver(scene, remove_lost=True)
    row0 = {"t": 0.0, "steps": 0.0}
    health.check(state, row0)
    move(state, 5, (0.06, 3.0))
    row = {"t": 0.1, "steps": 10.0}
    assert health.check(state, row) is None and row["particles_lost"] == 1
    # the removed particle keeps its mass in its last compartment
    assert row["compartment_changes"] == 0 and row["mass.tank.cavity0"] == row0["mass.tank.cavity0"]


def test_ship_compartments_turn_with_the_hull_and_a_crossing_names_it():
    scene = ws.scenes.ballast_ship(case=3, H=0.625, dx=0.04, thicken_walls=True, two_sided_walls=False)
    # counting: turning the whole flume about G throws its far ends out of the domain
    solver, state, health = checked_solver(scene, mode="count")
    row0 = {"t": 0.0, "steps": 0.0}
    health.check(state, row0)
    assert [row0[f"mass.hull.cavity{k}"] for k in range(4)] == [pytest.approx(7.5)] * 4
    # the whole scene turned rigidly by 0.3 rad about G: every particle keeps its compartment
    pivot = np.asarray(scene.params.cog0)
    th = 0.3
    rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    xs = state.x.numpy()
    xs[:, :2] = (xs[:, :2] - pivot) @ rot.T + pivot
    state.x.assign(xs)
    row = {"t": 0.1, "steps": 10.0}
    health.check(state, row)
    assert row["compartment_changes"] == 0 and "crossed_compartment" not in health.failures
    assert all(row[k] == row0[k] for k in row0 if k.startswith("mass."))
    # a particle of the sea moved into the turned first (leftmost) tank, through the hull's bottom
    # (one near the hull: the turn parked the far ends, which counting removes like remove_lost)
    left = np.flatnonzero(scene.fluid_x[:, 0] < 2.0)
    sea = int(left[np.argmin(np.hypot(*(scene.fluid_x[left, :2] - pivot).T))])
    lay = health.compartments.layout
    tank0 = scene.fluid_x[health.compartments.current.numpy() == lay.names.index("hull.cavity0")]
    assert len(tank0) == round(7.5 / scene.fluid_mass[0])
    p = tank0[np.argmax(tank0[:, 1])][:2] + np.array([0.0, 0.02])
    move(state, sea, (p - pivot) @ rot.T + pivot)
    row = {"t": 0.2, "steps": 20.0}
    health.check(state, row)
    assert row["compartment_changes"] == 1 and health.failures["crossed_compartment"] == 1
    assert row["mass.hull.cavity0"] == pytest.approx(7.5 + scene.fluid_mass[sea], rel=1e-6)
    # stopping: the message names the particle, the compartments and the hull
    solver, state, health = checked_solver(scene)
    health.check(state, {"t": 0.0, "steps": 0.0})
    move(state, sea, p)
    err = health.check(state, {"t": 0.2, "steps": 20.0})
    assert err.what == "crossed_compartment" and f"fluid particle {sea} " in err.where
    assert "from compartment 'open' into 'hull.cavity0' through wall group 'hull'" in err.where


def constant(series):
    return all(np.all(v == v[0]) for k, v in series.items() if k.startswith("mass."))


def test_closed_sloshing_tank_keeps_its_mass_exactly():
    res = ws.run(ws.scenes.sloshing_tank(4.0, dx=0.01), t_end=0.3, output_dt=0.05)
    s = res.series
    assert s["mass.open"].max() == 0.0
    assert s["mass.tank.cavity0"][0] == pytest.approx(s["fluid_mass"][0], rel=1e-6)
    assert constant(s) and np.all(s["compartment_changes"] == 0)


@pytest.mark.slow
@pytest.mark.parametrize("heel", [0.0, 20.0])
def test_ballast_ship_keeps_its_ballast_exactly(heel):
    # case 3, G high: started heeled by 20 deg the hull rolls on, by 4 deg in 0.6 s (more water under
    # the keel at this heel)
    params = {"tank": {"water_depth": 0.7}} if heel else None
    scene = ws.scenes.ballast_ship(case=3, H=0.625, dx=0.04, thicken_walls=True, two_sided_walls=False,
                                   heel=math.radians(heel), params=params)
    res = ws.run(scene, t_end=0.6 if heel else 0.2, output_dt=0.1)
    s = res.series
    assert res.stats["health"]["failures"] == {}
    tanks = [k for k in s if k.startswith("mass.hull.cavity")]
    assert len(tanks) == 5
    ballast = sorted(s[k][0] for k in tanks)
    assert ballast[0] == 0.0 and sum(ballast) == pytest.approx(scene.params.ballast_laid, rel=1e-5)
    assert constant(s) and np.all(s["compartment_changes"] == 0)
    if heel:
        assert s["roll"][-1] - s["roll"][0] > math.radians(3)
