"""check_partials of DisplacementTransfer and LoadTransfer, both methods, winglet canted 60 deg.

The coordinate partials are complex-step derivatives inside the kernel (colouring); they are checked
here (a) against OpenMDAO's complex step of the whole component (tolerance 1e-10: both exact to
round-off) and (b) against central finite differences (tolerance 1e-6 relative: O(h^2) truncation
with h = 1e-6 m and round-off ~1e-16/1e-6), on a mesh whose aero stations avoid the beam nodes (G
has kinks where a point crosses a node or an end of its segment)."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from aeroelastic_components.transfer import BeamSplineOptions, DisplacementTransfer, LoadTransfer
from tests.transfer.transfer_meshes import make_wing_winglet


def build(method, options, with_reference, force_scale=1e3, **mesh):
    xa, xs, al, bl = make_wing_winglet(60.0, le_sweep_deg=10.0, winglet_le_sweep_deg=30.0, twist_tip_deg=-3.0,
                                       dihedral_deg=2.0, **mesh)
    kw = dict(aero_layout=al, beam_layout=bl, method=method, spline_options=options)
    if with_reference:
        kw.update(x_aero0_ref=xa, x_struct0_ref=xs, pattern_margin=1)
    prob = om.Problem()
    prob.model.add_subsystem("disp", DisplacementTransfer(**kw), promotes=["*"])
    prob.model.add_subsystem("load", LoadTransfer(**kw), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    rng = np.random.default_rng(7)
    prob.set_val("x_aero0", xa)
    prob.set_val("x_struct0", xs)
    prob.set_val("u_struct", 1e-2 * rng.standard_normal(6 * bl.n_nodes))
    prob.set_val("f_aero", force_scale * rng.standard_normal(xa.shape))
    prob.run_model()
    return prob


CASES = [("rigid_link", BeamSplineOptions()), ("beam_spline", BeamSplineOptions()),
         ("beam_spline", BeamSplineOptions(dz=0.5, dthx=-1.0, dthy=0.2, dtor=2.0))]


@pytest.mark.parametrize("method,options", CASES)
@pytest.mark.parametrize("with_reference", [False, True])
def test_partials_complex_step(method, options, with_reference):
    prob = build(method, options, with_reference, n_el_wing=7, aero_inset=0.013)
    data = prob.check_partials(method="cs", out_stream=None)
    # complex step of the whole component: no cancellation, both sides exact to ~u cond(spline) |J|
    # (the spline's small banded solve, cond ~1e2-1e3): ~1e-13 |J|, |J| = O(1); 1e-10 (measured use
    # 2.7e-3 of it) is far below a wrong entry
    assert_check_partials(data, atol=1e-10, rtol=1e-10)


@pytest.mark.parametrize("method,options", CASES[:2])
def test_partials_central_differences(method, options):
    # O(1) forces: the FD round-off (1e-16 |f_struct| / h) then stays below the tolerance
    prob = build(method, options, True, force_scale=1.0, n_el_wing=7, aero_inset=0.013)
    data = prob.check_partials(method="fd", form="central", step=1e-6, out_stream=None)
    assert_check_partials(data, atol=1e-6, rtol=1e-6)


def test_partials_on_the_paper_like_mesh_with_root_and_tip_points():
    """Points on the root and tip stations sit on a kink of G; complex step takes the branch of the
    real point, as the kernel's derivative does."""
    prob = build("beam_spline", BeamSplineOptions(), True)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-10)


def test_pattern_violation_raises():
    """Coordinates that move the points onto other elements than the declared sparsity allows."""
    xa, xs, al, bl = make_wing_winglet(60.0, n_el_wing=7)
    prob = om.Problem()
    prob.model.add_subsystem("disp", DisplacementTransfer(aero_layout=al, beam_layout=bl, method="rigid_link",
                                                          x_aero0_ref=xa, x_struct0_ref=xs, pattern_margin=0),
                             promotes=["*"])
    prob.setup()
    moved = xs.copy()
    wing = bl.segment("wing").nodes
    moved[wing, 1] = xs[wing[-1], 1] * (np.linspace(0, 1, len(wing)) ** 3)   # bunch the wing nodes at the root
    prob.set_val("x_struct0", moved)
    prob.run_model()
    with pytest.raises(RuntimeError, match="sparsity declared at setup"):
        prob.compute_totals(of=["u_aero"], wrt=["x_struct0"])


