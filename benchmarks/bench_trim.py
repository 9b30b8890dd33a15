"""Benchmark: lift-trimmed analyses and their total derivatives for the seed's 6 models.

Case 3 (sea level, Mach 0.4, q = 11348.4 Pa) trimmed to the half-wing lift of a 1 g ATR 72 at its
maximum take-off mass (23 000 kg x g / 2 = 112.8 kN): alpha is the state of a balance, solved by a
Newton around the coupled loop (coupled.StaticAeroelasticPoint, trim=True). The model, design
variables and responses are bench_totals.py's, with the point's lift_target in place of alpha.

Per model: medians of N_RUNS optimiser iterations (every design variable moves, then the trimmed
analysis and the reverse totals are timed), the trim Newton's iterations, and the same with the
baseline trim solver next to it in the same process: the sparse LU of the trim group's assembled
Jacobian (RefinedDirectSolver, the trim's solver before TrimBorderedSolver). The baseline costs
~3 s per factorisation on the 1800-box meshes and runs only with ``--baseline``. Peak memory:
ru_maxrss of the process so far (the high-water mark up to that row).

    python benchmarks/bench_trim.py [--quick] [--baseline]
    (--quick: the two 0.025 m models only)
"""
import resource
import sys
import time

import numpy as np
import openmdao.api as om

from aeroelastic_components.coupled_linear_solvers import RefinedDirectSolver
from aeroelastic_components.presets.atr72 import ELEMENT_SIZES_M
from aeroelastic_components.static_model import FlightPoint, StaticAeroelasticModel, set_flight_points

from bench_totals import N_RUNS, RESPONSES, definition

LIFT_TARGET = 23000.0 * 9.80665 / 2.0
POINT = FlightPoint("case3", alpha_deg=8.0, mach=0.4, q=11348.4, lift_target=LIFT_TARGET)


def build(element_size, boxes, baseline):
    d = definition(element_size, boxes, "lbgs")
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=d, points=[POINT], geometry_partials=True),
                             promotes=["*"])
    ne = d.folding_wing().beam_layout.n_elements
    for name, idx in (("twist_cp", None), ("cant", None), ("winglet_twist", None),
                      ("t_skin", np.linspace(0, ne - 1, 6).astype(int)),
                      ("t_spar", np.linspace(0, ne - 1, 4).astype(int)), ("case3.lift_target", None),
                      ("case3.mach", None)):
        prob.model.add_design_var(name, indices=idx)
    prob.model.add_objective("case3.CDi")
    for r in RESPONSES:
        prob.model.add_constraint(r, upper=1e30)
    prob.setup(mode="rev")
    if baseline:
        prob.model._get_subsystem("model.case3.trim").linear_solver = RefinedDirectSolver(assemble_jac=True)
    set_flight_points(prob, [POINT])
    return prob, d


def move(prob, k, base):
    """Design k: every design variable moves (an optimiser's iterate; alpha starts from the last trim)."""
    s = 0.01 * (k + 1)
    prob.set_val("twist_cp", np.linspace(1.0, -1.0, 6) * 10.0 * s)
    prob.set_val("cant", 45.0 + 100.0 * s)
    prob.set_val("winglet_twist", 50.0 * s)
    prob.set_val("t_skin", base["t_skin"] * (1.0 + s))
    prob.set_val("t_spar", base["t_spar"] * (1.0 + s))
    prob.set_val("case3.lift_target", LIFT_TARGET * (1.0 + s))
    prob.set_val("case3.mach", 0.4 + 0.5 * s)


def bench(element_size, boxes, baseline):
    prob, d = build(element_size, boxes, baseline)
    prob.run_model()                                            # warm-up (compiles, builds patterns)
    prob.compute_totals()
    base = {name: prob.get_val(name).copy() for name in ("t_skin", "t_spar")}
    newton = prob.model._get_subsystem("model.case3.trim").nonlinear_solver
    t_an, t_rev, iters = [], [], []
    for k in range(N_RUNS):
        move(prob, k, base)
        t0 = time.perf_counter()
        prob.run_model()
        t1 = time.perf_counter()
        iters.append(newton._iter_count)
        J = prob.compute_totals()
        t_an.append(t1 - t0)
        t_rev.append(time.perf_counter() - t1)
    lift = prob.get_val("case3.lift", units="N")[0]
    if abs(lift / prob.get_val("case3.lift_target", units="N")[0] - 1.0) > 1e-8:
        raise RuntimeError(f"trim missed its target: lift {lift} N")
    fw = d.folding_wing()
    return dict(elements=fw.beam_layout.n_elements, boxes=fw.aero_layout.n_boxes, analysis=np.median(t_an),
                rev=np.median(t_rev), iters=int(np.median(iters)), alpha=prob.get_val("case3.alpha")[0],
                dcdi=J["case3.CDi", "case3.lift_target"][0, 0])


def main(quick=False, baseline=False):
    sizes = ELEMENT_SIZES_M[:1] if quick else ELEMENT_SIZES_M
    solvers = ("bordered", "assembled LU") if baseline else ("bordered",)
    print(f"trimmed case 3 (lift {LIFT_TARGET / 1e3:.1f} kN, half wing); medians of {N_RUNS} optimiser iterations; "
          f"the trim group's linear solver: TrimBorderedSolver ('bordered') or RefinedDirectSolver ('assembled LU')")
    print(f"{'elements':>8s} {'boxes':>6s} {'solver':>13s} {'analysis s':>10s} {'Newton it':>9s} {'rev totals s':>12s} "
          f"{'alpha deg':>9s} {'dCDi/dL_target 1/N':>18s} {'peak RSS MB':>11s}")
    for h in sizes:
        for boxes in ("coarse", "fine"):
            for solver in solvers:
                r = bench(h, boxes, solver != "bordered")
                print(f"{r['elements']:8d} {r['boxes']:6d} {solver:>13s} {r['analysis']:10.3f} {r['iters']:9d} "
                      f"{r['rev']:12.3f} {r['alpha']:9.4f} {r['dcdi']:18.6e} "
                      f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0:11.0f}", flush=True)


if __name__ == "__main__":
    main(quick="--quick" in sys.argv, baseline="--baseline" in sys.argv)
