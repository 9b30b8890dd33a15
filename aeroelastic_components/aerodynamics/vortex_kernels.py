"""Compiled horseshoe-vortex kernels: influence matrix and its geometry derivatives.

Conventions (see box_geometry.py for the box points)
- Unit free-stream speed: circulations are Gamma / V (m), induced velocities are v / V.
- Horseshoe k: semi-infinite leg from +infinity (along +x, the body-axis free-stream
  direction) to A_k, bound vortex A_k -> B_k, leg B_k -> +infinity. Biot-Savart (Katz &
  Plotkin 2001, eq. 10.115 for the finite segment, written in the form
  v = (r1 x r2) (|r1| + |r2|) / (4 pi |r1||r2| (|r1||r2| + r1.r2)) that is regular on the
  extension of the segment; semi-infinite leg v = (e x r) / (4 pi |r| (|r| - e.r))).
- Vortex core: a point ON a filament (finite segment: |r1||r2| + r1.r2 <= 1e-10 |r1||r2|;
  semi-infinite leg: |r| - e.r <= 1e-10 |r|, i.e. on the leg line downstream of its start)
  gets zero velocity from that filament (and zero gradient), never NaN.
- Mirror image in y = 0 (``symmetric``): the image of horseshoe k has the corners mirrored
  (y -> -y) and the bound vortex reversed, B'_k -> A'_k, with the same Gamma; a mirrored
  box's normal would be (n_x, -n_y, n_z) (only needed when it receives, i.e. never in a
  half model).
- Compressibility (Goethert / Prandtl-Glauert): the kernels take points already stretched,
  x' = sigma x with sigma = 1 / beta; the physical normalwash is v' . (sigma n_x, n_y, n_z)
  because u = u' / beta (linearised potential phi(x, y, z) = Phi(x / beta, y, z)).
"""
import numpy as np
from numba import njit, prange

import aeroelastic_components.common.numba_registries  # noqa: F401  (numba's start-up with the import)

INV4PI = 1.0 / (4.0 * np.pi)
CORE = 1e-10
TREFFTZ_BLOCKS = 32        # parallel blocks of points in trefftz_drag_gradients (>= the threads)


# The pair kernels are branch-free (the vortex core is a select, not an early return) and inlined,
# so that LLVM vectorises the loops over the vortices k of aic_matrix and aic_gamma_derivatives
# (an early return would keep the loop scalar; the select gives the same values).

@njit(cache=True, inline="always")
def _bound(px, py, pz, ax, ay, az, bx, by, bz):
    """Velocity of a unit finite segment a -> b at p (stable form, zero on the segment)."""
    r1x, r1y, r1z = px - ax, py - ay, pz - az
    r2x, r2y, r2z = px - bx, py - by, pz - bz
    a = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    b = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    d = r1x * r2x + r1y * r2y + r1z * r2z
    ab = a * b
    ok = ab + d > CORE * ab and ab != 0.0
    k = INV4PI * (a + b) / (ab * (ab + d) if ok else 1.0) if ok else 0.0
    return (k * (r1y * r2z - r1z * r2y), k * (r1z * r2x - r1x * r2z), k * (r1x * r2y - r1y * r2x))


@njit(cache=True, inline="always")
def _semi(px, py, pz, qx, qy, qz):
    """Velocity of a unit semi-infinite filament from q to +infinity along +x, at p."""
    rx, ry, rz = px - qx, py - qy, pz - qz
    a = np.sqrt(rx * rx + ry * ry + rz * rz)
    t = a - rx
    ok = t > CORE * a and a != 0.0
    L = INV4PI / (a * t if ok else 1.0) if ok else 0.0
    return 0.0, -rz * L, ry * L


@njit(cache=True, inline="always")
def horseshoe_velocity(px, py, pz, ax, ay, az, bx, by, bz):
    """Velocity at p of a unit horseshoe (+inf -> a -> b -> +inf)."""
    v1 = _bound(px, py, pz, ax, ay, az, bx, by, bz)
    v2 = _semi(px, py, pz, bx, by, bz)
    v3 = _semi(px, py, pz, ax, ay, az)
    return v1[0] + v2[0] - v3[0], v1[1] + v2[1] - v3[1], v1[2] + v2[2] - v3[2]


