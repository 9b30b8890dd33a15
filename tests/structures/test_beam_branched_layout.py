"""The beam components on a branched BeamLayout (several segments, locked branch joints, a fold hinge,
a fixed-axis spring joint, SPCs per component): a T frame through BeamSolver against the closed-form
tree solution, check_partials of every beam component and of the transfers on the branched aircraft
layout, and bad layouts named before any solve."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from aeroelastic_components.common.layout import BeamJoint, BeamLayout, BeamSegment, NodeConstraint
from aeroelastic_components.structures import AL2024, BeamInternalLoads, BeamSolver
from aeroelastic_components.structures.beam_element import PROP_ORDER
from aeroelastic_components.structures.beam_model import BeamModel
from aeroelastic_components.structures.deformation_comp import BeamDeformation
from aeroelastic_components.structures.frame_graph import (BeamChain, Constraint, FrameGraph, FrameModelError,
                                                           JointSpring, RigidLink)
from aeroelastic_components.structures.frame_layout import frame_layout
from aeroelastic_components.transfer import DisplacementTransfer, LoadTransfer
from tests.coupling.branched_models import SPLINES, aircraft
from tests.structures.frame_testlib import (T_LOADS, T_POINTS, T_WING, chains_from_segments, gamma, t_segments,
                                            tree_closed_form)
from tests.tolerances import beam_solve_bound, equilibrium_bound, rel_tol

WING, POINTS, LOADS = T_WING, T_POINTS, T_LOADS
# the T frame in one material (a BeamLayout has one), the fin on a spring at the boom end
SEGMENTS = t_segments(AL2024, AL2024)
FIN_AXIS, FIN_K = np.array([0.6, 0.0, 0.8]), 2.0e4


def t_frame(n_el, hinge):
    ids, x, chains, pid, outboard = chains_from_segments(POINTS, SEGMENTS, n_el, joints=("boom",))
    graph = FrameGraph(ids, x, chains, springs=[JointSpring(pid["boom"], outboard["boom"], tuple(FIN_AXIS), FIN_K,
                                                            "fin hinge")],
                       spcs=[Constraint(pid["root"], "123456")])
    return graph, pid, frame_layout(graph, hinge=hinge)


@pytest.mark.parametrize("hinge", [None, "fin hinge"])
@pytest.mark.parametrize("n_el", [1, 4])
def test_t_frame_through_beam_solver_against_closed_form(n_el, hinge):
    """The T (J shared by three chains: two locked branch joints) with the fin spring as a fixed-axis
    BeamJoint (hinge None) or as the fold hinge with its axis an input: nodal displacements exact."""
    graph, pid, fl = t_frame(n_el, hinge)
    lay = fl.layout
    assert len(lay.joints) == (2 if hinge else 3) and (lay.hinge is not None) == bool(hinge)
    p = om.Problem(reports=False)
    p.model.add_subsystem("beam", BeamSolver(layout=lay, material=AL2024, hinge_stiffness=fl.hinge_stiffness,
                                             orientation=fl.orientation), promotes=["*"])
    p.setup()
    p["x_struct0"] = fl.x_struct0
    for k in PROP_ORDER:
        p[k] = fl.section[k]
    if hinge:
        p["hinge_axis"] = fl.hinge_axis
    f = np.zeros(lay.n_dof)
    for name, (F, M) in LOADS.items():
        n = fl.node_of[pid[name]]
        f[6 * n:6 * n + 6] = np.concatenate([F, M])
    p["f_struct"] = f
    p.run_model()
    u = p["u_struct"]
    exact = tree_closed_form(POINTS, SEGMENTS, LOADS, "root", joints=[("boom", FIN_AXIS / np.linalg.norm(FIN_AXIS),
                                                                       FIN_K)])
    # the elements are nodally exact for end loads: only round-off, the solve's componentwise bound
    # (tests/tolerances.beam_solve_bound) plus the closed form's few dozen flops (gamma_50)
    model = BeamModel(lay, AL2024, fl.hinge_stiffness, fl.orientation)
    du = beam_solve_bound(model, fl.x_struct0, fl.section, u, fl.hinge_axis)
    for name in ("J", "tip", "boom", "fin"):
        ut, tt = exact[name]
        n = fl.node_of[pid[name]]
        assert_near_equal(u[6 * n:6 * n + 3], ut, rel_tol(du[6 * n:6 * n + 3], ut) + gamma(50))
        assert_near_equal(u[6 * n + 3:6 * n + 6], tt, rel_tol(du[6 * n + 3:6 * n + 6], tt) + gamma(50))
    # the copies of J follow it in all six dofs (locked joints: rows s (u_b - u_a) = 0, held to the
    # solve's round-off of both nodes)
    for j in lay.joints[:2]:
        a, b = slice(6 * j.node_a, 6 * j.node_a + 6), slice(6 * j.node_b, 6 * j.node_b + 6)
        assert np.all(np.abs(u[b] - u[a]) <= du[a] + du[b])


# ---- partials on the branched aircraft layout (fold hinge input, fixed spring, locked branches, SPC 246)
@pytest.fixture(scope="module", params=["spring", "link"])
def branched(request):
    """The branched aircraft's layout, its tail on a pitch spring or on a rigid link (a BeamLink: the
    arm's terms in the x_struct0 partials)."""
    graph, al, x_aero0 = aircraft(tail_mount=request.param)
    fl = frame_layout(graph, SPLINES, hinge="fold")
    x = fl.x_struct0.copy()
    return fl, al, x_aero0, x


