"""WingReferenceGeometry: default reference area and chord from the jig points of one surface."""
import numpy as np
import openmdao.api as om

from aeroelastic_components.common.layout import AeroLayout
from .box_geometry import box_corner_indices


class WingReferenceGeometry(om.ExplicitComponent):
    """s_ref = planform area of surface ``surface`` projected on the x-y plane (winglet excluded),
    s_ref = 0.5 sum_k c_z,k with c_k = (P11 - P00) x (P01 - P10); c_ref = mean aerodynamic chord
    by strips, c_ref = sum_j A_j c_j / sum_j A_j with strip area A_j and chord c_j = A_j / dy_j,
    dy_j the mean y-extent of the strip's leading and trailing edges. Complex-safe.
    """

    def initialize(self):
        self.options.declare("layout", types=AeroLayout, desc="aero surfaces and their corner grids")
        self.options.declare("surface", default="wing", types=str, desc="surface that defines the references")

    def setup(self):
        lay = self.options["layout"]
        name = self.options["surface"]
        if name not in lay.names:
            raise ValueError(f"WingReferenceGeometry: surface {name!r} is not in the layout {lay.names}; "
                             f"give s_ref and c_ref explicitly")
        s = lay.surface(name)
        self._s = s
        self._corners = box_corner_indices(lay)[lay.box_slice(name)]
        self._off = lay.point_slice(name).start
        self.add_input("x_aero0", shape=(lay.n_points, 3), units="m", desc="jig aero corner points")
        self.add_output("s_ref", val=1.0, units="m**2", desc="projected planform area of the reference surface")
        self.add_output("c_ref", val=1.0, units="m", desc="mean aerodynamic chord of the reference surface")

    def setup_partials(self):
        self.declare_partials(["s_ref", "c_ref"], "x_aero0")

    def _parts(self, x):
        s = self._s
        P = x[self._corners]
        d1, d2 = P[:, 3] - P[:, 0], P[:, 1] - P[:, 2]
        cz = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        A = 0.5 * cz.reshape(s.n_chord, s.n_span).sum(axis=0)
        grid = x[self._off:self._off + s.n_points].reshape(s.n_chord + 1, s.n_span + 1, 3)
        dy = 0.5 * ((grid[0, 1:, 1] - grid[0, :-1, 1]) + (grid[-1, 1:, 1] - grid[-1, :-1, 1]))
        return A, dy, d1, d2

    def compute(self, inputs, outputs):
        A, dy, _, _ = self._parts(inputs["x_aero0"])
        outputs["s_ref"] = np.sum(A)
        outputs["c_ref"] = np.sum(A * A / dy) / np.sum(A)

    def compute_partials(self, inputs, partials):
        s = self._s
        n_p = self.options["layout"].n_points
        A, dy, d1, d2 = self._parts(inputs["x_aero0"])
        S = np.sum(A)
        # d cz / d corners: dcz/dd1 = (d2y, -d2x, 0), dcz/dd2 = (-d1y, d1x, 0)
        g1 = np.stack([d2[:, 1], -d2[:, 0], 0 * d2[:, 0]], 1)
        g2 = np.stack([-d1[:, 1], d1[:, 0], 0 * d1[:, 0]], 1)
        dcz = np.zeros((len(d1), 4, 3), dtype=g1.dtype)
        dcz[:, 0], dcz[:, 3], dcz[:, 1], dcz[:, 2] = -g1, g1, g2, -g2
        strip = np.tile(np.arange(s.n_span), s.n_chord)
        dS = np.zeros((n_p, 3), dtype=g1.dtype)
        T = np.sum(A * A / dy)
        dc = np.zeros((n_p, 3), dtype=g1.dtype)
        # c_ref = T / S ; dT/dA_j = 2 A_j / dy_j ; dT/ddy_j = -A_j^2 / dy_j^2
        dTA = 2 * A / dy
        for q in range(4):
            np.add.at(dS, self._corners[:, q], 0.5 * dcz[:, q])
            np.add.at(dc, self._corners[:, q], 0.5 * dcz[:, q] * (dTA[strip] / S - T / S ** 2)[:, None])
        dTdy = -A * A / dy ** 2 / S
        o, ns = self._off, s.n_span
        jj = np.arange(ns)
        for row in (0, s.n_chord):
            base = o + row * (ns + 1)
            np.add.at(dc[:, 1], base + jj + 1, 0.5 * dTdy)
            np.add.at(dc[:, 1], base + jj, -0.5 * dTdy)
        partials["s_ref", "x_aero0"] = dS.reshape(1, -1)
        partials["c_ref", "x_aero0"] = dc.reshape(1, -1)
