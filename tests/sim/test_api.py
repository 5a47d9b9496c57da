"""Bad input, scene composition and the command line."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import warpsph as ws


@pytest.mark.parametrize("dx", [0.0, -0.01, float("nan")])
def test_bad_spacing(dx):
    with pytest.raises(ValueError, match="dx="):
        ws.SceneBuilder(dim=2, dx=dx)


@pytest.mark.parametrize("h_factor", [0.9, 2.5])
def test_bad_smoothing_length(h_factor):
    with pytest.raises(ValueError, match="h_factor"):
        ws.SceneBuilder(dim=2, dx=0.01, h_factor=h_factor)


def test_fluid_overlapping_walls():
    b = ws.SceneBuilder(dim=2, dx=0.01)
    b.add_fluid_box((-0.05, 0.0), (0.2, 0.1))
    b.add_walls(box=((0.0, 0.0), (0.4, 0.3)))
    with pytest.raises(ValueError, match="overlap the walls"):
        b.build()


def test_fluid_outside_walls():
    b = ws.SceneBuilder(dim=2, dx=0.01)
    b.add_fluid_box((1.0, 0.0), (1.2, 0.1))
    b.add_walls(box=((0.0, 0.0), (0.4, 0.3)))
    with pytest.raises(ValueError, match="outside the walls"):
        b.build()


def test_bad_run_arguments():
    scene = ws.scenes.hydrostatic_tank(dx=0.05, depth=0.2, length=0.4)
    with pytest.raises(ValueError, match="t_end"):
        ws.run(scene, t_end=0.0)
    with pytest.raises(ValueError, match="t_end"):
        ws.run(scene, t_end=-1.0)
    with pytest.raises(ValueError, match="device="):
        ws.run(scene, t_end=0.01, device="tpu:3")


def test_polyline_walls_follow_the_side_rule():
    # a tank drawn counter-clockwise with side="right" grows its layers outwards
    b = ws.SceneBuilder(dim=2, dx=0.01)
    b.add_walls(polyline=[(0, 0.3), (0, 0), (0.4, 0), (0.4, 0.3)], side="right", name="tank")
    b.add_fluid_box((0, 0), (0.4, 0.1))
    scene = b.build()
    w = scene.wall_x
    assert np.all((w[:, 0] < 0) | (w[:, 0] > 0.4) | (w[:, 1] < 0))
    # rows at (k + 1/2) dx from the wet face
    below = w[(w[:, 0] > 0.05) & (w[:, 0] < 0.35), 1]
    np.testing.assert_allclose(np.unique(np.round(below, 6)), [-0.025, -0.015, -0.005])


def _fresh_python(code, *args):
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    return out.stdout


# every scene of ws.scenes loads the feature modules it declares and no other (a feature's Warp
# module compiles only where it is used), and no other case's modules: scene -> (a coarse call,
# the features it must load)
PADDLE = "__import__('warpsph.features.moving_walls.paddle', fromlist=['piston'])"
SCENE_FEATURES = {
    "hydrostatic_tank": ("ws.scenes.hydrostatic_tank(dx=0.05)", set()),
    "dam_break": ("ws.scenes.dam_break(resolution=6)", set()),
    "sloshing_tank": ("ws.scenes.sloshing_tank(4.0, dx=0.008)", {"moving_walls"}),
    "boxes_in_tank": ("ws.scenes.boxes_in_tank(0.04, boxes=[dict(name='box', x=0.5, draft=0.06, width=0.24, "
                      "height=0.2, mass=19.2)], tank_length=1.0, depth=0.3, c0=15.0)", {"rigid"}),
    "ballast_ship": ("ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True)", {"rigid", "moving_walls", "damping"}),
    "ballast_flume": ("ws.scenes.ballast_flume(dx=0.05)", {"moving_walls", "damping"}),
    "wave_flume": (f"ws.scenes.wave_flume(0.05, maker={PADDLE}.piston(period=0.6, height=0.02), depth=0.2, "
                   "length=2.0, probes=(0.3,))", {"moving_walls", "damping"}),
    "ren2015_box_flume": ("ws.scenes.ren2015_box_flume(0.05)", {"rigid", "moving_walls"}),
    "hadzic_box_flume": ("ws.scenes.hadzic_box_flume(0.025)", {"rigid", "moving_walls"}),
    "tuned_tank_spheric_tc9": ("ws.scenes.tuned_tank_spheric_tc9('water', dx=0.03, t_end=1.0)", {"rigid"}),
    "sloshing_spheric_tc10": ("ws.scenes.sloshing_spheric_tc10(dx=0.045, t_end=0.01)", {"moving_walls"}),
}
CASE_OF_SCENE = {"hydrostatic_tank": "hydrostatic", "dam_break": "dam_break", "sloshing_tank": "sloshing",
                 "boxes_in_tank": "floating", "ballast_ship": "ballast", "ballast_flume": "ballast",
                 "wave_flume": "waves", "ren2015_box_flume": "waves", "hadzic_box_flume": "waves",
                 "tuned_tank_spheric_tc9": "tuned_tank", "sloshing_spheric_tc10": "impact"}


def test_every_scene_is_checked_for_its_imports():
    assert set(SCENE_FEATURES) == set(ws.scenes.__all__) == set(CASE_OF_SCENE)


# What a scene loads in a fresh interpreter that has imported warpsph: its declared features and the
# warpsph modules loaded once it has built and run. One interpreter imports warpsph, then forks a child
# per scene, which starts from that state as a new interpreter would (Warp is started in the child,
# by the run); a fresh interpreter per scene took twice as long (2026-12-19: 22 s against 11 s).
_SCENE_IMPORTS = """
import json, os, sys
import warpsph as ws

