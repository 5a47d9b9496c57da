"""Health checks: each guard fires on a planted failure with a message that says what, when, where
and the fix; the CSV written before a failure stays readable."""

import math
import warnings

import numpy as np
import pytest
import warp as wp

import warpsph as ws
from warpsph.sim.health import Health, stability_limit
from warpsph.io.csv import read_series
from warpsph.sim import Model, Solver

DX = 0.02


def tank(**physics):
    return ws.scenes.hydrostatic_tank(dx=DX, depth=0.2, length=0.4, **physics)


def checked_solver(scene, **options):
    wp.init()
    model = Model(scene, "cpu")
    solver = Solver(model)
    state = solver.make_state()
    solver.initialize(state)
    return solver, state, Health(solver, **options)


def set_particle(state, i, x=None, v=None):
    if x is not None:
        xs = state.x.numpy()
        xs[i, :len(x)] = x
        state.x.assign(xs)
    if v is not None:
        vs = state.v.numpy()
        vs[i, :len(v)] = v
        state.v.assign(vs)


def test_healthy_tank_passes_every_check():
    res = ws.run(tank(), t_end=0.05, output_dt=0.01)
    assert res.stats["health"]["failures"] == {}
    assert res.stats["particles_lost"] == 0
    assert np.all(res.series["particles_in_wall"] == 0)
    # at rest the largest compression is the hydrostatic one at the floor, g (H - y) / c0^2
    scene = res.scene
    y_min = scene.fluid_x[:, 1].min()
    exact = 9.81 * (0.2 - y_min) / scene.c0 ** 2
    assert res.series["max_compression"][0] == pytest.approx(exact, rel=1e-4)


class PlantNaN:
    """A frame writer that poisons fluid particle 7 at its first frame at or after ``at`` (> 0)."""

    def __init__(self, dt, at=1e-9):
        self.dt = dt
        self.at = at
        self.closed = False

    def open(self, scene, solver):
        pass

    def write(self, frame):
        if frame.t >= self.at and not hasattr(self, "planted"):
            self.planted = frame.t
            set_particle(frame.state, 7, v=(math.nan, 0.0))

    def close(self):
        self.closed = True


def test_planted_nan_stops_with_what_when_where_and_fix(tmp_path):
    plant = PlantNaN(0.01)
    csv = tmp_path / "series.csv"
    with pytest.raises(ws.SimulationError) as info:
        ws.run(tank(), t_end=0.1, output_dt=0.01, csv=str(csv), writers=[plant])
    err = info.value
    assert err.what == "nonfinite"
    assert err.time == pytest.approx(plant.planted + 0.01)
    assert err.step > 0 and "step" in str(err) and f"t = {err.time:.6g}" in str(err)
    assert "fluid particle" in err.where
    assert "cfl" in err.fix and "c0" in err.fix
    # everything was closed; the CSV holds every output up to the failed one and reads back
    assert plant.closed
    series = read_series(csv)
    np.testing.assert_allclose(series["t"], err.result.times)
    assert series["t"][-1] == pytest.approx(err.time)
    assert series["t"][0] == 0.0 and len(series["t"]) == round(err.time / 0.01) + 1


def test_particle_pushed_into_the_floor_is_a_crossed_wall():
    scene = tank()
    solver, state, health = checked_solver(scene)
    assert health.check(state, {"t": 0.0, "steps": 0.0}) is None
    # the floor's solid spans y in [-3 dx, 0]; a particle at -dx is a whole spacing inside it
    set_particle(state, 3, x=(0.2, -DX))
    err = health.check(state, {"t": 0.5, "steps": 12.0})
    assert err.what == "crossed_wall" and err.time == 0.5 and err.step == 12
    assert "fluid particle 3" in err.where and "'tank'" in err.where
    assert "wall_layers" in err.fix and "dx" in err.fix
    # a particle just past the wet face (less than dx/2 inside) is not counted as a leak
    set_particle(state, 3, x=(0.2, -0.4 * DX))
    assert health.check(state, {"t": 0.5, "steps": 12.0}) is None
    # several failures at once: the wall crossing first, the others listed after it
    solver, state, health = checked_solver(scene, max_density_error=1e-4)
    set_particle(state, 3, x=(0.2, -DX))
    err = health.check(state, {"t": 0.5, "steps": 12.0})
    assert err.what == "crossed_wall" and "also: the fluid is compressed" in str(err)
    assert health.failures == {"crossed_wall": 1, "density": 1}


