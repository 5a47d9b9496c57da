"""ws.run_resumable: a run cut short and called again continues from its checkpoint folder, and its
result is the uninterrupted run's bit for bit (CPU), health counts included; a folder holding
another run's checkpoints is refused, never resumed (warpsph/runtime/resumable.py)."""

import numpy as np
import pytest

import warpsph as ws
from warpsph.runtime.resumable import checkpoint_dt_near, earlier_wall_seconds, first_difference

T_END = 0.06
OUT = 0.01
# a compression bound every output fails: the health counts must carry over the interruption
OPTIONS = dict(output_dt=OUT, health="count", max_density_error=1e-4)


def assert_same_run(a, b):
    assert a.stats["steps"] == b.stats["steps"]
    assert list(a.series) == list(b.series)
    for k in a.series:
        assert np.array_equal(a.series[k], b.series[k], equal_nan=True), k
    for k in ("x", "v", "rho", "p"):
        assert np.array_equal(a.particles[k], b.particles[k]), k
    assert a.stats["health"] == b.stats["health"]
    assert a.stats["resumed_from"] == b.stats["resumed_from"]


@pytest.fixture(scope="module")
def dam():
    scene = ws.scenes.dam_break(resolution=8)
    return scene, ws.run(scene, t_end=T_END, **OPTIONS)


def test_interrupted_then_called_again_is_the_uninterrupted_run(dam, tmp_path):
    scene, full = dam
    assert sum(full.stats["health"]["failures"].values()) > 2  # failures before and after the interruption
    ck = tmp_path / "ck"
    # the first call stops at T_END / 2, as a killed process would after its checkpoint there
    first = ws.run_resumable(scene, T_END / 2, checkpoint=ck, checkpoint_dt=3 * OUT, **OPTIONS)
    assert first.provenance["checkpoint"]["resumed_from"] is None
    assert earlier_wall_seconds(first) == 0.0
    res = ws.run_resumable(scene, T_END, checkpoint=ck, checkpoint_dt=3 * OUT, **OPTIONS)
    assert res.provenance["checkpoint"]["resumed_from"] == pytest.approx(T_END / 2)
    assert earlier_wall_seconds(res) > 0.0
    assert res.stats["wall_seconds"] >= earlier_wall_seconds(res)
    assert_same_run(full, res)
    # called once more after the run ended: its checkpoint at T_END gives the result without a step
    again = ws.run_resumable(scene, T_END, checkpoint=ck, checkpoint_dt=3 * OUT, progress=False, **OPTIONS)
    assert again.provenance["checkpoint"]["resumed_from"] == pytest.approx(T_END)
    assert_same_run(full, again)


def test_a_save_cut_short_is_no_checkpoint(dam, tmp_path):
    scene, full = dam
    ck = tmp_path / "ck"
    ws.run_resumable(scene, 0.04, checkpoint=ck, checkpoint_dt=2 * OUT, **OPTIONS)
    # a process killed while saving leaves its file under the temporary name, half written
    (ck / "checkpoint_000006.npz.tmp.npz").write_bytes(b"PK\x03\x04 cut short")
    res = ws.run_resumable(scene, T_END, checkpoint=ck, checkpoint_dt=2 * OUT, **OPTIONS)
    assert res.provenance["checkpoint"]["resumed_from"] == pytest.approx(0.04)
    assert_same_run(full, res)


def test_a_run_that_ended_between_outputs_is_extended_from_an_output(dam, tmp_path):
    # its last output, clipped to t_end = 0.035 s, is checkpointed, but the longer run never records one there
    scene, full = dam
    ck = tmp_path / "ck"
    ws.run_resumable(scene, 0.035, checkpoint=ck, checkpoint_dt=2 * OUT, **OPTIONS)
    res = ws.run_resumable(scene, T_END, checkpoint=ck, checkpoint_dt=2 * OUT, **OPTIONS)
    assert res.provenance["checkpoint"]["resumed_from"] == pytest.approx(0.02)
    assert_same_run(full, res)


def test_another_run_s_folder_is_refused(dam, tmp_path):
    scene, _ = dam
    ck = tmp_path / "ck"
    ws.run_resumable(scene, 2 * OUT, checkpoint=ck, checkpoint_dt=OUT, **OPTIONS)
    finer = ws.scenes.dam_break(resolution=10)
    with pytest.raises(ValueError, match=r"(?s)checkpoint folder '.*ck' holds the checkpoints of another run "
                                         r"\(another scene: scene\.dx: .*delete it \(rm -r .*ck\)"):
        ws.run_resumable(finer, T_END, checkpoint=ck, checkpoint_dt=OUT, **OPTIONS)
    other_physics = ws.scenes.dam_break(resolution=8, delta=0.0)
    with pytest.raises(ValueError, match=r"another scene: scene\.physics\.delta: 0\.1 in the checkpoint, 0\.0 here"):
        ws.run_resumable(other_physics, T_END, checkpoint=ck, checkpoint_dt=OUT, **OPTIONS)
    with pytest.raises(ValueError, match=r"other run options: cfl = 0\.25 in the checkpoint, 0\.2 here"):
        ws.run_resumable(scene, T_END, checkpoint=ck, checkpoint_dt=OUT, cfl=0.2, **OPTIONS)
    with pytest.raises(ValueError, match="output_dt"):
        ws.run_resumable(scene, T_END, checkpoint=ck, checkpoint_dt=2 * OUT, **{**OPTIONS, "output_dt": 2 * OUT})
    # a longer run of the same scene: nothing at or before a shorter t_end to resume from
    with pytest.raises(ValueError, match="only after t_end"):
        ws.run_resumable(scene, OUT / 2, checkpoint=ck, checkpoint_dt=OUT, **OPTIONS)


def test_first_difference_and_checkpoint_interval():
    a = ws.scenes.dam_break(resolution=8)
    assert first_difference(a, ws.scenes.dam_break(resolution=8)) is None
    assert first_difference(a, ws.scenes.dam_break(resolution=8, alpha=0.02)).startswith("scene.physics.alpha")
    assert first_difference({"x": np.array([1.0, np.nan])}, {"x": np.array([1.0, np.nan])}) is None
    diff = first_difference({"x": np.array([1.0, 2.0])}, {"x": np.array([1.0, 3.0])}, "p")
    assert diff == "p['x']: 1 of 2 values differ"
    assert checkpoint_dt_near(1.0, 0.02) == pytest.approx(1.0)
    assert checkpoint_dt_near(0.5, 0.3) == pytest.approx(0.6)
    assert checkpoint_dt_near(0.01, 0.02) == pytest.approx(0.02)
