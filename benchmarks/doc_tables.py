"""The docs' results tables, generated from the raw result files under docs/results/ (issue 24, item 3).

A doc holds a generated table between two markers::

    <!-- table:sloshing_sweep_gpu_dx0.002 -->
    | ... the table, written by this tool ... |
    Source: `docs/results/...` (device, date).
    <!-- /table -->

Each table is one small function in :data:`TABLES` (its name -> the function and the files it
reads). ``python benchmarks/doc_tables.py`` rewrites every marked table of the docs;
``--check`` rewrites nothing and exits 1 listing the tables that differ from what the files give,
the markers of unknown tables, and the tables whose sources are marked superseded
(``docs/results/superseded.json``, or a ``superseded_by`` key in a JSON result). ``--list`` prints
the registry; ``--hand`` lists the markdown tables of the docs that are not generated.

Reads only the committed raw files: JSON, CSV and NumPy archives. No simulation.
"""

from __future__ import annotations

import argparse
import csv
import gzip
import io
import json
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = "docs/results"
SUPERSEDED = f"{RESULTS}/superseded.json"
DOCS = ("README.md", f"{RESULTS}/SUPERSEDED.md", "docs/validation.md", "docs/stability.md", "docs/performance.md",
        "docs/validation/sloshing.md", "docs/validation/ballast.md", "docs/validation/waves.md",
        "docs/validation/experiments.md")

MARKER = re.compile(r"^<!-- table:(?P<name>[A-Za-z0-9_.\-]+) -->\n(?P<body>.*?)^<!-- /table -->$",
                    re.MULTILINE | re.DOTALL)

NATURAL_OMEGA = 2.653  # rad/s, the paper's tank's linear first mode (docs/validation/sloshing.md)


@dataclass(frozen=True)
class Table:
    name: str
    sources: tuple[str, ...]   # paths relative to the repository root
    render: Callable[..., str]  # called with the sources' paths; returns the table's lines


TABLES: dict[str, Table] = {}


def table(name: str, *sources: str):
    """Register ``render(*paths)`` as the table ``name`` reading ``sources``."""
    def register(render):
        if name in TABLES:
            raise ValueError(f"table {name!r} registered twice")
        TABLES[name] = Table(name, tuple(sources), render)
        return render
    return register


# ---------------------------------------------------------------------------------- reading files

def path_of(source: str) -> Path:
    return ROOT / source


def read_json(source: str) -> dict:
    return json.loads(path_of(source).read_text())


def read_csv(source: str) -> list[dict]:
    path = path_of(source)
    text = gzip.open(path, "rt").read() if source.endswith(".gz") else path.read_text()
    return list(csv.DictReader(io.StringIO(text)))


def superseded() -> dict[str, str]:
    """path (a file, or the start of the paths of several) -> why it is superseded and by what."""
    path = path_of(SUPERSEDED)
    if not path.exists():
        return {}
    entries = json.loads(path.read_text())["superseded"]
    return {e["path"]: f"{e['why']}; superseded by {e['superseded_by']}" for e in entries}


def superseded_reason(source: str, marks: dict[str, str]) -> str | None:
    """Why ``source`` is superseded (the list, or its own ``superseded_by``), or None."""
    for path, reason in marks.items():
        if source == path or (source.startswith(path) and not path_of(path).is_file()):
            return reason
    if source.endswith(".json") and path_of(source).exists():
        data = json.loads(path_of(source).read_text())
        if isinstance(data, dict) and data.get("superseded_by"):
            return str(data["superseded_by"])
    return None


def _provenance_block(source: str) -> dict | None:
    """The provenance of a result: its own block, or the ``provenance.json`` of its folder (or above)."""
    path = path_of(source)
    if path.suffix == ".json":
        data = json.loads(path.read_text())
        if isinstance(data, dict):
            if isinstance(data.get("provenance"), dict):
                return data["provenance"]
            if "device" in data or "date" in data:
                return {"device": data.get("device"), "date": data.get("date")}
    own = path.with_name(path.stem + "_provenance.json")   # a CSV's own provenance beside it
    if own.exists():
        return json.loads(own.read_text())
    for folder in path.parents:
        if folder == path_of(RESULTS) or folder == ROOT:
            break
        for name in ("provenance.json", "meta.json"):   # meta.json: the convergence tool's, before provenance
            beside = folder / name
            if beside.exists():
                data = json.loads(beside.read_text())
                return data.get("provenance", data)
    return None


def _device_words(device: str | None) -> str | None:
    if not device:
        return None
    inner = re.search(r"\((NVIDIA [^,)]+)", device)
    if inner:
        return inner.group(1)
    return device.split(" (batch")[0]


def source_line(sources: tuple[str, ...]) -> str:
    """'Source: `a` (device, date); `b` (...).' from each file's provenance where it has one."""
    parts = []
    for source in sources:
        prov = _provenance_block(source)
        words = []
        if prov:
            device = _device_words(prov.get("device"))
            if device:
                words.append(device)
            if prov.get("date"):
                words.append(str(prov["date"])[:10])
            if prov.get("commit"):
                words.append(f"commit {str(prov['commit'])[:7]}")
            if prov.get("recorded") is False and not prov.get("companion_of"):
                # a folder's provenance.json written afterwards from git history and its README
                words.append("provenance reconstructed, the date the commit's")
        if not words:
            dated = re.search(r"\d{4}-\d{2}-\d{2}", source)
            words = ["no provenance"] + ([f"folder of {dated.group(0)}"] if dated else [])
        parts.append(f"`{source}` ({', '.join(words)})")
    return "Source: " + "; ".join(parts) + "."


# ---------------------------------------------------------------------------------- formatting

