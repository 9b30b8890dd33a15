"""DeformedHinge: the fold line carried by the deformed beam (for aerodynamics on the deformed shape)."""
import numpy as np
import openmdao.api as om

from ..common.layout import BeamLayout


def _skew(v):
    """Matrix S(v) with S(v) w = v x w."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


class DeformedHinge(om.ExplicitComponent):
    """Fold line moved by the inboard hinge node's translation t and small rotation theta.

    p' = p + t,  a' = a + theta x a. With the aerodynamics on the deformed shape (the nonlinear
    formulation) the hinge moment must be taken about this line: about the jig line, the winglet's
    force resultant times the wing-tip deflection would enter the moment.
    Inputs ``hinge_point`` (3,) m, ``hinge_axis`` (3,), ``u_struct`` (6 n_nodes,);
    outputs ``hinge_point_deformed`` (3,) m and ``hinge_axis_deformed`` (3,).
    """

    def initialize(self):
        self.options.declare("layout", types=BeamLayout, desc="beam topology (with a hinge)")

    def setup(self):
        lay = self.options["layout"]
        if lay.hinge is None:
            raise ValueError("DeformedHinge: the beam layout has no hinge")
        self.add_input("hinge_point", shape=(3,), units="m", desc="jig fold-line point")
        self.add_input("hinge_axis", val=np.array([1.0, 0.0, 0.0]), shape=(3,), units=None, desc="jig fold-line axis")
        self.add_input("u_struct", shape=(6 * lay.n_nodes,), units=None, desc="nodal displacements [m, rad]")
        self.add_output("hinge_point_deformed", shape=(3,), units="m", desc="fold-line point on the deformed beam")
        self.add_output("hinge_axis_deformed", shape=(3,), units=None, desc="fold-line axis on the deformed beam")

    def setup_partials(self):
        node = self.options["layout"].hinge[0]
        ar = np.arange(3)
        self.declare_partials("hinge_point_deformed", "hinge_point", rows=ar, cols=ar, val=1.0)
        self.declare_partials("hinge_point_deformed", "u_struct", rows=ar, cols=6 * node + ar, val=1.0)
        self.declare_partials("hinge_axis_deformed", "hinge_axis")
        self.declare_partials("hinge_axis_deformed", "u_struct", rows=np.repeat(ar, 3),
                              cols=np.tile(6 * node + 3 + ar, 3))

    def _node(self, inputs):
        u = inputs["u_struct"].reshape(-1, 6)[self.options["layout"].hinge[0]]
        return u[:3], u[3:]

    def compute(self, inputs, outputs):
        t, theta = self._node(inputs)
        outputs["hinge_point_deformed"] = inputs["hinge_point"] + t
        outputs["hinge_axis_deformed"] = inputs["hinge_axis"] + np.cross(theta, inputs["hinge_axis"])

    def compute_partials(self, inputs, partials):
        _, theta = self._node(inputs)
        partials["hinge_axis_deformed", "hinge_axis"] = np.eye(3) + _skew(theta)
        partials["hinge_axis_deformed", "u_struct"] = -_skew(inputs["hinge_axis"]).ravel()
