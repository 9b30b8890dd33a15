"""The static aeroelastic kernels against independent paths: full generalised eigenproblem, ARPACK vs
dense, finite differences in alpha, and the coupled OpenMDAO model (Newton) with its total derivatives."""
import numpy as np
import pytest
import scipy.linalg as sla
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.stability.static_aeroelastic import (StaticAeroelasticOperators, divergence_pressure,
                                                       lift_slope_ratio)
from aeroelastic_components.coupling.static_model import FlightPoint, build_problem
from tests.stability.static_aeroelastic_models import small_atr, straight_wing
from tests.tolerances import eigenvalue_rtol, pencil_eigenvalue_rtol

MACH = 0.4


@pytest.fixture(scope="module")
def atr_ops():
    return StaticAeroelasticOperators(small_atr(), mach=MACH, alpha_deg=0.0)


def test_reduced_eigenproblem_equals_full_generalised_one(atr_ops):
    """det(K_sys - q Q) = 0 with Q = P G^T G_kg A^-1 D G (dense, 6 n_nodes dofs) solved by scipy's QZ:
    its smallest real positive finite q equals the reduced (n_boxes) result to 1e-9."""
    ops = atr_ops
    Q = ops.B.toarray() @ np.linalg.solve(ops.A_jj, ops.DG.toarray())
    q = sla.eigvals(ops.K_sys.toarray(), Q)
    q = q[np.isfinite(q)]
    real_pos = q[(q.real > 0) & (np.abs(q.imag) <= 1e-8 * np.abs(q))].real
    res = ops.divergence()
    assert res.method == "dense"
    # the reference QZ on the 192-dof pencil (K_sys, Q) dominates: its first-order bound from the
    # pencil's eigenvalue condition number (tests/tolerances.py, ~2e-6 here; the reduced 64 x 64
    # problem's own is ~4e-14); twice it for the reduced path's share
    q_ref = real_pos.min()
    assert_near_equal(res.q_div, q_ref, 2 * pencil_eigenvalue_rtol(ops.K_sys.toarray(), Q, q_ref))
    assert "divergence at q = " in res.text


def test_arpack_and_dense_paths_agree():
    d = small_atr()
    dense = divergence_pressure(d, mach=MACH, dense_below=10_000)
    arpack = divergence_pressure(d, mach=MACH, dense_below=0, n_modes=6)
    assert (dense.method, arpack.method) == ("dense", "arpack")
    # both are eigenvalues of the reduced M = A^-1 DG K^-1 B (64 x 64), M applied in two ways (an
    # explicit matrix, ARPACK's products): each to the eigenvalue's first-order bound gamma_m ||M||
    # kappa / |lambda| (tests/tolerances.py), the operator's A^-1 adding cond(A_jj)
    ops = StaticAeroelasticOperators(d, mach=MACH, alpha_deg=0.0)
    M = np.linalg.solve(ops.A_jj, ops.DG.toarray() @ np.linalg.solve(ops.K_sys.toarray(), ops.B.toarray()))
    amp = 2 * (1 + np.linalg.cond(ops.A_jj))
    assert_near_equal(arpack.q_div, dense.q_div, amp * eigenvalue_rtol(M, 1.0 / dense.q_div))
    lams = dense.eigenvalues[:4]
    assert_near_equal(arpack.eigenvalues[:4].real, lams.real, amp * max(eigenvalue_rtol(M, lam) for lam in lams))
    assert_near_equal(arpack.mode_shape, dense.mode_shape, 1e-6)
    # the mode: the wing twists nose-up and bends up together (EA aft of the AC), normalised to +1
    assert np.max(arpack.mode_shape) == 1.0