def md(header: list[str], rows: list[list]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def f(x, digits: int = 3, *, signed: bool = False) -> str:
    """A number to ``digits`` decimals; '-' when missing."""
    if x is None or x == "":
        return "-"
    x = float(x)
    if math.isnan(x):
        return "-"
    return f"{x:+.{digits}f}" if signed else f"{x:.{digits}f}"


def n(x) -> str:
    """An integer with thousands separators."""
    return "-" if x in (None, "") else f"{round(float(x)):,}"


def pct(x, digits: int = 0, *, signed: bool = True) -> str:
    if x is None or x == "":
        return "-"
    value = round(100 * float(x), digits) + 0.0   # + 0.0: no "-0.0"
    return f"{value:+.{digits}f} %" if signed and value != 0 else f"{value:.{digits}f} %"


def deg(rad) -> float:
    return math.degrees(float(rad))


def checks(text: str) -> str:
    """'crossed_wall:25 speed:1' -> 'crossed_wall 25, speed 1'; '' -> '-'."""
    text = (text or "").strip()
    return ", ".join(item.replace(":", " ") for item in text.split()) if text else "-"


def failures(mapping: dict | None) -> str:
    if not mapping:
        return "0"
    return ", ".join(f"{k} {v}" for k, v in mapping.items())



# ---------------------------------------------------------------------------------- docs/results/SUPERSEDED.md

@table("superseded", SUPERSEDED)
def _superseded(source):
    rows = [[f"`{e['path']}`", e["made"], e["why"], e["superseded_by"]] for e in read_json(source)["superseded"]]
    return md(["result", "made", "why superseded", "superseded by"], rows)


# ---------------------------------------------------------------------------------- validation.md

CONV = f"{RESULTS}/convergence_hydrostatic_cpu/results.csv"
CONV_GPU = f"{RESULTS}/gpu_h200_2026-12-13/convergence_hydrostatic/results.csv"
DAM = f"{RESULTS}/convergence_dambreak_cpu/results.csv"
DAM_GPU = f"{RESULTS}/gpu_h200_2026-12-13/convergence_dambreak/results.csv"
DAM_GPU_50 = f"{RESULTS}/gpu_h200_2026-12-13/convergence_dambreak/results_50_100.csv"
LOB = f"{RESULTS}/convergence_lobovsky_cpu/results.csv"


def _device_col(row: dict) -> str:
    return "cpu" if row["device"] == "cpu" else "H200" if "H200" in row["device"] else _device_words(row["device"])


def _wall(x) -> str:
    x = float(x)
    return f"{x:.1f}" if x < 20 else f"{x:.0f}"


@table("hydrostatic_convergence", CONV, CONV_GPU)
def _hydrostatic(cpu, gpu):
    rows = [[r["resolution"], r["dx"].rstrip("0"), n(r["particles"]), n(r["steps"]), _wall(r["wall_s"]), _device_col(r),
             pct(r["bottom_pressure_error"], 2, signed=False),
             pct(r["bottom_pressure_spread"], 2 if float(r["bottom_pressure_spread"]) < 0.01 else 1, signed=False)]
            for r in read_csv(cpu) + read_csv(gpu)]
    return md(["particles across H", "dx (m)", "particles", "steps", "wall (s)", "device", "bottom pressure error",
               "spread"], rows)


def _dambreak_rows(sources, case):
    seen, out = set(), []
    for source in sources:
        for r in read_csv(source):
            key = (r["case"], r["resolution"], _device_col(r))
            if r["case"] == case and key not in seen:
                seen.add(key)
                out.append(r)
    return out


def _fitted(row: dict, reference: str) -> str:
    """'RMS (delay)' of the front against ``reference`` with the start delay fitted."""
    return (f"{pct(row[f'front_rms_{reference}_delay_fitted'], 1, signed=False)} "
            f"({float(row[f'delay_{reference}']):#.3g})")


@table("dambreak_front_convergence", DAM, DAM_GPU_50, DAM_GPU)
def _dambreak_front(*sources):
    rows = [[r["resolution"], f"{float(r['dx']):.3g}", n(r["particles"]), n(r["steps"]), _wall(r["wall_s"]),
             _device_col(r), pct(r["front_rms_martin_moyce"], 1, signed=False),
             pct(r["front_max_martin_moyce"], 1, signed=False),
             _fitted(r, "martin_moyce"), pct(r["front_rms_koshizuka_oka"], 1, signed=False),
             _fitted(r, "koshizuka_oka")]
            for r in _dambreak_rows(sources, "martin_moyce")]
    return md(["a/dx", "dx (m)", "particles", "steps", "wall (s)", "device", "RMS vs M&M", "max vs M&M",
               "delay fitted, vs M&M", "RMS vs K&O", "delay fitted, vs K&O"], rows)


@table("lobovsky_peak_convergence", LOB, DAM_GPU_50, DAM_GPU)
def _lobovsky(*sources):
    rows = []
    for r in _dambreak_rows(sources, "lobovsky"):
        peak, median = float(r["p2_peak"]), float(r["p2_median"])
        rows.append([r["resolution"], f"{float(r['dx']):.3g}", n(r["particles"]), n(r["steps"]), _wall(r["wall_s"]),
                     _device_col(r), f"{float(r['p2_peak_raw']):#.3g}", f"{peak:#.3g} at {float(r['p2_peak_t']):.2f}",
                     pct(peak / median - 1), "yes" if r["p2_in_band"] == "True" else "no"])
    return md(["H/dx", "dx (m)", "particles", "steps", "wall (s)", "device", "raw peak", "peak averaged over 0.05",
               "vs median", "in band"], rows)



# ---------------------------------------------------------------------------------- sloshing.md

SWEEP_GPU = f"{RESULTS}/gpu_h100_2026-12-22_graph_fix/sloshing_sweep_dx0.002/sweep.csv"
SWEEP_CPU_006 = f"{RESULTS}/sloshing_sweep_cpu_2026-12-22/contact0.01/sweep.csv"
SWEEP_CPU_006_PLAIN = f"{RESULTS}/sloshing_sweep_cpu_2026-12-22/default/sweep.csv"
SWEEP_CPU_004 = f"{RESULTS}/sloshing_sweep_cpu_2026-12-22/dx0.004_contact0.01/sweep.csv"
H200 = f"{RESULTS}/gpu_h200_2026-12-25"
SWEEP_GPU_0015 = f"{H200}/sloshing_dx0.0015/sweep.csv"
"""The tank's defaults at dx 0.0015 around the crossing only (omega 3.5 to 4.5), one H200, 2026-12-25."""
WAVE_SWEEPS_GPU = (f"{H200}/sloshing_wave_scheme_dx0.002/sweep.csv", f"{H200}/sloshing_wave_scheme_dx0.0015/sweep.csv")
"""The wave scenes' scheme on the tank around the crossing (omega 3.5 to 4.5), one H200, 2026-12-25."""


def _sweep(source: str) -> list[dict]:
    return sorted(read_csv(source), key=lambda r: float(r["omega"]))


def _batch(row: dict) -> str:
    m = re.search(r"batch of (\d+)", row["device"])
    return m.group(1) if m else "1"


def crossing_90(rows: list[dict]) -> float | None:
    """The first omega at which alpha1 crosses 90 deg upwards, interpolated linearly (rad/s)."""
    pts = [(float(r["omega"]), deg(r["phase_lag_1"])) for r in rows]
    for (w0, a0), (w1, a1) in zip(pts, pts[1:]):
        if a0 < 90.0 <= a1:
            return w0 + (90.0 - a0) * (w1 - w0) / (a1 - a0)
    return None


def _health(row: dict) -> str:
    count = row.get("health_failures", "")
    named = checks(row.get("health_checks", ""))
    return f"{count} ({named})" if named != "-" else count


@table("sloshing_sweep_gpu_dx0.002", SWEEP_GPU)
def _sloshing_sweep_gpu(source):
    rows = [[f"{float(r['omega']):g}", f(r["omega_over_natural"], 2), _batch(r), n(r["steps"]),
             f(r["wall_seconds"], 1), f(r["c0"], 2), f(r["amplitude_1"]), f(deg(r["phase_lag_1"]), 1),
             f(r["relative_residual_1"], 2), f(r["amplitude_2"]), f(deg(r["phase_lag_2"]), 1),
             f(r["second_amplitude"]), f(r["second_omega"], 2), f(r["relative_residual_2"], 2),
             f(r["max_density_error"]), _health(r)] for r in _sweep(source)]
    return md(["omega (rad/s)", "omega/omega1", "batch (members)", "steps", "wall (s, whole batch)", "c0 (m/s)",
               "A1 (N m)", "alpha1 (deg)", "res. 17", "A2 (N m)", "alpha2 (deg)", "B (N m)", "varpi (rad/s)",
               "res. 18", "max compression", "failed outputs (checks)"], rows)


@table("sloshing_sweep_cpu_dx0.006", SWEEP_CPU_006, SWEEP_CPU_006_PLAIN)
def _sloshing_sweep_cpu(contact, plain):
    by_omega = {r["omega"]: r for r in read_csv(plain)}
    rows = []
    for r in _sweep(contact):
        q = by_omega.get(r["omega"])
        rows.append([f"{float(r['omega']):g}", f(r["omega_over_natural"], 2), n(r["steps"]), f(r["amplitude_1"]),
                     f(deg(r["phase_lag_1"]), 1), f(r["relative_residual_1"], 2), f(r["second_amplitude"]),
                     f(r["second_omega"], 2), f(r["max_density_error"]), r["health_failures"],
                     f(q["amplitude_1"]) if q else "-", f(deg(q["phase_lag_1"]), 1) if q else "-",
                     q["health_failures"] if q else "-"])
    return md(["omega (rad/s)", "omega/omega1", "steps", "A1 (N m)", "alpha1 (deg)", "res. 17", "B (N m)",
               "varpi (rad/s)", "max compression", "failed outputs", "A1, wall_contact=0 (N m)",
               "alpha1, wall_contact=0 (deg)", "failed outputs, wall_contact=0"], rows)


@table("sloshing_resonance_by_dx", SWEEP_CPU_006, SWEEP_CPU_004, SWEEP_GPU, SWEEP_GPU_0015)
def _sloshing_resonance(*sources):
    rows = []
    for source in sources:
        sweep = _sweep(source)
        peak = max(sweep, key=lambda r: float(r["amplitude_1"]))
        w = crossing_90(sweep)
        fails = sum(int(r["health_failures"] or 0) for r in sweep)
        rows.append([f"{float(sweep[0]['dx']):g}", _device_words(sweep[0]["device"]),
                     f"{float(sweep[0]['omega']):g} to {float(sweep[-1]['omega']):g} ({len(sweep)})",
                     f(w, 2), f(w / NATURAL_OMEGA, 2) if w else "-",
                     f"{float(peak['amplitude_1']):.2f} at {float(peak['omega']):g}", str(fails)])
    return md(["dx (m)", "device", "omega (rad/s), runs", "alpha1 = 90 deg at (rad/s)", "/ omega1",
               "largest A1 (N m) at omega", "failed outputs, all runs"], rows)


@table("sloshing_convergence_gpu", f"{RESULTS}/sloshing_sweep_cpu_2026-12-22/contact0.01/sweep.csv",
       SWEEP_CPU_004, SWEEP_GPU)
def _sloshing_convergence(*sources):
    sweeps = [{r["omega"]: r for r in read_csv(s)} for s in sources]
    rows = []
    for omega in ("2.0", "4.0", "4.5"):
        for sweep in sweeps:
            r = sweep.get(omega)
            if r is None:
                continue
            rows.append([f"{float(omega):g}", f"{float(r['dx']):g}", n(r["fluid_particles"]), n(r["steps"]),
                         f(r["c0"], 2), f(r["amplitude_1"]), f(deg(r["phase_lag_1"]), 1),
                         f(r["relative_residual_1"], 2), f(r["second_amplitude"]), f(r["max_density_error"]),
                         _health(r)])
    return md(["omega (rad/s)", "dx (m)", "fluid", "steps", "c0 (m/s)", "A1 (N m)", "alpha1 (deg)", "res. 17",
               "B (N m)", "max compression", "failed outputs"], rows)




# ---------------------------------------------------------------------------------- performance.md

THROUGHPUT_H200 = f"{RESULTS}/gpu_h200_2026-12-13/throughput/throughput.csv"
THROUGHPUT_H100 = f"{RESULTS}/gpu_h100_2026-12-22_graph_fix/throughput.csv"


def _throughput(source: str, *, cases: tuple[str, ...] | None = None) -> str:
    rows, last = [], None
    for r in read_csv(source):
        if cases and r["case"] not in cases:
            continue
        first = r["case"] != last
        last = r["case"]
        neighbours = r.get("neighbours", "")
        rows.append([r["case"] if first else "", f"{n(r['particles'])} ({n(r['fluid'])})" if first else "",
                     (f"{float(neighbours):.1f}" if neighbours not in ("", "nan") else "-") if first else "",
                     r["variant"], f"{float(r['steps_per_s']):,.0f}" if float(r["steps_per_s"]) >= 100
                     else f"{float(r['steps_per_s']):.1f}", f"{1e3 / float(r['steps_per_s']):.3f}",
                     f"{float(r['particle_steps_per_s']):.2e}"])
    return md(["case", "particles (fluid)", "neighbours", "variant", "steps/s", "ms per step", "particle-steps/s"],
              rows)


THROUGHPUT_CPU = f"{RESULTS}/throughput_cpu_2026-12-25/throughput.json"


def _variants_by_case(source: str) -> dict[str, dict[str, dict]]:
    """The rows of a throughput.json: case -> variant -> row."""
    by_case: dict[str, dict[str, dict]] = {}
    for r in read_json(source)["rows"]:
        by_case.setdefault(r["case"], {})[r["variant"]] = r
    return by_case


@table("throughput_cpu_2026-12-25", THROUGHPUT_CPU)
def _throughput_cpu(source):
    """Each case's replayed and launched step side by side: the fixed cost is their difference."""
    rows = []
    for case, v in _variants_by_case(source).items():
        g, l = v["graph"], v["launches"]
        rows.append([case, f"{n(g['particles'])} ({n(g['fluid'])})", f"{g['ms_per_step']:.3f}",
                     f"{l['ms_per_step']:.3f}", f"{g['fixed_ms']:+.2f}", f"{g['particle_steps_per_s']:.2e}",
                     f"{l['particle_steps_per_s']:.2e}", str(g["threads"])])
    return md(["case", "particles (fluid)", "ms/step replayed", "ms/step launched", "fixed cost removed (ms)",
               "particle-steps/s replayed", "launched", "threads"], rows)


PYSPH_CPU = f"{RESULTS}/cpu_vs_pysph_2026-12-25/results.json"


@table("cpu_vs_pysph_2026-12-25", PYSPH_CPU)
def _cpu_vs_pysph(source):
    d = read_json(source)
    rows = [[r["code"], r["route"], f"{n(r['particles'])} ({n(r['fluid_particles'])})", n(r["steps"]),
             f(r["wall_s"], 1), f(r["cpu_s"], 1), pct(r["error"]["rms"], 1, signed=False),
             pct(r["error"]["rms_delay_fitted"], 1, signed=False)] for r in d["runs"]]
    table_ = md(["code", "route", "particles (fluid)", "steps", "wall (s)", "CPU (s)", "front RMS vs M&M, T <= 2.5",
                 "RMS, start delay fitted"], rows)
    failed = "".join(f"\n\nStopped by a health check: {x['code']} {x['route']}: "
                     f"{x['failed'].split(': ', 1)[-1].split('; first')[0]}" for x in d.get("failed", []))
    return table_ + failed


THREADS_CPU = f"{RESULTS}/throughput_cpu_2026-12-25/threads/throughput.json"


@table("threads_cpu_2026-12-25", THREADS_CPU)
def _threads_cpu(source):
    """One thread (replayed and launched) against the particle passes on several threads."""
    rows = []
    for case, v in _variants_by_case(source).items():
        g, l = v["graph"], v["launches"]
        t = next(r for name, r in v.items() if name.endswith("threads"))
        rows.append([case, n(g["particles"]), f"{g['ms_per_step']:.3f}", f"{l['ms_per_step']:.3f}",
                     f"{t['ms_per_step']:.3f} ({t['threads']})", f"{min(g['ms_per_step'], l['ms_per_step']) / t['ms_per_step']:.2f}",
                     f"{t['particle_steps_per_s']:.2e}"])
    return md(["case", "particles", "1 thread, replayed (ms/step)", "1 thread, launched", "threads (ms/step)",
               "speed-up over the faster single thread", "particle-steps/s threaded"], rows)


@table("throughput_gpu_h200_2026-12-13", THROUGHPUT_H200)
def _throughput_h200(source):
    return _throughput(source)


@table("throughput_gpu_h100_2026-12-22", THROUGHPUT_H100)
def _throughput_h100(source):
    return _throughput(source)



# ---------------------------------------------------------------------------------- stability.md

DRY = f"{RESULTS}/drying_walls_cpu_2026-12-"


def _variant_rows(sources) -> list[dict]:
    """The rows of benchmarks/drying_walls.py files, grouped by (dx, periods, omega) in order of first
    appearance, "tension" (the default scheme) first in each group."""
    groups: dict[tuple, list[dict]] = {}
    for source in sources:
        for r in read_json(source)["rows"]:
            groups.setdefault((r["dx"], r["periods"], r["omega"]), []).append(r)
    out = []
    for rows in groups.values():
        out += sorted(rows, key=lambda r: r["variant"] != "tension")
    return out


def _variant_table(sources, *, change: bool) -> str:
    rows, last = [], None
    base = None
    for r in _variant_rows(sources):
        key = (r["dx"], r["periods"], r["omega"])
        first = key != last
        last = key
        if first:
            base = r["A1"] if r["variant"] == "tension" else None
        row = [f"{r['dx']:g}, {r['periods']:g}" if first else "", f"{r['omega']:g}" if first else "", r["variant"],
               f(r["A1"])]
        if change:
            row.append("" if r["variant"] == "tension" or base is None else pct(r["A1"] / base - 1, 1))
        row += [f(r["phase_lag_deg"], 2), failures(r["failures"]) if r["failures"] else "none",
                pct(r["max_compression"], 1, signed=False)]
        rows.append(row)
    header = ["dx (m), periods", "omega (rad/s)", "variant", "A1 (N m)"] + (["A1 change"] if change else [])
    return md(header + ["alpha1 (deg)", "failed outputs", "max compression"], rows)


@table("drying_walls_floor_fluid", f"{DRY}19/a1_phase_dx0.006.json", f"{DRY}21/health_dx0.004.json",
       f"{DRY}19/lid_omega4_dx0.004.json", f"{DRY}21/lid_omega4_dx0.004_tension.json")
def _drying_floor_fluid(*sources):
    return _variant_table(sources, change=False)


@table("drying_walls_contact", f"{DRY}22/health_dx0.004_omega1.json", f"{DRY}22/health_dx0.004_omega1_control.json",
       f"{DRY}22/health_dx0.004_omega1_weaker.json", f"{DRY}22/health_dx0.004_omega1_weak.json",
       f"{DRY}22/a1_phase_dx0.006.json", f"{DRY}22/a1_phase_dx0.006_control.json",
       f"{DRY}22/a1_phase_dx0.006_weak.json")
def _drying_contact(*sources):
    return _variant_table(sources, change=True)


@table("drying_walls_contact_lid", f"{DRY}21/health_dx0.004.json", f"{DRY}21/lid_omega4_dx0.004_tension.json",
       f"{DRY}22/health_dx0.004_omega3.75_4_contact0.01.json")
def _drying_contact_lid(health, lid, contact):
    rows = [r for r in read_json(health)["rows"] if r["omega"] == 3.75 and r["variant"] == "tension"]
    rows += read_json(lid)["rows"]
    rows += read_json(contact)["rows"]
    return _variant_table_from(rows)


@table("drying_walls_five_periods", f"{DRY}22/health_dx0.004_omega1_5periods_contact0.01.json",
       f"{DRY}22/health_dx0.004_omega3.75_5periods.json")
def _drying_five(*sources):
    return _variant_table(sources, change=True)


def _variant_table_from(rows: list[dict]) -> str:
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["dx"], r["periods"], r["omega"]), []).append(r)
    out, body = [], []
    for group in groups.values():
        out += sorted(group, key=lambda r: r["variant"] != "tension")
    for r in out:
        body.append([f"{r['dx']:g}, {r['periods']:g}", f"{r['omega']:g}", r["variant"], f(r["A1"]),
                     f(r["phase_lag_deg"], 2), failures(r["failures"]) if r["failures"] else "none",
                     pct(r["max_compression"], 1, signed=False)])
    return md(["dx (m), periods", "omega (rad/s)", "variant", "A1 (N m)", "alpha1 (deg)", "failed outputs",
               "max compression"], body)



