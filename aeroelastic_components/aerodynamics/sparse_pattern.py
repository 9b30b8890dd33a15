"""Fixed sparsity pattern with duplicate (row, col) entries summed, for OpenMDAO rows/cols partials."""
import numpy as np

from ..common.sparse_entries import unique_entries


class SummedPattern:
    """Unique (rows, cols) of a raw entry list; ``values(raw)`` sums the raw values per unique entry.

    Parameters
    ----------
    rows, cols : int arrays of equal length (raw entries, duplicates allowed)
    n_cols     : number of columns of the Jacobian (for the linear key)
    """

    def __init__(self, rows, cols, n_cols):
        rows = np.asarray(rows, dtype=np.int64).ravel()
        cols = np.asarray(cols, dtype=np.int64).ravel()
        n_rows = int(rows.max()) + 1 if rows.size else 0
        # row-major unique entries (the sorted keys rows * n_cols + cols)
        self.cols, self.rows, self._inverse = unique_entries(cols, rows, int(n_cols), n_rows)
        self._n = len(self.rows)

    def values(self, raw):
        raw = np.asarray(raw).ravel()
        if np.iscomplexobj(raw):
            return (np.bincount(self._inverse, weights=raw.real, minlength=self._n)
                    + 1j * np.bincount(self._inverse, weights=raw.imag, minlength=self._n))
        return np.bincount(self._inverse, weights=raw, minlength=self._n)
