"""The infinite beam spline (Nastran SPLINE2) against beam theory.

Frame of a surface's spline (the specification, written independently of the kernel):
e_s = unit(x_last - x_first) of the segment, e_c = unit(x - (x.e_s) e_s), n = e_c x e_s;
an aero point has station s = (P - x_first).e_s and chordwise arm c = (P - x_first).e_c.
"""
import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from aeroelastic_components.transfer import BeamSplineOptions, transfer_matrix
from tests.transfer.transfer_meshes import make_wing_winglet


def frame(xs, seg):
    x = xs[seg.first_node:seg.last_node + 1]
    e_s = (x[-1] - x[0]) / np.linalg.norm(x[-1] - x[0])
    e_c = np.array([1.0, 0, 0]) - e_s[0] * e_s
    e_c /= np.linalg.norm(e_c)
    return x, e_s, e_c, np.cross(e_c, e_s)


def cubic(s):
    return 1e-3 * (0.3 + 0.2 * s - 0.05 * s**2 + 0.004 * s**3), 1e-3 * (0.2 - 0.1 * s + 0.012 * s**2)


def twist(s):
    return 1e-3 * (0.5 - 0.07 * s)


def beam_shape(xa, xs, al, bl, w_fun, phi_fun):
    """u_struct of a bending w(s) n with slope w'(s) (rotation about e_c) and twist phi(s) about e_s,
    per segment; returns u_struct and, per surface, (stations, arms, normal, segment stations)."""
    u = np.zeros((bl.n_nodes, 6))
    geo = {}
    for name in al.names:
        seg = bl.segment(name)
        x, e_s, e_c, n = frame(xs, seg)
        s_nodes = (x - x[0]) @ e_s
        w, dw = w_fun(s_nodes)
        u[seg.nodes, :3] = w[:, None] * n
        u[seg.nodes, 3:] = dw[:, None] * e_c + phi_fun(s_nodes)[:, None] * e_s
        # an aero point hangs on the section at s: u = w n + r x (c e_c) = (w - c phi) n
        p = xa[al.point_slice(name)]
        geo[name] = ((p - x[0]) @ e_s, (p - x[0]) @ e_c, n, s_nodes)
    return u.ravel(), geo


@pytest.fixture(params=[0.0, 60.0, 120.0])
def mesh(request):
    return make_wing_winglet(request.param, n_span_wing=17, n_span_winglet=7, n_el_wing=4, n_el_winglet=3,
                             le_sweep_deg=6.0, winglet_le_sweep_deg=20.0, cosine=True)


def test_cubic_bending_and_linear_twist_reproduced_between_grid_points(mesh):
    xa, xs, al, bl = mesh
    u, geo = beam_shape(xa, xs, al, bl, cubic, twist)
    u_spline = (transfer_matrix(xa, xs, al, bl, "beam_spline") @ u).reshape(-1, 3)
    u_link = (transfer_matrix(xa, xs, al, bl, "rigid_link") @ u).reshape(-1, 3)
    checked = 0
    for name, (s, c, n, s_nodes) in geo.items():
        inside = (s >= s_nodes[0]) & (s <= s_nodes[-1])
        exact = (cubic(s)[0] - c * twist(s))[:, None] * n
        got = u_spline[al.point_slice(name)]
        # Hermite cubic through deflections and slopes = the cubic itself: round-off only, ~20 flops
        # of the spline's solve (cond ~1e2) and the evaluation on |u| <= 1 m: ~ 1e2 gamma_20 m = 4e-13
        # would be the worst case; 1e-13 m (measured ~1e-16) kept
        assert np.max(np.abs(got[inside] - exact[inside])) < 1e-15 * 100
        # beyond the end nodes the unloaded infinite beam is straight: w_end + w'_end (s - s_end)
        for end, mask in ((0, s < s_nodes[0]), (-1, s > s_nodes[-1])):
            w_end, dw_end = cubic(s_nodes[end])
            straight = (w_end + dw_end * (s - s_nodes[end]) - c * twist(s_nodes[end]))[:, None] * n
            assert np.max(np.abs(got[mask] - straight[mask]), initial=0.0) < 1e-15 * 100   # as above
        checked += inside.sum()
        # the rigid link interpolates linearly: it must NOT reproduce the cubic (the test can fail)
        assert np.max(np.abs(u_link[al.point_slice(name)][inside] - exact[inside])) > 1e-6
    assert checked > 0.8 * al.n_points


def test_slopes_not_attached_is_the_natural_cubic_spline(mesh):
    """DTHX < 0: the infinite beam through the deflections only (three-moment equations) is the
    natural cubic spline (zero moment at the ends), straight beyond the ends: scipy's CubicSpline."""
    xa, xs, al, bl = mesh
    u, geo = beam_shape(xa, xs, al, bl, cubic, lambda s: 0 * s)
    got = (transfer_matrix(xa, xs, al, bl, "beam_spline", BeamSplineOptions(dthx=-1.0)) @ u).reshape(-1, 3)
    for name, (s, c, n, s_nodes) in geo.items():
        spline = CubicSpline(s_nodes, cubic(s_nodes)[0], bc_type="natural")
        lo, hi = s_nodes[0], s_nodes[-1]
        ref = np.where(s < lo, spline(lo) + spline(lo, 1) * (s - lo),
                       np.where(s > hi, spline(hi) + spline(hi, 1) * (s - hi), spline(np.clip(s, lo, hi))))
        w = got[al.point_slice(name)] @ n
        # two solves of the three-moment system (this spline's, scipy's): u cond each, cond of the
        # tridiagonal system <= 3 (diagonally dominant): round-off ~1e-15 of max|w|; 1e-12 kept
        assert np.max(np.abs(w - ref)) < 1e-12 * np.max(np.abs(ref))
        assert np.max(np.abs(w - cubic(s)[0])) > 1e-8   # a natural spline is not the cubic


