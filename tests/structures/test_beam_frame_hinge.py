"""Wing + canted winglet frame with a fold hinge vs an independent closed-form frame calculation."""
import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.structures import AL2024, BeamModel
from tests.structures.structures_testlib import SEC, straight_beam, tip_load, uniform, wing_winglet
from tests.tolerances import beam_solve_bound, equilibrium_bound, rel_tol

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
    # the elements are nodally exact for end loads: only the solve's round-off, bounded by
    # |K^-1| |dK| |u| (tests/tolerances.py; the closed form's few flops are far below it)
    du = beam_solve_bound(model, x, uniform(lay), u, H_AXIS)
    assert_near_equal(u[-6:-3], ut, rel_tol(du[-6:-3], ut))
    assert_near_equal(u[-3:], tht, rel_tol(du[-3:], tht))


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
    # alpha is the difference of the two hinge nodes' rotations, each known to the solve's bound
    # |K^-1||dK||u| (tests/tolerances.py): relative to alpha that is eps cond(K) times the ratio of
    # the beam's rotations to the spring's (|theta|/alpha ~ 4-6 here)
    du0 = beam_solve_bound(locked, x, sec, u0, H_AXIS)
    du1 = beam_solve_bound(spring, x, sec, u1, H_AXIS)
    assert_near_equal(alpha, M_h / k_h, (du1[6 * b + 3:6 * b + 6] + du1[6 * a + 3:6 * a + 6]) @ np.abs(H_AXIS)
                      / abs(M_h / k_h))
    # wing part unchanged (statically determinate), tip moves by the extra rigid rotation: the
    # difference of two solutions, each to its bound (the tip difference is ~1/30 of |u_tip|)
    wing = slice(0, 6 * (a + 1))
    assert_near_equal(u1[wing], u0[wing], rel_tol(du0[wing] + du1[wing], u0[wing]))
    extra = np.cross(H_AXIS * M_h / k_h, r)
    assert_near_equal(u1[-6:-3] - u0[-6:-3], extra, rel_tol(du0[-6:-3] + du1[-6:-3], extra))
    # the reported hinge moment equals M_h for both the locked and the spring hinge, sign: + increases cant;
    # it is f_b - (K_e u)_b: the outboard part's equilibrium, to the round-off of its element forces
    # (tests/tolerances.py: equilibrium_bound)
    outboard = np.arange(b, lay.n_nodes)
    for model, u in ((locked, u0), (spring, u1)):
        es = model.elements_for(x, sec)
        assert_near_equal(model.hinge_moment(es, u, f, H_AXIS), M_h,
                          equilibrium_bound(model, x, sec, u, outboard, x[b], H_AXIS) / abs(M_h))


def test_hinge_moment_sign_upward_load_at_small_cant():
    """Cant 30 deg, an upward (+z) tip force tends to fold the winglet up: hinge moment > 0."""
    lay, x = wing_winglet(4, 2, 30.0)
    f = tip_load(lay, [0, 0, 100.0, 0, 0, 0])
    model = BeamModel(lay, AL2024, hinge_stiffness=1e5)
    sec = uniform(lay)
    u = model.solve(x, sec, f, hinge_axis=H_AXIS)
    M_h = model.hinge_moment(model.elements_for(x, sec), u, f, H_AXIS)
    # the outboard part's equilibrium to the round-off of its element forces (tests/tolerances.py)
    b = lay.hinge[1]
    tol = equilibrium_bound(model, x, sec, u, np.arange(b, lay.n_nodes), x[b], H_AXIS) / abs(M_h)
    assert_near_equal(M_h, 100.0 * WL * np.cos(np.radians(30.0)), tol)
    assert M_h > 0


