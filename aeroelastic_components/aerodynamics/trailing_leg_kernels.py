"""Compiled kernels of the lattice with trailing legs along the boxes and a wake direction.

Same conventions as vortex_kernels.py (unit speed, Goethert-stretched points, vortex core, mirror
image in y = 0); the horseshoes are built from the nodes of trailing_legs.py: box k is the bound
vortex a_k -> b_k (points Q) plus the tail of b_k minus the tail of a_k, the tail of a node being
its filament (a segment to the next node, or a semi-infinite leg along the stretched wake direction
e) plus the tail of the next node. Per receiving point the tails are O(n_nodes), so the AIC costs
one segment per box and one filament per node. The nodes with a segment come first (trailing_legs
orders them so: Q points, then the trailing-edge points with their wake legs), so each kind of
filament is one loop over contiguous columns.

Semi-infinite leg from q along the unit vector e (Katz & Plotkin 2001, eq. 10.115 with the far end
at infinity): v = (e x r) / (4 pi |r| (|r| - e.r)), r = p - q. Its image in y = 0 runs from infinity
to q' = (q_x, -q_y, q_z) along e' = (e_x, -e_y, e_z), i.e. minus the leg from q' along e'.
"""
import numpy as np
from numba import njit, prange

from .vortex_kernels import INV4PI, CORE, _bound, _bound_vgrad


@njit(cache=True, inline="always")
def _semi_dir(px, py, pz, qx, qy, qz, ex, ey, ez):
    """Velocity of a unit semi-infinite filament from q to infinity along the unit vector e, at p."""
    rx, ry, rz = px - qx, py - qy, pz - qz
    a = np.sqrt(rx * rx + ry * ry + rz * rz)
    t = a - (ex * rx + ey * ry + ez * rz)
    ok = t > CORE * a and a != 0.0
    L = INV4PI / (a * t if ok else 1.0) if ok else 0.0
    return L * (ey * rz - ez * ry), L * (ez * rx - ex * rz), L * (ex * ry - ey * rx)


@njit(cache=True, inline="always")
def _semi_dir_vgrad(px, py, pz, qx, qy, qz, ex, ey, ez, nx, ny, nz):
    """Velocity of the filament of _semi_dir and the gradients of n . v w.r.t. r = p - q and e:
    with L = 1 / (4 pi a t), a = |r|, t = a - e.r, s = n . (e x r):
    grad_r = L (n x e) - s L^2 / INV4PI (h r - a e), h = (2 a - e.r) / a;
    grad_e = L (r x n) + s L^2 / INV4PI a r. 9 values: v, grad_r, grad_e."""
    rx, ry, rz = px - qx, py - qy, pz - qz
    a = np.sqrt(rx * rx + ry * ry + rz * rz)
    er = ex * rx + ey * ry + ez * rz
    t = a - er
    ok = t > CORE * a and a != 0.0
    a, t, er = (a, t, er) if ok else (1.0, 1.0, 0.0)
    L = (INV4PI if ok else 0.0) / (a * t)
    cx, cy, cz = ey * rz - ez * ry, ez * rx - ex * rz, ex * ry - ey * rx
    s = nx * cx + ny * cy + nz * cz
    f = -L * L / INV4PI
    h = (2.0 * a - er) / a
    return (L * cx, L * cy, L * cz,
            L * (ny * ez - nz * ey) + s * f * (h * rx - a * ex),
            L * (nz * ex - nx * ez) + s * f * (h * ry - a * ey),
            L * (nx * ey - ny * ex) + s * f * (h * rz - a * ez),
            L * (ry * nz - rz * ny) - s * f * a * rx,
            L * (rz * nx - rx * nz) - s * f * a * ry,
            L * (rx * ny - ry * nx) - s * f * a * rz)


