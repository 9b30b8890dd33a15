"""The reference paper's study: 4 flight cases x 6 models (3 beam element sizes x 2 box meshes) = 24 runs.

Each model is built once and solved for the four cases (section 9 of the reference paper: alpha 3 / 8 deg
at sea level (q = 11348.4 Pa) and 7000 m (q = 4604.32 Pa), Mach 0.4). Every run is recorded
with OpenMDAO's SqliteRecorder (``cases_<element size>m_<boxes>.sql``, one per model); the table goes to ``results.md`` / ``results.csv``
next to the paper's Nastran times (Table 6) and the figures like the reference paper's Figures 11-15 to PNG,
with a 3-D view of case 3 of the finest model (``deformed_wing_case3_*.png``) and its spanwise loading
(``span_loading.png``); ParaView files of every model's four cases go to ``vtk/`` (``model_<element
size>m_<boxes>.pvd``, one .vtu per case for the boxes and one for the beam, with meshio if installed).
"""
import time
from dataclasses import replace
from pathlib import Path


from aeroelastic_components.common.progress import Progress
from aeroelastic_components.app import figures_3d, paper_figures
from aeroelastic_components.app.analysis import collect, newton_iterations
from aeroelastic_components.app.result_fields import point_fields
from aeroelastic_components.solvers.openmdao_adapter import SqliteRecorderHooks
from aeroelastic_components.geometry.planform import BeamMesh
from aeroelastic_components.app.model_file import load_model
from aeroelastic_components.presets.atr72 import BOX_MESHES, ELEMENT_SIZES_M, load_seed
from aeroelastic_components.coupling.static_model import FlightPoint, ModelDefinition, build_problem, set_flight_points

# the shipped model files live in the repository's problems/models (an editable install, as the README says)
MODELS_DIR = Path(__file__).resolve().parents[2] / "problems" / "models"
DEFAULT_MODEL = MODELS_DIR / "atr72_paper.toml"
RECORDED = ["*CL", "*CDi", "*lift", "*hinge_moment*", "*max_translation", "*max_rotation", "*von_mises",
            "*failure", "*tip_displacement"]


class StudyRecorder(SqliteRecorderHooks):
    """OpenMDAO's SqliteRecorder without the model-viewer data and without an fsync per metadata
    row (``PRAGMA synchronous = OFF``).

    The recorder commits once per system and solver when it records the model's metadata, and with
    an fsync per commit the study's run time follows the disk's latency rather than the solves. The
    file is the same SQLite case file
    (``om.CaseReader`` reads it); only a crash while writing could leave it incomplete.
    """

    def __init__(self, filepath):
        super().__init__(filepath, record_viewer_data=False)

    def on_database(self, connection):
        connection.execute("PRAGMA synchronous = OFF")


def seed_cases(mach=0.4):
    """The reference paper's four flight cases (section 9) as FlightPoints named 'point', with their ids."""
    seed = load_seed()
    return [(c["id"], c["altitude_m"], FlightPoint("point", alpha_deg=c["alpha_deg"], mach=mach, q=c["q"]))
            for c in seed["cases_section9"]]


def seed_models(quick=False):
    """(element size m, box mesh name) of the six models of Table 6, in the table's order."""
    models = [(es, boxes) for es in ELEMENT_SIZES_M for boxes in ("coarse", "fine")]
    return models[:1] if quick else models


def nastran_seconds():
    """{(element size, boxes '600+200' style): seconds} from the reference paper's Table 6."""
    return {(r["element_size_m"], r["boxes"]): r["seconds"] for r in load_seed()["nastran_cost_table6"]}


def model_definition(base, element_size, boxes):
    """``base`` with the reference paper's beam element size and box mesh."""
    m = BOX_MESHES[boxes]
    wing = replace(base.wing, chordwise_boxes=m.wing_chordwise, spanwise_boxes=m.wing_spanwise)
    winglet = base.winglet and replace(base.winglet, chordwise_boxes=m.winglet_chordwise,
                                       spanwise_boxes=m.winglet_spanwise)
    return replace(base, wing=wing, winglet=winglet, beam_mesh=BeamMesh(element_size=element_size))


