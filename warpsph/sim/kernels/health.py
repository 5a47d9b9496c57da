"""Health checks of the fluid at output times: one pass over the fluid particles that reduces
the counts and first offenders of every failure a run can stop on.

``counts`` (int32): [0] non-finite x, v or rho, [1] outside the domain box (newly, this check),
[2] inside a wall's solid, [3] particles parked (removed) so far.
``first`` (int32, atomic minima of particle indices): [0] first non-finite, [1] first outside,
[2] first in a wall, [3] the most compressed particle.
``max_dev`` (float): [0] largest |rho / rho0 - 1| and [1] largest compression rho / rho0 - 1 over
the finite, active fluid particles, [2] their largest speed |v| (m/s), [3] the largest expansion
1 - rho / rho0 of those with a full neighbourhood (:func:`measure_expansion`).
``first`` also holds [4] the fastest and [5] the most expanded particle.

``member`` (int32, by scene index) names the member of a batch (:mod:`warpsph.batch`) each fluid
particle belongs to (all 0 outside a batch); ``member_counts`` (members x 3: non-finite, outside,
in a wall) and ``member_dev`` (members x 3: largest compression, speed, expansion per member) split
the same checks by member, so that a batched sweep reports each scene's own health.

``parked`` is indexed by the scene index ``ids[i]`` of fluid particle i, which the solver's
reordering by grid cell does not change.

"In a wall" means inside the solid of a wall group (the union of its convex pieces, see
:attr:`warpsph.scene.WallGroup.pieces`) by more than ``depth`` (dx / 2) from every face: the solid is moved
with its group, whose rigid pose is read from two reference particles of the group.
"""

import warp as wp

from .params import FluidParams
from .smoothing import kernel_value

NONFINITE = wp.constant(0)
OUTSIDE = wp.constant(1)
IN_WALL = wp.constant(2)
PARKED = wp.constant(3)
DENSITY = wp.constant(3)
FASTEST = wp.constant(4)
EXPANDED = wp.constant(5)


@wp.kernel
def wall_group_poses(
    x: wp.array(dtype=wp.vec3),
    ref_a: wp.array(dtype=wp.int32),
    ref_b: wp.array(dtype=wp.int32),
    ref_a0: wp.array(dtype=wp.vec3),
    ref_b0: wp.array(dtype=wp.vec3),
    rotation: wp.array(dtype=wp.vec3),
):
    """Rotation (cos, sin, 0) about z of wall group g since t = 0, from two of its particles.

    Walls move rigidly, so the direction between two particles of a group turns by the group's
    angle; the translation follows from particle ``ref_a`` alone.
    """
    g = wp.tid()
    d0 = ref_b0[g] - ref_a0[g]
    d = x[ref_b[g]] - x[ref_a[g]]
    c = d0[0] * d[0] + d0[1] * d[1]
    s = d0[0] * d[1] - d0[1] * d[0]
    n = wp.sqrt(c * c + s * s)
    if n > 0.0:
        rotation[g] = wp.vec3(c / n, s / n, 0.0)
    else:
        rotation[g] = wp.vec3(1.0, 0.0, 0.0)


@wp.func
def depth_in_piece(
    p: wp.vec3,
    first: int,
    count: int,
    verts: wp.array(dtype=wp.vec3),
    dim: int,
):
    """Distance of p inside a convex piece (negative outside): a CCW polygon in 2D, a box (lo, hi) in 3D."""
    if dim == 3:
        lo = verts[first]
        hi = verts[first + 1]
        d = wp.min(p[0] - lo[0], hi[0] - p[0])
        d = wp.min(d, wp.min(p[1] - lo[1], hi[1] - p[1]))
        return wp.min(d, wp.min(p[2] - lo[2], hi[2] - p[2]))
    d = float(1.0e30)
    for k in range(count):
        a = verts[first + k]
        b = verts[first + (k + 1) % count]
        e = b - a
        le = wp.sqrt(e[0] * e[0] + e[1] * e[1])
        if le > 0.0:
            # left of the edge of a counter-clockwise polygon is inside
            d = wp.min(d, (e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0])) / le)
    return d


