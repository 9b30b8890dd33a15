"""BeamSolver: implicit OpenMDAO component R(u) = K_sys(props, x_struct0, h) u_struct - P(h) f_struct = 0."""
import numpy as np
import openmdao.api as om

from aeroelastic_components.common.csr_partial import CsrPartial
from ..common.layout import BeamLayout
from .beam_element import PROP_ORDER
from .beam_model import BeamModel, SparsePattern
from .material import AL2024, Material

PROP_UNITS = {"A": "m**2", "I1": "m**4", "I2": "m**4", "I12": "m**4", "J": "m**4",
              "shear_area_1": "m**2", "shear_area_2": "m**2"}
PROP_DESC = {"A": "cross-section area", "I1": "area moment int y^2 dA (plane 1, element x-y, chordwise)",
             "I2": "area moment int z^2 dA (plane 2, element x-z, flapwise)", "I12": "product of inertia int yz dA",
             "J": "torsion constant", "shear_area_1": "shear area for element-y shear (plane 1); inf = Euler",
             "shear_area_2": "shear area for element-z shear (plane 2); inf = Euler"}


class BeamSolver(om.ImplicitComponent):
    """Static 3D Timoshenko beam of a BeamLayout: SPCs (the clamp), fold hinge, joints (``beam_model.BeamModel``).

    Residual (linear in u): R = K_sys u_struct - P f_struct. Partials: u_struct, f_struct,
    section properties analytic (sparse); x_struct0 by element-level complex step (exact to
    machine precision, vectorised); hinge_axis analytic. ``linearize`` factorises K_sys once
    (scipy splu); ``solve_linear`` reuses the factors in fwd and rev mode.
    ``frozen_inputs`` (set by loop_newton.LoopNewton): inputs in it keep their last partials.
    """

    frozen_inputs = frozenset()

    def initialize(self):
        self.options.declare("layout", types=BeamLayout, desc="beam topology (nodes, segments, hinge, clamp)")
        self.options.declare("material", types=Material, default=AL2024, desc="isotropic beam material")
        self.options.declare("hinge_stiffness", types=(float, int), default=np.inf,
                             desc="fold hinge rotational spring k_h, N*m/rad (> 0; inf = locked)")
        self.options.declare("residual_ref", default=1.0, types=float,
                             desc="reference of the residual (N) in solver norms, e.g. a load scale q S")
        self.options.declare("coordinate_partials", default=True, types=bool,
                             desc="partials w.r.t. x_struct0 and the hinge axis (shape design variables); False "
                                  "for analyses and sizing skips their element-level complex step")
        self.options.declare("orientation", default=(1.0, 0.0, 0.0),
                             desc="CBEAM orientation vector v (3,) or (n_elem, 3), global axes")

    def setup(self):
        lay = self.options["layout"]
        self.model = BeamModel(lay, self.options["material"], float(self.options["hinge_stiffness"]),
                               self.options["orientation"])
        nn, ne = lay.n_nodes, lay.n_elements
        self.add_input("x_struct0", shape=(nn, 3), units="m", desc="jig beam node coordinates")
        for key in PROP_ORDER:
            self.add_input(key, val=1.0, shape=(ne,), units=PROP_UNITS[key], desc=PROP_DESC[key] + " per element")
        if lay.hinge is not None:
            self.add_input("hinge_axis", val=np.array([1.0, 0.0, 0.0]), units=None,
                           desc="fold hinge axis (global; positive rotation increases cant), normalised internally")
        self.add_input("f_struct", shape=(6 * nn,), units=None,
                       desc="nodal loads, node-major [Fx, Fy, Fz, Mx, My, Mz] global: N and N*m")
        # residual reference: a load scale of the problem (N), so that solver norms see the relative
        # load imbalance of K u - P f (the coupled groups pass q S_ref)
        self.add_output("u_struct", val=0.0, shape=(6 * nn,), units=None, res_ref=self.options["residual_ref"],
                        desc="nodal displacements, node-major [ux, uy, uz, rx, ry, rz] global: m and rad")

    def setup_partials(self):
        m = self.model
        ne, nd = self.options["layout"].n_elements, m.n_dof
        pk, pp = m.pattern_K, m.pattern_P
        self.declare_partials("u_struct", "u_struct", rows=pk.rows, cols=pk.cols)
        # CSR (csr_partial.CsrPartial): dR/df_struct is applied in every sweep of the coupled loop, the
        # section and coordinate partials once per adjoint solve
        self._csr_f = CsrPartial(pp.rows, pp.cols, (nd, nd))
        self.declare_partials("u_struct", "f_struct", val=self._csr_f.matrix())
        self._beam_lu = None
        self._lu_version = None
        self._structure_inputs = ["x_struct0", *PROP_ORDER] + (["hinge_axis"] if m.hinge is not None else [])
        self._structure_key = None
        self._structure_version = 0          # counts the rebuilds of the structure cache
        self._pat_prop = SparsePattern(nd, ne, m.rop, m.dofs, np.repeat(np.arange(ne), 12).reshape(ne, 12))
        self._csr_prop = CsrPartial(self._pat_prop.rows, self._pat_prop.cols, (nd, ne))
        for key in PROP_ORDER:
            self.declare_partials("u_struct", key, val=self._csr_prop.matrix())
        if not self.options["coordinate_partials"]:
            return
        nodes = m.elements
        xcols = np.concatenate([3 * nodes[:, :1] + np.arange(3), 3 * nodes[:, 1:] + np.arange(3)], axis=1)
        raw_rows = np.repeat(m.dofs[:, :, None], 6, axis=2)              # (ne, 12, 6)
        raw_cols = np.repeat(xcols[:, None, :], 12, axis=1)
        self._pat_x = SparsePattern(nd, 3 * self.options["layout"].n_nodes, m.rop, raw_rows, raw_cols,
                                    *self._link_x_entries())
        self._csr_x = CsrPartial(self._pat_x.rows, self._pat_x.cols, (nd, 3 * self.options["layout"].n_nodes))
        self.declare_partials("u_struct", "x_struct0", val=self._csr_x.matrix())
        if m.hinge is not None:
            br = m.hinge_dofs[3]
            self.declare_partials("u_struct", "hinge_axis", rows=np.repeat(br, 3), cols=np.tile(np.arange(3), 3))

    def _link_x_entries(self):
        """(rows, cols) of the rigid links' arm terms in dR/dx_struct0: a's free moment rows and b's
        translation rows, each against x_a and x_b (3 + 3 columns)."""
        m, rows, cols = self.model, [], []
        spc = set(self.options["layout"].spc_dofs.tolist())
        for a, b in m.links:
            xc = np.concatenate([3 * a + np.arange(3), 3 * b + np.arange(3)])
            for r in [6 * a + 3 + i for i in range(3) if 6 * a + 3 + i not in spc] + [6 * b + i for i in range(3)]:
                rows += [r] * 6
                cols += list(xc)
        return np.array(rows, dtype=np.int64), np.array(cols, dtype=np.int64)

    def _link_x_values(self, es, u, f):
        """Values on _link_x_entries: with r = x_b - x_a, d(r x F_b)/dr = -[F_b]x (F_b = (K u - f)_b,trans)
        and d(s [r]x theta_a)/dr = -s [theta_a]x; d/dx_a = -d/dr, d/dx_b = d/dr."""
        m, vals = self.model, []
        spc = set(self.options["layout"].spc_dofs.tolist())
        skew = lambda v: np.array([[0.0 * v[0], -v[2], v[1]], [v[2], 0.0 * v[0], -v[0]], [-v[1], v[0], 0.0 * v[0]]])
        for a, b in m.links:
            F_b = m.node_element_forces(es, u, b)[:3] - f[6 * b:6 * b + 3]
            D_rot, D_tr = -skew(F_b), -m.scale * skew(u[6 * a + 3:6 * a + 6])
            for i in range(3):
                if 6 * a + 3 + i not in spc:
                    vals.append(np.concatenate([-D_rot[i], D_rot[i]]))
            vals += [np.concatenate([-D_tr[i], D_tr[i]]) for i in range(3)]
        return np.concatenate(vals) if vals else np.zeros(0)

    # ------------------------------------------------------------------------------------------
    def _props(self, inputs):
        return {k: inputs[k] for k in PROP_ORDER}

    def _h(self, inputs):
        return inputs["hinge_axis"] if self.model.hinge is not None else None

    def _structure(self, inputs):
        """(ElementSet, weights w, K_sys values, K_sys, P) of the current structure, rebuilt only when
        x_struct0, a section property or the hinge axis changed: the loads change in every coupled
        iteration, and the Newton solvers evaluate the residual 2-4 times per step (assembling
        K_sys costs far more than the residual's sparse products). Not cached under complex step."""
        key = None if self.under_complex_step else \
            b"".join(np.ascontiguousarray(inputs[name]).tobytes() for name in self._structure_inputs)
        if key is None or key != self._structure_key:
            es, w, kvals = self.model.system_values(inputs["x_struct0"], self._props(inputs), self._h(inputs))
            self._structure_cache = (es, w, kvals) + self.model.matrices(kvals, w)
            self._structure_key = key
            self._structure_version += 1
        return self._structure_cache

    def apply_nonlinear(self, inputs, outputs, residuals):
        K, P = self._structure(inputs)[3:]
        residuals["u_struct"] = K @ outputs["u_struct"] - P @ inputs["f_struct"]

    def _factorisation(self, inputs):
        """splu of K_sys, one per structure (the structure cache's version): new loads (a new flight
        case) reuse it."""
        K = self._structure(inputs)[3]
        if self._beam_lu is None or self._lu_version != self._structure_version:
            self._beam_lu, self._lu_version = self.model.factorize(K), self._structure_version
        return self._beam_lu

    def structure_factorisation(self):
        """(K_sys, P, splu of K_sys) of the last factorised structure, None before one."""
        if self._beam_lu is None or self._lu_version != self._structure_version:
            return None
        K, P = self._structure_cache[3:]
        return K, P, self._beam_lu

    def solve_nonlinear(self, inputs, outputs):
        P = self._structure(inputs)[4]
        u = self._factorisation(inputs).solve(P @ inputs["f_struct"])
        if not np.all(np.isfinite(u)):
            raise ValueError(f"{self.msginfo}: singular structure (non-finite displacements)")
        outputs["u_struct"] = u

    def linearize(self, inputs, outputs, partials):
        m = self.model
        props, h_in = self._props(inputs), self._h(inputs)
        es, w, kvals = self._structure(inputs)[:3]
        partials["u_struct", "u_struct"] = kvals
        partials["u_struct", "f_struct"] = self._csr_f.matrix(-m.pattern_P.values(np.ones(m.n_dof), w))
        self._factorisation(inputs)
        u = outputs["u_struct"]
        frozen = self.frozen_inputs
        if not frozen.issuperset(PROP_ORDER):
            dF = m.element_forces_dprops(es, u)
            for p, key in enumerate(PROP_ORDER):
                if key not in frozen:
                    partials["u_struct", key] = self._csr_prop.matrix(self._pat_prop.values(dF[p], w))
        if not self.options["coordinate_partials"]:
            return
        if "x_struct0" not in frozen:
            dFx = m.element_cs_dx(inputs["x_struct0"], props, lambda e: m.element_forces(e, u))   # (ne, 12, 6)
            partials["u_struct", "x_struct0"] = self._csr_x.matrix(
                self._pat_x.values(dFx, w, self._link_x_values(es, u, inputs["f_struct"])))
        if m.hinge is not None and "hinge_axis" not in frozen:
            partials["u_struct", "hinge_axis"] = m.residual_dh(u, inputs["f_struct"], es, h_in).ravel()

    def solve_linear(self, d_outputs, d_residuals, mode):
        if self._beam_lu is None:
            raise RuntimeError(f"{self.msginfo}: solve_linear called before linearize")
        if mode == "fwd":
            d_outputs["u_struct"] = self._beam_lu.solve(d_residuals["u_struct"])
        else:
            d_residuals["u_struct"] = self._beam_lu.solve(d_outputs["u_struct"], trans="T")
