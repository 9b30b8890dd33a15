"""Vortex lattice against theory and published numbers (kernel level, no OpenMDAO).

CL_alpha is taken from a 1 deg solution: in the normal-force formulation the normal force is
linear in sin(alpha) and CL = CN cos(alpha), so CL_alpha = CL / (sin a cos a).
"""
import functools

import numpy as np
import pytest

from aeroelastic_components.aerodynamics.lattice import solve_vlm
from tests.aerodynamics.aero_test_meshes import wing_and_winglet, mirrored_full_span, elliptic_wing
from aeroelastic_components.common.layout import AeroLayout, AeroSurface
from tests.tolerances import assert_within, gamma, vlm_gamma_bound

A1 = np.deg2rad(1.0)


def cl_alpha(layout, x, mach=0.0, **kw):
    r = solve_vlm(layout, x, 1.0, mach=mach, **kw)
    return r["CL"] / (np.sin(A1) * np.cos(A1)), r


def rect(ar, n_chord, n_span, kind="uniform"):
    lay, x, _, _ = wing_and_winglet(span=ar / 2.0, n_chord=n_chord, n_span=n_span, winglet=False, span_kind=kind)
    return lay, x


def lift_bound(r, d_gamma, alpha_deg):
    """Bound on |CL error| of solve_vlm's result r from |dGamma| (its circulation's bound): each box
    force 2 q Gamma w n carries its relative dGamma and a few roundings, their sum gamma_n of the
    terms' size."""
    a = np.deg2rad(alpha_deg)
    terms = np.abs(r["f_box"] @ np.array([-np.sin(a), 0.0, np.cos(a)]))
    rel = d_gamma / np.abs(r["gamma"]) + gamma(8)
    return (terms @ rel + gamma(terms.size) * terms.sum()) * abs(r["CL"] / r["lift"])


def glauert_lifting_line(ar, n=200):
    """Prandtl lifting line for an untwisted rectangular wing (chord 1, a0 = 2 pi), Glauert's series
    Gamma = 2 b V sum A_n sin(n theta), n odd, collocated at n points of the half span.
    Returns (CL_alpha, e) with CL_alpha = pi AR A_1 and e = 1 / (1 + sum n (A_n / A_1)^2)."""
    th = np.linspace(0.0, np.pi / 2.0, n + 1)[1:]
    k = 2 * np.arange(n) + 1
    mu = 2.0 * np.pi / (4.0 * ar)
    m = np.sin(np.outer(th, k)) * (mu * k[None, :] + np.sin(th)[:, None])
    a = np.linalg.solve(m, mu * np.sin(th))
    return np.pi * ar * a[0], 1.0 / (1.0 + np.sum(k[1:] * (a[1:] / a[0]) ** 2))


def test_bertin_cummings_swept_wing_example():
    """Bertin & Cummings, Aerodynamics for Engineers, VLM example: 45 deg swept (quarter chord), taper 1,
    AR 5, half wing in 4 spanwise horseshoes (1 chordwise), mirror image. Published: CL = 0.0601 alpha
    (alpha in deg), i.e. CL_alpha = 0.0601 /deg. Same lattice here; within 1 %."""
    lay, x, _, _ = wing_and_winglet(span=2.5, c_root=1.0, c_tip=1.0, sweep_le_deg=45.0, n_chord=1, n_span=4,
                                    winglet=False)
    cla, _ = cl_alpha(lay, x)
    per_deg = cla * np.pi / 180.0
    assert abs(per_deg / 0.0601 - 1.0) < 0.01, per_deg


