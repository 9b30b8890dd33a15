"""Coupled-solver study: the same static aeroelastic analysis solved by every coupled-solver choice.

Models: the ATR 72 wing-box model file (``problems/models/atr72_wingbox.toml``) on the paper's
coarsest (0.025 m beam elements, 600 + 200 boxes) and finest (0.005 m, 1350 + 450 boxes) meshes.
Cases: the paper's case 1 (alpha 3 deg, q = 11348.4 Pa) and case 3 (alpha 8 deg, same q), and a
case near divergence: alpha 3 deg at q = 0.9 q_div, with q_div the model's SOL 144 divergence
pressure (``static_aeroelastic.divergence_pressure``). Mach 0.4 throughout.

Solvers (``CouplingOptions``): Newton with plain block Gauss-Seidel sweeps ('plain_bgs',
OpenMDAO's LinearBlockGS), with the same sweeps accelerated by GMRES ('lbgs', the default,
coupled_linear_solvers.LoopBlockGS), with a direct solve of the assembled coupled Jacobian
('direct') and with OpenMDAO's ScipyKrylov GMRES preconditioned by one block Gauss-Seidel sweep
('krylov'); nonlinear block Gauss-Seidel without and with Aitken relaxation;
each with the linear (SOL 144, jig-shape aero) and the nonlinear (deformed-shape aero) coupling.

For every run: converged or not (and why), nonlinear iterations, linear iterations (sum over the
Newton steps, GMRES/LNBGS), the residual history (each solver's own convergence norm: Newton the
coupled group's scaled residuals, NLBGS the change of its outputs), its asymptotic contraction
rate, the final scaled residual (the same measure for all), the wall time of the solve (setup
excluded; one warm-up analysis first so that numba compilation is not counted) and the agreement
of u_struct and CL with the reference run of the same model, case and coupling (the converged
run with the smallest final residual). Prints the table and saves the residual-history PNG.

Run: ``python problems/solver_study.py [--quick | --meshes coarse fine] [--out DIR]``
(``--quick``: coarse model only); writes ``solver_study_<meshes>.md`` and ``.png`` into DIR.
"""
import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import openmdao.api as om

from aeroelastic_components.solvers.openmdao_adapter import iteration_count, scaled_residuals, subsystem, watch_norms
from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.app.model_file import load_model
from aeroelastic_components.app.paper_cases import model_definition
from aeroelastic_components.stability.static_aeroelastic import divergence_pressure
from aeroelastic_components.coupling.static_model import FlightPoint, ModelDefinition, build_problem

MODELS_DIR = Path(__file__).resolve().parent / "models"
DEFAULT_MODEL = MODELS_DIR / "atr72_wingbox.toml"
MACH = 0.4
SEED_Q = 11348.4            # Pa, sea level, seed eq. 20
DIVERGENCE_FRACTION = 0.9

SOLVERS = (
    # label, nonlinear solver, linear solver
    ("Newton + LNBGS", "newton", "plain_bgs"),
    ("Newton + GMRES-LNBGS", "newton", "lbgs"),
    ("Newton + Direct", "newton", "direct"),
    ("Newton + GMRES(BGS)", "newton", "krylov"),
    ("NLBGS", "nlbgs", "lbgs"),
    ("NLBGS + Aitken", "nlbgs_aitken", "lbgs"),
)
COUPLINGS = ("linear", "nonlinear")


MESHES = {"coarse": (0.025, "coarse"), "fine": (0.005, "fine")}
"""The paper's coarsest and finest models: (beam element size m, box mesh)."""


def seed_models(meshes=("coarse", "fine"), model_path=DEFAULT_MODEL):
    """{name: ModelDefinition}: the model file on the seed meshes named in ``meshes`` (keys of MESHES)."""
    base = ModelDefinition.from_model(load_model(model_path))
    models = {}
    for key in meshes:
        if key not in MESHES:
            raise ValueError(f"solver study: meshes must be among {sorted(MESHES)}, got {key!r}")
        d = model_definition(base, *MESHES[key])
        fw = d.folding_wing()
        models[f"{key} {fw.beam_layout.n_elements} el + {fw.aero_layout.n_boxes} boxes"] = d
    return models


def study_cases(q_div):
    """The three flight points of the study for a model with divergence pressure q_div (Pa)."""
    return [FlightPoint("case1", alpha_deg=3.0, mach=MACH, q=SEED_Q),
            FlightPoint("case3", alpha_deg=8.0, mach=MACH, q=SEED_Q),
            FlightPoint("div90", alpha_deg=3.0, mach=MACH, q=DIVERGENCE_FRACTION * q_div)]


def _hook_norms(solver):
    """Record every residual norm the solver computes (its convergence measure), iteration 0 first."""
    norms = []
    watch_norms(solver, lambda norm: norms.append(float(norm)))
    return norms


