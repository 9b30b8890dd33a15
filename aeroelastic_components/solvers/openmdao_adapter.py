"""The one module of the package that touches OpenMDAO's internals (underscore names, non-api imports).

Everything else uses ``openmdao.api`` and the names defined here. Two kinds of them:

* functions that read or drive one internal (the linear vectors of a system, the connection table,
  a component's subjacobians, a solver's iteration count, ...);
* base classes that route OpenMDAO's private hooks (``_declare_options``, ``_setup_solvers``,
  ``_linearize``, ``_iter_get_norm``, a driver's ``_run_case``, ...) to public-named methods of our
  subclasses. Each hook calls ``super()`` and adds to it; none copies an OpenMDAO loop body (a
  block Gauss-Seidel sweep is ``LinearBlockGS._single_iteration`` itself: ``BlockGSHooks.gs_sweep``).

``INTERNALS`` lists every internal used here with its owner class, kind and the adapter name that
uses it; tests/solvers/test_openmdao_contract.py checks each against the installed OpenMDAO (and
scans the rest of the code for any other internal). A new internal goes into ``INTERNALS`` first.
Version differences are handled here and nowhere else: OpenMDAO 3.40 and 3.45 need none (every
entry has the same kind and signature in both); a future one is keyed on ``OPENMDAO_VERSION``.
``openmdao.jacobians.subjac`` (3.40+) sets the floor of this module.
"""
from typing import NamedTuple

import numpy as np
import openmdao
import openmdao.api as om
import scipy.sparse as sp
from openmdao.core.component import Component
from openmdao.core.driver import Driver
from openmdao.core.system import System
from openmdao.jacobians.jacobian import Jacobian
try:
    from openmdao.jacobians.subjac import DenseSubjac, DiagonalSubjac, SparseSubjac, Subjac
except ImportError:    # OpenMDAO < 3.40 (no subjacobian classes): the contract test names what is missing
    DenseSubjac = DiagonalSubjac = SparseSubjac = Subjac = None
from openmdao.solvers.solver import BlockLinearSolver, LinearSolver, NonlinearSolver, Solver
from openmdao.utils import mpi as openmdao_mpi
from openmdao.vectors.vector import Vector

OPENMDAO_VERSION = tuple(int(p) for p in openmdao.__version__.split(".")[:2])


class Internal(NamedTuple):
    """One OpenMDAO internal the adapter uses.

    owner: the class that defines it (None if this OpenMDAO has no such class); name: the attribute; kind: 'method' (a function of the class,
    ``params`` the names of its first parameters after self), 'attribute' (set on an instance, checked
    on a set-up and run object), 'class' (an importable class, ``owner`` its module path as a str);
    used_by: the adapter name that uses it (named in the contract test's failure message)."""
    owner: object
    name: str
    kind: str
    used_by: str
    params: tuple = ()


