"""The whole static aeroelastic model: geometry, sections, mass and one or more flight points.

``ModelDefinition`` gathers what a run needs (planforms, beam mesh, sections, material, hinge,
coupling options) and is made from a checked model file by ``ModelDefinition.from_model``;
``StaticAeroelasticModel`` is the OpenMDAO group; ``FlightPoint`` one flight condition.

    geometry (WingGeometry: twist_cp, cant, winglet_twist -> x_aero0, x_struct0, hinge, chords)
    sections (WingBoxSection: t_skin, t_spar -> A, I1, ...; or fixed PBEAM tables)
    mass     (BeamMass)
    <point>  (StaticAeroelasticPoint per flight point: its own alpha, mach, q/altitude)
"""
import re
from dataclasses import dataclass, field, replace

import numpy as np
import openmdao.api as om

from aeroelastic_components.aerodynamics.aero_monitor import AeroMonitor
from aeroelastic_components.aerodynamics.box_set import BoxSet
from aeroelastic_components.aerodynamics.control_surface import ControlSurface, hinge_line_at_box_edges
from aeroelastic_components.common import thread_pools
from aeroelastic_components.common.atmosphere import H_MAX, dynamic_pressure, isa
from aeroelastic_components.common.input_checks import number_in
from aeroelastic_components.coupling.coupled import CouplingOptions, StaticAeroelasticPoint, freeze_point_extras
from aeroelastic_components.common.flight_conditions import ALPHA_RANGE_DEG, Q_RANGE_PA
from aeroelastic_components.coupling.aircraft_definition import AircraftDefinition
from aeroelastic_components.geometry.folding_wing import FoldingWing
from aeroelastic_components.geometry.planform import BeamMesh, WingletPlanform, WingPlanform
from aeroelastic_components.geometry.wing_geometry import WingGeometry
from aeroelastic_components.presets.atr72 import WingBoxSizing, wingbox_parameters
from aeroelastic_components.solvers import openmdao_adapter
from aeroelastic_components.structures import (AL2024, BeamMass, BeamSection, Material, WingBoxSection,
                                               paper_section, pbeam_recovery)
from aeroelastic_components.structures.beam_element import PROP_ORDER
from aeroelastic_components.structures.beam_monitor import BeamStation
from aeroelastic_components.structures.beam_solver_comp import PROP_UNITS
from aeroelastic_components.structures.beam_stress_comp import REC_KEYS, REC_UNITS


POINT_NAME = re.compile(r"[a-zA-Z][_a-zA-Z0-9]*")
"""OpenMDAO's rule for a subsystem name (a flight point is one)."""
RESERVED_POINT_NAMES = ("geometry", "sections", "mass")
"""The model's own subsystems (StaticAeroelasticModel.setup)."""
LIFT_MAX_N = 1e8
"""Largest |lift target| of a flight point, N (a 600 t aircraft's 2.5 g half-model lift is 7.4 MN)."""


@dataclass(frozen=True)
class FlightPoint:
    """One flight condition: angle of attack (deg), Mach and either an ISA altitude (m) or q (Pa).

    With ``lift_target`` (N, half model) the point is trimmed: alpha_deg is only the start value
    and alpha is solved, within ALPHA_RANGE_DEG, so that the lift equals the target (a target out
    of that range's reach raises AnalysisError).

    ``strict``: the app's analyses (``app.analysis.run_static``, the DOE driver) raise
    ``stability.validity.ValidityError`` instead of warning when a result of this point is flagged
    unstable or out of the small-deflection range (the model itself ignores it).
    """
    name: str
    alpha_deg: float
    mach: float = 0.4
    altitude: float = None
    q: float = None
    lift_target: float = None
    strict: bool = False

    def __post_init__(self):
        if not isinstance(self.name, str) or POINT_NAME.fullmatch(self.name) is None \
                or self.name in RESERVED_POINT_NAMES:
            raise ValueError(f"FlightPoint: name must be a letter followed by letters, digits or _ (ASCII, "
                             f"an OpenMDAO subsystem name) and none of {RESERVED_POINT_NAMES}, got {self.name!r:.60}")
        owner = f"FlightPoint {self.name!r}"
        if (self.altitude is None) == (self.q is None):
            raise ValueError(f"{owner}: give altitude (m) or q (Pa), exactly one")
        if self.q is not None:
            number_in(owner, "q", self.q, *Q_RANGE_PA, unit="Pa")
        else:
            number_in(owner, "altitude", self.altitude, 0.0, H_MAX, unit="m (ISA)")
        number_in(owner, "mach", self.mach, 0.0, 0.95, hi_open=True)
        number_in(owner, "alpha_deg", self.alpha_deg, *ALPHA_RANGE_DEG, unit="deg")
        if self.lift_target is not None:
            number_in(owner, "lift_target", self.lift_target, -LIFT_MAX_N, LIFT_MAX_N, unit="N")
        if not isinstance(self.strict, bool):
            raise ValueError(f"{owner}: strict must be True or False, got {self.strict!r}")


