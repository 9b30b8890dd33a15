"""StaticTrim + TrimFunctionals (OpenMDAO): the kernel's trim, check_partials (complex step) and check_totals
of a trimmed free model (alpha and the control as states) against finite differences."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_check_totals

from aeroelastic_components.stability.static_trim_comp import StaticTrim, TrimFunctionals
from aeroelastic_components.app.stick_aircraft import aircraft

FREE = ("ANGLEA", "ELEV")
FWD_ON_PURPOSE = pytest.mark.filterwarnings("ignore:Inefficient choice of derivative mode")
Q = 1.0e4


@pytest.fixture(scope="module")
def canard():
    return aircraft(half=True, parts=("wing", "canard"), control="canard")[0]


def problem(model, totals=False, mode="auto"):
    p = om.Problem()
    p.model.add_subsystem("trim", StaticTrim(model=model, free=FREE), promotes=["*"])
    p.model.add_subsystem("out", TrimFunctionals(model=model, free=FREE), promotes=["*"])
    if totals:
        for v in ("q", "URDD3", "incidence"):
            p.model.add_design_var(v)
        p.model.add_objective("coefficients", index=1)
        p.model.add_constraint("trim_values", indices=[0, 4], equals=0.0)      # ANGLEA, ELEV
        tip = int(np.argmax(model.frame.graph.x[:, 1]))
        p.model.add_constraint("u", indices=[6 * tip + 2], upper=1.0)            # the wing tip's plunge
        p.model.add_constraint("hinge_moments", upper=0.0)
    p.setup(force_alloc_complex=True, mode=mode)
    p.set_val("q", Q)
    p.set_val("URDD3", -9.81)
    p.run_model()
    return p


def test_solution_is_the_kernel_trim(canard):
    """The component's solve is the kernel's trim, and it zeroes the component's residuals (round-off:
    1e-10 of each residual block's terms)."""
    p = problem(canard)
    res = canard.solve(Q, {"PITCH": 0.0, "URDD3": -9.81, "URDD5": 0.0}, FREE)
    assert p.get_val("x_free") == pytest.approx([res.values[v] for v in FREE], rel=1e-12)
    assert p.get_val("coefficients") == pytest.approx([res.coefficients[c] for c in ("CX", "CZ", "CMY")],
                                                      rel=1e-12, abs=1e-14)
    assert p.get_val("hinge_moments")[0] == pytest.approx(res.hinge_moments["ELEV"], rel=1e-12)
    inputs = {k: p.get_val(k) for k in ("q", "PITCH", "URDD3", "URDD5", "incidence")}
    outputs = {k: p.get_val(k) for k in ("gamma", "u_l", "x_free")}
    r = {}
    p.model.trim.apply_nonlinear(inputs, outputs, r)
    m = canard
    scale = {"gamma": np.abs(m.A).max() * np.abs(outputs["gamma"]).max(),
             "u_l": abs(m.frame.K_qq).max() * np.abs(outputs["u_l"]).max(),
             "x_free": np.abs(m.D_sup.T @ (m.frame.M_qq @ m.D_acc)).max() * 9.81}
    for k, v in r.items():
        assert np.abs(v).max() <= 1e-10 * scale[k], k


def test_partials(canard):
    """Analytic partials vs complex step (the residuals are polynomial in inputs and states: cs exact)."""
    p = problem(canard)
    data = p.check_partials(method="cs", compact_print=True, out_stream=None)
    assert_check_partials(data, atol=1e-8, rtol=1e-8)


@FWD_ON_PURPOSE
@pytest.mark.parametrize("mode", ["fwd", "rev"])
def test_totals_trimmed_free_model(canard, mode):
    """d(CZ, alpha, delta, hinge moment)/d(q, URDD3, incidence) vs central finite differences to 1e-5
    (step 1e-4 relative: the outputs are smooth rational functions of q, truncation ~1e-8; URDD3 and the
    incidence enter linearly), through solve_linear's forward elimination and its transpose."""
    p = problem(canard, totals=True, mode=mode)
    data = p.check_totals(method="fd", form="central", step=1e-4, step_calc="rel_avg", out_stream=None)
    assert_check_totals(data, atol=1e-5, rtol=1e-5)