INTERNALS = (
    # --- systems: vectors, layout, connections, metadata
    Internal(System, "_doutputs", "attribute", "linear_vectors"),
    Internal(System, "_dresiduals", "attribute", "linear_vectors"),
    Internal(System, "_dinputs", "attribute", "linear_vectors"),
    Internal(System, "_outputs", "attribute", "nonlinear_vectors"),
    Internal(System, "_residuals", "attribute", "nonlinear_vectors"),
    Internal(Vector, "_parent_slice", "attribute", "vector_slice"),
    Internal(om.Group, "_subsystems_myproc", "attribute", "local_subsystems"),
    Internal(System, "_problem_meta", "attribute", "model_of"),
    Internal(om.Group, "_conn_global_abs_in2out", "attribute", "connection_sources"),
    Internal(System, "_var_allprocs_abs2meta", "attribute", "variable_metadata"),
    Internal(System, "_var_abs2meta", "attribute", "own_variables"),
    Internal(Component, "_has_input_scaling", "attribute", "has_input_scaling"),
    Internal(System, "_has_resid_scaling", "attribute", "has_residual_scaling"),
    Internal(System, "_unscaled_context", "method", "unscaled", ("outputs", "residuals")),
    Internal(System, "_scaled_context_all", "method", "scaled_residuals", ()),
    Internal(System, "_apply_nonlinear", "method", "scaled_residuals", ()),
    Internal(om.ExplicitComponent, "_get_jacobian", "method", "subjacobians", ()),
    Internal(om.ImplicitComponent, "_get_jacobian", "method", "subjacobians", ()),
    Internal(Jacobian, "_subjacs", "attribute", "subjacobians"),
    Internal("openmdao.jacobians.subjac", "DenseSubjac", "class", "subjac_parts"),
    Internal("openmdao.jacobians.subjac", "SparseSubjac", "class", "subjac_parts"),
    Internal(SparseSubjac, "as_coo_info", "method", "subjac_parts", ()),
    Internal(DiagonalSubjac, "as_coo_info", "method", "subjac_parts", ()),
    Internal(Subjac, "info", "attribute", "subjac_parts"),
    Internal(System, "_solve_linear", "method", "solve_linear", ("mode", "scope_out", "scope_in")),
    # (System._apply_linear names them (mode, scope_in, scope_out); Group and the components, which
    # implement it, (mode, scope_out, scope_in): the adapter passes them by keyword)
    Internal(om.Group, "_apply_linear", "method", "apply_linear", ("mode", "scope_out", "scope_in")),
    Internal(om.ImplicitComponent, "_apply_linear", "method", "apply_linear", ("mode", "scope_out", "scope_in")),
    Internal(om.ExplicitComponent, "_apply_linear", "method", "apply_linear", ("mode", "scope_out", "scope_in")),
    Internal(om.Group, "_transfer", "method", "transfer_into", ("vec_name", "mode", "sub")),
    Internal(om.Group, "_get_matvec_scope", "method", "BlockGSHooks.subsystem_scope", ("excl_sub",)),
    Internal(System, "_get_assembled_jac", "method", "assembled_jacobian", ()),
    Internal(System, "_linearize", "method", "wrap_linearize", ()),
    Internal(om.Problem, "_mode", "attribute", "derivative_mode"),
    # --- solvers
    Internal(Solver, "_system", "attribute", "SolverHooks.group"),
    Internal(Solver, "_mode", "attribute", "SolverHooks.sweep_mode"),
    Internal(Solver, "_iter_count", "attribute", "iteration_count"),
    Internal(Solver, "_solver_info", "attribute", "SolverHooks.print_prefix"),
    Internal(Solver, "_mpi_print", "method", "SolverHooks.print_norm", ("iteration", "abs_res", "rel_res")),
    Internal(Solver, "_mpi_print_header", "method", "SolverHooks.print_header", ()),
    Internal(Solver, "_convergence_failure", "method", "SolverHooks.fail_not_converged", ()),
    Internal(Solver, "_inf_nan_failure", "method", "SolverHooks.fail_inf_nan", ()),
    Internal(Solver, "_declare_options", "method", "SolverHooks (add_options)", ()),
    Internal(Solver, "_setup_solvers", "method", "SolverHooks (on_setup)", ("system", "depth")),
    Internal(Solver, "_linearize", "method", "SolverHooks (on_linearize)", ()),
    Internal(Solver, "_set_complex_step_mode", "method", "SolverHooks (on_complex_step)", ("active",)),
    Internal(NonlinearSolver, "_iter_get_norm", "method", "residual_norm, watch_norms, NewtonHooks", ()),
    Internal(LinearSolver, "_scope_in", "attribute", "BlockGSHooks.input_scope"),
    Internal(LinearSolver, "_scope_out", "attribute", "BlockGSHooks.output_scope"),
    Internal(BlockLinearSolver, "_rhs_vec", "attribute", "BlockGSHooks.rhs"),
    Internal(BlockLinearSolver, "_update_rhs_vec", "method", "BlockGSHooks (solve_block)", ()),
    Internal(BlockLinearSolver, "_union_matvec_scope", "method", "BlockGSHooks.subsystem_scope",
             ("slv_vars", "sys_vars")),
    Internal(BlockLinearSolver, "_iter_initialize", "method", "BlockGSHooks (before_iterations)", ()),
    Internal(LinearSolver, "_solve", "method", "BlockGSHooks (solve_block)", ()),
    Internal(om.LinearBlockGS, "_single_iteration", "method", "BlockGSHooks.gs_sweep", ()),
    Internal(om.ScipyKrylov, "_mat_vec", "method", "KrylovHooks.mat_vec", ("in_arr",)),
    Internal(om.ScipyKrylov, "_apply_precon", "method", "KrylovHooks.apply_precon", ("in_vec",)),
    Internal(om.ScipyKrylov, "_monitor", "method", "KrylovHooks.monitor", ("res",)),
    Internal(om.ScipyKrylov, "_lin_rhs_checker", "attribute", "KrylovHooks.checks_rhs"),
    Internal(om.DirectSolver, "_lu", "attribute", "direct_factorisation"),
    # --- drivers and recorders
    Internal(Driver, "_declare_options", "method", "DOEDriverHooks (add_options)", ()),
    Internal(Driver, "_setup_driver", "method", "DOEDriverHooks (on_setup)", ("problem",)),
    Internal(Driver, "_run_solve_nonlinear", "method", "DOEDriverHooks (solve_case)", ()),
    Internal(Driver, "_get_recorder_metadata", "method", "DOEDriverHooks (case metadata)", ("case_name",)),
    Internal(om.DOEDriver, "_run_case", "method", "DOEDriverHooks (before_case, after_case)", ("case",)),
    Internal(om.DOEDriver, "_metadata", "attribute", "DOEDriverHooks.case_metadata"),
    Internal(Driver, "_problem", "attribute", "DOEDriverHooks.driven_problem"),
    Internal(Driver, "_problem_comm", "attribute", "DOEDriverHooks.problem_comm"),
    Internal(om.DOEDriver, "_color", "attribute", "DOEDriverHooks.case_color"),
    Internal(om.SqliteRecorder, "_initialize_database", "method", "SqliteRecorderHooks (on_database)",
             ("comm",)),
    # --- communicators
    Internal("openmdao.utils.mpi", "FakeComm", "class", "problem_comm"),
)
"""Every OpenMDAO internal used by this module (checked by tests/solvers/test_openmdao_contract.py)."""


