"""OpenAeroStruct's rectangular wing next to ours with issue 22's lattice options (OpenAeroStruct as the
independent number; slow, and skipped without openaerostruct, never a dependency).

10 m x 1 m half wing, a tube spar (radius 0.075 m = t/c 0.15, wall 0.05 m, E 70 GPa, G 30 GPa) at 0.35 c,
8 x 40 boxes, 40 beam elements, q 5000 Pa, alpha 5 deg, Mach 0, nonlinear coupling, rigid-link transfer,
Euler-Bernoulli limit (shear areas 1e6 A). OpenAeroStruct: its Newton/NLBGS to 1e-12; "rigid": its
material 1e6 times stiffer; ours: the rigid (aero only) model. d CL / d wall thickness: forward
differences at 1e-3 of the wall on both (the same step). Tip deflection 1.74 m = 17 % of the span.

Kinematics: ours is additive, u_P = t + theta x d (the rigid-link G is linear in u_struct,
transfer_matrix.py); OpenAeroStruct's is u_P = t + sum_a (R_a(theta_a) - I) d (its transformation matrix
adds the three single-axis rotations): equal to first order, and for a chordwise arm d they differ only
by -(theta_y^2 + theta_z^2) d / 2 and sin vs theta. Exact rotations (R(theta) - I) d (Rodrigues) would add
the cross terms theta_x theta_z d / 2 and theta_x theta_y d / 2 (a chord yawed on the up-bent wing pitches
nose-down): about -18 % of our elastic increment and -32 % of d CL / d t at this deflection, far more than
the two models differ; neither model has them.
What the two models do differently, each measured by a test-side variant that takes OpenAeroStruct's
choice (elastic increment, d CL / d t, tip ux against OpenAeroStruct's; ours +1.8 %, +2.5 %, +1.1 %),
applied one after the other:
- forces: ours are the Kutta-Joukowski force on every vortex segment on the surface, the legs along
  the (deformed) box edges too; OpenAeroStruct's only on the bound (spanwise) ring segments
  (-> +0.84 %, +1.3 %, +0.25 %);
- load transfer: ours is G^T on the jig (conservative with the displacement transfer); OpenAeroStruct
  takes the moment arms from the deformed nodes to the deformed panel quarter-chord points (d plus the
  arm change): an extra moment (arm change) x f per point (-> +0.65 %, +0.9 %, +0.1 %);
- rotations: its sum of single-axis rotations for our theta x d (-> +0.50 %, +0.61 %, +0.08 %).
The rest is not traced to one term; it is below our own discretisation error at 8 x 40 (halving the
boxes moves the increment by 1.8 %).
"""
import numpy as np
import openmdao.api as om
import pytest

pytest.importorskip("openaerostruct", reason="OpenAeroStruct is the independent number of this comparison")


B, C, ALPHA, Q, RHO = 10.0, 1.0, 5.0, 5000.0, 1.225
V = np.sqrt(2 * Q / RHO)
E, G, YIELD, MRHO = 70e9, 30e9, 500e6, 3000.0
NX, NY = 8, 40
TC = 0.15


