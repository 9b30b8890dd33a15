"""Options, coordinate inputs, G cache and declared sparsity shared by the two transfer components."""
import numpy as np
import openmdao.api as om

from aeroelastic_components.common.layout import AeroLayout, BeamLayout
from aeroelastic_components.transfer.transfer_cache import TransferCache
from aeroelastic_components.transfer.transfer_matrix import (
    METHODS, BeamSplineOptions, check_array, check_layouts)


# the transferred quantity of each output: its partial is G (u_aero) or G^T (f_struct)
TRANSFERRED = {"u_aero": "u_struct", "f_struct": "f_aero"}


class TransferComponent(om.ExplicitComponent):
    """Base of ``DisplacementTransfer`` and ``LoadTransfer``: the same G(x_aero0, x_struct0).

    The sparsity of G depends on which beam elements the aero points fall on. It is declared once,
    at setup, from the reference coordinates ``x_aero0_ref``/``x_struct0_ref`` widened by
    ``pattern_margin`` nodes on each side; without them every aero point may attach to every node
    of its segment (fine for small models). A run whose G leaves the declared pattern raises.
    ``frozen_inputs`` (set by loop_newton.LoopNewton): coordinates in it keep their last partials.
    """

    frozen_inputs = frozenset()

    def initialize(self):
        self.options.declare("aero_layout", types=AeroLayout, desc="aero corner grids (layout.AeroLayout)")
        self.options.declare("beam_layout", types=BeamLayout, desc="beam line (layout.BeamLayout)")
        self.options.declare("method", default="rigid_link", values=METHODS,
                             desc="rigid_link: rigid arms on the linearly interpolated beam; "
                                  "beam_spline: infinite beam spline as Nastran SPLINE2")
        self.options.declare("spline_options", default=BeamSplineOptions(), types=BeamSplineOptions,
                             desc="SPLINE2 attachment flexibilities DZ, DTHX, DTHY and DTOR (beam_spline only)")
        self.options.declare("x_aero0_ref", default=None, types=(np.ndarray, type(None)),
                             desc="reference (jig) aero points (n_points, 3), m: sparsity of the partials "
                                  "and default value of x_aero0")
        self.options.declare("x_struct0_ref", default=None, types=(np.ndarray, type(None)),
                             desc="reference (jig) beam nodes (n_nodes, 3), m: sparsity of the partials "
                                  "and default value of x_struct0")
        self.options.declare("coordinate_partials", default=True, types=bool,
                             desc="declare the partials w.r.t. x_aero0 and x_struct0 (shape design variables); "
                                  "False for analyses skips their construction (only totals read them)")
        self.options.declare("pattern_margin", default=2, types=int, lower=0,
                             desc="extra beam nodes on each side of the reference attachment window")

    def _setup_coordinates(self):
        al, bl = self.options["aero_layout"], self.options["beam_layout"]
        check_layouts(al, bl)
        xa_ref, xs_ref = self.options["x_aero0_ref"], self.options["x_struct0_ref"]
        if (xa_ref is None) != (xs_ref is None):
            raise ValueError("x_aero0_ref and x_struct0_ref: give both reference coordinate sets or neither")
        # G at the reference coordinates through the shared cache: the other transfer of the model
        # and the first run at these coordinates reuse it
        self._cache = TransferCache.shared(al, bl, self.options["method"], self.options["spline_options"])
        self._g_ref = None
        if xa_ref is not None:
            self._g_ref = self._cache.matrix(check_array(xa_ref, "x_aero0_ref", (al.n_points, 3)),
                                             check_array(xs_ref, "x_struct0_ref", (bl.n_nodes, 3)))
        self.add_input("x_aero0", val=np.zeros((al.n_points, 3)) if xa_ref is None else xa_ref,
                       units="m", desc="jig aero corner points of all surfaces (layout.AeroLayout order)")
        self.add_input("x_struct0", val=np.zeros((bl.n_nodes, 3)) if xs_ref is None else xs_ref,
                       units="m", desc="jig beam nodes (layout.BeamLayout order)")
        self._patterns = None

    def _declare(self, of, wrts):
        if not self.options["coordinate_partials"]:
            wrts = [w for w in wrts if w not in ("x_aero0", "x_struct0")]
        if self._patterns is None:
            self._patterns = self._cache.partial_patterns(self._g_ref, self.options["pattern_margin"])
        for wrt in wrts:
            # as CSR (DeclaredPattern.csr): G or G^T is applied in every sweep of the coupled loop, the
            # coordinate partials once per adjoint solve
            self.declare_partials(of, wrt, val=self._patterns[of, wrt].csr())

    def _coordinates(self, inputs):
        al, bl = self.options["aero_layout"], self.options["beam_layout"]
        return (check_array(inputs["x_aero0"], "x_aero0", (al.n_points, 3)),
                check_array(inputs["x_struct0"], "x_struct0", (bl.n_nodes, 3)))

    def transfer_matrix(self, inputs):
        """G at the current coordinates (cached)."""
        return self._cache.matrix(*self._coordinates(inputs))

    def _set_partials(self, inputs, partials, of, state):
        """Partials of ``of`` at the current coordinates: (G or G^T values on the declared sparsity,
        {wrt: D} with coordinate-partial values = D @ state), built once per geometry."""
        xa, xs = self._coordinates(inputs)
        coords = tuple(c for c in ("x_aero0", "x_struct0") if c not in self.frozen_inputs) \
            if self.options["coordinate_partials"] else ()
        deriv = self._cache.derivatives(xa, xs) if coords else None
        if getattr(self, "_lin_version", None) != (id(self._cache), self._cache.n_builds):
            g = self._cache.matrix(xa, xs)
            transfer = TRANSFERRED[of]
            pattern = self._patterns[of, transfer]
            values = pattern.csr(pattern.values(g if of == "u_aero" else g.T))
            self._lin = (transfer, values, {})
            self._lin_version = (id(self._cache), self._cache.n_builds)
        transfer, values, maps = self._lin
        partials[of, transfer] = values
        for wrt in coords:
            if wrt not in maps:
                maps[wrt] = deriv.contraction_map(of, wrt, self._patterns[of, wrt])
            partials[of, wrt] = self._patterns[of, wrt].csr(maps[wrt] @ state)
