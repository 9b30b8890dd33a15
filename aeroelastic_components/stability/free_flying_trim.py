"""Linear static aeroelastic trim of a frame + vortex-lattice model, restrained or free flying (Nastran SOL 144).

Plain numpy/scipy kernel (no OpenMDAO), in the model's own consistent units (lengths, masses, times and
pressures as given: nothing here assumes SI). Point sets as Nastran: boxes k (control points j, one per
box), box corners c (12 numbers per box: 4 corners x, y, z), structural q dofs of ``FrameModel`` (u = T q).

    splines      u_c = G_c u                 (G_c (12 n_b, 6 n): one block per Spline, box set -> node set)
    normalwash   w = w_jig + W_x x + D_c u_c (per unit V; D_c = -e_x^T dn/dx at the jig, alpha = 0)
    lattice      A Gamma = w,  box force f_k = 2 q Gamma_k w_k n_k  (normal-force DLM at k = 0)
    loads        f_q = q B Gamma + L_x x + P_q,   B = T^T G_c^T G_kg  (G_kg: force-point weights)

which is the paper's eq. 18 / Nastran's  [K_aa - q Q_aa] u_a + M_aa u_dd = q Q_ax u_x + P_a  with
Q_aa = B A^-1 D_c G_c T and the extra points u_x = x: ANGLEA (rad), PITCH (= omega_y c / 2V), the
accelerations URDD1..6 and the control deflections (rad); SIDES, ROLL and YAW (= omega b / 2V) in
full-span runs (``symmetric=False``) and in antisymmetric half models (``antisymmetric=True``: the
image with the opposite circulation, Nastran's SYMXZ = -1).

Signs and conventions (model axes x aft, y starboard, z up, moments about ``AeroReference.point``):
- ANGLEA, PITCH, ROLL, YAW: right-handed about the model axes (PITCH > 0 nose up, ROLL > 0 raises the
  starboard wing, YAW > 0 moves the nose to port); SIDES > 0: wind from starboard (V = (cos b, -sin b, 0)).
  A rate omega moves a control point at r from the reference point with omega x r, so its normalwash
  gains (omega x r) . n / V (w = -V_rel . n / V).
- URDDk: rigid-body accelerations at the reference point (translations in length/time^2, rotations in
  rad/time^2) with Nastran's TRIM sign: URDD3 = -g is 1 g level flight (TRIM URDD3 = -1 with AUNITS =
  1/g, ../shared/nastran/README), i.e. their structural load is +M D u_dd (the weight at 1 g), u_dd =
  -(the accelerometer reading). A deck importer converts g's to length/time^2.
- A control is a plain wash column (normalwash per unit deflection) and a hinge-moment row over the box
  forces (``Control``); ``hinge_rotation_control`` derives both for boxes rotating about a hinge line.
- ``incidence`` (n_b,) rad: a jig incidence of each box's camber line, positive as ANGLEA (Nastran's
  W2GJ as is); its normalwash is -incidence.

- Splines act on box corners (12 numbers per box, not shared between boxes), so a spline's box set may
  split a surface anywhere; every box must be in exactly one spline.

Restrained and free. Without SUPORT the SPCs hold the model (restrained; no trim unknowns). With SUPORT
the structure is solved relative to the SUPORT dofs (u_r = 0, Nastran's D from the SUPORT set,
``InertiaRelief``; Nastran's SUPORT-relative axes, not mean axes): every column (one per extra point, and the constant one) is solved restrained,

    (A - q C_l K_ll^-1 B_l) Gamma = W + C_l K_ll^-1 L_l,   q_l = K_ll^-1 (q B_l Gamma + L_l),

then the n_r rigid-body equations D^T f_q = 0 (the generalised loads on the SUPORT modes, aero + inertial +
applied) fix n_r free extra points (``solve``). Stability derivatives as Nastran's tables
(``derivatives``): rigid (u = 0), elastic restrained (the columns above) and elastic unrestrained (the
accelerations follow the loads: dC/dx = C_x - C_a J_aa^-1 J_ax with J the rigid-body equations; zero
w.r.t. the accelerations, which are then not independent).
"""
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from aeroelastic_components.aerodynamics.box_set import BoxSet
from aeroelastic_components.aerodynamics.control_surface import ControlSurface
from aeroelastic_components.aerodynamics.box_geometry import (WEIGHTS_F, box_corner_indices,
                                                              normal_jacobian)
from aeroelastic_components.aerodynamics.lattice import check_mach, factorize_aic, influence_matrix, validate_aero_mesh
from aeroelastic_components.aerodynamics.trailing_legs import check_lattice_options, trailing_nodes
from aeroelastic_components.common.layout import AeroLayout
from aeroelastic_components.solvers.block_gmres import lockstep_gmres
from aeroelastic_components.structures.frame_graph import FrameModelError
from aeroelastic_components.structures.frame_model import FrameModel
from aeroelastic_components.structures.inertia_relief import InertiaRelief
from aeroelastic_components.structures.rigid_elements import rigid_body_modes
from aeroelastic_components.transfer.transfer_matrix import BeamSplineOptions, surface_block

