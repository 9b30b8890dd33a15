"""Flutter with the doublet-lattice aerodynamics: Goland and HALE wings against published results, the
non-oscillatory root against the SOL 144 divergence, the ATR 72 folding winglet's hinge-stiffness chart."""
import numpy as np
import pytest

from aeroelastic_components.stability.flutter_analysis import FlutterModel, chordwise_nonstructural_mass
from aeroelastic_components.stability.pk_flutter import pk_sweep
from aeroelastic_components.stability.static_aeroelastic import divergence_pressure
from tests.stability.flutter_models import GOLAND, HALE, dlm_flutter_problem
from tests.stability.static_aeroelastic_models import small_atr

RHO = 1.225


def _flutter(prob, V, n_modes=4):
    res = pk_sweep(prob, V, n_modes=n_modes)
    assert res.flutter is not None
    return res.flutter["speed"], 2 * np.pi * res.flutter["frequency_hz"], res


def test_goland_wing_dlm_in_the_published_3d_band():
    """Goland wing (flutter_models.py's data), DLM (Mach 0) on its planform, beam spline to the 30-element
    beam, 6 modes, rho 1.02 kg/m^3. Published: strip theory 137 m/s at ~70 rad/s (Goland 1945; Patil,
    Hodges & Cesnik 2001); 3-D lifting-surface (NASTRAN/ZAERO doublet lattice, UVLM) results in the
    literature lie near 163-170 m/s and 69-70 rad/s (the band the issue quotes: 164-169 m/s).
    Mesh convergence (uniform boxes chord x span, measured): 4x10 162.8, 6x16 166.3, 8x24 168.0,
    10x30 168.6, 12x40 169.2 m/s (69.4-70.4 rad/s), geometric limit ~169.5 m/s. Tolerance: the two meshes
    here within the band 164-170 m/s and 69-71 rad/s, and 6x16 -> 8x24 changing by less than 1.5 %
    (the measured 1.0 %: the discretisation error of the 8x24 mesh is below ~1 % then)."""
    V = np.arange(140.0, 200.0, 4.0)
    out = {}
    for mesh in ((6, 16), (8, 24)):
        prob, md = dlm_flutter_problem(GOLAND, *mesh, rho=1.02)
        out[mesh] = _flutter(prob, V)[:2]
    for v, w in out.values():
        assert 164.0 < v < 170.0
        assert 69.0 < w < 71.0
    assert abs(out[(8, 24)][0] / out[(6, 16)][0] - 1) < 0.015


def test_hale_wing_dlm_within_10_percent_of_strip_theory_result():
    """Patil-Hodges-Cesnik HALE wing (16 m, chord 1 m, 20 km: rho 0.0889), published 32.21 m/s at
    22.61 rad/s and divergence 37.29 m/s with 2-D (strip, finite-state) aerodynamics. DLM 6 x 32 boxes,
    Mach 0: within 10 % (the issue's bound) of both flutter numbers. Measured (chord x span boxes): 4x16
    29.9, 4x32 30.5, 4x64 30.7, 6x32 31.3, 8x32 31.6 m/s at 23.5-24.5 rad/s: converging to ~32 m/s
    chordwise. The 3-D difference: on an aspect ratio 32 wing the lifting-surface lift falls off only near
    the tip (the outer ~1 chord), which the strips ignore; flutter (torsion coupled with the 2nd flap
    mode, both weighted near the tip) moves by ~1-3 % and its frequency up ~4 %, while divergence,
    driven by the outboard lift, rises clearly above the strips' 37.3 m/s (measured 40.0 m/s: tip loss)."""
    prob, md = dlm_flutter_problem(HALE, 6, 32, rho=HALE["rho"])
    v, w, res = _flutter(prob, np.arange(24.0, 44.0, 0.5), n_modes=5)
    assert abs(v / 32.21 - 1) < 0.10
    assert abs(w / 22.61 - 1) < 0.10
    assert res.divergence_speed is not None and 37.29 < res.divergence_speed < 1.1 * 37.29


@pytest.fixture(scope="module")
def hinged_dlm():
    d = small_atr(cant=30.0, hinge_stiffness=1e5)
    return d, FlutterModel(d, mach=0.4, n_modes=30, aero="dlm")


def test_dlm_divergence_root_equals_sol144_divergence(hinged_dlm):
    """The DLM's A_jj(M, 0) is the steady AIC, so Q(0) is the SOL 144 aerodynamic stiffness on the basis
    (to round-off: one LU of a condition ~10 matrix, 1e-12) and the non-oscillatory p-k root crosses p = 0
    at the existing divergence (stability/divergence.py on the full beam) up to the basis truncation:
    0.5 % (the issue's bound; measured 0.30 %, the same as the quasi-steady table: the same Q(0))."""
    d, fm = hinged_dlm
    assert fm.aero_name == "dlm"
    ops, T = fm.ops, fm.basis.T
    Q0 = (ops.G @ T).T @ (ops.G_kg @ ops.aic_solve(np.asarray(ops.DG @ T)))
    np.testing.assert_allclose(fm.table.Q(0.0), Q0, rtol=0, atol=1e-12 * np.abs(Q0).max())
    q_div = divergence_pressure(d, mach=0.4).q_div
    V_div = np.sqrt(2 * q_div / RHO)
    res = fm.sweep(np.linspace(0.7 * V_div, 1.1 * V_div, 5), RHO, n_track=4)
    assert res.divergence_speed is not None
    assert abs(0.5 * RHO * res.divergence_speed ** 2 / q_div - 1) < 5e-3


