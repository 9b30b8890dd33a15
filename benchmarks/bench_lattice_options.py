"""Cost of the lattice options of issue 22 (aerodynamics/trailing_legs.py).

1. The influence matrix at the seed's fine aero mesh (15 x 90 wing + 15 x 30 winglet = 1800 boxes,
   45 deg cant, Mach 0.4) and its geometry-derivative kernel: today's horseshoes (legs straight along
   +x from the bound vortex, vortex_kernels.aic_matrix / aic_gamma_derivatives) against the trailing
   nodes (trailing_leg_kernels: legs along the boxes, wake +x or along the free stream; straight legs
   through the same kernel). Medians of --repeat runs after a warm-up (numba compile excluded).
2. One nonlinear-coupling analysis of the finest seed model (beam elements 0.005 m, 1350 + 450 boxes,
   case 3: alpha 8 deg, sea level; build_problem + run_model, geometry_partials False) with the
   default (Nastran) lattice options, in this tree and, with --baseline DIR, in another checkout (a
   subprocess per analysis with that tree first on sys.path, the trees alternating): medians of
   max(3, --repeat // 2) cold analyses and their ratio.
3. The Kutta-Joukowski loads at the same 1800-box mesh (legs along the boxes, +x wake, alpha 8 deg):
   compute and compute_partials times (medians of max(3, --repeat // 2), a subprocess per tree, the
   trees alternating) and the peak resident memory that compute_partials adds (VmHWM, reset before
   it, minus the resident size before it, Linux; the partials dict copies into preallocated
   arrays of the declared shapes, resident before, as OpenMDAO's Jacobian after its first linearisation),
   with and without the x_aero partials.

    PYTHONPATH=. python benchmarks/bench_lattice_options.py [--repeat 5] [--baseline /path/to/other/checkout]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

from bench_timing import median_time


def aic_table(repeat):
    import numpy as np
    from bench_aero import atr72_mesh
    from aeroelastic_components.aerodynamics import trailing_legs as tl
    from aeroelastic_components.aerodynamics import trailing_leg_kernels as tk
    from aeroelastic_components.aerodynamics import vortex_kernels as vk
    from aeroelastic_components.aerodynamics.box_geometry import box_corner_indices, box_geometry

    lay, x = atr72_mesh(15, 90, 30)
    cor = box_corner_indices(lay)
    g = box_geometry(x, cor)
    sigma = 1.0 / np.sqrt(1.0 - 0.4 ** 2)
    gam = np.ones(lay.n_boxes)
    args = [np.ascontiguousarray(a) for a in (g.control, g.normal, g.a, g.b)]
    rows = [("today: straight +x legs", lambda: vk.aic_matrix(*args, sigma, True),
             lambda: vk.aic_gamma_derivatives(*args, gam, sigma, True, cor.astype(np.int64), lay.n_points))]
    for legs, wake in (("boxes", "x"), ("boxes", "free_stream"), ("straight", "x")):
        nd = tl.trailing_nodes(lay, legs, x)
        xn = np.ascontiguousarray(nd.points(x))
        e = tl.stretched_direction(tl.wake_direction(wake, 8.0)[0], sigma)[0]
        w = tl.node_weights(nd, gam)
        rows.append((f"legs {legs}, wake {wake}",
                     lambda nd=nd, xn=xn, e=e: tk.leg_aic_matrix(args[0], args[1], xn, nd.next, nd.box_a, nd.box_b,
                                                                 e, sigma, True),
                     lambda nd=nd, xn=xn, e=e, w=w: tk.leg_aic_gamma_derivatives(
                         args[0], args[1], xn, nd.next, nd.box_a, nd.box_b, e, gam, w, sigma, True, nd.corners,
                         nd.weights, lay.n_points)))
    print(f"\nAIC at {lay.n_boxes} boxes (seed fine mesh, mirror image), medians of {repeat} after a warm-up")
    print(f"{'kernel':<32} {'AIC s':>8} {'x today':>8} {'d/dx s':>8} {'x today':>8}")
    base = None
    for name, aic, der in rows:
        aic()
        der()
        ta, td = median_time(aic, repeat), median_time(der, repeat)
        base = base or (ta, td)
        print(f"{name:<32} {ta:>8.4f} {ta / base[0]:>8.2f} {td:>8.4f} {td / base[1]:>8.2f}")


def child_analysis(repeat):
    """Medians of cold nonlinear analyses of the finest seed model; prints one JSON line (run in a
    subprocess so that the tree on sys.path decides which package runs)."""
    import aeroelastic_components
    from aeroelastic_components.app.model_file import load_model
    from aeroelastic_components.app.paper_cases import MODELS_DIR, model_definition, seed_cases
    from aeroelastic_components.coupling.static_model import ModelDefinition, build_problem

    base = ModelDefinition.from_model(load_model(MODELS_DIR / "atr72_wingbox.toml"))
    d = model_definition(base, 0.005, "fine")
    d = replace(d, solver=replace(d.solver, coupling="nonlinear"))
    case3 = seed_cases()[2][2]
    warm = build_problem(model_definition(replace(base, solver=d.solver), 0.025, "coarse"), [case3],
                         geometry_partials=False)
    warm.run_model()
    times, cl = [], None
    for _ in range(repeat):
        prob = build_problem(d, [case3], geometry_partials=False)
        prob.final_setup()
        t0 = time.perf_counter()
        prob.run_model()
        times.append(time.perf_counter() - t0)
        cl = float(prob.get_val("point.CL")[0])
    print(json.dumps({"package": str(Path(aeroelastic_components.__file__).parent), "median_s": statistics.median(times),
                      "times": times, "CL": cl}))


class _Partials(dict):
    """Partials store like OpenMDAO's dense subjacs: preallocated arrays that assignments copy into."""

    def __setitem__(self, key, value):
        import numpy as np
        if key in self:
            np.copyto(self[key], value.toarray() if hasattr(value, "toarray") else value)
        else:
            super().__setitem__(key, value)


