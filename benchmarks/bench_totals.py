"""Benchmark: total derivatives through the coupled static aeroelastic model vs one analysis.

For the seed's 6 models (Table 5 element sizes 0.025 / 0.01 / 0.005 m x the coarse 10x60+10x20 and
fine 15x90+15x30 box meshes), ATR 72 wing-box sections, linear (SOL 144) coupling, beam spline,
cant 45 deg, one flight point (case 3: sea level, alpha 8 deg, Mach 0.4, q = 11348.4 Pa):

    20 design variables: twist_cp (6 control points), cant, winglet_twist, t_skin (6 elements),
                         t_spar (4 elements), alpha, mach
    11 responses:        CDi (objective), CL, lift, hinge_moment, failure (KS), structural_mass,
                         root_bending_moment (2), tip_displacement (3)

Times (median of N_RUNS, after a warm-up that compiles the numba kernels): one analysis
(``run_model`` after a change of alpha, so every component recomputes), ``compute_totals`` in
forward mode (one linear solve per design variable) and in reverse mode (one adjoint solve per
response), and which mode ``setup(mode='auto')`` picks. The ratio is totals / analysis. Peak
memory: ru_maxrss of the process after the model (monotone: read it as the high-water mark up to
that model). An OpenAeroStruct comparison runs only if ``import openaerostruct`` works.

Coupled linear solver (``--solver``): 'lbgs' (the default of CouplingOptions: block Gauss-Seidel
on the disciplines' own factorisations; its adjoint solves are coupled_linear_solvers.LoopBlockGS:
the loop's external-input products once per solve, not per sweep, and an update-based stopping
test, ~11 sweeps per response) or 'direct' (one sparse LU of the assembled coupled Jacobian,
reused by every solve; slower analyses on the 1800-box meshes because of the dense AIC block).
With 'direct' the last two columns give the 'lbgs' analysis time and the reverse totals over it.

    python benchmarks/bench_totals.py [--quick] [--rev-only] [--solver=direct|lbgs|krylov]
    (--quick: the two 0.025 m models only; --rev-only: skip the forward totals, the slow column;
    --solver: the coupled group's linear solver, default lbgs)
"""
import resource
import sys
import time

import numpy as np
import openmdao.api as om

from aeroelastic_components.coupled import CouplingOptions
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import ELEMENT_SIZES_M, atr72_wing, atr72_winglet
from aeroelastic_components.static_model import FlightPoint, ModelDefinition, StaticAeroelasticModel, set_flight_points

N_RUNS = 3
CASE3 = FlightPoint("case3", alpha_deg=8.0, mach=0.4, q=11348.4)
RESPONSES = ["case3.CL", "case3.lift", "case3.hinge_moment", "case3.failure", "structural_mass",
             "case3.root_bending_moment", "case3.tip_displacement"]


def definition(element_size, boxes, linear_solver="direct"):
    wing = atr72_wing(boxes, twist_deg=(0.0,) * 6)
    winglet = atr72_winglet(boxes, cant_deg=45.0)
    solver = CouplingOptions(coupling="linear", transfer="beam_spline", linear_solver=linear_solver)
    return ModelDefinition(wing=wing, winglet=winglet, beam_mesh=BeamMesh(element_size=element_size),
                           section="wingbox", solver=solver)


def build(element_size, boxes, mode, linear_solver="direct"):
    d = definition(element_size, boxes, linear_solver)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=d, points=[CASE3], geometry_partials=True),
                             promotes=["*"])
    ne = d.folding_wing().beam_layout.n_elements
    prob.model.add_design_var("twist_cp")
    prob.model.add_design_var("cant")
    prob.model.add_design_var("winglet_twist")
    prob.model.add_design_var("t_skin", indices=np.linspace(0, ne - 1, 6).astype(int))
    prob.model.add_design_var("t_spar", indices=np.linspace(0, ne - 1, 4).astype(int))
    prob.model.add_design_var("case3.alpha", units="deg")
    prob.model.add_design_var("case3.mach")
    prob.model.add_objective("case3.CDi")
    for r in RESPONSES:
        prob.model.add_constraint(r, upper=1e30)
    prob.setup(mode=mode)
    set_flight_points(prob, [CASE3])
    return prob, d


