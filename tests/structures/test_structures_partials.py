"""check_partials of every structures component (complex step), with assert_check_partials."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from aeroelastic_components.structures import (BeamInternalLoads, BeamMass, BeamSolver, BeamStress, StressKS,
                                               WingBoxSection)
from tests.structures.structures_testlib import wing_winglet


def _frame():
    lay, x = wing_winglet(4, 2, 60.0)
    x = x.copy()
    x[:, 0] += 0.04 * x[:, 1] + 0.1 * x[:, 2]             # sweep so that every coordinate matters
    return lay, x


def _set_props(p, ne, rng):
    p["A"] = 0.01 * (1 + 0.1 * rng.random(ne))
    p["I1"] = 3e-5 * (1 + rng.random(ne))
    p["I2"] = 1e-5 * (1 + rng.random(ne))
    p["I12"] = 2e-6 * rng.random(ne)
    p["J"] = 2e-5 * (1 + rng.random(ne))
    p["shear_area_1"] = 0.004 * (1 + rng.random(ne))
    p["shear_area_2"] = 0.005 * (1 + rng.random(ne))


def _check(p, method="cs"):
    data = p.check_partials(method=method, compact_print=True, out_stream=None)
    assert_check_partials(data, atol=1e-8, rtol=1e-8)
    return data


@pytest.mark.parametrize("k_h", [np.inf, 3.0e4])
def test_beam_solver_partials(k_h):
    lay, x = _frame()
    rng = np.random.default_rng(0)
    p = om.Problem()
    p.model.add_subsystem("beam", BeamSolver(layout=lay, hinge_stiffness=k_h), promotes=["*"])
    p.setup(force_alloc_complex=True)
    p["x_struct0"] = x
    _set_props(p, lay.n_elements, rng)
    p["hinge_axis"] = [1.0, 0.1, 0.05]
    p["f_struct"] = rng.standard_normal(lay.n_dof) * 100
    p.run_model()
    # residual partials hold at any state: check them away from the solution too (at the solution
    # the locked hinge's d R / d h is ~0 and the complex-step reference is only round-off there)
    p["u_struct"] = rng.standard_normal(lay.n_dof) * 1e-3
    _check(p)


def test_internal_loads_partials():
    """Recovered loads are independent of k_h (nodal equilibrium), so one hinged layout covers both."""
    lay, x = _frame()
    rng = np.random.default_rng(1)
    p = om.Problem()
    p.model.add_subsystem("loads", BeamInternalLoads(layout=lay), promotes=["*"])
    p.setup(force_alloc_complex=True)
    p["x_struct0"] = x
    _set_props(p, lay.n_elements, rng)
    p["hinge_axis"] = [1.0, -0.1, 0.2]
    p["f_struct"] = rng.standard_normal(lay.n_dof) * 100
    p["u_struct"] = rng.standard_normal(lay.n_dof) * 1e-3
    p.run_model()
    _check(p)


def test_wingbox_stress_ks_mass_partials():
    lay, x = _frame()
    ne = lay.n_elements
    rng = np.random.default_rng(2)
    p = om.Problem()
    p.model.add_subsystem("box", WingBoxSection(n_elem=ne), promotes=["*"])
    p.model.add_subsystem("stress", BeamStress(n_elem=ne), promotes=["*"])
    p.model.add_subsystem("ks", StressKS(n_stress=8 * ne, rho=30.0))
    p.model.add_subsystem("mass", BeamMass(layout=lay), promotes=["*"])
    p.model.connect("von_mises", "ks.von_mises", src_indices=np.arange(8 * ne), flat_src_indices=True)
    p.setup(force_alloc_complex=True)
    p["x_struct0"] = x
    p["chord"] = 2.0 + rng.random(ne)
    p["thickness_to_chord"] = 0.12 + 0.05 * rng.random(ne)
    p["t_skin"] = 0.003 + 0.002 * rng.random(ne)
    p["t_spar"] = 0.004 + 0.004 * rng.random(ne)
    p["element_loads"] = rng.standard_normal((ne, 2, 6)) * np.array([1e4, 1e3, 3e3, 2e3, 2e4, 5e4])
    p.run_model()
    data = _check(p)
    assert set(data) == {"box", "stress", "ks", "mass"}


def test_beam_stress_partials_with_I12():
    """BeamStress alone with I12 != 0 and non-zero recovery coefficients on every term."""
    ne = 3
    rng = np.random.default_rng(3)
    p = om.Problem()
    p.model.add_subsystem("stress", BeamStress(n_elem=ne, n_points=3), promotes=["*"])
    p.setup(force_alloc_complex=True)
    p["element_loads"] = rng.standard_normal((ne, 2, 6)) * 1e3
    p["A"], p["I1"], p["I2"], p["I12"] = 0.01, 4e-5, 2e-5, 5e-6
    for key, scale in (("rec_y", 0.1), ("rec_z", 0.05), ("rec_tau_T", 500.0), ("rec_tau_Vy", 50.0),
                       ("rec_tau_Vz", 60.0)):
        p[key] = rng.standard_normal((ne, 3)) * scale
    p.run_model()
    _check(p)


def test_no_hinge_straight_beam_partials():
    """Layout without a hinge (no hinge_axis input / hinge_moment output), swept straight beam."""
    from tests.structures.structures_testlib import straight_beam
    lay, x = straight_beam(4, 3.0, axis=(0.3, 1.0, 0.1))
    rng = np.random.default_rng(4)
    p = om.Problem()
    p.model.add_subsystem("beam", BeamSolver(layout=lay), promotes=["*"])
    p.model.add_subsystem("loads", BeamInternalLoads(layout=lay), promotes=["*"])
    p.setup(force_alloc_complex=True)
    p["x_struct0"] = x
    _set_props(p, lay.n_elements, rng)
    p["f_struct"] = rng.standard_normal(lay.n_dof) * 100
    p.run_model()
    p["u_struct"] = rng.standard_normal(lay.n_dof) * 1e-3
    _check(p)