# ---- problems --------------------------------------------------------------------------------------

def problem_comm():
    """The ``comm`` for a new ``om.Problem``: None (OpenMDAO's default, MPI.COMM_WORLD) when OpenMDAO's
    import found an MPI run, else its serial ``FakeComm``. Without it, ``Problem()`` imports mpi4py and
    initialises MPI whenever mpi4py is installed and OPENMDAO_USE_MPI is unset: about a third of a
    second in every serial process, once."""
    return None if openmdao_mpi.MPI is not None else openmdao_mpi.FakeComm()


# ---- systems ---------------------------------------------------------------------------------------

def linear_vectors(system):
    """(d_outputs, d_residuals, d_inputs) of ``system``: its linear vectors (views of its parent's)."""
    return system._doutputs, system._dresiduals, system._dinputs


def nonlinear_vectors(system):
    """(outputs, residuals) of ``system`` (OpenMDAO vectors, scaled where the model is scaled)."""
    return system._outputs, system._residuals


def vector_slice(vec):
    """The slice of a subsystem's vector ``vec`` in its parent's vector."""
    return vec._parent_slice


def local_subsystems(group):
    """The subsystems of ``group`` on this process, in execution order."""
    return group._subsystems_myproc


def model_of(system):
    """The model (root group) of the problem ``system`` belongs to."""
    return system._problem_meta["model_ref"]()


def connection_sources(system):
    """{absolute input name: absolute source output name} of the whole model."""
    return model_of(system)._conn_global_abs_in2out


def variable_metadata(system, io):
    """{absolute name: metadata} of every variable of the model, io 'input' or 'output'."""
    return model_of(system)._var_allprocs_abs2meta[io]


def own_variables(system, io):
    """The absolute names of ``system``'s own local variables, io 'input' or 'output' (in order)."""
    return list(system._var_abs2meta[io])


def has_input_scaling(comp):
    return bool(comp._has_input_scaling)


def has_residual_scaling(comp):
    return bool(comp._has_resid_scaling)


def unscaled(system, outputs=(), residuals=()):
    """Context: the given vectors of ``system`` in physical units inside it."""
    return system._unscaled_context(outputs=list(outputs), residuals=list(residuals))


def scaled_residuals(system, solver=None):
    """The residuals (array copy) of ``system`` evaluated at its current outputs, in the scaled
    units Newton measures (res_ref); with a ``solver`` of the system also its convergence norm of
    them: (residuals, norm)."""
    with system._scaled_context_all():
        system._apply_nonlinear()
        residuals = system._residuals.asarray(copy=True)
        return residuals if solver is None else (residuals, solver._iter_get_norm())


def subjacobians(comp):
    """{(of, wrt): subjacobian} of a component's Jacobian (absolute names)."""
    return comp._get_jacobian()._subjacs


def subjac_parts(subjac):
    """A subjacobian as ('dense', (rows * cols,) array), ('sparse', scipy sparse matrix) or
    ('coo', (data, rows, cols)); None where it is mapped through src_indices or a unit factor."""
    if getattr(subjac, "src_indices", None) is not None or getattr(subjac, "factor", None) is not None:
        return None
    val = subjac.info["val"]
    if isinstance(subjac, DenseSubjac):
        return "dense", np.asarray(val)
    if sp.issparse(val):
        return "sparse", val
    return "coo", subjac.as_coo_info()


def solve_linear(system, mode, *scopes):
    """``system``'s own linear solve in mode 'fwd' / 'rev' (its linear solver, or a component's
    solve_linear), optional (scope_out, scope_in)."""
    system._solve_linear(mode, *scopes)


