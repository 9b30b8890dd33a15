"""Small ATR 72-like models for the coupled tests (the seed's planform on coarse lattices)."""
from dataclasses import replace

from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.presets.atr72 import atr72_wing, atr72_winglet
from aeroelastic_components.coupling.static_model import ModelDefinition


def small_definition(cant=0.0, coupling="linear", transfer="beam_spline", nonlinear_solver="newton",
                     linear_solver="lbgs", hinge_stiffness=float("inf"), winglet=True, nc=4, ns=12, **kw):
    """ATR 72 wing (+ winglet) with nc x ns boxes on the wing, nc x 4 on the winglet, 24 + 6 beam elements."""
    wing = replace(atr72_wing("coarse"), chordwise_boxes=nc, spanwise_boxes=ns)
    wl = replace(atr72_winglet("coarse", cant_deg=cant), chordwise_boxes=nc, spanwise_boxes=4) if winglet else None
    mesh = BeamMesh(wing_elements=24, winglet_elements=6 if winglet else None)
    solver = CouplingOptions(coupling=coupling, transfer=transfer, nonlinear_solver=nonlinear_solver,
                             linear_solver=linear_solver)
    return ModelDefinition(wing=wing, winglet=wl, beam_mesh=mesh, solver=solver, hinge_stiffness=hinge_stiffness,
                           **kw)
