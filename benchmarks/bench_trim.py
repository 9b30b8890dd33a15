"""Benchmark: lift-trimmed analyses and their total derivatives for the reference paper's 6 models.

Case 3 (sea level, Mach 0.4, q = 11348.4 Pa) trimmed to the half-wing lift of a 1 g ATR 72 at its
maximum take-off mass (23 000 kg x g / 2 = 112.8 kN): alpha is the state of a balance, solved by a
Newton around the coupled loop (coupled.StaticAeroelasticPoint, trim=True). The model, design
variables and responses are bench_totals.py's, with the point's lift_target in place of alpha.

Per model: medians of N_RUNS optimiser iterations (every design variable moves, then the trimmed
analysis and the reverse totals are timed), the trim Newton's iterations, and the same with the
baseline trim solver next to it in the same process: the sparse LU of the trim group's assembled
Jacobian (RefinedDirectSolver, the trim's solver before TrimBorderedSolver). The baseline factorises
the dense influence-matrix block inside a sparse LU, slow on the 1800-box meshes, and runs only
with ``--baseline``. Peak memory:
ru_maxrss of the process so far (the high-water mark up to that row).

    python benchmarks/bench_trim.py [--quick] [--baseline] [--markdown FILE]
    (--quick: the two 0.025 m models only)
"""
import sys

import numpy as np

import bench_markdown
import bench_totals
from aeroelastic_components.solvers.openmdao_adapter import iteration_count
from aeroelastic_components.solvers.coupled_linear_solvers import RefinedDirectSolver
from aeroelastic_components.coupling.static_model import FlightPoint
from bench_totals import N_RUNS

LIFT_TARGET = 23000.0 * 9.80665 / 2.0
POINT = FlightPoint("case3", alpha_deg=8.0, mach=0.4, q=11348.4, lift_target=LIFT_TARGET)


def build(element_size, boxes, baseline):
    """bench_totals' problem with the trimmed point; ``baseline``: its trim group solved by the LU."""
    prob, d = bench_totals.build(element_size, boxes, "rev", "lbgs", point=POINT,
                                 flight_input=("case3.lift_target", None))
    if baseline:
        prob.model.model.case3.trim.linear_solver = RefinedDirectSolver(assemble_jac=True)
    return prob, d


def move(prob, k, base):
    """Design k: bench_totals.set_design and the lift target (alpha starts from the last trim)."""
    prob.set_val("case3.lift_target", LIFT_TARGET * (1.0 + bench_totals.set_design(prob, k, base)))


def bench(element_size, boxes, baseline):
    prob, d = build(element_size, boxes, baseline)
    prob.run_model()                                            # warm-up (compiles, builds patterns)
    prob.compute_totals()
    base = bench_totals.sizing_base(prob)
    newton = prob.model.model.case3.trim.nonlinear_solver
    iters, last = [], {}

    def record(k, totals):
        iters.append(iteration_count(newton))                         # (compute_totals runs no Newton)
        last["J"] = totals
    t_an, t_rev = bench_totals.time_iterations(prob, lambda k: move(prob, k, base), record)
    lift = prob.get_val("case3.lift", units="N")[0]
    if abs(lift / prob.get_val("case3.lift_target", units="N")[0] - 1.0) > 1e-8:
        raise RuntimeError(f"trim missed its target: lift {lift} N")
    elements, n_boxes = bench_totals.model_size(d)
    return dict(elements=elements, boxes=n_boxes, analysis=t_an, rev=t_rev,
                iters=int(np.median(iters)), alpha=prob.get_val("case3.alpha")[0],
                dcdi=last["J"]["case3.CDi", "case3.lift_target"][0, 0])


def main(quick=False, baseline=False, markdown=None):
    solvers = ("bordered", "assembled LU") if baseline else ("bordered",)
    print(f"trimmed case 3 (lift {LIFT_TARGET / 1e3:.1f} kN, half wing); medians of {N_RUNS} optimiser iterations; "
          f"the trim group's linear solver: TrimBorderedSolver ('bordered') or RefinedDirectSolver ('assembled LU')")
    print(f"{'elements':>8s} {'boxes':>6s} {'solver':>13s} {'analysis s':>10s} {'Newton it':>9s} {'rev totals s':>12s} "
          f"{'alpha deg':>9s} {'dCDi/dL_target 1/N':>18s} {'peak RSS MB':>11s}")
    md = bench_markdown.Table("", [("elements", "d"), ("boxes", "d"), ("solver", None), ("analysis s", ".3f"),
                                   ("Newton it", "d"), ("rev totals s", ".3f"), ("alpha deg", ".4f"),
                                   ("dCDi/dL_target 1/N", ".6e"), ("peak RSS MB", ".0f")])
    for h, boxes in bench_totals.seed_models(quick):
        for solver in solvers:
            r = bench(h, boxes, solver != "bordered")
            print(f"{r['elements']:8d} {r['boxes']:6d} {solver:>13s} {r['analysis']:10.3f} {r['iters']:9d} "
                  f"{r['rev']:12.3f} {r['alpha']:9.4f} {r['dcdi']:18.6e} {bench_totals.peak_rss_mb():11.0f}",
                  flush=True)
            md.add(r["elements"], r["boxes"], solver, r["analysis"], r["iters"], r["rev"], r["alpha"], r["dcdi"],
                   bench_totals.peak_rss_mb())
    bench_markdown.write(markdown, "Lift-trimmed points (bench_trim.py)", [md],
                         intro=f"Case 3 trimmed to {LIFT_TARGET / 1e3:.1f} kN (half wing), bench_totals' design "
                               f"variables with lift_target in place of alpha; medians of {N_RUNS} optimiser "
                               "iterations")


if __name__ == "__main__":
    path, argv = bench_markdown.markdown_option()
    main(quick="--quick" in argv, baseline="--baseline" in argv, markdown=path)
