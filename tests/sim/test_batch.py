"""Batched scenes: members placed apart never interact, and a batched sweep gives the sweep's table."""

import warnings

import numpy as np
import pytest

import warpsph as ws
from warpsph.runtime import batch
from warpsph.scene.batch import combine


def test_batched_members_equal_their_solo_runs():
    # with the time step pinned by dt_max, a member's trajectory is its solo trajectory to rounding
    a = ws.scenes.dam_break(dx=0.0146, c0=30.0)
    b = ws.scenes.dam_break(dx=0.0146, c0=30.0, a=0.1)
    kw = dict(output_dt=0.01, dt_max=5e-5)
    members = batch.run_batch([a, b], t_end=[0.05, 0.08], **kw)
    for scene, t_end, res in zip([a, b], [0.05, 0.08], members):
        solo = ws.run(scene, t_end=t_end, **kw)
        np.testing.assert_allclose(res.times, solo.times)
        np.testing.assert_allclose(res.series["front"], solo.series["front"], rtol=2e-5)
        np.testing.assert_allclose(res.series["tank.fy"], solo.series["tank.fy"], rtol=1e-3)
    assert members[0].stats["batch_members"] == 2


def test_batch_refuses_members_with_other_constants():
    a = ws.scenes.dam_break(resolution=10, c0=30.0)
    b = ws.scenes.dam_break(resolution=10, c0=40.0)
    with pytest.raises(ValueError, match="c0"):
        batch.combine([a, b])


@pytest.mark.slow
def test_batched_sloshing_sweep_matches_the_sequential_sweep():
    omegas = [6.0, 8.0]
    batched = ws.sweeps.sloshing(omegas, dx=0.01, periods=2, skip_periods=0.5, batch=True)
    c0 = batched.runs[0].row["c0"]
    sequential = ws.sweeps.sloshing(omegas, dx=0.01, periods=2, skip_periods=0.5, scene_kwargs=dict(c0=c0))
    for rb, rs in zip(batched.runs, sequential.runs):
        assert rb.row["omega"] == rs.row["omega"]
        # a batch takes the smallest time step and the fastest member's output interval, so the
        # fits differ by the scheme's own error, not more
        assert rb.row["amplitude_1"] == pytest.approx(rs.row["amplitude_1"], rel=0.05)
        assert rb.row["phase_lag_1"] == pytest.approx(rs.row["phase_lag_1"], abs=0.05)


def test_damping_zone_moves_with_its_member():
    # a damping zone's x range is plain numbers: the batch must shift it with its scene, or every
    # member but the first would damp the wrong strip
    from warpsph.scene.batch import combine
    from warpsph.features.damping import damping_zone
    scenes = []
    for _ in range(2):
        b = ws.SceneBuilder(dim=2, dx=0.02, c0=10.0)
        b.add_fluid_box((0.0, 0.0), (0.4, 0.1))
        b.add_walls(box=((0.0, 0.0), (0.4, 0.2)), name="tank")
        b.add_component(damping_zone(0.3, 0.4, name="beach"))
        scenes.append(b.build())
    both = combine(scenes)
    zones = [c.kwargs for c in both.components if c.factory == "DampingZone"]
    s0, s1 = both.batch.offsets
    assert s1 - s0 > 0.4
    for z, shift in zip(zones, (s0, s1)):
        assert z["x0"] == pytest.approx(0.3 + shift) and z["x1"] == pytest.approx(0.4 + shift)
    assert zones[1]["name"] == "s1/beach"


