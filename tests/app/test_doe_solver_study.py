"""Coupled-solver study (problems/solver_study.py) on the small ATR 72-like model: agreement, iterations, theory."""
import pytest

from tests.app.doe_models import doe_definition
from problems.solver_study import SOLVERS, format_table, run_study


@pytest.fixture(scope="module")
def study():
    rows = run_study(models={"small": doe_definition()}, progress=None)
    return rows, format_table(rows)


def test_converged_solvers_agree_to_1e8(study):
    rows, _ = study
    converged = [r for r in rows if r["converged"]]
    # every (case, coupling) group has a reference; the linear coupling converges with every solver
    assert all(r["converged"] for r in rows if r["coupling"] == "linear")
    for r in converged:
        assert r["du_rel"] <= 1e-8 and r["dCL_rel"] <= 1e-8, (r["case"], r["coupling"], r["solver"], r["du_rel"])
    # linear (SOL 144) and nonlinear coupling are different physics: they must differ, by O(u) terms
    for case in ("case1", "case3"):
        lin = next(r for r in converged if r["case"] == case and r["coupling"] == "linear")
        non = next(r for r in converged if r["case"] == case and r["coupling"] == "nonlinear")
        assert abs(lin["CL"] - non["CL"]) / abs(lin["CL"]) > 1e-6


def test_printed_table_shows_the_iterations_run(study, capsys):
    rows, table = study
    print(table)
    printed = capsys.readouterr().out.splitlines()
    body = [ln for ln in printed if ln.startswith("| small |")]
    assert len(body) == len(rows) == 3 * 2 * len(SOLVERS)
    for line, r in zip(body, rows):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[1] == r["case"] and cells[3] == r["coupling"] and cells[4] == r["solver"]
        assert int(cells[6]) == r["iterations"] and int(cells[7]) == r["linear_iterations"]
        assert cells[5] == ("yes" if r["converged"] else f"NO: {r['reason']}")


def test_newton_solves_the_linear_coupling_in_one_step(study):
    # SOL 144 coupling: the residual is linear in the states, so one exact Newton step solves it
    rows, _ = study
    for r in rows:
        if r["coupling"] == "linear" and r["nonlinear_solver"] == "newton" and r["case"] in ("case1", "case3"):
            assert r["iterations"] == 1, (r["case"], r["solver"], r["residuals"])


def test_block_gauss_seidel_contracts_by_q_over_q_div(study):
    """NLBGS on the linear coupling iterates Gamma <- q M Gamma + c (M = C K^-1 B): its asymptotic
    contraction is the spectral radius q max|lambda(M)| = q / q_div when the dominant eigenvalue is
    the real divergence one (static_aeroelastic.divergence_pressure). Checked to 2 %."""
    rows, _ = study
    for r in rows:
        if r["coupling"] == "linear" and r["solver"] == "NLBGS":
            assert r["rate"] == pytest.approx(r["q"] / r["q_div"], rel=0.02), (r["case"], r["rate"])


def test_gmres_stays_cheap_near_divergence(study):
    # at 0.9 q_div block Gauss-Seidel contracts by 0.9 per sweep (its 1e-12 tolerance needs
    # log(1e-12)/log(0.9) = 262 > 200 sweeps: it stops at its cap), while GMRES with the one-sweep
    # preconditioner needs a handful of Krylov vectors
    rows, _ = study
    pick = {(r["coupling"], r["solver"]): r for r in rows if r["case"] == "div90"}
    lbgs, gmres = pick[("linear", "Newton + LNBGS")], pick[("linear", "Newton + GMRES(BGS)")]
    assert gmres["converged"] and gmres["iterations"] == 1
    assert gmres["linear_iterations"] * 10 < lbgs["linear_iterations"]
