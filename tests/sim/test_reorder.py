"""Sorting the fluid by grid cell changes no output (issue 16, item 1).

``reorder_every`` sorts the fluid particles by hash-grid cell between blocks of steps
(:mod:`warpsph.sim.reorder`). Every array indexed by fluid particle must follow the permutation,
and the hash grid be rebuilt, or an output recorded right after a reorder reads one particle's
pressure at another's position: the sloshing tank's vertical load was -3 N/m instead of -216.

How close "equal" is: the reorder falls after the last step before the record, so the state at the
record is bitwise that of a run without reordering, only permuted (checked below: the final
particles and the frames are identical). What the permutation changes is the order in which the
output-time passes (wall loads, pressure probes) add up their neighbours: each wall particle's load
is a float32 sum of some tens of pair terms, rounded at about 1e-7 of the largest, and a group's
load a float64 sum of these. So loads agree to RTOL = 1e-6 of the fluid's weight, moments to 1e-6 of
the weight times the tank's half length, pressures to 1e-6 of rho0 g H; what does not sum over
neighbours (time, steps, health counts, particle extents) is identical. The stale data of the
defect were off by the whole scale (213 N/m for a weight of 188 N/m), six orders beyond.
"""

import dataclasses
import math

import numpy as np
import pytest

import warpsph as ws

RTOL = 1e-6
EXACT = ("t", "dt", "steps", "fluid_mass", "nonfinite", "max_density_error", "max_compression", "particles_lost",
         "particles_in_wall", "min_stable_dt", "compartment_changes", "front", "column_height", "tank.angle", "roll",
         "max_mach", "max_expansion")
"""Series identical after a reorder: the clock, counts, extremes, extents and prescribed motions."""


def with_probes(scene, probes: dict):
    """``scene`` with pressure probes at ``probes`` (name -> 2D point, m, in the lab frame)."""
    return dataclasses.replace(scene, pressure_probes={k: np.array([x, y, 0.0]) for k, (x, y) in probes.items()})


def scales(scene, depth: float) -> dict:
    """The scale of each series the reorder may change by rounding: the fluid's weight (N/m) for
    loads, weight times half the domain's length (N) for moments per metre, rho0 g depth (Pa) for
    pressures, the depth (m) for surface heights, weight times depth (J/m) for energies."""
    g = scene.physics.gravity
    mass = float(np.sum(scene.fluid_mass))
    weight = mass * g
    lo, hi = scene.domain
    out = {"mass": mass}
    for grp in scene.wall_groups:
        out[f"{grp.name}.fx"] = out[f"{grp.name}.fy"] = weight
        out[f"{grp.name}.moment"] = weight * 0.5 * float(hi[0] - lo[0])
    out["moment_per_m"] = out.get("tank.moment", 0.0)
    out["moment"] = out["moment_per_m"] * scene.width
    for name in scene.pressure_probes:
        out[name] = scene.rho0 * g * depth
    for name in scene.elevation_probes:
        out[name] = depth
    # the budgets and the masses per compartment are sums over the fluid in memory order
    out["kinetic_energy"] = out["potential_energy"] = weight * depth
    return out


def scale_of(key: str, scale: dict) -> float:
    """The scale of series ``key``; a compartment's fluid mass ("mass.<name>") has the whole fluid's."""
    if key.startswith("mass."):
        key = "mass"
    assert key in scale, f"no scale for series {key!r}: say how close it must be after a reorder"
    return scale[key]


def assert_same_record(plain, reordered, k: int, scale: dict, rtol: float = RTOL, *, exact: bool = True):
    """Output ``k`` of the two runs: identical where nothing is summed over neighbours (with
    ``exact``; else to ``rtol`` of the value, or of 1 for fractions and counts), the rest equal to
    ``rtol`` of the series' scale."""
    assert set(plain.series) == set(reordered.series)
    for key in plain.series:
        a, b = plain.series[key][k], reordered.series[key][k]
        if key in EXACT:
            assert a == b if exact else math.isclose(a, b, rel_tol=rtol, abs_tol=rtol), (key, a, b)
        else:
            ref = scale_of(key, scale)
            assert abs(a - b) <= rtol * ref, (key, a, b, abs(a - b) / ref)


class Frames:
    """Frame writer that keeps every frame's arrays and the solver's memory order."""

    def __init__(self, dt):
        self.dt = dt
        self.frames = []

    def open(self, scene, solver):
        pass

    def write(self, frame):
        self.frames.append(dict(t=frame.t, x=frame.x.copy(), v=frame.v.copy(), rho=frame.rho.copy(),
                                p=frame.p.copy(), fluid_ids=frame.solver.fluid_ids.numpy().copy()))

    def close(self):
        pass


