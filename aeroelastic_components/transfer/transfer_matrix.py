"""Interpolation matrix G between the beam line and the aerodynamic corner grids.

    u_aero.ravel() = G @ u_struct            (paper eq. 8,  Nastran {u_k} = [G_kg]{u_g})
    f_struct       = G.T @ f_aero.ravel()    (paper eq. 13, {F_g} = [G_kg]^T {F_k})

so the aerodynamic forces and the structural loads do the same virtual work (paper
eq. 11) by construction. G is a scipy.sparse CSR matrix of shape
(3 n_points, 6 n_nodes) in the layouts of ``aeroelastic_components.common.layout``.
Each aero surface is attached only to one beam segment: the one of the same name, or the one
``BeamLayout.splines`` maps it to (several lattice sections of a kinked surface onto one chain).

Two methods
-----------
``rigid_link``
    Each aero point P is projected on the segment's polyline (the element it is
    closest to, the projection clamped to the element's ends). The beam's
    translation t and small rotation r at the projection Q are interpolated
    LINEARLY between the element's two nodes, t(xi) = (1 - xi) t_a + xi t_b (same
    for r), and the point hangs on a rigid arm d = P - Q:  u_P = t + r x d.
``beam_spline``
    Nastran SPLINE2 (infinite beam spline; Rodden, Harder & Bellinger, MSC
    Aeroelastic User's Guide, spline theory; paper section 6). Per surface the spline
    axis e_s is the line through the segment's first and last node. The spline
    plane contains e_s and the free stream x (CAERO1 chords are streamwise), its
    chordwise axis is e_c = unit(x - (x.e_s) e_s) and its normal n = e_c x e_s.
    Out of the spline plane the spline is a beam along e_s with bending stiffness
    EI = 1 and torsion stiffness GJ = 1/DTOR, attached to the structural nodes
    (through rigid arms from each node to its projection on the axis) by springs
    of compliance DZ (deflection w = n.u), DTHX (slope dw/ds = e_c.r) and DTHY
    (twist phi = e_s.r); zero compliance = rigid attachment. Between the nodes
    the spline carries no load, so it is a cubic in bending (three-moment
    equations) and linear in torsion; beyond the end nodes (the "infinite" beam,
    unloaded) it is straight: w linear, phi constant. An aero point at station s
    and chordwise arm c from the axis moves out of the plane by
    w(s) - c phi(s). SPLINE2 ignores in-plane motion, so the in-plane (e_c, e_s)
    displacement of the point comes from the rigid link above, projected on the
    plane:  u_P = (I - n n^T) u_rigid_link + n (w(s) - c phi(s)).
    With DZ = DTHX = DTHY = 0 (default) the spline through deflections AND slopes
    is the cubic Hermite interpolant element by element: any cubic bending shape
    is reproduced exactly between the grid points and G stays local (sparse).
    With flexible attachments, or DTHX < 0 (slopes not attached: natural cubic
    spline through the deflections, MSC's convention), each point depends on all
    nodes of the segment and G is dense per surface.
Both methods reproduce rigid-body motion exactly.

Every function here is complex-safe in the coordinates (discrete choices such as
the element a point falls on use real parts only), so derivatives w.r.t. the
coordinates are exact complex-step derivatives (see ``transfer_derivatives``).
"""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from aeroelastic_components.common.layout import AeroLayout, BeamLayout
from aeroelastic_components.transfer.attachment_kernel import attachment_values, spline_frame_py

METHODS = ("rigid_link", "beam_spline")