HEALTH_BOUNDS = f"{RESULTS}/health_bounds_cpu_2026-12-16/results.json"
BEFORE = {"sloshing": "before the tank's contact floor (2026-12-22), in the commit that set floor_fluid_at_walls",
          "ship": "thickened walls, before two-sided walls (2026-12-19), in the commit that set floor_fluid_at_walls"}


@table("health_bounds_cpu", HEALTH_BOUNDS)
def _health_bounds(source):
    rows = [[r["kind"], r["case"], n(r["fluid"]), f"{r['c0']:.3g}", f(r["compression"], 4), f(r["expansion_full"], 4),
             f(r["expansion_all"], 4), f(r["mach"], 3), f(r["dt_ratio"], 3), str(r["steps"]), BEFORE.get(r["kind"], "")]
            for r in read_json(source)["rows"]]
    return md(["kind", "case", "fluid", "c0 (m/s)", "largest compression", "most negative, full neighbourhood",
               "most negative, all", "largest Mach abs(v)/c0", "smallest dt / (cfl h / c0)", "steps",
               "made"], rows)



@table("throughput_ballast_batch_cpu", f"{RESULTS}/throughput_ballast_batch_cpu_2026-12-16/throughput.csv")
def _throughput_ballast_cpu(source):
    return _throughput(source)


# ---------------------------------------------------------------------------------- ballast.md

DEEP_GPU = f"{RESULTS}/gpu_h100_2026-12-22_graph_fix/deep_flume_dx0.02/ballast_table.csv"
DEEP_GPU_014 = f"{RESULTS}/gpu_h200_2026-12-25/deep_flume_dx0.014/ballast_table.csv"
"""Cases 1-3 at H = 0.5 and 0.625 m only (issue 25 item 5's finer runs), one H200."""
DEEP_STUDY = f"{RESULTS}/gpu_h100_2026-12-25_ships"
DEEP_GPUS: tuple[str, ...] = (f"{DEEP_STUDY}/deep_flume_dx0.02/ballast_table.csv",
                               f"{DEEP_STUDY}/deep_flume_dx0.014/ballast_table.csv")
"""The GPU's deep-flume studies the tables read: one H100 on 2026-12-25 after the compensated drift (0b42dc4), each
ship alone in a process of its own. The H200's batched studies of the same day ran before it: their members far
along x lost water level to the drift's rounding, and even the first ran without the remainder
(docs/results/SUPERSEDED.md)."""
BATCH_CAVEAT = ("batched before the compensated drift: the members far along x lose water level and run otherwise "
                "(tested: one ship moved 70 m heeled to 30 deg where it stays upright at its own place)")
"""What a ship study's summary row says when it ran batched before 0b42dc4 (none of the tables' studies now)."""
DEEP_BATCH = f"{DEEP_STUDY}/deep_flume_dx0.02_batch12/ballast_table.csv"
"""The same 12 ships as one batch reaching 110 m along x, after the compensated drift: the check of the fix."""
DEEP_STUDY_TABLES = (*DEEP_GPUS, DEEP_BATCH)
"""The deep-flume study on one H100: two resolutions of ships alone, and the batch of 12 beside them."""


def _ship_series(run_json: str) -> dict[str, np.ndarray]:
    """A ballast-sweep run's series (``runs/case<C>_H<H>.csv`` or ``.csv.gz`` beside its JSON) by column."""
    stem = run_json[:-len(".json")]
    source = next(x for x in (stem + ".csv.gz", stem + ".csv") if path_of(x).exists())
    rows = [r for r in read_csv(source) if not r[next(iter(r))].startswith("#")]
    return {k: np.array([float(r[k]) if r[k] not in ("", None) else np.nan for r in rows]) for k in rows[0]}


def _ship_motion(run_json: str, row: dict) -> list[str]:
    """Heel (mean roll 15-20 s), roll amplitude (sqrt 2 times the rms about the mean, 10-20 s; none once
    capsized) and the mean level at the first gauge (2 m from the flap, 15-20 s); "-" where the run's series
    did not come back (the H100 batch of 12: one member's of twelve)."""
    stem = run_json[:-len(".json")]
    if not any(path_of(stem + ext).exists() for ext in (".csv.gz", ".csv")):
        return ["-", "-", "-"]
    s = _ship_series(run_json)
    t, roll, level = s["t"], np.degrees(s["roll"]), s["eta_2"]
    late, last = t >= 10.0, t >= 15.0
    capsized = row.get("capsized_at") not in (None, "")
    amp = "-" if capsized else f"{math.sqrt(2.0) * np.std(roll[late] - roll[late].mean()):.2f}"
    return ["-" if capsized else f"{roll[last].mean():+.2f}", amp, f"{np.nanmean(level[last]):.3f}"]


BATCH_OFFSET = f"{RESULTS}/batch_offset_cpu_2026-12-25/offsets_dx0.02.json"
SLOSHING_PLACE = tuple(f"{RESULTS}/convergence_cpu/batch_offset/sloshing_omega{w}_dx0.004{tag}.json"
                       for w in ("2", "4", "8") for tag in ("", "_compensated")
                       if path_of(f"{RESULTS}/convergence_cpu/batch_offset/sloshing_omega{w}_dx0.004{tag}.json").exists())
"""The sloshing tank alone at x offsets (benchmarks/batch_offset.py --scene sloshing), before the compensated
drift (run from a worktree of 0e2d001) and after it."""


@table("sloshing_place", *SLOSHING_PLACE)
def _sloshing_place(*sources):
    rows = []
    for source in sources:
        d = read_json(source)
        drift = "compensated" if source.endswith("_compensated.json") else "plain (before 0b42dc4)"
        for r in d["rows"]:
            rows.append([f"{d['omega']:g}", drift, f"{r['offset']:g}", f"{r['float32_spacing']:.2g}",
                         f(r["A1"], 4), f(r["alpha1_deg"], 2), n(r["steps"]),
                         _failed_total((r.get("health") or {}).get("failures"))])
    return md(["omega (rad/s)", "drift", "x offset (m)", "float32 spacing at its far end (m)", "A1 (N m)",
               "alpha1 (deg)", "steps", "failed outputs"], rows)


@table("batch_offset", BATCH_OFFSET)
def _batch_offset(source):
    """One ship alone at its own place and moved along x (benchmarks/batch_offset.py)."""
    rows = []
    for r in read_json(source)["rows"]:
        t = np.asarray(r["times"])
        at = [int(np.argmin(abs(t - x))) for x in (3.0, 4.0, 5.0)]
        rows.append([f"{r['offset']:g}", f"{r['float32_spacing']:.2g}", " / ".join(f"{r['eta_2'][k]:.3f}" for k in at),
                     " / ".join(f"{deg(r['roll'][k]):+.2f}" for k in at),
                     _failed_total((r.get("health") or {}).get("failures"))])
    return md(["x offset (m)", "float32 spacing at its far end (m)", "level at 2 m, t = 3 / 4 / 5 s (m)",
               "roll at t = 3 / 4 / 5 s (deg)", "failed outputs"], rows)


COUPLED = f"{RESULTS}/ballast_coupled_2026-12-19/coupled_dx0.01.json"


@table("ballast_coupled_model", COUPLED)
def _ballast_coupled(source):
    d = read_json(source)
    rows = [[f"H = {r['H']:g} m", f"{r['GM']:.3f} / {r['GM_solid']:.3f}", f(r["quasi_static_rate"], 2),
             f(r["coupled_rate"], 2), f"{r['quasi_static_rate_damped']:.2f} / {r['coupled_rate_damped']:.2f}"]
            for r in d["rows"] if r["case"] == 2 and r["GM"] < 0]
    return md(["case 2", "GM free / frozen (m)", "quasi-static rate (1/s)", "coupled (1/s)",
               f"with damping {d['roll_damping']:g} N m s/m and {100 * d['tank_damping_ratio']:g} % in the tank: "
               "quasi-static / coupled"], rows)



HYDROSTATICS = f"{RESULTS}/ballast_hydrostatics_cpu_2026-12-25/hydrostatics_dx0.01.json"


@table("ballast_hydrostatics_dx0.01", HYDROSTATICS)
def _ballast_hydrostatics(source):
    rows = []
    for r in sorted(read_json(source)["rows"], key=lambda r: (r["H"], r["case"])):
        span = r.get("gz_positive_deg")
        rows.append([f"{r['H']:g}", r["case"], f(r["draft"]), f(r["KG"]), f(r["FSC"]), f(r["GM_solid"]), f(r["GM"]),
                     f"{span[0]:.1f} to {span[1]:.1f}" if span else "none",
                     f"{100 * r['max_gz']:.1f} at {r['max_gz_heel_deg']:.0f}" if span else "-",
                     f"{r['ballast']:g}"])
    return md(["H (m)", "case", "draft (m)", "KG (m)", "FSC (m)", "GM frozen (m)", "GM free (m)",
               "GZ > 0 for heel (deg)", "max GZ (cm) at (deg)", "ballast (kg/m)"], rows)


# ---------------------------------------------------------------------------------- experiments.md

S9 = f"{RESULTS}/spheric9_cpu_2026-12-16"
S9_EMPTY = f"{S9}/mechanics_empty_tank.json"
S9_RUNS = (f"{S9}/spheric9_dx0.03.json", f"{S9}/spheric9_dx0.02.json")
S10 = f"{RESULTS}/convergence_cpu/spheric10/spheric10_dx0.008.json"
BOXES = f"{RESULTS}/boxes_in_waves_cpu_2026-12-22"
REN_CAMPAIGN = f"{RESULTS}/convergence_cpu/ren/ren_dx0.01.json"   # issue 25's campaign: one run per file; the finest
HADZIC_CAMPAIGN = f"{RESULTS}/convergence_cpu/hadzic/hadzic_dx0.0125.json"   # the finest so far
BOX_RUNS = (f"{BOXES}/ren_dx0.04.json", f"{BOXES}/ren_dx0.03.json", f"{BOXES}/hadzic_dx0.025.json",
            f"{BOXES}/ren_dx0.04_contact0.01.json", REN_CAMPAIGN)


def _box_runs(d: dict) -> list[dict]:
    """The runs of a boxes_in_waves.py file: 'runs' (one file for several dx) or 'run' (one file per run)."""
    return d["runs"] if "runs" in d else [d["run"]]
WAVES = f"{RESULTS}/waves_cpu_2026-12-22"
WAVE_RUNS = tuple(f"{WAVES}/{e}_dx{dx}_wendland_h2_alpha0.json" for e in ("ciemito", "hadzic")
                  for dx in ("0.04", "0.03", "0.02", "0.015"))


