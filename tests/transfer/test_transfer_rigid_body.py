"""Consistency: a rigid translation T and a small rigid rotation R of the beam (u_i = T + R x x_i,
r_i = R) move every aero point as the same rigid body, u_k = T + R x x_k, for both methods, every
cant angle and the SPLINE2 attachment options."""
import numpy as np
import pytest

from aeroelastic_components.transfer import METHODS, BeamSplineOptions, transfer_matrix
from tests.transfer.transfer_meshes import make_wing_winglet, rigid_body_displacement

OPTIONS = [BeamSplineOptions(), BeamSplineOptions(dz=0.3, dthx=0.1, dthy=0.5, dtor=2.0),
           BeamSplineOptions(dthx=-1.0)]


@pytest.mark.parametrize("cant", [0.0, 45.0, 90.0, 120.0])
@pytest.mark.parametrize("method", METHODS)
def test_rigid_body_motion(cant, method):
    # swept, twisted (points off the spline plane), with dihedral
    xa, xs, al, bl = make_wing_winglet(cant, le_sweep_deg=12.0, winglet_le_sweep_deg=35.0, cosine=True,
                                       twist_tip_deg=-4.0, dihedral_deg=3.0)
    options = OPTIONS if method == "beam_spline" else OPTIONS[:1]
    cases = [(np.array([0.12, -0.07, 0.31]), np.zeros(3)),            # translation, m
             (np.zeros(3), np.array([2e-3, -1.5e-3, 1e-3])),           # rotation about the origin, rad
             (np.array([0.01, 0.02, -0.03]), np.array([-1e-3, 3e-3, 2e-3]))]
    for opt in options:
        g = transfer_matrix(xa, xs, al, bl, method, opt)
        for t, r in cases:
            u_aero = (g @ rigid_body_displacement(xs, t, r)).reshape(-1, 3)
            exact = t + np.cross(r, xa)
            # exact up to round-off: a rigid motion's spline solve and evaluation, <= ~50 roundings
            # of |u| ~ 0.3 m terms: 50 u |u| ~ 2e-15 m; the bound 1e-13 m max(1, |u|) allows the
            # solve's cond ~1e2
            assert np.max(np.abs(u_aero - exact)) < 1e-14 * max(1.0, np.max(np.abs(exact))) * 10
