"""Beam line model: sparse assembly with a clamp and a fold hinge, static solve, internal loads.

System (square, sparse, linear in u; ``u_struct`` is the FULL (6 n_nodes,) node-major vector):

    R(u) = K_sys u - P f = Rop(h) (K u - f) + C(h) u = 0

K is the assembled element stiffness (global axes, 6 dof per node). The row operator Rop
and the constraint rows C implement (master-slave rows, no multipliers):

* each SPC dof d (``layout.spcs``; the clamp: the 6 dofs of one node): its row becomes  s * u_d = 0;
* each joint (a, b), coincident nodes, unit axis h (the fold hinge: positive rotation increases cant;
  its axis the input, the layout's BeamJoints their own axis and spring, or locked), as the hinge:
  - node a rows: (K u - f)_a + (K u - f)_b  (equilibrium of the joint as a whole; an SPC row of a
    stays s u = 0: the support reacts what b brings);
  - node b translation rows: s (u_b - u_a) = 0;
  - node b rotation rows: h [h . (K u - f)_b,rot + k_h alpha] + s h x (theta_b - theta_a) = 0
    with the fold rotation alpha = h . (theta_b - theta_a). The two parts are orthogonal, so this
    says h x dtheta = 0 (rigid except about h) and h . r_b + k_h alpha = 0 (spring). These are the
    equations of the null-space (reduced) system N^T (K + K_spring) N q = N^T f plus the
    constraints, so the solution equals the Lagrange-multiplier solution exactly.
  - locked hinge (k_h = inf): node b rotation rows s (h x dtheta + h (h . dtheta)) = 0, i.e. all
    6 dofs of b slaved to a: identical equations to the continuous beam.
* each rigid link (a, b) with arm r = x_b - x_a (RBE2, all six components): as a locked joint, and
  node a's moment rows gain r x (K u - f)_b,trans, node b's translation rows read s (u_b - u_a + [r]x theta_a) = 0.

s (``constraint_scale``, default E * 1 m) only scales rows; it does not change the solution.

Round-off: fine beam meshes are ill-conditioned (Euler-Bernoulli: cond ~ (span/h)^4). With the
wing-box shear areas the tip deflection of a 15 m frame matches the closed form to ~1e-9 (602),
~4e-8 (3011) and ~1e-5 (30 000 elements); the pure Euler limit (shear_area = inf) loses accuracy
much faster (~1e-5 at 602, ~1e-4 at 3011 elements; a textbook Euler element with banded
Cholesky does the same). ``factorize`` raises for a numerically singular matrix.
P = Rop(h) is the load mapping: a static solve is ``K_sys u = P f_struct``; a divergence eigenproblem with an
aerodynamic stiffness f_struct = q Q u reads (K_sys - q P Q) u = 0 (or use ``hinge_reduction`` N for
the symmetric form N^T K N q = N^T f).
"""
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from ..common.sparse_entries import unique_entries
from .beam_element import ElementSet, element_dofs, end_transfer, matvec, rmatvec
from .rigid_elements import rigid_body_modes
from .section import validate_section
from .sparse_lu import SparseLU

# the last geometry's complex-step ElementSets (BeamModel._perturbed_sets)
_PERTURBED_SETS = {}


def _skew(h):
    """[h]x such that [h]x w = h x w."""
    return np.array([[0.0 * h[0], -h[2], h[1]], [h[2], 0.0 * h[0], -h[0]], [-h[1], h[0], 0.0 * h[0]]])


def _bincount(index, weights, n):
    if np.iscomplexobj(weights):
        return (np.bincount(index, weights.real, minlength=n)
                + 1j * np.bincount(index, weights.imag, minlength=n))
    return np.bincount(index, weights, minlength=n)


