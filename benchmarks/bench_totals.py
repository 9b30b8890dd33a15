"""Benchmark: total derivatives through the coupled static aeroelastic model vs one analysis.

For the reference paper's 6 models (Table 5 element sizes 0.025 / 0.01 / 0.005 m x the coarse 10x60+10x20 and
fine 15x90+15x30 box meshes), ATR 72 wing-box sections, linear (SOL 144) coupling, beam spline,
cant 45 deg, one flight point (case 3: sea level, alpha 8 deg, Mach 0.4, q = 11348.4 Pa):

    20 design variables: twist_cp (6 control points), cant, winglet_twist, t_skin (6 elements),
                         t_spar (4 elements), alpha, mach
    11 responses:        CDi (objective), CL, lift, hinge_moment, failure (KS), structural_mass,
                         root_bending_moment (2), tip_displacement (3)

Times: N_RUNS optimiser iterations after a warm-up that compiles the numba kernels, medians. Each
iteration sets a new design (every design variable moves, so the analysis rebuilds the AIC and its
LU, the transfer matrix G and the beam factorisation, as in an optimisation), times one analysis
(``run_model``) and then ``compute_totals`` at it: in forward mode (one linear solve per design
variable) and in reverse mode (one adjoint solve per response); and which mode
``setup(mode='auto')`` picks. The ratio is totals / analysis. 're-solve' is ``run_model`` after a
change of alpha alone (AIC, G and the beam factorisation cached: a DOE over flight conditions).
Peak memory: ru_maxrss of the process after the model (monotone: read it as the high-water mark up
to that model). An OpenAeroStruct comparison runs only if ``import openaerostruct`` works.

Coupled linear solver (``--solver``): 'lbgs' (the default of CouplingOptions: block Gauss-Seidel
on the disciplines' own factorisations accelerated by GMRES, coupled_linear_solvers.LoopBlockGS:
the loop's external-input products once per solve, not per sweep, array sweeps; the later
responses' solves reuse the earlier ones' Krylov vectors and take fewer sweeps, and a response
whose adjoint right-hand side is parallel to an earlier one's (lift and CL) takes none) or
'direct' (one sparse LU of the assembled coupled Jacobian, reused by every solve; slower analyses
on the 1800-box meshes because of the dense AIC block).

    python benchmarks/bench_totals.py [--quick] [--rev-only] [--solver=direct|lbgs|krylov|plain_bgs]
    python benchmarks/bench_totals.py --oas-only   (the OpenAeroStruct comparison alone)
    python benchmarks/bench_totals.py --breakdown  (where the finest model's reverse totals go)
    (each also takes --markdown FILE: the tables as markdown, see bench_markdown.py)
    (--quick: the two 0.025 m models only; --rev-only: skip the forward totals, the slow column;
    --solver: the coupled group's linear solver, default lbgs)
"""
import resource
import sys
import time
from functools import partial

import numpy as np
import openmdao.api as om

import bench_markdown
import bench_timing
from aeroelastic_components.solvers.openmdao_adapter import derivative_mode, iteration_count, subsystem, wrap_linearize
from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import ELEMENT_SIZES_M, atr72_wing, atr72_winglet
from aeroelastic_components.coupling.static_model import FlightPoint, ModelDefinition, StaticAeroelasticModel, set_flight_points

N_RUNS = 3
median_time = partial(bench_timing.median_time, n=N_RUNS)
CASE3 = FlightPoint("case3", alpha_deg=8.0, mach=0.4, q=11348.4)
RESPONSES = ["case3.CL", "case3.lift", "case3.hinge_moment", "case3.failure", "structural_mass",
             "case3.root_bending_moment", "case3.tip_displacement"]


def definition(element_size, boxes, linear_solver="direct"):
    wing = atr72_wing(boxes, twist_deg=(0.0,) * 6)
    winglet = atr72_winglet(boxes, cant_deg=45.0)
    solver = CouplingOptions(coupling="linear", transfer="beam_spline", linear_solver=linear_solver)
    return ModelDefinition(wing=wing, winglet=winglet, beam_mesh=BeamMesh(element_size=element_size),
                           section="wingbox", solver=solver)