def test_dlm_flutter_speed_vs_hinge_stiffness_reaches_both_plateaus():
    """The folding winglet's design chart with the DLM: small ATR 72 model, winglet at 0 deg cant, a
    non-structural mass 150 kg/m with its CG 0.15 chord aft of the beam (the model files carry no fuel or
    systems mass), Mach 0.4 (not matched to V), sea level. Measured (k_h N m/rad: V_f m/s): 1e1 294.90,
    1e2 294.90, 1e4 294.83, 1e5 294.26, 1e6 297.29, 1e7 296.90, 1e9 296.87, locked 296.87.
    Checks: the locked plateau (k_h = 1e9: the spring's compliance ~1e-6 relative, 1e-4 as the
    quasi-steady test) and 1e7 on it to 1e-3; the free plateau (1e1 vs 1e2: a spring energy ~1e-5 of the
    hinge mode's, 1e-3); the two plateaus differ by more than that 1e-3 (measured 0.66 %: a free tip
    removes the winglet's inertia and lift from the critical wing mode), so the chart has a transition.
    In the default run: 64 boxes, ~3-9 s (the aerodynamics once, five 20-mode sweeps)."""
    d = small_atr(cant=0.0, hinge_stiffness=1e5)
    nsm = chordwise_nonstructural_mass(d.folding_wing().beam_chord(), 150.0, 0.15)
    fm = FlutterModel(d, mach=0.4, n_modes=20, nonstructural=nsm, aero="dlm")
    V = np.linspace(100.0, 340.0, 25)
    speed = {kh: fm.sweep(V, RHO, hinge_stiffness=kh, n_track=10).flutter["speed"]
             for kh in (1e1, 1e2, 1e7, 1e9, np.inf)}
    assert abs(speed[1e9] / speed[np.inf] - 1) < 1e-4
    assert abs(speed[1e7] / speed[np.inf] - 1) < 1e-3
    assert abs(speed[1e1] / speed[1e2] - 1) < 1e-3
    assert abs(speed[1e1] / speed[np.inf] - 1) > 3e-3


def test_dlm_provider_bad_input(hinged_dlm):
    """A basis of the wrong height, a negative k and an unknown aero name: ValueError naming the input."""
    from aeroelastic_components.stability.dlm_aero import DoubletLatticeAero

    d, fm = hinged_dlm
    with pytest.raises(ValueError, match="basis"):
        DoubletLatticeAero.from_operators(fm.ops, fm.basis.T[:-1], fm.c_ref)
    prov = DoubletLatticeAero.from_operators(fm.ops, fm.basis.T[:, :2], fm.c_ref)
    with pytest.raises(ValueError, match="k_values"):
        prov.generalized_forces([0.0, -0.1])
    with pytest.raises(ValueError, match="aero must be one of"):
        FlutterModel(d, mach=0.4, n_modes=4, aero="panel")


def test_matched_mach_flutter_on_the_small_atr():
    """Matched-point flutter (V_f = M a, sea level) of the small ATR 72 (30 deg cant, k_h 1e5 N m/rad, the
    non-structural mass above) from DLM tables at Mach 0.3, 0.5, 0.7, 0.9: the matched Mach lies in the
    bracket where V_f(M) - M a changes sign, and a sweep at exactly that Mach flutters at M a within the
    linear interpolation's error: |V_f(M*) - M* a| <= (1/8) max |V_f''| dM^2 (V_f'' from the second
    differences of the four V_f), x2 margin; the V grid's own interpolation of V_f moves smoothly with M."""
    from aeroelastic_components.stability.flutter_analysis import matched_mach_flutter
    d = small_atr(cant=30.0, hinge_stiffness=1e5)
    nsm = chordwise_nonstructural_mass(d.folding_wing().beam_chord(), 150.0, 0.15)
    V, a = np.linspace(100.0, 400.0, 31), 340.29
    machs = [0.3, 0.5, 0.7, 0.9]
    out = matched_mach_flutter(d, machs, RHO, a, V, n_track=10, n_modes=10, nonstructural=nsm)
    vf = np.array([p["flutter"]["speed"] for p in out["per_mach"]])
    f = vf - np.array(machs) * a
    i = int(np.flatnonzero((f[:-1] >= 0) & (f[1:] < 0))[0])
    assert machs[i] <= out["mach"] <= machs[i + 1]
    assert out["speed"] == pytest.approx(out["mach"] * a, rel=1e-14)
    curv = np.abs(np.diff(vf, 2)).max() / 0.2 ** 2
    direct = FlutterModel(d, mach=out["mach"], n_modes=10, aero="dlm", nonstructural=nsm).sweep(V, RHO, n_track=10)
    assert abs(direct.flutter["speed"] - out["speed"]) <= 2 * curv * 0.2 ** 2 / 8
    with pytest.raises(ValueError, match="machs"):
        matched_mach_flutter(d, [0.5, 0.3], RHO, a, V)
