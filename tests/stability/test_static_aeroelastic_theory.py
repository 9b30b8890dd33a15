"""Divergence and elastic lift slope against theory: strip theory (closed form), Prandtl's lifting line
(independent numerical solution), and a typical section (rigid wing on a root torsion spring).

Torsional divergence of a clamped uniform unswept wing of semi-span L, chord c, torsion G J,
elastic axis a distance e (m) aft of the aerodynamic centre (quarter chord), strip theory with
sectional lift slope a0 (Bisplinghoff, Ashley & Halfman; Hodges & Pierce sec. 3.2):

    G J theta'' + q e c a0 (theta + alpha) = 0,  theta(0) = 0, theta'(L) = 0
    q_D = (pi / (2 L))^2 G J / (e c a0)                       (mode theta ~ sin(pi y / 2 L))

With the vortex lattice (one chordwise box: bound vortex at c/4, control point at 3c/4, exact
2D lift slope a0 = 2 pi and centre of pressure c/4 for a flat plate) the only difference left is
the 3D induced downwash of the finite span (mirror image: full span b = 2 L). Lifting-line theory
gives an induced angle per local angle of O(c / b) for a loading whose spanwise scale is the span,
so q_VLM / q_D - 1 = O(c / b) > 0 (induced downwash lowers the lift, divergence comes later):
measured 6.2 % at b/c = 100, 3.4 % at 200, 1.9 % at 400, i.e. ~ 6-7 c/b: three times the elliptic
wing's 2/AR, as expected for a tip-loaded mode whose mirrored sine has a kink at the root (Fourier
coefficients ~ 1/n^2, so the induced-angle sum n A_n grows like log AR). Tolerances: b/c = 200
within 5 %, b/c = 400 within 2.5 %, both positive, and the error at 400 between 0.4 and 0.65 of
that at 200 (first order in c/b up to that logarithm).
"""
import numpy as np
import pytest

from aeroelastic_components.aerodynamics import solve_vlm
from aeroelastic_components.stability.static_aeroelastic import (StaticAeroelasticOperators, divergence_pressure,
                                                       lift_slope_ratio)
from aeroelastic_components.structures import AL2024
from tests.stability.static_aeroelastic_models import straight_wing

CHORD, E_OFFSET, GJ = 1.0, 0.1, 1.0e7


def lifting_line_q_div(semi_span, a0=2.0 * np.pi, n_terms=200, n_modes=30, n_quad=800):
    """Torsional divergence with Prandtl's lifting-line theory instead of strip theory (independent code).

    Full span b = 2 L (the mirror image), y = L cos(phi); symmetric circulation with odd harmonics
    Gamma = 2 b V sum A_n sin(n phi), local c_l = (4 b / c) sum A_n sin(n phi), and the monoplane
    equation at the collocation points phi_i = i pi / (2 N):
        sum_n A_n sin(n phi_i) (mu n + sin phi_i) = mu theta(phi_i) sin phi_i,   mu = a0 c / (4 b).
    Torsion by Galerkin on its own modes psi_m = sin(k_m y), k_m = (2m - 1) pi / (2 L):
        G J k_m^2 L / 2 b_m = q sum_k [int_0^L e c c_l[psi_k] psi_m dy] b_k,
    integrated by Gauss-Legendre in phi (dy = L sin phi dphi). q_D = 1 / largest real eigenvalue.
    Truncation: changing (n_terms, n_modes) from (100, 20) to (400, 40) moves q_D by < 1e-5.
    """
    L, c, e = semi_span, CHORD, E_OFFSET * CHORD
    b = 2.0 * L
    n = 2 * np.arange(n_terms) + 1
    phi_c = np.arange(1, n_terms + 1) * (np.pi / 2) / n_terms
    mu = a0 * c / (4.0 * b)
    lhs = np.sin(np.outer(phi_c, n)) * (mu * n[None, :] + np.sin(phi_c)[:, None])
    k = (2 * np.arange(1, n_modes + 1) - 1) * np.pi / (2.0 * L)
    A = np.linalg.solve(lhs, (mu * np.sin(phi_c))[:, None] * np.sin(np.outer(L * np.cos(phi_c), k)))
    xg, wg = np.polynomial.legendre.leggauss(n_quad)
    phq, wq = (xg + 1.0) * np.pi / 4.0, wg * np.pi / 4.0
    yq, dy = L * np.cos(phq), L * np.sin(phq) * wq
    cl = (4.0 * b / c) * np.sin(np.outer(phq, n)) @ A          # (n_quad, n_modes): c_l of each twist mode
    Q = (np.sin(np.outer(yq, k)) * (e * c * dy)[:, None]).T @ cl
    lam = np.linalg.eigvals(Q / (GJ * k ** 2 * L / 2.0)[:, None])
    # a classification, not an accuracy: LAPACK's real Schur form returns real eigenvalues with an
    # exactly zero imaginary part and complex pairs with O(|lambda|) ones; 1e-9 separates them
    lam = lam[np.abs(lam.imag) <= 1e-9 * np.abs(lam).max()].real
    return 1.0 / lam.max()