@pytest.fixture(scope="module")
def sloshing():
    """The issue's example: 129 steps of 1e-4 s to the output at 0.0128 s, a reorder every 129."""
    scene = with_probes(ws.scenes.sloshing_tank(4.0, dx=0.006), {"p_bottom": (0.32, 0.006), "p_corner": (0.012, 0.009)})
    kw = dict(t_end=0.0256, output_dt=0.0128, dt=1e-4)
    return scene, ws.run(scene, reorder_every=0, **kw), ws.run(scene, reorder_every=129, **kw)


def test_loads_moment_and_probes_right_after_a_reorder(sloshing):
    scene, plain, reordered = sloshing
    # the step that lands on 0.0128 s is step 129: the reorder falls in the launch that reaches it
    assert list(plain.series["steps"]) == list(reordered.series["steps"]) == [0, 129, 258]
    # -216 N/m for a weight of 188 N/m in the abrupt start's acoustic transient, the figure (-171
    # with floor_fluid_at_walls=True, the default from 2026-12-16 to 2026-12-21); the defect recorded -3
    assert plain.series["tank.fy"][1] == pytest.approx(-216.0, abs=1.0)
    assert_same_record(plain, reordered, 0, scales(scene, 0.03))
    assert_same_record(plain, reordered, 1, scales(scene, 0.03))


def test_runs_that_reorder_drift_apart_only_by_rounding(sloshing):
    # from step 130 on the two runs sum in different orders; 129 steps later (and right after the
    # second reorder) they still agree to 1e-4 of each scale, where stale data were off by all of it
    scene, plain, reordered = sloshing
    assert_same_record(plain, reordered, 2, scales(scene, 0.03), rtol=1e-4, exact=False)


def test_reorder_right_before_the_last_record(tmp_path):
    # a dam break at the adaptive time step: the first reorder falls in the launch that reaches
    # the last output time, after which the run records, writes a frame and returns its particles
    scene = ws.scenes.dam_break(resolution=16)
    scene = with_probes(scene, {"p_wall": (0.004, 0.01), "p_low": (0.05, 0.02), "p_mid": (0.1, 0.1)})
    scene = dataclasses.replace(scene, elevation_probes={"h_column": 0.05})
    kw = dict(t_end=0.04, output_dt=0.02)
    frames_plain, frames_sorted = Frames(0.02), Frames(0.02)
    plain = ws.run(scene, reorder_every=0, writers=[frames_plain], **kw)
    n_last = int(plain.series["steps"][-1])
    reordered = ws.run(scene, reorder_every=n_last, writers=[frames_sorted], **kw)
    depth = float(scene.fluid_x[:, 1].max()) + 0.5 * scene.dx
    for k in range(len(plain.times)):
        assert_same_record(plain, reordered, k, scales(scene, depth))
    # the reorder happened, right before the last frame, and moved most particles
    last = frames_sorted.frames[-1]
    assert np.count_nonzero(last["fluid_ids"] != np.arange(scene.n_fluid)) > scene.n_fluid // 2
    assert np.array_equal(frames_sorted.frames[-2]["fluid_ids"], np.arange(scene.n_fluid))
    # the state is that of the plain run, given back in the scene's order: bit for bit
    for key in ("x", "v", "rho", "p"):
        np.testing.assert_array_equal(reordered.particles[key], plain.particles[key], err_msg=key)
        for a, b in zip(frames_plain.frames, frames_sorted.frames):
            assert a["t"] == b["t"]
            np.testing.assert_array_equal(b[key], a[key], err_msg=f"frame at t = {a['t']}: {key}")
    assert math.isclose(reordered.stats["steps"], n_last)


def test_usd_stage_follows_the_scene_particles(tmp_path):
    # the USD writer addresses particles by scene index (ids, a fluid subset): a stage written
    # right after a reorder holds the same particles with the same values as one without reordering
    pytest.importorskip("pxr")
    from warpsph.io.usd import read_usd

    scene = ws.scenes.dam_break(resolution=16)
    kw = dict(t_end=0.02, output_dt=0.01, usd_options=dict(fluid_subset=40))
    plain = ws.run(scene, reorder_every=0, usd=str(tmp_path / "plain.usda"), **kw)
    ws.run(scene, reorder_every=int(plain.series["steps"][-1]), usd=str(tmp_path / "sorted.usda"), **kw)
    a, b = read_usd(tmp_path / "plain.usda"), read_usd(tmp_path / "sorted.usda")
    np.testing.assert_array_equal(a.times, b.times)
    for key in ("ids", "points", "velocities", "pressure", "density"):
        np.testing.assert_array_equal(getattr(b, key), getattr(a, key), err_msg=key)
