"""unique_entries: the unique (row, col) pairs of a sparsity given with repeats, and where each pair went."""
import numpy as np


def unique_entries(rows, cols, n_rows, n_cols):
    """Unique (row, col) pairs sorted column-major, and the position of each input pair among them:
    the result of ``np.unique(cols * n_rows + rows, return_inverse=True)`` as (urows, ucols, inverse).

    rows, cols : (n,) int64 in [0, n_rows) and [0, n_cols). Returns urows, ucols (m,) int64 and
    inverse (n,) intp. Each column's rows are marked in a dense slot range [min row, max row] of
    that column, so the sort is a linear scan (a beam's or a lattice's columns span a few dozen
    rows); a spread-out pattern, whose ranges would not fit in a few times n, is sorted instead.
    Row-major order: swap the roles, ``unique_entries(cols, rows, n_cols, n_rows)``.
    """
    if rows.size == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, empty.astype(np.intp)
    lo = np.full(n_cols, n_rows, dtype=np.int64)
    hi = np.full(n_cols, -1, dtype=np.int64)
    np.minimum.at(lo, cols, rows)
    np.maximum.at(hi, cols, rows)
    start = np.zeros(n_cols + 1, dtype=np.int64)
    np.cumsum(np.maximum(hi - lo + 1, 0), out=start[1:])
    if start[-1] > 4 * rows.size + n_cols:
        return _sorted_entries(rows, cols, n_rows, n_cols)
    offset = start[:-1] - lo                     # slot of (row, col) = offset[col] + row
    slot = offset[cols]
    slot += rows
    taken = np.zeros(start[-1], dtype=bool)
    taken[slot] = True
    rank = np.zeros(start[-1] + 1, dtype=np.intp)   # rank[k]: taken slots before slot k
    np.cumsum(taken, out=rank[1:])
    ucols = np.repeat(np.arange(n_cols, dtype=np.int64), np.diff(rank[start]))
    urows = np.flatnonzero(taken)
    urows -= offset[ucols]
    return urows, ucols, rank[slot]


def _sorted_entries(rows, cols, n_rows, n_cols):
    """unique_entries by one stable sort of the keys cols * n_rows + rows (a merge sort, which runs
    through the already ordered stretches of a pattern built block by block)."""
    key = cols * n_rows + rows
    perm = np.argsort(key, kind="stable")
    key = key[perm]
    first = np.ones(key.size, dtype=bool)
    np.not_equal(key[1:], key[:-1], out=first[1:])
    inverse = np.empty(key.size, dtype=np.intp)
    inverse[perm] = np.cumsum(first) - 1
    key = key[first]
    return key % n_rows, key // n_rows, inverse