def _set_structure(p, fl, rng):
    p["x_struct0"] = fl.x_struct0
    for k in PROP_ORDER:
        p[k] = fl.section[k] * (1 + 0.2 * rng.random(fl.layout.n_elements)) + (1e-6 if k == "I12" else 0.0)
    p["hinge_axis"] = fl.hinge_axis + np.array([0.0, 0.05, 0.1])
    p["f_struct"] = rng.standard_normal(fl.layout.n_dof) * 100


@pytest.mark.parametrize("comp", ["solver", "loads"])
def test_beam_components_partials_on_branched_layout(branched, comp):
    fl, *_ = branched
    lay = fl.layout
    rng = np.random.default_rng(3)
    p = om.Problem(reports=False)
    cls = BeamSolver if comp == "solver" else BeamInternalLoads
    kw = dict(hinge_stiffness=fl.hinge_stiffness) if comp == "solver" else {}
    p.model.add_subsystem("c", cls(layout=lay, material=fl.material, orientation=fl.orientation, **kw),
                          promotes=["*"])
    if comp == "loads":                     # (u_struct an input, non-zero at every node: |u| differentiable)
        p.model.add_subsystem("d", BeamDeformation(layout=lay), promotes=["*"])
    p.setup(force_alloc_complex=True)
    _set_structure(p, fl, rng)
    if comp == "loads":
        p["u_struct"] = rng.standard_normal(lay.n_dof) * 1e-3
    p.run_model()
    if comp == "solver":                    # the residual's partials away from the solution too
        p["u_struct"] = rng.standard_normal(lay.n_dof) * 1e-3
    data = p.check_partials(method="cs", compact_print=True, out_stream=None)
    # complex step (exact) against the analytic partials: round-off of O(|J|) sums (the project's
    # structures tolerance, tests/structures/test_structures_partials.py)
    assert_check_partials(data, atol=1e-8, rtol=1e-8)


def test_transfer_partials_with_two_sections_on_one_chain(branched):
    fl, al, x_aero0, _ = branched
    lay = fl.layout
    assert lay.spline_segment("wing_inner") is lay.spline_segment("wing_outer")
    rng = np.random.default_rng(4)
    kw = dict(aero_layout=al, beam_layout=lay, method="beam_spline", x_aero0_ref=x_aero0, x_struct0_ref=fl.x_struct0)
    p = om.Problem(reports=False)
    p.model.add_subsystem("disp", DisplacementTransfer(**kw), promotes=["*"])
    p.model.add_subsystem("load", LoadTransfer(**kw), promotes=["*"])
    p.setup(force_alloc_complex=True)
    p["x_aero0"] = x_aero0
    p["x_struct0"] = fl.x_struct0
    p["u_struct"] = 1e-2 * rng.standard_normal(lay.n_dof)
    p["f_aero"] = 1e3 * rng.standard_normal(x_aero0.shape)
    p.run_model()
    data = p.check_partials(method="cs", out_stream=None)
    # as tests/transfer/test_transfer_partials.py: both exact to ~u cond(spline) |J|
    assert_check_partials(data, atol=1e-10, rtol=1e-10)


