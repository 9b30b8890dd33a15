"""Kernel-level vortex lattice (no OpenMDAO): checks, AIC, normalwash, loads operators.

This is the doublet-lattice method at zero reduced frequency on Nastran CAERO1-like boxes
(see box_geometry.py and vortex_kernels.py for the conventions). All quantities are per
unit free-stream speed: circulation Gamma / V in m, normalwash w / V dimensionless.

Linear (Nastran SOL 144) operators, at unit dynamic pressure, in Nastran's point-set
notation (j = control points, k = force points = boxes, g = aero corner points, flat
(3 n_points,) node-major [x, y, z]):

    A_jj Gamma = w0 + D_jk u_aero,        f_aero = q G_kg^T Gamma
    A_jj  = aic_matrix(...)                          (n_boxes, n_boxes), dense
    w0    = -V_hat(alpha) . n(x0)                     (n_boxes,)
    D_jk  = -V_hat(alpha)^T dn/dx (x0)                (n_boxes, 3 n_points), sparse (12 per row)
    G     = nodal_force_matrix(...)                   (3 n_points, n_boxes), sparse (12 per col)

so the aero stiffness seen by the structure is q G A^-1 D (the divergence eigenproblem).
"""
import numpy as np
import scipy.linalg
import scipy.sparse as sp
from scipy.spatial import cKDTree
from numba import njit, prange

from .box_geometry import (box_corner_indices, box_geometry, normal_jacobian, WEIGHTS_F, _cross, _dot)
from . import vortex_kernels as vk
from . import trailing_leg_kernels as tk
from . import kutta_joukowski_loads as kj
from .trailing_legs import trailing_nodes, node_weights, wake_direction, stretched_direction, check_lattice_options

MACH_MAX = 0.95


def check_mach(mach):
    """Return sigma = 1 / sqrt(1 - M^2); ValueError unless 0 <= mach < 0.95."""
    m = float(np.real(np.asarray(mach).ravel()[0]))
    if not np.isfinite(m) or m < 0.0 or m >= MACH_MAX:
        raise ValueError(f"mach must be in [0, {MACH_MAX}) for the Prandtl-Glauert (Goethert) vortex "
                         f"lattice (linearised subsonic flow), got {m!r}")
    return 1.0 / np.sqrt(1.0 - m * m)


def dsigma_dmach(mach):
    m = float(np.real(np.asarray(mach).ravel()[0]))
    return m / (1.0 - m * m) ** 1.5


def check_finite(name, value):
    v = np.asarray(value)
    if not np.all(np.isfinite(np.real(v))):
        raise ValueError(f"{name} contains NaN or inf values")


def freestream_direction(alpha_deg):
    """Unit free stream in body axes V_hat = (cos a, 0, sin a) and its derivative d/d alpha (per deg)."""
    a = alpha_deg * (np.pi / 180.0)
    v = np.array([np.cos(a), 0.0 * a, np.sin(a)])
    dv = np.array([-np.sin(a), 0.0 * a, np.cos(a)]) * (np.pi / 180.0)
    return v, dv


@njit(cache=True, parallel=True)
def _count_crossings(seg_a, seg_b, tri0, tri1, tri2, tol):
    """Number of segments that cross a triangle's interior (Moller-Trumbore), per segment."""
    ns = seg_a.shape[0]
    nt = tri0.shape[0]
    hits = np.zeros(ns, dtype=np.int64)
    for s in prange(ns):
        ox, oy, oz = seg_a[s, 0], seg_a[s, 1], seg_a[s, 2]
        dx, dy, dz = seg_b[s, 0] - ox, seg_b[s, 1] - oy, seg_b[s, 2] - oz
        for t in range(nt):
            e1x, e1y, e1z = tri1[t, 0] - tri0[t, 0], tri1[t, 1] - tri0[t, 1], tri1[t, 2] - tri0[t, 2]
            e2x, e2y, e2z = tri2[t, 0] - tri0[t, 0], tri2[t, 1] - tri0[t, 1], tri2[t, 2] - tri0[t, 2]
            px, py, pz = dy * e2z - dz * e2y, dz * e2x - dx * e2z, dx * e2y - dy * e2x
            det = e1x * px + e1y * py + e1z * pz
            scale = np.sqrt((e1x * e1x + e1y * e1y + e1z * e1z) * (px * px + py * py + pz * pz))
            if abs(det) <= 1e-9 * scale or scale == 0.0:
                continue
            tx, ty, tz = ox - tri0[t, 0], oy - tri0[t, 1], oz - tri0[t, 2]
            u = (tx * px + ty * py + tz * pz) / det
            if u <= tol or u >= 1.0 - tol:
                continue
            qx, qy, qz = ty * e1z - tz * e1y, tz * e1x - tx * e1z, tx * e1y - ty * e1x
            v = (dx * qx + dy * qy + dz * qz) / det
            if v <= tol or u + v >= 1.0 - tol:
                continue
            tt = (e2x * qx + e2y * qy + e2z * qz) / det
            if tt > tol and tt < 1.0 - tol:
                hits[s] += 1
    return hits


