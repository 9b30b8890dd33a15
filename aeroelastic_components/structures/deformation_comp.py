"""BeamDeformation: total translation and total rotation along the beam, as Nastran prints them."""
import numpy as np
import openmdao.api as om

from ..common.layout import BeamLayout


def _magnitude(v):
    """|v| row-wise for (n, 3) arrays, complex-safe (no abs)."""
    return np.sqrt(np.sum(v * v, axis=1))


class BeamDeformation(om.ExplicitComponent):
    """Per-node total translation |u| (m) and total rotation |theta| (rad), their maxima and the tip motion.

    Input ``u_struct`` (6 n_nodes,) node-major [ux, uy, uz, rx, ry, rz]. Outputs ``translation`` and
    ``rotation`` (n_nodes,) (the reference paper's Figures 11-14 "total translation / rotation"),
    ``max_translation`` and ``max_rotation`` (the largest node value: its partial is that of the
    node where the maximum sits), ``tip_displacement`` and ``tip_rotation`` (3,) of the last node.
    The derivative of |v| at v = 0 (the clamped root) is taken as 0.
    """

    def initialize(self):
        self.options.declare("layout", types=BeamLayout, desc="beam topology")

    def setup(self):
        n = self.options["layout"].n_nodes
        self.add_input("u_struct", shape=(6 * n,), units=None, desc="nodal displacements [m, rad], node-major")
        self.add_output("translation", shape=(n,), units="m", desc="total translation per node")
        self.add_output("rotation", shape=(n,), units="rad", desc="total rotation per node")
        self.add_output("max_translation", shape=(1,), units="m", desc="largest total translation")
        self.add_output("max_rotation", shape=(1,), units="rad", desc="largest total rotation")
        self.add_output("tip_displacement", shape=(3,), units="m", desc="translation of the last node")
        self.add_output("tip_rotation", shape=(3,), units="rad", desc="rotation of the last node")

    def setup_partials(self):
        n = self.options["layout"].n_nodes
        rows = np.repeat(np.arange(n), 3)
        base = 6 * rows + np.tile(np.arange(3), n)
        self.declare_partials("translation", "u_struct", rows=rows, cols=base)
        self.declare_partials("rotation", "u_struct", rows=rows, cols=base + 3)
        self.declare_partials("max_translation", "u_struct")
        self.declare_partials("max_rotation", "u_struct")
        tip = 6 * (n - 1)
        self.declare_partials("tip_displacement", "u_struct", rows=np.arange(3), cols=tip + np.arange(3), val=1.0)
        self.declare_partials("tip_rotation", "u_struct", rows=np.arange(3), cols=tip + 3 + np.arange(3), val=1.0)

    def compute(self, inputs, outputs):
        u = inputs["u_struct"].reshape(-1, 6)
        t, r = _magnitude(u[:, :3]), _magnitude(u[:, 3:])
        outputs["translation"], outputs["rotation"] = t, r
        outputs["max_translation"] = t[np.argmax(t.real)]
        outputs["max_rotation"] = r[np.argmax(r.real)]
        outputs["tip_displacement"] = u[-1, :3]
        outputs["tip_rotation"] = u[-1, 3:]

    def compute_partials(self, inputs, partials):
        u = inputs["u_struct"].reshape(-1, 6)
        n = len(u)
        for key, sl, off in (("translation", slice(0, 3), 0), ("rotation", slice(3, 6), 3)):
            v = u[:, sl]
            mag = _magnitude(v)
            safe = np.where(mag.real > 0.0, mag, 1.0)
            d = np.where((mag.real > 0.0)[:, None], v / safe[:, None], 0.0)
            partials[key, "u_struct"] = d.ravel()
            dmax = np.zeros(6 * n, dtype=d.dtype)
            k = np.argmax(mag.real)
            dmax[6 * k + off:6 * k + off + 3] = d[k]
            partials["max_" + key, "u_struct"] = dmax[None, :]
