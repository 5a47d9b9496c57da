"""The docs' generated tables (benchmarks/doc_tables.py, issue 24 item 3): every marked table of the docs
is what the tool makes from the committed raw files, and none cites a result marked superseded.

Reads files only (JSON, CSV, NumPy archives); no simulation.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("doc_tables", ROOT / "benchmarks" / "doc_tables.py")
doc_tables = importlib.util.module_from_spec(_spec)
sys.modules["doc_tables"] = doc_tables   # its dataclass looks its module up there
_spec.loader.exec_module(doc_tables)


def test_every_generated_table_matches_its_files():
    found, _ = doc_tables.problems()
    assert found == [], "run `python3 benchmarks/doc_tables.py` and commit the docs:\n" + "\n".join(found)


def test_no_generated_table_cites_a_superseded_result():
    marks = doc_tables.superseded()
    assert marks, "docs/results/superseded.json lists nothing"
    cited = []
    for doc in doc_tables.DOCS:
        for name, _ in doc_tables.doc_tables((ROOT / doc).read_text()):
            for source in doc_tables.TABLES[name].sources:
                why = doc_tables.superseded_reason(source, marks)
                if why:
                    cited.append(f"{doc}: {name}: {source}: {why}")
    assert cited == []


def test_each_doc_has_its_tables():
    """The docs hold the tables the registry was written for (a deleted marker is not a pass)."""
    used = {name for doc in doc_tables.DOCS for name, _ in doc_tables.doc_tables((ROOT / doc).read_text())}
    assert set(doc_tables.TABLES) - used == set()


def test_every_superseded_entry_names_a_committed_result():
    entries = json.loads((ROOT / doc_tables.SUPERSEDED).read_text())["superseded"]
    for e in entries:
        assert e["why"] and e["superseded_by"] and e["made"], e
        path = ROOT / e["path"]
        assert path.exists() or any(path.parent.glob(path.name + "*")), e["path"]


def test_a_changed_number_is_found_and_rewritten():
    doc = "docs/validation/sloshing.md"
    text = (ROOT / doc).read_text()
    name, body = next((nm, b) for nm, b in doc_tables.doc_tables(text) if nm == "sloshing_resonance_by_dx")
    assert "| 3.96 |" in body
    changed = text.replace(body, body.replace("| 3.96 |", "| 3.95 |"))
    found, fixed = doc_tables.check_text(doc, changed)
    assert found == [f"{doc}: table 'sloshing_resonance_by_dx' differs from what its files give"]
    assert fixed == text


def test_a_table_citing_a_superseded_file_is_refused():
    source = doc_tables.TABLES["sloshing_sweep_gpu_dx0.002"].sources[0]
    text = "<!-- table:sloshing_sweep_gpu_dx0.002 -->\nold\n<!-- /table -->\n"
    folder = source.rsplit("/", 2)[0] + "/"
    found, kept = doc_tables.check_text("x.md", text, marks={folder: "a test's reason"})
    assert found == [f"x.md: table 'sloshing_sweep_gpu_dx0.002' cites {source}, superseded: a test's reason"]
    assert kept == text


def test_the_phase_crossing_is_interpolated_linearly():
    import math
    rows = [{"omega": w, "phase_lag_1": math.radians(a)} for w, a in ((3.5, 70.0), (3.75, 80.0), (4.0, 100.0))]
    assert doc_tables.crossing_90(rows) == pytest.approx(3.875, abs=1e-12)
    assert doc_tables.crossing_90(rows[:2]) is None


def test_every_hand_written_table_says_why_it_is_not_generated():
    """A table outside the markers carries a ``<!-- hand: why -->`` line (not results, no raw file,
    superseded, not generated yet): nothing in the docs looks generated that is not."""
    assert doc_tables.hand_tables() == []


def test_every_result_file_carries_provenance_or_is_superseded():
    """Issue 24: a raw file that does not say how it was made cannot be checked."""
    marks = doc_tables.superseded()
    bare = []
    for path in sorted((doc_tables.ROOT / doc_tables.RESULTS).rglob("*")):
        if not path.is_file() or path.suffix in (".md", ".png", ".log", ".lock", ".txt", ".jsonl"):
            continue   # docs, figures, logs (the campaign's status log, .jsonl, among them)
        rel = str(path.relative_to(doc_tables.ROOT))
        if rel in (doc_tables.SUPERSEDED,) or path.name == "provenance.json":
            continue
        if doc_tables.superseded_reason(rel, marks) is None and doc_tables._provenance_block(rel) is None:
            bare.append(rel)
    assert not bare, f"result files with no provenance (write it with warpsph.runtime.provenance, or add a " \
                     f"provenance.json to the folder, or mark them superseded): {bare}"


def test_the_convergence_summary_reads_every_default_run_and_no_variant():
    """Issue 25: each case at every resolution its defaults ran; the campaign's new files join by its globs."""
    sources = set(doc_tables.TABLES["convergence_summary"].sources)
    campaign = doc_tables.S10_CAMPAIGN + doc_tables.S9_CAMPAIGN + doc_tables.BOX_CAMPAIGN
    for source in campaign:
        default = doc_tables._is_default(doc_tables.read_json(source))
        assert (source in sources) == default, source
    assert set(doc_tables.SLOSH_CAMPAIGN + doc_tables.SHIP_CAMPAIGN) <= sources


