"""Aerodynamic actuation of the folding winglet: twist so that the actuator's hinge moment is small.

The reference paper's idea: let the air loads hold (or move) the winglet instead of a heavy actuator.
The hinge moment (moment of the winglet's air loads about the fold line, positive when it tends to
increase the cant) is what the actuator must hold. Multipoint problem over a cant schedule
(0, 30, 60 deg: one StaticAeroelasticModel per cant, sharing the twist design variables) and the
paper's four flight cases (Table 4 / section 9: alpha 3 and 8 deg at sea level and 7000 m, Mach 0.4):

    minimise   sum over cants and cases of (hinge_moment / H_ref)^2,   H_ref = the starting design's
               largest |hinge moment| (so the objective starts at <= 12)
    over       winglet_twist (deg) and the wing twist at the 3 inboard of 4 control points (deg;
               with --twist-mode twisting all 4)
    subject to failure <= 0 at every cant and case: KS of 1.5 von Mises / yield - 1, 2024-T3 yield
               345 MPa (the paper's annealed AL2024 has 75.8 MPa)
               lift >= the starting design's lift at every cant and case (the twist must not buy
               a small hinge moment by simply unloading the wing)

Linear (SOL 144) coupling, beam spline, locked hinge (the actuator holds the fold). The winglet
model (geometry.planform.WingletPlanform.twist_mode):
  'incidence' (default): an all-moving winglet on a streamwise fold line; the wing tip twist stays
      0 (a twisted tip chord would leave the fold line and the surfaces cross at some cants);
  'twisting' (--twist-mode twisting): the paper's twisting winglet, its twist growing from 0 at the
      fold line, which runs along the twisted wing tip chord: the surfaces never cross, so the cant
      schedule reaches 90 deg (0, 30, 60, 90) and the tip twist is a design variable too.
The design-variable count (4-5) is below the response count (25-33), so setup(mode='auto') picks
forward.

    python problems/opt_hinge_moment.py [--twist-mode incidence|twisting] [--plot DIR]
"""
from dataclasses import replace
from pathlib import Path

import numpy as np
import openmdao.api as om

from aeroelastic_components.solvers.openmdao_adapter import derivative_mode
from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import atr72_wing, atr72_winglet
from aeroelastic_components.coupling.static_model import (FlightPoint, ModelDefinition, StaticAeroelasticModel, WingBoxSizing,
                                                 set_flight_points)
from aeroelastic_components.structures import AL2024, Material

AL2024_T3 = Material(E=AL2024.E, G=AL2024.G, nu=AL2024.nu, rho=AL2024.rho, yield_stress=345e6, name="Al 2024-T3")
CASES = [FlightPoint("case1", 3.0, 0.4, q=11348.4), FlightPoint("case2", 3.0, 0.4, q=4604.32),
         FlightPoint("case3", 8.0, 0.4, q=11348.4), FlightPoint("case4", 8.0, 0.4, q=4604.32)]
CANTS = (0.0, 30.0, 60.0)
CANTS_TWISTING = (0.0, 30.0, 60.0, 90.0)
N_TWIST_CP = 4
# a wing box that carries case 3 in 2024-T3 (skin 22 -> 4 mm, spars 12 -> 3 mm root -> tip)
SIZING = WingBoxSizing(skin_root=0.022, skin_tip=0.004, spar_root=0.012, spar_tip=0.003)


def definition(wing_boxes=(4, 20), winglet_boxes=(4, 6), element_size=0.1, twist_mode="incidence"):
    wing = replace(atr72_wing("coarse", twist_deg=(0.0,) * N_TWIST_CP),
                   chordwise_boxes=wing_boxes[0], spanwise_boxes=wing_boxes[1])
    winglet = replace(atr72_winglet("coarse"), chordwise_boxes=winglet_boxes[0], spanwise_boxes=winglet_boxes[1],
                      twist_mode=twist_mode)
    return ModelDefinition(wing=wing, winglet=winglet, beam_mesh=BeamMesh(element_size=element_size),
                           section="wingbox", wingbox=SIZING, material=AL2024_T3, safety_factor=1.5,
                           solver=CouplingOptions(coupling="linear", transfer="beam_spline", linear_solver="lbgs"))


