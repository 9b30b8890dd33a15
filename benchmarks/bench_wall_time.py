"""``wall_time`` of ``aeroelastic static`` (build + solve in one process, imports excluded) against
its goals, in fresh processes, with where the time goes.

Cases
  rectangular  OpenAeroStruct's rectangular-wing test (benchmarks/models/rectangular_wing.toml:
               10 m span x 1 m chord, 8 x 40 boxes, 40 elements, nonlinear coupling); goal 0.15 s
  finest       the seed's finest model (atr72_wingbox.toml at 0.005 m elements and the fine box
               mesh: 3011 elements, 1800 boxes, linear coupling, case 3); goal 0.3 s

A warm-up process first (numba's cache is then warm: a cold cache compiles every kernel once,
which is not what a user pays after the first run), then --runs fresh processes per case, each
building and solving the case with ``run_static``; medians. The breakdown of that first run (s):
  imports      numpy, scipy, OpenMDAO; numba with its start-up (common.numba_registries); this
               package (excluded from wall_time)
  Problem()    om.Problem's construction (the first one of a process finds OpenMDAO's report plugins)
  setup        Problem.setup (the model's components, their options and sparsity patterns)
  final_setup  OpenMDAO's final_setup (vectors, transfers, the components' declared partials)
  kernel loads the first call of each numba kernel a run uses (its cached machine code loaded),
               wherever it happens (taken out of the other rows)
  dense LU     scipy.linalg.lu_factor (the influence matrix)
  AIC build    the influence matrix (lattice.influence_matrix: the compiled kernel, without its load)
  beam LU      the sparse factorisation of the beam's system (BeamModel.factorize)
  solve rest   the rest of wall_time (the other components' work, Newton and OpenMDAO's loops)
then "numerical floor", dense LU + AIC build + beam LU + kernel loads (what no framework change
removes at these thread counts), "OpenMDAO set-up", Problem() + setup + final_setup, and "OpenMDAO
blank set-up", the set-up of a Problem of the same groups, variables and connections whose
components do nothing (``blank_set_up``: OpenMDAO's own share of our set-up, measured after the runs).
then "second run", the wall_time of building and solving the same model again in that process
(kernels loaded), and "process", the whole child process (imports and both runs; wall clock from
the parent).
``--against DIR`` runs the same children on another checkout of the package (a baseline) in turn
with this one (A B A B ...), and prints its table and the ratio of the medians. ``--policy-study``
adds wall_time for each BLAS x numba thread count, with and without a busy neighbour process
(the measurements behind common.thread_pools' policy).

    python benchmarks/bench_wall_time.py [--runs 5] [--case rectangular|finest|all] [--against DIR]
                                         [--policy-study]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from bench_timing import median_time

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
GOALS = {"rectangular": 0.15, "finest": 0.3}


def child(case, blas_threads=None, numba_threads=None):
    """One run in this fresh process (thread counts: the policy's, or ``blas_threads`` / ``numba_threads`` when
    given), then a second one of the same model in it; prints the timings as JSON on the last line."""
    t0 = time.perf_counter()
    import numpy  # noqa: F401
    import scipy.linalg
    import scipy.sparse.linalg
    import openmdao.api as om
    t1 = time.perf_counter()
    try:
        import aeroelastic_components.common.numba_registries  # noqa: F401
    except ImportError:                                   # an older checkout, for a baseline
        import numba  # noqa: F401
    t2 = time.perf_counter()
    from numba.core import dispatcher
    from aeroelastic_components.app.analysis import run_static
    from aeroelastic_components.app.model_file import load_model
    from aeroelastic_components.app.paper_cases import MODELS_DIR, model_definition
    from aeroelastic_components.coupling.static_model import ModelDefinition
    from aeroelastic_components.aerodynamics import vortex_lattice_solver
    from aeroelastic_components.structures.beam_model import BeamModel
    try:
        from aeroelastic_components.app.cli import freeze_imported_objects
        freeze_imported_objects()                         # as the command does before its run
    except ImportError:                                   # an older checkout, for a baseline
        pass
    t3 = time.perf_counter()

    spent = dict.fromkeys(("Problem()", "setup", "final_setup", "dense LU", "AIC build", "beam LU"), 0.0)
    kernels = {}
    phase = []                  # the timed phases being run (what runs inside one is not counted twice)

    def timed(key, fn):
        def call(*args, **kw):
            t = time.perf_counter()
            phase.append(key)
            try:
                return fn(*args, **kw)
            finally:
                phase.pop()
                dt = time.perf_counter() - t
                spent[key] += dt
                if phase:
                    spent[phase[-1]] -= dt
        return call

    om.Problem.__init__ = timed("Problem()", om.Problem.__init__)
    om.Problem.setup = timed("setup", om.Problem.setup)
    om.Problem.final_setup = timed("final_setup", om.Problem.final_setup)
    scipy.linalg.lu_factor = timed("dense LU", scipy.linalg.lu_factor)
    vortex_lattice_solver.influence_matrix = timed("AIC build", vortex_lattice_solver.influence_matrix)
    BeamModel.factorize = timed("beam LU", BeamModel.factorize)
    compile_for_args = dispatcher.Dispatcher._compile_for_args

    def load(self, *args, **kw):
        t = time.perf_counter()
        try:
            return compile_for_args(self, *args, **kw)
        finally:
            dt = time.perf_counter() - t
            kernels[self.py_func.__name__] = kernels.get(self.py_func.__name__, 0.0) + dt
            if phase:
                spent[phase[-1]] -= dt
    dispatcher.Dispatcher._compile_for_args = load

    if case == "rectangular":
        model = load_model(HERE / "models" / "rectangular_wing.toml")
        definition = None
    else:
        model = load_model(MODELS_DIR / "atr72_wingbox.toml")
        definition = model_definition(ModelDefinition.from_model(model), 0.005, "fine")
    threads = ({} if blas_threads is None and numba_threads is None
               else {"blas_threads": blas_threads, "numba_threads": numba_threads})
    r = run_static(model, definition=definition, **threads)
    if not r["converged"]:
        raise SystemExit(f"{case}: not converged: {r['message']}")
    wall = r["wall_time"]
    loads = sum(kernels.values())
    out = {"imports numpy/scipy/OpenMDAO": t1 - t0, "imports numba + start-up": t2 - t1,
           "imports this package": t3 - t2, "wall_time": wall, **spent, "kernel loads": loads,
           "solve rest": wall - sum(spent.values()) - loads,
           "numerical floor": spent["dense LU"] + spent["AIC build"] + spent["beam LU"] + loads,
           "OpenMDAO set-up": spent["Problem()"] + spent["setup"] + spent["final_setup"],
           "kernels": dict(kernels), "elements": r["n_elements"], "boxes": r["n_boxes"], "CL": r["CL"],
           "threads": f"{r.get('blas_threads')}/{r.get('numba_threads')}"}
    out["second run"] = run_static(model, definition=definition, **threads)["wall_time"]
    out["OpenMDAO blank set-up"] = blank_set_up(model, definition)
    print(json.dumps(out))


def blank_set_up(model, definition, repeats=3):
    """OpenMDAO's own set-up cost for this model's shape (s, median of ``repeats``, in this warm
    process): a Problem with the same groups, components, variables (names, shapes, units) and
    connections, whose components have no partials and no work, set up as ``run_static``'s
    (mode 'fwd') and final_setup. What remains of our set-up beyond it is this package's."""
    import openmdao.api as om
    from aeroelastic_components.app.analysis import flight_point
    from aeroelastic_components.coupling.static_model import ModelDefinition, build_problem
    from aeroelastic_components.solvers import openmdao_adapter as oma

    d = definition or ModelDefinition.from_model(model)
    prob = build_problem(d, [flight_point(model, None, None, None, None, None)], geometry_partials=False,
                         threads=None, analysis_only=True)
    prob.final_setup()
    ins = dict(prob.model.list_inputs(out_stream=None, shape=True, units=True))
    outs = dict(prob.model.list_outputs(out_stream=None, shape=True, units=True))
    sources = {t: s for t, s in oma.connection_sources(prob.model).items() if s in outs}
    comps = [c.pathname for c in prob.model.system_iter(recurse=True, typ=om.ExplicitComponent)] + \
        [c.pathname for c in prob.model.system_iter(recurse=True, typ=om.ImplicitComponent)]
    comps = [c for c in comps if c != "_auto_ivc"]        # (OpenMDAO adds its own for unconnected inputs)

    class Blank(om.ExplicitComponent):
        def initialize(self):
            self.options.declare("variables")

        def setup(self):
            for io, name, shape, units in self.options["variables"]:
                (self.add_input if io == "in" else self.add_output)(name, shape=shape, units=units)

    def variables(path):
        own = lambda name: name.rsplit(".", 1)[0] == path
        return ([("in", n.rsplit(".", 1)[1], outs[sources[n]]["shape"] if n in sources else m["shape"], m["units"])
                 for n, m in ins.items() if own(n)]
                + [("out", n.rsplit(".", 1)[1], m["shape"], m["units"]) for n, m in outs.items() if own(n)])

    def build():
        p = om.Problem(comm=oma.problem_comm(), reports=False)
        groups = {"": p.model}
        for path in comps:
            parts = path.split(".")
            for k in range(1, len(parts)):
                key = ".".join(parts[:k])
                if key not in groups:
                    groups[key] = groups[".".join(parts[:k - 1])].add_subsystem(parts[k - 1], om.Group())
            groups[".".join(parts[:-1])].add_subsystem(parts[-1], Blank(variables=variables(path)))
        for target, source in sources.items():
            p.model.connect(source, target)
        p.setup(mode="fwd")
        p.final_setup()

    return median_time(build, repeats)


