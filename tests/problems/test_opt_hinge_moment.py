"""problems/opt_hinge_moment.py on a reduced mesh, for both winglet models: SLSQP success, stress and lift
constraints held at every cant and case, the sum of squared hinge moments reduced by > 50 %, KKT
conditions from analytic totals. The twisting winglet's schedule reaches cant 90 deg."""

import numpy as np
import pytest

import problems.opt_hinge_moment as p2

from tests.problems.kkt import kkt_check


CASES = [p2.CASES[0], p2.CASES[2]]
CANTS = {"incidence": (0.0, 60.0), "twisting": (0.0, 90.0)}


@pytest.fixture(scope="module", params=["incidence", "twisting"])
def optimum(request, tmp_path_factory):
    # reduced: cants 0 and 60 (incidence) or 90 (twisting) deg, cases 1 (alpha 3) and 3 (alpha 8) at sea level
    mode = request.param
    plot = tmp_path_factory.mktemp(f"hinge_{mode}")
    return mode, plot, p2.main(wing_boxes=(3, 8), winglet_boxes=(3, 3), element_size=0.25, cants=CANTS[mode],
                               cases=CASES, twist_mode=mode, plot=plot)


def test_hinge_moment_plot_written(optimum):
    mode, plot, _ = optimum
    png = plot / f"hinge_moment_vs_cant_{mode}.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_hinge_moment_optimum(optimum):
    mode, _, (prob, J0, H0, result) = optimum
    assert result.success
    assert prob.get_val("objective.objective")[0] < 0.5 * J0          # stated margin: > 50 % lower
    cons = prob.model.get_constraints()
    for name, meta in cons.items():
        v = prob.get_val(name)[0]
        if meta["upper"] is not None and meta["upper"] < 1e29:
            assert v <= meta["upper"] + 1e-6, name
        if meta["lower"] is not None and meta["lower"] > -1e29:
            assert v >= meta["lower"] * (1 - 1e-6), name
    H = p2.hinge_table(prob, CANTS[mode], CASES)
    # at the start every case pushes the winglet up (positive hinge moment: lift on the winglet);
    # the optimum turns the winglet nose-down, so the low-alpha cases change sign
    assert np.all(H0 > 0)
    assert prob.get_val("winglet_twist")[0] < 0
    kkt = kkt_check(prob)
    print("KKT residual", kkt.residual, "free DVs", kkt.n_free, "active rows", kkt.n_active, kkt.multipliers)
    assert kkt.residual < 1e-3
    assert not kkt.sign_violations, kkt.sign_violations
