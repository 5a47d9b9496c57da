"""USD export: the stage a run writes must hold the run's own state and series, frame by frame."""

import json
import math

import numpy as np
import pytest

pxr = pytest.importorskip("pxr")

import warpsph as ws  # noqa: E402
from warpsph.io.usd import colormap, extrude_pieces, rigid_fit  # noqa: E402
from warpsph.features.moving_walls import prescribed_rotation, rotation_angle  # noqa: E402


class Recorder:
    """A frame writer that keeps copies of what the USD writer was given."""

    def __init__(self, dt):
        self.dt = dt
        self.frames = []

    def open(self, scene, solver):
        pass

    def write(self, frame):
        self.frames.append(dict(t=frame.t, x=frame.x.copy(), v=frame.v.copy(), p=frame.p.copy(),
                                rho=frame.rho.copy()))

    def close(self):
        pass


def compliance_errors(path):
    """Errors (not warnings) of USD's compliance checks on a stage.

    usd-core up to 24.x ships ``UsdUtils.ComplianceChecker``; later releases (26.11 here) removed it
    in favour of the UsdValidation framework, whose registered validators cover the same rules.
    """
    from pxr import Usd, UsdUtils

    if hasattr(UsdUtils, "ComplianceChecker"):
        checker = UsdUtils.ComplianceChecker()
        checker.CheckCompliance(str(path))
        return list(checker.GetErrors()) + list(checker.GetFailedChecks())
    from pxr import UsdValidation

    stage = Usd.Stage.Open(str(path))
    ctx = UsdValidation.ValidationContext(UsdValidation.ValidationRegistry().GetOrLoadAllValidators())
    return [f"{e.GetName()}: {e.GetMessage()}" for e in ctx.Validate(stage)
            if e.GetType() == UsdValidation.ValidationErrorType.Error]


AMP, OMEGA, PIVOT, WIDTH = 0.2, 8.0, (0.2, -0.05), 0.25


def rotating_tank():
    b = ws.SceneBuilder(dim=2, dx=0.02)
    b.add_fluid_box((0.0, 0.0), (0.4, 0.1))
    b.add_walls(box=((0.0, 0.0), (0.4, 0.3)), name="tank")
    b.add_component(prescribed_rotation("tank", pivot=PIVOT, amplitude=AMP, omega=OMEGA))
    b.width = WIDTH
    b.name = "rotating_tank"
    b.params = {"pivot": np.array(PIVOT), "omega": OMEGA, "label": "forced roll", "table": [[1, 2], [3, 4]]}
    return b.build()


@pytest.fixture(scope="module")
def tank_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("usd") / "tank.usd"
    scene = rotating_tank()
    rec = Recorder(0.01)
    res = ws.run(scene, 0.1, output_dt=0.01, usd=str(path), writers=[rec])
    return scene, res, rec, path, ws.io.read_usd(path)


def test_stage_opens_and_passes_compliance(tank_run):
    from pxr import Usd, UsdGeom

    scene, res, rec, path, data = tank_run
    stage = Usd.Stage.Open(str(path))
    assert stage is not None
    assert compliance_errors(path) == []
    assert open(path, "rb").read(8) == b"PXR-USDC"  # binary crate by default
    assert UsdGeom.GetStageUpAxis(stage) == "Y"
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    m = data.metadata
    assert m["kilogramsPerUnit"] == 1.0
    assert m["timeCodesPerSecond"] == pytest.approx(100.0)
    assert m["startTimeCode"] == 0.0 and m["endTimeCode"] == pytest.approx(10.0)
    cld = m["customLayerData"]
    assert cld["warpsph_version"] == ws.__version__
    assert cld["run"]["t_end"] == 0.1 and cld["run"]["cfl"] == 0.25
    assert cld["scene"]["dx"] == scene.dx and cld["scene"]["name"] == "rotating_tank"
    sp = cld["scene_params"]
    assert list(sp["pivot"]) == list(PIVOT) and sp["omega"] == OMEGA and sp["label"] == "forced roll"
    assert json.loads(sp["table"]) == [[1, 2], [3, 4]]


