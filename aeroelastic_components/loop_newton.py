"""LoopNewton: Newton on the coupled loop that leaves out the partials only total derivatives read."""
import openmdao.api as om


class LoopNewton(om.NewtonSolver):
    """Newton whose linearisations skip the partials w.r.t. the loop's external inputs.

    A Newton step solves for the loop's own outputs: its matvec scope holds only the inputs the
    loop feeds itself, so the partials w.r.t. the external ones (jig coordinates x_aero0 /
    x_struct0, the section properties, the hinge axis, mach) are never read inside the solve; only
    total derivatives read them, and compute_totals and check_partials linearise outside this solve
    with them. Components that can skip them expose ``frozen_inputs`` (a frozenset of input names
    whose partials keep their last values); during ``solve`` each gets the names of its inputs fed
    from outside the loop. On the seed's finest model that is the O(n^2) AIC-derivative kernel
    (the jig is external in the linear formulation) and the coordinate partials of the transfers
    and the beam: one analysis of a model built for shape derivatives 0.66 -> 0.27 s.
    """

    def _setup_solvers(self, system, depth):
        super()._setup_solvers(system, depth)
        self._frozen = None

    def _external_inputs(self):
        """[(component, frozenset of its input names fed from outside the loop)], once per setup."""
        if self._frozen is None:
            system = self._system()
            sources = system._problem_meta["model_ref"]()._conn_global_abs_in2out
            own = system.pathname + "."
            self._frozen = []
            for comp in system.system_iter(recurse=True):
                if not hasattr(comp, "frozen_inputs") or not hasattr(comp, "_var_abs2meta"):
                    continue
                names = frozenset(abs_name[len(comp.pathname) + 1:] for abs_name in comp._var_abs2meta["input"]
                                  if not sources.get(abs_name, "").startswith(own))
                self._frozen.append((comp, names))
        return self._frozen

    def solve(self):
        frozen = self._external_inputs()
        for comp, names in frozen:
            comp.frozen_inputs = names
        try:
            super().solve()
        finally:
            for comp, _ in frozen:
                comp.frozen_inputs = frozenset()
