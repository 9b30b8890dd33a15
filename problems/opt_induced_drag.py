"""Minimum induced drag of the ATR 72 wing + folding winglet at fixed lift, with stress and mass limits.

    minimise   cruise.CDi                         (Trefftz plane, coupled SOL 144 aeroelastic shape)
    over       twist_cp[0:3]  wing twist at the 3 inboard of 4 control points (deg)
               cant           winglet cant (deg, 0 = flat, 90 = vertical)
               winglet_twist  winglet incidence (deg)
               cruise.alpha, maneuver.alpha                        (deg)
               t_skin / t_spar at 4 / 2 control points along the beam   (m)
    subject to cruise.lift   == its value for the starting design   (case 2: 7000 m, q = 4604.32 Pa)
               maneuver.lift == its value for the starting design   (case 3: sea level, q = 11348.4 Pa)
               maneuver.failure <= 0   KS of 1.5 von Mises / yield - 1: allowable = yield / 1.5,
                                       2024-T3 yield 345 MPa (the paper's annealed AL2024 has 75.8 MPa)
               structural_mass <= 1.05 x the starting mass

"Fixed lift" is formulated as an equality constraint with alpha a design variable (the optimiser
trims); with --trim the model's own trim (FlightPoint.lift_target) does it inside the analysis,
without those two variables and constraints, and reaches the same optimum.
The wing tip twist (control point 4) stays 0: the fold line is the streamwise tip chord, and the
winglet is rotated about it, so a twisted tip chord would make the two surfaces cross at the fold.

    python problems/opt_induced_drag.py [--trim]
"""
from dataclasses import replace

import numpy as np
import openmdao.api as om

from aeroelastic_components.solvers.openmdao_adapter import derivative_mode
from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import atr72_wing, atr72_winglet
from aeroelastic_components.coupling.static_model import FlightPoint, ModelDefinition, StaticAeroelasticModel, set_flight_points
from aeroelastic_components.structures import AL2024, Material

AL2024_T3 = Material(E=AL2024.E, G=AL2024.G, nu=AL2024.nu, rho=AL2024.rho, yield_stress=345e6, name="Al 2024-T3")
CRUISE = FlightPoint("cruise", alpha_deg=3.0, mach=0.4, q=4604.32)       # seed case 2
MANEUVER = FlightPoint("maneuver", alpha_deg=8.0, mach=0.4, q=11348.4)   # seed case 3
N_TWIST_CP = 4
SKIN_CP0 = [0.022, 0.015, 0.008, 0.002]      # m, root -> winglet tip (start, near a case-3 sizing)
SPAR_CP0 = [0.012, 0.002]
CANT0 = 45.0


def definition(wing_boxes=(6, 30), winglet_boxes=(6, 10), element_size=0.05, cant=CANT0):
    """Seed planform, wing-box sections in 2024-T3 (sf 1.5), SOL 144 coupling, beam spline."""
    wing = replace(atr72_wing("coarse", twist_deg=(0.0,) * N_TWIST_CP),
                   chordwise_boxes=wing_boxes[0], spanwise_boxes=wing_boxes[1])
    winglet = replace(atr72_winglet("coarse", cant_deg=cant), chordwise_boxes=winglet_boxes[0],
                      spanwise_boxes=winglet_boxes[1])
    return ModelDefinition(wing=wing, winglet=winglet, beam_mesh=BeamMesh(element_size=element_size),
                           section="wingbox", material=AL2024_T3, safety_factor=1.5,
                           solver=CouplingOptions(coupling="linear", transfer="beam_spline", linear_solver="lbgs"))


def model_problem(d, points):
    """Thickness splines and the whole model (promoted), not yet set up."""
    prob = om.Problem(reports=False)
    stations = d.folding_wing().element_stations()
    for name, cp0 in (("t_skin", SKIN_CP0), ("t_spar", SPAR_CP0)):
        spline = om.SplineComp(method="slinear", x_interp_val=stations, x_cp_val=np.linspace(0.0, 1.0, len(cp0)))
        spline.add_spline(y_cp_name=name + "_cp", y_interp_name=name, y_cp_val=np.array(cp0), y_units="m")
        prob.model.add_subsystem(name + "_spline", spline)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=d, points=points, geometry_partials=True),
                             promotes=["*"])
    prob.model.connect("t_skin_spline.t_skin", "t_skin")
    prob.model.connect("t_spar_spline.t_spar", "t_spar")
    return prob


