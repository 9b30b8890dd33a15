"""Wing-box sizing of the ATR 72 wing + folding winglet at the reference paper's critical case 3.

    minimise   structural_mass                        (wing box, half wing + winglet, kg)
    over       skin thickness at 5 control points, spar thickness at 3 control points along the
               beam (root -> winglet tip, linear interpolation to every element, om.SplineComp)
    subject to KS(sf * von Mises / yield - 1) <= 0     at case 3 (sea level, alpha 8 deg, Mach 0.4,
                                                       q = 11348.4 Pa), safety factor 1.5
               1 mm <= t <= 30 mm
from a safe, heavy start (skin 25 mm, spars 15 mm everywhere),

twice: (a) with aeroelastic load redistribution (the coupled SOL 144 loop: the loads follow the
wing's bending-torsion deflection, which depends on the thicknesses being sized), and (b) with
rigid loads (the vortex lattice on the jig shape, loads fixed, structure only). The difference
of the optimum masses is what the aeroelastic redistribution is worth.

Material: the paper's Table 3 AL2024 is annealed (yield 75.8 MPa), under which the wing box at
case 3 (about 390 MPa in the preset sizing) cannot be sized sensibly; this script uses the same
elastic constants with the 2024-T3 yield stress 345 MPa (allowable 345 / 1.5 = 230 MPa).
Note: KS with rho = 50 over all 8 n_elem recovery points is conservative by at most
ln(8 n_elem) / 50 (about 0.17 on the failure index for 600 elements).

    python problems/opt_structural_sizing.py
"""
from dataclasses import replace

import numpy as np
import openmdao.api as om

from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import atr72_wing, atr72_winglet
from aeroelastic_components.coupling.static_model import FlightPoint, ModelDefinition, StaticAeroelasticModel, set_flight_points
from aeroelastic_components.structures import (AL2024, BeamInternalLoads, BeamSolver, BeamStress, Material,
                                               StressKS)
from aeroelastic_components.structures.beam_element import PROP_ORDER
from aeroelastic_components.transfer import LoadTransfer

AL2024_T3 = Material(E=AL2024.E, G=AL2024.G, nu=AL2024.nu, rho=AL2024.rho, yield_stress=345e6, name="Al 2024-T3")
CASE3 = FlightPoint("case3", alpha_deg=8.0, mach=0.4, q=11348.4)
N_SKIN_CP, N_SPAR_CP = 5, 3
T_MIN, T_MAX = 1e-3, 30e-3
T_SKIN_START, T_SPAR_START = 25e-3, 15e-3     # a safe, heavy start (uniform thicknesses)


def definition(boxes="coarse", element_size=0.025, wing_boxes=None, winglet_boxes=None, cant=0.0):
    """The paper's wing + winglet with wing-box sections in 2024-T3; ``wing_boxes``/``winglet_boxes`` =
    (chordwise, spanwise) to reduce the lattice (tests), else the preset ``boxes``."""
    wing, winglet = atr72_wing(boxes), atr72_winglet(boxes, cant_deg=cant)
    if wing_boxes:
        wing = replace(wing, chordwise_boxes=wing_boxes[0], spanwise_boxes=wing_boxes[1])
    if winglet_boxes:
        winglet = replace(winglet, chordwise_boxes=winglet_boxes[0], spanwise_boxes=winglet_boxes[1])
    return ModelDefinition(wing=wing, winglet=winglet, beam_mesh=BeamMesh(element_size=element_size),
                           section="wingbox", material=AL2024_T3, safety_factor=1.5,
                           solver=CouplingOptions(coupling="linear", transfer="beam_spline", linear_solver="lbgs"))


class RigidLoadsStructure(om.Group):
    """The structural half of a flight point under given (rigid) air loads: load transfer, beam,
    internal loads, stress, KS - the same components the coupled point uses, without the loop."""

    def initialize(self):
        self.options.declare("definition", types=ModelDefinition)

    def setup(self):
        d = self.options["definition"]
        geo = d.folding_wing()
        al, bl = geo.aero_layout, geo.beam_layout
        hinge = ["hinge_axis"] if bl.hinge is not None else []
        self.add_subsystem("load_xfer", LoadTransfer(aero_layout=al, beam_layout=bl, method=d.solver.transfer,
                                                     x_aero0_ref=geo.x_aero0(), x_struct0_ref=geo.x_struct0()),
                           promotes_inputs=["x_aero0", "x_struct0", "f_aero"], promotes_outputs=["f_struct"])
        self.add_subsystem("struct", BeamSolver(layout=bl, material=d.material, hinge_stiffness=float(d.hinge_stiffness)),
                           promotes_inputs=["x_struct0", "f_struct", *PROP_ORDER] + hinge, promotes_outputs=["u_struct"])
        self.add_subsystem("internal_loads", BeamInternalLoads(layout=bl, material=d.material),
                           promotes_inputs=["x_struct0", "u_struct", "f_struct", *PROP_ORDER] + hinge,
                           promotes_outputs=["element_loads"])
        ne = bl.n_elements
        self.add_subsystem("stress", BeamStress(n_elem=ne), promotes_inputs=["element_loads", "A", "I1", "I2", "I12",
                                                                             "rec_*"], promotes_outputs=["von_mises"])
        self.add_subsystem("ks", StressKS(n_stress=ne * 8, material=d.material, safety_factor=float(d.safety_factor)),
                           promotes_outputs=["failure"])
        self.connect("von_mises", "ks.von_mises", src_indices=np.arange(ne * 8), flat_src_indices=True)


