"""Free-flying and restrained static aeroelastic trim (Nastran SOL 144 with SUPORT) against theory and
independent numbers: inertia-relief balance, rigid trim by hand statics from the lattice's own forces,
the restrained and q -> 0 limits, half model == full span, today's clamped-wing SOL 144 operators."""
import numpy as np
import pytest

from aeroelastic_components.aerodynamics.lattice import solve_vlm
from aeroelastic_components.stability.free_flying_trim import ACCELERATIONS, Spline, StaticTrimModel
from aeroelastic_components.app.stick_aircraft import REFERENCE, SURFACES, aircraft
from tests.stability.static_aeroelastic_models import clamped_straight_wing_trim

G = 9.81
Q = 1.0e4
LEVEL = {"PITCH": 0.0, "URDD3": -G, "URDD5": 0.0}      # 1 g level flight (Nastran: URDD3 = -1 g)
AERO_VARIABLES = ("ANGLEA", "PITCH", "ELEV", "INTERCEPT")


@pytest.fixture(scope="module")
def canard_model():
    return aircraft(half=True, parts=("wing", "canard"), control="canard")


def test_trimmed_free_model_balances(canard_model):
    """Inertia relief: aero + inertial (+ applied) forces and moments of the trimmed free model sum to zero.

    The trim imposes D^T f = 0 through the splines' generalised loads; the resultants here come from the
    box forces directly and from M D a, so they check that the splines carry the rigid-body loads exactly.
    Tolerance 1e-10 of the aero resultant: the sums of ~50 box forces and ~100 masses, and a 2 x 2 trim solve
    (round-off ~1e-14 relative), far below; a wrong sign or a lost load gives O(1).
    """
    model, _ = canard_model
    res = model.solve(Q, LEVEL, ("ANGLEA", "ELEV"))
    total = res.resultants["aero"] + res.resultants["inertial"] + res.resultants["applied"]
    scale = np.abs(res.resultants["aero"][[2, 4]]).max()
    assert abs(total[2]) <= 1e-10 * scale and abs(total[4]) <= 1e-10 * scale       # Fz, My (free modes)
    m = model.frame.mass_properties()[0]
    assert res.resultants["aero"][2] == pytest.approx(m * G, rel=1e-10)           # lift = weight at 1 g
    assert res.values["URDD3"] == -G and res.values["ANGLEA"] > 0


def test_full_free_model_balances_all_six():
    """Full span, no SPC, SUPORT 123456: the six rigid-body equations hold (1e-10 as above), the
    symmetric trim leaves the antisymmetric accelerations at round-off."""
    model, _ = aircraft(half=False, parts=("wing", "canard"), free="123456")
    assert set(model.accelerations) == set(ACCELERATIONS)
    fixed = {"PITCH": 0.0, "URDD3": -G, "URDD5": 0.0, "SIDES": 0.0, "ROLL": 0.0, "YAW": 0.0}
    free = ("ANGLEA", "ELEV", "URDD1", "URDD2", "URDD4", "URDD6")
    res = model.solve(Q, fixed, free)
    total = res.resultants["aero"] + res.resultants["inertial"]
    scale = np.abs(res.resultants["aero"]).max()
    assert np.all(np.abs(total) <= 1e-10 * scale)
    # x force: the normal-force lattice on flat boxes has none, so URDD1 = 0; antisymmetric: round-off
    for k in ("URDD1", "URDD2", "URDD4", "URDD6"):
        assert abs(res.values[k]) <= 1e-9 * G
    # an antisymmetric case: a roll rate (starboard wing up, ROLL > 0) is damped: a rolling moment
    # about -x, balanced by a roll acceleration URDD4 (Nastran's sign: load +M D u_dd) of the same sign
    res = model.solve(Q, {**fixed, "ROLL": 0.01}, free)
    assert res.resultants["aero"][3] < 0 and res.values["URDD4"] > 0