@dataclass(frozen=True)
class ModelDefinition:
    """Everything one static aeroelastic model needs.

    section : 'wingbox' (thin-walled box from ``wingbox``), 'paper' (the reference paper's Tables 1-2) or
              'explicit' (``explicit_sections`` = {segment: {A, I1, I2, I12, J, shear_area_1, shear_area_2}})
    control_surfaces : ControlSurface objects (AESURF-like): each point gets ``<point>.delta_<name>`` (deg,
              default 0) and ``<point>.hinge_moment_<name>``
    aero_monitors : AeroMonitor objects (MONPNT1-like): each point gets ``<point>.monitor_<name>`` (6,)
    beam_monitors : BeamStation objects (MONPNT3-like): each point gets ``<point>.station_<name>`` (6,)
    deflections_deg : ((name, deg), ...) the points' default control deflections (a model file's
              flight.deflection_deg)
    """
    wing: WingPlanform
    winglet: WingletPlanform = None
    beam_mesh: BeamMesh = field(default_factory=lambda: BeamMesh(element_size=0.025))
    section: str = "wingbox"
    wingbox: WingBoxSizing = field(default_factory=WingBoxSizing)
    explicit_sections: dict = None
    material: Material = AL2024
    hinge_stiffness: float = np.inf
    solver: CouplingOptions = field(default_factory=CouplingOptions)
    symmetric: bool = True
    s_ref: float = None
    safety_factor: float = 1.5
    control_surfaces: tuple = ()
    aero_monitors: tuple = ()
    beam_monitors: tuple = ()
    deflections_deg: tuple = ()

    def __post_init__(self):
        if self.section not in ("wingbox", "paper", "explicit"):
            raise ValueError(f"ModelDefinition.section must be 'wingbox', 'paper' or 'explicit', got {self.section!r}")
        if self.section == "explicit" and not self.explicit_sections:
            raise ValueError("ModelDefinition.explicit_sections is required with section = 'explicit'")
        if not self.hinge_stiffness > 0:
            raise ValueError(f"ModelDefinition.hinge_stiffness must be > 0 N m/rad (inf = locked), "
                             f"got {self.hinge_stiffness!r}")
        freeze_point_extras(self, "ModelDefinition")

    @classmethod
    def from_model(cls, model):
        """From a checked model-file dict (``model_file.parse_model``)."""
        w, wl, st, op = model["wing"], model["winglet"], model["structure"], model["options"]
        wing = WingPlanform(**{k: (tuple(v) if k == "twist_deg" else v) for k, v in w.items()})
        winglet = None
        hinge = np.inf
        if wl is not None:
            winglet = WingletPlanform(**{k: v for k, v in wl.items() if k != "hinge_stiffness"})
            hinge = wl["hinge_stiffness"]
        if st["elements"] is not None:
            mesh = BeamMesh(wing_elements=st["elements"]["wing"], winglet_elements=st["elements"].get("winglet"))
        else:
            mesh = BeamMesh(element_size=st["element_size"])
        mat = st["material"]
        material = AL2024 if mat == "al2024" else Material(name="model file material", **mat)
        skin, spar = st["skin_thickness"], st["spar_thickness"]
        d = WingBoxSizing()
        sizing = WingBoxSizing(front_spar=st["front_spar"], rear_spar=st["rear_spar"],
                               skin_root=skin[0] if skin else d.skin_root,
                               skin_tip=skin[-1] if skin else d.skin_tip,
                               spar_root=spar[0] if spar else d.spar_root,
                               spar_tip=spar[-1] if spar else d.spar_tip,
                               winglet_skin=st["winglet_skin_thickness"] or d.winglet_skin,
                               winglet_spar=st["winglet_spar_thickness"] or d.winglet_spar)
        explicit = None
        if st["section"] == "explicit":
            explicit = {s: st[s] for s in ("wing", "winglet") if st[s] is not None}
        solver = CouplingOptions(coupling=op["coupling"], transfer=op["transfer"], legs=op["legs"], wake=op["wake"],
                                 force=op["force"])
        d = cls(wing=wing, winglet=winglet, beam_mesh=mesh, section=st["section"], wingbox=sizing,
                explicit_sections=explicit, material=material, hinge_stiffness=hinge, solver=solver,
                symmetric=op["symmetric"], s_ref=op["s_ref"], safety_factor=op["safety_factor"])
        controls, monitors = model.get("control_surface") or [], model.get("monitor") or []
        if not controls and not monitors:
            return d
        return replace(d, **_controls_and_monitors(d, controls, monitors),
                       deflections_deg=tuple(sorted(model["flight"].get("deflection_deg", {}).items())))

    def with_cant(self, cant_deg):
        """The same model with another winglet cant angle (deg)."""
        if self.winglet is None:
            raise ValueError("cant: the model has no winglet")
        return replace(self, winglet=replace(self.winglet, cant_deg=float(cant_deg)))

    def folding_wing(self):
        return FoldingWing(self.wing, self.winglet, self.beam_mesh)

    @property
    def n_boxes(self):
        """Aerodynamic boxes of the half model (wing and winglet)."""
        surfaces = [self.wing] + ([self.winglet] if self.winglet is not None else [])
        return sum(s.chordwise_boxes * s.spanwise_boxes for s in surfaces)


