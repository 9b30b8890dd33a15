"""Linear solvers of the coupled loop that OpenMDAO's stock ones do not provide as needed.

``LoopBlockGS``: block Gauss-Seidel whose adjoint sweeps skip the loop's external inputs and
whose tolerance sits above the round-off floor in both modes (the default 'lbgs').
``ZeroStartBlockGS``: one block Gauss-Seidel sweep from zero, a fixed preconditioner for GMRES.
``BestIterateGMRES``: GMRES from x0 = 0 that always hands its iterate to Newton.
"""
import numpy as np
import openmdao.api as om
from openmdao.utils.general_utils import is_undefined
from scipy.sparse.linalg import LinearOperator, gmres


class LoopBlockGS(om.LinearBlockGS):
    """Block Gauss-Seidel on the disciplines' own factorisations, fit for adjoint solves.

    Two departures from OpenMDAO's LinearBlockGS:

    * Scope (reverse mode). An adjoint solve gets the parent's matvec scope, which holds the
      loop's external inputs (x_aero0, x_struct0, the section properties, alpha, q). OpenMDAO
      then forms the transposed products with their partials in every sweep and every residual
      evaluation, although they are only read after the solve: on the ATR 72 coarse model these
      are 4 of the 6 largest sub-Jacobians (the transfers' coordinate blocks) and half of the
      adjoint time. Here the sweeps see the loop's own inputs only, and one last sweep with the
      parent's scope forms the external products once, from the converged adjoint. (Forward
      sweeps keep the parent's scope: there those products are part of every right-hand side.)
    * Convergence test (both modes). OpenMDAO tests the residual relative to the first one. An
      adjoint residual can grow 10^3-fold in the first sweep (it mixes the load adjoint with
      the beam residual scaled by 1 / (q S)) and its round-off floor, eps times the terms, grows
      with it; a Newton step after a small change of the inputs starts from a small residual.
      Either way the test could not be met and the solve ran to maxiter (200 sweeps where 10
      do). Here the test is on the sweep's update x_k - x_(k-1) of the solution (d_outputs in
      fwd, d_residuals in rev): ||update|| <= rtol ||x_k|| in every block (subsystem: the
      blocks differ by orders of magnitude), or <= atol. It costs no residual evaluation (a
      sweep solves every block exactly, so the update is the error times (1 - rate) / rate).
      The update has a round-off floor of its own, eps times the beam's condition number
      (~1e-9 of ||x|| on the 3011-element seed model): an update that has stopped falling (not
      below the one two sweeps before) while under ``floor_rtol`` ||x|| is accepted as converged
      to it. A forward solve that does not converge is reported as OpenMDAO does (Newton's own
      test then decides); an adjoint that does not converge raises AnalysisError.
    """

    def _declare_options(self):
        super()._declare_options()
        self.options.declare("floor_rtol", default=1e-6, lower=0.0,
                             desc="an update of the solution x that stopped falling below floor_rtol ||x|| is "
                                  "the round-off floor, accepted as converged")

    def _solve(self):
        if self._mode == "fwd":
            return self._iterate(self._system()._doutputs)
        outer_scope_in = self._scope_in
        self._scope_in = frozenset()          # union with a sweep's own scope = the loop's inputs
        try:
            self._iterate(self._system()._dresiduals)
        finally:
            self._scope_in = outer_scope_in
        if not is_undefined(outer_scope_in):
            self._single_iteration()          # the external products, from the converged adjoint

    def _iterate(self, psi):
        """Sweeps until the update of ``psi`` (d_outputs in fwd, d_residuals in rev) is converged."""
        system = self._system()
        maxiter, atol, rtol = (self.options[k] for k in ("maxiter", "atol", "rtol"))
        self._update_rhs_vec()
        if self._mode == "rev" and not np.any(self._rhs_vec):
            # (in fwd the external d_inputs drive the solve through every sweep, whatever the rhs)
            psi.set_val(0.0)
            self._iter_count = 0
            return
        self._mpi_print_header()
        # per block (subsystem): the adjoints of the loads and of the scaled beam residual differ by
        # orders of magnitude, and one norm over all of them would test the largest block only
        blocks = [sub._doutputs._parent_slice for sub in system._subsystems_myproc]
        previous = psi.asarray(copy=True)
        relative = []                          # max over blocks of ||update|| / ||psi|| of each sweep
        for self._iter_count in range(1, maxiter + 1):
            self._single_iteration()
            current = psi.asarray()
            change = current - previous
            update = np.linalg.norm(change)
            relative.append(max(_block_ratio(change[b], current[b], atol) for b in blocks))
            self._mpi_print(self._iter_count, update, relative[-1])
            if not np.isfinite(update):
                self._inf_nan_failure()
                return
            at_floor = len(relative) > 2 and relative[-3] <= relative[-1] <= self.options["floor_rtol"]
            if update <= atol or relative[-1] <= rtol or at_floor:
                if self.options["iprint"] >= 1 and system.comm.rank == 0:
                    how = f"at the round-off floor {relative[-1]:.1e}" if at_floor else "converged"
                    print(f"{self._solver_info.prefix}{self.SOLVER} {self._mode} {how} in {self._iter_count} sweeps")
                return
            previous[:] = current
        if self._mode == "fwd":                # an inexact Newton step: Newton's own test decides
            self._convergence_failure()
            return
        raise om.AnalysisError(f"{self.SOLVER} on '{system.pathname}': adjoint not converged in {maxiter} "
                               f"sweeps (update {relative[-1]:.2e} of ||psi||, rtol {rtol:g}); "
                               f"q is probably near the divergence pressure: use linear_solver='direct'")


def _block_ratio(change, value, atol):
    """||change|| / ||value|| of one block; 0 for a block whose change is below atol (1 for a
    block that changed to zero, no division by it)."""
    dn = np.linalg.norm(change)
    return 0.0 if dn <= atol else dn / max(np.linalg.norm(value), dn)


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