def oas(thickness, stiff=1.0):
    from openaerostruct.meshing.mesh_generator import generate_mesh
    from openaerostruct.integration.aerostruct_groups import AerostructGeometry, AerostructPoint
    mesh = generate_mesh({"num_y": 2 * NY + 1, "num_x": NX + 1, "wing_type": "rect", "symmetry": True,
                          "span": 2 * B, "root_chord": C, "span_cos_spacing": 0.0, "chord_cos_spacing": 0.0})
    surface = {"name": "wing", "symmetry": True, "S_ref_type": "projected", "fem_model_type": "tube", "mesh": mesh,
               "thickness_cp": np.full(3, thickness), "twist_cp": np.zeros(3), "CL0": 0.0, "CD0": 0.0,
               "k_lam": 0.05, "t_over_c_cp": np.array([TC]), "c_max_t": 0.303, "with_viscous": False,
               "with_wave": False, "E": E * stiff, "G": G * stiff, "yield": YIELD, "mrho": MRHO,
               "fem_origin": 0.35, "wing_weight_ratio": 1.0, "struct_weight_relief": False,
               "distributed_fuel_weight": False, "exact_failure_constraint": False}
    prob = om.Problem(reports=False)
    flow = om.IndepVarComp()
    for name, val, units in (("v", V, "m/s"), ("alpha", ALPHA, "deg"), ("beta", 0.0, "deg"),
                             ("Mach_number", 0.0, None), ("re", 1e6, "1/m"), ("rho", RHO, "kg/m**3"),
                             ("CT", 9.8e-5, "1/s"), ("R", 1.5e6, "m"), ("W0", 2e4, "kg"),
                             ("speed_of_sound", 340.3, "m/s"), ("load_factor", 1.0, None),
                             ("empty_cg", np.zeros(3), "m")):
        flow.add_output(name, val=val, units=units)
    prob.model.add_subsystem("flow", flow, promotes=["*"])
    prob.model.add_subsystem("wing", AerostructGeometry(surface=surface))
    prob.model.add_subsystem("AS_point_0", AerostructPoint(surfaces=[surface]),
                             promotes_inputs=["v", "alpha", "beta", "Mach_number", "re", "rho", "CT", "R", "W0",
                                              "speed_of_sound", "empty_cg", "load_factor"])
    pt, perf = "AS_point_0", "AS_point_0.wing_perf"
    for src, dst in (("local_stiff_transformed", f"{pt}.coupled.wing.local_stiff_transformed"),
                     ("nodes", f"{pt}.coupled.wing.nodes"), ("mesh", f"{pt}.coupled.wing.mesh"),
                     ("radius", f"{perf}.radius"), ("thickness", f"{perf}.thickness"), ("nodes", f"{perf}.nodes"),
                     ("cg_location", f"{pt}.total_perf.wing_cg_location"),
                     ("structural_mass", f"{pt}.total_perf.wing_structural_mass"), ("t_over_c", f"{perf}.t_over_c")):
        prob.model.connect(f"wing.{src}", dst)
    prob.setup()
    prob.model.AS_point_0.coupled.nonlinear_solver.options["iprint"] = -1
    prob.model.AS_point_0.coupled.nonlinear_solver.options["atol"] = 1e-12
    prob.model.AS_point_0.coupled.nonlinear_solver.options["rtol"] = 1e-14
    prob.model.AS_point_0.coupled.nonlinear_solver.options["maxiter"] = 200
    prob.run_model()
    disp = prob.get_val(f"{pt}.coupled.wing.disp")
    tip = disp[0]          # OAS's half mesh runs tip -> root
    return dict(CL=float(prob.get_val(f"{pt}.CL")[0]), tip=tip,
                radius=float(np.ravel(prob.get_val("wing.radius"))[0]), thickness=float(np.ravel(prob.get_val("wing.thickness"))[0]),
                )