def apply_linear(system, mode, scope_out=None, scope_in=None):
    """``system``'s Jacobian product in mode 'fwd' / 'rev' within the scopes."""
    system._apply_linear(mode, scope_out=scope_out, scope_in=scope_in)


def transfer_into(group, sub, mode):
    """The linear transfer of ``group`` into (fwd) or out of (rev) its subsystem ``sub``."""
    group._transfer("linear", mode, sub.name)


def assembled_jacobian(system):
    """The assembled Jacobian of ``system`` (with ``get_dr_do_matrix``) or None."""
    return system._get_assembled_jac()


def derivative_mode(problem):
    """The derivative mode ('fwd' / 'rev') that ``problem.setup(mode=...)`` chose, 'auto' resolved."""
    return problem._mode


def wrap_linearize(system, wrapper):
    """Replace ``system``'s linearisation by ``wrapper(original)`` on this instance (profiling)."""
    system._linearize = wrapper(system._linearize)


def subsystem(group, path):
    """The subsystem at the dotted ``path`` below ``group`` (public attribute access), None if absent."""
    for name in path.split("."):
        group = getattr(group, name, None)
        if not isinstance(group, System):
            return None
    return group


# ---- solvers -----------------------------------------------------------------------------------------

def iteration_count(solver):
    """The iterations of the solver's last solve (0 before any)."""
    return int(getattr(solver, "_iter_count", 0) or 0)


def residual_norm(solver):
    """The solver's convergence norm at the current state of its system (its own measure)."""
    return solver._iter_get_norm()


def watch_norms(solver, callback):
    """Call ``callback(norm)`` with every convergence norm the solver computes from now on (its own
    measure, iteration 0 first), on this instance."""
    original = solver._iter_get_norm

    def norm():
        value = original()
        callback(value)
        return value
    solver._iter_get_norm = norm


def direct_factorisation(solver):
    """The LU factorisation a DirectSolver keeps (``solve(b, 'N' / 'T')``), None before one."""
    return getattr(solver, "_lu", None)


class SolverHooks:
    """Mixin (before an OpenMDAO solver class) that routes its setup hooks to public-named methods.

    Subclasses override ``add_options(options)``, ``on_setup(system)``, ``on_linearize()``,
    ``on_complex_step(active)``; each runs after OpenMDAO's own hook."""

    def add_options(self, options):
        """Declare options beside OpenMDAO's (before the keyword arguments are applied)."""

    def on_setup(self, system):
        """After the solver is set up on ``system``."""

    def on_linearize(self):
        """After each linearisation."""

    def on_complex_step(self, active):
        """After complex step is switched on or off."""

    def _declare_options(self):
        super()._declare_options()
        self.add_options(self.options)

    def _setup_solvers(self, system, depth):
        super()._setup_solvers(system, depth)
        self.on_setup(system)

    def _linearize(self):
        super()._linearize()
        self.on_linearize()

    def _set_complex_step_mode(self, active):
        super()._set_complex_step_mode(active)
        self.on_complex_step(active)

    @property
    def group(self):
        """The system the solver is attached to."""
        return self._system()

    @property
    def sweep_mode(self):
        """'fwd' or 'rev' during a linear solve."""
        return self._mode

    @property
    def iterations(self):
        return self._iter_count

    @iterations.setter
    def iterations(self, value):
        self._iter_count = value

    @property
    def print_prefix(self):
        return self._solver_info.prefix

    def print_header(self):
        self._mpi_print_header()

    def print_norm(self, iteration, abs_res, rel_res):
        self._mpi_print(iteration, abs_res, rel_res)

    def fail_not_converged(self):
        """Report a solve that missed its tolerance as OpenMDAO does (err_on_non_converge decides)."""
        self._convergence_failure()

    def fail_inf_nan(self):
        self._inf_nan_failure()