def test_wall_solid_follows_a_rotating_tank():
    scene = tank()
    solver, state, health = checked_solver(scene)
    pivot = np.array([0.2, 0.1])
    th = 0.3
    rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    # the whole tank, water and walls, turned rigidly by 0.3 rad about the pivot
    xs = state.x.numpy()
    xs[:, :2] = (xs[:, :2] - pivot) @ rot.T + pivot
    state.x.assign(xs)
    assert health.check(state, {"t": 1.0, "steps": 1.0}) is None
    in_left_wall = np.array([-1.5 * DX, 0.1])
    set_particle(state, 0, x=rot @ (in_left_wall - pivot) + pivot)
    err = health.check(state, {"t": 1.0, "steps": 1.0})
    assert err is not None and err.what == "crossed_wall" and "fluid particle 0" in err.where
    # a point inside the floor's solid at theta = 0, but below the turned floor now: no leak
    p = np.array([0.38, -1.5 * DX])
    assert (rot.T @ (p - pivot) + pivot)[1] < -3 * DX
    set_particle(state, 0, x=p)
    assert health.check(state, {"t": 1.0, "steps": 1.0}) is None


def test_particle_outside_the_domain_is_lost_or_removed():
    scene = tank()
    solver, state, health = checked_solver(scene)
    far = (0.2, 5.0)
    set_particle(state, 11, x=far, v=(0.0, 3.0))
    err = health.check(state, {"t": 0.2, "steps": 5.0})
    assert err.what == "left_domain" and "fluid particle 11" in err.where and "remove_lost" in err.fix
    # removal: parked at rest out of the way, counted once, checks pass afterwards
    solver, state, health = checked_solver(scene, remove_lost=True)
    set_particle(state, 11, x=far, v=(0.0, 3.0))
    row = {"t": 0.2, "steps": 5.0}
    assert health.check(state, row) is None and row["particles_lost"] == 1
    x11 = state.x.numpy()[11]
    lo, hi = scene.domain
    assert x11[0] < lo[0] and x11[1] < lo[1]
    assert np.all(state.v.numpy()[11] == 0)
    row = {"t": 0.3, "steps": 6.0}
    assert health.check(state, row) is None and row["particles_lost"] == 1


def test_removed_particles_reported_by_run():
    # c0 = 10 times the 3 m/s the water is thrown up at, and walls that only push: a floor that pulled
    # the water back would put its bottom layers under tension (7 % expansion, the check 'expansion')
    b = ws.SceneBuilder(dim=2, dx=DX, c0=30.0, wall_pressure_floor=0.0)
    b.add_fluid_box((0.0, 0.0), (0.2, 0.1))
    b.add_walls(box=((0.0, 0.0), (0.2, 0.15)), open_top=True, name="tank")
    scene = b.build()
    # the water thrown up at 3 m/s: it leaves the open tank, 0.15 m high, by 0.46 m
    v = scene.fluid_v.copy()
    v[:, 1] = 3.0
    scene = scene.replace(fluid_v=v)
    with pytest.raises(ws.SimulationError) as info:
        ws.run(scene, t_end=0.3, output_dt=0.02)
    assert info.value.what == "left_domain"
    # counting, not stopping: this coarse jet also grazes the tank's top edges
    res = ws.run(scene, t_end=0.3, output_dt=0.02, remove_lost=True, health="count")
    assert "left_domain" not in res.stats["health"]["failures"]
    lost = res.series["particles_lost"]
    assert res.stats["particles_lost"] == lost[-1] > 0
    assert np.all(np.diff(lost) >= 0)
    # the fluid's mass stays in the budget
    assert res.series["fluid_mass"][-1] == pytest.approx(res.series["fluid_mass"][0], rel=1e-6)
    # counting without remove_lost parks them too: each output that loses some counts once, and the lost
    # particles, at rest, leave the time step to the water (left to fall they would set it)
    counted = ws.run(scene, t_end=0.3, output_dt=0.02, health="count")
    lost_c = counted.series["particles_lost"]
    assert counted.stats["particles_lost"] == lost_c[-1] > 0
    assert counted.stats["health"]["failures"]["left_domain"] == np.count_nonzero(np.diff(lost_c, prepend=0) > 0)
    assert counted.stats["steps"] == pytest.approx(res.stats["steps"], rel=0.02)
    # the fluid still in the domain matches the count of those not parked
    x = res.particles["x"][:scene.n_fluid]
    lo, hi = scene.domain
    inside = np.all((x >= lo[:2] - 2 * scene.h) & (x <= hi[:2] + 2 * scene.h), axis=1)
    assert scene.n_fluid - inside.sum() == lost[-1]


