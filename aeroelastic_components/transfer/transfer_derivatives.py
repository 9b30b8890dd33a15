"""Derivatives of u = G(x_aero0, x_struct0) u_struct and f = G^T f_aero w.r.t. the coordinates.

Method: exact complex step (step 1e-30 i, no subtractive error) on the complex-safe kernel
of ``transfer_matrix``, with the coordinates perturbed in colour groups so that one build of
G gives many derivatives at once:

* x_aero0: the rows of point p depend only on p's own coordinates (the spline frame comes
  from the beam nodes), so 3 builds (x, y, z of all points at once) give all of dG/dx_aero0.
* x_struct0: the rows of point p depend on the nodes of its rigid-link element (a, a + 1),
  of its spline interval (i, i + 1, with |a - i| <= 1) and, for the spline, on the segment's
  first and last node (spline axis). The first node, the last node and the interior nodes
  k = m mod 4 (m = 0..3) form 6 groups in which every point sees at most one perturbed node:
  18 builds. For the global spline (flexible attachments) every point depends on every node
  of its segment: one build per node and coordinate.

Each build gives Im(G)/h = dG/dx_e(r) for every row r, where e(r) is the one perturbed
coordinate row r depends on; contracting with u (or f) gives the Jacobians. The builds are kept as
COO of their nonzero imaginary parts, and so are the contraction maps (no CSR assembly: they are
only contracted).
"""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from aeroelastic_components.transfer.attachment_kernel import complex_step_passes, nonzero_entries
from aeroelastic_components.transfer.contraction_kernel import coo_matvec, kron_map_entries
from aeroelastic_components.transfer.transfer_matrix import (
    BeamSplineOptions, build_surface_blocks, check_array, check_coordinates, check_method, global_blocks)

STEP = 1e-30


@dataclass
class Coo:
    """Sparse entries (row, col, data) that are only contracted, never assembled (a scipy COO
    matrix checks its indices on creation)."""
    row: np.ndarray
    col: np.ndarray
    data: np.ndarray


def _imaginary_part(blocks, aero_layout, beam_layout):
    """Im(G) / STEP of a complex build (global numbering), its nonzero entries only (duplicates,
    the in-plane and spline parts of one entry, are summed where it is used)."""
    rows, cols, vals = [], [], []
    for r, c, v in global_blocks(blocks, aero_layout, beam_layout):
        nz = v.imag != 0.0
        rows.append(r[nz])
        cols.append(c[nz])
        vals.append(v.imag[nz] / STEP)
    return Coo(np.concatenate(rows), np.concatenate(cols), np.concatenate(vals))


class ContractionMap:
    """D with (values of a coordinate partial on its declared sparsity) = D @ v, kept as COO:
    (place in the sparsity, entry of v, value), duplicates summed by the product
    (contraction_kernel.coo_matvec). Assembling D as CSR would sort and sum its entries once per
    geometry, for a map used once per flight point."""

    def __init__(self, place, col, val, shape):
        self.place, self.col, self.val, self.shape = place, col, val, shape

    def __matmul__(self, v):
        return coo_matvec(self.place, self.col, self.val, np.ascontiguousarray(v, dtype=float), self.shape[0])