def model_name(cant):
    return f"cant{int(round(cant)):02d}"


def hinge_names(cants=CANTS, cases=CASES):
    return [f"{model_name(c)}.{pt.name}.hinge_moment" for c in cants for pt in cases]


def build(d, h_ref=None, lift_min=None, maxiter=60, tol=1e-12, cants=CANTS, cases=CASES):
    """One model per cant (shared twist inputs), the objective sum (H / H_ref)^2, KS constraints.
    (tol: SLSQP's; the twisting winglet's optimum lies in a flat valley, wing and winglet twist
    trading against each other, where 1e-9 stopped at a KKT residual of 2e-2 on the reduced mesh.)"""
    prob = om.Problem(reports=False)
    for cant in cants:
        prob.model.add_subsystem(model_name(cant), StaticAeroelasticModel(definition=d.with_cant(cant), points=cases,
                                                                          geometry_partials=True),
                                 promotes_inputs=["twist_cp", "winglet_twist"])
    prob.model.set_input_defaults("twist_cp", np.zeros(N_TWIST_CP), units="deg")
    prob.model.set_input_defaults("winglet_twist", 0.0, units="deg")
    names = hinge_names(cants, cases)
    n = len(names)
    mux = prob.model.add_subsystem("hinge_moments", om.MuxComp(vec_size=n))
    mux.add_var("hinge_moment", shape=(1,), axis=0, units="N*m")
    for i, name in enumerate(names):
        prob.model.connect(name, f"hinge_moments.hinge_moment_{i}")
    obj = om.ExecComp("objective = sum((hinge_moment / h_ref)**2)", hinge_moment={"shape": (n,), "units": "N*m"},
                      h_ref={"val": 1.0 if h_ref is None else h_ref, "units": "N*m"}, objective={"val": 0.0})
    prob.model.add_subsystem("objective", obj)
    prob.model.connect("hinge_moments.hinge_moment", "objective.hinge_moment")
    n_free = N_TWIST_CP if d.winglet.twist_mode == "twisting" else N_TWIST_CP - 1    # (see the module doc)
    prob.model.add_design_var("twist_cp", indices=list(range(n_free)), lower=-8.0, upper=8.0)
    prob.model.add_design_var("winglet_twist", lower=-8.0, upper=8.0)
    prob.model.add_objective("objective.objective")
    for cant in cants:
        for pt in cases:
            prob.model.add_constraint(f"{model_name(cant)}.{pt.name}.failure", upper=0.0)
            if lift_min is not None:
                low = lift_min[model_name(cant), pt.name]
                prob.model.add_constraint(f"{model_name(cant)}.{pt.name}.lift", lower=low, ref=low)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=maxiter, tol=tol, disp=True)
    prob.setup(mode="auto")
    for cant in cants:
        set_flight_points_in(prob, model_name(cant), cases)
    return prob


def set_flight_points_in(prob, model, cases=CASES):
    for pt in cases:
        prob.set_val(f"{model}.{pt.name}.alpha", pt.alpha_deg, units="deg")
        prob.set_val(f"{model}.{pt.name}.mach", pt.mach)
        prob.set_val(f"{model}.{pt.name}.q", pt.q, units="Pa")


def hinge_table(prob, cants=CANTS, cases=CASES):
    """(n_cants, n_cases) hinge moments, N m."""
    return np.array([[prob.get_val(f"{model_name(c)}.{pt.name}.hinge_moment")[0] for pt in cases] for c in cants])


