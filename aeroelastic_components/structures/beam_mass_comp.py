"""BeamMass: structural mass and centre of mass of the beam (rho A L per element)."""
import numpy as np
import openmdao.api as om

from ..common.layout import BeamLayout
from .mass import beam_mass
from .material import AL2024, Material


class BeamMass(om.ExplicitComponent):
    """structural_mass = sum rho A_e L_e (kg); cg = sum m_e (x_A + x_B)/2 / mass (m). Analytic partials."""

    def initialize(self):
        self.options.declare("layout", types=BeamLayout, desc="beam topology")
        self.options.declare("material", types=Material, default=AL2024, desc="material (rho used)")

    def setup(self):
        lay = self.options["layout"]
        self.add_input("x_struct0", shape=(lay.n_nodes, 3), units="m", desc="jig beam node coordinates")
        self.add_input("A", val=1.0, shape=(lay.n_elements,), units="m**2", desc="section area per element")
        self.add_output("structural_mass", shape=(1,), units="kg", desc="beam structural mass")
        self.add_output("cg", shape=(3,), units="m", desc="structural centre of mass, global axes")

    def setup_partials(self):
        self.declare_partials(["structural_mass", "cg"], ["x_struct0", "A"])

    def compute(self, inputs, outputs):
        mass, cg = beam_mass(inputs["x_struct0"], self.options["layout"].elements, inputs["A"],
                             self.options["material"].rho)
        outputs["structural_mass"] = mass
        outputs["cg"] = cg

    def compute_partials(self, inputs, partials):
        lay, rho = self.options["layout"], self.options["material"].rho
        x, A, els = inputs["x_struct0"], inputs["A"], lay.elements
        xa, xb = x[els[:, 0]], x[els[:, 1]]
        d = xb - xa
        L = np.sqrt(np.sum(d * d, axis=1))
        ex = d / L[:, None]
        me = rho * A * L
        mass = me.sum()
        c = 0.5 * (xa + xb)
        cg = (me[:, None] * c).sum(0) / mass
        nn = lay.n_nodes
        dm_dx = np.zeros((nn, 3))
        np.add.at(dm_dx, els[:, 1], (rho * A)[:, None] * ex)
        np.add.at(dm_dx, els[:, 0], -(rho * A)[:, None] * ex)
        partials["structural_mass", "A"] = (rho * L)[None, :]
        partials["structural_mass", "x_struct0"] = dm_dx.reshape(1, -1)
        partials["cg", "A"] = ((rho * L)[None, :] * (c - cg).T) / mass
        # d(sum m_e c_e)/dx: dm_e/dx c_e + m_e/2 dc
        dS = np.zeros((3, nn, 3))
        for end, sgn in ((0, -1.0), (1, 1.0)):
            dme = sgn * (rho * A)[:, None] * ex                       # (ne, 3) d m_e / d x_end
            contrib = c.T[:, :, None] * dme[None, :, :]                # (3 comp, ne, 3 coord)
            for i in range(3):
                np.add.at(dS[i], els[:, end], contrib[i])
                np.add.at(dS[i, :, i], els[:, end], 0.5 * me)
        dcg = (dS - cg[:, None, None] * dm_dx[None, :, :]) / mass
        partials["cg", "x_struct0"] = dcg.reshape(3, -1)
