"""LoopNewton (loop_newton.py): Newton's linearisations skip the partials w.r.t. the loop's external
inputs, and the total derivatives do not see the difference.

The O(n^2) AIC-derivative kernel is counted: an analysis of the linear (SOL 144) formulation, whose
AIC sits on the jig (an external input), must not call it; compute_totals calls it once. In the
nonlinear formulation the AIC moves with the loop's own u_aero: Newton needs the kernel and gets it.
Totals after a design change (Newton linearised with stale external partials) must equal those of a
fresh problem built at the new design. Newton's norm measures the displacement-transfer residual
against the semi-span (norm_refs): one Newton step per design on the finest seed model.
"""
import re
from dataclasses import replace

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.solvers.openmdao_adapter import (iteration_count, nonlinear_vectors, scaled_residuals,
                                                            subjac_parts, subjacobians)
from aeroelastic_components.aerodynamics import trailing_leg_kernels, vortex_lattice_solver
from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.coupling.static_model import FlightPoint, ModelDefinition, build_problem
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import atr72_wing, atr72_winglet

from tests.coupling.opt_models import coarse_definition, model_problem

POINT = FlightPoint("p", alpha_deg=4.0, mach=0.4, q=11348.4)
OF = ["p.CL", "p.CDi", "p.hinge_moment", "p.failure", "p.tip_displacement"]
WRT = {"twist_cp": None, "cant": None, "winglet_twist": None, "t_skin": [0, 12, 27], "p.alpha": None,
       "p.mach": None}


@pytest.fixture
def kernel_calls(monkeypatch):
    calls = []
    kernel = trailing_leg_kernels.leg_aic_gamma_derivatives

    def counted(*args, **kw):
        calls.append(1)
        return kernel(*args, **kw)
    monkeypatch.setattr(vortex_lattice_solver.tk, "leg_aic_gamma_derivatives", counted)
    return calls


def _problem(coupling, cant=45.0, twist=(1.0, 0.5, -1.0)):
    prob = model_problem(coarse_definition(cant=cant, coupling=coupling, atol=1e-10, rtol=1e-15), [POINT],
                         design_vars=WRT)
    prob.set_val("twist_cp", list(twist))
    prob.set_val("cant", cant)
    return prob


@pytest.mark.parametrize("coupling, newton_calls", [("linear", 0), ("nonlinear", None)])
def test_newton_skips_the_kernel_only_where_the_jig_is_external(coupling, newton_calls, kernel_calls):
    prob = _problem(coupling)
    prob.run_model()
    n_newton = len(kernel_calls)
    if newton_calls is None:
        assert n_newton >= 1          # the deformed AIC geometry is a state of the loop
    else:
        assert n_newton == newton_calls
    prob.compute_totals(of=OF, wrt=list(WRT))
    # the loop's lattice solver: one kernel call per linearisation (for the totals)
    assert len(kernel_calls) - n_newton == 1


@pytest.mark.parametrize("coupling", ["linear", "nonlinear"])
def test_totals_after_a_design_change_equal_a_fresh_problem(coupling):
    prob = _problem(coupling)
    prob.run_model()
    prob.compute_totals(of=OF, wrt=list(WRT))          # external partials at the first design
    new_twist, new_cant = (2.0, -0.5, 1.5), 60.0
    prob.set_val("twist_cp", list(new_twist))
    prob.set_val("cant", new_cant)
    prob.run_model()                                    # Newton: external partials left stale
    J = prob.compute_totals(of=OF, wrt=list(WRT))
    fresh = _problem(coupling, cant=new_cant, twist=new_twist)
    fresh.run_model()
    J_ref = fresh.compute_totals(of=OF, wrt=list(WRT))
    worst = max(np.max(np.abs(J[k] - J_ref[k])) / max(np.max(np.abs(J_ref[k])), 1e-300)
                for k in J_ref if np.max(np.abs(J_ref[k])) > 0.0)
    print(f"\n{coupling}: worst block difference vs a fresh problem {worst:.1e}")
    # both solves converge to rtol 1e-10 (LoopBlockGS) from Newton states converged to atol 1e-10:
    # the blocks agree to ~1e-10, a stale partial would be O(1) off
    assert worst < 1e-8


def test_newton_norm_measures_u_aero_relative_to_the_semi_span():
    """LoopNewton's norm: the u_aero residual (m) divided by the semi-span, the others as scaled
    by OpenMDAO (the beam's by q S); computed here from the residual vector independently."""
    prob = _problem("linear")
    prob.run_model()
    coupled = prob.model.model.p.coupled
    newton = coupled.nonlinear_solver
    span = prob.model.model.options["definition"].wing.semi_span
    assert newton.options["norm_refs"] == {"disp_xfer.u_aero": span}
    outputs, residuals = nonlinear_vectors(coupled)
    outputs.set_val(outputs.asarray() * (1.0 + 1e-3))       # a state off the solution
    r, norm = scaled_residuals(coupled, newton)
    parts = {name.split(".")[-1]: r[a:b].copy() for name, a, b in residuals.ranges()}
    expected = np.sqrt(sum(np.sum(v ** 2) for k, v in parts.items() if k != "u_aero")
                       + np.sum((parts["u_aero"] / span) ** 2))
    assert np.linalg.norm(parts["u_aero"]) > 0.0
    # the same residual vector, a 2-norm of ~1e3 entries in another order: gamma_1000 ~ 1e-13; 1e-12
    assert_near_equal(norm, expected, 1e-12)