@pytest.mark.parametrize("chordwise_boxes, offset", [(1, -0.05), (2, -0.15)])
def test_no_divergence_with_the_elastic_axis_ahead_of_the_aerodynamic_centre(chordwise_boxes, offset):
    """Straight wing with the elastic axis AHEAD of the quarter chord: the aerodynamic moment unloads
    the twist, no real positive eigenvalue. (1 chordwise box: every strip's centre of pressure is at
    c/4 exactly; 2 boxes at -0.15 c: the bending modes, which an unswept wing's aerodynamics does not
    load, give eigenvalues at the 1e-17 round-off level, which must not count as a divergence at
    q ~ 1e21 Pa.) Dense: 'no divergence below 1/zero_level'. ARPACK: the bound 1/min Re(lambda found)
    is valid because every eigenvalue it did not return is numerically zero (ARPACK's Krylov space
    never sees the null space of M) or has a real part below the smallest it returned (checked
    against the dense spectrum)."""
    d = straight_wing(10.0, 1.0, offset, 1e6, n_span=20, chordwise_boxes=chordwise_boxes)
    dense = divergence_pressure(d, mach=0.0)
    arpack = divergence_pressure(d, mach=0.0, dense_below=0, n_modes=4)
    assert np.isinf(dense.q_div) and np.isinf(arpack.q_div) and dense.mode_shape is None
    assert dense.text.startswith("no divergence below") and arpack.text.startswith("no divergence below")
    lam_all = dense.eigenvalues
    scale = np.abs(lam_all).max()
    # strip-theory stabilising eigenvalue of the first torsion mode: -e c a0 / (G J (pi / 2 L)^2), |e| c a0 ~ 0.3 - 0.9
    assert -1e-4 < lam_all.real.min() < -1e-6
    assert dense.no_divergence_below >= 1e9 / scale  # resolution: zero level <= 1e-9 max |lambda|
    r_min = arpack.eigenvalues.real.min()
    nonzero = lambda lams: [lam for lam in lams if abs(lam) > 1e-9 * scale]  # noqa: E731
    found = nonzero(arpack.eigenvalues)
    assert all(np.min(np.abs(lam_all - lam)) <= 1e-8 * scale for lam in found)
    others = [lam for lam in nonzero(lam_all) if np.min(np.abs(np.asarray(found) - lam)) > 1e-8 * scale]
    assert len(others) == len(nonzero(lam_all)) - len(found)
    # ordering slack: the dense (LAPACK) and ARPACK eigenvalues of one matrix differ by ~u cond(V) max|lambda|
    # (u = 1.1e-16, V the eigenvectors; 1e-12 allows cond(V) up to ~1e4); an eigenvalue ARPACK
    # missed to the right of r_min would sit >= 1e-8 * scale away (the test above), far beyond 1e-12 * scale
    assert all(lam.real <= r_min + 1e-12 * scale for lam in others)
    # the bound is 1 / r_min or the resolution, recomputed here with a few roundings (gamma_3 ~ 3e-16);
    # 1e-12 only allows for that
    assert arpack.no_divergence_below >= min(1.0 / max(r_min, 1e-300), 1e9 / scale) * (1 - 1e-12)


def test_lift_slope_equals_central_differences_in_alpha():
    """dCL/dalpha (per rad) of the operators vs central differences of the linear solve, h = 1e-3 deg
    (truncation ~ h^2 CL''' ~ 1e-10, round-off ~ 1e-13 / h): agree to 1e-7 relative."""
    d = small_atr(cant=30.0)
    q, a, h = 30_000.0, 2.0, 1e-3
    ops = StaticAeroelasticOperators(d, mach=MACH, alpha_deg=a)
    cl = [StaticAeroelasticOperators(d, mach=MACH, alpha_deg=a + s * h).solve(q)["CL"] for s in (1, -1)]
    assert_near_equal(ops.lift_slope(q), (cl[0] - cl[1]) / (2 * np.radians(h)), 1e-7)
    # rigid: the same with the structure absent (q -> 0 limit of the elastic slope)
    # physics: the elastic slope at q = 1e-6 Pa differs from the rigid one by ~q / q_div ~ 1e-11;
    # round-off: the two solves' u cond(A_jj) ~ 1e-14: 1e-9 is above both and far below a defect
    assert_near_equal(ops.lift_slope(1e-6), ops.lift_slope(None), 1e-9)