def _complex_step_builds(x_aero0, x_struct0, real_blocks, perturbations, args):
    """Im(G)/STEP (nonzero entries) of one complex-step build per perturbation (j, nodes), as
    start (n_pass + 1,) and the concatenated rows, cols, vals (pass k at start[k]:start[k + 1]):
    i STEP added to coordinate j of every aero point (nodes None) or of the beam nodes in the
    boolean mask nodes. The rigid link and the local spline run all builds of a surface in one
    compiled call (attachment_kernel.complex_step_passes: no Python loop over the 21 builds and
    their nonzeros); the global spline (flexible attachments) builds each
    through transfer_matrix."""
    aero_layout, beam_layout = args[0], args[1]
    if any(blk.depends is None for blk in real_blocks.values()):
        builds = []
        for j, nodes in perturbations:
            xa, xs = x_aero0.astype(complex), x_struct0.astype(complex)
            if nodes is None:
                xa[:, j] += 1j * STEP
            else:
                xs[nodes, j] += 1j * STEP
            builds.append(_imaginary_part(build_surface_blocks(xa, xs, *args, like=real_blocks),
                                          aero_layout, beam_layout))
        start = np.cumsum([0] + [len(b.data) for b in builds])
        return (start,) + tuple(np.concatenate([getattr(b, f) for b in builds]) for f in ("row", "col", "data"))
    spline = args[2] != "rigid_link"
    coord = np.array([j for j, _ in perturbations])
    of_points = np.array([nodes is None for _, nodes in perturbations])
    all_nodes = np.array([np.zeros(beam_layout.n_nodes, bool) if nodes is None else nodes for _, nodes in perturbations])
    n_entries = [len(real_blocks[surf.name].choice.rows) for surf in aero_layout.surfaces]
    vals = np.empty((len(perturbations), sum(n_entries)))
    rows, cols = [], []
    for surf, offset in zip(aero_layout.surfaces, np.cumsum([0] + n_entries[:-1])):
        seg, points = beam_layout.spline_segment(surf.name), aero_layout.point_slice(surf.name)
        c = real_blocks[surf.name].choice
        complex_step_passes(np.ascontiguousarray(x_aero0[points]),
                            np.ascontiguousarray(x_struct0[seg.first_node:seg.last_node + 1]),
                            c.a, c.low, c.high, c.i, c.before, c.after, spline, coord, of_points,
                            np.ascontiguousarray(all_nodes[:, seg.first_node:seg.last_node + 1]), STEP,
                            vals, offset)                    # (in the block's COO order: surface_block)
        rows.append(c.rows + 3 * points.start)
        cols.append(c.cols + 6 * seg.first_node)
    return nonzero_entries(vals, np.concatenate(rows).astype(np.int32), np.concatenate(cols).astype(np.int32))