def build(element_size, boxes, mode, linear_solver="direct", point=CASE3, flight_input=("case3.alpha", "deg")):
    """The benchmark problem, set up: the 20 design variables (``flight_input``: the point's input
    among them with its units, alpha, or lift_target for a trimmed point) and 11 responses."""
    d = definition(element_size, boxes, linear_solver)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=d, points=[point], geometry_partials=True),
                             promotes=["*"])
    ne = d.folding_wing().beam_layout.n_elements
    prob.model.add_design_var("twist_cp")
    prob.model.add_design_var("cant")
    prob.model.add_design_var("winglet_twist")
    prob.model.add_design_var("t_skin", indices=np.linspace(0, ne - 1, 6).astype(int))
    prob.model.add_design_var("t_spar", indices=np.linspace(0, ne - 1, 4).astype(int))
    prob.model.add_design_var(flight_input[0], units=flight_input[1])
    prob.model.add_design_var("case3.mach")
    prob.model.add_objective("case3.CDi")
    for r in RESPONSES:
        prob.model.add_constraint(r, upper=1e30)
    prob.setup(mode=mode)
    set_flight_points(prob, [point])
    return prob, d


def set_design(prob, k, base):
    """Design k (k = 0, 1, ...) near the start, as an optimiser's iterate: the shape, structure and
    Mach move, so every cache (AIC and its LU, G, the beam factorisation) is rebuilt in the analysis.
    Returns the step s; the caller moves the point's own flight input with it."""
    s = 0.01 * (k + 1)
    prob.set_val("twist_cp", np.linspace(1.0, -1.0, 6) * 10.0 * s)
    prob.set_val("cant", 45.0 + 100.0 * s)
    prob.set_val("winglet_twist", 50.0 * s)
    prob.set_val("t_skin", base["t_skin"] * (1.0 + s))
    prob.set_val("t_spar", base["t_spar"] * (1.0 + s))
    prob.set_val("case3.mach", 0.4 + 0.5 * s)
    return s


def set_design_alpha(prob, k, base):
    """set_design, and alpha moves too (the untrimmed point)."""
    prob.set_val("case3.alpha", 8.0 + 10.0 * set_design(prob, k, base), units="deg")


def seed_models(quick=False):
    """(element size m, lattice) of the paper's 6 models in table order (quick: the two 0.025 m ones)."""
    for h in ELEMENT_SIZES_M[:1] if quick else ELEMENT_SIZES_M:
        for boxes in ("coarse", "fine"):
            yield h, boxes


def model_size(d):
    """(beam elements, aero boxes) of a ModelDefinition."""
    fw = d.folding_wing()
    return fw.beam_layout.n_elements, fw.aero_layout.n_boxes