def circular_wing(nc, ns):
    """Circular planform of radius 1 (AR = 4 / pi), sine spacing spanwise, uniform chordwise."""
    y = np.sin(np.linspace(0.0, np.pi / 2.0, ns + 1))
    h = np.sqrt(np.maximum(1.0 - y ** 2, 0.0))
    h[-1] = 1e-3                                   # tip chord -> 0: keep the boxes finite
    g = np.zeros((nc + 1, ns + 1, 3))
    g[..., 0] = -h[None, :] + 2.0 * h[None, :] * np.linspace(0.0, 1.0, nc + 1)[:, None]
    g[..., 1] = y[None, :]
    return AeroLayout((AeroSurface("wing", nc, ns),)), g.reshape(-1, 3)


def test_circular_wing_matches_exact_lifting_surface_theory():
    """Circular wing: exact lifting-surface solution (Kinner 1937) CL_alpha = 1.790 /rad (Helmbold gives
    1.830). VLM on 8 x 20 and 16 x 40 lattices, first-order Richardson extrapolation 2 f(h/2) - f(h),
    within 0.5 %; the finer lattice alone within 1.5 %. s_ref = pi / 2 (exact half area)."""
    c1 = cl_alpha(*circular_wing(8, 20), s_ref=np.pi / 2.0)[0]
    c2 = cl_alpha(*circular_wing(16, 40), s_ref=np.pi / 2.0)[0]
    assert abs(c2 / 1.790 - 1.0) < 0.015, c2
    assert abs((2.0 * c2 - c1) / 1.790 - 1.0) < 0.005, (c1, c2)


def test_cl_alpha_converges_with_mesh_refinement():
    """Spanwise refinement of a rectangular AR 6 wing: successive changes shrink (first order in 1/n)."""
    vals = [cl_alpha(*rect(6.0, 2, n))[0] for n in (10, 20, 40)]
    d1, d2 = vals[0] - vals[1], vals[1] - vals[2]
    assert abs(d2) < 0.6 * abs(d1), vals


@pytest.mark.parametrize("ar", [50.0])
def test_high_aspect_ratio_matches_lifting_line(ar):
    """AR 50 rectangular: VLM CL_alpha within 2 % of Prandtl's lifting line (Glauert series, above)."""
    cla, _ = cl_alpha(*rect(ar, 2, 100, "cosine"))
    ll, _ = glauert_lifting_line(ar)
    assert abs(cla / ll - 1.0) < 0.02, (cla, ll)


def test_very_high_aspect_ratio_approaches_two_pi():
    """AR 500: CL_alpha -> 2 pi (thin aerofoil) within 2 % (lifting line: 2 pi / (1 + 2 (1 + tau) / AR))."""
    cla, _ = cl_alpha(*rect(500.0, 1, 100, "cosine"))
    assert abs(cla / (2.0 * np.pi) - 1.0) < 0.02, cla


def helmbold(ar):
    """Helmbold's lift slope (1/rad) of an elliptic wing, a0 = 2 pi: 2 pi A / (2 + sqrt(A^2 + 4));
    exact in the lifting-line (A -> inf: 2 pi A / (A + 2)) and slender-wing (A -> 0: pi A / 2) limits."""
    return 2.0 * np.pi * ar / (2.0 + np.sqrt(ar * ar + 4.0))


@functools.lru_cache(maxsize=None)
def elliptic_cl_alpha(ar, n_chord, n_span, chord_line=0.25):
    """(CL_alpha, solve_vlm result) of the elliptic half wing, s_ref = exact half area; cached (read only)."""
    lay, x, s_half = elliptic_wing(ar, n_chord, n_span, chord_line)
    return cl_alpha(lay, x, s_ref=s_half)