def _hook_linear_iterations(solver):
    """Record the iteration count of every linear solve (0 for a direct solve)."""
    counts = []
    original = solver.solve

    def solve(mode, rel_systems=None):
        out = original(mode, rel_systems)
        counts.append(int(iteration_count(solver)))
        return out

    solver.solve = solve
    return counts


def run_one(definition, point, coupling, nonlinear_solver, linear_solver):
    """One analysis; returns a dict row (without the agreement columns)."""
    d = replace(definition, solver=CouplingOptions(coupling=coupling, nonlinear_solver=nonlinear_solver,
                                                   linear_solver=linear_solver))
    prob = build_problem(d, [point], geometry_partials=False)
    prob.final_setup()
    coupled = subsystem(prob.model, f"model.{point.name}.coupled")
    norms = _hook_norms(coupled.nonlinear_solver)
    lin = _hook_linear_iterations(coupled.linear_solver)
    row = dict(case=point.name, q=point.q, alpha=point.alpha_deg, coupling=coupling,
               nonlinear_solver=nonlinear_solver, linear_solver=linear_solver)
    t0 = time.perf_counter()
    try:
        prob.run_model()
        converged, reason = True, ""
    except (om.AnalysisError, ValueError) as err:
        # not converged (AnalysisError) or a state the model refuses (ValueError, e.g. the
        # deformed lattice folding onto itself): a failed run, with its reason
        converged, reason = False, str(err).strip().splitlines()[-1].split("Error calling")[-1][-110:]
    wall = time.perf_counter() - t0
    # the same measure for every solver: the coupled group's residual norm at the final state
    # (NLBGS stops on the change of its outputs, Newton on this residual)
    try:
        # Newton's measure: scaled residuals (res_ref)
        final_residual = float(np.linalg.norm(scaled_residuals(coupled)))
    except ValueError:          # the failed state is not even evaluable (folded lattice)
        final_residual = float("nan")
    u = prob.get_val(f"{point.name}.u_struct").copy()
    cl = float(prob.get_val(f"{point.name}.CL")[0])
    finite = bool(np.all(np.isfinite(u)) and np.isfinite(cl))
    row.update(converged=converged and finite, reason=reason if finite else (reason or "non-finite answer"),
               iterations=iteration_count(coupled.nonlinear_solver), linear_iterations=int(sum(lin)),
               residuals=list(norms), final_residual=final_residual, wall=wall, u_struct=u, CL=cl,
               max_translation=float(prob.get_val(f"{point.name}.max_translation")[0]))
    return row


def asymptotic_rate(residuals, n=5):
    """Mean contraction factor of the last n steps, (r[-1] / r[-1-n])^(1/n) (nan if too short)."""
    r = np.asarray(residuals, dtype=float)
    if r.size < n + 1 or not np.all(r[-1 - n:] > 0):
        return float("nan")
    return float((r[-1] / r[-1 - n]) ** (1.0 / n))


def _agreement(rows):
    """Add du_rel = max|u - u_ref| / max|u_ref| and dCL_rel vs the reference of the same model/case/coupling.

    Reference: the converged run of that model, case and coupling with the smallest final residual.
    """
    refs = {}
    for r in rows:
        key = (r["model"], r["case"], r["coupling"])
        if r["converged"] and (key not in refs or r["final_residual"] < refs[key]["final_residual"]):
            refs[key] = r
    for r in rows:
        ref = refs.get((r["model"], r["case"], r["coupling"]))
        r["reference"] = None if ref is None else ref["solver"]
        if ref is None or not r["converged"]:
            r["du_rel"] = r["dCL_rel"] = float("nan")
            continue
        r["du_rel"] = float(np.max(np.abs(r["u_struct"] - ref["u_struct"])) / np.max(np.abs(ref["u_struct"])))
        r["dCL_rel"] = abs(r["CL"] - ref["CL"]) / abs(ref["CL"])


def _warm_up(definition):
    """One analysis before timing anything: numba JIT compilation happens once per process."""
    pt = FlightPoint("warmup", alpha_deg=3.0, mach=MACH, q=SEED_Q)
    build_problem(definition, [pt], geometry_partials=False).run_model()


