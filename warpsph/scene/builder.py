"""``SceneBuilder``: collects fluid blocks, walls, probes, rigid bodies and feature components,
checks them, and ``build()`` returns a :class:`warpsph.scene.Scene` that :func:`warpsph.run` turns
into device arrays.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..config import make_physics
from . import geometry
from .bodies import RIGID_BODIES, body_particles, check_body, check_loads, check_pin, displaced_fluid
from .scene import ComponentSpec, Scene, WallGroup, provided_spec


def _vec(p, dim, what):
    a = np.asarray(p, dtype=float).ravel()
    if a.shape != (dim,):
        raise ValueError(f"{what}={p!r} must have {dim} coordinates in a {dim}D scene")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}={p!r} must be finite")
    return a


def _pad3(pts: np.ndarray) -> np.ndarray:
    out = np.zeros((len(pts), 3))
    out[:, : pts.shape[1]] = pts
    return out


class SceneBuilder:
    """Builds a :class:`Scene` from fluid blocks, walls and probes.

    Args:
        dim: 2 or 3.
        dx: initial particle spacing (m).
        physics: the physics options by name (:class:`warpsph.config.PhysicsOptions`, each with its
            unit and default): ``h_factor``, ``kernel``, ``rho0``, ``c0``, ``v_max``, ``c0_factor``,
            ``eos``, ``gamma``, ``mu``, ``delta``, ``alpha``, ``gravity``, ``boundary``,
            ``wall_layers``, ``wall_pressure_floor``. For example ``delta=0, alpha=0`` is the paper's
            plain scheme; ``wall_pressure_floor=0`` stops the Adami walls from pulling fluid in
            (under a lid the extrapolation p_f + rho (g - a_w) . r turns negative beside a splash
            and draws it into the wall, docs/validation/sloshing.md).
    """

    def __init__(self, dim: int = 2, dx: float = 0.01, **physics):
        if dim not in (2, 3):
            raise ValueError(f"dim={dim} must be 2 or 3")
        if not (isinstance(dx, (int, float)) and math.isfinite(dx) and dx > 0):
            raise ValueError(f"dx={dx!r} must be a positive particle spacing in metres")
        self.physics = make_physics(**physics)
        """The scene's physics options (checked)."""
        self.dim = dim
        self.dx = float(dx)
        self.h = self.physics.smoothing_factor() * self.dx
        """Smoothing length (m)."""
        self.rho0 = float(self.physics.rho0)
        """Reference density (kg/m^3), the fluid's and the walls' particles' mass per volume."""
        self.g = float(self.physics.gravity)
        """Magnitude of gravity (m/s^2)."""
        # the walls cover the kernel support 2h; the tolerance keeps 2h = 3 dx (h = 1.5 dx) at 3 layers,
        # not 4 from a rounding error in h = h_factor dx
        self.wall_layers = self.physics.wall_layers or int(math.ceil(2.0 * self.h / self.dx - 1e-9))
        """Layers of particles of box walls."""
        self._fluid: list[tuple[np.ndarray, np.ndarray, float]] = []  # positions, volumes, surface
        self._walls: list[tuple[str, np.ndarray, np.ndarray]] = []
        self._box_walls: list[tuple[np.ndarray, np.ndarray]] = []
        self._wall_kinds: list[str] = []
        self._sides: dict[str, np.ndarray] = {}
        """Face planes (count, 7) of the wall groups wet on both sides, by group name (t = 0)."""
        self._side_ends: list[tuple] = []
        """Open ends of the walls wet on both sides: (middle-line end, direction beyond, wet normal,
        thickness, group name) (:func:`geometry.extend_sides`)."""
        self.pressure_probes: dict[str, np.ndarray] = {}
        self.elevation_probes: dict[str, float] = {}
        self.extent_probes: dict[str, tuple] = {}
        self.components: list[ComponentSpec] = []
        self.bodies: list[dict] = []
        """The free rigid bodies added so far (:meth:`add_rigid_body`); one component moves them all."""
        self._bodies_at = 0
        self.name = "scene"
        self.params: Any = {}
        """The scene's own parameters (a dict, or a case's dataclass), recorded in outputs."""
        self.width = 1.0

    # -- fluid ---------------------------------------------------------------------------------
    def add_fluid_box(self, lo, hi, *, surface: float | None = None, where=None, rotation=None):
        """Fill the box ``lo``-``hi`` with fluid at rest, in hydrostatic balance.

        ``surface`` is the height (m) of the free surface above this block, by default its top.
        ``rotation=(centre, angle)`` (2D): the lattice is turned by ``angle`` (rad, CCW) about
        ``centre`` (x, y), e.g. to fill a tank of a heeled hull. ``where``: optional function of the
        lattice positions (n, dim) (after the rotation) returning a bool mask (n,) of the particles to
        keep (for solids that do not follow the lattice, e.g. the sea round a heeled hull).
        """
        lo = _vec(lo, self.dim, "lo")
        hi = _vec(hi, self.dim, "hi")
        if np.any(hi - lo < self.dx):
            raise ValueError(f"fluid box lo={lo.tolist()} hi={hi.tolist()} must be at least dx={self.dx} on every side")
        pts, vol = geometry.fluid_box(lo, hi, self.dx)
        if rotation is not None:
            if self.dim != 2:
                raise ValueError("rotation=(centre, angle) of a fluid box is 2D only")
            centre, angle = _vec(rotation[0], 2, "rotation centre"), float(rotation[1])
            if not math.isfinite(angle):
                raise ValueError(f"rotation angle={angle!r} must be finite (rad)")
            c, s = math.cos(angle), math.sin(angle)
            d = pts - centre
            pts = centre + np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], axis=1)
        if where is not None:
            keep = np.asarray(where(pts), dtype=bool)
            if keep.shape != (len(pts),):
                raise ValueError(f"where() returned a mask of shape {keep.shape}, expected ({len(pts)},)")
            if not keep.any():
                raise ValueError(f"where() kept no particle of the fluid box lo={lo.tolist()} hi={hi.tolist()}")
            pts, vol = pts[keep], vol[keep]
        self._fluid.append((pts, vol, hi[1] if surface is None else float(surface)))
        return self

    # -- walls ---------------------------------------------------------------------------------
    def add_walls(self, *, box=None, polyline=None, thickness: float | None = None, side: str = "right",
                  open_top: bool = False, name: str = "walls", two_sided: bool = False):
        """Fixed walls of boundary particles.

        ``box=(lo, hi)``: the box is the wet inner face; layers grow outwards (``open_top`` leaves
        out the lid). ``polyline=[...]`` (2D): the line is the wet face and the layers grow on
        ``side`` of the direction of travel (see :mod:`warpsph.geometry`), ``thickness`` deep
        (default: the layers of box walls).

        ``two_sided=True`` (polylines): the wall is wet on both sides (a bulkhead between two
        tanks). Each of its particles then keeps a wall state per side, each extrapolated only
        from the water on its side of the wall's face planes, and the fluid on each side meets
        the state of its own side (docs/walls.md); the wall's other particles and walls it
        meets at an open end (a floor, a lid) split their sums the same way. The wall need only
        keep the two waters out of each other's kernel reach: ``thickness`` at least
        :func:`geometry.two_sided_thickness` (2 layers at h = 1.3 dx), where a one-sided wall
        between two waters needs 4 (``warpsph.cases.ballast.ship.separating_layers``). Fixed
        walls and rigid bodies only; not with ``boundary="dynamic"``. Scenes without such walls
        run the passes they always ran.
        """
        if two_sided:
            self._check_two_sided(box, thickness, name)
        pts, vol = self._wall_particles(box=box, polyline=polyline, thickness=thickness, side=side,
                                        open_top=open_top)
        pieces = self._wall_pieces(box=box, polyline=polyline, thickness=thickness, side=side, open_top=open_top)
        if box is not None:
            self._box_walls.append((_vec(box[0], self.dim, "box lo"), _vec(box[1], self.dim, "box hi")))
        self._wall_kinds.append("box" if box is not None else "polyline")
        self._walls.append((name, pts, vol, pieces))
        if two_sided:
            self._sides[name] = geometry.wall_sides(polyline, self.dx, thickness, side)
            self._side_ends.extend((*end, thickness, name) for end in geometry.polyline_ends(polyline, thickness, side))
        return self

    def _check_two_sided(self, box, thickness, name):
        if box is not None:
            raise ValueError(f"two_sided=True needs a polyline wall ({name!r} is a box, whose inside is its one wet "
                             "side); draw a wall wet on both sides with polyline=[...]")
        if self.physics.boundary != "adami":
            raise ValueError(f"two_sided=True needs boundary='adami' (this scene has {self.physics.boundary!r}): "
                             "dynamic boundary particles have no extrapolated state to keep per side")
        if thickness is None:
            raise ValueError(f"two-sided wall {name!r}: give its thickness (m), the real one of the plate")
        least = geometry.two_sided_thickness(self.dx, self.h)
        if thickness + self.dx < 2.0 * self.h + geometry.TWO_SIDED_MARGIN * self.dx - 1e-9:
            raise ValueError(
                f"two-sided wall {name!r} of thickness {thickness:g} m is too thin for dx = {self.dx:g} m: the first "
                f"rows of water on its two sides, {thickness + self.dx:g} m apart, would be within each other's kernel "
                f"reach 2h = {2.0 * self.h:g} m (with {geometry.TWO_SIDED_MARGIN:g} dx to spare), where the fluid "
                f"terms have no side test; it needs at least {least:g} m ({round(least / self.dx)} layers) at this dx, "
                f"or dx <= {thickness / (2.0 * self.h / self.dx + geometry.TWO_SIDED_MARGIN - 1.0):.4g} m "
                f"for {thickness:g} m")

    def _wall_pieces(self, *, box=None, polyline=None, thickness=None, side="right", open_top=False):
        """Convex pieces of a wall's solid (see :attr:`WallGroup.pieces`)."""
        if box is not None:
            lo = np.asarray(box[0], float)
            hi = np.asarray(box[1], float)
            t = self.wall_layers * self.dx if thickness is None else max(1, round(thickness / self.dx)) * self.dx
            return geometry.box_pieces(lo, hi, t, open_top=open_top)
        thick = self.wall_layers * self.dx if thickness is None else thickness
        return geometry.polyline_pieces(polyline, thick, side)

    def _wall_particles(self, *, box=None, polyline=None, thickness=None, side="right", open_top=False):
        if (box is None) == (polyline is None):
            raise ValueError("give exactly one of box=(lo, hi) or polyline=[...]")
        if thickness is not None and not thickness > 0:
            raise ValueError(f"thickness={thickness} must be a positive wall thickness in metres")
        if box is not None:
            lo = _vec(box[0], self.dim, "box lo")
            hi = _vec(box[1], self.dim, "box hi")
            if np.any(hi <= lo):
                raise ValueError(f"box lo={lo.tolist()} must lie below hi={hi.tolist()} on every axis")
            layers = self.wall_layers if thickness is None else max(1, int(round(thickness / self.dx)))
            return geometry.box_walls(lo, hi, self.dx, layers, open_top=open_top)
        if self.dim != 2:
            raise ValueError("polyline walls are 2D only; use box walls in 3D")
        thick = self.wall_layers * self.dx if thickness is None else thickness
        return geometry.polyline_walls(polyline, self.dx, thick, side)

    def add_wall_group(self, name: str, positions, volumes, pieces=()):
        """Wall particles made elsewhere (used by scenes and feature modules); ``pieces`` as in
        :attr:`WallGroup.pieces`."""
        pts = np.asarray(positions, dtype=float)
        self._walls.append((name, pts, np.asarray(volumes, dtype=float), list(pieces)))
        self._wall_kinds.append("polyline")
        return self

    def add_component(self, spec: ComponentSpec):
        """Declare a feature the solver must run (see :class:`ComponentSpec`)."""
        self.components.append(spec)
        return self

    def add_rigid_body(self, *, name: str, polylines, thickness, mass: float, inertia: float, cog,
                       dofs=("x", "y", "roll"), side="right", roll: float = 0.0, displace: bool = True,
                       primary: bool = False, pin=None, loads=(), release_time: float = 0.0, two_sided=False,
                       side_wall_friction: float = 0.0, side_wall_inertia: float = 0.0):
        """A free rigid body of wall particles (2D), moving under gravity and the fluid's load.

        ``polylines``: each the wet face of a body wall ``thickness`` deep (one value or one per
        line), layers on ``side`` as in :meth:`add_walls`; given with the body upright. ``mass``
        (kg per metre), ``inertia`` about G (kg m^2 per metre) and ``cog`` G (x, y) are the user's,
        not derived from the particles. ``dofs``: the free ones among "x" (sway), "y" (heave),
        "roll"; the others are locked (the loads are still reported). ``roll``: initial heel (rad,
        CCW) about G. ``displace``: remove the fluid added so far inside the closed polylines or
        within 3/4 dx of the body's particles (add ballast water afterwards). ``primary``: this
        body's series are also "roll", "heave", "sway" and it sets ``Result.capsized_at``.

        ``pin=(x, y)`` (m, the body upright): the body rotates about this fixed axis only (roll is
        its one degree of freedom; ``dofs`` must be left out or be ("roll",)), with the moment of
        inertia about the pin I_G + mass |G - pin|^2, the weight at G and the fluid's moment taken
        about the pin, and ``roll`` the initial angle about the pin. The pin must lie within the
        body's reach (no farther from its nearest particle than the body's size).

        ``loads``: external loads declared with :mod:`warpsph.features.rigid.loads`
        (``restoring_moment``, ``spring``, ``linear_damping``, ``dry_friction``, ``moving_mass``,
        or ``custom`` with a ``@wp.func`` of your own), per metre of length like ``mass``; they are
        evaluated on the device inside the step. Series: see :mod:`warpsph.features.rigid`.

        ``release_time`` (s, default 0): the body is held where it was placed, at rest, until this
        time (its load is still summed and reported), then moves freely: a hull that waits while
        the water round it settles.

        ``two_sided``: one value or one per polyline; True marks walls wet on both sides (a hull
        plate with the sea outside and ballast inside, a bulkhead), as in :meth:`add_walls`; their
        face planes turn with the body.

        ``side_wall_friction`` (1/s, default 0: none): the body is a tank whose 2D section stands for a
        width across the plane narrow enough that the two walls beside the section, left out of the
        model, drag its liquid: every fluid particle's velocity relative to the body's own motion
        there decays at this rate, dv/dt = -kappa (v - v_body(x)), and the body takes the reaction
        (force and moment). It acts on all the scene's fluid, so the body must hold all of it (a
        tank, not a hull in a sea; refused otherwise when the solver starts), and one body at most
        has it. :func:`warpsph.analysis.channel.side_wall_friction_rate` gives kappa for a width,
        a viscosity and the sloshing frequency. ``side_wall_inertia`` (default 0): the same walls' share
        of the flow's inertia, m_a = Im kappa_c / omega (:func:`warpsph.analysis.channel.side_wall_inertia`):
        the liquid held back in their Stokes layers makes the relative flow heavier,
        (1 + m_a) (dv/dt - a_body(x)) = (the forces' acceleration - a_body(x)) - kappa (v - v_body(x)),
        with a_body the body's rigid acceleration at x of the step before; the body takes this reaction too.
        """
        if self.dim != 2:
            raise ValueError("rigid bodies are 2D only (sway, heave, roll)")
        if isinstance(side_wall_friction, bool) or not (isinstance(side_wall_friction, (int, float))
                                                        and math.isfinite(side_wall_friction) and side_wall_friction >= 0):
            raise ValueError(f"side_wall_friction={side_wall_friction!r} of rigid body {name!r} must be a rate >= 0 "
                             "in 1/s (0: no side walls; warpsph.analysis.channel.side_wall_friction_rate gives it)")
        if isinstance(side_wall_inertia, bool) or not (isinstance(side_wall_inertia, (int, float))
                                                       and math.isfinite(side_wall_inertia) and side_wall_inertia >= 0):
            raise ValueError(f"side_wall_inertia={side_wall_inertia!r} of rigid body {name!r} must be a share >= 0 of the "
                             "flow's inertia (0: none; warpsph.analysis.channel.side_wall_inertia gives it)")
        if side_wall_inertia > 0 and not side_wall_friction > 0:
            raise ValueError(f"side_wall_inertia={side_wall_inertia} of rigid body {name!r} without side_wall_friction: "
                             "the two are the real and imaginary parts of one friction; give both")
        if side_wall_friction > 0 and any(b.get("side_wall_friction") for b in self.bodies):
            raise ValueError(f"side_wall_friction of rigid body {name!r}: another body has side-wall friction already; "
                             "it acts on all the scene's fluid, so one body at most may have it")
        if pin is not None:
            if tuple(dofs) not in (("roll",), ("x", "y", "roll")):
                raise ValueError(f"dofs={tuple(dofs)!r} with pin={pin!r}: a pinned body only rolls about its pin; "
                                 "leave dofs out (or give dofs=('roll',))")
            dofs = ("roll",)
        free = check_body(name, mass, inertia, dofs)
        if isinstance(release_time, bool) or not (isinstance(release_time, (int, float)) and math.isfinite(release_time)
                                                  and release_time >= 0):
            raise ValueError(f"release_time={release_time!r} of rigid body {name!r} must be a time >= 0 in seconds "
                             "(0: free from the start)")
        if not np.isfinite(roll):
            raise ValueError(f"roll={roll!r} must be a finite initial heel in radians")
        g0 = _vec(cog, 2, "cog")
        origin = g0
        if pin is not None:
            upright, _, _, _, _ = body_particles(polylines, self.dx, thickness, side, cog, 0.0)
            origin = check_pin(name, pin, upright, self.dx)
        loads = check_loads(name, loads, pinned=pin is not None)
        # a pinned body's frame has its origin on the pin: its pose is (pin, roll), its offsets from the pin
        pts, vol, offsets, pieces, outlines = body_particles(polylines, self.dx, thickness, side, origin, roll)
        sided = self._body_sides(name, polylines, thickness, side, two_sided, origin, roll, offsets)
        if displace:
            for k, (fx, fvol, surf) in enumerate(self._fluid):
                keep = ~displaced_fluid(fx, pts, outlines, 0.75 * self.dx)
                self._fluid[k] = (fx[keep], fvol[keep], surf)
            self._fluid = [f for f in self._fluid if len(f[0])]
        self.add_wall_group(name, pts, vol, pieces)
        if any(b["name"] == name for b in self.bodies):
            raise ValueError(f"a rigid body named {name!r} exists already")
        if sided is not None:
            self._sides[name], ends = sided
            self._side_ends.extend(ends)
        if not self.bodies:
            self._bodies_at = len(self.components)
        arm = g0 - origin
        body = dict(name=name, offsets=offsets, mass=float(mass), inertia=float(inertia + mass * arm @ arm),
                    cog=tuple(float(c) for c in origin), roll=float(roll), free=free, primary=bool(primary))
        if pin is not None or loads:
            # keys only for bodies that use them: the scenes of free bodies stay as they were
            body.update(pin=None if pin is None else tuple(float(c) for c in origin),
                        cog_offset=tuple(float(c) for c in arm), loads=list(loads))
        if release_time > 0:
            body["release_time"] = float(release_time)
        if side_wall_friction > 0:
            body["side_wall_friction"] = float(side_wall_friction)
        if side_wall_inertia > 0:
            body["side_wall_inertia"] = float(side_wall_inertia)
        self.bodies.append(body)
        return self

    def _body_sides(self, name, polylines, thickness, side, two_sided, origin, roll, offsets):
        """(face planes (count, 7) at the initial pose, open ends) of a body's particles, or None
        when none of its polylines is two-sided. The particles are made as
        :func:`warpsph.scene.bodies.body_particles` makes them, polyline by polyline."""
        lines = [polylines] if isinstance(polylines, np.ndarray) and polylines.ndim == 2 else list(polylines)
        n = len(lines)
        flags = list(two_sided) if isinstance(two_sided, (list, tuple)) else [two_sided] * n
        if len(flags) != n or not all(isinstance(f, (bool, np.bool_)) for f in flags):
            raise ValueError(f"two_sided={two_sided!r} must be True/False or one such value per polyline ({n})")
        if not any(flags):
            return None
        thick = list(thickness) if isinstance(thickness, (list, tuple, np.ndarray)) else [thickness] * n
        sides_ = list(side) if isinstance(side, (list, tuple)) else [side] * n
        pts, planes, ends = [], [], []
        for k, (line, t, sd, flag) in enumerate(zip(lines, thick, sides_, flags)):
            q, _, pl = geometry.polyline_walls(np.asarray(line, dtype=float), self.dx, t, sd, sides=True)
            if flag:
                self._check_two_sided(None, t, f"{name}[{k}]")
                ends.extend((*end, t, name) for end in geometry.polyline_ends(np.asarray(line, dtype=float), t, sd))
            else:
                pl[:] = 0.0
            pts.append(q)
            planes.append(pl)
        pts = np.concatenate(pts)
        kept = geometry.first_of_groups(pts, 0.6 * self.dx)
        if not np.array_equal(pts[kept] - np.asarray(origin, dtype=float), offsets):
            raise RuntimeError(f"rigid body {name!r}: the face planes do not follow its particles")
        planes = geometry.turn_sides(np.concatenate(planes)[kept], roll)
        c, s_ = math.cos(roll), math.sin(roll)
        turn = np.array([[c, -s_], [s_, c]])
        o = np.asarray(origin, dtype=float)
        ends = [(o + turn @ (m - o), turn @ u, turn @ n_a, t, key) for m, u, n_a, t, key in ends]
        return planes, ends

    # -- probes --------------------------------------------------------------------------------
    def add_pressure_probe(self, name: str, point):
        """Pressure (Pa) interpolated at ``point`` from fluid and wall particles; series ``name``.

        ``point`` (m, ``dim`` values) must lie inside a wall box (its wet faces included, e.g. a
        sensor on a tank wall), or inside the extent of the walls when they are polylines:
        :meth:`build` refuses one outside (it would read 0 Pa, far from any particle).
        """
        self._check_name(name)
        self.pressure_probes[name] = _vec(point, self.dim, "point")
        return self

    def add_elevation_probe(self, name: str, x: float):
        """Height (m) of the free surface above the vertical line at ``x`` (2D); series ``name``.

        The height is the highest y where the fluid fraction along the line falls through one half.
        Where no fluid lies on the line (a dry floor, e.g. ahead of a dam-break front, or a probe in
        a hull) the series is NaN, not 0: filter it with ``numpy.isfinite``. ``x`` (m) must lie
        within a wall box, or within the extent of the walls when they are polylines: :meth:`build`
        refuses one outside (it would be dry, NaN, for the whole run).
        """
        self._check_name(name)
        if self.dim != 2:
            raise ValueError("elevation probes are 2D only")
        self.elevation_probes[name] = float(x)
        return self

    def add_extent_probe(self, name: str, axis: int = 0, *, lo=None, hi=None):
        """Farthest fluid position along ``axis`` (m) among the fluid inside the box ``lo``-``hi``.

        Half a particle spacing is added, so that a block at rest reports its face. Series ``name``.
        The box (default: everywhere) must overlap a wall box, or the extent of the walls when they
        are polylines: :meth:`build` refuses one outside (no fluid could ever be in it).
        """
        self._check_name(name)
        if axis not in range(self.dim):
            raise ValueError(f"axis={axis} must be one of 0..{self.dim - 1}")
        big = 3.0e38
        lo3 = np.full(3, -big)
        hi3 = np.full(3, big)
        if lo is not None:
            lo3[: self.dim] = _vec(lo, self.dim, "lo")
        if hi is not None:
            hi3[: self.dim] = _vec(hi, self.dim, "hi")
        self.extent_probes[name] = (int(axis), lo3, hi3)
        return self

    def _check_name(self, name):
        if not isinstance(name, str) or not name:
            raise ValueError(f"probe name {name!r} must be a non-empty string")
        if name in self.pressure_probes or name in self.elevation_probes or name in self.extent_probes:
            raise ValueError(f"a probe named {name!r} exists already")

    # -- build ---------------------------------------------------------------------------------
    def build(self) -> Scene:
        """Check the scene and return it."""
        if not self._fluid:
            raise ValueError("the scene has no fluid: call add_fluid_box(lo, hi) first")
        if not self._walls:
            raise ValueError("the scene has no walls: call add_walls(box=...) or add_walls(polyline=...)")
        fx = np.concatenate([f[0] for f in self._fluid])
        fvol = np.concatenate([f[1] for f in self._fluid])
        depth = np.concatenate([f[2] - f[0][:, 1] for f in self._fluid])
        wx = np.concatenate([w[1] for w in self._walls])
        wvol = np.concatenate([w[2] for w in self._walls])
        groups, start = [], 0
        for name, pts, _, pieces in self._walls:
            if any(g.name == name for g in groups):
                raise ValueError(f"two wall groups are named {name!r}: give each add_walls a name of its own")
            groups.append(WallGroup(name, start, len(pts), pieces))
            start += len(pts)
        self._check_fluid_in_walls(fx, wx)
        self._check_bodies_apart(groups, wx)
        self._check_probes(wx)
        self._set_sides(groups, wx)

        height = float(max(f[2] - f[0][:, 1].min() + 0.5 * self.dx for f in self._fluid))
        phys = self.physics
        v_max = phys.v_max or 2.0 * math.sqrt(self.g * max(height, self.dx))
        c0 = float(phys.c0 or phys.c0_factor * v_max)
        # hydrostatic start: p = rho0 g (surface - y), density from the inverse equation of state
        p = self.rho0 * self.g * np.clip(depth, 0.0, None)
        if phys.eos == "linear":
            rho = self.rho0 + p / c0**2
        else:
            b = self.rho0 * c0**2 / phys.gamma
            rho = self.rho0 * (p / b + 1.0) ** (1.0 / phys.gamma)
        lo = np.minimum(fx.min(axis=0), wx.min(axis=0))
        hi = np.maximum(fx.max(axis=0), wx.max(axis=0))
        scene = Scene(
            dim=self.dim, dx=self.dx, h=self.h, c0=c0, physics=phys,
            fluid_x=_pad3(fx), fluid_v=np.zeros((len(fx), 3)), fluid_rho=rho,
            fluid_mass=self.rho0 * fvol, wall_x=_pad3(wx), wall_mass=self.rho0 * wvol,
            wall_groups=groups, domain=(_pad3(lo[None])[0], _pad3(hi[None])[0]),
            pressure_probes={k: _pad3(v[None])[0] for k, v in self.pressure_probes.items()},
            elevation_probes=dict(self.elevation_probes), extent_probes=dict(self.extent_probes),
            components=self._component_specs(), width=self.width, name=self.name,
            params=dict(self.params) if isinstance(self.params, dict) else self.params,
        )
        return scene

    def _set_sides(self, groups, wx):
        """The face planes at t = 0 (:attr:`WallGroup.sides`) of the wall groups wet on both sides,
        or split by the end of such a wall."""
        if not self._sides:
            return
        sides = np.zeros((len(wx), geometry.SIDE_COLUMNS))
        owner = np.empty(len(wx), dtype=object)
        for g in groups:
            owner[g.start:g.start + g.count] = g.name
            if g.name in self._sides:
                sides[g.start:g.start + g.count] = self._sides[g.name]
        bodies = {b["name"] for b in self.bodies}
        fixed = np.array([o not in bodies for o in owner])

        def eligible(key):
            # a body's wall ends reach its own particles; a fixed wall's, every fixed wall
            return owner == key if key in bodies else fixed

        sides = geometry.extend_sides(wx, sides, self._side_ends, 2.0 * self.h, eligible)
        for g in groups:
            part = sides[g.start:g.start + g.count]
            if np.any(part[:, 6] != geometry.ONE_SIDED):
                g.sides = part

    def _component_specs(self) -> list[ComponentSpec]:
        specs = list(self.components)
        if self.bodies:
            # one component for every body: one launch per pass whatever their number
            # among the other components where the first body was added: their hooks run in that order
            specs.insert(self._bodies_at, provided_spec(RIGID_BODIES, {"bodies": [dict(b) for b in self.bodies]},
                                                        placement=dict(bodies="bodies")))
        return specs

    def _probe_regions(self, wx) -> list[tuple[np.ndarray, np.ndarray, str]]:
        """Where a probe may measure: each wall box (its inside, wet faces included) and, when some
        walls are not boxes (polylines, bodies, moving walls), the extent of all wall particles."""
        regions = [(lo, hi, f"the walls box lo={lo.tolist()} hi={hi.tolist()}") for lo, hi in self._box_walls]
        if any(kind != "box" for kind in self._wall_kinds):
            lo, hi = wx.min(axis=0), wx.max(axis=0)
            regions.append((lo, hi, f"the extent of the walls lo={lo.round(6).tolist()} hi={hi.round(6).tolist()}"))
        return regions

    def _check_probes(self, wx):
        # a probe outside every wall box reads 0 Pa or NaN for the whole run: refuse it here
        regions = self._probe_regions(wx)
        tol = 1e-9 * max(1.0, float(np.abs(wx).max()))

        def inside(lo_p, hi_p, axes):
            return any(np.all(lo_p[axes] <= hi[axes] + tol) and np.all(hi_p[axes] >= lo[axes] - tol)
                       for lo, hi, _ in regions)

        where = "; ".join(r[2] for r in regions)
        every = list(range(self.dim))
        for name, point in self.pressure_probes.items():
            if not inside(point, point, every):
                raise ValueError(f"pressure probe {name!r} at {point.tolist()} lies outside {where}: it would read "
                                 "0 Pa for the whole run; put the point inside the tank (a wet face counts)")
        for name, x in self.elevation_probes.items():
            if not inside(np.array([x, 0.0]), np.array([x, 0.0]), [0]):
                raise ValueError(f"elevation probe {name!r} at x = {x:g} m lies outside {where}: it would be dry "
                                 "(NaN) for the whole run; give an x inside the tank")
        for name, (axis, lo3, hi3) in self.extent_probes.items():
            if not inside(lo3[: self.dim], hi3[: self.dim], every):
                raise ValueError(f"extent probe {name!r} box lo={lo3[: self.dim].tolist()} hi={hi3[: self.dim].tolist()} "
                                 f"does not overlap {where}: no fluid can enter it; move the box into the tank")

    def _check_bodies_apart(self, groups, wx):
        # a rigid body's particles closer than dx/2 to another wall group's: the solids overlap
        if not self.bodies:
            return
        from scipy.spatial import cKDTree

        for body in self.bodies:
            g = next(g for g in groups if g.name == body["name"])
            own = np.zeros(len(wx), bool)
            own[g.start:g.start + g.count] = True
            if own.all():
                continue
            dist, idx = cKDTree(wx[~own]).query(wx[own], k=1)
            k = int(np.argmin(dist))
            if dist[k] < 0.5 * self.dx:
                j = int(np.flatnonzero(~own)[idx[k]])
                other = next(h.name for h in groups if h.start <= j < h.start + h.count)
                raise ValueError(
                    f"rigid body {body['name']!r} overlaps wall group {other!r} (particles {dist[k]:.3g} m apart "
                    f"at {wx[own][k].round(6).tolist()}, less than dx/2): move its cog or change its polylines "
                    "so that the solids keep at least dx apart")

    def _check_fluid_in_walls(self, fx, wx):
        # every fluid particle must keep dx from every wall particle (a lattice sits exactly dx away)
        from scipy.spatial import cKDTree

        tree = cKDTree(wx)
        # only near pairs matter; the bound keeps the search local for particles deep in the fluid
        dist, idx = tree.query(fx, k=1, distance_upper_bound=0.5 * self.dx)
        bad = np.flatnonzero(dist < 0.5 * self.dx)
        if len(bad):
            i = bad[0]
            raise ValueError(
                f"{len(bad)} fluid particles overlap the walls (the first at {fx[i].round(6).tolist()}, "
                f"{dist[i]:.3g} m from a wall particle): fluid boxes must end at the wet face of the walls"
            )
        if self._box_walls and all(name != "polyline" for name in self._wall_kinds):
            outside = np.ones(len(fx), bool)
            for lo, hi in self._box_walls:
                outside &= np.any((fx < lo - 1e-9) | (fx > hi + 1e-9), axis=1)
            if np.any(outside):
                i = np.flatnonzero(outside)[0]
                lo, hi = self._box_walls[0]
                raise ValueError(
                    f"{int(outside.sum())} fluid particles lie outside the walls box lo={lo.tolist()} "
                    f"hi={hi.tolist()} (the first at {fx[i].round(6).tolist()}): move the fluid box inside"
                )
