"""``warpsph`` command line: thin wrappers over the Python API.

Every command prints a short summary on stdout and progress on stderr; ``--csv`` writes the time
series. Angles on the command line are in degrees only where a flag says so.
"""

from __future__ import annotations

import argparse
import json
import sys

COMMANDS = {}


def command(name, help):
    def deco(fn):
        COMMANDS[name] = (fn, help)
        return fn

    return deco


def add_common(p: argparse.ArgumentParser, *, t_end: float, dx: float | None):
    p.add_argument("--dx", type=float, default=dx, help=f"particle spacing in m (default {dx})")
    p.add_argument("--t-end", type=float, default=t_end, help=f"end time in s (default {t_end})")
    p.add_argument("--output-dt", type=float, default=None, help="output interval in s (default t_end/100)")
    p.add_argument("--device", default="cpu", help="cpu, cuda or cuda:N (default cpu)")
    p.add_argument("--csv", default=None, help="write the time series to this CSV file")
    p.add_argument("--cfl", type=float, default=0.25, help="acoustic CFL number (default 0.25)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--usd", default=None, metavar="PATH",
                   help="write a USD stage of the run (.usd/.usdc binary, .usda text)")
    p.add_argument("--usd-dt", type=float, default=None, help="USD frame interval in s (default: output interval)")
    p.add_argument("--usd-fluid-every", type=int, default=1, help="write the fluid on every k-th USD frame (default 1)")


def physics_args(p: argparse.ArgumentParser):
    g = p.add_argument_group("physics")
    g.add_argument("--eos", choices=["linear", "tait"], default="linear", help="equation of state")
    g.add_argument("--boundary", choices=["adami", "dynamic"], default="adami", help="wall model")
    g.add_argument("--kernel", choices=["cubic_spline", "wendland_c2"], default="cubic_spline")
    g.add_argument("--delta", type=float, default=0.1, help="delta-SPH density diffusion (0: off)")
    g.add_argument("--alpha", type=float, default=0.01, help="artificial viscosity (0: off)")
    g.add_argument("--paper-scheme", action="store_true",
                   help="the paper's plain scheme: no density diffusion, no artificial viscosity")
    g.add_argument("--c0", type=float, default=None, help="speed of sound in m/s (default: 10 x expected speed)")


def physics_kwargs(a) -> dict:
    kw = dict(eos=a.eos, boundary=a.boundary, kernel=a.kernel, delta=a.delta, alpha=a.alpha, c0=a.c0)
    if a.paper_scheme:
        kw.update(delta=0.0, alpha=0.0)
    return kw


def run_kwargs(a) -> dict:
    kw = dict(device=a.device, output_dt=a.output_dt, csv=a.csv, cfl=a.cfl, progress=not a.quiet)
    if getattr(a, "usd", None):
        kw.update(usd=a.usd, usd_dt=a.usd_dt, usd_options=dict(fluid_every=a.usd_fluid_every))
    return kw


def summary(res, extra: dict | None = None):
    s = dict(res.stats)
    if extra:
        s.update(extra)
    print(json.dumps(s, indent=2, default=float))


@command("hydrostatic", "water at rest in a box: bottom pressure against rho g H")
def cmd_hydrostatic(argv):
    p = argparse.ArgumentParser(prog="warpsph hydrostatic", description=cmd_hydrostatic.__doc__ or
                                "Water at rest in a closed box; reports the bottom pressure against rho g H.")
    add_common(p, t_end=1.0, dx=0.01)
    physics_args(p)
    p.add_argument("--depth", type=float, default=0.2, help="water depth in m")
    p.add_argument("--length", type=float, default=0.4, help="tank length in m")
    p.add_argument("--dim", type=int, choices=[2, 3], default=2)
    a = p.parse_args(argv)
    import numpy as np

    import warpsph as ws

    scene = ws.scenes.hydrostatic_tank(a.dx, depth=a.depth, length=a.length, dim=a.dim, **physics_kwargs(a))
    res = ws.run(scene, t_end=a.t_end, **run_kwargs(a))
    exact = scene.params["p_bottom_exact"]
    pb = res.series["bottom_pressure"]
    tail = pb[len(pb) // 2:]
    summary(res, {"p_bottom_exact": exact, "p_bottom_mean_last_half": float(np.mean(tail)),
                  "p_bottom_error": float(np.mean(tail) / exact - 1.0)})


@command("dambreak", "collapse of a water column: front against Martin & Moyce, pressure against Lobovsky")
def cmd_dambreak(argv):
    p = argparse.ArgumentParser(prog="warpsph dambreak",
                                description="Collapse of a water column (Martin & Moyce 1952 or Lobovsky et al. 2014).")
    add_common(p, t_end=0.25, dx=None)
    physics_args(p)
    p.add_argument("--case", choices=["martin_moyce", "lobovsky"], default="martin_moyce")
    p.add_argument("--a", type=float, default=0.146, help="column width in m (Martin & Moyce case)")
    p.add_argument("--resolution", type=int, default=20, help="particles across the column width (when --dx is not given)")
    a = p.parse_args(argv)
    import warpsph as ws

    scene = ws.scenes.dam_break(a.dx, case=a.case, a=a.a, resolution=a.resolution, **physics_kwargs(a))
    res = ws.run(scene, t_end=a.t_end, **run_kwargs(a))
    extra = {}
    ts = scene.params["time_scale"]
    if a.case == "martin_moyce":
        for ref in ("martin_moyce", "koshizuka_oka"):
            e = ws.analysis.front_error(res.times * ts, res.series["front"] / a.a, reference=ref)
            extra[f"front_rms_error_vs_{ref}"] = e.rms
            # the experiments' clocks started as the gate began to lift (docs/validation.md)
            f = ws.analysis.front_error(res.times * ts, res.series["front"] / a.a, reference=ref, fit_delay=True)
            extra[f"front_rms_error_vs_{ref}_start_delay_fitted"] = f.rms
            extra[f"start_delay_{ref}_T"] = f.delay
    else:
        H = scene.params["H"]
        pk = ws.analysis.lobovsky_first_peak(res.times * ts, res.series["p2"] / (scene.rho0 * 9.81 * H))
        extra.update({"p2_peak": pk.p_sim, "p2_peak_median_exp": pk.p_median, "p2_peak_in_band": pk.inside_band})
    summary(res, extra)


def _load_extensions():
    # feature commands register themselves from their own modules
    import importlib

    for mod in ("warpsph.cli_sloshing", "warpsph.cli_ballast"):
        try:
            importlib.import_module(mod)
        except ModuleNotFoundError as err:
            if err.name != mod:
                raise


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    _load_extensions()
    if not argv or argv[0] in ("-h", "--help"):
        print("usage: warpsph COMMAND [options]   (warpsph COMMAND --help for the options)\n")
        print("weakly-compressible SPH of free-surface water and floating bodies, on Warp\n\ncommands:")
        for name, (_, help) in COMMANDS.items():
            print(f"  {name:16s} {help}")
        return 0
    if argv[0] in ("--version", "-V"):
        import warpsph

        print(warpsph.__version__)
        return 0
    name = argv[0]
    if name not in COMMANDS:
        print(f"warpsph: unknown command {name!r}; see warpsph --help", file=sys.stderr)
        return 2
    try:
        COMMANDS[name][0](argv[1:])
    except ValueError as err:
        print(f"warpsph {name}: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