def test_rigid_trim_by_hand_statics(canard_model):
    """Rigid trim (u = 0) vs a 2 x 2 solve of hand statics on the lattice's own forces (``solve_vlm``).

    Weight W = m g at the centre of mass (``FrameModel.mass_properties``); lift Fz(alpha, delta) = W and
    pitching moment My(alpha, delta) = -(x_cg - x_ref) W about the reference point. Force columns from
    solve_vlm: alpha: at 1 deg, per sin(alpha) (exact for flat boxes: w = -sin(a) n_z); delta: the canard
    corner points rotated by +-1e-3 rad about its hinge, central difference (truncation ~delta^2 = 1e-6
    relative: tolerance 1e-5).
    """
    model, info = canard_model
    layout, x0, ref = info["layout"], info["x_aero0"], np.asarray(REFERENCE)

    def fz_my(x, alpha_deg):
        out = solve_vlm(layout, x, alpha_deg, mach=model.mach, symmetric=True, q=Q)
        f = out["f_box"]
        return np.array([f[:, 2].sum(), np.cross(out["geom"].force - ref, f)[:, 1].sum()])

    a = np.radians(1.0)
    col_a = fz_my(x0, 1.0) / np.sin(a)
    le, _, c_r, _, _, _, frac = SURFACES["canard"]
    hinge = np.add(le, (frac * c_r, 0.0, 0.0))
    rows = np.concatenate([np.arange(layout.point_slice("canard").start, layout.point_slice("canard").stop)])

    def rotated(d):
        x = x0.copy()
        r = x[rows] - hinge
        x[rows] = hinge + np.column_stack([np.cos(d) * r[:, 0] + np.sin(d) * r[:, 2], r[:, 1],
                                           -np.sin(d) * r[:, 0] + np.cos(d) * r[:, 2]])
        return x

    d = 1e-3
    col_d = (fz_my(rotated(d), 0.0) - fz_my(rotated(-d), 0.0)) / (2 * d)
    m, cg, _ = model.frame.mass_properties()
    W = m * G
    hand = np.linalg.solve(np.column_stack([col_a, col_d]), [W, -(cg[0] - ref[0]) * W])
    res = model.solve(Q, LEVEL, ("ANGLEA", "ELEV"), rigid=True)
    assert res.values["ANGLEA"] == pytest.approx(hand[0], rel=1e-5)
    assert res.values["ELEV"] == pytest.approx(hand[1], rel=1e-5)
    # the rigid table's columns are the same lattice forces (alpha exact, delta to the difference's truncation)
    t = model.derivatives(Q).tables["rigid"]
    S, c = model.reference.area, model.reference.chord
    assert t["CZ"]["ANGLEA"] == pytest.approx(col_a[0] / (Q * S), rel=1e-11)
    assert t["CMY"]["ANGLEA"] == pytest.approx(col_a[1] / (Q * S * c), rel=1e-11)
    assert t["CZ"]["ELEV"] == pytest.approx(col_d[0] / (Q * S), rel=1e-5)
    assert t["CMY"]["ELEV"] == pytest.approx(col_d[1] / (Q * S * c), rel=1e-5)


def _deviation(a, b, coefs, variables):
    return np.array([a[c][v] - b[c][v] for c in coefs for v in variables])


def test_unrestrained_tends_to_restrained_as_stiffened():
    """Stiffening E, G by s: elastic unrestrained - restrained and restrained - rigid fall as 1/s (the
    deformation is q F / (s K)). Ratios between s = 10 and s = 100 within 10 (1 +- 2 %): the O(1/s)
    corrections are the elastic changes themselves, ~1 % of the rigid values at s = 1 (measured in the
    tables), ~0.1 % at s = 10."""
    dev = {}
    for s in (10.0, 100.0):
        model, _ = aircraft(half=True, parts=("wing", "canard"), stiffness=s)
        t = model.derivatives(Q).tables
        coefs = ("CZ", "CMY")
        variables = ("ANGLEA", "PITCH", "ELEV")
        dev[s] = (_deviation(t["elastic_unrestrained"], t["elastic_restrained"], coefs, variables),
                  _deviation(t["elastic_restrained"], t["rigid"], coefs, variables))
    for k in range(2):
        ratio = dev[10.0][k] / dev[100.0][k]
        assert np.all(np.abs(ratio / 10.0 - 1.0) < 0.02), ratio
    assert np.abs(dev[100.0][0]).max() < 1e-3 * 5.0          # unrestrained within 1e-3 of CZ_alpha ~ 5


