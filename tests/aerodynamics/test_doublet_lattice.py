"""Doublet-lattice method at k > 0: steady limit, order in k, mirror image, PanelAero full-span models."""
import numpy as np
import pytest

from aeroelastic_components.aerodynamics.doublet_lattice import dlm_matrix, increment_matrix
from aeroelastic_components.aerodynamics.lattice import influence_matrix, validate_aero_mesh
from tests.aerodynamics.aero_test_meshes import mirrored_full_span
from tests.aerodynamics.panelaero_oracle import (dlm_mesh, panelaero_aic, pitch_response, port_permutation)
from tests.tolerances import U

CANTS = [0.0, 30.0, 45.0, 90.0, 120.0]


def geometry(n=1, full_span=False, **kw):
    lay, x = dlm_mesh(n, **kw)
    if full_span:
        lay, x = mirrored_full_span(lay, x)
    return lay, validate_aero_mesh(lay, x)


def test_steady_limit_equals_vortex_lattice():
    """k -> 0: the increment vanishes (the steady kernel is subtracted inside it), so A_jj(M, k) -> the
    vortex lattice's AIC. At kappa = 1e-10 / m the increment is O(kappa L) ~ 1e-10 of A0 with the
    mesh size L ~ 4 m; a missing or wrong steady part K10, K20 would leave O(1)."""
    _, g = geometry()
    a0 = influence_matrix(g, 0.4, True)
    assert np.array_equal(dlm_matrix(g, 0.4, 0.0, True), a0)
    d = np.abs(dlm_matrix(g, 0.4, 1e-12, True) - a0).max()
    assert d <= 1e-10 * np.abs(a0).max(), d


def test_increment_is_first_order_in_k():
    """A1(kappa) = kappa S + O(kappa^2 log kappa) (the kernel's low-frequency expansion): the slope
    A1 / kappa converges as kappa -> 0 with a remainder O(kappa log kappa), whose change over the decades
    (0.1, 0.01) and (0.01, 0.001) shrinks by 4.7; a remainder O(1) (an increment not O(k)) would not
    shrink. S is not zero (the increment is O(k), not O(k^2))."""
    _, g = geometry()
    slopes = [increment_matrix(g, 0.4, kap, True) / kap for kap in (1e-1, 1e-2, 1e-3)]
    d1 = np.abs(slopes[0] - slopes[1]).max()
    d2 = np.abs(slopes[1] - slopes[2]).max()
    assert d2 < 0.25 * d1, (d1, d2)
    assert np.abs(slopes[2]).max() > 0.1 * np.abs(influence_matrix(g, 0.4, True)).max()


@pytest.mark.parametrize("cant", CANTS)
def test_half_model_equals_full_span(cant):
    """Mirror image in y = 0 at k > 0 == explicit full span (port copies y -> -y, normals flip n_y):
    a symmetric normalwash gives the same circulation on both halves, to 1e-10 (two equivalent dense
    systems of condition ~10 summed in different orders: round-off ~1e-14)."""
    lay, g = geometry(cant=cant)
    lay_f, g_f = geometry(cant=cant, full_span=True)
    n = lay.n_boxes
    perm = port_permutation(lay)
    w = 1.0 + 0.3j * g.control[:, 0] - 0.2 * g.control[:, 1] ** 2 + 0.5j * g.control[:, 2]
    w_full = np.concatenate([w[perm], w])
    for mach, kap in ((0.0, 0.3), (0.5, 2.0)):
        gam_h = np.linalg.solve(dlm_matrix(g, mach, kap, True), w)
        gam_f = np.linalg.solve(dlm_matrix(g_f, mach, kap, False), w_full)
        scale = np.abs(gam_h).max()
        assert np.abs(gam_f[n:] - gam_h).max() <= 1e-10 * scale
        assert np.abs(gam_f[:n] - gam_h[perm]).max() <= 1e-10 * scale


MESHES = {"planar": dict(cant=0.0, dihedral=0.0, winglet=False),
          "dihedral": dict(cant=0.0, dihedral=8.0, winglet=False),
          "winglet": dict(cant=45.0, dihedral=5.0)}


@pytest.mark.parametrize("name", sorted(MESHES))
def test_full_span_aic_equals_panelaero_quartic(name):
    """The same approximation (Rodden-Taylor-McIntosh quartic, Desmarais' integrals) in PanelAero's
    full-span model, entry by entry. Round-off bound: the quartic coefficients are differences of five
    kernel values (weights up to 30) divided by e^4 and multiplied back by powers of y_bar up to 4, so
    an entry may lose (y_max / e_min)^4 x 30 x eps of the kernel's size (y_max: the mesh's largest
    distance, e_min the smallest half width); a wrong term or sign gives O(|A1|)."""
    pytest.importorskip("panelaero", reason="PanelAero is the independent DLM oracle")
    _, g = geometry(full_span=True, **MESHES[name])
    kap, mach = 1.0, 0.5
    ours = dlm_matrix(g, mach, kap, False)
    ref = panelaero_aic(g, mach, kap, "quartic")
    spread = np.ptp(g.control, axis=0).max() / (0.5 * g.width.min())
    bound = 30.0 * spread ** 4 * 2 * U * np.abs(ref).max()
    assert np.abs(ours - ref).max() <= bound
    assert np.abs(ours - ref).max() <= 1e-3 * np.abs(increment_matrix(g, mach, kap, False)).max()


def pitch_forces_against_panelaero_parabolic(name, n):
    pytest.importorskip("panelaero", reason="PanelAero is the independent DLM oracle")
    kap, mach = 1.0, 0.5
    q = {}
    for m in (n // 2, n):
        _, g = geometry(m, full_span=True, **MESHES[name])
        q[m] = pitch_response(dlm_matrix(g, mach, kap, False), g, kap)
    ref = pitch_response(panelaero_aic(g, mach, kap, "parabolic"), g, kap)
    err = np.abs(q[n] - q[n // 2])
    assert np.all(np.abs(q[n] - ref) <= err), (q, ref)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_pitch_forces_against_panelaero_parabolic(name):
    """Lift and moment of a harmonic pitch (kappa = 1 / m, M = 0.5; box chord ~0.3-0.6 m) vs PanelAero's
    parabolic DLM (Rodden 1971; a different spanwise approximation) on the same full-span mesh (96-128
    boxes). Both converge to the same lifting-surface solution; the tolerance is our own discretisation
    error estimated by the convergence check |Q(n) - Q(n / 2)| (first-order convergence in the box size)."""
    pitch_forces_against_panelaero_parabolic(name, 2)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_pitch_forces_against_panelaero_parabolic_fine(name):
    """As test_pitch_forces_against_panelaero_parabolic on the meshes refined twice more (384-512 boxes)."""
    pitch_forces_against_panelaero_parabolic(name, 4)


def test_bad_inputs():
    _, g = geometry()
    with pytest.raises(ValueError, match="mach"):
        increment_matrix(g, 0.96, 1.0)