# Issue 3 asked for rectangular wings within 2 % of Helmbold / lifting line at AR 4-12. That former
# (xfail) test is removed: Helmbold's formula is an elliptic-wing formula and Prandtl's lifting line
# over-predicts rectangular wings at moderate AR; the converged lattice lies 5-7 % below it there
# (AR 4: 3.61 vs 3.88, AR 8: 4.58 vs 4.91), confirmed by an independent planar VLM (AR 8: 4.60 at
# 8 x 160 cosine). No exact published lifting-surface value for a rectangular wing is quoted here, so the
# rectangular wing is covered by the convergence test above and the high-AR lifting-line limits.
#
# Elliptic wings (below) converge first order in 1/n_span to (Richardson, chordwise-converged, straight
# quarter-chord line): AR 4: 3.734, 6: 4.393, 8: 4.792, 12: 5.244, 20: 5.644, 50: 6.026, i.e. 3.8, 3.0,
# 2.3, 1.5, 0.75, 0.18 % below Helmbold (straight mid-chord line: 3.5, 2.8, 2.2, 1.4, 0.7, 0.17 %). The gap
# is the error of Helmbold's interpolation between its two exact limits, not a lattice error: on the
# circular wing (the elliptic wing of AR 4 / pi with a straight mid-chord line) the same lattice
# reproduces Kinner's exact lifting-surface value 1.790 to 0.05 % while Helmbold gives 1.830 (+2.2 %).
# So the 2 % Helmbold match is asserted where Helmbold's error is below 2 % (AR >= 12), and at
# AR 4-8 the elliptic wing is checked for convergence, for lying below Helmbold and for e -> 1.

@pytest.mark.parametrize("ar", [4.0, 6.0, 8.0, 12.0])
def test_elliptic_wing_cl_alpha_converges_with_mesh_refinement(ar):
    """Elliptic wing, straight quarter-chord line, half-cosine spanwise stations: chordwise converged
    (4 -> 8 boxes changes CL_alpha by < 0.05 %), spanwise first order (successive differences for
    n_span 40 -> 80 -> 160 shrink by a factor 0.4-0.6), and the Richardson value 2 f(160) - f(80) lies
    below Helmbold's 2 pi A / (2 + sqrt(A^2 + 4)), as the exact circular-wing value does (see the comment
    above), by less than 4 % (a sanity bracket, not a theory value)."""
    v = [elliptic_cl_alpha(ar, 4, n)[0] for n in (40, 80, 160)]
    v8 = elliptic_cl_alpha(ar, 8, 40)[0]
    rich = 2.0 * v[2] - v[1]
    h = helmbold(ar)
    print(f"elliptic AR {ar:g}: CL_alpha 4x40 {v[0]:.4f}, 8x40 {v8:.4f}, 4x80 {v[1]:.4f}, 4x160 {v[2]:.4f}, "
          f"Richardson {rich:.4f}, Helmbold {h:.4f} ({100.0 * (rich / h - 1.0):+.2f} %)")
    assert abs(v8 / v[0] - 1.0) < 5e-4, (v[0], v8)
    ratio = (v[1] - v[2]) / (v[0] - v[1])
    assert 0.4 < ratio < 0.6, (v, ratio)
    assert 0.96 < rich / h < 1.0, (rich, h)


@pytest.mark.parametrize("ar", [12.0, 20.0, 50.0])
def test_elliptic_wing_within_two_percent_of_helmbold(ar):
    """Elliptic wing (straight quarter-chord line) at AR 12, 20, 50: Richardson-extrapolated CL_alpha
    2 f(4 x 160) - f(4 x 80) within 2 % of Helmbold, CL_alpha = 2 pi A / (2 + sqrt(A^2 + 4))."""
    c1 = elliptic_cl_alpha(ar, 4, 80)[0]
    c2 = elliptic_cl_alpha(ar, 4, 160)[0]
    rich, h = 2.0 * c2 - c1, helmbold(ar)
    print(f"elliptic AR {ar:g}: 4x80 {c1:.4f}, 4x160 {c2:.4f}, Richardson {rich:.4f}, Helmbold {h:.4f} "
          f"({100.0 * (rich / h - 1.0):+.2f} %)")
    assert abs(rich / h - 1.0) < 0.02, (rich, h)