@dataclass(frozen=True)
class BeamSplineOptions:
    """Attachment options of the infinite beam spline, as Nastran SPLINE2.

    Compliances are those of springs between the structural node and a spline beam
    of bending stiffness EI = 1 (so DZ has units m^3, DTHX and DTHY units m).

    dz   : linear attachment flexibility (>= 0; 0 = the spline passes through the deflections)
    dthx : slope attachment flexibility (rotation about the spline's chordwise x axis);
           0 = rigid, > 0 = spring, < 0 = slopes not attached (natural spline)
    dthy : twist attachment flexibility (rotation about the spline axis, >= 0)
    dtor : torsional flexibility ratio EI/GJ of the spline (> 0; only matters if dthy > 0)
    """
    dz: float = 0.0
    dthx: float = 0.0
    dthy: float = 0.0
    dtor: float = 1.0

    def __post_init__(self):
        for key in ("dz", "dthx", "dthy", "dtor"):
            if not np.isfinite(getattr(self, key)):
                raise ValueError(f"BeamSplineOptions: {key} must be finite, got {getattr(self, key)!r}")
        if self.dz < 0.0:
            raise ValueError(f"BeamSplineOptions: dz must be >= 0 (0 = rigid attachment), got {self.dz}")
        if self.dthy < 0.0:
            raise ValueError(f"BeamSplineOptions: dthy must be >= 0 (twists must be attached; a SPLINE2 with "
                             f"DTHY < 0 in its own CID: transfer.spline2.Spline2), got {self.dthy}")
        if self.dtor <= 0.0:
            raise ValueError(f"BeamSplineOptions: dtor = EI/GJ must be > 0, got {self.dtor}")

    @property
    def local_bending(self):
        """True when the bending spline is the element-wise Hermite interpolant (rigid w and slope)."""
        return self.dz == 0.0 and self.dthx == 0.0

    @property
    def local_torsion(self):
        return self.dthy == 0.0

    @property
    def local(self):
        return self.local_bending and self.local_torsion


# --------------------------------------------------------------------------- checks

def check_layouts(aero_layout, beam_layout):
    """Raise ValueError unless every aero surface has a beam segment: the one ``beam_layout.splines``
    maps it to, else the one of its own name; and every mapped surface exists."""
    if not isinstance(aero_layout, AeroLayout):
        raise ValueError(f"aero_layout must be an AeroLayout, got {type(aero_layout).__name__}")
    if not isinstance(beam_layout, BeamLayout):
        raise ValueError(f"beam_layout must be a BeamLayout, got {type(beam_layout).__name__}")
    mapped = dict(beam_layout.splines)
    for name in aero_layout.names:
        if mapped.get(name, name) not in beam_layout.names:
            raise ValueError(f"aero_layout: surface {name!r} has no beam segment of the same name in "
                             f"beam_layout (segments are {beam_layout.names}); each surface is splined "
                             f"to the segment of its own name or to the one beam_layout.splines maps it to")
    for name in mapped:
        if name not in aero_layout.names:
            raise ValueError(f"beam_layout.splines: surface {name!r} is not an aero surface (surfaces are "
                             f"{aero_layout.names}): a spline with no boxes")