def test_rigid_equals_elastic_as_q_to_zero(canard_model):
    """q -> 0: the elastic tables (restrained and unrestrained) of the aerodynamic variables tend to the
    rigid one linearly in q (deformation q F / K): the deviation at q = 10 is 1/100 of that at q = 1e3
    to 1 % (the O(q^2) term relative to the O(q) one is the column's elastic change, up to ~2 % at q = 1e4
    in these tables, so ~0.2 % at 1e3); at q = 1 it is ~1e-5 of the rigid.
    The URDD columns do not: their restrained derivatives (the inertial deformation's aero per unit q)
    do not depend on q; rigid has none."""
    model, _ = canard_model
    coefs = ("CZ", "CMY")
    devs = {}
    for q in (1.0e3, 1.0e1):
        t = model.derivatives(q).tables
        devs[q] = [_deviation(t[k], t["rigid"], coefs, ("ANGLEA", "PITCH", "ELEV"))
                   for k in ("elastic_restrained", "elastic_unrestrained")]
    for k in range(2):
        ratio = devs[1.0e3][k] / devs[1.0e1][k]
        assert np.all(np.abs(ratio / 100.0 - 1.0) < 0.01), ratio
    t = model.derivatives(1.0).tables
    for k in ("elastic_restrained", "elastic_unrestrained"):
        for c in coefs:
            for v in ("ANGLEA", "PITCH", "ELEV"):
                assert t[k][c][v] == pytest.approx(t["rigid"][c][v], rel=1e-5, abs=1e-7)


def test_free_flying_canard_model_trims_and_prints_tables(canard_model):
    """Wing + canard + fuselage stick built through the API trims in ANGLEA and the canard deflection at
    1 g and prints Nastran's three tables; signs as physics: statically stable (CMY_alpha < 0), canard
    deflection nose up (CMY_ELEV > 0), pitch damping (CMY_PITCH < 0); elastic restrained lift slope below
    the rigid one (swept-back wing: bending washes out the tips)."""
    model, _ = canard_model
    res = model.solve(Q, LEVEL, ("ANGLEA", "ELEV"))
    assert set(res.values) == set(model.variables) and "ELEV" in res.hinge_moments
    tables = model.derivatives(Q)
    text = tables.format()
    for title in ("RIGID", "ELASTIC RESTRAINED", "ELASTIC UNRESTRAINED"):
        assert title in text
    for v in model.variables:
        assert v in text
    t = tables.tables
    assert t["rigid"]["CMY"]["ANGLEA"] < 0 and t["rigid"]["CMY"]["ELEV"] > 0 and t["rigid"]["CMY"]["PITCH"] < 0
    assert t["elastic_restrained"]["CZ"]["ANGLEA"] < t["rigid"]["CZ"]["ANGLEA"]
    assert all(t["elastic_unrestrained"][c][a] == 0.0 for c in ("CZ", "CMY") for a in model.accelerations)
    # the trimmed coefficients are the restrained tables' columns combined with the trim values
    # (superposition: the trim is linear), to round-off
    x = res.values
    for c in ("CZ", "CMY"):
        tr = t["elastic_restrained"][c]
        lin = sum(tr[v] * x[v] for v in model.variables) + tr["INTERCEPT"]
        assert res.coefficients[c] == pytest.approx(lin, rel=1e-10)


def test_reference_point_shift_identities():
    """Moving the moment reference point aft by dx: CMY' = CMY + (dx / c) CZ and, rigid, the pitch-rate wash
    about the new point is the old one minus (2 dx / c) times the alpha wash: CZ_PITCH' = CZ_PITCH -
    (2 dx / c) CZ_alpha (rigid-body kinematics, exact: round-off tolerance 1e-12)."""
    dx = 1.7
    t0 = aircraft(half=True)[0].derivatives(Q).tables["rigid"]
    t1 = aircraft(half=True, reference=(REFERENCE[0] + dx, 0.0, 0.0))[0].derivatives(Q).tables["rigid"]
    c = 2.5
    for v in ("ANGLEA", "ELEV"):
        assert t1["CZ"][v] == pytest.approx(t0["CZ"][v], rel=1e-12)
        assert t1["CMY"][v] == pytest.approx(t0["CMY"][v] + dx / c * t0["CZ"][v], rel=1e-12)
    assert t1["CZ"]["PITCH"] == pytest.approx(t0["CZ"]["PITCH"] - 2 * dx / c * t0["CZ"]["ANGLEA"], rel=1e-12)