# ---- bad input, named before any solve ---------------------------------------------------------
def test_bad_layouts_are_named():
    seg = [BeamSegment("a", 0, 2), BeamSegment("b", 3, 5)]
    with pytest.raises(ValueError, match="joint 'j' node_b 9 is not a node"):
        BeamLayout(6, seg, joints=[BeamJoint(2, 9, name="j")])
    with pytest.raises(ValueError, match="NodeConstraint node 7 is not a node"):
        BeamLayout(6, seg, spcs=[NodeConstraint(7, "123")])
    with pytest.raises(ValueError, match="components must be distinct digits"):
        NodeConstraint(0, "127")
    with pytest.raises(ValueError, match="spring joint needs a finite non-zero axis"):
        BeamJoint(2, 3, axis=None, stiffness=1e4)
    with pytest.raises(ValueError, match="node 3 has an SPC but follows joint 'j'"):
        BeamLayout(6, seg, joints=[BeamJoint(2, 3, name="j")], spcs=[NodeConstraint(0), NodeConstraint(3, "3")])
    with pytest.raises(ValueError, match="joints in series"):
        BeamLayout(8, seg + [BeamSegment("c", 6, 7)], joints=[BeamJoint(2, 3, name="j"), BeamJoint(3, 6, name="k")])
    with pytest.raises(ValueError, match="surface 'wing' is mapped to segment 'fuselage', which is not a segment"):
        BeamLayout(6, seg, splines=[("wing", "fuselage")])


def test_a_mechanism_is_named_before_any_solve():
    """Two segments on a locked joint held only in z at one node: five rigid-body modes free. The
    layout check names it when the structure is built (BeamModel.system_matrix: no factorisation)."""
    lay = BeamLayout(6, [BeamSegment("a", 0, 2), BeamSegment("b", 3, 5)], joints=[BeamJoint(2, 3)],
                     spcs=[NodeConstraint(0, "3")])
    x = np.column_stack([np.zeros(6), [0.0, 1.0, 2.0, 2.0, 3.0, 4.0], np.zeros(6)])
    model = BeamModel(lay, AL2024)
    with pytest.raises(ValueError, match="leave 5 rigid-body mode"):
        model.system_matrix(x, WING)
    loose = BeamLayout(6, [BeamSegment("a", 0, 2), BeamSegment("b", 3, 5)])
    with pytest.raises(ValueError, match=r"node\(s\) \[3, 4, 5\] are not connected"):
        BeamModel(loose, AL2024)


def test_frame_layout_refuses_what_the_coupled_groups_do_not_model():
    graph, pid, _ = t_frame(1, None)
    ids, x = graph.node_ids, graph.x
    with pytest.raises(FrameModelError, match="only all six components"):
        frame_layout(FrameGraph(ids, x, graph.chains, rigid_links=[RigidLink(ids[-1], (ids[1],), "123")],
                                springs=graph.springs, spcs=graph.spcs))
    with pytest.raises(FrameModelError, match="SUPORT"):
        frame_layout(FrameGraph(ids, x, graph.chains, springs=graph.springs, suport=[Constraint(pid["root"], "3")]))
    with pytest.raises(FrameModelError, match="hinge: 'fold' is not a joint spring"):
        frame_layout(graph, hinge="fold")
    steel = graph.chains[0].material.__class__(E=2.1e11, G=8.1e10, nu=0.3, rho=7850.0, yield_stress=2.5e8)
    chains = (BeamChain(graph.chains[0].name, graph.chains[0].nodes, WING, steel),) + graph.chains[1:]
    with pytest.raises(FrameModelError, match="material differs"):
        frame_layout(FrameGraph(ids, x, chains, springs=graph.springs, spcs=graph.spcs))