def _finest_seed_problem():
    """The reference paper's finest model (0.005 m elements: 3011; 15 x 90 + 15 x 30 boxes: 1800), wing
    box, SOL 144 coupling, beam spline, cant 45 deg, case 3, built for shape derivatives as for an
    optimisation (the model of benchmarks/bench_totals.py)."""
    d = ModelDefinition(wing=atr72_wing("fine", twist_deg=(0.0,) * 6), winglet=atr72_winglet("fine", cant_deg=45.0),
                        beam_mesh=BeamMesh(element_size=0.005), section="wingbox",
                        solver=CouplingOptions(coupling="linear", transfer="beam_spline", linear_solver="lbgs"))
    return build_problem(d, [FlightPoint("case3", alpha_deg=8.0, mach=0.4, q=11348.4)], geometry_partials=True)


def _set_design(prob, k, base):
    """Design k near the start, as an optimiser's iterate: shape, structure and Mach move, so the AIC
    and its LU, G and the beam factorisation are all rebuilt."""
    s = 0.01 * (k + 1)
    prob.set_val("twist_cp", np.linspace(1.0, -1.0, 6) * 10.0 * s)
    prob.set_val("cant", 45.0 + 100.0 * s)
    prob.set_val("winglet_twist", 50.0 * s)
    prob.set_val("t_skin", base["t_skin"] * (1.0 + s))
    prob.set_val("t_spar", base["t_spar"] * (1.0 + s))
    prob.set_val("case3.mach", 0.4 + 0.5 * s)


def test_one_newton_step_per_design_on_the_finest_seed_model():
    """The linear formulation is linear in the states: one Newton step must do, whatever the design.
    On the finest model (3011 elements, 1800 boxes) the u_aero residual the beam's round-off leaves
    after that step is up to ~2e-7 m in norm, at atol 1e-7: with an absolute norm Newton took 3, 4,
    6 and 1 iterations for these four designs. Measured against the semi-span it is ~1e-8."""
    prob = _finest_seed_problem()
    prob.run_model()
    newton = prob.model.model.case3.coupled.nonlinear_solver
    base = {name: prob.get_val(name).copy() for name in ("t_skin", "t_spar")}
    iterations = []
    for k in range(4):
        _set_design(prob, k, base)
        prob.run_model()
        iterations.append(iteration_count(newton))
    print(f"\nNewton iterations per design: {iterations}")
    assert iterations == [1, 1, 1, 1]


def _aic_partial(prob):
    """The lattice solver's dR/dGamma subjacobian (n_boxes, n_boxes) and its AIC."""
    comp = prob.model.model.p.coupled.aero.solver
    n_b = comp._A.shape[0]
    subjac = subjacobians(comp)[(comp.pathname + ".circulation", comp.pathname + ".circulation")]
    return subjac_parts(subjac)[1].reshape(n_b, n_b), comp._A


@pytest.mark.parametrize("linear_solver, newton_copies", [("lbgs", False), ("krylov", True), ("direct", True)])
def test_newton_copies_the_aic_into_its_partial_only_for_solvers_that_read_it(linear_solver, newton_copies):
    """LoopBlockGS solves the lattice's block with its LU and never multiplies by dR/dGamma = A:
    Newton leaves that partial alone (its declared zeros). Krylov's products and the direct solver's
    assembled Jacobian read it: Newton copies A. compute_totals linearises outside Newton: copies."""
    prob = model_problem(coarse_definition(linear_solver=linear_solver), [POINT], design_vars={"p.alpha": None})
    prob.run_model()
    partial, A = _aic_partial(prob)
    if newton_copies:
        assert np.array_equal(partial, A)
    else:
        assert not np.any(partial)
    prob.compute_totals(of=["p.CL"], wrt=["p.alpha"])
    partial, A = _aic_partial(prob)
    assert np.array_equal(partial, A)


def _run(atol, maxiter=None):
    """The coarse wing + winglet, nonlinear coupling, at tolerances (atol, rtol 1e-16): None, or the
    AnalysisError's message."""
    d = coarse_definition(cant=45.0, coupling="nonlinear", atol=atol, rtol=1e-16)
    if maxiter is not None:
        d = replace(d, solver=replace(d.solver, maxiter=maxiter))
    prob = build_problem(d, [POINT], geometry_partials=False)
    try:
        prob.run_model()
    except om.AnalysisError as err:
        return str(err)
    return None


def test_a_residual_stalled_at_round_off_says_so_and_its_level_is_met():
    """An atol below the residual's round-off level cannot be met: the AnalysisError says where the
    residual stalled, and a solve to the atol it names converges; a solve stopped early (2 iterations,
    the residual still falling) or converged says nothing of the kind."""
    message = _run(1e-16)
    assert message is not None and "round-off level" in message, message
    level = float(re.search(r"set atol above (\d[\d.]*(?:e[+-]?\d+)?)", message).group(1))
    assert level > 0.0, message
    assert _run(2.0 * level) is None
    early = _run(1e-16, maxiter=2)
    assert early is not None and "round-off" not in early, early
