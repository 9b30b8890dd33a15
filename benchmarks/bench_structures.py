"""Benchmark of the structural beam: assembly + factorisation + solve for the reference paper's meshes
(Table 5) and a 30 000-element one.

One beam line root -> winglet tip (13.5 m wing + 1.5 m winglet at 30 deg cant, fold hinge spring),
wing-box sections from the tapered chord. Prints the median of N_RUNS wall times per phase and the
peak traced memory (tracemalloc) of one assemble + factorise + solve.

    python benchmarks/bench_structures.py [--markdown FILE]
"""
import time
import tracemalloc

import numpy as np

import bench_markdown
from aeroelastic_components.common.layout import BeamLayout, BeamSegment
from aeroelastic_components.structures import AL2024, BeamModel, SECTION_KEYS, wingbox_section

N_RUNS = 7
SIZES = (602, 1506, 3011, 30000)


def build(n_elem, cant_deg=30.0):
    n_wing = int(round(n_elem * 13.5 / 15.0))
    n_wl = n_elem - n_wing
    lay = BeamLayout(n_elem + 2, [BeamSegment("wing", 0, n_wing), BeamSegment("winglet", n_wing + 1, n_elem + 1)],
                     hinge=(n_wing, n_wing + 1))
    c = np.radians(cant_deg)
    xw = np.outer(np.linspace(0, 13.5, n_wing + 1), [0.0, 1.0, 0.0])
    xl = np.array([0, 13.5, 0]) + np.outer(np.linspace(0, 1.5, n_wl + 1), [0.0, np.cos(c), np.sin(c)])
    x = np.vstack([xw, xl])
    mid = 0.5 * (x[lay.elements[:, 0]] + x[lay.elements[:, 1]])
    s = np.hypot(mid[:, 1], mid[:, 2])
    chord = np.where(s <= 13.5, 2.57 + (1.53 - 2.57) * s / 13.5, 1.53 + (0.72 - 1.53) * (s - 13.5) / 1.5)
    sec = wingbox_section(chord, np.full(n_elem, 0.15), np.full(n_elem, 0.003), np.full(n_elem, 0.005))
    f = np.zeros(lay.n_dof)
    f[2::6] = 1.0e4 / (lay.n_nodes - 1)     # 10 kN spread evenly over the free nodes
    f[2] = 0.0
    return lay, x, {k: sec[k] for k in SECTION_KEYS}, f


def run_once(model, x, sec, f, h):
    t0 = time.perf_counter()
    K, P = model.system_matrix(x, sec, h)
    t1 = time.perf_counter()
    lu = model.factorize(K)
    t2 = time.perf_counter()
    u = lu.solve(P @ f)
    t3 = time.perf_counter()
    return (t1 - t0, t2 - t1, t3 - t2), u


def om_timing(n):
    """OpenMDAO chain WingBoxSection -> BeamSolver: run_model and an adjoint total d(tip uz)/d(t_skin)."""
    import openmdao.api as om
    from aeroelastic_components.structures import BeamSolver, WingBoxSection
    lay, x, sec, f = build(n)
    mid = 0.5 * (x[lay.elements[:, 0]] + x[lay.elements[:, 1]])
    s = np.hypot(mid[:, 1], mid[:, 2])
    chord = np.where(s <= 13.5, 2.57 + (1.53 - 2.57) * s / 13.5, 1.53 + (0.72 - 1.53) * (s - 13.5) / 1.5)
    p = om.Problem()
    p.model.add_subsystem("box", WingBoxSection(n_elem=n), promotes=["*"])
    p.model.add_subsystem("beam", BeamSolver(layout=lay, hinge_stiffness=5.0e5), promotes=["*"])
    p.model.add_design_var("t_skin")
    p.model.add_objective("u_struct", index=6 * (lay.n_nodes - 1) + 2)
    p.setup(mode="rev")
    p["chord"], p["thickness_to_chord"], p["t_skin"], p["t_spar"] = chord, 0.15, 0.003, 0.005
    p["x_struct0"], p["hinge_axis"], p["f_struct"] = x, [1.0, 0.0, 0.0], f
    t_run, t_tot = [], []
    for _ in range(N_RUNS):
        t0 = time.perf_counter()
        p.run_model()
        t1 = time.perf_counter()
        p.compute_totals()
        t_tot.append(time.perf_counter() - t1)
        t_run.append(t1 - t0)
    return np.median(t_run), np.median(t_tot)


