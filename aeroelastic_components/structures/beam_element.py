"""3D two-node Timoshenko beam element (6 dof per node), vectorised over elements.

Formulation (flexibility method, exact for end loads): the element is a cantilever
clamped at node A and loaded at node B by the end loads F_B = [N, Vy, Vz, T, My, Mz]
(element axes). Its complementary energy

    U* = 1/2 int_0^L [ N^2/(EA) + T^2/(GJ) + Vy^2/(G As1) + Vz^2/(G As2) + m^T C m ] dx,
    m(x) = [My_B - (L - x) Vz,  Mz_B + (L - x) Vy],   C = D^-1,
    D = E [[I2, -I12], [-I12, I1]]   (moment-curvature of the section, (My, Mz) vs (ky, kz)),

gives the 6 x 6 flexibility f = d2U*/dF_B2 in closed form; K_BB = f^-1. With
B = [-Gamma Lam6, Lam6] (relative deformation of B w.r.t. the rigid motion of A, in element
axes) the 12 x 12 global element stiffness is K_e = B^T K_BB B. For I12 = 0 this is the
classical Timoshenko element (Przemieniecki, Theory of Matrix Structural Analysis, 1968,
sec. 5.6): e.g. K_22 = 12 E I1 / (L^3 (1 + phi1)), phi1 = 12 E I1 / (G As1 L^2); infinite shear
area gives 1/(G As) = 0, phi = 0: Euler-Bernoulli with the same code.

Element axes (Nastran CBEAM): x from A to B, y along the part of the orientation vector v
normal to x, z = x cross y. Kinematics: axial strain eps = u' + z ky - y kz with
ky = d(theta_y)/dx, kz = d(theta_z)/dx; shear centre = centroid = node (no offsets).
Everything here is complex-safe (used for element-level complex step).
"""
import numpy as np

# index of the 7 section properties in derivative stacks
PROP_ORDER = ("A", "I1", "I2", "I12", "J", "shear_area_1", "shear_area_2")


def element_frames(xA, xB, v, check=True):
    """Element lengths and direction cosines.

    Parameters
    ----------
    xA, xB : (n, 3) arrays, m
        Node A and node B coordinates of each element.
    v : (n, 3) array
        Orientation vector (need not be unit or normal to the element).
    check : bool
        Raise ValueError for coincident nodes or v parallel to the element.

    Returns
    -------
    L : (n,) element lengths, m
    Lam : (n, 3, 3) rows = element x, y, z unit vectors in global axes (local = Lam @ global)
    """
    d = xB - xA
    L = np.sqrt(np.sum(d * d, axis=1))
    if check:
        Lr = np.real(L)
        scale = max(np.max(np.abs(np.real(xA))) if xA.size else 1.0, 1.0)
        bad = ~(Lr > 1e-12 * scale)
        if np.any(bad):
            k = np.flatnonzero(bad)[0]
            raise ValueError(f"x_struct0: the two nodes of element {k} coincide (length {Lr[k]:.3g} m); "
                             f"element length must be > 0")
    ex = d / L[:, None]
    vp = v - np.sum(v * ex, axis=1)[:, None] * ex
    nv = np.sqrt(np.sum(vp * vp, axis=1))
    if check:
        vn = np.sqrt(np.sum(np.real(v) ** 2, axis=1))
        bad = ~(np.real(nv) > 1e-8 * vn)
        if np.any(bad):
            k = np.flatnonzero(bad)[0]
            raise ValueError(f"orientation: vector v = {np.real(v[k])} of element {k} is zero or parallel to "
                             f"the element axis {np.real(ex[k])}; v must not be parallel to the beam")
    ey = vp / nv[:, None]
    ez = np.cross(ex, ey)
    return L, np.stack([ex, ey, ez], axis=1)


def flexibility_coefficients(E, G, A, I1, I2, I12, J, As1, As2):
    """The 7 quantities f is linear in: [1/EA, 1/GJ, 1/(G As1), 1/(G As2), C11, C22, C12].

    C = D^-1 = [[I1, I12], [I12, I2]] / (E (I1 I2 - I12^2)) acting on (My, Mz).
    Returns an array (7, n) (inf shear area -> 0).
    """
    det = I1 * I2 - I12 * I12
    return np.stack([1.0 / (E * A), 1.0 / (G * J), 1.0 / (G * As1), 1.0 / (G * As2),
                     I1 / (E * det), I2 / (E * det), I12 / (E * det)])


