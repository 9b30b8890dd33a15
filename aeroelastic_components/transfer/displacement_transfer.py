"""Displacement transfer u_aero = G(x_aero0, x_struct0) u_struct (paper eq. 8)."""
import numpy as np

from aeroelastic_components.transfer.transfer_component import TransferComponent


class DisplacementTransfer(TransferComponent):
    """Beam displacements -> displacements of the aero corner points.

    Inputs: x_aero0 (n_points, 3) m; x_struct0 (n_nodes, 3) m; u_struct (6 n_nodes,)
    node-major [ux, uy, uz (m), rx, ry, rz (rad)], global axes.
    Output: u_aero (n_points, 3) m.
    """

    def setup(self):
        self._setup_coordinates()
        al, bl = self.options["aero_layout"], self.options["beam_layout"]
        self.add_input("u_struct", shape=(6 * bl.n_nodes,), units=None,
                       desc="beam displacements, node-major [ux, uy, uz (m), rx, ry, rz (rad)], global axes")
        self.add_output("u_aero", shape=(al.n_points, 3), units="m",
                        desc="displacements of the aero corner points, global axes")

    def setup_partials(self):
        self._declare("u_aero", ("u_struct", "x_aero0", "x_struct0"))

    def compute(self, inputs, outputs):
        g = self.transfer_matrix(inputs)
        u = np.asarray(inputs["u_struct"])
        if not np.all(np.isfinite(u)):
            raise ValueError("u_struct must be finite (no NaN or inf)")
        outputs["u_aero"] = (g @ u).reshape(-1, 3)

    def compute_partials(self, inputs, partials):
        self._set_partials(inputs, partials, "u_aero", np.asarray(inputs["u_struct"]))
