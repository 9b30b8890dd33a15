"""The contract with OpenMDAO: every internal the adapter uses exists as expected, and nothing else
uses one.

1. ``openmdao_adapter.INTERNALS`` is checked against the installed OpenMDAO: methods by their
   parameters, instance attributes on the objects of a small set-up, run and differentiated model
   (groups, components, solvers, vectors, a Jacobian, a DOE driver and an SQLite recorder), classes by
   import. A failure names the internal and the adapter function that uses it.
2. A few behaviours the adapter relies on, on that model (the connection table, the vector slices,
   the block Gauss-Seidel sweep through ``gs_sweep``).
3. A static scan (AST) of every .py under aeroelastic_components/, problems/, benchmarks/ and tests/
   but the adapter and this file: no attribute access ``x._name`` and no method defined in a class
   under a name that is one of OpenMDAO's private names (collected by dir() over the same objects
   and OpenMDAO's classes), no ``import openmdao.X`` other than openmdao.api,
   openmdao.utils.assert_utils and openmdao.utils.mpi. Our own private names must not collide.
"""
import ast
import inspect
import pathlib

import numpy as np
import openmdao
import openmdao.api as om
import pytest

from aeroelastic_components.solvers import openmdao_adapter as oma
from aeroelastic_components.solvers.coupled_linear_solvers import LoopBlockGS

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCANNED = ("aeroelastic_components", "problems", "benchmarks", "tests")
EXEMPT = {ROOT / "aeroelastic_components" / "solvers" / "openmdao_adapter.py", pathlib.Path(__file__).resolve()}
GROUPS = ("loop", "gs", "direct", "krylov")
ALLOWED_IMPORTS = {"openmdao", "openmdao.api", "openmdao.utils.assert_utils", "openmdao.utils.mpi"}


class Cycle(om.ImplicitComponent):
    """y = x + a y2 (residual form), one of two coupled states."""

    def initialize(self):
        self.options.declare("a", default=0.5)

    def setup(self):
        self.add_input("x", 1.0)
        self.add_input("other", 0.0)
        self.add_output("y", 0.0, res_ref=2.0)
        self.declare_partials("y", ["x", "other", "y"])

    def apply_nonlinear(self, inputs, outputs, residuals):
        residuals["y"] = outputs["y"] - inputs["x"] - self.options["a"] * inputs["other"]

    def linearize(self, inputs, outputs, partials):
        partials["y", "y"] = 1.0
        partials["y", "x"] = -1.0
        partials["y", "other"] = -self.options["a"]

    def solve_linear(self, d_outputs, d_residuals, mode):
        if mode == "fwd":
            d_outputs["y"] = d_residuals["y"]
        else:
            d_residuals["y"] = d_outputs["y"]


def _cycle_group(linear_solver):
    g = om.Group()
    g.add_subsystem("c1", Cycle(a=0.5))
    g.add_subsystem("c2", Cycle(a=0.25))
    g.add_subsystem("f", om.ExecComp("z = 3.0 * y"))
    g.connect("c1.y", ["c2.other", "f.y"])
    g.connect("c2.y", "c1.other")
    g.nonlinear_solver = om.NewtonSolver(solve_subsystems=False, maxiter=10, atol=1e-12, rtol=1e-12, iprint=-1)
    g.linear_solver = linear_solver
    return g


@pytest.fixture(scope="module")
def live(tmp_path_factory):
    """{class: [instances]} of a small model: set up, run, differentiated in both modes, and a DOE
    of two cases recorded to SQLite."""
    prob = om.Problem(reports=False)
    model = prob.model
    model.add_subsystem("ivc", om.IndepVarComp("x", 2.0))
    model.add_subsystem("loop", _cycle_group(LoopBlockGS(maxiter=50, atol=1e-14, rtol=1e-12)))
    model.add_subsystem("gs", _cycle_group(om.LinearBlockGS(maxiter=100, atol=1e-14, rtol=1e-13, iprint=-1)))
    model.add_subsystem("direct", _cycle_group(om.DirectSolver()))
    model.add_subsystem("krylov", _cycle_group(om.ScipyKrylov(atol=1e-14, rtol=1e-13)))
    model.connect("ivc.x", [f"{g}.c{i}.x" for g in GROUPS for i in (1, 2)])
    model.add_design_var("ivc.x")
    model.add_objective("loop.f.z")
    for g in GROUPS[1:]:
        model.add_constraint(f"{g}.f.z", upper=100.0)
    path = tmp_path_factory.mktemp("contract") / "cases.sql"
    prob.driver = om.DOEDriver(om.ListGenerator([[("ivc.x", 1.0)], [("ivc.x", 1.5)]]))
    recorder = om.SqliteRecorder(str(path), record_viewer_data=False)
    prob.driver.add_recorder(recorder)
    prob.setup(mode="rev")
    prob.run_driver()
    prob.cleanup()
    totals = {}
    for mode in ("fwd", "rev"):
        prob.setup(mode=mode)
        prob.set_val("ivc.x", 2.0)
        prob.run_model()
        totals[mode] = prob.compute_totals(of=[f"{g}.f.z" for g in GROUPS], wrt=["ivc.x"])
    objects = [prob, prob.driver, recorder]
    for system in model.system_iter(include_self=True, recurse=True):
        objects.append(system)
        objects += [s for s in (system.nonlinear_solver, system.linear_solver) if s is not None]
        objects += [v for v in oma.linear_vectors(system) + oma.nonlinear_vectors(system)]
    comp = model.loop.c1
    if hasattr(comp, "_get_jacobian"):                     # (the contract test may read internals)
        objects.append(comp._get_jacobian())
        objects += list(comp._get_jacobian()._subjacs.values())
    return dict(prob=prob, objects=objects, totals=totals, path=path)