def _status_bytes(field):
    """VmRSS / VmHWM of this process (bytes, Linux)."""
    with open("/proc/self/status") as f:
        return [int(line.split()[1]) * 1024 for line in f if line.startswith(field + ":")][0]


def _reset_peak():
    """Reset VmHWM to the current resident size (Linux >= 4.0: write 5 to clear_refs)."""
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")


def child_kj(repeat, geometry_partials, measure):
    """One JSON line: Kutta-Joukowski compute / compute_partials medians or (measure 'memory', first call in
    this process) the peak memory compute_partials adds."""
    import numpy as np
    import openmdao.api as om
    import aeroelastic_components
    from bench_aero import atr72_mesh
    from aeroelastic_components.aerodynamics import KuttaJoukowskiLoads
    from aeroelastic_components.aerodynamics.lattice import solve_vlm

    lay, x = atr72_mesh(15, 90, 30)
    try:
        comp = KuttaJoukowskiLoads(layout=lay, geometry_partials=geometry_partials)
    except KeyError:                    # a tree without the option: x_aero partials always
        if not geometry_partials:
            print(json.dumps({"skipped": True}))
            return
        comp = KuttaJoukowskiLoads(layout=lay)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("kj", comp)
    prob.setup()
    prob.final_setup()
    inputs = {"circulation": solve_vlm(lay, x, 8.0, 0.4)["gamma"], "x_aero": x, "q": np.array([11348.4]),
              "alpha": np.array([8.0]), "mach": np.array([0.4])}
    n3, nb = 3 * lay.n_points, lay.n_boxes
    shapes = {"circulation": (n3, nb), "x_aero": (n3, n3), "q": (n3, 1), "alpha": (n3, 1), "mach": (n3, 1)}
    partials = _Partials({("f_aero", k): np.full(v, 0.0) for k, v in shapes.items()
                          if geometry_partials or k != "x_aero"})
    outputs = {"f_aero": np.zeros((lay.n_points, 3))}
    comp.compute(inputs, outputs)
    if measure == "memory":
        _reset_peak()
        before = _status_bytes("VmRSS")
        comp.compute_partials(inputs, partials)
        peak = _status_bytes("VmHWM") - before
        stored = sum(v.nbytes for v in partials.values())
        print(json.dumps({"peak_MB": peak / 1e6, "stored_MB": stored / 1e6,
                          "package": str(Path(aeroelastic_components.__file__).parent)}))
        return
    comp.compute_partials(inputs, partials)                              # warm-up (numba compile)
    tc = median_time(lambda: comp.compute(inputs, outputs), repeat)
    tp = median_time(lambda: comp.compute_partials(inputs, partials), repeat)
    print(json.dumps({"compute_s": tc, "partials_s": tp, "f": float(np.abs(outputs["f_aero"]).max()),
                      "dx": float(np.abs(partials[("f_aero", "x_aero")]).max()) if geometry_partials else 0.0}))


