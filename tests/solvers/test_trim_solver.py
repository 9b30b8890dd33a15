"""Lift-trimmed points: TrimBorderedSolver (alpha eliminated from the trim group's linear system).

Independent numbers: the same linear systems solved by a sparse LU of the trim group's assembled
Jacobian (RefinedDirectSolver, the solver the trim used before), and central differences of trimmed analyses
(the step-study plateau of ``totals_study.py``). Model: the coarse ATR 72 wing-box model of the
totals tests, trimmed to 150 kN on the half wing at the seed's sea-level q.
"""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.solvers.openmdao_adapter import iteration_count, watch_norms
from aeroelastic_components.solvers.coupled_linear_solvers import RefinedDirectSolver
from aeroelastic_components.coupling.static_model import FlightPoint

from tests.coupling.opt_models import coarse_definition, model_problem
from tests.coupling.totals_study import analytic_totals, central_difference_study, compare_totals

POINT = FlightPoint("p", alpha_deg=4.0, mach=0.4, q=11348.4, lift_target=150e3)
FUNCTIONALS = ["p.alpha", "p.CDi", "p.hinge_moment", "p.failure", "p.tip_displacement"]
DESIGN = {"twist_cp": None, "cant": None, "winglet_twist": None, "t_skin": [0, 12, 27], "p.lift_target": None,
          "p.q": None}


def _problem(mode, direct=False, reference=False, cant=45.0, coupling="linear", design=DESIGN, linear_solver="lbgs"):
    """The trimmed model, run. ``direct``: the trim group's linear solver replaced by the assembled LU.
    ``reference``: the difference reference, both Newtons run to the round-off floor (as in
    test_totals_coupled: a perturbed run must not stop at a tolerance a 1e-5 step can hide in)."""
    kw = dict(linear_solver="direct", atol=1e-14, rtol=1e-16) if reference else dict(linear_solver=linear_solver)
    prob = model_problem(coarse_definition(cant=cant, coupling=coupling, **kw), [POINT], mode=mode,
                         design_vars=design)
    trim = prob.model.model.p.trim
    if direct:
        trim.linear_solver = RefinedDirectSolver(assemble_jac=True)
    if reference:
        prob.model.model.p.trim.coupled.nonlinear_solver.options.set(maxiter=6,
                                                                                    err_on_non_converge=False)
        trim.nonlinear_solver.options.set(atol=1e-16, rtol=1e-16, maxiter=6, err_on_non_converge=False)
    prob.set_val("twist_cp", [1.0, 0.5, -1.0])
    prob.run_model()
    # TrimNewton stops below atol 1e-9 on the relative lift error (BalanceComp normalize=True): 1e-8
    assert_near_equal(prob.get_val("p.lift", units="N"), POINT.lift_target, 1e-8)
    return prob


@pytest.mark.parametrize("coupling", ["linear", "nonlinear"])
def test_bordered_solve_equals_the_assembled_lu(coupling):
    # same linearisation, two solvers: every total (fwd and rev) within 1e-9 of the LU's, relative
    # to the block's largest entry (the refined LU is accurate to ~4e-11 on this model)
    lu = analytic_totals(_problem("rev", direct=True, coupling=coupling), FUNCTIONALS, DESIGN)
    worst = 0.0
    for mode in ("fwd", "rev"):
        J = analytic_totals(_problem(mode, coupling=coupling), FUNCTIONALS, DESIGN)
        for key, ref in lu.items():
            scale = max(np.abs(ref).max(), 1e-30)
            worst = max(worst, np.abs(J[key] - ref).max() / scale)
    print(f"{coupling}: worst block difference bordered vs assembled LU {worst:.1e}")
    # derivation: the bordered solve's loop stops at rtol 1e-10 (kappa ~ 1.1) and the refined LU is
    # accurate to ~u cond(J) after refinement (~4e-11 here); relative to each block's own largest
    # entry the bound grows as that block shrinks against its row (as in test_adjoint_block_gs):
    # measured 6.9e-12; kept, the metric (not the number) is what would need changing
    assert worst < 1e-9


@pytest.mark.slow
def test_trimmed_totals_match_central_differences():
    # one column per kind of design variable (the full set is compared with the LU above)
    # slow (60 trimmed solves of the central-difference study, the default run's longest test): the
    # default run keeps the trimmed totals against the assembled LU (above) and every component's
    # partials against complex step, which together determine them
    design = {"twist_cp": [2], "cant": None, "t_skin": [12], "p.lift_target": None, "p.q": None}
    J = {mode: analytic_totals(_problem(mode, design=design), FUNCTIONALS, design) for mode in ("fwd", "rev")}
    prob = _problem("rev", reference=True, design=design)
    x_ref = {"twist_cp": 1.0, "cant": 1.0, "p.lift_target": POINT.lift_target, "p.q": POINT.q,
             "t_skin": float(np.mean(prob.get_val("t_skin")))}
    study, steps = central_difference_study(prob, FUNCTIONALS, design, x_ref,
                                            steps=(1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5))
    worst = compare_totals(J["fwd"], J["rev"], study, steps, rtol=1e-5, atol_rel=1e-5)
    print(f"worst relative block error {worst:.2e}")
    # d alpha / d lift_target is 1 / (the elastic lift slope): positive
    assert J["rev"]["p.alpha", "p.lift_target"][0, 0] > 0.0