@pytest.mark.parametrize("method,options", CASES)
def test_kernel_coordinate_jacobians_against_central_differences(method, options):
    """TransferDerivatives (plain numpy/scipy) against central differences of G(x) u and G(x)^T f,
    h = 1e-6 m: truncation O(h^2 |G'''|) and round-off O(1e-16/h) both < 1e-8 relative."""
    from aeroelastic_components.transfer import TransferDerivatives, transfer_matrix
    xa, xs, al, bl = make_wing_winglet(60.0, n_chord=2, n_span_wing=4, n_span_winglet=2, n_el_wing=5,
                                       n_el_winglet=2, le_sweep_deg=10.0, winglet_le_sweep_deg=30.0,
                                       twist_tip_deg=-3.0, aero_inset=0.013)
    rng = np.random.default_rng(3)
    u, f = rng.standard_normal(6 * bl.n_nodes), rng.standard_normal(xa.shape)
    d = TransferDerivatives(xa, xs, al, bl, method, options)
    h = 1e-6
    for x, name in ((xa, "x_aero0"), (xs, "x_struct0")):
        ju = getattr(d, f"d_u_aero_d_{name}")(u).toarray()
        jf = getattr(d, f"d_f_struct_d_{name}")(f).toarray()
        fd_u, fd_f = np.zeros_like(ju), np.zeros_like(jf)
        for k in range(x.size):
            step = np.zeros(x.size)
            step[k] = h
            step = step.reshape(x.shape)
            gp = transfer_matrix(*((xa + step, xs) if name == "x_aero0" else (xa, xs + step)), al, bl, method, options)
            gm = transfer_matrix(*((xa - step, xs) if name == "x_aero0" else (xa, xs - step)), al, bl, method, options)
            fd_u[:, k] = (gp @ u - gm @ u) / (2 * h)
            fd_f[:, k] = (gp.T @ f.ravel() - gm.T @ f.ravel()) / (2 * h)
        assert np.max(np.abs(ju - fd_u)) < 1e-8 * np.max(np.abs(fd_u))
        assert np.max(np.abs(jf - fd_f)) < 1e-8 * np.max(np.abs(fd_f))


