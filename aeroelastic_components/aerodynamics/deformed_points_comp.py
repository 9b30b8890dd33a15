"""DeformedAeroPoints: x_aero = x_aero0 + u_aero (nonlinear formulation)."""
import numpy as np
import openmdao.api as om

from aeroelastic_components.common.layout import AeroLayout
from .lattice import validate_aero_mesh


class DeformedAeroPoints(om.ExplicitComponent):
    """Deformed aero corner points x_aero = x_aero0 + u_aero, (n_points, 3) m.

    Checks the jig mesh (box areas, crossing surfaces) once per new x_aero0: the solver on the
    deformed points leaves the crossing check out, since the surfaces, splined to their own beam
    segments, part at the fold by the spline's round-off.
    """

    def initialize(self):
        self.options.declare("layout", types=AeroLayout, desc="aero surfaces and their corner grids")

    def setup(self):
        n_p = self.options["layout"].n_points
        self.add_input("x_aero0", shape=(n_p, 3), units="m", desc="jig aero corner points")
        self.add_input("u_aero", val=np.zeros((n_p, 3)), units="m", desc="displacements of the aero corner points")
        self.add_output("x_aero", shape=(n_p, 3), units="m", desc="deformed aero corner points")

    def setup_partials(self):
        ar = np.arange(3 * self.options["layout"].n_points)
        self.declare_partials("x_aero", "x_aero0", rows=ar, cols=ar, val=1.0)
        self.declare_partials("x_aero", "u_aero", rows=ar, cols=ar, val=1.0)

    def compute(self, inputs, outputs):
        x0 = inputs["x_aero0"]
        key = x0.real.tobytes()
        if key != getattr(self, "_checked", None):
            validate_aero_mesh(self.options["layout"], x0.real, name="x_aero0")
            self._checked = key
        outputs["x_aero"] = x0 + inputs["u_aero"]