class SparsePattern:
    """Fixed sparsity of Rop @ raw (+ extra entries), computed once; values by one bincount.

    raw entries (raw_rows, raw_cols) are expanded by the row operator entries
    (out_row, in_row, weight index); ``extra`` entries are added unchanged. Duplicates are
    summed. ``rows``/``cols`` are unique and sorted column-major (CSC order).
    """

    def __init__(self, n_rows, n_cols, rop, raw_rows, raw_cols, extra_rows=(), extra_cols=()):
        raw_rows = np.asarray(raw_rows, dtype=np.int64).ravel()
        raw_cols = np.asarray(raw_cols, dtype=np.int64).ravel()
        self.n_rows, self.n_cols, self.n_raw = n_rows, n_cols, raw_rows.size
        extra_rows = np.asarray(extra_rows, dtype=np.int64).ravel()
        extra_cols = np.asarray(extra_cols, dtype=np.int64).ravel()
        if rop is None:
            src_s, src_x, rows_x, w_x = np.arange(raw_rows.size), None, None, None
        else:
            r_out, r_in, r_w = rop
            # rows whose operator entry is the identity alone keep their entries; expand the others
            count = np.bincount(r_in, minlength=n_rows)
            ident = np.zeros(n_rows, dtype=bool)
            one = count[r_in] == 1
            ident[r_in[one & (r_out == r_in) & (r_w == 0)]] = True
            simple = ident[raw_rows]
            src_s = np.flatnonzero(simple)
            special = ~ident
            keep = special[r_in]
            r_out, r_in, r_w = r_out[keep], r_in[keep], r_w[keep]
            order = np.argsort(r_in, kind="stable")
            r_out, r_in, r_w = r_out[order], r_in[order], r_w[order]
            count = np.bincount(r_in, minlength=n_rows)
            start = np.concatenate([[0], np.cumsum(count)[:-1]])
            idx_x = np.flatnonzero(~simple)
            rep = count[raw_rows[idx_x]]
            src_x = np.repeat(idx_x, rep)
            offset = np.arange(src_x.size) - np.repeat(np.cumsum(rep) - rep, rep)
            pos = start[raw_rows[src_x]] + offset
            rows_x, w_x = r_out[pos], r_w[pos]
        # entries: the simple ones, the expanded ones, the extra ones (filled in place: no concatenations)
        n_s = src_s.size
        n_sx = n_s + (0 if src_x is None else src_x.size)
        n = n_sx + extra_rows.size
        self.src = np.empty(n, dtype=np.int64)
        self.src[:n_s] = src_s
        self.src[n_sx:] = self.n_raw + np.arange(extra_rows.size)
        out_r = np.empty(n, dtype=np.int64)
        np.take(raw_rows, src_s, out=out_r[:n_s])
        out_r[n_sx:] = extra_rows
        self.widx = np.zeros(n, dtype=np.int64)
        if src_x is not None:
            self.src[n_s:n_sx] = src_x
            out_r[n_s:n_sx] = rows_x
            self.widx[n_s:n_sx] = w_x
        cols = np.empty(n, dtype=np.int64)
        np.take(raw_cols, self.src[:n_sx], out=cols[:n_sx])
        cols[n_sx:] = extra_cols
        self.rows, self.cols, self.inverse = unique_entries(out_r, cols, n_rows, n_cols)
        self.nnz = self.rows.size
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(self.cols, minlength=n_cols))])
        self._unit_weight = not np.any(self.widx)

    def values(self, raw_vals, wvec, extra_vals=()):
        """Summed values (nnz,) in the order of ``rows``/``cols``."""
        allv = np.concatenate([np.ravel(raw_vals), np.ravel(np.asarray(extra_vals))])
        w = allv[self.src]
        if not self._unit_weight:
            w = w * np.asarray(wvec)[self.widx]
        return _bincount(self.inverse, w, self.nnz)

    def csc(self, vals):
        return sp.csc_matrix((vals, self.rows, self.indptr), shape=(self.n_rows, self.n_cols))


