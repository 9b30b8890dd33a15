"""Wall time of one coupled static aeroelastic analysis for the seed's six models (Table 6).

For each model (beam element size x box mesh, the ATR 72 wing box, case 3: alpha 8 deg, sea level):
  setup    building the OpenMDAO problem (geometry, layouts, sparsity patterns)
  cold     the first analysis of a geometry: influence matrix + LU, transfer matrix, beam
           factorisation, coupled Newton solve
  warm     a new flight condition on the same geometry (alpha changed; the SOL 144 influence
           matrix and its LU are reused): the cost of one more case, as in a sweep
medians of --repeat runs (cold: fresh problems), Newton iterations, peak traced memory of one
cold analysis (tracemalloc, measured in a separate run), and the paper's Nastran time.

    python benchmarks/bench_coupled.py [--repeat 3] [--model problems/models/atr72_wingbox.toml]
"""
import argparse
import statistics
import time
import tracemalloc
from pathlib import Path

import bench_markdown
from aeroelastic_components.app.analysis import newton_iterations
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--model", default=str(MODELS_DIR / "atr72_wingbox.toml"))
    ap.add_argument("--markdown", metavar="FILE", help="also write the table as markdown (bench_markdown)")
    args = ap.parse_args(argv)
    md = bench_markdown.Table("", [("elem size m", "g"), ("elements", "d"), ("boxes", None), ("setup s", ".3f"),
                                   ("cold s", ".3f"), ("warm s", ".3f"), ("Newton it", "d"), ("peak MiB", ".1f"),
                                   ("Nastran s", "g"), ("Nastran/warm", ".0f")])
    base = ModelDefinition.from_model(load_model(args.model))
    case3 = seed_cases()[2][2]
    nastran = nastran_seconds()
    # warm-up: numba kernels load from their cache, OpenMDAO imports settle
    prob = build_problem(model_definition(base, 0.025, "coarse"), [case3], geometry_partials=False)
    prob.run_model()
    set_flight_points(prob, [case3])
    print(f"model {Path(args.model).name}, case 3 (alpha 8 deg, q 11348.4 Pa), medians of {args.repeat}")
    head = (f"{'elem size':>9} {'elements':>8} {'boxes':>9} {'setup s':>8} {'cold s':>8} {'warm s':>8} "
            f"{'Newton it':>9} {'peak MiB':>8} {'Nastran s':>9} {'Nastran/warm':>12}")
    print(head)
    print("-" * len(head))
    for es, boxes in seed_models():
        d = model_definition(base, es, boxes)
        m = BOX_MESHES[boxes]
        label = f"{m.wing_chordwise * m.wing_spanwise}+{m.winglet_chordwise * m.winglet_spanwise}"
        setup, cold, warm, iters, peak = one_model(d, case3, args.repeat)
        ne = d.folding_wing().beam_layout.n_elements
        ref = nastran[(es, label)]
        print(f"{es:>9} {ne:>8} {label:>9} {setup:>8.3f} {cold:>8.3f} {warm:>8.3f} {iters:>9} {peak:>8.1f} "
              f"{ref:>9} {ref / warm:>12.0f}")
        md.add(es, ne, label, setup, cold, warm, iters, peak, ref, ref / warm)
    bench_markdown.write(args.markdown, "One coupled analysis (bench_coupled.py)", [md],
                         intro=f"model {Path(args.model).name}, case 3 (alpha 8 deg, q 11348.4 Pa), medians of "
                               f"{args.repeat}; Nastran s: the paper's Table 6, per run")


if __name__ == "__main__":
    main()
