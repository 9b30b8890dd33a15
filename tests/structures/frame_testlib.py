"""Shared pieces of the frame-graph tests: closed-form trees of straight cantilever segments, hand
rigid-body mass properties and the round-off bounds of a FrameModel solve."""
import numpy as np

from aeroelastic_components.structures.frame_graph import BeamChain
from aeroelastic_components.structures.material import Material
from tests.tolerances import gamma, lu_solve_bound

STEEL = Material(E=210.0e9, G=81.0e9, nu=0.3, rho=7850.0, yield_stress=250.0e6, name="steel")


# A T frame: inner wing root -> J, outer wing J -> tip (swept, dihedral), a boom aft and down from the
# wing joint J (orientation v = +z), a fin on the boom end; sections (SECTION_KEYS), points (m), loads
# (F N, M N m) per point. T_SEGMENTS: (start, end, section, orientation v); the tests add the material.
T_WING = dict(A=0.012, I1=4.0e-5, I2=1.2e-5, I12=0.0, J=2.5e-5, shear_area_1=0.005, shear_area_2=0.004)
T_OUTER = dict(A=0.008, I1=2.0e-5, I2=0.6e-5, I12=0.0, J=1.2e-5, shear_area_1=0.003, shear_area_2=0.0025)
T_BOOM = dict(A=0.004, I1=3.0e-6, I2=5.0e-6, I12=0.0, J=6.0e-6, shear_area_1=0.002, shear_area_2=0.002)
T_FIN = dict(A=0.005, I1=8.0e-6, I2=2.0e-6, I12=0.0, J=3.0e-6, shear_area_1=0.002, shear_area_2=0.0018)
T_POINTS = {"root": (0.0, 0.0, 0.0), "J": (0.0, 6.0, 0.0), "tip": (0.5, 12.0, 0.4),
            "boom": (5.0, 6.0, -0.6), "fin": (5.5, 6.0, 2.0)}
T_LOADS = {"tip": (np.array([120.0, -60.0, 900.0]), np.array([40.0, -300.0, 25.0])),
           "boom": (np.array([0.0, 80.0, -400.0]), np.array([0.0, 0.0, 0.0])),
           "fin": (np.array([30.0, 250.0, 50.0]), np.array([-20.0, 10.0, 0.0]))}


def t_segments(wing_material, boom_material):
    """The T frame's segments (start, end, section, material, orientation v)."""
    return [("root", "J", T_WING, wing_material, (1.0, 0.0, 0.0)), ("J", "tip", T_OUTER, wing_material, (1.0, 0.0, 0.0)),
            ("J", "boom", T_BOOM, boom_material, (0.0, 0.0, 1.0)), ("boom", "fin", T_FIN, wing_material, (1.0, 0.0, 0.0))]


def section_axes(e, v):
    """Element axes (x, y, z) of a straight segment along unit e with orientation vector v (CBEAM)."""
    y = np.asarray(v, dtype=float) - (np.asarray(v, dtype=float) @ e) * e
    y /= np.linalg.norm(y)
    return e, y, np.cross(e, y)


def cantilever_end(e, v, F, M, L, sec, mat):
    """Closed-form end displacement and rotation (global) of a straight clamped segment for end loads F, M.

    Components in the section axes (x = e, y along v, z = x cross y):
      axial  Fa L/EA;  torsion Ma L/GJ
      plane 1: v = Fy L^3/3EI1 + Fy L/(G As1) + Mz L^2/2EI1,  theta_z = Fy L^2/2EI1 + Mz L/EI1
      plane 2: w = Fz L^3/3EI2 + Fz L/(G As2) - My L^2/2EI2,  theta_y = -Fz L^2/2EI2 + My L/EI2
    """
    x, y, z = section_axes(e, v)
    E, G = mat.E, mat.G
    Fa, Fy, Fz = F @ x, F @ y, F @ z
    Ma, My, Mz = M @ x, M @ y, M @ z
    I1, I2 = sec["I1"], sec["I2"]
    d = (Fa * L / (E * sec["A"])) * x
    d = d + (Fy * L ** 3 / (3 * E * I1) + Fy * L / (G * sec["shear_area_1"]) + Mz * L ** 2 / (2 * E * I1)) * y
    d = d + (Fz * L ** 3 / (3 * E * I2) + Fz * L / (G * sec["shear_area_2"]) - My * L ** 2 / (2 * E * I2)) * z
    t = (Ma * L / (G * sec["J"])) * x + (-Fz * L ** 2 / (2 * E * I2) + My * L / (E * I2)) * y \
        + (Fy * L ** 2 / (2 * E * I1) + Mz * L / (E * I1)) * z
    return d, t


