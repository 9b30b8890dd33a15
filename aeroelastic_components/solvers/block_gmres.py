"""GMRES on several right-hand sides in lockstep, in plain numpy: one Krylov space per column, the
operator applied to all unconverged columns at once.

For an operator whose application is dominated by reading a large factor (a dense LU's triangular
solves stream the whole factor once per call), k columns in one call cost little more than one, so
k independent solves advance together: the same iterates as k separate GMRES runs (Saad 2003,
Iterative Methods for Sparse Linear Systems, 2nd ed., alg. 6.9: modified Gram-Schmidt Arnoldi,
Givens rotations for the least-squares residual), without restarts.

Stopping test per column: the Givens estimate of the residual, |g_{i+1}| <= rtol ||b||; a column
leaves the block when it passes (or at a happy breakdown, where its Krylov space holds the solution).
The returned residual b - A x is formed from the operator's images A v_i kept from the steps
(A x = sum_i y_i A v_i, A linear), not the estimate: it sees the loss of orthogonality of the basis
and the round-off of the updates without one more application of A.
"""
import numpy as np
import scipy.linalg as sla


def lockstep_gmres(apply, b, rtol, maxiter):
    """x (n, k) with apply(x) ~ b (n, k) column by column, and the iterations each column took.

    apply: callable (n, a) -> (n, a) for any subset of a columns (linear, column by column);
    rtol: relative residual per column; maxiter: the most Arnoldi steps (the basis is kept whole).
    Returns (x, iterations (k,) int, converged (k,) bool, residual (k,) ||b - A x|| per column from the
    kept images). A zero column gives x = 0, 0 iterations, residual 0.
    """
    b = np.asarray(b, dtype=float)
    n, k = b.shape
    beta = np.linalg.norm(b, axis=0)
    basis = [np.zeros((k, n))]                          # basis[i][j]: the i-th Arnoldi vector of column j
    images = []                                         # images[i][j] = A basis[i][j]
    nz = beta > 0
    basis[0][nz] = (b[:, nz] / beta[nz]).T
    H = np.zeros((maxiter + 1, maxiter, k))             # Hessenberg, rotated to upper triangular in place
    cs, sn = np.zeros((maxiter, k)), np.zeros((maxiter, k))
    g = np.zeros((maxiter + 1, k))
    g[0] = beta
    steps = np.zeros(k, dtype=np.int64)
    converged = ~nz
    active = np.flatnonzero(nz)
    for i in range(maxiter):
        if active.size == 0:
            break
        w = np.asarray(apply(basis[i][active].T), dtype=float).T.copy()     # (a, n)
        images.append(np.zeros((k, n)))
        images[i][active] = w
        for m in range(i + 1):                          # modified Gram-Schmidt
            vm = basis[m][active]
            h = np.einsum("an,an->a", vm, w)
            w -= h[:, None] * vm
            H[m, i, active] = h
        hn = np.linalg.norm(w, axis=1)
        H[i + 1, i, active] = hn
        basis.append(np.zeros((k, n)))
        ok = hn > 0
        basis[i + 1][active[ok]] = w[ok] / hn[ok, None]
        for m in range(i):                              # previous rotations on the new column
            top = cs[m, active] * H[m, i, active] + sn[m, active] * H[m + 1, i, active]
            H[m + 1, i, active] = -sn[m, active] * H[m, i, active] + cs[m, active] * H[m + 1, i, active]
            H[m, i, active] = top
        r = np.hypot(H[i, i, active], H[i + 1, i, active])
        cs[i, active], sn[i, active] = H[i, i, active] / r, H[i + 1, i, active] / r
        H[i, i, active], H[i + 1, i, active] = r, 0.0
        g[i + 1, active] = -sn[i, active] * g[i, active]
        g[i, active] = cs[i, active] * g[i, active]
        steps[active] = i + 1
        done = (np.abs(g[i + 1, active]) <= rtol * beta[active]) | ~ok
        converged[active[done]] = True
        active = active[~done]
    x = np.zeros((n, k))
    residual = np.zeros(k)
    for j in np.flatnonzero(nz):
        m = steps[j]
        y = sla.solve_triangular(H[:m, :m, j], g[:m, j])
        x[:, j] = np.stack([basis[i][j] for i in range(m)], axis=1) @ y
        residual[j] = np.linalg.norm(b[:, j] - np.stack([images[i][j] for i in range(m)], axis=1) @ y)
    return x, steps, converged, residual