def check_array(value, name, shape):
    """Return ``value`` as an array of ``shape`` or raise ValueError naming the input."""
    arr = np.asarray(value)
    if arr.shape != tuple(shape):
        raise ValueError(f"{name} must have shape {tuple(shape)}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def check_method(method):
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")


def check_coordinates(x_aero0, x_struct0, aero_layout, beam_layout):
    """Validate the layouts and both coordinate arrays; return them as arrays."""
    check_layouts(aero_layout, beam_layout)
    x_aero0 = check_array(x_aero0, "x_aero0", (aero_layout.n_points, 3))
    x_struct0 = check_array(x_struct0, "x_struct0", (beam_layout.n_nodes, 3))
    return x_aero0, x_struct0


# --------------------------------------------------------------------------- helpers

def _dot(a, b):
    """Complex-safe dot product over the last axis (no conjugation)."""
    return np.sum(a * b, axis=-1)


def _norm(a):
    """Complex-safe Euclidean norm over the last axis (analytic continuation)."""
    return np.sqrt(_dot(a, a))


@dataclass
class SegmentFrame:
    """Spline axis frame of one beam segment (all arrays possibly complex).

    x0 (3,) first node; e_s, e_c, n (3,) spline axis, chordwise axis, normal;
    s_nodes (N,) stations of the nodes along e_s measured from x0; exn (N, 3) e_k x n, the rigid
    arms from the nodes to their projections on the axis crossed with the normal
    (w_k = n.t_k + (e_k x n).r_k).
    """
    x0: np.ndarray
    e_s: np.ndarray
    e_c: np.ndarray
    n: np.ndarray
    s_nodes: np.ndarray
    exn: np.ndarray


def segment_frame(x_seg, name):
    """Spline axis frame of a segment with nodes ``x_seg`` (N, 3); checks the node spacing
    (values: attachment_kernel.spline_frame_py)."""
    length = _norm(x_seg[-1] - x_seg[0])
    if length.real <= 0.0:
        raise ValueError(f"x_struct0: the first and last node of segment {name!r} coincide")
    e_s0 = ((x_seg[-1, 0] - x_seg[0, 0]) / length).real
    if np.sqrt(max(1.0 - e_s0 * e_s0, 0.0)) < 1e-6:     # |x - (x.e_s) e_s|
        raise ValueError(f"x_struct0: segment {name!r} runs along the free stream (x); the spline "
                         f"plane (spline axis + x) is undefined")
    frame = SegmentFrame(*spline_frame_py(np.ascontiguousarray(x_seg)))
    ds = np.diff(frame.s_nodes.real)
    bad = np.nonzero(ds <= 1e-9 * length.real)[0]
    if bad.size:
        k = int(bad[0])
        raise ValueError(f"x_struct0: nodes {k} and {k + 1} of segment {name!r} (local numbering) "
                         f"coincide or do not advance along the segment axis; element lengths must be > 0")
    return frame


def _interval(s_p, s_nodes):
    """Index i of the interval [s_i, s_{i+1}] holding station s_p (clamped to the ends)."""
    i = np.searchsorted(s_nodes.real, s_p.real, side="right") - 1
    return np.clip(i, 0, len(s_nodes) - 2)


def projection_choice(p, x_seg, frame):
    """The element and the clamping of each aero point's projection on the segment's polyline.

    Parameters
    ----------
    p : (m, 3) aero points; x_seg : (N, 3) segment nodes; frame : SegmentFrame (all real: the
    choices of a complex-step evaluation are those of its real parts, so every pass follows the
    branch of the real point; ties, e.g. a point on a node, are broken the same way in every pass)

    Returns
    -------
    a : (m,) int, local index of the element's first node (element a -> a + 1), the one the
        point is closest to among the elements around its station on the spline axis
    low, high : (m,) bool, the projection clamped to the element's first / second node
    """
    n_el = len(x_seg) - 1
    i = _interval(_dot(p - frame.x0, frame.e_s), frame.s_nodes)
    cands = np.stack([np.clip(i - 1, 0, n_el - 1), i, np.clip(i + 1, 0, n_el - 1)], axis=1)
    xa = x_seg[cands]
    e = x_seg[cands + 1] - xa
    xi = _dot(p[:, None, :] - xa, e) / _dot(e, e)
    r = p[:, None, :] - (xa + np.clip(xi, 0.0, 1.0)[..., None] * e)
    best = np.argmin(_dot(r, r), axis=1)
    rows = np.arange(len(p))
    return cands[rows, best], (xi < 0.0)[rows, best], (xi > 1.0)[rows, best]


def _bending_stiffness(s_nodes):
    """Sparse stiffness (2N x 2N) of the spline beam (EI = 1), dofs [w_0, th_0, w_1, ...]."""
    n = len(s_nodes)
    h = np.diff(s_nodes)[:, None, None]
    k = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], dtype=float)
    # k_ij = EI / h^3 * k0_ij * h^(p_i + p_j), p = 0 for w, 1 for th
    p = np.array([0, 1, 0, 1])
    ke = k[None] * h ** (p[:, None] + p[None, :])[None] / h**3
    dofs = 2 * np.arange(n - 1)[:, None] + np.arange(4)[None, :]
    rows = np.broadcast_to(dofs[:, :, None], ke.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], ke.shape).ravel()
    return sp.csc_matrix((ke.ravel(), (rows, cols)), shape=(2 * n, 2 * n))


def _torsion_stiffness(s_nodes, gj):
    n = len(s_nodes)
    h = np.diff(s_nodes)
    ke = gj / h[:, None, None] * np.array([[1.0, -1.0], [-1.0, 1.0]])[None]
    dofs = np.arange(n - 1)[:, None] + np.arange(2)[None, :]
    rows = np.broadcast_to(dofs[:, :, None], ke.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], ke.shape).ravel()
    return sp.csc_matrix((ke.ravel(), (rows, cols)), shape=(n, n))


