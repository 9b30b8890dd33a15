"""problems/opt_induced_drag.py on a reduced mesh: SLSQP success, lift equalities / stress / mass limits
held at the optimum, induced drag reduced by > 2 %, KKT conditions from analytic totals, and the
expected physics: the winglet goes flat (cant 0 = the largest span for a given lift); the trimmed
formulation (--trim) reaches the same optimum."""

import pytest
from openmdao.utils.assert_utils import assert_near_equal

import problems.opt_induced_drag as p1

from tests.problems.kkt import kkt_check


@pytest.fixture(scope="module")
def optimum():
    return p1.main(wing_boxes=(4, 12), winglet_boxes=(4, 4), element_size=0.25)


def test_induced_drag_optimum(optimum):
    prob, cdi0, result = optimum
    assert result.success
    cdi = prob.get_val("cruise.CDi")[0]
    assert cdi < 0.98 * cdi0                                   # stated margin: > 2 % less induced drag
    cons = prob.model.get_constraints()
    for name in ("cruise.lift", "maneuver.lift"):
        assert_near_equal(prob.get_val(name)[0], cons[name]["equals"], 1e-6)
    assert prob.get_val("maneuver.failure")[0] <= 1e-6
    assert prob.get_val("structural_mass")[0] <= cons["structural_mass"]["upper"] * (1 + 1e-6)
    # for a given lift, the induced drag falls with the span (Prandtl: CDi = CL^2 / (pi e AR)):
    # the flat winglet (cant 0) is the largest span, so cant sits on its lower bound
    assert prob.get_val("cant")[0] < 1e-6
    kkt = kkt_check(prob)
    print("KKT residual", kkt.residual, "free DVs", kkt.n_free, "active rows", kkt.n_active, kkt.multipliers)
    assert kkt.n_active >= 2                                   # the two lift equalities at least
    assert kkt.residual < 1e-3
    assert not kkt.sign_violations, kkt.sign_violations


def test_trimmed_formulation_reaches_the_same_optimum(optimum):
    # an independent route to the same optimum: the lifts held by the model's trim (TrimBorderedSolver
    # totals) instead of alpha variables and lift equalities. Same induced drag (< 1e-4 relative),
    # wing and winglet twist (< 0.02 deg; measured 0.003 here and on the script's mesh), flat winglet, lifts on their targets; the
    # thicknesses may differ (the drag hardly depends on them and the mass limit is not active)
    prob, _, _ = optimum
    trimmed, _, result = p1.main(wing_boxes=(4, 12), winglet_boxes=(4, 4), element_size=0.25, trim=True)
    assert result.success
    assert_near_equal(trimmed.get_val("cruise.CDi"), prob.get_val("cruise.CDi"), 1e-4)
    for name in ("twist_cp", "winglet_twist"):
        assert abs(trimmed.get_val(name) - prob.get_val(name)).max() < 0.02, name
    assert trimmed.get_val("cant")[0] < 1e-6
    for pt in ("cruise", "maneuver"):
        assert_near_equal(trimmed.get_val(f"{pt}.lift"), prob.get_val(f"{pt}.lift"), 1e-6)
