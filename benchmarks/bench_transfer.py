"""Benchmark of the transfers on the reference paper's finest combination (Tables 5-6): 3011 beam
elements (0.005 m: wing 2700 + winglet 311) and 1800 boxes (wing 15 x 90, winglet 15 x 30), winglet
canted 60 deg, from the ATR 72 preset (aeroelastic_components.presets.atr72).

Prints, per method: G build time, one displacement transfer G u and one load transfer G^T f
(median of N runs), the coordinate derivatives (complex step, colouring), nnz(G), peak memory of
the build (tracemalloc).

    python benchmarks/bench_transfer.py [--runs 7] [--markdown FILE]
"""
import argparse
import time
import tracemalloc

import numpy as np
import openmdao.api as om

import bench_markdown
from bench_timing import median_time
from aeroelastic_components.presets.atr72 import atr72_folding_wing
from aeroelastic_components.transfer import (METHODS, DisplacementTransfer, LoadTransfer, TransferDerivatives,
                                             transfer_matrix)


def peak_memory(fn):
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--markdown", metavar="FILE", help="also write the tables as markdown (bench_markdown)")
    args = parser.parse_args()
    fw = atr72_folding_wing(element_size=0.005, boxes="fine", cant_deg=60.0)
    xa, xs, al, bl = fw.x_aero0(), fw.x_struct0(), fw.aero_layout, fw.beam_layout
    source = "ATR 72 preset"
    rng = np.random.default_rng(0)
    u = 1e-3 * rng.standard_normal(6 * bl.n_nodes)
    f = rng.standard_normal(xa.shape)
    print(f"mesh ({source}): {bl.n_elements} beam elements, {bl.n_nodes} nodes, {al.n_boxes} boxes, "
          f"{al.n_points} aero points; median of {args.runs} runs")
    head = f"{'method':12s} {'build G [s]':>12s} {'G u [s]':>10s} {'G^T f [s]':>10s} " \
           f"{'dG/dx [s]':>10s} {'nnz(G)':>8s} {'peak build [MiB]':>17s} {'peak dG/dx [MiB]':>17s}"
    print(head)
    print("-" * len(head))
    md_g = bench_markdown.Table("Transfer matrix G", [("method", None), ("build G s", ".4f"), ("G u s", ".2e"),
                                ("G^T f s", ".2e"), ("dG/dx s", ".3f"), ("nnz(G)", "d"),
                                ("peak build MiB", ".1f"), ("peak dG/dx MiB", ".1f")])
    for method in METHODS:
        g = transfer_matrix(xa, xs, al, bl, method)
        t_build = median_time(lambda: transfer_matrix(xa, xs, al, bl, method), args.runs)
        t_u = median_time(lambda: g @ u, args.runs)
        t_f = median_time(lambda: g.T @ f.ravel(), args.runs)
        t_d = median_time(lambda: TransferDerivatives(xa, xs, al, bl, method), max(3, args.runs // 2))
        m_build = peak_memory(lambda: transfer_matrix(xa, xs, al, bl, method))
        m_d = peak_memory(lambda: TransferDerivatives(xa, xs, al, bl, method))
        print(f"{method:12s} {t_build:12.4f} {t_u:10.2e} {t_f:10.2e} {t_d:10.3f} {g.nnz:8d} "
              f"{m_build:17.1f} {m_d:17.1f}")
        md_g.add(method, t_build, t_u, t_f, t_d, g.nnz, m_build, m_d)

    print()
    print("OpenMDAO components (DisplacementTransfer + LoadTransfer, sparsity from the jig coordinates):")
    head = f"{'method':12s} {'setup [s]':>10s} {'run_model [s]':>14s} {'1st linearize [s]':>18s} " \
           f"{'re-linearize, new u/f [s]':>26s}"
    print(head)
    print("-" * len(head))
    md_om = bench_markdown.Table("OpenMDAO components (DisplacementTransfer + LoadTransfer)", [("method", None),
                                 ("setup s", ".3f"), ("run_model s", ".4f"), ("1st linearize s", ".3f"),
                                 ("re-linearize, new u/f s", ".4f")])
    for method in METHODS:
        kw = dict(aero_layout=al, beam_layout=bl, method=method, x_aero0_ref=xa, x_struct0_ref=xs)
        t0 = time.perf_counter()
        prob = om.Problem()
        prob.model.add_subsystem("disp", DisplacementTransfer(**kw), promotes=["*"])
        prob.model.add_subsystem("load", LoadTransfer(**kw), promotes=["*"])
        prob.setup()
        prob.final_setup()
        t1 = time.perf_counter()
        prob.set_val("u_struct", u)
        prob.set_val("f_aero", f)
        prob.run_model()
        t2 = time.perf_counter()
        prob.model.disp.run_linearize()
        prob.model.load.run_linearize()
        t3 = time.perf_counter()

        def relinearize():
            prob.set_val("u_struct", u * rng.random())
            prob.set_val("f_aero", f * rng.random())
            prob.model.disp.run_linearize()
            prob.model.load.run_linearize()
        t_re = median_time(relinearize, args.runs)
        print(f"{method:12s} {t1 - t0:10.3f} {t2 - t1:14.4f} {t3 - t2:18.3f} {t_re:26.4f}")
        md_om.add(method, t1 - t0, t2 - t1, t3 - t2, t_re)
    bench_markdown.write(args.markdown, "Transfers (bench_transfer.py)", [md_g, md_om],
                         intro=f"{bl.n_elements} beam elements, {al.n_boxes} boxes ({source}), winglet at 60 deg "
                               f"cant; median of {args.runs} runs; peak = tracemalloc")


if __name__ == "__main__":
    main()
