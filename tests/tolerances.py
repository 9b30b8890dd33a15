"""Round-off tolerances derived from the problem, for tests that must pass on any IEEE machine.

References: N. J. Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed. (SIAM 2002):
gamma_k (Lemma 3.1), the LU solve's backward error (Thm 9.4) and the first-order perturbation of a
linear system dx = -A^-1 dA x (Sec. 7.1). A bound from here is what any summation order, with or
without fused multiply-adds, stays within; a defect (a wrong term, sign or permutation) gives errors
of the size of the terms themselves, far above it.
"""
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

U = np.finfo(float).eps / 2          # unit round-off of IEEE double


def gamma(k):
    """gamma_k = k u / (1 - k u): the relative error bound of k floating-point operations in a row."""
    return k * U / (1.0 - k * U)


def lu_solve_bound(K, x, assembly_terms=64):
    """First-order componentwise bound on |x_computed - x| for x = K^-1 b solved with splu(K).

    K (n, n) sparse or dense, x (n,) the solution (computed is fine: first order). The factors
    Pr K Pc = L U are scipy's (the ones BeamModel.factorize makes); the solve's backward error is
    |dK| <= gamma_3w Pr^T |L||U| Pc^T with w the most entries in a row or column of L or U
    (Thm 9.4), and K's own entries carry the round-off of their assembly, |dK| <= gamma_m |K| with
    m = ``assembly_terms`` (the products summed into one entry: a 12 x 12 element transformation
    and the elements meeting at a node). Then |dx| <= |K^-1| |dK| |x|, with a dense |K^-1|
    (test-sized K: a few hundred dofs).
    """
    K = sp.csc_matrix(K)
    n = K.shape[0]
    lu = spla.splu(K)
    w = max(int(np.diff(m.indptr).max()) for f in (lu.L, lu.U) for m in (f.tocsr(), f.tocsc()))
    Pr = sp.csc_matrix((np.ones(n), (lu.perm_r, np.arange(n))), shape=(n, n))
    Pc = sp.csc_matrix((np.ones(n), (np.arange(n), lu.perm_c)), shape=(n, n))
    ax = np.abs(np.asarray(x))
    dK_x = gamma(3 * w) * (Pr.T @ (abs(lu.L) @ (abs(lu.U) @ (Pc.T @ ax)))) + gamma(assembly_terms) * (abs(K) @ ax)
    return np.abs(np.linalg.inv(K.toarray())) @ dK_x


def beam_solve_bound(model, x_struct0, section, u, hinge_axis=None):
    """lu_solve_bound of BeamModel.solve's system K_sys u = P f at the solution u (6 n_nodes,)."""
    K, _ = model.system_matrix(x_struct0, section, hinge_axis)
    return lu_solve_bound(K, u)


def rel_tol(bound, desired):
    """assert_near_equal's relative measure of an error bound: ||bound|| / ||desired||."""
    return float(np.linalg.norm(bound) / np.linalg.norm(desired))


def equilibrium_bound(model, x_struct0, section, u, nodes, origin, hinge_axis=None, assembly_terms=64):
    """Bound (scalar, N*m) on how far a moment found from the element forces of the computed u
    (a reaction, a hinge moment) is from the statics of the loads on ``nodes`` about ``origin``.

    The computed u solves (K + dK) u = f exactly (Thm 9.4), so the part's equilibrium is off by
    its rows of dK u: |dK u| <= (gamma_3w g + gamma_m) |K||u|, with g = max(|L||U||u|) / max(|K||u|)
    the growth of the factors on this u and m = ``assembly_terms``; each node's force error moves
    to ``origin`` with its lever arm. The terms that cancel are |K||u|, not cond(K) |u|: forces
    of the computed u are accurate to round-off of their own size.
    """
    K_sys, _ = model.system_matrix(x_struct0, section, hinge_axis)
    K_sys = sp.csc_matrix(K_sys)
    n = K_sys.shape[0]
    lu = spla.splu(K_sys)
    w = max(int(np.diff(m.indptr).max()) for f in (lu.L, lu.U) for m in (f.tocsr(), f.tocsc()))
    Pr = sp.csc_matrix((np.ones(n), (lu.perm_r, np.arange(n))), shape=(n, n))
    Pc = sp.csc_matrix((np.ones(n), (np.arange(n), lu.perm_c)), shape=(n, n))
    au = np.abs(u)
    growth = np.max(Pr.T @ (abs(lu.L) @ (abs(lu.U) @ (Pc.T @ au)))) / np.max(abs(K_sys) @ au)
    K = abs(sp.csr_matrix(model.stiffness_matrix(x_struct0, section, hinge_axis)))
    rho = ((gamma(3 * w) * growth + gamma(assembly_terms)) * (K @ au)).reshape(-1, 6)[nodes]
    arm = np.linalg.norm(np.asarray(x_struct0)[nodes] - np.asarray(origin), axis=1)
    return float(np.sum(np.linalg.norm(rho[:, 3:], axis=1) + arm * np.linalg.norm(rho[:, :3], axis=1)))


