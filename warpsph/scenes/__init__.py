"""Ready-made scenes. Each function returns a :class:`warpsph.Scene`.

- :func:`hydrostatic_tank`: water at rest in a box (validation rung 2).
- :func:`dam_break`: a collapsing water column (Martin and Moyce 1952, Lobovsky et al. 2014).
"""

from .dam_break import dam_break
from .hydrostatic import hydrostatic_tank

__all__ = ["dam_break", "hydrostatic_tank"]
