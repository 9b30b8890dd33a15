"""Sparsity helpers: unique_entries against np.unique, CsrPartial's CSR-order shortcut against
scipy's COO conversion. Integer index arrays, so the comparisons are exact."""
import numpy as np
import pytest
import scipy.sparse as sp

from aeroelastic_components.common.csr_partial import CsrPartial
from aeroelastic_components.common.sparse_entries import unique_entries


def _entries(n_rows, n_cols, n, spread, seed):
    """n (row, col) pairs with repeats, each row within ``spread`` of the column's diagonal place."""
    rng = np.random.default_rng(seed)
    cols = rng.integers(0, n_cols, n)
    rows = np.clip(cols * n_rows // n_cols + rng.integers(-spread, spread + 1, n), 0, n_rows - 1)
    return rows.astype(np.int64), cols.astype(np.int64)


@pytest.mark.parametrize("n_rows, n_cols, n, spread", [
    (60, 50, 2000, 4),         # banded: the slot scan
    (600, 5, 300, 600),        # spread out (ranges of ~600 rows in 5 columns): the sort
    (5, 3, 1, 1),              # one entry
    (40, 40, 0, 1),            # none
])
def test_unique_entries_is_np_unique(n_rows, n_cols, n, spread):
    rows, cols = _entries(n_rows, n_cols, n, spread, seed=n)
    uniq, inverse = np.unique(cols * n_rows + rows, return_inverse=True)
    ur, uc, inv = unique_entries(rows, cols, n_rows, n_cols)
    np.testing.assert_array_equal(ur, uniq % n_rows)
    np.testing.assert_array_equal(uc, uniq // n_rows)
    np.testing.assert_array_equal(inv, inverse)
    assert ur.dtype == uc.dtype == np.int64


@pytest.mark.parametrize("csr_order", [True, False])
def test_csr_partial_structure_and_values(csr_order):
    rows, cols = _entries(30, 40, 400, 6, seed=1)
    r, c, _ = unique_entries(cols, rows, 40, 30)        # unique pairs, row-major (CSR order)
    rows, cols = c, r
    if not csr_order:
        perm = np.random.default_rng(2).permutation(rows.size)
        rows, cols = rows[perm], cols[perm]
    vals = np.random.default_rng(3).standard_normal(rows.size)
    ref = sp.coo_matrix((vals, (rows, cols)), shape=(30, 40)).tocsr()
    m = CsrPartial(rows, cols, (30, 40)).matrix(vals)
    np.testing.assert_array_equal(m.indptr, ref.indptr)
    np.testing.assert_array_equal(m.indices, ref.indices)
    np.testing.assert_array_equal(m.data, ref.data)
    with pytest.raises(ValueError, match="repeats"):
        CsrPartial(np.r_[rows, rows[:1]], np.r_[cols, cols[:1]], (30, 40))