def imports(expr):
    scene = eval(expr)
    ws.run(scene, t_end=0.002, output_dt=0.001)
    declared = sorted({c.module.split('.')[2] for c in scene.components if c.module.startswith('warpsph.features.')})
    return [declared, sorted(m for m in sys.modules if m.startswith('warpsph'))]

for name, expr in json.loads(sys.argv[1]).items():
    if not hasattr(os, "fork"):  # (Windows) the fixture passes one scene per interpreter
        print("SCENE", json.dumps([name, imports(expr)]))
        continue
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read)
        try:
            out = imports(expr)
        except BaseException as e:
            out = repr(e)
        with os.fdopen(write, "w") as f:
            f.write(json.dumps(out))
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as f:
        out = json.loads(f.read())
    os.waitpid(pid, 0)
    print("SCENE", json.dumps([name, out]))
"""


@pytest.fixture(scope="module")
def scene_imports():
    if hasattr(os, "fork"):
        runs = [{name: expr for name, (expr, _) in SCENE_FEATURES.items()}]
    else:
        runs = [{name: expr} for name, (expr, _) in SCENE_FEATURES.items()]
    found = {}
    for scenes in runs:
        lines = _fresh_python(_SCENE_IMPORTS, json.dumps(scenes)).splitlines()
        found.update(json.loads(line[len("SCENE "):]) for line in lines if line.startswith("SCENE "))
    return found


@pytest.mark.parametrize("name", sorted(SCENE_FEATURES))
def test_each_scene_imports_only_its_features(name, scene_imports):
    expr, features = SCENE_FEATURES[name]
    assert not isinstance(scene_imports[name], str), scene_imports[name]  # the child's exception
    declared, mods = scene_imports[name]
    assert set(declared) == features
    # a feature's spec (no Warp code) may be imported by a scene module; its component and kernels not
    loaded = {m.split(".")[2] for m in mods if m.startswith("warpsph.features.") and m.endswith((".component", ".kernels"))}
    assert loaded == features
    for feature in loaded:
        assert f"warpsph.features.{feature}.kernels" in mods
    assert "warpsph.sim.kernels.fluid" in mods
    cases = {m.split(".")[2] for m in mods if m.startswith("warpsph.cases.") and m.count(".") >= 2} - {"params"}
    assert cases == {CASE_OF_SCENE[name]}
    assert "warpsph.io.usd" not in mods


def test_the_time_step_follows_the_speed():
    # a dam break speeds up from rest: the adaptive step must shrink with the largest signal speed,
    # dt = cfl h / (c0 + |u|max) once that is the tightest limit (linear EOS: c = c0 everywhere)
    scene = ws.scenes.dam_break(resolution=8)
    cfl = 0.25
    res = ws.run(scene, t_end=0.2, output_dt=0.02, cfl=cfl)
    dt = res.series["dt"]
    # at rest the acoustic limit is cfl h / c0; c0 = 10 v_max bounds the change by |u| to about 10 %
    assert dt[0] == pytest.approx(cfl * scene.h / scene.c0, rel=1e-5)
    assert dt[-1] < 0.97 * dt[0]
    u = np.linalg.norm(res.particles["v"][res.particles["kind"] == 0], axis=1).max()
    acoustic = cfl * scene.h / (scene.c0 + u)
    force = 0.25 * np.sqrt(scene.h / 9.81)
    assert acoustic < force
    # the step recorded at the end is the one computed from the final state (float32 speeds)
    assert dt[-1] == pytest.approx(acoustic, rel=1e-5)


def test_run_reports_its_passes_and_stats():
    scene = ws.scenes.hydrostatic_tank(dx=0.05, depth=0.2, length=0.4)
    res = ws.run(scene, t_end=0.01, output_dt=0.005)
    st = res.stats
    assert st["particles"] == scene.n_particles and st["steps"] > 0 and st["device"] == "cpu"
    assert "continuity_and_momentum" in st["passes"] and "wall_pressure" in st["passes"]
    assert res.times.tolist() == pytest.approx([0.0, 0.005, 0.01])
    assert res.particles["x"].shape == (scene.n_particles, 2)


def test_cli_help_and_run(tmp_path):
    help_text = subprocess.run([sys.executable, "-m", "warpsph", "--help"], capture_output=True, text=True).stdout
    for cmd in ("hydrostatic", "dambreak"):
        assert cmd in help_text
    csv = tmp_path / "h.csv"
    out = subprocess.run([sys.executable, "-m", "warpsph", "hydrostatic", "--dx", "0.05", "--t-end", "0.02",
                          "--csv", str(csv), "--quiet"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout[out.stdout.index("{"):])
    assert summary["steps"] > 0
    from warpsph.io.csv import read_series

    series = read_series(csv)
    assert series["t"][-1] == pytest.approx(0.02)
    bad = subprocess.run([sys.executable, "-m", "warpsph", "hydrostatic", "--dx", "-1"], capture_output=True, text=True)
    assert bad.returncode == 2 and "dx=" in bad.stderr


def test_sweep_writes_one_usd_stage_per_run(tmp_path, capsys):
    # `slosh-sweep --usd PATTERN`: a stage per roll frequency, each holding its own run (omega, t_end)
    pxr = pytest.importorskip("pxr")
    from warpsph.cli import main

    pattern = str(tmp_path / "usd" / "slosh_{omega:g}.usda")
    argv = ["slosh-sweep", "--omega", "20,25", "--dx", "0.01", "--periods", "1", "--skip-periods", "0",
            "--usd", pattern, "--usd-fluid-every", "2", "--quiet"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    paths = [str(tmp_path / "usd" / f"slosh_{w}.usda") for w in (20, 25)]
    assert out["usd"] == paths
    for omega, path in zip((20.0, 25.0), paths):
        stage = pxr.Usd.Stage.Open(path)
        data = stage.GetRootLayer().customLayerData
        assert data["scene_params"]["omega"] == omega
        assert data["usd"]["fluid_every"] == 2
        # one roll period: the stage's last frame is the run's end time
        t_end = 2 * np.pi / omega
        assert data["run"]["t_end"] == pytest.approx(t_end)
        assert stage.GetEndTimeCode() / stage.GetTimeCodesPerSecond() == pytest.approx(t_end, rel=1e-6)


def test_sweep_usd_paths_are_checked_before_the_first_run(tmp_path):
    # one file for two runs would keep only the last: refused, naming the field to put in the path
    with pytest.raises(ValueError, match=r"one file for 2 runs.*\{omega\}"):
        ws.sweeps.sloshing([20.0, 25.0], 0.01, periods=1, skip_periods=0, usd=str(tmp_path / "s.usdc"))
    with pytest.raises(ValueError, match=r"cannot fill in.*\{case\}, \{H\}"):
        ws.sweeps.ballast([1], [0.4], dx=0.04, t_end=0.05, usd=str(tmp_path / "ship_{omega}.usdc"))
    # a folder: a stage per run named as the run's series (nothing runs: the batch refusal comes first)
    from warpsph.io.paths import per_run_paths

    folder = tmp_path / "stages"
    assert per_run_paths(str(folder) + "/", [("case1_H0.4", {}), ("case2_H0.4", {})]) == [
        str(folder / "case1_H0.4.usdc"), str(folder / "case2_H0.4.usdc")]
    assert folder.is_dir()
    with pytest.raises(ValueError, match="batch"):
        ws.sweeps.sloshing([20.0, 25.0], 0.01, periods=1, skip_periods=0, usd=str(folder), batch=True)