def ours(radius, thickness, stiff=1.0, rigid=False, variant=(), boxes=(NX, NY), **lattice):
    """Our model on the same wing (boxes: chordwise, spanwise; as many beam elements as spanwise boxes);
    variant: names of VARIANTS (OpenAeroStruct's choices, or exact rotations), patched in for this build
    only. Returns CL, tip displacement and rotation (3,) each."""
    nx, ny = boxes
    from aeroelastic_components.coupling.coupled import CouplingOptions
    from aeroelastic_components.coupling.static_model import FlightPoint, ModelDefinition, build_problem
    from aeroelastic_components.geometry.planform import BeamMesh, WingPlanform
    from aeroelastic_components.structures import Material
    r1, r2 = radius - thickness, radius
    A = np.pi * (r2 ** 2 - r1 ** 2)
    I = np.pi * (r2 ** 4 - r1 ** 4) / 4.0
    sec = {"A": A, "I1": I, "I2": I, "I12": 0.0, "J": 2 * I, "shear_area_1": 1e6 * A, "shear_area_2": 1e6 * A}
    wing = WingPlanform(semi_span=B, root_chord=C, tip_chord=C, twist_deg=(0.0,), chordwise_boxes=nx,
                        spanwise_boxes=ny, elastic_axis=0.35, thickness_to_chord=TC)
    mat = Material(E=E * stiff, G=G * stiff, nu=0.3, rho=MRHO, yield_stress=YIELD, name="oas")
    # atol: the coupled residual's round-off floor on this wing is 1e-10..6e-10 (Newton with the variants'
    # inexact Jacobians reaches it in 4 iterations and then wanders there, 7 or 18 iterations to a lucky
    # iterate below 1e-10 depending on the last bits of the AIC derivatives); 2e-9 sits above it with a
    # margin of 3 for other machines' round-off. The thickness quotient needs CL to ~5e-9 for 1e-3 of itself
    # (the 1e-3 step changes CL by 5.5e-6); a residual of 2e-9 moves CL by ~1e-12 (9e-13 between those runs)
    solver = CouplingOptions(coupling="nonlinear", transfer="rigid_link", atol=2e-9, rtol=1e-14, **lattice)
    d = ModelDefinition(wing=wing, winglet=None, beam_mesh=BeamMesh(wing_elements=ny), section="explicit",
                        explicit_sections={"wing": sec}, material=mat, solver=solver)
    pt = FlightPoint("p", alpha_deg=ALPHA, mach=0.0, q=Q)
    with pytest.MonkeyPatch.context() as mp:
        _LINKS.clear()
        for name in variant:
            for module, attr, value in VARIANTS[name]():
                mp.setattr(module, attr, value)
        prob = build_problem(d, [pt], rigid=rigid, geometry_partials=False)
        prob.run_model()
    tip = (None, None) if rigid else (prob.get_val("p.tip_displacement"), prob.get_val("p.tip_rotation"))
    return dict(CL=float(prob.get_val("p.CL")[0]), tip=tip[0], tip_rotation=tip[1])


# --- test-side variants (their Jacobians stay ours: Newton converges, more slowly) --------------------
_LINKS = {}        # the rigid links of the last displacement transfer: weights W, arm changes at the points


def _rotated(theta, d):
    """R(theta) d for rotation vectors theta (n, 3) (Rodrigues), arms d (n, 3)."""
    a = np.linalg.norm(theta, axis=1)[:, None]
    k = theta / np.where(a > 0, a, 1.0)
    return d * np.cos(a) + np.cross(k, d) * np.sin(a) + k * np.sum(k * d, axis=1, keepdims=True) * (1 - np.cos(a))


def _axis_rotations(theta, d):
    """OpenAeroStruct's arm change sum_a (R_a(theta_a) - I) d (its compute_transformation_matrix: the three
    single-axis rotations added), theta and d (n, 3)."""
    out = np.zeros_like(d)
    for a in range(3):
        e = np.zeros_like(theta)
        e[:, a] = theta[:, a]
        out += _rotated(e, d) - d
    return out


def _link_transfer(kind):
    from aeroelastic_components.transfer import DisplacementTransfer

    class LinkTransfer(DisplacementTransfer):
        """Our rigid link, u_P = G u = t + theta x d (W: the translation weights of G, d = P - W x_struct0),
        with the arm change theta x d replaced by (R(theta) - I) d ('exact') or OpenAeroStruct's
        sum_a (R_a - I) d ('axes'); 'linear': ours. Keeps W and the arm changes for the load transfer."""

        def compute(self, inputs, outputs):
            super().compute(inputs, outputs)
            W = self.transfer_matrix(inputs)[0::3, 0::6]
            theta = W @ np.asarray(inputs["u_struct"]).reshape(-1, 6)[:, 3:]
            d = inputs["x_aero0"] - W @ inputs["x_struct0"]
            change = {"linear": np.cross(theta, d), "exact": _rotated(theta, d) - d,
                      "axes": _axis_rotations(theta, d)}[kind]
            outputs["u_aero"] += change - np.cross(theta, d)
            _LINKS.update(W=W, change=change)
    return LinkTransfer