class BeamModel:
    """Sparse 3D Timoshenko beam model of a ``BeamLayout``: segments, SPCs, fold hinge and joints.

    Parameters
    ----------
    layout : BeamLayout
    material : Material
    hinge_stiffness : float
        Fold spring k_h, N m/rad (> 0; np.inf = locked). Ignored without ``layout.hinge``.
    orientation : array (3,) or (n_elem, 3)
        CBEAM orientation vector v per element, global axes (default +x, chordwise aft).
    constraint_scale : float or None
        Row scale s of the constraint rows (default E * 1 m); does not change u.
    """

    def __init__(self, layout, material, hinge_stiffness=np.inf, orientation=(1.0, 0.0, 0.0),
                 constraint_scale=None):
        self.layout = layout
        self.material = material
        ne, nn = layout.n_elements, layout.n_nodes
        if ne < 1:
            raise ValueError("layout: the beam needs at least one element")
        kh = float(hinge_stiffness)
        if not (kh > 0):
            raise ValueError(f"hinge_stiffness must be > 0 N*m/rad (np.inf = locked), got {hinge_stiffness!r}")
        self.hinge_stiffness = kh
        self.locked = not np.isfinite(kh)
        v = np.asarray(orientation, dtype=float)
        v = np.broadcast_to(v, (ne, 3)) if v.shape == (3,) else v
        if v.shape != (ne, 3) or not np.all(np.isfinite(v)):
            raise ValueError(f"orientation must be a finite (3,) or ({ne}, 3) array, got shape {np.shape(orientation)}")
        self.orientation = np.array(v)
        self.scale = float(material.E) if constraint_scale is None else float(constraint_scale)
        self.n_dof = 6 * nn
        self.elements = layout.elements
        self.dofs = element_dofs(self.elements)

        # ---- row operator Rop and constraint entries ------------------------------------------
        # supports: the rows of each SPC dof become s u_d = 0
        spc = layout.spc_dofs
        is_spc = np.zeros(self.n_dof, dtype=bool)
        is_spc[spc] = True
        keep = ~is_spc
        r_out, r_in, r_w = [], [], []
        e_rows, e_cols = [list(spc)], [list(spc)]
        self.hinge = layout.hinge
        # joints (a, b, unit axis or None, stiffness): the fold hinge first (axis: the input), then the
        # layout's BeamJoints (fixed axes); each spring joint's h h^T has its 9 weights after the first
        self.joints = ([] if self.hinge is None else [(*self.hinge, None, kh)]) + \
            [(j.node_a, j.node_b, None if j.locked else np.asarray(j.axis), j.stiffness) for j in layout.joints] + \
            [(lk.independent, lk.dependent, None, np.inf) for lk in layout.links]
        n_coincident = len(self.joints) - len(layout.links)
        self.links = [(lk.independent, lk.dependent) for lk in layout.links]
        link_rows, link_cols = [], []             # the arm terms: rows a-rot <- b-trans (weights) and b-trans x a-rot
        self._fixed_springs = []                       # (weight block, unit axis) of the BeamJoint springs
        for k, (a, b, h_fixed, k_j) in enumerate(self.joints):
            at, ar = 6 * a + np.arange(3), 6 * a + 3 + np.arange(3)
            bt, br = 6 * b + np.arange(3), 6 * b + 3 + np.arange(3)
            if k == 0 and self.hinge is not None:
                self.hinge_dofs = (at, ar, bt, br)
                w0 = 1
            elif np.isfinite(k_j):
                w0 = 1 + 9 * (len(self._fixed_springs) + (self.hinge is not None))
                self._fixed_springs.append((w0, h_fixed))
            keep[6 * b:6 * b + 6] = False
            # the joint's equilibrium: node b's rows added to node a's (not to a's SPC rows: the reaction)
            to_a = ~is_spc[np.concatenate([at, ar])]
            r_out += list(np.concatenate([at, ar])[to_a])
            r_in += list(np.concatenate([bt, br])[to_a])
            r_w += [0] * int(to_a.sum())
            if np.isfinite(k_j):
                for i in range(3):
                    for m in range(3):
                        r_out.append(br[i]); r_in.append(br[m]); r_w.append(w0 + 3 * i + m)
            if k >= n_coincident:                  # a rigid link: a's moment rows gain r x (K u - f)_b,trans
                w0 = 1 + 9 * (len(self._fixed_springs) + (self.hinge is not None) + k - n_coincident)
                for i in range(3):
                    for m in range(3):
                        if not is_spc[ar[i]]:
                            r_out.append(ar[i]); r_in.append(bt[m]); r_w.append(w0 + 3 * i + m)
                link_rows.append(np.repeat(bt, 3)); link_cols.append(np.tile(ar, 3))
            # constraint entries: b-trans (diag, -a), b-rot 3x3 (b, -a)
            e_rows += [list(bt), list(bt)]
            e_cols += [list(bt), list(at)]
            ii, kk = np.meshgrid(np.arange(3), np.arange(3), indexing="ij")
            e_rows += [list(br[ii].ravel()), list(br[ii].ravel())]
            e_cols += [list(br[kk].ravel()), list(ar[kk].ravel())]
        idx = np.flatnonzero(keep)
        r_out = np.concatenate([idx, np.array(r_out, dtype=np.int64)])
        r_in = np.concatenate([idx, np.array(r_in, dtype=np.int64)])
        r_w = np.concatenate([np.zeros(idx.size, dtype=np.int64), np.array(r_w, dtype=np.int64)])
        self.rop = (r_out.astype(np.int64), r_in.astype(np.int64), r_w.astype(np.int64))
        # the rigid links' constraint rows s (u_b - u_a + [r]x theta_a) = 0: their [r]x entries last
        e_rows += link_rows
        e_cols += link_cols
        self.extra_rows = np.concatenate([np.asarray(x, dtype=np.int64) for x in e_rows])
        self.extra_cols = np.concatenate([np.asarray(x, dtype=np.int64) for x in e_cols])
        self._restraint_key = None
        self._check_connectivity()

        self._pattern_K = self._pattern_P = self._pattern_raw = None

    @property
    def pattern_K(self):
        """Sparsity of K_sys (built on first use, once per layout)."""
        if self._pattern_K is None:
            rows12 = np.repeat(self.dofs, 12, axis=1)     # (ne, 144) row dof of Ke[i, j]
            cols12 = np.tile(self.dofs, (1, 12))          # (ne, 144) col dof
            self._pattern_K = SparsePattern(self.n_dof, self.n_dof, self.rop, rows12, cols12,
                                            self.extra_rows, self.extra_cols)
        return self._pattern_K

    @property
    def pattern_P(self):
        """Sparsity of the load mapping P."""
        if self._pattern_P is None:
            self._pattern_P = SparsePattern(self.n_dof, self.n_dof, self.rop, np.arange(self.n_dof),
                                            np.arange(self.n_dof))
        return self._pattern_P

    # ------------------------------------------------------------------------------------------
    def _check_connectivity(self):
        lay = self.layout
        pairs = np.concatenate([self.elements, np.array([(a, b) for a, b, *_ in self.joints], dtype=int).reshape(-1, 2)])
        g = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(lay.n_nodes,) * 2)
        _, label = connected_components(g, directed=False)
        self._component = label
        held = np.unique(label[[c.node for c in lay.spcs]])
        loose = np.flatnonzero(~np.isin(label, held))
        if loose.size:
            raise ValueError(f"layout: node(s) {loose[:10].tolist()} are not connected to the clamp node "
                             f"{lay.clamp} (or another SPC node) by elements or joints: the structure would be "
                             f"singular (missing clamp / free-floating part)")

    def check_restraint(self, x):
        """ValueError (a mechanism) unless the SPCs of each connected part remove its six rigid-body modes,
        checked on the real parts of the nodes x (n_nodes, 3) before any factorisation."""
        x = np.real(np.asarray(x)).reshape(-1, 3)
        key = x.tobytes()
        if self.layout.is_line or key == self._restraint_key:
            return
        spc = self.layout.spc_dofs
        for part in np.unique(self._component):
            nodes = np.flatnonzero(self._component == part)
            ref = x[nodes].mean(axis=0)
            size = max(float(np.max(np.abs(x[nodes] - ref))), 1e-12)
            D = rigid_body_modes(x, ref, size)
            rows = spc[np.isin(spc // 6, nodes)]
            sv = np.linalg.svd(D[rows], compute_uv=False) if rows.size else np.zeros(0)
            rank = int(np.sum(sv > 1e-8 * max(sv[0] if sv.size else 1.0, 1.0)))
            if rank < 6:
                raise ValueError(f"layout: the spcs {[(c.node, c.components) for c in self.layout.spcs if c.node in nodes]} "
                                 f"leave {6 - rank} rigid-body mode(s) of the part with nodes {nodes[:5].tolist()}... "
                                 f"free: a mechanism (add SPC components)")
        self._restraint_key = key

    def hinge_unit_axis(self, hinge_axis):
        """Validate the hinge axis (3,) and return it normalised and its norm."""
        if self.hinge is None:
            return None, None
        if hinge_axis is None:
            raise ValueError("hinge_axis: required (3,) unit vector when the layout has a hinge")
        h = np.asarray(hinge_axis).reshape(-1)
        if h.shape != (3,) or not np.all(np.isfinite(np.real(h))):
            raise ValueError(f"hinge_axis must be a finite 3-vector, got {hinge_axis!r}")
        nrm = np.sqrt(np.sum(h * h))
        if not np.real(nrm) > 1e-12:
            raise ValueError(f"hinge_axis must be non-zero, got {hinge_axis!r}")
        return h / nrm, nrm

    def elements_for(self, x_struct0, section, check=True):
        """Validated ``ElementSet`` for jig nodes x_struct0 (n_nodes, 3) m and a section dict/BeamSection."""
        x = np.asarray(x_struct0).reshape(-1, 3) if np.size(x_struct0) == self.n_dof // 2 else None
        if x is None or x.shape != (self.layout.n_nodes, 3):
            raise ValueError(f"x_struct0 must have shape ({self.layout.n_nodes}, 3), got {np.shape(x_struct0)}")
        if np.any(~np.isfinite(np.real(x))):
            raise ValueError("x_struct0 contains NaN or inf")
        props = section.as_dict() if hasattr(section, "as_dict") else section
        props = validate_section(self.layout.n_elements, **props) if check else props
        if check:
            scale = max(np.max(np.abs(np.real(x))), 1.0)
            for a, b, *_ in self.joints[:len(self.joints) - len(self.links)]:
                gap = np.linalg.norm(np.real(x[a] - x[b]))
                if gap > 1e-9 * scale:
                    kind = "hinge" if self.hinge is not None and (a, b) == tuple(self.hinge) else "joint"
                    raise ValueError(f"x_struct0: {kind} nodes {a} and {b} must coincide, they are {gap:.3g} m apart")
            self.check_restraint(x)
        els = self.elements
        return ElementSet(x[els[:, 0]], x[els[:, 1]], self.orientation, self.material.E,
                          self.material.G, props, check=check)

    def link_arms(self, x_struct0):
        """Arms r = x_b - x_a (n_links, 3) of the rigid links, m (the nodes' own dtype)."""
        if not self.links:
            return np.zeros((0, 3))
        x = np.asarray(x_struct0).reshape(-1, 3)
        a, b = np.array(self.links).T
        return x[b] - x[a]

    def weights(self, h, arms=()):
        """Row-operator weights [1, h_i h_k (i, k = 0..2), then h_i h_k of each BeamJoint spring, then
        [r]x of each rigid link's arm (``arms`` (n_links, 3))]."""
        parts = [np.ones(1, dtype=float if h is None else h.dtype)]
        if h is not None:
            parts.append(np.outer(h, h).ravel())
        parts += [np.outer(hj, hj).ravel() for _, hj in self._fixed_springs]
        parts += [_skew(r).ravel() for r in arms]
        return np.concatenate(parts)

    def constraint_values(self, h, arms=()):
        """Values of the constraint entries in the order of ``extra_rows``/``extra_cols``."""
        s = self.scale
        vals = [np.full(self.layout.spc_dofs.size, s)]
        for k, (_, _, h_fixed, k_j) in enumerate(self.joints):
            hj = h if (k == 0 and self.hinge is not None) else h_fixed
            vals += [np.full(3, s), np.full(3, -s)]
            if hj is None:                         # a locked BeamJoint: all six dofs of b slaved to a
                M = s * np.eye(3)
            else:
                kappa = s if not np.isfinite(k_j) else k_j
                M = s * _skew(hj) + kappa * np.outer(hj, hj)
            vals += [M.ravel(), -M.ravel()]
        vals += [s * _skew(r).ravel() for r in arms]
        return np.concatenate([np.asarray(v) for v in vals])

    def residual_dh(self, u_struct, f_struct, elements, hinge_axis):
        """d R / d hinge_axis (3, 3): rows = node b rotation rows, columns = the (unnormalised) input axis.

        R_b,rot = h (h . r) [finite k_h only] + s h x dtheta + kappa h (h . dtheta), r = (K u - f)_b,rot,
        kappa = k_h (finite) or s (locked); chained with h = h_in / |h_in|.
        """
        h, nrm = self.hinge_unit_axis(hinge_axis)
        a, b = self.hinge
        u = np.asarray(u_struct).reshape(-1)
        dth = u[6 * b + 3:6 * b + 6] - u[6 * a + 3:6 * a + 6]
        s = self.scale
        kappa = s if self.locked else self.hinge_stiffness
        d = -s * _skew(dth) + kappa * (np.dot(h, dth) * np.eye(3) + np.outer(h, dth))
        if not self.locked:
            r = self.node_element_forces(elements, u, b)[3:] - np.asarray(f_struct)[6 * b + 3:6 * b + 6]
            d = d + np.dot(h, r) * np.eye(3) + np.outer(h, r)
        return d @ ((np.eye(3) - np.outer(h, h)) / nrm)

    # ------------------------------------------------------------------------------------------
    def system_matrix(self, x_struct0, section, hinge_axis=None, elements=None):
        """System matrix and load mapping of R(u) = K_sys u - P f_struct.

        Parameters
        ----------
        x_struct0 : (n_nodes, 3) jig nodes, m
        section : BeamSection or dict of PBEAM arrays (n_elem,)
        hinge_axis : (3,) global hinge axis (needed when the layout has a hinge; normalised here)

        Returns
        -------
        K_sys : scipy.sparse.csc_matrix (6 n_nodes, 6 n_nodes), square, nonsingular
        P : scipy.sparse.csc_matrix (6 n_nodes, 6 n_nodes), load mapping
        """
        _, w, kvals = self.system_values(x_struct0, section, hinge_axis, elements)
        return self.matrices(kvals, w)

    def system_values(self, x_struct0, section, hinge_axis=None, elements=None):
        """What system_matrix is built from: the ElementSet, the row-operator weights w (10,) and
        the values of K_sys on pattern_K (pattern order)."""
        h, _ = self.hinge_unit_axis(hinge_axis)
        es = self.elements_for(x_struct0, section) if elements is None else elements
        arms = self.link_arms(x_struct0)
        w = self.weights(h, arms)
        return es, w, self.pattern_K.values(es.Ke, w, self.constraint_values(h, arms))

    def matrices(self, kvals, w):
        """K_sys and P (CSC) from system_values' K_sys values and weights."""
        return self.pattern_K.csc(kvals), self.pattern_P.csc(self.pattern_P.values(np.ones(self.n_dof), w))

    def factorize(self, K_sys):
        """splu of K_sys as a SparseLU (SuperLU's own solves, K x = b and K^T x = b); ValueError
        if singular."""
        try:
            lu = spla.splu(K_sys.tocsc())
        except RuntimeError as err:
            raise ValueError(f"BeamModel: the structural system matrix is singular ({err}); check the clamp, "
                             f"section properties and hinge") from err
        d = np.abs(lu.U.diagonal())
        if not np.all(np.isfinite(d)) or d.min() <= 1e-13 * d.max():
            raise ValueError("BeamModel: the structural system matrix is singular or numerically singular "
                             f"(|U_ii| min/max = {d.min():.3g}/{d.max():.3g}); check clamp, sections and hinge")
        return SparseLU(lu, real_factors=not np.iscomplexobj(K_sys.data))

    def solve(self, x_struct0, section, f_struct, hinge_axis=None):
        """Static displacements u_struct (6 n_nodes,) for nodal loads f_struct (6 n_nodes,) N and N*m."""
        f = np.asarray(f_struct, dtype=float).reshape(-1)
        if f.shape != (self.n_dof,) or not np.all(np.isfinite(f)):
            raise ValueError(f"f_struct must be a finite array of shape ({self.n_dof},)")
        K, P = self.system_matrix(x_struct0, section, hinge_axis)
        u = self.factorize(K).solve(P @ f)
        if not np.all(np.isfinite(u)):
            raise ValueError("BeamModel: solve produced non-finite displacements (singular structure)")
        return u

    def stiffness_matrix(self, x_struct0, section, hinge_axis=None, include_spring=True):
        """Unconstrained assembled stiffness K (+ each spring joint's k g g^T, g^T u = h . (theta_b - theta_a);
        ``include_spring`` False: the fold hinge's left out) as CSC (free model)."""
        es = self.elements_for(x_struct0, section)
        if self._pattern_raw is None:
            self._pattern_raw = SparsePattern(self.n_dof, self.n_dof, None, np.repeat(self.dofs, 12, axis=1),
                                              np.tile(self.dofs, (1, 12)))
        K = self._pattern_raw.csc(self._pattern_raw.values(es.Ke, None))
        for k, (a, b, h_fixed, k_j) in enumerate(self.joints):
            is_hinge = k == 0 and self.hinge is not None
            if not np.isfinite(k_j) or (is_hinge and not include_spring):
                continue
            h = self.hinge_unit_axis(hinge_axis)[0] if is_hinge else h_fixed
            g = np.zeros(self.n_dof, dtype=np.result_type(h, float))
            g[6 * b + 3:6 * b + 6] = h
            g[6 * a + 3:6 * a + 6] = -h
            gs = sp.csc_matrix(g[:, None])
            K = (K + k_j * (gs @ gs.T)).tocsc()
        return K

    def hinge_reduction(self, hinge_axis=None, clamped=True):
        """N (6 n_nodes, n_q): u = N q, q = independent dofs (+ fold rotation alpha if the spring is finite).

        N^T K N (K from ``stiffness_matrix``) is the symmetric reduced stiffness; ``clamped``
        drops the clamp dofs from q.
        """
        self._require_line("hinge_reduction")
        h, _ = self.hinge_unit_axis(hinge_axis)
        free = np.ones(self.n_dof, dtype=bool)
        if clamped:
            free[6 * self.layout.clamp:6 * self.layout.clamp + 6] = False
        if self.hinge is not None:
            free[6 * self.hinge[1]:6 * self.hinge[1] + 6] = False
        q_of = -np.ones(self.n_dof, dtype=np.int64)
        q_of[free] = np.arange(free.sum())
        rows, cols, vals = list(np.flatnonzero(free)), list(q_of[free]), [1.0] * int(free.sum())
        n_q = int(free.sum())
        if self.hinge is not None:
            at, ar, bt, br = self.hinge_dofs
            rows += list(bt) + list(br)
            cols += list(q_of[at]) + list(q_of[ar])
            vals += [1.0] * 6
            if not self.locked:
                rows += list(br); cols += [n_q] * 3; vals += list(h)
                n_q += 1
        return sp.csc_matrix((vals, (rows, cols)), shape=(self.n_dof, n_q))

    def _require_line(self, what):
        if not self.layout.is_line:
            raise ValueError(f"BeamModel.{what}: only for the line layout (one clamp, at most the fold hinge); "
                             f"this layout has joints {[j.name for j in self.layout.joints]} and spcs "
                             f"{[(c.node, c.components) for c in self.layout.spcs]}")

    # ------------------------------------------------------------------------------------------
    def element_u(self, u_struct):
        """Element dof vectors (n_elem, 12) from u_struct (6 n_nodes,)."""
        return np.asarray(u_struct).reshape(-1)[self.dofs]

    def element_loads(self, es, u_struct):
        """Internal resultants (n_elem, 2, 6) at ends A, B in element axes [N, Vy, Vz, T, My, Mz], N and N*m.

        Sign: resultant exerted on the element part towards node A by the part towards node B
        (so N > 0 is tension, and for a cantilever root A the end-A moments are the root moments).
        """
        FB = es.end_loads_B(self.element_u(u_struct))
        return matvec(end_transfer(es.L), FB).reshape(-1, 2, 6)

    def node_element_forces(self, es, u_struct, node):
        """Sum over the elements at ``node`` (an index, or several coincident ones) of K_e u_e there (6,),
        global axes: N and N*m."""
        ue = self.element_u(u_struct)
        out = np.zeros(6, dtype=np.result_type(ue, es.Ke))
        for end in (0, 1):
            ks = np.flatnonzero(np.isin(self.elements[:, end], node))
            if ks.size:
                out = out + np.einsum("kij,kj->i", es.Ke[ks, 6 * end:6 * end + 6, :], ue[ks])
        return out

    @property
    def root_nodes(self):
        """The clamp node and the nodes joined to it (node_b of its joints: coincident, one support)."""
        c = self.layout.clamp
        if any(a == c for a, _ in self.links):
            raise ValueError(f"layout: a rigid link hangs on the clamp node {c}: its root_reaction would need the "
                             f"link's arm (not supported; hang it on a node next to the clamp)")
        return np.array([c] + [b for a, b, *_ in self.joints if a == c], dtype=np.int64)

    def root_reaction(self, es, u_struct, f_struct):
        """Support reaction on the structure at the clamp (6,) global [Fx, Fy, Fz, Mx, My, Mz] (with the
        parts joined to the clamp node: the sum over ``root_nodes``)."""
        f = np.asarray(f_struct).reshape(-1, 6)[self.root_nodes].sum(axis=0)
        return self.node_element_forces(es, u_struct, self.root_nodes) - f

    def hinge_moment(self, es, u_struct, f_struct, hinge_axis):
        """Moment about the hinge axis carried by the fold spring/actuator, N*m.

        M_h = h . (f_b,rot - (K_e u)_b,rot): the moment of the outboard part's loads about the
        hinge axis that the joint must react; positive when the loads tend to increase cant
        (then the spring deflects by alpha = M_h / k_h > 0).
        """
        h, _ = self.hinge_unit_axis(hinge_axis)
        b = self.hinge[1]
        r = np.asarray(f_struct)[6 * b + 3:6 * b + 6] - self.node_element_forces(es, u_struct, b)[3:]
        return np.dot(h, r)

    # ---- derivative helpers (element level) -----------------------------------------------------
    def element_forces(self, es, u_struct):
        """Global element nodal forces K_e u_e (n_elem, 12)."""
        return rmatvec(es.B, es.end_loads_B(self.element_u(u_struct)))

    def element_forces_dprops(self, es, u_struct):
        """d(K_e u_e)/d prop_e (7, n_elem, 12) at fixed u, props in PROP_ORDER (analytic: -B^T K df K B u)."""
        dFB = es.dFB_dprops(es.end_loads_B(self.element_u(u_struct)))
        return np.einsum("nji,pnj->pni", es.B, dFB)

    def element_cs_dx(self, x_struct0, section, fn, step=1e-30):
        """Element-level complex step of fn(ElementSet) (n_elem, m) w.r.t. the element's node coordinates.

        Each element is perturbed at its own end coordinate only (all elements at once), so the
        result is exact to machine precision. An element depends on its ends through d = xB - xA
        alone (length and axes; the orientation vector is fixed), so d/dxA = -d/dxB: 3 passes, not 6
        (a complex perturbation of xA is the conjugate one of xB, so the sign flip is exact).
        Returns (n_elem, m, 6): columns [xA, yA, zA, xB, yB, zB].
        """
        x = np.asarray(x_struct0, dtype=float).reshape(-1, 3)
        props = section.as_dict() if hasattr(section, "as_dict") else section
        d_b = np.stack([np.imag(fn(es)) / step for es in self._perturbed_sets(x, props, step)], axis=-1)
        return np.concatenate([-d_b, d_b], axis=-1)

    def _perturbed_sets(self, x, props, step):
        """The three complex-step ElementSets of element_cs_dx (end B x, y, z), the last geometry's
        kept for every BeamModel of the same beam: the beam solver and the internal loads linearise
        at the same nodes and sections (3 complex sets per geometry: only the last one is worth keeping)."""
        key = (self.elements.tobytes(), self.orientation.tobytes(), float(self.material.E),
               float(self.material.G), x.tobytes(), step,
               tuple((k, str(np.asarray(props[k]).dtype), np.asarray(props[k]).tobytes()) for k in sorted(props)))
        if _PERTURBED_SETS.get("key") != key:
            els = self.elements
            xA, xB = x[els[:, 0]].astype(complex), x[els[:, 1]].astype(complex)
            sets = []
            for c in range(3):
                pB = xB.copy()
                pB[:, c] += 1j * step
                sets.append(ElementSet(xA, pB, self.orientation, self.material.E, self.material.G, props,
                                       check=False))
            _PERTURBED_SETS.clear()
            _PERTURBED_SETS.update(key=key, sets=sets)
        return _PERTURBED_SETS["sets"]