DENSE_BELOW = 1500
"""Box counts up to which the aeroelastic box-space matrix A - q C K^-1 B is formed densely (else GMRES)."""
GMRES_RTOL = 1e-13
"""GMRES's stopping test above dense_below: the relative residual of each column."""
GMRES_MAXITER = 400
"""The most GMRES steps (no restart) above dense_below; far from divergence a solve takes a few."""

SPLINE_METHODS = ("beam_spline", "rigid_link", "rigid")
SYMMETRIC_STATES = ("ANGLEA", "PITCH")
ANTISYMMETRIC_STATES = ("SIDES", "ROLL", "YAW")
ACCELERATIONS = ("URDD1", "URDD2", "URDD3", "URDD4", "URDD5", "URDD6")
SYMMETRIC_ACCELERATIONS = ("URDD1", "URDD3", "URDD5")
COEFFICIENTS = ("CX", "CY", "CZ", "CMX", "CMY", "CMZ")
SYMMETRIC_COEFFICIENTS = ("CX", "CZ", "CMY")
ANTISYMMETRIC_COEFFICIENTS = ("CY", "CMX", "CMZ")
ANTISYMMETRIC_ACCELERATIONS = ("URDD2", "URDD4", "URDD6")


# ---- named errors -------------------------------------------------------------------------------
class TrimInputError(ValueError):
    """A trim-model input that is not allowed (base of the named errors below)."""


class SplineError(TrimInputError):
    """A spline with no nodes or no boxes, unknown boxes or grids, or boxes in no / two splines."""


class TrimVariableError(TrimInputError):
    """An unknown trim variable, one both fixed and free, or one neither."""


class TrimCountError(TrimInputError):
    """The number of free trim variables differs from the number of rigid-body equations (SUPORT dofs)."""


class TrimSingularError(TrimInputError):
    """The free trim variables cannot balance the rigid-body equations (a singular trim Jacobian)."""