def _smoothing(k, compliance):
    """Spline dof values from attached values: q = S q_att, minimising the spline's strain
    energy 1/2 q^T K q + sum 1/2 (q_i - q_att_i)^2 / c_i (c_i = compliance; c_i = 0 rigid,
    c_i < 0 unattached). Returns S (n x n) dense."""
    n = k.shape[0]
    rigid = compliance == 0.0
    spring = compliance > 0.0
    free = ~rigid
    s = np.zeros((n, n), dtype=k.dtype)
    s[np.ix_(rigid, rigid)] = np.eye(int(rigid.sum()))
    if free.any():
        ks = np.where(spring, 1.0 / np.where(spring, compliance, 1.0), 0.0)
        fi, ri = np.nonzero(free)[0], np.nonzero(rigid)[0]
        k = k.tocsr()
        kff = (k[fi][:, fi] + sp.diags(ks[fi])).tocsc()
        rhs = np.zeros((int(free.sum()), n), dtype=k.dtype)
        rhs[:, spring] = np.diag(ks[free])[:, spring[free]]
        rhs[:, rigid] = -k[fi][:, ri].toarray()
        try:
            s[free] = spla.splu(kff).solve(rhs)
        except RuntimeError as exc:  # singular: no attachment restrains a rigid mode of the spline
            raise ValueError("BeamSplineOptions: the spline is singular for these attachment "
                             "flexibilities (attach the deflections or the twists)") from exc
    return s


# --------------------------------------------------------------------------- per surface

@dataclass(frozen=True)
class AttachmentChoice:
    """The discrete choices of one surface's points, made on the real coordinates (so that every
    complex-step pass follows the branch of the real geometry), and the COO structure they fix.

    a, low, high : (m,) element of the rigid link and its clamping (projection_choice)
    i, before, after : (m,) spline interval and the points beyond the end nodes
    rows, cols : COO of the rigid-link (or in-plane) part, then of the local spline part (if any)
    """
    a: np.ndarray
    low: np.ndarray
    high: np.ndarray
    i: np.ndarray
    before: np.ndarray
    after: np.ndarray
    rows: np.ndarray
    cols: np.ndarray


@dataclass
class SurfaceAttachment:
    """What one surface's rows of G depend on (local node numbering of its segment).

    rows, cols, vals : COO of the surface block (3 m x 6 N)
    depends : (m, k) int local nodes whose coordinates each point's rows depend on, or
              None when every point depends on every node of the segment (global spline)
    choice : the AttachmentChoice the block was built with
    """
    rows: np.ndarray
    cols: np.ndarray
    vals: np.ndarray
    depends: np.ndarray
    choice: AttachmentChoice


def attachment_choice(p, x_seg, name, method, spline_options, frame=None):
    """AttachmentChoice of the points p (m, 3) on the segment nodes x_seg (N, 3), from their real
    parts; frame: the SegmentFrame of the real nodes if already made (None: made here)."""
    pr, xr = p.real, x_seg.real
    if frame is None:
        frame = segment_frame(xr, name)                  # (checks the segment)
    a, low, high = projection_choice(pr, xr, frame)
    s_p = _dot(pr - frame.x0, frame.e_s)
    i = _interval(s_p, frame.s_nodes)
    m = len(p)
    point_row = 3 * np.arange(m)[:, None, None, None] + np.arange(3)[None, None, :, None]        # (m, 1, 3, 1)
    rows = [np.broadcast_to(point_row, (m, 2, 3, 6)).ravel()]
    cols = [np.broadcast_to(6 * (a[:, None, None, None] + np.arange(2)[None, :, None, None])
                            + np.arange(6)[None, None, None, :], (m, 2, 3, 6)).ravel()]
    if method != "rigid_link" and spline_options.local:   # out of the plane: (point, r) x (node i + k, dof)
        rows.append(np.broadcast_to(point_row.reshape(m, 3, 1, 1), (m, 3, 2, 6)).ravel())
        cols.append(np.broadcast_to(6 * (i[:, None, None, None] + np.arange(2)[None, None, :, None])
                                    + np.arange(6)[None, None, None, :], (m, 3, 2, 6)).ravel())
    return AttachmentChoice(a, low, high, i, s_p < frame.s_nodes[0], s_p > frame.s_nodes[-1],
                            np.concatenate(rows), np.concatenate(cols))


