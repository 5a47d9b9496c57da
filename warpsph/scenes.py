"""Ready-made scenes, by name; each function returns a :class:`warpsph.Scene`.

- :func:`hydrostatic_tank`: water at rest in a box (validation rung 2).
- :func:`dam_break`: a collapsing water column (Martin and Moyce 1952, Lobovsky et al. 2014).
- :func:`sloshing_tank`: forced-roll sloshing in a partially filled tank (the paper's section 3.1).
- :func:`ballast_ship`, :func:`ballast_flume`: the paper's ship in its flap wave tank (section 3.2),
  and that tank without the ship.
- :func:`wave_flume`: a wave flume with a flap or piston wave maker driven by a formula or a
  measured record, and a damping zone (:mod:`warpsph.cases.waves`).
- :func:`boxes_in_tank`: floating boxes in a closed tank.
- :func:`ren2015_box_flume`, :func:`hadzic_box_flume`: a floating box in a piston flume's regular
  waves (Ren et al. 2015) and in a flap flume's chirp (Hadzic et al. 2005), :mod:`warpsph.cases.waves.boxes`.

The scenes live with their cases in :mod:`warpsph.cases`; this module names them.
"""

import importlib

# each case's scene module is imported on first use, so that a scene never loads another's features
_SCENES = {"dam_break": ("dam_break", "dam_break"), "hydrostatic_tank": ("hydrostatic", "hydrostatic_tank"),
           "sloshing_tank": ("sloshing", "sloshing_tank"), "ballast_ship": ("ballast", "ballast_ship"),
           "ballast_flume": ("ballast", "wave_flume"), "wave_flume": ("waves", "wave_flume"),
           "boxes_in_tank": ("floating", "boxes_in_tank"),
           "sloshing_spheric_tc10": ("impact", "sloshing_spheric_tc10"),
           "tuned_tank_spheric_tc9": ("tuned_tank", "tuned_tank_spheric_tc9"),
           "ren2015_box_flume": ("waves", "ren2015_box_flume"),
           "hadzic_box_flume": ("waves", "hadzic_box_flume")}
"""Public name -> (case, function in the case's scene module)."""


def __getattr__(name):
    if name in _SCENES:
        case, function = _SCENES[name]
        fn = getattr(importlib.import_module(f"warpsph.cases.{case}.scene"), function)
        globals()[name] = fn
        return fn
    raise AttributeError(f"module 'warpsph.scenes' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_SCENES))


__all__ = list(_SCENES)
