"""Trailing legs along the boxes, the wake direction and the Kutta-Joukowski loads (issue 22).

Kernels against their numpy twin and complex step; the Nastran options unchanged on flat untwisted
boxes; check_partials (complex step) of the components with the new options; near-field against
Trefftz-plane induced drag; the lift change of an in-plane yaw field as the boxes are refined.
"""
import numpy as np
import openmdao.api as om
import pytest
from scipy.optimize import brentq

from aeroelastic_components.aerodynamics import VortexLatticeAnalysis
from aeroelastic_components.aerodynamics import trailing_legs as tl
from aeroelastic_components.aerodynamics import trailing_leg_kernels as tk
from aeroelastic_components.aerodynamics import vortex_kernels as vk
from aeroelastic_components.aerodynamics.box_geometry import box_corner_indices, box_geometry
from aeroelastic_components.aerodynamics.lattice import solve_vlm
from aeroelastic_components.aerodynamics.reference_kernels import leg_velocities_reference
from aeroelastic_components.common.layout import AeroLayout, AeroSurface
from tests.aerodynamics.aero_test_meshes import elliptic_wing, wing_and_winglet
from tests.aerodynamics.test_aero_components import smooth_u
from tests.tolerances import gamma

MACH = 0.4
SIGMA = 1.0 / np.sqrt(1.0 - MACH ** 2)


def _distorted_mesh(cant=45.0):
    """3 x 4 swept tapered twisted wing + 3 x 2 winglet, corners moved by up to 1 % of the chord (yawed,
    sheared, warped boxes: side edges off the stream)."""
    lay, x, _, _ = wing_and_winglet(n_chord=3, n_span=4, nw_span=2, sweep_le_deg=20.0, cant_deg=cant,
                                    twist_tip_deg=3.0, c_tip=0.6)
    return lay, x + 0.01 * np.random.default_rng(0).standard_normal(x.shape)


# an AIC entry sums <= 2 (n_chord + 2) filaments (and as many images), each ~50 flops, each at most
# ~ max|A| n_chord in size (the tails of a and b cancel for distant boxes): gamma(50 * 4 (3 + 2) * 3)
# ~ 3e-13 of max|A|; 1e-12 is above that, a wrong filament is ~1e-2 of max|A|
AIC_RTOL = 1e-12
assert gamma(50 * 4 * 5 * 3) < AIC_RTOL


# the y = 0 image's circulation sign: symmetric half model, full span, antisymmetric half model
IMAGES = [True, False, -1.0]


@pytest.mark.parametrize("legs", tl.LEGS)
@pytest.mark.parametrize("wake", tl.WAKES)
@pytest.mark.parametrize("symmetric", IMAGES)
def test_leg_aic_matches_the_numpy_reference(legs, wake, symmetric):
    lay, x = _distorted_mesh()
    g = box_geometry(x, box_corner_indices(lay))
    nd = tl.trailing_nodes(lay, legs)
    e = tl.stretched_direction(tl.wake_direction(wake, 6.0)[0], SIGMA)[0]
    A = tk.leg_aic_matrix(g.control, g.normal, nd.points(x), nd.next, nd.box_a, nd.box_b, e, SIGMA, symmetric)
    V = leg_velocities_reference(g.control, nd.points(x), nd.next, nd.box_a, nd.box_b, e, SIGMA, symmetric)
    ref = np.einsum("jkd,jd->jk", V, g.normal)
    assert np.max(np.abs(A - ref)) <= AIC_RTOL * np.max(np.abs(ref))