@pytest.mark.parametrize("method", ["rigid_link", "beam_spline"])
def test_points_on_beam_nodes_follow_one_branch(method):
    """Aero points exactly on beam nodes (40 % chord line, spanwise stations on the nodes) sit on a
    tie between two elements. The colouring derivative and a complex step of all coordinates at once
    must take the same branch; along a rigid rotation of the winglet about the fold line (a cant
    change), where G is smooth, both equal central differences."""
    from aeroelastic_components.transfer import TransferDerivatives, transfer_matrix
    from tests.transfer.transfer_meshes import _rot_x

    def model(cant):
        return make_wing_winglet(cant, n_chord=5, n_span_wing=8, n_span_winglet=4, n_el_wing=4,
                                 n_el_winglet=2, winglet_le_sweep_deg=20.0)
    xa, xs, al, bl = model(60.0)
    on_node = np.min(np.linalg.norm(xa[:, None, :] - xs[None, :, :], axis=2), axis=1) < 1e-12
    assert on_node.sum() >= 8
    rng = np.random.default_rng(5)
    u = rng.standard_normal(6 * bl.n_nodes)
    d = TransferDerivatives(xa, xs, al, bl, method)
    ja, js = d.d_u_aero_d_x_aero0(u), d.d_u_aero_d_x_struct0(u)
    da, ds = rng.standard_normal(xa.shape), rng.standard_normal(xs.shape)
    h = 1e-30
    ref = (transfer_matrix(xa + 1j * h * da, xs + 1j * h * ds, al, bl, method) @ u).imag / h
    # complex step h = 1e-30: no cancellation, exact to ~u; the analytic products sum ~100 terms of
    # the result's size (the spline's solve, cond ~1e2-1e3 on these elements, adds its factor):
    # <= 1e3 gamma_100 ~ 1e-11 of max|ref| would be the worst case; measured ~1e-15, 1e-12 kept
    assert np.max(np.abs(ja @ da.ravel() + js @ ds.ravel() - ref)) < 1e-12 * np.max(np.abs(ref))
    # cant direction: d x / d cant of the winglet (rotation about the fold line), central differences
    wl, seg = al.point_slice("winglet"), bl.segment("winglet").nodes
    y_fold = xs[seg[0], 1]
    da, ds = np.zeros_like(xa), np.zeros_like(xs)
    eps = 1e-6
    da[wl] = (_rot_x(xa[wl], y_fold, np.degrees(eps)) - _rot_x(xa[wl], y_fold, -np.degrees(eps))) / (2 * eps)
    ds[seg] = (_rot_x(xs[seg], y_fold, np.degrees(eps)) - _rot_x(xs[seg], y_fold, -np.degrees(eps))) / (2 * eps)
    mine = ja @ da.ravel() + js @ ds.ravel()
    xp, xsp = model(60.0 + np.degrees(eps))[:2]
    xm, xsm = model(60.0 - np.degrees(eps))[:2]
    fd = (transfer_matrix(xp, xsp, al, bl, method) @ u - transfer_matrix(xm, xsm, al, bl, method) @ u) / (2 * eps)
    assert np.max(np.abs(mine - fd)) < 1e-7 * np.max(np.abs(fd))


@pytest.mark.parametrize("method,options", CASES[:2])
def test_compiled_complex_step_builds_equal_the_per_build_path(method, options):
    """The compiled passes (attachment_kernel.complex_step_passes, all builds of a surface in one
    parallel call) give the same Im(G) as complex builds through transfer_matrix's surface blocks,
    the path the global spline takes: the same arithmetic, so equal to round-off (1e-14)."""
    from aeroelastic_components.transfer.transfer_derivatives import STEP, _complex_step_builds, _imaginary_part
    from aeroelastic_components.transfer.transfer_matrix import build_surface_blocks
    import scipy.sparse as sp
    xa, xs, al, bl = make_wing_winglet(60.0, le_sweep_deg=10.0, winglet_le_sweep_deg=30.0, twist_tip_deg=-3.0,
                                       dihedral_deg=2.0, n_el_wing=7, aero_inset=0.013)
    args = (al, bl, method, options)
    real = build_surface_blocks(xa, xs, *args)
    rng = np.random.default_rng(11)
    perturbations = [(j, None) for j in range(3)] + [(j, rng.random(bl.n_nodes) < 0.3) for j in range(3)]
    start, rows, cols, vals = _complex_step_builds(xa, xs, real, perturbations, args)
    shape = (3 * al.n_points, 6 * bl.n_nodes)
    for k, (j, nodes) in enumerate(perturbations):
        got = slice(start[k], start[k + 1])
        xa_c, xs_c = xa.astype(complex), xs.astype(complex)
        if nodes is None:
            xa_c[:, j] += 1j * STEP
        else:
            xs_c[nodes, j] += 1j * STEP
        ref = _imaginary_part(build_surface_blocks(xa_c, xs_c, *args, like=real), al, bl)
        a = sp.coo_matrix((vals[got], (rows[got], cols[got])), shape=shape).toarray()
        b = sp.coo_matrix((ref.data, (ref.row, ref.col)), shape=shape).toarray()
        assert np.abs(b).max() > 0
        # the same arithmetic in another order: gamma_k of the terms, k ~ 30 flops per entry of the
        # entry's size: 1e-14 ~ gamma_90 of the largest entry
        assert np.abs(a - b).max() <= 1e-14 * np.abs(b).max()
