"""The error-against-run-time tool (benchmarks/convergence.py) at a tiny size, and the Lobovsky
first-peak comparison it reports (warpsph.analysis.dam_break.lobovsky_first_peak) on synthetic
signals whose peak is known exactly."""

import csv
import importlib.util
import json
import math
import os

import numpy as np
import pytest

import warpsph as ws
from warpsph import references
from warpsph.analysis.dam_break import lobovsky_first_peak

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def convergence_tool():
    spec = importlib.util.spec_from_file_location("convergence", os.path.join(ROOT, "benchmarks", "convergence.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def read_rows(folder):
    with open(os.path.join(folder, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def test_every_row_has_its_errors_and_its_run_time(tmp_path):
    conv = convergence_tool()
    hydro, dam = tmp_path / "hydro", tmp_path / "dam"
    conv.main(["--case", "hydrostatic", "--resolutions", "4,6", "--t-end", "0.2", "--out", str(hydro)])
    conv.main(["--case", "dambreak", "--resolutions", "4", "--out", str(dam)])
    for folder, case, n_rows in ((hydro, "hydrostatic", 2), (dam, "dambreak", 2)):
        rows = read_rows(folder)
        assert len(rows) == n_rows
        for r in rows:
            # the point of the tool: each resolution's error against its reference beside its run time
            for row_case, column, _ in conv.METRICS[case]:
                if r["case"] == row_case:
                    assert math.isfinite(float(r[column])), column
            assert float(r["wall_s"]) > 0 and int(r["steps"]) > 0 and r["device"] == "cpu"
            assert int(r["particles"]) > int(r["fluid"]) > 0
        for name in ("results.md", "error_vs_time.png"):
            assert (folder / name).stat().st_size > 0
        meta = json.loads((folder / "meta.json").read_text())
        assert meta["device"] == ["cpu"] and meta["date"] and "command" in meta
    hydro_rows = read_rows(hydro)
    # the hydrostatic error is |mean bottom pressure / (rho g H) - 1|: under 2 % at 4 particles per depth
    # (measured 0.2 %, CPU); the finer tank is another dx
    assert [float(r["dx"]) for r in hydro_rows] == pytest.approx([0.05, 0.2 / 6])
    assert all(float(r["bottom_pressure_error"]) < 0.02 for r in hydro_rows)
    by_case = {r["case"]: r for r in read_rows(dam)}
    # 4 particles across the column: the front within 10 % RMS of Martin & Moyce (measured 4.1 %, CPU)
    # and the first peak at sensor 2 within 30 % of Lobovsky's median (measured 0.1 %: luck at this size)
    assert float(by_case["martin_moyce"]["front_rms_martin_moyce"]) < 0.10
    assert abs(float(by_case["lobovsky"]["p2_peak_error"])) < 0.30
    assert float(by_case["lobovsky"]["p2_median"]) == pytest.approx(_median_peak())


def _median_peak(window=(2.0, 3.5)):
    """Lobovsky's largest median pressure at sensor 2 in the first-impact window, from the data."""
    ref = references.lobovsky_sensor2()
    inside = (ref["t_nd"] >= window[0]) & (ref["t_nd"] <= window[1])
    return float(ref["median"][inside].max())


def test_first_peak_of_a_known_signal():
    # a peak of 1.5 at t = 2.7 inside the window, larger spikes before and after it, which it must ignore
    t = np.arange(4001) / 1000.0
    p = 0.2 + 1.3 * np.exp(-(((t - 2.7) / 0.02) ** 2))
    p[(t > 0.99) & (t < 1.01)] = 5.0
    p[(t > 3.79) & (t < 3.81)] = 4.0
    pk = lobovsky_first_peak(t, p)
    assert pk.t_sim == 2.7 and pk.p_sim == 1.5
    med = _median_peak()
    assert pk.p_median == med and pk.rel_error == (1.5 - med) / med
    ref = references.lobovsky_sensor2()
    inside = (ref["t_nd"] >= 2.0) & (ref["t_nd"] <= 3.5)
    assert pk.p_low == ref["p2_5"][inside].max() and pk.p_high == ref["p97_5"][inside].max()
    assert pk.inside_band == (pk.p_low <= 1.5 <= pk.p_high)
    # smoothing over 0.05 averages a ringing plateau to its mean: a plateau of 1.8 at t in [3.0, 3.2]
    # with +-0.6 oscillations of period 0.01 (10 samples; 0.05 holds 5 periods)
    q = np.full_like(t, 0.2)
    plateau = (t >= 3.0) & (t <= 3.2)
    q[plateau] = 1.8 + 0.6 * np.sin(2 * np.pi * (t[plateau] - 3.0) / 0.01)
    raw = lobovsky_first_peak(t, q)
    assert raw.p_sim == pytest.approx(1.8 + 0.6 * np.sin(0.4 * np.pi), rel=1e-9)  # the crest falls between samples
    smooth = lobovsky_first_peak(t, q, smooth=0.05)
    assert smooth.p_sim == pytest.approx(1.8, abs=1e-9) and 3.0 <= smooth.t_sim <= 3.2
    assert smooth.inside_band == (smooth.p_low <= smooth.p_sim <= smooth.p_high)
    with pytest.raises(ValueError, match="impact window"):
        lobovsky_first_peak(t[t < 1.5], q[t < 1.5])