def _in_box(lo, hi, grid):
    """Which items, bounding boxes [lo, hi] (n, 3), overlap the bounding box of grid's points
    (grown by 1e-9 of its size)."""
    pts = grid.reshape(-1, 3)
    g_lo, g_hi = pts.min(axis=0), pts.max(axis=0)
    pad = 1e-9 * max(float(np.max(g_hi - g_lo)), 1.0)
    return np.all((hi >= g_lo - pad) & (lo <= g_hi + pad), axis=1)


def _surface_edges_and_triangles(grid):
    """Grid lines (segments) and the two triangles of every box of one corner grid (nc+1, ns+1, 3)."""
    segs_a = np.concatenate([grid[:-1].reshape(-1, 3), grid[:, :-1].reshape(-1, 3)])
    segs_b = np.concatenate([grid[1:].reshape(-1, 3), grid[:, 1:].reshape(-1, 3)])
    p00, p01 = grid[:-1, :-1].reshape(-1, 3), grid[:-1, 1:].reshape(-1, 3)
    p10, p11 = grid[1:, :-1].reshape(-1, 3), grid[1:, 1:].reshape(-1, 3)
    t0 = np.concatenate([p00, p00])
    t1 = np.concatenate([p01, p11])
    t2 = np.concatenate([p11, p10])
    return segs_a, segs_b, t0, t1, t2


def validate_aero_mesh(layout, x, name="x_aero0", check_crossing=True):
    """Raise ValueError for a mesh the vortex lattice cannot solve, before any heavy work.

    Checks: shape (n_points, 3); finite values; no zero-area box (area <= 1e-10 x the squared
    largest box diagonal); no box edge-on to the free stream (bound width |e_x x (b - a)| <= 1e-8
    x its length); no two control points closer than 1e-6 x the local box size (duplicated
    surfaces); no surface crossing the interior of another one.
    """
    x = np.asarray(x)
    if x.shape != (layout.n_points, 3):
        raise ValueError(f"{name} must have shape ({layout.n_points}, 3) for this AeroLayout, got {x.shape}")
    check_finite(name, x)
    xr = np.real(x)
    corners = box_corner_indices(layout)
    with np.errstate(invalid="ignore", divide="ignore"):  # degenerate boxes are reported just below
        geom = box_geometry(xr, corners)
    P = xr[corners]
    diag = np.maximum(np.sqrt(_dot(P[:, 3] - P[:, 0], P[:, 3] - P[:, 0])),
                      np.sqrt(_dot(P[:, 1] - P[:, 2], P[:, 1] - P[:, 2])))
    bad = np.flatnonzero(~(geom.area > 1e-10 * diag ** 2))
    if bad.size:
        raise ValueError(f"{name}: {bad.size} box(es) have zero area (first: box {bad[0]}); every box needs "
                         f"4 distinct corners spanning a finite area")
    lb = geom.b - geom.a
    blen = np.sqrt(_dot(lb, lb))
    bad = np.flatnonzero(~(geom.width > 1e-8 * blen))
    if bad.size:
        raise ValueError(f"{name}: {bad.size} box(es) have their bound vortex along the free stream (+x) "
                         f"(first: box {bad[0]}); boxes must span across the stream")
    size = np.sqrt(geom.area)
    pairs = cKDTree(geom.control).query_pairs(r=1e-6 * size.min(), output_type="ndarray")
    if len(pairs):
        i, j = pairs[0]
        raise ValueError(f"{name}: boxes {i} and {j} share the same control point: duplicated or "
                         f"overlapping surfaces")
    if check_crossing and len(layout.surfaces) > 1:
        grids = [layout.grid(xr, s.name) for s in layout.surfaces]
        for s1 in range(len(grids)):
            sa, sb, _, _, _ = _surface_edges_and_triangles(grids[s1])
            for s2 in range(len(grids)):
                if s1 == s2:
                    continue
                _, _, t0, t1, t2 = _surface_edges_and_triangles(grids[s2])
                # a crossing point lies in both surfaces' bounding boxes: only the segments and
                # triangles that reach into the other surface's box are tested (the fold region)
                seg = _in_box(np.minimum(sa, sb), np.maximum(sa, sb), grids[s2])
                tri = _in_box(np.minimum(np.minimum(t0, t1), t2), np.maximum(np.maximum(t0, t1), t2), grids[s1])
                if not seg.any() or not tri.any():
                    continue
                hits = _count_crossings(sa[seg], sb[seg], t0[tri], t1[tri], t2[tri], 1e-9)
                if hits.sum():
                    raise ValueError(f"{name}: surface {layout.surfaces[s1].name!r} crosses surface "
                                     f"{layout.surfaces[s2].name!r}; surfaces may touch only along an edge")
    return geom


