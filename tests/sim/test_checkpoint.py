"""Checkpoint and restart: a resumed run is bitwise identical to the uninterrupted one (CPU); the
run options (warpsph.config.RunOptions) decide what a checkpoint saves and a resume may change."""

import inspect
import json

import numpy as np
import pytest

import warpsph as ws
from warpsph.config import RunOptions, fixed_run_options
from warpsph.io.csv import read_series
from warpsph.cases.floating.scene import boxes_in_tank

T_END = 0.06
OUT = 0.01


def assert_same_run(a, b):
    assert a.stats["steps"] == b.stats["steps"]
    assert list(a.series) == list(b.series)
    for k in a.series:
        assert np.array_equal(a.series[k], b.series[k], equal_nan=True), k
    for k in ("x", "v", "rho", "p"):
        assert np.array_equal(a.particles[k], b.particles[k]), k


@pytest.fixture(scope="module")
def dam():
    scene = ws.scenes.dam_break(resolution=8)
    return scene, ws.run(scene, t_end=T_END, output_dt=OUT)


def test_interrupted_run_resumed_is_identical(dam, tmp_path):
    scene, full = dam
    ck = tmp_path / "ck"
    half = ws.run(scene, t_end=T_END / 2, output_dt=OUT, checkpoint=str(ck), checkpoint_dt=3 * OUT)
    assert half.times[-1] == pytest.approx(T_END / 2)
    csv = tmp_path / "resumed.csv"
    res = ws.resume(str(ck), t_end=T_END, csv=str(csv))
    assert res.stats["resumed_from"] == pytest.approx(T_END / 2)
    assert_same_run(full, res)
    # the resumed run's CSV holds the whole series from t = 0
    series = read_series(csv)
    np.testing.assert_array_equal(series["t"], full.times)


def test_resume_from_an_earlier_checkpoint(dam, tmp_path):
    scene, full = dam
    ck = tmp_path / "ck"
    again = ws.run(scene, t_end=T_END, output_dt=OUT, checkpoint=str(ck), checkpoint_dt=2 * OUT)
    # checkpointing itself changes nothing
    assert_same_run(full, again)
    # the two latest of the checkpoints at 0.02, 0.04, 0.06 s are kept
    assert sorted(p.name for p in ck.glob("checkpoint_*.npz")) == ["checkpoint_000004.npz", "checkpoint_000006.npz"]
    res = ws.resume(str(ck), at=0.05)
    assert res.stats["resumed_from"] == pytest.approx(0.04)
    assert_same_run(full, res)


def test_rigid_body_resumed_is_identical(tmp_path):
    box = dict(name="box", x=0.5, draft=0.06, width=0.24, height=0.2, mass=19.2, primary=True, roll=0.2)
    scene = boxes_in_tank(0.04, boxes=[box], tank_length=1.0, depth=0.3, c0=15.0)
    full = ws.run(scene, t_end=0.08, output_dt=0.02)
    ck = tmp_path / "ck"
    ws.run(scene, t_end=0.04, output_dt=0.02, checkpoint=str(ck), checkpoint_dt=0.04)
    res = ws.resume(str(ck), t_end=0.08)
    assert_same_run(full, res)
    # the body moved, so the test compares a body in motion
    assert res.series["box.roll"][-1] != res.series["box.roll"][0]


def test_checkpoint_arguments_are_checked(dam, tmp_path):
    scene, _ = dam
    with pytest.raises(ValueError, match="checkpoint_dt"):
        ws.run(scene, t_end=T_END, output_dt=OUT, checkpoint=str(tmp_path / "a"))
    with pytest.raises(ValueError, match="whole multiple of output_dt"):
        ws.run(scene, t_end=T_END, output_dt=OUT, checkpoint=str(tmp_path / "a"), checkpoint_dt=0.025)
    with pytest.raises(ValueError, match="no checkpoint"):
        ws.resume(str(tmp_path / "empty"))
    ck = tmp_path / "ck"
    ws.run(scene, t_end=2 * OUT, output_dt=OUT, checkpoint=str(ck), checkpoint_dt=OUT)
    with pytest.raises(ValueError, match="cannot change.*cfl"):
        ws.resume(str(ck), t_end=T_END, cfl=0.1)
    with pytest.raises(ValueError, match="t_end"):
        ws.resume(str(ck), t_end=OUT)