def test_density_bound_names_the_most_compressed_particle():
    scene = tank()
    with pytest.raises(ws.SimulationError) as info:
        ws.run(scene, t_end=0.02, output_dt=0.01, max_density_error=1e-4)
    err = info.value
    # hydrostatic compression g H / c0^2 at the floor exceeds 1e-4: stopped at t = 0
    assert err.what == "density" and err.time == 0.0
    i = int(err.where.split()[2])
    assert scene.fluid_x[i, 1] == scene.fluid_x[:, 1].min()
    # counting instead of stopping: one failure per output time
    res = ws.run(scene, t_end=0.02, output_dt=0.01, max_density_error=1e-4, health="count")
    assert res.stats["health"]["failures"] == {"density": 3}
    res = ws.run(scene, t_end=0.02, output_dt=0.01, max_density_error=1e-4, health="off")
    assert res.stats["health"]["failures"] == {}


def test_dt_floor():
    scene = tank()
    limit = stability_limit(scene)["limit"]
    with pytest.raises(ws.SimulationError) as info:
        ws.run(scene, t_end=0.02, output_dt=0.01, dt_floor=2 * limit)
    # the first stable dt, computed from the initial state, is already below the floor
    assert info.value.what == "dt_collapse" and info.value.time == 0.0
    assert "dt_floor" in str(info.value) and "cfl" in info.value.fix


def test_oversized_fixed_dt_is_refused_or_stopped():
    scene = tank()
    lim = stability_limit(scene)
    assert lim["limit"] == pytest.approx(0.25 * scene.h / scene.c0, rel=1e-3)
    with pytest.raises(ValueError, match=r"dt=.*exceeds the stability limit") as info:
        ws.run(scene, t_end=0.1, dt=3 * lim["limit"])
    assert f"{lim['limit']:.4g}" in str(info.value) and "force_dt" in str(info.value)
    with pytest.raises(ValueError, match="dt="):
        ws.run(scene, t_end=0.1, dt=-1e-5)
    # forced through: warned, then stopped by the health checks long before t_end
    with pytest.warns(RuntimeWarning, match="force_dt"):
        with pytest.raises(ws.SimulationError) as info:
            ws.run(scene, t_end=1.0, output_dt=0.01, dt=3 * lim["limit"], force_dt=True)
    assert info.value.what in ("density", "nonfinite", "crossed_wall", "left_domain")
    assert info.value.time < 0.2
    assert info.value.fix.startswith("reduce the fixed dt") and "3 times the stability limit" in info.value.fix


def test_fixed_dt_within_the_limit_is_used_exactly():
    scene = tank()
    dt = 0.5 * stability_limit(scene)["limit"]
    res = ws.run(scene, t_end=0.01, output_dt=0.005, dt=dt)
    # every step takes dt except the one that lands on each output time
    assert res.stats["steps"] == 2 * math.ceil(0.005 / dt)
    assert res.stats["health"]["failures"] == {}