@FWD_ON_PURPOSE
def test_fwd_rev_and_iterative_totals_agree(canard):
    """The forward elimination and its transpose (``respond`` / ``respond_adjoint``) give the same totals,
    on the dense aeroelastic LU and on the GMRES path (dense_below=10), to 1e-10 of each block's largest
    entry: the dense solves are backward stable on the same factors (the trimmed system's condition ~1e2:
    ~1e-13; measured 4e-13); GMRES stops at a 1e-13 relative residual of an operator of condition ~1
    (q / q_div ~ 0.006), and the q-partials of q H Gamma are up to ~1e2 below their two terms (measured
    1e-11). And the physics of a trim: the twist changes no CZ (lift = weight), to 1e-12 of one box's
    CZ per radian."""
    gmres = aircraft(half=True, parts=("wing", "canard"), control="canard", dense_below=10)[0]
    tot = {(name, mode): problem(m, totals=True, mode=mode).compute_totals()
           for name, m in (("dense", canard), ("gmres", gmres)) for mode in ("fwd", "rev")}
    ref = tot["dense", "fwd"]
    for key, value in ref.items():
        if key == ("coefficients", "incidence"):
            cz_box = np.abs(canard.coefficient_rows()[2]).max()
            assert np.abs(value).max() <= 1e-12 * cz_box
            continue
        for other in (("dense", "rev"), ("gmres", "fwd"), ("gmres", "rev")):
            assert np.abs(tot[other][key] - value).max() <= 1e-10 * np.abs(value).max(), (key, other)


@FWD_ON_PURPOSE
def test_totals_clamped_model():
    """No SUPORT (no x_free, no controls): check_totals of the restrained model, both modes, as above."""
    from tests.stability.static_aeroelastic_models import clamped_straight_wing_trim
    model, _, q = clamped_straight_wing_trim()
    for mode in ("fwd", "rev"):
        p = om.Problem()
        p.model.add_subsystem("trim", StaticTrim(model=model, free=()), promotes=["*"])
        p.model.add_subsystem("out", TrimFunctionals(model=model, free=()), promotes=["*"])
        for v in ("q", "ANGLEA", "incidence"):
            p.model.add_design_var(v)
        p.model.add_objective("coefficients", index=1)
        p.model.add_constraint("u", indices=[model.frame.graph.n_dof - 4], upper=1.0)    # the tip's plunge
        p.setup(mode=mode)
        p.set_val("q", q)
        p.set_val("ANGLEA", 0.02)
        p.run_model()
        data = p.check_totals(method="fd", form="central", step=1e-4, step_calc="rel_avg", out_stream=None)
        assert_check_totals(data, atol=1e-5, rtol=1e-5)


@FWD_ON_PURPOSE
@pytest.mark.parametrize("mode", ["fwd", "rev"])
@pytest.mark.parametrize("response", ["trim_values", "u", "x_free"])
def test_totals_of_one_response_alone(canard, response, mode):
    """One response (a trim value, a displacement, the state x_free itself) w.r.t. the incidence alone, as
    check_totals above (1e-5). With declared partials OpenMDAO's relevance graph linked the incidence to
    gamma only (the partials declared), not to x_free and u_l through the coupled residuals, so these
    totals came out zero; StaticTrim is matrix free for that reason."""
    p = om.Problem()
    p.model.add_subsystem("trim", StaticTrim(model=canard, free=FREE), promotes=["*"])
    p.model.add_subsystem("out", TrimFunctionals(model=canard, free=FREE), promotes=["*"])
    p.model.add_design_var("incidence")
    tip = int(np.argmax(canard.frame.graph.x[:, 1]))
    index = {"trim_values": [0, 4], "u": [6 * tip + 2], "x_free": [0, 1]}[response]
    p.model.add_constraint(response, indices=index, upper=1.0)
    p.setup(mode=mode)
    p.set_val("q", Q)
    p.set_val("URDD3", -9.81)
    p.run_model()
    data = p.check_totals(method="fd", form="central", step=1e-3, out_stream=None)
    assert np.abs(next(iter(data.values()))["J_fd"]).max() > 0.0
    assert_check_totals(data, atol=1e-5, rtol=1e-5)
