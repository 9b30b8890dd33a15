"""A restrained version-2 aircraft through ``build_problem`` / ``StaticAeroelasticModel`` (the wing +
winglet's group): several flight points, lift trim, exact totals w.r.t. alpha, a section property and a
control deflection, and a model the coupled groups do not run refused before any solve.

The kernel oracle is tests/app/test_aircraft_coupled.py's: the trim kernel at (ANGLEA = sin a, q cos a),
its displacements and forces divided by cos a, is the coupled point at (a, q) on flat surfaces."""
import tomllib
from dataclasses import replace

import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_check_totals

from aeroelastic_components.app.aircraft_analysis import monitor_loads, trim_model
from aeroelastic_components.app.aircraft_coupled import aircraft_definition, run_aircraft_coupled
from aeroelastic_components.app.model_file import ModelFileError, load_model
from aeroelastic_components.app.model_file_v2 import parse_model_v2
from aeroelastic_components.coupling.coupled import CouplingOptions
from aeroelastic_components.coupling.static_model import FlightPoint, build_problem, set_flight_points
from aeroelastic_components.structures import pbeam_recovery
from aeroelastic_components.structures.frame_graph import Constraint, FrameGraph

MODEL = "problems/models/atr72_kinked.toml"
Q = 11348.4


@pytest.fixture(scope="module")
def kinked():
    return load_model(MODEL)


def small_kinked():
    """The shipped kinked ATR 72 on a coarse mesh (30 elements, 4 x 16 boxes; the aileron on the outer
    section's last 2 of 4 chordwise boxes): the same topology, fast enough for finite differences."""
    with open(MODEL, "rb") as f:
        data = tomllib.load(f)
    data["beam"][0]["elements"], data["beam"][1]["elements"] = [8, 18], 4
    for surface, spans in zip(data["surface"], ([4, 8], [4])):
        for section, n in zip(surface["section"], spans):
            section["chordwise_boxes"], section["spanwise_boxes"] = 4, n
    data["control_surface"][0].update(chord_range=[2, 4], span_range=[4, 7])
    return parse_model_v2(data, "small kinked ATR 72")


def _kernel(model, trim, alpha_deg, q):
    a = np.radians(alpha_deg)
    res = trim.solve(q * np.cos(a), {v: 0.0 for v in trim.variables} | {"ANGLEA": np.sin(a)})
    lift = res.resultants["aero"][:3] @ np.array([-np.sin(a), 0.0, np.cos(a)]) / np.cos(a)
    return lift, res.coefficients["CMY"], res.u / np.cos(a), \
        {k: np.array(v) / np.cos(a) for k, v in monitor_loads(model, trim, res).items()}


def test_two_flight_points_equal_the_single_point_and_the_kernel(kinked):
    points = [FlightPoint("cruise", 8.0, 0.4, q=Q), FlightPoint("low_q", 3.0, 0.4, q=0.5 * Q)]
    d = aircraft_definition(kinked)
    prob = build_problem(d, points, geometry_partials=False, threads=None)
    prob.run_model()
    # the points share geometry and sections only: the 8 deg point is the --coupled single point's
    # solve (the same equations and the same operations; 1e-12 leaves room for BLAS reordering)
    single = run_aircraft_coupled(kinked)
    assert prob.get_val("cruise.lift")[0] == pytest.approx(single["lift"], rel=1e-12)
    assert prob.get_val("cruise.CM")[0] == pytest.approx(single["CM"], rel=1e-12)
    u = prob.get_val("cruise.u_struct").reshape(-1, 6)
    u_single = np.array([single["displacements"][g] for g in kinked.graph.node_ids])
    assert np.max(np.abs(u[[d.frame.node_of[g] for g in kinked.graph.node_ids]] - u_single)) \
        <= 1e-12 * np.max(np.abs(u_single))
    trim = trim_model(kinked)
    for pt in points:
        lift_k, cm_k, u_k, monitors_k = _kernel(kinked, trim, pt.alpha_deg, pt.q)
        u_c = prob.get_val(f"{pt.name}.u_struct")
        # round-off of the same linear equations solved in two orders (test_aircraft_coupled.py: lift
        # 4e-14, CM 1e-12, displacements 1e-11 of the largest); 1e-10 is the bound
        assert prob.get_val(f"{pt.name}.lift")[0] == pytest.approx(lift_k, rel=1e-10)
        assert prob.get_val(f"{pt.name}.CM")[0] == pytest.approx(cm_k, rel=1e-10)
        assert np.max(np.abs(u_c - u_k)) <= 1e-10 * np.max(np.abs(u_k))
        # the winglet's aero monitor (MONPNT1-like) from the v2 file: the same boxes' loads
        m_k, m_c = monitors_k["winglet_loads"], prob.get_val(f"{pt.name}.monitor_winglet_loads")
        assert np.max(np.abs(m_c - m_k)) <= 1e-10 * np.max(np.abs(m_k))
    # the shared mass output of the structure: rho * sum(A L) of the 602 elements
    x, el = d.frame.x_struct0, d.frame.layout.elements
    mass = d.frame.material.rho * np.sum(d.frame.section["A"] * np.linalg.norm(x[el[:, 1]] - x[el[:, 0]], axis=1))
    assert prob.get_val("structural_mass")[0] == pytest.approx(mass, rel=1e-12)   # one sum, reordered