def test_a_case_with_fewer_than_three_resolutions_says_so():
    two = doc_tables._case_rows("case", [["0.02", "a", "0", "1", "cpu", "2026-12-25"],
                                         ["0.01", "b", "0", "2", "cpu", "2026-12-25"]])
    assert [r[0] for r in two] == ["case", ""]
    assert [r[-1] for r in two] == ["", "2 of 3 resolutions run"]
    same_dx = doc_tables._case_rows("case", [["0.002", "gpu", "0", "1", "H100", "-"],
                                             ["0.002", "cpu", "0", "2", "cpu", "-"]])
    assert same_dx[-1][-1] == "1 of 3 resolutions run"   # two devices at one dx: one resolution
    assert doc_tables._case_rows("case", [])[0][-1] == "0 of 3 resolutions run"
    assert doc_tables._case_rows("case", [[f"{dx}", "", "", "", "", ""] for dx in (3, 2, 1)])[-1][-1] == "3 resolutions"
    # in the generated table each case's last row says how many it has
    lines = [line for line in doc_tables.generate("convergence_summary").splitlines() if line.startswith("| ")][1:]
    cells = [[c.strip() for c in line.strip("|").split("|")] for line in lines]
    for k, row in enumerate(cells):
        last_of_case = k + 1 == len(cells) or cells[k + 1][0] != ""
        assert bool(row[-1]) == last_of_case, row


def test_a_batch_counts_its_wall_time_once():
    rows = [{"device": "cuda:0 (NVIDIA H100) (batch of 2)", "wall_seconds": "10.0"},
            {"device": "cuda:0 (NVIDIA H100) (batch of 2)", "wall_seconds": "10.0"},
            {"device": "cuda:0 (NVIDIA H100) (batch of 1)", "wall_seconds": "4.0"}]
    assert doc_tables._seconds_once_per_batch(rows) == (14.0, 2)
    solo = [{"device": "cpu", "wall_seconds": "3.0"}, {"device": "cpu", "wall_seconds": "3.0"}]
    assert doc_tables._seconds_once_per_batch(solo) == (6.0, 2)


def test_best_and_worst_shows_each_case_at_its_finest_default_run():
    sources = doc_tables.TABLES["best_and_worst"].sources
    s10 = min(doc_tables.S10_DEFAULTS, key=lambda s: doc_tables.read_json(s)["dx"])
    water = [s for s in doc_tables.S9_DEFAULTS if doc_tables.read_json(s)["run"]["liquid"] == "water"]
    assert sources[0] == s10
    assert sources[2] == min(water, key=lambda s: doc_tables.read_json(s)["run"]["dx"])
    for experiment, source in (("ren", sources[3]), ("hadzic", sources[4])):
        dxs = [doc_tables._dx_of(doc_tables.read_json(s)) for s in doc_tables.BOX_DEFAULTS
               if doc_tables.read_json(s)["experiment"] == experiment]
        assert doc_tables._dx_of(doc_tables.read_json(source)) == min(dxs)
