"""Linear solvers of the coupled loop that OpenMDAO's stock ones do not provide as needed.

``LoopBlockGS``: block Gauss-Seidel sweeps accelerated by GMRES, whose adjoint sweeps skip the
loop's external inputs (the default 'lbgs').
``ZeroStartBlockGS``: one block Gauss-Seidel sweep from zero, a fixed preconditioner for GMRES.
``BestIterateGMRES``: GMRES from x0 = 0 that always hands its iterate to Newton.
``RefinedDirectSolver``: OpenMDAO's DirectSolver plus one step of iterative refinement.
"""
import numpy as np
import openmdao.api as om
from scipy.sparse.linalg import LinearOperator, gmres

from aeroelastic_components.solvers.loop_sweep import ReverseSweep


class LoopBlockGS(om.LinearBlockGS):
    """Block Gauss-Seidel sweeps on the disciplines' own factorisations, accelerated by GMRES.

    One sweep (OpenMDAO's LinearBlockGS iteration: every block solved with its own factorisation,
    the AIC LU and the beam's sparse LU) is an affine map z -> S(z) = T z + c of the state it
    carries to the next sweep: the d_outputs in forward mode, in reverse mode the d_inputs fed back
    by a later subsystem (the beam displacement's adjoint at the displacement transfer; the other
    d_inputs are rewritten in every sweep before they are read: ``_carried_state``). Plain block
    Gauss-Seidel iterates z <- S(z) and contracts by the largest eigenvalue of T, ~q / q_div: 11
    sweeps at the seed's case 3. Here GMRES solves (I - T) z = c, one sweep per Krylov vector (Saad
    2003, sec. 6.5; the sweep is the preconditioner of Saad's sec. 9.3, applied as a fixed operator
    from z = 0), then one last sweep from the solution sets every block: 5-7 sweeps at case 3, and
    no stagnation near divergence where the plain sweeps crawl.

    * Stopping test. The residual of (I - T) z = c is the sweep's update S(z) - z. Its blocks
      (subsystems) differ by orders of magnitude (the load adjoint vs the beam residual scaled by
      1 / (q S)), so GMRES runs on the block-scaled system: each block divided by its norm in c
      = S(0) (in reverse mode the feedback is one block). It stops when the scaled residual is
      below rtol of its start (every block then meets roughly rtol of its own size) or when
      ||c|| <= atol. (OpenMDAO's test, the residual relative
      to the first one, could not be met in reverse mode: the adjoint residual grows 10^3-fold in
      the first sweep and its round-off floor with it; every adjoint solve ran to maxiter.)
    * Scope. A solve for total derivatives gets the parent's matvec scope, which holds the
      loop's external inputs (x_aero0, x_struct0, the section properties, alpha, q), and
      OpenMDAO forms the products with their partials in every sweep (half of the adjoint time
      on the ATR 72 coarse model). They enter once: in forward mode through c (the sweep S(0)
      runs with the parent's scope), in reverse mode as the transposed products of the
      converged adjoint (the last sweep runs with it). The Krylov sweeps, T v, run with the
      loop's own inputs only and a zero right-hand side.

    * Array sweeps. The sweeps of an adjoint solve run as array operations on the loop's vectors
      (loop_sweep.ReverseSweep: the components' own solves, the transfers and the partials'
      products without OpenMDAO's per-call machinery, the loop's own sparse partials without the
      zeros of their declared patterns; 4.2 -> 2.2 ms per sweep on the finest seed model; the last
      sweep also forms the products with the external inputs' partials in the parent's scope),
      where the loop allows (``array_sweeps``).

    * Recycling. An adjoint solve starts from, and keeps its Krylov vectors orthogonal to, the
      directions of the earlier adjoint solves of the same linearisation (GCRO: ``_gmres_cycle``,
      ``recycled_vectors``): the dominant eigenvectors of T, which every right-hand side excites,
      are resolved once. Finest seed model: 9 adjoint solves in 44 sweeps instead of 63.

    * Parallel right-hand sides. Adjoint solutions are kept until the next linearisation; an adjoint
      right-hand side that is a multiple of a kept one (lift and CL) is answered without a sweep, as
      OpenMDAO's DirectSolver does with its ``rhs_checking`` (``kept_adjoints``; ``n_reused`` counts).

    ``maxiter`` counts sweeps. A forward solve that does not converge is reported as OpenMDAO does
    (Newton's own test then decides); an adjoint that does not converge raises AnalysisError.
    """

    def _declare_options(self):
        super()._declare_options()
        self.options.declare("restart", default=30, types=int, lower=1, desc="GMRES restart length (sweeps)")
        self.options.declare("array_sweeps", default=True, types=bool,
                             desc="reverse sweeps inside an adjoint solve as array operations "
                                  "(loop_sweep.ReverseSweep) where the loop allows; False: through OpenMDAO")
        self.options.declare("recycled_vectors", default=40, types=int, lower=0,
                             desc="Krylov vectors an adjoint solve hands to the next ones of the same "
                                  "linearisation (deflation, GCRO; 0: none)")
        self.options.declare("kept_adjoints", default=12, types=int, lower=0,
                             desc="adjoint solutions kept per linearisation for right-hand sides parallel "
                                  "to an earlier one (0: none)")

    def _setup_solvers(self, system, depth):
        super()._setup_solvers(system, depth)
        self._carried = {}
        self.n_reused = 0
        self._forget_linearisation()

    def _linearize(self):
        super()._linearize()
        self._forget_linearisation()

    def _set_complex_step_mode(self, active):
        super()._set_complex_step_mode(active)
        self._forget_linearisation()

    def _forget_linearisation(self):
        """Drop what holds only for one linearisation: the kept adjoints, the array sweep (it reads
        the partials) and the recycled Krylov vectors (pairs of the old operator)."""
        self._adjoints = []
        self._array_sweep = None
        self._recycled = None

    def _carried_state(self, adjoint):
        """Indices of the state a sweep carries and the subsystem (block) of each.

        fwd: every d_output. rev: the d_inputs a sweep reads before it writes them, those fed by a
        later subsystem of the loop (the feedback: the beam's u_struct read by the displacement
        transfer) or by the same subsystem when that is a group with an iterative linear solver.
        The other d_inputs are set in every sweep from the carried ones (the adjoint loads and
        circulations: 33 k of the finest model's 51 k internal entries), and the external ones are
        zero in the Krylov sweeps and set by the last sweep; GMRES runs on the 18 k feedback entries
        alone (tests/optimisation/test_adjoint_block_gs.py checks that the others are dead)."""
        if adjoint not in self._carried:
            system = self._system()
            vec = system._dinputs if adjoint else system._doutputs
            block = np.zeros(len(vec), dtype=int)
            for b, sub in enumerate(system._subsystems_myproc):
                block[(sub._dinputs if adjoint else sub._doutputs)._parent_slice] = b
            if adjoint:
                sources = system._problem_meta["model_ref"]()._conn_global_abs_in2out
                position = {sub.pathname: b for b, sub in enumerate(system._subsystems_myproc)}
                iterative = {b for b, sub in enumerate(system._subsystems_myproc)
                             if isinstance(sub, om.Group) and not isinstance(sub.linear_solver, om.LinearRunOnce)}
                own = system.pathname + "."

                def source_position(abs_input):
                    src = sources.get(abs_input, "")
                    return position.get(own + src[len(own):].split(".")[0]) if src.startswith(own) else None

                carried = []
                for name, start, stop in vec.ranges():
                    b_src, b_in = source_position(name), block[start]
                    if b_src is not None and (b_src > b_in or (b_src == b_in and b_in in iterative)):
                        carried.append(np.arange(start, stop))
                idx = np.concatenate(carried) if carried else np.zeros(0, dtype=int)
            else:
                idx = np.arange(len(vec))
            self._carried[adjoint] = (idx, block[idx])
        return self._carried[adjoint]

    def _solve(self):
        outer_scope_in = self._scope_in
        self._update_rhs_vec()
        if self._mode == "rev" and self._reuse_adjoint():
            return
        try:
            done = self._iterate()
        finally:
            self._scope_in = outer_scope_in
        if done:
            # from the converged state, with the right-hand side and the parent's scope (in
            # reverse mode this forms the external products)
            if self._mode == "rev" and self._array_sweep:
                state = self._system()._dinputs
                self._array_sweep.last(state.asarray()[self._carried_idx], self._rhs_vec, self._scope_in)
            else:
                self._single_iteration()
            self._iter_count += 1
            if self._mode == "rev" and self.options["kept_adjoints"]:
                self._keep_adjoint()

    def _loop_vectors(self):
        system = self._system()
        return system._doutputs, system._dresiduals, system._dinputs

    def _keep_adjoint(self):
        """Keep this solve's right-hand side, scope and end state (d_outputs, d_residuals, d_inputs:
        the adjoint and its external products), the newest ``kept_adjoints``."""
        state = tuple(v.asarray(copy=True) for v in self._loop_vectors())
        self._adjoints = (self._adjoints + [(self._rhs_vec.copy(), np.linalg.norm(self._rhs_vec), self._scope_out,
                                             self._scope_in, state)])[-self.options["kept_adjoints"]:]

    def _reuse_adjoint(self):
        """If the right-hand side is a multiple s of a kept one with the same scope (to 1e-3 rtol:
        CL and lift, lift = q S CL, reach the loop as parallel seeds), set the end state to s times
        the kept one, with no sweep (the state is linear in the right-hand side), and return True."""
        b = self._rhs_vec
        b_norm = np.linalg.norm(b)
        for rhs, rhs_norm, scope_out, scope_in, state in self._adjoints:
            if scope_out != self._scope_out or scope_in != self._scope_in:
                continue
            dot = b @ rhs
            if abs(dot) < (1.0 - 1e-6) * b_norm * rhs_norm:   # not parallel (Cauchy-Schwarz): one product
                continue
            s = dot / rhs_norm ** 2
            if np.linalg.norm(b - s * rhs) <= 1e-3 * self.options["rtol"] * b_norm:
                for vec, kept in zip(self._loop_vectors(), state):
                    vec.set_val(s * kept)
                self._iter_count = 0
                self.n_reused += 1
                return True
        return False

    def _sweep(self, state, z):
        """S(z): one block Gauss-Seidel sweep from the carried state z (_carried_state entries;
        the others zero), as array operations in an adjoint solve where built (_iterate)."""
        self._iter_count += 1
        if self._mode == "rev" and self._array_sweep:
            return self._array_sweep(z, self._rhs_vec)
        self._set_carried(state, z)
        self._single_iteration()
        return state.asarray()[self._carried_idx]

    def _iterate(self):
        """GMRES on (I - T) z = c (the right-hand side already in _rhs_vec); leaves the solution in
        the carried state. False if there is
        nothing to solve (reverse mode, zero right-hand side: the adjoint is zero)."""
        system = self._system()
        adjoint = self._mode == "rev"
        self._iter_count = 0
        if adjoint and not np.any(self._rhs_vec):
            # (in fwd the external d_inputs drive the solve through every sweep, whatever the rhs)
            system._dresiduals.set_val(0.0)
            return False
        self._mpi_print_header()
        state = system._dinputs if adjoint else system._doutputs
        self._carried_idx, self._carried_block = self._carried_state(adjoint)
        loop_scope = frozenset()              # union with a sweep's own scope = the loop's own inputs
        if adjoint:
            self._scope_in = loop_scope
            if self._array_sweep is None:      # once per linearisation; False where not covered
                self._array_sweep = (self.options["array_sweeps"]
                                     and ReverseSweep.build(system, self._carried_idx)) or False
        # c = S(0): forward with the parent's scope, whose external d_inputs drive the solve
        c = self._sweep(state, np.zeros(self._carried_idx.size))
        # T v: the same sweep with a zero right-hand side and no external inputs
        self._scope_in = loop_scope
        rhs = self._rhs_vec.copy()
        self._rhs_vec[:] = 0.0
        try:
            return self._solve_fixed_point(system, state, c, adjoint)
        finally:
            self._rhs_vec[:] = rhs

    def _solve_fixed_point(self, system, state, c, adjoint):
        maxiter, atol, rtol, restart = (self.options[k] for k in ("maxiter", "atol", "rtol", "restart"))
        z = np.zeros_like(c)
        c_norm = np.linalg.norm(c)
        if not np.isfinite(c_norm):
            self._inf_nan_failure()
            return False
        if c_norm <= atol:
            self._set_carried(state, z)
            return True
        # block scaling W: each subsystem's part of c to unit norm (parts c does not reach: by ||c||)
        scale = np.full(c.size, 1.0 / c_norm)
        for b in range(len(system._subsystems_myproc)):
            block = self._carried_block == b
            nb = np.linalg.norm(c[block])
            if nb > 0.0:
                scale[block] = 1.0 / nb
        residual = scale * c                                  # W (c - (I - T) z) at z = 0
        target = rtol * np.linalg.norm(residual)
        # recycling (adjoint, one scaling for all blocks: the scaled operator is I - T itself)
        recycled = None
        if adjoint and self.options["recycled_vectors"] and np.all(scale == scale[0]):
            if self._recycled is None or self._recycled.size != c.size:
                self._recycled = RecycledSpace(self.options["recycled_vectors"], c.size)
            recycled = self._recycled.pairs()
            h = recycled[0] @ c                              # the best z in span(U): U C^T c
            z = h @ recycled[1]
            residual = scale * (c - h @ recycled[0])
        res_norm = np.linalg.norm(residual)
        self._mpi_print(self._iter_count, res_norm, 1.0)
        while res_norm > target and self._iter_count < maxiter:
            z, res_norm = self._gmres_cycle(state, z, scale, residual, res_norm, target,
                                            min(restart, maxiter - self._iter_count), recycled)
            recycled = self._recycled.pairs() if recycled is not None else None
            if res_norm > target and self._iter_count < maxiter:    # restart from the true residual
                residual = scale * (self._sweep(state, z) + c - z)
                res_norm = np.linalg.norm(residual)
        self._set_carried(state, z)
        if res_norm <= target:
            if self.options["iprint"] >= 1 and system.comm.rank == 0:
                print(f"{self._solver_info.prefix}{self.SOLVER} {self._mode} converged in "
                      f"{self._iter_count + 1} sweeps")
            return True
        if not adjoint:                        # an inexact Newton step: Newton's own test decides
            self._convergence_failure()
            return True
        raise om.AnalysisError(f"{self.SOLVER} on '{system.pathname}': adjoint not converged in {maxiter} "
                               f"sweeps (scaled residual {res_norm / (target / rtol):.2e}, rtol {rtol:g}); "
                               f"q is probably near the divergence pressure: use linear_solver='direct'")

    def _set_carried(self, state, z):
        """state = z on the carried entries, zero elsewhere."""
        full = np.zeros(len(state))
        full[self._carried_idx] = z
        state.set_val(full)

    def _gmres_cycle(self, state, z, scale, residual, res_norm, target, m, recycled=None):
        """Up to m Arnoldi steps (modified Gram-Schmidt, Givens rotations) on the scaled operator
        A = W (I - T) W^-1 from z; returns the new z and the GMRES estimate of the scaled residual.

        recycled: None, or (C, U) (k, n) with A U^T = C^T, C orthonormal, from this linearisation's
        earlier adjoint solves (GCRO, de Sturler 1999; Parks et al. 2006, sec. 2): the Arnoldi
        vectors are kept orthogonal to C (A V_m = C^T B + V_m+1 H), the iterate minimises the
        residual over span(U) + the Krylov space (z += V y - U^T B y), and the cycle's own
        directions join the space: A (V_m - U^T B) R^-1 = V_m+1 Q for H = Q R (no extra sweep).
        On the seed's finest model the 9 adjoint solves take 63 -> 48 sweeps with 20 vectors kept
        and 44 with 40 (the default: the adjoint solves 0.39 -> 0.33 s, medians of 5 alternated
        --breakdown runs; 60 vectors: 44 sweeps too, the space then never fills).

        Not scipy's gmres (BestIterateGMRES uses it): that one accepts a cycle only on the true
        residual, which costs a sweep per cycle and sits at the sweeps' round-off floor: in the
        'krylov' adjoint solves on the ATR 72 coarse model it stalled at 6e-10..1.4e-9 of ||b||
        and restarted until maxiter (5 s for 11 responses)."""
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
            w = scale * (v - self._sweep(state, v))            # W (I - T) v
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
                raise om.AnalysisError(f"{self.SOLVER} on '{self._system().pathname}': I - T is singular "
                                       f"(the loop is at its divergence pressure)")
            cs[k], sn[k] = hess[k, k] / r, hess[k + 1, k] / r
            hess[k, k], hess[k + 1, k] = r, 0.0
            g[k], g[k + 1] = cs[k] * g[k], -sn[k] * g[k]
            self._mpi_print(self._iter_count, abs(g[k + 1]), abs(g[k + 1]) / (target / self.options["rtol"]))
            if abs(g[k + 1]) <= target:
                break
        n = k + 1
        y = np.linalg.solve(np.triu(hess[:n, :n]), g[:n])
        v_m = np.array(basis[:n])
        step = y @ v_m - (proj[:, :n] @ y) @ u_rec
        if recycled is not None:
            self._recycle(c_rec, u_rec, v_m, np.array(basis[:n + 1]), hbar[:n + 1, :n], proj[:, :n])
        return z + step / scale, abs(g[n])

    def _recycle(self, c_rec, u_rec, v_m, v_m1, hbar, proj):
        """Add a cycle's directions to the recycled space: A (V_m - U^T B) = V_m+1 H = (V_m+1 Q) R;
        the newest ``recycled_vectors`` pairs are kept (none from the first |R_kk| < 1e-8 on)."""
        q, r = np.linalg.qr(hbar)
        # (R^-1 carries a small pivot into the later directions: stop at the first one)
        n = int(np.cumprod(np.abs(np.diag(r)) > 1e-8).sum())
        if n == 0:
            return
        c_new = (q.T @ v_m1)[:n]
        # R^-T (n x n, n <= restart) times the rows: numpy's general solve with the 18 k right-hand
        # sides took 1.8 ms; scipy's solve_triangular wakes scipy's BLAS threads, which then spin
        # against numpy's and numba's on a 2-core machine (the finest model's adjoint solves
        # 0.41 -> 0.69 s)
        u_new = np.linalg.inv(r[:n, :n]).T @ (v_m - proj.T @ u_rec)[:n]
        self._recycled.add(c_new, u_new)