def test_straight_legs_along_x_are_the_horseshoe_kernel_and_equal_legs_along_streamwise_boxes():
    # flat, swept, tapered, untwisted wing (side edges along +x) and a winglet folded about a streamwise
    # line (its side edges along +x too): a leg along the edges to the trailing edge then +x is the same
    # line as the straight +x leg, split into collinear segments: equal to round-off (AIC_RTOL)
    lay, x, _, _ = wing_and_winglet(n_chord=4, n_span=6, nw_span=3, sweep_le_deg=25.0, c_tip=0.5, cant_deg=60.0)
    g = box_geometry(x, box_corner_indices(lay))
    old = vk.aic_matrix(g.control, g.normal, g.a, g.b, SIGMA, True)
    e = np.array([1.0, 0.0, 0.0])
    for legs in tl.LEGS:
        nd = tl.trailing_nodes(lay, legs)
        A = tk.leg_aic_matrix(g.control, g.normal, nd.points(x), nd.next, nd.box_a, nd.box_b, e, SIGMA, True)
        assert np.max(np.abs(A - old)) <= AIC_RTOL * np.max(np.abs(old)), legs


@pytest.mark.parametrize("legs", tl.LEGS)
@pytest.mark.parametrize("symmetric", IMAGES)
def test_leg_derivative_kernel_matches_complex_step(legs, symmetric):
    """d R / d (corners through the vortices, receiving point, normal, sigma, wake direction) of
    R_j = n_j . sum_k v_k(C_j) Gamma_k against complex step of the numpy twin (exact to round-off):
    1e-12 of each block's largest entry (sums of ~1e2 terms, reassociated: ~1e-14)."""
    lay, x = _distorted_mesh()
    cor = box_corner_indices(lay)
    rng = np.random.default_rng(1)
    gam = rng.standard_normal(lay.n_boxes)
    nrm = rng.standard_normal((lay.n_boxes, 3))
    nd = tl.trailing_nodes(lay, legs)
    g = box_geometry(x, cor)
    e = tl.stretched_direction(tl.wake_direction("free_stream", 6.0)[0], SIGMA)[0]

    def R(xx=x, cp=g.control, n=nrm, ee=e, sigma=SIGMA):
        V = leg_velocities_reference(cp, nd.points(xx), nd.next, nd.box_a, nd.box_b, ee, sigma, symmetric)
        return np.einsum("jkd,jd->j", V * gam[None, :, None], n)

    jac, gcp, gn, dsig, ge = tk.leg_aic_gamma_derivatives(
        g.control, nrm, nd.points(x), nd.next, nd.box_a, nd.box_b, e, gam, tl.node_weights(nd, gam), SIGMA,
        symmetric, nd.corners, nd.weights, lay.n_points)
    h = 1e-30
    checks = {"vortex corners": (jac, np.stack([R(xx=_bump_one(x, i, h)).imag / h for i in range(x.size)], axis=1)),
              "receiving point": (gcp, np.stack([R(cp=_bump(g.control, d, h)).imag / h for d in range(3)], axis=1)),
              "normal": (gn, np.stack([R(n=_bump(nrm, d, h)).imag / h for d in range(3)], axis=1)),
              "wake direction": (ge, np.stack([R(ee=e + 1j * h * np.eye(3)[d]).imag / h for d in range(3)], axis=1)),
              "sigma": (dsig, R(sigma=SIGMA + 1j * h).imag / h)}
    for name, (analytic, ref) in checks.items():
        assert np.max(np.abs(analytic - ref)) <= 1e-12 * np.max(np.abs(ref)), name


def _bump_one(arr, i, h):
    """arr with i h added to its flat entry i."""
    z = arr.astype(complex).ravel()
    z[i] += 1j * h
    return z.reshape(arr.shape)


def _bump(arr, d, h):
    """arr (n, 3) with i h added to column d of every row (the rows' derivatives are independent)."""
    z = arr.astype(complex)
    z[:, d] += 1j * h
    return z