def _rotations(kind):
    def patches():
        from aeroelastic_components.coupling import coupled
        return [(coupled, "DisplacementTransfer", _link_transfer(kind))]
    return patches


def _deformed_moment_arms():
    """OpenAeroStruct's load transfer: moments about the deformed nodes with the deformed arms (d plus the
    arm change of the displacement transfer), i.e. G^T f plus (arm change) x f per point, to the nodes
    with the weights W."""
    from aeroelastic_components.coupling import coupled
    from aeroelastic_components.transfer import LoadTransfer

    class DeformedArmLoads(LoadTransfer):
        def compute(self, inputs, outputs):
            super().compute(inputs, outputs)
            if _LINKS:
                f = outputs["f_struct"].reshape(-1, 6).copy()
                f[:, 3:] += _LINKS["W"].T @ np.cross(_LINKS["change"], inputs["f_aero"])
                outputs["f_struct"] = f.ravel()
    patches = [(coupled, "LoadTransfer", DeformedArmLoads)]
    if coupled.DisplacementTransfer.__name__ != "LinkTransfer":
        patches.append((coupled, "DisplacementTransfer", _link_transfer("linear")))
    return patches


def _bound_vortex_forces():
    """OpenAeroStruct's forces: Kutta-Joukowski on the bound (spanwise) segments only, none on the legs
    along the box edges (force_filaments puts the bound vortices first, one per box)."""
    from aeroelastic_components.aerodynamics import kutta_joukowski_loads_comp as kc
    forces = kc.filament_forces

    def bound_only(fil, u, gamma, vhat, q):
        f = forces(fil, u, gamma, vhat, q)
        f[gamma.shape[0]:] = 0.0
        return f
    return [(kc, "filament_forces", bound_only)]


VARIANTS = {"exact_rotations": _rotations("exact"), "oas_rotations": _rotations("axes"),
            "bound_vortex_forces": _bound_vortex_forces, "deformed_moment_arms": _deformed_moment_arms}
KJ = dict(force="kutta_joukowski", wake="free_stream")