def test_a_trimmed_point_balances_lift_to_its_target():
    model = small_kinked()
    target = 60e3   # N on the half model: about 4 deg at q = 11348 Pa on this wing
    prob = build_problem(aircraft_definition(model), [FlightPoint("trimmed", 3.0, 0.4, q=Q, lift_target=target),
                                                      FlightPoint("fixed", 3.0, 0.4, q=Q)],
                         geometry_partials=False, threads=None)
    prob.run_model()
    # the balance residual is the relative lift error; TrimNewton stops below atol = 1e-9
    assert abs(prob.get_val("trimmed.lift")[0] - target) <= 1e-9 * target
    alpha = prob.get_val("trimmed.alpha", units="deg")[0]
    assert alpha != pytest.approx(3.0, abs=0.1)   # it moved: the start value does not trim
    # the trimmed alpha is the kernel's too: its lift at that alpha is the target (the kernel's
    # round-off 1e-10, as above, + the trim's 1e-9)
    lift_k = _kernel(model, trim_model(model), alpha, Q)[0]
    assert lift_k == pytest.approx(target, rel=2e-9)


def test_totals_of_lift_failure_and_hinge_moment_by_central_differences():
    model = small_kinked()
    # Newton to a relative load imbalance of 1e-12 (one direct step reaches round-off): the default
    # 1e-7 would leave a small finite-difference perturbation unsolved
    d = aircraft_definition(model, solver=CouplingOptions(coupling="linear", transfer="beam_spline",
                                                          linear_solver="direct", atol=1e-12, rtol=1e-12))
    ne = d.frame.layout.n_elements
    # box corners of a 0.4 m x 0.2 m section in element axes (the KS index needs recovery points)
    d = replace(d, recovery=pbeam_recovery(np.array([-0.2, -0.2, 0.2, 0.2]), np.array([0.1, -0.1, 0.1, -0.1]),
                                           d.frame.section["J"], ne))
    point = FlightPoint("p", 4.0, 0.4, q=Q)
    prob = build_problem(d, [point], threads=None)
    prob.model.add_design_var("p.alpha", units="deg")
    prob.model.add_design_var("J", indices=[20])          # torsion constant of an outer-wing element
    prob.model.add_design_var("p.delta_AILERON", units="deg")
    prob.setup()
    set_flight_points(prob, [point])
    prob.set_val("p.delta_AILERON", 2.0, units="deg")
    prob.run_model()
    assert prob.get_val("p.failure")[0] > 0.0
    data = prob.check_totals(of=["p.lift", "p.failure", "p.hinge_moment_AILERON"], method="fd", form="central",
                             step=1e-4, step_calc="rel_element", out_stream=None)
    # central differences, relative step h = 1e-4: truncation ~h^2 = 1e-8 x (third / first derivative
    # scale), round-off ~eps / h x the re-solves' condition; measured <= 6e-7 (J), 5e-11 (alpha,
    # delta). 1e-5, the finite-difference bound, is far below any missing partial.
    assert_check_totals(data, atol=1e-5, rtol=1e-5)


def test_build_problem_refuses_a_free_flying_v2_model_by_name(kinked):
    g = kinked.graph
    free = replace(kinked, graph=FrameGraph(g.node_ids, g.x, g.chains, springs=g.springs, masses=g.masses,
                                            spcs=[Constraint(g.node_ids[0], "1246")],
                                            suport=[Constraint(g.node_ids[0], "35")]))
    with pytest.raises(ModelFileError, match="suport: a free-flying model"):
        build_problem(aircraft_definition(free), [FlightPoint("p", 3.0, 0.4, q=Q)], threads=None)


def test_a_doe_driver_with_a_recorder_sweeps_a_control_deflection(tmp_path):
    import openmdao.api as om
    model = small_kinked()
    points = [FlightPoint("p", 4.0, 0.4, q=Q)]
    cases = [[("p.delta_AILERON", v)] for v in (0.0, 1.0, 3.0)]
    driver = om.DOEDriver(om.ListGenerator(cases))
    driver.add_recorder(om.SqliteRecorder(str(tmp_path / "cases.sql")))
    driver.recording_options["includes"] = ["p.lift"]
    prob = build_problem(aircraft_definition(model), points, driver=driver, geometry_partials=False, threads=None)
    prob.model.add_design_var("p.delta_AILERON", units="deg")
    prob.model.add_objective("p.lift")
    prob.setup()
    set_flight_points(prob, points)
    prob.run_driver()
    prob.cleanup()
    reader = om.CaseReader(str(tmp_path / "cases.sql"))
    lifts = [reader.get_case(c).get_val("p.lift")[0] for c in reader.list_cases("driver", out_stream=None)]
    # the linear coupling with the control's first-order normalwash (control_surface.py) is linear in
    # the deflection at fixed alpha: a 2 deg step adds twice a 1 deg step's lift (round-off of the
    # direct solves ~1e-14 of the lift, over an increment ~1e-1 of it; each case's Newton stops at a
    # relative load imbalance 1e-7: 1e-6 of the increment)
    assert len(lifts) == 3 and lifts[2] > lifts[1] > lifts[0]
    assert lifts[2] - lifts[1] == pytest.approx(2.0 * (lifts[1] - lifts[0]), rel=1e-6)


def test_a_deflection_of_no_control_surface_is_refused_by_both_definitions(kinked):
    """Both definitions check their points' default deflections by name, before any set-up."""
    from aeroelastic_components.coupling.static_model import ModelDefinition
    from aeroelastic_components.presets.atr72 import atr72_wing

    d = aircraft_definition(kinked)
    with pytest.raises(ValueError, match=r"AircraftDefinition.deflections_deg: 'flap' is not a control surface; "
                                         r"they are \['AILERON'\]"):
        replace(d, deflections_deg=(("flap", 5.0),))
    with pytest.raises(ValueError, match=r"ModelDefinition.deflections_deg: 'flap' is not a control surface"):
        ModelDefinition(wing=atr72_wing("coarse"), deflections_deg=(("flap", 5.0),))