def test_elliptic_wing_gap_to_helmbold_closes_with_aspect_ratio():
    """Helmbold is exact as A -> inf: the relative gap |VLM / Helmbold - 1| (4 x 80 lattice) decreases
    monotonically over AR 4, 8, 12, 20, 50 and is < 0.5 % at AR 50."""
    gaps = [abs(elliptic_cl_alpha(ar, 4, 80)[0] / helmbold(ar) - 1.0) for ar in (4.0, 8.0, 12.0, 20.0, 50.0)]
    print("elliptic |VLM / Helmbold - 1| at AR 4, 8, 12, 20, 50:", np.round(gaps, 4))
    assert np.all(np.diff(gaps) < 0.0) and gaps[-1] < 0.005, gaps


@pytest.mark.parametrize("ar", [4.0, 8.0])
def test_elliptic_wing_span_efficiency_tends_to_one(ar):
    """Elliptic planform, flat: lifting-line theory gives elliptic loading, e = 1, and e <= 1 for any
    planar wing (Munk). Trefftz-plane e = CL^2 / (pi AR CDi) on 4 x 80 and 4 x 160 (it converges first
    order from above); Richardson 2 e(160) - e(80) within [0.99, 1.002] (0.2 % extrapolation error)."""
    e = []
    for n in (80, 160):
        _, r = elliptic_cl_alpha(ar, 4, n)
        e.append(r["CL"] ** 2 / (np.pi * ar * r["CDi"]))
    rich = 2.0 * e[1] - e[0]
    print(f"elliptic AR {ar:g}: e 4x80 {e[0]:.5f}, 4x160 {e[1]:.5f}, Richardson {rich:.5f}")
    assert 0.99 <= rich <= 1.002, (e, rich)


@pytest.mark.parametrize("ar", [4.0, 6.0, 8.0])
def test_induced_drag_efficiency_of_rectangular_wing(ar):
    """CDi = CL^2 / (pi AR e), e in [0.95, 1.0] for an untwisted rectangular wing on a fine mesh
    (lifting line gives e = 0.97 / 0.95 / 0.94 at AR 4 / 6 / 8)."""
    _, r = cl_alpha(*rect(ar, 4, 80))
    e = r["CL"] ** 2 / (np.pi * ar * r["CDi"])
    assert 0.95 <= e <= 1.0, e


def test_goethert_rule_identity():
    """Mach M on a flat swept tapered wing == incompressible on the wing with x stretched by 1/beta,
    CL(M) = CL_inc(stretched, S' = S / beta) / beta (Goethert rule; exact for flat boxes), to 1e-12."""
    lay, x, _, _ = wing_and_winglet(span=3.0, c_root=1.2, c_tip=0.5, sweep_le_deg=30.0, n_chord=3, n_span=10,
                                    winglet=False)
    m = 0.6
    beta = np.sqrt(1.0 - m * m)
    xs = x.copy()
    xs[:, 0] /= beta
    r_m = solve_vlm(lay, x, 2.0, mach=m)
    r_s = solve_vlm(lay, xs, 2.0, mach=0.0)
    # two systems equal in exact arithmetic: each circulation to its solve's first-order bound
    # |A^-1|(|dA||Gamma| + ...) (tests/tolerances.py), and CL through the box-force sum
    dg_m, dg_s = vlm_gamma_bound(r_m), vlm_gamma_bound(r_s)
    assert_within(r_m["gamma"], r_s["gamma"], dg_m + dg_s, "Gamma")
    assert_within(r_m["CL"], r_s["CL"] / beta, lift_bound(r_m, dg_m, 2.0) + lift_bound(r_s, dg_s, 2.0) / beta, "CL")