def test_bad_health_options():
    scene = tank()
    with pytest.raises(ValueError, match="health="):
        ws.run(scene, t_end=0.01, health="maybe")
    with pytest.raises(ValueError, match="max_density_error"):
        ws.run(scene, t_end=0.01, max_density_error=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ws.run(scene, t_end=0.005, output_dt=0.005, health="off")


def test_usd_written_before_a_failure_stays_valid(tmp_path):
    pytest.importorskip("pxr")
    from warpsph.io.usd import read_usd

    # poisoned after the output at 0.03 s, caught at 0.04 s before the USD frame of 0.04 s
    plant = PlantNaN(0.01, at=0.025)
    usd = tmp_path / "run.usda"
    with pytest.raises(ws.SimulationError) as info:
        ws.run(tank(), t_end=0.1, output_dt=0.01, usd=str(usd), usd_dt=0.02, writers=[plant])
    assert info.value.time == pytest.approx(0.04)
    stage = read_usd(usd)
    np.testing.assert_allclose(stage.times, [0.0, 0.02])
    assert np.all(np.isfinite(stage.points))
    np.testing.assert_allclose(stage.series_times, [0.0, 0.02])


def test_a_particle_near_the_speed_of_sound_is_a_speed_failure():
    scene = tank()
    solver, state, health = checked_solver(scene)
    assert health.check(state, {"t": 0.0, "steps": 0.0}) is None
    # Mach 0.5, beyond the default bound 0.3
    set_particle(state, 5, v=(0.3 * scene.c0, 0.4 * scene.c0))
    row = {"t": 0.25, "steps": 9.0}
    err = health.check(state, row)
    assert err.what == "speed" and err.time == 0.25
    assert err.bound == 0.3 and err.value == pytest.approx(0.5, rel=1e-6)
    assert row["max_mach"] == pytest.approx(0.5, rel=1e-6)
    assert "fluid particle 5" in err.where and "max_mach = 0.3" in str(err) and "Mach 0.5" in str(err)
    assert "c0" in err.fix
    # within a bound given to the run: no failure
    solver, state, health = checked_solver(scene, max_mach=0.6)
    set_particle(state, 5, v=(0.3 * scene.c0, 0.4 * scene.c0))
    assert health.check(state, {"t": 0.25, "steps": 9.0}) is None


def test_expansion_of_the_bulk_fails_a_splash_does_not():
    scene = tank()
    solver, state, health = checked_solver(scene)
    x = scene.fluid_x
    rho = state.rho.numpy()
    # a particle in the middle of the water (full neighbourhood) and one in the top row (half of it
    # in the air), each at 0.9 rho0
    bulk = int(np.argmin(np.sum((x[:, :2] - [0.2, 0.1]) ** 2, axis=1)))
    top = int(np.argmin(np.sum((x[:, :2] - [0.2, x[:, 1].max()]) ** 2, axis=1)))
    rho[top] = 0.9 * scene.rho0
    state.rho.assign(rho)
    row = {"t": 0.1, "steps": 3.0}
    assert health.check(state, row) is None and row["max_expansion"] < 0.01
    rho[bulk] = 0.92 * scene.rho0
    state.rho.assign(rho)
    err = health.check(state, {"t": 0.1, "steps": 3.0})
    assert err.what == "expansion" and err.bound == 0.05 and err.value == pytest.approx(0.08, rel=1e-4)
    assert f"fluid particle {bulk} " in err.where and "max_expansion = 5 %" in str(err)


def test_bounds_are_the_case_s_and_stated_in_the_result():
    res = ws.run(tank(), t_end=0.01, output_dt=0.01)
    bounds = res.stats["health"]["bounds"]
    assert (bounds["max_density_error"], bounds["max_expansion"], bounds["max_mach"]) == (0.03, 0.05, 0.3)
    assert bounds["dt_floor"] == pytest.approx(0.25 * 0.25 * res.scene.h / res.scene.c0)
    res = ws.run(ws.scenes.dam_break(resolution=8), t_end=0.01, output_dt=0.01, max_mach=0.2)
    bounds = res.stats["health"]["bounds"]
    assert (bounds["max_density_error"], bounds["max_mach"]) == (0.08, 0.2)
    assert "given: max_mach" in bounds["from"] and "'dam_break'" in bounds["from"]
    with pytest.raises(ValueError, match="max_mach"):
        ws.run(tank(), t_end=0.01, max_mach=-1.0)


def test_a_coarse_dam_break_passes_the_default_checks():
    # the validation run at coarse resolution, through the impact on the far wall (T = 3.5)
    scene = ws.scenes.dam_break(resolution=10)
    ts = scene.params.time_scale
    res = ws.run(scene, t_end=3.5 / ts, output_dt=0.05 / ts)
    assert res.stats["health"]["failures"] == {}
    # and it reaches speeds a check of c0 would see: Mach above 0.1 at c0 = 10 v_max
    assert 0.1 < np.max(res.series["max_mach"]) < 0.3
