"""Load transfer f_struct = G(x_aero0, x_struct0)^T f_aero (paper eq. 13), conservative with
``DisplacementTransfer`` by construction (same G)."""
import numpy as np

from aeroelastic_components.transfer.transfer_component import TransferComponent


class LoadTransfer(TransferComponent):
    """Aero nodal forces at the corner points -> equivalent beam loads.

    Inputs: x_aero0 (n_points, 3) m; x_struct0 (n_nodes, 3) m; f_aero (n_points, 3) N, forces
    at the aero corner points, global axes.
    Output: f_struct (6 n_nodes,) node-major [Fx, Fy, Fz (N), Mx, My, Mz (N m)], global axes.
    """

    def setup(self):
        self._setup_coordinates()
        al, bl = self.options["aero_layout"], self.options["beam_layout"]
        self.add_input("f_aero", shape=(al.n_points, 3), units="N",
                       desc="aerodynamic forces at the aero corner points, global axes")
        self.add_output("f_struct", shape=(6 * bl.n_nodes,), units=None,
                        desc="beam loads, node-major [Fx, Fy, Fz (N), Mx, My, Mz (N m)], global axes")

    def setup_partials(self):
        self._declare("f_struct", ("f_aero", "x_aero0", "x_struct0"))

    def compute(self, inputs, outputs):
        g = self.transfer_matrix(inputs)
        f = np.asarray(inputs["f_aero"])
        if not np.all(np.isfinite(f)):
            raise ValueError("f_aero must be finite (no NaN or inf)")
        outputs["f_struct"] = g.T @ f.ravel()

    def compute_partials(self, inputs, partials):
        self._set_partials(inputs, partials, "f_struct", np.asarray(inputs["f_aero"]).ravel())
