"""A restrained general aircraft (lattice + FrameGraph) as a definition ``StaticAeroelasticModel`` takes.

``AircraftDefinition`` is ``ModelDefinition``'s counterpart for a version-2 model: the jig is fixed
(``geometry.lifting_surface.lattice_grids``, ``structures.frame_layout``), so the model's geometry is
an IndepVarComp of ``x_aero0``, ``x_struct0`` and ``moment_ref``, and its sections one of the per-element
PBEAM properties ``A, I1, I2, I12, J, shear_area_1, shear_area_2`` (the design inputs). The flight
points (``static_model.FlightPoint``: several, trimmed to a lift target or not) are the same
``StaticAeroelasticPoint`` groups as the wing + winglet's.

    geometry (IndepVarComp: x_aero0 (n_points, 3), x_struct0 (n_nodes, 3), moment_ref (3,), m)
    sections (IndepVarComp: A, I1, ... (n_el,); rec_* when stress recovery points are given)
    mass     (BeamMass: structural_mass, cg)
"""
from dataclasses import dataclass, field

import numpy as np
import openmdao.api as om

from aeroelastic_components.common.layout import AeroLayout
from aeroelastic_components.coupling.coupled import CouplingOptions, freeze_point_extras
from aeroelastic_components.structures import BeamMass
from aeroelastic_components.structures.beam_element import PROP_ORDER
from aeroelastic_components.structures.beam_solver_comp import PROP_UNITS
from aeroelastic_components.structures.beam_stress_comp import REC_KEYS, REC_UNITS
from aeroelastic_components.structures.frame_layout import FrameLayout


@dataclass(frozen=True)
class AircraftDefinition:
    """A restrained aircraft for ``StaticAeroelasticModel`` / ``build_problem``.

    aero_layout, x_aero0 : the lattice and its jig corner grids (n_points, 3) m (``lattice_grids``)
    frame       : ``structures.frame_layout.FrameLayout`` of the restrained FrameGraph (its spline map
                  names the chain of each lattice surface; no fold hinge input: springs keep their axes)
    s_ref, c_ref, length_ref : reference area (m^2), chord (m) and the solver norms' length (m)
    moment_ref  : (3,) m, the CM reference point
    control_surfaces, aero_monitors, beam_monitors, deflections_deg : as ``ModelDefinition``'s
    recovery    : {rec_y, rec_z, rec_tau_T, rec_tau_Vy, rec_tau_Vz: (n_el, 4)} stress recovery points
                  (``structures.pbeam_recovery``) or None (then no von_mises / failure outputs)
    """
    aero_layout: AeroLayout
    x_aero0: np.ndarray
    frame: FrameLayout
    s_ref: float
    c_ref: float
    length_ref: float
    moment_ref: tuple = (0.0, 0.0, 0.0)
    solver: CouplingOptions = field(default_factory=lambda: CouplingOptions(coupling="linear"))
    symmetric: bool = True
    safety_factor: float = 1.5
    control_surfaces: tuple = ()
    aero_monitors: tuple = ()
    beam_monitors: tuple = ()
    deflections_deg: tuple = ()
    recovery: dict = None

    def __post_init__(self):
        owner = "AircraftDefinition"
        if not isinstance(self.aero_layout, AeroLayout):
            raise ValueError(f"{owner}.aero_layout must be an AeroLayout, got {type(self.aero_layout).__name__}")
        if not isinstance(self.frame, FrameLayout):
            raise ValueError(f"{owner}.frame must be a structures.frame_layout.FrameLayout (of a restrained "
                             f"FrameGraph), got {type(self.frame).__name__}")
        x = np.asarray(self.x_aero0, dtype=float)
        if x.shape != (self.aero_layout.n_points, 3) or not np.all(np.isfinite(x)):
            raise ValueError(f"{owner}.x_aero0 must be finite, shape ({self.aero_layout.n_points}, 3), got "
                             f"shape {x.shape}")
        if self.frame.layout.hinge is not None:
            raise ValueError(f"{owner}.frame: a fold hinge input (frame_layout(hinge=...)) is not taken; give the "
                             f"fold as a joint spring with its fixed axis")
        if self.solver.coupling != "linear":
            raise ValueError(f"{owner}.solver.coupling must be 'linear' (the nonlinear coupling's deformed "
                             f"hinge is the wing + winglet's), got {self.solver.coupling!r}")
        for key in ("s_ref", "c_ref", "length_ref"):
            v = getattr(self, key)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise ValueError(f"{owner}.{key} must be a finite number > 0 (m or m^2), got {v!r}")
        p = np.asarray(self.moment_ref, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"{owner}.moment_ref must be 3 finite numbers (m), got {self.moment_ref!r}")
        freeze_point_extras(self, owner)
        ne = self.frame.layout.n_elements
        if self.recovery is not None:
            bad = [k for k in REC_KEYS if np.shape(self.recovery.get(k)) != (ne, 4)]
            if bad or set(self.recovery) != set(REC_KEYS):
                raise ValueError(f"{owner}.recovery must hold exactly {list(REC_KEYS)}, each ({ne}, 4); "
                                 f"wrong: {bad or sorted(set(self.recovery) ^ set(REC_KEYS))}")

    @property
    def n_boxes(self):
        """Aerodynamic boxes of the (half) model."""
        return self.aero_layout.n_boxes

    def add_shared_subsystems(self, group, rigid, geometry_partials):
        """Add 'geometry', 'sections' and 'mass' to ``group``; (coupling options of the points without their
        load_ref and length_ref, the inputs the points promote, whether they recover stresses)."""
        fl = self.frame
        geo = group.add_subsystem("geometry", om.IndepVarComp(), promotes=["*"])
        geo.add_output("x_aero0", np.asarray(self.x_aero0, dtype=float), units="m")
        geo.add_output("x_struct0", fl.x_struct0, units="m")
        geo.add_output("moment_ref", np.asarray(self.moment_ref, dtype=float), units="m")
        stress = self.recovery is not None and not rigid
        sec = group.add_subsystem("sections", om.IndepVarComp(), promotes=["*"])
        for k in PROP_ORDER:
            sec.add_output(k, np.array(fl.section[k], dtype=float), units=PROP_UNITS[k])
        for k in REC_KEYS if stress else ():
            sec.add_output(k, np.asarray(self.recovery[k], dtype=float), units=REC_UNITS[k])
        group.add_subsystem("mass", BeamMass(layout=fl.layout, material=fl.material),
                            promotes_inputs=["x_struct0", "A"], promotes_outputs=["structural_mass", "cg"])
        coupling = dict(aero_layout=self.aero_layout, beam_layout=fl.layout, material=fl.material,
                        solver=self.solver, symmetric=bool(self.symmetric), s_ref=float(self.s_ref),
                        c_ref=float(self.c_ref), rigid=rigid, x_aero0_ref=np.asarray(self.x_aero0, dtype=float),
                        x_struct0_ref=fl.x_struct0, orientation=fl.orientation,
                        geometry_partials=geometry_partials, control_surfaces=self.control_surfaces)
        shared = ["x_aero0", "moment_ref"]
        if not rigid:
            shared += ["x_struct0", *PROP_ORDER] + (list(REC_KEYS) if stress else [])
        return coupling, shared, stress