def _controls_and_monitors(definition, controls, monitors):
    """ControlSurface / AeroMonitor / BeamStation objects of checked [[control_surface]] and [[monitor]]
    tables (model_file.parse_model); a control surface without a hinge line gets the leading edge of its
    boxes' first chordwise row on the jig."""
    geo = definition.folding_wing()
    al, x = geo.aero_layout, geo.x_aero0()

    def boxes(t):
        return BoxSet(t["name"], surface=t["surface"], chord_range=t["chord_range"], span_range=t["span_range"])

    cs = []
    for t in controls:
        b = boxes(t)
        hinge = (t["hinge_point"], t["hinge_axis"]) if t["hinge_point"] is not None else \
            hinge_line_at_box_edges(al, x, b)
        cs.append(ControlSurface(t["name"], b, *hinge))
    aero = [AeroMonitor(t["name"], boxes(t), point=t["point"], **({"axes": t["axes"]} if t["axes"] else {}))
            for t in monitors if t["type"] == "aero"]
    beam = [BeamStation(t["name"], t["point"]) for t in monitors if t["type"] == "beam"]
    return dict(control_surfaces=tuple(cs), aero_monitors=tuple(aero), beam_monitors=tuple(beam))


def fixed_sections(definition, geo):
    """PBEAM-like sections ('paper' or 'explicit') and their stress recovery data at the box corners.

    Recovery points: the corners of the box between the spars, y = +-(rear - front) c / 2 and
    z = +-(t/c) c / 2 in element axes, with tau = T r / J (``stress.pbeam_recovery``).
    """
    lay = geo.beam_layout
    if definition.section == "paper":
        sec = paper_section(lay)
    else:
        sec = BeamSection.from_segments(lay, definition.explicit_sections)
    wb = definition.wingbox
    half_w = 0.5 * (wb.rear_spar - wb.front_spar) * geo.beam_chord()
    half_h = 0.5 * geo.beam_thickness()
    y = half_w[:, None] * np.array([-1.0, -1.0, 1.0, 1.0])
    z = half_h[:, None] * np.array([1.0, -1.0, 1.0, -1.0])
    return sec.as_dict(), pbeam_recovery(y, z, sec.J, lay.n_elements)