def test_prandtl_glauert_high_and_low_aspect_ratio():
    """CL(M 0.4) / CL(M 0) -> 1 / beta = 1.091 for AR 200 (within 1 %); for AR 1 the Goethert rule
    predicts almost no Mach effect (slender wing: CL_alpha = pi AR / 2): ratio in (1, 1 + 0.3 (1/beta - 1))."""
    beta = np.sqrt(1.0 - 0.4 ** 2)
    hi = [cl_alpha(*rect(200.0, 1, 60, "cosine"), mach=m)[0] for m in (0.0, 0.4)]
    assert abs(hi[1] / hi[0] * beta - 1.0) < 0.01, hi[1] / hi[0]
    lo = [cl_alpha(*rect(1.0, 6, 12), mach=m)[0] for m in (0.0, 0.4)]
    ratio = lo[1] / lo[0]
    assert 1.0 < ratio < 1.0 + 0.3 * (1.0 / beta - 1.0), ratio


@pytest.mark.parametrize("cant", [0.0, 30.0, 45.0, 90.0, 120.0])
def test_half_model_equals_full_span(cant):
    """Mirror image in y = 0 == explicit full span (port copies with y -> -y, normals flip n_y only),
    wing with 5 deg dihedral + swept, tapered winglet at the cant: circulation, box forces, CL, CDi to 1e-10."""
    lay, x, _, _ = wing_and_winglet(span=3.0, c_root=1.2, c_tip=0.7, sweep_le_deg=15.0, n_chord=3, n_span=6,
                                    winglet_span=0.8, winglet_c_tip=0.4, winglet_sweep_deg=25.0, nw_span=3,
                                    cant_deg=cant, dihedral_deg=5.0)
    half = solve_vlm(lay, x, 4.0, mach=0.4, symmetric=True, s_ref=1.0)
    lay_f, x_f = mirrored_full_span(lay, x)
    full = solve_vlm(lay_f, x_f, 4.0, mach=0.4, symmetric=False, s_ref=2.0)
    n = lay.n_boxes
    # two systems equal in exact arithmetic: each circulation to its solve's first-order bound
    # (tests/tolerances.py); the box forces 2 q Gamma w n carry it pointwise (+ a few roundings)
    dg_f, dg_h = vlm_gamma_bound(full), vlm_gamma_bound(half)
    dg = dg_f[n:] + dg_h
    assert_within(full["gamma"][n:], half["gamma"], dg, "Gamma")
    df = np.abs(half["f_box"]) * (dg / np.abs(half["gamma"]) + 2 * gamma(6))[:, None]
    assert_within(full["f_box"][n:], half["f_box"], df, "f_box")
    port = full["f_box"][:n].copy()
    dfp = np.abs(port) * (dg_f[:n] / np.abs(full["gamma"][:n]) + gamma(6))[:, None]
    sums = dfp.sum(0) + df.sum(0) + gamma(n) * (np.abs(port).sum(0) + np.abs(half["f_box"]).sum(0))
    assert_within(np.sum(port, 0) * [1, -1, 1], np.sum(half["f_box"], 0), sums, "sum of f_box")
    assert_within(full["CL"], half["CL"], lift_bound(full, dg_f, 4.0) + lift_bound(half, dg_h, 4.0), "CL")
    # CDi is quadratic in Gamma: twice the largest relative circulation error, plus the Trefftz sum's
    # gamma_4n (its terms are the same sign on a loaded wing, no cancellation)
    rel = 2 * max(np.max(dg_f / np.abs(full["gamma"])), np.max(dg_h / np.abs(half["gamma"]))) + gamma(8 * n)
    assert_within(full["CDi"], half["CDi"], rel * abs(half["CDi"]), "CDi")


