"""OpenMDAO component: jig geometry of a wing with a folding winglet (aero grids, beam line,
fold hinge, section chords) from the twist and cant design variables."""
import numpy as np
import openmdao.api as om

from .folding_wing import FoldingWing
from .planform import BeamMesh, WingletPlanform, WingPlanform


class WingGeometry(om.ExplicitComponent):
    """Aero corner grids ``x_aero0`` and beam nodes ``x_struct0`` of a wing + folding winglet.

    Wraps the kernel :class:`FoldingWing` (see its module for the construction). Partials are
    analytic and sparse: a wing point depends only on the twist control points of its own
    spanwise station (piecewise-linear, <= 2 of them); winglet points and nodes depend on cant,
    winglet points on winglet twist/toe; the wing's beam nodes do not move with twist (they lie
    on the elastic axis); with a twisting winglet (twist_mode 'twisting') the fold line follows
    the wing tip chord, so the winglet points and nodes and the hinge axis also depend on the tip
    station's twist control points; the hinge point and section chords depend on no input.

    After ``setup`` the kernel is available as ``self.folding_wing`` (its ``aero_layout`` and
    ``beam_layout`` give the array layouts the other disciplines need).
    """

    def initialize(self):
        self.options.declare("wing", types=WingPlanform, desc="wing planform and aero box divisions")
        self.options.declare("winglet", default=None, types=(WingletPlanform, type(None)),
                             desc="winglet planform (None: plain wing, no fold hinge)")
        self.options.declare("beam_mesh", types=BeamMesh, desc="beam element size or element counts")

    def setup(self):
        geo = FoldingWing(self.options["wing"], self.options["winglet"], self.options["beam_mesh"])
        self.folding_wing = geo
        wing, wl = geo.wing, geo.winglet
        n_pts = geo.aero_layout.n_points
        n_nodes = geo.beam_layout.n_nodes
        n_elem = geo.beam_layout.n_elements
        self.add_input("twist_cp", val=np.array(wing.twist_deg), shape=(wing.n_twist_cp,), units="deg",
                       desc="wing twist control points root -> tip, nose-up, evenly spaced, piecewise-linear")
        if wl is not None:
            self.add_input("cant", val=wl.cant_deg, units="deg",
                           desc="winglet rotation about the fold line (0 flat, 90 vertical up)")
            self.add_input("winglet_twist", val=wl.twist_deg, units="deg",
                           desc="winglet incidence about its own span axis, nose-up")
            self.add_input("winglet_toe", val=wl.toe_deg, units="deg",
                           desc="winglet toe-out (incidence = winglet_twist - winglet_toe)")
        self.add_output("x_aero0", shape=(n_pts, 3), units="m",
                        desc="aero box corner grids of all surfaces (layout.AeroLayout order)")
        self.add_output("x_struct0", shape=(n_nodes, 3), units="m",
                        desc="beam nodes on the elastic axis (wing, coincident hinge pair, winglet)")
        self.add_output("beam_chord", val=geo.beam_chord(), shape=(n_elem,), units="m",
                        desc="streamwise chord at each beam element midpoint")
        self.add_output("beam_thickness", val=geo.beam_thickness(), shape=(n_elem,), units="m",
                        desc="wing-box depth (thickness_to_chord * chord) per beam element")
        if wl is not None:
            self.add_output("hinge_point", val=geo.hinge_point, shape=(3,), units="m",
                            desc="point of the fold line on the wing tip elastic axis")
            self.add_output("hinge_axis", val=geo.hinge_axis, shape=(3,), units=None,
                            desc="unit vector of the fold line (dimensionless); +rotation increases cant")

    def setup_partials(self):
        geo = self.folding_wing
        wing, wl = geo.wing, geo.winglet
        lay = geo.aero_layout
        # --- d x_aero0 / d twist_cp: wing point (i, j) <- cp columns of station j
        s = geo.aero_layout.surface("wing")
        n_cp = wing.n_twist_cp
        stations = np.linspace(0.0, 1.0, s.n_span + 1)
        if n_cp == 1:
            cols_j = np.zeros((s.n_span + 1, 1), dtype=int)
        else:
            k = np.minimum(np.floor(stations * (n_cp - 1)).astype(int), n_cp - 2)
            cols_j = np.stack([k, k + 1], axis=1)
        self._cols_j = cols_j
        self._W = geo.twist_weights()
        i, j = np.meshgrid(np.arange(s.n_chord + 1), np.arange(s.n_span + 1), indexing="ij")
        point = (i * (s.n_span + 1) + j).ravel()
        jj = j.ravel()
        rows, cols = [], []
        for c in range(3):
            for m in range(cols_j.shape[1]):
                rows.append(3 * point + c)
                cols.append(cols_j[jj, m])
        self._tw_point, self._tw_j = point, jj
        if wl is not None:
            # winglet points / nodes / hinge axis <- cant, the tip station's twist control points
            sl = lay.point_slice("winglet")
            pts = np.arange(sl.start, sl.stop)
            xyz = np.concatenate([3 * pts, 3 * pts + 1, 3 * pts + 2])
            nodes = geo.beam_layout.segment("winglet").nodes
            nxyz = np.concatenate([3 * nodes, 3 * nodes + 1, 3 * nodes + 2])
            self._tip_cols = cols_j[-1]
            self.declare_partials("x_aero0", ["cant", "winglet_twist", "winglet_toe"], rows=xyz,
                                  cols=np.zeros_like(xyz))
            self.declare_partials("x_struct0", "cant", rows=nxyz, cols=np.zeros_like(nxyz))
            if geo.fold_follows_twist:
                n_tip = len(self._tip_cols)
                self.declare_partials("x_struct0", "twist_cp", rows=np.repeat(nxyz, n_tip),
                                      cols=np.tile(self._tip_cols, len(nxyz)))
                self.declare_partials("hinge_axis", "twist_cp", rows=np.repeat(np.arange(3), n_tip),
                                      cols=np.tile(self._tip_cols, 3))
                # the wing rows of x_aero0 / twist_cp, then the winglet rows (tip control points)
                rows.append(np.repeat(xyz, n_tip))
                cols.append(np.tile(self._tip_cols, len(xyz)))
        self.declare_partials("x_aero0", "twist_cp", rows=np.concatenate(rows), cols=np.concatenate(cols))

    def _args(self, inputs):
        if self.folding_wing.winglet is None:
            return dict(twist_cp=inputs["twist_cp"])
        return dict(twist_cp=inputs["twist_cp"], cant=inputs["cant"][0],
                    winglet_twist=inputs["winglet_twist"][0], winglet_toe=inputs["winglet_toe"][0])

    def compute(self, inputs, outputs):
        geo = self.folding_wing
        args = self._args(inputs)
        outputs["x_aero0"] = geo.x_aero0(**args)
        outputs["x_struct0"] = geo.x_struct0(cant=args.get("cant"), twist_cp=args["twist_cp"])
        outputs["beam_chord"] = geo.beam_chord()
        outputs["beam_thickness"] = geo.beam_thickness()
        if geo.winglet is not None:
            outputs["hinge_point"] = geo.hinge_point
            outputs["hinge_axis"] = geo.fold_axis(args["twist_cp"])

    def compute_partials(self, inputs, partials):
        geo = self.folding_wing
        args = self._args(inputs)
        _, d = geo.x_aero0(derivatives=True, **args)
        dtw = d["twist"]  # (n_wing_points, 3) per deg of station twist
        vals = []
        for c in range(3):
            for m in range(self._cols_j.shape[1]):
                vals.append(dtw[self._tw_point, c] * self._W[self._tw_j, self._cols_j[self._tw_j, m]])
        if geo.winglet is None:
            partials["x_aero0", "twist_cp"] = np.concatenate(vals)
            return
        w_tip = self._W[-1, self._tip_cols]        # d theta_f / d twist_cp[tip columns] ('twisting')

        def xyz_by_tip_cp(dx):                     # (n, 3) per deg of theta_f -> declared order
            return np.outer(np.concatenate([dx[:, 0], dx[:, 1], dx[:, 2]]), w_tip).ravel()

        follows = geo.fold_follows_twist
        partials["x_aero0", "twist_cp"] = np.concatenate(vals + ([xyz_by_tip_cp(d["fold_twist"])] if follows else []))
        partials["x_aero0", "cant"] = np.concatenate([d["cant"][:, 0], d["cant"][:, 1], d["cant"][:, 2]])
        dio = np.concatenate([d["iota"][:, 0], d["iota"][:, 1], d["iota"][:, 2]])
        partials["x_aero0", "winglet_twist"] = dio
        partials["x_aero0", "winglet_toe"] = -dio
        _, dn = geo.x_struct0(cant=args["cant"], twist_cp=args["twist_cp"], derivatives=True)
        nodes = geo.beam_layout.segment("winglet").nodes
        partials["x_struct0", "cant"] = np.concatenate([dn["cant"][nodes, c] for c in range(3)])
        if follows:
            partials["x_struct0", "twist_cp"] = xyz_by_tip_cp(dn["fold_twist"][nodes])
            partials["hinge_axis", "twist_cp"] = np.outer(geo.fold_axis(args["twist_cp"], derivatives=True)[1],
                                                          w_tip).ravel()
