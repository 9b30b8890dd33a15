"""problems/opt_structural_sizing.py on a reduced mesh: SLSQP success, stress constraint active and held,
mass reduced from the safe start by > 30 %, KKT conditions at the optimum, and the aeroelastic vs
rigid-loads sizing difference of the expected sign."""

import pytest

import problems.opt_structural_sizing as sizing

from tests.problems.kkt import kkt_check

REDUCED = dict(element_size=0.25, wing_boxes=(3, 8), winglet_boxes=(3, 3))


@pytest.fixture(scope="module")
def sized():
    d = sizing.definition(**REDUCED)
    return {rigid: sizing.size(d, rigid_loads=rigid) for rigid in (False, True)}


@pytest.mark.parametrize("rigid", [False, True])
def test_sizing_optimum_is_a_kkt_point(sized, rigid):
    prob, failure, m0, g0, result = sized[rigid]
    assert result.success
    m = prob.get_val("structural_mass")[0]
    g = prob.get_val(failure)[0]
    print(f"rigid={rigid}: mass {m0:.1f} -> {m:.1f} kg, failure {g0:+.3f} -> {g:+.2e}, {result.iter_count} its")
    assert g0 < 0.0                       # the start is safe ...
    assert g <= 1e-6                      # ... and so is the optimum
    assert g > -1e-3                      # the stress constraint is active (mass wants thinner walls)
    assert m < 0.7 * m0                   # stated margin: > 30 % lighter than the uniform safe start
    kkt = kkt_check(prob)
    print("KKT residual", kkt.residual, "multipliers", kkt.multipliers, "free DVs", kkt.n_free)
    assert kkt.n_active >= 1
    assert kkt.residual < 1e-3
    assert not kkt.sign_violations, kkt.sign_violations


def test_aeroelastic_sizing_is_heavier_than_rigid_at_fixed_alpha(sized):
    # Straight wing (zero quarter-chord sweep) with its elastic axis at 0.4 c, behind the
    # aerodynamic centres (1/4 c): the air load twists it nose-up (wash-in), so at the fixed
    # alpha of case 3 the flexible wing carries more lift than the rigid one and needs a heavier box.
    m_ae = sized[False][0].get_val("structural_mass")[0]
    m_r = sized[True][0].get_val("structural_mass")[0]
    print(f"aeroelastic {m_ae:.1f} kg, rigid loads {m_r:.1f} kg")
    assert m_ae > 1.01 * m_r