def strip_theory_q_div(semi_span, a0=2.0 * np.pi):
    e = E_OFFSET * CHORD
    return (np.pi / (2.0 * semi_span)) ** 2 * GJ / (e * CHORD * a0)


@pytest.fixture(scope="module")
def relative_errors():
    out = {}
    for aspect_ratio in (200, 400):
        L = aspect_ratio * CHORD / 2.0
        res = divergence_pressure(straight_wing(L, CHORD, E_OFFSET, GJ, n_span=int(L)), mach=0.0)
        assert res.method == "dense" and np.isfinite(res.q_div)
        out[aspect_ratio] = res.q_div / strip_theory_q_div(L) - 1.0
    return out


def test_torsional_divergence_tends_to_strip_theory(relative_errors):
    e200, e400 = relative_errors[200], relative_errors[400]
    assert 0.0 < e200 < 0.05
    assert 0.0 < e400 < 0.025
    assert 0.4 < e400 / e200 < 0.65


@pytest.mark.parametrize("n_span", [50, 100])
def test_torsional_divergence_equals_lifting_line_theory(n_span):
    """The 3D correction left over from strip theory (6.2 % at b/c = 100) is the induced downwash:
    Prandtl's lifting line (its first-order asymptote in c/b) predicts the vortex-lattice q_div to
    within 0.5 % at b/c = 100 with boxes of width c and c/2 (measured 1e-5 and 0.39 %: the narrower
    boxes resolve the finite-chord near field of the trailing legs, an O((c/b)) effect on the 6 %
    correction that halves at b/c = 200). Strip theory alone would be 6 % off."""
    L = 50.0
    q_vlm = divergence_pressure(straight_wing(L, CHORD, E_OFFSET, GJ, n_span=n_span), mach=0.0).q_div
    q_llt = lifting_line_q_div(L)
    assert abs(q_vlm / q_llt - 1.0) < 5e-3
    assert q_llt / strip_theory_q_div(L) - 1.0 > 0.05


def _root_spring_wing(n_span, semi_span=4.0, gj_root=1e3, gj_out=1e10):
    """Typical section on a 3D wing: AR 8 rectangular wing whose first beam element (length l1 = L / n)
    is soft in torsion (spring K_theta = G J_1 / l1) and the rest 1e7 times stiffer: it pitches rigidly."""
    d = straight_wing(semi_span, CHORD, E_OFFSET, gj_out, n_span=n_span)
    J = np.full(n_span, gj_out / AL2024.G)
    J[0] = gj_root / AL2024.G
    ones = np.ones(n_span)
    sec = dict(A=ones, I1=1e-2 * ones, I2=1e-2 * ones, I12=0.0 * ones, J=J, shear_area_1=np.inf * ones,
               shear_area_2=np.inf * ones)
    return d, sec, gj_root / (semi_span / n_span)


def test_typical_section_divergence_of_a_wing_on_a_root_torsion_spring():
    """Typical section (pitch spring K_theta about the elastic axis, rigid wing; plunge plays no part
    in static divergence): q_D = K_theta / m_theta, m_theta = d(aerodynamic moment about the elastic
    axis, nose up) / d(pitch) per unit q. m_theta comes from an independent rigid vortex-lattice solve
    (solve_vlm at alpha = 1 deg: pitching the flat jig = raising alpha, M / sin(alpha) exact).
    The model differs in one place: the root strip of boxes (width L / n) sits on the soft element
    and sees only part of the pitch, so q_model / q_D - 1 = O(1 / n) (1.15 % at n = 100, 0.58 % at 200).
    Richardson extrapolation 2 e(200) - e(100) removes it: |.| < 2e-4 (measured 5e-5; the outboard
    torsion compliance adds 2e-5)."""
    errs = []
    for n in (100, 200):
        d, sec, k_theta = _root_spring_wing(n)
        q_model = divergence_pressure(d, mach=0.0, sections=sec).q_div
        geo = d.folding_wing()
        x = geo.x_aero0()
        alpha = 1.0
        f = solve_vlm(geo.aero_layout, x, alpha, mach=0.0, symmetric=True, q=1.0)["f_aero"]
        x_ea = (0.25 + E_OFFSET) * CHORD
        m_theta = np.sum((x_ea - x[:, 0]) * f[:, 2]) / np.sin(np.radians(alpha))
        errs.append(q_model / (k_theta / m_theta) - 1.0)
    assert 0.0 < errs[1] < 1e-2 and 0.45 < errs[1] / errs[0] < 0.55
    assert abs(2.0 * errs[1] - errs[0]) < 2e-4


