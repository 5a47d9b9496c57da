"""The deep-flume drain of issue 25 item 5: a batch of ships run with the damping zones as before e305b98
('old': beta_max beyond x1, over every member downstream) and as fixed; per member the flap against its
prescribed rotation, eta_2 and heave every 0.5 s, the particles outside its tank (docs/results/gpu_h100_2026-12-25_batch_damping/).

    OUT=DIR python3 benchmarks/batch_damping_check.py cuda:0 ships_old,ships_fixed [small]
"""
import json, math, os, sys, time
import numpy as np
import warpsph as ws
from warpsph.scene.batch import combine
from warpsph.cases.ballast.scene import wave_flume, ballast_ship

OUT = os.environ.get("OUT", "/tmp/out")
dev = sys.argv[1]
what = sys.argv[2].split(",")
small = len(sys.argv) > 3
report = {}


def flap_check(b, res, label):
    x = res.particles["x"]
    nf = b.n_fluid
    out = []
    for k in range(b.batch.members if b.batch else 1):
        pre = f"s{k}/" if b.batch else ""
        th = float(res.series[pre + "flap.angle"][-1])
        g = next(g for g in b.wall_groups if g.name == pre + "flap")
        p = x[nf + g.start:nf + g.start + g.count, :2]
        p0 = b.wall_x[g.start:g.start + g.count, :2]
        off = b.batch.offsets[k] if b.batch else 0.0
        piv = np.array([off, 0.5])
        r0 = p0 - piv
        c, s = math.cos(th), math.sin(th)
        exp = piv + np.stack([c * r0[:, 0] - s * r0[:, 1], s * r0[:, 0] + c * r0[:, 1]], 1)
        e = np.asarray(res.series[pre + "eta_2"])
        t = res.times
        m = t > t[-1] - 1.0
        row = dict(member=k, angle=th, err_vs_expected=float(np.abs(p - exp).max()),
                   moved_from_x0=float(np.abs(p - p0).max()), eta2_range_last_s=float(e[m].max() - e[m].min()),
                   eta2_end=float(e[-1]))
        out.append(row)
        print(label, row, flush=True)
    return out


def escapees(b, res, L=9.0, label=""):
    x = res.particles["x"]
    out = []
    counts = b.batch.fluid_counts if b.batch else [b.n_fluid]
    start = 0
    for k, n in enumerate(counts):
        off = b.batch.offsets[k] if b.batch else 0.0
        f = x[start:start + n, :2] - np.array([off, 0.0])
        start += n
        outside = (f[:, 0] < 0) | (f[:, 0] > L) | (f[:, 1] < 0)
        row = dict(member=k, outside=int(outside.sum()), left=int((f[:, 0] < 0).sum()), right=int((f[:, 0] > L).sum()),
                   below=int((f[:, 1] < 0).sum()))
        if outside.any():
            q = f[outside]
            row["sample"] = q[np.argsort(q[:, 1])][:: max(1, len(q) // 12)].round(3).tolist()
        out.append(row)
        print(label, row, flush=True)
    return out


opts = dict(device=dev, output_dt=0.05, health="count", progress=False)
if "flume" in what:
    dx, T = (0.05, 1.8) if small else (0.04, 3.0)
    for graph in (None, False):
        b = combine([wave_flume(dx=dx, flume="deep") for _ in range(3)])
        t0 = time.time()
        res = ws.run(b, t_end=T, graph=graph, **opts)
        report[f"flume_graph{graph}"] = flap_check(b, res, f"flume graph={graph} ({time.time() - t0:.1f} s)")
for variant in ("old", "fixed"):
    if "ships_" + variant not in what:
        continue
    dx, T = (0.04, 0.2) if small else (0.014, 4.0)
    pairs = [(1, .625), (2, .625), (3, .625), (1, .5), (2, .5), (3, .5)]
    kw = dict(thicken_walls=True) if small else {}
    b = combine([ballast_ship(case=c, H=h, dx=dx, flume="deep", **kw) for c, h in pairs])
    if variant == "old":
        for c in b.components:
            if c.factory == "DampingZone":
                c.kwargs.pop("reach")  # the zones as before the fix: full rate beyond x1, into the next members
    t0 = time.time()
    res = ws.run(b, t_end=T, **opts)
    lab = "ships_" + variant
    print(lab, time.time() - t0, "s", res.stats.get("particles_lost"), res.stats["health"]["failures"],
          res.stats["passes"], flush=True)
    report[lab + "_flap"] = flap_check(b, res, lab)
    report[lab + "_escapees"] = escapees(b, res, label=lab)
    report[lab + "_eta2"] = {f"s{k}": np.asarray(res.series[f"s{k}/eta_2"])[::10].round(4).tolist() for k in range(6)}
    report[lab + "_heave"] = {f"s{k}": np.asarray(res.series[f"s{k}/heave"])[::10].round(4).tolist() for k in range(6)}
    np.savez_compressed(os.path.join(OUT, lab + "_final.npz"), x=res.particles["x"][:, :2].astype(np.float32),
                        v=res.particles["v"][:, :2].astype(np.float32),
                        offsets=np.array(b.batch.offsets), counts=np.array(b.batch.fluid_counts))
if "solo" in what:
    dx, T = (0.04, 0.2) if small else (0.014, 4.0)
    kw = dict(thicken_walls=True) if small else {}
    sc = ballast_ship(case=2, H=0.5, dx=dx, flume="deep", **kw)
    t0 = time.time()
    res = ws.run(sc, t_end=T, **opts)
    print("solo", time.time() - t0, "s", res.stats["health"]["failures"], flush=True)
    report["solo_flap"] = flap_check(sc, res, "solo")
    report["solo_escapees"] = escapees(sc, res, label="solo")
json.dump(report, open(os.path.join(OUT, f"report_{'_'.join(what)}.json"), "w"), indent=1)
