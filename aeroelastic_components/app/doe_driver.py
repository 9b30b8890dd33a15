"""DOE driver: winglet cant x winglet twist x the reference paper's four flight cases, recorded to SQLite.

One ``StaticAeroelasticModel`` holds the reference paper's four flight cases (section 9: alpha 3 / 8 deg,
q = 11348.4 Pa (sea level) / 4604.32 Pa (7000 m), Mach 0.4) as four flight points ``case1`` ..
``case4``; an OpenMDAO ``DOEDriver`` runs it over a full-factorial grid (or a Latin hypercube) of
``cant`` and ``winglet_twist`` (deg) and an ``om.SqliteRecorder`` records every case (design,
hinge moment, CDi, CL, KS failure index, max translation, success flag and message).

- A failed case (Newton not converged -> ``om.AnalysisError``, or a bad design -> ``ValueError``,
  turned into an AnalysisError so that its reason is recorded) is recorded with ``success = 0``
  and its message, and the sweep goes on; ``aeroelastic doe-report CASES.sql`` marks it.
- Every case starts from the same initial state (the states after setup), so a case's answer does
  not depend on which cases ran before it on the same process: the MPI sweep equals the serial one.
- Under MPI (``mpirun -n N python doe_cant_twist.py --parallel``) the cases are spread over the
  processes by OpenMDAO (``run_parallel=True``, ``procs_per_model=1``); each process writes its own
  case file ``CASES.sql_<rank>``, which the report merges.

The script ``problems/doe_cant_twist.py`` runs it from the command line, then
``aeroelastic doe-report CASES.sql`` reports it.
"""
import itertools
import time

import numpy as np
import openmdao.api as om
from openmdao.utils.mpi import MPI

from aeroelastic_components.app.model_file import load_model
from aeroelastic_components.app.paper_cases import MODELS_DIR, model_definition
from aeroelastic_components.coupling.static_model import (FlightPoint, ModelDefinition, StaticAeroelasticModel,
                                                          set_flight_points)
from aeroelastic_components.geometry.planform import CANT_RANGE_DEG, TWIST_LIMIT_DEG
from aeroelastic_components.presets.atr72 import load_seed
from aeroelastic_components.solvers.openmdao_adapter import DOEDriverHooks, linear_vectors, nonlinear_vectors

DEFAULT_MODEL = MODELS_DIR / "atr72_wingbox.toml"

DESIGN_VARIABLES = ("cant", "winglet_twist")
"""The swept inputs (deg), promoted names of the model."""

CASE_INDEX = "doe.case_index"
"""A design variable that carries the case's position in the design list (merging rank files)."""

RESPONSES = ("hinge_moment", "hinge_moment_structural", "CDi", "CL", "failure", "max_translation")
"""Per-point outputs recorded for every case (promoted as ``<point>.<name>``)."""


def seed_flight_points(mach=0.4):
    """The reference paper's four flight cases (section 9) as FlightPoints ``case1`` .. ``case4``
    (q given, Pa)."""
    return [FlightPoint(f"case{c['id']}", alpha_deg=c["alpha_deg"], mach=mach, q=c["q"])
            for c in load_seed()["cases_section9"]]


def full_factorial(cants, twists):
    """All (cant, winglet twist) pairs, cant-major: [(c0, t0), (c0, t1), ...] (deg)."""
    return [(float(c), float(t)) for c, t in itertools.product(cants, twists)]


def latin_hypercube(n_samples, cant_range, twist_range, seed=0):
    """``n_samples`` (cant, twist) pairs from a Latin hypercube (scipy.stats.qmc) over the ranges (deg)."""
    from scipy.stats import qmc

    if not (isinstance(n_samples, int) and n_samples >= 2):
        raise ValueError(f"latin_hypercube: n_samples must be an integer >= 2, got {n_samples!r}")
    try:
        sampler = qmc.LatinHypercube(d=2, rng=np.random.default_rng(seed))
    except TypeError:  # scipy < 1.15 names it seed
        sampler = qmc.LatinHypercube(d=2, seed=np.random.default_rng(seed))
    unit = sampler.random(n_samples)
    lo = np.array([cant_range[0], twist_range[0]], dtype=float)
    hi = np.array([cant_range[1], twist_range[1]], dtype=float)
    return [(float(c), float(t)) for c, t in qmc.scale(unit, lo, hi)]


