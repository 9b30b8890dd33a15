"""Wall time of one coupled static aeroelastic analysis for the seed's six models (Table 6).

For each model (beam element size x box mesh, the ATR 72 wing box, case 3: alpha 8 deg, sea level):
  setup    building the OpenMDAO problem (geometry, layouts, sparsity patterns)
  cold     the first analysis of a geometry: influence matrix + LU, transfer matrix, beam
           factorisation, coupled Newton solve
  warm     a new flight condition on the same geometry (alpha changed; the SOL 144 influence
           matrix and its LU are reused): the cost of one more case, as in a sweep
medians of --repeat runs (cold: fresh problems), Newton iterations, peak traced memory of one
cold analysis (tracemalloc, measured in a separate run), and the paper's Nastran time. The runs
use the thread policy of ``common.thread_pools`` (``build_problem(threads="auto")``).

Then, in this process that has run the models, the LU time (scipy.linalg.lu_factor) of a fixed
320 x 320 matrix with BLAS at one thread (the policy) and at one thread per core, on its own and
with a busy neighbour process (a subprocess spinning one core for at most --neighbour-seconds):
the thread fight the policy avoids: median, mean and maximum of --lu-repeat factorisations.

    python benchmarks/bench_coupled.py [--repeat 3] [--model problems/models/atr72_wingbox.toml]
"""
import argparse
import os
import statistics
import subprocess
import sys
import time
import tracemalloc
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import scipy.linalg

import bench_markdown
from aeroelastic_components.app.analysis import newton_iterations
from aeroelastic_components.common import thread_pools
from aeroelastic_components.app.model_file import load_model
from aeroelastic_components.app.paper_cases import (MODELS_DIR, model_definition, nastran_seconds, seed_cases,
                                                seed_models)
from aeroelastic_components.presets.atr72 import BOX_MESHES
from aeroelastic_components.coupling.static_model import ModelDefinition, build_problem, set_flight_points


def one_model(d, point, repeat):
    setup, cold, warm, iters = [], [], [], 0
    for _ in range(repeat):
        t0 = time.perf_counter()
        prob = build_problem(d, [point], geometry_partials=False)
        prob.final_setup()
        t1 = time.perf_counter()
        prob.run_model()
        t2 = time.perf_counter()
        setup.append(t1 - t0)
        cold.append(t2 - t1)
        iters = newton_iterations(prob, "point")
        for alpha in (3.0, 5.0, 8.0):
            prob.set_val("point.alpha", alpha, units="deg")
            t = time.perf_counter()
            prob.run_model()
            warm.append(time.perf_counter() - t)
    tracemalloc.start()
    prob = build_problem(d, [point], geometry_partials=False)
    prob.run_model()
    peak = tracemalloc.get_traced_memory()[1] / 2 ** 20
    tracemalloc.stop()
    return statistics.median(setup), statistics.median(cold), statistics.median(warm), iters, peak


SPIN = "import sys, time\nend = time.monotonic() + float(sys.argv[1])\nwhile time.monotonic() < end:\n    pass\n"


@contextmanager
def busy_neighbour(seconds):
    """A subprocess spinning one core for at most ``seconds`` (it stops by itself; killed on exit)."""
    proc = subprocess.Popen([sys.executable, "-c", SPIN, str(seconds)])
    try:
        time.sleep(0.2)                  # let it start spinning
        yield proc
    finally:
        proc.kill()
        proc.wait()


def lu_times(repeat, n=320):
    """Median, mean and maximum lu_factor time (s) of a fixed, well-conditioned n x n matrix."""
    a = np.random.default_rng(320).standard_normal((n, n)) + n * np.eye(n)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        scipy.linalg.lu_factor(a)
        times.append(time.perf_counter() - t)
    return statistics.median(times), statistics.fmean(times), max(times)