class RecycledSpace:
    """The recycled pairs (C, U) of LoopBlockGS, at most ``capacity`` of length ``size``, in fixed
    buffers: a new pair overwrites the oldest (no copy of the kept ones per cycle). Their order
    does not matter: C is orthonormal and each solve projects on all of it."""

    def __init__(self, capacity, size):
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


class ZeroStartBlockGS(om.LinearBlockGS):
    """One block Gauss-Seidel sweep started from d_outputs = 0: a FIXED linear operator M^-1 b.

    OpenMDAO's LinearBlockGS starts its forward sweep from the current d_outputs, and
    ScipyKrylov's preconditioner call does not clear them: the first block (disp_xfer) then
    reads the d_u_struct left by the previous GMRES product, so the 'preconditioner' is
    affine, changes at every call, and GMRES (which needs a fixed M, Saad 2003, sec. 9.3)
    stagnates (200 iterations, 12 Newton steps). Zeroing d_outputs first makes it the true
    one-sweep block lower-triangular solve: 4 GMRES iterations and 1 Newton step on the ATR
    72 coarse model at q = 11348 Pa.
    """

    def _iter_initialize(self):
        if self._mode == "fwd":
            self._system()._doutputs.set_val(0.0)
        return super()._iter_initialize()


class BestIterateGMRES(om.ScipyKrylov):
    """ScipyKrylov's GMRES from x0 = 0 that always returns GMRES's iterate.

    OpenMDAO's ScipyKrylov starts from the current d_outputs and, when GMRES stops before
    its tolerance, leaves in d_outputs the last vector of its own matrix products (not x):
    Newton then steps along a garbage direction. Here x0 = 0 (the minimal-residual iterate
    then never has a larger residual than 0) and x is set in every case; a shortfall is
    still reported as a convergence failure. Stops at ||b - A x|| <= max(atol, rtol ||b||).
    """

    def solve(self, mode, rel_systems=None):
        if mode == "rev" and self._lin_rhs_checker is not None:
            return super().solve(mode, rel_systems)
        self._mode = mode
        system = self._system()
        x_vec, b_vec = ((system._doutputs, system._dresiduals) if mode == "fwd"
                        else (system._dresiduals, system._doutputs))
        b = b_vec.asarray(copy=True)      # _mat_vec overwrites b_vec
        n = b.size
        self._iter_count = 0
        # callback_type 'legacy': maxiter counts inner iterations
        x, info = gmres(LinearOperator((n, n), matvec=self._mat_vec, dtype=float), b, x0=np.zeros(n),
                        M=LinearOperator((n, n), matvec=self._apply_precon, dtype=float),
                        restart=self.options["restart"], maxiter=self.options["maxiter"],
                        rtol=self.options["rtol"], atol=self.options["atol"], callback=self._monitor,
                        callback_type="legacy")
        x_vec.set_val(x)
        if info > 0:
            self._convergence_failure()
        elif info < 0:
            self.report_failure(f"Solver '{self.SOLVER}' on system '{system.pathname}': GMRES breakdown "
                                f"(info={info}) after {self._iter_count} iterations.")


