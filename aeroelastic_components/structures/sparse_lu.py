"""SparseLU: ``solve(b, trans)`` of the beam system with SuperLU's own triangular solves.

The factors Pr K Pc = L U come from ``scipy.sparse.linalg.splu``; both directions (K x = b and
K^T x = b) use ``SuperLU.solve`` on them. Its supernodal solve is backward stable with the bound
of an LU solve, (K + dK) x = b with |Pr dK Pc| <= gamma_3n |L||U| (Higham, Accuracy and Stability
of Numerical Algorithms, 2nd ed., Thm 9.4); a column-by-column solve of the same factors has the
same bound but a different summation order, hence a residual that differs from SuperLU's by a
machine-dependent factor, and one step of iterative refinement to make up for that costs a
product with K on top of two solves, no less than SuperLU's own solve. A
complex right-hand side with real factors (complex step of the loads only) is solved as its real
and imaginary parts: the solve is linear, so this is the complex solve.
"""
import numpy as np


class SparseLU:
    """``solve(b, trans='N'|'T')`` of a square sparse matrix from its scipy SuperLU object ``lu``.

    b is (n,) or (n, k), real or complex; the result has b's shape.
    """

    def __init__(self, lu, real_factors=None):
        """real_factors: whether lu holds real factors (None: read from lu.U, which scipy copies)."""
        self._lu = lu
        self._real_factors = not np.iscomplexobj(lu.U.data) if real_factors is None else bool(real_factors)

    def solve(self, b, trans="N"):
        if trans not in ("N", "T"):
            raise ValueError(f"SparseLU.solve: trans must be 'N' or 'T', got {trans!r}")
        b = np.asarray(b)
        if self._real_factors and np.iscomplexobj(b):   # SuperLU will not cast complex b to real factors
            return self._by_parts(b, trans)
        return self._lu.solve(b, trans=trans)

    def _by_parts(self, b, trans):
        return self._lu.solve(np.ascontiguousarray(b.real), trans=trans) \
            + 1j * self._lu.solve(np.ascontiguousarray(b.imag), trans=trans)
