"""TrimBorderedSolver: the linear solve of a lift-trimmed point, bordered on its one trim state."""
import numpy as np
import openmdao.api as om

from aeroelastic_components.solvers import openmdao_adapter as oma


class TrimBorderedSolver(oma.BlockGSHooks):
    """Exact linear solve of a group whose balance (``state_system``, one scalar state alpha) is
    followed by a feed-forward chain that it reads: the trim group of a lift-trimmed point, the
    coupled loop and the lift (StaticAeroelasticPoint with trim=True).

    The point's Jacobian is bordered by the balance's row and alpha's column,
    J = [[j_aa, j_ay], [j_ya, J_yy]], with J_yy block lower triangular in subsystem order (one
    block Gauss-Seidel sweep over the chain solves it, each block with its own solver: the loop's
    LoopBlockGS, the explicit functionals). The balance's own diagonal j_aa is zero (BalanceComp:
    the residual is the relative lift error), so a sweep over the whole point cannot solve for
    alpha; OpenMDAO's DirectSolver of the assembled point Jacobian can, but factorises the dense
    AIC inside it, which the loop's own solver avoids.

    Here alpha is eliminated (Schur complement of J_yy, a scalar; Golub & Van Loan 2013, sec. 3.2.11):
    * fwd, J d = r: d = d0 + da d1 with d0 = sweep(r, da = 0), d1 = sweep(0, da = 1) and
      da = (r_a - j_a.d0) / (j_a.d1), j_a.d the balance's linear residual of a state;
    * rev, J^T x = b: x = x0 + xa x1 with x0 = sweep^T(b, xa = 0), x1 = sweep^T(0, xa = 1) and
      xa = (b_a - g(x0)) / g(x1), g(x) = j_aa xa + j_ya^T x_y the alpha row of J^T x.
    Each solve costs one sweep (one loop solve) plus one unit sweep per linearisation and matvec
    scope (kept for further right-hand sides: total derivatives). The unit sweeps run with the
    point's own inputs in fwd (external inputs drive only d0) and with the parent's scope in rev
    (their products with the external inputs are combined with x0's as x is).

    Each sweep is LinearBlockGS's own (``gs_sweep``) over the whole point, the balance included;
    the balance's step is made harmless around it (see ``_sweep_fwd`` / ``_sweep_rev``).
    """

    def add_options(self, options):
        options.declare("state_system", default="balance", types=str,
                        desc="name of the balance subsystem whose single output is eliminated")
        # the sweeps are exact: no iterations, and no Aitken relaxation in LinearBlockGS's sweep
        options.undeclare("use_aitken")
        options.declare("use_aitken", default=False, values=[False], desc="(not used: each sweep is exact)")
        options.undeclare("maxiter")

    def on_setup(self, system):
        self._unit = {}
        balance = oma.subsystem(system, self.options["state_system"])
        if balance is None or len(oma.linear_vectors(balance)[0]) != 1:
            raise ValueError(f"TrimBorderedSolver on '{system.pathname}': state_system "
                             f"'{self.options['state_system']}' must be a subsystem with one scalar output")
        self._balance = balance

    def on_linearize(self):
        self._unit = {}

    def on_complex_step(self, active):
        self._unit = {}

    def solve_block(self):
        """(BlockLinearSolver.solve sets the mode, calls this and resets the matvec scope after it.)"""
        system = self.group
        if system.comm.size > 1:
            raise NotImplementedError("TrimBorderedSolver runs serially (one point per process)")
        rhs = self.rhs.copy()
        a = oma.vector_slice(oma.linear_vectors(self._balance)[0])
        if self.sweep_mode == "fwd":
            self._solve_fwd(system, rhs, a)
        else:
            self._solve_rev(system, rhs, a)
        self.rhs[:] = rhs

    # ---- forward: J d = r ----
    def _sweep_fwd(self, system, rhs, a, alpha):
        """d_outputs of the point for d_alpha = alpha and right-hand side rhs; returns them and the
        balance's linear residual j_a.d.

        LinearBlockGS's sweep from d_outputs = 0, the balance first: its step sets d_alpha to its
        right-hand side minus its product with the state (zero) and with the external inputs in
        scope (e, formed here beforehand), its solve_linear being the identity (an ImplicitComponent's
        default). So the balance's right-hand side is set to alpha + e for the sweep, and the chain
        reads d_alpha = alpha. The balance's residual of the swept state is formed after the sweep."""
        d_outputs, _, _ = oma.linear_vectors(system)
        balance = self._balance
        b_residuals = oma.linear_vectors(balance)[1]
        d_outputs.set_val(0.0)
        oma.transfer_into(system, balance, "fwd")
        oma.apply_linear(balance, "fwd", *self.subsystem_scope(balance))      # e (the state is zero)
        self.rhs[:] = rhs
        self.rhs[a] = alpha + b_residuals.asarray()
        self.gs_sweep()
        if d_outputs.asarray()[a][0] != alpha:
            raise ValueError(f"TrimBorderedSolver on '{system.pathname}': state_system '{balance.name}' must "
                             f"have the identity as its linear solve (an ImplicitComponent's default)")
        oma.transfer_into(system, balance, "fwd")
        oma.apply_linear(balance, "fwd", *self.subsystem_scope(balance))      # j_a.d
        return d_outputs.asarray(copy=True), b_residuals.asarray(copy=True)

    def _unit_sweep(self, sweep, rhs):
        """The unit sweep (zero right-hand side, unit trim state) of this linearisation, computed once
        per matvec scope (OpenMDAO hands each solve new but equal scope sets)."""
        key = (self.sweep_mode, self.output_scope, self.input_scope)
        if self._unit.get("key") != key:
            self._unit = {"key": key, "value": sweep(np.zeros_like(rhs))}
        return self._unit["value"]

    def _solve_fwd(self, system, rhs, a):
        d0, r0 = self._sweep_fwd(system, rhs, a, 0.0)

        def unit(zero):
            outer_scope_in = self.input_scope
            self.input_scope = frozenset()        # the point's own inputs: external ones drive d0 only
            try:
                return self._sweep_fwd(system, zero, a, 1.0)
            finally:
                self.input_scope = outer_scope_in
        d1, r1 = self._unit_sweep(unit, rhs)
        da = self._alpha_step(rhs[a] - r0, r1, system)
        oma.linear_vectors(system)[0].set_val(d0 + da * d1)

    # ---- reverse: J^T x = b ----
    def _sweep_rev(self, system, rhs, a, alpha):
        """d_residuals and d_inputs of the point for x_alpha = alpha and right-hand side rhs; returns
        them and the alpha row of J^T x.

        The balance's product with x_alpha (j_ay^T x_a into its d_inputs, j_aa x_a into its d_outputs)
        is formed first; LinearBlockGS's reverse sweep then runs the chain (which reads those d_inputs
        through the transfers) and last the balance, whose own step would overwrite x_alpha and its
        d_inputs: both are set back after it, and the transposed transfer j_ya^T x_y is formed again."""
        _, d_residuals, d_inputs = oma.linear_vectors(system)
        balance = self._balance
        b_outputs, b_residuals, b_inputs = oma.linear_vectors(balance)
        self.rhs[:] = rhs
        b_residuals.set_val(alpha)
        oma.apply_linear(balance, "rev", *self.subsystem_scope(balance))     # j_ay^T x_a into its d_inputs
        g = b_outputs.asarray(copy=True)                                     # j_aa x_a
        balance_inputs = b_inputs.asarray(copy=True)
        self.gs_sweep()
        b_residuals.set_val(alpha)
        b_inputs.set_val(balance_inputs)
        b_outputs.set_val(0.0)
        oma.transfer_into(system, balance, "rev")                           # j_ya^T x_y
        g += b_outputs.asarray()
        return d_residuals.asarray(copy=True), d_inputs.asarray(copy=True), g

    def _solve_rev(self, system, rhs, a):
        x0, in0, g0 = self._sweep_rev(system, rhs, a, 0.0)
        x1, in1, g1 = self._unit_sweep(lambda zero: self._sweep_rev(system, zero, a, 1.0), rhs)
        xa = self._alpha_step(rhs[a] - g0, g1, system)
        _, d_residuals, d_inputs = oma.linear_vectors(system)
        d_residuals.set_val(x0 + xa * x1)
        d_inputs.set_val(in0 + xa * in1)

    def _alpha_step(self, numerator, pivot, system):
        """The eliminated state's value numerator / pivot; a zero pivot (lift independent of alpha:
        the trim has no solution) raises."""
        if not np.all(np.isfinite(pivot)) or pivot[0] == 0.0:
            raise om.AnalysisError(f"TrimBorderedSolver on '{system.pathname}': the balance "
                                   f"'{self._balance.name}' does not depend on its state through the "
                                   f"chain (Schur complement {pivot[0]}); the trim is singular")
        return numerator[0] / pivot[0]
