"""Coupled static aeroelastic groups: the aero-structure loop (Newton) and one flight point.

    u_struct --DisplacementTransfer--> u_aero --VortexLatticeAnalysis--> f_aero
        ^                                                                   |
        +------------ BeamSolver <--- f_struct <---LoadTransfer-------------+

``coupling='linear'`` is Nastran SOL 144: the influence matrix and force directions stay on the
jig shape and the deformation only changes the normalwash through the box slopes, so the loop is
linear in u and Newton converges in one step; ``'nonlinear'`` puts the aerodynamics on the
deformed shape (as OpenAeroStruct). The loop's default linear solver is block Gauss-Seidel
(coupled_linear_solvers.LoopBlockGS), whose blocks are the disciplines' own factorisations (the
AIC LU of the vortex lattice, the sparse LU of the beam): no coupled Jacobian is assembled.
"""
from dataclasses import dataclass

import numpy as np
import openmdao.api as om

from aeroelastic_components.aerodynamics import VortexLatticeAnalysis
from aeroelastic_components.aerodynamics.box_resultants_comp import BoxResultants
from aeroelastic_components.aerodynamics.control_surface import check_control_surfaces
from aeroelastic_components.aerodynamics.control_wash_comp import ControlSurfaceWash
from aeroelastic_components.aerodynamics.total_lift_comp import TotalLift
from aeroelastic_components.aerodynamics.trailing_legs import FORCES, LEGS, WAKES
from aeroelastic_components.solvers.coupled_linear_solvers import (BestIterateGMRES, LoopBlockGS, RefinedDirectSolver,
                                                            ZeroStartBlockGS)
from aeroelastic_components.solvers.loop_newton import LoopNewton
from aeroelastic_components.solvers.trim_linear_solver import TrimBorderedSolver
from aeroelastic_components.solvers.trim_newton import TrimNewton
from aeroelastic_components.common.flight_conditions import ALPHA_RANGE_DEG, FlightConditions
from aeroelastic_components.common.layout import AeroLayout, BeamLayout
from aeroelastic_components.structures import (AL2024, BeamInternalLoads, BeamSolver, BeamStress, Material,
                                               StressKS)
from aeroelastic_components.structures.beam_element import PROP_ORDER
from aeroelastic_components.structures.beam_monitor_comp import BeamMonitorLoads
from aeroelastic_components.structures.deformation_comp import BeamDeformation
from aeroelastic_components.structures.deformed_hinge_comp import DeformedHinge
from aeroelastic_components.transfer import DisplacementTransfer, LoadTransfer

NONLINEAR_SOLVERS = ("newton", "nlbgs", "nlbgs_aitken")
LINEAR_SOLVERS = ("krylov", "direct", "lbgs", "plain_bgs")


@dataclass(frozen=True)
class CouplingOptions:
    """How the aero-structure loop is formulated and solved.

    coupling         : 'linear' (SOL 144, aero on the jig) or 'nonlinear' (aero on the deformed shape)
    transfer         : 'rigid_link' or 'beam_spline' (Nastran SPLINE2-like)
    nonlinear_solver : 'newton', 'nlbgs' or 'nlbgs_aitken' (block Gauss-Seidel, with Aitken relaxation)
    linear_solver    : 'lbgs' (the default: block Gauss-Seidel sweeps on the disciplines' own
                       factorisations, accelerated by GMRES, coupled_linear_solvers.LoopBlockGS),
                       'krylov' (OpenMDAO's ScipyKrylov-based GMRES preconditioned by one such sweep),
                       'direct' (assembled sparse LU plus one step of iterative refinement), or
                       'plain_bgs' (OpenMDAO's LinearBlockGS, plain sweeps: contract by ~q / q_div,
                       for solver studies)
    atol, rtol       : residual tolerances of the nonlinear solver. Newton's norm: the beam residual
                       divided by q S (a relative load imbalance), the displacement transfer's by the
                       semi-span (a relative displacement), the lattice's in its own units; the beam's
                       round-off leaves ~1e-8 there on the finest ATR 72 model, below atol
    maxiter          : nonlinear iterations allowed (None: 30 for Newton, 300 for block Gauss-Seidel)
    iprint           : solver print level (-1 silent, 0 errors, 1 convergence summary, 2 every iteration)
    legs, wake, force: the vortex lattice's options (aerodynamics/trailing_legs.py): trailing legs
                       'boxes' (along the box side edges) or 'straight'; wake 'x' (Nastran) or
                       'free_stream'; box force 'normal' (Nastran DLM) or 'kutta_joukowski'
    """
    coupling: str = "linear"
    transfer: str = "beam_spline"
    nonlinear_solver: str = "newton"
    linear_solver: str = "lbgs"
    atol: float = 1e-7
    rtol: float = 1e-10
    maxiter: int = None
    iprint: int = -1
    legs: str = "boxes"
    wake: str = "x"
    force: str = "normal"

    def __post_init__(self):
        for key, allowed in (("coupling", ("linear", "nonlinear")), ("transfer", ("rigid_link", "beam_spline")),
                             ("nonlinear_solver", NONLINEAR_SOLVERS), ("linear_solver", LINEAR_SOLVERS),
                             ("legs", LEGS), ("wake", WAKES), ("force", FORCES)):
            if getattr(self, key) not in allowed:
                raise ValueError(f"CouplingOptions.{key} must be one of {allowed}, got {getattr(self, key)!r}")
        if not (self.atol > 0 and self.rtol > 0 and (self.maxiter is None or self.maxiter >= 1)):
            raise ValueError("CouplingOptions: atol and rtol must be > 0 and maxiter >= 1")


