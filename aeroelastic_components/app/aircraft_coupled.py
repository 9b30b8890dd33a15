"""A restrained version-2 model (``model_file_v2.AircraftModelFile``) through the coupled OpenMDAO groups.

The same model as ``aircraft_analysis.trim_model`` builds for the trim kernel (the surfaces' lattice,
one spline per surface to its beam chain, the controls as boxes rotating about the leading edge of their
first chordwise row), here as an ``AircraftDefinition`` (``aircraft_definition``) on the ``BeamLayout`` of
its FrameGraph (``structures.frame_layout``) for ``build_problem``: the same StaticAeroelasticModel and
flight points as the wing + winglet (several points, lift trim, drivers), analytic totals, Newton. Restrained
only (SPCs, no SUPORT): the angle of attack and the control deflections are the [trim]'s fixed values,
every other variable must be zero (the coupled point has no rates or accelerations).

The coupled point takes the free stream at alpha, V = (cos a, 0, sin a), in the deformation's
normalwash too; the kernel (Nastran's SOL 144) linearises it at alpha = 0. On flat surfaces the two
agree exactly after the substitution ANGLEA = sin a, q -> q cos a (tests/coupling/test_branched_coupling.py);
in general they differ at O(alpha) in the elastic increment.
"""
import math
import time

import numpy as np

from aeroelastic_components.aerodynamics.aero_monitor import AeroMonitor
from aeroelastic_components.aerodynamics.box_set import BoxSet
from aeroelastic_components.aerodynamics.control_surface import ControlSurface
from aeroelastic_components.app.aircraft_analysis import control_boxes, surface_boxes
from aeroelastic_components.app.model_file import ModelFileError
from aeroelastic_components.coupling.aircraft_definition import AircraftDefinition
from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.coupling.static_model import FlightPoint, build_problem
from aeroelastic_components.geometry.lifting_surface import lattice_grids
from aeroelastic_components.structures.frame_layout import frame_layout


def _check_restrained(model):
    """ModelFileError unless the model is one the coupled point runs: restrained, [trim] all fixed,
    only ANGLEA and control deflections non-zero, one spline method without attachment flexibilities."""
    if model.graph.suport:
        raise ModelFileError("suport: a free-flying model is trimmed by the kernel (run without --coupled); the "
                             "coupled groups solve the restrained (SPC) model")
    if model.trim.free:
        raise ModelFileError(f"trim.free: {list(model.trim.free)}: the coupled point solves no trim unknowns "
                             f"(restrained: fix them)")
    controls = {c.name for c in model.controls}
    moving = [k for k, v in model.trim.fixed if k != "ANGLEA" and k not in controls and v != 0.0]
    if moving:
        raise ModelFileError(f"trim.fixed: {moving} must be 0 with --coupled (the coupled point has no rates or "
                             f"accelerations)")
    methods = {(sp.method, sp.dz, sp.dthx, sp.dthy) for sp in model.splines}
    if len(methods) > 1 or any(m[1:] != (0.0, 0.0, 0.0) for m in methods):
        raise ModelFileError("surface.spline: with --coupled every surface takes the same method and no "
                             f"attachment flexibilities (dz = dthx = dthy = 0), got {sorted(methods)}")
    return methods.pop()[0]


