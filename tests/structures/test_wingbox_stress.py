"""Wing-box section vs hand formulas; stress recovery vs elementary stress formulas; KS; mass."""
import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.structures import AL2024, BeamModel, wingbox_section
from aeroelastic_components.structures.mass import beam_mass
from aeroelastic_components.structures.stress import ks_max, point_stresses, von_mises
from tests.structures.structures_testlib import straight_beam, tip_load, uniform, wing_winglet
from tests.tolerances import equilibrium_bound, gamma

# Closed forms on both sides: <= 20 roundings (libm's sqrt/hypot within 1 ulp) of terms no larger
# than ~50x the result (the worst cancellation is A's outer-minus-inner rectangle,
# (bo ho + bi hi) / A = 47): round-off <= 50 gamma_20 ~ 1.1e-13 on any IEEE machine, while a wrong
# or missing term is >= (t/h)^2 ~ 2e-4 of the result.
FORMULA_TOL = 50 * gamma(20)


def box(c=2.0, tc=0.15, ts=0.004, tw=0.008, xf=0.15, xr=0.65):
    out = wingbox_section(np.array([c]), np.array([tc]), np.array([ts]), np.array([tw]), xf, xr)
    return {k: np.asarray(v)[0] for k, v in out.items()}, (xr - xf) * c, tc * c


def test_wingbox_vs_exact_rectangular_tube():
    """Centre-line box (w, h) vs the exact hollow rectangle outer (w + tw) x (h + ts), inner (w - tw) x (h - ts).

    A is identical; I1, I2 differ by the neglected own-bending terms O(t^2/h^2) -> tolerance 3 (t/h)^2.
    """
    s, w, h = box()
    ts, tw = 0.004, 0.008
    bo, ho, bi, hi = w + tw, h + ts, w - tw, h - ts
    assert_near_equal(s["A"], bo * ho - bi * hi, FORMULA_TOL)
    tol = 3 * max(ts / h, tw / w) ** 2
    assert_near_equal(s["I2"], (bo * ho ** 3 - bi * hi ** 3) / 12, tol)
    assert_near_equal(s["I1"], (ho * bo ** 3 - hi * bi ** 3) / 12, tol)
    assert s["I12"] == 0.0


def test_wingbox_bredt_batho_and_shear_areas():
    """J = 4 A_e^2 / oint ds/t, A_e = w h, oint = 2w/ts + 2h/tw; uniform t: J = 2 t w^2 h^2 / (w + h)."""
    s, w, h = box(ts=0.005, tw=0.005)
    assert_near_equal(s["J"], 2 * 0.005 * w ** 2 * h ** 2 / (w + h), FORMULA_TOL)
    s, w, h = box()
    assert_near_equal(s["J"], 4 * (w * h) ** 2 / (2 * w / 0.004 + 2 * h / 0.008), FORMULA_TOL)
    assert_near_equal(s["shear_area_1"], 2 * w * 0.004, FORMULA_TOL)
    assert_near_equal(s["shear_area_2"], 2 * h * 0.008, FORMULA_TOL)
    assert_near_equal(s["rec_y"], 0.5 * w * np.array([-1, -1, 1, 1]), FORMULA_TOL)
    assert_near_equal(s["rec_z"], 0.5 * h * np.array([1, -1, 1, -1]), FORMULA_TOL)


def _stress(loads6, s):
    loads = np.zeros((1, 2, 6))
    loads[0, :] = loads6
    one = lambda k: np.array([s[k]])
    return point_stresses(loads, one("A"), one("I1"), one("I2"), one("I12"), s["rec_y"][None], s["rec_z"][None],
                          s["rec_tau_T"][None], s["rec_tau_Vy"][None], s["rec_tau_Vz"][None])