POINT_EXTRAS = ("control_surfaces", "aero_monitors", "beam_monitors", "deflections_deg")


def freeze_point_extras(definition, owner):
    """A model definition's (frozen dataclass) extras for its StaticAeroelasticPoints as tuples, and
    a ValueError naming ``owner`` when a deflection names no control surface."""
    for key in POINT_EXTRAS:
        object.__setattr__(definition, key, tuple(getattr(definition, key)))
    names = [c.name for c in definition.control_surfaces]
    unknown = [n for n, _ in definition.deflections_deg if n not in names]
    if unknown:
        raise ValueError(f"{owner}.deflections_deg: {unknown[0]!r} is not a control surface; they are {names}")


def _linear_solver(kind, iprint):
    if kind == "direct":
        return RefinedDirectSolver(assemble_jac=True)
    if kind == "lbgs":
        # rtol on the block-scaled sweep update, atol on the first sweep (LoopBlockGS's test)
        return LoopBlockGS(maxiter=200, atol=1e-10, rtol=1e-10, iprint=iprint)
    if kind == "plain_bgs":
        return om.LinearBlockGS(maxiter=200, atol=1e-10, rtol=1e-10, iprint=iprint)

    # rtol 1e-10, not 1e-12: the round-off floor of the coupled residual is ~5e-12 of ||b|| on
    # the small test model and ~1e-10 on the ATR coarse model at 0.9 q_div (condition number
    # ~ 1 / (1 - q / q_div)); a tolerance below it can never be met, and GMRES would run its
    # 200 iterations in every Newton step near divergence.
    krylov = BestIterateGMRES(maxiter=200, atol=1e-12, rtol=1e-10, iprint=iprint, restart=50)
    krylov.precon = ZeroStartBlockGS(maxiter=1, iprint=-1)
    return krylov