class TransferDerivatives:
    """dG/d(coordinates) at one geometry, ready to contract with u_struct or f_aero.

    Parameters
    ----------
    x_aero0 : (n_points, 3) m; x_struct0 : (n_nodes, 3) m
    aero_layout, beam_layout, method, spline_options : as ``transfer_matrix``
    """

    def __init__(self, x_aero0, x_struct0, aero_layout, beam_layout, method="rigid_link",
                 spline_options=BeamSplineOptions()):
        check_method(method)
        x_aero0, x_struct0 = check_coordinates(x_aero0, x_struct0, aero_layout, beam_layout)
        self.aero_layout, self.beam_layout = aero_layout, beam_layout
        self.n_rows = 3 * aero_layout.n_points
        self.n_cols = 6 * beam_layout.n_nodes
        args = (aero_layout, beam_layout, method, spline_options)
        real_blocks = build_surface_blocks(x_aero0, x_struct0, *args)
        point_of_row = np.arange(self.n_rows) // 3

        # --- aero coordinates: all points' coordinate j at once
        perturbations = [(j, None) for j in range(3)]
        aero_coords = [3 * point_of_row + j for j in range(3)]

        # --- struct coordinates: colour groups of nodes per segment
        groups = {}
        for surf in aero_layout.surfaces:
            seg = beam_layout.spline_segment(surf.name)
            nn = seg.last_node - seg.first_node + 1
            if real_blocks[surf.name].depends is None:
                g = [np.array([k]) for k in range(nn)]
            else:
                inner = np.arange(1, nn - 1)
                g = [np.array([0]), np.array([nn - 1])] + [inner[inner % 4 == m] for m in range(4)]
            groups[surf.name] = [seg.first_node + k for k in g if len(k)]
        n_groups = max(len(g) for g in groups.values())
        struct_coords = []
        for ig in range(n_groups):
            perturbed = np.zeros(beam_layout.n_nodes, dtype=bool)
            for name, g in groups.items():
                if ig < len(g):
                    perturbed[g[ig]] = True
            node_of_row = np.full(self.n_rows, -1)
            for surf in aero_layout.surfaces:
                seg = beam_layout.spline_segment(surf.name)
                rows = slice(3 * aero_layout.point_slice(surf.name).start,
                             3 * aero_layout.point_slice(surf.name).stop)
                depends = real_blocks[surf.name].depends
                if depends is None:
                    hit = np.nonzero(perturbed[seg.first_node:seg.last_node + 1])[0]
                    if len(hit) > 1:  # pragma: no cover - guarded by the grouping above
                        raise RuntimeError("transfer derivatives: two perturbed nodes in a global spline")
                    node = np.full(surf.n_points, seg.first_node + hit[0] if len(hit) else -1)
                else:
                    cand = depends + seg.first_node
                    mark = perturbed[cand]
                    node = np.where(mark, cand, -1).max(axis=1)
                    low = np.where(mark, cand, np.iinfo(int).max).min(axis=1)
                    if np.any(mark.any(axis=1) & (low != node)):  # pragma: no cover - guarded by the colouring
                        raise RuntimeError("transfer derivatives: colouring saw two perturbed nodes for one point")
                node_of_row[rows] = np.repeat(node, 3)
            for j in range(3):
                perturbations.append((j, perturbed))
                struct_coords.append(np.where(node_of_row >= 0, 3 * node_of_row + j, -1))

        self._entries = _complex_step_builds(x_aero0, x_struct0, real_blocks, perturbations, args)
        self._coords = np.array(aero_coords + struct_coords)

    def _pass_range(self, wrt):
        """(first, last + 1) of the passes w.r.t. wrt: the 3 aero ones first, then the beam's."""
        return (0, 3) if wrt == "x_aero0" else (3, len(self._coords))

    def _passes(self, wrt):
        """[(Coo of the build's nonzero Im(G)/STEP, coordinate per row)] of the passes w.r.t. wrt."""
        start, rows, cols, vals = self._entries
        first, last = self._pass_range(wrt)
        return [(Coo(rows[start[k]:start[k + 1]], cols[start[k]:start[k + 1]], vals[start[k]:start[k + 1]]),
                 self._coords[k]) for k in range(first, last)]

    @staticmethod
    def _contract_u(passes, u, shape):
        rows, cols, vals = [], [], []
        for gi, coord in passes:
            v = np.bincount(gi.row, gi.data * u[gi.col], minlength=shape[0])
            keep = coord >= 0
            rows.append(np.nonzero(keep)[0])
            cols.append(coord[keep])
            vals.append(v[keep])
        return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=shape)

    @staticmethod
    def _contract_f(passes, f, shape):
        rows, cols, vals = [], [], []
        for c, coord in passes:
            e = coord[c.row]
            keep = e >= 0
            rows.append(c.col[keep])
            cols.append(e[keep])
            vals.append(c.data[keep] * f[c.row[keep]])
        return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=shape)

    def contraction_map(self, of, wrt, pattern):
        """ContractionMap D with (values of d of/d wrt on a declared sparsity) = D @ v.

        v is u_struct (of = 'u_aero') or f_aero.ravel() (of = 'f_struct'); wrt is 'x_aero0' or
        'x_struct0'; pattern the declared Kronecker sparsity (transfer_cache.DeclaredPattern). The
        partials are linear in v, so after one build per geometry a new u or f costs one product.
        Raises RuntimeError if an entry falls outside the pattern.
        """
        first, last = self._pass_range(wrt)
        m = pattern.mask
        place, col, val, outside = kron_map_entries(*self._entries, self._coords, first, last, of == "u_aero",
                                                    m.indptr.astype(np.int64), m.indices.astype(np.int64),
                                                    *pattern.block)
        if outside:
            raise RuntimeError(f"d{of}/d{wrt}: the aero points now attach to beam nodes outside the "
                               f"sparsity declared at setup (the coordinates moved too far from "
                               f"x_aero0_ref/x_struct0_ref); raise the option pattern_margin or give "
                               f"reference coordinates closer to the run")
        return ContractionMap(place, col, val, (pattern.size, self.n_cols if of == "u_aero" else self.n_rows))

    def d_u_aero_d_x_aero0(self, u_struct):
        """d(G u)/d x_aero0, CSR (3 n_points, 3 n_points)."""
        u = check_array(u_struct, "u_struct", (self.n_cols,))
        return self._contract_u(self._passes("x_aero0"), u, (self.n_rows, self.n_rows))

    def d_u_aero_d_x_struct0(self, u_struct):
        """d(G u)/d x_struct0, CSR (3 n_points, 3 n_nodes)."""
        u = check_array(u_struct, "u_struct", (self.n_cols,))
        return self._contract_u(self._passes("x_struct0"), u, (self.n_rows, self.n_cols // 2))

    def d_f_struct_d_x_aero0(self, f_aero):
        """d(G^T f)/d x_aero0, CSR (6 n_nodes, 3 n_points)."""
        f = check_array(f_aero, "f_aero", (self.n_rows // 3, 3)).ravel()
        return self._contract_f(self._passes("x_aero0"), f, (self.n_cols, self.n_rows))

    def d_f_struct_d_x_struct0(self, f_aero):
        """d(G^T f)/d x_struct0, CSR (6 n_nodes, 3 n_nodes)."""
        f = check_array(f_aero, "f_aero", (self.n_rows // 3, 3)).ravel()
        return self._contract_f(self._passes("x_struct0"), f, (self.n_cols, self.n_cols // 2))
