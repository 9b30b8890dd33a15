"""Kernel (plain numpy, complex-safe): aero corner grids, beam nodes and the fold hinge of a
wing with a folding winglet, with the analytic derivatives w.r.t. twist and cant.

Construction (degrees at the interface, radians inside; Gamma = dihedral, phi = cant):

Wing, in its own frame (x aft, eta along the span in the dihedral plane, zeta normal):
    c(eta) = c_r + (c_t - c_r) eta / b,   x_le(eta) = eta tan(Lambda_le)
    x_ea(eta) = x_le + e c,               d = (xi - e) c         (xi = chord fraction)
    twist theta(eta) about the spanwise axis through the elastic-axis point (nose-up):
        X = x_ea + d cos(theta),  Z = -d sin(theta)
    global: x = X, y = eta cos(Gamma) - Z sin(Gamma), z = eta sin(Gamma) + Z cos(Gamma)
Fold line: through the wing tip elastic-axis point p_h along a_h = R_Gamma (cos theta_f, 0,
-sin theta_f), theta_f = 0 (winglet twist_mode 'incidence': the reference paper's streamwise fold, +x) or the
wing tip station's twist theta_t ('twisting': along the twisted tip chord). The winglet frame:
e1 = a_h, e_s = R_Gamma (0, 1, 0) (the wing's span direction in its dihedral plane), n = e1 x e_s
= R_Gamma (sin theta_f, 0, cos theta_f) (d e1 / d theta_f = -n, d n / d theta_f = e1).
Winglet, in that frame (s along the fold line from p_h, H along its span, Zw normal): leading
edge from the wing tip leading edge, incidence iota(H) = (twist - toe) r(H) about its span axis
through each section's elastic-axis point, r = 1 ('incidence': the whole winglet) or H / span
('twisting': 0 at the fold), then rotated about the fold line by phi (cant):
    s = x_ea_w(H) - x_ea_tip + d cos(iota),   Zw = -d sin(iota)
    x = p_h + s e1 + H (cos(phi) e_s + sin(phi) n) + Zw (-sin(phi) e_s + cos(phi) n)
(at theta_f = 0, with psi = Gamma + phi: x = x_ea_w + d cos(iota), y = b cos(Gamma) + H cos(psi)
- Zw sin(psi), z = b sin(Gamma) + H sin(psi) + Zw cos(psi)).
'incidence': the winglet incidence is its own, not added to the wing tip twist; at cant 0 the
root edge coincides with the wing tip edge when it equals the tip twist, otherwise the sections
step at the fold (an all-moving winglet), and at high cant the stepped root chord reaches into
the wing tip boxes, which the lattice check rejects. 'twisting': the root section is the wing tip
section at every cant and twist (the surfaces meet on the hinge line and never cross).
Beam nodes lie on the elastic axes (d = 0): twist does not move the wing's; the winglet nodes
move with cant and ('twisting') with the fold line. Hinge point = wing tip elastic-axis point,
hinge axis = a_h (a positive rotation about it increases cant, for any dihedral).

Beam topology (``BeamLayout``): wing nodes 0..n_w from the root (clamped) to the tip, then the
coincident hinge pair (n_w, n_w + 1), then the winglet nodes n_w + 1 .. n_w + 1 + n_wl.
``n_elements`` = n_w + n_wl beam elements (the hinge joint is not an element).
"""
from dataclasses import dataclass, field

import numpy as np

from ..common.layout import AeroLayout, AeroSurface, BeamLayout, BeamSegment
from .planform import BeamMesh, WingletPlanform, WingPlanform, check_cant, check_twist

DEG = np.pi / 180.0


def twist_interpolation_matrix(n_stations_fraction, n_cp):
    """Piecewise-linear interpolation weights from evenly spaced control points.

    Parameters
    ----------
    n_stations_fraction : (n,) span fractions in [0, 1]
    n_cp : number of control points, evenly spaced from root (0) to tip (1)

    Returns
    -------
    W : (n, n_cp) array, theta_stations = W @ twist_cp
    """
    s = np.asarray(n_stations_fraction, dtype=float)
    W = np.zeros((s.size, n_cp))
    if n_cp == 1:
        W[:, 0] = 1.0
        return W
    t = np.clip(s, 0.0, 1.0) * (n_cp - 1)
    k = np.minimum(np.floor(t).astype(int), n_cp - 2)
    frac = t - k
    rows = np.arange(s.size)
    W[rows, k] = 1.0 - frac
    W[rows, k + 1] += frac
    return W