def influence_matrix(geom, mach, symmetric=True, nodes=None, x=None, wake="x", alpha_deg=0.0, antisymmetric=False):
    """A_jj (n_boxes, n_boxes): normalwash at the control points per unit Gamma / V.

    nodes : None (legs straight from the bound-vortex ends along +x, vortex_kernels.aic_matrix) or
            the TrailingNodes of the layout (trailing_legs.py), with x (n_points, 3) the corner points,
            wake 'x' or 'free_stream' and alpha_deg (the free-stream wake's direction)
    antisymmetric : with symmetric and nodes, the y = 0 image carries the opposite circulation (the half
            model of an antisymmetric run)
    """
    sigma = check_mach(mach)
    if antisymmetric and (nodes is None or not symmetric):
        raise ValueError("influence_matrix: antisymmetric needs symmetric=True and the trailing nodes (nodes)")
    if nodes is None:
        return vk.aic_matrix(np.ascontiguousarray(geom.control), np.ascontiguousarray(geom.normal),
                             np.ascontiguousarray(geom.a), np.ascontiguousarray(geom.b), sigma, bool(symmetric))
    e = stretched_direction(wake_direction(wake, alpha_deg)[0], sigma)[0]
    return tk.leg_aic_matrix(np.ascontiguousarray(geom.control), np.ascontiguousarray(geom.normal),
                             np.ascontiguousarray(nodes.points(x)), nodes.next, nodes.box_a, nodes.box_b, e,
                             sigma, -1.0 if antisymmetric else float(bool(symmetric)))


def aic_alpha_product(layout, x, gamma, mach, alpha_deg, symmetric=True, legs="boxes", wake="x"):
    """(d A / d alpha) Gamma (n_boxes,) per deg at the jig x: the free-stream wake's legs turn with alpha
    (zero for wake 'x'); the gradient of R = A Gamma w.r.t. the stretched wake direction e
    (trailing_leg_kernels.leg_aic_gamma_derivatives) times d e / d alpha, as VortexLatticeSolver's."""
    check_lattice_options("aic_alpha_product", legs=legs, wake=wake)
    if wake == "x":
        return np.zeros(layout.n_boxes)
    geom = box_geometry(np.asarray(x, float), box_corner_indices(layout))
    sigma = check_mach(mach)
    d, dd = wake_direction(wake, alpha_deg)
    e, de_dd, _ = stretched_direction(d, sigma)
    nodes = trailing_nodes(layout, legs, x)
    gam = np.ascontiguousarray(gamma, dtype=float)
    ge = tk.leg_aic_gamma_derivatives(np.ascontiguousarray(geom.control), np.ascontiguousarray(geom.normal),
                                      np.ascontiguousarray(nodes.points(x)), nodes.next, nodes.box_a, nodes.box_b,
                                      e, gam, node_weights(nodes, gam), sigma, bool(symmetric), nodes.corners,
                                      nodes.weights, layout.n_points, False)[4]
    return ge @ (de_dd @ dd)


def factorize_aic(aic):
    """LU factors of the AIC (scipy.linalg.lu_factor); raises if it is singular or not finite."""
    if not np.all(np.isfinite(aic)):
        raise ValueError("AIC contains NaN/inf: a control point lies on a vortex filament "
                         "(crossing or touching surfaces)")
    lu, piv = scipy.linalg.lu_factor(aic, check_finite=False)
    d = np.abs(np.diag(lu))
    if d.min() <= 1e-13 * d.max():
        raise ValueError("AIC is singular (duplicated/overlapping surfaces or degenerate boxes)")
    return lu, piv


