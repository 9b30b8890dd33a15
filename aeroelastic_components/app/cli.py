"""Command line: ``aeroelastic static MODEL ...``, ``aeroelastic flutter MODEL ...``,
``aeroelastic paper-cases ...``, ``aeroelastic doe-report CASES.sql``, ``aeroelastic nastran DECK``
and ``aeroelastic export-nastran MODEL DECK``."""
import argparse
import gc
import json
import sys
from pathlib import Path

from aeroelastic_components.app.model_file import ModelFileError


def freeze_imported_objects():
    """Move every object alive now (the imported libraries, some 2e5 objects) out of the cyclic garbage
    collector's generations (``gc.freeze``), so that a full collection triggered during a run walks only
    the run's objects. Called once per command, after its imports and before its run."""
    gc.freeze()


def _static(args):
    from aeroelastic_components.app.analysis import format_summary, run_static
    from aeroelastic_components.app.model_file import load_model
    freeze_imported_objects()

    model = load_model(args.model)
    if not isinstance(model, dict):                       # a version-2 model: trimmed as its [trim] says
        return _static_aircraft(args, model)
    if args.coupled:
        raise ValueError(f"{args.model}: --coupled applies to version-2 models (a version-1 model always runs "
                         f"through the coupled groups)")
    result = run_static(model, alpha_deg=args.alpha, mach=args.mach, altitude=args.altitude, q=args.q,
                        cant_deg=args.cant, rigid=args.rigid, divergence=args.divergence, lift=args.lift,
                        blas_threads=args.blas_threads, numba_threads=args.numba_threads, strict=args.strict,
                        fields=bool(args.plot or args.vtk))
    fields = result.pop("fields", None)
    print(format_summary(result))
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))
        print(f"wrote {args.json}")
    if args.plot:
        from aeroelastic_components.app.analysis import plot_static
        for path in plot_static(result, args.plot):
            print(f"wrote {path}")
        if fields is not None:
            from aeroelastic_components.app.figures_3d import plot_deformed_wing, plot_span_loading
            fields.title = (f"alpha {result['alpha_deg']:.2f} deg, q {result['q']:.0f} Pa"
                            + (f", cant {result['cant_deg']:g} deg" if result["cant_deg"] is not None else ""))
            for path in (plot_deformed_wing(fields, Path(args.plot) / "deformed_wing.png"),
                         plot_span_loading([fields], Path(args.plot) / "span_loading.png")):
                print(f"wrote {path}")
    if args.vtk and fields is not None:
        from aeroelastic_components.app.paraview import write_vtk
        for path in write_vtk([fields], args.vtk):
            print(f"wrote {path}")
    return 0 if result["converged"] else 1


V1_ONLY_FLAGS = ("alpha", "mach", "altitude", "q", "lift", "cant", "rigid", "divergence", "strict", "plot", "vtk")


def _static_aircraft(args, model):
    from aeroelastic_components.app.aircraft_analysis import format_aircraft, run_aircraft
    given = [f"--{k}" for k in V1_ONLY_FLAGS if getattr(args, k) not in (None, False)]
    if given:
        raise ValueError(f"{args.model} is a version-2 model: {', '.join(given)} apply to version-1 models only "
                         f"(edit its [trim] table instead)")
    if args.coupled:
        from aeroelastic_components.app.aircraft_coupled import format_aircraft_coupled, run_aircraft_coupled
        result = run_aircraft_coupled(model)
        print(format_aircraft_coupled(result))
    else:
        result = run_aircraft(model)
        print(format_aircraft(result))
    if args.json:
        Path(args.json).write_text(json.dumps({k: v for k, v in result.items() if k != "tables_text"}, indent=1))
        print(f"wrote {args.json}")
    return 0


def _flutter(args):
    from aeroelastic_components.app.flutter_report import format_flutter, plot_flutter, run_flutter
    from aeroelastic_components.app.model_file import load_model
    freeze_imported_objects()

    model = load_model(args.model)
    result = run_flutter(model, speeds=args.speeds, density=args.density, altitude=args.altitude, mach=args.mach,
                         hinge_stiffness=args.hinge_stiffness, n_modes=args.modes, n_track=args.track,
                         aero=args.aero, nsm=args.nsm, progress=True)
    print(format_flutter(result))
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))
        print(f"wrote {args.json}")
    if args.plot:
        for path in plot_flutter(result, args.plot):
            print(f"wrote {path}")
    return 0


def _hinge_value(text):
    """A hinge stiffness (N m/rad) or 'locked'."""
    if text.strip().lower() in ("locked", "inf"):
        return float("inf")
    return float(text)


