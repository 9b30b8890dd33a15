"""lockstep_gmres on plain matrices: each column against numpy's dense solve and against its own
single-column run.

Tolerances: a column stops at the Givens estimate |g| <= rtol ||b||; the true residual exceeds the
estimate by the round-off of the Arnoldi updates, n eps ||A|| ||x|| (Saad 2003, sec. 6.5.3), and the
error is cond(A) times the relative residual.
"""
import numpy as np

from aeroelastic_components.solvers.block_gmres import lockstep_gmres

EPS = np.finfo(float).eps


def _matrix(n, seed):
    """I + R with R random, spectral radius 0.9: GMRES converges, A is not normal."""
    rng = np.random.default_rng(seed)
    r = rng.standard_normal((n, n))
    return np.eye(n) + 0.9 * r / np.max(np.abs(np.linalg.eigvals(r))), rng


def test_columns_match_dense_solve_and_single_runs():
    n, rtol = 60, 1e-12
    a, rng = _matrix(n, 3)
    b = rng.standard_normal((n, 4))
    b[:, 2] *= 1e6                       # columns of different sizes: each its own relative test
    b[:, 3] = 0.0                        # a zero column: x = 0 without a step
    x, steps, converged, residual = lockstep_gmres(lambda v: a @ v, b, rtol, n)
    assert converged.all() and steps[3] == 0 and np.all(x[:, 3] == 0.0) and residual[3] == 0.0
    kappa = np.linalg.cond(a)
    for j in range(3):
        bn = np.linalg.norm(b[:, j])
        # true residual: the estimate (<= rtol ||b||) plus n eps ||A|| ||x||
        assert np.linalg.norm(b[:, j] - a @ x[:, j]) <= rtol * bn + n * EPS * np.linalg.norm(a, 2) * np.linalg.norm(x[:, j])
        # the residual from the kept images A v_i: the explicit one up to the round-off of the two
        # combinations (steps terms of size ||A|| ||x||) and of A's application (n eps ||A|| ||x||)
        explicit = np.linalg.norm(b[:, j] - a @ x[:, j])
        assert abs(residual[j] - explicit) <= 2 * (n + steps[j]) * EPS * np.linalg.norm(a, 2) * np.linalg.norm(x[:, j])
        exact = np.linalg.solve(a, b[:, j])
        # error: cond(A) times the relative residual (x 2 for the two round-off terms)
        assert np.linalg.norm(x[:, j] - exact) <= 2.0 * kappa * (rtol + n * EPS) * np.linalg.norm(exact)
        # lockstep = the column alone: the same Arnoldi steps, each column's arithmetic its own
        xj, sj, _, _ = lockstep_gmres(lambda v: a @ v, b[:, j:j + 1], rtol, n)
        assert sj[0] == steps[j]
        assert np.linalg.norm(xj[:, 0] - x[:, j]) <= 2.0 * kappa * (rtol + n * EPS) * np.linalg.norm(exact)


def test_unconverged_columns_are_reported():
    n = 60
    a, rng = _matrix(n, 5)
    x, steps, converged, _ = lockstep_gmres(lambda v: a @ v, rng.standard_normal((n, 2)), 1e-14, 3)
    assert not converged.any() and np.all(steps == 3) and np.all(np.isfinite(x))


def test_happy_breakdown_gives_the_exact_solution():
    """b along an eigenvector of a diagonal A: the first Arnoldi vector is exactly orthogonalised to zero
    (rtol 0 cannot be met by the estimate), the column leaves the block with x = b / lambda."""
    a = np.diag(np.linspace(1.0, 4.0, 20))
    b = np.zeros((20, 2))
    b[5, 0] = 3.0
    b[:, 1] = 1.0
    x, steps, converged, _ = lockstep_gmres(lambda v: a @ v, b, 0.0, 10)   # < 20: column 1 cannot close
    assert converged[0] and steps[0] == 1 and not converged[1]
    # one division and one product: within 2 eps of b / lambda
    assert abs(x[5, 0] - 3.0 / a[5, 5]) <= 2 * EPS * 3.0 / a[5, 5] and np.all(np.delete(x[:, 0], 5) == 0.0)
