"""LoopNewton: Newton on the coupled loop that leaves out the partials its linear solves never read."""
import numpy as np
import openmdao.api as om

from aeroelastic_components.solvers import openmdao_adapter as oma

# a residual that came down by STALL_DROP from its start and then stayed within a factor STALL_BAND
# for STALL_ITERATIONS Newton iterations has reached its round-off level (Newton converges
# quadratically until there): the failure message says so, and what atol would be met
STALL_DROP, STALL_BAND, STALL_ITERATIONS = 1e-6, 10.0, 5


def fed_by(system):
    """Predicate on absolute input names: is the input's source an output of ``system`` (the loop)?"""
    sources = oma.connection_sources(system)
    own = system.pathname + "."
    return lambda abs_input: sources.get(abs_input, "").startswith(own)


class LoopNewton(oma.NewtonHooks):
    """Newton whose linearisations skip the partials w.r.t. the loop's external inputs.

    A Newton step solves for the loop's own outputs: its matvec scope holds only the inputs the
    loop feeds itself, so the partials w.r.t. the external ones (jig coordinates x_aero0 /
    x_struct0, the section properties, the hinge axis, mach) are never read inside the solve; only
    total derivatives read them, and compute_totals and check_partials linearise outside this solve
    with them. Components that can skip them expose ``frozen_inputs`` (a frozenset of input names
    whose partials keep their last values); during ``solve`` each gets the names of its inputs fed
    from outside the loop. Skipped are the O(n^2) AIC-derivative kernel
    (the jig is external in the linear formulation) and the coordinate partials of the transfers
    and the beam, the dominant costs of a re-solve (new alpha) of a model built for shape derivatives.
    Components may also expose ``frozen_outputs``: when the loop's linear solver never reads the
    partials w.r.t. a component's own outputs (it says so with ``reads_own_output_partials = False``:
    LoopBlockGS, whose sweeps solve each block with the component's own solve_linear), each gets its
    output names during ``solve``; the lattice then skips copying its dense AIC into dR/dGamma.

    Its convergence norm may divide chosen residuals by a reference (``norm_refs``): the loop passes
    the semi-span for the displacement transfer's residual u_aero - G u_struct (m), which holds the
    round-off of the beam solve (~1e-9 of the deflection, which on a fine model reaches an absolute
    atol in metres and would keep Newton iterating on round-off after a design change).
    The linear solvers' norms are not changed. A solve that fails to converge because its residual
    stalled at its round-off level (``stall_note``) says so in its AnalysisError, with the level:
    an atol below it cannot be met on that model. A Newton around a loop that its own Newton converges
    (the trim: solve_subsystems) may measure only the residual it alone drives (``norm_only``: the
    balance's relative lift error); the others then hold the inner solver's tolerance and the
    round-off of the explicit outputs (element loads ~1e-6 N m), which an absolute atol cannot meet.
    """

    def add_options(self, options):
        options.declare("norm_refs", default=None, types=(dict, type(None)),
                        desc="{output path relative to the solver's group: reference}: that output's "
                             "residual is divided by it in the convergence norm")
        options.declare("norm_only", default=None, types=(tuple, type(None)),
                        desc="output paths relative to the solver's group whose residuals alone make up "
                             "the convergence norm (the others are converged by the subsystems' own "
                             "solvers: needs solve_subsystems)")

    def on_setup(self, system):
        if self.options["norm_only"] is not None and not (
                self.options["solve_subsystems"] and self.options["max_sub_solves"] >= self.options["maxiter"]):
            raise ValueError(f"LoopNewton on '{system.pathname}': norm_only needs solve_subsystems=True "
                             f"and max_sub_solves >= maxiter (every iteration re-solves the subsystems)")
        self._frozen = None
        self._weights = None
        self._norms = []

    def convergence_norm(self, norm):
        """OpenMDAO's residual norm, or with ``norm_refs`` / ``norm_only`` the weighted one; kept per
        iteration of the current solve (``stall_note``)."""
        norm = self._weighted_norm(norm)
        self._norms.append(norm)
        return norm

    def stall_note(self):
        """'' or, when the residual of the current solve came down by STALL_DROP and then stayed within
        STALL_BAND for the last STALL_ITERATIONS iterations, a sentence giving that round-off level."""
        norms = self._norms
        if len(norms) < STALL_ITERATIONS + 1:
            return ""
        tail = norms[-STALL_ITERATIONS:]
        low, high = min(tail), max(tail)
        if not (0.0 < low and high <= STALL_BAND * low and high <= STALL_DROP * norms[0]):
            return ""
        return (f"Its residual fell from {norms[0]:.3g} to {low:.3g} and stayed between {low:.3g} and "
                f"{high:.3g} for its last {STALL_ITERATIONS} iterations: that is the residual's round-off "
                f"level on this model, which atol {self.options['atol']:g} (rtol {self.options['rtol']:g}) is "
                f"below; set atol above {high:.2g}.")

    def _weighted_norm(self, norm):
        refs, only = self.options["norm_refs"] or {}, self.options["norm_only"]
        if (not refs and only is None) or (only is not None and self.group.under_complex_step):
            return norm                          # (no subsystem solves under complex step)
        residuals = oma.nonlinear_vectors(self.group)[1]
        if self._weights is None:
            own = self.group.pathname + "."
            self._weights = np.ones(len(residuals)) if only is None else np.zeros(len(residuals))
            for name, start, stop in residuals.ranges():
                local = name[len(own):]
                if only is not None and local in only:
                    self._weights[start:stop] = 1.0
                if local in refs:
                    self._weights[start:stop] = 1.0 / refs[local]
            if only is not None and not self._weights.any():
                raise ValueError(f"LoopNewton on '{self.group.pathname}': norm_only {only} names no output")
        return float(np.linalg.norm(residuals.asarray() * self._weights))

    def _frozen_names(self):
        """[(component, frozenset of its input names fed from outside the loop, frozenset of its own
        output names or None if it has no ``frozen_outputs``)], once per setup."""
        if self._frozen is None:
            system = self.group
            internal = fed_by(system)
            self._frozen = []
            for comp in system.system_iter(recurse=True):
                if not hasattr(comp, "frozen_inputs"):
                    continue
                local = len(comp.pathname) + 1
                inputs = frozenset(abs_name[local:] for abs_name in oma.own_variables(comp, "input")
                                   if not internal(abs_name))
                outputs = (frozenset(abs_name[local:] for abs_name in oma.own_variables(comp, "output"))
                           if hasattr(comp, "frozen_outputs") else None)
                self._frozen.append((comp, inputs, outputs))
        return self._frozen

    def solve(self):
        frozen = self._frozen_names()
        own_read = getattr(self.group.linear_solver, "reads_own_output_partials", True)
        # (a LoopNewton around this one, the trim's, set its own: restored after)
        outer = [(comp.frozen_inputs, getattr(comp, "frozen_outputs", None)) for comp, _, _ in frozen]
        for comp, inputs, outputs in frozen:
            comp.frozen_inputs = inputs
            if outputs is not None:
                comp.frozen_outputs = frozenset() if own_read else outputs
        self._norms = []
        try:
            super().solve()
        except om.AnalysisError as err:
            note = self.stall_note()
            if not note:
                raise
            raise om.AnalysisError(f"{err} {note}") from err
        finally:
            for (comp, _, outputs), (inputs, own) in zip(frozen, outer):
                comp.frozen_inputs = inputs
                if outputs is not None:
                    comp.frozen_outputs = own