def peak_rss_mb():
    """ru_maxrss of this process so far, MB (the high-water mark)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def sizing_base(prob):
    """The start thicknesses that set_design scales."""
    return {name: prob.get_val(name).copy() for name in ("t_skin", "t_spar")}


def time_iterations(prob, move, after=None, between=None):
    """Medians over N_RUNS optimiser iterations k: move(k) sets a design, then run_model and
    compute_totals are timed; between(k), if given, runs untimed between the two, after(k, totals)
    at the end of each. Returns (analysis s, totals s)."""
    t_an, t_tot = [], []
    for k in range(N_RUNS):
        move(k)
        t0 = time.perf_counter()
        prob.run_model()
        t_an.append(time.perf_counter() - t0)
        if between is not None:
            between(k)
        t1 = time.perf_counter()
        totals = prob.compute_totals()
        t_tot.append(time.perf_counter() - t1)
        if after is not None:
            after(k, totals)
    return float(np.median(t_an)), float(np.median(t_tot))


def bench(element_size, boxes, linear_solver, modes=("fwd", "rev", "auto")):
    """Per mode: N_RUNS optimiser iterations (a new design, run_model, compute_totals), medians;
    and the re-solve of one design at a new alpha (AIC, G and the beam factorisation cached)."""
    row = {"fwd": np.nan}
    for mode in modes:
        prob, d = build(element_size, boxes, mode, linear_solver)
        prob.run_model()                                   # warm-up (compiles, builds patterns)
        prob.compute_totals()
        if mode == "auto":
            row["auto"] = derivative_mode(prob)
            continue
        base = sizing_base(prob)
        t_an, row[mode] = time_iterations(prob, lambda k: set_design_alpha(prob, k, base))
        row["analysis"] = min(row.get("analysis", np.inf), t_an)
        alpha = [8.0]

        def resolve():
            alpha[0] = 16.0 - alpha[0] + 1e-3              # a new alpha: the same AIC, G and K
            prob.set_val("case3.alpha", alpha[0])
            prob.run_model()
        row["resolve"] = min(row.get("resolve", np.inf), median_time(resolve))
        row["n_dv"] = sum(m["size"] for m in prob.model.get_design_vars().values())
        row["n_resp"] = sum(m["size"] for m in prob.model.get_responses().values())
        row["elements"], row["boxes"] = model_size(d)
    row["rss_mb"] = peak_rss_mb()
    return row


def main(quick=False, linear_solver="lbgs", rev_only=False, markdown=None):
    md = bench_markdown.Table("", [("elements", "d"), ("boxes", "d"), ("DVs", "d"), ("resp", "d"),
                                   ("analysis s", ".3f"), ("fwd totals s", ".3f"), ("rev totals s", ".3f"),
                                   ("fwd / analysis", ".2f"), ("rev / analysis", ".2f"), ("auto", None),
                                   ("re-solve s", ".3f"), ("peak RSS MB", ".0f")])
    print(f"coupled linear solver: {linear_solver!r}; medians of {N_RUNS} optimiser iterations (new design, "
          f"analysis, totals)")
    print(f"{'elements':>8s} {'boxes':>6s} {'DVs':>4s} {'resp':>4s} {'analysis s':>10s} {'fwd s':>7s} {'rev s':>7s} "
          f"{'fwd/an':>7s} {'rev/an':>7s} {'auto':>5s} {'re-solve s':>10s} {'peak RSS MB':>11s}")
    for h, boxes in seed_models(quick):
        r = bench(h, boxes, linear_solver, ("rev", "auto") if rev_only else ("fwd", "rev", "auto"))
        print(f"{r['elements']:8d} {r['boxes']:6d} {r['n_dv']:4d} {r['n_resp']:4d} {r['analysis']:10.3f} "
              f"{r['fwd']:7.3f} {r['rev']:7.3f} {r['fwd'] / r['analysis']:7.2f} {r['rev'] / r['analysis']:7.2f} "
              f"{r['auto']:>5s} {r['resolve']:10.3f} {r['rss_mb']:11.0f}", flush=True)
        fwd = "n/a" if rev_only else r["fwd"]
        md.add(r["elements"], r["boxes"], r["n_dv"], r["n_resp"], r["analysis"], fwd, r["rev"],
               "n/a" if rev_only else r["fwd"] / r["analysis"], r["rev"] / r["analysis"], r["auto"], r["resolve"],
               r["rss_mb"])
    bench_markdown.write(markdown, "Total derivatives (bench_totals.py)", [md],
                         intro=f"Case 3, 20 design variables, 11 responses, linear solver {linear_solver!r}; medians "
                               f"of {N_RUNS} optimiser iterations (a new design, run_model, compute_totals); "
                               "re-solve = run_model after a change of alpha alone")
    try:
        import openaerostruct  # noqa: F401
    except ImportError:
        print("OpenAeroStruct comparison skipped: openaerostruct is not installed (optional, never a dependency)")
    else:
        oas_comparison()


# --- OpenAeroStruct next to us on a matching rectangular wing ------------------------------------
# Half span 13.5 m, chord 2 m, nx x ny panels (boxes), ny beam elements, no winglet; sea level,
# Mach 0.4 (v = 136.1 m/s, rho = 1.225 kg/m^3), alpha 5 deg; 11 design variables (5 twist control
# points, 5 thickness control points, alpha) and 4 responses (CL, CD, KS failure, structural mass).
# The lattices match; the structures do not (OAS: its tubular spar; us: the thin-walled wing box):
# the comparison is of cost, with CL printed to show both solve a like problem. OAS runs with its
# own default coupled solvers (NLBGS + Aitken, assembled direct linear solver), as its users get.
# Sizes (nx, ny): OAS's dense VLM partials make the paper's 10 x 60 wing take > 15 min and 4.4 GB
# for OAS (killed), so the comparison runs on smaller lattices.
RECT = dict(semi_span=13.5, chord=2.0, alpha=5.0, mach=0.4, v=136.1, rho=1.225)
OAS_SIZES = ((4, 20), (6, 40))


def _ours_rectangular(nx, ny):
    from aeroelastic_components.geometry.planform import WingPlanform
    r = dict(RECT, nx=nx, ny=ny)
    wing = WingPlanform(semi_span=r["semi_span"], root_chord=r["chord"], tip_chord=r["chord"],
                        twist_deg=(0.0,) * 5, chordwise_boxes=r["nx"], spanwise_boxes=r["ny"])
    d = ModelDefinition(wing=wing, winglet=None, beam_mesh=BeamMesh(wing_elements=r["ny"]), section="wingbox")
    point = FlightPoint("p", alpha_deg=r["alpha"], mach=r["mach"], q=0.5 * r["rho"] * r["v"] ** 2)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=d, points=[point], geometry_partials=True),
                             promotes=["*"])
    ne = d.folding_wing().beam_layout.n_elements
    prob.model.add_design_var("twist_cp")
    prob.model.add_design_var("t_skin", indices=np.linspace(0, ne - 1, 5).astype(int))
    prob.model.add_design_var("p.alpha", units="deg")
    prob.model.add_objective("p.CDi")
    for r_ in ("p.CL", "p.failure", "structural_mass"):
        prob.model.add_constraint(r_, upper=1e30)
    prob.setup(mode="rev")
    set_flight_points(prob, [point])
    return prob, "p.alpha", "p.CL", "twist_cp"


def _oas_rectangular(nx, ny):
    from openaerostruct.geometry.utils import generate_mesh
    from openaerostruct.integration.aerostruct_groups import AerostructGeometry, AerostructPoint
    r = dict(RECT, nx=nx, ny=ny)
    mesh = generate_mesh({"num_y": 2 * r["ny"] + 1, "num_x": r["nx"] + 1, "wing_type": "rect",
                          "symmetry": True, "span": 2 * r["semi_span"], "root_chord": r["chord"]})
    surface = {"name": "wing", "symmetry": True, "S_ref_type": "wetted", "fem_model_type": "tube", "mesh": mesh,
               "thickness_cp": np.full(5, 0.05), "twist_cp": np.zeros(5), "CL0": 0.0, "CD0": 0.0,
               "k_lam": 0.05, "t_over_c_cp": np.array([0.15]), "c_max_t": 0.303, "with_viscous": False,
               "with_wave": False, "E": 73.1e9, "G": 28e9, "yield": 324e6 / 1.5, "mrho": 2780.0,
               "fem_origin": 0.4, "wing_weight_ratio": 1.0, "struct_weight_relief": False,
               "distributed_fuel_weight": False, "exact_failure_constraint": False}
    prob = om.Problem(reports=False)
    flow = om.IndepVarComp()
    for name, val, units in (("v", r["v"], "m/s"), ("alpha", r["alpha"], "deg"), ("beta", 0.0, "deg"),
                             ("Mach_number", r["mach"], None), ("re", 1e6, "1/m"), ("rho", r["rho"], "kg/m**3"),
                             ("CT", 9.8e-5, "1/s"), ("R", 1.5e6, "m"), ("W0", 2e4, "kg"),
                             ("speed_of_sound", 340.3, "m/s"), ("load_factor", 1.0, None),
                             ("empty_cg", np.zeros(3), "m")):
        flow.add_output(name, val=val, units=units)
    prob.model.add_subsystem("flow", flow, promotes=["*"])
    prob.model.add_subsystem("wing", AerostructGeometry(surface=surface))
    prob.model.add_subsystem("AS_point_0", AerostructPoint(surfaces=[surface]),
                             promotes_inputs=["v", "alpha", "beta", "Mach_number", "re", "rho", "CT", "R", "W0",
                                              "speed_of_sound", "empty_cg", "load_factor"])
    pt, perf = "AS_point_0", "AS_point_0.wing_perf"
    for src, dst in (("local_stiff_transformed", f"{pt}.coupled.wing.local_stiff_transformed"),
                     ("nodes", f"{pt}.coupled.wing.nodes"), ("mesh", f"{pt}.coupled.wing.mesh"),
                     ("radius", f"{perf}.radius"), ("thickness", f"{perf}.thickness"), ("nodes", f"{perf}.nodes"),
                     ("cg_location", f"{pt}.total_perf.wing_cg_location"),
                     ("structural_mass", f"{pt}.total_perf.wing_structural_mass"), ("t_over_c", f"{perf}.t_over_c")):
        prob.model.connect(f"wing.{src}", dst)
    prob.model.add_design_var("wing.twist_cp")
    prob.model.add_design_var("wing.thickness_cp")
    prob.model.add_design_var("alpha", units="deg")
    prob.model.add_objective(f"{pt}.CD")
    for r_ in (f"{pt}.CL", f"{perf}.failure", "wing.structural_mass"):
        prob.model.add_constraint(r_, upper=1e30)
    prob.setup(mode="rev")
    subsystem(prob.model, f"{pt}.coupled").nonlinear_solver.options["iprint"] = -1
    return prob, "alpha", f"{pt}.CL", "wing.twist_cp"


def oas_comparison(markdown=None):
    """Analysis and reverse-mode totals (what 'auto' picks: 4 responses < 11 DVs) of OpenAeroStruct and
    of this package on RECT: medians of N_RUNS optimiser iterations (twist and alpha changed, run_model,
    compute_totals) after a warm-up."""
    print(f"\nOpenAeroStruct comparison: rectangular wing {RECT['semi_span']} m x {RECT['chord']} m, "
          f"11 DVs, 4 responses")
    print(f"{'panels':>8s} {'code':>16s} {'CL':>8s} {'analysis s':>10s} {'rev s':>7s} {'rev/an':>7s}")
    md = bench_markdown.Table("", [("panels", None), ("code", None), ("CL", ".4f"), ("analysis s", ".3f"),
                                   ("rev totals s", ".3f"), ("rev / analysis", ".2f")])
    for nx, ny in OAS_SIZES:
        rows = {}
        for label, build_fn in (("openaerostruct", _oas_rectangular), ("this package", _ours_rectangular)):
            prob, alpha_name, cl_name, twist_name = build_fn(nx, ny)
            prob.run_model()                                    # warm-up
            prob.compute_totals()
            def move(k, prob=prob, twist_name=twist_name, alpha_name=alpha_name):   # twist and alpha move
                prob.set_val(twist_name, np.linspace(0.5, -0.5, 5) * (k + 1))
                prob.set_val(alpha_name, RECT["alpha"] + 0.1 * (k + 1), units="deg")
            t_an, t_rev = time_iterations(prob, move)
            rows[label] = (t_an, t_rev)
            print(f"{nx:>3d} x {ny:<3d} {label:>16s} {float(prob.get_val(cl_name)[0]):8.4f} {t_an:10.3f} "
                  f"{t_rev:7.3f} {t_rev / t_an:7.2f}", flush=True)
            md.add(f"{nx} x {ny}", label, float(prob.get_val(cl_name)[0]), t_an, t_rev, t_rev / t_an)
        (a_oas, r_oas), (a_us, r_us) = rows["openaerostruct"], rows["this package"]
        print(f"{'':>8s} OpenAeroStruct / this package: analysis {a_oas / a_us:.1f}x, rev totals {r_oas / r_us:.1f}x")
    bench_markdown.write(markdown, "Against OpenAeroStruct (bench_totals.py --oas-only)", [md],
                         intro=f"Rectangular wing {RECT['semi_span']} m x {RECT['chord']} m, matching lattices and "
                               f"beam element counts, 11 DVs, 4 responses; OpenAeroStruct with its tubular spar and "
                               f"default coupled solvers, this package with the wing box; medians of {N_RUNS}")


# --- where the reverse totals go ------------------------------------------------------------------

def breakdown(element_size=ELEMENT_SIZES_M[-1], boxes="fine", markdown=None):
    """The reverse totals of the finest model split by where the time goes: each component type's
    linearisation, the coupled loop's adjoint solves (how many, how many sweeps) and the rest
    (OpenMDAO's bookkeeping, the feed-forward products outside the loop). Medians over N_RUNS
    optimiser iterations (as ``bench``), timed by wrapping the instances' linearisations and the loop
    solver's solve."""
    prob, d = build(element_size, boxes, "rev", "lbgs")
    prob.run_model()
    prob.compute_totals()
    times, solves = {}, []

    def timed(key, fn, after=None):
        def call(*args, **kw):
            t0 = time.perf_counter()
            out = fn(*args, **kw)
            times[key] = times.get(key, 0.0) + time.perf_counter() - t0
            if after is not None:
                after()
            return out
        return call
    for comp in prob.model.system_iter(recurse=True):
        if isinstance(comp, (om.ExplicitComponent, om.ImplicitComponent)):
            wrap_linearize(comp, lambda original, comp=comp: timed(f"linearise {type(comp).__name__}", original))
    loop = subsystem(prob.model, f"model.{CASE3.name}.coupled").linear_solver
    loop.solve = timed("adjoint solves of the loop", loop.solve, after=lambda: solves.append(iteration_count(loop)))
    base = sizing_base(prob)
    rows, n_solves, n_sweeps = [], [], []

    def record(k, totals):
        rows.append(dict(times))
        n_solves.append(sum(1 for n in solves if n > 0))
        n_sweeps.append(sum(solves))
    t_an, total = time_iterations(prob, lambda k: set_design_alpha(prob, k, base), after=record,
                                  between=lambda k: (times.clear(), solves.clear()))
    items = {key: float(np.median([r.get(key, 0.0) for r in rows])) for key in rows[0]}
    elements, n_boxes = model_size(d)
    print(f"reverse totals, {elements} elements / {n_boxes} boxes, medians of {N_RUNS} optimiser iterations: "
          f"{total:.3f} s = {total / t_an:.2f} analyses ({t_an:.3f} s)")
    print(f"{'item':52s} {'s':>7s} {'share':>6s}")
    md = bench_markdown.Table("", [("item", None), ("s", ".3f"), ("share %", ".0f")])
    for key, t in sorted(items.items(), key=lambda kv: -kv[1]):
        if t >= 0.002:
            label = key if not key.startswith("adjoint") else \
                f"{key} ({int(np.median(n_solves))} solves, {int(np.median(n_sweeps))} sweeps)"
            print(f"{label:52s} {t:7.3f} {100 * t / total:5.0f} %")
            md.add(label, t, 100 * t / total)
    rest = total - sum(items.values())
    print(f"{'the rest (bookkeeping, products outside the loop)':52s} {rest:7.3f} {100 * rest / total:5.0f} %")
    md.add("the rest (bookkeeping, products outside the loop)", rest, 100 * rest / total)
    bench_markdown.write(markdown, "Where the reverse totals go (bench_totals.py --breakdown)", [md],
                         intro=f"{elements} elements / {n_boxes} boxes, medians of {N_RUNS} optimiser iterations: "
                               f"{total:.3f} s = {total / t_an:.2f} analyses ({t_an:.3f} s)")


if __name__ == "__main__":
    MARKDOWN, ARGV = bench_markdown.markdown_option()
    if "--breakdown" in ARGV:
        breakdown(markdown=MARKDOWN)
    elif "--oas-only" in ARGV:
        oas_comparison(markdown=MARKDOWN)
    else:
        solver = [a.split("=")[1] for a in ARGV if a.startswith("--solver=")]
        main(quick="--quick" in ARGV, linear_solver=solver[0] if solver else "lbgs", rev_only="--rev-only" in ARGV,
             markdown=MARKDOWN)