@wp.func
def in_group_frame(
    xi: wp.vec3,
    g: int,
    x: wp.array(dtype=wp.vec3),
    ref_a: wp.array(dtype=wp.int32),
    ref_a0: wp.array(dtype=wp.vec3),
    rotation: wp.array(dtype=wp.vec3),
):
    """Point xi (2D) moved back into wall group g's frame at t = 0: undo its rotation (cos, sin)
    about its reference particle ``ref_a``, which sat at ``ref_a0`` at t = 0."""
    r = rotation[g]
    d = xi - x[ref_a[g]]
    return ref_a0[g] + wp.vec3(r[0] * d[0] + r[1] * d[1], -r[1] * d[0] + r[0] * d[1], 0.0)


@wp.kernel
def check_fluid(
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    rho: wp.array(dtype=float),
    ids: wp.array(dtype=wp.int32),
    parked: wp.array(dtype=wp.int32),
    prm: FluidParams,
    lo: wp.vec3,
    hi: wp.vec3,
    dim: int,
    piece_first: wp.array(dtype=wp.int32),
    piece_count: wp.array(dtype=wp.int32),
    piece_group: wp.array(dtype=wp.int32),
    verts: wp.array(dtype=wp.vec3),
    n_pieces: int,
    ref_a: wp.array(dtype=wp.int32),
    ref_a0: wp.array(dtype=wp.vec3),
    rotation: wp.array(dtype=wp.vec3),
    depth: float,
    counts: wp.array(dtype=wp.int32),
    first: wp.array(dtype=wp.int32),
    max_dev: wp.array(dtype=float),
    member: wp.array(dtype=wp.int32),
    member_counts: wp.array2d(dtype=wp.int32),
    member_dev: wp.array2d(dtype=float),
):
    """Health of fluid particle i: finite, inside the domain box, out of every wall solid; its
    compression and speed go into the maxima."""
    i = wp.tid()
    if parked[ids[i]] != 0:
        return
    mb = member[ids[i]]
    xi = x[i]
    if not (wp.isfinite(xi) and wp.isfinite(v[i]) and wp.isfinite(rho[i])):
        wp.atomic_add(counts, NONFINITE, 1)
        wp.atomic_min(first, NONFINITE, i)
        wp.atomic_add(member_counts, mb, NONFINITE, 1)
        return
    dev = rho[i] / prm.rho0 - 1.0
    wp.atomic_max(max_dev, 0, wp.abs(dev))
    wp.atomic_max(max_dev, 1, dev)
    speed = wp.length(v[i])
    wp.atomic_max(max_dev, 2, speed)
    wp.atomic_max(member_dev, mb, 0, dev)
    wp.atomic_max(member_dev, mb, 1, speed)
    out = int(0)
    for ax in range(dim):
        if xi[ax] < lo[ax] or xi[ax] > hi[ax]:
            out = 1
    if out != 0:
        wp.atomic_add(counts, OUTSIDE, 1)
        wp.atomic_min(first, OUTSIDE, i)
        wp.atomic_add(member_counts, mb, OUTSIDE, 1)
        return
    for k in range(n_pieces):
        g = piece_group[k]
        p = xi
        if dim == 2:
            p = in_group_frame(xi, g, x, ref_a, ref_a0, rotation)
        if depth_in_piece(p, piece_first[k], piece_count[k], verts, dim) > depth:
            wp.atomic_add(counts, IN_WALL, 1)
            wp.atomic_min(first, IN_WALL, i)
            wp.atomic_add(member_counts, mb, IN_WALL, 1)
            return