def test_trim_newton_converges_quadratically():
    # the bordered step is the exact Newton step of the trim group: from alpha 4 deg to 150 kN the relative
    # lift errors fall as e_{k+1} ~ C e_k^2 (C bounded) until round-off
    prob = model_problem(coarse_definition(cant=45.0), [POINT], design_vars=DESIGN)
    newton = prob.model.model.p.trim.nonlinear_solver
    norms = []
    watch_norms(newton, norms.append)
    prob.run_model()
    errors = [e for e in norms if e > 1e-13]      # the round-off floor of a relative lift error: ~100 u
    print("relative lift error per trim Newton iteration:", ", ".join(f"{e:.1e}" for e in norms))
    assert len(errors) >= 3
    ratios = [errors[k + 1] / errors[k] ** 2 for k in range(len(errors) - 1)]
    assert max(ratios) < 10.0 and len(norms) <= 5


def test_trim_on_a_point_without_lift_dependence_raises():
    # q = 0: lift is zero at every alpha, the Schur complement is zero and the trim has no solution
    prob = model_problem(coarse_definition(cant=0.0), [FlightPoint("p", 4.0, 0.4, q=11348.4, lift_target=1e5)],
                         design_vars=DESIGN)
    prob.set_val("p.q", 0.0)
    with pytest.raises(om.AnalysisError, match="trim is singular"):
        prob.run_model()


def test_analysis_after_totals_equals_a_fresh_one():
    # the solver must not keep the totals' matvec scope (the external inputs' stale d_inputs would
    # then drive the next Newton step): after compute_totals and a design change the trim converges
    # as a fresh problem does, to the same state
    prob = _problem("rev")
    prob.compute_totals(of=FUNCTIONALS, wrt=list(DESIGN))
    prob.set_val("cant", 50.0)
    prob.set_val("t_skin", 1.05 * prob.get_val("t_skin"))
    prob.run_model()
    iterations = iteration_count(prob.model.model.p.trim.nonlinear_solver)
    fresh = model_problem(coarse_definition(cant=50.0), [POINT], design_vars=DESIGN)
    fresh.set_val("twist_cp", [1.0, 0.5, -1.0])
    fresh.set_val("t_skin", prob.get_val("t_skin"))
    fresh.run_model()
    assert iterations <= 3
    for key in FUNCTIONALS:
        assert_near_equal(prob.get_val(key), fresh.get_val(key), 1e-8)


@pytest.mark.parametrize("mode", ["fwd", "rev"])
def test_unit_sweep_runs_once_per_totals(mode):
    # one sweep per right-hand side plus one unit sweep per linearisation: OpenMDAO hands every
    # solve of compute_totals new (equal) scope sets, which must not trigger a new unit sweep
    prob = _problem(mode)
    solver = prob.model.model.p.trim.linear_solver
    name = "_sweep_fwd" if mode == "fwd" else "_sweep_rev"
    sweep, calls = getattr(solver, name), []
    setattr(solver, name, lambda *args: calls.append(args[-1]) or sweep(*args))
    prob.compute_totals(of=FUNCTIONALS, wrt=list(DESIGN))
    n_rhs = sum(1 for alpha in calls if alpha == 0.0)
    assert calls.count(1.0) == 1 and n_rhs >= (9 if mode == "fwd" else 4)


@pytest.mark.parametrize("target", [5e6, -5e6])
def test_unreachable_lift_target_raises_at_once(target):
    # the coarse model's lift at alpha = 20 deg is ~0.65 MN (-87 % of 5 MN): the target needs an
    # alpha beyond the linear aerodynamic model's range; the clipped Newton stops on the bound with
    # a named error (unclipped it cycled between ~0 and ~80 deg until maxiter)
    prob = model_problem(coarse_definition(cant=45.0), [FlightPoint("p", 4.0, 0.4, q=11348.4, lift_target=target)],
                         design_vars=DESIGN)
    with pytest.raises(om.AnalysisError, match=r"lift_target is out of reach of alpha in \[-20, 20\] deg"):
        prob.run_model()
    newton = prob.model.model.p.trim.nonlinear_solver
    assert iteration_count(newton) <= 2
    assert abs(prob.get_val("p.alpha")[0]) == 20.0


def test_trim_totals_with_every_loop_linear_solver():
    # the bordered sweep runs the loop with its own linear solver, whichever it is: the trimmed
    # totals with the loop's 'direct' and 'krylov' solvers equal the default 'lbgs' ones (< 1e-9
    # of each block's largest entry; measured 1.4e-10)
    ref = analytic_totals(_problem("rev"), FUNCTIONALS, DESIGN)
    for linear_solver in ("direct", "krylov"):
        for mode in ("fwd", "rev"):
            J = analytic_totals(_problem(mode, linear_solver=linear_solver), FUNCTIONALS, DESIGN)
            worst = max(np.abs(J[k] - ref[k]).max() / max(np.abs(ref[k]).max(), 1e-30) for k in ref)
            # each loop solver to its tolerance (rtol 1e-10, the LU refined): as in the test above
            assert worst < 1e-9, (linear_solver, mode, worst)
