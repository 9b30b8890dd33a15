"""G and its coordinate derivatives cached per geometry, and the sparsity of the partials.

Shared by ``DisplacementTransfer`` and ``LoadTransfer`` (one kernel, no duplicated code).
"""
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from aeroelastic_components.common.csr_partial import CsrPartial
from aeroelastic_components.transfer.transfer_derivatives import TransferDerivatives
from aeroelastic_components.transfer.transfer_matrix import transfer_matrix


class TransferCache:
    """G(x_aero0, x_struct0) rebuilt only when the coordinates change (exact array comparison).

    Derivatives w.r.t. the coordinates are built lazily, once per geometry. ``shared`` returns one
    cache per (layouts, method, spline options), so a DisplacementTransfer and a LoadTransfer on the
    same model (or several flight points) build G and its derivatives once.
    """
    _registry = {}

    @classmethod
    def shared(cls, aero_layout, beam_layout, method, spline_options):
        key = (aero_layout, beam_layout, method, spline_options)
        if key not in cls._registry:
            if len(cls._registry) > 16:      # keep the registry small (one geometry per key anyway)
                cls._registry.pop(next(iter(cls._registry)))
            cls._registry[key] = cls(aero_layout, beam_layout, method, spline_options)
        return cls._registry[key]

    def __init__(self, aero_layout, beam_layout, method, spline_options):
        self.args = (aero_layout, beam_layout, method, spline_options)
        self._key = None
        self._g = None
        self._deriv = None
        self._patterns = (None, None, None)     # (g_ref, margin, PartialPatterns) of the last call
        self.n_builds = 0        # also the geometry version: components key their linearisation on it

    def _update(self, x_aero0, x_struct0):
        key = self._key
        if key is None or not (np.array_equal(key[0], x_aero0) and np.array_equal(key[1], x_struct0)
                               and key[0].dtype == np.asarray(x_aero0).dtype
                               and key[1].dtype == np.asarray(x_struct0).dtype):
            self._g = transfer_matrix(x_aero0, x_struct0, *self.args)
            self._deriv = None
            self._key = (np.array(x_aero0, copy=True), np.array(x_struct0, copy=True))
            self.n_builds += 1

    def matrix(self, x_aero0, x_struct0):
        """G (CSR, 3 n_points x 6 n_nodes) at these coordinates."""
        self._update(x_aero0, x_struct0)
        return self._g

    def partial_patterns(self, g_ref, margin):
        """``partial_patterns`` of this cache's layouts and method, shared by every transfer that
        asks with the same ``g_ref`` object (or None) and margin."""
        ref, m, patterns = self._patterns
        if patterns is None or ref is not g_ref or m != margin:
            patterns = partial_patterns(self.args[0], self.args[1], self.args[2], g_ref, margin)
            self._patterns = (g_ref, margin, patterns)
        return patterns

    def derivatives(self, x_aero0, x_struct0):
        """TransferDerivatives at these coordinates."""
        self._update(x_aero0, x_struct0)
        if self._deriv is None:
            self._deriv = TransferDerivatives(x_aero0, x_struct0, *self.args)
        return self._deriv


@dataclass
class DeclaredPattern:
    """Fixed sparsity (rows, cols) of one partial, with a check that a matrix fits in it.

    mask, block: the pattern is kron(mask, ones(block)) in the entry order of _kron_pattern
    (mask a canonical CSR: contraction_kernel finds places from it)."""
    rows: np.ndarray
    cols: np.ndarray
    shape: tuple
    of: str
    wrt: str
    mask: sp.csr_matrix
    block: tuple

    def __post_init__(self):
        self._csr = None

    @property
    def size(self):
        return len(self.rows)

    def _partial(self):
        """The CsrPartial of this sparsity (built once): its CSR values."""
        if self._csr is None:
            try:
                self._csr = CsrPartial(self.rows, self.cols, self.shape)
            except ValueError:
                raise RuntimeError(f"d{self.of}/d{self.wrt}: the declared sparsity repeats entries") from None
        return self._csr

    def csr(self, values=None):
        """The partial as a CSR matrix on the declared sparsity (csr_partial.CsrPartial); ``values``
        in (rows, cols) order (None: ones, the template to declare)."""
        return self._partial().matrix(values)

    def values(self, matrix):
        """Values of the sparse ``matrix`` at (rows, cols); RuntimeError if it has entries outside."""
        m = sp.csr_matrix(matrix)
        vals = np.asarray(m[self.rows, self.cols]).ravel()
        outside = np.abs(m).sum() - np.abs(vals).sum()
        if outside > 1e-12 * max(1.0, np.abs(vals).sum()):
            raise RuntimeError(
                f"d{self.of}/d{self.wrt}: the aero points now attach to beam nodes outside the sparsity "
                f"declared at setup (the coordinates moved too far from x_aero0_ref/x_struct0_ref); "
                f"raise the option pattern_margin or give reference coordinates closer to the run")
        return vals


def _kron_pattern(node_mask, block):
    """rows, cols of kron(node_mask, ones(block)), ordered by (mask entry in CSR order, row and
    column in the block), and node_mask as the canonical CSR (sorted, no duplicates) they follow."""
    mask = sp.csr_matrix(node_mask, dtype=bool)
    mask.sum_duplicates()                      # (also sorts the indices)
    c = mask.tocoo()
    br, bc = block
    rows = (br * c.row[:, None, None] + np.arange(br)[None, :, None] + 0 * np.arange(bc)[None, None, :]).ravel()
    cols = (bc * c.col[:, None, None] + 0 * np.arange(br)[None, :, None] + np.arange(bc)[None, None, :]).ravel()
    return rows, cols, mask


