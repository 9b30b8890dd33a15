"""A branched restrained aircraft through the coupled groups (StaticAeroelasticPoint, linear coupling)
against the restrained StaticTrimModel kernel (an independent assembly: FrameModel's u = T q with
shared grids instead of locked joints, box-corner splines, the box-space aeroelastic solve), its
partials and totals.

The model (branched_models.py): a fuselage stick clamped at the wing-root grid with SPC 246 on its other
grids, a kinked wing (two lattice sections splined to one chain) with a flat tip on a fold spring (the
``hinge_axis`` input), a horizontal tail on a stub and a pitch spring (a fixed-axis BeamJoint) or on a
rigid link from the fuselage (a BeamLink).

Why the kernel at (ANGLEA = sin a, q cos a): the coupled normalwash is -V(a) . (n + dn u) with V(a) =
(cos a, 0, sin a); on flat surfaces (n = e_z, so e_z . dn = 0 exactly) it is -sin a - cos a e_x . dn u,
the kernel's (Nastran's alpha = 0 linearisation) -ANGLEA - e_x . dn u. Dividing by cos a: the coupled
point at (a, q) is the kernel at (ANGLEA = tan a, q cos a) scaled by cos a in Gamma, i.e. (linear in
ANGLEA) the kernel at (sin a, q cos a) with u and the forces divided by cos a (the kernel's forces
carry q cos a); the coefficients about the same reference (q S) are the kernel's as they are.
"""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_check_totals

from aeroelastic_components.coupling.coupled import StaticAeroelasticPoint
from aeroelastic_components.structures.beam_element import PROP_ORDER
from aeroelastic_components.structures.beam_stress_comp import REC_KEYS
from aeroelastic_components.structures.stress import pbeam_recovery
from tests.coupling.branched_models import REFERENCE, aircraft, coupling_options, kernel

MACH, Q, ALPHA = 0.3, 1.2e4, 2.0


def point_problem(fl, cpl, x_aero0, stress=False, complex_step=False):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("pt", StaticAeroelasticPoint(coupling=cpl, flight_input="q", stress=stress),
                             promotes=["*"])
    prob.model.set_input_defaults("x_struct0", fl.x_struct0, units="m")
    prob.model.set_input_defaults("x_aero0", x_aero0, units="m")
    prob.setup(force_alloc_complex=complex_step)
    for k in PROP_ORDER:
        prob.set_val(k, fl.section[k])
    prob.set_val("hinge_axis", fl.hinge_axis)
    prob.set_val("alpha", ALPHA, units="deg")
    prob.set_val("mach", MACH)
    prob.set_val("q", Q, units="Pa")
    prob.set_val("moment_ref", REFERENCE.point, units="m")
    if stress:
        # recovery at +-0.1 m (element y) and +-0.05 m (element z): a box of the beam's size
        rec = pbeam_recovery(np.array([-0.1, -0.1, 0.1, 0.1]), np.array([0.05, -0.05, 0.05, -0.05]),
                             fl.section["J"], fl.layout.n_elements)
        for k in REC_KEYS:
            prob.set_val(k, rec[k])
    return prob


@pytest.fixture(scope="module", params=["spring", "link"])
def model(request):
    """The tail on a pitch spring atop a stub chain, or on a rigid link (RBE2, 0.8 m arm) from the fuselage."""
    return aircraft(tail_mount=request.param)


def test_branched_point_equals_restrained_kernel(model):
    graph, al, x_aero0 = model
    km = kernel(graph, al, x_aero0, MACH)
    a = np.radians(ALPHA)
    res = km.solve(Q * np.cos(a), {v: 0.0 for v in km.variables} | {"ANGLEA": np.sin(a)})
    fl, cpl = coupling_options(graph, al, x_aero0, linear_solver="direct")
    prob = point_problem(fl, cpl, x_aero0)
    prob.run_model()
    lift_k = res.resultants["aero"][:3] @ np.array([-np.sin(a), 0.0, np.cos(a)]) / np.cos(a)
    u = prob.get_val("u_struct").reshape(-1, 6)
    u_c = np.array([u[fl.node_of[g]] for g in graph.node_ids])
    u_k = res.u.reshape(-1, 6) / np.cos(a)
    tip = graph.index(graph.chain("tip").nodes[-1])
    # Both are direct solves of the same linear equations (structure, splines, lattice) assembled and
    # ordered differently, so they differ by round-off only. The issue asks 1e-10; the first-order
    # worst case of the frame solve (frame_solve_bound, |K^-1| |dK| |u|, every rounding aligned) is
    # ~5e-10 of |u| here, the measured difference <= 1e-12 (lift, CM: ~4e-13; both mounts): 1e-10 is 100 x the
    # measured round-off and would catch any modelling difference (a wrong SPC row, spline or joint
    # gives >= 1e-6; the alpha linearisation left out above gives 6e-5).
    assert prob.get_val("lift")[0] == pytest.approx(lift_k, rel=1e-10)
    assert prob.get_val("CM")[0] == pytest.approx(res.coefficients["CMY"], rel=1e-10)
    assert u_c[tip, 2] == pytest.approx(u_k[tip, 2], rel=1e-10)
    assert np.max(np.abs(u_c - u_k)) <= 1e-10 * np.max(np.abs(u_k))
    # the fold and the tail pitch spring both deflect (the test sees the joints), the clamp holds
    assert abs(u_c[tip, 2]) > 0.05 and abs(u_k[graph.index(graph.chain("tail").nodes[-1]), 2]) > 1e-4
    assert np.all(u_c[graph.index(graph.chain("fuselage").nodes[4])] == 0.0)


def test_branched_point_totals(model):
    """Complex-step totals of the coupled branched point (Newton to the round-off floor in both passes)
    against its analytic adjoint/forward totals: CL, tip_displacement (the layout's last node: the tail tip)
    and the KS failure index w.r.t.
    alpha, the fold axis and two section properties (every element)."""
    graph, al, x_aero0 = model
    fl, cpl = coupling_options(graph, al, x_aero0, load_ref=Q * REFERENCE.area, linear_solver="direct", atol=1e-10,
                               rtol=1e-12)
    prob = point_problem(fl, cpl, x_aero0, stress=True, complex_step=True)
    prob.run_model()
    of = ["CL", "tip_displacement", "failure"]
    wrt = ["alpha", "I2", "J", "hinge_axis"]
    data = prob.check_totals(of=of, wrt=wrt, method="cs", out_stream=None)
    # the complex step is exact to round-off; the analytic totals carry the direct solves' round-off
    # (~1e-12 of the largest entry): 1e-5 is the bound, far above both
    assert_check_totals(data, atol=1e-5, rtol=1e-5)