def test_resume_with_cell_reordering(tmp_path):
    # the solver sorts the fluid by grid cell every 8 steps: masses, ids and the schedule are restored
    scene = ws.scenes.dam_break(resolution=8)
    full = ws.run(scene, t_end=T_END, output_dt=OUT, reorder_every=8)
    ck = tmp_path / "ck"
    ws.run(scene, t_end=T_END / 2, output_dt=OUT, reorder_every=8, checkpoint=str(ck), checkpoint_dt=3 * OUT)
    assert_same_run(full, ws.resume(str(ck), t_end=T_END))


def test_rolling_tank_resumed_is_identical(tmp_path):
    scene = ws.scenes.sloshing_tank(2.6, dx=0.01, fill=0.03)
    full = ws.run(scene, t_end=0.08, output_dt=0.02)
    ck = tmp_path / "ck"
    ws.run(scene, t_end=0.04, output_dt=0.02, checkpoint=str(ck), checkpoint_dt=0.04)
    res = ws.resume(str(ck), t_end=0.08)
    assert_same_run(full, res)
    assert res.series["roll"][-1] != 0.0


# ws.run's keywords and defaults before they were declared in RunOptions: the public API keeps them
RUN_DEFAULTS = dict(device="cpu", output_dt=None, progress=False, csv=None, cfl=0.25, dt_max=1.0e-3, block=None,
                    graph=None, reorder_every=None, threads=None, tuning=None, writers=None, usd=None, usd_dt=None,
                    usd_options=None, dt=None, force_dt=False, health="stop", max_density_error=None,
                    max_expansion=None, max_mach=None, dt_floor=None, remove_lost=False, checkpoint=None,
                    checkpoint_dt=None)


def test_run_keywords_are_the_declared_options():
    params = inspect.signature(ws.run).parameters
    assert list(params)[:2] == ["scene", "t_end"]
    keywords = {k: p.default for k, p in params.items() if p.kind is inspect.Parameter.KEYWORD_ONLY}
    assert keywords == RUN_DEFAULTS
    assert {f: getattr(RunOptions(t_end=1.0), f) for f in RUN_DEFAULTS} == RUN_DEFAULTS
    # every option is explained in run()'s docstring
    assert all(f"{k} (default" in ws.run.__doc__ for k in RUN_DEFAULTS)


def test_unknown_and_bad_run_options_are_named():
    scene = ws.scenes.hydrostatic_tank(dx=0.05, depth=0.2, length=0.4)
    with pytest.raises(TypeError, match="'outptu_dt' .*did you mean 'output_dt'"):
        ws.run(scene, t_end=0.01, outptu_dt=0.005)
    for kw, word in ((dict(cfl=1.5), "cfl="), (dict(output_dt="0.1"), "output_dt="), (dict(block=-2), "block="),
                     (dict(reorder_every=2.5), "reorder_every="), (dict(usd_dt=0.0), "usd_dt=")):
        with pytest.raises(ValueError, match=word):
            ws.run(scene, t_end=0.01, **kw)


def test_checkpoint_saves_the_declared_options(tmp_path):
    scene = ws.scenes.dam_break(resolution=8)
    ck = tmp_path / "ck"
    ws.run(scene, t_end=2 * OUT, output_dt=OUT, checkpoint=str(ck), checkpoint_dt=OUT, health="count", cfl=0.2)
    with np.load(ck / "checkpoint_000002.npz") as data:
        saved = json.loads(bytes(data["meta.json"]).decode())["run_args"]
    expected = RunOptions(t_end=2 * OUT, output_dt=OUT, checkpoint=str(ck), checkpoint_dt=OUT, health="count",
                          cfl=0.2).saved()
    assert saved == expected
    # the options that decide the steps, as before they were declared: a resume refuses to change each
    assert set(fixed_run_options()) == {"output_dt", "cfl", "dt_max", "dt", "block", "graph", "max_density_error",
                                        "max_expansion", "max_mach", "dt_floor", "remove_lost", "force_dt",
                                        "reorder_every"}
    assert set(fixed_run_options()) <= set(saved)
    # a resume continues where and how the run ran: its device and tuning knobs are saved too
    assert saved["device"] == "cpu" and saved["tuning"] is None
    changed = dict(output_dt=OUT / 2, cfl=0.1, dt_max=5e-4, dt=1e-5, block=4, graph=True, max_density_error=0.2,
                   max_expansion=0.1, max_mach=0.4, dt_floor=1e-9, remove_lost=True, force_dt=True, reorder_every=8)
    for name, value in changed.items():
        with pytest.raises(ValueError, match=f"cannot change.*{name}"):
            ws.resume(str(ck), t_end=T_END, **{name: value})


