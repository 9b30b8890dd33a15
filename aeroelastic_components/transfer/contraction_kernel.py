"""Compiled contraction maps of the transfer's coordinate derivatives (transfer_derivatives).

A complex-step pass k of G gives Im(G)/h on entries (r, c) of G, each the derivative of G[r, c]
w.r.t. the one perturbed coordinate e = coords[k, r] its row depends on. The partial of
u_aero = G u_struct w.r.t. that coordinate gets Im(G)[r, c] u[c] at (r, e); the partial of
f_struct = G^T f_aero gets Im(G)[r, c] f[r] at (c, e). The declared sparsities of these partials
are Kronecker patterns kron(M, ones(br, bc)) of a node/point mask M (transfer_cache.partial_patterns),
so the place of (row, e) is found from M's CSR: block (row // br, e // bc), offset
(row % br) bc + e % bc.
"""
import numpy as np
from numba import njit


@njit(cache=True)
def kron_map_entries(start, rows, cols, vals, coords, first_pass, last_pass, of_u, indptr, indices, br, bc):
    """COO (place, column of v, value) of the contraction map D, values = D @ v.

    start (n_pass + 1,), rows, cols, vals: the passes' entries (pass k at start[k]:start[k + 1]);
    coords (n_pass, n_rows) the coordinate each row depends on per pass (-1: none); passes
    first_pass..last_pass - 1 are contracted. of_u: partial of u_aero (pattern row r, column of v c)
    or of f_struct (pattern row c, column of v r). indptr, indices: CSR of the canonical mask M,
    blocks (br, bc). Returns place, col, val and the number of entries outside the pattern.
    """
    n = start[last_pass] - start[first_pass]
    place = np.empty(n, dtype=np.int64)
    col = np.empty(n, dtype=np.int64)
    val = np.empty(n)
    count, outside = 0, 0
    for k in range(first_pass, last_pass):
        for t in range(start[k], start[k + 1]):
            r = rows[t]
            e = coords[k, r]
            if e < 0:
                continue
            row = r if of_u else cols[t]
            rb, cb = row // br, e // bc
            lo, hi = indptr[rb], indptr[rb + 1]
            while lo < hi:                        # the block in M's sorted row rb
                mid = (lo + hi) // 2
                if indices[mid] < cb:
                    lo = mid + 1
                else:
                    hi = mid
            if lo == indptr[rb + 1] or indices[lo] != cb:
                outside += 1
                continue
            place[count] = lo * br * bc + (row % br) * bc + e % bc
            col[count] = cols[t] if of_u else r
            val[count] = vals[t]
            count += 1
    return place[:count], col[:count], val[:count], outside


@njit(cache=True)
def coo_matvec(place, col, val, v, n_out):
    """D @ v for D as COO (place, col, val), duplicates summed."""
    out = np.zeros(n_out)
    for t in range(place.shape[0]):
        out[place[t]] += val[t] * v[col[t]]
    return out