class StaticAeroelasticModel(om.Group):
    """Geometry, sections and mass shared by the flight points, then one coupled group per point.

    Design inputs (promoted): ``twist_cp`` (deg), ``cant``, ``winglet_twist``, ``winglet_toe``
    (deg), and for the wing box ``t_skin``, ``t_spar`` (n_elem,) m. Each point's variables are
    under its name: ``<point>.alpha``, ``<point>.CL``, ``<point>.hinge_moment``, ...
    An ``AircraftDefinition`` (a restrained version-2 aircraft) brings its own fixed geometry and the
    section properties ``A``, ``I1``, ... (n_el,) as design inputs (``AircraftDefinition.add_shared_subsystems``).
    """

    def initialize(self):
        self.options.declare("definition", types=(ModelDefinition, AircraftDefinition), desc="the model")
        self.options.declare("points", types=(list, tuple), desc="FlightPoint per flight condition")
        self.options.declare("rigid", types=bool, default=False, desc="aerodynamics only")
        self.options.declare("geometry_partials", types=bool, default=True,
                             desc="derivatives w.r.t. the geometry (shape design variables)")

    def setup(self):
        d = self.options["definition"]
        if isinstance(d, AircraftDefinition):
            self.folding_wing = None
            coupling, shared, stress = d.add_shared_subsystems(self, self.options["rigid"],
                                                               self.options["geometry_partials"])
            self._add_points(d, coupling, shared, d.s_ref, d.length_ref, stress)
            return
        geo = d.folding_wing()
        self.folding_wing = geo
        bl, al = geo.beam_layout, geo.aero_layout
        ne = bl.n_elements
        has_hinge = bl.hinge is not None
        self.add_subsystem("geometry", WingGeometry(wing=d.wing, winglet=d.winglet, beam_mesh=d.beam_mesh),
                           promotes=["*"])
        if d.section == "wingbox":
            wb = d.wingbox
            p = wingbox_parameters(geo, wb)
            self.add_subsystem("sections", WingBoxSection(n_elem=ne, front_spar=wb.front_spar, rear_spar=wb.rear_spar),
                               promotes_inputs=["t_skin", "t_spar", "thickness_to_chord"],
                               promotes_outputs=[*PROP_ORDER, *REC_KEYS])
            self.connect("beam_chord", "sections.chord")
            tc = p.depth / p.chord
            self.set_input_defaults("thickness_to_chord", tc)
            self.set_input_defaults("t_skin", p.skin_thickness, units="m")
            self.set_input_defaults("t_spar", p.spar_thickness, units="m")
        else:
            props, rec = fixed_sections(d, geo)
            ivc = self.add_subsystem("sections", om.IndepVarComp(), promotes=["*"])
            for k in PROP_ORDER:
                ivc.add_output(k, props[k], units=PROP_UNITS[k])
            for k in REC_KEYS:
                ivc.add_output(k, rec[k], units=REC_UNITS[k])
        self.add_subsystem("mass", BeamMass(layout=bl, material=d.material),
                           promotes_inputs=["x_struct0", "A"], promotes_outputs=["structural_mass", "cg"])
        coupling = dict(aero_layout=al, beam_layout=bl, material=d.material, hinge_stiffness=float(d.hinge_stiffness),
                        solver=d.solver, symmetric=d.symmetric, s_ref=d.s_ref, rigid=self.options["rigid"],
                        x_aero0_ref=geo.x_aero0(), x_struct0_ref=geo.x_struct0(),
                        geometry_partials=self.options["geometry_partials"])
        if d.control_surfaces:
            coupling["control_surfaces"] = tuple(d.control_surfaces)
        shared = ["x_aero0"] + (["hinge_point", "hinge_axis"] if has_hinge else [])
        if not self.options["rigid"]:
            shared += ["x_struct0", *PROP_ORDER, *REC_KEYS]
        self._add_points(d, coupling, shared, d.wing.area, d.wing.semi_span, True)

    def _add_points(self, d, coupling, shared, area, length, stress):
        """One StaticAeroelasticPoint per flight point; area (m^2) and length (m) scale the solver norms."""
        for pt in self.options["points"]:
            # load scale q S and length scale (semi-span) of the point for the solver norms
            q = pt.q if pt.q is not None else dynamic_pressure(isa(pt.altitude)[1], pt.mach)
            load_ref = float(max(q, 1.0) * area)
            self.add_subsystem(pt.name, StaticAeroelasticPoint(
                coupling=dict(coupling, load_ref=load_ref, length_ref=float(length)),
                flight_input="q" if pt.q is not None else "altitude", stress=stress,
                safety_factor=float(d.safety_factor), trim=pt.lift_target is not None,
                aero_monitors=tuple(d.aero_monitors), beam_monitors=tuple(d.beam_monitors),
                deflections_deg=tuple(d.deflections_deg)),
                promotes_inputs=shared)


def point_factorisations(prob, name, definition):
    """What the solved point ``name`` of ``prob`` (built from ``definition``) holds for the SOL 144
    operators (``StaticAeroelasticOperators(factorisations=...)``): {'beam': (K_sys, P, splu of K_sys),
    'aic': (A_jj, LU)} of its last solve, the keys it has. The AIC only under the linear coupling (the
    nonlinear one's is on the deformed shape, not the jig's)."""
    from aeroelastic_components.aerodynamics.vortex_lattice_solver import VortexLatticeSolver
    from aeroelastic_components.structures.beam_solver_comp import BeamSolver

    out = {}
    for system in prob.model.system_iter(recurse=True, typ=(VortexLatticeSolver, BeamSolver)):
        if f".{name}." not in f".{system.pathname}.":
            continue
        if isinstance(system, BeamSolver):
            found = system.structure_factorisation()
            if found is not None:
                out["beam"] = found
        elif definition.solver.coupling == "linear":
            found = system.aic_factorisation()
            if found is not None:
                out["aic"] = found[:2]
    return out