def run_paper_cases(out_dir="paper_cases", quick=False, model_path=None, progress=print):
    """Run the study, write table, figures and the case database into ``out_dir``; return the rows.

    ``progress``: callable(str) for the progress lines (``common.progress``) and the table, or None
    (quiet: no progress lines; the table and the list of files are printed)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    model_path = Path(model_path or DEFAULT_MODEL)
    base = ModelDefinition.from_model(load_model(model_path))
    nastran = nastran_seconds()
    cases = seed_cases(load_model(model_path)["flight"]["mach"])
    results = []
    t_start = time.perf_counter()
    models = seed_models(quick)
    bar = Progress("paper case", 4 * len(models), progress)
    for k, (es, boxes) in enumerate(models):
        d = model_definition(base, es, boxes)
        t0 = time.perf_counter()
        prob = build_problem(d, [cases[0][2]], geometry_partials=False, analysis_only=True)
        prob.add_recorder(StudyRecorder(str(out_dir / f"cases_{es}m_{boxes}.sql")))
        prob.recording_options["includes"] = RECORDED
        for system in prob.model.system_iter(recurse=True, include_self=True):
            system.recording_options["options_excludes"] = ["*"]   # layouts and meshes: not case data
        prob.final_setup()
        setup_time = time.perf_counter() - t0
        m = BOX_MESHES[boxes]
        box_label = f"{m.wing_chordwise * m.wing_spanwise}+{m.winglet_chordwise * m.winglet_spanwise}"
        name = f"{es} m, {box_label} boxes"
        fields = []
        for case_id, altitude, point in cases:
            set_flight_points(prob, [point])
            t1 = time.perf_counter()
            prob.run_model()
            wall = time.perf_counter() - t1
            prob.record(f"{name} | case {case_id}")
            r = collect(prob, "point")
            r.update(model=name, case=case_id, altitude=altitude, element_size=es, boxes=box_label,
                     iterations=newton_iterations(prob, "point"), wall_time=wall, setup_time=setup_time,
                     nastran_seconds=nastran.get((es, box_label), ""))
            results.append(r)
            fields.append(point_fields(prob, "point", title=f"{name}, case {case_id}"))
            bar.step("ok", f"{name}, case {case_id}: max translation {r['max_translation']:.4g} m, "
                           f"hinge moment {r['hinge_moment']:.4g} N m, {wall:.3f} s")
        prob.cleanup()
        vtk = _write_vtk(fields, out_dir / "vtk", f"model_{es}m_{boxes}", progress or print)
    table = paper_figures.write_table(results, out_dir)
    finest = results[-1]["model"]
    figures = paper_figures.plot_cases(results, finest, out_dir)
    figures += paper_figures.plot_deformed_beam(
        [r for r in results if r["model"] == finest and r["case"] == 3][0], out_dir)
    case3 = fields[[c for c, _, _ in cases].index(3)]          # the finest model is the last one
    figures += [figures_3d.plot_deformed_wing(case3, out_dir / "deformed_wing_case3_translation.png",
                                              beam_colour="translation"),
                figures_3d.plot_deformed_wing(case3, out_dir / "deformed_wing_case3_von_mises.png"),
                figures_3d.plot_span_loading(fields, out_dir / "span_loading.png",
                                             labels=[f"case {c}: alpha {p.alpha_deg:g} deg, {a:.0f} m"
                                                     for c, a, p in cases])]
    if not quick:
        figures.append(paper_figures.plot_element_sizes(results, 3, results[-1]["boxes"], out_dir))
    progress = progress or print
    progress(table)
    progress(f"{len(results)} runs in {time.perf_counter() - t_start:.1f} s; wrote {out_dir / 'results.md'}, "
             f"{out_dir / 'results.csv'}, {len(models)} case files cases_*.sql, "
             + (f"ParaView files in {vtk.parent} and " if vtk else "") + ", ".join(str(f) for f in figures))
    return results


def _write_vtk(fields, out_dir, stem, progress):
    """The ParaView files of one model's cases (paraview.write_vtk); None, said once, without meshio."""
    try:
        from aeroelastic_components.app.paraview import write_vtk
        return write_vtk(fields, out_dir, stem)[-1]
    except ImportError as err:
        progress(f"no ParaView files: {err}")
        return None


def seed_ordering_holds(results, model):
    """The reference paper's section 9 finding: case 3 has the largest translation and stress of
    ``model``'s four cases."""
    runs = {r["case"]: r for r in results if r["model"] == model}
    top_t = max(runs, key=lambda c: runs[c]["max_translation"])
    top_s = max(runs, key=lambda c: runs[c]["max_von_mises"])
    return top_t == 3 and top_s == 3