def test_winglet_at_zero_cant_equals_extended_flat_wing():
    """Wing + winglet at cant 0 == one flat wing with the same corner points, to 1e-10."""
    lay, x, _, _ = wing_and_winglet(span=3.0, c_root=1.2, c_tip=0.7, sweep_le_deg=15.0, n_chord=3, n_span=6,
                                    winglet_span=0.8, winglet_c_tip=0.4, winglet_sweep_deg=25.0, nw_span=3,
                                    cant_deg=0.0)
    gw, gl = lay.grid(x, "wing"), lay.grid(x, "winglet")
    ext = np.concatenate([gw, gl[:, 1:]], axis=1)
    lay_e = AeroLayout((AeroSurface("wing", 3, 9),))
    a = solve_vlm(lay, x, 3.0, mach=0.3, s_ref=2.5)
    b = solve_vlm(lay_e, ext.reshape(-1, 3), 3.0, mach=0.3, s_ref=2.5)
    # two systems equal in exact arithmetic (the same boxes in another order): each circulation to
    # its solve's first-order bound (tests/tolerances.py)
    def by_station(v):
        return np.concatenate([v[:18].reshape(3, 6), v[18:].reshape(3, 3)], axis=1)
    dg_a, dg_b = vlm_gamma_bound(a), vlm_gamma_bound(b)
    ga = by_station(a["gamma"])
    dg = by_station(dg_a) + dg_b.reshape(3, 9)
    assert_within(b["gamma"].reshape(3, 9), ga, dg, "Gamma")
    fa_w = a["f_aero"][:28].reshape(4, 7, 3)
    fa_l = a["f_aero"][28:].reshape(4, 4, 3)
    merged = np.concatenate([fa_w, fa_l[:, 1:]], axis=1)
    merged[:, 6] += fa_l[:, 0]
    # nodal forces: each a sum of <= 4 boxes' 2 q Gamma w n weights, carrying the largest relative
    # circulation error among them (bounded by the largest overall) plus a few roundings
    rel = np.max(dg / np.abs(ga)) + gamma(12)
    assert_within(b["f_aero"].reshape(4, 10, 3), merged, 2 * rel * np.abs(merged), "f_aero")
    assert_within(b["CL"], a["CL"], lift_bound(a, dg_a, 3.0) + lift_bound(b, dg_b, 3.0), "CL")
    assert_within(b["CDi"], a["CDi"], (2 * 2 * np.max(dg / np.abs(ga)) + gamma(8 * 27)) * abs(a["CDi"]), "CDi")


def test_forces_scale_with_q_and_normal_force_with_sin_alpha():
    """f_aero is proportional to q (exact); on a flat wing Gamma and the normal force scale with sin(alpha)
    and CL = CN cos(alpha), so CL / (sin a cos a) is the same at 1, 4 and 8 deg (1e-12)."""
    lay, x, _, _ = wing_and_winglet(span=3.0, c_tip=0.6, sweep_le_deg=20.0, n_chord=3, n_span=8, winglet=False)
    r1 = solve_vlm(lay, x, 4.0, q=1.0)
    r2 = solve_vlm(lay, x, 4.0, q=2500.0)
    # the same Gamma; q multiplies G Gamma once on each side: one rounding a side, 2 u
    np.testing.assert_allclose(r2["f_aero"], 2500.0 * r1["f_aero"], rtol=2 * gamma(1), atol=0)
    # Gamma(alpha) = sin(alpha) Gamma(90 deg) in exact arithmetic; each solve to its first-order bound
    # (tests/tolerances.py), CL through the box-force sum
    rs = {a: solve_vlm(lay, x, a) for a in (1.0, 4.0, 8.0)}
    sc = {a: np.sin(np.deg2rad(a)) * np.cos(np.deg2rad(a)) for a in rs}
    k = {a: rs[a]["CL"] / sc[a] for a in rs}
    dk = {a: lift_bound(rs[a], vlm_gamma_bound(rs[a]), a) / sc[a] + gamma(4) * abs(k[a]) for a in rs}
    for a in (4.0, 8.0):
        assert_within(k[a], k[1.0], dk[a] + dk[1.0], f"CL / (sin cos) at {a} deg")
    sn = {a: np.sin(np.deg2rad(a)) for a in (1.0, 8.0)}
    assert_within(rs[8.0]["gamma"] / sn[8.0], rs[1.0]["gamma"] / sn[1.0],
                  vlm_gamma_bound(rs[8.0]) / sn[8.0] + vlm_gamma_bound(rs[1.0]) / sn[1.0]
                  + gamma(2) * np.abs(rs[1.0]["gamma"] / sn[1.0]), "Gamma / sin(alpha)")


