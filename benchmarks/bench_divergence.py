"""Benchmark of the static aeroelastic extras: divergence q and elastic/rigid lift slope, ATR 72 models.

For each of the reference paper's 6 models (Table 5 element sizes x section 8.2 box meshes; wing-box sections,
locked winglet at 0 deg cant, Mach 0.4): build the SOL 144 operators (beam assembly + splu, spline,
AIC + LU) and solve the divergence eigenproblem matrix-free with ARPACK (largest real part of
C K^-1 B). Wall times are medians of N_RUNS after one warm-up (numba compilation excluded); peak
memory is tracemalloc's peak over one build + eigen solve (numpy arrays included). Also prints the
elastic/rigid CL_alpha ratio at the paper's two dynamic pressures and the paper-section q_div.

    python benchmarks/bench_divergence.py [--quick] [--markdown FILE]
"""
import statistics
import sys
import time
import tracemalloc

import bench_markdown
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import ELEMENT_SIZES_M, atr72_wing, atr72_winglet, load_seed
from aeroelastic_components.stability.static_aeroelastic import StaticAeroelasticOperators
from aeroelastic_components.coupling.static_model import ModelDefinition

N_RUNS = 3
MACH = 0.4


def definition(boxes, element_size, section="wingbox"):
    return ModelDefinition(wing=atr72_wing(boxes), winglet=atr72_winglet(boxes),
                           beam_mesh=BeamMesh(element_size=element_size), section=section)


def run_once(d):
    t0 = time.perf_counter()
    ops = StaticAeroelasticOperators(d, mach=MACH)
    t1 = time.perf_counter()
    count = [0]
    apply = ops.apply_M

    def counted(x):
        count[0] += 1
        return apply(x)

    ops.apply_M = counted
    res = ops.divergence()
    t2 = time.perf_counter()
    return ops, res, t1 - t0, t2 - t1, count[0]


def main(quick=False, markdown=None):
    seed = load_seed()["flight_conditions_table4"]
    q_sl, q_7k = seed["q_sea_level"], seed["q_7000m"]
    sizes = ELEMENT_SIZES_M[:1] if quick else ELEMENT_SIZES_M
    run_once(definition("coarse", 0.025))  # warm-up: numba kernels, sparse patterns
    rows = []
    for boxes in ("coarse", "fine"):
        for h in sizes:
            d = definition(boxes, h)
            runs = [run_once(d) for _ in range(N_RUNS)]
            ops, res = runs[-1][0], runs[-1][1]
            tracemalloc.start()
            run_once(d)
            peak = tracemalloc.get_traced_memory()[1] / 2 ** 20
            tracemalloc.stop()
            t0 = time.perf_counter()
            rigid = ops.lift_slope(None)
            ratios = [ops.lift_slope(q) / rigid for q in (q_sl, q_7k)]
            t_ls = time.perf_counter() - t0
            rows.append((boxes, h, ops.beam.layout.n_elements, ops.n_boxes, ops.n_dof,
                         statistics.median(r[2] for r in runs), statistics.median(r[3] for r in runs), runs[-1][4],
                         peak, res.q_div, res.method, rigid, ratios, t_ls, res.timings))
    title = f"Divergence (SOL 144 linear operators, Mach {MACH}, wing box, locked winglet at 0 deg), median of {N_RUNS}"
    print(title)
    table = ["| mesh   | elem. size m | elements | boxes | dofs  | build s | eigen s | matvecs | peak MB | q_div Pa  "
          "| CLa rigid /rad | ratio q=11348 | ratio q=4604 | 3 lift slopes s |",
             "|--------|-------------:|---------:|------:|------:|--------:|--------:|--------:|--------:|----------:"
          "|---------------:|--------------:|-------------:|----------------:|"]
    for r in rows:
        table.append(f"| {r[0]:6s} | {r[1]:12.3f} | {r[2]:8d} | {r[3]:5d} | {r[4]:5d} | {r[5]:7.3f} | {r[6]:7.3f} | "
              f"{r[7]:7d} | {r[8]:7.1f} | {r[9]:9.6g} | {r[11]:14.4f} | {r[12][0]:13.5f} | {r[12][1]:12.5f} | "
              f"{r[13]:15.3f} |")
    print("\n".join(table))
    t = rows[-1][14]
    notes = ["finest model, build breakdown (last run, s): " + ", ".join(f"{k} {v:.3f}" for k, v in t.items())]
    for boxes, h in (("coarse", 0.025), ("fine", sizes[-1])):
        res = run_once(definition(boxes, h, section="paper"))[1]
        notes.append(f"paper sections (Tables 1-2), {boxes} boxes, {h} m: {res.text}")
    print("\n".join(notes))
    bench_markdown.write(markdown, "Divergence (bench_divergence.py)", ["\n".join(table), "\n\n".join(notes)],
                         intro=title)


if __name__ == "__main__":
    path, argv = bench_markdown.markdown_option()
    main(quick="--quick" in argv, markdown=path)