def test_box_stresses_vs_elementary_formulas():
    s, w, h = box()
    N, My, Mz, T, Vz = 1e5, 2e4, 3e4, 5e3, 8e3
    sig, tau = _stress([N, 0, 0, 0, 0, 0], s)
    assert_near_equal(sig[0, 0], np.full(4, N / s["A"]), FORMULA_TOL)                # sigma = N/A
    sig, _ = _stress([0, 0, 0, 0, My, 0], s)
    assert_near_equal(sig[0, 0], My * s["rec_z"] / s["I2"], FORMULA_TOL)             # sigma = My z / I2
    sig, _ = _stress([0, 0, 0, 0, 0, Mz], s)
    assert_near_equal(sig[0, 0], -Mz * s["rec_y"] / s["I1"], FORMULA_TOL)            # sigma = -Mz y / I1
    _, tau = _stress([0, 0, 0, T, 0, 0], s)
    assert_near_equal(np.abs(tau[0, 0]), np.full(4, T / (2 * w * h * 0.008)), FORMULA_TOL)   # Bredt: T / (2 A_e t)
    _, tau = _stress([0, 0, Vz, 0, 0, 0], s)
    assert_near_equal(tau[0, 0], np.full(4, Vz / (2 * h * 0.008)), FORMULA_TOL)      # web mean shear Vz / (2 h tw)
    sig, tau = _stress([N, 0, Vz, T, My, Mz], s)
    # the same 4 roundings and a sqrt on each side: gamma_5 a side
    assert_near_equal(von_mises(sig, tau), np.sqrt(sig ** 2 + 3 * tau ** 2), 2 * gamma(5))


def test_unsymmetric_bending_stress_matches_principal_axes():
    """I12 != 0: sigma from the generalised formula equals the principal-axes formula M_u v / I_u - ..."""
    I1, I2, I12, A = 5e-5, 2e-5, 1e-5, 0.01
    y, z = np.array([0.1, -0.05, 0.02]), np.array([0.03, 0.08, -0.06])
    My, Mz = 1.2e4, -0.7e4
    loads = np.zeros((1, 2, 6)); loads[0, :, 4] = My; loads[0, :, 5] = Mz
    sig, _ = point_stresses(loads, np.array([A]), np.array([I1]), np.array([I2]), np.array([I12]),
                            y[None], z[None], 0 * y[None], 0 * y[None], 0 * y[None])
    # principal axes of the (y, z) inertia tensor [[I1, I12], [I12, I2]] (I1 = int y^2, I2 = int z^2)
    lam, vec = np.linalg.eigh(np.array([[I1, I12], [I12, I2]]))
    sigma_ref = np.zeros(3)
    for k in range(2):
        p = vec[:, k]                                  # principal direction in (y, z)
        coord = p[0] * y + p[1] * z                    # point coordinate along p
        # bending moment vector (My, Mz) about axes (y, z); the part that bends the fibres along p is the
        # component about the axis q = p rotated +90 deg: q = (-p_z, p_y); sigma = -M_q coord / I_pp
        q = np.array([-p[1], p[0]])
        Mq = My * q[0] + Mz * q[1]
        sigma_ref += -Mq * coord / lam[k]
    # the reference goes through a 2 x 2 eigendecomposition: its round-off grows with the inertia
    # tensor's condition number (Weyl / Davis-Kahan for the vectors)
    assert_near_equal(sig[0, 0], sigma_ref, FORMULA_TOL * np.linalg.cond([[I1, I12], [I12, I2]]))


def test_ks_bounds():
    g = np.array([0.1, -0.3, 0.25, 0.2])
    rho = 80.0
    ks, dks = ks_max(g, rho)
    assert g.max() <= ks <= g.max() + np.log(g.size) / rho
    # exp(rho (g_i - g_max)) carries the rounding of its argument, rho |g| u, plus a few roundings;
    # the 4-term sum and the division add gamma_5
    assert_near_equal(dks.sum(), 1.0, (rho * np.abs(g).max() + 5) * gamma(2) + gamma(5))