def test_one_sample_per_frame_and_points_equal_the_state(tank_run):
    scene, res, rec, path, data = tank_run
    nf = scene.n_fluid
    assert len(rec.frames) == len(res.times) == 11
    np.testing.assert_allclose(data.times, res.times, rtol=0, atol=1e-12)
    assert data.points.shape == (11, nf, 3)
    for k, fr in enumerate(rec.frames):
        np.testing.assert_array_equal(data.points[k], fr["x"][:nf])
        np.testing.assert_array_equal(data.velocities[k], fr["v"][:nf])
        np.testing.assert_array_equal(data.pressure[k], fr["p"][:nf])
        np.testing.assert_array_equal(data.density[k], fr["rho"][:nf])
        np.testing.assert_array_equal(data.ids[k], np.arange(nf))
    np.testing.assert_array_equal(data.points[-1][:, :2], res.particles["x"][:nf].astype(np.float32))
    assert data.widths == pytest.approx(scene.dx)


def test_tank_transform_follows_the_rotation(tank_run):
    scene, res, rec, path, data = tank_run
    tank = data.bodies["tank"]
    assert len(tank.times) == len(res.times)
    # the prim's rotation is the run's own angle series, and the analytic motion
    np.testing.assert_allclose(tank.angle, res.series["tank.angle"], rtol=0, atol=2e-6)
    np.testing.assert_allclose(tank.angle, rotation_angle(res.times, AMP, OMEGA)[0], rtol=0, atol=2e-6)
    assert np.ptp(tank.angle) > 0.1
    # the transform carries the t = 0 wall particles onto the recorded wall particles of every frame
    for k, fr in enumerate(rec.frames):
        moved = tank.transform(scene.wall_x, k)
        np.testing.assert_allclose(moved, fr["x"][scene.n_fluid:], rtol=0, atol=2e-6)
    # the pivot of the ops is the group's t = 0 centroid, the rotation about the prescribed pivot
    # moves that centroid by R(c0 - p) + p - c0
    c0 = scene.wall_x.mean(axis=0)
    np.testing.assert_allclose(tank.pivot, c0, atol=1e-12)
    th = res.series["tank.angle"]
    r = c0[:2] - np.array(PIVOT)
    d = np.stack([np.cos(th) * r[0] - np.sin(th) * r[1], np.sin(th) * r[0] + np.cos(th) * r[1]], 1) - r
    np.testing.assert_allclose(tank.translation[:, :2], d, atol=2e-6)
    assert np.max(tank.attributes["fitResidual"][1]) < 2e-6


def test_body_attributes_are_the_series(tank_run):
    scene, res, rec, path, data = tank_run
    tank = data.bodies["tank"]
    for key in ("moment", "angle", "fx", "fy"):
        t, val = tank.attributes[key]
        np.testing.assert_allclose(t, res.times, atol=1e-12)
        np.testing.assert_array_equal(val, res.series[f"tank.{key}"])
    for key, val in res.series.items():
        np.testing.assert_array_equal(data.series[key], val)


def test_colours_follow_the_recorded_scale(tank_run):
    scene, res, rec, path, data = tank_run
    cs = data.metadata["colorScale"]
    H = scene.fluid_x[:, 1].max() - scene.fluid_x[:, 1].min() + scene.dx
    assert cs["quantity"] == "speed" and cs["min"] == 0.0
    assert cs["max"] == pytest.approx(math.sqrt(2 * 9.81 * H), rel=1e-12)
    for k in (0, 5, 10):
        speed = np.linalg.norm(data.velocities[k].astype(np.float64), axis=1)
        np.testing.assert_allclose(data.colors[k], colormap(speed, cs["min"], cs["max"]), atol=1e-6)
    # viridis ends: dark purple at the bottom of the scale, yellow at the top
    np.testing.assert_allclose(colormap([-1.0, 0.0, 1.0, 5.0], 0.0, 1.0)[[0, 1, 2, 3]][:, 2],
                               [0.329415, 0.329415, 0.143936, 0.143936], atol=1e-6)


