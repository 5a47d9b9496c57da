"""The GPU path's equivalence checks, in one device call: CUDA graphs, tiled neighbour passes, cell
reordering and the rigid-body coupling give the same series as the plain path (and as the CPU).

The CPU test suite never runs CUDA graphs, the tiled passes on a GPU, or the reordering that is on
by default on CUDA. Run this after any change to the kernels, the solver or the run loop:

    python benchmarks/check_gpu.py --device cuda:0 --out docs/results/<date-device>/check_gpu.json

Each check runs one short scene several ways and compares every series with the reference way:
- ``graph``: CUDA graphs on against off (same kernels, same order: bit-identical expected);
- ``tiled``: tiled against one-thread-per-particle passes (sums in another order: rounding);
- ``reorder``: fluid sorted by cell every few steps, one reorder landing right before an output,
  against no reordering (rounding; before the reorder fix an output after a reorder mixed indices);
- ``cpu``: the CUDA run against the CPU run (float32 on both; rounding grown over the run).
"Rounding" is judged against each series' own scale: the largest difference over the run, divided
by the series' largest magnitude (a force's components by the force's), must stay below the
scene's tolerance (``TOL``: about three times what the CPU alone gives between two orders of its
sums; ``--tol`` overrides); the table prints it.

Short runs hide a defect that grows: on 2026-12-22 graph replays read a second hash grid's cells
and halved the tank's resonant moment over 5 periods, while these short rows differed by 1e-3. So
the resonant rows come first: long runs on the GPU's default path (graphs, tiles, reordering) and
with graphs off, each measured as its study measures it and compared with the same run on the CPU
(run at the same time in processes of their own on the host's cores):

- ``sloshing``: the paper's tank at omega = 4 rad/s (the 90-degree phase crossing), dx = 0.004 m,
  5 periods: A1 and alpha1 of eq. 17 after the first period. Round-off alone moves one run's A1
  by 2.8 % (sd on the CPU) to 3.8 % (on an H100) and alpha1 by about 1 deg
  (``benchmarks/resonant_ensemble.py``, docs/results/gpu_h100_2026-12-22_graph_fix), so one run
  is judged against one CPU run within two sd of their difference (10 %, 3 deg), and the
  ``ensemble`` row judges the means of the six ways of each device within 2 % and 1 deg, and
  within two standard errors (the defect moved A1 by -56 %);
- ``ship``: the ballast ship, case 1, H = 0.625 m (GM < 0), in the deep flume's calm water, dx = 0.04 m
  (thickened walls), released heeled by 3 deg: the roll at 3 s (5 %) and the capsize time (0.15 s),
  a growth its start sets, not noise. Round-off alone on the CPU (with and without reordering): 28.20
  and 28.01 deg, 3.919 and 3.938 s. (Until 2026-12-25 this row was case 2 at H = 0.375 m in waves, a
  ship that rolled 0.1 deg rms: an H200 differed from the CPU by 24 %, graphs on or off; too small a
  roll to judge.);
- ``box``: the Ren (2015) box, dx = 0.04 m, the record's 9 s: the heave's first harmonic at the
  wave period over 1.91..8.98 s, 5 %.
A chaotic impact force would need another measure; none is in these rows. Then a Warp-only row,
``warp_grid_static``, shows whether the Warp in use still has the shared static descriptor (a graph
replay after another grid's build); it is reported, not failed: warpsph guards against it.

Exit status 1 when a check fails. Prints a table; ``--out`` writes the raw numbers as JSON.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import sys
import time

import numpy as np

import warpsph as ws

SKIP = {"t", "steps", "dt", "min_stable_dt"}


VECTOR = (".fx", ".fy", ".fz")
"""Components of one force: judged against the force's largest component, so that a component near
zero (the out-of-plane force of a symmetric 3D tank) is not judged against its own round-off."""


def _scale_key(key: str) -> str:
    return key[:-3] if key.endswith(VECTOR) else key


def compare(ref, other) -> tuple[float, str]:
    """Largest relative difference over the common series (scaled by each series' magnitude, the
    components of a force by the force's), and the series where it is."""
    n = min(len(ref.times), len(other.times))
    series = {}
    for key, a in ref.series.items():
        if key in SKIP or key not in other.series:
            continue
        a = np.asarray(a[:n], float)
        b = np.asarray(other.series[key][:n], float)
        ok = np.isfinite(a) & np.isfinite(b)
        if ok.any():
            series[key] = (a[ok], b[ok])
    scales: dict[str, float] = {}
    for key, (a, _) in series.items():
        k = _scale_key(key)
        scales[k] = max(scales.get(k, 0.0), float(np.max(np.abs(a))))
    worst, where = 0.0, ""
    for key, (a, b) in series.items():
        d = float(np.max(np.abs(a - b))) / max(scales[_scale_key(key)], 1e-30)
        if d > worst:
            worst, where = d, key
    return worst, where


TOL = {"sloshing": 1e-3, "ballast": 2e-2, "dam_break_3d": 1e-3}
"""The rounding tolerance of each short scene: about three times what the CPU alone gives between two
orders of its sums (reordered every 37 steps against never), measured on 2026-12-22 with this
module's compare: sloshing 2.6e-4 (moment), ballast 5.6e-3 (hull.omega, the hull's angular velocity
in its first 470 steps, still small), the 3D dam break 1.5e-4 (max_expansion). ``--tol`` overrides."""


def scenes(quick: bool):
    dx_tank = 0.006 if quick else 0.004
    yield "sloshing", ws.scenes.sloshing_tank(4.0, dx=dx_tank), dict(t_end=0.2, output_dt=0.01)
    yield "ballast", ws.scenes.ballast_ship(case=2, H=0.5, dx=0.04, thicken_walls=True), dict(t_end=0.2, output_dt=0.02)
    yield "dam_break_3d", ws.scenes.dam_break(resolution=8, dim=3), dict(t_end=0.1, output_dt=0.01)


def _sloshing_measure(res, scene):
    from warpsph.analysis.sloshing import fit_moment

    fit = fit_moment(res.times, res.series["moment"], scene.params.omega, skip_periods=1.0)
    return {"A1": fit.amplitude, "alpha1_deg": math.degrees(fit.phase_lag)}


SHIP_T_END = 4.0
"""The heeled ship's run (s): it capsizes at about 3.9 s at dx 0.04."""


def _ship_measure(res, scene):
    """The roll at 3 s (deg) of a negative-GM ship released heeled in calm water, and its capsize time (s;
    the run's end when it stays up): a growth the start sets, not noise."""
    t = np.asarray(res.times)
    roll = np.degrees(np.asarray(res.series["roll"]))
    return {"roll_at_3s_deg": float(np.interp(3.0, t, roll)),
            "capsize_s": float(res.capsized_at) if res.capsized_at is not None else SHIP_T_END}


def _box_measure(res, scene):
    from warpsph.cases.waves.boxes import harmonic_fit

    t = np.asarray(res.times)
    w = (t >= 1.91) & (t <= 8.98)
    fit = harmonic_fit(t[w], np.asarray(res.series["heave"])[w], scene.params.period, harmonics=1)
    return {"heave_amplitude": fit["amplitude"], "heave_phase_deg": math.degrees(fit["phase"])}


RESONANT = {
    # name: (scene factory, run keywords, measure, {quantity: (kind, tolerance)})
    # one run against one run: two standard deviations of the difference of two single runs (the
    # ensembles of 2026-12-22, benchmarks/resonant_ensemble.py: A1 sd 0.205 N m on the CPU, 0.278 on
    # the H100; alpha1 0.95 and 1.16 deg); the 2 % target is judged on the ensembles' means
    "sloshing": (lambda: ws.scenes.sloshing_tank(4.0, dx=0.004), dict(t_end=5 * 2 * math.pi / 4.0,
                                                                      output_dt=2 * math.pi / 4.0 / 40),
                 _sloshing_measure, {"A1": ("rel", 0.10), "alpha1_deg": ("abs", 3.0)}),
    # round-off alone (the CPU with and without reordering, 2026-12-25): roll at 3 s 28.20 / 28.01 deg
    # (0.7 %), capsize 3.919 / 3.938 s; the tolerances are about seven times that, untested on a GPU
    "ship": (lambda: ws.scenes.ballast_ship(case=1, H=0.625, dx=0.04, thicken_walls=True, flume="deep", flap=False,
                                            heel=math.radians(3.0)),
             dict(t_end=SHIP_T_END, output_dt=0.02), _ship_measure,
             {"roll_at_3s_deg": ("rel", 0.05), "capsize_s": ("abs", 0.15)}),
    "box": (lambda: ws.scenes.ren2015_box_flume(0.04), dict(t_end=9.0, output_dt=0.02),
            _box_measure, {"heave_amplitude": ("rel", 0.05)}),
}


class _SecondGrid:
    """A frame writer that builds a hash grid of its own at every frame, as the health checks did
    before 2026-12-22 (``--with-defect``)."""

    def __init__(self, dt):
        self.dt = dt

    def open(self, scene, solver):
        import warp as wp

        self.grid = wp.HashGrid(*solver.model.grid_dims, device=solver.model.device)
        self.solver = solver

    def write(self, frame):
        self.grid.build(frame.state.x, self.solver.model.cell)

    def close(self):
        pass


def _resonant_run(name: str, device: str, extra: dict) -> dict:
    """One resonant run (in a worker process for the CPU): its measures, steps and wall time.
    ``extra["defect"]``: the defect of 2026-12-22 put back (a second grid built at every output,
    the launcher's guard off)."""
    import warp as wp

    from warpsph.runtime import launcher

    wp.config.quiet = True
    make, kw, measure, _ = RESONANT[name]
    scene = make()
    extra = dict(extra)
    guard = launcher.Launcher._launch
    if extra.pop("defect", False):
        def unguarded(self, n_pairs):
            if n_pairs not in self._graphs:
                with wp.ScopedCapture(device=self.device) as cap:
                    self._steps(n_pairs)
                self._graphs[n_pairs] = cap.graph
            wp.capture_launch(self._graphs[n_pairs])

        launcher.Launcher._launch = unguarded
        extra["writers"] = [_SecondGrid(kw["output_dt"])]
    start = time.perf_counter()
    try:
        res = ws.run(scene, device=device, health="count", **kw, **extra)
    finally:
        launcher.Launcher._launch = guard
    out = measure(res, scene)
    out.update(steps=res.stats["steps"], particles=scene.n_particles, seconds=time.perf_counter() - start,
               health_failures=int(sum(res.stats["health"]["failures"].values())))
    return out


def resonant_rows(device: str, names, *, with_defect: bool = False) -> tuple[list[dict], bool]:
    """The resonant rows: the CPU references start first, in processes of their own, then the GPU ways
    (``with_defect``: also the defect put back, a row reported but not judged)."""
    import concurrent.futures as cf
    import multiprocessing as mp

    import resonant_ensemble as ens

    ways = {"default": {}, "no_graph": dict(graph=False)}
    if with_defect:
        ways["defect"] = dict(defect=True)
    rows, failed = [], False
    ensemble = "sloshing" in names
    workers = len(names) + (len(ens.WAYS["cpu"]) if ensemble else 0)
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as pool:
        cpu = {n: pool.submit(_resonant_run, n, "cpu", {}) for n in names}
        if ensemble:
            cpu_ens = [pool.submit(ens.one_way, 4.0, 0.004, 5.0, "cpu", extra) for extra in ens.WAYS["cpu"].values()]
        gpu = {(n, w): _resonant_run(n, device, extra) for n in names for w, extra in ways.items()}
        if ensemble:
            gpu_ens = [ens.one_way(4.0, 0.004, 5.0, device, extra) for extra in ens.WAYS["cuda"].values()]
            for q, (tol, unit) in {"A1": (0.02, "rel"), "alpha1_deg": (1.0, "abs")}.items():
                c = np.array([f.result()[q] for f in cpu_ens])
                g = np.array([r[q] for r in gpu_ens])
                se = math.sqrt(c.var(ddof=1) / len(c) + g.var(ddof=1) / len(g))
                d = abs(g.mean() - c.mean())
                err = d / abs(c.mean()) if unit == "rel" else d
                ok = bool(err <= tol and d <= 2.0 * se)
                failed |= not ok
                rows.append(dict(scene="sloshing", way="resonant:ensemble", quantity=q, gpu=float(g.mean()),
                                 cpu=float(c.mean()), error=err, error_kind=unit, tol=tol, ok=ok,
                                 standard_error=se, gpu_sd=float(g.std(ddof=1)), cpu_sd=float(c.std(ddof=1)),
                                 gpu_ways=list(ens.WAYS["cuda"]), cpu_ways=list(ens.WAYS["cpu"])))
        for n in names:
            ref = cpu[n].result()
            for w in ways:
                got = gpu[(n, w)]
                for q, (kind, tol) in RESONANT[n][3].items():
                    d = got[q] - ref[q]
                    err = abs(d) / max(abs(ref[q]), 1e-30) if kind == "rel" else abs(d)
                    ok = bool(err <= tol)
                    if w != "defect":
                        failed |= not ok
                    rows.append(dict(scene=n, way=f"resonant:{w}", quantity=q, gpu=got[q], cpu=ref[q], error=err,
                                     error_kind=kind, tol=tol, ok=ok, steps=got["steps"], steps_cpu=ref["steps"],
                                     gpu_seconds=got["seconds"], cpu_seconds=ref["seconds"],
                                     health_failures=got["health_failures"], health_failures_cpu=ref["health_failures"]))
    return rows, failed


def warp_grid_static(device: str) -> dict:
    """Whether Warp's CUDA hash grid still copies its descriptor from a static shared by all grids:
    a graph that builds grid A and counts neighbours, replayed after grid B was built on the host."""
    import warp as wp

    @wp.kernel
    def count_neighbours(grid: wp.uint64, x: wp.array(dtype=wp.vec3), r: float, counts: wp.array(dtype=wp.int32)):
        i = wp.tid()
        c = int(0)
        for j in wp.hash_grid_query(grid, x[i], r):
            if wp.length(x[j] - x[i]) < r:
                c += 1
        counts[i] = c

    rng = np.random.default_rng(7)
    r = 0.05
    xa = wp.array(np.c_[rng.random((2000, 2)), np.zeros(2000)].astype(np.float32), dtype=wp.vec3, device=device)
    xb = wp.array(np.c_[rng.random((300, 2)) * 3.0, np.zeros(300)].astype(np.float32), dtype=wp.vec3, device=device)
    ga, gb = wp.HashGrid(32, 32, 1, device=device), wp.HashGrid(16, 16, 1, device=device)
    ga.reserve(2000)
    counts = wp.zeros(2000, dtype=wp.int32, device=device)
    ga.build(xa, r)
    wp.launch(count_neighbours, dim=2000, inputs=[ga.id, xa, r, counts], device=device)
    ref = counts.numpy().copy()
    with wp.ScopedCapture(device=device) as cap:
        ga.build(xa, r)
        wp.launch(count_neighbours, dim=2000, inputs=[ga.id, xa, r, counts], device=device)
    wp.capture_launch(cap.graph)
    first = bool(np.array_equal(counts.numpy(), ref))
    gb.build(xb, 0.2)
    counts.zero_()
    wp.capture_launch(cap.graph)
    after_b = bool(np.array_equal(counts.numpy(), ref))
    return dict(scene="warp", way="warp_grid_static", replay_alone_ok=first, replay_after_other_grid_ok=after_b,
                shared_static_present=not after_b, ok=True)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cuda:0", help="the CUDA device to check (default cuda:0)")
    p.add_argument("--tol", type=float, default=None,
                   help="largest relative difference for 'rounding' (default: each scene's, TOL)")
    p.add_argument("--quick", action="store_true", help="coarser scenes (a smoke test)")
    p.add_argument("--no-cpu", action="store_true", help="skip the comparison with the CPU")
    p.add_argument("--out", default=None, help="write the raw results here (JSON)")
    p.add_argument("--resonant", default=",".join(RESONANT),
                   help=f"comma list of the resonant rows to run, or none (default {','.join(RESONANT)})")
    p.add_argument("--no-short", action="store_true", help="leave out the short scenes' rows")
    p.add_argument("--with-defect", action="store_true",
                   help="also run the resonant rows with the defect of 2026-12-22 put back (reported, not judged)")
    a = p.parse_args(argv)
    import warp as wp

    wp.config.quiet = True
    wp.init()
    if not wp.get_device(a.device).is_cuda:
        p.error(f"--device={a.device} is not a CUDA device: this script checks the GPU path")
    rows = []
    failed = False
    names = [n for n in a.resonant.split(",") if n and n != "none"]
    bad = sorted(set(names) - set(RESONANT))
    if bad:
        p.error(f"--resonant: unknown rows {bad}; choose from {sorted(RESONANT)}")
    if names:
        res_rows, res_failed = resonant_rows(a.device, names, with_defect=a.with_defect)
        failed |= res_failed
        print(f"{'scene':10s} {'way':20s} {'quantity':16s} {'GPU':>10s} {'CPU':>10s} {'error':>9s} {'tol':>6s} ok")
        for r in res_rows:
            print(f"{r['scene']:10s} {r['way']:20s} {r['quantity']:16s} {r['gpu']:10.4g} {r['cpu']:10.4g} "
                  f"{r['error']:9.3g} {r['tol']:6.3g} {'yes' if r['ok'] else 'NO'}", flush=True)
    else:
        res_rows = []
    static = warp_grid_static(a.device)
    print(f"Warp's shared hash grid static present: {static['shared_static_present']} "
          f"(replay alone ok: {static['replay_alone_ok']}, after another grid's build ok: "
          f"{static['replay_after_other_grid_ok']})", flush=True)
    for name, scene, kw in ([] if a.no_short else scenes(a.quick)):
        t_end, out_dt = kw["t_end"], kw["output_dt"]
        plain = dict(graph=False, reorder_every=0, tuning={"tiled": False})
        ways = {
            "plain": plain,
            "graph": dict(plain, graph=True),
            "tiled": dict(plain, tuning={"tiled": True}),
            # an odd cadence that puts reorders right before some outputs
            "reorder": dict(plain, reorder_every=37),
            "default": {},
        }
        results = {}
        for way, extra in ways.items():
            start = time.perf_counter()
            results[way] = ws.run(scene, t_end=t_end, output_dt=out_dt, device=a.device, **extra)
            results[way].stats["check_seconds"] = time.perf_counter() - start
        if not a.no_cpu:
            results["cpu"] = ws.run(scene, t_end=t_end, output_dt=out_dt, device="cpu")
        ref = results["plain"]
        for way in results:
            if way == "plain":
                continue
            d, where = compare(ref, results[way])
            exact = way == "graph"
            tol = a.tol if a.tol is not None else TOL[name]
            ok = d == 0.0 if exact else d <= tol
            failed |= not ok
            rows.append(dict(scene=name, way=way, particles=scene.n_particles, steps=results[way].stats["steps"],
                             steps_ref=ref.stats["steps"], max_rel_diff=d, series=where,
                             expected="bit-identical" if exact else f"<= {tol:g}", ok=bool(ok),
                             passes=results[way].stats["passes"]))
    print(f"{'scene':14s} {'way':8s} {'particles':>9s} {'steps':>7s} {'max rel diff':>12s}  {'series':24s} expected        ok")
    for r in rows:
        print(f"{r['scene']:14s} {r['way']:8s} {r['particles']:9d} {r['steps']:7d} {r['max_rel_diff']:12.3e}  "
              f"{r['series'][:24]:24s} {r['expected']:15s} {'yes' if r['ok'] else 'NO'}")
    if a.out:
        dev = wp.get_device(a.device)
        with open(a.out, "w") as f:
            json.dump({"command": "python " + " ".join([sys.argv[0]] + list(argv if argv is not None else sys.argv[1:])),
                       "device": f"{a.device} ({dev.name})", "warp": wp.config.version,
                       "date": datetime.date.today().isoformat(), "tol": a.tol, "scene_tol": TOL, "resonant": res_rows,
                       "warp_grid_static": static, "rows": rows}, f, indent=1,
                      default=lambda v: None if isinstance(v, float) and not math.isfinite(v) else str(v))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
