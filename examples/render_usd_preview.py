"""Render a preview image of a warpsph USD stage at one time, from the stage alone (pxr + matplotlib).

    python examples/render_usd_preview.py IN.usd OUT.png --time T

Reads the fluid points and their displayColor at the fluid sample nearest to T, and every wall mesh
with its transform at T, and draws them in the x-y plane (the side view of a 2D run; a 3D run is
projected along z).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def render(stage_path: str, out: str, time: float, *, dpi: int = 150, title: str | None = None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import LinearSegmentedColormap, Normalize
    from pxr import Usd, UsdGeom

    stage = Usd.Stage.Open(stage_path)
    if stage is None:
        raise ValueError(f"{stage_path!r} is not a USD stage")
    tcps = stage.GetTimeCodesPerSecond()
    tc = time * tcps
    fig, ax = plt.subplots(figsize=(8, 4.5))
    fluid = stage.GetPrimAtPath("/World/Fluid")
    scale = None
    t_shown = time
    if fluid:
        pts = UsdGeom.Points(fluid)
        codes = np.array(pts.GetPointsAttr().GetTimeSamples())
        if len(codes):
            code = float(codes[np.argmin(np.abs(codes - tc))])
            t_shown = code / tcps
            x = np.asarray(pts.GetPointsAttr().Get(code))
            col = np.asarray(pts.GetDisplayColorPrimvar().GetAttr().Get(code))
            width = pts.GetWidthsAttr().Get()[0]
            # marker size in points^2 from the particle width in data units, after the axes are set
            sc = ax.scatter(x[:, 0], x[:, 1], c=col, s=1, linewidths=0, zorder=2)
            sc._warpsph_width = width
            scale = fluid.GetCustomDataByKey("warpsph:colorScale")
    polys = []
    walls = stage.GetPrimAtPath("/World/Walls")
    for prim in (walls.GetChildren() if walls else []):
        if not prim.IsA(UsdGeom.Mesh):
            continue
        mesh = UsdGeom.Mesh(prim)
        p = np.asarray(mesh.GetPointsAttr().Get(), dtype=np.float64)
        m = np.array(UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(Usd.TimeCode(tc))).T
        pw = p @ m[:3, :3].T + m[:3, 3]
        counts = mesh.GetFaceVertexCountsAttr().Get()
        idx = np.asarray(mesh.GetFaceVertexIndicesAttr().Get())
        zmax = p[:, 2].max()
        start = 0
        for n in counts:
            f = idx[start:start + n]
            start += n
            # the caps of the extruded outlines (or every face of 3D boxes) seen from +z
            if np.all(np.isclose(p[f, 2], zmax)) or n == 4 and np.ptp(p[f, 2]) == 0:
                polys.append(pw[f, :2])
    ax.add_collection(PolyCollection(polys, facecolors="0.55", edgecolors="0.3", linewidths=0.3, zorder=1))
    ax.set_aspect("equal")
    ax.autoscale_view()
    allp = np.concatenate(polys) if polys else None
    if allp is not None:
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        pad = 0.05 * (hi - lo).max()
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    # marker area so that a particle is drawn about dx wide
    for coll in ax.collections:
        w = getattr(coll, "_warpsph_width", None)
        if w:
            fig.canvas.draw()
            px = ax.transData.transform([[0, 0], [w, 0]])
            size_pt = abs(px[1, 0] - px[0, 0]) * 72.0 / fig.dpi
            coll.set_sizes([max(size_pt, 0.5) ** 2])
    if scale:
        from warpsph.io.usd import VIRIDIS

        cmap = LinearSegmentedColormap.from_list("viridis9", VIRIDIS)
        sm = plt.cm.ScalarMappable(norm=Normalize(scale["min"], scale["max"]), cmap=cmap)
        cb = fig.colorbar(sm, ax=ax, shrink=0.7, pad=0.02)
        cb.set_label(f"{scale['quantity']} ({scale['unit']})")
    name = stage.GetRootLayer().customLayerData.get("scene", {}).get("name", "")
    ax.set_title(title or f"{name}   t = {t_shown:.3f} s   (rendered from {stage_path.split('/')[-1]})", fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return t_shown


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("stage", help="USD stage written by ws.run(..., usd=PATH)")
    p.add_argument("out", help="PNG file")
    p.add_argument("--time", type=float, default=0.0, help="time in s (the nearest fluid frame is drawn)")
    p.add_argument("--dpi", type=int, default=150)
    p.add_argument("--title", default=None)
    a = p.parse_args(argv)
    t = render(a.stage, a.out, a.time, dpi=a.dpi, title=a.title)
    print(f"wrote {a.out} (t = {t:.4f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