def test_tank_mesh_is_the_closed_wall_solid(tank_run):
    scene, res, rec, path, data = tank_run
    tank = data.bodies["tank"]
    assert tank.points[:, 2].min() == pytest.approx(-WIDTH / 2)
    assert tank.points[:, 2].max() == pytest.approx(WIDTH / 2)
    # volume by the divergence theorem: positive and exact only for closed, outward-wound faces
    vol = 0.0
    start = 0
    for n in tank.face_counts:
        f = tank.points[tank.face_indices[start:start + n]]
        start += n
        for j in range(1, n - 1):
            vol += np.dot(f[0], np.cross(f[j], f[j + 1])) / 6.0
    t = 3 * scene.dx  # box walls get ceil(2h/dx) = 3 layers
    exact = ((0.4 + 2 * t) * (0.3 + 2 * t) - 0.4 * 0.3) * WIDTH
    assert vol == pytest.approx(exact, rel=1e-6)  # mesh points are float32 (USD point3f)


def test_fixed_walls_subset_and_every_kth_frame_in_text(tmp_path):
    scene = ws.scenes.dam_break(resolution=5)
    path = tmp_path / "dam.usda"
    rec = Recorder(0.01)
    res = ws.run(scene, 0.05, output_dt=0.01, usd=str(path), usd_options=dict(fluid_every=2, fluid_subset=3),
                 writers=[rec])
    assert open(path, "rb").read(9) == b"#usda 1.0"
    assert compliance_errors(path) == []
    data = ws.io.read_usd(path)
    nf = scene.n_fluid
    sel = np.arange(0, nf, 3)
    np.testing.assert_allclose(data.times, res.times[::2], atol=1e-12)  # frames 0, 2, 4
    for k, fr in zip(range(len(data.times)), rec.frames[::2]):
        np.testing.assert_array_equal(data.ids[k], sel)
        np.testing.assert_array_equal(data.points[k], fr["x"][sel])
    tank = data.bodies["tank"]
    assert len(tank.times) == len(res.times) == 6
    np.testing.assert_array_equal(tank.angle, 0.0)
    np.testing.assert_array_equal(tank.translation, 0.0)
    np.testing.assert_array_equal(data.series["front"], res.series["front"])


def test_3d_walls_are_boxes_with_identity_pose(tmp_path):
    scene = ws.scenes.hydrostatic_tank(0.05, depth=0.1, length=0.2, dim=3)
    path = tmp_path / "box.usdc"
    res = ws.run(scene, 0.004, output_dt=0.002, usd=str(path))
    assert compliance_errors(path) == []
    data = ws.io.read_usd(path)
    tank = data.bodies["tank"]
    assert len(tank.times) == len(res.times) == 3
    np.testing.assert_allclose(tank.matrix, np.broadcast_to(np.eye(4), tank.matrix.shape), atol=1e-12)
    assert len(tank.face_counts) == 6 * len(scene.wall_groups[0].pieces)
    np.testing.assert_array_equal(data.points[-1], res.particles["x"][:scene.n_fluid].astype(np.float32))


def test_cli_usd_flag(tmp_path):
    from warpsph.cli import main

    path = tmp_path / "cli.usd"
    assert main(["hydrostatic", "--dx", "0.05", "--t-end", "0.01", "--output-dt", "0.005", "--usd", str(path),
                 "--usd-dt", "0.0025", "--quiet"]) == 0
    data = ws.io.read_usd(path)
    np.testing.assert_allclose(data.times, [0.0, 0.0025, 0.005, 0.0075, 0.01], atol=1e-12)
    assert data.metadata["timeCodesPerSecond"] == pytest.approx(400.0)
    assert data.metadata["customLayerData"]["run"]["t_end"] == 0.01
    # the series row goes at the time it was measured: every output time, not every frame
    np.testing.assert_allclose(data.series_times, [0.0, 0.005, 0.01], atol=1e-12)


def test_rigid_fit_and_extrusion_exact():
    rng = np.random.default_rng(1)
    x0 = np.zeros((40, 3))
    x0[:, :2] = rng.normal(size=(40, 2))
    th = 1.1
    R = np.array([[math.cos(th), -math.sin(th), 0], [math.sin(th), math.cos(th), 0], [0, 0, 1]])
    x = x0 @ R.T + [0.3, -0.2, 0.0]
    c0, d, Rf, res = rigid_fit(x0, x, 2)
    np.testing.assert_allclose(Rf, R, atol=1e-12)
    np.testing.assert_allclose(c0 + d + (x0 - c0) @ Rf.T, x, atol=1e-12)
    assert res < 1e-12
    # a clockwise square is turned round: faces still outward
    pts, counts, idx = extrude_pieces([np.array([[0, 0], [0, 1], [1, 1], [1, 0]], float)], 2, 2.0)
    assert counts == [4, 4, 4, 4, 4, 4] and len(pts) == 8
    top = pts[idx[:4]]
    assert np.all(top[:, 2] == 1.0)
    area = 0.5 * np.sum(top[:, 0] * np.roll(top[:, 1], -1) - np.roll(top[:, 0], -1) * top[:, 1])
    assert area == 1.0