@pytest.mark.parametrize("coupling", ["linear", "nonlinear"])
def test_check_partials_complex_step_with_the_new_options(coupling):
    """All components of the group with legs along the boxes, a free-stream wake (the solver's alpha
    partial) and Kutta-Joukowski loads, on a 3 x 4 twisted wing + 3 x 2 winglet with a smooth
    displacement that yaws and shears the boxes (nonlinear): the bound and its reason as
    test_aero_components.test_check_partials_complex_step."""
    lay, x, h, a = wing_and_winglet(n_chord=3, n_span=4, nw_span=2, sweep_le_deg=20.0, cant_deg=45.0,
                                    twist_tip_deg=3.0, c_tip=0.6, dihedral_deg=5.0)
    p = om.Problem(reports=False)
    p.model.add_subsystem("aero", VortexLatticeAnalysis(layout=lay, coupling=coupling, legs="boxes",
                                                        wake="free_stream", force="kutta_joukowski"), promotes=["*"])
    p.setup(force_alloc_complex=True)
    for name, val in (("x_aero0", x), ("u_aero", smooth_u(x, 0.05)), ("alpha", 4.0), ("mach", MACH), ("q", 5000.0),
                      ("hinge_point", h), ("hinge_axis", a), ("moment_ref", [0.3, 0.0, 0.0])):
        p.set_val(name, val)
    p.run_model()
    data = p.check_partials(method="cs", compact_print=True, out_stream=None)
    worst = 0.0
    for comp in data.values():
        for v in comp.values():
            if v.get("J_fwd") is not None:
                worst = max(worst, np.linalg.norm(v["J_fwd"] - v["J_fd"]) / max(np.linalg.norm(v["J_fd"]), 1e-6))
    assert worst <= 1e-6, worst
    assert np.linalg.norm(data["aero.loads"]["f_aero", "x_aero"]["J_fwd"]) > 0.0


def test_lattice_options_are_validated_by_name():
    with pytest.raises(ValueError, match=r"solve_vlm\.wake must be one of \('x', 'free_stream'\)"):
        lay, x, _, _ = wing_and_winglet(winglet=False)
        solve_vlm(lay, x, 2.0, wake="alpha")
    from aeroelastic_components.coupling.coupled import CouplingOptions
    with pytest.raises(ValueError, match=r"CouplingOptions\.force must be one of"):
        CouplingOptions(force="kj")
    from aeroelastic_components.app.model_file import ModelFileError, parse_model
    with pytest.raises(ModelFileError, match=r"options\.legs must be one of"):
        parse_model({"wing": {"semi_span": 10.0, "root_chord": 1.0, "tip_chord": 1.0},
                     "options": {"legs": "along"}})


def _rectangle(n_chord, n_span):
    lay, x, _, _ = wing_and_winglet(span=5.0, n_chord=n_chord, n_span=n_span, winglet=False, span_kind="cosine")
    return lay, x


def _elliptic(n_chord, n_span):
    lay, x, _ = elliptic_wing(7.0, n_chord, n_span)
    return lay, x


@pytest.mark.parametrize("wake", tl.WAKES)
@pytest.mark.parametrize("planform", ["elliptic", "rectangle"])
def test_near_field_drag_approaches_the_trefftz_drag(planform, wake):
    """Kutta-Joukowski near-field CD (box forces along V_hat) against the Trefftz-plane CDi, alpha 5 deg,
    boxes refined in both directions. The Trefftz plane of the +x wake is normal to x, so its drag is
    the force along x of the induced flow; along V_hat that is cos(alpha) of it (to the bound vortices'
    own x-velocity, second order): the comparison is CD_near / (cos(alpha) CDi) - 1. The free-stream
    wake's plane is normal to V_hat: CD_near / CDi - 1 (issue 22 (e)).
    Both are discretisations of the same induced drag: their difference must fall with refinement (a
    wrong or missing induced-velocity term leaves an O(1) difference). With one chordwise box the near
    field is exact by construction (the legs' velocity at the bound vortex is half the Trefftz one)."""
    alpha = 5.0
    make = _elliptic if planform == "elliptic" else _rectangle
    rows = []
    for nc, ns in ((2, 20), (4, 40), (8, 80)):
        r = solve_vlm(*make(nc, ns), alpha, force="kutta_joukowski", wake=wake)
        plane = np.cos(np.deg2rad(alpha)) if wake == "x" else 1.0
        rows.append((nc, ns, r["CDi"], r["CD_near_field"], r["CD_near_field"] / (plane * r["CDi"]) - 1))
    print(f"\n{planform}, wake {wake}: chordwise x spanwise, CDi Trefftz, CD near field, relative difference, observed order")
    for i, (nc, ns, cdt, cdn, d) in enumerate(rows):
        order = f"{np.log2(abs(rows[i - 1][4] / d)):.2f}" if i else ""
        print(f"  {nc:3d} x {ns:3d}  {cdt:.6e}  {cdn:.6e}  {d:+.3e}  {order}")
    diffs = [abs(r[4]) for r in rows]
    assert diffs[2] < diffs[1] < diffs[0] and diffs[2] < 0.02, diffs       # (0.02: far below an O(1) defect)