@table("spheric9_mechanics", S9_EMPTY, S9_RUNS[1])
def _spheric9_mechanics(empty, short):
    e, m = read_json(empty), read_json(short)["mechanics"]
    rows = [[f"0-{e['t_end']:g} s", f(e["amplitude_deg"], 2), f(e["amplitude_measured_deg"], 2),
             pct(e["amplitude_error"], 1), f(e["rms_error_deg"]), pct(e["rms_relative"], 1, signed=False)],
            [f"0-{m['t_end']:g} s", f(m["amplitude_deg"], 2), f(m["amplitude_measured_deg"], 2),
             pct(m["amplitude_error"], 1), f(m["rms_error_deg"]), pct(m["rms_relative"], 1, signed=False)]]
    return md(["window", "amplitude (deg)", "measured (deg)", "amplitude error", "rms error (deg)",
               "normalised rms error (rms error / rms measured)"], rows)


@table("spheric9_water", *S9_RUNS)
def _spheric9_water(*sources):
    rows = []
    for source in sources:
        for r in read_json(source)["runs"]:
            rows.append([f"{r['dx']:g}", n(r["fluid_particles"]),
                         f(r["amplitude_deg"], 2), f(r["amplitude_measured_deg"], 2), pct(r["amplitude_error"]),
                         pct(r["reduction"], 1, signed=False), pct(r["reduction_measured"], 1, signed=False),
                         f(r["rms_error_deg"]), pct(r["rms_relative"], 1, signed=False), n(r["steps"]),
                         f(r["wall_seconds"], 0)])
    return md(["dx (m)", "fluid", "amplitude (deg)", "measured (deg)", "amplitude error", "reduction", "measured",
               "rms error (deg)", "normalised rms error", "steps", "wall (s, loaded host)"], rows)


@table("spheric10_impacts_dx0.008", S10)
def _spheric10(source):
    d = read_json(source)
    rows = []
    for i in d["comparison"]["impacts"]:
        rows.append([i["impact"], f(i["t_measured"]), f(i["t_sim"]), f(i["dt"], signed=True),
                     f(i["peak_measured"] / 1e3, 2), f(i["peak_sim_raw"] / 1e3, 2), f(i["peak_sim"] / 1e3, 2),
                     pct(i["peak_sim"] / i["peak_measured"] - 1), f(i["plateau_measured"], 0), f(i["plateau_sim"], 0),
                     pct(i["plateau_sim"] / i["plateau_measured"] - 1)])
    b = d["comparison"]["between"]
    table_ = md(["impact", "t meas (s)", "t sim (s)", "dt (s)", "peak meas (kPa)", "raw (kPa)",
                 f"filtered {1e3 * d['smooth']:.1f} ms (kPa)", "peak error", "plateau meas (Pa)", "plateau sim (Pa)",
                 "plateau error"], rows)
    return (table_ + f"\n\ndx = {d['dx']:g} m, c0 = {d['c0']:.1f} m/s, {n(d['fluid'])} fluid particles, "
            f"{n(d['steps'])} steps, {d['wall_s']:.0f} s on the CPU. Between impacts (20 ms bins, 0.1 s after an "
            f"impact to 0.1 s before the next): rms difference {b['between_rms']:.0f} Pa, "
            f"{b['between_rms'] / b['between_measured_rms']:.2f} of the measured signal's rms there "
            f"({b['between_measured_rms']:.0f} Pa); mean difference {b['between_bias']:+.0f} Pa.")


@table("boxes_in_waves_cpu", *BOX_RUNS)
def _boxes(*sources):
    rows = []
    for source in sources:
        d = read_json(source)
        for run in _box_runs(d):
            for r in run["rows"]:
                roll = r["motion"] == "roll"
                unit = (lambda x: f"{deg(x):+.1f} deg") if roll else (lambda x: f"{x * 1e3:+.1f} mm")
                drift = (f"{r['drift_sim']:+.2f} / {r['drift_measured']:+.2f}" if r["motion"] in ("surge", "sway")
                         and "drift_sim" in r else "-")
                variant = d["physics"] if isinstance(d.get("physics"), dict) and d["physics"] else None
                label = d["experiment"] + (" (" + ", ".join(f"{k} {v:g}" for k, v in variant.items()) + ")"
                                           if variant else "")
                rows.append([label, f"{run['dx']:g}", n(run["fluid"]), n(run["steps"]),
                             f(run["wall_s"], 0), failures(run["health"]["failures"]), r["motion"],
                             f(r["error"], 2), f(r.get("amplitude_ratio"), 2), f(r.get("phase_deg"), 0, signed=True)
                             if r.get("phase_deg") is not None else "-", f(r["rms_ratio"], 2),
                             f(r["correlation"], 2, signed=True), f(r["lag"], 3, signed=True), drift,
                             f"{unit(r['mean_sim'])} / {unit(r['mean_measured'])}"])
    return md(["experiment", "dx (m)", "fluid", "steps", "wall s", "failed outputs", "motion",
               "normalised rms error", "first-harmonic amplitude ratio", "phase (deg)", "rms ratio", "corr",
               "lag (s)", "drift sim / measured (m)", "mean sim / measured"], rows)


def _gauges(d: dict, key: str, digits: int = 3, *, signed: bool = False) -> str:
    return " / ".join(f(g.get(key), digits, signed=signed) for g in d["gauges"])


@table("waves_experiments_cpu", *WAVE_RUNS)
def _waves_experiments(*sources):
    rows = []
    for source in sources:
        d = read_json(source)
        rows.append([d["experiment"], f"{d['dx']:g}", n(d["fluid"]), n(d["steps"]), f(d["wall_s"], 0),
                     " / ".join(g["gauge"] for g in d["gauges"]), _gauges(d, "error"), _gauges(d, "height_ratio"),
                     _gauges(d, "phase_deg", 1, signed=True), _gauges(d, "rms_ratio"),
                     _gauges(d, "lag", 3, signed=True),
                     " / ".join(f"{g['window'][0]:g}-{g['window'][1]:g}" for g in d["gauges"]),
                     failures(d.get("health_failures"))])
    return md(["experiment", "dx (m)", "fluid", "steps", "CPU s", "gauge", "normalised rms error",
               "first-harmonic height ratio", "phase (deg)", "rms ratio", "lag (s)", "window (s)",
               "failed outputs"], rows)



# ---------------------------------------------------------------------------------- issue 25's CPU campaign

CAMPAIGN = f"{RESULTS}/convergence_cpu"


def _dx_in_name(name: str) -> float:
    """The dx of a run file named ``..._dx<DX>[_tag].json``."""
    return float(re.search(r"_dx([0-9.]+?)(?:_[a-z].*)?\.json$", name).group(1))


def _campaign_files(pattern: str) -> tuple[str, ...]:
    """The campaign's finished runs matching ``pattern`` (one file per run; the campaign adds them as they
    end), coarse to fine."""
    found = sorted(ROOT.glob(f"{CAMPAIGN}/{pattern}"), key=lambda p: (-_dx_in_name(p.name), p.name))
    return tuple(str(p.relative_to(ROOT)) for p in found)


def physics_words(physics: dict | None) -> str:
    """A run's physics options as the tables name them ("defaults" when none was given)."""
    return ", ".join(f"{k} {v:g}" if isinstance(v, (int, float)) else f"{k} {v}"
                     for k, v in (physics or {}).items()) or "defaults"


S10_CAMPAIGN = _campaign_files("spheric10/spheric10_dx*.json")
S9_GPU = f"{RESULTS}/gpu_h200_2026-12-25_ships/spheric9_side_walls"
"""SPHERIC 9 at dx 0.007 with the side walls, the three liquids on one H200 (their dx 0.005 runs were cut)."""


def _s9_side_walls(r: dict) -> float:
    """The side walls' drag (1/s) a SPHERIC 9 run had: its row's field (from 2026-12-25, when they became
    the default), the physics option of the first runs with them, else 0 (the 2D section alone)."""
    return float(r.get("side_wall_friction", (r.get("physics") or {}).get("side_wall_friction", 0.0)) or 0.0)


def _s9_physics(r: dict) -> dict:
    """A SPHERIC 9 run's physics options but the side walls (its own column)."""
    return {k: v for k, v in (r.get("physics") or {}).items() if k != "side_wall_friction"}


def _s9_files() -> tuple[str, ...]:
    """The campaign's SPHERIC 9 runs and the GPU's, coarse to fine."""
    found = [str(p.relative_to(ROOT)) for p in sorted(ROOT.glob(f"{S9_GPU}/spheric9_*_dx*.json"))]
    return tuple(sorted(_campaign_files("spheric9/spheric9_*_dx*.json") + tuple(found),
                        key=lambda x: (-_dx_in_name(Path(x).name), Path(x).name, x)))


S9_CAMPAIGN = _s9_files()
# the boxes at the coarser resolutions of 2026-12-22 (same defaults), then the campaign's
BOX_CAMPAIGN = ((f"{BOXES}/ren_dx0.04.json", f"{BOXES}/ren_dx0.03.json") + _campaign_files("ren/ren_dx*.json")
                + (f"{BOXES}/ren_dx0.04_contact0.01.json",) + _campaign_files("ren/ren_contact0.01_dx*.json")
                + (f"{BOXES}/hadzic_dx0.025.json",) + _campaign_files("hadzic/hadzic_dx*.json"))


@table("spheric10_convergence_cpu", *S10_CAMPAIGN)
def _spheric10_convergence(*sources):
    rows = []
    for source in sources:
        d = read_json(source)
        imp = d["comparison"]["impacts"]
        first = imp[0]
        variant = physics_words(d.get("physics"))
        if d.get("side_wall_friction"):
            # the front and back walls' drag (benchmarks/spheric10.py --side-walls, from 2026-12-25)
            variant = ("" if variant == "defaults" else variant + ", ") + f"side walls {d['side_wall_friction']:.3g} 1/s"
        if d.get("reorder_every") is not None:
            # the same physics with the sums in another order: the run's own spread (--reorder-every)
            variant += f"; sorted every {d['reorder_every']} steps"
        rows.append([variant, f"{d['dx']:g}", n(d["fluid"]), n(d["steps"]), f(d["wall_s"], 0),
                     failures(d["health"]["failures"]), f"{max(abs(i['dt']) for i in imp):.3f}",
                     f"{first['peak_sim'] / 1e3:.2f} ({first['peak_sim_raw'] / 1e3:.2f} raw)",
                     pct(first["peak_sim"] / first["peak_measured"] - 1),
                     " / ".join(pct(i["peak_sim"] / i["peak_measured"] - 1) for i in imp[1:]),
                     " / ".join(pct(i["plateau_sim"] / i["plateau_measured"] - 1) for i in imp)])
    return md(["physics", "dx (m)", "fluid", "steps", "CPU s", "failed outputs", "largest impact-time error (s)",
               "first peak (kPa, filtered)", "first peak error (measured 3.68 +- 0.70 kPa)",
               "peaks 2 / 3 / 4 error", "plateaus 1 / 2 / 3 / 4 error"], rows)


@table("spheric9_convergence_cpu", *S9_CAMPAIGN)
def _spheric9_convergence(*sources):
    if not sources:
        return "No run of this study has finished yet (`python3 benchmarks/campaign.py --plan issue25 --list`)."
    rows = []
    for source in sources:
        r = read_json(source)["run"]
        side = _s9_side_walls(r)
        variant = physics_words(_s9_physics(r)) if side or _s9_physics(r) else "no side walls (before 2026-12-25)"
        if r.get("side_wall_inertia"):
            # the walls' share of the flow's inertia too (benchmarks/spheric9.py --side-wall-inertia)
            variant = ("" if variant == "defaults" else variant + ", ") + f"side-wall inertia {r['side_wall_inertia']:.3g}"
        rows.append([r["liquid"], variant, f"{side:.3g}" if side else "none", f"{r['dx']:g}", n(r["fluid_particles"]),
                     n(r["steps"]), f(r["wall_seconds"], 0), _device_of(source, r.get("device")),
                     failures((r.get("health") or {}).get("failures")),
                     f(r["amplitude_deg"], 2), f(r["amplitude_measured_deg"], 2), pct(r["amplitude_error"]),
                     pct(r["reduction"], 1, signed=False), pct(r["reduction_measured"], 1, signed=False),
                     pct(r["rms_relative"], 1, signed=False)])
    return md(["liquid", "physics", "side walls (1/s)", "dx (m)", "fluid", "steps", "run s", "device", "failed outputs",
               "amplitude (deg)", "measured (deg)", "amplitude error", "roll reduction", "measured",
               "normalised rms error"], rows)