def _instances(live, owner):
    return [o for o in live["objects"] if isinstance(o, owner)]


def _where(internal):
    owner = internal.owner if isinstance(internal.owner, str) else getattr(internal.owner, "__name__", "?")
    return (f"OpenMDAO {openmdao.__version__}: {owner}.{internal.name}, used by "
            f"openmdao_adapter.{internal.used_by}")


@pytest.mark.parametrize("internal", oma.INTERNALS, ids=lambda i: f"{getattr(i.owner, '__name__', i.owner)}.{i.name}")
def test_internal_exists_as_expected(internal, request):
    """(Classes and methods are checked without running a model, so that a release that breaks the
    model run still gets each missing one named.)"""
    if internal.kind == "class":
        try:
            module = __import__(internal.owner, fromlist=[internal.name])
        except ImportError:
            module = None
        assert isinstance(getattr(module, internal.name, None), type), f"{_where(internal)}: no such class"
        return
    owner = internal.owner
    assert owner is not None, f"{_where(internal)}: its owner class is missing (see the 'class' entries)"
    if internal.kind == "method":
        fn = getattr(owner, internal.name, None)
        assert callable(fn), f"{_where(internal)}: removed (no method)"
        params = [p for p in inspect.signature(fn).parameters if p not in ("self", "args", "kwargs")]
        assert tuple(params[:len(internal.params)]) == internal.params, \
            f"{_where(internal)}: signature changed to {tuple(params)}, expected {internal.params} first"
        return
    assert internal.kind == "attribute", f"unknown kind {internal.kind!r} in INTERNALS"
    instances = _instances(request.getfixturevalue("live"), owner)
    assert instances, f"contract test: the live model has no {owner.__name__} to check {internal.name} on"
    missing = [type(o).__name__ for o in instances if not hasattr(o, internal.name)]
    assert not missing, f"{_where(internal)}: removed (not on {', '.join(sorted(set(missing)))})"


def test_registry_covers_every_internal_of_the_adapter():
    """Every underscore attribute the adapter reads on an object is in INTERNALS (but its own)."""
    tree = ast.parse((ROOT / "aeroelastic_components" / "solvers" / "openmdao_adapter.py").read_text())
    own = {node.name for node in ast.walk(tree) if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    used = {node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)}
    used |= {node.args[1].value for node in ast.walk(tree)          # getattr(x, "_name", ...)
             if isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
             and node.func.id in ("getattr", "hasattr") and isinstance(node.args[1], ast.Constant)}
    used = {n for n in used if n.startswith("_") and not n.startswith("__")}
    listed = {i.name for i in oma.INTERNALS}
    assert used - listed - own == set(), f"internals used by the adapter but not in INTERNALS: {used - listed - own}"


# ---- behaviours ------------------------------------------------------------------------------------

def test_connection_table_and_vector_slices(live):
    prob = live["prob"]
    loop = prob.model.loop
    sources = oma.connection_sources(loop)
    assert sources["loop.c2.other"] == "loop.c1.y" and sources["loop.c1.x"] == "ivc.x", \
        "openmdao_adapter.connection_sources: _conn_global_abs_in2out no longer maps abs input -> abs source"
    for sub in oma.local_subsystems(loop):
        for parent, child in zip(oma.linear_vectors(loop), oma.linear_vectors(sub)):
            assert np.array_equal(parent.asarray()[oma.vector_slice(child)], child.asarray()), \
                f"openmdao_adapter.vector_slice: {sub.pathname}'s _parent_slice is not its part of the parent"
    assert [s.name for s in oma.local_subsystems(loop)] == ["c1", "c2", "f"], \
        "openmdao_adapter.local_subsystems: _subsystems_myproc is not the execution order"
    assert oma.subsystem(prob.model, "loop.c1") is loop.c1 and oma.subsystem(prob.model, "loop.nope") is None
    assert oma.model_of(loop.c1) is prob.model, "openmdao_adapter.model_of: _problem_meta['model_ref'] changed"
    assert oma.own_variables(loop.c1, "input") == ["loop.c1.x", "loop.c1.other"], \
        "openmdao_adapter.own_variables: _var_abs2meta no longer holds a component's absolute names in order"
    assert oma.iteration_count(loop.nonlinear_solver) >= 1 and oma.derivative_mode(prob) == "rev"