def print_table(prob, title, cants=CANTS, cases=CASES):
    H = hinge_table(prob, cants, cases)
    g = np.array([[prob.get_val(f"{model_name(c)}.{pt.name}.failure")[0] for pt in cases] for c in cants])
    print(f"--- {title}: hinge moment (N m) vs cant; worst KS failure {g.max():+.4f}")
    print(f"{'cant deg':>9s} " + " ".join(f"{pt.name + f' a{pt.alpha_deg:g} q{pt.q:.0f}':>22s}" for pt in cases))
    for c, row in zip(cants, H):
        print(f"{c:9.1f} " + " ".join(f"{h:22.1f}" for h in row))
    return H


def plot_hinge_moments(H0, H, cants, cases, path, title=""):
    """PNG of the hinge moment vs cant, start (dashed) and optimum (solid), one colour per case."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, pt in enumerate(cases):
        color = f"C{k}"
        label = f"{pt.name}: alpha {pt.alpha_deg:g} deg, q {pt.q:.0f} Pa"
        ax.plot(cants, H0[:, k], "--o", color=color, alpha=0.6)
        ax.plot(cants, H[:, k], "-o", color=color, label=label)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("cant (deg)")
    ax.set_ylabel("aerodynamic hinge moment (N m), + folds up")
    ax.set_title(f"{title}: start dashed, optimum solid")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(wing_boxes=(4, 20), winglet_boxes=(4, 6), element_size=0.1, maxiter=60, cants=None, cases=CASES,
         twist_mode="incidence", plot=None):
    """Runs the optimisation and prints the tables; ``plot`` (a folder) also writes the hinge
    moment vs cant before and after as PNG."""
    d = definition(wing_boxes, winglet_boxes, element_size, twist_mode)
    cants = cants or (CANTS_TWISTING if twist_mode == "twisting" else CANTS)
    print(f"winglet twist_mode {twist_mode!r}, cants {cants} deg")
    probe = build(d, cants=cants, cases=cases)         # starting hinge moments -> H_ref, lifts
    probe.run_model()
    h_ref = float(np.abs(hinge_table(probe, cants, cases)).max())
    lift0 = {(model_name(c), pt.name): probe.get_val(f"{model_name(c)}.{pt.name}.lift")[0] for c in cants for pt in cases}
    prob = build(d, h_ref=h_ref, lift_min=lift0, maxiter=maxiter, cants=cants, cases=cases)
    prob.run_model()
    H0 = print_table(prob, "start (no twist)", cants, cases)
    J0 = prob.get_val("objective.objective")[0]
    print(f"derivative mode picked by setup(mode='auto'): {derivative_mode(prob)}")
    result = prob.run_driver()
    print(f"\nSLSQP success = {result.success}, iterations {result.iter_count}, {result.model_evals} analyses, "
          f"{result.deriv_evals} gradients, {result.runtime:.1f} s")
    H = print_table(prob, "optimum", cants, cases)
    print(f"winglet twist {prob.get_val('winglet_twist')[0]:.3f} deg, wing twist_cp {np.round(prob.get_val('twist_cp'), 3)} deg")
    print(f"objective sum (H / {h_ref:.0f} N m)^2: {J0:.4f} -> {prob.get_val('objective.objective')[0]:.4f}; "
          f"max |H| {np.abs(H0).max():.0f} -> {np.abs(H).max():.0f} N m")
    if plot is not None:
        Path(plot).mkdir(parents=True, exist_ok=True)
        path = plot_hinge_moments(H0, H, cants, cases, Path(plot) / f"hinge_moment_vs_cant_{twist_mode}.png",
                                  f"{twist_mode} winglet")
        print(f"wrote {path}")
    return prob, J0, H0, result


if __name__ == "__main__":
    import argparse
    parser = argparse.ArgumentParser(description="minimum hinge moment over a cant schedule and the paper's cases")
    parser.add_argument("--twist-mode", default="incidence", choices=("incidence", "twisting"),
                        help="the winglet model (default incidence: all-moving; twisting: the paper's twisting winglet)")
    parser.add_argument("--plot", metavar="DIR", help="write the hinge moment vs cant (start, optimum) as PNG into DIR")
    args = parser.parse_args()
    main(twist_mode=args.twist_mode, plot=args.plot)