@njit(cache=True, inline="always")
def _segment_pair_vgrad(px, py, pz, ax, ay, az, bx, by, bz, nx, ny, nz, mirror):
    """A unit segment a -> b and, weighted by ``mirror``, its y = 0 image b' -> a' (``_bound_vgrad`` of
    each): their velocity v at p (3) and the gradients of n . v w.r.t. p, a and b (3 each):
    d/d p = g1 + g2 (+ h1 + h2), d/d a = -g1 (+ image: -h2 with y flipped), d/d b = -g2 (-h1 flipped);
    returned as 12 scalars."""
    vx, vy, vz, g1x, g1y, g1z, g2x, g2y, g2z = _bound_vgrad(px, py, pz, ax, ay, az, bx, by, bz, nx, ny, nz)
    ux, uy, uz, h1x, h1y, h1z, h2x, h2y, h2z = _bound_vgrad(px, py, pz, bx, -by, bz, ax, -ay, az, nx, ny, nz)
    return (vx + mirror * ux, vy + mirror * uy, vz + mirror * uz,
            g1x + g2x + mirror * (h1x + h2x), g1y + g2y + mirror * (h1y + h2y), g1z + g2z + mirror * (h1z + h2z),
            -g1x - mirror * h2x, -g1y + mirror * h2y, -g1z - mirror * h2z,
            -g2x - mirror * h1x, -g2y + mirror * h1y, -g2z - mirror * h1z)


@njit(cache=True)
def _columns(xn, nxt, ka, kb, sigma):
    """Stretched coordinate columns: node starts s*, filament ends t* (the next node; the node itself
    for a wake leg), bound ends a*, b*."""
    n = xn.shape[0]
    sx = sigma * xn[:, 0]
    sy = np.ascontiguousarray(xn[:, 1])
    sz = np.ascontiguousarray(xn[:, 2])
    tx, ty, tz = np.empty(n), np.empty(n), np.empty(n)
    for f in range(n):
        g = nxt[f] if nxt[f] >= 0 else f
        tx[f], ty[f], tz[f] = sx[g], sy[g], sz[g]
    return sx, sy, sz, tx, ty, tz, sx[ka], sy[ka], sz[ka], sx[kb], sy[kb], sz[kb]


@njit(cache=True)
def _n_segments(nxt):
    """Number of leading nodes with a segment (next >= 0); ValueError unless all of them come first."""
    n = 0
    while n < nxt.shape[0] and nxt[n] >= 0:
        n += 1
    for f in range(n, nxt.shape[0]):
        if nxt[f] >= 0:
            raise ValueError("trailing nodes: the nodes with a segment (next >= 0) must come first")
    return n


@njit(cache=True, parallel=True, fastmath=False)
def leg_aic_matrix(cp, nrm, xn, nxt, ka, kb, e, sigma, symmetric):
    """A_jk = v_k(C_j) . n_j (physical normalwash) of the horseshoes with trailing nodes.

    cp, nrm : (n_j, 3) receiving points (m) and unit vectors (physical; a unit vector e_d gives
              the physical velocity component d)
    xn      : (n_nodes, 3) node points (m); nxt (n_nodes,) next node or -1 (wake)
    ka, kb  : (n_k,) nodes at the bound-vortex ends
    e       : (3,) unit wake direction in stretched space (trailing_legs.stretched_direction)
    symmetric : the y = 0 image's circulation per unit Gamma_k: True / 1.0 (symmetric half model),
              False / 0.0 (none), -1.0 (antisymmetric half model, Nastran's SYMXZ = -1)
    Returns (n_j, n_k) per unit Gamma_k / V.
    """
    nj = cp.shape[0]
    nk = ka.shape[0]
    nn = xn.shape[0]
    out = np.empty((nj, nk))
    sx, sy, sz, tx, ty, tz, ax, ay, az, bx, by, bz = _columns(xn, nxt, ka, kb, sigma)
    nseg = _n_segments(nxt)
    ex, ey, ez = e[0], e[1], e[2]
    mirror = 1.0 * symmetric                 # a bool or the image sign
    for j in prange(nj):
        px, py, pz = sigma * cp[j, 0], cp[j, 1], cp[j, 2]
        nx, ny, nz = sigma * nrm[j, 0], nrm[j, 1], nrm[j, 2]
        tail = np.empty(nn)
        for f in range(nseg):
            v = _bound(px, py, pz, sx[f], sy[f], sz[f], tx[f], ty[f], tz[f])
            vm = _bound(px, py, pz, tx[f], -ty[f], tz[f], sx[f], -sy[f], sz[f])
            tail[f] = (v[0] + mirror * vm[0]) * nx + (v[1] + mirror * vm[1]) * ny + (v[2] + mirror * vm[2]) * nz
        for f in range(nseg, nn):
            w = _semi_dir(px, py, pz, sx[f], sy[f], sz[f], ex, ey, ez)
            wm = _semi_dir(px, py, pz, sx[f], -sy[f], sz[f], ex, -ey, ez)
            tail[f] = (w[0] - mirror * wm[0]) * nx + (w[1] - mirror * wm[1]) * ny + (w[2] - mirror * wm[2]) * nz
        for f in range(nn - 1, -1, -1):
            if nxt[f] >= 0:
                tail[f] += tail[nxt[f]]
        row = out[j]
        for k in range(nk):
            v = _bound(px, py, pz, ax[k], ay[k], az[k], bx[k], by[k], bz[k])
            vm = _bound(px, py, pz, bx[k], -by[k], bz[k], ax[k], -ay[k], az[k])
            row[k] = (v[0] + mirror * vm[0]) * nx + (v[1] + mirror * vm[1]) * ny + (v[2] + mirror * vm[2]) * nz
        for k in range(nk):
            row[k] += tail[kb[k]] - tail[ka[k]]
    return out


