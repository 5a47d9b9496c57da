"""Reordering the fluid particles by hash-grid cell, so that neighbours sit close in memory.

On a GPU the neighbour passes read each neighbour's data; when the particles of one cell sit next
to each other in memory those reads coalesce. The run loop calls :meth:`CellReorder.apply`
between blocks of steps (outside CUDA graphs: the permutation changes no array's address, so the
captured graphs stay valid).

After a reorder every array indexed by fluid particle must follow the permutation, or the next
output reads one particle's pressure at another's position: the State's fluid part, the masses,
the solver's force-evaluation arrays (``v_eval``, ``rho_eval``, ``p``, which the output-time wall
loads and probes read) and the scene index ``fluid_ids``; and the hash grid, built over the old
order, is rebuilt. An output recorded right after a reorder then equals the one of an unreordered
run up to the order of the sums (tests/sim/test_reorder.py).
"""

from __future__ import annotations

import numpy as np
import warp as wp

from .kernels import reorder as rk


class CellReorder:
    """Sorts a solver's fluid particles by grid cell; holds the scratch arrays of the sort."""

    def __init__(self, solver):
        m = solver.model
        nf = m.n_fluid
        d = m.device
        if m.grid_dims[0] * m.grid_dims[1] * m.grid_dims[2] >= 2**31:
            raise ValueError("the hash grid has 2^31 cells or more: too many to reorder by cell (reorder_every=0)")
        self.solver = solver
        self.keys = wp.zeros(2 * nf, dtype=wp.int32, device=d)
        """Cell key of each fluid particle (radix sort needs twice the length), int32."""
        self.order = wp.zeros(2 * nf, dtype=wp.int32, device=d)
        """Old index of the particle that takes each new slot, int32."""
        self.v3 = wp.zeros(nf, dtype=wp.vec3, device=d)
        self.f = wp.zeros(nf, dtype=float, device=d)
        self.i = wp.zeros(nf, dtype=wp.int32, device=d)
        self.lo = wp.vec3(*np.asarray(m.scene.domain[0] - 2.0 * m.cell, dtype=np.float32))
        """Lower corner of the cell lattice of the keys (m)."""

    def apply(self, state):
        """Permute ``state``'s fluid particles (the buffer the last step wrote) into cell order.

        Only ``state``'s fluid part is permuted among the two State buffers: the other buffer's
        fluid arrays are all outputs of the next step.
        """
        s = self.solver
        m = s.model
        nf = m.n_fluid
        if nf < 2:
            return
        d = m.device
        wp.launch(rk.cell_keys, dim=nf, inputs=[state.x, self.lo, 1.0 / m.cell, wp.vec3i(*m.grid_dims),
                                                 self.keys, self.order], device=d)
        wp.utils.radix_sort_pairs(self.keys, self.order, nf)
        for arr in (state.x, state.x_lo, state.v, state.a, s.v_eval):
            wp.launch(rk.gather_vec3, dim=nf, inputs=[arr, self.order, self.v3], device=d)
            wp.copy(arr, self.v3, count=nf)
        for arr in (state.rho, state.drho, m.mass, s.rho_eval, s.p):
            wp.launch(rk.gather_float, dim=nf, inputs=[arr, self.order, self.f], device=d)
            wp.copy(arr, self.f, count=nf)
        wp.launch(rk.gather_int, dim=nf, inputs=[s.fluid_ids, self.order, self.i], device=d)
        wp.copy(s.fluid_ids, self.i, count=nf)
        # the grid of the last step indexes the old order; the output-time passes read it
        s.build_grid(state)