def test_cant0_equals_straight_15m_beam():
    lay, x = wing_winglet(27, 3, 0.0)
    ls, xs = straight_beam(30, 15.0)
    f = tip_load(lay, [10.0, 20.0, 300.0, 40.0, 50.0, 60.0])
    fs = tip_load(ls, [10.0, 20.0, 300.0, 40.0, 50.0, 60.0])
    model, straight = BeamModel(lay, AL2024), BeamModel(ls, AL2024)
    u = model.solve(x, uniform(lay), f, hinge_axis=H_AXIS)
    us = straight.solve(xs, uniform(ls), fs)
    keep = np.r_[np.arange(6 * 28), np.arange(6 * 29, 6 * 32)]       # drop the outboard hinge node (28)
    # two different systems for one beam: each solution to its solve's bound (tests/tolerances.py)
    du = beam_solve_bound(model, x, uniform(lay), u, H_AXIS)
    dus = beam_solve_bound(straight, xs, uniform(ls), us)
    assert_near_equal(u[keep], us, rel_tol(du[keep] + dus, us))
    # the locked hinge's pair of nodes: the same solve's two components, each to its bound
    assert_near_equal(u[6 * 27:6 * 28], u[6 * 28:6 * 29], rel_tol(du[6 * 27:6 * 28] + du[6 * 28:6 * 29],
                                                                 u[6 * 28:6 * 29]))


def test_locked_hinge_equals_no_hinge():
    lay, x = wing_winglet(8, 4, 30.0)
    ln, xn = wing_winglet(8, 4, 30.0, hinge=False)
    rng = np.random.default_rng(3)
    fn = rng.standard_normal(ln.n_dof) * 100.0
    fn[:6] = 0.0
    f = np.r_[fn[:6 * 9], np.zeros(6), fn[6 * 9:]]                     # loads on the inboard hinge node only
    model, plain = BeamModel(lay, AL2024), BeamModel(ln, AL2024)
    u = model.solve(x, uniform(lay), f, hinge_axis=H_AXIS)
    un = plain.solve(xn, uniform(ln), fn)
    # two systems for one structure: each solution to its solve's bound (tests/tolerances.py)
    du = beam_solve_bound(model, x, uniform(lay), u, H_AXIS)
    dun = beam_solve_bound(plain, xn, uniform(ln), un)
    assert_near_equal(np.r_[u[:6 * 9], u[6 * 10:]], un, rel_tol(np.r_[du[:6 * 9], du[6 * 10:]] + dun, un))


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
    # R = (K_e u)_clamp - f_clamp: the whole structure's equilibrium, to the round-off of its element
    # forces (tests/tolerances.py: equilibrium_bound; forces have no lever arm, so the moment bound
    # also bounds them); the load sums are O(10) terms of O(50), far below
    dR = equilibrium_bound(model, x, sec, u, np.arange(lay.n_nodes), x[lay.clamp], H_AXIS)
    assert_near_equal(R[:3], -F_tot, dR / np.linalg.norm(F_tot))
    assert_near_equal(R[3:], -M_tot, dR / np.linalg.norm(M_tot))


def test_rigid_rotation_of_the_whole_problem():
    """Frame invariance: rotating geometry, loads, hinge axis and orientation vector by Q rotates u by Q."""
    lay, x = wing_winglet(5, 3, 120.0)
    rng = np.random.default_rng(7)
    Q = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    Q *= np.sign(np.linalg.det(Q))               # proper rotation
    f = rng.standard_normal(lay.n_dof) * 100.0
    sec = uniform(lay, I12=0.5e-5)
    model = BeamModel(lay, AL2024, hinge_stiffness=1e4)
    u = model.solve(x, sec, f, hinge_axis=H_AXIS)
    fr = (f.reshape(-1, 2, 3) @ Q.T).ravel()
    rotated = BeamModel(lay, AL2024, hinge_stiffness=1e4, orientation=Q @ [1.0, 0, 0])
    ur = rotated.solve(x @ Q.T, sec, fr, hinge_axis=Q @ H_AXIS)
    # two systems (the rotated one's K differs by round-off of Q): each solution to its bound
    du = beam_solve_bound(model, x, sec, u, H_AXIS)
    dur = beam_solve_bound(rotated, x @ Q.T, sec, ur, Q @ H_AXIS)
    ref = (u.reshape(-1, 2, 3) @ Q.T).ravel()
    dref = (du.reshape(-1, 2, 3) @ np.abs(Q).T).ravel()
    assert_near_equal(ur, ref, rel_tol(dur + dref, ref))