@wp.kernel
def measure_expansion(
    grid: wp.uint64,
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    rho: wp.array(dtype=float),
    ids: wp.array(dtype=wp.int32),
    parked: wp.array(dtype=wp.int32),
    prm: FluidParams,
    volume: float,
    full_sum: float,
    member: wp.array(dtype=wp.int32),
    full: wp.array(dtype=wp.int32),
    max_dev: wp.array(dtype=float),
    member_dev: wp.array2d(dtype=float),
):
    """Expansion 1 - rho / rho0 of fluid particle i when its neighbourhood is full.

    Full: the Shepard sum sum_j V W_ij over every particle within 2h, fluid and walls, with the
    lattice volume V = dx^dim, reaches ``full_sum``. The density is integrated by the continuity
    equation, so a particle at the free surface or in a splash keeps its density whatever its
    neighbourhood; a thinning splash or jet legitimately loses density, which the check must not
    count, while an expanded bulk (tension, a cavity opening in the water) is a failure.
    ``full[i]`` keeps the verdict for :func:`locate_extremes`.
    """
    i = wp.tid()
    full[i] = 0
    if parked[ids[i]] != 0:
        return
    xi = x[i]
    if not (wp.isfinite(xi) and wp.isfinite(v[i]) and wp.isfinite(rho[i])):
        return
    s = float(0.0)
    for j in wp.hash_grid_query(grid, xi, prm.support):
        r = wp.length(xi - x[j])
        if r < prm.support:  # false for a non-finite neighbour
            s += volume * kernel_value(r, prm.h, prm.kernel, prm.norm)
    if s < full_sum:
        return
    full[i] = 1
    expansion = 1.0 - rho[i] / prm.rho0
    wp.atomic_max(max_dev, 3, expansion)
    wp.atomic_max(member_dev, member[ids[i]], 2, expansion)


@wp.kernel
def locate_extremes(
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    rho: wp.array(dtype=float),
    ids: wp.array(dtype=wp.int32),
    parked: wp.array(dtype=wp.int32),
    full: wp.array(dtype=wp.int32),
    prm: FluidParams,
    max_dev: wp.array(dtype=float),
    first: wp.array(dtype=wp.int32),
):
    """Index of the (first) fluid particle at each maximum: the compression rho / rho0 - 1, the
    speed |v| and the expansion 1 - rho / rho0 (of the full neighbourhoods)."""
    i = wp.tid()
    if parked[ids[i]] != 0:
        return
    if wp.isfinite(x[i]) and wp.isfinite(v[i]) and wp.isfinite(rho[i]):
        if rho[i] / prm.rho0 - 1.0 == max_dev[1]:
            wp.atomic_min(first, DENSITY, i)
        if wp.length(v[i]) == max_dev[2]:
            wp.atomic_min(first, FASTEST, i)
        if full[i] != 0 and 1.0 - rho[i] / prm.rho0 == max_dev[3]:
            wp.atomic_min(first, EXPANDED, i)


@wp.kernel
def park_outside(
    lo: wp.vec3,
    hi: wp.vec3,
    dim: int,
    parking: wp.vec3,
    spacing: float,
    prm: FluidParams,
    x: wp.array(dtype=wp.vec3),
    x_lo: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    rho: wp.array(dtype=float),
    a: wp.array(dtype=wp.vec3),
    drho: wp.array(dtype=float),
    ids: wp.array(dtype=wp.int32),
    parked: wp.array(dtype=wp.int32),
    counts: wp.array(dtype=wp.int32),
):
    """Remove fluid particle i from the flow once it has left the domain box.

    A removed particle is parked at its own slot, ``spacing`` (more than the kernel support) apart
    along -x from ``parking`` (below and left of the domain, so that max-type extent probes never
    see it), at rest and at rho0, so that it has no neighbours, adds nothing to the time-step limit,
    and keeps its mass. Between two checks gravity gives it at most g * output_dt of speed; every
    check puts it back.
    """
    i = wp.tid()
    slot = parked[ids[i]] - 1
    if slot < 0:
        xi = x[i]
        out = int(0)
        for ax in range(dim):
            if xi[ax] < lo[ax] or xi[ax] > hi[ax]:
                out = 1
        if out == 0:
            return
        slot = wp.atomic_add(counts, PARKED, 1)
        parked[ids[i]] = slot + 1
    x[i] = parking - wp.vec3(spacing * float(slot), 0.0, 0.0)
    x_lo[i] = wp.vec3(0.0)
    v[i] = wp.vec3(0.0)
    a[i] = wp.vec3(0.0)
    rho[i] = prm.rho0
    drho[i] = 0.0
