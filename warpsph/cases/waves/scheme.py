"""The scheme the wave scenes default to, chosen by the waves study (``docs/validation/waves.md``).

With the package's default (cubic spline, h = 1.3 dx, alpha = 0.01) a progressive wave loses 0.2 per
metre in ln H and a standing wave decays 100 times faster than its laminar rate: the cubic spline at
h = 1.3 dx scatters the wave into particle noise and the artificial viscosity adds alpha h c0 / 8.
Wendland C2 at h = 2 dx without artificial viscosity (delta-SPH kept) holds a standing wave within
2.2 times the laminar rate and the coarse flumes' heights within 1.5 % of linear theory. The tank and
ship scenes keep the package's default: there the change moves the sloshing moment by 7 % at
resonance and needs thicker hull walls (the same doc, "Choosing the default scheme").
Every wave scene takes the physics keywords over this; ``warpsph.config.PAPER_SCHEME`` (or
``--paper-scheme``) gives the paper's scheme.
"""

WAVE_SCHEME = dict(kernel="wendland_c2", h_factor=2.0, alpha=0.0)
"""Physics options of the wave scenes' default scheme (over the package's defaults)."""


def wave_physics(physics: dict) -> dict:
    """The physics keywords of a wave scene: :data:`WAVE_SCHEME`, then what the caller gave."""
    return {**WAVE_SCHEME, **physics}