def kj_table(trees, repeat):
    n = max(3, repeat // 2)
    print(f"\nKutta-Joukowski loads at 1800 boxes (legs boxes, wake x, alpha 8 deg): medians of {n}, "
          f"memory: fresh process")
    print(f"{'tree':<10} {'x partials':>10} {'compute s':>10} {'partials s':>11} {'peak MB':>9} {'stored MB':>10}")
    for geo in (True, False):
        times = {name: [] for name, _ in trees}
        for _ in range(n):
            for name, tree in trees:
                times[name].append(run_child(tree, 1, ["--kj", str(geo), "time"]))
        for name, tree in trees:
            mem = run_child(tree, 1, ["--kj", str(geo), "memory"])
            if mem.get("skipped"):
                print(f"{name:<10} {str(geo):>10}   (no geometry_partials option)")
                continue
            ts = times[name]
            print(f"{name:<10} {str(geo):>10} {statistics.median(t['compute_s'] for t in ts):>10.3f} "
                  f"{statistics.median(t['partials_s'] for t in ts):>11.3f} {mem['peak_MB']:>9.0f} "
                  f"{mem['stored_MB']:>10.0f}")


def run_child(tree, repeat, extra=()):
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", "--repeat", str(repeat),
                          *extra], cwd=str(tree), env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--baseline", help="another checkout of the package (e.g. main) for the analysis ratio")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--skip-aic", action="store_true", help="no AIC table")
    ap.add_argument("--skip-kj", action="store_true", help="no Kutta-Joukowski table")
    ap.add_argument("--skip-analysis", action="store_true", help="no coupled analysis table")
    ap.add_argument("--kj", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        if args.kj:
            child_kj(args.repeat, args.kj[0] == "True", args.kj[1])
        else:
            child_analysis(args.repeat)
        return
    if not args.skip_aic:
        aic_table(args.repeat)
    here = Path(__file__).resolve().parents[1]
    trees = [("this tree", here)] + ([("baseline", Path(args.baseline).resolve())] if args.baseline else [])
    if not args.skip_kj:
        kj_table(trees, args.repeat)
    if args.skip_analysis:
        return
    n = max(3, args.repeat // 2)
    print(f"\nnonlinear coupling, finest seed model (0.005 m, 1350+450 boxes), case 3, cold run_model, medians of {n}")
    print(f"{'tree':<10} {'median s':>9} {'ratio':>7} {'CL':>10}  package")
    runs = {name: [] for name, _ in trees}
    for _ in range(n):                 # the trees alternate, so that a busy neighbour loads both alike
        for name, tree in trees:
            runs[name].append(run_child(tree, 1))
    ref = statistics.median(r["median_s"] for r in runs[trees[-1][0]])
    for name, rs in runs.items():
        t = statistics.median(r["median_s"] for r in rs)
        print(f"{name:<10} {t:>9.3f} {t / ref:>7.2f} {rs[0]['CL']:>10.6f}  {rs[0]['package']}")


if __name__ == "__main__":
    main()