class RefinedDirectSolver(om.DirectSolver):
    """OpenMDAO's DirectSolver (sparse LU of the assembled Jacobian) plus one step of iterative
    refinement, x += LU^-1 (b - J x), in both modes (Golub & Van Loan 2013, sec. 3.5.3).

    The coupled Jacobian mixes blocks whose entries differ by ~10^10 (dense AIC, beam stiffness,
    transfers in N and m), and the LU of it alone is accurate to only 4e-8 in CL(alpha) on the ATR 72
    coarse model and 1e-8 in u_struct at 0.9 q_div, where the block solvers reach 1e-12. One
    refinement step costs a product with the assembled matrix and a second triangular solve.
    """

    def solve(self, mode, rel_systems=None):
        super().solve(mode, rel_systems)
        system = self._system()
        jac = system._get_assembled_jac()
        if jac is None or getattr(self, "_lu", None) is None or system.under_complex_step:
            return
        matrix = jac.get_dr_do_matrix()
        x_vec, b_vec = ((system._doutputs, system._dresiduals) if mode == "fwd"
                        else (system._dresiduals, system._doutputs))
        # AssembledJacobians are unscaled: refine in physical units, as DirectSolver solves
        with system._unscaled_context(outputs=[system._doutputs], residuals=[system._dresiduals]):
            x, b = x_vec.asarray(), b_vec.asarray()
            residual = b - (matrix @ x if mode == "fwd" else matrix.T @ x)
            x += self._lu.solve(residual, "N" if mode == "fwd" else "T")
