"""Bad input raises ValueError naming the input, before any heavy work."""
import numpy as np
import openmdao.api as om
import pytest

from aeroelastic_components.common.layout import AeroLayout, AeroSurface
from aeroelastic_components.transfer import (BeamSplineOptions, DisplacementTransfer, LoadTransfer,
                                             displacement_transfer, load_transfer, transfer_matrix)
from tests.transfer.transfer_meshes import make_wing_winglet


@pytest.fixture
def mesh():
    return make_wing_winglet(60.0)


def test_mismatched_shapes(mesh):
    xa, xs, al, bl = mesh
    with pytest.raises(ValueError, match="x_aero0 must have shape"):
        transfer_matrix(xa[:-1], xs, al, bl)
    with pytest.raises(ValueError, match="x_struct0 must have shape"):
        transfer_matrix(xa, xs[:, :2], al, bl)
    g = transfer_matrix(xa, xs, al, bl)
    with pytest.raises(ValueError, match="u_struct must have shape"):
        displacement_transfer(g, np.zeros(6 * bl.n_nodes - 1), al.n_points)
    with pytest.raises(ValueError, match="f_aero must have shape"):
        load_transfer(g, np.zeros((al.n_points + 1, 3)))


def test_surface_without_segment(mesh):
    xa, xs, al, bl = mesh
    renamed = AeroLayout((AeroSurface("wing", 3, 6), AeroSurface("tip_fin", 3, 3)))
    with pytest.raises(ValueError, match="surface 'tip_fin' has no beam segment"):
        transfer_matrix(xa, xs, renamed, bl)
    prob = om.Problem()
    prob.model.add_subsystem("load", LoadTransfer(aero_layout=renamed, beam_layout=bl))
    with pytest.raises(ValueError, match="surface 'tip_fin' has no beam segment"):
        prob.setup()


def test_coincident_nodes_inside_a_segment(mesh):
    xa, xs, al, bl = mesh
    bad = xs.copy()
    bad[2] = bad[3]
    with pytest.raises(ValueError, match=r"x_struct0: nodes 2 and 3 of segment 'wing'.*coincide"):
        transfer_matrix(xa, bad, al, bl, "beam_spline")
    # the coincident hinge pair (wing's last node = winglet's first) is legal
    hinge_in, hinge_out = bl.hinge
    assert np.array_equal(xs[hinge_in], xs[hinge_out])
    transfer_matrix(xa, xs, al, bl, "rigid_link")


def test_nan_inputs(mesh):
    xa, xs, al, bl = mesh
    for name, arr in (("x_aero0", xa), ("x_struct0", xs)):
        bad = arr.copy()
        bad[1, 2] = np.nan
        args = (bad, xs) if name == "x_aero0" else (xa, bad)
        with pytest.raises(ValueError, match=f"{name} must be finite"):
            transfer_matrix(*args, al, bl)
    prob = om.Problem()
    kw = dict(aero_layout=al, beam_layout=bl)
    prob.model.add_subsystem("disp", DisplacementTransfer(**kw), promotes=["*"])
    prob.model.add_subsystem("load", LoadTransfer(**kw), promotes=["*"])
    prob.setup()
    prob.set_val("x_aero0", xa)
    prob.set_val("x_struct0", xs)
    u = np.zeros(6 * bl.n_nodes)
    u[4] = np.nan
    prob.set_val("u_struct", u)
    with pytest.raises(ValueError, match="u_struct must be finite"):
        prob.run_model()
    prob.set_val("u_struct", np.zeros(6 * bl.n_nodes))
    f = np.zeros(xa.shape)
    f[3, 1] = np.inf
    prob.set_val("f_aero", f)
    with pytest.raises(ValueError, match="f_aero must be finite"):
        prob.run_model()


def test_unconnected_default_coordinates_raise(mesh):
    xa, xs, al, bl = mesh
    prob = om.Problem()
    prob.model.add_subsystem("disp", DisplacementTransfer(aero_layout=al, beam_layout=bl))
    prob.setup()
    with pytest.raises(ValueError, match="x_struct0"):
        prob.run_model()


def test_bad_options(mesh):
    xa, xs, al, bl = mesh
    with pytest.raises(ValueError, match="method must be one of"):
        transfer_matrix(xa, xs, al, bl, "surface_spline")
    for kw, key in ((dict(dz=-1.0), "dz"), (dict(dthy=-0.1), "dthy"), (dict(dtor=0.0), "dtor"),
                    (dict(dthx=np.nan), "dthx")):
        with pytest.raises(ValueError, match=key):
            BeamSplineOptions(**kw)
    prob = om.Problem()
    prob.model.add_subsystem("disp", DisplacementTransfer(aero_layout=al, beam_layout=bl, x_aero0_ref=xa))
    with pytest.raises(ValueError, match="x_aero0_ref and x_struct0_ref"):
        prob.setup()
    with pytest.raises(ValueError, match="x_struct0: segment 'wing' runs along the free stream"):
        streamwise = xs.copy()
        streamwise[bl.segment("wing").nodes, 1] = 0.0
        streamwise[bl.segment("wing").nodes, 0] = np.linspace(0.0, 2.0, len(bl.segment("wing").nodes))
        transfer_matrix(xa, streamwise, al, bl, "beam_spline")


def test_dense_sparsity_on_a_large_mesh_is_refused():
    """Without reference coordinates every point may attach to every node of its segment: on the
    seed's finest beam (2700 + 311 elements) that would be ~1e8 entries; setup refuses it."""
    xa, xs, al, bl = make_wing_winglet(60.0, n_chord=4, n_span_wing=20, n_span_winglet=5,
                                       n_el_wing=2700, n_el_winglet=311)
    prob = om.Problem()
    prob.model.add_subsystem("load", LoadTransfer(aero_layout=al, beam_layout=bl))
    with pytest.raises(ValueError, match="give the jig coordinates as x_aero0_ref and x_struct0_ref"):
        prob.setup()
        prob.final_setup()
    prob = om.Problem()
    prob.model.add_subsystem("load", LoadTransfer(aero_layout=al, beam_layout=bl, x_aero0_ref=xa, x_struct0_ref=xs))
    prob.setup()
    prob.final_setup()