def _same_run(a, b) -> bool:
    return all(np.array_equal(a.particles[k], b.particles[k]) for k in ("x", "v", "rho"))


def test_resume_keeps_the_tuning_and_the_device(dam, tmp_path):
    # the hash-grid cell changes the order in which neighbours are summed, so the rounding: a resume
    # that forgot the run's tuning would continue a different run
    scene, _ = dam
    tuning = {"cell_factor": 0.7}
    full = ws.run(scene, t_end=T_END, output_dt=OUT, tuning=tuning)
    ck = tmp_path / "ck"
    ws.run(scene, t_end=T_END / 2, output_dt=OUT, tuning=tuning, checkpoint=str(ck), checkpoint_dt=3 * OUT)
    res = ws.resume(str(ck), t_end=T_END)
    assert_same_run(full, res)
    assert res.stats["device"] == "cpu"
    # the knobs may be changed on resume (they are not fixed): the run goes on, rounded otherwise
    other = ws.resume(str(ck), t_end=T_END, at=T_END / 2, tuning={})  # the resume above saved at 0.06 s too
    assert not _same_run(full, other)
    np.testing.assert_allclose(other.particles["x"], full.particles["x"], atol=1e-3 * scene.dx)


def test_resume_on_a_machine_without_the_run_s_device(dam, tmp_path):
    # a checkpoint written on a GPU this machine lacks resumes on "auto" (here the CPU), with a warning
    scene, full = dam
    ck = tmp_path / "ck"
    ws.run(scene, t_end=T_END / 2, output_dt=OUT, checkpoint=str(ck), checkpoint_dt=3 * OUT)
    path = ck / "checkpoint_000003.npz"
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(bytes(arrays["meta.json"]).decode())
    meta["run_args"]["device"] = "cuda:7"
    arrays["meta.json"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    np.savez(path, **arrays)
    with pytest.warns(UserWarning, match="device='cuda:7', which this machine lacks: it resumes on cpu"):
        res = ws.resume(str(ck), t_end=T_END)
    assert res.stats["device"] == "cpu"
    assert_same_run(full, res)  # the same device as the uninterrupted run after all


def test_two_sided_walls_resumed_are_identical(tmp_path):
    # a bulkhead wet on both sides keeps a second wall state (side B): a checkpoint must carry it,
    # or the first loads after a resume mix the two waters
    from test_two_sided_walls import split_tank
    scene = split_tank(two_sided=True, body=True)
    full = ws.run(scene, t_end=0.04, output_dt=0.01, health="off")
    ck = tmp_path / "ck"
    ws.run(scene, t_end=0.02, output_dt=0.01, health="off", checkpoint=str(ck), checkpoint_dt=0.02)
    res = ws.resume(str(ck), t_end=0.04)
    assert_same_run(full, res)
    assert any(k.startswith("bulkhead") for k in res.series)


def test_a_checkpoint_from_before_the_compensated_drift_resumes(dam, tmp_path):
    # checkpoints written before State.x_lo (2026-12-25) lack it: they resume with the remainder zero, as those
    # runs had it, and the resumed run stays within float32 rounding of the uninterrupted one
    scene, full = dam
    ck = tmp_path / "ck"
    ws.run(scene, t_end=T_END / 2, output_dt=OUT, checkpoint=str(ck), checkpoint_dt=3 * OUT)
    (path,) = ck.glob("checkpoint_*.npz")
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    assert np.any(arrays["state_a.x_lo"] != 0) or np.any(arrays["state_b.x_lo"] != 0)
    old = {k: v for k, v in arrays.items() if not k.endswith(".x_lo")}
    np.savez(path, **old)
    res = ws.resume(str(ck), t_end=T_END)
    assert res.stats["resumed_from"] == pytest.approx(T_END / 2)
    np.testing.assert_allclose(res.particles["x"], full.particles["x"], rtol=0, atol=1e-5)