def aircraft_definition(model, solver=None):
    """The ``coupling.aircraft_definition.AircraftDefinition`` of a restrained AircraftModelFile (for
    ``build_problem``): its lattice, the FrameLayout of its graph with one spline per surface, its
    controls (boxes rotating about the leading edge of their first chordwise row; the [trim]'s fixed
    deflections as the points' defaults), its aero monitors and reference values. ModelFileError for a
    model the coupled groups do not run (``_check_restrained``)."""
    method = _check_restrained(model)
    ref = model.reference
    layout, x0 = lattice_grids(model.surfaces, ref["symmetric"])
    splines = {name: sp.beam for sp, s in zip(model.splines, model.surfaces) for name in s.lattice_names()}
    fl = frame_layout(model.graph, splines)
    controls = []
    for spec in model.controls:
        boxes, p0, p1 = control_boxes(spec, model.surfaces, layout, x0)
        controls.append(ControlSurface(spec.name, BoxSet(spec.name, boxes=tuple(int(b) for b in boxes)), p0, p1 - p0))
    monitors = []
    for m in model.monitors:
        if m.kind == "aero":
            boxes = np.concatenate([surface_boxes(layout, s) for s in model.surfaces if s.name in m.surfaces])
            monitors.append(AeroMonitor(m.name, BoxSet(m.name, boxes=tuple(int(b) for b in boxes)), m.point, m.axes))
    fixed = dict(model.trim.fixed)
    return AircraftDefinition(
        aero_layout=layout, x_aero0=x0, frame=fl, s_ref=float(ref["area"]), c_ref=float(ref["chord"]),
        length_ref=float(ref["span"]), moment_ref=tuple(float(v) for v in ref["point"]),
        solver=solver or CouplingOptions(coupling="linear", transfer=method),
        symmetric=bool(ref["symmetric"]), control_surfaces=tuple(controls), aero_monitors=tuple(monitors),
        deflections_deg=tuple((c.name, math.degrees(fixed.get(c.name, 0.0))) for c in controls))


def trim_flight_point(model, name="point"):
    """The model's [trim] as a FlightPoint ``name``: alpha = ANGLEA (deg), its Mach and q."""
    return FlightPoint(name, math.degrees(dict(model.trim.fixed).get("ANGLEA", 0.0)), mach=model.trim.mach,
                       q=model.trim.q)


def run_aircraft_coupled(model):
    """Run the restrained model through the coupled point; the results dict of ``aeroelastic static
    --coupled --json`` (``wall_time`` covers building and solving)."""
    t0 = time.perf_counter()
    d = aircraft_definition(model)
    prob = build_problem(d, [trim_flight_point(model)], geometry_partials=False, threads=None)
    prob.run_model()
    fl, layout = d.frame, d.aero_layout
    wall = time.perf_counter() - t0
    u = prob.get_val("point.u_struct").reshape(-1, 6)
    return {"kind": "aircraft_coupled", "mach": model.trim.mach, "q": model.trim.q,
            "alpha_deg": float(prob.get_val("point.alpha", units="deg")[0]),
            "lift": float(prob.get_val("point.lift")[0]), "CL": float(prob.get_val("point.CL")[0]),
            "CM": float(prob.get_val("point.CM")[0]),
            "hinge_moments": {c.name: float(prob.get_val(f"point.hinge_moment_{c.name}")[0]) for c in model.controls},
            "displacements": {int(g): u[fl.node_of[g]].tolist() for g in model.graph.node_ids},
            "max_translation": float(np.linalg.norm(u[:, :3], axis=1).max()),
            "max_rotation": float(np.abs(u[:, 3:]).max()),
            "n_boxes": layout.n_boxes, "n_elements": fl.layout.n_elements, "wall_time": wall}


def format_aircraft_coupled(r):
    """The text summary ``aeroelastic static --coupled`` prints."""
    lines = [f"restrained static aeroelastic point (coupled groups, linear coupling): Mach {r['mach']:g}, "
             f"q {r['q']:.6g} Pa, alpha {r['alpha_deg']:.4g} deg",
             f"  lift {r['lift']:.6g} N, CL {r['CL']:.6g}, CM {r['CM']:.6g}",
             f"  max translation {r['max_translation']:.4g} m, max rotation {r['max_rotation']:.4g} rad"]
    lines += [f"  hinge moment {k}: {v:.6g} N m" for k, v in r["hinge_moments"].items()]
    lines.append(f"  {r['n_boxes']} boxes, {r['n_elements']} beam elements, {r['wall_time']:.3f} s")
    return "\n".join(lines)