@table("boxes_convergence_cpu", *BOX_CAMPAIGN)
def _boxes_convergence(*sources):
    rows = []
    for source in sources:
        d = read_json(source)
        run = _box_runs(d)[0]
        for r in run["rows"]:
            if r["motion"] not in ("surge", "sway", "heave", "roll"):
                continue
            drift = (f"{r['drift_sim']:+.2f} / {r['drift_measured']:+.2f}" if r["motion"] in ("surge", "sway")
                     and "drift_sim" in r else "-")
            variant = d["physics"] if isinstance(d.get("physics"), dict) and d["physics"] else None
            label = d["experiment"] + (" (" + ", ".join(f"{k} {v:g}" for k, v in variant.items()) + ")"
                                       if variant else "")
            rows.append([label, f"{run['dx']:g}", n(run["fluid"]), f(run["wall_s"], 0),
                         failures(run["health"]["failures"]), r["motion"], f(r["error"], 2),
                         f(r.get("amplitude_ratio"), 2), f(r.get("phase_deg"), 0, signed=True)
                         if r.get("phase_deg") is not None else "-", f(r["rms_ratio"], 2), drift])
    return md(["experiment", "dx (m)", "fluid", "CPU s", "failed outputs", "motion", "normalised rms error",
               "first-harmonic amplitude ratio", "phase (deg)", "rms ratio", "drift sim / measured (m)"], rows)


SLOSH_CAMPAIGN = tuple(sorted((str(p.relative_to(ROOT)) for p in
                               ROOT.glob(f"{CAMPAIGN}/sloshing_dx0.002/runs/sweep_omega*_dx0.002.json")),
                              key=lambda p: float(re.search(r"omega([0-9.]+)_dx", p).group(1))))


@table("sloshing_dx0.002_cpu_check", *SLOSH_CAMPAIGN, SWEEP_GPU, SWEEP_CPU_004)
def _sloshing_cpu_check(*sources):
    """The campaign's CPU runs at dx 0.002 beside the H100's sweep at the same dx and the CPU's at 0.004."""
    *cpu, gpu, cpu004 = sources
    if not cpu:
        return "No run of this study has finished yet."
    by_omega = {round(float(r["omega"]), 4): r for r in read_csv(gpu)}
    by_omega_004 = {round(float(r["omega"]), 4): r for r in read_csv(cpu004)}
    rows = []
    for source in cpu:
        r = read_json(source)
        w = round(float(r["omega"]), 4)
        g, c = by_omega.get(w), by_omega_004.get(w)
        a1, al = float(r["amplitude_1"]), deg(float(r["phase_lag_1"]))
        rows.append([f"{w:g}", n(r["steps"]), f"{r['c0']:.2f}", f(r["wall_seconds"], 0), str(r["health_failures"]),
                     f(a1, 3), f(al, 1),
                     f"{float(g['amplitude_1']):.3f} / {deg(float(g['phase_lag_1'])):.1f}" if g else "-",
                     pct(a1 / float(g["amplitude_1"]) - 1, 1) if g else "-",
                     f"{float(c['amplitude_1']):.3f} / {deg(float(c['phase_lag_1'])):.1f}" if c else "-",
                     pct(a1 / float(c["amplitude_1"]) - 1, 1) if c else "-"])
    return md(["omega (rad/s)", "steps", "c0 (m/s)", "CPU s", "failed outputs", "A1 (N m)", "alpha1 (deg)",
               "H100 dx 0.002, batch of 10: A1 / alpha1", "CPU against H100", "CPU dx 0.004: A1 / alpha1",
               "change 0.004 -> 0.002"], rows)


# ---------------------------------------------------------------------------------- issue 25 item 7: one scheme or two

TANK_SCHEMES = {"base": "the tanks' (cubic spline, h 1.3 dx, alpha 0.01)",
                "wendland_h2.0_alpha0": "the waves' (Wendland C2, h 2 dx, alpha 0)",
                "wendland_h2.0": "Wendland C2, h 2 dx, alpha 0.01",
                "wendland_h1.5_alpha0": "Wendland C2, h 1.5 dx, alpha 0"}
"""benchmarks/waves_decay.py's variant names of the anti-roll tank's runs, in words."""


def _decay_key(path: Path):
    name = path.name
    variant = next((v for v in sorted(TANK_SCHEMES, key=len, reverse=True) if f"anti_roll_{v}_dx" in name), name)
    dx = float(re.search(r"_dx([0-9.]+)\.json$", name).group(1))
    return (list(TANK_SCHEMES).index(variant) if variant in TANK_SCHEMES else 99, -dx)


ANTI_ROLL_DECAY = tuple(str(p.relative_to(ROOT)) for p in
                        sorted(list(ROOT.glob(f"{CAMPAIGN}/anti_roll_decay/anti_roll_*_dx*.json"))
                               + list(ROOT.glob(f"{H200}/anti_roll_decay/anti_roll_*_dx*.json")), key=_decay_key))


@table("anti_roll_decay_cpu", *ANTI_ROLL_DECAY)
def _anti_roll_decay(*sources):
    if not sources:
        return "No run of this study has finished yet."
    rows = []
    for source in sources:
        d = read_json(source)
        if "failed" in d:
            rows.append([TANK_SCHEMES.get(d["variant"], d["variant"]), f"{d['dx']:g}", f(d["layers"], 1), n(d["fluid"]),
                         f"stopped: {d['failed']}", "", "", "", "", "", "", f(d.get("wall_s"), 0), "",
                         _device_words(d.get("device_name") or d.get("device"))])
            continue
        m = d["mode_rms_last_period"]
        rows.append([TANK_SCHEMES.get(d["variant"], d["variant"]), f"{d['dx']:g}", f(d["layers"], 1), n(d["fluid"]),
                     f(d["gamma"], 3), f(d["gamma_mode1"], 3), f(d["gamma_mode1"] / d["laminar"], 1),
                     pct(d["omega_error"], 1), f(d["noise_ke_fraction"], 3), f(m["2"] / m["1"], 2), n(d["steps"]),
                     f(d["wall_s"], 0), failures((d.get("health") or {}).get("failures")),
                     _device_words(d.get("device_name") or d.get("device"))])
    return md(["scheme", "dx (m)", "layers", "fluid", "gamma at L/8, 7L/8 (1/s)", "gamma of mode 1 (1/s)",
               "mode 1 / laminar", "frequency error", "noise / KE", "mode 2 / mode 1, last period",
               "steps", "wall s", "failed outputs", "device"], rows)


def _omega_runs(folder: str) -> tuple[str, ...]:
    """The campaign's per-omega run files of a sloshing study folder, by omega."""
    return tuple(sorted((str(p.relative_to(ROOT)) for p in ROOT.glob(f"{CAMPAIGN}/{folder}/runs/sweep_omega*.json")),
                        key=lambda p: float(re.search(r"omega([0-9.]+)_dx", p).group(1))))


SLOSH_WAVE_SCHEME = _omega_runs("sloshing_wave_scheme_dx0.004")
SLOSH_WENDLAND_A001 = _omega_runs("sloshing_wendland_a0.01_dx0.004")
SLOSH_WENDLAND_H15 = _omega_runs("sloshing_wendland_h1.5_a0_dx0.004")


@table("sloshing_wave_scheme", *SLOSH_WAVE_SCHEME, *SLOSH_WENDLAND_A001, *SLOSH_WENDLAND_H15, *WAVE_SWEEPS_GPU,
       SWEEP_CPU_004, SWEEP_GPU, SWEEP_GPU_0015)
def _sloshing_wave_scheme(*sources):
    """The forced tank with the wave scenes' scheme (and two middle candidates) beside the tanks' scheme, at
    each dx run, around the crossing: A1 / alpha1 per omega, then each sweep's 90-degree crossing and failed
    outputs."""
    k1, k2, k3 = len(SLOSH_WAVE_SCHEME), len(SLOSH_WENDLAND_A001), len(SLOSH_WENDLAND_H15)
    cpu_runs = sources[:k1]
    a001, h15 = sources[k1:k1 + k2], sources[k1 + k2:k1 + k2 + k3]
    rest = sources[k1 + k2 + k3:]
    gpu_wave, tank = rest[:len(WAVE_SWEEPS_GPU)], rest[len(WAVE_SWEEPS_GPU):]
    sweeps = []   # (label, rows by omega)
    if cpu_runs:
        sweeps.append(("wave scheme, dx 0.004 (CPU)", [read_json(x) for x in cpu_runs]))
    if a001:
        sweeps.append(("Wendland h 2 dx, alpha 0.01, dx 0.004 (CPU)", [read_json(x) for x in a001]))
    if h15:
        sweeps.append(("Wendland h 1.5 dx, alpha 0, dx 0.004 (CPU)", [read_json(x) for x in h15]))
    for x in gpu_wave:
        rows = _sweep(x)
        sweeps.append((f"wave scheme, dx {float(rows[0]['dx']):g} ({_device_words(rows[0]['device'])})", rows))
    for x in tank:
        rows = _sweep(x)
        sweeps.append((f"tanks' scheme, dx {float(rows[0]['dx']):g} ({_device_words(rows[0]['device'])})", rows))
    by = [{round(float(r["omega"]), 4): r for r in rows} for _, rows in sweeps]
    omegas = sorted({w for label, rows in sweeps if not label.startswith("tanks'") for w in
                     (round(float(r["omega"]), 4) for r in rows)})
    body = []
    for w in omegas:
        body.append([f"{w:g}"] + [f"{float(b[w]['amplitude_1']):.3f} / {deg(float(b[w]['phase_lag_1'])):.1f}"
                                  if w in b else "-" for b in by])
    # the crossing over each sweep's own runs (the tanks' full sweeps bracket it with their neighbours)
    body.append(["alpha1 = 90 deg at (rad/s)"] + [
        f(crossing_90(sorted(rows, key=lambda r: float(r["omega"]))), 2) for _, rows in sweeps])
    body.append(["failed outputs, these omegas"] + [
        n(sum(int(b[w]["health_failures"] or 0) for w in omegas if w in b)) for b in by])
    return md(["omega (rad/s): A1 (N m) / alpha1 (deg)"] + [label for label, _ in sweeps], body)


REN_INCIDENT = _campaign_files("ren_incident/ren_flume_dx*.json")


def _box_run_beside(flume: str) -> str:
    """The Ren box run (defaults) at the dx of a flume-only run of benchmarks/ren_incident_wave.py."""
    dx = re.search(r"_dx([0-9.]+?)\.json$", flume).group(1)
    return f"{CAMPAIGN}/ren/ren_dx{dx}.json"


@table("ren_incident_wave_cpu", *REN_INCIDENT,
       *(b for b in map(_box_run_beside, REN_INCIDENT) if path_of(b).exists()))
def _ren_incident(*sources):
    """The Ren flume without the box against the box runs at the same dx (the box's heave beside it)."""
    flumes = [s for s in sources if "ren_incident" in s]
    if not flumes:
        return "No run of this study has finished yet."
    heave = {}
    for s in sources:
        if "ren_incident" in s:
            continue
        d = read_json(s)
        run = _box_runs(d)[0]
        if isinstance(d.get("physics"), dict) and d["physics"]:
            continue
        for r in run["rows"]:
            if r["motion"] == "heave":
                heave[round(float(run["dx"]), 6)] = r.get("amplitude_ratio")
    rows = []
    for s in flumes:
        d = read_json(s)
        g, wb = d["gauges"], d.get("with_box") or {}
        rows.append([f"{d['dx']:g}", n(d["fluid"]),
                     " / ".join(f(g[k]["H1_ratio"], 3) for k in ("G1", "GB", "G3")),
                     " / ".join(f(g[k]["H_ratio"], 3) for k in ("G1", "GB", "G3")),
                     " / ".join(f(wb[k]["H1_ratio"], 3) if k in wb else "-" for k in ("G1", "G3")),
                     f(heave.get(round(float(d["dx"]), 6)), 2), f(d["wall_s"], 0),
                     failures((d.get("health") or {}).get("failures"))])
    return md(["dx (m)", "fluid", "no box: H1 / 0.10 m at G1 / GB / G3", "no box: H / 0.10 m at G1 / GB / G3",
               "with the box: H1 / 0.10 m at G1 / G3", "box heave, first harmonic / measured", "CPU s",
               "failed outputs"], rows)


# ---------------------------------------------------------------------------------- README.md: convergence summary

RESOLUTIONS_WANTED = 3   # issue 25: each case's error at three or more resolutions
S9_LIQUIDS = ("water", "oil", "glycerin")   # the campaign's liquids (benchmarks/campaign.py, plan issue25)


