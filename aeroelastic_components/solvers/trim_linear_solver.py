"""TrimBorderedSolver: the linear solve of a lift-trimmed point, bordered on its one trim state."""
import numpy as np
import openmdao.api as om


class TrimBorderedSolver(om.LinearBlockGS):
    """Exact linear solve of a group whose balance (``state_system``, one scalar state alpha) is
    followed by a feed-forward chain that it reads: the trim group of a lift-trimmed point, the
    coupled loop and the lift (StaticAeroelasticPoint with trim=True).

    The point's Jacobian is bordered by the balance's row and alpha's column,
    J = [[j_aa, j_ay], [j_ya, J_yy]], with J_yy block lower triangular in subsystem order (one
    block Gauss-Seidel sweep over the chain solves it, each block with its own solver: the loop's
    LoopBlockGS, the explicit functionals). The balance's own diagonal j_aa is zero (BalanceComp:
    the residual is the relative lift error), so a sweep over the whole point cannot solve for
    alpha; OpenMDAO's DirectSolver of the assembled point Jacobian can, but factorises the dense
    AIC inside it (4 x 3 s per trimmed analysis on 602 elements / 1800 boxes).

    Here alpha is eliminated (Schur complement of J_yy, a scalar; Golub & Van Loan 2013, sec. 3.2.11):
    * fwd, J d = r: d = d0 + da d1 with d0 = sweep(r, da = 0), d1 = sweep(0, da = 1) and
      da = (r_a - j_a.d0) / (j_a.d1), j_a.d the balance's linear residual of a state;
    * rev, J^T x = b: x = x0 + xa x1 with x0 = sweep^T(b, xa = 0), x1 = sweep^T(0, xa = 1) and
      xa = (b_a - g(x0)) / g(x1), g(x) = j_aa xa + j_ya^T x_y the alpha row of J^T x.
    Each solve costs one sweep (one loop solve) plus one unit sweep per linearisation and matvec
    scope (kept for further right-hand sides: total derivatives). The unit sweeps run with the
    point's own inputs in fwd (external inputs drive only d0) and with the parent's scope in rev
    (their products with the external inputs are combined with x0's as x is).
    """

    def _declare_options(self):
        super()._declare_options()
        self.options.declare("state_system", default="balance", types=str,
                             desc="name of the balance subsystem whose single output is eliminated")
        self.options.undeclare("use_aitken")
        self.options.undeclare("maxiter")

    def _setup_solvers(self, system, depth):
        super()._setup_solvers(system, depth)
        self._unit = {}
        balance = system._get_subsystem(self.options["state_system"])
        if balance is None or len(balance._doutputs) != 1:
            raise ValueError(f"TrimBorderedSolver on '{system.pathname}': state_system "
                             f"'{self.options['state_system']}' must be a subsystem with one scalar output")
        self._balance = balance
        self._chain = [s for s in system._subsystems_myproc if s is not balance]

    def _linearize(self):
        super()._linearize()
        self._unit = {}

    def _set_complex_step_mode(self, active):
        super()._set_complex_step_mode(active)
        self._unit = {}

    def _solve(self):
        """(BlockLinearSolver.solve sets the mode, calls this and resets the matvec scope after it.)"""
        mode = self._mode
        system = self._system()
        if system.comm.size > 1:
            raise NotImplementedError("TrimBorderedSolver runs serially (one point per process)")
        self._update_rhs_vec()
        rhs = self._rhs_vec.copy()
        a = self._balance._doutputs._parent_slice
        if mode == "fwd":
            self._solve_fwd(system, rhs, a)
        else:
            self._solve_rev(system, rhs, a)
        self._rhs_vec[:] = rhs

    # ---- forward: J d = r ----
    def _sweep_fwd(self, system, rhs, alpha):
        """d_outputs of the chain for d_alpha = alpha and right-hand side rhs; returns them and the
        balance's linear residual j_a.d. (The sweep is LinearBlockGS's without the balance: the
        balance's default solve_linear, the identity, would overwrite the eliminated state.)"""
        self._rhs_vec[:] = rhs
        self._balance._doutputs.set_val(alpha)
        for sub in self._chain:
            system._transfer("linear", "fwd", sub.name)
            b_vec = sub._dresiduals
            scope_out, scope_in = self._sub_scope(system, sub)
            if sub._iter_call_apply_linear():
                sub._apply_linear("fwd", scope_out, scope_in)
                b_vec *= -1.0
                b_vec += rhs[b_vec._parent_slice]
            else:
                b_vec.set_val(rhs[b_vec._parent_slice])
            sub._solve_linear("fwd", scope_out, scope_in)
        system._transfer("linear", "fwd", self._balance.name)
        self._balance._apply_linear("fwd", *self._sub_scope(system, self._balance))
        return system._doutputs.asarray(copy=True), self._balance._dresiduals.asarray(copy=True)

    def _unit_sweep(self, sweep, rhs):
        """The unit sweep (zero right-hand side, unit trim state) of this linearisation, computed once
        per matvec scope (OpenMDAO hands each solve new but equal scope sets)."""
        key = (self._mode, self._scope_out, self._scope_in)
        if self._unit.get("key") != key:
            self._unit = {"key": key, "value": sweep(np.zeros_like(rhs))}
        return self._unit["value"]

    def _solve_fwd(self, system, rhs, a):
        d0, r0 = self._sweep_fwd(system, rhs, 0.0)

        def unit(zero):
            outer_scope_in = self._scope_in
            self._scope_in = frozenset()           # the point's own inputs: external ones drive d0 only
            try:
                return self._sweep_fwd(system, zero, 1.0)
            finally:
                self._scope_in = outer_scope_in
        d1, r1 = self._unit_sweep(unit, rhs)
        da = self._alpha_step(rhs[a] - r0, r1, system)
        system._doutputs.set_val(d0 + da * d1)

    # ---- reverse: J^T x = b ----
    def _sweep_rev(self, system, rhs, alpha):
        """d_residuals and d_inputs of the point for x_alpha = alpha and right-hand side rhs; returns
        them and the alpha row of J^T x."""
        self._rhs_vec[:] = rhs
        balance = self._balance
        balance._dresiduals.set_val(alpha)
        balance._apply_linear("rev", *self._sub_scope(system, balance))     # j_ay^T x_a into its d_inputs
        g = balance._doutputs.asarray(copy=True)                             # j_aa x_a
        for sub in reversed(self._chain):
            b_vec = sub._doutputs
            b_vec.set_val(0.0)
            system._transfer("linear", "rev", sub.name)
            b_vec *= -1.0
            b_vec += rhs[b_vec._parent_slice]
            scope_out, scope_in = self._sub_scope(system, sub)
            sub._solve_linear("rev", scope_out, scope_in)
            if sub._iter_call_apply_linear():
                sub._apply_linear("rev", scope_out, scope_in)
            else:
                b_vec.set_val(0.0)
        balance._doutputs.set_val(0.0)
        system._transfer("linear", "rev", balance.name)                     # j_ya^T x_y
        g += balance._doutputs.asarray()
        return system._dresiduals.asarray(copy=True), system._dinputs.asarray(copy=True), g

    def _solve_rev(self, system, rhs, a):
        x0, in0, g0 = self._sweep_rev(system, rhs, 0.0)
        x1, in1, g1 = self._unit_sweep(lambda zero: self._sweep_rev(system, zero, 1.0), rhs)
        xa = self._alpha_step(rhs[a] - g0, g1, system)
        system._dresiduals.set_val(x0 + xa * x1)
        system._dinputs.set_val(in0 + xa * in1)

    def _sub_scope(self, system, sub):
        scope_out, scope_in = system._get_matvec_scope(sub)
        return (self._union_matvec_scope(self._scope_out, scope_out),
                self._union_matvec_scope(self._scope_in, scope_in))

    def _alpha_step(self, numerator, pivot, system):
        """The eliminated state's value numerator / pivot; a zero pivot (lift independent of alpha:
        the trim has no solution) raises."""
        if not np.all(np.isfinite(pivot)) or pivot[0] == 0.0:
            raise om.AnalysisError(f"TrimBorderedSolver on '{system.pathname}': the balance "
                                   f"'{self._balance.name}' does not depend on its state through the "
                                   f"chain (Schur complement {pivot[0]}); the trim is singular")
        return numerator[0] / pivot[0]