def surface_block(p, x_seg, name, method, spline_options, choice=None):
    """Block of G for one surface: aero points p (m, 3) on segment nodes x_seg (N, 3).

    choice : the AttachmentChoice (None: made here from the real parts); the values are computed
    by attachment_kernel.attachment_values in the coordinates' own dtype.
    Returns SurfaceAttachment (COO in local numbering: rows 3 m, cols 6 N).
    """
    dtype = np.result_type(p, x_seg)
    spline = method != "rigid_link"
    x_seg = np.ascontiguousarray(x_seg, dtype)
    frame = segment_frame(x_seg, name)
    c = choice if choice is not None else attachment_choice(
        p, x_seg, name, method, spline_options, None if np.iscomplexobj(x_seg) else frame)
    exn = frame.exn
    link, out, hb, ht, c_p = attachment_values(np.ascontiguousarray(p, dtype), x_seg, frame.x0, frame.e_s,
                                               frame.e_c, frame.n, frame.s_nodes, exn,
                                               c.a, c.low, c.high, c.i, c.before, c.after, spline)
    if not spline:
        return SurfaceAttachment(c.rows, c.cols, link.ravel(), np.stack([c.a, c.a + 1], axis=1), c)
    if spline_options.local:
        depends = np.stack([c.a, c.a + 1, c.i, c.i + 1, np.zeros_like(c.a), np.full_like(c.a, len(x_seg) - 1)], axis=1)
        return SurfaceAttachment(c.rows, c.cols, np.concatenate([link.ravel(), out.ravel()]), depends, c)
    r_out, c_out, v_out = _global_spline_coo(c.i, hb, ht, c_p, frame.n, frame.e_c, frame.e_s, exn,
                                             frame.s_nodes, spline_options)
    return SurfaceAttachment(np.concatenate([c.rows, r_out]), np.concatenate([c.cols, c_out]),
                             np.concatenate([link.ravel(), v_out]), None, c)


def _global_spline_coo(i, hb, ht, c_p, n, e_c, e_s, exn, s_nodes, spline_options):
    """COO of the out-of-plane rows of the spline with flexible attachments (DZ, DTHX, DTHY,
    DTOR > 0): the spline's dofs from all attached values through the smoothing matrices."""
    m, nn = len(i), len(s_nodes)
    pts = np.arange(m)
    wmat = sp.csr_matrix((hb.ravel(), (np.repeat(pts, 4), (2 * i[:, None] + np.arange(4)).ravel())),
                         shape=(m, 2 * nn))
    tmat = sp.csr_matrix(((-c_p[:, None] * ht).ravel(), (np.repeat(pts, 2), (i[:, None] + np.arange(2)).ravel())),
                         shape=(m, nn))
    k6 = 6 * np.arange(nn)[:, None]
    ab_rows = np.concatenate([np.repeat(2 * np.arange(nn), 6), np.repeat(2 * np.arange(nn) + 1, 3)])
    ab_cols = np.concatenate([(k6 + np.arange(6)).ravel(), (k6 + 3 + np.arange(3)).ravel()])
    ab_vals = np.concatenate([np.concatenate([np.broadcast_to(n, (nn, 3)), exn], 1).ravel(),
                              np.broadcast_to(e_c, (nn, 3)).ravel()])
    a_b = sp.csr_matrix((ab_vals, (ab_rows, ab_cols)), shape=(2 * nn, 6 * nn))
    a_t = sp.csr_matrix((np.broadcast_to(e_s, (nn, 3)).ravel(),
                         (np.repeat(np.arange(nn), 3), (k6 + 3 + np.arange(3)).ravel())), shape=(nn, 6 * nn))
    if not spline_options.local_bending:
        comp = np.empty(2 * nn)
        comp[0::2] = spline_options.dz
        comp[1::2] = spline_options.dthx
        a_b = sp.csr_matrix(_smoothing(_bending_stiffness(s_nodes), comp)) @ a_b
    if not spline_options.local_torsion:
        comp = np.full(nn, spline_options.dthy)
        a_t = sp.csr_matrix(_smoothing(_torsion_stiffness(s_nodes, 1.0 / spline_options.dtor), comp)) @ a_t
    g = (wmat @ a_b + tmat @ a_t).tocoo()      # out-of-plane displacement w(s) - c phi(s), (m, 6 N)
    r_out = (3 * g.row[:, None] + np.arange(3)[None, :]).ravel()
    c_out = np.repeat(g.col, 3)
    v_out = (g.data[:, None] * n[None, :]).ravel()
    return r_out, c_out, v_out