def _physics_of(d: dict):
    """A result's physics options: its own ``physics`` (a dict, or the boxes' words "the scene's default"),
    else its run's (SPHERIC 9's per-run files)."""
    return d["physics"] if "physics" in d else (d.get("run") or {}).get("physics")


def _is_default(d: dict) -> bool:
    """Whether a result ran the case's defaults (no physics option set; SPHERIC 9: and its side walls on,
    the default since 2026-12-25; SPHERIC 10: and its side walls off, its default)."""
    run = d.get("run")
    if isinstance(run, dict) and "liquid" in run:
        return bool(_s9_side_walls(run)) and not _s9_physics(run) and not run.get("side_wall_inertia")
    if d.get("side_wall_friction") or d.get("reorder_every") is not None:
        return False
    physics = _physics_of(d)
    return not (isinstance(physics, dict) and physics)


def _defaults_only(sources: tuple[str, ...]) -> tuple[str, ...]:
    """The runs of ``sources`` made with the case's defaults (not the variants with ``physics`` set)."""
    return tuple(s for s in sources if _is_default(read_json(s)))


def _dx_of(d: dict) -> float:
    """A run's dx (m), whichever tool wrote it."""
    if "dx" in d:
        return float(d["dx"])
    if "run" in d:
        return float(d["run"]["dx"])
    return float(_box_runs(d)[0]["dx"])


def _finest(sources, keep=lambda d: True) -> str:
    """The source of the smallest dx among ``sources`` whose record ``keep`` accepts."""
    found = [(_dx_of(d), s) for s in sources for d in [read_json(s)] if keep(d)]
    if not found:
        raise ValueError(f"no run among {sources}")
    return min(found, key=lambda x: x[0])[1]


S10_DEFAULTS = _defaults_only(S10_CAMPAIGN)
S9_DEFAULTS = _defaults_only(S9_CAMPAIGN)
BOX_DEFAULTS = _defaults_only(BOX_CAMPAIGN)


def _ship_campaign_files() -> tuple[str, ...]:
    """The campaign's deep-flume ship runs (``ship_deep_dx<DX>/runs/case<C>_H<H>.json``), coarse to fine."""
    def key(path: Path):
        dx = float(re.search(r"ship_deep_dx([0-9.]+)", str(path)).group(1))
        return -dx, path.name
    return tuple(str(p.relative_to(ROOT)) for p in sorted(ROOT.glob(f"{CAMPAIGN}/ship_deep_dx*/runs/case*_H*.json"),
                                                          key=key))


SHIP_CAMPAIGN = _ship_campaign_files()
COMPENSATED_DRIFT = "0b42dc4"
"""The commit from which the fluid's drift keeps its positions' remainder (``State.x_lo``): a ship run before it
ran with each step's drift rounded to float32 (docs/validation/ballast.md)."""


def _commit_before_compensated_drift(commit: str | None) -> bool:
    """Whether ``commit`` came before :data:`COMPENSATED_DRIFT` (no commit: before)."""
    if not commit:
        return True
    import subprocess
    after = subprocess.run(["git", "-C", str(ROOT), "merge-base", "--is-ancestor", COMPENSATED_DRIFT, str(commit)],
                           capture_output=True)
    return after.returncode != 0


def _drift_words(source: str) -> str:
    """How a ship run's drift was: "" (compensated throughout), " (before the compensated drift)", or, for a
    run resumed from a checkpoint across the change, from when it was compensated."""
    prov = _provenance_block(source) or {}
    ck = prov.get("checkpoint") or {}
    started = (ck.get("started") or {}).get("commit")
    if _commit_before_compensated_drift(prov.get("commit")):
        return " (before the compensated drift)"
    if started and _commit_before_compensated_drift(started):
        return f" (the compensated drift from t = {float(ck.get('resumed_from') or 0):g} s)"
    return ""


@table("ship_deep_flume_study", *DEEP_STUDY_TABLES, *SHIP_CAMPAIGN)
def _ship_deep_flume_study(*sources):
    """Every deep-flume ship run, by case and H, coarse to fine: the GPU's (alone, or a batch member with its
    place in the batch) and the CPU campaign's, alone."""
    runs = []
    for source in sources:
        if source.endswith("ballast_table.csv"):
            folder = str(Path(source).parent)
            members = read_csv(source)
            for k, row in enumerate(members):
                run_json = f"{folder}/runs/case{row['case']}_H{float(row['H']):g}.json"
                card = _device_words(row["device"].split(" (batch")[0]) or row["device"]
                where = f"{card}, member {k} of {len(members)}" if "batch of" in row["device"] else f"{card}, alone"
                runs.append((row, run_json, where))
        else:
            row = read_json(source)["row"]
            runs.append((row, source, "CPU, alone" + _drift_words(source)))
    rows = []
    for row, run_json, where in sorted(runs, key=lambda r: (int(r[0]["case"]), float(r[0]["H"]), -float(r[0]["dx"]))):
        cap = row.get("capsized_at")
        rows.append([row["case"], f"{float(row['H']):g}", f"{float(row['dx']):g}", where,
                     f(row["max_roll_deg"], 1), "-" if cap in (None, "") else f(cap, 2),
                     *_ship_motion(run_json, row), row["health_failures"] or 0])
    return md(["case", "H (m)", "dx (m)", "run", "largest roll (deg)", "capsized at (s)", "heel 15-20 s (deg)",
               "roll amplitude 10-20 s (deg)", "level at 2 m, 15-20 s (m)", "failed outputs"], rows)


def _date_of(source: str, record: dict | None = None) -> str:
    """A result's date: its provenance's, else its record's, else the date in its folder's name."""
    prov = _provenance_block(source) or {}
    date = prov.get("date") or (record or {}).get("date")
    if not date:
        dated = re.search(r"\d{4}-\d{2}-\d{2}", source)
        date = dated.group(0) if dated else None
    return str(date)[:10] if date else "-"


def _device_of(source: str, record_device: str | None = None) -> str:
    """A result's device as its provenance gives it, else as the record does."""
    prov = _provenance_block(source) or {}
    return _device_words(prov.get("device")) or _device_words(record_device) or "-"


def _dates(sources) -> str:
    dates = sorted({_date_of(s) for s in sources} - {"-"})
    return "-" if not dates else dates[0] if len(dates) == 1 else f"{dates[0]} to {dates[-1]}"


def _seconds_once_per_batch(rows: list[dict]) -> tuple[float, int]:
    """(the wall seconds of a sweep's launches, their number): a batch's members each record the whole
    batch's wall time, so a batch counts once."""
    seen, total, launches = set(), 0.0, 0
    for r in rows:
        if "batch of" in str(r["device"]):
            key = (r["device"], r["wall_seconds"])
            if key in seen:
                continue
            seen.add(key)
        total += float(r["wall_seconds"])
        launches += 1
    return total, launches


def _sweep_time(rows: list[dict]) -> str:
    total, launches = _seconds_once_per_batch(rows)
    runs = f"{len(rows)} run" + ("s" if len(rows) != 1 else "")
    batches = f" in {launches} batch" + ("es" if launches != 1 else "")
    return f"{n(total)} ({runs}" + (batches + ")" if launches != len(rows) else ")")


def _resolutions(count: int) -> str:
    """The last cell of a case's finest row: how many resolutions it has, against issue 25's three."""
    if count >= RESOLUTIONS_WANTED:
        return f"{count} resolutions"
    return f"{count} of {RESOLUTIONS_WANTED} resolutions run"


def _case_rows(label: str, rows: list[list]) -> list[list]:
    """A case's rows (each [dx, headline, failed, time, device, date], coarse to fine): the case's name on
    its first row, its number of distinct dx on its finest; a case with no run yet gets one row saying so."""
    if not rows:
        return [[label, "-", "no run yet", "-", "-", "-", "-", _resolutions(0)]]
    count = len({r[0] for r in rows})
    return [[label if k == 0 else ""] + r + [_resolutions(count) if k == len(rows) - 1 else ""]
            for k, r in enumerate(rows)]


def _failed_total(failures: dict | None) -> str:
    return n(sum((failures or {}).values()))


def _summary_spheric10(sources) -> list[list]:
    rows = []
    for source in sources:
        d = read_json(source)
        imp = d["comparison"]["impacts"]
        first = imp[0]
        rows.append([f"{d['dx']:g}",
                     f"first peak {pct(first['peak_sim'] / first['peak_measured'] - 1)} ({first['peak_sim'] / 1e3:.2f} "
                     f"kPa filtered against {first['peak_measured'] / 1e3:.2f}); impact times within "
                     f"{max(abs(i['dt']) for i in imp):.3f} s",
                     _failed_total(d["health"]["failures"]), n(d["wall_s"]), _device_of(source, d.get("device")),
                     _date_of(source, d)])
    return _case_rows("SPHERIC 10, sensor 1", rows)


def _summary_spheric9(sources) -> list[list]:
    by_liquid: dict[str, list] = {liquid: [] for liquid in S9_LIQUIDS}
    for source in sources:
        r = read_json(source)["run"]
        by_liquid.setdefault(r["liquid"], []).append((r["dx"], source, r))
    out = []
    for liquid, runs in by_liquid.items():
        rows = []
        for dx, source, r in sorted(runs, key=lambda x: -x[0]):
            rows.append([f"{dx:g}", f"amplitude {pct(r['amplitude_error'])}; roll reduction "
                         f"{pct(r['reduction'], 1, signed=False)} against "
                         f"{pct(r['reduction_measured'], 1, signed=False)} measured (0-{r['t_end']:g} s)",
                         _failed_total((r.get("health") or {}).get("failures")), n(r["wall_seconds"]),
                         _device_of(source, r.get("device")), _date_of(source)])
        out += _case_rows(f"SPHERIC 9, {liquid}", rows)
    return out


def _by_motion(run: dict) -> dict[str, dict]:
    return {r["motion"]: r for r in run["rows"]}


def _summary_boxes(sources) -> list[list]:
    runs = {"ren": [], "hadzic": []}
    for source in sources:
        d = read_json(source)
        run = _box_runs(d)[0]
        runs.setdefault(d["experiment"], []).append((run["dx"], source, d, run))
    out = []
    for experiment, label, motions in (("ren", "Ren (2015) box", ("surge", "heave", "roll")),
                                       ("hadzic", "Hadzic (2005) box", ("heave", "roll", "sway"))):
        rows = []
        for dx, source, d, run in sorted(runs.get(experiment, []), key=lambda x: -x[0]):
            m = _by_motion(run)
            names = " / ".join(motions)
            errors = " / ".join(f"{m[x]['error']:.2f}" for x in motions)
            if experiment == "ren":
                words = (f"{names}: first harmonic {' / '.join(f(m[x].get('amplitude_ratio'), 2) for x in motions)} "
                         f"x measured, normalised rms error {errors}; drift {m['surge']['drift_sim']:.2f} m against "
                         f"{m['surge']['drift_measured']:.2f}")
            else:
                words = (f"{names}: normalised rms error {errors}, rms ratio "
                         f"{' / '.join(f(m[x]['rms_ratio'], 2) for x in motions)}")
            rows.append([f"{dx:g}", words, _failed_total(run["health"]["failures"]), n(run["wall_s"]),
                         _device_of(source, run.get("device")), _date_of(source, d)])
        out += _case_rows(label, rows)
    return out


def _summary_waves(sources) -> list[list]:
    out = []
    for experiment, label in (("ciemito", "CIEMito piston waves"), ("hadzic", "Hadzic flap chirp (no box)")):
        rows = []
        found = [(d["dx"], s, d) for s in sources for d in [read_json(s)] if d["experiment"] == experiment]
        for dx, source, d in sorted(found, key=lambda x: -x[0]):
            g = d["gauges"]
            names = " / ".join(x["gauge"] for x in g)
            ratio = (f"height {_gauges(d, 'height_ratio', 2)} x measured" if all("height_ratio" in x for x in g)
                     else f"rms ratio {_gauges(d, 'rms_ratio', 2)}")
            scheme = "" if _is_default(d) else " (wave scheme)" if d["physics"] == WAVE_SCHEME else \
                f" ({physics_words(d['physics'])})"
            rows.append([f"{dx:g}", f"{names}: {ratio}, normalised rms error {_gauges(d, 'error', 2)}{scheme}",
                         _failed_total(d["health_failures"]) if "health_failures" in d else "not counted",
                         n(d["wall_s"]), _device_of(source, d.get("device")), _date_of(source, d)])
        out += _case_rows(label, rows)
    return out