def test_totals_through_the_adapted_solvers_equal_the_direct_ones(live):
    """dz/dx of the cycle: y1 = x + y2 / 2, y2 = x + y1 / 4 -> y1 = (1 + 1/2) x / (1 - 1/8),
    dz/dx = 3 * 1.5 / 0.875; every group (LoopBlockGS, LinearBlockGS, DirectSolver, ScipyKrylov)
    in both modes, to
    rtol 1e-12 of the solves (the system's condition number is ~2): 1e-11."""
    expected = 3.0 * 1.5 / (1.0 - 0.125)
    for mode, J in live["totals"].items():
        for of in (f"{g}.f.z" for g in GROUPS):
            assert abs(J[of, "ivc.x"][0, 0] - expected) <= 1e-11 * expected, (mode, of, J[of, "ivc.x"])


def test_gs_sweep_is_a_block_gauss_seidel_iteration(live):
    """BlockGSHooks.gs_sweep (LinearBlockGS's iteration), repeated from d_outputs = 0 with a
    right-hand side r (fwd), converges to the DirectSolver's solution of the same scaled system
    (the 'direct' group is the same cycle): the sweep contracts by a1 a2 = 1/8, so 40 sweeps leave
    8^-40 of the start, below round-off; tolerance 1e-13 relative (condition number ~2)."""
    prob = live["prob"]
    loop, direct = prob.model.loop, prob.model.direct
    r = np.array([1.0, 2.0, 0.5])
    d_outputs = oma.linear_vectors(loop)[0]
    with _mode(loop.linear_solver, "fwd"):
        loop.linear_solver.rhs[:] = r
        d_outputs.set_val(0.0)
        for _ in range(40):
            loop.linear_solver.gs_sweep()
        swept = d_outputs.asarray(copy=True)
    oma.linear_vectors(direct)[1].set_val(r)
    direct.linear_solver.solve("fwd")
    reference = oma.linear_vectors(direct)[0].asarray(copy=True)
    assert np.max(np.abs(swept - reference)) <= 1e-13 * np.max(np.abs(reference)), (swept, reference)


class _mode:
    """Set the solver's mode and right-hand side vector as a solve does (contract test only)."""

    def __init__(self, solver, mode):
        self.solver, self.mode = solver, mode

    def __enter__(self):
        self.solver._mode = self.mode
        self.solver._update_rhs_vec()

    def __exit__(self, *exc):
        return False


# ---- the static scan ---------------------------------------------------------------------------------

def openmdao_private_names(live):
    """The private names (one leading underscore) of OpenMDAO's systems, problem, solvers, drivers,
    recorders, vectors and Jacobians: dir() of those classes in openmdao.api and their bases, and of the
    live model's objects of OpenMDAO's own classes (instance attributes; Cycle defines none of its own)."""
    from openmdao.core.system import System
    from openmdao.recorders.case_recorder import CaseRecorder
    from openmdao.solvers.solver import Solver
    from openmdao.core.driver import Driver
    families = (System, Solver, Driver, CaseRecorder, om.Problem)
    classes = [c for c in (getattr(om, n) for n in dir(om)) if isinstance(c, type) and issubclass(c, families)]
    objects = [o for o in live["objects"] if type(o).__module__.startswith("openmdao") or type(o) is Cycle]
    classes += [c for o in live["objects"] for c in type(o).__mro__ if c.__module__.startswith("openmdao")]
    names = set()
    for obj in classes + objects:
        names |= {n for n in dir(obj) if n.startswith("_") and not n.startswith("__")}
    return names


def _plain_classes(tree):
    """Names of the classes of a module that derive from no imported class (only from object or from
    other such classes of the module): their ``self._x`` are our own attributes, whatever the name."""
    defined = {node.name: node for node in ast.walk(tree) if isinstance(node, ast.ClassDef)}
    plain = set()
    changed = True
    while changed:
        changed = False
        for name, node in defined.items():
            bases = [b.id if isinstance(b, ast.Name) else None for b in node.bases]
            if name not in plain and all(b == "object" or b in plain for b in bases):
                plain.add(name)
                changed = True
    return plain