def _paper_cases(args):
    from aeroelastic_components.app.paper_cases import run_paper_cases
    freeze_imported_objects()

    run_paper_cases(args.out, quick=args.quick, model_path=args.model, progress=None if args.quiet else print)
    return 0


def _doe_report(args):
    from aeroelastic_components.app.doe_report import main_doe_report

    return main_doe_report([args.cases] + (["--out", args.out] if args.out else []))


def _nastran(args):
    from aeroelastic_components.app.nastran_run import format_deck_results, run_deck
    freeze_imported_objects()
    result = run_deck(args.deck, subcase=args.subcase,
                      progress=None if args.quiet else lambda text: print(f"running {text}", file=sys.stderr))
    print(format_deck_results(result))
    if args.json:
        doc = dict(result, subcases=[{k: v for k, v in s.items() if k != "tables_text"} for s in result["subcases"]])
        Path(args.json).write_text(json.dumps(doc, indent=1))
        print(f"wrote {args.json}")
    return 0


def _export_nastran(args):
    from aeroelastic_components.app.analysis import flight_point
    from aeroelastic_components.app.model_file import load_model
    from aeroelastic_components.coupling.static_model import ModelDefinition
    from aeroelastic_components.nastran.export import sol144_deck, static_deck

    model = load_model(args.model)
    if not isinstance(model, dict):                      # a version-2 (general) model
        if args.tip_load is not None or args.dialect != "msc":
            raise ValueError("export-nastran: a version-2 model is written as its SOL 144 deck only "
                             "(--tip-load and --dialect nastran95 apply to version-1 models)")
        from aeroelastic_components.app.general_export import general_deck
        Path(args.deck).write_text(general_deck(model))
        print(f"wrote {args.deck}")
        return 0
    definition = ModelDefinition.from_model(model)
    if args.tip_load is not None:
        text = static_deck(definition, args.tip_load, dialect=args.dialect)
    else:
        if args.dialect != "msc":
            raise ValueError("export-nastran: NASTRAN-95 has no SOL 144: --dialect nastran95 needs --tip-load "
                             "(the structure-only linear static deck)")
        text = sol144_deck(definition, [flight_point(model)])
    Path(args.deck).write_text(text)
    print(f"wrote {args.deck}")
    return 0


