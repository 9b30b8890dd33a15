"""Rigid-body modes of the free model, positive definiteness when clamped, hinge formulation vs reduction."""
import numpy as np
import pytest
import scipy.linalg as sla
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.structures import AL2024, BeamModel
from tests.structures.structures_testlib import uniform, wing_winglet
from tests.tolerances import beam_solve_bound, gamma, lu_solve_bound, rel_tol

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
    # K is symmetric; the two triple products sum m <= 64 terms per entry in different orders:
    # they differ by at most 2 gamma_64 |N|^T |K| |N|
    aKr = (abs(N).T @ abs(K) @ abs(N)).toarray()
    assert_near_equal(Kr, Kr.T, 2 * gamma(64) * np.linalg.norm(aKr) / np.linalg.norm(Kr))
    lam = np.linalg.eigvalsh(Kr)
    # zero-energy modes: exact zeros of the exact Kr, moved by the assembly round-off (gamma_64 |Kr|)
    # and the backward-stable eigensolver (gamma_n ||Kr||) by at most their 2-norm (Weyl)
    tol = (gamma(64) + gamma(Kr.shape[0])) * np.linalg.norm(aKr, 2)
    assert np.sum(np.abs(lam) < tol) == 6
    assert lam[6] > 1e3 * tol            # the 7th mode has real strain energy, clear of round-off
    # the rigid motions themselves: a rigid rotation about z has zero energy
    rot = np.zeros(lay.n_dof).reshape(-1, 6)
    w = np.array([0.3, -0.2, 1.0])
    rot[:, :3] = np.cross(w, x)
    rot[:, 3:] = w
    q = np.linalg.lstsq(N.toarray(), rot.ravel(), rcond=None)[0]
    # zero in exact arithmetic: q^T Kr q sums terms |q|^T |Kr| |q| to zero (gamma_n each product),
    # plus the assembly's gamma_64 |N|^T |K| |N| and q's own lstsq round-off (residual ~ gamma_n |q|)
    aq = np.abs(q)
    assert abs(q @ Kr @ q) < (2 * gamma(Kr.shape[0]) + gamma(64)) * (aq @ aKr @ aq) \
        + 2 * gamma(Kr.shape[0]) * np.linalg.norm(aKr, 2) * (q @ q)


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
    q = np.linalg.solve(Kr, N.T @ f)
    u_red = N @ q
    u = model.solve(x, sec, f, hinge_axis=H)
    # two systems for one structure, each solution to its solve's first-order bound
    # (tests/tolerances.py; the dense LU of SPD Kr has the growth of splu's estimate or less)
    du = beam_solve_bound(model, x, sec, u, H) + abs(N) @ lu_solve_bound(Kr, q)
    assert_near_equal(u, u_red, rel_tol(du, u_red))