class AeroelasticCoupling(om.Group):
    """The aero-structure loop: displacement transfer, vortex lattice, load transfer, beam.

    The structure is any ``BeamLayout``: the wing + winglet line, or branched segments with joints and
    SPCs (``structures.frame_layout`` makes one of a restrained FrameGraph), each aero surface splined
    to its segment (``BeamLayout.splines``).
    Inputs (promoted): ``x_aero0`` (n_points, 3) m, ``x_struct0`` (n_nodes, 3) m, the section
    properties ``A, I1, I2, I12, J, shear_area_1, shear_area_2`` (n_elem,), ``hinge_point``,
    ``hinge_axis`` (3,), ``alpha`` (deg), ``mach``, ``q`` (Pa). States: ``u_struct`` (6 n_nodes,)
    and the box circulations. Outputs also ``u_aero``, ``f_aero`` and ``f_struct``. The aero
    functionals (CL, CDi, ...) are left to the flight point, outside the loop: nonlinear in the
    circulation (Trefftz drag), they would keep Newton from finishing in one step.
    With ``rigid=True`` the structure is left out (aerodynamics on the jig, u_aero = 0).
    With ``control_surfaces`` (ControlSurface objects): inputs ``delta_<name>`` (deg), whose
    normalwash (ControlSurfaceWash, linear theory on the jig) is added to the lattice's.
    """

    def initialize(self):
        self.options.declare("aero_layout", types=AeroLayout, desc="aero surfaces")
        self.options.declare("beam_layout", types=BeamLayout, desc="beam line")
        self.options.declare("material", types=Material, default=AL2024, desc="beam material")
        self.options.declare("hinge_stiffness", types=(float, int), default=np.inf,
                             desc="fold hinge spring, N m/rad (inf = locked)")
        self.options.declare("solver", types=CouplingOptions, default=CouplingOptions(),
                             desc="coupling formulation and solvers")
        self.options.declare("symmetric", types=bool, default=True, desc="half model with mirror image")
        self.options.declare("s_ref", default=None, types=(float, type(None)),
                             desc="reference area m^2 (None: planform area of the wing surface)")
        self.options.declare("c_ref", default=None, types=(float, type(None)),
                             desc="reference chord m of CM (None: mean aerodynamic chord of the wing surface)")
        self.options.declare("rigid", types=bool, default=False, desc="aerodynamics only, no structure")
        self.options.declare("load_ref", types=(float, type(None)), default=None,
                             desc="load scale of the flight point (N, e.g. q S_ref): the beam residual is "
                                  "divided by it in solver norms, so atol is a relative load imbalance")
        self.options.declare("length_ref", types=(float, type(None)), default=None,
                             desc="length scale of the flight point (m, e.g. the semi-span): the displacement "
                                  "transfer's residual (m) is divided by it in Newton's norm, so atol is a "
                                  "displacement relative to the wing's size (loop_newton.LoopNewton norm_refs)")
        self.options.declare("x_aero0_ref", default=None, types=(np.ndarray, type(None)),
                             desc="jig aero points (n_points, 3) m: sparsity of the transfer partials")
        self.options.declare("x_struct0_ref", default=None, types=(np.ndarray, type(None)),
                             desc="jig beam nodes (n_nodes, 3) m: sparsity of the transfer partials")
        self.options.declare("geometry_partials", types=bool, default=True,
                             desc="derivatives w.r.t. the coordinates (aero boxes, beam nodes, hinge axis) and "
                                  "mach, for shape design variables; False for analyses and sizing: skips the "
                                  "O(n^2) AIC-derivative kernel and the coordinate partials of transfers and beam")
        self.options.declare("control_surfaces", types=tuple, default=(),
                             desc="ControlSurface objects (aerodynamics.control_surface): inputs delta_<name> deg")
        self.options.declare("orientation", types=(tuple, np.ndarray), default=(1.0, 0.0, 0.0),
                             desc="CBEAM orientation vector v (3,) or (n_elem, 3), global axes (e.g. "
                                  "structures.frame_layout's for a branched structure)")

    def setup(self):
        opt = self.options
        so = opt["solver"]
        al, bl = opt["aero_layout"], opt["beam_layout"]
        controls = check_control_surfaces("AeroelasticCoupling", opt["control_surfaces"], al)
        has_hinge = bl.hinge is not None
        xfer = dict(aero_layout=al, beam_layout=bl, method=so.transfer, coordinate_partials=opt["geometry_partials"],
                    x_aero0_ref=opt["x_aero0_ref"], x_struct0_ref=opt["x_struct0_ref"])
        if not opt["rigid"]:
            self.add_subsystem("disp_xfer", DisplacementTransfer(**xfer),
                               promotes_inputs=["x_aero0", "x_struct0", "u_struct"], promotes_outputs=["u_aero"])
        # the nonlinear formulation moves the AIC geometry with u: Newton needs its geometry partials
        geometry_partials = opt["geometry_partials"] or so.coupling == "nonlinear"
        if controls:
            self.add_subsystem("control_wash", ControlSurfaceWash(layout=al, control_surfaces=controls,
                                                                  geometry_partials=opt["geometry_partials"]),
                               promotes_inputs=["*"], promotes_outputs=[("w_control", "w_extra")])
        self.add_subsystem("aero", VortexLatticeAnalysis(layout=al, coupling=so.coupling, symmetric=opt["symmetric"],
                                                         part="loads", geometry_partials=geometry_partials,
                                                         mach_partials=opt["geometry_partials"],
                                                         legs=so.legs, wake=so.wake, force=so.force,
                                                         extra_wash=bool(controls)),
                           promotes=["*"])
        if opt["rigid"]:
            return
        self.add_subsystem("load_xfer", LoadTransfer(**xfer),
                           promotes_inputs=["x_aero0", "x_struct0", "f_aero"], promotes_outputs=["f_struct"])
        self.add_subsystem("struct", BeamSolver(layout=bl, material=opt["material"],
                                                hinge_stiffness=float(opt["hinge_stiffness"]),
                                                residual_ref=opt["load_ref"] or 1.0, coordinate_partials=opt["geometry_partials"],
                                                orientation=opt["orientation"]),
                           promotes_inputs=["x_struct0", "f_struct", *PROP_ORDER] + (["hinge_axis"] if has_hinge else []),
                           promotes_outputs=["u_struct"])
        if so.nonlinear_solver == "newton":
            # (LoopNewton: Newton that skips the partials w.r.t. the loop's external inputs)
            norm_refs = {"disp_xfer.u_aero": opt["length_ref"]} if opt["length_ref"] and not opt["rigid"] else None
            self.nonlinear_solver = LoopNewton(solve_subsystems=True, maxiter=so.maxiter or 30, atol=so.atol,
                                               rtol=so.rtol, iprint=so.iprint, err_on_non_converge=True,
                                               norm_refs=norm_refs)
        else:
            self.nonlinear_solver = om.NonlinearBlockGS(maxiter=so.maxiter or 300, atol=so.atol, rtol=so.rtol,
                                                        iprint=so.iprint, use_aitken=so.nonlinear_solver == "nlbgs_aitken",
                                                        err_on_non_converge=True)
        self.linear_solver = _linear_solver(so.linear_solver, so.iprint)

    def guess_nonlinear(self, inputs, outputs, residuals):
        """Start the loop from zero when a failed run (a NaN or inf input) left non-finite states, so
        that the next run's result does not depend on the failed one (any start is good: the loop is
        linear, or mildly nonlinear, in the states)."""
        names = list(outputs.keys())
        if not all(np.all(np.isfinite(outputs[n])) for n in names):
            for n in names:
                outputs[n] = 0.0