def check_designs(designs):
    """Raise ValueError for an empty design list or a pair that is not two finite numbers."""
    if len(designs) == 0:
        raise ValueError("DOE: the design list is empty")
    arr = np.asarray(designs, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or not np.all(np.isfinite(arr)):
        raise ValueError("DOE: designs must be finite (cant deg, winglet twist deg) pairs")
    return arr


class SweepDOEDriver(DOEDriverHooks):
    """``om.DOEDriver`` that restarts each case from one state, records bad designs, prints progress.

    - before each case the model's outputs (states included) are reset to their values at the
      first case and the linear vectors to zero (the linear solvers' start), so the answer of a case is independent of the order of the cases;
    - a ``ValueError`` of the model (a bad design, e.g. twist beyond the geometry's limit) is
      raised again as ``om.AnalysisError``: the DOEDriver records it as a failed case
      (``success = 0``, ``msg`` = the traceback, whose last line is the reason) and goes on;
    - the case's success flag and message go to the recorder (DOEDriverHooks);
    - after each case it calls ``progress`` with a line ``case k/n (failed) elapsed ETA``.

    Options (besides DOEDriver's): ``n_cases`` (int, cases of the whole sweep, for the ETA) and
    ``progress`` (callable taking a str, or None for silence).
    """

    def add_options(self, options):
        options.declare("n_cases", types=int, default=0, desc="number of cases of the whole sweep (ETA)")
        options.declare("progress", default=print, allow_none=True, desc="callable(str) for progress lines")

    def on_setup(self, problem):
        self._initial_outputs = None
        self._t_start = None
        self._n_done = 0
        self._n_failed = 0

    def solve_case(self, run):
        try:
            return run()
        except ValueError as err:
            raise om.AnalysisError(f"bad design: {err}") from err

    def before_case(self, case):
        model = self.driven_problem.model
        outputs = nonlinear_vectors(model)[0]
        if self._initial_outputs is None:
            self._initial_outputs = outputs.asarray(copy=True)
            self._t_start = time.perf_counter()
        else:
            outputs.set_val(self._initial_outputs)
        # the linear solvers start from the last d_outputs (LinearBlockGS warm start): clear them too
        for vec in linear_vectors(model):
            vec.set_val(0.0)

    def after_case(self, case):
        self._n_done += 1
        self._n_failed += 0 if self.case_metadata["success"] else 1
        if self.options["progress"] is not None:
            self.options["progress"](self._progress_line())

    def _progress_line(self):
        parallel = bool(MPI and self.options["run_parallel"])
        n_procs = self.problem_comm.size // self.options["procs_per_model"] if parallel else 1
        color = self.case_color if parallel else 0
        total = self.options["n_cases"]
        # cases i with i % n_procs == color run here (DOEDriver's parallel case generator)
        mine = len(range(color, total, n_procs))
        elapsed = time.perf_counter() - self._t_start
        eta = elapsed / self._n_done * (mine - self._n_done) if mine else float("nan")
        who = f"[rank {self.problem_comm.rank}] " if n_procs > 1 else ""
        status = "ok" if self.case_metadata["success"] else "FAILED"
        eta_s = f"ETA {eta:6.1f} s" if mine else ""
        return (f"{who}DOE case {self._n_done}/{mine or '?'} {status:6s} ({self._n_failed} failed) "
                f"elapsed {elapsed:6.1f} s {eta_s}")


def build_doe_problem(definition, designs, points, recorder_path, run_parallel=False, procs_per_model=1,
                      progress=print):
    """An ``om.Problem`` (set up) sweeping ``designs`` = [(cant deg, winglet twist deg), ...].

    Parameters
    ----------
    definition : ModelDefinition with a winglet
    designs : sequence of (cant, twist) pairs, deg; the case index is the position in it
    points : FlightPoints of the one multipoint model
    recorder_path : str or Path of the SQLite case file (per process under MPI: ``<path>_<rank>``)
    run_parallel, procs_per_model : DOEDriver's MPI options (ignored without MPI)
    progress : callable(str) or None
    """
    if definition.winglet is None:
        raise ValueError("DOE over cant and winglet twist: the model has no winglet")
    arr = check_designs(designs)
    cases = [[("cant", c), ("winglet_twist", t), (CASE_INDEX, float(k))] for k, (c, t) in enumerate(arr)]
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=definition, points=list(points),
                                                             geometry_partials=False), promotes=["*"])
    prob.model.add_subsystem("doe", om.IndepVarComp("case_index", 0.0, desc="position of the case in the design list"))
    prob.model.add_design_var("cant", lower=CANT_RANGE_DEG[0], upper=CANT_RANGE_DEG[1], units="deg")
    prob.model.add_design_var("winglet_twist", lower=-TWIST_LIMIT_DEG, upper=TWIST_LIMIT_DEG, units="deg")
    prob.model.add_design_var(CASE_INDEX)
    driver = SweepDOEDriver(om.ListGenerator(cases), n_cases=len(cases), progress=progress)
    if run_parallel:
        driver.options["run_parallel"] = True
        driver.options["procs_per_model"] = procs_per_model
    driver.recording_options["record_desvars"] = True
    driver.recording_options["includes"] = [f"{p.name}.{r}" for p in points for r in RESPONSES]
    driver.add_recorder(om.SqliteRecorder(str(recorder_path)))
    prob.driver = driver
    prob.setup()
    set_flight_points(prob, points)
    return prob


def run_sweep(definition, designs, points=None, recorder_path="cases.sql", run_parallel=False, procs_per_model=1,
              progress=print):
    """Build, run and clean up (close the case file of) the sweep; return the Problem.

    ``points`` default to the reference paper's four flight cases; see ``build_doe_problem`` for the rest.
    """
    points = seed_flight_points() if points is None else points
    prob = build_doe_problem(definition, designs, points, recorder_path, run_parallel=run_parallel,
                             procs_per_model=procs_per_model, progress=progress)
    prob.run_driver()
    prob.cleanup()
    return prob


def coarse_definition(model_path=DEFAULT_MODEL, element_size=0.025, boxes="coarse"):
    """The model file's definition on the paper's coarse mesh (0.025 m elements, 600 + 200 boxes)."""
    return model_definition(ModelDefinition.from_model(load_model(model_path)), element_size, boxes)
