"""The scene description: what to simulate, as host-side NumPy data, before any Warp code runs.

A :class:`Scene` is made by :class:`warpsph.scene.builder.SceneBuilder` (or a case's scene
function) and turned into device arrays by :class:`warpsph.sim.Model`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..config import PhysicsOptions

PLACEMENTS = ("fixed", "name", "x", "point", "bodies", "span")
"""How a component argument moves when its scene is copied into a batch (see
:attr:`ComponentSpec.placement`): unchanged, a name that takes the member's prefix, an x coordinate
(m), a point (x, y[, z]) shifted with the member, a list of rigid-body dicts
(:meth:`warpsph.SceneBuilder.add_rigid_body`, see :func:`relocate_bodies`), or an x range (lo, hi)
(m) that the batch bounds by its member's own x range (``None`` or absent: the member's range; see
:meth:`ComponentSpec.relocated`), for a feature that acts on whatever fluid lies in a region without
an end (a damping zone's full rate beyond its ``x1``), which must not reach into the next member."""


def relocate_bodies(bodies: list[dict], prefix: str, shift: np.ndarray) -> list[dict]:
    """The rigid-body dicts of a scene copied into a batch as member ``prefix``, moved by ``shift`` (m, (3,)).

    A body's name takes the prefix (its wall group's does too, in :func:`warpsph.scene.batch.combine`);
    its frame's origin (``cog``: G, or the pin) and its ``pin`` move with the member; what is given
    in the body frame (``offsets``, ``cog_offset``), its mass, inertia, degrees of freedom and
    loads stay. Each body records its member: ``member`` (the prefix, which its primary series
    "roll", "heave", "sway" take) and ``frame_x`` (m, the member's shift along x, which the loads
    subtract from the pose, so that a spring on x keeps its rest position in the member's frame).
    """
    out = []
    for b in bodies:
        moved = dict(b)
        moved["name"] = prefix + b["name"]
        moved["cog"] = (float(b["cog"][0]) + float(shift[0]),) + tuple(float(c) for c in b["cog"][1:])
        if b.get("pin") is not None:
            moved["pin"] = (float(b["pin"][0]) + float(shift[0]),) + tuple(float(c) for c in b["pin"][1:])
        moved["member"] = prefix + b.get("member", "")
        moved["frame_x"] = float(b.get("frame_x", 0.0)) + float(shift[0])
        out.append(moved)
    return out


def _bounded_span(val, shift: np.ndarray, span) -> tuple[float, float] | None:
    """An x range (lo, hi) (m, or None: unbounded) moved by ``shift`` and bounded by ``span``."""
    if val is not None:
        val = (float(val[0]) + float(shift[0]), float(val[1]) + float(shift[0]))
    if span is None:
        return val
    if val is None:
        return (float(span[0]), float(span[1]))
    return (max(val[0], float(span[0])), min(val[1], float(span[1])))


@dataclass
class ComponentSpec:
    """A feature a scene declares (a moving wall, a rigid body, a damping zone...).

    The solver imports ``module`` and builds ``module.<factory>(solver, **kwargs)`` only when a
    scene holds the spec, so Warp never compiles the kernels of features a scene does not use. The
    class must derive from :class:`warpsph.sim.component.Component`.
    """

    module: str
    """Python module that implements the feature, e.g. ``"warpsph.features.moving_walls.component"``."""
    factory: str
    """Name of the component class in that module."""
    kwargs: dict = field(default_factory=dict)
    """Arguments of the component (NumPy data and plain numbers)."""
    placement: dict[str, str] | None = None
    """For each argument, how it moves when the scene joins a batch (:func:`warpsph.scene.batch.combine`):
    one of :data:`PLACEMENTS`. None: the component cannot be batched (the batch refuses it)."""

    def relocated(self, prefix: str, shift: np.ndarray, span: tuple[float, float] | None = None) -> "ComponentSpec":
        """The spec of this feature in a copy of its scene moved by ``shift`` (m, (3,)) whose names
        take ``prefix`` (a batch member), by the declared :attr:`placement` of every argument.
        ``span`` (m): the member's own x range (lo, hi) in the batch, which bounds every "span"
        argument (given or not: one absent or None becomes ``span``); None leaves them shifted only."""
        what = f"component {self.module}.{self.factory}"
        if self.placement is None:
            raise NotImplementedError(f"{what} cannot join a batch yet: it declares no placement of its arguments "
                             "(run such scenes one by one, or in several processes with an executor)")
        kw = {}
        for key, val in self.kwargs.items():
            how = self.placement.get(key)
            if how not in PLACEMENTS:
                raise ValueError(f"{what} declares no placement ({', '.join(PLACEMENTS)}) for its argument "
                                 f"{key!r}: add it to the spec's placement")
            if how == "name":
                kw[key] = None if val is None else prefix + val
            elif how == "x":
                kw[key] = float(val) + float(shift[0])
            elif how == "point":
                q = np.asarray(val, dtype=float).copy()
                q[0] += shift[0]
                kw[key] = q
            elif how == "bodies":
                kw[key] = relocate_bodies(val, prefix, shift)
            elif how == "span":
                kw[key] = _bounded_span(val, shift, span)
            else:
                kw[key] = val
        for key, how in self.placement.items():
            if how == "span" and key not in kw and span is not None:
                kw[key] = _bounded_span(None, shift, span)
        return dataclasses.replace(self, kwargs=kw)


PROVIDERS: dict[str, tuple[str, str]] = {}
"""(module, factory) of the component of each feature that this layer itself declares, by feature
name (:data:`warpsph.scene.bodies.RIGID_BODIES`, which :meth:`warpsph.SceneBuilder.add_rigid_body`
declares). The feature's package registers it with :func:`provide` when imported, and ``import
warpsph`` imports those packages (not their kernels): the scene layer names no layer above it."""


def provide(feature: str, *, module: str, factory: str):
    """Register ``module.factory`` (a :class:`warpsph.sim.component.Component`) as the component
    that runs ``feature``; a feature's package calls this when it is imported."""
    PROVIDERS[feature] = (module, factory)


def provided_spec(feature: str, kwargs: dict, *, placement: dict[str, str] | None) -> ComponentSpec:
    """The :class:`ComponentSpec` of ``feature`` with these arguments, naming the component that
    its package registered (:func:`provide`)."""
    if feature not in PROVIDERS:
        raise LookupError(f"no component provides the feature {feature!r}: the package that implements it "
                          f"registers it when imported (warpsph.scene.scene.provide); registered: {sorted(PROVIDERS)}")
    module, factory = PROVIDERS[feature]
    return ComponentSpec(module, factory, kwargs, placement=placement)


@dataclass
class BatchLayout:
    """Where the members of a batched scene (:func:`warpsph.scene.batch.combine`) sit in it."""

    members: int
    """Number of member scenes."""
    offsets: list[float]
    """Shift along x (m) of each member from its own frame into the batch."""
    fluid_counts: list[int]
    """Fluid particles of each member, in member order (the fluid comes member by member)."""
    member_params: list[Any] = field(default_factory=list)
    """Each member's own ``params``."""


@dataclass
class WallGroup:
    """A named set of wall particles (a tank, a fixed wall, a hull): one row of loads in the output."""

    name: str
    start: int
    """First index of the group's particles among the wall particles."""
    count: int
    """Number of particles in the group."""
    pieces: list = field(default_factory=list)
    """Solid shape of the group at t = 0, as convex pieces whose union is the wall: in 2D each a
    polygon (k, 2) in counter-clockwise order; in 3D each an axis-aligned box (2, 3) of (lo, hi)."""
    sides: np.ndarray | None = None
    """Face planes of the group's particles at t = 0 (count, 7) when some of them are wet on both
    sides, else None (:func:`warpsph.scene.geometry.wall_sides`: n1x, n1y, c1, n2x, n2y, c2, mode;
    mode 0 for a one-sided particle). Set by :meth:`warpsph.SceneBuilder.add_walls` and
    ``add_rigid_body`` with ``two_sided=True``, also on groups whose particles an open end of such a
    wall splits (a floor under a bulkhead); the planes do not change when the scene is shifted."""


@dataclass
class Scene:
    """Everything a run needs, in SI units; positions are (n, 3) with z = 0 in 2D."""

    dim: int
    """2 or 3; 2D scenes keep z = 0 and report loads per metre of depth."""
    dx: float
    """Initial particle spacing (m)."""
    h: float
    """Smoothing length (m), ``physics.smoothing_factor() * dx``."""
    c0: float
    """Numerical speed of sound (m/s): ``physics.c0`` or c0_factor times the expected largest speed."""
    physics: PhysicsOptions
    """The physics options the scene was built with (:class:`warpsph.config.PhysicsOptions`)."""
    fluid_x: np.ndarray
    fluid_v: np.ndarray
    fluid_rho: np.ndarray
    fluid_mass: np.ndarray
    wall_x: np.ndarray
    wall_mass: np.ndarray
    wall_groups: list[WallGroup]
    domain: tuple[np.ndarray, np.ndarray]
    pressure_probes: dict[str, np.ndarray] = field(default_factory=dict)
    elevation_probes: dict[str, float] = field(default_factory=dict)
    extent_probes: dict[str, tuple] = field(default_factory=dict)
    components: list[ComponentSpec] = field(default_factory=list)
    width: float = 1.0
    """Depth (m) of a 2D scene, used only where a scene reports loads for its width."""
    name: str = "scene"
    params: Any = field(default_factory=dict)
    """The scene's own parameters, recorded in outputs: a case's typed dataclass (e.g.
    :class:`warpsph.cases.sloshing.scene.SloshingTankParams`), or a dict for a scene of the user's."""
    batch: BatchLayout | None = None
    """The layout of the members when this scene is a batch of several, else None."""

    # the options the rest of the package reads most, by their physical names
    @property
    def rho0(self) -> float:
        """Reference density (kg/m^3)."""
        return self.physics.rho0

    @property
    def mu(self) -> float:
        """Dynamic viscosity of the Morris term (Pa s)."""
        return self.physics.mu

    @property
    def eos(self) -> str:
        """Equation of state, "linear" or "tait"."""
        return self.physics.eos

    @property
    def gamma(self) -> float:
        """Tait exponent."""
        return self.physics.gamma

    @property
    def boundary(self) -> str:
        """Wall model, "adami" or "dynamic"."""
        return self.physics.boundary

    @property
    def wall_pressure_floor(self) -> float | None:
        """Smallest pressure of the Adami wall extrapolation (Pa), None for none."""
        return self.physics.wall_pressure_floor

    @property
    def gravity(self) -> np.ndarray:
        """Gravitational acceleration (m/s^2), shape (3,): along -y."""
        return np.array([0.0, -self.physics.gravity, 0.0])

    @property
    def n_fluid(self) -> int:
        return len(self.fluid_x)

    @property
    def n_wall(self) -> int:
        return len(self.wall_x)

    @property
    def n_particles(self) -> int:
        return self.n_fluid + self.n_wall

    def replace(self, **changes) -> "Scene":
        return dataclasses.replace(self, **changes)
