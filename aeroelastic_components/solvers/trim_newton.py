"""TrimNewton: the Newton of a lift-trimmed point's trim group, alpha kept in the aerodynamic range."""
import numpy as np
import openmdao.api as om

from aeroelastic_components.common.flight_conditions import ALPHA_RANGE_DEG
from aeroelastic_components.solvers import openmdao_adapter as oma
from aeroelastic_components.solvers.loop_newton import LoopNewton


class TrimNewton(LoopNewton):
    """LoopNewton around [balance, coupled loop, lift] (StaticAeroelasticPoint with trim=True).

    * Converged on the balance residual alone, the relative lift error (``norm_only``): every
      iteration re-solves the loop with its own Newton (solve_subsystems, max_sub_solves = maxiter).
    * alpha steps are clipped to ALPHA_RANGE_DEG (the balance's bounds, BoundsEnforceLS): a step
      past the linear aerodynamic model's range is never evaluated.
    * A target out of that range's reach raises at once: alpha on a bound with the lift still short
      of (or past) the target, the lift growing with alpha. Without it the clipped Newton would
      sit on the bound until maxiter; unclipped, it cycled between ~0 and ~80 deg.

    ``balance`` names the balance subsystem (output ``alpha``, residual (lift - target) / |target|).
    """

    def __init__(self, balance="balance", **kwargs):
        maxiter = kwargs.pop("maxiter", 20)
        defaults = dict(solve_subsystems=True, maxiter=maxiter, max_sub_solves=maxiter, atol=1e-9, rtol=1e-10,
                        err_on_non_converge=True, norm_only=(f"{balance}.alpha",))
        super().__init__(**{**defaults, **kwargs})
        self.linesearch = om.BoundsEnforceLS(bound_enforcement="scalar", print_bound_enforce=False)

    def convergence_norm(self, norm):
        norm = super().convergence_norm(norm)
        if not self.group.under_complex_step:
            self._check_reach()
        return norm

    def _check_reach(self):
        system = self.group
        outputs, residuals = oma.nonlinear_vectors(system)
        alpha = float(np.real(outputs["alpha"][0]))
        residual = float(np.real(residuals["alpha"][0]))   # (lift - target) / |target|
        lo, hi = ALPHA_RANGE_DEG
        short = (alpha >= hi and residual < -self.options["atol"]) or (alpha <= lo and residual > self.options["atol"])
        if short:
            raise om.AnalysisError(
                f"trim of '{system.pathname}': lift_target is out of reach of alpha in [{lo:g}, {hi:g}] deg "
                f"(the linear aerodynamic model's range): at alpha = {alpha:g} deg the lift misses it by "
                f"{100 * residual:+.1f} % of the target")