WAVE_SCHEME = {"kernel": "wendland_c2", "h_factor": 2.0, "alpha": 0.0}   # warpsph.cases.waves.scheme
SLOSH_OMEGAS = ("2", "4", "8")   # rad/s: issue 25's convergence points of the sloshing tank


def _summary_sloshing(sweeps: list[tuple[tuple[str, ...], list[dict]]]) -> list[list]:
    """``sweeps``: (the files, their rows) of each sweep, coarse to fine."""
    rows, coarser = [], []
    for files, sweep in sweeps:
        dx = float(sweep[0]["dx"])
        by_omega = {f"{float(r['omega']):g}": r for r in sweep}
        before = next((c for c in reversed(coarser) if c[0] > dx), None)
        parts = []
        for w in SLOSH_OMEGAS:
            r = by_omega.get(w)
            if r is None:
                continue
            a1 = float(r["amplitude_1"])
            change = ""
            if before and w in before[1]:
                change = f" ({pct(a1 / float(before[1][w]['amplitude_1']) - 1, 1)} from dx {before[0]:g})"
            parts.append(f"omega {w}: A1 {a1:.3f} N m{change}, alpha1 {deg(r['phase_lag_1']):.1f} deg")
        cross = crossing_90(sweep)
        omegas = sorted(float(r["omega"]) for r in sweep)
        if cross is not None:
            parts.append(f"alpha1 = 90 deg at {cross:.2f} rad/s")
        elif len(omegas) == 1:
            parts.append("one omega run: no 90 deg crossing to read yet")
        else:
            parts.append(f"alpha1 does not cross 90 deg from omega {omegas[0]:g} to {omegas[-1]:g}")
        rows.append([f"{dx:g}", "; ".join(parts), n(sum(int(r["health_failures"] or 0) for r in sweep)),
                     _sweep_time(sweep), _device_of(files[0], sweep[0]["device"]), _dates(files)])
        coarser.append((dx, by_omega))
    return _case_rows("Sloshing tank (no measurement: the paper's words)", rows)


def _summary_ship(studies: list[tuple[tuple[str, ...], list[dict]]]) -> list[list]:
    """``studies``: (the files, the runs' rows) of each deep-flume study, coarse to fine."""
    rows = []
    for files, ships in studies:
        dx = float(ships[0]["dx"])
        capsized = sorted((x for x in ships if x["capsized_at"] not in (None, "")),
                          key=lambda x: float(x["capsized_at"]))
        upright = [x for x in ships if x["capsized_at"] in (None, "")]
        words = [f"{len(ships)} run" + ("s" if len(ships) != 1 else "") + f" of {float(ships[0]['t_end']):g} s"]
        words.append("capsized: " + ", ".join(f"case {x['case']} H {float(x['H']):g} at {float(x['capsized_at']):.2f} s"
                                                for x in capsized) if capsized else "none capsized")
        if upright:
            top = max(upright, key=lambda x: float(x["max_roll_deg"]))
            words.append(f"largest roll of the others {float(top['max_roll_deg']):.1f} deg (case {top['case']} "
                         f"H {float(top['H']):g})")
        if "batch of" in str(ships[0].get("device", "")):
            words.append(BATCH_CAVEAT)
        rows.append([f"{dx:g}", "; ".join(words), n(sum(int(x["health_failures"] or 0) for x in ships)),
                     _sweep_time(ships), _device_of(files[0], ships[0]["device"]), _dates(files)])
    return _case_rows("Ballast ship, deep flume (against the paper's statements)", rows)


def _ship_studies(deep_csvs: tuple[str, ...], campaign: tuple[str, ...]) -> list[tuple[tuple[str, ...], list[dict]]]:
    """The deep-flume studies, coarse to fine: the GPUs' tables, then the campaign's runs by dx."""
    studies = [((x,), read_csv(x)) for x in deep_csvs]
    by_dx: dict[float, list] = {}
    for source in campaign:
        row = read_json(source)["row"]
        by_dx.setdefault(float(row["dx"]), []).append((source, row))
    for dx in sorted(by_dx, reverse=True):
        files, rows = zip(*by_dx[dx])
        studies.append((tuple(files), list(rows)))
    return sorted(studies, key=lambda s: -float(s[1][0]["dx"]))


def _sloshing_sweeps(csvs: tuple[str, ...], campaign: tuple[str, ...]) -> list[tuple[tuple[str, ...], list[dict]]]:
    """The sloshing sweeps, coarse to fine: each CSV, then the campaign's per-omega runs as one sweep."""
    sweeps = [((s,), _sweep(s)) for s in csvs]
    if campaign:
        sweeps.append((campaign, sorted((read_json(s) for s in campaign), key=lambda r: float(r["omega"]))))
    return sorted(sweeps, key=lambda s: -float(s[1][0]["dx"]))


SUMMARY_GROUPS = {"spheric10": S10_DEFAULTS, "spheric9": S9_DEFAULTS, "boxes": BOX_DEFAULTS, "waves": WAVE_RUNS,
                  "sloshing": (SWEEP_CPU_006, SWEEP_CPU_004, SWEEP_GPU, SWEEP_GPU_0015),
                  "sloshing_campaign": SLOSH_CAMPAIGN,
                  "ship": DEEP_GPUS, "ship_campaign": SHIP_CAMPAIGN}


@table("convergence_summary", *(s for group in SUMMARY_GROUPS.values() for s in group))
def _convergence_summary(*sources):
    """Each case's headline errors at every resolution run with its defaults, coarse to fine."""
    groups, k = {}, 0
    for name, group in SUMMARY_GROUPS.items():
        groups[name], k = sources[k:k + len(group)], k + len(group)
    rows = (_summary_spheric10(groups["spheric10"]) + _summary_spheric9(groups["spheric9"])
            + _summary_boxes(groups["boxes"]) + _summary_waves(groups["waves"])
            + _summary_sloshing(_sloshing_sweeps(groups["sloshing"], groups["sloshing_campaign"]))
            + _summary_ship(_ship_studies(groups["ship"], groups["ship_campaign"])))
    return md(["case", "dx (m)", "headline errors", "failed outputs (summed over the checks)", "run time (s)",
               "device", "date", "resolutions"], rows)


# ---------------------------------------------------------------------------------- README.md: best and worst

def _run_words(source: str, dx: float) -> str:
    prov = _provenance_block(source) or {}
    device = _device_words(prov.get("device")) or "cpu"
    device = "CPU" if device.startswith("cpu") else device
    date = prov.get("date") or re.search(r"\d{4}-\d{2}-\d{2}", source).group(0)   # else the folder's date
    return f"dx {dx:g} m, {device}, {str(date)[:10]}"


def _error_words(name: str, row: dict, ratio_key: str, ratio_words: str) -> str:
    """A motion's or gauge's errors in words: the normalised rms error, then the first harmonic's
    ratio and phase where the signal has one, else the rms ratio."""
    text = f"{name}: normalised rms error {row['error']:.2f}"
    if row.get(ratio_key) is not None:
        return text + f", {ratio_words} {row[ratio_key]:.2f} x measured, {row['phase_deg']:+.0f} deg"
    return text + f", rms ratio {row['rms_ratio']:.2f}"


def _experiment_is(name: str):
    return lambda d: d.get("experiment") == name


def _water(d: dict) -> bool:
    return (d.get("runs") or [d.get("run")])[0]["liquid"] == "water"


def _finest_study(studies):
    """The finest dx's study of (files, rows) pairs; of two at one dx, the one with more runs."""
    return min(studies, key=lambda s: (float(s[1][0]["dx"]), -len(s[1])))


# each case's finest run with its defaults (the campaign's files as they land; the waves: the wave scheme's)
S10_FINEST = _finest(S10_DEFAULTS)
S9_FINEST = _finest(S9_DEFAULTS, _water)
REN_FINEST = _finest(BOX_DEFAULTS, _experiment_is("ren"))
HADZIC_BOX_FINEST = _finest(BOX_DEFAULTS, _experiment_is("hadzic"))
CIEMITO_FINEST = _finest(WAVE_RUNS, _experiment_is("ciemito"))
HADZIC_WAVES_FINEST = _finest(WAVE_RUNS, _experiment_is("hadzic"))
SHIP_STUDIES = _ship_studies(DEEP_GPUS, SHIP_CAMPAIGN)
SHIP_FINEST = _finest_study(SHIP_STUDIES)[0] if SHIP_STUDIES else ()


@table("best_and_worst", S10_FINEST, S9_EMPTY, S9_FINEST, REN_FINEST, HADZIC_BOX_FINEST, CIEMITO_FINEST,
       HADZIC_WAVES_FINEST, SWEEP_CPU_006, SWEEP_CPU_004, SWEEP_GPU, SWEEP_GPU_0015, *SHIP_FINEST)
def _best_and_worst(s10, s9_empty, s9, ren, hadzic_box, ciemito, hadzic_waves, slosh006, slosh004, slosh002,
                    slosh0015, *ship):
    rows = []
    d = read_json(s10)
    imp = d["comparison"]["impacts"]
    b = d["comparison"]["between"]
    worst_peak = max(imp, key=lambda i: abs(i["peak_sim"] / i["peak_measured"] - 1))
    rows.append(["SPHERIC 10, sensor 1", _run_words(s10, d["dx"]),
                 f"the 4 impacts' times within {max(abs(i['dt']) for i in imp):.3f} s; first plateau "
                 f"{pct(imp[0]['plateau_sim'] / imp[0]['plateau_measured'] - 1)}",
                 f"peaks {pct(min(i['peak_sim'] / i['peak_measured'] - 1 for i in imp))} to "
                 f"{pct(max(i['peak_sim'] / i['peak_measured'] - 1 for i in imp))} (impact {worst_peak['impact']} "
                 f"worst); later plateaus {pct(min(i['plateau_sim'] / i['plateau_measured'] - 1 for i in imp[1:]))} to "
                 f"{pct(max(i['plateau_sim'] / i['plateau_measured'] - 1 for i in imp[1:]))}; between impacts "
                 f"normalised rms error {b['between_rms'] / b['between_measured_rms']:.2f}"])
    e, d9 = read_json(s9_empty), read_json(s9)
    r = (d9.get("runs") or [d9.get("run")])[0]
    rows.append(["SPHERIC 9, roll", _run_words(s9, r["dx"]),
                 f"mechanics alone (empty tank, 0-{e['t_end']:g} s): normalised rms error "
                 f"{pct(e['rms_relative'], 1, signed=False)}, amplitude {pct(e['amplitude_error'], 1)}",
                 f"with water (0-{r['t_end']:g} s): amplitude {pct(r['amplitude_error'])}, normalised rms error "
                 f"{pct(r['rms_relative'], 1, signed=False)}; roll reduction {pct(r['reduction'], 1, signed=False)} "
                 f"against {pct(r['reduction_measured'], 1, signed=False)}"])
    for source, label in ((ren, "Ren (2015) box"), (hadzic_box, "Hadzic (2005) box")):
        d = read_json(source)
        run = _box_runs(d)[0]
        motions = [m for m in run["rows"] if m["motion"] in ("surge", "sway", "heave", "roll")]
        best, worst = min(motions, key=lambda m: m["error"]), max(motions, key=lambda m: m["error"])

        def words(m):
            return _error_words(m["motion"], m, "amplitude_ratio", "first harmonic")
        extra = (f"; drift {run['rows'][0]['drift_sim']:.2f} m against {run['rows'][0]['drift_measured']:.2f}"
                 if "drift_sim" in run["rows"][0] and d["experiment"] == "ren" else "")
        rows.append([label, _run_words(source, run["dx"]), words(best), words(worst) + extra])
    for source, label in ((ciemito, "CIEMito piston waves"), (hadzic_waves, "Hadzic flap chirp (no box)")):
        d = read_json(source)
        gauges = d["gauges"]
        best, worst = min(gauges, key=lambda g: g["error"]), max(gauges, key=lambda g: g["error"])

        def words(g):
            return _error_words(g["gauge"], g, "height_ratio", "height")
        rows.append([label, _run_words(source, d["dx"]), words(best), words(worst)])
    sweeps = [_sweep(x) for x in (slosh006, slosh004, slosh002, slosh0015)]
    gpu = sweeps[2]   # the finest whole sweep
    low = min(gpu, key=lambda r: float(r["relative_residual_1"]))
    fails = sum(int(r["health_failures"] or 0) for r in gpu)
    rows.append(["Sloshing tank (no measured series here: against the paper's words)", _run_words(slosh002, 0.002),
                 f"eq. 17 residual {float(low['relative_residual_1']):.2f} at omega {float(low['omega']):g}; "
                 "B > A2 from 6.25 to 9.5 rad/s as the paper says",
                 "alpha1 = 90 deg at " + " / ".join(f"{crossing_90(x):.2f}" for x in sweeps)
                 + " rad/s at dx " + " / ".join(f"{float(x[0]['dx']):g}" for x in sweeps)
                 + f" (the finest from {len(sweeps[-1])} frequencies around it): the last two "
                 f"{abs(crossing_90(sweeps[-1]) - crossing_90(sweeps[-2])):.2f} rad/s apart; "
                 f"{fails} failed outputs at dx {float(gpu[0]['dx']):g}"])
    if not ship:
        rows.append(["Ballast ship, deep flume (against the paper's statements, ballast.md)", "no valid run yet",
                     "-", "the batched GPU studies (dx 0.02, 0.014) ran with damping zones that damped every member "
                     "after the first (superseded); the CPU campaign's unbatched runs are queued"])
        return md(["case", "finest run here", "best quantity", "worst quantity"], rows)
    ships = read_csv(ship[0]) if ship[0].endswith(".csv") else [read_json(x)["row"] for x in ship]
    capsized = [x for x in ships if x["capsized_at"] not in (None, "")]
    worst_ship = max(ships, key=lambda x: int(x["health_failures"] or 0))
    resolutions = len({float(x[1][0]["dx"]) for x in SHIP_STUDIES})
    rows.append(["Ballast ship, deep flume (against the paper's statements, ballast.md)",
                 _run_words(ship[0], float(ships[0]["dx"])),
                 "; ".join(f"case {x['case']} H {float(x['H']):g} capsizes at {float(x['capsized_at']):.2f} s"
                           for x in capsized) or "none capsizes",
                 ("not converged (one dx)" if resolutions == 1 else f"{resolutions} dx run (the convergence table)")
                 + (f"; {BATCH_CAVEAT}" if "batch of" in str(ships[0].get("device", "")) else "")
                 + f"; case {worst_ship['case']} H {float(worst_ship['H']):g}: "
                 f"{worst_ship['health_failures']} failed outputs ({checks(worst_ship['health_checks'])})"])
    return md(["case", "finest run here", "best quantity", "worst quantity"], rows)