@dataclass(frozen=True)
class FoldingWing:
    """A wing with an optional folding winglet and its beam mesh (the geometry kernel).

    wing      : WingPlanform
    winglet   : WingletPlanform or None (plain wing: one surface, one segment, no hinge)
    beam_mesh : BeamMesh (element size or element counts per segment)

    The jig-shape design values (twist_cp, cant, winglet twist/toe) default to those of the
    planforms; the methods take them as arguments so a component can vary them.
    """
    wing: WingPlanform
    winglet: WingletPlanform = None
    beam_mesh: BeamMesh = BeamMesh(wing_elements=20, winglet_elements=4)
    aero_layout: AeroLayout = field(init=False, repr=False, compare=False)
    beam_layout: BeamLayout = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        w, wl = self.wing, self.winglet
        if not isinstance(w, WingPlanform):
            raise ValueError(f"FoldingWing: wing must be a WingPlanform, got {type(w).__name__}")
        if wl is not None and not isinstance(wl, WingletPlanform):
            raise ValueError(f"FoldingWing: winglet must be a WingletPlanform or None, got {type(wl).__name__}")
        if not isinstance(self.beam_mesh, BeamMesh):
            raise ValueError(f"FoldingWing: beam_mesh must be a BeamMesh, got {type(self.beam_mesh).__name__}")
        surfaces = [AeroSurface("wing", w.chordwise_boxes, w.spanwise_boxes)]
        n_w = self.beam_mesh.elements_on("wing", self.wing_axis_length)
        segments = [BeamSegment("wing", 0, n_w)]
        hinge = None
        n_nodes = n_w + 1
        if wl is not None:
            if not np.isclose(wl.root_chord, w.tip_chord, rtol=1e-9, atol=0.0):
                raise ValueError(f"FoldingWing: winglet root_chord must equal the wing tip_chord "
                                 f"{w.tip_chord!r} m (the fold joins matching sections), got {wl.root_chord!r}")
            surfaces.append(AeroSurface("winglet", wl.chordwise_boxes, wl.spanwise_boxes))
            n_wl = self.beam_mesh.elements_on("winglet", self.winglet_axis_length)
            segments.append(BeamSegment("winglet", n_w + 1, n_w + 1 + n_wl))
            hinge = (n_w, n_w + 1)
            n_nodes = n_w + n_wl + 2
        object.__setattr__(self, "aero_layout", AeroLayout(surfaces))
        object.__setattr__(self, "beam_layout", BeamLayout(n_nodes, segments, hinge=hinge, clamp=0))

    # ------------------------------------------------------------------ planform lines
    def _wing_lines(self, eta):
        w = self.wing
        c = w.root_chord + (w.tip_chord - w.root_chord) * eta / w.semi_span
        x_le = eta * np.tan(w.le_sweep_deg * DEG)
        return c, x_le, x_le + w.elastic_axis * c

    def _winglet_lines(self, h):
        w, wl = self.wing, self.winglet
        c = wl.root_chord + (wl.tip_chord - wl.root_chord) * h / wl.span
        x_le = self._wing_lines(w.semi_span)[1] + h * np.tan(wl.le_sweep_deg * DEG)
        return c, x_le, x_le + w.elastic_axis * c

    @property
    def wing_axis_length(self):
        """Length of the wing's elastic axis from the root to the tip, m."""
        b = self.wing.semi_span
        dx = self._wing_lines(b)[2] - self._wing_lines(0.0)[2]
        return float(np.hypot(b, dx))

    @property
    def winglet_axis_length(self):
        """Length of the winglet's elastic axis from the hinge to its tip, m."""
        h = self.winglet.span
        dx = self._winglet_lines(h)[2] - self._winglet_lines(0.0)[2]
        return float(np.hypot(h, dx))

    def _wing_stations(self):
        w = self.wing
        return np.linspace(0.0, w.semi_span, w.spanwise_boxes + 1)

    def twist_weights(self):
        """(n_span + 1, n_cp) piecewise-linear weights: station twist = W @ twist_cp."""
        w = self.wing
        return twist_interpolation_matrix(self._wing_stations() / w.semi_span, w.n_twist_cp)

    # ------------------------------------------------------------------ design defaults
    def _twist_cp(self, twist_cp):
        """twist_cp as an array (default: wing.twist_deg), shape-checked."""
        w = self.wing
        twist_cp = np.asarray(w.twist_deg if twist_cp is None else twist_cp)
        if twist_cp.shape != (w.n_twist_cp,):
            raise ValueError(f"FoldingWing: twist_cp must have shape ({w.n_twist_cp},) "
                             f"(WingPlanform.twist_deg control points), got {twist_cp.shape}")
        return twist_cp

    def _defaults(self, twist_cp, cant, winglet_twist, winglet_toe):
        w, wl = self.wing, self.winglet
        twist_cp = self._twist_cp(twist_cp)
        check_twist(twist_cp, "FoldingWing", "twist_cp")
        if wl is None:
            if cant is not None or winglet_twist is not None or winglet_toe is not None:
                raise ValueError("FoldingWing: cant, winglet_twist and winglet_toe need a winglet "
                                 "(this FoldingWing has winglet=None)")
            return twist_cp, 0.0, 0.0, 0.0
        cant = wl.cant_deg if cant is None else cant
        winglet_twist = wl.twist_deg if winglet_twist is None else winglet_twist
        winglet_toe = wl.toe_deg if winglet_toe is None else winglet_toe
        check_cant(cant, "FoldingWing")
        check_twist(winglet_twist, "FoldingWing", "winglet_twist")
        check_twist(winglet_toe, "FoldingWing", "winglet_toe")
        check_twist(winglet_twist - winglet_toe, "FoldingWing", "winglet_twist - winglet_toe")
        return twist_cp, cant, winglet_twist, winglet_toe

    # ------------------------------------------------------------------ aero grids
    def x_aero0(self, twist_cp=None, cant=None, winglet_twist=None, winglet_toe=None, derivatives=False):
        """Corner grids of all surfaces (layout.py order), shape (n_points, 3), m.

        Parameters
        ----------
        twist_cp : (n_cp,) wing twist control points, deg (default: wing.twist_deg)
        cant : winglet cant, deg (default: winglet.cant_deg)
        winglet_twist, winglet_toe : deg (defaults from the winglet)
        derivatives : also return a dict of partials

        Returns
        -------
        x : (n_points, 3)
        partials (if derivatives) : dict with
            'twist' : (n_wing_points, 3) d x / d theta_station (per deg) of the wing points;
                      chain with ``twist_weights()`` (station j = column index of the grid)
            'cant', 'iota' : (n_winglet_points, 3) d x / d cant and d x / d incidence (per deg)
                      of the winglet points (d/d winglet_twist = d/d iota, d/d toe = -d/d iota)
            'fold_twist' : (n_winglet_points, 3) d x / d theta_f (per deg) of the winglet points;
                      chain with ``twist_weights()[-1]`` where the fold follows the tip twist
        """
        twist_cp, cant, winglet_twist, winglet_toe = self._defaults(twist_cp, cant, winglet_twist, winglet_toe)
        w, wl = self.wing, self.winglet
        gam = w.dihedral_deg * DEG
        cg, sg = np.cos(gam), np.sin(gam)
        # wing
        eta = self._wing_stations()
        c, _, x_ea = self._wing_lines(eta)
        xi = np.linspace(0.0, 1.0, w.chordwise_boxes + 1)[:, None]
        d = (xi - w.elastic_axis) * c[None, :]
        theta = (self.twist_weights() @ twist_cp) * DEG
        ct, st = np.cos(theta)[None, :], np.sin(theta)[None, :]
        X = x_ea[None, :] + d * ct
        Z = -d * st
        Y = np.broadcast_to(eta[None, :], X.shape)
        xw = np.stack([X, Y * cg - Z * sg, Y * sg + Z * cg], axis=-1).reshape(-1, 3)
        parts = [xw]
        if derivatives:
            dZ = -d * ct * DEG
            dwing = np.stack([-d * st * DEG, -dZ * sg, dZ * cg], axis=-1).reshape(-1, 3)
        if wl is not None:
            h = np.linspace(0.0, wl.span, wl.spanwise_boxes + 1)
            c, _, x_ea = self._winglet_lines(h)
            xi = np.linspace(0.0, 1.0, wl.chordwise_boxes + 1)[:, None]
            d = (xi - w.elastic_axis) * c[None, :]
            ramp = (h / wl.span if wl.twist_mode == "twisting" else np.ones_like(h))[None, :]
            iota = (winglet_twist - winglet_toe) * DEG * ramp
            ci, si = np.cos(iota), np.sin(iota)
            H = np.broadcast_to(h[None, :], d.shape).reshape(-1)
            s_fold = (x_ea[None, :] - self._wing_lines(w.semi_span)[2] + d * ci).reshape(-1)
            Zw = (-d * si).reshape(-1)
            theta_f = self.fold_twist(twist_cp)
            xl, dl = self._place_winglet(s_fold, H, Zw, cant, theta_f)
            parts.append(xl)
            if derivatives:
                e1 = self._fold_frame(theta_f)[0]
                d_s, d_zw = (-d * si * ramp * DEG).reshape(-1), (-d * ci * ramp * DEG).reshape(-1)
                diota = d_s[:, None] * e1 + d_zw[:, None] * dl["zw_dir"]
        x = np.concatenate(parts, axis=0)
        if not derivatives:
            return x
        out = {"twist": dwing}
        if wl is not None:
            out["cant"], out["fold_twist"], out["iota"] = dl["cant"], dl["fold_twist"], diota
        return x, out

    # ------------------------------------------------------------------ fold line
    @property
    def fold_follows_twist(self):
        """True if the fold line turns with the wing tip twist (winglet twist_mode 'twisting')."""
        return self.winglet is not None and self.winglet.twist_mode == "twisting"

    def fold_twist(self, twist_cp=None):
        """theta_f, deg: the wing tip station's twist ('twisting', = the last control point) or 0."""
        tip = self.twist_weights()[-1] @ self._twist_cp(twist_cp)
        return tip if self.fold_follows_twist else 0.0 * tip

    def _fold_frame(self, theta_f):
        """Unit vectors (3,) of the winglet frame at fold-line twist theta_f (deg): e1 along the fold
        line (aft), e_s the wing's span direction, n = e1 x e_s (module doc)."""
        gam, t = self.wing.dihedral_deg * DEG, theta_f * DEG
        cg, sg, ct, st = np.cos(gam), np.sin(gam), np.cos(t), np.sin(t)
        return (np.array([ct, st * sg, -st * cg]), np.array([0.0 * ct, cg + 0.0 * ct, sg + 0.0 * ct]),
                np.array([st, -ct * sg, ct * cg]))

    def _place_winglet(self, s_fold, H, Zw, cant, theta_f):
        """Winglet points from frame coordinates (n,) each: x = p_h + s e1 + H (cos phi e_s +
        sin phi n) + Zw (-sin phi e_s + cos phi n); and d x / d cant, d x / d theta_f (per deg),
        the Zw direction (-sin phi e_s + cos phi n)."""
        e1, e_s, n = self._fold_frame(theta_f)
        phi = cant * DEG
        cp, sp = np.cos(phi), np.sin(phi)
        h_dir, zw_dir = cp * e_s + sp * n, -sp * e_s + cp * n
        x = (self._hinge_point()[None, :] + s_fold[:, None] * e1 + H[:, None] * h_dir + Zw[:, None] * zw_dir)
        d_cant = (H[:, None] * zw_dir - Zw[:, None] * h_dir) * DEG
        # d e1 / d theta = -n, d n / d theta = e1, e_s fixed
        d_fold = (-s_fold[:, None] * n + (H * sp + Zw * cp)[:, None] * e1) * DEG
        return x, {"cant": d_cant, "fold_twist": d_fold, "zw_dir": zw_dir}

    # ------------------------------------------------------------------ beam line
    def x_struct0(self, cant=None, derivatives=False, twist_cp=None):
        """Beam nodes on the elastic axes, shape (n_nodes, 3), m (wing, hinge pair, winglet).

        twist_cp (default: wing.twist_deg) turns the fold line and with it the winglet nodes where
        the fold follows the tip twist. Returns also, if ``derivatives``, {'cant': d x_struct0 / d
        cant, 'fold_twist': d x_struct0 / d theta_f}, per deg, each (n_nodes, 3).
        """
        w, wl = self.wing, self.winglet
        if wl is not None:
            cant = wl.cant_deg if cant is None else cant
            check_cant(cant, "FoldingWing")
        elif cant is not None:
            raise ValueError("FoldingWing: cant needs a winglet (this FoldingWing has winglet=None)")
        gam = w.dihedral_deg * DEG
        cg, sg = np.cos(gam), np.sin(gam)
        seg = self.beam_layout.segment("wing")
        eta = np.linspace(0.0, w.semi_span, seg.last_node - seg.first_node + 1)
        x_ea = self._wing_lines(eta)[2]
        parts = [np.stack([x_ea, eta * cg, eta * sg], axis=-1)]
        d_cant, d_fold = [np.zeros_like(parts[0])], [np.zeros_like(parts[0])]
        if wl is not None:
            seg = self.beam_layout.segment("winglet")
            h = np.linspace(0.0, wl.span, seg.last_node - seg.first_node + 1)
            s_fold = self._winglet_lines(h)[2] - self._wing_lines(w.semi_span)[2]
            xl, dl = self._place_winglet(s_fold, h, np.zeros_like(h), cant, self.fold_twist(twist_cp))
            parts.append(xl)
            d_cant.append(dl["cant"])
            d_fold.append(dl["fold_twist"])
        x = np.concatenate(parts, axis=0)
        if derivatives:
            return x, {"cant": np.concatenate(d_cant, axis=0), "fold_twist": np.concatenate(d_fold, axis=0)}
        return x

    def _hinge_point(self):
        w = self.wing
        gam = w.dihedral_deg * DEG
        x_ea = self._wing_lines(w.semi_span)[2]
        return np.array([x_ea, w.semi_span * np.cos(gam), w.semi_span * np.sin(gam)])

    @property
    def hinge_point(self):
        """(3,) point of the fold line on the wing tip elastic axis, m (None without winglet)."""
        return None if self.winglet is None else self._hinge_point()

    def fold_axis(self, twist_cp=None, derivatives=False):
        """(3,) unit vector of the fold line (aft) at twist_cp (default: wing.twist_deg); a positive
        rotation about it increases cant. With ``derivatives`` also d axis / d theta_f, per deg."""
        e1, _, n = self._fold_frame(self.fold_twist(twist_cp))
        return (e1, -n * DEG) if derivatives else e1

    @property
    def hinge_axis(self):
        """(3,) fold-line unit vector at the planform's twist (None without winglet)."""
        return None if self.winglet is None else self.fold_axis()

    # ------------------------------------------------------------------ sections
    def element_midspan(self):
        """(n_elements,) midpoint of each element along its own segment's span, m (wing: eta
        from the root, winglet: H from the fold)."""
        mids = [self._mid("wing")]
        if self.winglet is not None:
            mids.append(self._mid("winglet"))
        return np.concatenate(mids)

    def element_stations(self):
        """(n_elements,) normalised arc length (0 root -> 1 tip of the beam line) of each element
        midpoint, on the flat (cant 0) jig line: stations for thickness or twist splines."""
        x = self.x_struct0(cant=0.0)
        el = self.beam_layout.elements
        length = np.linalg.norm(x[el[:, 1]] - x[el[:, 0]], axis=1)
        return (np.cumsum(length) - 0.5 * length) / length.sum()

    def beam_chord(self):
        """(n_elements,) streamwise chord at each element midpoint, m (exact element mean
        for the linear taper)."""
        chords = [self._wing_lines(self._mid("wing"))[0]]
        if self.winglet is not None:
            chords.append(self._winglet_lines(self._mid("winglet"))[0])
        return np.concatenate(chords)

    def beam_thickness(self):
        """(n_elements,) wing-box depth = thickness_to_chord * chord per element, m."""
        tc = [np.full(self.beam_layout.element_slice("wing").stop, self.wing.thickness_to_chord)]
        if self.winglet is not None:
            sl = self.beam_layout.element_slice("winglet")
            tc.append(np.full(sl.stop - sl.start, self.winglet.thickness_to_chord))
        return self.beam_chord() * np.concatenate(tc)

    def _mid(self, name):
        seg = self.beam_layout.segment(name)
        span = self.wing.semi_span if name == "wing" else self.winglet.span
        n = seg.last_node - seg.first_node
        return (np.arange(n) + 0.5) * span / n
