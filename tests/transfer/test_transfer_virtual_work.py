"""Conservation: the load transfer is the transpose of the displacement transfer (seed eq. 11-13),
so (G u)^T f = u^T (G^T f) for any u, f. Checked through the two OpenMDAO components, which must
share the same G, on the wing + 60 deg winglet."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.transfer import METHODS, BeamSplineOptions, DisplacementTransfer, LoadTransfer
from tests.transfer.transfer_meshes import make_wing_winglet


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("options", [BeamSplineOptions(), BeamSplineOptions(dz=0.5, dthx=-1.0, dthy=0.2, dtor=3.0)])
def test_virtual_work_components(method, options):
    xa, xs, al, bl = make_wing_winglet(60.0, le_sweep_deg=8.0, winglet_le_sweep_deg=25.0, cosine=True)
    rng = np.random.default_rng(4)
    prob = om.Problem()
    kw = dict(aero_layout=al, beam_layout=bl, method=method, spline_options=options)
    prob.model.add_subsystem("disp", DisplacementTransfer(**kw), promotes=["*"])
    prob.model.add_subsystem("load", LoadTransfer(**kw), promotes=["*"])
    prob.setup()
    prob.set_val("x_aero0", xa)
    prob.set_val("x_struct0", xs)
    builds = None
    for _ in range(3):
        u = rng.standard_normal(6 * bl.n_nodes)
        f = rng.standard_normal(xa.shape)
        prob.set_val("u_struct", u)
        prob.set_val("f_aero", f)
        prob.run_model()
        work_aero = np.sum(prob.get_val("u_aero") * f)       # delta u_k^T F_k
        work_struct = u @ prob.get_val("f_struct")            # delta u_g^T F_g
        # both sums are O(30) with random O(1) terms: gamma_n of the n ~ 1e3 terms' size, ~1e-13 of
        # the result's size (sum |terms| / |sum| <= ~30 for random terms)
        assert abs(work_aero - work_struct) <= 1e-13 * max(1.0, abs(work_aero))
        # the coordinates did not change: G is not rebuilt, and both components share it
        assert prob.model.disp._cache is prob.model.load._cache
        if builds is None:
            builds = prob.model.disp._cache.n_builds
        assert prob.model.disp._cache.n_builds == builds
    prob.set_val("x_aero0", xa * 1.01)
    prob.run_model()
    assert prob.model.disp._cache.n_builds == builds + 1


def test_surfaces_attach_only_to_their_own_segment():
    """The wing's points move only with the wing segment (including the inboard hinge node), the
    winglet's only with the winglet segment (including the outboard hinge node)."""
    xa, xs, al, bl = make_wing_winglet(60.0)
    from aeroelastic_components.transfer import transfer_matrix
    for method in METHODS:
        g = transfer_matrix(xa, xs, al, bl, method).tocoo()
        point, node = g.row // 3, g.col // 6
        for name in al.names:
            sl, seg = al.point_slice(name), bl.segment(name)
            mine = (point >= sl.start) & (point < sl.stop)
            assert node[mine].min() == seg.first_node and node[mine].max() == seg.last_node
        hinge_in, hinge_out = bl.hinge
        wl = al.point_slice("winglet")
        assert not np.any((node == hinge_in) & (point >= wl.start))
        assert_near_equal(float(len(np.unique(node))), float(bl.n_nodes), 0.0)
