"""benchmarks/campaign.py: the long jobs run with checkpoints, one folder per job under the ignored
.campaign_checkpoints/, so that a job cut short by the end of a session resumes; the tools they
run take the flag."""

import importlib.util
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _load(name):
    spec = importlib.util.spec_from_file_location(f"_benchmark_{name}", ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # (dataclasses look their module up there)
    spec.loader.exec_module(module)
    return module


campaign = _load("campaign")


def test_long_jobs_get_a_checkpoint_folder_of_their_own():
    plan = campaign.with_checkpoints(campaign.issue25("docs/results/convergence_cpu"))
    long = [j for j in plan if j.estimate_min >= campaign.CHECKPOINT_FROM_MIN]
    assert {"hadzic_dx0.008", "spheric9_water_dx0.005_side_walls", "ship_deep_case2_H0.5_dx0.014"} <= {j.name for j in long}
    for j in plan:
        folder = campaign.checkpoint_folder(j)
        if j in long and any(t in j.args for t in campaign.CHECKPOINTED):
            assert folder == f".campaign_checkpoints/{j.name}", j.name
        else:
            assert folder is None, j.name
    # adding them twice changes nothing
    assert campaign.with_checkpoints(plan) == plan
    assert ".campaign_checkpoints/" in (ROOT / ".gitignore").read_text().splitlines()


@pytest.mark.parametrize("tool", ["spheric9", "boxes_in_waves"])
def test_the_tools_take_the_checkpoint_flags(tool, capsys):
    with pytest.raises(SystemExit):
        _load(tool).main(["--help"])
    out = capsys.readouterr().out
    assert "--checkpoint DIR" in out and "--checkpoint-dt S" in out
