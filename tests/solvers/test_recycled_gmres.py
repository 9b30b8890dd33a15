"""recycled_gmres on plain matrices: (I - T) z = c against numpy's dense solve.

Tolerances: GMRES stops at ||W (c - (I - T) z)|| <= rtol ||W c|| (W the block scaling), so the
error is bounded by cond(I - T) times that relative residual (plus the round-off of forming the
residual, n eps cond); the bound is stated beside each assertion.
"""
import numpy as np
import pytest

from aeroelastic_components.solvers.recycled_gmres import (RecycledSpace, SingularOperatorError, block_scaling,
                                                           solve_fixed_point)

EPS = np.finfo(float).eps


def _operator(n, slow, spread, seed):
    """T = Q diag(lambda) Q^T: the eigenvalues ``slow`` (near 1: the directions plain iteration and
    short Krylov cycles resolve slowly) and n - len(slow) uniform in [-spread, spread]."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    lam = np.concatenate([slow, rng.uniform(-spread, spread, n - len(slow))])
    return q @ np.diag(lam) @ q.T, rng


def _nonsymmetric(n, radius, seed):
    rng = np.random.default_rng(seed)
    r = rng.standard_normal((n, n))
    return radius * r / np.max(np.abs(np.linalg.eigvals(r))), rng


def _check_solution(t, c, result, rtol):
    a = np.eye(len(c)) - t
    exact = np.linalg.solve(a, c)
    kappa = np.linalg.cond(a)
    # true residual: the GMRES estimate (<= rtol ||c||) plus the round-off of the updates, n eps ||A|| ||z||
    residual = np.linalg.norm(c - a @ result.z)
    assert residual <= rtol * np.linalg.norm(c) + len(c) * EPS * np.linalg.norm(a, 2) * np.linalg.norm(result.z)
    # error: cond(A) times the relative residual
    error = np.linalg.norm(result.z - exact) / np.linalg.norm(exact)
    assert error <= kappa * (rtol + len(c) * EPS) * 2.0, (error, kappa)


def _uniform(c):
    return block_scaling(c, np.zeros(c.size, dtype=int), 1)


def test_converges_to_the_dense_solve():
    t, rng = _nonsymmetric(80, 0.9, seed=1)
    c = rng.standard_normal(80)
    result = solve_fixed_point(lambda x: t @ x, c, _uniform(c), 1e-10, 500, 80)
    assert result.converged
    _check_solution(t, c, result, 1e-10)


def test_restarted_cycles_converge_and_count_every_application():
    """restart 5 on a problem that needs more: several cycles, each restarted from the true residual
    (one extra application of T per restart, counted)."""
    t, rng = _nonsymmetric(60, 0.8, seed=2)
    c = rng.standard_normal(60)
    calls = []

    def apply_t(x):
        calls.append(1)
        return t @ x
    result = solve_fixed_point(apply_t, c, _uniform(c), 1e-9, 400, 5, applications=1)
    assert result.converged
    assert result.applications == 1 + len(calls) and len(calls) > 2 * 5
    _check_solution(t, c, result, 1e-9)


def test_budget_is_respected_and_reported_unconverged():
    t, rng = _nonsymmetric(60, 0.95, seed=3)
    c = rng.standard_normal(60)
    result = solve_fixed_point(lambda x: t @ x, c, _uniform(c), 1e-12, 7, 30)
    assert not result.converged and result.applications == 7


def test_block_scaling_meets_the_tolerance_in_each_block():
    """Two blocks whose right-hand sides differ by 1e8: on the scaled system each block's residual
    is below rtol of its own part of c times sqrt(2) (the scaled norm sums both unit blocks), plus
    the true residual's round-off against the GMRES estimate (n eps cond ~ 1e-13 relative, against
    rtol 1e-10): bound 2 rtol. Unscaled, the small block would be left at ~1e-8 of its size."""
    t, rng = _nonsymmetric(40, 0.7, seed=4)
    blocks = np.repeat([0, 1], 20)
    w = np.where(blocks == 0, 1.0, 1e-8)
    t = (w[:, None] * t) / w[None, :]              # the same operator in the blocks' units
    c = w * rng.standard_normal(40)
    rtol = 1e-10
    result = solve_fixed_point(lambda x: t @ x, c, block_scaling(c, blocks, 2), rtol, 400, 40)
    assert result.converged
    residual = c - (result.z - t @ result.z)
    for b in (0, 1):
        part = blocks == b
        assert np.linalg.norm(residual[part]) <= 2.0 * rtol * np.linalg.norm(c[part])


@pytest.mark.parametrize("case", ["identity", "unit eigenvector"])
def test_singular_operator_raises(case):
    """I - T singular on the Krylov space: T = I, or T with eigenvalue 1 and c its eigenvector (the
    first Arnoldi vector is then in the null space: a zero column, no rotation)."""
    n = 10
    t = np.eye(n) if case == "identity" else np.diag(np.linspace(1.0, 0.1, n))
    c = np.ones(n) if case == "identity" else np.eye(n)[0]
    with pytest.raises(SingularOperatorError):
        solve_fixed_point(lambda x: t @ x, c, _uniform(c), 1e-10, 100, 10)


def test_recycling_needs_fewer_applications_for_related_right_hand_sides():
    """Six right-hand sides, one operator with 12 eigenvalues in [0.9, 0.995] (cond(I - T) ~ 260) and
    the rest in [-0.3, 0.3]. Restarted GMRES(30) without recycling loses the slow directions at every
    restart and resolves them again in every solve; with a recycled space of 40 pairs they are
    deflated once (GCRO). The recycled sequence must take under half the applications (the slow
    directions cost at least as much as the fast part here), and every solve must stay accurate."""
    t, rng = _operator(200, np.linspace(0.9, 0.995, 12), 0.3, seed=0)
    cs = [rng.standard_normal(200) for _ in range(6)]
    counts = {}
    for capacity in (0, 40):
        space = RecycledSpace(capacity, 200) if capacity else None
        counts[capacity] = []
        for c in cs:
            result = solve_fixed_point(lambda x: t @ x, c, _uniform(c), 1e-10, 1000, 30, space=space)
            assert result.converged
            _check_solution(t, c, result, 1e-10)
            counts[capacity].append(result.applications)
    print(f"\napplications without / with recycling: {counts[0]} / {counts[40]}")
    assert sum(counts[40]) < 0.5 * sum(counts[0])
    assert max(counts[40][1:]) < min(counts[0])       # every later solve gains


def test_recycled_space_keeps_the_newest_pairs():
    space = RecycledSpace(3, 2)
    space.add(np.arange(10.0).reshape(5, 2), -np.arange(10.0).reshape(5, 2))
    c, u = space.pairs()
    assert sorted(c[:, 0]) == [4.0, 6.0, 8.0] and np.array_equal(u, -c)
    with pytest.raises(ValueError, match="capacity"):
        RecycledSpace(0, 2)


def test_recycling_needs_a_uniform_scale():
    c = np.arange(1.0, 5.0)
    with pytest.raises(ValueError, match="uniform"):
        solve_fixed_point(lambda x: 0.5 * x, c, np.array([1.0, 1.0, 2.0, 2.0]), 1e-10, 10, 5,
                          space=RecycledSpace(4, 4))
