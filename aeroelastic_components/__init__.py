"""Static and dynamic aeroelastic analysis and optimisation of wings with folding winglets, as an OpenMDAO plugin.

The public API (imported on first use, so that ``import aeroelastic_components.structures`` stays
light):

- model files: ``load_model``, ``ModelFileError``
- the model: ``ModelDefinition``, ``FlightPoint``, ``CouplingOptions``, ``build_problem``,
  ``set_flight_points``, ``StaticAeroelasticModel``, ``StaticAeroelasticPoint``, ``AeroelasticCoupling``
- one analysis with its summary: ``run_static``, ``format_summary``
- SOL 144 extras: ``divergence_pressure``, ``lift_slope_ratio``
- flutter (p-k): ``FlutterModel``, ``run_flutter``
- SOL 145 aerodynamics: ``GeneralisedAeroForces`` (doublet-lattice Q_hh(M, k) through the spline),
  ``DoubletLatticeAero`` (its Q(k) provider for the flutter solvers, FlutterModel's default)
- the paper study: ``run_paper_cases``
- DOE sweeps: ``run_sweep``, ``build_doe_problem``; their report: ``write_report``
- MPhys 2.0 builders (the ``mphys`` extra): ``VortexLatticeBuilder``, ``BeamBuilder``,
  ``BeamTransferBuilder``, ``FoldingWingGeometryBuilder``, ``coupled_solvers``
- lifting surfaces (chains of CAERO1-like sections): ``LiftingSurface``, ``SurfaceSection``, ``lattice_grids``
- static aeroelastic trim, restrained or free flying with SUPORT (SOL 144): ``StaticTrimModel``,
  ``AeroReference``, ``Spline``, ``Control``, ``hinge_rotation_control``; its tables: ``derivative_tables``,
  ``DerivativeTables``; as OpenMDAO components: ``StaticTrim`` (the trimmed state), ``TrimFunctionals`` (its
  coefficients, hinge moments, displacements, trim values), ``StabilityDerivatives`` (the three tables)
- control surfaces and monitor points (``ModelDefinition(control_surfaces=..., aero_monitors=...,
  beam_monitors=...)``): ``BoxSet``, ``ControlSurface`` (AESURF-like), ``AeroMonitor`` (MONPNT1-like),
  ``BeamStation`` (MONPNT3-like)
- Nastran bulk data in: ``read_deck`` (a checked deck), ``deck_model`` (its frame, surfaces, splines, trims)
- Nastran SPLINE2 in its CID system (DTHX / DTHY < 0, dumbbell grids): ``Spline2``; a deck's splines for the
  trim: ``trim_splines``
- Nastran bulk data out: ``sol144_deck``, ``static_deck`` (a wing + winglet model), ``general_deck`` (a
  version-2 model); a deck run as ``aeroelastic nastran`` does: ``run_deck``
- version-2 (general) models: ``parse_model_v2``, ``AircraftModelFile``; trimmed: ``run_aircraft``; restrained
  through ``build_problem``: ``aircraft_definition`` (an ``AircraftDefinition``)
"""
import importlib

__version__ = "0.1.0"

_PUBLIC = {
    "load_model": "app.model_file", "ModelFileError": "app.model_file",
    "ModelDefinition": "coupling.static_model", "FlightPoint": "coupling.static_model",
    "build_problem": "coupling.static_model", "set_flight_points": "coupling.static_model",
    "StaticAeroelasticModel": "coupling.static_model", "AircraftDefinition": "coupling.aircraft_definition",
    "aircraft_definition": "app.aircraft_coupled",
    "CouplingOptions": "coupling.coupled", "StaticAeroelasticPoint": "coupling.coupled",
    "AeroelasticCoupling": "coupling.coupled",
    "run_static": "app.analysis", "format_summary": "app.analysis",
    "divergence_pressure": "stability.static_aeroelastic", "lift_slope_ratio": "stability.static_aeroelastic",
    "FlutterModel": "stability.flutter_analysis", "run_flutter": "app.flutter_report",
    "GeneralisedAeroForces": "aerodynamics.generalised_aero_forces", "DoubletLatticeAero": "stability.dlm_aero",
    "run_paper_cases": "app.paper_cases",
    "run_sweep": "app.doe_driver", "build_doe_problem": "app.doe_driver",
    "write_report": "app.doe_report",
    "VortexLatticeBuilder": "mphys", "BeamBuilder": "mphys", "BeamTransferBuilder": "mphys",
    "FoldingWingGeometryBuilder": "mphys", "coupled_solvers": "mphys",
    "LiftingSurface": "geometry.lifting_surface", "SurfaceSection": "geometry.lifting_surface",
    "lattice_grids": "geometry.lifting_surface",
    "StaticTrimModel": "stability.free_flying_trim", "AeroReference": "stability.free_flying_trim",
    "Spline": "stability.free_flying_trim", "Control": "stability.free_flying_trim",
    "hinge_rotation_control": "stability.free_flying_trim",
    "derivative_tables": "stability.derivative_tables", "DerivativeTables": "stability.derivative_tables",
    "StaticTrim": "stability.static_trim_comp", "TrimFunctionals": "stability.static_trim_comp",
    "StabilityDerivatives": "stability.stability_derivatives_comp",
    "BoxSet": "aerodynamics.box_set", "ControlSurface": "aerodynamics.control_surface",
    "AeroMonitor": "aerodynamics.aero_monitor", "BeamStation": "structures.beam_monitor",
    "read_deck": "nastran.deck", "deck_model": "nastran.deck_model",
    "Spline2": "transfer.spline2", "trim_splines": "nastran.deck_splines",
    "sol144_deck": "nastran.export", "static_deck": "nastran.export", "general_deck": "app.general_export",
    "run_deck": "app.nastran_run", "parse_model_v2": "app.model_file_v2", "AircraftModelFile": "app.model_file_v2",
    "run_aircraft": "app.aircraft_analysis",
}
__all__ = sorted(_PUBLIC)


def __getattr__(name):
    """PEP 562: import the public name's module on first access."""
    if name not in _PUBLIC:
        raise AttributeError(f"module 'aeroelastic_components' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"aeroelastic_components.{_PUBLIC[name]}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