@njit(cache=True, inline="always")
def _bound_vgrad(px, py, pz, ax, ay, az, bx, by, bz, nx, ny, nz):
    """Velocity of the unit segment a -> b at p (as _bound) and the gradients of n . v w.r.t.
    r1 = p - a and r2 = p - b, in one pass (9 values)."""
    r1x, r1y, r1z = px - ax, py - ay, pz - az
    r2x, r2y, r2z = px - bx, py - by, pz - bz
    a = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    b = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    d = r1x * r2x + r1y * r2y + r1z * r2z
    ab = a * b
    ok = ab + d > CORE * ab and ab != 0.0
    on = 1.0 if ok else 0.0                   # in the core: zero, from finite stand-ins below
    a, b, d = (a, b, d) if ok else (1.0, 1.0, 0.0)
    ab = a * b
    N = a + b
    Dn = ab * (ab + d)
    K = on * INV4PI * N / Dn
    Ka = on * INV4PI * (1.0 / Dn - N * b * (2.0 * ab + d) / (Dn * Dn))
    Kb = on * INV4PI * (1.0 / Dn - N * a * (2.0 * ab + d) / (Dn * Dn))
    Kd = -on * INV4PI * N * ab / (Dn * Dn)
    # t = n . (r1 x r2); grad_r1 t = r2 x n, grad_r2 t = n x r1
    cx, cy, cz = r1y * r2z - r1z * r2y, r1z * r2x - r1x * r2z, r1x * r2y - r1y * r2x
    t = nx * cx + ny * cy + nz * cz
    g1x = t * (Ka * r1x / a + Kd * r2x) + K * (r2y * nz - r2z * ny)
    g1y = t * (Ka * r1y / a + Kd * r2y) + K * (r2z * nx - r2x * nz)
    g1z = t * (Ka * r1z / a + Kd * r2z) + K * (r2x * ny - r2y * nx)
    g2x = t * (Kb * r2x / b + Kd * r1x) + K * (ny * r1z - nz * r1y)
    g2y = t * (Kb * r2y / b + Kd * r1y) + K * (nz * r1x - nx * r1z)
    g2z = t * (Kb * r2z / b + Kd * r1z) + K * (nx * r1y - ny * r1x)
    return K * cx, K * cy, K * cz, g1x, g1y, g1z, g2x, g2y, g2z


@njit(cache=True, inline="always")
def _semi_vgrad(px, py, pz, qx, qy, qz, nx, ny, nz):
    """Velocity of the semi-infinite filament from q (as _semi) and the gradient of n . v w.r.t.
    r = p - q, in one pass (6 values)."""
    rx, ry, rz = px - qx, py - qy, pz - qz
    a = np.sqrt(rx * rx + ry * ry + rz * rz)
    t = a - rx
    ok = t > CORE * a and a != 0.0
    a, t = (a, t) if ok else (1.0, 1.0)
    L = (INV4PI if ok else 0.0) / (a * t)
    s = ry * nz - rz * ny          # n . (e x r)
    f = -L * L / INV4PI            # grad L = f grad(a t)
    h = (2.0 * a - rx) / a         # grad(a t) = h r - a e
    return 0.0, -rz * L, ry * L, s * f * (h * rx - a), L * nz + s * f * h * ry, -L * ny + s * f * h * rz


@njit(cache=True, inline="always")
def horseshoe_velocity_grad(px, py, pz, ax, ay, az, bx, by, bz, nx, ny, nz):
    """Velocity at p of a unit horseshoe (as horseshoe_velocity) and the gradients of its normalwash
    n . v w.r.t. p, a and b, in one pass: 12 values (v, then the gradients), for the derivative kernel."""
    v1x, v1y, v1z, g1x, g1y, g1z, g2x, g2y, g2z = _bound_vgrad(px, py, pz, ax, ay, az, bx, by, bz, nx, ny, nz)
    v2x, v2y, v2z, sbx, sby, sbz = _semi_vgrad(px, py, pz, bx, by, bz, nx, ny, nz)
    v3x, v3y, v3z, sax, say, saz = _semi_vgrad(px, py, pz, ax, ay, az, nx, ny, nz)
    return (v1x + v2x - v3x, v1y + v2y - v3y, v1z + v2z - v3z,
            g1x + g2x + sbx - sax, g1y + g2y + sby - say, g1z + g2z + sbz - saz,
            -g1x + sax, -g1y + say, -g1z + saz,
            -g2x - sbx, -g2y - sby, -g2z - sbz)


