"""Coupled static aeroelastic solve: convergence, solver agreement, limits, hinge equilibrium."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.solvers.openmdao_adapter import iteration_count
from aeroelastic_components.coupling.static_model import FlightPoint, build_problem

from tests.coupling.coupled_models import small_definition

CASE3 = FlightPoint("p", alpha_deg=8.0, mach=0.4, q=11348.4)
OUTPUTS = ("CL", "lift", "CDi", "hinge_moment", "max_translation", "failure", "root_bending_moment")


def _run(definition, point=CASE3, rigid=False):
    prob = build_problem(definition, [point], rigid=rigid, geometry_partials=False)
    prob.run_model()
    return prob


def _newton_iterations(prob):
    return iteration_count(prob.model.model.p.coupled.nonlinear_solver)


@pytest.mark.parametrize("cant", [0.0, 60.0])
def test_linear_coupling_converges_in_one_newton_step(cant, capsys):
    prob = _run(small_definition(cant=cant))
    solver = prob.model.model.p.coupled.nonlinear_solver
    print(f"cant {cant}: Newton iterations {iteration_count(solver)}")
    assert iteration_count(solver) == 1
    assert prob.get_val("p.max_translation")[0] > 1e-3     # a real deflection, not a rigid wing


@pytest.mark.parametrize("transfer", ["beam_spline", "rigid_link"])
@pytest.mark.parametrize("coupling", ["linear", "nonlinear"])
def test_newton_and_nlbgs_agree(coupling, transfer):
    ref = _run(small_definition(cant=45.0, coupling=coupling, transfer=transfer))
    for nl in ("nlbgs", "nlbgs_aitken"):
        other = _run(small_definition(cant=45.0, coupling=coupling, transfer=transfer, nonlinear_solver=nl))
        for key in OUTPUTS:
            # not round-off: each solver stops at a relative load imbalance atol = 1e-7
            # (CouplingOptions), an output error <= atol (q S / L) / (1 - q / q_div) ~ 1e-7 * 2 * 2,
            # twice that for CDi (quadratic), for either solver: 2e-6 (a lagged or missing coupling
            # term is >= 1e-4); the former 1e-8 held only because Newton overshoots its tolerance
            assert_near_equal(other.get_val(f"p.{key}"), ref.get_val(f"p.{key}"), 2e-6)


def test_small_q_gives_the_rigid_answer():
    rigid = _run(small_definition(cant=30.0), rigid=True)
    for q, tol in ((1.0, 1e-3), (1e-3, 1e-6)):
        elastic = _run(small_definition(cant=30.0), FlightPoint("p", 8.0, 0.4, q=q))
        # lift per q: elastic -> rigid linearly in q (relative change ~ q / q_div)
        assert_near_equal(elastic.get_val("p.CL"), rigid.get_val("p.CL"), tol)
        assert_near_equal(elastic.get_val("p.hinge_moment") / q, rigid.get_val("p.hinge_moment") / CASE3.q, tol)


def test_linear_and_nonlinear_differ_at_first_order_in_q():
    # SOL 144 ('linear') keeps the box forces on the jig normals and the AIC on the jig; the
    # nonlinear formulation turns the forces with the boxes (follower loads) and moves the AIC.
    # Both terms are first order in the deflection u ~ q times the rigid loads, so the two
    # formulations meet as q -> 0 with a gap a q + b q^2: halving q halves the gap in the limit.
    gaps = []
    for q in (4000.0, 2000.0, 1000.0, 500.0):
        point = FlightPoint("p", 8.0, 0.4, q=q)
        lin = _run(small_definition(cant=45.0, coupling="linear"), point).get_val("p.CL")[0]
        non = _run(small_definition(cant=45.0, coupling="nonlinear"), point).get_val("p.CL")[0]
        gaps.append(abs(non - lin))
    ratios = [gaps[i] / gaps[i + 1] for i in range(3)]
    print("CL gap nonlinear - linear:", gaps, "halving ratios", ratios)
    assert ratios[0] > ratios[1] > ratios[2] > 2.0      # a q + b q^2 with a, b > 0
    assert abs(ratios[2] - 2.0) < 0.15                  # -> 2: first order as q -> 0
    assert gaps[-1] < 1e-3                              # CL gap at q = 500 Pa


@pytest.mark.parametrize("cant", [0.0, 45.0, 90.0, 120.0])
def test_hinge_moment_structure_equals_aerodynamics(cant):
    # the locked hinge carries the moment of the winglet's air loads about the fold line
    # (linear statics: loads at the jig points); both computed independently
    prob = _run(small_definition(cant=cant))
    # linear coupling: one Newton step solves to round-off, so the moments differ by the outboard
    # part's equilibrium round-off, (gamma_3w g + gamma_64) |K_e||u| with lever arms
    # (tests/tolerances.py equilibrium_bound on this model: 2.5e-9, 4.9e-8, 6.5e-8, 1.6e-7 of M_h at
    # cant 0, 45, 90, 120)
    assert_near_equal(prob.get_val("p.hinge_moment_structural"), prob.get_val("p.hinge_moment"), 2e-7)


def test_hinge_spring_rotation_is_moment_over_stiffness():
    k_h = 2.0e6
    prob = _run(small_definition(cant=30.0, hinge_stiffness=k_h))
    d = prob.model.model.folding_wing
    a, b = d.beam_layout.hinge
    u = prob.get_val("p.u_struct").reshape(-1, 6)
    fold = np.dot(u[b, 3:] - u[a, 3:], d.hinge_axis)
    # fold is a difference of two rotations, each to the beam solve's first-order bound
    # |K^-1||dK||u| (tests/tolerances.py lu_solve_bound on this model: 7.1e-7 of the fold; the
    # linear coupling solves to round-off); M_h's own equilibrium round-off is far below
    assert_near_equal(fold, prob.get_val("p.hinge_moment_structural")[0] / k_h, 1e-6)
    locked = _run(small_definition(cant=30.0))
    assert prob.get_val("p.max_translation")[0] > locked.get_val("p.max_translation")[0]


def test_non_converged_solve_raises():
    from aeroelastic_components.coupling.coupled import CouplingOptions
    from dataclasses import replace
    d = small_definition(cant=30.0, nonlinear_solver="nlbgs")
    d = replace(d, solver=replace(d.solver, maxiter=1, atol=1e-14, rtol=1e-15))
    prob = build_problem(d, [CASE3], geometry_partials=False)
    with pytest.raises(Exception, match="failed to converge"):
        prob.run_model()


@pytest.mark.parametrize("coupling", ["linear", "nonlinear"])
def test_trim_hits_the_target_lift(coupling):
    target = 150e3   # N on the half wing
    prob = build_problem(small_definition(cant=30.0, coupling=coupling),
                         [FlightPoint("p", 3.0, 0.4, q=11348.4, lift_target=target)], geometry_partials=False)
    prob.run_model()
    # the balance residual is the relative lift error and TrimNewton stops below atol = 1e-9
    assert_near_equal(prob.get_val("p.lift"), target, 1e-9)
    # the trimmed alpha reproduces the target in a plain (untrimmed) run
    alpha = prob.get_val("p.alpha", units="deg")[0]
    check = _run(small_definition(cant=30.0, coupling=coupling), FlightPoint("p", alpha, 0.4, q=11348.4))
    # the plain run's Newton stops at a relative load imbalance atol = 1e-7: lift error <= 1e-7
    # (q S / L) / (1 - q / q_div) with q S / L = 11348 * 29.4 / 150e3 = 2.2 and an amplification
    # ~2 (8e-9 measured: Newton overshoots), + the trim's 1e-9
    assert_near_equal(check.get_val("p.lift"), target, 5e-7)


def test_multipoint_equals_single_points():
    # the seed's four cases in one problem (shared geometry and structure) = four separate runs
    from aeroelastic_components.app.paper_cases import seed_cases
    points = [replace_name(pt, f"case{cid}") for cid, _, pt in seed_cases()]
    d = small_definition(cant=45.0)
    multi = build_problem(d, points, geometry_partials=False)
    multi.run_model()
    for pt in points:
        single = build_problem(d, [replace_name(pt, "p")], geometry_partials=False)
        single.run_model()
        for key in OUTPUTS:
            # exact by construction: each point's group runs the same kernels and Newton iterates on
            # the same inputs (bit-identical today); 1e-12 only allows a reordered sum on the way
            assert_near_equal(multi.get_val(f"{pt.name}.{key}"), single.get_val(f"p.{key}"), 1e-12)


def replace_name(point, name):
    from dataclasses import replace
    return replace(point, name=name)


def test_nonlinear_hinge_moment_is_about_the_deformed_fold_line():
    # about the deformed fold line the aero hinge moment meets the beam's (linear statics) as q -> 0
    # at second order in the deflection (halving q quarters the relative gap); about the jig line it
    # would carry the winglet's resultant times the wing-tip deflection, a first-order error
    gaps = []
    for q in (2000.0, 1000.0, 500.0):
        prob = _run(small_definition(cant=30.0, coupling="nonlinear"), FlightPoint("p", 8.0, 0.4, q=q))
        aero, beam = prob.get_val("p.hinge_moment")[0], prob.get_val("p.hinge_moment_structural")[0]
        gaps.append(abs(aero - beam) / abs(beam))
    print("relative hinge-moment gap aero (deformed line) vs beam:", gaps)
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 5e-3
    assert 3.5 < gaps[0] / gaps[1] < 4.5 and 3.5 < gaps[1] / gaps[2] < 4.5


@pytest.mark.parametrize("cant", [0.0, 30.0])
def test_nonlinear_block_gauss_seidel_on_the_deformed_fold(cant):
    # wing and winglet are splined to their own beam segments, so on the deformed shape their fold
    # edges part by round-off; the deformed lattice must not be rejected as crossing surfaces
    # (the jig mesh is still checked)
    from dataclasses import replace
    from aeroelastic_components.app.model_file import load_model
    from aeroelastic_components.app.paper_cases import MODELS_DIR, model_definition
    from aeroelastic_components.coupling.static_model import ModelDefinition
    base = ModelDefinition.from_model(load_model(MODELS_DIR / "atr72_wingbox.toml"))
    d = model_definition(base, 0.025, "coarse").with_cant(cant)
    d = replace(d, solver=replace(d.solver, coupling="nonlinear", nonlinear_solver="nlbgs"))
    prob = _run(d, FlightPoint("p", 3.0, 0.4, q=11348.4))
    assert prob.get_val("p.max_translation")[0] > 0.1


@pytest.mark.parametrize("coupling", ["linear", "nonlinear"])
def test_analysis_only_problem_gives_the_same_outputs(coupling):
    # analysis_only changes what is set up (fwd mode, no partials outside the coupled loop), not the
    # arithmetic of a run: the same operations on the same numbers, so the outputs are bit-identical
    d = small_definition(cant=45.0, coupling=coupling)
    ref = _run(d)
    prob = build_problem(d, [CASE3], geometry_partials=False, analysis_only=True)
    prob.run_model()
    for key in OUTPUTS:
        assert np.array_equal(prob.get_val(f"p.{key}"), ref.get_val(f"p.{key}")), key
    assert _newton_iterations(prob) == _newton_iterations(ref)
    # the stresses lie outside the coupled loop: no partials; totals across them would be zero, so refused
    with pytest.raises(RuntimeError, match="analysis_only"):
        prob.compute_totals(["p.failure"], ["t_skin"])
    with pytest.raises(RuntimeError, match="analysis_only"):
        prob.check_partials(includes=["*stress*"], out_stream=None)
    with pytest.raises(ValueError, match="driver"):
        build_problem(d, [CASE3], analysis_only=True, driver=om.ScipyOptimizeDriver())