def freestream_normalwash(normal, alpha_deg):
    """w0_j = -V_hat(alpha) . n_j: normalwash the vortices must induce (flow tangency)."""
    v, _ = freestream_direction(alpha_deg)
    return -(normal @ v)


def _rows_cols_box_to_points(corners):
    """(rows, cols) pattern of a (n_boxes, 3 n_points) map touching the 12 corner coords of each box."""
    n_b = corners.shape[0]
    cols = (3 * corners[:, :, None] + np.arange(3)[None, None, :]).reshape(n_b, 12)
    rows = np.repeat(np.arange(n_b), 12)
    return rows, cols.ravel()


def normalwash_displacement_matrix(layout, x0, alpha_deg):
    """D_jk (n_boxes, 3 n_points) sparse: change of normalwash per corner displacement, at the jig.

    Delta w_j = -V_hat . (dn_j/dx)(x0) u  (box slope / rotation change, linear in u).
    """
    corners = box_corner_indices(layout)
    v, _ = freestream_direction(alpha_deg)
    jn = normal_jacobian(np.asarray(x0, float), corners)
    vals = -np.einsum("d,bdk->bk", v, jn)
    rows, cols = _rows_cols_box_to_points(corners)
    return sp.csr_matrix((vals.ravel(), (rows, cols)), shape=(layout.n_boxes, 3 * layout.n_points))


def nodal_force_matrix(layout, x):
    """G (3 n_points, n_boxes) sparse: nodal forces f_aero (flat) per unit Gamma / V at q = 1.

    Normal-force formulation: f_k = q 2 Gamma_k w_k n_k (= q A_k dCp_k n_k with
    dCp_k = 2 Gamma_k w_k / (V A_k)), distributed to the corners with the bilinear weights of
    the force point (0.375, 0.375, 0.125, 0.125 for P00, P01, P10, P11).
    """
    corners = box_corner_indices(layout)
    geom = box_geometry(np.asarray(x, float), corners)
    fk = 2.0 * geom.width[:, None] * geom.normal  # (n_b, 3) per unit Gamma, q = 1
    vals = WEIGHTS_F[None, :, None] * fk[:, None, :]  # (n_b, 4, 3)
    rows = (3 * corners[:, :, None] + np.arange(3)[None, None, :]).ravel()
    cols = np.repeat(np.arange(layout.n_boxes), 12)
    return sp.csr_matrix((vals.ravel(), (rows, cols)), shape=(3 * layout.n_points, layout.n_boxes))


def linear_operators(layout, x_aero0, mach, alpha_deg, symmetric=True, legs="boxes", wake="x", aic=None):
    """Linear (SOL 144) vortex-lattice operators at unit q, on the jig ``x_aero0``; legs, wake: the
    lattice options of trailing_legs.py (``aic``: the (n_boxes, n_boxes) AIC of the same mesh, Mach and
    options if already built, reused).

    Returns
    -------
    dict with
      'A_jj' : (n_boxes, n_boxes) dense AIC (normalwash per unit Gamma / V), mirror image if symmetric
      'w0'   : (n_boxes,) rigid normalwash -V_hat(alpha) . n(x0)
      'D_jk' : (n_boxes, 3 n_points) sparse, Delta w = D_jk u_aero (flat, node-major)
      'G_kg' : (3 n_points, n_boxes) sparse, f_aero (flat) = q G_kg Gamma
    so Gamma = A_jj^-1 (w0 + D_jk u) and f_aero = q G_kg A_jj^-1 (w0 + D_jk u).
    """
    check_lattice_options("linear_operators", legs=legs, wake=wake)
    geom = validate_aero_mesh(layout, x_aero0)
    if aic is None:
        nodes = trailing_nodes(layout, legs, x_aero0)
        aic = influence_matrix(geom, mach, symmetric, nodes, x_aero0, wake, alpha_deg)
    return {"A_jj": aic,
            "w0": freestream_normalwash(geom.normal, alpha_deg),
            "D_jk": normalwash_displacement_matrix(layout, x_aero0, alpha_deg),
            "G_kg": nodal_force_matrix(layout, x_aero0)}


