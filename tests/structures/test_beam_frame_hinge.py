"""Wing + canted winglet frame with a fold hinge vs an independent closed-form frame calculation."""
import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.structures import AL2024, BeamModel
from tests.structures.structures_testlib import SEC, straight_beam, tip_load, uniform, wing_winglet

E, G = AL2024.E, AL2024.G
SPAN, WL = 13.5, 1.5
H_AXIS = np.array([1.0, 0.0, 0.0])      # fold line along x: positive rotation turns y into z = more cant


def cantilever_tip(e, F, M, length, sec=SEC):
    """Closed-form tip displacement and rotation (global) of a straight clamped segment along unit e.

    Section axes: y = +x global (chordwise, v), z = e x y. With components F = (Fa, Fy, Fz),
    M = (Ma, My, Mz) in (e, y, z):
      axial  Fa L/EA;  torsion Ma L/GJ
      plane 1: v = Fy L^3/3EI1 + Fy L/(G As1) + Mz L^2/2EI1,  theta_z = Fy L^2/2EI1 + Mz L/EI1
      plane 2: w = Fz L^3/3EI2 + Fz L/(G As2) - My L^2/2EI2,  theta_y = -Fz L^2/2EI2 + My L/EI2
    """
    y = np.array([1.0, 0.0, 0.0])
    z = np.cross(e, y)
    Fa, Fy, Fz = F @ e, F @ y, F @ z
    Ma, My, Mz = M @ e, M @ y, M @ z
    I1, I2, L = sec["I1"], sec["I2"], length
    d_a = Fa * L / (E * sec["A"])
    v = Fy * L ** 3 / (3 * E * I1) + Fy * L / (G * sec["shear_area_1"]) + Mz * L ** 2 / (2 * E * I1)
    w = Fz * L ** 3 / (3 * E * I2) + Fz * L / (G * sec["shear_area_2"]) - My * L ** 2 / (2 * E * I2)
    th_a = Ma * L / (G * sec["J"])
    th_y = -Fz * L ** 2 / (2 * E * I2) + My * L / (E * I2)
    th_z = Fy * L ** 2 / (2 * E * I1) + Mz * L / (E * I1)
    return d_a * e + v * y + w * z, th_a * e + th_y * y + th_z * z


def frame_tip(cant_deg, P, k_h=np.inf):
    """Tip displacement of the wing (along y) + winglet frame for a tip force P (superposition, small rotations).

    Wing tip (fold) carries P and M_f = r x P (r = fold -> tip); the winglet moves rigidly with the fold
    (u_f + theta_f x r) plus its own cantilever deflection; a hinge spring adds the fold rotation
    h * M_h / k_h with M_h = h . (r x P).
    """
    c = np.radians(cant_deg)
    d = np.array([0.0, np.cos(c), np.sin(c)])
    r = WL * d
    Mf = np.cross(r, P)
    u_f, th_f = cantilever_tip(np.array([0.0, 1.0, 0.0]), P, Mf, SPAN)
    if np.isfinite(k_h):
        th_f = th_f + H_AXIS * (H_AXIS @ Mf) / k_h
    u_w, th_w = cantilever_tip(d, P, np.zeros(3), WL)
    return u_f + np.cross(th_f, r) + u_w, th_f + th_w


@pytest.mark.parametrize("cant", [0.0, 30.0, 90.0, 120.0])
@pytest.mark.parametrize("k_h", [np.inf, 2.0e4])
def test_frame_tip_force_closed_form(cant, k_h):
    lay, x = wing_winglet(9, 3, cant)
    model = BeamModel(lay, AL2024, hinge_stiffness=k_h)
    P = np.array([150.0, -80.0, 400.0])
    u = model.solve(x, uniform(lay), tip_load(lay, np.r_[P, 0, 0, 0]), hinge_axis=H_AXIS)
    ut, tht = frame_tip(cant, P, k_h)
    assert_near_equal(u[-6:-3], ut, 1e-8)
    assert_near_equal(u[-3:], tht, 1e-8)


@pytest.mark.parametrize("cant", [30.0, 120.0])
def test_spring_adds_exactly_M_over_kh(cant):
    """Fold rotation alpha = M_h / k_h with M_h = h . (r x P) (outboard loads about the hinge axis)."""
    lay, x = wing_winglet(6, 4, cant)
    P = np.array([0.0, 50.0, 300.0])
    f = tip_load(lay, np.r_[P, 0, 0, 0])
    r = x[-1] - x[lay.hinge[1]]
    M_h = H_AXIS @ np.cross(r, P)
    k_h = 5.0e4
    locked = BeamModel(lay, AL2024)
    spring = BeamModel(lay, AL2024, hinge_stiffness=k_h)
    sec = uniform(lay)
    u0 = locked.solve(x, sec, f, hinge_axis=H_AXIS)
    u1 = spring.solve(x, sec, f, hinge_axis=H_AXIS)
    a, b = lay.hinge
    alpha = H_AXIS @ (u1[6 * b + 3:6 * b + 6] - u1[6 * a + 3:6 * a + 6])
    assert_near_equal(alpha, M_h / k_h, 1e-9)
    # wing part unchanged (statically determinate), tip moves by the extra rigid rotation
    assert_near_equal(u1[:6 * (a + 1)], u0[:6 * (a + 1)], 1e-9)
    assert_near_equal(u1[-6:-3] - u0[-6:-3], np.cross(H_AXIS * M_h / k_h, r), 1e-8)
    # the reported hinge moment equals M_h for both the locked and the spring hinge, sign: + increases cant
    for model, u in ((locked, u0), (spring, u1)):
        es = model.elements_for(x, sec)
        assert_near_equal(model.hinge_moment(es, u, f, H_AXIS), M_h, 1e-8)


