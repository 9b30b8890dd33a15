"""Compiled values of one surface's rows of G (transfer_matrix.py) for given attachments.

The discrete choices (the element a point projects on, the clamping of the projection, the spline
interval and whether the point lies beyond an end node) are made once, on the real coordinates,
by transfer_matrix.attachment_choice; this kernel computes the values from the possibly complex
coordinates (complex step in transfer_derivatives: 21 builds per geometry), one point per loop
iteration, in scalars (no temporaries). Formulas as in transfer_matrix's module docstring:

    rigid link   u_P = proj (t + r x d),  t, r linear on the element (a, a + 1), weights (1 - xi, xi)
    local spline n (w(s) - c phi(s)),      Hermite bending and linear torsion on the interval (i, i + 1)

``complex_step_passes`` runs the complex-step builds of transfer_derivatives for one surface in
one compiled call, the passes in parallel (the same frame and value code as a single build).
"""
import numpy as np
from numba import njit, prange

POINT_CHUNK = 64   # points per attachment_values call in complex_step_passes


@njit(cache=True)
def attachment_values(p, x_seg, x0, e_s, e_c, nrm, s_nodes, exn, a, low, high, i, before, after, spline):
    """Values of the rows of G of points p on the segment's nodes x_seg.

    Parameters
    ----------
    p : (m, 3) aero points; x_seg : (N, 3) segment nodes (float or complex, the same dtype)
    x0, e_s, e_c, nrm : (3,) the segment's spline frame, s_nodes (N,) the node stations on its axis
        and exn (N, 3) the arms from the nodes to the axis crossed with nrm
        (transfer_matrix.segment_frame, axis_arms_x_normal), in the same dtype
    a : (m,) int element (a, a + 1) of the rigid link; low, high : (m,) bool projection clamped
        to xi = 0 / xi = 1
    i : (m,) int spline interval (i, i + 1); before, after : (m,) bool station before the first /
        after the last node (the unloaded straight ends)
    spline : the beam spline (in-plane part projected by I - n n^T); else the rigid link alone

    Returns
    -------
    link : (m, 36) rigid-link values, order (node k of the element, row r, dof), times proj
    out_of_plane : (m, 36) spline values n_r (w - c phi) per (row r, node k of the interval, dof)
                   (zeros without spline)
    hb : (m, 4) Hermite coefficients of [w_i, th_i, w_i+1, th_i+1]; ht : (m, 2) of [phi_i, phi_i+1]
    c_p : (m,) chordwise arm of the point from the spline axis
    """
    m, nn = p.shape[0], x_seg.shape[0]
    dt = x_seg.dtype
    n0, n1, n2 = nrm[0], nrm[1], nrm[2]
    proj = np.zeros((3, 3), dtype=dt)
    nv = (n0, n1, n2)
    for r in range(3):
        proj[r, r] = 1.0
        if spline:
            for c in range(3):
                proj[r, c] -= nv[r] * nv[c]
    link = np.zeros((m, 36), dtype=dt)
    out = np.zeros((m, 36), dtype=dt)
    hb = np.zeros((m, 4), dtype=dt)
    ht = np.zeros((m, 2), dtype=dt)
    c_p = np.zeros(m, dtype=dt)
    six = np.empty(6, dtype=dt)
    for q in range(m):
        px, py, pz = p[q, 0], p[q, 1], p[q, 2]
        # rigid link on element (a, a + 1): arm [I | -[d]x], d = P - Q
        ka = a[q]
        ax, ay, az = x_seg[ka, 0], x_seg[ka, 1], x_seg[ka, 2]
        ex, ey, ez = x_seg[ka + 1, 0] - ax, x_seg[ka + 1, 1] - ay, x_seg[ka + 1, 2] - az
        xi = ((px - ax) * ex + (py - ay) * ey + (pz - az) * ez) / (ex * ex + ey * ey + ez * ez)
        if low[q]:
            xi = 0.0 * xi
        elif high[q]:
            xi = 0.0 * xi + 1.0
        dx, dy, dz = px - (ax + xi * ex), py - (ay + xi * ey), pz - (az + xi * ez)
        for r in range(3):
            # row r of proj [I | -[d]x] = [proj_r | -(proj_r [d]x)]
            p0, p1, p2 = proj[r, 0], proj[r, 1], proj[r, 2]
            six[0], six[1], six[2] = p0, p1, p2
            six[3] = -p1 * dz + p2 * dy
            six[4] = p0 * dz - p2 * dx
            six[5] = -p0 * dy + p1 * dx
            for dof in range(6):
                link[q, r * 6 + dof] = (1.0 - xi) * six[dof]
                link[q, 18 + r * 6 + dof] = xi * six[dof]
        # spline: Hermite bending, linear torsion on the interval (i, i + 1), straight beyond the ends
        rx, ry, rz = px - x0[0], py - x0[1], pz - x0[2]
        s_p = rx * e_s[0] + ry * e_s[1] + rz * e_s[2]
        c_q = rx * e_c[0] + ry * e_c[1] + rz * e_c[2]
        c_p[q] = c_q
        ii = i[q]
        if before[q]:
            hb[q, 0], hb[q, 1] = 1.0, s_p - s_nodes[0]
            ht[q, 0] = 1.0
        elif after[q]:
            hb[q, 2], hb[q, 3] = 1.0, s_p - s_nodes[nn - 1]
            ht[q, 1] = 1.0
        else:
            length = s_nodes[ii + 1] - s_nodes[ii]
            x = (s_p - s_nodes[ii]) / length
            hb[q, 0] = 1 - 3 * x ** 2 + 2 * x ** 3
            hb[q, 1] = length * (x - 2 * x ** 2 + x ** 3)
            hb[q, 2] = 3 * x ** 2 - 2 * x ** 3
            hb[q, 3] = length * (x ** 3 - x ** 2)
            ht[q, 0], ht[q, 1] = 1 - x, x
        if not spline:
            continue
        for k in range(2):
            node = ii + k
            # translations hb_w n, rotations hb_w (e_k x n) + hb_th e_c - c ht e_s
            w, th, tw = hb[q, 2 * k], hb[q, 2 * k + 1], c_q * ht[q, k]
            six[0], six[1], six[2] = w * n0, w * n1, w * n2
            for c in range(3):
                six[3 + c] = w * exn[node, c] + th * e_c[c] - tw * e_s[c]
            for r in range(3):
                for dof in range(6):
                    out[q, r * 12 + k * 6 + dof] = six[dof] * nv[r]
    return link, out, hb, ht, c_p