# ---------------------------------------------------------------------------------- waves.md: flumes

FLUME_PAPER = (f"{RESULTS}/waves_flume_cpu_2026-12-21/flume_paper_dx0.02.json",
               f"{RESULTS}/waves_flume_cpu_2026-12-21/flume_paper_dx0.01.json",
               f"{RESULTS}/waves_cpu_2026-12-22/flume_paper_dx0.04_0.03.json",
               f"{RESULTS}/waves_flume_cpu_2026-12-21/flume_paper_dx0.02_wendland_h1.5_alpha0.json")


def _scheme(physics: dict) -> str:
    """The scheme a waves_decay row ran ({} is the package's default)."""
    kernel = {"wendland_c2": "Wendland C2", "cubic_spline": "cubic spline"}[physics.get("kernel", "cubic_spline")]
    h = physics.get("h_factor", 1.5 if physics.get("kernel") == "wendland_c2" else 1.3)
    return f"{kernel}, h = {h:g} dx, alpha = {physics.get('alpha', 0.01):g}"


def _flume_table(sources, probes: str) -> str:
    rows = []
    for source in sources:
        for r in read_json(source):
            p = r["probes"]
            rows.append([r["variant"], _scheme(r["physics"]), f"{r['dx']:g}, {r['layers']:.1f}", n(r["fluid"]),
                         f"{r['c0']:.1f}", ", ".join(f"{x['ratio']:.3f}" for x in p),
                         ", ".join(f"{x['ratio1']:.3f}" for x in p), ", ".join(str(x["periods"]) for x in p),
                         f(r.get("height_decay_per_m"), 3, signed=True), n(r["steps"]), n(r["wall_s"])])
    return md(["variant", "scheme", "dx (m), layers", "fluid", "c0 (m/s)", f"H / H_linear at {probes}",
               "first harmonic 2 a1 / H_linear", "periods averaged", "d ln H / dx (1/m)", "steps", "CPU s"], rows)


@table("flume_paper_heights", *FLUME_PAPER)
def _flume_paper(*sources):
    return _flume_table(sources, "1, 2, 3 m")


@table("flume_coarse_heights",
       *(f"{RESULTS}/waves_cpu_2026-12-16/flume_coarse_dx{dx}.json" for dx in ("0.04", "0.03", "0.02")))
def _flume_coarse(*sources):
    return _flume_table(sources, "0.5, 1.0, 1.5 m")


W16 = f"{RESULTS}/waves_cpu_2026-12-16"
W22 = f"{RESULTS}/waves_cpu_2026-12-22"


def _second_order(source: str) -> str:
    rows = []
    for r in read_json(source):
        rows.append(["Madsen's second order" if r["second_order"] else "linear (sinusoidal)",
                     " ".join(f"{1e3 * a:.2f}" for a in r["a2"]), f(1e3 * r["a2_mean"], 2),
                     f(r["a2_spread_over_mean"], 2), f(1e3 * r["a2_bound"], 2),
                     ("0 (cancelled by the paddle)" if r["second_order"] else f(1e3 * r["a2_free_theory"], 2))
                     if "a2_free_theory" in r else "-", n(r["steps"]), n(r["wall_s"])])
    return md(["paddle", "a2 at the 8 probes (mm)", "mean (mm)", "(max - min) / mean", "bound, Stokes (mm)",
               "free, theory (mm)", "steps", "CPU s"], rows)


@table("second_order_kh1.04", f"{W16}/second_order_piston_h0.2_T1_dx0.02_wendland_h2_alpha0.json")
def _second_order_104(source):
    return _second_order(source)


@table("second_order_kh0.64", f"{W22}/second_order_piston_h0.2_T1.5_dx0.02_wendland_h2_alpha0.json")
def _second_order_064(source):
    return _second_order(source)


@table("reflection_piston", f"{W16}/reflection_piston_h0.2_T0.8_dx0.02_wendland_h2_alpha0.json",
       f"{W16}/reflection_piston_h0.2_T0.8_dx0.02_wendland_h2_alpha0_bare.json")
def _reflection(*sources):
    rows = []
    for source in sources:
        for r in read_json(source):
            end = (f"damping zone {r['damping_length'] / r['wavelength']:.1f} L, {r['damping_rate']:g} 1/s"
                   if r["damping_length"] > 0 else "bare wall (reference)")
            rows.append([end, n(r["fluid"]), f(1e3 * r["incident"], 2), f(1e3 * r["reflected"], 2), f(r["K_R"], 3),
                         f(r["incident_height_ratio"], 3), f(r["conditioning"], 2), n(r["steps"]), n(r["wall_s"])])
    return md(["end", "fluid", "a_I (mm)", "a_R (mm)", "K_R", "2 a_I / H_linear", "conditioning", "steps", "CPU s"],
              rows)


@table("standing_wave_variants", f"{W16}/standing_dx0.04.json", f"{W16}/standing_dx0.03_0.02.json",
       f"{W16}/standing_dx0.03_10s.json")
def _standing(*sources):
    rows = []
    for source in sources:
        runs = read_json(source)
        water = max(r.get("laminar", 0.0) for r in runs)   # a mu = 0 variant's own laminar rate is 0
        for r in runs:
            name = r["variant"] + (f" ({r['t_end']:g} s)" if r["t_end"] != 3.0 else "")
            if "gamma" not in r:   # stopped by a health check
                rows.append([name, f"{r['dx']:g}", "stopped: " + r["failed"].split(";")[0]] + [""] * 6)
                continue
            rows.append([name, f"{r['dx']:g}", f(r["gamma"]), f(r["gamma_mode1"]), f"{r['gamma'] / water:.0f}",
                         pct(r["omega_error"], 1), f(r["noise_ke_fraction"] * r["ke_final"] / r["ke_start"], 3),
                         n(r["steps"]), n(r["wall_s"])])
    return md(["variant (change from the default)", "dx (m)", "gamma (1/s)", "gamma_mode1 (1/s)", "gamma / laminar",
               "w error", "noise / E0", "steps", "CPU s"], rows)


# ---------------------------------------------------------------------------------- the tool

def generate(name: str) -> str:
    """The body of table ``name``: the table, then its source line."""
    t = TABLES[name]
    return t.render(*t.sources).rstrip("\n") + "\n\n" + source_line(t.sources) + "\n"


def doc_tables(text: str) -> list[tuple[str, str]]:
    """(name, body) of each marked table in a doc's text."""
    return [(m.group("name"), m.group("body")) for m in MARKER.finditer(text)]


def rewrite(text: str, bodies: dict[str, str]) -> str:
    def replace(m):
        name = m.group("name")
        body = bodies.get(name, m.group("body"))
        return f"<!-- table:{name} -->\n{body}<!-- /table -->"
    return MARKER.sub(replace, text)


def check_text(doc: str, text: str, *, marks: dict[str, str] | None = None) -> tuple[list[str], str]:
    """(what is wrong, the text rewritten) of one doc: tables that differ, unknown names, superseded sources."""
    marks = superseded() if marks is None else marks
    out, bodies = [], {}
    for name, body in doc_tables(text):
        if name not in TABLES:
            out.append(f"{doc}: table {name!r} is not in the registry")
            continue
        bad = False
        for source in TABLES[name].sources:
            if not path_of(source).exists():
                out.append(f"{doc}: table {name!r} reads {source}, which does not exist")
                bad = True
                continue
            why = superseded_reason(source, marks)
            if why:
                out.append(f"{doc}: table {name!r} cites {source}, superseded: {why}")
                bad = True
        if bad:
            continue
        bodies[name] = generate(name)
        if bodies[name] != body:
            out.append(f"{doc}: table {name!r} differs from what its files give")
    return out, rewrite(text, bodies)


def problems(*, docs=DOCS) -> tuple[list[str], dict[str, str]]:
    """(what is wrong in the docs, the new text of each doc)."""
    marks = superseded()
    out, texts = [], {}
    for doc in docs:
        found, texts[doc] = check_text(doc, path_of(doc).read_text(), marks=marks)
        out += found
    return out, texts


HAND = re.compile(r"^<!-- hand: .+ -->$")
"""The line before a table written by hand: why it is not generated (not results, no raw file, superseded...)."""


def hand_tables(*, docs=DOCS, explained: bool = False) -> list[str]:
    """'doc:line: header' of each markdown table (a header line and its |---| row) outside the markers;
    ``explained`` False: only those without a ``<!-- hand: why -->`` line right before them."""
    out = []
    for doc in docs:
        text = path_of(doc).read_text()
        spans = [(m.start(), m.end()) for m in MARKER.finditer(text)]
        lines = text.splitlines(keepends=True)
        pos = 0
        for number, line in enumerate(lines, 1):
            starts = (line.startswith("|") and number < len(lines) and lines[number].startswith("|-")
                      and (number == 1 or not lines[number - 2].startswith("|")))
            if starts and not any(a <= pos < b for a, b in spans):
                said = number > 1 and HAND.match(lines[number - 2].strip())
                if explained or not said:
                    out.append(f"{doc}:{number}: {line.strip()[:100]}")
            pos += len(line)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="rewrite nothing; exit 1 listing what differs")
    ap.add_argument("--list", action="store_true", help="print each table's name and the files it reads")
    ap.add_argument("--hand", action="store_true", help="list the docs' tables that are neither generated nor "
                    "say why not (a <!-- hand: why --> line before them); --hand --all: every hand-written table")
    ap.add_argument("--all", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--show", metavar="NAME", help="print one table as generated")
    args = ap.parse_args(argv)
    if args.list:
        for t in TABLES.values():
            print(f"{t.name}: {', '.join(t.sources)}")
        return 0
    if args.hand:
        found = hand_tables(explained=args.all)
        print("\n".join(found))
        return 1 if found and not args.all else 0
    if args.show:
        print(generate(args.show), end="")
        return 0
    found, texts = problems()
    if args.check:
        print("\n".join(found) if found else f"all {sum(len(doc_tables(path_of(d).read_text())) for d in DOCS)} "
              "generated tables match their files")
        return 1 if found else 0
    for doc, text in texts.items():
        if text != path_of(doc).read_text():
            path_of(doc).write_text(text)
            print(f"rewrote {doc}")
    left = [p for p in found if "differs" not in p]
    print("\n".join(left))
    return 1 if left else 0


if __name__ == "__main__":
    sys.exit(main())