def run_study(models=None, quick=False, couplings=COUPLINGS, solvers=SOLVERS, progress=print):
    """Run every solver on every model and case; return the rows (list of dict).

    Parameters
    ----------
    models : {name: ModelDefinition} or None (``seed_models()``, coarse only if quick)
    quick : bool, coarse seed model only (when ``models`` is None)
    couplings, solvers : subsets of COUPLINGS / SOLVERS
    progress : callable(str) or None, one line per run

    Each row: model, q_div (Pa), case, q (Pa), alpha (deg), coupling, solver (label),
    nonlinear_solver, linear_solver, converged, reason, iterations (nonlinear), linear_iterations,
    residuals (list of the solver's own convergence norms, iteration 0 first), final_residual
    (coupled residual norm at the end, the same measure for all solvers), wall (s), u_struct, CL, max_translation (m),
    reference (label of the reference solver), du_rel, dCL_rel, rate (asymptotic contraction factor
    of the residual history; block Gauss-Seidel on the linear coupling: theory q / q_div when the
    dominant eigenvalue of C K^-1 B is the real divergence one).
    """
    if models is None:
        models = seed_models(("coarse",) if quick else ("coarse", "fine"))
    rows = []
    _warm_up(next(iter(models.values())))
    for name, definition in models.items():
        q_div = divergence_pressure(definition, mach=MACH, mode_shape=False).q_div
        if not np.isfinite(q_div):
            raise ValueError(f"solver study: model {name!r} has no divergence (q_div = inf): no near-divergence case")
        for point in study_cases(q_div):
            for coupling in couplings:
                for label, nl, ls in solvers:
                    row = run_one(definition, point, coupling, nl, ls)
                    row.update(model=name, q_div=q_div, solver=label, rate=asymptotic_rate(row["residuals"]))
                    rows.append(row)
                    if progress is not None:
                        progress(f"  {name} | {point.name} | {coupling:9s} | {label:20s} | "
                                 f"{'ok' if row['converged'] else 'FAILED'} {row['iterations']} it, {row['wall']:.2f} s")
    _agreement(rows)
    return rows


def format_table(rows):
    """The study table as text (Markdown): one line per run."""
    head = ("| model | case | q (Pa) | coupling | solver | converged | NL it | lin it | wall (s) | "
            "residual history | rate | final residual | max|du|/max|u| | dCL/CL |")
    lines = [head, "|" + "---|" * 14]
    for r in rows:
        res = r["residuals"]
        hist = " ".join(f"{x:.0e}" for x in (res if len(res) <= 5 else [res[0], res[1], res[2], res[-2], res[-1]]))
        if len(res) > 5:
            hist = hist.split(" ", 3)
            hist = " ".join(hist[:3]) + " ... " + hist[3]
        conv = "yes" if r["converged"] else f"NO: {r['reason']}"
        agree = (f"{r['du_rel']:.1e} | {r['dCL_rel']:.1e}" if r["converged"] and r["reference"] != r["solver"]
                 else ("ref | ref" if r["converged"] else "- | -"))
        lines.append(f"| {r['model']} | {r['case']} | {r['q']:.6g} | {r['coupling']} | {r['solver']} | {conv} | "
                     f"{r['iterations']} | {r['linear_iterations']} | {r['wall']:.3f} | {hist} | {r['rate']:.3f} | {r['final_residual']:.1e} | "
                     f"{agree} |")
    return "\n".join(lines)


def plot_residuals(rows, path):
    """Residual history (semilog) per model x case, one line per coupling/solver; saves a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(dict.fromkeys((r["model"], r["case"]) for r in rows))
    models = list(dict.fromkeys(k[0] for k in keys))
    cases = list(dict.fromkeys(k[1] for k in keys))
    fig, axes = plt.subplots(len(models), len(cases), figsize=(5.0 * len(cases), 3.8 * len(models)), squeeze=False)
    styles = {"linear": "-", "nonlinear": "--"}
    colors = {label: f"C{k}" for k, (label, _, _) in enumerate(SOLVERS)}
    for i, m in enumerate(models):
        for j, c in enumerate(cases):
            ax = axes[i, j]
            for r in rows:
                if (r["model"], r["case"]) != (m, c) or not r["residuals"]:
                    continue
                res = np.maximum(np.array(r["residuals"]), 1e-300)
                ax.semilogy(np.arange(len(res)), res, styles[r["coupling"]], color=colors.get(r["solver"], "k"),
                            marker="." if len(res) < 40 else None,
                            label=f"{r['solver']} ({r['coupling']}){'' if r['converged'] else ' FAILED'}")
            ax.set_title(f"{m}\n{c} (q = {next(r['q'] for r in rows if r['case'] == c and r['model'] == m):.0f} Pa)",
                         fontsize=8)
            ax.set_xlabel("nonlinear iteration")
            ax.set_ylabel("residual norm (Newton: scaled residual,\nNLBGS: output change)", fontsize=7)
            ax.grid(True, which="both", lw=0.3)
    axes[0, -1].legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="coarse model only")
    parser.add_argument("--meshes", nargs="+", choices=sorted(MESHES), help="seed meshes (default: coarse fine)")
    parser.add_argument("--out", default=".", help="folder of solver_study.md and solver_study_residuals.png")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    meshes = args.meshes or (["coarse"] if args.quick else ["coarse", "fine"])
    rows = run_study(models=seed_models(meshes))
    table = format_table(rows)
    print(table)
    tag = "_".join(meshes)
    (out / f"solver_study_{tag}.md").write_text(table + "\n")
    print(f"wrote {out / f'solver_study_{tag}.md'}")
    print(f"wrote {plot_residuals(rows, out / f'solver_study_residuals_{tag}.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