def lu_after_run(repeat, neighbour_seconds):
    """The LU-after-run table: BLAS threads x (quiet, busy neighbour); printed, and returned as a
    bench_markdown.Table."""
    cores = os.cpu_count() or 1
    md = bench_markdown.Table("", [("BLAS threads", "d"), ("neighbour", None), ("median ms", ".2f"),
                                   ("mean ms", ".2f"), ("max ms", ".2f")])
    print(f"\nlu_factor of a fixed 320 x 320 matrix after the runs, {repeat} factorisations")
    head = f"{'BLAS threads':>12} {'neighbour':>10} {'median ms':>9} {'mean ms':>8} {'max ms':>8}"
    print(head)
    print("-" * len(head))
    for blas in sorted({1, cores}):
        for busy in (False, True):
            with thread_pools.limited(thread_pools.ThreadPolicy(blas=blas, numba=None)):
                if busy:
                    with busy_neighbour(neighbour_seconds):
                        med, mean, top = lu_times(repeat)
                else:
                    med, mean, top = lu_times(repeat)
            print(f"{blas:>12} {'busy' if busy else 'none':>10} {med * 1e3:>9.2f} {mean * 1e3:>8.2f} "
                  f"{top * 1e3:>8.2f}")
            md.add(blas, "busy" if busy else "none", med * 1e3, mean * 1e3, top * 1e3)
    return md


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--model", default=str(MODELS_DIR / "atr72_wingbox.toml"))
    ap.add_argument("--markdown", metavar="FILE", help="also write the tables as markdown (bench_markdown)")
    ap.add_argument("--lu-repeat", type=int, default=25)
    ap.add_argument("--neighbour-seconds", type=float, default=30.0)
    ap.add_argument("--lu-only", action="store_true", help="one coarse run, then the LU table only")
    args = ap.parse_args(argv)
    md = bench_markdown.Table("", [("elem size m", "g"), ("elements", "d"), ("boxes", None), ("setup s", ".3f"),
                                   ("cold s", ".3f"), ("warm s", ".3f"), ("Newton it", "d"), ("peak MiB", ".1f"),
                                   ("Nastran s", "g"), ("Nastran/warm", ".0f"), ("BLAS/numba threads", None)])
    base = ModelDefinition.from_model(load_model(args.model))
    case3 = seed_cases()[2][2]
    nastran = nastran_seconds()
    # warm-up: numba kernels load from their cache, OpenMDAO imports settle
    prob = build_problem(model_definition(base, 0.025, "coarse"), [case3], geometry_partials=False)
    prob.run_model()
    set_flight_points(prob, [case3])
    if args.lu_only:
        bench_markdown.write(args.markdown, "LU after a run (bench_coupled.py --lu-only)",
                             [lu_after_run(args.lu_repeat, args.neighbour_seconds)])
        return
    print(f"model {Path(args.model).name}, case 3 (alpha 8 deg, q 11348.4 Pa), medians of {args.repeat}")
    head = (f"{'elem size':>9} {'elements':>8} {'boxes':>9} {'setup s':>8} {'cold s':>8} {'warm s':>8} "
            f"{'Newton it':>9} {'peak MiB':>8} {'Nastran s':>9} {'Nastran/warm':>12} {'BLAS/numba thr':>14}")
    print(head)
    print("-" * len(head))
    for es, boxes in seed_models():
        d = model_definition(base, es, boxes)
        m = BOX_MESHES[boxes]
        label = f"{m.wing_chordwise * m.wing_spanwise}+{m.winglet_chordwise * m.winglet_spanwise}"
        setup, cold, warm, iters, peak = one_model(d, case3, args.repeat)
        policy = thread_pools.choose(d.n_boxes)
        ne = d.folding_wing().beam_layout.n_elements
        ref = nastran[(es, label)]
        print(f"{es:>9} {ne:>8} {label:>9} {setup:>8.3f} {cold:>8.3f} {warm:>8.3f} {iters:>9} {peak:>8.1f} "
              f"{ref:>9} {ref / warm:>12.0f} {f'{policy.blas}/{policy.numba}':>14}")
        md.add(es, ne, label, setup, cold, warm, iters, peak, ref, ref / warm, f"{policy.blas}/{policy.numba}")
    lu = lu_after_run(args.lu_repeat, args.neighbour_seconds)
    bench_markdown.write(args.markdown, "One coupled analysis (bench_coupled.py)", [md, lu],
                         intro=f"model {Path(args.model).name}, case 3 (alpha 8 deg, q 11348.4 Pa), medians of "
                               f"{args.repeat}; Nastran s: the paper's Table 6, per run; then the LU of a fixed "
                               f"320 x 320 matrix after the runs, {args.lu_repeat} factorisations")


if __name__ == "__main__":
    main()
