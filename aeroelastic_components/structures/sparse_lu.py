"""SparseLU: SuperLU's factors of the beam system, solved by compiled triangular sweeps.

scipy's ``splu(K).solve(b)`` on the finest seed beam (18 078 dofs, 206 k entries in L + U) takes
0.55-0.9 ms for 0.4 MFLOP: the call's overhead, not the arithmetic. The coupled loop's block
Gauss-Seidel makes one such solve per sweep (about 50 in the reverse totals of the finest model,
~10 per analysis). Here the same factors, Pr K Pc = L U (L unit lower, U upper, both CSC: scipy's
SuperLU convention Pr = I[perm_r]^T, Pc = I[:, perm_c]), are applied by four column-oriented
numba loops: x = Pc U^-1 L^-1 Pr b, and for K^T x = b, x = Pr^T L^-T U^-T Pc^T b. The columns'
row indices are sorted once, so each diagonal is the first entry of its column of L and the last
of its column of U.
"""
import numpy as np
from numba import njit


@njit(cache=True)
def _lower_unit_solve(indptr, indices, data, x):
    """x <- L^-1 x, L unit lower triangular (CSC, sorted, diagonal first: skipped)."""
    for j in range(x.shape[0]):
        xj = x[j]
        for p in range(indptr[j] + 1, indptr[j + 1]):
            x[indices[p]] -= data[p] * xj


@njit(cache=True)
def _upper_solve(indptr, indices, data, x):
    """x <- U^-1 x, U upper triangular (CSC, sorted, diagonal last)."""
    for j in range(x.shape[0] - 1, -1, -1):
        last = indptr[j + 1] - 1
        xj = x[j] / data[last]
        x[j] = xj
        for p in range(indptr[j], last):
            x[indices[p]] -= data[p] * xj


@njit(cache=True)
def _upper_transposed_solve(indptr, indices, data, x):
    """x <- U^-T x (row j of U^T is column j of U)."""
    for j in range(x.shape[0]):
        last = indptr[j + 1] - 1
        s = x[j]
        for p in range(indptr[j], last):
            s -= data[p] * x[indices[p]]
        x[j] = s / data[last]


@njit(cache=True)
def _lower_unit_transposed_solve(indptr, indices, data, x):
    """x <- L^-T x, L unit lower triangular."""
    for j in range(x.shape[0] - 1, -1, -1):
        s = x[j]
        for p in range(indptr[j] + 1, indptr[j + 1]):
            s -= data[p] * x[indices[p]]
        x[j] = s


class SparseLU:
    """``solve(b, trans='N'|'T')`` of a square sparse matrix from its scipy SuperLU object ``lu``
    (the same factors). A 2-D b, or factors whose columns do not start (L) / end (U) on the
    diagonal, go to SuperLU itself."""

    def __init__(self, lu):
        self._lu = lu
        L, U = lu.L.tocsc(copy=True), lu.U.tocsc(copy=True)
        L.sort_indices()
        U.sort_indices()
        n = lu.shape[0]
        cols = np.arange(n)
        self._compiled = bool(n and np.all(np.diff(L.indptr) > 0) and np.all(np.diff(U.indptr) > 0)
                              and np.array_equal(L.indices[L.indptr[:-1]], cols)
                              and np.array_equal(U.indices[U.indptr[1:] - 1], cols))
        self._l = (L.indptr.astype(np.int64), L.indices.astype(np.int64), L.data)
        self._u = (U.indptr.astype(np.int64), U.indices.astype(np.int64), U.data)
        self._perm_r, self._perm_c = lu.perm_r, lu.perm_c

    def solve(self, b, trans="N"):
        if trans not in ("N", "T"):
            raise ValueError(f"SparseLU.solve: trans must be 'N' or 'T', got {trans!r}")
        b = np.asarray(b)
        if b.ndim != 1 or not self._compiled:
            return self._lu.solve(b, trans=trans)
        x = np.empty(b.shape, dtype=np.result_type(b, self._l[2]))
        if trans == "N":                               # L U (Pc^T x) = Pr b
            x[self._perm_r] = b
            _lower_unit_solve(*self._l, x)
            _upper_solve(*self._u, x)
            return x[self._perm_c]
        x[self._perm_c] = b                            # U^T L^T (Pr x) = Pc^T b
        _upper_transposed_solve(*self._u, x)
        _lower_unit_transposed_solve(*self._l, x)
        return x[self._perm_r]
