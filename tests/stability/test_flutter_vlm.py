"""Flutter of the (small) ATR 72 wing + folding winglet with the quasi-steady vortex lattice: the p-k's
divergence root against the SOL 144 divergence, the k = 0 limit and the hinge-stiffness limits."""
import numpy as np
import pytest

from aeroelastic_components.stability.flutter_analysis import FlutterModel
from aeroelastic_components.stability.static_aeroelastic import divergence_pressure
from tests.stability.static_aeroelastic_models import small_atr

RHO = 1.225


@pytest.fixture(scope="module")
def hinged():
    d = small_atr(cant=30.0, hinge_stiffness=1e5)
    return d, FlutterModel(d, mach=0.4, n_modes=30, aero="quasi-steady-vlm")


def test_divergence_root_equals_sol144_divergence(hinged):
    """The non-oscillatory p-k root passes p = 0 at det(K - q Q(0)) = 0; Q(0) is the SOL 144 aerodynamic
    stiffness on the fixed basis, so its q equals the existing divergence (stability/divergence.py on the
    full beam, hinge spring 1e5 N m/rad) up to the basis truncation: 0.5 % (the issue's bound; 30 locked
    modes + the fold mode; measured 0.23 % with 20)."""
    d, fm = hinged
    q_div = divergence_pressure(d, mach=0.4).q_div
    V_div = np.sqrt(2 * q_div / RHO)
    res = fm.sweep(np.linspace(0.7 * V_div, 1.1 * V_div, 5), RHO, n_track=4)
    assert res.divergence_speed is not None
    q_pk = 0.5 * RHO * res.divergence_speed ** 2
    assert abs(q_pk / q_div - 1) < 5e-3


def test_quasi_steady_table_is_sol144_at_k0_and_linear_in_k(hinged):
    """Q(0) = T^T G^T G_kg A^-1 D G T exactly (the static operators) and Q(k) - Q(0) = i k Q_1 (first order)."""
    d, fm = hinged
    ops, T = fm.ops, fm.basis.T
    Q0 = (ops.G @ T).T @ (ops.G_kg @ ops.aic_solve(np.asarray(ops.DG @ T)))
    np.testing.assert_allclose(fm.table.Q(0.0), Q0, rtol=0, atol=1e-12 * np.abs(Q0).max())
    dQ = fm.table.Q(0.2) - fm.table.Q(0.0)
    np.testing.assert_allclose(fm.table.Q(0.4) - fm.table.Q(0.0), 2 * dQ, atol=1e-10 * np.abs(dQ).max())
    assert np.abs(dQ.real).max() < 1e-10 * np.abs(dQ).max()


def test_very_stiff_hinge_flutter_equals_locked(hinged):
    """k_h = 1e12 N m/rad vs the locked basis (constraint mode dropped): the same flutter point to 1e-4
    (the spring's compliance ~ k_winglet / k_h ~ 1e-6 relative in the modes, times the crossing's
    sensitivity)."""
    d, fm = hinged
    V = np.linspace(100.0, 260.0, 17)
    a = fm.sweep(V, RHO, hinge_stiffness=1e12, n_track=8).flutter
    b = fm.sweep(V, RHO, hinge_stiffness=np.inf, n_track=8).flutter
    assert a is not None and b is not None
    assert abs(a["speed"] / b["speed"] - 1) < 1e-4
    assert abs(a["frequency_hz"] / b["frequency_hz"] - 1) < 1e-4


def test_flutter_speed_vs_hinge_stiffness_reaches_locked_plateau():
    """The folding winglet's design chart on the small ATR model with a non-structural mass (150 kg/m,
    CG 0.15 chord aft of the beam; the model files carry no fuel or systems mass), quasi-steady VLM:
    flutter from nearly free to locked; a stiff hinge (1e9 N m/rad) is on the locked plateau (1e-3) and a
    nearly free hinge (1e2) differs from locked (the critical mode switches; the published
    folding-wingtip trend)."""
    from aeroelastic_components.stability.flutter_analysis import chordwise_nonstructural_mass

    d = small_atr(cant=0.0, hinge_stiffness=1e5)
    nsm = chordwise_nonstructural_mass(d.folding_wing().beam_chord(), 150.0, 0.15)
    fm = FlutterModel(d, mach=0.4, n_modes=20, aero="quasi-steady-vlm", nonstructural=nsm)
    V = np.linspace(60.0, 320.0, 27)
    speed = {kh: fm.sweep(V, RHO, hinge_stiffness=kh, n_track=10).flutter["speed"] for kh in (1e2, 1e9, np.inf)}
    assert abs(speed[1e9] / speed[np.inf] - 1) < 1e-3
    assert abs(speed[1e2] / speed[np.inf] - 1) > 0.02