@njit(cache=True)
def _stretched_columns(pa, pb, sigma):
    """The bound-vortex ends as contiguous coordinate columns (the vortex loops read them with
    unit stride), x stretched by sigma: ax, ay, az, bx, by, bz (n_k,) each."""
    return (sigma * pa[:, 0], np.ascontiguousarray(pa[:, 1]), np.ascontiguousarray(pa[:, 2]),
            sigma * pb[:, 0], np.ascontiguousarray(pb[:, 1]), np.ascontiguousarray(pb[:, 2]))


@njit(cache=True, parallel=True, fastmath=False)
def aic_matrix(cp, nrm, pa, pb, sigma, symmetric):
    """Aerodynamic influence coefficients A_jk = v_k(C_j) . n_j (physical normalwash).

    Parameters
    ----------
    cp, nrm : (n_j, 3) control points (m) and unit normals of the receiving boxes
    pa, pb  : (n_k, 3) ends of the bound vortices (m)
    sigma   : 1 / beta, Goethert stretching of x
    symmetric : add the mirror image in y = 0

    Returns
    -------
    (n_j, n_k) normalwash at C_j per unit Gamma_k / V
    """
    nj = cp.shape[0]
    nk = pa.shape[0]
    out = np.empty((nj, nk))
    ax, ay, az, bx, by, bz = _stretched_columns(pa, pb, sigma)
    for j in prange(nj):
        px, py, pz = sigma * cp[j, 0], cp[j, 1], cp[j, 2]
        nx, ny, nz = sigma * nrm[j, 0], nrm[j, 1], nrm[j, 2]
        row = out[j]
        for k in range(nk):
            vx, vy, vz = horseshoe_velocity(px, py, pz, ax[k], ay[k], az[k], bx[k], by[k], bz[k])
            row[k] = vx * nx + vy * ny + vz * nz
        if symmetric:
            for k in range(nk):
                vx, vy, vz = horseshoe_velocity(px, py, pz, bx[k], -by[k], bz[k], ax[k], -ay[k], az[k])
                row[k] += vx * nx + vy * ny + vz * nz
    return out