def test_mass_and_cg():
    lay, x = wing_winglet(6, 3, 90.0)
    A = np.full(lay.n_elements, 0.01)
    A[lay.element_slice("winglet")] = 0.004
    m, cg = beam_mass(x, lay.elements, A, AL2024.rho)
    mw, ml = AL2024.rho * 0.01 * 13.5, AL2024.rho * 0.004 * 1.5
    # sums of n_elements same-sign terms of a few flops each (no cancellation): gamma_(4 n) a side
    tol = 2 * gamma(4 * lay.n_elements)
    assert_near_equal(m, mw + ml, tol)
    assert_near_equal(cg, (mw * np.array([0, 6.75, 0]) + ml * np.array([0, 13.5, 0.75])) / (mw + ml), tol)


def test_cantilever_root_stress():
    """Tip force P (flapwise) on a box cantilever: root sigma = P L z / I2 at the corners (beam theory)."""
    lay, x = straight_beam(8, 3.0)
    s, w, h = box()
    sec = uniform(lay, **{k: s[k] for k in ("A", "I1", "I2", "I12", "J", "shear_area_1", "shear_area_2")})
    model = BeamModel(lay, AL2024)
    u = model.solve(x, sec, tip_load(lay, [0, 0, 1e3, 0, 0, 0]))
    loads = model.element_loads(model.elements_for(x, sec), u)
    # element z = -global z for a wing along y with v = +x: Vz = -P, and statics of the part beyond the
    # root, My(0) = My(L) - L Vz = +P L
    # the root element's end loads are the statics of the part beyond it, to the round-off of its
    # element forces (tests/tolerances.py: equilibrium_bound, N*m; forces have no lever arm)
    dM = equilibrium_bound(model, x, sec, u, np.arange(1, lay.n_nodes), x[0])
    assert_near_equal(loads[0, 0, 4], 1e3 * 3.0, dM / 3e3)
    assert_near_equal(loads[0, 0, 2], -1e3, dM / 1e3)
    assert abs(loads[-1, 1, 4]) < 1e-6 * 3e3
    sig, tau = _stress(loads[0, 0], s)
    assert_near_equal(np.abs(sig[0, 0]), np.full(4, 1e3 * 3.0 * (h / 2) / s["I2"]), dM / 3e3 + FORMULA_TOL)


def test_paper_preset_tables_1_2():
    """paper_section puts the seed's Table 1 on the wing and Table 2 on the winglet (shear_area_y -> plane 1)."""
    import json
    from pathlib import Path
    from aeroelastic_components.structures import paper_section
    seed = json.loads((Path(__file__).resolve().parents[2] / "aeroelastic_components" / "presets"
                       / "atr72_seed.json").read_text())
    lay, x = wing_winglet(6, 2, 30.0)
    sec = paper_section(lay)
    t1, t2 = seed["wing_beam_section_table1"], seed["winglet_beam_section_table2"]
    wing, wl = lay.element_slice("wing"), lay.element_slice("winglet")
    for key, tkey in (("A", "A"), ("I1", "I1"), ("I2", "I2"), ("J", "J"), ("shear_area_1", "shear_area_y"),
                      ("shear_area_2", "shear_area_z")):
        assert np.all(getattr(sec, key)[wing] == t1[tkey])
        assert np.all(getattr(sec, key)[wl] == t2[tkey])


def test_pbeam_recovery_torsion_approximation():
    """Given-J section points: tau = T r / J (circular-shaft approximation), no transverse-shear term."""
    from aeroelastic_components.structures import pbeam_recovery
    J = np.array([2e-5, 3e-5])
    rec = pbeam_recovery([0.1, -0.1], [0.05, -0.02], J, 2)
    loads = np.zeros((2, 2, 6)); loads[:, :, 3] = 400.0; loads[:, :, 1] = 1e3
    ones = np.ones(2)
    _, tau = point_stresses(loads, ones, ones, ones, 0 * ones, rec["rec_y"], rec["rec_z"], rec["rec_tau_T"],
                            rec["rec_tau_Vy"], rec["rec_tau_Vz"])
    r = np.hypot([0.1, -0.1], [0.05, -0.02])
    assert_near_equal(tau[:, 0, :], 400.0 * r[None, :] / J[:, None], FORMULA_TOL)
