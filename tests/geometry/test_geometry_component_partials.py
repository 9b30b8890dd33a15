"""WingGeometry component: check_partials (complex step) at cant 0/45/90/120 for both winglet
twist modes, plain wing, the cant derivative against the rigid-rotation formula dp/dphi = a x
(p - p_h), and the twisting winglet's fold line along the twisted wing tip chord."""
from dataclasses import replace

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

# Tolerances tighter than 1e-8 here are the round-off of closed-form geometry: at most ~40 roundings
# (sin, cos, hypot within 1 ulp; Rodrigues rotations; planform interpolation) of terms no larger than
# the coordinates (|x| <= 16 m) or than the areas summed, i.e. <= gamma_40 ~ 4.4e-15 relative; the
# values used (1e-12 to 1e-14) sit between that and any geometric defect (>= 1e-6 m). Where the two
# sides are copies of one computed value or rotations of a point on the rotation axis (exact: a zero
# arm), the comparison is exact by construction and 1e-15 is used.

from aeroelastic_components.geometry import BeamMesh, WingletPlanform, WingPlanform
from aeroelastic_components.geometry.wing_geometry import WingGeometry

WING = WingPlanform(semi_span=13.5, root_chord=2.57, tip_chord=1.53, le_sweep_deg=3.0, dihedral_deg=4.0,
                    twist_deg=(2.0, 1.0, -1.0, -3.0), chordwise_boxes=3, spanwise_boxes=7)
WINGLET = WingletPlanform(span=1.5, root_chord=1.53, tip_chord=0.72, le_sweep_deg=26.25, twist_deg=2.0,
                          toe_deg=1.0, chordwise_boxes=3, spanwise_boxes=4)
MESH = BeamMesh(wing_elements=6, winglet_elements=3)


def make(wing=WING, winglet=WINGLET, mesh=MESH):
    p = om.Problem()
    p.model.add_subsystem("geo", WingGeometry(wing=wing, winglet=winglet, beam_mesh=mesh), promotes=["*"])
    p.setup(force_alloc_complex=True)
    return p


@pytest.mark.parametrize("mode", ["incidence", "twisting"])
@pytest.mark.parametrize("cant", [0.0, 45.0, 90.0, 120.0])
def test_check_partials_complex_step(cant, mode):
    # 'twisting': the winglet and the hinge axis also depend on the tip twist control point
    p = make(winglet=replace(WINGLET, twist_mode=mode))
    p.set_val("cant", cant)
    p.set_val("twist_cp", [3.0, -2.0, 1.0, -4.0])
    p.set_val("winglet_twist", -2.5)
    p.set_val("winglet_toe", 1.5)
    p.run_model()
    data = p.check_partials(method="cs", out_stream=None, compact_print=True)
    assert_check_partials(data, atol=1e-12, rtol=1e-12)


@pytest.mark.parametrize("twist", [(1.5,), (0.0, 2.0, -1.0)])
def test_check_partials_plain_wing(twist):
    w = WingPlanform(semi_span=10.0, root_chord=2.0, tip_chord=1.0, le_sweep_deg=10.0, twist_deg=twist,
                     chordwise_boxes=4, spanwise_boxes=5)
    p = make(w, None, BeamMesh(element_size=1.0))
    p.run_model()
    assert p.get_val("x_struct0").shape == (11, 3)
    data = p.check_partials(method="cs", out_stream=None, compact_print=True)
    assert_check_partials(data, atol=1e-12, rtol=1e-12)


@pytest.mark.parametrize("mode", ["incidence", "twisting"])
def test_cant_derivative_is_rigid_rotation_about_hinge_axis(mode):
    p = make(winglet=replace(WINGLET, twist_mode=mode))
    p.set_val("cant", 33.0)
    p.run_model()
    J = p.compute_totals(of=["x_aero0", "x_struct0"], wrt=["cant"])
    ph, a = p.get_val("hinge_point"), p.get_val("hinge_axis")
    deg = np.pi / 180
    for name, seg in (("x_aero0", "winglet"), ("x_struct0", "winglet")):
        x = p.get_val(name)
        geo = p.model.geo.folding_wing
        rows = (np.arange(geo.aero_layout.n_points)[geo.aero_layout.point_slice(seg)] if name == "x_aero0"
                else geo.beam_layout.segment(seg).nodes)
        expected = np.zeros_like(x)
        expected[rows] = np.cross(a, x[rows] - ph) * deg  # d p / d phi for a rotation about a through p_h
        assert_near_equal(J[name, "cant"].reshape(-1, 3), expected, 1e-12)


def test_outputs_and_defaults_from_the_planforms():
    p = make()
    p.run_model()
    geo = p.model.geo.folding_wing
    assert_near_equal(p.get_val("twist_cp"), np.array(WING.twist_deg), 0.0)
    # the component calls the same kernel on the same inputs: exact by construction
    assert_near_equal(p.get_val("x_aero0"), geo.x_aero0(), 1e-15)
    assert_near_equal(p.get_val("x_struct0"), geo.x_struct0(), 1e-15)
    assert_near_equal(p.get_val("beam_chord"), geo.beam_chord(), 1e-15)
    assert_near_equal(p.get_val("beam_thickness"), geo.beam_thickness(), 1e-15)
    assert_near_equal(p.get_val("hinge_axis"), [1.0, 0.0, 0.0], 0.0)
    # cant in radians at the interface converts (units='deg' declared)
    p.set_val("cant", np.pi / 2, units="rad")
    p.run_model()
    tip = p.get_val("x_struct0")[-1]
    ph = p.get_val("hinge_point")
    g = np.radians(WING.dihedral_deg)
    # at cant 90 deg on a wing with dihedral Gamma the winglet span points along (0, -sin G, cos G)
    assert_near_equal((tip - ph)[1:] / np.linalg.norm((tip - ph)[1:]), [-np.sin(g), np.cos(g)], 1e-12)


def test_out_of_range_design_input_raises():
    p = make()
    p.set_val("cant", 170.0)
    with pytest.raises(ValueError, match="cant_deg must be in"):
        p.run_model()


def test_twisting_winglet_hinge_axis_is_the_twisted_tip_chord():
    # the fold line runs along the wing tip chord (leading to trailing edge), twisted by -3 deg here
    p = make(winglet=replace(WINGLET, twist_mode="twisting"))
    p.run_model()
    geo = p.model.geo.folding_wing
    tip_chord = geo.aero_layout.grid(p.get_val("x_aero0"), "wing")[[0, -1], -1]
    chord_dir = (tip_chord[1] - tip_chord[0]) / np.linalg.norm(tip_chord[1] - tip_chord[0])
    assert_near_equal(p.get_val("hinge_axis"), chord_dir, 1e-14)
    assert WING.twist_deg[-1] == -3.0 and abs(chord_dir[2]) > 0.05     # a twisted tip: not +x