@njit(cache=True, parallel=True, fastmath={"reassoc"})
def aic_gamma_derivatives(cp, nrm, pa, pb, gamma, sigma, symmetric, corners, n_points, want_jac=True, out=None):
    """Derivatives of the normalwash R_j = sum_k A_jk Gamma_k w.r.t. the geometry.

    out : None or a C-contiguous float (n_j, 3 n_points) array that receives jac_vortex (it is
          overwritten: the component's own subjacobian, no 8 n_j 3 n_points-byte temporary and copy)

    Per receiving box j, one vectorised pass over the vortices k (gradients w.r.t. the bound-vortex
    ends into a (6, n_k) buffer; the sums over k reassociated, round-off 1e-14 of the largest
    entry) and one pass that scatters the buffer into the corners of the boxes.

    Returns
    -------
    jac_vortex : (n_j, 3 n_points) d R_j / d corners through the bound-vortex ends of all boxes
                 (a_k = 0.75 P00 + 0.25 P10, b_k = 0.75 P01 + 0.25 P11), ``out`` if given;
                 (1, 1) zeros if not want_jac
    grad_cp    : (n_j, 3) d R_j / d C_j (physical coordinates)
    grad_n     : (n_j, 3) d R_j / d n_j (unit normal treated as independent)
    d_sigma    : (n_j,) d R_j / d sigma
    """
    nj = cp.shape[0]
    nk = pa.shape[0]
    if not want_jac:
        jac = np.zeros((1, 1))
    elif out is None:
        jac = np.empty((nj, 3 * n_points))
    else:
        jac = out
    gcp = np.zeros((nj, 3))
    gn = np.zeros((nj, 3))
    dsig = np.zeros(nj)
    ax, ay, az, bx, by, bz = _stretched_columns(pa, pb, sigma)
    mirror = 1.0 if symmetric else 0.0
    inv_sigma = 1.0 / sigma
    for j in prange(nj):
        ends = np.empty((6, nk))          # d R_j / d (a_k, b_k), physical, times Gamma_k
        cx0, cy, cz = cp[j, 0], cp[j, 1], cp[j, 2]
        px = sigma * cx0
        nx0, ny, nz = nrm[j, 0], nrm[j, 1], nrm[j, 2]
        nx = sigma * nx0
        gcx = 0.0
        gcy = 0.0
        gcz = 0.0
        vsx = 0.0
        vsy = 0.0
        vsz = 0.0
        ds = 0.0
        for k in range(nk):
            g = gamma[k]
            # velocity and normalwash gradient in one pass (horseshoe_velocity_grad); the image
            # (first point b mirrored, second a mirrored) is weighted by ``mirror``, not branched on
            vx, vy, vz, gpx, gpy, gpz, gax, gay, gaz, gbx, gby, gbz = horseshoe_velocity_grad(
                px, cy, cz, ax[k], ay[k], az[k], bx[k], by[k], bz[k], nx, ny, nz)
            ux, uy, uz, mpx, mpy, mpz, m_bx, m_by, m_bz, m_ax, m_ay, m_az = horseshoe_velocity_grad(
                px, cy, cz, bx[k], -by[k], bz[k], ax[k], -ay[k], az[k], nx, ny, nz)
            vx += mirror * ux
            vy += mirror * uy
            vz += mirror * uz
            gpx += mirror * mpx
            gpy += mirror * mpy
            gpz += mirror * mpz
            gax += mirror * m_ax
            gay -= mirror * m_ay
            gaz += mirror * m_az
            gbx += mirror * m_bx
            gby -= mirror * m_by
            gbz += mirror * m_bz
            # stretched-space gradients -> physical: x component times sigma
            ds_k = gpx * cx0 + (gax * ax[k] + gbx * bx[k]) * inv_sigma
            gcx += g * gpx
            gcy += g * gpy
            gcz += g * gpz
            vsx += g * vx
            vsy += g * vy
            vsz += g * vz
            ds += g * (ds_k + vx * nx0)
            ends[0, k] = g * sigma * gax
            ends[1, k] = g * gay
            ends[2, k] = g * gaz
            ends[3, k] = g * sigma * gbx
            ends[4, k] = g * gby
            ends[5, k] = g * gbz
        if want_jac:
            row = jac[j]
            row[:] = 0.0
            for k in range(nk):                      # into the corners of box k
                c00 = 3 * corners[k, 0]
                c01 = 3 * corners[k, 1]
                c10 = 3 * corners[k, 2]
                c11 = 3 * corners[k, 3]
                for q in range(3):
                    row[c00 + q] += 0.75 * ends[q, k]
                    row[c10 + q] += 0.25 * ends[q, k]
                    row[c01 + q] += 0.75 * ends[3 + q, k]
                    row[c11 + q] += 0.25 * ends[3 + q, k]
        gcp[j, 0] = sigma * gcx
        gcp[j, 1] = gcy
        gcp[j, 2] = gcz
        gn[j, 0] = sigma * vsx
        gn[j, 1] = vsy
        gn[j, 2] = vsz
        dsig[j] = ds
    return jac, gcp, gn, dsig