def build_problem(definition, points, rigid=False, geometry_partials=True, driver=None, reports=False,
                  threads="auto", analysis_only=False):
    """An ``om.Problem`` with a ``StaticAeroelasticModel``, set up and with the points' flight values set.

    definition : a ``ModelDefinition`` (wing + winglet) or an ``AircraftDefinition`` (a restrained
              version-2 aircraft, ``app.aircraft_coupled.aircraft_definition``)
    analysis_only : True for a problem that only runs the model (``run_model``; no driver, and its
              ``compute_totals`` / ``check_totals`` raise): it is set up in OpenMDAO's 'fwd' mode (the
              Newton solves are forward; no reverse transfers, whose index arrays cost in proportion to
              the connected variables' sizes), and only the components a nonlinear solver linearises
              declare partials (``_analysis_partials``)
    threads : "auto" applies ``thread_pools.choose(definition.n_boxes)`` to this process (BLAS at one
              thread, numba's count by model size; the user's environment variables win), a
              ``thread_pools.ThreadPolicy`` applies that one, None leaves the thread pools alone
    """
    names = [pt.name for pt in points]
    if len(set(names)) != len(names):
        raise ValueError(f"build_problem: flight point names must differ, got {names}")
    if analysis_only and driver is not None:
        raise ValueError("build_problem: analysis_only=True runs the model alone; give no driver")
    if threads is not None:
        thread_pools.apply(_thread_policy(threads, definition))
    prob = om.Problem(comm=openmdao_adapter.problem_comm(), reports=reports)
    prob.model.add_subsystem("model", StaticAeroelasticModel(definition=definition, points=list(points), rigid=rigid,
                                                             geometry_partials=geometry_partials), promotes=["*"])
    if driver is not None:
        prob.driver = driver
    prob.setup(mode="fwd" if analysis_only else "auto")
    if analysis_only:
        _analysis_partials(prob.model)
        prob.compute_totals = prob.check_totals = _refuse_partials("build_problem")
    set_flight_points(prob, points)
    return prob


def _analysis_partials(model):
    """Before final_setup: the components of ``model`` that no nonlinear solver linearises (those
    outside every group solved by other than NonlinearRunOnce: the geometry, sections, mass and each
    point's functionals, loads and stresses after its coupled loop) declare no partials, and raise
    if asked for them (check_partials). A run_model never linearises them; their sub-Jacobians
    would be built for nothing. A component with a ``no_partials`` attribute gets it True and then
    skips building its sparsity patterns as well. Total derivatives across them would be silently
    zero, hence the problem's compute_totals raises (build_problem)."""
    solved = [g.pathname + "." for g in model.system_iter(recurse=True, typ=om.Group)
              if not isinstance(g.nonlinear_solver, (om.NonlinearRunOnce, type(None)))]
    for comp in model.system_iter(recurse=True, typ=om.ExplicitComponent):
        if not any(comp.pathname.startswith(p) for p in solved):
            comp.declare_partials = _no_partials
            if hasattr(comp, "no_partials"):
                comp.no_partials = True
            comp.compute_partials = _refuse_partials(comp.pathname)


def _no_partials(*args, **kwargs):
    """declare_partials of a component built by build_problem(analysis_only=True) outside the solved loops."""


def _refuse_partials(name):
    def refuse(*args, **kwargs):
        raise RuntimeError(f"{name}: built with build_problem(analysis_only=True), which declares no partials "
                           f"outside the coupled loops; build the problem without it for derivatives")
    return refuse


def _thread_policy(threads, definition):
    if isinstance(threads, thread_pools.ThreadPolicy):
        return threads
    if isinstance(threads, str) and threads == "auto":
        return thread_pools.choose(definition.n_boxes)
    raise ValueError(f"threads must be 'auto', a thread_pools.ThreadPolicy or None, got {threads!r}")


def set_flight_points(prob, points):
    """Put each FlightPoint's alpha, mach and q/altitude into the problem."""
    for pt in points:
        prob.set_val(f"{pt.name}.alpha", pt.alpha_deg, units="deg")
        if pt.lift_target is not None:
            prob.set_val(f"{pt.name}.lift_target", pt.lift_target, units="N")
        prob.set_val(f"{pt.name}.mach", pt.mach)
        if pt.q is not None:
            prob.set_val(f"{pt.name}.q", pt.q, units="Pa")
        else:
            prob.set_val(f"{pt.name}.altitude", pt.altitude, units="m")