def trefftz_vortices(geom, gamma, symmetric=True):
    """Trailing-leg positions (y, z) and strengths in the Trefftz plane (far downstream).

    Leg at b_k carries +Gamma_k (axis +x), leg at a_k -Gamma_k; image (y -> -y, reversed):
    +Gamma_k at mirrored a_k, -Gamma_k at mirrored b_k. ``geom``: anything with the wake-leg ends a, b
    (n_boxes, 3) in Trefftz axes (trefftz_points).
    """
    vy = [geom.b[:, 1], geom.a[:, 1]]
    vz = [geom.b[:, 2], geom.a[:, 2]]
    vg = [gamma, -gamma]
    if symmetric:
        vy += [-geom.a[:, 1], -geom.b[:, 1]]
        vz += [geom.a[:, 2], geom.b[:, 2]]
        vg += [gamma, -gamma]
    return np.concatenate(vy), np.concatenate(vz), np.concatenate(vg)


def trefftz_rotation(alpha_deg):
    """R (3, 3) about y taking V_hat(alpha) = (cos a, 0, sin a) to +x, and d R / d alpha (per deg);
    complex-safe. Trefftz axes of the free-stream wake: x' along V_hat, z' = -x sin a + z cos a (lift)."""
    a = alpha_deg * (np.pi / 180.0)
    c, s, z, o = np.cos(a), np.sin(a), 0.0 * a, 1.0 + 0.0 * a
    R = np.array([[c, z, s], [z, o, z], [-s, z, c]])
    dR = np.array([[-s, z, c], [z, z, z], [-c, z, -s]]) * (np.pi / 180.0)
    return R, dR


def wake_start_nodes(nodes):
    """(n_nodes,) the node at which each node's trailing line leaves for the wake (next = -1)."""
    last = np.arange(nodes.n_nodes)
    for f in range(nodes.n_nodes - 1, -1, -1):        # next[f] > f: last[next[f]] is final
        if nodes.next[f] >= 0:
            last[f] = last[nodes.next[f]]
    return last


class TrefftzPoints:
    """Ends a, b (n_boxes, 3) of each horseshoe's wake strip in Trefftz axes.

    wake 'x' (Nastran; body x-plane): the bound-vortex ends, as the lattice's straight legs along +x.
    wake 'free_stream': the plane normal to V_hat(alpha); the points where the box's trailing lines leave
    for the wake (the trailing edge with legs 'boxes', the bound-vortex ends with 'straight'), rotated by
    trefftz_rotation. Also the maps back: ``corner_weights`` (nodes' corners and weights per end) and the
    rotation R, dR (None for 'x').
    """

    def __init__(self, layout, x, geom, wake="x", alpha_deg=0.0, legs="boxes"):
        check_lattice_options("TrefftzPoints", legs=legs, wake=wake)
        self.R = self.dR = None
        if wake == "x":
            self.a, self.b = geom.a, geom.b
            return
        nodes = trailing_nodes(layout, legs)
        last = wake_start_nodes(nodes)
        xn = nodes.points(x)
        self.ends = (last[nodes.box_a], last[nodes.box_b])
        self.corners, self.weights = nodes.corners, nodes.weights
        self.body = (xn[self.ends[0]], xn[self.ends[1]])
        self.R, self.dR = trefftz_rotation(alpha_deg)
        self.a, self.b = self.body[0] @ self.R.T, self.body[1] @ self.R.T

    def scatter(self, ga, gb, n_points):
        """d D / d corners (n_points, 3) and d D / d alpha from d D / d a, d D / d b (n_boxes, 3) in
        Trefftz axes (free-stream wake)."""
        dx = np.zeros((n_points, 3), dtype=np.result_type(ga, self.R))
        dalpha = 0.0
        for g, ends, body in ((ga, self.ends[0], self.body[0]), (gb, self.ends[1], self.body[1])):
            gbody = g @ self.R                        # a' = R a: d D / d a = R^T d D / d a'
            for m in range(2):
                np.add.at(dx, self.corners[ends, m], self.weights[ends, m][:, None] * gbody)
            dalpha = dalpha + np.sum(g * (body @ self.dR.T))
        return dx, dalpha