@njit(cache=True, parallel=True, fastmath={"reassoc"})
def leg_aic_gamma_derivatives(cp, nrm, xn, nxt, ka, kb, e, gamma, wnode, sigma, symmetric,
                              node_corners, node_weights, n_points, want_jac=True, out=None):
    """Derivatives of R_j = sum_k A_jk Gamma_k (leg_aic_matrix) w.r.t. the geometry.

    gamma : (n_k,) circulations; wnode : (n_nodes,) circulation of each node's filament
    (trailing_legs.node_weights); node_corners, node_weights (n_nodes, 2): node = w0 x[c0] + w1 x[c1].
    symmetric : the y = 0 image's circulation sign, as leg_aic_matrix (True / 1.0, False / 0.0, -1.0).
    out   : None or a C-contiguous float (n_j, 3 n_points) array that receives jac_vortex.

    Returns
    -------
    jac_vortex : (n_j, 3 n_points) d R_j / d corners through all vortex points ((1, 1) zeros if
                 not want_jac)
    grad_cp    : (n_j, 3) d R_j / d C_j (physical)
    grad_n     : (n_j, 3) d R_j / d n_j (n treated as independent)
    d_sigma    : (n_j,) d R_j / d sigma at fixed stretched e
    grad_e     : (n_j, 3) d R_j / d e (stretched wake direction, treated as independent)
    """
    nj = cp.shape[0]
    nk = ka.shape[0]
    nn = xn.shape[0]
    if not want_jac:
        jac = np.zeros((1, 1))
    elif out is None:
        jac = np.empty((nj, 3 * n_points))
    else:
        jac = out
    gcp = np.zeros((nj, 3))
    gn = np.zeros((nj, 3))
    dsig = np.zeros(nj)
    ge = np.zeros((nj, 3))
    sx, sy, sz, tx, ty, tz, ax, ay, az, bx, by, bz = _columns(xn, nxt, ka, kb, sigma)
    nseg = _n_segments(nxt)
    # the finite segments, one loop: the bound vortices a_k -> b_k (weight Gamma_k), then the node
    # filaments s_f -> t_f, f < nseg (weight wnode_f); their start and end nodes
    nfin = nk + nseg
    fsx, fsy, fsz = np.concatenate((ax, sx[:nseg])), np.concatenate((ay, sy[:nseg])), np.concatenate((az, sz[:nseg]))
    ftx, fty, ftz = np.concatenate((bx, tx[:nseg])), np.concatenate((by, ty[:nseg])), np.concatenate((bz, tz[:nseg]))
    fw = np.concatenate((gamma, wnode[:nseg]))
    fstart = np.empty(nfin, dtype=np.int64)
    fend = np.empty(nfin, dtype=np.int64)
    for k in range(nk):
        fstart[k], fend[k] = ka[k], kb[k]
    for f in range(nseg):
        fstart[nk + f], fend[nk + f] = f, nxt[f]
    ex, ey, ez = e[0], e[1], e[2]
    mirror = 1.0 * symmetric                 # a bool or the image sign, as leg_aic_matrix
    inv_sigma = 1.0 / sigma
    for j in prange(nj):
        gnode = np.zeros((nn, 3))       # d R_j / d node points (stretched x), weighted
        gseg = np.empty((6, nfin))      # finite segments' start (0:3) and end (3:6) gradients
        gsemi = np.empty((3, nn - nseg))  # wake legs' start gradients
        cx0, cy, cz = cp[j, 0], cp[j, 1], cp[j, 2]
        px = sigma * cx0
        nx0, ny, nz = nrm[j, 0], nrm[j, 1], nrm[j, 2]
        nx = sigma * nx0
        gcx, gcy, gcz = 0.0, 0.0, 0.0
        vsx, vsy, vsz = 0.0, 0.0, 0.0
        gex, gey, gez = 0.0, 0.0, 0.0
        ds = 0.0
        for m in range(nfin):
            g = fw[m]
            wx, wy, wz, cgx, cgy, cgz, gsx, gsy, gsz, gtx, gty, gtz = _segment_pair_vgrad(
                px, cy, cz, fsx[m], fsy[m], fsz[m], ftx[m], fty[m], ftz[m], nx, ny, nz, mirror)
            gcx += g * cgx
            gcy += g * cgy
            gcz += g * cgz
            vsx += g * wx
            vsy += g * wy
            vsz += g * wz
            ds += g * (gsx * fsx[m] + gtx * ftx[m])
            gseg[0, m] = g * gsx
            gseg[1, m] = g * gsy
            gseg[2, m] = g * gsz
            gseg[3, m] = g * gtx
            gseg[4, m] = g * gty
            gseg[5, m] = g * gtz
        for f in range(nseg, nn):
            g = wnode[f]
            vx, vy, vz, rx_, ry_, rz_, e1x, e1y, e1z = _semi_dir_vgrad(
                px, cy, cz, sx[f], sy[f], sz[f], ex, ey, ez, nx, ny, nz)
            ux, uy, uz, mx_, my_, mz_, e2x, e2y, e2z = _semi_dir_vgrad(
                px, cy, cz, sx[f], -sy[f], sz[f], ex, -ey, ez, nx, ny, nz)
            # v = w(q, e) - w(q', e'): d/d p = grad_r - grad_r', d/d q = -grad_r + flipped grad_r'
            gsx, gsy, gsz = -rx_ + mirror * mx_, -ry_ - mirror * my_, -rz_ + mirror * mz_
            gcx += g * (rx_ - mirror * mx_)
            gcy += g * (ry_ - mirror * my_)
            gcz += g * (rz_ - mirror * mz_)
            vsx += g * (vx - mirror * ux)
            vsy += g * (vy - mirror * uy)
            vsz += g * (vz - mirror * uz)
            gex += g * (e1x - mirror * e2x)
            gey += g * (e1y + mirror * e2y)
            gez += g * (e1z - mirror * e2z)
            ds += g * gsx * sx[f]
            gsemi[0, f - nseg] = g * gsx
            gsemi[1, f - nseg] = g * gsy
            gsemi[2, f - nseg] = g * gsz
        for m in range(nfin):
            for q in range(3):
                gnode[fstart[m], q] += gseg[q, m]
                gnode[fend[m], q] += gseg[3 + q, m]
        for f in range(nseg, nn):
            for q in range(3):
                gnode[f, q] += gsemi[q, f - nseg]
        if want_jac:
            row = jac[j]
            row[:] = 0.0
            for f in range(nn):                      # nodes -> corners, stretched x -> physical
                for m in range(2):
                    c = 3 * node_corners[f, m]
                    w = node_weights[f, m]
                    row[c] += w * sigma * gnode[f, 0]
                    row[c + 1] += w * gnode[f, 1]
                    row[c + 2] += w * gnode[f, 2]
        # d R / d sigma: stretched x of every point (x' = sigma x: d x' / d sigma = x' / sigma) and of n
        dsig[j] = (ds + gcx * px) * inv_sigma + vsx * nx0
        gcp[j, 0] = sigma * gcx
        gcp[j, 1] = gcy
        gcp[j, 2] = gcz
        gn[j, 0] = sigma * vsx
        gn[j, 1] = vsy
        gn[j, 2] = vsz
        ge[j, 0] = gex
        ge[j, 1] = gey
        ge[j, 2] = gez
    return jac, gcp, gn, dsig, ge