def test_large_attachment_flexibility_tends_to_least_squares_fits(mesh):
    """DZ >> spline compliance L^3/EI: the spline tends to the least-squares straight line through the
    deflections (Nastran's remark on DZ), with an error O(1/DZ); DTHY >> L/GJ likewise makes the
    twist the mean nodal twist."""
    xa, xs, al, bl = mesh
    rng = np.random.default_rng(1)
    u = 1e-3 * rng.standard_normal(6 * bl.n_nodes)
    uu = u.reshape(-1, 6)
    deviation = {}
    for dz in (1e5, 1e6):
        opt = BeamSplineOptions(dz=dz, dthx=-1.0, dthy=dz, dtor=1.0)
        got = (transfer_matrix(xa, xs, al, bl, "beam_spline", opt) @ u).reshape(-1, 3)
        for name in al.names:
            seg = bl.segment(name)
            x, e_s, e_c, n = frame(xs, seg)
            p = xa[al.point_slice(name)]
            s, c = (p - x[0]) @ e_s, (p - x[0]) @ e_c
            s_nodes = (x - x[0]) @ e_s
            arm = x[0] + s_nodes[:, None] * e_s - x      # rigid arm node -> axis (zero for a straight beam)
            w_nodes = uu[seg.nodes, :3] @ n + np.cross(uu[seg.nodes, 3:], arm) @ n
            phi_nodes = uu[seg.nodes, 3:] @ e_s
            b1, b0 = np.polyfit(s_nodes, w_nodes, 1)
            ref = b0 + b1 * s - c * phi_nodes.mean()
            deviation[name, dz] = np.max(np.abs(got[al.point_slice(name)] @ n - ref)) / np.max(np.abs(ref))
    for name in al.names:
        assert deviation[name, 1e6] < 1e-4
        assert 8.0 < deviation[name, 1e5] / deviation[name, 1e6] < 12.0    # O(1/DZ) convergence


def test_uniform_pressure_resultant_and_root_moment():
    """Load transfer of a uniform pressure: the beam loads are statically equivalent to the aero
    forces (resultant force and moment about the root), for the whole model and for the winglet's
    own loads on the winglet segment alone."""
    from aeroelastic_components.transfer import METHODS
    xa, xs, al, bl = make_wing_winglet(60.0, n_span_wing=9, n_span_winglet=4, n_el_wing=6, n_el_winglet=3,
                                       le_sweep_deg=10.0, winglet_le_sweep_deg=30.0, twist_tip_deg=-3.0,
                                       dihedral_deg=2.0)
    p = 1.0e3   # Pa
    f_aero = np.zeros_like(xa)
    for name in al.names:
        grid = al.grid(xa, name)
        # box force p * vector area, vector area = 1/2 (P11 - P00) x (P01 - P10), a quarter per corner
        area = 0.5 * np.cross(grid[1:, 1:] - grid[:-1, :-1], grid[:-1, 1:] - grid[1:, :-1])
        fg = np.zeros_like(grid)
        for di in (0, 1):
            for dj in (0, 1):
                fg[di:di + area.shape[0], dj:dj + area.shape[1]] += 0.25 * p * area
        f_aero[al.point_slice(name)] = fg.reshape(-1, 3)
    root = xs[bl.clamp]
    for method in METHODS:
        for opt in (BeamSplineOptions(), BeamSplineOptions(dz=0.2, dthx=-1.0, dthy=0.1)):
            g = transfer_matrix(xa, xs, al, bl, method, opt)
            fs = (g.T @ f_aero.ravel()).reshape(-1, 6)
            for pts, nodes in ((slice(None), slice(None)),
                               (al.point_slice("winglet"), bl.segment("winglet").nodes)):
                force = f_aero[pts].sum(0)
                moment = np.cross(xa[pts] - root, f_aero[pts]).sum(0)
                f_nodes = fs[nodes, :3].sum(0)
                m_nodes = (np.cross(xs[nodes] - root, fs[nodes, :3]) + fs[nodes, 3:]).sum(0)
                # G^T preserves force and moment exactly in exact arithmetic; the spline's solve
                # (u cond, cond up to ~1e5 with DZ = 0.2) and sums of ~n terms of the loads' size
                # (random pressures: cancellation by up to sqrt(n) ~ 10): <= 1e5 * 10 * u ~ 1e-10
                assert np.max(np.abs(f_nodes - force)) <= 1e-10 * np.linalg.norm(force)
                assert np.max(np.abs(m_nodes - moment)) <= 1e-10 * np.linalg.norm(moment)
