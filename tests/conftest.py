import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session", autouse=True)
def _warp_quiet():
    import warp as wp

    wp.config.quiet = True
    wp.init()