def run_child(case, root=ROOT, threads=()):
    """One fresh process running ``case`` with the package of ``root`` (``threads``: extra
    ``--blas N --numba N`` arguments); its timings."""
    env = dict(os.environ, PYTHONPATH=str(root))
    t = time.perf_counter()
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", case, *threads], cwd=root,
                          env=env, capture_output=True, text=True)
    if proc.returncode:
        raise SystemExit(f"{case} with the package of {root} failed:\n{proc.stderr}")
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    out["process"] = time.perf_counter() - t
    return out


ROWS = ("imports numpy/scipy/OpenMDAO", "imports numba + start-up", "imports this package", "Problem()", "setup",
        "final_setup", "kernel loads", "dense LU", "AIC build", "beam LU", "solve rest", "wall_time",
        "numerical floor", "OpenMDAO set-up", "OpenMDAO blank set-up", "second run", "process")


def table(results, title):
    cases = list(results)
    runs = len(next(iter(results.values())))
    med = {c: {k: statistics.median(r[k] for r in rs) for k in ROWS} for c, rs in results.items()}
    first = {c: rs[0] for c, rs in results.items()}
    print(f"\n{title}: aeroelastic static, medians of {runs} fresh processes (after a warm-up process)")
    for c in cases:
        print(f"  {c}: {first[c]['elements']} elements, {first[c]['boxes']} boxes, "
              f"BLAS/numba threads {first[c]['threads']}, CL {first[c]['CL']:.10f}")
    head = f"{'':<30}" + "".join(f"{c:>14}" for c in cases)
    print(head)
    print("-" * len(head))
    for k in ROWS:
        if k in ("wall_time", "numerical floor"):
            print("-" * len(head))
        print(f"{k + ' (s)':<30}" + "".join(f"{med[c][k]:>14.3f}" for c in cases))
    print(f"{'goal wall_time (s)':<30}" + "".join(f"{GOALS[c]:>14.3f}" for c in cases))
    print(f"{'wall_time / goal':<30}" + "".join(f"{med[c]['wall_time'] / GOALS[c]:>14.2f}" for c in cases))
    print(f"{'wall_time min..max (s)':<30}" + "".join(
        f"{min(r['wall_time'] for r in results[c]):>7.3f}..{max(r['wall_time'] for r in results[c]):<5.3f}"
        for c in cases))
    names = sorted({n for rs in results.values() for r in rs for n in r["kernels"]})
    print("kernel loads (first call, medians, ms)")
    for n in names:
        print(f"  {n:<28}" + "".join(
            f"{statistics.median(r['kernels'].get(n, 0.0) for r in results[c]) * 1e3:>14.1f}" for c in cases))
    return med