def flexibility_coefficient_derivatives(E, G, A, I1, I2, I12, J, As1, As2):
    """d(coefficients)/d(props): array (7 props, 7 coefficients, n), props in PROP_ORDER."""
    n = np.shape(A)[0]
    dtype = np.result_type(A, I1, I2, I12, J, As1, As2, float)
    out = np.zeros((7, 7, n), dtype=dtype)
    det = I1 * I2 - I12 * I12
    e2 = E * det * det
    out[0, 0] = -1.0 / (E * A * A)
    out[4, 1] = -1.0 / (G * J * J)
    out[5, 2] = -1.0 / (G * As1 * As1)
    out[6, 3] = -1.0 / (G * As2 * As2)
    # C11 = I1/(E det), C22 = I2/(E det), C12 = I12/(E det), det = I1 I2 - I12^2
    out[1, 4] = -I12 * I12 / e2
    out[2, 4] = -I1 * I1 / e2
    out[3, 4] = 2.0 * I1 * I12 / e2
    out[1, 5] = -I2 * I2 / e2
    out[2, 5] = -I12 * I12 / e2
    out[3, 5] = 2.0 * I2 * I12 / e2
    out[1, 6] = -I12 * I2 / e2
    out[2, 6] = -I12 * I1 / e2
    out[3, 6] = (I1 * I2 + I12 * I12) / e2
    return out


def flexibility_matrix(L, c):
    """Tip flexibility f (n, 6, 6) of the clamped element for end loads [N, Vy, Vz, T, My, Mz].

    ``c`` = flexibility coefficients (7, n) (or their derivatives: f is linear in c).
    """
    a, j, s1, s2, C11, C22, C12 = c
    n = L.shape[0]
    f = np.zeros((n, 6, 6), dtype=np.result_type(L, c))
    L2 = L * L / 2.0
    L3 = L * L * L / 3.0
    f[:, 0, 0] = L * a
    f[:, 3, 3] = L * j
    f[:, 1, 1] = L3 * C22 + L * s1
    f[:, 2, 2] = L3 * C11 + L * s2
    f[:, 1, 2] = f[:, 2, 1] = -L3 * C12
    f[:, 1, 4] = f[:, 4, 1] = L2 * C12
    f[:, 1, 5] = f[:, 5, 1] = L2 * C22
    f[:, 2, 4] = f[:, 4, 2] = -L2 * C11
    f[:, 2, 5] = f[:, 5, 2] = -L2 * C12
    f[:, 4, 4] = L * C11
    f[:, 4, 5] = f[:, 5, 4] = L * C12
    f[:, 5, 5] = L * C22
    return f


def tip_stiffness(L, c):
    """K_BB = f^-1 (n, 6, 6) in closed form (block inverse of ``flexibility_matrix``).

    Bending/shear block over g = (Vy, Vz), m = (My, Mz): f_gg = L^3/3 R^T C R + L diag(s1, s2),
    f_gm = L^2/2 R^T C, f_mm = L C with R = [[0, -1], [1, 0]]. With Q = f_gm f_mm^-1 = (L/2) R^T the
    Schur complement is S = L^3/12 R^T C R + L diag(s1, s2) (for I12 = 0: S_11 = L^3 (1 + phi1)/(12 E I1),
    phi1 = 12 E I1/(G As1 L^2), the Timoshenko shear parameter), and
        K_gg = S^-1,  K_gm = -S^-1 Q,  K_mm = f_mm^-1 + Q^T S^-1 Q.
    """
    a, j, s1, s2, C11, C22, C12 = c
    n = L.shape[0]
    K = np.zeros((n, 6, 6), dtype=np.result_type(L, c))
    K[:, 0, 0] = 1.0 / (L * a)
    K[:, 3, 3] = 1.0 / (L * j)
    L3 = L ** 3 / 12.0
    # R^T C R = [[C22, -C12], [-C12, C11]]
    S11, S22, S12 = L3 * C22 + L * s1, L3 * C11 + L * s2, -L3 * C12
    dS = S11 * S22 - S12 * S12
    i11, i22, i12 = S22 / dS, S11 / dS, -S12 / dS                      # S^-1
    dC = C11 * C22 - C12 * C12
    d11, d22, d12 = C22 / (dC * L), C11 / (dC * L), -C12 / (dC * L)    # f_mm^-1 = D / L
    h = L / 2.0
    # Q = (L/2) R^T = h [[0, 1], [-1, 0]] (rows g, cols m):  S^-1 Q = h [[-i12, i11], [-i22, i12]]
    K[:, 1, 1], K[:, 2, 2], K[:, 1, 2] = i11, i22, i12
    K[:, 2, 1] = i12
    K[:, 1, 4], K[:, 1, 5] = h * i12, -h * i11
    K[:, 2, 4], K[:, 2, 5] = h * i22, -h * i12
    K[:, 4, 1], K[:, 5, 1], K[:, 4, 2], K[:, 5, 2] = K[:, 1, 4], K[:, 1, 5], K[:, 2, 4], K[:, 2, 5]
    # Q^T S^-1 Q = h^2 [[i22, -i12], [-i12, i11]]
    K[:, 4, 4] = d11 + h * h * i22
    K[:, 5, 5] = d22 + h * h * i11
    K[:, 4, 5] = K[:, 5, 4] = d12 - h * h * i12
    return K