@pytest.mark.slow
def test_elastic_increment_and_thickness_derivative_match_openaerostruct():
    """Ours against OpenAeroStruct, and the split of the difference by the variants (module docstring).

    The in-plane tip displacement is compared with OpenAeroStruct's of this configuration (printed
    beside ours): -0.138 m here. Issue 22's -0.031 m (with rz -4.1e-3 rad: ux / rz = 3 L / 4 at L = 10 m)
    is of a stiffer wing whose spar the issue does not give (its elastic increment 0.0082, 4.9 times
    smaller than this one's; OpenAeroStruct with t/c 0.25 instead of 0.15 gives -0.018 m)."""
    t = 0.05
    o, o_rigid, o_t = oas(t), oas(t, stiff=1e6), oas(t * 1.001)
    inc_o, d_o = o["CL"] - o_rigid["CL"], (o_t["CL"] - o["CL"]) / (1e-3 * t)

    def run(variant=(), boxes=(NX, NY)):
        u, u_t = (ours(o["radius"], tt, variant=variant, boxes=boxes, **KJ) for tt in (t, t * 1.001))
        u_rigid = ours(o["radius"], t, rigid=True, variant=variant, boxes=boxes, **KJ)
        return (u_rigid["CL"], u["CL"] - u_rigid["CL"], (u_t["CL"] - u["CL"]) / (1e-3 * t), u["tip"],
                u["tip_rotation"])
    rows = {"ours (theta x d)": run(),
            "+ OAS's forces (bound segments only)": run(("bound_vortex_forces",)),
            "+ OAS's load transfer (deformed arms)": run(("bound_vortex_forces", "deformed_moment_arms")),
            "+ OAS's rotations (sum_a (R_a - I) d)": run(("oas_rotations", "bound_vortex_forces",
                                                          "deformed_moment_arms")),
            "ours with exact rotations": run(("exact_rotations",))}
    coarse = run(boxes=(NX // 2, NY // 2))
    print(f"\nOpenAeroStruct: rigid CL {o_rigid['CL']:.6f}, elastic increment {inc_o:.6f}, dCL/dt {d_o:.5f} 1/m, "
          f"tip u {o['tip'][:3]} m, rotation {o['tip'][3:]} rad")
    print(f"{'':42s} {'rigid CL':>9s} {'increment':>10s} {'vs OAS':>8s} {'dCL/dt':>9s} {'vs OAS':>8s} "
          f"{'tip ux':>9s} {'vs OAS':>8s} {'tip uz':>8s} {'tip ry':>9s}")
    rel = {}
    for label, (cl_r, inc, dcl, tip, rot) in rows.items():
        rel[label] = np.array([inc / inc_o - 1, dcl / d_o - 1, tip[0] / o["tip"][0] - 1])
        print(f"{label:42s} {cl_r:9.6f} {inc:10.6f} {rel[label][0]:+8.2%} {dcl:9.5f} {rel[label][1]:+8.2%} "
              f"{tip[0]:9.5f} {rel[label][2]:+8.2%} {tip[2]:8.5f} {rot[1]:+9.6f}")
    base, oas_like, exact = (rel[k] for k in ("ours (theta x d)",
                                              "+ OAS's rotations (sum_a (R_a - I) d)", "ours with exact rotations"))
    ours_tip = rows["ours (theta x d)"][3][0]
    disc = np.abs(np.array(coarse[1:3]) / np.array(rows["ours (theta x d)"][1:3]) - 1)
    print(f"in-plane tip displacement: ours {ours_tip:.5f} m, OpenAeroStruct {o['tip'][0]:.5f} m; "
          f"{NX // 2} x {NY // 2} boxes against {NX} x {NY}: increment {disc[0]:+.2%}, dCL/dt {disc[1]:+.2%}")
    # the lattices match on the rigid wing (the same rings, Kutta-Joukowski forces, free-stream wake):
    # 0.1 % covers the trailing-edge treatment of the last ring (OpenAeroStruct's wake starts at its
    # mesh's trailing edge, as ours) and the 1e-12 solver tolerances many times over
    assert abs(rows["ours (theta x d)"][0] / o_rigid["CL"] - 1) < 1e-3
    # the bound on the in-plane tip displacement (against OpenAeroStruct's of this wing)
    assert abs(ours_tip / o["tip"][0] - 1) < 0.05, (ours_tip, o["tip"][0])
    # the split: OpenAeroStruct's forces, load transfer and rotations, in ours, remove more than half of
    # each difference (measured 1.8 % -> 0.50 %, 2.5 % -> 0.61 %, 1.1 % -> 0.08 %) ...
    assert np.all(np.abs(oas_like) < 0.5 * np.abs(base)), (base, oas_like)
    # ... and what remains is below the size of our own discretisation error at 8 x 40 (its change from
    # 4 x 20, measured 1.8 % and 2.4 %), the scale at which the two codes' remaining differences in
    # discretisation details (where a force acts and how it is lumped to the nodes) move the increment
    assert np.all(np.abs(oas_like[:2]) < disc), (oas_like, disc)
    # exact rotations are neither model's kinematics: they move the increment and d CL / d t by far more
    # than the models differ (measured 9 and 12 times the difference)
    assert np.all(np.abs(exact[:2]) > 5 * np.abs(base[:2])), (exact, base)