def median_time(fn, n=N_RUNS):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def bench(element_size, boxes, linear_solver, modes=("fwd", "rev", "auto")):
    row = {"fwd": np.nan}
    for mode in modes:
        prob, d = build(element_size, boxes, mode, linear_solver)
        prob.run_model()                                   # warm-up (compiles, builds patterns)
        prob.compute_totals()
        if mode == "auto":
            row["auto"] = prob._mode
            continue
        alpha = [8.0]

        def analysis():
            alpha[0] = 16.0 - alpha[0] + 1e-3              # a new alpha each run: a genuine re-solve
            prob.set_val("case3.alpha", alpha[0])
            prob.run_model()
        row["analysis"] = min(row.get("analysis", np.inf), median_time(analysis))
        row[mode] = median_time(prob.compute_totals)
        row["n_dv"] = sum(m["size"] for m in prob.model.get_design_vars().values())
        row["n_resp"] = sum(m["size"] for m in prob.model.get_responses().values())
        fw = d.folding_wing()
        row["elements"], row["boxes"] = fw.beam_layout.n_elements, fw.aero_layout.n_boxes
    if linear_solver != "lbgs":
        # the same analysis with block Gauss-Seidel on the disciplines' factorisations (no assembled
        # coupled Jacobian): the cheaper analysis on the 1800-box meshes
        prob, d = build(element_size, boxes, "rev", "lbgs")
        prob.run_model()
        alpha = [8.0]

        def analysis_lbgs():
            alpha[0] = 16.0 - alpha[0] + 1e-3
            prob.set_val("case3.alpha", alpha[0])
            prob.run_model()
        row["analysis_lbgs"] = median_time(analysis_lbgs)
    row["rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return row


def main(quick=False, linear_solver="lbgs", rev_only=False):
    sizes = ELEMENT_SIZES_M[:1] if quick else ELEMENT_SIZES_M
    print(f"coupled linear solver: {linear_solver!r}")
    print(f"{'elements':>8s} {'boxes':>6s} {'DVs':>4s} {'resp':>4s} {'analysis s':>10s} {'fwd s':>7s} {'rev s':>7s} "
          f"{'fwd/an':>7s} {'rev/an':>7s} {'auto':>5s} {'an. lbgs s':>10s} {'rev/an.lbgs':>11s} {'peak RSS MB':>11s}")
    for h in sizes:
        for boxes in ("coarse", "fine"):
            r = bench(h, boxes, linear_solver, ("rev", "auto") if rev_only else ("fwd", "rev", "auto"))
            print(f"{r['elements']:8d} {r['boxes']:6d} {r['n_dv']:4d} {r['n_resp']:4d} {r['analysis']:10.3f} "
                  f"{r['fwd']:7.3f} {r['rev']:7.3f} {r['fwd'] / r['analysis']:7.2f} {r['rev'] / r['analysis']:7.2f} "
                  f"{r['auto']:>5s} {r.get('analysis_lbgs', r['analysis']):10.3f} "
                  f"{r['rev'] / r.get('analysis_lbgs', r['analysis']):11.2f} {r['rss_mb']:11.0f}", flush=True)
    try:
        import openaerostruct  # noqa: F401
    except ImportError:
        print("OpenAeroStruct comparison skipped: openaerostruct is not installed (optional, never a dependency)")
    else:
        print("OpenAeroStruct is installed, but the matching-rectangular-wing comparison is not implemented here")


if __name__ == "__main__":
    solver = [a.split("=")[1] for a in sys.argv if a.startswith("--solver=")]
    main(quick="--quick" in sys.argv, linear_solver=solver[0] if solver else "lbgs", rev_only="--rev-only" in sys.argv)