@njit(cache=True, parallel=True, fastmath={"reassoc"})
def trefftz_normalwash(py, pz, vy, vz, vgam):
    """Trefftz-plane velocity (v, w) at points (py, pz) of 2-D point vortices.

    A vortex of strength g at (y0, z0) with its axis along +x induces
    (v, w) = g / (2 pi) (-(z - z0), (y - y0)) / r^2; a point at a vortex gets zero.
    Returns (n_p, 2) velocities (v, w); no (n_p, n_v) matrix is formed.
    """
    n = py.shape[0]
    m = vy.shape[0]
    out = np.zeros((n, 2))
    inv2pi = 0.5 / np.pi
    for i in prange(n):
        sv = 0.0
        sw = 0.0
        for k in range(m):
            ry = py[i] - vy[k]
            rz = pz[i] - vz[k]
            r2 = ry * ry + rz * rz
            ok = r2 > 0.0                 # (a select: the loop vectorises, its sums reassociated)
            w = (vgam[k] if ok else 0.0) / (r2 if ok else 1.0)
            sv -= w * rz
            sw += w * ry
        out[i, 0] = inv2pi * sv
        out[i, 1] = inv2pi * sw
    return out


@njit(cache=True, inline="always")
def _trefftz_pair(ry, rz, my, mz):
    """Point-vortex pair term of the Trefftz drag, s = (-rz my + ry mz) / r2 with r = p - v and
    r2 = |r|^2, its gradient (d s / d ry, d s / d rz) and the pair's velocity per unit 2 pi
    Gamma, (-rz, ry) / r2; zeros for a point at the vortex (r2 = 0; a select, so the loop over
    the vortices vectorises)."""
    r2 = ry * ry + rz * rz
    ok = r2 > 0.0
    inv = (1.0 if ok else 0.0) / (r2 if ok else 1.0)
    num = -rz * my + ry * mz
    dsy = mz * inv - 2.0 * ry * num * inv * inv
    dsz = -my * inv - 2.0 * rz * num * inv * inv
    return num * inv, dsy, dsz, -rz * inv, ry * inv


@njit(cache=True, parallel=True, fastmath={"reassoc"})
def trefftz_drag_gradients(py, pz, my, mz, vy, vz, vgam, pgam):
    """Gradients of D = -sum_i pgam_i (v_i my_i + w_i mz_i), (v_i, w_i) induced at (py_i, pz_i).

    Returns d D / d (py, pz) (n_p, 2), d D / d (vy, vz) (n_v, 2) and d D / d vgam (n_v,),
    with (my, mz) and pgam held fixed, and the velocities (v, w) (n_p, 2) of trefftz_normalwash
    (for D itself). One pass over the (point, vortex) pairs: the points are
    split into TREFFTZ_BLOCKS blocks, one per parallel iteration, each summing its vortex gradients
    into its own row of a (blocks, n_v) buffer (no race, no (n_p, n_v) temporary), summed at the end.
    """
    n = py.shape[0]
    m = vy.shape[0]
    inv2pi = 0.5 / np.pi
    n_blk = min(n, TREFFTZ_BLOCKS)
    gp = np.zeros((n, 2))
    vw = np.zeros((n, 2))
    bv = np.zeros((n_blk, 3, m))          # per block: -sum_i pgam_i d s_ik / d (ry, rz), sum_i pgam_i s_ik
    for blk in prange(n_blk):
        for i in range(blk * n // n_blk, (blk + 1) * n // n_blk):
            sy = 0.0
            sz = 0.0
            sv = 0.0
            sw = 0.0
            pg = pgam[i]
            for k in range(m):
                s_ik, dsy, dsz, uv, uw = _trefftz_pair(py[i] - vy[k], pz[i] - vz[k], my[i], mz[i])
                sy += vgam[k] * dsy
                sz += vgam[k] * dsz
                sv += vgam[k] * uv
                sw += vgam[k] * uw
                bv[blk, 0, k] -= pg * dsy
                bv[blk, 1, k] -= pg * dsz
                bv[blk, 2, k] += pg * s_ik
            gp[i, 0] = -pg * inv2pi * sy
            gp[i, 1] = -pg * inv2pi * sz
            vw[i, 0] = inv2pi * sv
            vw[i, 1] = inv2pi * sw
    tot = bv.sum(axis=0)
    gv = np.empty((m, 2))
    gv[:, 0] = -vgam * inv2pi * tot[0]
    gv[:, 1] = -vgam * inv2pi * tot[1]
    gg = -inv2pi * tot[2]
    return gp, gv, gg, vw
