"""SparseLU's solves against the rounding-error bounds of an LU solve (Higham, Accuracy and Stability
of Numerical Algorithms, 2nd ed., Thm 9.4 and Lemma 3.5), not against one machine's SuperLU round-off.

For factors Pr A Pc = L U, the computed x of A x = b satisfies (A + dA) x = b with
|Pr dA Pc| <= gamma_3w |L| |U| componentwise, gamma_k = k u / (1 - k u), u = eps / 2 (u -> 2 sqrt(2) u in
complex arithmetic, Lemma 3.5), where w <= n is the longest inner product the factorisation and the
two triangular solves form: the most entries in a row or column of L or U (Higham's n is the
dense case of it). This holds for any summation order and with or without fused
multiply-adds, so it is a bound on every IEEE machine; a wrong permutation, a skipped entry or a
wrong diagonal gives residuals of the size of |b| instead.
"""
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


def _gamma(k, dtype):
    u = np.finfo(float).eps / 2 * (2 * np.sqrt(2) if np.dtype(dtype).kind == "c" else 1.0)
    return k * u / (1 - k * u)


def _factors(lu):
    """Pr, Pc (scipy's SuperLU convention: Pr A Pc = L U) and |L|, |U|."""
    n = lu.shape[0]
    Pr = sp.csc_matrix((np.ones(n), (lu.perm_r, np.arange(n))), shape=(n, n))
    Pc = sp.csc_matrix((np.ones(n), (np.arange(n), lu.perm_c)), shape=(n, n))
    return Pr, Pc, abs(lu.L), abs(lu.U)


def _longest_inner_product(lu):
    """w: the most entries in a row or a column of L or U."""
    counts = [np.diff(m.indptr).max() for f in (lu.L, lu.U) for m in (f.tocsr(), f.tocsc())]
    return int(max(counts))


def _residual_bound(lu, x, trans, dtype):
    """gamma_3w |A-hat| |x| with |A-hat| = Pr^T |L||U| Pc^T (trans 'N') or its transpose ('T')."""
    Pr, Pc, aL, aU = _factors(lu)
    ax = np.abs(x)
    lu_x = Pr.T @ (aL @ (aU @ (Pc.T @ ax))) if trans == "N" else Pc @ (aU.T @ (aL.T @ (Pr @ ax)))
    return _gamma(3 * _longest_inner_product(lu), dtype) * lu_x


@pytest.mark.parametrize("dtype", [float, complex])
@pytest.mark.parametrize("trans", ["N", "T"])
def test_residual_and_error_within_the_lu_bounds(dtype, trans):
    a = _beam_like(dtype=dtype)
    lu = spla.splu(a)
    Pr, Pc, aL, aU = _factors(lu)
    assert abs(Pr @ a @ Pc - lu.L @ lu.U).max() <= 1e-12 * abs(a).max()   # the convention used below
    fast = SparseLU(lu)
    b = np.random.default_rng(3).standard_normal(a.shape[0])
    x = fast.solve(b, trans=trans)
    op = a if trans == "N" else a.T.tocsc()
    # backward: |b - op x| <= gamma_3w |L||U| |x| (Thm 9.4), every component; the residual itself is
    # computed with <= 24 products per row (bandwidth 11, 2 k + 1 terms + b): its own round-off
    # gamma_24 (|op||x| + |b|) is added
    r = np.abs(op @ x - b)
    bound = _residual_bound(lu, x, trans, dtype) + _gamma(24, dtype) * (abs(op) @ np.abs(x) + np.abs(b))
    assert np.all(r <= bound), np.max(r / bound)
    # forward, against SuperLU's own solve of the same factors (the same bound): x - ref =
    # op^-1 ((op x - b) - (op ref - b)), so |x - ref| <= |op^-1| (bound(x) + bound(ref)) to first
    # order; |op^-1| from a dense inverse (n = 360), its own relative error ~ n u cond(op) << 1
    ref = lu.solve(b.astype(a.dtype), trans=trans)
    inv = np.abs(np.linalg.inv(op.toarray()))
    ref_bound = _residual_bound(lu, ref, trans, dtype) + _gamma(24, dtype) * (abs(op) @ np.abs(ref) + np.abs(b))
    forward = inv @ (bound + ref_bound)
    assert np.all(np.abs(x - ref) <= 2.0 * forward), np.max(np.abs(x - ref) / forward)   # 2: first order


def test_bounds_catch_swapped_permutations():
    """The bound above is not vacuous: the solve with perm_r and perm_c exchanged breaks it."""
    a = _beam_like()
    lu = spla.splu(a)
    b = np.random.default_rng(3).standard_normal(a.shape[0])
    Pr, Pc, _, _ = _factors(lu)
    y = spla.spsolve_triangular(lu.L.tocsr(), Pc.T @ b, lower=True, unit_diagonal=True)   # perm_c for perm_r
    x = Pr @ spla.spsolve_triangular(lu.U.tocsr(), y, lower=False)                          # perm_r for perm_c
    assert not np.all(np.abs(a @ x - b) <= _residual_bound(lu, x, "N", float)
                      + _gamma(24, float) * (abs(a) @ np.abs(x) + np.abs(b)))


def test_complex_loads_on_real_factors_are_solved_by_parts():
    """A complex b on real factors (complex step of the loads only): real and imaginary parts solved
    apart, which is the complex solve (linear); compared with SuperLU's complex factors of the same
    matrix by the forward bound's size, n u cond(A) with cond(A) from numpy (dense, n = 360)."""
    a = _beam_like()
    fast = SparseLU(spla.splu(a))
    rng = np.random.default_rng(5)
    b = rng.standard_normal(a.shape[0]) + 1e-20j * rng.standard_normal(a.shape[0])
    for trans in ("N", "T"):
        x = fast.solve(b, trans=trans)
        ref = spla.splu(a.astype(complex)).solve(b, trans=trans)
        cond = np.linalg.cond(a.toarray())
        tol = a.shape[0] * np.finfo(float).eps * cond        # normwise forward bound of both solves
        assert np.linalg.norm(x.real - ref.real) <= tol * np.linalg.norm(ref.real)
        assert np.linalg.norm(x.imag - ref.imag) <= tol * np.linalg.norm(ref.imag)
    assert fast.solve(b.real).dtype == float


def test_matrix_right_hand_sides_and_bad_trans():
    a = _beam_like()
    lu = spla.splu(a)
    fast = SparseLU(lu)
    b = np.random.default_rng(4).standard_normal((a.shape[0], 3))
    # a 2-D right-hand side goes to SuperLU's own solve: the same call, bit-identical
    np.testing.assert_array_equal(fast.solve(b), lu.solve(b))
    with pytest.raises(ValueError, match="trans"):
        fast.solve(b[:, 0], trans="H")