def test_half_model_equals_full_span():
    """Wing + horizontal tail (all-moving, the control) + canted winglet: the half model with the y = 0
    image equals the full span (both sides, the same symmetry-plane SPCs: they only hold antisymmetric
    motion, zero under symmetric loads) to 1e-10: trim values, coefficients, hinge moment (full = 2 x half),
    starboard displacements, the derivative tables. Round-off: the image's AIC entries are the full span's
    in another summation order (~1e-15); the trim is well conditioned."""
    half, hi = aircraft(half=True, parts=("wing", "winglet", "tail"), control="tail")
    full, fi = aircraft(half=False, parts=("wing", "winglet", "tail"), control="tail")
    rh = half.solve(Q, LEVEL, ("ANGLEA", "ELEV"))
    rf = full.solve(Q, {**LEVEL, "SIDES": 0.0, "ROLL": 0.0, "YAW": 0.0}, ("ANGLEA", "ELEV"))
    for k in ("ANGLEA", "ELEV"):
        assert rf.values[k] == pytest.approx(rh.values[k], rel=1e-10)
    for k in ("CZ", "CMY"):
        assert rf.coefficients[k] == pytest.approx(rh.coefficients[k], rel=1e-10)
    assert abs(rf.coefficients["CX"] - rh.coefficients["CX"]) <= 1e-10 * abs(rh.coefficients["CZ"])
    assert rf.hinge_moments["ELEV"] == pytest.approx(2 * rh.hinge_moments["ELEV"], rel=1e-10)
    gh, gf = hi["frame"].graph, fi["frame"].graph
    uh, uf = rh.u.reshape(-1, 6), rf.u.reshape(-1, 6)
    scale = np.abs(uh).max()
    for i, x in enumerate(gh.x):
        j = int(np.argmin(np.linalg.norm(gf.x - x, axis=1)))
        assert np.linalg.norm(gf.x[j] - x) < 1e-12
        assert np.all(np.abs(uf[j] - uh[i]) <= 1e-10 * scale)
    th, tf = half.derivatives(Q).tables, full.derivatives(Q).tables
    for kind in th:
        for c in ("CZ", "CMY"):
            for v in ("ANGLEA", "PITCH", "URDD3", "URDD5", "ELEV"):
                a, b = th[kind][c][v], tf[kind][c][v]
                assert abs(a - b) <= 1e-10 * max(abs(th[kind][c]["ANGLEA"]), 1.0)


def test_restrained_clamped_wing_matches_sol144_operators():
    """No SUPORT, clamped: the restrained elastic CZ_alpha of a straight wing equals today's clamped-wing SOL
    144 operators (``StaticAeroelasticOperators.lift_slope``) on the same lattice, beam and spline, to 1e-9
    (the same linear algebra in another order: the condition of I - q M at q / q_div ~ 0.3, ~10, times
    the round-off of the solves)."""
    model, ops, q = clamped_straight_wing_trim()
    assert model.n_r == 0
    t = model.derivatives(q).tables
    assert t["elastic_unrestrained"] is None
    assert t["rigid"]["CZ"]["ANGLEA"] == pytest.approx(ops.lift_slope(), rel=1e-12)
    assert t["elastic_restrained"]["CZ"]["ANGLEA"] == pytest.approx(ops.lift_slope(q), rel=1e-9)
    assert t["elastic_restrained"]["CZ"]["ANGLEA"] > 1.05 * t["rigid"]["CZ"]["ANGLEA"]   # wash-in: the e.a. aft
    res = model.solve(q, {v: 0.0 for v in model.variables} | {"ANGLEA": 0.01})
    assert res.free == () and res.coefficients["CZ"] == pytest.approx(0.01 * ops.lift_slope(q), rel=1e-9)


def test_iterative_path_equals_dense():
    """GMRES on (I - q A^-1 C K^-1 B) (large models) == the dense LU of A - q C K^-1 B, to 1e-9: GMRES stops at
    a 1e-13 relative residual and the operator's condition at q / q_div ~ 0.1 is ~1, times the A and K
    solves' round-off."""
    dense = aircraft(half=True, n_elements=2)[0]
    itr = aircraft(half=True, n_elements=2, dense_below=0)[0]
    rd, ri = (m.solve(Q, LEVEL, ("ANGLEA", "ELEV")) for m in (dense, itr))
    for k in ("ANGLEA", "ELEV"):
        assert ri.values[k] == pytest.approx(rd.values[k], rel=1e-9)
    td, ti = dense.derivatives(Q).tables, itr.derivatives(Q).tables
    for kind in td:
        for c in ("CZ", "CMY"):
            for v in td[kind][c]:
                assert abs(ti[kind][c][v] - td[kind][c][v]) <= 1e-9 * abs(td["rigid"]["CZ"]["ANGLEA"])