def cantilever_uniform_end(e, v, q, L, sec, mat):
    """End displacement and rotation (global) of a straight clamped segment under a uniform load q (3,) N/m.

    Section components (x = e, y along v, z = x cross y): axial q_a L^2/(2EA);
      plane 1: v = q_y L^4/8EI1 + q_y L^2/(2 G As1),  theta_z = q_y L^3/6EI1
      plane 2: w = q_z L^4/8EI2 + q_z L^2/(2 G As2),  theta_y = -q_z L^3/6EI2
    """
    x, y, z = section_axes(e, v)
    E, G, I1, I2 = mat.E, mat.G, sec["I1"], sec["I2"]
    qa, qy, qz = q @ x, q @ y, q @ z
    d = (qa * L ** 2 / (2 * E * sec["A"])) * x \
        + (qy * L ** 4 / (8 * E * I1) + qy * L ** 2 / (2 * G * sec["shear_area_1"])) * y \
        + (qz * L ** 4 / (8 * E * I2) + qz * L ** 2 / (2 * G * sec["shear_area_2"])) * z
    t = (qy * L ** 3 / (6 * E * I1)) * z - (qz * L ** 3 / (6 * E * I2)) * y
    return d, t


def tree_closed_form(points, segments, loads, root, joints=()):
    """Displacements and rotations of the points of a clamped tree of straight segments (superposition).

    points {name: (3,)}; segments [(start, end, sec, mat, v)], the tree rooted at ``root`` (clamped);
    loads {name: (F (3,), M (3,))} at points; joints [(point, h unit, k)]: a rotational spring at the
    start of the segments leaving ``point`` downstream (theta jumps by h (h . M_sub) / k).
    Each segment end carries the resultant of all loads beyond it (statically determinate tree):
    F_sub = sum F, M_sub = sum (x_k - x_end) x F_k + M_k; the end moves as the start's rigid motion
    plus its own cantilever deflection.
    """
    children = {}
    for s in segments:
        children.setdefault(s[0], []).append(s)

    def downstream(p):
        out = [p]
        for s in children.get(p, []):
            out += downstream(s[1])
        return out

    def resultant(p, about):
        F, M = np.zeros(3), np.zeros(3)
        for k in downstream(p):
            if k in loads:
                Fk, Mk = (np.asarray(a, dtype=float) for a in loads[k])
                F, M = F + Fk, M + Mk + np.cross(np.asarray(points[k]) - about, Fk)
        return F, M

    jmap = {p: (np.asarray(h, dtype=float), k) for p, h, k in joints}
    out = {root: (np.zeros(3), np.zeros(3))}

    def walk(p):
        u0, t0 = out[p]
        if p in jmap:
            h, k = jmap[p]
            # the moment the joint carries: the loads beyond it (none is applied at the joint itself)
            Mc = sum((resultant(s[1], np.asarray(points[p]))[1] for s in children.get(p, [])), np.zeros(3))
            t0 = t0 + h * (h @ Mc) / k
        for start, end, sec, mat, v in children.get(p, []):
            r = np.asarray(points[end]) - np.asarray(points[start])
            L = np.linalg.norm(r)
            F, M = resultant(end, np.asarray(points[end]))
            d, t = cantilever_end(r / L, v, F, M, L, sec, mat)
            out[end] = (u0 + np.cross(t0, r) + d, t0 + t)
            walk(end)

    walk(root)
    return out


def chains_from_segments(points, segments, n_el, first_id=1000, joints=()):
    """Grid ids, coordinates and BeamChains of ``segments`` meshed with n_el elements each.

    Points get ids first_id, first_id + 10, ... (not consecutive, to exercise the id map); at a point
    named in ``joints`` the segments leaving it start at a second, coincident grid (the joint's
    outboard grid, id in ``outboard``). Returns (ids, x, chains, point_id {name: id}, outboard {name: id}).
    """
    point_id = {name: first_id + 10 * k for k, name in enumerate(points)}
    ids, xs = list(point_id.values()), [np.asarray(points[p], dtype=float) for p in points]
    nxt = first_id + 10 * len(points) + 1
    outboard = {}
    for p in joints:
        outboard[p] = nxt
        ids.append(nxt); xs.append(np.asarray(points[p], dtype=float)); nxt += 1
    chains = []
    for k, (start, end, sec, mat, v) in enumerate(segments):
        a, b = np.asarray(points[start], dtype=float), np.asarray(points[end], dtype=float)
        inner = []
        for i in range(1, n_el):
            ids.append(nxt); xs.append(a + (b - a) * i / n_el); inner.append(nxt); nxt += 1
        first = outboard.get(start, point_id[start])
        chains.append(BeamChain(f"seg{k}_{start}_{end}", (first, *inner, point_id[end]), sec, mat, tuple(v)))
    return tuple(ids), np.array(xs), chains, point_id, outboard


