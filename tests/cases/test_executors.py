"""Sweeps on several workers (warpsph.parallel): a two-worker Dask cluster on the CPU gives the
sequential sweep's table exactly; a worker killed mid-sweep loses no other result; failures are
reported, never dropped; an interrupted sweep keeps what finished."""

import csv
import os

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

import warpsph as ws  # noqa: E402
from warpsph import parallel as executors  # noqa: E402
from warpsph.cases.sloshing.study import _run_job  # noqa: E402

pytestmark = pytest.mark.slow  # every test here runs a case or a sweep

# a coarse tank (192 fluid particles) and short runs (about 2 s each on one CPU core): fast rolls,
# whose 1.5 periods take 3,100 to 3,700 steps (7 to 10 rad/s took 4,500 to 5,900); these tests
# compare tables and results, not physics
OMEGAS = [14.0, 17.0, 20.0]
SWEEP = dict(dx=0.01, device="cpu", periods=1.5, skip_periods=0.5, samples_per_period=16)
# columns that depend on the host's speed, not on the physics
TIMING = {"wall_seconds", "total_seconds", "device", "error"}


def _rows(runs):
    return sorted((r.row for r in runs), key=lambda r: r["omega"])


def _assert_same_rows(rows, reference):
    assert [r["omega"] for r in rows] == [r["omega"] for r in reference]
    for got, ref in zip(rows, reference):
        assert got["error"] == ref["error"]
        for k, v in ref.items():
            if k in TIMING:
                continue
            # the same code on the same device, one thread each: bit-identical runs
            np.testing.assert_array_equal(got[k], v, err_msg=f"{k} at omega = {ref['omega']}")


@pytest.fixture(scope="module")
def sequential():
    return ws.sweeps.sloshing(OMEGAS, SWEEP["dx"], "cpu", **{k: v for k, v in SWEEP.items() if k not in ("dx", "device")})


@pytest.fixture(scope="module")
def cluster():
    # allowed_failures=1: a task survives one death of its worker (rescheduled), not two
    ex = executors.LocalCluster(devices=["cpu", "cpu"], allowed_failures=1)
    yield ex
    ex.close()


def _task(omega, **extra):
    return dict(omega=float(omega), dx=SWEEP["dx"], device="cpu", periods=SWEEP["periods"],
                skip_periods=SWEEP["skip_periods"], samples_per_period=SWEEP["samples_per_period"],
                scene_kwargs={}, series_csv=None, **extra)


def exit_once_then_run(task):
    """Kills its own worker process the first time it sees ``kill_omega`` (marker file), like a
    node lost mid-run; otherwise the sweep's own task function."""
    task = dict(task)
    marker, kill_omega = task.pop("kill_marker"), task.pop("kill_omega")
    if task["omega"] == kill_omega and not os.path.exists(marker):
        with open(marker, "w") as f:
            f.write(str(os.getpid()))
        os._exit(1)
    return _run_job(task)


def fail_on(task):
    if task["x"] == 2:
        raise RuntimeError("this input always fails")
    return task["x"] ** 2


def sleep_then_square(task):
    import time

    time.sleep(task["sleep"])
    return task["x"] ** 2


def always_exit(task):
    if task["x"] == 1:
        os._exit(1)
    return task["x"] ** 2


def test_two_workers_give_the_sequential_table(sequential, cluster, tmp_path):
    path = tmp_path / "sweep.csv"
    sw = ws.sweeps.sloshing(OMEGAS, SWEEP["dx"], "cpu", csv=str(path), executor=cluster,
                            **{k: v for k, v in SWEEP.items() if k not in ("dx", "device")})
    assert not sw.failures and not sw.skipped
    _assert_same_rows(_rows(sw.runs), _rows(sequential.runs))
    with open(path) as f:
        assert sorted(float(r["omega"]) for r in csv.DictReader(f)) == OMEGAS
    assert cluster.devices == ["cpu", "cpu"]
    assert {r.row["device"] for r in sw.runs} == {"cpu"}
    for name in ("phase_lag_1", "amplitude_1", "second_omega"):
        np.testing.assert_array_equal(sw.table()[name], sequential.table()[name])


