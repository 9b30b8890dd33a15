"""BeamSolver in a wing-box sizing chain: solution equals the kernel, totals (fwd and rev) vs complex step."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_totals, assert_near_equal

from aeroelastic_components.structures import (AL2024, BeamInternalLoads, BeamMass, BeamModel, BeamSolver,
                                               BeamStress, SECTION_KEYS, StressKS, WingBoxSection,
                                               wingbox_section)
from tests.structures.structures_testlib import wing_winglet
from tests.tolerances import beam_solve_bound, equilibrium_bound, rel_tol

PROPS = list(SECTION_KEYS)
REC = ["rec_y", "rec_z", "rec_tau_T", "rec_tau_Vy", "rec_tau_Vz"]


def build(mode, k_h=2.0e4):
    lay, x = wing_winglet(6, 3, 45.0)
    ne = lay.n_elements
    p = om.Problem()
    m = p.model
    m.add_subsystem("box", WingBoxSection(n_elem=ne), promotes=["*"])
    m.add_subsystem("beam", BeamSolver(layout=lay, hinge_stiffness=k_h), promotes=["*"])
    m.add_subsystem("loads", BeamInternalLoads(layout=lay), promotes=["*"])
    m.add_subsystem("stress", BeamStress(n_elem=ne), promotes=["*"])
    m.add_subsystem("ks", StressKS(n_stress=8 * ne), promotes=["failure"])
    m.add_subsystem("mass", BeamMass(layout=lay), promotes=["*"])
    m.connect("von_mises", "ks.von_mises", src_indices=np.arange(8 * ne), flat_src_indices=True)
    p.model.add_design_var("t_skin", lower=1e-3)
    p.model.add_design_var("t_spar", lower=1e-3)
    p.model.add_design_var("hinge_axis")
    p.model.add_objective("structural_mass")
    p.model.add_constraint("failure", upper=0.0)
    p.model.add_constraint("hinge_moment", upper=1e6)
    p.model.add_constraint("u_struct", indices=[6 * (lay.n_nodes - 1) + 2], upper=1.0)
    p.setup(mode=mode, force_alloc_complex=True)
    chord = np.linspace(2.57, 1.53, ne)
    chord[lay.element_slice("winglet")] = np.linspace(1.5, 0.8, 3)
    p["chord"] = chord
    p["thickness_to_chord"] = 0.15
    p["t_skin"] = np.linspace(0.004, 0.002, ne)
    p["t_spar"] = np.linspace(0.006, 0.003, ne)
    p["x_struct0"] = x
    p["hinge_axis"] = [1.0, 0.0, 0.0]
    f = np.zeros(lay.n_dof)
    f[2::6] = 2000.0                       # upward nodal loads
    f[3::6] = -150.0                       # nose-down torque about x
    f[:6] = 0.0
    p["f_struct"] = f
    return p, lay, x, f


@pytest.mark.filterwarnings("ignore:Inefficient choice of derivative mode")
@pytest.mark.parametrize("mode", ["fwd", "rev"])
def test_totals_chain(mode):
    p, lay, x, f = build(mode)
    p.run_model()
    data = p.check_totals(method="cs", out_stream=None)
    assert_check_totals(data, atol=1e-7, rtol=1e-7)


def test_group_solution_equals_kernel():
    p, lay, x, f = build("rev")
    p.run_model()
    sec = wingbox_section(p["chord"], p["thickness_to_chord"], p["t_skin"], p["t_spar"])
    model = BeamModel(lay, AL2024, hinge_stiffness=2.0e4)
    sec = {k: sec[k] for k in PROPS}
    u = model.solve(x, sec, f, hinge_axis=[1, 0, 0])
    # the same kernels on the same inputs (bit-identical today); a change of summation order on the
    # way stays within the solve's first-order bound |K^-1||dK||u| (tests/tolerances.py)
    assert_near_equal(p["u_struct"], u, rel_tol(beam_solve_bound(model, x, sec, u, [1, 0, 0]), u))
    # hinge moment = moment of the outboard loads about the fold line (x axis through the fold point):
    # M_h = sum_i [Mx_i + (r_i x F_i)_x], (r x F)_x = r_y F_z - r_z F_y
    b = lay.hinge[1]
    r = x[b:] - x[b]
    F = f.reshape(-1, 6)[b:]
    M_h = np.sum(F[:, 3] + r[:, 1] * F[:, 2] - r[:, 2] * F[:, 1])
    # the outboard part's equilibrium, to the round-off of its element forces (tests/tolerances.py)
    assert_near_equal(p["hinge_moment"], M_h,
                      equilibrium_bound(model, x, sec, u, np.arange(b, lay.n_nodes), x[b], [1, 0, 0]) / abs(M_h))
    g_max = p["von_mises"].max() / AL2024.yield_stress - 1.0
    assert g_max <= p["failure"][0] <= g_max + np.log(p["von_mises"].size) / 50.0


def test_structure_cache_follows_every_structural_input(monkeypatch):
    """BeamSolver keeps K_sys for the last structure: after a change of x_struct0, a section
    property (through t_skin) or the hinge axis the solution equals an uncached BeamModel.solve
    (1e-12); a change of the loads alone solves again without reassembling K_sys."""
    p, lay, x, f = build("rev")
    beam = p.model.beam
    assemblies = []
    p.final_setup()
    system_values = beam.model.system_values
    monkeypatch.setattr(beam.model, "system_values", lambda *a, **k: assemblies.append(1) or system_values(*a, **k))
    p.run_model()
    model = BeamModel(lay, AL2024, hinge_stiffness=2.0e4)

    def check(x_now, f_now, axis):
        sec = wingbox_section(p["chord"], p["thickness_to_chord"], p["t_skin"], p["t_spar"])
        sec = {k: sec[k] for k in PROPS}
        u = model.solve(x_now, sec, f_now, hinge_axis=axis)
        # bit-identical today (same kernels, same inputs); a reordering stays within the solve's bound
        assert_near_equal(p["u_struct"], u, rel_tol(beam_solve_bound(model, x_now, sec, u, axis), u))

    n0 = len(assemblies)
    p["f_struct"] = 1.5 * f
    p.run_model()
    check(x, 1.5 * f, [1, 0, 0])
    assert len(assemblies) == n0                         # loads only: K_sys reused
    x2 = x.copy()
    x2[1:, 0] += 0.05 * np.arange(1, lay.n_nodes)        # sweep the nodes back (the hinge pair stays coincident)
    x2[lay.hinge[1], 0] = x2[lay.hinge[0], 0]
    p["x_struct0"] = x2
    p.run_model()
    check(x2, 1.5 * f, [1, 0, 0])
    p["t_skin"] = p["t_skin"] * 1.1
    p.run_model()
    check(x2, 1.5 * f, [1, 0, 0])
    p["hinge_axis"] = [1.0, 0.1, 0.0]
    p.run_model()
    check(x2, 1.5 * f, [1.0, 0.1, 0.0])
    assert len(assemblies) == n0 + 3
    assert beam._structure_key is not None
