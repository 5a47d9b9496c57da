"""Damping zones (sponge layers) that absorb waves at the ends of a wave tank.

A scene declares one with :func:`damping_zone`; the solver imports this module only then. Over the
strip between ``x0`` and ``x1`` the fluid velocity is relaxed towards rest after every step,

    dv/dt = -beta(x) v,   beta = beta_max ((x - x0) / (x1 - x0))^2,

integrated implicitly (see :mod:`.kernels`). The quadratic growth keeps the change
of medium gradual: a wave entering the zone is damped over several wavelengths instead of being
reflected by a sudden step in beta. ``x1 < x0`` makes a zone at the left end of a tank. A zone of
a few wavelengths with beta_max a few times the wave frequency absorbs most of a linear wave; the
docs (``docs/validation/ballast.md``) give the reflection measured at the paper's settings.
"""

from __future__ import annotations

import math

from ...scene import ComponentSpec


def damping_zone(x0: float, x1: float, *, beta_max: float = 10.0, name: str = "damping",
                 reach: tuple[float, float] | None = None) -> ComponentSpec:
    """Spec of a damping zone from ``x0`` (no damping) to ``x1`` (rate ``beta_max`` in 1/s) and beyond.

    ``reach`` (m): the x range (lo, hi) of the fluid the zone acts on; None: all of it. A batch
    (:func:`warpsph.scene.batch.combine`) bounds it by its member's own x range (placement "span"):
    "and beyond" ends at the member's edge, or every member downstream of a zone's ``x1`` (upstream,
    for a zone at the left end) would be damped at ``beta_max`` all over.
    """
    for key, val in (("x0", x0), ("x1", x1), ("beta_max", beta_max)):
        if not math.isfinite(val):
            raise ValueError(f"{key}={val} must be finite")
    if x0 == x1:
        raise ValueError(f"x0={x0} and x1={x1} must differ: the zone needs a length over which to grow")
    if not beta_max > 0:
        raise ValueError(f"beta_max={beta_max} must be a positive relaxation rate (1/s)")
    kwargs = dict(x0=float(x0), x1=float(x1), beta_max=float(beta_max), name=name)
    if reach is not None:
        # only when given: the specs of the scenes without one stay as they were
        lo, hi = (float(v) for v in reach)
        if not lo < hi:
            raise ValueError(f"reach={reach!r} must be an x range (lo, hi) with lo < hi (m)")
        kwargs["reach"] = (lo, hi)
    return ComponentSpec("warpsph.features.damping.component", "DampingZone", kwargs,
                         placement=dict(x0="x", x1="x", beta_max="fixed", name="name", reach="span"))
