"""Restarted GMRES with GCRO-style recycling for a fixed-point problem z = T z + c, in plain numpy.

The numerics of ``coupled_linear_solvers.LoopBlockGS`` without OpenMDAO: the operator is any
callable ``apply_t(x) -> T x`` on (n,) arrays, so the solver is unit-tested on plain matrices
(tests/solvers/test_recycled_gmres.py).

* The system is (I - T) z = c, solved on the block-scaled operator A = W (I - T) W^-1 with W =
  diag(scale) (``block_scaling``: each block of c to unit norm), so that blocks whose entries differ
  by orders of magnitude all meet the tolerance of their own size. GMRES: Saad 2003, sec. 6.5.
* Stopping test: the scaled residual below rtol of its starting value. The estimate of each Arnoldi
  step (Givens rotations) is used inside a cycle; after a cycle that has not converged the true
  residual is formed once (one application of T) and the next cycle restarts from it.
* Recycling (GCRO, de Sturler 1999; Parks et al. 2006, sec. 2): a ``RecycledSpace`` holds pairs
  (C, U), A U^T = C^T with C orthonormal. A solve starts from the best z in span(U), keeps its
  Arnoldi vectors orthogonal to C, minimises the residual over span(U) + the Krylov space, and adds
  its own directions to the space. A sequence of right-hand sides that all excite the same slow
  eigenvectors of T resolves them once.

Why not scipy's gmres: it accepts a cycle only on the true residual, which costs an application of
T per cycle, and its stopping test then sits at the round-off floor of T's applications: restarted
solves stall there until maxiter.
"""
import numpy as np

RECYCLE_PIVOT_TOL = 1e-8
"""A new recycled direction needs |R_kk| above this (R of the QR of the cycle's Hessenberg): R^-1
carries a small pivot into the later directions, so the space takes the directions before the
first small one only."""


class SingularOperatorError(ArithmeticError):
    """I - T is singular on the Krylov space (an Arnoldi step with a zero rotation)."""


class RecycledSpace:
    """The recycled pairs (C, U), at most ``capacity`` of length ``size``, in fixed buffers: a new
    pair overwrites the oldest (no copy of the kept ones per cycle). Their order does not matter:
    C is orthonormal and each solve projects on all of it."""

    def __init__(self, capacity, size):
        if not (isinstance(capacity, (int, np.integer)) and capacity >= 1):
            raise ValueError(f"RecycledSpace: capacity must be an integer >= 1, got {capacity!r}")
        self.size = size
        self._c, self._u = np.zeros((capacity, size)), np.zeros((capacity, size))
        self._count, self._next = 0, 0

    def pairs(self):
        """(C, U) as (k, size) views, k <= capacity."""
        return self._c[:self._count], self._u[:self._count]

    def add(self, c_new, u_new):
        """Keep the new pairs (rows), the oldest dropped beyond the capacity."""
        cap = len(self._c)
        for c_row, u_row in zip(c_new[-cap:], u_new[-cap:]):
            self._c[self._next], self._u[self._next] = c_row, u_row
            self._next = (self._next + 1) % cap
            self._count = min(self._count + 1, cap)


def block_scaling(c, blocks, n_blocks):
    """(n,) W: each block's part of c to unit norm (1 / its norm), entries of blocks c does not reach
    by 1 / ||c||. ``blocks`` (n,) ints in [0, n_blocks): the block of each entry; ||c|| > 0."""
    scale = np.full(c.size, 1.0 / np.linalg.norm(c))
    for b in range(n_blocks):
        block = blocks == b
        nb = np.linalg.norm(c[block])
        if nb > 0.0:
            scale[block] = 1.0 / nb
    return scale


class FixedPointResult:
    """z (n,) the iterate, ``residual`` the scaled residual norm (the estimate of the last cycle or,
    after a restart, the true one), ``target`` the stopping value, ``converged`` residual <= target,
    ``applications`` of T (the count the solve was given included)."""

    def __init__(self, z, residual, target, applications):
        self.z, self.residual, self.target, self.applications = z, residual, target, applications

    @property
    def converged(self):
        return self.residual <= self.target