def test_divergence_mode_is_the_torsion_sine():
    """The mode on the beam: twist r_y(y) ~ sin(pi y / 2 L) (strip theory), bending absent.

    Tolerance 5e-2 on the shape (max abs difference at the nodes, mode normalised to 1 at the tip):
    the 3D lift loss near the tip (b/c = 100) bends the shape slightly. No in-plane motion (ux, uy,
    rz): at alpha = 0 the box forces are normal to the plane.
    """
    L = 50.0
    res = divergence_pressure(straight_wing(L, CHORD, E_OFFSET, GJ, n_span=50), mach=0.0)
    u = res.mode_shape.reshape(-1, 6)
    ry = u[:, 4] / u[-1, 4]
    y = np.linspace(0.0, L, u.shape[0])
    assert np.max(np.abs(ry - np.sin(np.pi * y / (2 * L)))) < 5e-2
    # the in-plane dofs are decoupled from bending-torsion: zero in exact arithmetic; the computed
    # eigenvector's round-off there is ~ u ||M|| / gap (the first torsion mode is well separated:
    # gap / ||M|| ~ 0.5), ~1e-15 of the mode; 1e-9 kept, far below a real coupling (>= 1e-3)
    assert np.max(np.abs(u[:, [0, 1, 5]])) < 1e-9 * np.max(np.abs(u[:, 4]))


def test_divergence_scales_with_torsion_stiffness_and_prandtl_glauert():
    """q_D ~ G J exactly (the aero is linear, K scales); q_D ~ beta = sqrt(1 - M^2) at high AR
    (a0 = 2 pi / beta) up to the Mach dependence of the 3D correction: by Goethert's rule the wing
    behaves as one of aspect ratio beta b / c, so with the ~6.5 c/b correction measured above
    q(M) / (beta q(0)) - 1 ~ 6.5 (c/b) (1/beta - 1) = 1.6 % at b/c = 100, M = 0.6: checked in (0, 2.5 %)."""
    L = 50.0
    q1 = divergence_pressure(straight_wing(L, CHORD, E_OFFSET, GJ, 50), mach=0.0).q_div
    q2 = divergence_pressure(straight_wing(L, CHORD, E_OFFSET, 3.0 * GJ, 50), mach=0.0).q_div
    q3 = divergence_pressure(straight_wing(L, CHORD, E_OFFSET, GJ, 50), mach=0.6).q_div
    assert abs(q2 / (3.0 * q1) - 1.0) < 1e-6
    assert 0.0 < q3 / (q1 * np.sqrt(1 - 0.36)) - 1.0 < 2.5e-2


def test_lift_slope_ratio_has_its_pole_at_the_divergence_pressure():
    """Elastic/rigid CL_alpha ratio r(q): for one dominant torsion mode r ~ 1 / (1 - q / q_D) near q_D,
    so (1 - q / q_D) r(q) tends to a finite nonzero residue and r grows monotonically below q_D.
    Checked: residues at q/q_D = 0.99, 0.999, 0.9999 agree to 2 % and lie in (0.3, 3)."""
    L = 50.0
    d = straight_wing(L, CHORD, E_OFFSET, GJ, 50)
    ops = StaticAeroelasticOperators(d, mach=0.0, alpha_deg=0.0)
    q_div = ops.divergence().q_div
    rigid = ops.lift_slope(None)
    ratios = [ops.lift_slope(f * q_div) / rigid for f in (0.25, 0.5, 0.75, 0.9)]
    assert np.all(np.diff(ratios) > 0) and ratios[0] > 1.0
    residues = [(1.0 - f) * ops.lift_slope(f * q_div) / rigid for f in (0.99, 0.999, 0.9999)]
    assert 0.3 < residues[-1] < 3.0
    assert abs(residues[0] / residues[-1] - 1.0) < 2e-2 and abs(residues[1] / residues[-1] - 1.0) < 2e-3
    # beyond divergence the static response reverses sign (the linear solution exists but is unstable)
    assert ops.lift_slope(1.01 * q_div) < 0.0
    # and the function matches the operator method
    r = lift_slope_ratio(d, 0.5 * q_div, mach=0.0)
    assert abs(r.ratio / ratios[1] - 1.0) < 1e-12      # the same operators and solves: exact by construction


def test_sweep_forward_lowers_and_sweep_back_removes_divergence():
    """Bending-torsion coupling of a swept wing (Bisplinghoff, Ashley & Halfman sec. 8-3; Diederich &
    Budiansky 1948): the upward bending of a forward-swept wing raises the streamwise incidence (wash-in)
    and lowers q_div steeply; sweep-back washes out, and with E I / G J = 2 already 10 deg removes
    the divergence of the fundamental mode (no real positive eigenvalue: q_div > 1e3 q_div(0))."""
    from dataclasses import replace
    q = {}
    for sweep in (-20.0, -10.0, 0.0, 10.0):
        d = straight_wing(10.0, 1.0, 0.1, 1e6, n_span=40, chordwise_boxes=2, bending_i=2e6 / AL2024.E)
        d = replace(d, wing=replace(d.wing, le_sweep_deg=sweep))
        q[sweep] = divergence_pressure(d, mach=0.0).q_div
    assert q[-20.0] < 0.7 * q[-10.0] and q[-10.0] < 0.5 * q[0.0]
    assert q[10.0] > 1e3 * q[0.0]
