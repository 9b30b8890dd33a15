"""Benchmark of the frame-graph structure (structures/frame_*.py) against the beam line (BeamModel).

1. The same beam line (bench_structures' wing + winglet with a fold spring): BeamModel's assemble +
   factorise + solve vs the frame graph built from the layout (graph validation + FrameModel setup
   (element matrices, mass, T, T^T K T) + factorise + solve). Ratio = frame / BeamModel, same run.
2. A branched free aircraft stick (fuselage + two wings with a fold joint and an engine CONM2 on an
   RBAR each + tail + fin) of about N elements: graph build + validation, FrameModel setup,
   InertiaRelief setup (SUPORT checks, m_rr, factorisation of K_ll), one solve.

Median of N_RUNS wall times.

    python benchmarks/bench_frame.py [--quick]
"""
import sys
from functools import partial

import numpy as np

import bench_timing
from bench_structures import build
from aeroelastic_components.structures import AL2024, BeamModel
from aeroelastic_components.structures.frame_graph import (BeamChain, ConcentratedMass, Constraint, FrameGraph,
                                                           JointSpring, RigidLink, graph_from_beam_layout)
from aeroelastic_components.structures.frame_model import FrameModel
from aeroelastic_components.structures.inertia_relief import InertiaRelief

N_RUNS = 5
median_time = partial(bench_timing.median_time, n=N_RUNS)
H = np.array([1.0, 0.0, 0.0])


def line_case(n_elem):
    lay, x, sec, f = build(n_elem)

    def beam():
        m = BeamModel(lay, AL2024, hinge_stiffness=2.0e5)
        K, P = m.system_matrix(x, sec, H)
        return m.factorize(K).solve(P @ f)

    def frame():
        return FrameModel(graph_from_beam_layout(lay, x, sec, AL2024, 2.0e5, H)).solve(f)

    diff = np.abs(beam() - frame()).max() / np.abs(beam()).max()
    return median_time(beam), median_time(frame), diff


SEC = dict(A=0.03, I1=2.0e-3, I2=4.0e-4, I12=0.0, J=5.0e-4, shear_area_1=0.01, shear_area_2=0.008)


def aircraft(n_target):
    """Branched free stick of about n_target elements (10 straight segments, equal element counts)."""
    pts = {"F0": (-6, 0, 0), "N": (0, 0, 0), "F2": (10, 0, 0.5), "VT": (12, 0, 3.5)}
    segs = [("F0", "N", (0, 0, 1)), ("N", "F2", (0, 0, 1)), ("F2", "VT", (1, 0, 0))]
    for s, t in ((1, "R"), (-1, "L")):
        pts.update({f"K{t}": (0.5, 5 * s, 0.3), f"W{t}": (1.0, 10 * s, 0.6), f"T{t}": (1.2, 12 * s, 1.2),
                    f"H{t}": (11, 3.5 * s, 0.6)})
        segs += [("N", f"K{t}", (1, 0, 0)), (f"K{t}", f"W{t}", (1, 0, 0)), (f"W{t}", f"T{t}", (1, 0, 0)),
                 ("F2", f"H{t}", (1, 0, 0))]
    n_el = max(1, n_target // len(segs))
    ids, xs, chains, pid, gid = [], [], [], {}, 1
    for p, c in pts.items():
        pid[p] = gid; ids.append(gid); xs.append(c); gid += 1
    out = {}
    for w in ("WR", "WL"):
        out[w] = gid; ids.append(gid); xs.append(pts[w]); gid += 1
    for k, (a, b, v) in enumerate(segs):
        pa, pb = np.array(pts[a], float), np.array(pts[b], float)
        inner = []
        for i in range(1, n_el):
            ids.append(gid); xs.append(pa + (pb - pa) * i / n_el); inner.append(gid); gid += 1
        chains.append(BeamChain(f"s{k}", (out.get(a, pid[a]), *inner, pid[b]), SEC, AL2024, v, nsm=20.0))
    links, masses = [], []
    for t in ("R", "L"):
        ids.append(gid); xs.append(np.array(pts[f"K{t}"]) + [-2.0, 0.0, -1.0])
        links.append(RigidLink(pid[f"K{t}"], gid)); masses.append(ConcentratedMass(gid, 1500.0)); gid += 1
    springs = [JointSpring(pid[w], out[w], (1, 0, 0), 4e5, name=w) for w in ("WR", "WL")]
    graph = FrameGraph(tuple(ids), np.array(xs, float), chains, rigid_links=links, springs=springs, masses=masses,
                       suport=[Constraint(pid["N"], "123456")])
    return graph, n_el * len(segs)


def aircraft_case(n_target):
    graph, n_el = aircraft(n_target)
    f = np.random.default_rng(0).normal(size=graph.n_dof)
    t_graph = median_time(lambda: aircraft(n_target))
    t_model = median_time(lambda: FrameModel(graph))
    model = FrameModel(graph)
    t_ir = median_time(lambda: InertiaRelief(model))
    ir = InertiaRelief(model)
    t_solve = median_time(lambda: ir.solve(f))
    return n_el, t_graph, t_model, t_ir, t_solve


def main():
    quick = "--quick" in sys.argv
    print("beam line, BeamModel vs frame graph (assemble + factorise + solve), median of", N_RUNS)
    print(f"{'elements':>9} {'BeamModel s':>12} {'frame s':>10} {'ratio':>7} {'max |du|/|u|':>13}")
    for n in ((602,) if quick else (602, 3011, 30000)):
        tb, tf, diff = line_case(n)
        print(f"{n:>9} {tb:>12.4f} {tf:>10.4f} {tf / tb:>7.2f} {diff:>13.2e}")
    print("\nbranched free aircraft stick: graph build+validation, FrameModel setup, InertiaRelief setup "
          "(incl. factorisation), one solve")
    print(f"{'elements':>9} {'graph s':>9} {'model s':>9} {'IR setup s':>11} {'solve s':>9}")
    for n in ((500,) if quick else (500, 2000)):
        n_el, tg, tm, ti, ts = aircraft_case(n)
        print(f"{n_el:>9} {tg:>9.4f} {tm:>9.4f} {ti:>11.4f} {ts:>9.4f}")


if __name__ == "__main__":
    main()