def trefftz_drag_area(geom, gamma, symmetric=True):
    """Induced drag / q (m^2) of the modelled surfaces (half model if symmetric) in the Trefftz plane.

    D / q = -sum_i Gamma_i (v_i, w_i) . m_i, m_i = e_x x (b_i - a_i) (wake-strip normal times
    its length), (v, w) induced at the strip midpoints by all trailing legs (discrete form of
    D = rho/2 int Gamma (-dphi/dn) ds, Katz & Plotkin sec. 12.3). Gamma and (v, w) per unit V;
    geom: the strip ends a, b in Trefftz axes (TrefftzPoints or the box geometry: the x-plane).
    """
    vy, vz, vg = trefftz_vortices(geom, gamma, symmetric)
    mid = 0.5 * (geom.a + geom.b)
    lb = geom.b - geom.a
    vw = vk.trefftz_normalwash(np.ascontiguousarray(mid[:, 1]), np.ascontiguousarray(mid[:, 2]),
                               vy, vz, vg)
    return -np.sum(gamma * (vw[:, 0] * (-lb[:, 2]) + vw[:, 1] * lb[:, 1]))


def solve_vlm(layout, x, alpha_deg, mach=0.0, symmetric=True, q=1.0, s_ref=None, legs="boxes", wake="x",
              force="normal"):
    """Rigid analysis on the geometry ``x`` (convenience for tests, scripts and benchmarks); legs, wake,
    force: the lattice options of trailing_legs.py.

    Returns a dict: 'gamma' (n_boxes,) Gamma/V m, 'f_box' (n_boxes, 3) N (Kutta-Joukowski: (n_filaments,
    3), the bound vortices first, kutta_joukowski_loads.force_filaments), 'f_aero' (n_points, 3) N,
    'geom', 'CL', 'CDi' (Trefftz plane: the body x-plane for wake 'x', normal to V_hat for 'free_stream'),
    'CD_near_field' (box forces along the free stream / q s_ref),
    'lift' (N), 's_ref' (m^2, default: projected area of all surfaces named 'wing', else of the first
    surface).
    """
    check_lattice_options("solve_vlm", legs=legs, wake=wake, force=force)
    geom = validate_aero_mesh(layout, x)
    nodes = trailing_nodes(layout, legs, x)
    aic = influence_matrix(geom, mach, symmetric, nodes, x, wake, alpha_deg)
    lu = factorize_aic(aic)
    w0 = freestream_normalwash(geom.normal, alpha_deg)
    gamma = scipy.linalg.lu_solve(lu, w0, check_finite=False)
    if force == "normal":
        f_box = q * 2.0 * (gamma * geom.width)[:, None] * geom.normal
        f_aero = (nodal_force_matrix(layout, x) @ gamma).reshape(-1, 3) * q
    else:
        sigma = check_mach(mach)
        e = stretched_direction(wake_direction(wake, alpha_deg)[0], sigma)[0]
        xn = nodes.points(x)
        fil = kj.ForceFilaments(nodes, xn, kj.symmetry_plane_nodes(xn, symmetric))
        u = kj.induced_velocities(fil.mid, xn, nodes, sigma, e, symmetric, gamma)
        f_box = kj.filament_forces(fil, u, gamma, freestream_direction(alpha_deg)[0], q)   # (n_fil, 3)
        f_aero = (kj.corner_map(nodes, fil, layout.n_points) @ f_box.ravel()).reshape(-1, 3)
    if s_ref is None:
        name = "wing" if "wing" in layout.names else layout.names[0]
        s_ref = reference_area(layout, x, name)
    a = alpha_deg * (np.pi / 180.0)
    lift = np.sum(f_box @ np.array([-np.sin(a), 0.0, np.cos(a)]))
    drag = np.sum(f_box @ np.array([np.cos(a), 0.0, np.sin(a)]))
    return {"gamma": gamma, "f_box": f_box, "f_aero": f_aero, "geom": geom, "lift": lift,
            "CL": lift / (q * s_ref), "CD_near_field": drag / (q * s_ref),
            "CDi": trefftz_drag_area(TrefftzPoints(layout, x, geom, wake, alpha_deg, legs), gamma, symmetric) / s_ref, "s_ref": s_ref, "aic": aic}


def reference_area(layout, x, name="wing"):
    """Planform area of surface ``name`` projected on the x-y plane (m^2): 0.5 sum_k c_z,k."""
    corners = box_corner_indices(layout)[layout.box_slice(name)]
    P = np.asarray(x)[corners]
    c = _cross(P[:, 3] - P[:, 0], P[:, 1] - P[:, 2])
    return 0.5 * np.sum(c[:, 2])
