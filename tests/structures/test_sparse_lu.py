"""SparseLU (compiled triangular solves on SuperLU's factors) against SuperLU and the residual."""
import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from aeroelastic_components.structures.sparse_lu import SparseLU


def _beam_like(n_nodes=60, seed=0, dtype=float):
    """A banded (bandwidth 11, the beam's), unsymmetric, badly scaled matrix like K_sys."""
    rng = np.random.default_rng(seed)
    n = 6 * n_nodes
    offsets = list(range(-11, 12))
    a = sp.diags([rng.standard_normal(n - abs(k)) for k in offsets], offsets, format="csr")
    a = a + sp.diags(20.0 + rng.uniform(0.0, 1.0, n))
    a = sp.diags(10.0 ** rng.integers(0, 4, n)) @ a            # rows scaled over 4 decades
    if dtype is complex:
        a = a + 1e-3j * sp.diags(rng.standard_normal(n - 3), 3)
    return a.tocsc()


@pytest.mark.parametrize("dtype", [float, complex])
@pytest.mark.parametrize("trans", ["N", "T"])
def test_solves_equal_superlu(dtype, trans):
    a = _beam_like(dtype=dtype)
    lu = spla.splu(a)
    fast = SparseLU(lu)
    assert fast._compiled
    b = np.random.default_rng(3).standard_normal(a.shape[0])
    x = fast.solve(b, trans=trans)
    ref = lu.solve(b.astype(a.dtype), trans=trans)
    # the same factors: equal to round-off (2e-14 measured), and a componentwise backward error
    # no worse than SuperLU's own solve (3e-13 on this matrix: its pivots, not the sweeps)
    assert np.abs(x - ref).max() <= 1e-12 * np.abs(ref).max()
    op = a if trans == "N" else a.T

    def backward_error(z):
        return np.max(np.abs(op @ z - b) / (abs(op) @ np.abs(z) + np.abs(b)))
    assert backward_error(x) <= 2.0 * backward_error(ref) + 1e-15


def test_matrix_right_hand_sides_and_bad_trans():
    a = _beam_like()
    lu = spla.splu(a)
    fast = SparseLU(lu)
    b = np.random.default_rng(4).standard_normal((a.shape[0], 3))
    assert np.allclose(fast.solve(b), lu.solve(b), rtol=0, atol=1e-12 * np.abs(lu.solve(b)).max())
    with pytest.raises(ValueError, match="trans"):
        fast.solve(b[:, 0], trans="H")
