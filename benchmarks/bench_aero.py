"""Benchmark of the vortex lattice (aerodynamics/): AIC with mirror image, LU, solve, total, memory.

Meshes: the reference paper's two aero meshes (ATR 72 half wing 10 x 60 + winglet 10 x 20 = 600 + 200 boxes;
15 x 90 + 15 x 30 = 1350 + 450) and a larger one (25 x 150 + 25 x 50 = 5000 boxes), winglet at 45 deg
cant, Mach 0.4. Wall times: median of 3 runs after a warm-up (numba compile excluded).
Peak memory: tracemalloc peak of one full analysis (numpy allocations) and the process max RSS.
Run: python benchmarks/bench_aero.py [--markdown FILE]
"""
import resource
import sys
import tracemalloc

import numpy as np
import scipy.linalg

import bench_markdown
from bench_timing import median_time
from aeroelastic_components.common.layout import AeroLayout, AeroSurface
from aeroelastic_components.aerodynamics.box_geometry import box_corner_indices
from aeroelastic_components.aerodynamics import vortex_kernels as vk
from aeroelastic_components.aerodynamics.lattice import (validate_aero_mesh, influence_matrix, factorize_aic,
                                                         freestream_normalwash, nodal_force_matrix,
                                                         trefftz_drag_area, check_mach)


def atr72_mesh(nc, ns, nws, cant_deg=45.0):
    """Assumed ATR 72 planform of presets/atr72_seed.json: semi-span 13.5 m, chords 2.57 -> 1.53 m,
    unswept quarter chord; winglet 1.5 m, chords 1.53 -> 0.72 m, folded about the streamwise tip line."""
    def trap(c0, c1, span, n_s):
        eta = np.linspace(0.0, 1.0, n_s + 1)
        chord = c0 + (c1 - c0) * eta
        xi = np.linspace(0.0, 1.0, nc + 1)
        g = np.zeros((nc + 1, n_s + 1, 3))
        g[..., 0] = 0.25 * (c0 - chord)[None, :] + xi[:, None] * chord[None, :]
        g[..., 1] = eta[None, :] * span
        return g
    wing = trap(2.57, 1.53, 13.5, ns)
    wl = trap(1.53, 0.72, 1.5, nws)
    wl[..., 0] += wing[0, -1, 0]
    phi = np.deg2rad(cant_deg)
    y = wl[..., 1].copy()
    wl[..., 1] = 13.5 + y * np.cos(phi)
    wl[..., 2] = y * np.sin(phi)
    lay = AeroLayout((AeroSurface("wing", nc, ns), AeroSurface("winglet", nc, nws)))
    return lay, np.concatenate([wing.reshape(-1, 3), wl.reshape(-1, 3)])


def analysis(lay, x, mach=0.4, alpha=3.0, q=11348.4):
    geom = validate_aero_mesh(lay, x)
    aic = influence_matrix(geom, mach, True)
    lu = factorize_aic(aic)
    gam = scipy.linalg.lu_solve(lu, freestream_normalwash(geom.normal, alpha))
    f = q * (nodal_force_matrix(lay, x) @ gam)
    return f, trefftz_drag_area(geom, gam, True)


def main(markdown=None):
    cases = [("paper coarse", 10, 60, 20), ("paper fine", 15, 90, 30), ("large", 25, 150, 50)]
    lay, x = atr72_mesh(2, 4, 2)
    analysis(lay, x)                           # warm-up: numba compile / cache load
    geom = validate_aero_mesh(lay, x)
    vk.aic_gamma_derivatives(geom.control, geom.normal, geom.a, geom.b, np.ones(lay.n_boxes), 1.1, True,
                             box_corner_indices(lay).astype(np.int64), lay.n_points)
    print(f"{'mesh':12s} {'boxes':>11s} {'check':>7s} {'AIC':>7s} {'LU':>7s} {'solve':>7s} {'dAIC.G':>7s} "
          f"{'total':>7s} {'peak MB':>8s}")
    md = bench_markdown.Table("", [("mesh", None), ("boxes", None), ("check s", ".3f"), ("AIC s", ".3f"),
                                   ("LU s", ".3f"), ("solve s", ".4f"), ("dAIC.G s", ".3f"), ("total s", ".3f"),
                                   ("peak MB", ".1f")])
    for name, nc, ns, nws in cases:
        lay, x = atr72_mesh(nc, ns, nws)
        geom = validate_aero_mesh(lay, x)
        t_check = median_time(lambda: validate_aero_mesh(lay, x))
        t_aic = median_time(lambda: influence_matrix(geom, 0.4, True))
        aic = influence_matrix(geom, 0.4, True)
        t_lu = median_time(lambda: factorize_aic(aic))
        lu = factorize_aic(aic)
        w = freestream_normalwash(geom.normal, 3.0)
        t_solve = median_time(lambda: scipy.linalg.lu_solve(lu, w))
        gam = scipy.linalg.lu_solve(lu, w)
        corners = box_corner_indices(lay).astype(np.int64)
        sigma = check_mach(0.4)
        if lay.n_boxes <= 2000:
            t_der = median_time(lambda: vk.aic_gamma_derivatives(geom.control, geom.normal, geom.a, geom.b, gam,
                                                                 sigma, True, corners, lay.n_points))
            der = f"{t_der:7.3f}"
        else:
            t_der = "n/a"
            der = "    n/a"   # dense (n_boxes x 3 n_points) derivative: 0.6 GB at 5000 boxes, not run here
        t_tot = median_time(lambda: analysis(lay, x))
        tracemalloc.start()
        analysis(lay, x)
        peak = tracemalloc.get_traced_memory()[1] / 2 ** 20
        tracemalloc.stop()
        boxes = f"{lay.surfaces[0].n_boxes}+{lay.surfaces[1].n_boxes}"
        print(f"{name:12s} {boxes:>11s} {t_check:7.3f} {t_aic:7.3f} {t_lu:7.3f} {t_solve:7.4f} {der} "
              f"{t_tot:7.3f} {peak:8.1f}")
        md.add(name, boxes, t_check, t_aic, t_lu, t_solve, t_der, t_tot, peak)
    print(f"seconds; median of 3 after warm-up. 'check' = mesh validation (incl. crossing test), 'dAIC.G' = "
          f"geometry derivative kernel d(A Gamma)/dx (dense n_boxes x 3 n_points), 'total' = check + AIC + LU + "
          f"solve + loads + Trefftz. Max RSS of the process: "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    md.notes = ("Median of 3 after a warm-up. check = mesh validation (incl. the crossing test), dAIC.G = the "
                "geometry-derivative kernel d(A Gamma)/dx (dense n_boxes x 3 n_points; not run at 5000 boxes), "
                "total = check + AIC + LU + solve + loads + Trefftz.")
    bench_markdown.write(markdown, "Vortex lattice (bench_aero.py)", [md],
                         intro="ATR 72 planform, winglet at 45 deg cant, Mach 0.4, mirror image")


if __name__ == "__main__":
    main(markdown=bench_markdown.markdown_option()[0])
