"""CsrPartial: a partial on a fixed sparsity, declared to OpenMDAO as a CSR sub-Jacobian."""
import numpy as np
import scipy.sparse as sp


class CsrPartial:
    """Fixed sparsity (rows, cols) of one partial, declared and set as a CSR matrix.

    OpenMDAO applies a sub-Jacobian declared by rows/cols with np.bincount over its entries in every
    product (a scatter with temporaries per product), a CSR one with scipy's compiled sparse product,
    several times cheaper. The partials the coupled loop applies
    in every Gauss-Seidel sweep, or once per adjoint solve, are declared this way.

    rows, cols : (nnz,) int, unique (row, col) pairs; shape : (size of, size wrt)
    """

    def __init__(self, rows, cols, shape):
        self.rows = np.asarray(rows, dtype=np.int64).ravel()
        self.cols = np.asarray(cols, dtype=np.int64).ravel()
        self.shape = tuple(shape)
        n = self.rows.size
        if n and _row_major(self.rows, self.cols, self.shape):
            # already in CSR order (sorted, no repeats): the CSR structure without a conversion
            indptr = np.zeros(self.shape[0] + 1, dtype=np.int64)
            np.cumsum(np.bincount(self.rows, minlength=self.shape[0]), out=indptr[1:])
            self._index = sp.csr_matrix((np.arange(1, n + 1), self.cols, indptr), shape=self.shape)
            self._order = None
            return
        # position (+1) of each stored CSR entry in (rows, cols) order
        self._index = sp.csr_matrix((np.arange(1, n + 1), (self.rows, self.cols)), shape=self.shape)
        if self._index.nnz != n:
            raise ValueError(f"CsrPartial: the sparsity {self.shape} repeats (row, col) entries")
        self._order = self._index.data - 1

    @property
    def size(self):
        return self.rows.size

    def matrix(self, values=None):
        """The partial as a CSR matrix; ``values`` (nnz,) in (rows, cols) order (None: ones, the
        template to declare with ``declare_partials(of, wrt, val=...)``)."""
        if values is None:
            data = np.ones(self.size)
        elif self._order is None:
            data = np.array(values).ravel()
        else:
            data = np.asarray(values).ravel()[self._order]
        return sp.csr_matrix((data, self._index.indices, self._index.indptr), shape=self.shape)


def _row_major(rows, cols, shape):
    """Whether (rows, cols) lie inside ``shape`` and are strictly increasing in CSR order."""
    if rows.min() < 0 or rows.max() >= shape[0] or cols.min() < 0 or cols.max() >= shape[1]:
        return False
    if rows.size < 2:
        return True
    key = rows * shape[1]                  # < n_rows n_cols: inside int64 for any OpenMDAO variable sizes
    key += cols
    return bool(np.all(key[1:] > key[:-1]))