def build(d, rigid_loads=False, maxiter=100, tol=1e-8):
    """Sizing problem: thickness splines -> model (coupled, or rigid aero + RigidLoadsStructure)."""
    prob = om.Problem(reports=False)
    geo = d.folding_wing()
    stations = geo.element_stations()
    spline = om.SplineComp(method="slinear", x_interp_val=stations, x_cp_val=np.linspace(0.0, 1.0, N_SKIN_CP))
    spline.add_spline(y_cp_name="t_skin_cp", y_interp_name="t_skin", y_cp_val=np.full(N_SKIN_CP, T_SKIN_START), y_units="m")
    prob.model.add_subsystem("skin", spline)
    spline = om.SplineComp(method="slinear", x_interp_val=stations, x_cp_val=np.linspace(0.0, 1.0, N_SPAR_CP))
    spline.add_spline(y_cp_name="t_spar_cp", y_interp_name="t_spar", y_cp_val=np.full(N_SPAR_CP, T_SPAR_START), y_units="m")
    prob.model.add_subsystem("spar", spline)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=d, points=[CASE3], rigid=rigid_loads,
                                                             geometry_partials=False), promotes=["*"])
    prob.model.connect("skin.t_skin", "t_skin")
    prob.model.connect("spar.t_spar", "t_spar")
    failure = "case3.failure"
    if rigid_loads:
        prob.model.add_subsystem("rigid_structure", RigidLoadsStructure(definition=d),
                                 promotes_inputs=["x_aero0", "x_struct0", *PROP_ORDER, "rec_*"]
                                 + (["hinge_axis"] if geo.beam_layout.hinge is not None else []))
        prob.model.connect("case3.f_aero", "rigid_structure.f_aero")
        failure = "rigid_structure.failure"
    prob.model.add_design_var("skin.t_skin_cp", lower=T_MIN, upper=T_MAX, ref=1e-2)
    prob.model.add_design_var("spar.t_spar_cp", lower=T_MIN, upper=T_MAX, ref=1e-2)
    prob.model.add_objective("structural_mass", ref=1e3)
    prob.model.add_constraint(failure, upper=0.0)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=maxiter, tol=tol, disp=True)
    prob.setup(mode="rev")
    set_flight_points(prob, [CASE3])
    return prob, failure


def size(d, rigid_loads=False, **kw):
    """Run one sizing; returns (problem, failure output name, initial mass, initial failure, result)."""
    prob, failure = build(d, rigid_loads=rigid_loads, **kw)
    prob.run_model()
    m0, g0 = prob.get_val("structural_mass")[0], prob.get_val(failure)[0]
    result = prob.run_driver()
    return prob, failure, m0, g0, result


def main(boxes="coarse", element_size=0.025, wing_boxes=None, winglet_boxes=None):
    d = definition(boxes, element_size, wing_boxes, winglet_boxes)
    out = {}
    for label, rigid in (("aeroelastic loads", False), ("rigid loads", True)):
        prob, failure, m0, g0, result = size(d, rigid_loads=rigid)
        print(f"\n=== {label}: SLSQP success = {result.success}, iterations = {result.iter_count}, "
              f"{result.model_evals} analyses, {result.deriv_evals} gradient evaluations ===")
        print(f"mass {m0:8.1f} kg -> {prob.get_val('structural_mass')[0]:8.1f} kg; "
              f"KS failure {g0:+.4f} -> {prob.get_val(failure)[0]:+.2e} (<= 0)")
        print("t_skin control points (mm) root -> tip:", np.round(1e3 * prob.get_val("skin.t_skin_cp"), 3))
        print("t_spar control points (mm) root -> tip:", np.round(1e3 * prob.get_val("spar.t_spar_cp"), 3))
        out[label] = prob
    m_ae = out["aeroelastic loads"].get_val("structural_mass")[0]
    m_r = out["rigid loads"].get_val("structural_mass")[0]
    # the rigid-loads design evaluated under its own aeroelastic loads: is it safe?
    check, _ = build(d, rigid_loads=False)
    check.set_val("skin.t_skin_cp", out["rigid loads"].get_val("skin.t_skin_cp"))
    check.set_val("spar.t_spar_cp", out["rigid loads"].get_val("spar.t_spar_cp"))
    check.run_model()
    print(f"\naeroelastic sizing {m_ae:.1f} kg, rigid-loads sizing {m_r:.1f} kg: difference {m_ae - m_r:+.1f} kg "
          f"({100 * (m_ae - m_r) / m_r:+.2f} %)")
    print(f"rigid-loads design under aeroelastic loads: KS failure {check.get_val('case3.failure')[0]:+.4f}, "
          f"lift {check.get_val('case3.lift')[0]:.0f} N (aeroelastic design: "
          f"{out['aeroelastic loads'].get_val('case3.lift')[0]:.0f} N)")
    return out


if __name__ == "__main__":
    main()
