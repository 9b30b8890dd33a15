"""Numba-free, complex-safe reference of the horseshoe influence matrix (vortex_kernels.aic_matrix).

Same formulas and vortex core as the compiled kernel, in numpy broadcasting: O(n^2) memory, so for
small meshes only (complex-step checks of the components, and an independent check of the kernel).
"""
import numpy as np

INV4PI = 1.0 / (4.0 * np.pi)
CORE = 1e-10


def _norm(v):
    return np.sqrt(np.sum(v * v, axis=-1))


def _bound(p, a, b):
    r1 = p[:, None, :] - a[None]
    r2 = p[:, None, :] - b[None]
    n1, n2 = _norm(r1), _norm(r2)
    d = np.sum(r1 * r2, axis=-1)
    ab = n1 * n2
    ok = (ab + d).real > CORE * ab.real
    den = np.where(ok, ab * (ab + d), 1.0)
    k = np.where(ok, INV4PI * (n1 + n2) / den, 0.0)
    return k[..., None] * np.cross(r1, r2)


def _semi(p, q):
    r = p[:, None, :] - q[None]
    a = _norm(r)
    t = a - r[..., 0]
    ok = t.real > CORE * a.real
    L = np.where(ok, INV4PI / np.where(ok, a * t, 1.0), 0.0)
    z = np.zeros_like(L)
    return np.stack([z, -r[..., 2] * L, r[..., 1] * L], axis=-1)


def horseshoe_velocities(p, a, b):
    """(n_p, n_k, 3) velocities at points p of unit horseshoes +inf -> a -> b -> +inf."""
    return _bound(p, a, b) + _semi(p, b) - _semi(p, a)


def aic_matrix_reference(cp, nrm, pa, pb, mach, symmetric):
    """Complex-safe AIC; ``mach`` may be complex (sigma = (1 - M^2)^-1/2)."""
    sigma = 1.0 / np.sqrt(1.0 - mach * mach)
    s = np.array([sigma, 1.0, 1.0])
    p, n, a, b = cp * s, nrm * s, pa * s, pb * s
    v = horseshoe_velocities(p, a, b)
    if symmetric:
        m = np.array([1.0, -1.0, 1.0])
        v = v + horseshoe_velocities(p, b * m, a * m)
    return np.einsum("jkd,jd->jk", v, n)


def _semi_dir(p, q, e):
    """(n_p, n_q, 3) velocities of unit semi-infinite filaments from q along the unit vector e."""
    r = p[:, None, :] - q[None]
    a = _norm(r)
    t = a - np.sum(r * e, axis=-1)
    ok = t.real > CORE * a.real
    L = np.where(ok, INV4PI / np.where(ok, a * t, 1.0), 0.0)
    return L[..., None] * np.cross(np.broadcast_to(e, r.shape), r)


def leg_velocities_reference(p, xn, nxt, ka, kb, e, sigma, symmetric):
    """Physical velocities (n_p, n_k, 3) at points p (m) of the unit horseshoes with trailing nodes
    (trailing_leg_kernels.leg_aic_matrix's twin): xn (n_nodes, 3) node points, nxt next node or -1,
    ka, kb bound-vortex end nodes, e (3,) stretched unit wake direction; sigma may be complex;
    symmetric the y = 0 image's circulation sign (True / 1.0, False / 0.0, -1.0)."""
    s = np.array([1.0, 1.0, 1.0], dtype=np.result_type(sigma, float))
    s[0] = sigma
    ps, xs = p * s, xn * s
    seg = nxt >= 0
    end = np.where(seg[:, None], xs[np.where(seg, nxt, 0)], xs)
    m = np.array([1.0, -1.0, 1.0])
    fil = np.where(seg[None, :, None], _bound(ps, xs, end), _semi_dir(ps, xs, e))
    bnd = _bound(ps, xs[ka], xs[kb])
    if symmetric:                   # the image, with its circulation sign (-1: an antisymmetric half model)
        image = 1.0 * symmetric
        fil = fil + image * np.where(seg[None, :, None], _bound(ps, end * m, xs * m), -_semi_dir(ps, xs * m, e * m))
        bnd = bnd + image * _bound(ps, xs[kb] * m, xs[ka] * m)
    tail = [None] * len(nxt)
    for f in range(len(nxt) - 1, -1, -1):
        tail[f] = fil[:, f] + (tail[nxt[f]] if nxt[f] >= 0 else 0.0)
    tail = np.stack(tail, axis=1)
    v = bnd + tail[:, kb] - tail[:, ka]
    return v * s