@pytest.mark.parametrize("kw, word", [
    (dict(usd="out.abc"), "usd="), (dict(usd="o.usd", usd_dt=-1.0), "usd_dt"),
    (dict(usd="o.usd", usd_options=dict(fluid_every=0)), "fluid_every"),
    (dict(usd="o.usd", usd_options=dict(color_by="vorticity")), "color_by"),
    (dict(usd="o.usd", usd_options=dict(color_range=(1.0, 0.0))), "color_range"),
    (dict(usd="o.usdc", usd_options=dict(ascii=True)), "ascii"),
])
def test_bad_usd_arguments(kw, word, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scene = ws.scenes.hydrostatic_tank(0.05, depth=0.1, length=0.2)
    with pytest.raises(ValueError, match=word):
        ws.run(scene, 0.01, **kw)


def test_bad_subset(tmp_path):
    scene = ws.scenes.hydrostatic_tank(0.05, depth=0.1, length=0.2)
    with pytest.raises(ValueError, match="fluid_subset"):
        ws.run(scene, 0.01, usd=str(tmp_path / "s.usd"), usd_options=dict(fluid_subset=[scene.n_fluid + 5]))


def test_ballast_ship_roll_on_the_hull_prim(tmp_path):
    if not hasattr(ws.scenes, "ballast_ship"):
        pytest.skip("ws.scenes.ballast_ship does not exist yet")
    scene = ws.scenes.ballast_ship(case=1, H=0.625, dx=0.04, thicken_walls=True)
    path = tmp_path / "ship.usd"
    res = ws.run(scene, 0.1, output_dt=0.02, usd=str(path))
    assert compliance_errors(path) == []
    data = ws.io.read_usd(path)
    hulls = [b for b in data.bodies.values() if "roll" in b.attributes] or [data.bodies["hull"]]
    hull = hulls[0]
    # the prim's rotation is relative to the scene's t = 0 pose
    np.testing.assert_allclose(hull.angle, res.series["roll"] - res.series["roll"][0], rtol=0, atol=1e-5)
    np.testing.assert_array_equal(hull.attributes["roll"][1], res.series["roll"])


def test_floating_box_roll_on_the_body_prim(tmp_path):
    """A free rigid body: the prim's rotation is the body's roll (relative to its t = 0 heel)."""
    floating = pytest.importorskip("warpsph.cases.floating.scene")
    roll0 = 0.3
    scene = floating.boxes_in_tank(0.03, boxes=[dict(name="box", x=0.5, draft=0.08, width=0.24, height=0.2,
                                                     mass=19.2, roll=roll0, primary=True)],
                                   tank_length=1.0, depth=0.3, c0=15.0)
    path = tmp_path / "box.usd"
    rec = Recorder(0.02)
    res = ws.run(scene, 0.2, output_dt=0.02, usd=str(path), writers=[rec])
    assert compliance_errors(path) == []
    data = ws.io.read_usd(path)
    box = data.bodies["box"]
    assert res.series["roll"][0] == pytest.approx(roll0)
    assert np.ptp(res.series["roll"]) > 1e-3  # the heeled box rights itself
    np.testing.assert_allclose(box.angle, res.series["roll"] - roll0, rtol=0, atol=2e-6)
    for key in ("roll", "heave", "sway", "moment", "fx", "fy"):
        np.testing.assert_array_equal(box.attributes[key][1], res.series[f"box.{key}"] if key not in
                                      ("roll", "heave", "sway") else res.series[key])
    g = next(g for g in scene.wall_groups if g.name == "box")
    for k, fr in enumerate(rec.frames):
        moved = box.transform(scene.wall_x[g.start:g.start + g.count], k)
        np.testing.assert_allclose(moved, fr["x"][scene.n_fluid + g.start:][:g.count], rtol=0, atol=5e-6)