def main(markdown=None):
    h = np.array([1.0, 0.0, 0.0])
    md = bench_markdown.Table("Beam alone (BeamModel)", [("elements", "d"), ("dofs", "d"), ("setup ms", ".1f"),
                              ("assembly ms", ".2f"), ("factor ms", ".2f"), ("solve ms", ".2f"),
                              ("total ms", ".2f"), ("us/elem", ".2f"), ("peak MB", ".1f"), ("tip uz m", ".4f")],
                              notes=f"Median of {N_RUNS} runs; setup = sparsity pattern, once per layout; peak = "
                                    "tracemalloc of one assembly + factorisation + solve.")
    om_md = bench_markdown.Table("OpenMDAO: WingBoxSection -> BeamSolver", [("elements", "d"),
                                 ("run_model ms", ".1f"), ("totals ms", ".1f")],
                                 notes="Adjoint d(tip uz)/d(t_skin): linearize incl. x_struct0 partials + one "
                                       "factorisation reused in rev.")
    print(f"{'elements':>8} {'dofs':>7} {'setup ms':>9} {'assembly ms':>11} {'factor ms':>9} {'solve ms':>8} "
          f"{'total ms':>8} {'us/elem':>7} {'peak MB':>8} {'tip uz m':>9}")
    for n in SIZES:
        lay, x, sec, f = build(n)
        t0 = time.perf_counter()
        model = BeamModel(lay, AL2024, hinge_stiffness=5.0e5)
        model.pattern_K, model.pattern_P            # build the sparsity patterns (lazy) inside the setup time
        t_setup = time.perf_counter() - t0
        times = []
        for _ in range(N_RUNS):
            t, u = run_once(model, x, sec, f, h)
            times.append(t)
        med = np.median(np.array(times), axis=0)
        tracemalloc.start()
        run_once(model, x, sec, f, h)
        peak = tracemalloc.get_traced_memory()[1] / 2 ** 20
        tracemalloc.stop()
        tot = med.sum()
        print(f"{n:8d} {lay.n_dof:7d} {1e3 * t_setup:9.1f} {1e3 * med[0]:11.2f} {1e3 * med[1]:9.2f} "
              f"{1e3 * med[2]:8.2f} {1e3 * tot:8.2f} {1e6 * tot / n:7.2f} {peak:8.1f} {u[-4]:9.4f}")
        md.add(n, lay.n_dof, 1e3 * t_setup, 1e3 * med[0], 1e3 * med[1], 1e3 * med[2], 1e3 * tot, 1e6 * tot / n,
               peak, u[-4])
    print(f"(median of {N_RUNS} runs; setup = sparsity pattern, once per layout; peak = tracemalloc of one "
          f"assembly + factorisation + solve)")
    print()
    print(f"{'elements':>8} {'run_model ms':>12} {'totals ms':>10}   (OpenMDAO: WingBoxSection -> BeamSolver, "
          f"adjoint d(tip uz)/d(t_skin): linearize incl. x_struct0 partials + one splu reused in rev)")
    for n in SIZES[:3]:
        t_run, t_tot = om_timing(n)
        print(f"{n:8d} {1e3 * t_run:12.1f} {1e3 * t_tot:10.1f}")
        om_md.add(n, 1e3 * t_run, 1e3 * t_tot)
    bench_markdown.write(markdown, "Beam (bench_structures.py)", [md, om_md],
                         intro="One beam line root -> winglet tip (13.5 m + 1.5 m at 30 deg cant, fold hinge "
                               "spring), wing-box sections, 10 kN spread over the nodes")


if __name__ == "__main__":
    main(markdown=bench_markdown.markdown_option()[0])