def build(d, maxiter=100, tol=1e-8, mass_factor=1.05, trim=False):
    """The optimisation problem. trim=False: alpha of each point a design variable and its lift an
    equality constraint (the optimiser trims); trim=True: the points trimmed inside the model
    (FlightPoint.lift_target = the starting lifts), no alpha variables nor lift constraints."""
    prob = model_problem(d, [CRUISE, MANEUVER])
    prob.setup()                                   # a first setup to get the starting lifts and mass
    set_flight_points(prob, [CRUISE, MANEUVER])
    prob.run_model()
    start = {k: prob.get_val(k)[0] for k in ("cruise.lift", "maneuver.lift", "structural_mass")}
    points = [CRUISE, MANEUVER]
    if trim:
        points = [replace(pt, lift_target=start[f"{pt.name}.lift"]) for pt in points]
        prob = model_problem(d, points)

    m = prob.model
    m.add_design_var("twist_cp", indices=list(range(N_TWIST_CP - 1)), lower=-8.0, upper=8.0)
    m.add_design_var("cant", lower=0.0, upper=90.0, ref=10.0)
    m.add_design_var("winglet_twist", lower=-6.0, upper=6.0)
    if not trim:
        m.add_design_var("cruise.alpha", lower=-5.0, upper=15.0)
        m.add_design_var("maneuver.alpha", lower=-5.0, upper=15.0)
    m.add_design_var("t_skin_spline.t_skin_cp", lower=1e-3, upper=30e-3, ref=1e-2)
    m.add_design_var("t_spar_spline.t_spar_cp", lower=1e-3, upper=30e-3, ref=1e-2)
    m.add_objective("cruise.CDi", ref=1e-3)
    if not trim:
        m.add_constraint("cruise.lift", equals=start["cruise.lift"], ref=start["cruise.lift"])
        m.add_constraint("maneuver.lift", equals=start["maneuver.lift"], ref=start["maneuver.lift"])
    m.add_constraint("maneuver.failure", upper=0.0)
    m.add_constraint("structural_mass", upper=mass_factor * start["structural_mass"], ref=start["structural_mass"])
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=maxiter, tol=tol, disp=True)
    prob.setup(mode="auto")
    set_flight_points(prob, points)
    return prob, start


def report(prob, title):
    print(f"--- {title}")
    print(f"cruise CDi {prob.get_val('cruise.CDi')[0]:.6f}  CL {prob.get_val('cruise.CL')[0]:.4f}  "
          f"alpha {prob.get_val('cruise.alpha')[0]:.3f} deg;  maneuver alpha {prob.get_val('maneuver.alpha')[0]:.3f} deg")
    print(f"twist_cp {np.round(prob.get_val('twist_cp'), 3)} deg, cant {prob.get_val('cant')[0]:.2f} deg, "
          f"winglet twist {prob.get_val('winglet_twist')[0]:.3f} deg")
    print(f"KS failure (maneuver) {prob.get_val('maneuver.failure')[0]:+.4f}, mass {prob.get_val('structural_mass')[0]:.1f} kg, "
          f"t_skin_cp {np.round(1e3 * prob.get_val('t_skin_spline.t_skin_cp'), 2)} mm, "
          f"t_spar_cp {np.round(1e3 * prob.get_val('t_spar_spline.t_spar_cp'), 2)} mm")


def main(wing_boxes=(6, 30), winglet_boxes=(6, 10), element_size=0.05, maxiter=100, trim=False):
    d = definition(wing_boxes, winglet_boxes, element_size)
    prob, start = build(d, maxiter=maxiter, trim=trim)
    print("fixed lift: " + ("the points trimmed in the model (lift_target)" if trim else
                            "alpha design variables and lift equality constraints"))
    prob.run_model()
    cdi0 = prob.get_val("cruise.CDi")[0]
    report(prob, "start")
    print(f"derivative mode picked by setup(mode='auto'): {derivative_mode(prob)}")
    result = prob.run_driver()
    print(f"\nSLSQP success = {result.success}, iterations {result.iter_count}, {result.model_evals} analyses, "
          f"{result.deriv_evals} gradients, {result.runtime:.1f} s")
    report(prob, "optimum")
    print(f"CDi {cdi0:.6f} -> {prob.get_val('cruise.CDi')[0]:.6f} ({100 * (prob.get_val('cruise.CDi')[0] / cdi0 - 1):+.2f} %)")
    return prob, cdi0, result


if __name__ == "__main__":
    import argparse
    parser = argparse.ArgumentParser(description="minimum induced drag at fixed lift")
    parser.add_argument("--trim", action="store_true",
                        help="hold the lifts by the model's trim (lift_target) instead of alpha variables and "
                             "lift equality constraints")
    main(trim=parser.parse_args().trim)