def deformation_matrix(L, Lam):
    """B (n, 6, 12): element-axes deformation of node B relative to the rigid motion of node A.

    d = Lam6 u_B - Gamma Lam6 u_A with Gamma = [[I, Lx], [0, I]], Lx theta = theta x (L e_x).
    """
    n = L.shape[0]
    B = np.zeros((n, 6, 12), dtype=np.result_type(L, Lam))
    for k in (0, 3):
        B[:, k:k + 3, 6 + k:9 + k] = Lam
        B[:, k:k + 3, k:k + 3] = -Lam
    # translation of B from a rotation of A: (theta x L ex) in element axes = L (0, theta_z, -theta_y)
    B[:, 1, 3:6] -= L[:, None] * Lam[:, 2, :]
    B[:, 2, 3:6] += L[:, None] * Lam[:, 1, :]
    return B


def end_transfer(L):
    """H (n, 12, 6): internal resultants at ends A and B from the end loads F_B (element axes).

    S_A = Gamma^T F_B (moments M_B + L e_x x ... : My_A = My_B - L Vz, Mz_A = Mz_B + L Vy), S_B = F_B.
    Resultants are those acting on the element part towards node A, in element axes
    [N, Vy, Vz, T, My, Mz].
    """
    n = L.shape[0]
    H = np.zeros((n, 12, 6), dtype=np.result_type(L, float))
    eye = np.eye(6)
    H[:, :6, :] = eye
    H[:, 6:, :] = eye
    H[:, 4, 2] = -L
    H[:, 5, 1] = L
    return H


class ElementSet:
    """All element matrices of a beam line for one geometry and section (vectorised).

    Attributes: L (n,), Lam (n,3,3), coef (7,n), Kbb (n,6,6) = f^-1 in closed form (tip_stiffness;
    the flexibility f itself is not needed), B (n,6,12), Ke (n,12,12) global element stiffness.
    """

    def __init__(self, xA, xB, v, E, G, props, check=True):
        self.L, self.Lam = element_frames(xA, xB, v, check=check)
        self.props = props
        self.E, self.G = E, G
        self.coef = flexibility_coefficients(E, G, *(props[k] for k in PROP_ORDER))
        self.Kbb = tip_stiffness(self.L, self.coef)
        self.B = deformation_matrix(self.L, self.Lam)
        self._Ke = None

    @property
    def Ke(self):
        if self._Ke is None:
            KB = np.matmul(self.Kbb, self.B)
            self._Ke = np.matmul(self.B.transpose(0, 2, 1), KB)
        return self._Ke

    def end_loads_B(self, ue):
        """F_B = K_BB B u_e (n, 6) for element dof vectors ue (n, 12)."""
        return matvec(self.Kbb, matvec(self.B, ue))

    def dFB_dprops(self, FB):
        """d F_B / d prop_e (7, n, 6) at fixed u: -K_BB (df/dp) F_B."""
        dc = flexibility_coefficient_derivatives(self.E, self.G, *(self.props[k] for k in PROP_ORDER))
        out = np.empty((7,) + FB.shape, dtype=np.result_type(FB, dc))
        for p in range(7):
            df = flexibility_matrix(self.L, dc[p])
            out[p] = -matvec(self.Kbb, matvec(df, FB))
        return out


def matvec(m, v):
    """Batched m_n v_n: (n, i, j) x (n, j) -> (n, i) ("nij,nj->ni"; matmul, not einsum: the
    complex-step element sets pass through here, and matmul's batched kernel handles complex
    operands without einsum's generic loop)."""
    return np.matmul(m, v[..., None])[..., 0]


def rmatvec(m, v):
    """Batched m_n^T v_n: (n, j, i) x (n, j) -> (n, i) ("nji,nj->ni")."""
    return np.matmul(v[..., None, :], m)[..., 0, :]


def element_dofs(elements):
    """Global dof indices (n, 12) of the elements' two nodes (node-major, 6 per node)."""
    return (6 * elements[:, :, None] + np.arange(6)).reshape(-1, 12)