B_RECT, C_RECT, X_EA, ALPHA_RECT, YAW_TIP = 10.0, 1.0, 0.35, 5.0, 0.05


def _yawed_rectangle(n_chord, n_span, yaw_tip):
    """OpenAeroStruct's rectangle (10 m x 1 m half wing) with each chord turned in plane about its point at
    0.35 c by rz = yaw_tip y / b (exact rotation; rz > 0 turns the trailing edge outboard)."""
    y0 = np.linspace(0.0, B_RECT, n_span + 1)
    rz = yaw_tip * y0 / B_RECT
    r = np.linspace(0.0, C_RECT, n_chord + 1)[:, None] - X_EA
    g = np.zeros((n_chord + 1, n_span + 1, 3))
    g[..., 0] = X_EA + r * np.cos(rz)[None]
    g[..., 1] = y0[None] + r * np.sin(rz)[None]
    return AeroLayout((AeroSurface("wing", n_chord, n_span),)), g.reshape(-1, 3)


def _streamwise_remesh(n_chord, n_span, yaw_tip):
    """The same deformed planform on streamwise strips (side edges along +x, where every lattice option
    agrees): the exact kinematics' planform, whose lift the yawed boxes must reproduce in the limit.
    Leading edge: the curve of the chords' leading ends, then the turned tip chord; trailing edge: the
    curve of their trailing ends; strips clustered at the pointed tip (half cosine)."""
    def ends(s, r):
        rz = yaw_tip * s / B_RECT
        return X_EA + r * np.cos(rz), s + r * np.sin(rz)
    y_le_tip = ends(B_RECT, -X_EA)[1]
    ys = ends(B_RECT, C_RECT - X_EA)[1] * np.sin(0.5 * np.pi * np.linspace(0.0, 1.0, n_span + 1))
    xf, xb = np.empty_like(ys), np.empty_like(ys)
    for i, y in enumerate(ys):
        if y <= y_le_tip:
            s = brentq(lambda s: ends(s, -X_EA)[1] - y, 0.0, B_RECT) if y > 0 else 0.0
            xf[i] = ends(s, -X_EA)[0]
        else:
            xf[i] = X_EA + (y - B_RECT) / np.tan(yaw_tip)
        s = brentq(lambda s: ends(s, C_RECT - X_EA)[1] - y, 0.0, B_RECT) if y > 0 else 0.0
        xb[i] = ends(s, C_RECT - X_EA)[0]
    xb[-1] = xf[-1] + 1e-3 * C_RECT
    g = np.zeros((n_chord + 1, n_span + 1, 3))
    g[..., 0] = xf[None] + np.linspace(0.0, 1.0, n_chord + 1)[:, None] * (xb - xf)[None]
    g[..., 1] = ys[None]
    flat = np.zeros_like(g)
    flat[..., 0] = np.linspace(0.0, C_RECT, n_chord + 1)[:, None]
    flat[..., 1] = B_RECT * np.sin(0.5 * np.pi * np.linspace(0.0, 1.0, n_span + 1))[None]
    return AeroLayout((AeroSurface("wing", n_chord, n_span),)), g.reshape(-1, 3), flat.reshape(-1, 3)