def spline_frame_py(x_seg):
    """Spline axis frame of a segment's nodes x_seg (N, 3), float or complex (no checks: see
    transfer_matrix.segment_frame). Returns x0 (3,) first node, e_s (3,) unit axis through the
    first and last node, e_c (3,) unit chordwise axis (x - (x.e_s) e_s), n = e_c x e_s, s_nodes (N,)
    the nodes' stations along e_s from x0 and exn (N, 3) = e_k x n, the rigid arms from the nodes
    to their projections on the axis crossed with n.

    Array code that numba compiles as it is (``spline_frame``, called inside complex_step_passes);
    transfer_matrix.segment_frame runs this plain version: once per segment and geometry, where
    the interpreter takes microseconds and loading the compiled code milliseconds."""
    nn = x_seg.shape[0]
    x0 = x_seg[0].copy()
    axis = x_seg[nn - 1] - x0
    e_s = axis / np.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
    e_c = -e_s[0] * e_s
    e_c[0] += 1.0
    e_c = e_c / np.sqrt(e_c[0] * e_c[0] + e_c[1] * e_c[1] + e_c[2] * e_c[2])
    n = np.empty(3, dtype=x_seg.dtype)
    n[0] = e_c[1] * e_s[2] - e_c[2] * e_s[1]
    n[1] = e_c[2] * e_s[0] - e_c[0] * e_s[2]
    n[2] = e_c[0] * e_s[1] - e_c[1] * e_s[0]
    dx, dy, dz = x_seg[:, 0] - x0[0], x_seg[:, 1] - x0[1], x_seg[:, 2] - x0[2]
    s_nodes = dx * e_s[0] + dy * e_s[1] + dz * e_s[2]
    ax = x0[0] + s_nodes * e_s[0] - x_seg[:, 0]          # arms x0 + s e_s - x_k
    ay = x0[1] + s_nodes * e_s[1] - x_seg[:, 1]
    az = x0[2] + s_nodes * e_s[2] - x_seg[:, 2]
    exn = np.empty((nn, 3), dtype=x_seg.dtype)
    exn[:, 0] = ay * n[2] - az * n[1]
    exn[:, 1] = az * n[0] - ax * n[2]
    exn[:, 2] = ax * n[1] - ay * n[0]
    return x0, e_s, e_c, n, s_nodes, exn


