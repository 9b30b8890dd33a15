"""Benchmark of the free-flying static trim (stability/free_flying_trim.py): setup + trimmed solve of a
wing + canted winglet + all-moving tail + fuselage stick half model (SUPORT 35, 1 g level flight), and
the totals of the same trim as an OpenMDAO problem (StaticTrim + TrimFunctionals).

Sizes: box and element factors on the example model (app/stick_aircraft.py): factor 7 boxes x 100
elements ~ 3100 boxes, 2000 beam elements (issue 17's size). Phases: setup (FrameGraph -> FrameModel,
lattice, splines, AIC, StaticTrimModel), the trimmed solve, the three derivative tables (from the same
columns), the tables with their q-derivatives (StabilityDerivatives' compute + compute_partials: one more
restrained solve per column); baseline in the same run: one rigid lattice solve of the same mesh (``solve_vlm``: AIC + LU +
solve). Median of --repeat runs after a warm-up (numba compile excluded).

Totals (issue 17: 10 responses w.r.t. 20 design variables, goal <= 2 x setup + solve): 20 design
variables, the wing's twist at 20 spanwise stations (rad; the box incidence is their hat-function
interpolation at each wing box's spanwise position, a fixed linear map), ANGLEA and ELEV free; 10
responses: the trim values ANGLEA and ELEV, the tail's hinge moment and 7 grid displacements (wing tip
and mid-span plunge, wing tip pitch rotation, winglet tip plunge and pitch rotation, tail tip plunge,
fuselage end plunge). (CZ and CMY are not among them: a trim at 1 g holds them at the weight's, so their
totals w.r.t. the twist are zero.) ``compute_totals`` in the mode OpenMDAO picks ('auto': 10 responses
< 20 design variables -> rev), median of --repeat, each after a run_model at a new twist (the
linearisation included; the first call, which also sets up OpenMDAO's total-Jacobian bookkeeping, apart);
checked once against central differences of the kernel's trim.
Run from the repository root: python benchmarks/bench_aircraft.py [--repeat 3] [--quick] [--markdown FILE]
"""
import argparse
import statistics
import time

import numpy as np
import openmdao.api as om
import scipy.sparse as sp

import bench_markdown  # beside this script: its folder is first on sys.path when run as a script
from aeroelastic_components.aerodynamics.lattice import solve_vlm
from aeroelastic_components.app.stick_aircraft import aircraft
from aeroelastic_components.stability.derivative_tables import table_arrays
from aeroelastic_components.stability.free_flying_trim import GMRES_RTOL   # its GMRES test above dense_below
from aeroelastic_components.stability.static_trim_comp import StaticTrim, TrimFunctionals

Q = 1.0e4
LEVEL = {"PITCH": 0.0, "URDD3": -9.81, "URDD5": 0.0}
FREE = ("ANGLEA", "ELEV")
N_TWIST = 20


class TwistMap(om.ExplicitComponent):
    """incidence (n_b,) rad = P twist (n_twist,) rad with the fixed sparse ``matrix`` P; constant partials."""

    def initialize(self):
        self.options.declare("matrix", types=sp.csr_matrix, desc="P (n_b, n_twist)")

    def setup(self):
        P = self.options["matrix"].tocoo()
        self.add_input("twist", shape=P.shape[1], desc="twist at the spanwise stations, rad")
        self.add_output("incidence", shape=P.shape[0], desc="box incidence, rad")
        self.declare_partials("incidence", "twist", rows=P.row, cols=P.col, val=P.data)

    def compute(self, inputs, outputs):
        outputs["incidence"] = self.options["matrix"] @ inputs["twist"]


def twist_matrix(model, info):
    """P (n_b, N_TWIST): hat functions of eta = y / semi-span at N_TWIST stations over the wing's boxes."""
    sl = info["layout"].box_slice("wing")
    y = model.geom.control[sl, 1]
    eta = (y - y.min()) / np.ptp(y)
    stations = np.linspace(0.0, 1.0, N_TWIST)
    hat = np.clip(1.0 - np.abs(eta[:, None] - stations[None, :]) * (N_TWIST - 1), 0.0, None)
    P = np.zeros((model.n_boxes, N_TWIST))
    P[sl] = hat
    return sp.csr_matrix(P)