def _yaw_lift_change(n_chord, n_span, **options):
    lay, x1 = _yawed_rectangle(n_chord, n_span, YAW_TIP)
    _, x0 = _yawed_rectangle(n_chord, n_span, 0.0)
    kw = dict(s_ref=B_RECT * C_RECT, **options)
    return solve_vlm(lay, x1, ALPHA_RECT, **kw)["CL"] - solve_vlm(lay, x0, ALPHA_RECT, **kw)["CL"]


def _remesh_lift_change(n_chord, n_span):
    """CL change (s_ref fixed) of the remeshed deformed planform: normal force / cos(alpha) = the
    Kutta-Joukowski lift of streamwise strips (their legs along +x carry no lift; the two differ by the
    induced velocity at the bound vortices, 0.3 % of the change at 4 x 160)."""
    lay, x1, x0 = _streamwise_remesh(n_chord, n_span, YAW_TIP)
    kw = dict(s_ref=B_RECT * C_RECT)
    return ((solve_vlm(lay, x1, ALPHA_RECT, **kw)["CL"] - solve_vlm(lay, x0, ALPHA_RECT, **kw)["CL"])
            / np.cos(np.deg2rad(ALPHA_RECT)))


def _exact_kinematics_limit():
    """The limit exact kinematics predicts: the CL change of the deformed planform itself. The in-plane
    yaw leaves the planform's interior unchanged to O(rz^2) (each streamwise chord is still 1 m long);
    it rakes the tip chord, so the leading edge ends at y = b - 0.35 c rz_tip and the trailing edge at
    b + 0.65 c rz_tip. Remeshed on streamwise strips (4 chordwise boxes), where every lattice option
    agrees, 160 / 320 / 640 strips. Returns (limit, its error estimate, the strips' observed order):
    Richardson at order 1 (the strips' order: the kink of the leading edge where the raked tip
    begins falls between strips) from 320 and 640 strips; its error estimate is its distance to the
    160 / 320 extrapolation plus the chordwise count's effect (4 -> 8 boxes at 160 strips)."""
    d = [_remesh_lift_change(4, ns) for ns in (160, 320, 640)]
    order = np.log2((d[1] - d[0]) / (d[2] - d[1]))
    limit = 2.0 * d[2] - d[1]
    error = abs(limit - (2.0 * d[1] - d[0])) + abs(_remesh_lift_change(8, 160) - d[0])
    return limit, error, order


def _square_root_fit(ns_chord, values):
    """Coefficients (L, a, b) of S(h) = L + a h^(1/2) + b h through three (h = 1 / n_chord, S) points."""
    h = 1.0 / np.asarray(ns_chord, float)
    return np.linalg.solve(np.stack([np.ones(3), np.sqrt(h), h], axis=1), np.asarray(values))


def test_lift_change_of_an_in_plane_yaw_converges_as_the_boxes_narrow():
    """In-plane yaw rz = 0.05 y / b of the 10 m x 1 m rectangle, alpha 5 deg, 4 chordwise boxes, 10 to 80
    spanwise. Legs along the boxes with Kutta-Joukowski forces (bound vortices and the yawed legs): the
    CL change converges (each refinement moves it less); straight +x legs (Nastran's, normal force):
    it grows as the boxes narrow (the discretisation artefact of issue 22), to > 10x the converged one.
    Legs along the boxes with the normal force converge too, but to the wrong sign: the normal force
    2 q Gamma w n drops the lift of the chordwise vortex lines along the yawed chords (rho V x Gamma l
    has the z-component rho V Gamma l sin rz there), which on a yawed lattice is bound vorticity."""
    boxes = [_yaw_lift_change(4, ns, force="kutta_joukowski") for ns in (10, 20, 40, 80)]
    straight = [_yaw_lift_change(4, ns, legs="straight") for ns in (10, 20, 40, 80)]
    normal = _yaw_lift_change(4, 80)
    steps = np.abs(np.diff(boxes))
    print("\nyaw CL change, 4 x (10, 20, 40, 80): legs along boxes + KJ", boxes, "straight legs", straight,
          "legs along boxes + normal force (4 x 80)", normal)
    assert steps[2] < steps[1] < steps[0] and steps[2] < 0.02 * abs(boxes[-1]), steps
    assert np.all(np.diff(np.abs(straight)) > 0) and abs(straight[-1]) > 10 * abs(boxes[-1])
    assert boxes[-1] > 0 > normal


