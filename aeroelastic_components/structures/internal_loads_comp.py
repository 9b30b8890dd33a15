"""BeamInternalLoads: element end resultants, root reaction, root bending moment and fold hinge moment."""
import numpy as np
import openmdao.api as om

from ..common.csr_partial import CsrPartial
from ..common.layout import BeamLayout
from .beam_element import PROP_ORDER, end_transfer, matvec, rmatvec
from .beam_model import BeamModel, SparsePattern
from .beam_solver_comp import PROP_DESC, PROP_UNITS
from .material import AL2024, Material

# end moments at fixed u do not depend on A (axial) or J (torsion): flexibility is block diagonal
BENDING_PROPS = ("I1", "I2", "I12", "shear_area_1", "shear_area_2")


class BeamInternalLoads(om.ExplicitComponent):
    """Internal loads recovered from the beam displacements (linear in u_struct and f_struct).

    Outputs
    -------
    element_loads : (n_elem, 2, 6) resultants at ends A, B in element axes [N, Vy, Vz, T, My, Mz]
        (N and N*m): exerted on the element part towards A by the part towards B (N > 0 tension).
    root_reaction : (6,) support reaction on the structure at the clamp (with the parts joined to the
        clamp node), global [F (N), M (N*m)].
    root_bending_moment : (2,) N*m, [My, Mz] element-axes resultants of the root element at the
        clamp: My = plane 2 (flapwise for the default v), Mz = plane 1 (chordwise).
    hinge_moment : (1,) N*m (layout with a hinge), moment of the outboard loads about the hinge
        axis carried by the fold spring/actuator; > 0 when the loads tend to increase cant.

    Partials: u_struct, f_struct, section properties and hinge_axis analytic; x_struct0 by
    element-level complex step (exact).
    ``no_partials`` (set by build_problem(analysis_only=True) when no solver linearises this
    component): setup_partials builds and declares no sparsity.
    """

    no_partials = False

    def initialize(self):
        self.options.declare("layout", types=BeamLayout, desc="beam topology")
        self.options.declare("material", types=Material, default=AL2024, desc="isotropic beam material")
        self.options.declare("orientation", default=(1.0, 0.0, 0.0), desc="CBEAM orientation vector(s) v")

    def setup(self):
        lay = self.options["layout"]
        # the recovered loads do not depend on k_h (equilibrium of the element forces and f at a node)
        self.model = BeamModel(lay, self.options["material"], np.inf, self.options["orientation"])
        nn, ne = lay.n_nodes, lay.n_elements
        self.add_input("x_struct0", shape=(nn, 3), units="m", desc="jig beam node coordinates")
        for key in PROP_ORDER:
            self.add_input(key, val=1.0, shape=(ne,), units=PROP_UNITS[key], desc=PROP_DESC[key] + " per element")
        self.add_input("u_struct", shape=(6 * nn,), units=None, desc="nodal displacements [m, rad], node-major")
        self.add_input("f_struct", shape=(6 * nn,), units=None, desc="nodal loads [N, N*m], node-major")
        if lay.hinge is not None:
            self.add_input("hinge_axis", val=np.array([1.0, 0.0, 0.0]), units=None, desc="fold hinge axis (global)")
            self.add_output("hinge_moment", shape=(1,), units="N*m",
                            desc="moment about the hinge axis held by the fold spring/actuator (+ increases cant)")
        self.add_output("element_loads", shape=(ne, 2, 6), units=None,
                        desc="end resultants [N, Vy, Vz, T, My, Mz] (N, N*m), element axes, ends A and B")
        self.add_output("root_reaction", shape=(6,), units=None, desc="clamp reaction [Fx,Fy,Fz (N), Mx,My,Mz (N*m)]")
        self.add_output("root_bending_moment", shape=(2,), units="N*m",
                        desc="root element [My (plane 2, flapwise), Mz (plane 1, chordwise)] at the clamp")

    def setup_partials(self):
        m, lay = self.model, self.options["layout"]
        ne, nn = lay.n_elements, lay.n_nodes
        els = m.elements
        # root element and end at the clamp (compute reads the root bending moment there)
        c = lay.clamp
        hits = np.argwhere(els == c)
        self._root_e, self._root_end = int(hits[0, 0]), int(hits[0, 1])
        base = 12 * self._root_e + 6 * self._root_end
        self._rbm_idx = base + np.array([4, 5])
        if self.no_partials:
            return
        out_rows = np.arange(12 * ne).reshape(ne, 12)
        self._xcols = np.concatenate([3 * els[:, :1] + np.arange(3), 3 * els[:, 1:] + np.arange(3)], axis=1)
        # CSR (csr_partial.CsrPartial): every adjoint of a stress, root or hinge response applies these
        # (144 entries per element w.r.t. u_struct: a compiled CSR product, not OpenMDAO's bincount scatter)
        self._csr = {
            "u_struct": CsrPartial(np.repeat(out_rows, 12, axis=1), np.tile(m.dofs, (1, 12)), (12 * ne, m.n_dof)),
            "props": CsrPartial(out_rows, np.repeat(np.arange(ne), 12), (12 * ne, ne)),
            "x_struct0": CsrPartial(np.repeat(out_rows, 6, axis=1), np.repeat(self._xcols[:, None, :], 12, axis=1),
                                    (12 * ne, 3 * nn)),
        }
        for wrt in ("u_struct", "x_struct0") + PROP_ORDER:
            self.declare_partials("element_loads", wrt, val=self._csr["props" if wrt in PROP_ORDER else wrt].matrix())
        # nodal element-force sums at the clamp (and hinge node b)
        roots = m.root_nodes
        self._node = {"root": self._node_patterns(roots)}
        for tgt in ("u_struct", "x_struct0") + PROP_ORDER:
            self._declare_node("root_reaction", tgt, self._node["root"], rows6=True)
        self.declare_partials("root_reaction", "f_struct", rows=np.tile(np.arange(6), roots.size),
                              cols=(6 * roots[:, None] + np.arange(6)).ravel(), val=-1.0)
        rbm_rows = np.repeat(np.arange(2), 12)
        self.declare_partials("root_bending_moment", "u_struct", rows=rbm_rows,
                              cols=np.tile(m.dofs[self._root_e], 2))
        for key in BENDING_PROPS:
            self.declare_partials("root_bending_moment", key, rows=np.arange(2), cols=[self._root_e] * 2)
        self.declare_partials("root_bending_moment", "x_struct0", rows=np.repeat(np.arange(2), 6),
                              cols=np.tile(self._xcols[self._root_e], 2))
        if lay.hinge is not None:
            b = lay.hinge[1]
            self._node["hinge"] = self._node_patterns(b)
            for tgt in ("u_struct", "x_struct0") + PROP_ORDER[1:]:
                self._declare_node("hinge_moment", tgt, self._node["hinge"], rows6=False)
            self.declare_partials("hinge_moment", "f_struct", rows=np.zeros(3, int), cols=6 * b + 3 + np.arange(3))
            self.declare_partials("hinge_moment", "hinge_axis")

    def _node_patterns(self, node):
        """Elements/ends at ``node`` (one or several coincident nodes) and the sparse patterns of their
        nodal forces (6 rows)."""
        m = self.model
        ee, ends = np.nonzero(np.isin(m.elements, node))
        k, k6 = ee.size, np.arange(6)
        dofs, xcols = m.dofs[ee], self._xcols[ee]                      # (k, 12), (k, 6)
        pats = {
            "u_struct": SparsePattern(6, m.n_dof, None, np.broadcast_to(k6[None, :, None], (k, 6, 12)),
                                      np.broadcast_to(dofs[:, None, :], (k, 6, 12))),
            "props": SparsePattern(6, m.layout.n_elements, None, np.broadcast_to(k6, (k, 6)),
                                   np.broadcast_to(ee[:, None], (k, 6))),
            "x_struct0": SparsePattern(6, 3 * m.layout.n_nodes, None, np.broadcast_to(k6[None, :, None], (k, 6, 6)),
                                       np.broadcast_to(xcols[:, None, :], (k, 6, 6))),
        }
        return {"e": ee, "end": ends, "pat": pats}

    def _declare_node(self, of, wrt, node, rows6):
        pat = node["pat"]["props" if wrt in PROP_ORDER else wrt]
        if rows6:
            self.declare_partials(of, wrt, rows=pat.rows, cols=pat.cols)
        else:   # hinge moment: one row, the rotation rows 3..5 combined with h
            sel = pat.rows >= 3
            self.declare_partials(of, wrt, rows=np.zeros(np.unique(pat.cols[sel]).size, int),
                                  cols=np.unique(pat.cols[sel]))

    # ------------------------------------------------------------------------------------------
    def _setup_eval(self, inputs):
        props = {k: inputs[k] for k in PROP_ORDER}
        es = self.model.elements_for(inputs["x_struct0"], props)
        return props, es

    def compute(self, inputs, outputs):
        m = self.model
        props, es = self._setup_eval(inputs)
        u, f = inputs["u_struct"], inputs["f_struct"]
        loads = m.element_loads(es, u)
        outputs["element_loads"] = loads
        outputs["root_reaction"] = m.root_reaction(es, u, f)
        outputs["root_bending_moment"] = loads.reshape(-1)[self._rbm_idx]
        if m.hinge is not None:
            outputs["hinge_moment"] = m.hinge_moment(es, u, f, inputs["hinge_axis"])

    def compute_partials(self, inputs, partials):
        m = self.model
        props, es = self._setup_eval(inputs)
        u, f = inputs["u_struct"], inputs["f_struct"]
        ue = m.element_u(u)
        H = end_transfer(es.L)                                     # (ne, 12, 6)
        M = np.matmul(H, np.matmul(es.Kbb, es.B))                  # loads = M u_e
        partials["element_loads", "u_struct"] = self._csr["u_struct"].matrix(M)
        FB = es.end_loads_B(ue)
        dFB = es.dFB_dprops(FB)                                    # (7, ne, 6)
        dL = np.einsum("nij,pnj->pni", H, dFB)                     # (7, ne, 12)
        for p, key in enumerate(PROP_ORDER):
            partials["element_loads", key] = self._csr["props"].matrix(dL[p])
        def loads_and_forces(e):                                   # one complex-step pass for both
            FBc = e.end_loads_B(ue)
            return np.concatenate([matvec(end_transfer(e.L), FBc), rmatvec(e.B, FBc)], axis=1)
        both = m.element_cs_dx(inputs["x_struct0"], props, loads_and_forces)   # (ne, 24, 6)
        dLx, Fx = both[:, :12], both[:, 12:]
        partials["element_loads", "x_struct0"] = self._csr["x_struct0"].matrix(dLx)
        re = self._root_e
        blk = M[re, 6 * self._root_end + 4:6 * self._root_end + 6, :]
        partials["root_bending_moment", "u_struct"] = blk.ravel()
        for p, key in enumerate(PROP_ORDER):
            if key in BENDING_PROPS:
                partials["root_bending_moment", key] = dL[p, re, 6 * self._root_end + 4:6 * self._root_end + 6]
        partials["root_bending_moment", "x_struct0"] = dLx[re, 6 * self._root_end + 4:6 * self._root_end + 6, :].ravel()

        # nodal element forces K_e u_e at the clamp / hinge node
        dF = m.element_forces_dprops(es, u)                        # (7, ne, 12)
        Ke = es.Ke
        targets = [("root", "root_reaction")]
        if m.hinge is not None:
            targets.append(("hinge", "hinge_moment"))
            h, nrm = m.hinge_unit_axis(inputs["hinge_axis"])
        for tag, of in targets:
            node = self._node[tag]
            ee, ends = node["e"], node["end"]
            sl = [slice(6 * e_end, 6 * e_end + 6) for e_end in ends]
            raw_u = np.stack([Ke[e, s, :] for e, s in zip(ee, sl)])                 # (k, 6, 12)
            raw_p = [np.stack([dF[p, e, s] for e, s in zip(ee, sl)]) for p in range(7)]  # (k, 6)
            raw_x = np.stack([Fx[e, s, :] for e, s in zip(ee, sl)])                 # (k, 6, 6)
            vals = {"u_struct": node["pat"]["u_struct"].values(raw_u, None),
                    "x_struct0": node["pat"]["x_struct0"].values(raw_x, None)}
            for p, key in enumerate(PROP_ORDER):
                vals[key] = node["pat"]["props"].values(raw_p[p], None)
            for wrt, v in vals.items():
                pat = node["pat"]["props" if wrt in PROP_ORDER else wrt]
                if tag == "root":
                    partials[of, wrt] = v
                elif wrt == "A":
                    continue      # axial stiffness gives no nodal moment
                else:
                    sel = pat.rows >= 3
                    cols_u = np.unique(pat.cols[sel])
                    dense = np.zeros(cols_u.size)
                    np.add.at(dense, np.searchsorted(cols_u, pat.cols[sel]), -h[pat.rows[sel] - 3] * v[sel])
                    partials[of, wrt] = dense
            if tag == "hinge":
                b = m.hinge[1]
                partials[of, "f_struct"] = h
                r = f[6 * b + 3:6 * b + 6] - m.node_element_forces(es, u, b)[3:]
                partials[of, "hinge_axis"] = (r @ ((np.eye(3) - np.outer(h, h)) / nrm))[None, :]