@pytest.mark.parametrize("cant, k_h", [(0.0, np.inf), (60.0, 2.0e5)])
def test_the_atr72_wing_winglet_is_an_instance_of_the_general_description(cant, k_h):
    """The preset's FrameGraph (graph_from_beam_layout) turned back by frame_layout, its fold spring as the
    hinge, is the preset's own BeamLayout, nodes and sections: one description, one code path (the paper
    cases' outputs are bit-identical before and after the generalisation, measured in the report)."""
    from aeroelastic_components.stability.static_aeroelastic import beam_sections
    from aeroelastic_components.structures.frame_graph import graph_from_beam_layout
    from tests.stability.static_aeroelastic_models import small_atr
    d = small_atr(cant=cant, hinge_stiffness=k_h)
    geo = d.folding_wing()
    lay, x = geo.beam_layout, geo.x_struct0()
    sec = beam_sections(d, geo)
    fl = frame_layout(graph_from_beam_layout(lay, x, sec, d.material, k_h, geo.hinge_axis), hinge="fold")
    assert fl.layout == lay and lay.is_line
    assert np.array_equal(fl.x_struct0, x) and fl.hinge_stiffness == k_h
    for k in PROP_ORDER:
        assert np.array_equal(fl.section[k], np.asarray(sec[k]))


def test_root_reaction_of_the_branched_layout_balances_the_loads(branched):
    """Statics through BeamSolver and BeamInternalLoads: the clamp (with the wing chain joined to it) reacts
    the loads' Fx, Fz and My about it alone: SPC 246 at the other fuselage grids (on the x axis through the
    clamp) react y forces and x, z moments only, which add nothing to those three components."""
    fl, *_ = branched
    lay = fl.layout
    rng = np.random.default_rng(5)
    f = (rng.standard_normal((lay.n_nodes, 6)) * 100).ravel()
    p = om.Problem(reports=False)
    p.model.add_subsystem("beam", BeamSolver(layout=lay, material=fl.material, hinge_stiffness=fl.hinge_stiffness,
                                             orientation=fl.orientation), promotes=["*"])
    p.model.add_subsystem("loads", BeamInternalLoads(layout=lay, material=fl.material, orientation=fl.orientation),
                          promotes=["*"])
    p.setup()
    p["x_struct0"] = fl.x_struct0
    for k in PROP_ORDER:
        p[k] = fl.section[k]
    p["hinge_axis"] = fl.hinge_axis
    p["f_struct"] = f
    p.run_model()
    x = fl.x_struct0
    c = x[lay.clamp]
    F = f.reshape(-1, 6)[:, :3].sum(axis=0)
    M = (f.reshape(-1, 6)[:, 3:] + np.cross(x - c, f.reshape(-1, 6)[:, :3])).sum(axis=0)
    R = p["root_reaction"]
    model = BeamModel(lay, fl.material, fl.hinge_stiffness, fl.orientation)
    # the solve's backward error carried to the clamp by statics (tests/tolerances.equilibrium_bound),
    # for the forces (origin far away: arm ~ 1e6 makes the bound's force part dominate) and the moments
    nodes = np.arange(lay.n_nodes)
    tol_m = equilibrium_bound(model, x, fl.section, p["u_struct"], nodes, c, fl.hinge_axis)
    tol_f = equilibrium_bound(model, x, fl.section, p["u_struct"], nodes, c + 1e6, fl.hinge_axis) / 1e6
    assert np.linalg.norm(R[[0, 2]] + F[[0, 2]]) <= tol_f + gamma(lay.n_nodes) * np.linalg.norm(F)
    assert abs(R[4] + M[1]) <= tol_m + gamma(lay.n_nodes) * np.linalg.norm(M)
    # and the wing's share matters: without the joined wing chain the clamp's My would miss its root moment
    wing_root = lay.segment("wing").first_node
    assert wing_root in BeamModel(lay, fl.material).root_nodes


def test_a_surface_without_a_spline_or_a_spline_without_boxes_is_named_at_setup():
    """The transfers check the aero surface -> segment map when the model is set up (before any run)."""
    graph, al, x_aero0 = aircraft()
    for splines, match in (({"wing_inner": "wing"}, "surface 'wing_outer' has no beam segment"),
                           ({**SPLINES, "canard": "tail"}, "surface 'canard' is not an aero surface.*no boxes")):
        fl = frame_layout(graph, splines)
        p = om.Problem(reports=False)
        p.model.add_subsystem("disp", DisplacementTransfer(aero_layout=al, beam_layout=fl.layout))
        with pytest.raises(ValueError, match=match):
            p.setup()
