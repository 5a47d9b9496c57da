import math
import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

# Seconds that the longest test files take on one CPU core (pytest -n 0 --durations=0, 2026-12-19, on a
# shared 2-core machine: relative numbers). With --dist loadfile a file runs on one worker, and a worker
# takes its next file when it is nearly out of tests: the longest files go first, so that none of them
# starts while the other worker is nearly done. pytest-xdist's own order (the files with the most tests
# first) put the one-test files, among them the longest, last. A file not listed here (a short one, or
# a new one whose time is not known) goes before all of these.
FILE_SECONDS = {
    "tests/cases/test_sloshing.py": 40,
    "tests/sim/test_rigid.py": 34,
    "tests/sim/test_wall_pressure_floor.py": 32,
    "tests/cases/test_executors.py": 26,
    "tests/cases/test_boxes_in_waves.py": 21,
    "tests/cases/test_waves_reflection.py": 21,
    "tests/cases/test_tuned_tank.py": 20,
    "tests/sim/test_batch.py": 18,
    "tests/cases/test_ballast_heel.py": 16,
    "tests/sim/test_api.py": 14,
    "tests/cases/test_waves_flume.py": 12,
    "tests/cases/test_cli.py": 11,
    "tests/sim/test_batch_bodies.py": 9,
    "tests/sim/test_compartments.py": 8,
    "tests/cases/test_body_in_waves.py": 7,
    "tests/cases/test_spheric10.py": 7,
    "tests/sim/test_hydrostatic.py": 7,
    "tests/cases/test_ballast.py": 6,
    "tests/cases/test_waves_decay.py": 6,
    "tests/sim/test_rigid_contact.py": 5,
    "tests/cases/test_dam_break.py": 3,
    "tests/cases/test_convergence_tool.py": 3,
    "tests/sim/test_drying_wall.py": 3,
}


def pytest_configure(config):
    # keep the order of pytest_collection_modifyitems (recent pytest-xdist sorts the files by their number
    # of tests, and so starts the one-test files last)
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(session, config, items):
    first = {}
    for i, item in enumerate(items):
        first.setdefault(item.nodeid.split("::")[0], i)

    def key(item):
        path = item.nodeid.split("::")[0]
        return -FILE_SECONDS.get(path, math.inf), first[path]

    items.sort(key=key)  # stable: a file's tests stay together, in their own order


@pytest.fixture(scope="session", autouse=True)
def _warp_quiet():
    from warpsph.sim.device import init_warp

    init_warp()