def build_parser():
    parser = argparse.ArgumentParser(prog="aeroelastic", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    st = sub.add_parser("static", help="one static aeroelastic analysis of a model file")
    st.add_argument("model", help="model file (.toml or .json)")
    st.add_argument("--alpha", type=float, help="angle of attack (deg), overrides flight.alpha_deg")
    st.add_argument("--mach", type=float, help="Mach number, overrides flight.mach")
    group = st.add_mutually_exclusive_group()
    group.add_argument("--altitude", type=float, help="ISA altitude (m), overrides the flight section")
    group.add_argument("--q", type=float, help="dynamic pressure (Pa), overrides the flight section")
    st.add_argument("--lift", type=float, help="trim alpha so that the lift (N, half model) is LIFT, as SOL 144's "
                                                "TRIM (--alpha is then the start); overrides flight.lift")
    st.add_argument("--cant", type=float, help="winglet cant angle (deg), overrides winglet.cant_deg")
    st.add_argument("--rigid", action="store_true", help="aerodynamics only, no structural coupling")
    st.add_argument("--divergence", action="store_true",
                    help="also rigid/elastic CL_alpha and the divergence dynamic pressure (SOL 144 extras)")
    st.add_argument("--blas-threads", type=int, metavar="N",
                    help="BLAS threads during the run (default 1, or as OPENBLAS_NUM_THREADS / OMP_NUM_THREADS "
                         "set it; see aeroelastic_components.common.thread_pools)")
    st.add_argument("--numba-threads", type=int, metavar="N",
                    help="numba threads during the run (default 1 below 1000 boxes, else numba's default, or "
                         "as NUMBA_NUM_THREADS sets it)")
    st.add_argument("--strict", action="store_true",
                    help="an unstable (q above divergence) or large-deflection result is an error (exit 2), "
                         "not a warning")
    st.add_argument("--coupled", action="store_true",
                    help="version-2 restrained models (no SUPORT): run the coupled OpenMDAO groups "
                         "(StaticAeroelasticPoint) at the [trim]'s fixed ANGLEA instead of the trim kernel")
    st.add_argument("--json", metavar="OUT", help="write the results as JSON")
    st.add_argument("--plot", metavar="DIR", help="write PNG plots of the deformation into DIR (along the beam, "
                                                   "a 3-D view with delta-p and von Mises, the spanwise loading)")
    st.add_argument("--vtk", metavar="DIR", help="write ParaView files into DIR: boxes and beam as .vtu "
                                                 "(meshio, the 'viz' extra) and a .pvd collection")
    st.set_defaults(func=_static)

    fl = sub.add_parser("flutter", help="p-k flutter sweep (modes, V-g, V-f, flutter and divergence speeds)")
    fl.add_argument("model", help="model file (.toml or .json)")
    fl.add_argument("--speeds", nargs=3, type=float, metavar=("LO", "HI", "N"), default=(20.0, 350.0, 34),
                    help="velocity grid, m/s (default 20 350 34)")
    group = fl.add_mutually_exclusive_group()
    group.add_argument("--density", type=float, help="air density (kg/m^3)")
    group.add_argument("--altitude", type=float, help="ISA altitude (m) for the density (default: the model's)")
    fl.add_argument("--mach", type=float, help="Mach number of the aerodynamics, overrides flight.mach")
    fl.add_argument("--hinge-stiffness", nargs="+", type=_hinge_value, metavar="K",
                    help="fold hinge stiffness values, N m/rad or 'locked' (a sweep draws flutter speed vs K)")
    fl.add_argument("--modes", type=int, default=20, help="locked-hinge modes in the basis (default 20)")
    fl.add_argument("--track", type=int, default=12, help="modes tracked by the p-k sweep (default 12)")
    fl.add_argument("--aero", choices=("dlm", "quasi-steady-vlm"), default="dlm",
                    help="aerodynamics: the doublet-lattice method (default) or the steady vortex lattice with "
                         "the rate normalwash (quasi-steady, no unsteady kernel)")
    fl.add_argument("--nsm", nargs=2, type=float, metavar=("KG_PER_M", "CG"),
                    help="uniform non-structural mass (kg/m) with its centre of mass CG chords aft of the beam "
                         "axis, radius of gyration c/4 (the model files carry the structure's mass only)")
    fl.add_argument("--json", metavar="OUT", help="write the results as JSON")
    fl.add_argument("--plot", metavar="DIR", help="write V-g, V-f (and flutter vs hinge stiffness) PNGs into DIR")
    fl.set_defaults(func=_flutter)

    pc = sub.add_parser("paper-cases", help="the reference paper's 4 flight cases x 6 models (24 runs)")
    pc.add_argument("--out", default="paper_cases", help="output folder (default: paper_cases)")
    pc.add_argument("--quick", action="store_true", help="the coarsest model only (4 runs)")
    pc.add_argument("--model", help="model file (default: problems/models/atr72_paper.toml)")
    pc.add_argument("--quiet", action="store_true", help="no progress lines (the table is still printed)")
    pc.set_defaults(func=_paper_cases)

    na = sub.add_parser("nastran", help="run the TRIM subcases of a Nastran SOL 144 deck (the deck's units)")
    na.add_argument("deck", help="bulk data deck (.bdf / .dat): executive, case control and bulk data")
    na.add_argument("--subcase", type=int, help="run only this subcase id")
    na.add_argument("--json", metavar="OUT", help="write the results as JSON")
    na.add_argument("--quiet", action="store_true", help="no progress lines")
    na.set_defaults(func=_nastran)

    dr = sub.add_parser("doe-report", help="CSV and contour plots of a recorded DOE sweep (problems/doe_cant_twist.py)")
    dr.add_argument("cases", help="the sweep's case file CASES.sql (per-rank files CASES.sql_<rank> are merged)")
    dr.add_argument("--out", help="output folder (default: beside the case file)")
    dr.set_defaults(func=_doe_report)

    ex = sub.add_parser("export-nastran", help="write the model as a Nastran SOL 144 deck (SI units), or its "
                                               "structure alone under a tip load (linear static)")
    ex.add_argument("model", help="model file (.toml or .json)")
    ex.add_argument("deck", help="the Nastran deck to write (.bdf)")
    ex.add_argument("--tip-load", nargs=6, type=float, metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                    help="structure only: a linear static deck with this load (N, N m, basic axes) at the beam tip")
    ex.add_argument("--dialect", choices=("msc", "nastran95"), default="msc",
                    help="msc (CBEAM, RBE2: MSC/Simcenter Nastran, the default) or nastran95 (CBAR, MPC: "
                         "NASTRAN-95 rigid format 1, with --tip-load)")
    ex.set_defaults(func=_export_nastran)
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ModelFileError as err:
        print(f"aeroelastic: model file error: {err}", file=sys.stderr)
        return 2
    except ValueError as err:
        print(f"aeroelastic: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