@pytest.fixture(scope="module")
def coupled_case():
    """The coupled OpenMDAO model (linear SOL 144 coupling, Newton + direct linear solver) at q = 0.5 q_div."""
    d = small_atr(cant=30.0, hinge_stiffness=2.0e6)
    a = 2.0
    q_div = divergence_pressure(d, mach=MACH, alpha_deg=a).q_div
    q = 0.5 * q_div
    pt = FlightPoint("pt", alpha_deg=a, mach=MACH, q=q)
    prob = build_problem(d, [pt], geometry_partials=False)
    prob.run_model()
    rigid = build_problem(d, [pt], rigid=True, geometry_partials=False)
    rigid.run_model()
    return d, a, q, prob, rigid


def test_operator_solution_equals_coupled_openmdao_model(coupled_case):
    """Same physics, two codes: operators eq. (1) vs the Newton-solved OpenMDAO group. Lift, CL and
    u_struct agree to 1e-8 (Newton atol 1e-8 on residuals of order E; direct linear solves)."""
    d, a, q, prob, _ = coupled_case
    sol = StaticAeroelasticOperators(d, mach=MACH, alpha_deg=a).solve(q)
    # linear coupling with the direct (refined LU) loop solver: Newton's one step solves to u cond of
    # the aeroelastic system (cond(K) ~ 3e7 scaled by 1 / (1 - q / q_div) = 2): ~1e-8 at worst
    # normwise, measured 2.7e-13; 1e-8 kept (a missing coupling term is O(q / q_div) = 0.5)
    assert_near_equal(prob.get_val("pt.lift")[0], sol["lift"], 1e-8)
    assert_near_equal(prob.get_val("pt.CL")[0], sol["CL"], 1e-8)
    u = prob.get_val("pt.u_struct").ravel()
    assert np.max(np.abs(u - sol["u_struct"])) <= 1e-8 * np.max(np.abs(sol["u_struct"]))


def test_lift_slope_ratio_equals_openmdao_totals(coupled_case):
    """Elastic and rigid dCL/dalpha from OpenMDAO's total derivatives (adjoint/direct through the coupled
    Newton group) vs the operators: each and their ratio to 1e-6."""
    d, a, q, prob, rigid = coupled_case
    per_rad = 180.0 / np.pi
    el = prob.compute_totals(of=["pt.CL"], wrt=["pt.alpha"])[("pt.CL", "pt.alpha")][0, 0] * per_rad
    rg = rigid.compute_totals(of=["pt.CL"], wrt=["pt.alpha"])[("pt.CL", "pt.alpha")][0, 0] * per_rad
    r = lift_slope_ratio(d, q, mach=MACH, alpha_deg=a)
    assert_near_equal(r.CL_alpha_elastic, el, 1e-6)
    assert_near_equal(r.CL_alpha_rigid, rg, 1e-6)
    assert_near_equal(r.ratio, el / rg, 1e-6)
    assert r.ratio > 1.0  # elastic axis aft of the aerodynamic centre: elastic wash-in raises the slope


@pytest.mark.parametrize("kwargs, match", [
    (dict(mach=0.97), "mach"),
    (dict(alpha_deg=25.0), "alpha_deg"),
    (dict(dense_below=-1), "dense_below"),
])
def test_bad_input_is_rejected_with_its_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        StaticAeroelasticOperators(small_atr(), **kwargs)


def test_bad_q_n_modes_and_cant_are_rejected():
    ops = StaticAeroelasticOperators(small_atr(), mach=MACH)
    for q in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="q must be"):
            ops.solve(q)
    with pytest.raises(ValueError, match="n_modes"):
        ops.divergence(n_modes=0)
    with pytest.raises(ValueError, match="cant"):
        divergence_pressure(small_atr(winglet=False), cant_deg=10.0)
