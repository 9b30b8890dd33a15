"""DeformedHinge: fold line carried by the beam; used for the hinge moment of the nonlinear formulation."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from aeroelastic_components.common.layout import BeamLayout, BeamSegment
from aeroelastic_components.structures.deformed_hinge_comp import DeformedHinge
from tests.tolerances import gamma


def _problem():
    lay = BeamLayout(5, [BeamSegment("wing", 0, 2), BeamSegment("winglet", 3, 4)], hinge=(2, 3))
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("h", DeformedHinge(layout=lay), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    rng = np.random.default_rng(3)
    prob.set_val("hinge_point", [0.9, 13.5, 0.0])
    prob.set_val("hinge_axis", [1.0, 0.1, -0.05])
    prob.set_val("u_struct", 0.1 * rng.standard_normal(30))
    prob.run_model()
    return prob


def test_small_rotation_kinematics():
    prob = _problem()
    u = prob.get_val("u_struct").reshape(-1, 6)[2]
    # one rounded addition a component on each side (bit-identical today): 2 u relative at most
    assert_near_equal(prob.get_val("hinge_point_deformed"), [0.9, 13.5, 0.0] + u[:3], gamma(2))
    a = np.array([1.0, 0.1, -0.05])
    # a + w x a: two products, a difference and a sum a component, terms <= |a|(1 + |w|) ~ |result|:
    # gamma_4 a side
    assert_near_equal(prob.get_val("hinge_axis_deformed"), a + np.cross(u[3:], a), 2 * gamma(4))


def test_partials():
    # the partials are constants and cross-product entries of O(0.1-1) terms (<= 3 flops); the
    # complex step has no cancellation: both exact to ~gamma_3; 1e-12 (~5000 u) is far below any
    # wrong entry (O(0.01) or more) and far above round-off, kept
    assert_check_partials(_problem().check_partials(method="cs", out_stream=None), atol=1e-12, rtol=1e-12)


def test_needs_a_hinge():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("h", DeformedHinge(layout=BeamLayout(3, [BeamSegment("wing", 0, 2)])))
    with pytest.raises(ValueError, match="no hinge"):
        prob.setup()
