"""TotalLift: the lift of the nodal forces alone, lift = sum_p f_p . e_L (N), for a trim balance.

The same lift as AeroForceFunctionals' (e_L = (-sin a, 0, cos a), body axes x aft, z up), without
the other functionals: a trim Newton around the coupled loop linearises and re-evaluates only
what its balance reads (StaticAeroelasticPoint with trim=True). Complex-safe.
"""
import numpy as np
import openmdao.api as om

from aeroelastic_components.aerodynamics.force_functionals_comp import lift_direction


class TotalLift(om.ExplicitComponent):
    """f_aero (n_points, 3) N, alpha deg -> lift_name (N, modelled half if symmetric)."""

    def initialize(self):
        self.options.declare("n_points", types=int, desc="number of aero corner points")
        self.options.declare("lift_name", default="lift", types=str, desc="name of the output")

    def setup(self):
        n = self.options["n_points"]
        self.add_input("f_aero", shape=(n, 3), units="N", desc="nodal aerodynamic forces")
        self.add_input("alpha", val=0.0, units="deg", desc="angle of attack")
        self.add_output(self.options["lift_name"], val=0.0, units="N", desc="lift = sum_p f_p . e_L")

    def setup_partials(self):
        self.declare_partials(self.options["lift_name"], ["f_aero", "alpha"])

    def compute(self, inputs, outputs):
        e_lift, _ = lift_direction(inputs["alpha"][0])
        outputs[self.options["lift_name"]] = np.sum(inputs["f_aero"] @ e_lift)

    def compute_partials(self, inputs, partials):
        name = self.options["lift_name"]
        e_lift, de_lift = lift_direction(inputs["alpha"][0])
        partials[name, "f_aero"] = np.tile(e_lift, self.options["n_points"])[None, :]
        partials[name, "alpha"] = np.sum(inputs["f_aero"] @ de_lift)