def test_stop_lets_the_runs_under_way_finish(cluster):
    # x = 1 is under way (3 s) when x = 0 ends and stop() turns true; x >= 2 wait for a worker
    cluster.client.wait_for_workers(2, timeout=60)
    tasks = [{"x": 0, "sleep": 0.2}, {"x": 1, "sleep": 3.0}] + [{"x": x, "sleep": 1.0} for x in range(2, 6)]
    got = {}
    report = cluster.map(sleep_then_square, tasks, on_result=lambda t, r: got.update({t["x"]: r}),
                         stop=lambda: len(got) >= 1)
    assert got[0] == 0 and got[1] == 1  # the run under way was not thrown away
    assert not report.failures and report.completed == len(got)
    # the scheduler is handed one run per worker: x >= 2 were still waiting, so they never start
    assert report.completed == 2 and [t["x"] for t in report.not_run] == [2, 3, 4, 5]


def test_killed_worker_loses_no_other_result(sequential, cluster, tmp_path):
    marker = str(tmp_path / "killed")
    tasks = [_task(w, kill_marker=marker, kill_omega=OMEGAS[1]) for w in OMEGAS]
    got = {}
    report = cluster.map(exit_once_then_run, tasks, on_result=lambda t, r: got.setdefault(t["omega"], r), retries=1)
    assert os.path.exists(marker), "the chosen task did not kill its worker"
    assert report.completed == len(OMEGAS) and not report.failures and not report.not_run
    _assert_same_rows(_rows(got.values()), _rows(sequential.runs))


def test_failures_are_reported_not_dropped(cluster):
    got = {}
    report = cluster.map(fail_on, [{"x": x} for x in range(4)], on_result=lambda t, r: got.update({t["x"]: r}),
                         retries=1)
    assert got == {0: 0, 1: 1, 3: 9}
    assert [f.task for f in report.failures] == [{"x": 2}]
    assert report.failures[0].attempts == 2 and "this input always fails" in report.failures[0].error

    seq = executors.Sequential()
    got.clear()
    report = seq.map(fail_on, [{"x": x} for x in range(4)], on_result=lambda t, r: got.update({t["x"]: r}), retries=2)
    assert got == {0: 0, 1: 1, 3: 9}
    assert report.failures[0].attempts == 3


def test_task_that_keeps_killing_its_worker_is_reported(cluster):
    got = {}
    report = cluster.map(always_exit, [{"x": x} for x in range(3)], on_result=lambda t, r: got.update({t["x"]: r}),
                         retries=0)
    assert got == {0: 0, 2: 4}
    assert [f.task for f in report.failures] == [{"x": 1}]
    assert "KilledWorker" in report.failures[0].error


def test_interrupted_sweep_keeps_finished_runs(sequential, tmp_path):
    path = tmp_path / "sweep.csv"

    def echo(row):
        raise KeyboardInterrupt  # Ctrl-C as the first run's row arrives

    with pytest.warns(RuntimeWarning, match="interrupted"):
        sw = ws.sweeps.sloshing(OMEGAS[:2], SWEEP["dx"], "cpu", csv=str(path), executor="sequential", echo=echo,
                                **{k: v for k, v in SWEEP.items() if k not in ("dx", "device")})
    assert len(sw.runs) == 1 and sw.skipped == [OMEGAS[1]]
    _assert_same_rows(_rows(sw.runs), _rows(sequential.runs)[:1])
    with open(path) as f:
        assert [float(r["omega"]) for r in csv.DictReader(f)] == [OMEGAS[0]]


def test_make_executor_choices():
    assert isinstance(executors.make_executor(None), executors.Sequential)
    assert isinstance(executors.make_executor("sequential"), executors.Sequential)
    assert isinstance(executors.make_executor(1), executors.Sequential)
    ex = executors.Sequential()
    assert executors.make_executor(ex) is ex
    assert executors.default_devices(3, "cpu") == ["cpu"] * 3
    for bad in (0, -2, True, 2.5):
        with pytest.raises(ValueError, match="executor="):
            executors.make_executor(bad)
    with pytest.raises(ValueError, match="devices="):
        executors.LocalCluster(devices=["gpu0"])
    with pytest.raises(ValueError, match="retries="):
        executors.Sequential(retries=-1)
