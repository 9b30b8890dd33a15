"""Models for the static aeroelastic tests: a straight uniform strip-like wing and a small ATR 72-like wing."""
from dataclasses import replace

import numpy as np

from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.geometry.planform import BeamMesh, WingPlanform
from aeroelastic_components.presets.atr72 import atr72_wing, atr72_winglet
from aeroelastic_components.coupling.static_model import ModelDefinition
from aeroelastic_components.structures import AL2024


def straight_wing(semi_span, chord, ea_offset, gj, n_span, chordwise_boxes=1, bending_i=1e3, symmetric=True):
    """Unswept rectangular wing, elastic axis ea_offset (chord fraction) aft of the quarter chord.

    Explicit PBEAM section: torsion G J = gj (N m^2), bending I1 = I2 = bending_i m^4 (very stiff),
    no shear deformation; n_span boxes and n_span beam elements along the semi-span.
    """
    wing = WingPlanform(semi_span=semi_span, root_chord=chord, tip_chord=chord, chordwise_boxes=chordwise_boxes,
                        spanwise_boxes=n_span, elastic_axis=0.25 + ea_offset)
    sec = dict(A=1.0, I1=bending_i, I2=bending_i, I12=0.0, J=gj / AL2024.G, shear_area_1=np.inf,
               shear_area_2=np.inf)
    return ModelDefinition(wing=wing, winglet=None, beam_mesh=BeamMesh(wing_elements=n_span), section="explicit",
                           explicit_sections={"wing": sec}, symmetric=symmetric,
                           solver=CouplingOptions(linear_solver="direct"))


def small_atr(cant=0.0, winglet=True, nc=4, ns=12, hinge_stiffness=np.inf, section="wingbox", **kw):
    """ATR 72 planform on a coarse lattice (nc x ns wing boxes, nc x 4 winglet), 24 + 6 beam elements,
    wing-box sections, linear (SOL 144) coupling with a direct linear solver."""
    wing = replace(atr72_wing("coarse"), chordwise_boxes=nc, spanwise_boxes=ns)
    wl = replace(atr72_winglet("coarse", cant_deg=cant), chordwise_boxes=nc, spanwise_boxes=4) if winglet else None
    mesh = BeamMesh(wing_elements=24, winglet_elements=6 if winglet else None)
    return ModelDefinition(wing=wing, winglet=wl, beam_mesh=mesh, section=section, hinge_stiffness=hinge_stiffness,
                           solver=CouplingOptions(coupling="linear", linear_solver="direct"), **kw)


def clamped_straight_wing_trim():
    """The straight wing above (8 m semi-span, e.a. 0.15 c aft of the quarter chord, G J = 2e5 N m^2, 8 x 2
    boxes) as a clamped StaticTrimModel (no SUPORT: restrained only) beside its clamped-wing SOL 144
    operators. Returns (model, StaticAeroelasticOperators, q = 0.3 q_div)."""
    from aeroelastic_components.stability.free_flying_trim import AeroReference, Spline, StaticTrimModel
    from aeroelastic_components.stability.static_aeroelastic import StaticAeroelasticOperators, beam_sections
    from aeroelastic_components.structures.frame_graph import BeamChain, Constraint, FrameGraph
    from aeroelastic_components.structures.frame_model import FrameModel
    defn = straight_wing(8.0, 1.0, 0.15, gj=2.0e5, n_span=8, chordwise_boxes=2)
    ops = StaticAeroelasticOperators(defn, mach=0.3)
    geo = ops.folding_wing
    q = 0.3 * ops.divergence(mode_shape=False).q_div
    xs = ops.x_struct0
    ids = tuple(range(1, len(xs) + 1))
    graph = FrameGraph(ids, xs, [BeamChain("wing", ids, beam_sections(defn, geo), defn.material, (1.0, 0.0, 0.0))],
                       spcs=[Constraint(ids[0], "123456")])
    boxes = tuple(range(geo.aero_layout.n_boxes))
    model = StaticTrimModel(FrameModel(graph), geo.aero_layout, ops.x_aero0,
                            [Spline("wing", boxes, ids, method=defn.solver.transfer)], 0.3,
                            AeroReference(1.0, 16.0, ops.s_ref), symmetric=True, legs=defn.solver.legs,
                            wake=defn.solver.wake)
    return model, ops, q
