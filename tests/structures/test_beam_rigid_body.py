"""Rigid-body modes of the free model, positive definiteness when clamped, hinge formulation vs reduction."""
import numpy as np
import pytest
import scipy.linalg as sla
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.structures import AL2024, BeamModel
from tests.structures.structures_testlib import uniform, wing_winglet

H = np.array([1.0, 0.0, 0.0])


@pytest.mark.parametrize("k_h", [np.inf, 1e4])
@pytest.mark.parametrize("cant", [30.0, 120.0])
def test_free_model_has_six_zero_energy_modes(k_h, cant):
    """Free (unclamped) reduced stiffness N^T K N: exactly 6 eigenvalues ~ 0 (3 translations, 3 rotations)."""
    lay, x = wing_winglet(6, 3, cant)
    model = BeamModel(lay, AL2024, hinge_stiffness=k_h)
    K = model.stiffness_matrix(x, uniform(lay), H)
    N = model.hinge_reduction(H, clamped=False)
    Kr = (N.T @ K @ N).toarray()
    assert_near_equal(Kr, Kr.T, 1e-12)
    lam = np.linalg.eigvalsh(Kr)
    tol = 1e-10 * lam.max()
    assert np.sum(np.abs(lam) < tol) == 6
    assert lam[6] > 1e3 * tol            # the 7th mode has real strain energy
    # the rigid motions themselves: a rigid rotation about z has zero energy
    rot = np.zeros(lay.n_dof).reshape(-1, 6)
    w = np.array([0.3, -0.2, 1.0])
    rot[:, :3] = np.cross(w, x)
    rot[:, 3:] = w
    q = np.linalg.lstsq(N.toarray(), rot.ravel(), rcond=None)[0]
    assert abs(q @ Kr @ q) < 1e-12 * lam.max() * (q @ q)


@pytest.mark.parametrize("k_h", [np.inf, 1e4])
def test_clamped_is_positive_definite_and_matches_reduced_solve(k_h):
    """Clamped N^T K N is SPD (Cholesky succeeds); K_sys u = P f gives the same u as the reduced system."""
    lay, x = wing_winglet(6, 3, 60.0)
    model = BeamModel(lay, AL2024, hinge_stiffness=k_h)
    sec = uniform(lay)
    K = model.stiffness_matrix(x, sec, H)
    N = model.hinge_reduction(H, clamped=True)
    Kr = (N.T @ K @ N).toarray()
    sla.cholesky(Kr)                      # raises LinAlgError if not positive definite
    assert np.linalg.eigvalsh(Kr).min() > 0
    f = np.random.default_rng(0).standard_normal(lay.n_dof) * 100
    u_red = N @ np.linalg.solve(Kr, N.T @ f)
    u = model.solve(x, sec, f, hinge_axis=H)
    assert_near_equal(u, u_red, 1e-9)