class StaticAeroelasticPoint(om.Group):
    """One flight point: flight conditions, the coupled loop, and the structural functionals.

    Flight inputs: ``mach`` and either ``altitude`` (m, ISA; ``flight_input='altitude'``) or ``q``
    (Pa; ``flight_input='q'``), and ``alpha`` (deg) — or, with ``trim=True``, ``lift_target`` (N):
    then alpha is solved (Newton around the loop, alpha eliminated: TrimBorderedSolver) so that lift equals it.
    Adds to the coupling outputs: ``hinge_moment_structural`` (the moment the hinge spring or
    actuator carries), ``root_bending_moment`` (2,), ``element_loads``,
    ``translation``/``rotation`` along the beam, ``max_translation``, ``tip_displacement``, and,
    with stress recovery data (``stress=True``): ``von_mises`` and the KS failure index ``failure``.
    With control surfaces in the coupling options: ``hinge_moment_<name>`` (N*m, BoxResultants);
    with ``aero_monitors`` (AeroMonitor): ``monitor_<name>`` (6,) [F (N), M (N*m)] in its axes; with
    ``beam_monitors`` (BeamStation, MONPNT3-like): ``station_<name>`` (6,) internal loads, element axes.
    """

    def initialize(self):
        self.options.declare("coupling", types=dict, desc="keyword options of AeroelasticCoupling")
        self.options.declare("flight_input", default="q", values=("q", "altitude"),
                             desc="dynamic pressure given directly ('q') or from the ISA altitude")
        self.options.declare("stress", types=bool, default=True,
                             desc="recover stresses (needs rec_y, rec_z, rec_tau_* inputs)")
        self.options.declare("safety_factor", types=float, default=1.5, desc="stress safety factor of the KS index")
        self.options.declare("ks_rho", types=float, default=50.0, desc="KS aggregation parameter")
        self.options.declare("trim", types=bool, default=False,
                             desc="solve alpha so that lift = lift_target (N, an input): a balance in the model")
        self.options.declare("aero_monitors", types=tuple, default=(),
                             desc="AeroMonitor objects (MONPNT1-like): outputs monitor_<name> (6,)")
        self.options.declare("deflections_deg", types=tuple, default=(),
                             desc="((name, deg), ...) default values of the control deflections delta_<name>")
        self.options.declare("beam_monitors", types=tuple, default=(),
                             desc="BeamStation objects (MONPNT3-like): outputs station_<name> (6,); located on "
                                  "the coupling's x_struct0_ref")

    def setup(self):
        opt = self.options
        cpl = opt["coupling"]
        bl = cpl["beam_layout"]
        mat = cpl.get("material", AL2024)
        so = cpl.get("solver", CouplingOptions())
        rigid = cpl.get("rigid", False)
        has_hinge = bl.hinge is not None
        if opt["flight_input"] == "altitude":
            self.add_subsystem("flight", FlightConditions(), promotes_inputs=["altitude", "mach"],
                               promotes_outputs=["q", "rho", "v"])
        self.set_input_defaults("mach", 0.4)
        al = cpl["aero_layout"]
        if opt["trim"]:
            # alpha is the state of lift(alpha) - lift_target = 0, solved by Newton around the loop and
            # the lift alone (the other functionals follow the trim: not linearised in its iterations)
            trim = self.add_subsystem("trim", om.Group(), promotes=["*"])
            trim.add_subsystem("balance", om.BalanceComp("alpha", units="deg", val=3.0, lhs_name="trim_lift",
                                                         rhs_name="lift_target", eq_units="N",
                                                         lower=ALPHA_RANGE_DEG[0], upper=ALPHA_RANGE_DEG[1],
                                                         desc="angle of attack that trims lift to lift_target"),
                               promotes=["*"])
            trim.add_subsystem("coupled", AeroelasticCoupling(**cpl), promotes=["*"])
            trim.add_subsystem("lift", TotalLift(n_points=al.n_points, lift_name="trim_lift"),
                               promotes=["*"])
            # the balance residual is the relative lift error (BalanceComp normalize=True)
            trim.nonlinear_solver = TrimNewton(balance="balance", iprint=so.iprint)
            trim.linear_solver = TrimBorderedSolver(state_system="balance")
        else:
            self.add_subsystem("coupled", AeroelasticCoupling(**cpl), promotes=["*"])
        for name, value in opt["deflections_deg"]:
            self.set_input_defaults(f"delta_{name}", float(value), units="deg")
        has_wl = "winglet" in al.names
        hinge_in = []
        if so.coupling == "nonlinear" and has_wl and has_hinge and not rigid:
            # aerodynamics on the deformed shape: the hinge moment about the deformed fold line
            self.add_subsystem("deformed_hinge", DeformedHinge(layout=bl), promotes=["*"])
            hinge_in = [("hinge_point", "hinge_point_deformed"), ("hinge_axis", "hinge_axis_deformed")]
        self.add_subsystem("aero_functionals", VortexLatticeAnalysis(
            layout=al, coupling=so.coupling, symmetric=cpl.get("symmetric", True),
            s_ref=cpl.get("s_ref"), c_ref=cpl.get("c_ref"), winglet="winglet" if has_wl else None, part="functionals",
            geometry_partials=cpl.get("geometry_partials", True)), promotes_inputs=hinge_in + ["*"],
            promotes_outputs=["*"])
        resultants = [c.hinge_resultant(al) for c in cpl.get("control_surfaces", ())]
        resultants += [m.resultant(al) for m in opt["aero_monitors"]]
        if resultants:
            if so.force != "normal":
                raise ValueError("StaticAeroelasticPoint: hinge moments and aerodynamic monitor points need the "
                                 f"box pressures of force='normal' (Nastran's DLM), got force={so.force!r}")
            self.add_subsystem("box_resultants", BoxResultants(layout=al, resultants=tuple(resultants),
                                                               geometry_partials=cpl.get("geometry_partials", True)),
                               promotes_inputs=["delta_cp", "q", "x_aero0"], promotes_outputs=["*"])
        if rigid:
            if opt["beam_monitors"]:
                raise ValueError("StaticAeroelasticPoint: beam_monitors need the structure (rigid=False)")
            return
        self.add_subsystem("internal_loads", BeamInternalLoads(layout=bl, material=mat,
                                                               orientation=cpl.get("orientation", (1.0, 0.0, 0.0))),
                           promotes_inputs=["x_struct0", "u_struct", "f_struct", *PROP_ORDER]
                           + (["hinge_axis"] if has_hinge else []),
                           promotes_outputs=["element_loads", "root_reaction", "root_bending_moment"]
                           + ([("hinge_moment", "hinge_moment_structural")] if has_hinge else []))
        if opt["beam_monitors"]:
            if cpl.get("x_struct0_ref") is None:
                raise ValueError("StaticAeroelasticPoint: beam_monitors need the coupling option x_struct0_ref "
                                 "(the jig beam nodes that locate the stations)")
            self.add_subsystem("beam_monitors", BeamMonitorLoads(layout=bl, stations=tuple(opt["beam_monitors"]),
                                                                 x_struct0_ref=np.asarray(cpl["x_struct0_ref"])),
                               promotes_inputs=["element_loads"], promotes_outputs=["*"])
        self.add_subsystem("deformation", BeamDeformation(layout=bl), promotes=["*"])
        if opt["stress"]:
            ne = bl.n_elements
            self.add_subsystem("stress", BeamStress(n_elem=ne),
                               promotes_inputs=["element_loads", "A", "I1", "I2", "I12", "rec_*"],
                               promotes_outputs=["von_mises"])
            self.add_subsystem("ks", StressKS(n_stress=ne * 2 * 4, material=mat, rho=opt["ks_rho"],
                                              safety_factor=opt["safety_factor"]),
                               promotes_outputs=["failure"])
            self.connect("von_mises", "ks.von_mises", src_indices=np.arange(ne * 2 * 4), flat_src_indices=True)
