"""Vortex kernels against independent Biot-Savart quadrature; vortex core; numba vs numpy AIC."""
import numpy as np
import pytest
from scipy.integrate import quad

from aeroelastic_components.aerodynamics import vortex_kernels as vk
from aeroelastic_components.aerodynamics.reference_kernels import aic_matrix_reference
from aeroelastic_components.aerodynamics.box_geometry import box_corner_indices, box_geometry
from aeroelastic_components.aerodynamics.lattice import influence_matrix
from tests.aerodynamics.aero_test_meshes import wing_and_winglet
from tests.tolerances import AIC_TERMS, assert_within, gamma

EX = np.array([1.0, 0.0, 0.0])


def _biot_savart(p, x0, d, length):
    """v = 1/(4 pi) int dl x (p - x) / |p - x|^3 along x = x0 + s d, s in [0, length] (scipy quad)."""
    out = []
    for comp in range(3):
        def f(s):
            r = p - (x0 + s * d)
            return np.cross(d, r)[comp] / np.linalg.norm(r) ** 3 / (4 * np.pi)
        out.append(quad(f, 0.0, length, limit=400, epsabs=1e-13, epsrel=1e-12)[:2])
    return np.array(out).T                  # (value (3,), quad's error estimate (3,))


@pytest.mark.parametrize("p", [(0.3, 0.2, 0.1), (-1.0, 0.5, -0.3), (2.0, -0.7, 0.4)])
def test_horseshoe_matches_quadrature(p):
    """Horseshoe +inf -> a -> b -> +inf == quadrature of the three filaments, to 1e-9."""
    p = np.array(p)
    a, b = np.array([0.0, 0.0, 0.0]), np.array([0.1, 1.0, 0.05])
    legs = [_biot_savart(p, a, EX, np.inf), _biot_savart(p, a, b - a, 1.0), _biot_savart(p, b, EX, np.inf)]
    ref = -legs[0][0] + legs[1][0] + legs[2][0]
    # quadrature: its own error estimates; the kernel: gamma_AIC_TERMS of the three filaments' size
    bound = sum(err for _, err in legs) + gamma(AIC_TERMS) * sum(np.abs(v) for v, _ in legs)
    assert_within(vk.horseshoe_velocity(*p, *a, *b), ref, bound, "horseshoe velocity")


def test_vortex_core_gives_zero_not_nan():
    """Points on a trailing-leg line (downstream of its start) and on the bound segment get 0."""
    a, b = np.array([0.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    on_leg = vk._semi(3.0, 0.0, 0.0, *a)
    assert on_leg == (0.0, 0.0, 0.0)
    on_bound = vk._bound(0.0, 0.4, 0.0, *a, *b)
    assert on_bound == (0.0, 0.0, 0.0)
    v = vk.horseshoe_velocity(5.0, 1.0, 0.0, *a, *b)   # on b's trailing leg
    assert np.all(np.isfinite(v))
    # upstream on the leg line: the leg contributes nothing, the rest is finite
    v_up = vk._semi(-2.0, 0.0, 0.0, *a)
    assert v_up == (0.0, 0.0, 0.0) or np.allclose(v_up, 0.0)
    # the point coinciding with a filament end
    assert np.all(np.isfinite(vk.horseshoe_velocity(*a, *a, *b)))


@pytest.mark.parametrize("symmetric", [True, False])
def test_compiled_aic_equals_numpy_reference(symmetric):
    """numba AIC == numpy-broadcast reference (mirror image, Mach 0.4), to 1e-13 relative."""
    lay, x, _, _ = wing_and_winglet(span=2.0, c_tip=0.6, sweep_le_deg=20.0, n_chord=4, n_span=8,
                                    nw_span=3, cant_deg=45.0, dihedral_deg=5.0)
    g = box_geometry(x, box_corner_indices(lay))
    a_numba = influence_matrix(g, 0.4, symmetric)
    a_ref = aic_matrix_reference(g.control, g.normal, g.a, g.b, 0.4, symmetric)
    # one formula in two summation orders: gamma_AIC_TERMS a side of the filaments' size, which the
    # largest entry (a box's own horseshoe) bounds
    tol = 2 * gamma(AIC_TERMS)
    np.testing.assert_allclose(a_numba, a_ref, rtol=tol, atol=tol * np.abs(a_ref).max())


def test_trefftz_gradient_kernel_velocities_equal_the_normalwash_kernels():
    """The (v, w) that trefftz_drag_gradients returns (for D in the partials) == trefftz_normalwash
    and its numpy twin, to 1e-13, with points that sit on a vortex (they get zero from it)."""
    from aeroelastic_components.aerodynamics.circulation_functionals_comp import _trefftz_normalwash_reference
    rng = np.random.default_rng(3)
    vy, vz, vg = rng.uniform(-1, 1, 40), rng.uniform(-0.2, 0.2, 40), rng.standard_normal(40)
    py = np.concatenate([rng.uniform(-1, 1, 25), vy[:5]])
    pz = np.concatenate([rng.uniform(-0.2, 0.2, 25), vz[:5]])
    my, mz, pg = rng.standard_normal(30), rng.standard_normal(30), rng.standard_normal(30)
    vw = vk.trefftz_drag_gradients(py, pz, my, mz, vy, vz, vg, pg)[3]
    ref = _trefftz_normalwash_reference(py, pz, vy, vz, vg)
    scale = np.abs(ref).max()
    # sums over the 40 vortices of ~20 roundings each, in different orders: gamma_800 of the largest
    # term (~ the largest velocity; the points on a vortex get exact zeros from it)
    tol = gamma(40 * 20) * scale
    np.testing.assert_allclose(vw, vk.trefftz_normalwash(py, pz, vy, vz, vg), rtol=0, atol=tol)
    np.testing.assert_allclose(vw, ref, rtol=0, atol=tol)
