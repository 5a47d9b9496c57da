"""The coupled hull-tank roll model for every case and height of G: growth rates of an upright hull.

For each case and H, :func:`warpsph.cases.ballast.coupled.coupled_roll` of the ship as built at
--dx (walls as :func:`warpsph.cases.ballast.ship.resolve_walls` gives them; --one-sided for the
rule before two-sided walls), undamped and with --damping (N m s/m) and --tank-damping (of
critical): the growth rate against the quasi-static one (the free-surface GM with the same
inertia). No simulation: seconds on any machine.

    python benchmarks/ballast_coupled.py --dx 0.01 --out docs/results/ballast_coupled_2026-12-19
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import sys

from warpsph.cases.ballast.coupled import coupled_roll
from warpsph.cases.ballast.ship import resolve_walls, ship_spec


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--dx", type=float, default=0.01)
    p.add_argument("--one-sided", action="store_true")
    p.add_argument("--damping", type=float, default=70.7)
    p.add_argument("--tank-damping", type=float, default=0.05)
    p.add_argument("--out", default=None)
    a = p.parse_args(argv)
    ship, changed, sided = resolve_walls(ship_spec(), a.dx, 1.3 * a.dx, two_sided=not a.one_sided)
    rows = []
    print(f"{'case':>4s} {'H':>6s} {'GM':>7s} {'GM_solid':>8s} {'I':>6s} {'w1':>6s} {'quasi':>6s} {'coupled':>7s} "
          f"{'quasi_d':>7s} {'coupled_d':>9s}")
    for case in (1, 2, 3):
        for H in ship.H_values:
            r = coupled_roll(case, H, params=ship)
            d = coupled_roll(case, H, params=ship, roll_damping=a.damping, tank_damping_ratio=a.tank_damping)
            w1 = r.modes[0].omega if r.modes else float("nan")
            rows.append({"case": case, "H": H, "GM": r.GM, "GM_solid": r.GM_solid, "inertia": r.inertia,
                         "sloshing_omega": w1, "sloshing_mass": r.modes[0].sloshing_mass if r.modes else 0.0,
                         "quasi_static_rate": r.quasi_static_rate, "coupled_rate": r.growth_rate,
                         "quasi_static_rate_damped": d.quasi_static_rate, "coupled_rate_damped": d.growth_rate})
            print(f"{case:4d} {H:6.3f} {r.GM:7.3f} {r.GM_solid:8.3f} {r.inertia:6.1f} {w1:6.2f} "
                  f"{r.quasi_static_rate:6.3f} {r.growth_rate:7.3f} {d.quasi_static_rate:7.3f} {d.growth_rate:9.3f}")
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, f"coupled_dx{a.dx:g}.json"), "w") as f:
            json.dump({"command": "python " + " ".join([sys.argv[0]] + (argv or sys.argv[1:])),
                       "date": datetime.date.today().isoformat(), "device": "host (no simulation)", "dx": a.dx,
                       "walls_thickened": changed, "two_sided": sided, "roll_damping": a.damping,
                       "tank_damping_ratio": a.tank_damping, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