def attachment_windows(aero_layout, beam_layout, method, g_ref=None, margin=2):
    """Boolean CSR matrices (n_points x n_nodes): which nodes each aero point may attach to
    (``attach``), and whose coordinates its rows may depend on (``depend``).

    g_ref : G at reference coordinates (or None: every node of the point's segment)
    margin : number of extra nodes on each side of the reference window
    """
    n_points = aero_layout.n_points
    lo = np.empty(n_points, dtype=int)
    hi = np.empty(n_points, dtype=int)
    first = np.empty(n_points, dtype=int)
    last = np.empty(n_points, dtype=int)
    for surf in aero_layout.surfaces:
        seg = beam_layout.spline_segment(surf.name)
        sl = aero_layout.point_slice(surf.name)
        first[sl], last[sl] = seg.first_node, seg.last_node
    if g_ref is None:
        lo[:], hi[:] = first, last
    else:
        c = sp.coo_matrix(g_ref)
        # int64 like lo and hi: ufunc.at takes its fast loop only for matching dtypes
        point, node = c.row.astype(np.int64) // 3, c.col.astype(np.int64) // 6
        lo[:] = np.iinfo(int).max
        hi[:] = -1
        np.minimum.at(lo, point, node)
        np.maximum.at(hi, point, node)
        lo = np.maximum(lo - margin, first)
        hi = np.minimum(hi + margin, last)
    width = hi - lo + 1
    rows = np.repeat(np.arange(n_points), width)
    cols = (lo[:, None] + np.arange(width.max())[None, :])[np.arange(width.max())[None, :] < width[:, None]]
    shape = (n_points, beam_layout.n_nodes)
    attach = sp.csr_matrix((np.ones(len(rows), dtype=bool), (rows, cols)), shape=shape)
    depend = attach
    if method == "beam_spline":  # the spline axis runs through the segment's first and last node
        ends = sp.csr_matrix((np.ones(2 * n_points, dtype=bool),
                              (np.tile(np.arange(n_points), 2), np.concatenate([first, last]))), shape=shape)
        depend = ((attach + ends) > 0).astype(bool)
    return attach, depend


MAX_PATTERN_ENTRIES = 20_000_000
"""Largest declared sparsity (entries of one partial) accepted at setup."""


def _check_size(n_entries, what):
    if n_entries > MAX_PATTERN_ENTRIES:
        raise ValueError(f"x_aero0_ref/x_struct0_ref: the declared partial {what} would hold {n_entries:.3g} "
                         f"entries (> {MAX_PATTERN_ENTRIES:.0e}) because every aero point may attach to every "
                         f"node of its segment; give the jig coordinates as x_aero0_ref and x_struct0_ref "
                         f"(and local spline options dz = dthx = dthy = 0) so the sparsity follows the "
                         f"attachment windows")


def partial_patterns(aero_layout, beam_layout, method, g_ref=None, margin=2):
    """Declared sparsity of every partial of the two transfers: a read-only mapping with keys
    ('u_aero', 'u_struct'), ('u_aero', 'x_aero0'), ('u_aero', 'x_struct0'), ('f_struct', 'f_aero'),
    ('f_struct', 'x_aero0'), ('f_struct', 'x_struct0') -> DeclaredPattern, each built on first use
    (an analysis declares no coordinate partials and so never builds those)."""
    return PartialPatterns(aero_layout, beam_layout, method, g_ref, margin)


class PartialPatterns(Mapping):
    """The DeclaredPattern of each transfer partial (see ``partial_patterns``), built lazily."""

    KEYS = (("u_aero", "u_struct"), ("u_aero", "x_aero0"), ("u_aero", "x_struct0"),
            ("f_struct", "f_aero"), ("f_struct", "x_aero0"), ("f_struct", "x_struct0"))

    def __init__(self, aero_layout, beam_layout, method, g_ref=None, margin=2):
        self.attach, self.depend = attachment_windows(aero_layout, beam_layout, method, g_ref, margin)
        _check_size(18 * self.attach.nnz, "du_aero/du_struct")
        self.n_points, self.n_nodes = aero_layout.n_points, beam_layout.n_nodes
        self._built = {}

    def __iter__(self):
        return iter(self.KEYS)

    def __len__(self):
        return len(self.KEYS)

    def __getitem__(self, key):
        if key not in self._built:
            if key not in self.KEYS:
                raise KeyError(key)
            self._built[key] = self._build(*key)
        return self._built[key]

    def _build(self, of, wrt):
        n3p, n6, n3s = 3 * self.n_points, 6 * self.n_nodes, 3 * self.n_nodes
        if (of, wrt) == ("f_struct", "f_aero"):      # G^T: the transpose of du_aero/du_struct
            g = self["u_aero", "u_struct"]
            return DeclaredPattern(g.cols, g.rows, (n6, n3p), of, wrt, None, None)
        if (of, wrt) == ("u_aero", "u_struct"):
            mask, block, shape = self.attach, (3, 6), (n3p, n6)
        elif (of, wrt) == ("u_aero", "x_aero0"):
            mask, block, shape = sp.identity(self.n_points, dtype=bool, format="csr"), (3, 3), (n3p, n3p)
        elif (of, wrt) == ("u_aero", "x_struct0"):
            mask, block, shape = self.depend, (3, 3), (n3p, n3s)
        elif (of, wrt) == ("f_struct", "x_aero0"):
            mask, block, shape = self.attach.T, (6, 3), (n6, n3p)
        else:
            mask = (self.attach.T.astype(float) @ self.depend.astype(float)) > 0
            _check_size(18 * mask.nnz, "df_struct/dx_struct0")
            block, shape = (6, 3), (n6, n3s)
        r, c, m = _kron_pattern(mask, block)
        return DeclaredPattern(r, c, shape, of, wrt, m, block)