def response_dofs(model, info):
    """{label: index in the grid displacement vector u (6 per grid)} of the 7 displacement responses."""
    graph = model.frame.graph
    nodes = {s.name: s.nodes for s in info["splines"]}
    fuselage = [i for i in range(graph.x.shape[0]) if graph.x[i, 1] == 0.0 and graph.x[i, 2] == 0.0]
    wing, winglet, tail = nodes["wing"], nodes["winglet"], nodes["tail"]

    def dof(grid_id, component):
        return 6 * graph.index(grid_id, "response grid") + component

    return {"wing tip plunge": dof(wing[-1], 2), "wing mid plunge": dof(wing[len(wing) // 2], 2),
            "wing tip rotation y": dof(wing[-1], 4), "winglet tip plunge": dof(winglet[-1], 2),
            "winglet tip rotation y": dof(winglet[-1], 4), "tail tip plunge": dof(tail[-1], 2),
            "fuselage end plunge": 6 * max(fuselage, key=lambda i: graph.x[i, 0]) + 2}


def totals_problem(model, info):
    """The OpenMDAO problem: twist -> TwistMap -> StaticTrim -> TrimFunctionals; 20 DVs, 10 responses."""
    p = om.Problem()
    p.model.add_subsystem("twist_map", TwistMap(matrix=twist_matrix(model, info)), promotes=["*"])
    p.model.add_subsystem("trim", StaticTrim(model=model, free=FREE), promotes=["*"])
    p.model.add_subsystem("out", TrimFunctionals(model=model, free=FREE), promotes=["*"])
    p.model.add_design_var("twist", lower=-0.1, upper=0.1)
    p.model.add_constraint("trim_values", indices=[model.variables.index(v) for v in FREE], upper=0.2)
    p.model.add_constraint("hinge_moments", upper=0.0)
    p.model.add_constraint("u", indices=list(response_dofs(model, info).values()), upper=1.0)
    p.setup(mode="auto")
    p.set_val("q", Q)
    for k, v in LEVEL.items():
        p.set_val(k, v)
    return p


def kernel_responses(model, info, incidence):
    """The 10 responses from the kernel's trim (StaticTrimModel.solve) at the given box incidence."""
    res = model.solve(Q, LEVEL, FREE, incidence=incidence)
    dofs = list(response_dofs(model, info).values())
    return np.r_[[res.values[v] for v in FREE], res.hinge_moments["ELEV"], res.u[dofs]]


def check_against_kernel(model, info, J, twist0, h=1e-2):
    """max |J - central differences of the kernel| per response, over max |J| of that response, and its
    tolerance: the responses are linear in the twist (no truncation), so the difference's error is that
    of the solves, GMRES_RTOL x |response| (operator of condition ~1 far from divergence) over h, x 10."""
    P = twist_matrix(model, info)
    fd = np.zeros_like(J)
    scale = np.zeros(J.shape[0])
    for k in range(N_TWIST):
        e = np.zeros(N_TWIST)
        e[k] = h
        fp = kernel_responses(model, info, P @ (twist0 + e))
        fm = kernel_responses(model, info, P @ (twist0 - e))
        fd[:, k] = (fp - fm) / (2 * h)
        scale = np.maximum(scale, np.abs(fp))
    err = np.abs(J - fd).max(axis=1) / np.abs(J).max(axis=1)
    tol = 10.0 * GMRES_RTOL * scale / (h * np.abs(J).max(axis=1))
    return err, tol


def stacked_totals(p, model):
    t = p.compute_totals()
    return np.vstack([t["trim_values", "twist"], t["hinge_moments", "twist"], t["u", "twist"]])


def totals_run(model, info, repeat):
    """Problem setup + run_model s, the first compute_totals s (OpenMDAO sets up its total-Jacobian
    bookkeeping there), the median of ``repeat`` more (each after a run_model at a new twist), the Jacobian."""
    t0 = time.perf_counter()
    p = totals_problem(model, info)
    p.run_model()
    t1 = time.perf_counter()
    stacked_totals(p, model)
    t_first = time.perf_counter() - t1
    rng = np.random.default_rng(17)
    times = []
    for _ in range(repeat):
        p.set_val("twist", 0.02 * rng.standard_normal(N_TWIST))
        p.run_model()
        t2 = time.perf_counter()
        J = stacked_totals(p, model)
        times.append(time.perf_counter() - t2)
    return t1 - t0, t_first, statistics.median(times), J, p.get_val("twist")


def run(n_boxes, n_elements):
    t0 = time.perf_counter()
    model, info = aircraft(half=True, parts=("wing", "winglet", "tail"), control="tail", n_boxes=n_boxes,
                           n_elements=n_elements)
    t1 = time.perf_counter()
    res = model.solve(Q, LEVEL, FREE)
    t2 = time.perf_counter()
    model.derivatives(Q)
    t3 = time.perf_counter()
    table_arrays(model, Q, q_derivative=True)
    t3b = time.perf_counter()
    solve_vlm(info["layout"], info["x_aero0"], 2.0, mach=model.mach, symmetric=True)
    t4 = time.perf_counter()
    n_el = sum(c.n_elements for c in info["frame"].graph.chains)
    return {"boxes": model.n_boxes, "elements": n_el, "setup": t1 - t0, "trim": t2 - t1, "tables": t3 - t2,
            "tables d/dq": t3b - t3, "rigid lattice": t4 - t3b, "ANGLEA": res.values["ANGLEA"]}, (model, info)


def main():
    path, argv = bench_markdown.markdown_option()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="the factor 3 x 20 model only")
    args = ap.parse_args(argv)
    sizes = [(3, 20)] if args.quick else [(3, 20), (7, 100)]
    run(1, 1)                                            # warm-up: numba compile
    cols = [("boxes", "d"), ("elements", "d"), ("setup s", ".3f"), ("trimmed solve s", ".3f"),
            ("setup + solve s", ".3f"), ("tables s", ".3f"),
            ("tables + d/dq s", ".3f"), ("rigid lattice s", ".3f"),
            ("(setup + solve) / rigid lattice", ".2f")]
    tcols = [("boxes", "d"), ("setup + solve s", ".3f"), ("problem setup + run_model s", ".3f"),
             ("1st totals s", ".3f"), ("totals s (rev, 10 x 20)", ".3f"), ("totals / (setup + solve)", ".2f"), ("goal", None),
             ("vs kernel: max err / tol", ".2g")]
    md = bench_markdown.Table("Setup + trimmed solve", cols)
    mdt = bench_markdown.Table("Totals of 10 responses w.r.t. 20 twist variables", tcols)
    for nb, ne in sizes:
        runs = [run(nb, ne) for _ in range(args.repeat)]
        model, info = runs[-1][1]
        runs = [r for r, _ in runs]
        med = {k: statistics.median(r[k] for r in runs) for k in ("setup", "trim", "tables", "tables d/dq",
                                                                     "rigid lattice")}
        total = statistics.median(r["setup"] + r["trim"] for r in runs)
        spread = np.ptp([r["ANGLEA"] for r in runs])
        assert spread == 0.0 or spread < 1e-12 * abs(runs[0]["ANGLEA"])
        md.add(runs[0]["boxes"], runs[0]["elements"], med["setup"], med["trim"], total, med["tables"],
               med["tables d/dq"], med["rigid lattice"], total / med["rigid lattice"])
        t_setup, t_first, t_tot, J, twist = totals_run(model, info, args.repeat)
        err, tol = check_against_kernel(model, info, J, twist)
        if not np.all(err <= tol):
            raise RuntimeError(f"totals differ from the kernel's central differences: errors {err}, tolerances {tol}")
        mdt.add(runs[0]["boxes"], total, t_setup, t_first, t_tot, t_tot / total, "<= 2", float(np.max(err / tol)))
    print(md.markdown() + "\n")
    print(mdt.markdown())
    bench_markdown.write(path, "bench_aircraft.py", [md, mdt],
                         intro="Free-flying trim (SUPORT 35, 1 g) of a wing + winglet + tail + fuselage stick "
                               f"half model; medians of {args.repeat}. Totals: rev mode (OpenMDAO's pick), "
                               "StaticTrim.solve_linear on the kernel's factors, checked against central "
                               "differences of the kernel's trim.")


if __name__ == "__main__":
    main()