def frame_solve_bound(model, q, q_idx=None, assembly_terms=128):
    """Componentwise bound (6 n,) on |u_computed - u| of a FrameModel solve q (n_q,) on the dofs q_idx
    (default free_q): lu_solve_bound of K_qq[q_idx, q_idx] at q[q_idx], mapped by |T| (tests/tolerances.py).
    ``assembly_terms``: the products summed into one entry of T^T K T (12 x 12 element transformation,
    the elements at a node, the links' arms): 128 covers the tests' frames."""
    q_idx = model.free_q if q_idx is None else q_idx
    K = model.K_qq[q_idx][:, q_idx]
    return abs(model.T[:, q_idx]) @ lu_solve_bound(K, q[q_idx], assembly_terms)


def reaction_tolerance(model, u, F, M, about):
    """Bounds (tol_F, tol_M) on how far the SPC reaction resultant of the computed u is from -(F, M),
    the applied resultant about ``about``.

    The reaction is K u - f at the SPC dofs; the computed u solves its equations up to the backward
    error dK u, |dK u| <= gamma_3w |L||U||u| + gamma_m |K||u| (Higham Thm 9.4), which the statics of
    the whole structure carries to the support, each node's part with its lever arm (the argument of
    tests/tolerances.py's equilibrium_bound); gamma_100 covers 3w (w ~ 30 entries per factor row of
    these banded frames, growth ~ 1) and the assembly. The applied resultant's own sum: gamma_10 of it.
    """
    Ku = (abs(model.K) @ np.abs(u)).reshape(-1, 6)
    arm = np.linalg.norm(model.graph.x - about, axis=1)
    tol_F = gamma(100) * np.sum(np.linalg.norm(Ku[:, :3], axis=1)) + gamma(10) * np.linalg.norm(F)
    tol_M = gamma(100) * np.sum(np.linalg.norm(Ku[:, 3:], axis=1) + arm * np.linalg.norm(Ku[:, :3], axis=1)) \
        + gamma(10) * np.linalg.norm(M)
    return tol_F, tol_M


def line_mass_properties(x0, x1, mu, j, about):
    """Hand rigid-body properties of a straight line mass mu (kg/m) from x0 to x1 with polar inertia j
    (kg m) about its axis: mass, first moment about ``about`` (3,), inertia tensor about ``about`` (3, 3)."""
    d = np.asarray(x1, dtype=float) - np.asarray(x0, dtype=float)
    L = np.linalg.norm(d)
    e = d / L
    c = 0.5 * (np.asarray(x0) + np.asarray(x1)) - about
    m = mu * L
    inertia = m * (c @ c * np.eye(3) - np.outer(c, c)) + m * L * L / 12.0 * (np.eye(3) - np.outer(e, e)) \
        + j * L * np.outer(e, e)
    return m, m * c, inertia


def point_mass_properties(p, m, J, about):
    """Mass, first moment and inertia tensor about ``about`` of a point mass m at p with own inertia J."""
    c = np.asarray(p, dtype=float) - about
    return m, m * c, m * (c @ c * np.eye(3) - np.outer(c, c)) + np.asarray(J, dtype=float)


def rigid_mass_matrix(mass, first, inertia):
    """6 x 6 rigid-body mass about the point the properties refer to (unit translations, unit rotations)."""
    S = np.array([[0.0, -first[2], first[1]], [first[2], 0.0, -first[0]], [-first[1], first[0], 0.0]])
    return np.block([[mass * np.eye(3), -S], [S, inertia]])


def resultant(f, x, about):
    """Force and moment resultant (6,) about ``about`` of nodal loads f (6 n,) at grids x (n, 3)."""
    f = np.asarray(f).reshape(-1, 6)
    F = f[:, :3].sum(axis=0)
    M = f[:, 3:].sum(axis=0) + np.cross(x - about, f[:, :3]).sum(axis=0)
    return np.concatenate([F, M])


def resultant_scale(f, x, about):
    """Sizes (2,) of the terms a resultant sums: sum |F| and sum (|M| + |r x F|) (for relative balance)."""
    f = np.asarray(f).reshape(-1, 6)
    return (np.abs(f[:, :3]).sum(),
            np.abs(f[:, 3:]).sum() + np.abs(np.cross(x - about, f[:, :3])).sum())


__all__ = ["STEEL", "cantilever_end", "cantilever_uniform_end", "tree_closed_form", "chains_from_segments", "frame_solve_bound", "reaction_tolerance",
           "line_mass_properties", "point_mass_properties", "rigid_mass_matrix", "resultant", "resultant_scale",
           "gamma"]