def test_hinge_moment_sign_upward_load_at_small_cant():
    """Cant 30 deg, an upward (+z) tip force tends to fold the winglet up: hinge moment > 0."""
    lay, x = wing_winglet(4, 2, 30.0)
    f = tip_load(lay, [0, 0, 100.0, 0, 0, 0])
    model = BeamModel(lay, AL2024, hinge_stiffness=1e5)
    sec = uniform(lay)
    u = model.solve(x, sec, f, hinge_axis=H_AXIS)
    M_h = model.hinge_moment(model.elements_for(x, sec), u, f, H_AXIS)
    assert_near_equal(M_h, 100.0 * WL * np.cos(np.radians(30.0)), 1e-9)
    assert M_h > 0


def test_cant0_equals_straight_15m_beam():
    lay, x = wing_winglet(27, 3, 0.0)
    ls, xs = straight_beam(30, 15.0)
    f = tip_load(lay, [10.0, 20.0, 300.0, 40.0, 50.0, 60.0])
    fs = tip_load(ls, [10.0, 20.0, 300.0, 40.0, 50.0, 60.0])
    u = BeamModel(lay, AL2024).solve(x, uniform(lay), f, hinge_axis=H_AXIS)
    us = BeamModel(ls, AL2024).solve(xs, uniform(ls), fs)
    keep = np.r_[np.arange(6 * 28), np.arange(6 * 29, 6 * 32)]       # drop the outboard hinge node (28)
    assert_near_equal(u[keep], us, 1e-9)
    assert_near_equal(u[6 * 27:6 * 28], u[6 * 28:6 * 29], 1e-12)


def test_locked_hinge_equals_no_hinge():
    lay, x = wing_winglet(8, 4, 30.0)
    ln, xn = wing_winglet(8, 4, 30.0, hinge=False)
    rng = np.random.default_rng(3)
    fn = rng.standard_normal(ln.n_dof) * 100.0
    fn[:6] = 0.0
    f = np.r_[fn[:6 * 9], np.zeros(6), fn[6 * 9:]]                     # loads on the inboard hinge node only
    u = BeamModel(lay, AL2024).solve(x, uniform(lay), f, hinge_axis=H_AXIS)
    un = BeamModel(ln, AL2024).solve(xn, uniform(ln), fn)
    assert_near_equal(np.r_[u[:6 * 9], u[6 * 10:]], un, 1e-9)


def test_root_reaction_balances_loads():
    """Clamp reaction = -(sum of applied forces) and -(sum of moments about the root)."""
    lay, x = wing_winglet(5, 3, 90.0)
    rng = np.random.default_rng(1)
    f = rng.standard_normal(lay.n_dof) * 50.0
    model = BeamModel(lay, AL2024, hinge_stiffness=3e4)
    sec = uniform(lay)
    u = model.solve(x, sec, f, hinge_axis=H_AXIS)
    es = model.elements_for(x, sec)
    R = model.root_reaction(es, u, f)
    F = f.reshape(-1, 6)
    F_tot = F[:, :3].sum(0)         # the clamp node's own load goes straight into the support
    M_tot = F[:, 3:].sum(0) + np.cross(x, F[:, :3]).sum(0)
    assert_near_equal(R[:3], -F_tot, 1e-8)
    assert_near_equal(R[3:], -M_tot, 1e-8)


def test_rigid_rotation_of_the_whole_problem():
    """Frame invariance: rotating geometry, loads, hinge axis and orientation vector by Q rotates u by Q."""
    lay, x = wing_winglet(5, 3, 120.0)
    rng = np.random.default_rng(7)
    Q = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    Q *= np.sign(np.linalg.det(Q))               # proper rotation
    f = rng.standard_normal(lay.n_dof) * 100.0
    sec = uniform(lay, I12=0.5e-5)
    u = BeamModel(lay, AL2024, hinge_stiffness=1e4).solve(x, sec, f, hinge_axis=H_AXIS)
    fr = (f.reshape(-1, 2, 3) @ Q.T).ravel()
    ur = BeamModel(lay, AL2024, hinge_stiffness=1e4, orientation=Q @ [1.0, 0, 0]).solve(
        x @ Q.T, sec, fr, hinge_axis=Q @ H_AXIS)
    assert_near_equal(ur, (u.reshape(-1, 2, 3) @ Q.T).ravel(), 1e-8)