# ---- inputs -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class AeroReference:
    """AEROS-like reference values: chord (CMY), span (CMX, CMZ, ROLL, YAW), area, moment point (3,).

    Half models: the modelled half's forces over ``area`` (Nastran's REFS of a half model is the half area).
    """
    chord: float
    span: float
    area: float
    point: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        for key in ("chord", "span", "area"):
            v = getattr(self, key)
            if not (isinstance(v, (int, float, np.floating)) and np.isfinite(v) and v > 0):
                raise TrimInputError(f"AeroReference: {key} must be a finite number > 0, got {v!r}")
        p = np.asarray(self.point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise TrimInputError(f"AeroReference: point must be 3 finite coordinates, got {self.point!r}")
        object.__setattr__(self, "point", tuple(float(v) for v in p))


@dataclass(frozen=True)
class Spline:
    """Boxes ``boxes`` (indices in the lattice's box order) follow the grids ``nodes`` (FrameGraph ids).

    method 'beam_spline' (SPLINE2-like, ``transfer_matrix``: the grids in order along the spline axis,
    the axis from the first to the last grid), 'rigid_link' (projection on the grids' polyline) or
    'rigid' (every box corner follows the rigid motion of the single grid ``nodes[0]``); or
    ``matrix`` (12 m, 6 k): box-corner displacements [box, corner P00 P01 P10 P11, x y z] per grid dof
    (k = len(nodes), 6 per grid), a spline a deck importer built itself.
    """
    name: str
    boxes: tuple
    nodes: tuple
    method: str = "beam_spline"
    options: BeamSplineOptions = field(default_factory=BeamSplineOptions)
    matrix: object = None


@dataclass(frozen=True)
class Control:
    """A control surface as the kernel sees it: deflection ``name`` (rad), normalwash per unit
    deflection ``wash`` (n_b,), and the hinge moment H = sum_k hinge_row[k] . f_k over the box forces
    ``hinge_row`` (n_b, 3) (length units: H in force x length)."""
    name: str
    wash: np.ndarray
    hinge_row: np.ndarray


def hinge_rotation_control(name, layout, x_aero0, boxes, hinge_point, hinge_axis):
    """Control of boxes (of one lattice surface) rotating rigidly by delta (right-handed) about the hinge
    line (point, axis): ``aerodynamics.control_surface.ControlSurface``'s wash column at alpha = 0 (the
    kernel is linear in ANGLEA; an all-moving surface about +y: -1 per rad, as ANGLEA) and its force
    row of the hinge moment, H = sum_k (e x (x_F,k - p)) . f_k. Both are sums over the boxes, so a set
    on several surfaces (a full-span elevator) is the sum of one ControlSurface per surface."""
    idx = _box_indices(boxes, layout.n_boxes, f"control {name!r} boxes", TrimInputError)
    x0 = np.asarray(x_aero0, dtype=float)
    wash, row = np.zeros(layout.n_boxes), np.zeros((layout.n_boxes, 3))
    try:
        for surface in layout.names:
            sl = layout.box_slice(surface)
            part = idx[(idx >= sl.start) & (idx < sl.stop)]
            if part.size:
                cs = ControlSurface(name, BoxSet(name, boxes=tuple(int(b) for b in part)), hinge_point, hinge_axis)
                wash += cs.wash_column(layout, x0, 0.0)
                row += cs.hinge_moment_rows(layout, x0)[0]
    except ValueError as err:
        raise TrimInputError(f"control {name!r}: {err}") from None
    return Control(name, wash, row)


def _box_indices(boxes, n_boxes, what, error):
    b = np.asarray(boxes)
    if b.ndim != 1 or b.size == 0 or not np.issubdtype(b.dtype, np.integer):
        raise error(f"{what}: must be a non-empty 1-D sequence of box indices, got {boxes!r}")
    if b.min() < 0 or b.max() >= n_boxes or np.unique(b).size != b.size:
        raise error(f"{what}: box indices must be distinct and in [0, {n_boxes - 1}], got {b.min()}..{b.max()}"
                    f"{' with repeats' if np.unique(b).size != b.size else ''}")
    return b.astype(np.int64)


# ---- results ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrimResult:
    """A trimmed (or restrained) solution at dynamic pressure q.

    values {label: value} of every trim variable; free (labels solved for); rigid (True: u = 0);
    u (6 n,) grid displacements relative to the SUPORT dofs, q_dofs (n_q,) the FrameModel's (u = T q);
    gamma (n_b,) circulation / V;
    box_forces (n_b, 3); coefficients {CX, CZ, CMY (+ CY, CMX, CMZ full span)}; hinge_moments {control: H};
    resultants: aero (6,), inertial (6,), applied (6,) force and moment about the reference point.
    """
    q: float
    mach: float
    values: dict
    free: tuple
    rigid: bool
    u: np.ndarray
    q_dofs: np.ndarray
    gamma: np.ndarray
    box_forces: np.ndarray
    coefficients: dict
    hinge_moments: dict
    resultants: dict


# ---- the model ----------------------------------------------------------------------------------
class StaticTrimModel:
    """Linear static aeroelastic model of a ``FrameModel`` and a vortex lattice, restrained or free (SUPORT).

    Parameters
    ----------
    frame : FrameModel (its graph's spcs / suport define the restraint)
    layout : AeroLayout;  x_aero0 : (n_points, 3) jig box corners (the model's length unit)
    splines : sequence of Spline, every box in exactly one
    mach : [0, 0.95);  reference : AeroReference
    controls : sequence of Control;  symmetric : half model with the y = 0 image (lattice and variables)
    antisymmetric : with symmetric, the half model of an antisymmetric run (Nastran's SYMXZ = -1): the
        image carries the opposite circulation (influence_matrix(..., antisymmetric=True)); the variables SIDES,
        ROLL, YAW, URDD2, 4, 6 and the controls; CY, CMX, CMZ. A surface in y = 0 (a fin) is allowed:
        its image coincides with it, so the half model carries half its load, as its other halves
    incidence : (n_b,) rad or None;  loads : (6 n,) applied grid loads or None
    legs, wake : the lattice options of ``trailing_legs``;  dense_below : see DENSE_BELOW

    Attributes: variables (labels in column order), n_r (rigid-body equations), accelerations (labels);
    box_force_unit (n_b, 3) box force per unit circulation at q = 1 (2 w_k n_k).
    All checks (splines, controls, SUPORT vs rigid-body modes, the mesh) run here, before any solve.
    """

    def __init__(self, frame, layout, x_aero0, splines, mach, reference, controls=(), symmetric=True, antisymmetric=False,
                 incidence=None, loads=None, legs="boxes", wake="x", dense_below=DENSE_BELOW):
        if not isinstance(frame, FrameModel):
            raise TrimInputError(f"frame must be a FrameModel, got {type(frame).__name__}")
        if not isinstance(layout, AeroLayout):
            raise TrimInputError(f"layout must be an AeroLayout, got {type(layout).__name__}")
        if not isinstance(reference, AeroReference):
            raise TrimInputError(f"reference must be an AeroReference, got {type(reference).__name__}")
        check_lattice_options("StaticTrimModel", legs=legs, wake=wake)
        self.mach = float(mach)
        check_mach(self.mach)
        self.frame, self.layout, self.reference, self.symmetric = frame, layout, reference, bool(symmetric)
        if antisymmetric and not symmetric:
            raise TrimInputError("antisymmetric=True is the half model of an antisymmetric run: it needs "
                                 "symmetric=True (a full-span model takes both symmetries at once)")
        self.antisymmetric = bool(antisymmetric)
        self.dense_below = int(dense_below)
        x0 = np.asarray(x_aero0, dtype=float)
        geom = validate_aero_mesh(layout, x0, name="x_aero0")
        self._check_symmetry_plane(x0, geom)
        self.x_aero0, self.geom = x0, geom
        n_b = layout.n_boxes
        self.n_boxes = n_b
        graph = frame.graph
        ref = np.asarray(reference.point)

        # ---- splines -> G_c (12 n_b, 6 n)
        corners = box_corner_indices(layout)
        self.G_c = self._spline_matrix(splines, graph, x0[corners])

        # ---- controls
        self.controls = tuple(controls)
        names = [c.name for c in self.controls]
        for c in self.controls:
            if not isinstance(c, Control):
                raise TrimInputError(f"controls must be Control objects, got {type(c).__name__}")
            if not isinstance(c.name, str) or not c.name or c.name in SYMMETRIC_STATES + ANTISYMMETRIC_STATES + \
                    ACCELERATIONS + ("INTERCEPT",):
                raise TrimInputError(f"control name {c.name!r} must be a non-empty string other than the reserved "
                                     f"labels (ANGLEA, PITCH, SIDES, ROLL, YAW, URDD1-6, INTERCEPT)")
            for key, shape in (("wash", (n_b,)), ("hinge_row", (n_b, 3))):
                v = np.asarray(getattr(c, key), dtype=float)
                if v.shape != shape or not np.all(np.isfinite(v)):
                    raise TrimInputError(f"control {c.name!r}: {key} must be a finite array of shape {shape}, got "
                                         f"{np.shape(getattr(c, key))}")
        if len(set(names)) != len(names):
            raise TrimInputError(f"controls: names must be distinct, got {names}")
        self.incidence = np.zeros(n_b) if incidence is None else np.asarray(incidence, dtype=float)
        if self.incidence.shape != (n_b,) or not np.all(np.isfinite(self.incidence)):
            raise TrimInputError(f"incidence must be a finite array of shape ({n_b},) rad")
        self.loads = np.zeros(graph.n_dof) if loads is None else frame.load_vector(loads)

        # ---- restraint: SUPORT (inertia relief, D with D_r = I) or SPC only
        D6 = np.zeros((frame.n_q, 6))                       # unit rigid modes about the aero reference point
        ind = frame.q_dof >= 0
        D6[ind] = rigid_body_modes(graph.x, ref, 1.0)[frame.q_dof[ind]]
        if graph.suport:
            self.relief = InertiaRelief(frame)              # SuportError / MechanismError here, named
            self.l_q, self.D_sup = self.relief.l_q, self.relief.D_q
            self._K_lu = self.relief.factor
            self.accelerations = self._free_accelerations()
        else:
            self.relief = None
            frame.check_restrained()                        # MechanismError if a rigid mode is left free
            self.l_q, self.D_sup = frame.free_q, np.zeros((frame.n_q, 0))
            self._K_lu = frame.factorize(self.l_q, "static aeroelastic (restrained)")
            self.accelerations = (ANTISYMMETRIC_ACCELERATIONS if self.antisymmetric else
                                  SYMMETRIC_ACCELERATIONS if self.symmetric else ACCELERATIONS)
        self.n_r = self.D_sup.shape[1]
        self.D_acc = D6[:, [ACCELERATIONS.index(a) for a in self.accelerations]]
        states = (ANTISYMMETRIC_STATES if self.antisymmetric else
                  SYMMETRIC_STATES + (() if self.symmetric else ANTISYMMETRIC_STATES))
        self.variables = states + tuple(self.accelerations) + tuple(names)

        # ---- operators (unit q, per unit V)
        nodes = trailing_nodes(layout, legs, x0)
        self.A = influence_matrix(geom, self.mach, self.symmetric, nodes, x0, wake, 0.0,
                                  antisymmetric=self.antisymmetric)
        self._At_lu = factorize_aic(self.A.T)                # A is C-ordered: A^T is LAPACK's layout, no copy-transpose
        jn = normal_jacobian(x0, corners)                    # (n_b, 3, 12)
        rows = np.repeat(np.arange(n_b), 12)
        cols = np.arange(12 * n_b)
        D_c = sp.csr_matrix((-jn[:, 0, :].ravel(), (rows, cols)), shape=(n_b, 12 * n_b))
        fk = 2.0 * geom.width[:, None] * geom.normal         # box force per unit Gamma at q = 1
        self.box_force_unit = fk
        G_kg = sp.csr_matrix(((WEIGHTS_F[None, :, None] * fk[:, None, :]).ravel(), (cols, rows)),
                             shape=(12 * n_b, n_b))
        GT = (self.G_c @ frame.T).tocsc()                    # (12 n_b, n_q)
        self.C = (D_c @ GT).tocsr()                          # normalwash per q dof
        self.B = (GT.T @ G_kg).tocsr()                       # q-dof loads per unit Gamma at q = 1
        self.C_l = self.C[:, self.l_q].tocsr()
        self.B_l = self.B[self.l_q].tocsr()
        self.W, self.L = self._variable_columns(geom, ref, states)
        self._cache, self._X, self._lu_q = {}, None, None

    # ---- construction helpers -------------------------------------------------------------------
    def _check_symmetry_plane(self, x0, geom):
        if not self.symmetric:
            return
        size = float(np.max(np.ptp(x0, axis=0)))
        if np.min(x0[:, 1]) < -1e-9 * size:
            raise TrimInputError(f"x_aero0: a symmetric (half) model lies at y >= 0 (its image is the port half); "
                                 f"a corner is at y = {np.min(x0[:, 1]):.6g}: give the starboard half or "
                                 f"symmetric=False")
        flat = np.flatnonzero(np.abs(geom.normal[:, 1]) > 1.0 - 1e-12)
        on_plane = flat[np.abs(geom.control[flat, 1]) <= 1e-9 * size]
        if on_plane.size and not self.antisymmetric:
            raise TrimInputError(f"x_aero0: box {on_plane[0]} lies in the symmetry plane y = 0 (a fin): in a "
                                 f"symmetric run it carries no load (as in Nastran) and its image coincides with "
                                 f"it; leave it out of the half model or run symmetric=False")

    def _spline_matrix(self, splines, graph, P):
        """G_c (12 n_b, 6 n) CSR from the splines; P (n_b, 4, 3) jig box corners."""
        splines = tuple(splines)
        if not splines:
            raise SplineError("splines: at least one Spline is needed (every box follows the structure)")
        owner = -np.ones(self.n_boxes, dtype=np.int64)
        rows, cols, vals = [], [], []
        for k, s in enumerate(splines):
            if not isinstance(s, Spline):
                raise SplineError(f"splines must be Spline objects, got {type(s).__name__}")
            what = f"spline {s.name!r}"
            nodes = tuple(np.atleast_1d(np.asarray(s.nodes)).tolist()) if s.nodes is not None else ()
            if len(nodes) == 0:
                raise SplineError(f"{what}: has no nodes (a spline needs the grids its boxes follow)")
            boxes = _box_indices(s.boxes, self.n_boxes, f"{what} boxes", SplineError)
            twice = boxes[owner[boxes] >= 0]
            if twice.size:
                raise SplineError(f"{what}: box {twice[0]} is already in spline {splines[owner[twice[0]]].name!r}; "
                                  f"every box follows exactly one spline")
            owner[boxes] = k
            try:
                idx = np.array([graph.index(g, f"{what} nodes") for g in nodes], dtype=np.int64)
            except FrameModelError as err:
                raise SplineError(str(err)) from None
            if s.matrix is not None:
                Gs = np.asarray(s.matrix, dtype=float)
                if Gs.shape != (12 * boxes.size, 6 * idx.size) or not np.all(np.isfinite(Gs)):
                    raise SplineError(f"{what}: matrix must be finite of shape ({12 * boxes.size}, {6 * idx.size}) "
                                      f"(12 per box, 6 per grid), got {Gs.shape}")
                r, c = np.nonzero(Gs)
                v = Gs[r, c]
            elif s.method == "rigid":
                r, c, v = self._rigid_block(P[boxes].reshape(-1, 3), graph.x[idx[0]])
            elif s.method in SPLINE_METHODS:
                if idx.size < 2:
                    raise SplineError(f"{what}: method {s.method!r} needs at least two grids along the spline "
                                      f"axis, got {nodes}; use method 'rigid' for one grid")
                try:
                    blk = surface_block(P[boxes].reshape(-1, 3), graph.x[idx], s.name, s.method, s.options)
                except ValueError as err:
                    raise SplineError(f"{what}: {err}") from None
                r, c, v = blk.rows, blk.cols, blk.vals
            else:
                raise SplineError(f"{what}: method must be one of {SPLINE_METHODS} (or give matrix), got {s.method!r}")
            rows.append((12 * boxes[:, None] + np.arange(12)).ravel()[r])     # local -> global by look-up
            cols.append((6 * idx[:, None] + np.arange(6)).ravel()[c])
            vals.append(v)
        missing = np.flatnonzero(owner < 0)
        if missing.size:
            raise SplineError(f"splines: {missing.size} box(es) are in no spline (first: box {missing[0]}); their "
                              f"loads would not reach the structure")
        n = graph.n_dof
        return sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(12 * self.n_boxes, n)).tocsr()

    @staticmethod
    def _rigid_block(p, x_node):
        """COO (local) of points p (m, 3) on one grid's rigid motion: u_P = t + theta x (P - x_g)."""
        m = p.shape[0]
        d = p - x_node
        blk = np.zeros((m, 3, 6))
        blk[:, :, :3] = np.eye(3)
        blk[:, 0, 4], blk[:, 0, 5] = d[:, 2], -d[:, 1]        # theta x d
        blk[:, 1, 3], blk[:, 1, 5] = -d[:, 2], d[:, 0]
        blk[:, 2, 3], blk[:, 2, 4] = d[:, 1], -d[:, 0]
        r = np.repeat(np.arange(3 * m), 6)
        c = np.tile(np.arange(6), 3 * m)
        return r, c, blk.ravel()

    def _free_accelerations(self):
        """Labels URDDk of the rigid-body modes the SPCs leave free; they must be along the reference axes.

        ``FrameModel.unrestrained_modes`` gives them as combinations c of its modes (translations, rotations
        of 1/size rad about graph.reference_point P); about the reference point R the same motion has
        translation c_t - (R - P) x c_r / size and rotation c_r / size.
        """
        frame = self.frame
        N = frame.unrestrained_modes(frame.spc_q)              # (6, n_free)
        size = frame.graph.scale()
        d = np.asarray(self.reference.point) - frame.graph.reference_point
        N_ref = np.vstack([N[:3] - np.cross(d, N[3:].T / size).T, N[3:] / size])
        Q = np.linalg.qr(N_ref)[0] if N.shape[1] else np.zeros((6, 0))
        free = tuple(a for k, a in enumerate(ACCELERATIONS) if np.linalg.norm(np.eye(6)[k] - Q @ Q[k]) < 1e-6)
        if len(free) != N.shape[1]:
            raise TrimInputError(f"SPC: the free rigid-body modes ({N.shape[1]}) are not along the reference axes "
                                 f"at {self.reference.point} (free unit accelerations: {free}); the trim's URDD "
                                 f"variables need SPCs that free whole translations / rotations about that point")
        if self.antisymmetric and set(free) - set(ANTISYMMETRIC_ACCELERATIONS):
            raise TrimInputError(f"SPC: an antisymmetric half model may leave free only y, the roll and the yaw "
                                 f"rotations; {sorted(set(free) - set(ANTISYMMETRIC_ACCELERATIONS))} are free "
                                 f"(constrain 1, 3, 5 on the symmetry plane)")
        if self.symmetric and not self.antisymmetric and set(free) - set(SYMMETRIC_ACCELERATIONS):
            raise TrimInputError(f"SPC: a symmetric half model may leave free only x, z and the pitch rotation; "
                                 f"{sorted(set(free) - set(SYMMETRIC_ACCELERATIONS))} are free (constrain 2, 4, 6 "
                                 f"on the symmetry plane)")
        return free

    def _variable_columns(self, geom, ref, states):
        """Normalwash W (n_b, n_var + 1) and q-dof loads L (n_q, n_var + 1) per unit variable; last: constant."""
        n = geom.normal
        r = geom.control - ref
        c_ref, b_ref = self.reference.chord, self.reference.span

        def rate(omega):                        # (omega x r) . n per unit non-dimensional rate
            return np.sum(np.cross(omega[None, :], r) * n, axis=1)

        wash = {"ANGLEA": -n[:, 2], "SIDES": n[:, 1],
                "PITCH": rate(np.array([0.0, 2.0 / c_ref, 0.0])),
                "ROLL": rate(np.array([2.0 / b_ref, 0.0, 0.0])),
                "YAW": rate(np.array([0.0, 0.0, 2.0 / b_ref]))}
        m = len(self.variables)
        W = np.zeros((self.n_boxes, m + 1))
        L = np.zeros((self.frame.n_q, m + 1))
        for j, s in enumerate(states):
            W[:, j] = wash[s]
        inertial = self.frame.M_qq @ self.D_acc              # Nastran's sign: load +M D u_dd
        j0 = len(states)
        L[:, j0:j0 + len(self.accelerations)] = inertial
        for k, c in enumerate(self.controls):
            W[:, j0 + len(self.accelerations) + k] = np.asarray(c.wash, dtype=float)
        W[:, m] = -n[:, 0] - self.incidence
        L[:, m] = self.frame.T.T @ self.loads
        return W, L

    # ---- solves -----------------------------------------------------------------------------------
    def _aeroelastic_lu(self, q):
        """LU of A - q C_l K_ll^-1 B_l (n_b, n_b) when n_b <= dense_below, else None (GMRES); cached per q."""
        if self.n_boxes > self.dense_below:
            return None
        if self._lu_q is None or self._lu_q[0] != q:
            if self._X is None:
                self._X = np.asarray(self.C_l @ self._K_lu.solve(self.B_l.toarray()))     # C K^-1 B (n_b, n_b)
            lu = sla.lu_factor(self.A - q * self._X, check_finite=False)
            d = np.abs(np.diag(lu[0]))
            if not np.all(np.isfinite(d)) or d.min() <= 1e-13 * d.max():
                raise TrimSingularError(f"q = {q:.6g}: the aeroelastic matrix A - q C K^-1 B is singular: q is at a "
                                        f"divergence pressure of the model restrained at its SUPORT / SPC dofs")
            self._lu_q = (q, lu)
        return self._lu_q[1]

    def respond(self, q, W, L):
        """Restrained elastic response to columns of normalwash W (n_b, m) and q-dof loads L (n_q, m):
        Gamma (n_b, m) and q (n_q, m) with q = 0 at the SPC and SUPORT dofs (module docstring)."""
        return self._respond(q, W, L)[:2]

    def _aic_solve(self, b, trans=0):
        """A^-1 b (trans 0) or A^-T b (trans 1) from the LU factors of A^T."""
        return sla.lu_solve(self._At_lu, b, trans=1 - trans, check_finite=False)

    def _respond(self, q, W, L, rigid=False):
        """``respond``'s (Gamma, q) and, with rigid, the rigid circulation A^-1 W (else None); above
        dense_below A^-1 W and GMRES's start A^-1 (W + C_l K^-1 L_l) share one triangular solve."""
        W = np.asarray(W, dtype=float).reshape(self.n_boxes, -1)
        L_l = np.asarray(L, dtype=float).reshape(self.frame.n_q, -1)[self.l_q]
        rhs = W + self.C_l @ self._K_lu.solve(L_l)
        m = rhs.shape[1]
        lu = self._aeroelastic_lu(q)
        if lu is not None:
            gamma = sla.lu_solve(lu, rhs, check_finite=False)
            gamma_r = self._aic_solve(W) if rigid else None
        else:
            z = self._aic_solve(np.hstack([rhs, W]) if rigid else rhs)
            gamma, gamma_r = self._gmres(q, z[:, :m]), (z[:, m:] if rigid else None)
        qfull = np.zeros((self.frame.n_q, m))
        qfull[self.l_q] = self._K_lu.solve(q * (self.B_l @ gamma) + L_l)
        return gamma, qfull, gamma_r

    def respond_adjoint(self, q, G_bar, Q_bar):
        """Transpose of ``respond``'s linear map (W, L) -> (Gamma, q): for seeds G_bar (n_b, m) on Gamma
        and Q_bar (n_q, m) on q (rows outside the l-set ignored), W_bar (n_b, m) and L_bar (n_q, m,
        zero outside the l-set) with <G_bar, Gamma> + <Q_bar, q> = <W_bar, W> + <L_bar, L> for every
        (W, L):  W_bar = S^-T (G_bar + q B_l^T K_ll^-T Q_bar_l),  L_bar_l = K_ll^-T (Q_bar_l + C_l^T W_bar),
        S = A - q C_l K_ll^-1 B_l (the same factors as ``respond``; S^T by GMRES above dense_below)."""
        G_bar = np.asarray(G_bar, dtype=float).reshape(self.n_boxes, -1)
        Qb_l = np.asarray(Q_bar, dtype=float).reshape(self.frame.n_q, -1)[self.l_q]
        rhs = G_bar + q * (self.B_l.T @ self._K_lu.solve(Qb_l, trans="T"))
        lu = self._aeroelastic_lu(q)
        if lu is not None:
            w_bar = sla.lu_solve(lu, rhs, trans=1, check_finite=False)
        else:
            w_bar = self._aic_solve(self._gmres(q, rhs, transposed=True), trans=1)
        l_bar = np.zeros((self.frame.n_q, rhs.shape[1]))
        l_bar[self.l_q] = self._K_lu.solve(Qb_l + self.C_l.T @ w_bar, trans="T")
        return w_bar, l_bar

    def columns(self, q):
        """Per column (variables + constant): elastic Gamma (n_b, m+1), q (n_q, m+1), rigid Gamma; cached."""
        if q not in self._cache:
            self._cache = {q: self._respond(q, self.W, self.L, rigid=True)}
        return self._cache[q]

    def _gmres(self, q, b, transposed=False):
        """x (n_b, m) with (I - q A^-1 C_l K^-1 B_l) x = b (S x = A b), or transposed: (I - q B_l^T K^-T C_l^T A^-T)
        z = b (S^T A^-T z = b); the same spectrum, so the same iteration counts. The m columns advance in
        lockstep (``lockstep_gmres``): one triangular solve with A's factors per step for all of them."""
        def mv(x):
            if transposed:
                return x - q * (self.B_l.T @ self._K_lu.solve(self.C_l.T @ self._aic_solve(x, trans=1), trans="T"))
            return x - q * self._aic_solve(self.C_l @ self._K_lu.solve(self.B_l @ x))
        b = np.asarray(b, dtype=float).reshape(self.n_boxes, -1)
        x, _, converged, res = lockstep_gmres(mv, b, GMRES_RTOL, GMRES_MAXITER)
        bn = np.linalg.norm(b, axis=0)
        bad = ~(converged & (res <= 1e-10 * bn + 1e-300))
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise RuntimeError(f"static aeroelastic solve at q = {q:.6g} did not converge (GMRES, column {j}: relative "
                               f"residual {res[j] / max(bn[j], 1e-300):.3g} after {GMRES_MAXITER} steps at most); q "
                               f"may be near divergence")
        return x

    def rigid_body_equations(self, q, gamma):
        """Rigid-body equations per column: J (n_r, m + 1) = D^T (q B Gamma + L)."""
        return self.D_sup.T @ (q * (self.B @ gamma) + self.L)

    def coefficient_rows(self):
        """(6, n_b) force and moment coefficients per unit Gamma (q cancels): CX..CMZ about the reference point."""
        ref = self.reference
        f = self.box_force_unit
        mom = np.cross(self.geom.force - np.asarray(ref.point), f)
        return np.vstack([f.T / ref.area, mom.T / (ref.area * np.array([ref.span, ref.chord, ref.span]))[:, None]])

    def hinge_moment_rows(self):
        """(n_controls, n_b): hinge moment per unit circulation at q = 1 (hinge_row . box force)."""
        return np.array([np.sum(np.asarray(c.hinge_row) * self.box_force_unit, axis=1)
                         for c in self.controls]).reshape(-1, self.n_boxes)

    def coefficient_names(self):
        if self.antisymmetric:
            return ANTISYMMETRIC_COEFFICIENTS
        return SYMMETRIC_COEFFICIENTS if self.symmetric else COEFFICIENTS

    def solve(self, q, fixed, free=(), rigid=False, incidence=None):
        """Trim at dynamic pressure q: the ``free`` labels (as many as SUPORT dofs) balance the rigid-body
        equations, the others take their ``fixed`` values ({label: value}; every variable in exactly one).
        rigid: Nastran's rigid trim (u = 0, the lattice's loads on the undeformed model); incidence (n_b,)
        rad: replaces the model's (a design variable). Returns TrimResult."""
        q = check_q(q)
        free = tuple(free)
        fixed = dict(fixed)
        unknown = [k for k in list(fixed) + list(free) if k not in self.variables]
        if unknown:
            raise TrimVariableError(f"trim variables {unknown} are not in this model's {self.variables}")
        both = sorted(set(fixed) & set(free))
        neither = [v for v in self.variables if v not in fixed and v not in free]
        if both or neither or len(set(free)) != len(free):
            raise TrimVariableError(f"every trim variable must be fixed or free, exactly once: both {both}, "
                                    f"neither {neither}, free {list(free)}")
        if len(free) != self.n_r:
            raise TrimCountError(f"{len(free)} free trim variable(s) {list(free)} for {self.n_r} rigid-body "
                                 f"equation(s) (SUPORT dofs): unknowns must equal equations")
        for k, v in fixed.items():
            if not np.isfinite(float(v)):
                raise TrimVariableError(f"fixed value of {k} must be finite, got {v!r}")
        gamma_e, qcols, gamma_r = self.columns(q)
        if incidence is not None:
            inc = np.asarray(incidence, dtype=float)
            if inc.shape != (self.n_boxes,) or not np.all(np.isfinite(inc)):
                raise TrimInputError(f"incidence must be a finite array of shape ({self.n_boxes},) rad")
            w_c = self.W[:, -1] + self.incidence - inc
            g_c, q_c, r_c = self._respond(q, w_c, self.L[:, -1], rigid=True)
            gamma_e, qcols = np.column_stack([gamma_e[:, :-1], g_c]), np.column_stack([qcols[:, :-1], q_c])
            gamma_r = np.column_stack([gamma_r[:, :-1], r_c])
        gamma_c = gamma_r if rigid else gamma_e
        if rigid:
            qcols = np.zeros_like(qcols)
        x = np.zeros(len(self.variables) + 1)
        x[-1] = 1.0
        for k, v in fixed.items():
            x[self.variables.index(k)] = float(v)
        if free:
            J = self.rigid_body_equations(q, gamma_c)
            jf = [self.variables.index(k) for k in free]
            Jf = J[:, jf]
            s = np.linalg.svd(Jf, compute_uv=False)
            if not s[-1] > 1e-12 * s[0]:
                raise TrimSingularError(f"the free trim variables {list(free)} cannot balance the rigid-body "
                                        f"equations (singular values of their Jacobian {s})")
            x[jf] = np.linalg.solve(Jf, -(J @ x))
        gamma = gamma_c @ x
        q_dofs = qcols @ x
        u = self.frame.T @ q_dofs
        fbox = q * gamma[:, None] * self.box_force_unit
        coef = self.coefficient_rows() @ gamma
        names = self.coefficient_names()
        coefficients = {n: float(coef[COEFFICIENTS.index(n)]) for n in names}
        hinge = {c.name: float(np.sum(np.asarray(c.hinge_row) * fbox)) for c in self.controls}
        ref = np.asarray(self.reference.point)
        D6u = rigid_body_modes(self.frame.graph.x, ref, 1.0)
        D_acc_u = self.frame.T @ self.D_acc
        a_vec = np.array([x[self.variables.index(a)] for a in self.accelerations])
        resultants = {"aero": np.r_[fbox.sum(axis=0), np.cross(self.geom.force - ref, fbox).sum(axis=0)],
                      "inertial": D6u.T @ (self.frame.M @ (D_acc_u @ a_vec)),
                      "applied": D6u.T @ self.loads}
        return TrimResult(q=q, mach=self.mach, values={k: float(x[i]) for i, k in enumerate(self.variables)},
                          free=free, rigid=bool(rigid), u=u, q_dofs=q_dofs, gamma=gamma, box_forces=fbox,
                          coefficients=coefficients, hinge_moments=hinge, resultants=resultants)

    def derivatives(self, q, acceleration_unit=1.0):
        """Nastran's three stability-derivative tables at q (``derivative_tables.derivative_tables``)."""
        from aeroelastic_components.stability.derivative_tables import derivative_tables
        return derivative_tables(self, q, acceleration_unit)


def check_q(q):
    q = float(q)
    if not (np.isfinite(q) and q > 0.0):
        raise TrimInputError(f"q must be a finite dynamic pressure > 0 (the model's pressure unit), got {q!r}")
    return q