spline_frame = njit(cache=True)(spline_frame_py)


@njit(cache=True, parallel=True)
def complex_step_passes(p, x_seg, a, low, high, i, before, after, spline, coord, of_points, nodes, step,
                        res, offset):
    """Im(values of the surface block) / step of complex-step builds, one per pass, written to
    res[k, offset:offset + n_parts m 36] (res (n_pass, E) float, E >= that).

    Pass k adds i step to coordinate coord[k] of all points p (of_points[k]) or of the nodes
    x_seg[nodes[k]] (nodes : (n_pass, N) bool). p (m, 3), x_seg (N, 3) real; the attachment
    choices (a, low, high, i, before, after) as attachment_values, made on the real coordinates.
    The values are in the order of the block's COO: the rigid-link part, link.ravel(), then with
    the spline (n_parts = 2) the spline part, out.ravel().
    """
    n_pass, m, nn = coord.shape[0], p.shape[0], x_seg.shape[0]
    for k in prange(n_pass):
        pc = p.astype(np.complex128)
        xc = x_seg.astype(np.complex128)
        j = coord[k]
        if of_points[k]:
            for q in range(m):
                pc[q, j] += 1j * step
        else:
            for node in range(nn):
                if nodes[k, node]:
                    xc[node, j] += 1j * step
        x0, e_s, e_c, n, s_nodes, exn = spline_frame(xc)
        for q0 in range(0, m, POINT_CHUNK):      # small temporaries (no fresh pages per pass)
            q1 = min(q0 + POINT_CHUNK, m)
            link, out = attachment_values(pc[q0:q1], xc, x0, e_s, e_c, n, s_nodes, exn, a[q0:q1], low[q0:q1],
                                          high[q0:q1], i[q0:q1], before[q0:q1], after[q0:q1], spline)[:2]
            for q in range(q0, q1):
                for e in range(36):
                    res[k, offset + 36 * q + e] = link[q - q0, e].imag / step
                    if spline:
                        res[k, offset + 36 * (m + q) + e] = out[q - q0, e].imag / step


@njit(cache=True)
def nonzero_entries(vals, rows, cols):
    """The nonzero entries of each row k of vals (n_pass, E), whose columns are the COO entries
    (rows, cols) (E,): returns start (n_pass + 1,) and the concatenated rows, cols and values, pass k
    at [start[k], start[k + 1])."""
    n_pass, n_e = vals.shape
    counts = np.zeros(n_pass, dtype=np.int64)
    for k in range(n_pass):
        for e in range(n_e):
            if vals[k, e] != 0.0:
                counts[k] += 1
    start = np.zeros(n_pass + 1, dtype=np.int64)
    start[1:] = np.cumsum(counts)
    r_out = np.empty(start[n_pass], dtype=rows.dtype)
    c_out = np.empty(start[n_pass], dtype=cols.dtype)
    v_out = np.empty(start[n_pass])
    for k in range(n_pass):
        pos = start[k]
        for e in range(n_e):
            if vals[k, e] != 0.0:
                r_out[pos], c_out[pos], v_out[pos] = rows[e], cols[e], vals[k, e]
                pos += 1
    return start, r_out, c_out, v_out