def test_vertical_winglet_on_flat_wing_at_zero_alpha_gives_no_lift():
    """Flat wing + 90 deg winglet at alpha 0: no normalwash anywhere, so no lift and no winglet force."""
    lay, x, _, _ = wing_and_winglet(span=3.0, n_chord=3, n_span=6, nw_span=3, cant_deg=90.0)
    r = solve_vlm(lay, x, 0.0, mach=0.4)
    # w0 = -n_x is zero up to the round-off of the normals (unit vectors from cross products of O(1)
    # diagonals: gamma_10); Gamma <= |A^-1| |w0|, f = 2 q Gamma w n
    g_max = np.abs(np.linalg.inv(r["aic"])).sum(1).max() * gamma(10)
    f_max = 2.0 * r["geom"].width.max() * g_max
    assert np.abs(r["f_box"]).max() <= f_max and abs(r["lift"]) <= r["f_box"].shape[0] * f_max


def test_nodal_forces_preserve_box_force_and_moment():
    """Sum and moment about an arbitrary point of f_aero == those of the box forces at the force points."""
    lay, x, _, _ = wing_and_winglet(span=3.0, c_tip=0.6, sweep_le_deg=20.0, n_chord=3, n_span=6, nw_span=3,
                                    cant_deg=60.0, dihedral_deg=4.0)
    r = solve_vlm(lay, x, 5.0, q=1000.0)
    ref = np.array([0.7, -0.3, 0.2])
    fb, fp = r["f_box"], r["geom"].force
    # the corner weights sum to 1 exactly and the force points are their bilinear images: equal in
    # exact arithmetic; the sums of n terms carry gamma_n of their terms' size (plus the few roundings
    # of each term and of the force point)
    n = fb.shape[0]
    assert_within(r["f_aero"].sum(0), fb.sum(0), gamma(4 * n + 8) * 2 * np.abs(fb).sum(0), "force")
    arm = np.linalg.norm(fp - ref, axis=1).max() + np.linalg.norm(x - ref, axis=1).max()
    assert_within(np.cross(x - ref, r["f_aero"]).sum(0), np.cross(fp - ref, fb).sum(0),
                  gamma(4 * n + 16) * 2 * arm * np.linalg.norm(fb, axis=1).sum(), "moment")


def test_trefftz_drag_of_prescribed_elliptic_circulation():
    """Trefftz-plane drag of an elliptic circulation Gamma = G0 sqrt(1 - (y/s)^2) (per unit V): uniform
    Trefftz downwash G0 / (2 s) (twice the lifting-line value), D / q = int Gamma w_T dy = pi G0^2 / 8 on the
    half span (= CL^2 / (pi AR) S). Half-model sum with the mirror image, 1 x 200 cosine lattice: within 0.5 %."""
    from aeroelastic_components.aerodynamics.lattice import trefftz_drag_area
    from aeroelastic_components.aerodynamics.box_geometry import box_geometry, box_corner_indices
    lay, x, _, _ = wing_and_winglet(span=2.0, n_chord=1, n_span=200, winglet=False, span_kind="full_cosine")
    g = box_geometry(x, box_corner_indices(lay))
    ym = 0.5 * (g.a[:, 1] + g.b[:, 1])
    gamma = 0.3 * np.sqrt(1.0 - (ym / 2.0) ** 2)
    d = trefftz_drag_area(g, gamma, symmetric=True)
    assert abs(d / (np.pi * 0.3 ** 2 / 8.0) - 1.0) < 0.005, d / (np.pi * 0.3 ** 2 / 8.0)