SPIN = "import sys, time\nend = time.monotonic() + float(sys.argv[1])\nwhile time.monotonic() < end:\n    pass\n"


def policy_study(cases, runs):
    """wall_time (first and second run in a process) for BLAS x numba thread counts, with no
    neighbour and with a busy one (a subprocess spinning one core, bounded in time): the
    measurements behind common.thread_pools' policy."""
    cores = os.cpu_count() or 1
    counts = sorted({1, cores})
    print(f"\nthread counts: wall_time medians of {runs} fresh processes (first run / second run in the process)")
    head = f"{'case':<12} {'BLAS':>4} {'numba':>5} {'no neighbour s':>18} {'busy neighbour s':>18}"
    print(head)
    print("-" * len(head))
    for case in cases:
        run_child(case)
        for blas in counts:
            for numba in counts:
                cells = []
                for busy in (False, True):
                    rows = []
                    for _ in range(runs):
                        spin = subprocess.Popen([sys.executable, "-c", SPIN, "120"]) if busy else None
                        try:
                            rows.append(run_child(case, threads=("--blas", str(blas), "--numba", str(numba))))
                        finally:
                            if spin is not None:
                                spin.kill()
                                spin.wait()
                    cells.append(f"{statistics.median(r['wall_time'] for r in rows):.3f} / "
                                 f"{statistics.median(r['second run'] for r in rows):.3f}")
                print(f"{case:<12} {blas:>4} {numba:>5} {cells[0]:>18} {cells[1]:>18}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--case", choices=("rectangular", "finest", "all"), default="all")
    ap.add_argument("--against", metavar="DIR", help="another checkout of the package, run in turn with this one")
    ap.add_argument("--policy-study", action="store_true",
                    help="also wall_time for BLAS x numba thread counts, with and without a busy neighbour")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--blas", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--numba", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(args.child, args.blas, args.numba)
        return
    cases = ("rectangular", "finest") if args.case == "all" else (args.case,)
    roots = {"this checkout": ROOT}
    if args.against:
        roots["against " + args.against] = Path(args.against).resolve()
    for root in roots.values():                       # warm-up: numba's cache, the OS file cache
        for case in cases:
            run_child(case, root)
    results = {label: {c: [] for c in cases} for label in roots}
    for _ in range(args.runs):
        for case in cases:
            for label, root in roots.items():
                results[label][case].append(run_child(case, root))
    meds = {label: table(results[label], label) for label in roots}
    if args.against:
        a, b = meds.values()
        print("\nthis checkout / against, ratio of the medians")
        for k in ("setup", "final_setup", "kernel loads", "dense LU", "wall_time", "process"):
            print(f"{k:<30}" + "".join(f"{a[c][k] / b[c][k]:>14.2f}" for c in cases))
    if args.policy_study:
        policy_study(cases, args.runs)


if __name__ == "__main__":
    main()