def test_a_damping_zone_damps_its_own_member_only():
    # a zone damps at beta_max beyond its x1 ("and beyond"): in a batch that must end at its member's
    # edge. Until 2026-12-25 it did not: every member downstream of another's zone was damped at
    # beta_max all over (the deep-flume ships of members 1 to 5 met no wave, their sea drained,
    # issue 25 item 5). Two identical dam breaks, each with a zone at its far end: the same motion.
    from warpsph.scene.batch import combine
    from warpsph.features.damping import damping_zone

    def tank():
        b = ws.SceneBuilder(dim=2, dx=0.02, c0=10.0)
        b.add_fluid_box((0.0, 0.0), (0.12, 0.16))
        b.add_walls(box=((0.0, 0.0), (0.6, 0.3)), name="tank")
        b.add_component(damping_zone(0.45, 0.6, name="beach"))
        return b.build()
    one = tank()
    both = combine([one, tank()])
    spans = [c.kwargs["reach"] for c in both.components if c.factory == "DampingZone"]
    s0, s1 = both.batch.offsets
    lo, hi = one.domain[0][0], one.domain[1][0]
    # each reaches from the middle of the gap before its member to the middle of the gap after it
    assert spans[0][0] < s0 + lo and s0 + hi < spans[0][1] < s1 + lo
    assert spans[1][0] == pytest.approx(spans[0][1]) and spans[1][1] > s1 + hi
    res = ws.run(both, t_end=0.15, device="cpu", dt=2e-4, output_dt=0.05, health="count")
    n = both.batch.fluid_counts[0]
    v = res.particles["v"][:both.n_fluid]
    ke = [float(np.sum(v[k * n:(k + 1) * n] ** 2)) for k in range(2)]
    assert ke[0] > 0.0
    assert ke[1] == pytest.approx(ke[0], rel=1e-3)  # damped by member 0's zone it had 27 % of it


def test_batch_refuses_a_component_that_declares_no_placement():
    # a feature that cannot say how its arguments move with a member is refused, not guessed
    b = ws.SceneBuilder(dim=2, dx=0.02, c0=10.0)
    b.add_fluid_box((0.0, 0.0), (0.6, 0.2))
    b.add_walls(box=((0.0, 0.0), (0.6, 0.4)), name="tank")
    b.add_component(ws.ComponentSpec("mypkg.myfeature", "MyFeature", dict(group="tank", x=0.3), placement=None))
    sc = b.build()
    from warpsph.scene.batch import combine
    with pytest.raises(NotImplementedError, match="MyFeature"):
        combine([sc, sc])


def test_health_is_counted_per_member():
    # member 1 starts 20 % compressed: its own health must fail, member 0's must not, and the
    # batch total keeps both
    def tank():
        b = ws.SceneBuilder(dim=2, dx=0.02, c0=10.0)
        b.add_fluid_box((0.0, 0.0), (0.2, 0.1))
        b.add_walls(box=((0.0, 0.0), (0.2, 0.2)), name="tank")
        return b.build()
    calm, squeezed = tank(), tank()
    squeezed = squeezed.replace(fluid_rho=squeezed.fluid_rho * 1.2)
    res = batch.run_batch([calm, squeezed], 0.004, device="cpu", health="count", output_dt=0.002)
    h0, h1 = res[0].stats["health"], res[1].stats["health"]
    assert h0["failures"] == {}
    assert h1["failures"].get("density", 0) >= 2
    assert h1["batch_failures"] == h0["batch_failures"] and h1["batch_failures"].get("density", 0) >= 2
    assert np.max(res[0].series["max_compression"]) < 0.05
    assert np.max(res[1].series["max_compression"]) > 0.1


def test_a_batch_far_along_x_warns():
    # float32 positions 300 m from the origin are 3.1e-5 m apart, 1.5e-3 of dx = 0.02 m: past FAR_ROUNDING, the
    # forces see positions rounded by that much; at 100 m (3.8e-4 of dx) the deep-flume ships ran clean
    b = ws.SceneBuilder(dim=2, dx=0.02)
    b.add_fluid_box((0.0, 0.0), (0.2, 0.1))
    b.add_walls(box=((0.0, 0.0), (0.2, 0.2)))
    scene = b.build()
    with pytest.warns(UserWarning, match="float32 positions are 3.1e-05 m apart"):
        combine([scene], offset=300.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        combine([scene], offset=100.0)
        combine([scene] * 3)