def solve_fixed_point(apply_t, c, scale, rtol, max_applications, restart, space=None, applications=0,
                      monitor=None):
    """Solve (I - T) z = c by restarted GMRES on W (I - T) W^-1 from z = 0 (or span(U) with a space).

    apply_t : callable (n,) -> (n,), x -> T x (linear).
    c : (n,) right-hand side, finite, nonzero. scale : (n,) W > 0 (``block_scaling``).
    rtol : stop at ||W (c - (I - T) z)|| <= rtol ||W c||.
    max_applications : budget of applications of T, ``applications`` of them already spent by the
    caller (e.g. on forming c). restart : Arnoldi steps per cycle (>= 1).
    space : None, or a RecycledSpace of size n, used and extended (only for a uniform scale: the
    scaled operator is then I - T itself, the same for every right-hand side).
    monitor : None or callable(applications, residual estimate, residual / its start).
    Returns a FixedPointResult. Raises SingularOperatorError.
    """
    counter = [applications]

    def counted(x):
        counter[0] += 1
        return apply_t(x)

    z = np.zeros_like(c)
    residual = scale * c                                   # W (c - (I - T) z) at z = 0
    start = np.linalg.norm(residual)
    target = rtol * start
    recycled = None
    if space is not None:
        if space.size != c.size:
            raise ValueError(f"solve_fixed_point: the recycled space has size {space.size}, c has {c.size}")
        if not np.all(scale == scale[0]):
            raise ValueError("solve_fixed_point: recycling needs a uniform scale")
        recycled = space.pairs()
        h = recycled[0] @ c                                # the best z in span(U): U C^T c
        z = h @ recycled[1]
        residual = scale * (c - h @ recycled[0])
    res_norm = np.linalg.norm(residual)
    if monitor is not None:
        monitor(counter[0], res_norm, 1.0)
    while res_norm > target and counter[0] < max_applications:
        z, res_norm = _gmres_cycle(counted, z, scale, residual, res_norm, target, start,
                                   min(restart, max_applications - counter[0]), recycled, space, monitor,
                                   counter)
        recycled = space.pairs() if space is not None else None
        if res_norm > target and counter[0] < max_applications:    # restart from the true residual
            residual = scale * (counted(z) + c - z)
            res_norm = np.linalg.norm(residual)
    return FixedPointResult(z, res_norm, target, counter[0])


def _gmres_cycle(apply_t, z, scale, residual, res_norm, target, start, m, recycled, space, monitor, counter):
    """Up to m Arnoldi steps (modified Gram-Schmidt, Givens rotations) on the scaled operator
    A = W (I - T) W^-1 from z; returns the new z and the GMRES estimate of the scaled residual.

    recycled: None, or (C, U) (k, n) with A U^T = C^T, C orthonormal: the Arnoldi vectors are kept
    orthogonal to C (A V_m = C^T B + V_m+1 H), the iterate minimises the residual over span(U) + the
    Krylov space (z += V y - U^T B y), and the cycle's own directions join the space:
    A (V_m - U^T B) R^-1 = V_m+1 Q for H = Q R (no extra application of T)."""
    basis = [residual / res_norm]                          # grown as needed: m is a cap
    hess = np.zeros((m + 1, m))
    hbar = np.zeros((m + 1, m))                            # (H before the rotations)
    c_rec, u_rec = recycled if recycled is not None else (np.zeros((0, z.size)), np.zeros((0, z.size)))
    proj = np.zeros((c_rec.shape[0], m))                   # B = C w per step
    cs, sn = np.zeros(m), np.zeros(m)
    g = np.zeros(m + 1)
    g[0] = res_norm
    k = 0
    for k in range(m):
        v = basis[k] / scale
        w = scale * (v - apply_t(v))                       # W (I - T) v
        if c_rec.shape[0]:
            proj[:, k] = c_rec @ w
            w -= proj[:, k] @ c_rec
        for i in range(k + 1):
            hess[i, k] = basis[i] @ w
            w -= hess[i, k] * basis[i]
        hess[k + 1, k] = np.linalg.norm(w)
        hbar[:k + 2, k] = hess[:k + 2, k]
        basis.append(w / hess[k + 1, k] if hess[k + 1, k] > 0.0 else w)
        for i in range(k):                                  # earlier rotations on the new column
            hess[i, k], hess[i + 1, k] = (cs[i] * hess[i, k] + sn[i] * hess[i + 1, k],
                                          -sn[i] * hess[i, k] + cs[i] * hess[i + 1, k])
        r = np.hypot(hess[k, k], hess[k + 1, k])
        if r == 0.0:
            raise SingularOperatorError("I - T is singular")
        cs[k], sn[k] = hess[k, k] / r, hess[k + 1, k] / r
        hess[k, k], hess[k + 1, k] = r, 0.0
        g[k], g[k + 1] = cs[k] * g[k], -sn[k] * g[k]
        if monitor is not None:
            monitor(counter[0], abs(g[k + 1]), abs(g[k + 1]) / start)
        if abs(g[k + 1]) <= target:
            break
    n = k + 1
    y = np.linalg.solve(np.triu(hess[:n, :n]), g[:n])
    v_m = np.array(basis[:n])
    step = y @ v_m - (proj[:, :n] @ y) @ u_rec
    if space is not None:
        _recycle(space, u_rec, v_m, np.array(basis[:n + 1]), hbar[:n + 1, :n], proj[:, :n])
    return z + step / scale, abs(g[n])


def _recycle(space, u_rec, v_m, v_m1, hbar, proj):
    """Add a cycle's directions to the recycled space: A (V_m - U^T B) = V_m+1 H = (V_m+1 Q) R;
    the newest pairs are kept (none from the first |R_kk| < RECYCLE_PIVOT_TOL on)."""
    q, r = np.linalg.qr(hbar)
    n = int(np.cumprod(np.abs(np.diag(r)) > RECYCLE_PIVOT_TOL).sum())
    if n == 0:
        return
    c_new = (q.T @ v_m1)[:n]
    # R^-T (n x n, n <= restart) times the rows as numpy's inverse: scipy's solve_triangular would
    # start scipy's own BLAS thread pool beside numpy's and numba's
    u_new = np.linalg.inv(r[:n, :n]).T @ (v_m - proj.T @ u_rec)[:n]
    space.add(c_new, u_new)