class BlockGSHooks(SolverHooks, om.LinearBlockGS):
    """LinearBlockGS whose solve may be replaced (``solve_block``) and whose sweep is public.

    ``gs_sweep()`` is one LinearBlockGS iteration (OpenMDAO's own). A subclass that defines
    ``solve_block()`` runs it in place of the iteration loop, after the right-hand side is updated
    (``rhs``); BlockLinearSolver.solve sets the mode and resets the matvec scope around it.
    ``before_iterations()`` runs before LinearBlockGS's own iterations start."""

    solve_block = None

    def before_iterations(self):
        """Before OpenMDAO's iteration loop (not called with solve_block)."""

    def _iter_initialize(self):
        self.before_iterations()
        return super()._iter_initialize()

    def _solve(self):
        if self.solve_block is None:
            return super()._solve()
        self._update_rhs_vec()
        self.solve_block()

    def gs_sweep(self):
        """One block Gauss-Seidel sweep of the solver's system (LinearBlockGS._single_iteration)."""
        om.LinearBlockGS._single_iteration(self)

    @property
    def rhs(self):
        """(n,) the right-hand side of the current solve (d_residuals in fwd, d_outputs in rev)."""
        return self._rhs_vec

    @property
    def input_scope(self):
        """The matvec scope of inputs the parent handed to this solve (None: all)."""
        return self._scope_in

    @input_scope.setter
    def input_scope(self, value):
        self._scope_in = value

    @property
    def output_scope(self):
        return self._scope_out

    def subsystem_scope(self, sub):
        """(scope_out, scope_in) of a product or solve of the subsystem ``sub`` within this solve: the
        system's scope for it united with the parent's, as LinearBlockGS's sweep forms it."""
        scope_out, scope_in = self._system()._get_matvec_scope(sub)
        return (self._union_matvec_scope(self._scope_out, scope_out),
                self._union_matvec_scope(self._scope_in, scope_in))


class KrylovHooks(SolverHooks, om.ScipyKrylov):
    """ScipyKrylov with its matrix product, preconditioner and monitor public (for a solve() that
    calls scipy itself)."""

    @property
    def checks_rhs(self):
        """True if OpenMDAO's rhs_checking is active for this solver."""
        return getattr(self, "_lin_rhs_checker", None) is not None

    def start_solve(self, mode):
        """Set the mode of a solve run outside OpenMDAO's loop and reset the iteration count."""
        self._mode = mode
        self._iter_count = 0

    def mat_vec(self, x):
        return self._mat_vec(x)

    def apply_precon(self, x):
        return self._apply_precon(x)

    def monitor(self, res):
        return self._monitor(res)


class NewtonHooks(SolverHooks, om.NewtonSolver):
    """NewtonSolver whose convergence norm passes through ``convergence_norm(norm)``: OpenMDAO's
    norm of the residuals in, the norm Newton tests out (default: unchanged)."""

    def convergence_norm(self, norm):
        return norm

    def _iter_get_norm(self):
        return self.convergence_norm(super()._iter_get_norm())


# ---- drivers and recorders -------------------------------------------------------------------------

class DOEDriverHooks(om.DOEDriver):
    """DOEDriver with public hooks: ``add_options(options)``, ``on_setup(problem)``,
    ``solve_case(run)`` (wraps the model run of a case: ``return run()``), ``before_case(case)``,
    ``after_case(case)``; and the case's success flag and message go to the recorder, through
    ``case_message(meta)``."""

    def add_options(self, options):
        pass

    def on_setup(self, problem):
        pass

    def solve_case(self, run):
        return run()

    def before_case(self, case):
        pass

    def after_case(self, case):
        pass

    def case_message(self, meta):
        """The recorded {'success', 'msg', ...} of the case just run (may be changed and returned)."""
        return meta

    def _declare_options(self):
        super()._declare_options()
        self.add_options(self.options)

    def _setup_driver(self, problem):
        super()._setup_driver(problem)
        self.on_setup(problem)

    def _run_solve_nonlinear(self):
        return self.solve_case(super()._run_solve_nonlinear)

    def _get_recorder_metadata(self, case_name):
        # OpenMDAO (3.40 to 3.45 at least) computes success / msg per case (self._metadata) but
        # records the driver's default {success: 1, msg: ''}: a failed case would read as a success
        meta = super()._get_recorder_metadata(case_name)
        if getattr(self, "_metadata", None):
            meta.update(self._metadata)
            meta = self.case_message(meta)
        return meta

    def _run_case(self, case):
        self.before_case(case)
        super()._run_case(case)
        self.after_case(case)

    @property
    def case_metadata(self):
        """{'success': 0 / 1, 'msg': str} of the case just run."""
        return self._metadata

    @property
    def driven_problem(self):
        return self._problem()

    @property
    def problem_comm(self):
        return self._problem_comm

    @property
    def case_color(self):
        """This process's colour among the parallel case runners (run_parallel)."""
        return self._color


class SqliteRecorderHooks(om.SqliteRecorder):
    """SqliteRecorder with ``on_database(connection)`` after its database is opened (per process)."""

    def on_database(self, connection):
        pass

    def _initialize_database(self, *args, **kwargs):
        super()._initialize_database(*args, **kwargs)
        if getattr(self, "connection", None) is not None:
            self.on_database(self.connection)

