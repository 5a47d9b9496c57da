"""The CPU campaign's plans (benchmarks/campaign.py, issue 25): what a driver would run, checked without
running it. A plan whose jobs share a name or a result file would run one job twice or call a job done
that never ran; a priority list naming a job twice or one the plan lacks would reorder the wrong ones."""

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("campaign", ROOT / "benchmarks" / "campaign.py")
campaign = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("campaign", campaign)  # its dataclasses look their module up
_spec.loader.exec_module(campaign)


@pytest.mark.parametrize("plan", sorted(campaign.PLANS))
def test_every_job_has_its_own_name_result_and_an_existing_tool(plan):
    jobs = campaign.PLANS[plan]("docs/results/convergence_cpu")
    names = [j.name for j in jobs]
    results = [j.result for j in jobs]
    assert len(set(names)) == len(names), sorted({n for n in names if names.count(n) > 1})
    assert len(set(results)) == len(results), sorted({r for r in results if results.count(r) > 1})
    for j in jobs:
        tool = j.args[1]
        if tool == "-m":
            assert j.args[2] == "warpsph"
        else:
            assert (ROOT / tool).is_file(), f"{j.name}: {tool} does not exist"
        # the result lies in the job's study folder, where its log and lock go
        assert j.result.startswith(j.study + "/"), (j.name, j.result, j.study)


def test_the_priority_list_moves_named_jobs_first_and_refuses_mistakes():
    jobs = campaign.issue25("root")
    first = campaign.ISSUE25_FIRST
    assert [j.name for j in jobs[:len(first)]] == list(first)
    assert len(jobs) == len({j.name for j in jobs})
    with pytest.raises(ValueError, match="twice"):
        campaign.prioritised(jobs, [first[0], first[0]])
    with pytest.raises(ValueError, match="does not have"):
        campaign.prioritised(jobs, ["no_such_job"])
