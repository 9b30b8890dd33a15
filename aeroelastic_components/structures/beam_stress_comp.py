"""BeamStress: von Mises stress at the section recovery points of both element ends."""
import numpy as np
import openmdao.api as om

from ..common.csr_partial import CsrPartial
from .stress import point_stresses, von_mises

REC_KEYS = ("rec_y", "rec_z", "rec_tau_T", "rec_tau_Vy", "rec_tau_Vz")
REC_UNITS = {"rec_y": "m", "rec_z": "m", "rec_tau_T": "1/m**3", "rec_tau_Vy": "1/m**2", "rec_tau_Vz": "1/m**2"}
REC_DESC = {"rec_y": "recovery point element-y coordinate", "rec_z": "recovery point element-z coordinate",
            "rec_tau_T": "wall shear per unit torque", "rec_tau_Vy": "wall shear per unit Vy",
            "rec_tau_Vz": "wall shear per unit Vz"}


class BeamStress(om.ExplicitComponent):
    """von Mises stress sqrt(sigma^2 + 3 tau^2) (see ``stress.py``) per element, end and point.

    Inputs: element_loads (n_elem, 2, 6) from BeamInternalLoads; A, I1, I2, I12 (n_elem,);
    recovery data rec_* (n_elem, n_points) (from WingBoxSection, or ``stress.pbeam_recovery``).
    Output: von_mises (n_elem, 2, n_points) Pa. Analytic partials (block sparse).
    ``no_partials`` (set by build_problem(analysis_only=True) when no solver linearises this
    component): setup_partials builds and declares no sparsity.
    """

    no_partials = False

    def initialize(self):
        self.options.declare("n_elem", types=int, desc="number of beam elements")
        self.options.declare("n_points", types=int, default=4, desc="recovery points per section")

    def setup(self):
        ne, npt = self.options["n_elem"], self.options["n_points"]
        self.add_input("element_loads", shape=(ne, 2, 6), units=None,
                       desc="end resultants [N, Vy, Vz, T, My, Mz] (N, N*m), element axes")
        for key, units in (("A", "m**2"), ("I1", "m**4"), ("I2", "m**4"), ("I12", "m**4")):
            self.add_input(key, val=1.0, shape=(ne,), units=units, desc=f"section {key} per element")
        for key in REC_KEYS:
            self.add_input(key, val=0.0, shape=(ne, npt), units=REC_UNITS[key], desc=REC_DESC[key])
        self.add_output("von_mises", shape=(ne, 2, npt), units="Pa", desc="von Mises stress at recovery points")

    def setup_partials(self):
        if self.no_partials:
            return
        ne, npt = self.options["n_elem"], self.options["n_points"]
        out = np.arange(ne * 2 * npt).reshape(ne, 2, npt)
        # CSR (csr_partial.CsrPartial): the failure adjoint applies them (a compiled sparse product
        # instead of OpenMDAO's bincount scatter over rows/cols)
        # loads: output (e, end, p) depends on load (e, end, k) for k = 0..5
        self._csr_loads = CsrPartial(np.repeat(out[..., None], 6, axis=3),
                                     12 * np.arange(ne)[:, None, None, None] + 6 * np.arange(2)[None, :, None, None]
                                     + np.arange(6)[None, None, None, :] + 0 * out[..., None], (out.size, 12 * ne))
        self._csr_props = CsrPartial(out, np.repeat(np.arange(ne), 2 * npt), (out.size, ne))
        self._csr_rec = CsrPartial(out, npt * np.arange(ne)[:, None, None] + np.arange(npt)[None, None, :] + 0 * out,
                                   (out.size, ne * npt))
        self.declare_partials("von_mises", "element_loads", val=self._csr_loads.matrix())
        for key in ("A", "I1", "I2", "I12"):
            self.declare_partials("von_mises", key, val=self._csr_props.matrix())
        for key in REC_KEYS:
            self.declare_partials("von_mises", key, val=self._csr_rec.matrix())

    def _stresses(self, inputs):
        loads = inputs["element_loads"]
        args = [inputs[k] for k in ("A", "I1", "I2", "I12")] + [inputs[k] for k in REC_KEYS]
        sigma, tau = point_stresses(loads, *args)
        return sigma, tau

    def compute(self, inputs, outputs):
        sigma, tau = self._stresses(inputs)
        outputs["von_mises"] = von_mises(sigma, tau)

    def compute_partials(self, inputs, partials):
        sigma, tau = self._stresses(inputs)
        vm = von_mises(sigma, tau)
        safe = np.where(vm > 0, vm, 1.0)
        ds = np.where(vm > 0, sigma / safe, 0.0)          # d vm / d sigma
        dt = np.where(vm > 0, 3.0 * tau / safe, 0.0)      # d vm / d tau
        L = inputs["element_loads"]
        N, Vy, Vz, T, My, Mz = (L[:, :, k][:, :, None] for k in range(6))
        A, I1, I2, I12 = (inputs[k][:, None, None] for k in ("A", "I1", "I2", "I12"))
        y, z = inputs["rec_y"][:, None, :], inputs["rec_z"][:, None, :]
        cT, cVy, cVz = (inputs[k][:, None, :] for k in ("rec_tau_T", "rec_tau_Vy", "rec_tau_Vz"))
        det = I1 * I2 - I12 * I12
        a1 = (I1 * My + I12 * Mz) / det
        a2 = (I12 * My + I2 * Mz) / det
        sb = z * a1 - y * a2
        one = np.ones_like(sigma)
        dvm_dload = np.stack([ds / A * one, dt * cVy * one, dt * cVz * one, dt * cT * one,
                              ds * (z * I1 - y * I12) / det, ds * (z * I12 - y * I2) / det], axis=-1)
        partials["von_mises", "element_loads"] = self._csr_loads.matrix(dvm_dload)
        partials["von_mises", "A"] = self._csr_props.matrix(ds * (-N / A ** 2) * one)
        partials["von_mises", "I1"] = self._csr_props.matrix(ds * (z * My - sb * I2) / det)
        partials["von_mises", "I2"] = self._csr_props.matrix(ds * (-y * Mz - sb * I1) / det)
        partials["von_mises", "I12"] = self._csr_props.matrix(ds * (z * Mz - y * My + 2 * I12 * sb) / det)
        partials["von_mises", "rec_y"] = self._csr_rec.matrix(ds * (-a2))
        partials["von_mises", "rec_z"] = self._csr_rec.matrix(ds * a1)
        partials["von_mises", "rec_tau_T"] = self._csr_rec.matrix(dt * T * one)
        partials["von_mises", "rec_tau_Vy"] = self._csr_rec.matrix(dt * Vy * one)
        partials["von_mises", "rec_tau_Vz"] = self._csr_rec.matrix(dt * Vz * one)