class _Scanner(ast.NodeVisitor):
    def __init__(self, filename, private, plain):
        self.filename, self.private, self.plain = filename, private, plain
        self.classes, self.found = [], []

    def report(self, node, what):
        self.found.append((node.lineno, f"{self.filename}:{node.lineno}", what))

    def visit_ClassDef(self, node):
        for item in node.body:
            if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)) and item.name in self.private \
                    and node.name not in self.plain:
                self.report(item, f"method {item.name} overrides an OpenMDAO hook (route it through openmdao_adapter)")
        self.classes.append(node.name)
        self.generic_visit(node)
        self.classes.pop()

    def visit_Attribute(self, node):
        own = (self.classes and self.classes[-1] in self.plain and isinstance(node.value, ast.Name)
               and node.value.id in ("self", "cls"))
        if node.attr in self.private and not own:
            self.report(node, f"attribute {node.attr} (an OpenMDAO internal)")
        self.generic_visit(node)

    def visit_Call(self, node):
        # getattr(x, "_name"), hasattr, setattr, delattr with a literal name
        if isinstance(node.func, ast.Name) and node.func.id in ("getattr", "hasattr", "setattr", "delattr") \
                and len(node.args) >= 2 and isinstance(node.args[1], ast.Constant) \
                and node.args[1].value in self.private:
            self.report(node, f"attribute {node.args[1].value} by {node.func.id} (an OpenMDAO internal)")
        self.generic_visit(node)

    def visit_Import(self, node):
        for alias in node.names:
            if alias.name.split(".")[0] == "openmdao" and alias.name not in ALLOWED_IMPORTS - {"openmdao"}:
                self.report(node, f"import {alias.name}")

    def visit_ImportFrom(self, node):
        module = node.module or ""
        names = {a.name for a in node.names}
        if module.split(".")[0] == "openmdao" and module not in ALLOWED_IMPORTS - {"openmdao"} \
                and not (module == "openmdao" and names <= {"api", "__version__"}):
            self.report(node, f"from {module} import {', '.join(sorted(names))}")


def scan_source(text, filename, private):
    """[(file:line, what)] of the internals ``text`` uses (see the module docstring), in line order.
    An attribute ``self._x`` inside a class that derives from no imported class is our own."""
    tree = ast.parse(text, filename)
    scanner = _Scanner(filename, private, _plain_classes(tree))
    scanner.visit(tree)
    return [(where, what) for _, where, what in sorted(scanner.found)]


def test_the_scan_catches_planted_violations(live):
    private = openmdao_private_names(live)
    for name in ("_dinputs", "_subsystems_myproc", "_iter_count", "_rhs_vec", "_problem_meta",
                 "_single_iteration", "_get_subsystem", "_scope_in", "_mpi_print"):
        assert name in private, f"the scan's name collection misses OpenMDAO's {name}"
    planted = ("import openmdao.api as om\n"
               "from openmdao.utils.assert_utils import assert_near_equal\n"
               "from openmdao.utils.mpi import MPI\n"
               "from openmdao.core.analysis_error import AnalysisError\n"
               "import openmdao.jacobians.subjac\n"
               "def f(prob, solver):\n"
               "    v = prob.model._dinputs\n"
               "    return solver._iter_count + len(v)\n"
               "class S(om.LinearBlockGS):\n"
               "    def _single_iteration(self):\n"
               "        pass\n"
               "    def _mine(self):\n"
               "        return self._own_thing\n"
               "class Plain:\n"
               "    def _run(self):\n"
               "        return self._lu\n"
               "def g(comp):\n"
               "    return comp._lu\n"
               "n = getattr(solver, '_iter_count', 0)\n")
    found = scan_source(planted, "planted.py", private)
    # lines 4, 5: non-api imports; 7, 8: internals read; 10: a hook overridden outside the adapter;
    # not 12-13 (our own names), not 15-16 (a plain class's own attributes); 18: _lu on an object;
    # 19: by getattr
    assert [w for w, _ in found] == [f"planted.py:{n}" for n in (4, 5, 7, 8, 10, 18, 19)], found


def test_no_module_but_the_adapter_touches_openmdao_internals(live):
    private = openmdao_private_names(live)
    found = []
    for folder in SCANNED:
        for path in sorted((ROOT / folder).rglob("*.py")):
            if path.resolve() in EXEMPT:
                continue
            found += scan_source(path.read_text(), str(path.relative_to(ROOT)), private)
    assert not found, "OpenMDAO internals outside solvers/openmdao_adapter.py:\n" + \
        "\n".join(f"{where}: {what}" for where, what in found)