def test_matrix_and_rigid_splines(canard_model):
    """A deck importer's path: splines given as matrices. (a) Each beam spline handed back as its own
    box-corner matrix gives the same trim to round-off (1e-12); (b) a 'rigid' spline of the canard on its
    root grid against a matrix of the rigid-arm kinematics u = t + theta x (P - x_g) written here."""
    model, info = canard_model
    G = model.G_c.tocsr()
    graph = info["frame"].graph
    mats = []
    for s in info["splines"]:
        rows = (12 * np.asarray(s.boxes)[:, None] + np.arange(12)).ravel()
        cols = (6 * np.array([graph.index(g) for g in s.nodes])[:, None] + np.arange(6)).ravel()
        mats.append(Spline(s.name, s.boxes, s.nodes, matrix=G[rows][:, cols].toarray()))
    args = (info["frame"], info["layout"], info["x_aero0"])
    m2 = StaticTrimModel(*args, mats, 0.3, info["reference"], info["controls"])
    r1, r2 = (m.solve(Q, LEVEL, ("ANGLEA", "ELEV")) for m in (model, m2))
    for k in ("ANGLEA", "ELEV"):
        assert r2.values[k] == pytest.approx(r1.values[k], rel=1e-12)
    wing, canard = info["splines"]
    root = canard.nodes[0]
    P = info["x_aero0"][info["corners"][np.asarray(canard.boxes)]].reshape(-1, 3)
    d = P - graph.x[graph.index(root)]
    blk = np.zeros((P.shape[0], 3, 6))
    blk[:, :, :3] = np.eye(3)
    for k in range(3):
        e = np.eye(3)[k]
        blk[:, :, 3 + k] = np.cross(e, d)                     # theta_k e_k x d
    rigid = [wing, Spline("canard", canard.boxes, (root,), method="rigid")]
    hand = [wing, Spline("canard", canard.boxes, (root,), matrix=blk.reshape(-1, 6))]
    ra, rb = (StaticTrimModel(*args, s, 0.3, info["reference"], info["controls"]).solve(Q, LEVEL, ("ANGLEA", "ELEV"))
              for s in (rigid, hand))
    for k in ("ANGLEA", "ELEV"):
        assert ra.values[k] == pytest.approx(rb.values[k], rel=1e-12)


def test_tables_per_g_and_as_dict(canard_model):
    """acceleration_unit = g scales exactly the URDD columns by g (derivatives per g, as a deck with AUNITS
    prints them); as_dict has the three kinds with CX, CZ, CMY rows."""
    model, _ = canard_model
    t1, tg = model.derivatives(Q), model.derivatives(Q, acceleration_unit=G)
    d = tg.as_dict()
    assert set(d) == {"rigid", "elastic_restrained", "elastic_unrestrained"} and set(d["rigid"]) == {"CX", "CZ", "CMY"}
    for c in ("CZ", "CMY"):
        assert tg.tables["elastic_restrained"][c]["URDD3"] == G * t1.tables["elastic_restrained"][c]["URDD3"]
        assert tg.tables["elastic_restrained"][c]["ANGLEA"] == t1.tables["elastic_restrained"][c]["ANGLEA"]


def test_applied_load_enters_the_balance(canard_model):
    """An applied upward force P (a tenth of the weight) at a fuselage grid: the trimmed lift is W - P
    (1e-10, as the balance test) and the applied resultant is reported."""
    model, info = canard_model
    frame = info["frame"]
    m = frame.mass_properties()[0]
    f = np.zeros(frame.graph.n_dof)
    f[frame.graph.dof(info["suport_grid"], 2)] = 0.1 * m * G
    loaded = StaticTrimModel(frame, info["layout"], info["x_aero0"], info["splines"], 0.3, info["reference"],
                             info["controls"], loads=f)
    res = loaded.solve(Q, LEVEL, ("ANGLEA", "ELEV"))
    assert res.resultants["applied"][2] == pytest.approx(0.1 * m * G, rel=1e-14)
    assert res.resultants["aero"][2] == pytest.approx(0.9 * m * G, rel=1e-10)
    total = res.resultants["aero"] + res.resultants["inertial"] + res.resultants["applied"]
    assert abs(total[4]) <= 1e-10 * abs(res.resultants["aero"][4])
