"""Divergence kernel: the reduced eigenproblem C K^-1 B against the full generalised one."""
import numpy as np
import scipy.linalg as sla
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.stability.divergence import divergence_dynamic_pressure
from tests.tolerances import eigenvalue_rtol, pencil_eigenvalue_rtol


def _problem(seed, n=60, m=12):
    rng = np.random.default_rng(seed)
    R = rng.standard_normal((n, n))
    K = R @ R.T + n * np.eye(n)
    B = rng.standard_normal((n, m))
    # C near B^T: C K^-1 B near the SPD B^T K^-1 B, so positive real eigenvalues exist, but unsymmetric
    C = B.T + 0.1 * rng.standard_normal((m, n))
    return K, B, C


def _reference(K, B, C):
    # generalised eigenproblem K u = q (B C) u; B C has rank m, the rest are infinite
    q = sla.eigvals(K, B @ C)
    q = q[np.isfinite(q)]
    pos = [v.real for v in q if v.real > 0 and abs(v.imag) < 1e-8 * abs(v)]
    return min(pos) if pos else np.inf


def test_dense_and_arpack_match_generalised_eigenproblem():
    for seed in range(4):
        K, B, C = _problem(seed)
        apply = lambda x: C @ np.linalg.solve(K, B @ x)  # noqa: E731
        q_ref = _reference(K, B, C)
        q_dense, _ = divergence_dynamic_pressure(apply, 12)
        q_arpack, _ = divergence_dynamic_pressure(apply, 12, n_modes=8, dense_below=0)
        assert np.isfinite(q_ref)
        # q = 1 / lambda of M = C K^-1 B (m = 12): the eigenvalue's first-order bound
        # gamma_m ||M|| kappa / |lambda| with M's own error from the solve (1 + cond(K)), plus the
        # reference's: QZ on the n = 60 pencil (K, B C), its own condition number (tests/tolerances.py)
        M = C @ np.linalg.solve(K, B)
        tol = (1 + np.linalg.cond(K)) * eigenvalue_rtol(M, 1.0 / q_ref) + pencil_eigenvalue_rtol(K, B @ C, q_ref)
        assert_near_equal(q_dense, q_ref, tol)
        # ARPACK converges to its own tolerance tol = eps (scipy's default 0: machine precision)
        # on the Ritz residual: the same bound
        assert_near_equal(q_arpack, q_ref, tol)


def test_no_positive_eigenvalue_means_no_divergence():
    # C = -B^T with K SPD: C K^-1 B = -B^T K^-1 B is negative definite, no divergence
    K, B, _ = _problem(7)
    apply = lambda x: -B.T @ np.linalg.solve(K, B @ x)  # noqa: E731
    q_div, lambdas = divergence_dynamic_pressure(apply, 12)
    assert np.isinf(q_div) and np.all(lambdas.real < 0)