def test_yawed_boxes_converge_to_the_exact_kinematics_limit_at_the_square_root_rate():
    """The yawed boxes' CL change against the exact-kinematics limit (_exact_kinematics_limit).

    At a fixed chordwise count n the yawed lattice converges spanwise to its own semi-discrete limit
    S(n) (test above; here 40 n spanwise boxes: 20 n instead moves the extrapolation below by 1e-7,
    0.01 %). The gap S(n) - limit is a chordwise discretisation error: the loading's x^(-1/2)
    leading-edge singularity, lumped into bound vortices a box apart, is weighted by the span of the
    legs that carry each vortex's shed part along its yawed chord to the trailing edge (the 1/4 - 3/4
    rule makes the flat plate's lift and moment exact, not this weight; our reading, which the fit
    below bears out), so S(n) = limit + a n^(-1/2) + b n^(-1) + ...: one chordwise box gives the whole
    trailing-edge stretch (the wake's span 0.65 c rz_tip longer), many give the planform's own
    effective span. Observed three-level order ~0.4 (a square-root leading term with b / a = -0.17,
    pre-asymptotic), so a first-order Richardson extrapolation lands 10 % off; the fit through n = 2,
    4, 8 must (i) reproduce n = 1 to less than half its O(1/n) term there (the expansion holds) and
    (ii) reach the limit within the sum of the error estimates: the change from the fit through n =
    1, 2, 4 (the truncation of the expansion) and the limit's own estimate."""
    exact, exact_error, strip_order = _exact_kinematics_limit()
    S = {nc: _yaw_lift_change(nc, 40 * nc, force="kutta_joukowski") for nc in (1, 2, 4, 8)}
    L124, _, _ = _square_root_fit((1, 2, 4), [S[1], S[2], S[4]])
    L, a, b = _square_root_fit((2, 4, 8), [S[2], S[4], S[8]])
    orders = [np.log2((S[m] - S[m // 2]) / (S[2 * m] - S[m])) for m in (2, 4)]
    tol = abs(L124 - L) + exact_error
    first_order = 2.0 * S[8] - S[4]
    print(f"\nexact-kinematics CL change {exact:.6e} +- {exact_error:.1e} (strips' order {strip_order:.2f})")
    print("  n chord x span   S(n)          gap to the limit")
    for nc, v in S.items():
        print(f"  {nc:3d} x {40 * nc:4d}   {v:.6e}  {v / exact - 1:+.2%}")
    print(f"  observed orders (1, 2, 4) {orders[0]:.3f}, (2, 4, 8) {orders[1]:.3f}; fit L + a h^1/2 + b h through "
          f"n = 2, 4, 8: L {L:.6e} ({L / exact - 1:+.3%}), a {a:.3e}, b {b:.3e}; through 1, 2, 4: {L124:.6e}; "
          f"tolerance {tol:.2e} ({tol / exact:.2%}); first-order Richardson {first_order:.6e} ({first_order / exact - 1:+.1%})")
    assert 0.75 < strip_order < 1.5, strip_order               # order 1 of the limit's extrapolation holds
    assert abs(L + a + b - S[1]) < 0.5 * abs(b), (L + a + b, S[1])
    assert abs(L - exact) <= tol, (L, exact, tol)
    assert abs(first_order - exact) > 5 * tol                  # the order matters: h, not h^1/2, fails


@pytest.mark.slow
def test_square_root_fit_predicts_sixteen_chordwise_boxes():
    """The fit through n = 2, 4, 8 (test above) against S(16) at 16 x 320 boxes (5120): within the last
    spanwise step 16 x 160 -> 16 x 320 (the spanwise error left at 320, which converges at order > 1)."""
    S = [_yaw_lift_change(nc, 40 * nc, force="kutta_joukowski") for nc in (2, 4, 8)]
    L, a, b = _square_root_fit((2, 4, 8), S)
    s160, s320 = (_yaw_lift_change(16, ns, force="kutta_joukowski") for ns in (160, 320))
    predicted = L + a / 4.0 + b / 16.0
    print(f"\nS(16) predicted {predicted:.6e}, 16 x 160 {s160:.6e}, 16 x 320 {s320:.6e}")
    assert abs(predicted - s320) <= abs(s320 - s160)


def test_free_stream_wake_solver_gives_the_alpha_partial_without_geometry_partials():
    """Analysis settings (no geometry or mach partials): with the wake along the free stream the AIC
    depends on alpha, and a trim needs d circulation / d alpha: against complex step (1e-7, as above)."""
    from aeroelastic_components.aerodynamics import VortexLatticeSolver
    lay, x = _distorted_mesh(cant=30.0)
    p = om.Problem(reports=False)
    p.model.add_subsystem("s", VortexLatticeSolver(layout=lay, wake="free_stream", geometry_partials=False,
                                                   mach_partials=False), promotes=["*"])
    p.setup(force_alloc_complex=True)
    p.set_val("x_aero", x)
    p.set_val("mach", MACH)
    p.set_val("alpha", 6.0)
    p.set_val("w", np.linspace(-0.1, 0.05, lay.n_boxes))
    p.run_model()
    data = p.check_partials(method="cs", compact_print=True, out_stream=None)
    v = data["s"]["circulation", "alpha"]
    assert np.linalg.norm(v["J_fwd"] - v["J_fd"]) <= 1e-7 * np.linalg.norm(v["J_fd"]) and np.linalg.norm(v["J_fd"]) > 0


def _root_loads(lay, x, eps):
    """Kutta-Joukowski f_aero (n_points, 3) of a solved lattice on the jig x (alpha 6 deg, q 5000 Pa),
    evaluated after the root-column points moved by eps (m) along -y (the component's nodes come from
    the jig, as in a coupled run)."""
    from aeroelastic_components.aerodynamics import KuttaJoukowskiLoads
    p = om.Problem(reports=False)
    p.model.add_subsystem("kj", KuttaJoukowskiLoads(layout=lay), promotes=["*"])
    p.setup()
    p.set_val("circulation", solve_vlm(lay, x, 6.0, MACH)["gamma"])
    p.set_val("q", 5000.0)
    p.set_val("alpha", 6.0)
    p.set_val("mach", MACH)
    p.set_val("x_aero", x)
    p.run_model()
    root = np.arange(lay.n_points) % (lay.surfaces[0].n_span + 1) == 0
    root[lay.surfaces[0].n_points:] = False
    xe = x.copy()
    xe[root, 1] -= eps
    p.set_val("x_aero", xe)
    p.run_model()
    return p.get_val("f_aero")


def test_kutta_joukowski_loads_stay_bounded_when_the_root_leaves_the_symmetry_plane():
    """Issue 22 (c): the root chord's legs (legs along the boxes) lie in y = 0 with their own image,
    which carries the opposite circulation: the full-span sheet has no vorticity there and no force.
    A spline displaces the deformed root points off y = 0 by round-off (1e-6 m on the coarse ATR 72);
    the loads must then change smoothly, by O(eps / chord) of their size (a 100x margin), not by the
    rho V W^2 l / (4 pi eps) of a line eps from its image (the old code: 1e7 N, a stalled Newton)."""
    lay, x, _, _ = wing_and_winglet(n_chord=3, n_span=6, nw_span=2, sweep_le_deg=10.0, cant_deg=0.0, c_tip=0.6)
    f0 = _root_loads(lay, x, 0.0)
    for eps in (1e-8, 1e-6, 1e-4):
        change = np.max(np.abs(_root_loads(lay, x, eps) - f0)) / np.max(np.abs(f0))
        assert change <= 100.0 * eps / 1.0, (eps, change)


def _kj_partials(lay, x, u, geometry_partials=True):
    from aeroelastic_components.aerodynamics import KuttaJoukowskiLoads
    p = om.Problem(reports=False)
    p.model.add_subsystem("kj", KuttaJoukowskiLoads(layout=lay, wake="free_stream", geometry_partials=geometry_partials),
                          promotes=["*"])
    p.setup()
    for name, val in (("circulation", solve_vlm(lay, x, 6.0, MACH)["gamma"]), ("q", 5000.0), ("alpha", 6.0),
                      ("mach", MACH), ("x_aero", x)):
        p.set_val(name, val)
    p.run_model()
    p.set_val("x_aero", x + u)           # deformed (nodes and joins from the jig, as in a coupled run)
    p.run_model()
    return p.compute_totals(["f_aero"], ["circulation", "x_aero", "alpha", "mach"] if geometry_partials
                            else ["circulation", "alpha", "mach"], return_format="dict")["f_aero"]


def test_kutta_joukowski_partials_do_not_depend_on_the_filament_blocks(monkeypatch):
    """The dense velocity terms are accumulated over blocks of receiving filaments (FILAMENT_BLOCK, to bound
    the temporaries): blocks of 7 filaments against one block, and without the x_aero partials
    (geometry_partials False) the other blocks unchanged. Same sums in another order: a few eps x the
    number of terms per entry (~1e3 here): 1e-12 of the block's largest entry."""
    from aeroelastic_components.aerodynamics import kutta_joukowski_loads_comp as kc
    lay, x = _distorted_mesh(cant=30.0)
    u = smooth_u(x, 0.05)
    ref = _kj_partials(lay, x, u)
    monkeypatch.setattr(kc, "FILAMENT_BLOCK", 7)
    for geometry_partials in (True, False):
        blocks = _kj_partials(lay, x, u, geometry_partials)
        assert ("x_aero" in blocks) == geometry_partials
        for name, J in blocks.items():
            assert np.max(np.abs(J - ref[name])) <= 1e-12 * np.max(np.abs(ref[name])), name


def test_free_stream_trefftz_plane_turns_with_the_flow():
    """Issue 22 (e): with the wake along the free stream the whole problem at Mach 0 (no Goethert stretch
    along body x) is invariant to pitching the body axes: geometry turned by delta about y and alpha + delta.
    Lift, near-field drag and the Trefftz drag (plane normal to V_hat through the trailing edge) must not
    change beyond round-off (a few hundred eps: 1e-12); the body x-plane of the old code changed the drag
    area by 4e-4 at delta = 3 deg. Printed: CDi against the elliptic wing's CL^2 / (pi AR) at alpha 8 deg."""
    from aeroelastic_components.aerodynamics.lattice import trefftz_rotation
    lay, x, _ = elliptic_wing(7.0, 4, 20)
    ref = None
    for delta in (0.0, 3.0, -5.0):
        r = solve_vlm(lay, x @ trefftz_rotation(delta)[0], 8.0 + delta, 0.0, force="kutta_joukowski",
                      wake="free_stream")
        vals = np.array([r["CDi"] * r["s_ref"], r["CD_near_field"] * r["s_ref"], r["lift"]])
        if ref is None:
            ref = vals
            print(f"\nelliptic AR 7, 4 x 20, alpha 8: CDi / (CL^2 / (pi AR)) - 1 = "
                  f"{r['CDi'] / (r['CL'] ** 2 / (np.pi * 7.0)) - 1:+.4e}")
        assert np.max(np.abs(vals / ref - 1.0)) <= 1e-12, (delta, vals / ref - 1.0)
