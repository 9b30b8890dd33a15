"""StabilityDerivatives: Nastran's three stability-derivative tables of a ``StaticTrimModel`` as OpenMDAO outputs.

Outputs (n_coefficients, n_variables): rows ``model.coefficient_names()`` (CX, CZ, CMY; antisymmetric half
model CY, CMX, CMZ; full span all six), columns ``model.variables`` (ANGLEA, PITCH, URDDk, the controls; the
units of ``derivative_tables``: per rad, per unit qc/2V, per ``acceleration_unit`` of URDDk):

    rigid                 (u = 0: independent of q, no partial)
    elastic_restrained    d/dq analytic: S dGamma/dq = X Gamma  (``derivative_tables.table_arrays``)
    elastic_unrestrained  (models with SUPORT only) d/dq through the rigid-body equations as well

Input q only: in linear theory the tables are properties of the operators A, K, splines at the model's
Mach number; the jig incidence (a design variable of StaticTrim) enters only the constant column
(Nastran's INTERCEPT), which is left out here (the trimmed coefficients are TrimFunctionals' outputs).
The kernel is real (its LU and GMRES solves), so check_partials uses central differences.
"""
import openmdao.api as om

from aeroelastic_components.stability.derivative_tables import table_arrays
from aeroelastic_components.stability.free_flying_trim import StaticTrimModel


class StabilityDerivatives(om.ExplicitComponent):
    """Tables rigid / elastic_restrained / elastic_unrestrained (n_coefficients, n_variables) at input q;
    options: model (StaticTrimModel), acceleration_unit (URDDk columns per this acceleration, e.g. 9.81: per g)."""

    def initialize(self):
        self.options.declare("model", types=StaticTrimModel, desc="the kernel (operators at its Mach number)")
        self.options.declare("acceleration_unit", default=1.0, lower=0.0, desc="URDD columns per this "
                             "acceleration (model length/time^2; > 0)")

    def setup(self):
        m = self.options["model"]
        if not self.options["acceleration_unit"] > 0.0:
            raise ValueError(f"StabilityDerivatives: acceleration_unit must be > 0, got "
                             f"{self.options['acceleration_unit']!r}")
        self._kinds = ("rigid", "elastic_restrained") + (("elastic_unrestrained",) if m.n_r else ())
        shape = (len(m.coefficient_names()), len(m.variables))
        self.add_input("q", val=1.0, desc="dynamic pressure (the model's pressure unit)")
        labels = f"rows {m.coefficient_names()}, columns {m.variables}"
        for k in self._kinds:
            self.add_output(k, shape=shape, desc=f"{k.replace('_', ' ')} stability derivatives: {labels}")
        for k in self._kinds[1:]:
            self.declare_partials(k, "q")

    def _tables(self, inputs, q_derivative):
        return table_arrays(self.options["model"], inputs["q"][0], self.options["acceleration_unit"], q_derivative)

    def compute(self, inputs, outputs):
        tables = self._tables(inputs, False)
        for k in self._kinds:
            outputs[k] = tables[k][:, :-1]                  # the INTERCEPT column left out

    def compute_partials(self, inputs, partials):
        d_tables = self._tables(inputs, True)[1]
        for k in self._kinds[1:]:
            partials[k, "q"] = d_tables[k][:, :-1].reshape(-1, 1)