# --------------------------------------------------------------------------- whole model

def build_surface_blocks(x_aero0, x_struct0, aero_layout, beam_layout, method="rigid_link",
                         spline_options=BeamSplineOptions(), like=None):
    """Per-surface blocks of G (no checks); dict name -> SurfaceAttachment. like: blocks of the
    same real geometry, whose attachment choices are reused (complex-step passes)."""
    blocks = {}
    for surf in aero_layout.surfaces:
        seg = beam_layout.spline_segment(surf.name)
        blocks[surf.name] = surface_block(x_aero0[aero_layout.point_slice(surf.name)],
                                          x_struct0[seg.first_node:seg.last_node + 1],
                                          surf.name, method, spline_options,
                                          None if like is None else like[surf.name].choice)
    return blocks


def global_blocks(blocks, aero_layout, beam_layout):
    """Yield each surface block's rows, cols (global numbering of G, 3 n_points x 6 n_nodes) and vals."""
    for surf in aero_layout.surfaces:
        blk = blocks[surf.name]
        yield (blk.rows + 3 * aero_layout.point_slice(surf.name).start,
               blk.cols + 6 * beam_layout.spline_segment(surf.name).first_node, blk.vals)


def assemble(blocks, aero_layout, beam_layout):
    """Global CSR G (3 n_points, 6 n_nodes) from per-surface blocks."""
    rows, cols, vals = (np.concatenate(part) for part in zip(*global_blocks(blocks, aero_layout, beam_layout)))
    g = sp.coo_matrix((vals, (rows, cols)), shape=(3 * aero_layout.n_points, 6 * beam_layout.n_nodes)).tocsr()
    g.sum_duplicates()
    return g


def transfer_matrix(x_aero0, x_struct0, aero_layout, beam_layout, method="rigid_link",
                    spline_options=BeamSplineOptions()):
    """Interpolation matrix G with u_aero.ravel() = G @ u_struct and f_struct = G.T @ f_aero.ravel().

    Parameters
    ----------
    x_aero0 : (n_points, 3) jig aero corner points, m (may be complex for complex step)
    x_struct0 : (n_nodes, 3) jig beam nodes, m
    aero_layout : AeroLayout; beam_layout : BeamLayout (each surface -> segment of the same name)
    method : 'rigid_link' or 'beam_spline'
    spline_options : BeamSplineOptions (beam_spline only)

    Returns
    -------
    G : scipy.sparse.csr_matrix, shape (3 n_points, 6 n_nodes); rows point-major [x, y, z],
        columns node-major [ux, uy, uz, rx, ry, rz].
    """
    check_method(method)
    if not isinstance(spline_options, BeamSplineOptions):
        raise ValueError(f"spline_options must be a BeamSplineOptions, got {type(spline_options).__name__}")
    x_aero0, x_struct0 = check_coordinates(x_aero0, x_struct0, aero_layout, beam_layout)
    blocks = build_surface_blocks(x_aero0, x_struct0, aero_layout, beam_layout, method, spline_options)
    return assemble(blocks, aero_layout, beam_layout)


def displacement_transfer(g, u_struct, n_points):
    """u_aero (n_points, 3), m, from u_struct (6 n_nodes,) [m, rad]: u_aero.ravel() = G u_struct."""
    u = check_array(u_struct, "u_struct", (g.shape[1],))
    return (g @ u).reshape(n_points, 3)


def load_transfer(g, f_aero):
    """f_struct (6 n_nodes,) [N, N m] from aero nodal forces f_aero (n_points, 3), N: G^T f."""
    f = check_array(f_aero, "f_aero", (g.shape[0] // 3, 3))
    return g.T @ f.ravel()