# the horseshoe kernel: three filaments of Biot-Savart (cross products, norms, a division), about
# 100 roundings of terms of the entry's size per AIC entry
AIC_TERMS = 100


def vlm_gamma_bound(result):
    """lu_solve_bound of a vortex-lattice solve A_jj Gamma = w0 (solve_vlm's result dict): the
    AIC's assembly round-off gamma_AIC_TERMS |A| and the LU's backward error, through |A^-1|."""
    return lu_solve_bound(result["aic"], result["gamma"], assembly_terms=AIC_TERMS)


def assert_within(actual, desired, bound, what=""):
    """|actual - desired| <= bound componentwise (bound broadcast to the shape)."""
    err = np.abs(np.asarray(actual) - np.asarray(desired))
    bound = np.broadcast_to(bound, err.shape)
    worst = np.unravel_index(np.argmax(err - bound), err.shape) if err.size else ()
    assert np.all(err <= bound), f"{what} |error| {err[worst]:.3g} > bound {bound[worst]:.3g} at {worst}"


def eigenvalue_rtol(M, lam, cond_factors=1.0):
    """First-order relative error bound of the eigenvalue ``lam`` of the dense (m, m) matrix M
    computed by a backward-stable eigensolver (QR/QZ, ARPACK to its tolerance below it):
    gamma_m ||M||_2 kappa(lam) / |lam|, kappa = ||x|| ||y|| / |y^H x| from the left and right
    eigenvectors (Wilkinson's condition number; Higham Sec. 7.9). ``cond_factors`` multiplies the
    backward error when M itself carries a solve's error (e.g. cond(K) for M = C K^-1 B)."""
    import scipy.linalg as sla
    w, vl, vr = sla.eig(M, left=True, right=True)
    k = int(np.argmin(np.abs(w - lam)))
    x, y = vr[:, k], vl[:, k]
    kappa = np.linalg.norm(x) * np.linalg.norm(y) / abs(np.vdot(y, x))
    return float(gamma(M.shape[0]) * cond_factors * np.linalg.norm(M, 2) * kappa / abs(lam))


def pencil_eigenvalue_rtol(A, B, q):
    """First-order relative error bound of the finite eigenvalue ``q`` of the pencil A x = q B x
    computed by QZ (backward error gamma_n in ||A|| and ||B||): gamma_n (||A|| + |q| ||B||)
    ||x|| ||y|| / (|q| |y^H B x|) (Higham and Higham, SIAM J. Matrix Anal. Appl. 20, 1998)."""
    import scipy.linalg as sla
    w, vl, vr = sla.eig(A, B, left=True, right=True, homogeneous_eigvals=False)
    k = int(np.nanargmin(np.abs(np.where(np.isfinite(w), w, np.inf) - q)))
    x, y = vr[:, k], vl[:, k]
    na, nb = np.linalg.norm(A, 2), np.linalg.norm(B, 2)
    return float(gamma(A.shape[0]) * (na + abs(q) * nb) * np.linalg.norm(x) * np.linalg.norm(y)
                 / (abs(q) * abs(np.vdot(y, B @ x))))
