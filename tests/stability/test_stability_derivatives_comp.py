"""StabilityDerivatives (OpenMDAO): Nastran's three tables as outputs equal the kernel's, their analytic
q-partials against central differences, the rigid table's independence of q, the restrained limit."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from aeroelastic_components.app.stick_aircraft import aircraft
from aeroelastic_components.stability.stability_derivatives_comp import StabilityDerivatives
from tests.stability.static_aeroelastic_models import clamped_straight_wing_trim

Q = 1.0e4
G = 9.81


@pytest.fixture(scope="module")
def models():
    return {"symmetric": aircraft(half=True, parts=("wing", "canard"))[0],
            "antisymmetric": aircraft(half=True, parts=("wing", "canard"), antisymmetric=True)[0],
            "gmres": aircraft(half=True, parts=("wing", "canard"), dense_below=10)[0]}


def problem(model, q=Q, **options):
    p = om.Problem()
    p.model.add_subsystem("tables", StabilityDerivatives(model=model, **options), promotes=["*"])
    p.setup()
    p.set_val("q", q)
    p.run_model()
    return p


@pytest.mark.parametrize("kind", ["symmetric", "antisymmetric"])
def test_outputs_are_the_kernel_tables(models, kind):
    """Rows coefficient_names(), columns variables, per g with acceleration_unit = g: the kernel's
    ``derivatives`` to 1e-12 relative (the same arithmetic; the tables' entries are O(1))."""
    m = models[kind]
    p = problem(m, acceleration_unit=G)
    t = m.derivatives(Q, acceleration_unit=G).tables
    for k in ("rigid", "elastic_restrained", "elastic_unrestrained"):
        ref = np.array([[t[k][c][v] for v in m.variables] for c in m.coefficient_names()])
        assert p.get_val(k) == pytest.approx(ref, rel=1e-12, abs=1e-12 * np.abs(ref).max())


def test_clamped_model_has_no_unrestrained_table():
    """No SUPORT (clamped): rigid and restrained outputs only, as the kernel's None; equal to 1e-12."""
    model, _, q = clamped_straight_wing_trim()
    p = problem(model, q=q)
    names = [meta["prom_name"] for _, meta in p.model.list_outputs(out_stream=None, prom_name=True)]
    assert sorted(names) == ["elastic_restrained", "rigid"]
    t = model.derivatives(q).tables
    assert t["elastic_unrestrained"] is None
    ref = np.array([[t["elastic_restrained"][c][v] for v in model.variables] for c in model.coefficient_names()])
    assert p.get_val("elastic_restrained") == pytest.approx(ref, rel=1e-12, abs=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("kind", ["symmetric", "antisymmetric", "gmres"])
def test_partials_against_central_differences(models, kind):
    """d(table)/dq vs central differences (the kernel is real: its LU and GMRES are not complex-safe).

    Step h = 1e-3 q. The tables are C (A - q X)^-1 R (rational in q), so the difference's truncation,
    relative, is ~(h |M|)^2 with M = (A - q X)^-1 X (|M| ~ 2e-5 per pressure unit here: ~3e-8); its
    round-off is cond(S) eps |T| / (h |dT/dq|) (each table's solve error over the step). Tolerance 10x
    their sum; a lost term (the q B dGamma of the rigid-body equations) is ~1e-2 of the partial."""
    m = models[kind]
    X = m.C_l @ m.relief.factor.solve(m.B_l.toarray())
    S = m.A - Q * X
    M_norm = np.linalg.norm(np.linalg.solve(S, X), 2)
    h = 1e-3 * Q
    p = problem(m)
    data = p.check_partials(method="fd", form="central", step=h, out_stream=None)
    for k in ("elastic_restrained", "elastic_unrestrained"):
        d = data["tables"][(k, "q")]["J_fwd"]
        t = p.get_val(k)
        roundoff = np.linalg.cond(S) * np.finfo(float).eps * np.linalg.norm(t) / (h * np.linalg.norm(d))
        tol = 10.0 * ((h * M_norm) ** 2 + roundoff)
        assert tol < 1e-6
        assert_check_partials({"tables": {(k, "q"): data["tables"][(k, "q")]}}, atol=1e300, rtol=tol)


def test_rigid_table_does_not_depend_on_q(models):
    """The rigid table is C A^-1 W (u = 0): bit-identical at two dynamic pressures (so its
    q-partial is exactly zero), and none is declared."""
    m = models["symmetric"]
    a, b = problem(m, q=1.0e3), problem(m, q=3.0e4)
    np.testing.assert_array_equal(a.get_val("rigid"), b.get_val("rigid"))
    declared = a.check_partials(method="fd", out_stream=None)["tables"]
    assert ("rigid", "q") not in declared and ("elastic_restrained", "q") in declared


def test_unrestrained_tends_to_restrained_as_stiffened():
    """The kernel test's builder (``aircraft(stiffness=s)``) through the component: elastic unrestrained -
    restrained falls as 1/s (deformation q F / (s K)); ratio of the deviations (all aero columns) between
    s = 10 and s = 100 within 10 (1 +- 2 %: the O(1/s) relative correction, ~0.1 % at s = 10, as there)."""
    dev = {}
    for s in (10.0, 100.0):
        m = aircraft(half=True, parts=("wing", "canard"), stiffness=s)[0]
        p = problem(m)
        cols = [m.variables.index(v) for v in ("ANGLEA", "PITCH", "ELEV")]
        dev[s] = (p.get_val("elastic_unrestrained") - p.get_val("elastic_restrained"))[1:, cols]   # CZ, CMY
    ratio = dev[10.0] / dev[100.0]
    assert np.all(np.abs(ratio / 10.0 - 1.0) < 0.02), ratio


def test_bad_acceleration_unit(models):
    with pytest.raises(ValueError, match="acceleration_unit"):
        problem(models["symmetric"], acceleration_unit=0.0)
