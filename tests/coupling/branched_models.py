"""A branched restrained aircraft for the coupled groups' tests: a fuselage stick clamped at the wing-root
grid, a kinked wing (two lattice sections on one beam chain) with a flat folding tip on a spring, a stub
up to a horizontal tail hung on a pitch spring. All lifting surfaces flat (normals +z), so the coupled
normalwash -V(alpha) . (n + dn) is cos(alpha) times the kernel's at ANGLEA = tan(alpha): the linear
answers agree at ANGLEA = sin(alpha) (module docstring of test_branched_coupling)."""
import numpy as np

from aeroelastic_components.common.layout import AeroLayout, AeroSurface
from aeroelastic_components.stability.free_flying_trim import AeroReference, Spline, StaticTrimModel
from aeroelastic_components.structures.frame_graph import BeamChain, Constraint, FrameGraph, JointSpring, RigidLink
from aeroelastic_components.structures.frame_layout import frame_layout
from aeroelastic_components.structures.frame_model import FrameModel
from aeroelastic_components.structures.material import Material

ALU = Material(E=7.0e10, G=2.7e10, nu=0.3, rho=2700.0, yield_stress=3.0e8, name="aluminium")
FUS = dict(A=0.05, I1=0.02, I2=0.02, I12=0.0, J=0.04, shear_area_1=0.02, shear_area_2=0.02)
WING = dict(A=0.02, I1=2.0e-3, I2=1.0e-4, I12=0.0, J=2.0e-4, shear_area_1=0.01, shear_area_2=0.008)
TIP = dict(A=0.01, I1=5.0e-4, I2=3.0e-5, I12=0.0, J=5.0e-5, shear_area_1=0.005, shear_area_2=0.004)
TAIL = dict(A=0.01, I1=1.0e-3, I2=1.0e-4, I12=0.0, J=1.0e-4, shear_area_1=0.005, shear_area_2=0.004)
FUSELAGE_X = (0.0, 3.0, 6.0, 9.0, 11.2, 14.0, 17.0, 20.8, 24.0)
# lattice sections: root LE, tip LE, root chord, tip chord, chordwise boxes, spanwise boxes
SURFACES = {"wing_inner": ((10.0, 0.0, 0.0), (10.5, 3.0, 0.0), 3.0, 3.0, 3, 3),
            "wing_outer": ((10.5, 3.0, 0.0), (12.0, 10.0, 0.0), 3.0, 2.0, 3, 5),
            "tip": ((12.0, 10.0, 0.0), (12.3, 11.5, 0.0), 2.0, 1.2, 3, 2),
            "tail": ((20.0, 0.0, 0.8), (21.0, 4.0, 0.8), 2.0, 1.2, 2, 4)}
SPLINES = {"wing_inner": "wing", "wing_outer": "wing", "tip": "tip", "tail": "tail"}
REFERENCE = AeroReference(chord=3.0, span=23.0, area=26.5, point=(10.0, 0.0, 0.0))   # half-wing area
FOLD_K, PITCH_K = 3.0e5, 4.0e6                 # N m/rad


def corner_grid(le_r, le_t, c_r, c_t, nc, ns):
    """CAERO1-like flat corner grid (nc + 1, ns + 1, 3), chordwise index first (layout.AeroLayout)."""
    s = np.linspace(0.0, 1.0, ns + 1)
    le = np.outer(1 - s, le_r) + np.outer(s, le_t)
    c = (1 - s) * c_r + s * c_t
    t = np.linspace(0.0, 1.0, nc + 1)
    return le[None, :, :] + t[:, None, None] * c[None, :, None] * np.array([1.0, 0.0, 0.0])


def axis_point(le, c, frac=0.4):
    return np.asarray(le, dtype=float) + np.array([frac * c, 0.0, 0.0])


def aircraft(n_el=1, scale=1.0, tail_mount="spring"):
    """(FrameGraph, AeroLayout, x_aero0): scale multiplies E and G (a softer or stiffer frame);
    n_el: elements per wing panel / tail (the fuselage: one per station gap); tail_mount 'spring' (a stub
    chain up from the fuselage, the tail on a pitch spring at its top) or 'link' (the tail's root grid
    on an RBE2-like rigid link from the fuselage grid below it, 0.8 m arm, no stub)."""
    mat = Material(E=ALU.E * scale, G=ALU.G * scale, nu=ALU.nu, rho=ALU.rho, yield_stress=ALU.yield_stress,
                   name="scaled")
    ids, xs = [], []

    def grid(x):
        ids.append(100 + len(ids))
        xs.append(np.asarray(x, dtype=float))
        return ids[-1]

    fus = [grid((x, 0.0, 0.0)) for x in FUSELAGE_X]
    root, kink, wtip = (axis_point(*SURFACES["wing_inner"][0:3:2]), axis_point(SURFACES["wing_inner"][1], 3.0),
                        axis_point(SURFACES["wing_outer"][1], 2.0))
    assert np.allclose(root, (11.2, 0.0, 0.0))
    wing = [fus[4]] + [grid(root + (kink - root) * i / (2 * n_el)) for i in range(1, 2 * n_el + 1)]
    wing += [grid(kink + (wtip - kink) * i / (3 * n_el)) for i in range(1, 3 * n_el + 1)]
    ttip = axis_point(SURFACES["tip"][1], 1.2)
    tip = [grid(wtip)] + [grid(wtip + (ttip - wtip) * i / 2) for i in range(1, 3)]
    top = grid((20.8, 0.0, 0.8)) if tail_mount == "spring" else None
    tail_tip = axis_point(SURFACES["tail"][1], 1.2)
    tail = [grid((20.8, 0.0, 0.8))] + [grid(np.array([20.8, 0.0, 0.8]) + (tail_tip - (20.8, 0.0, 0.8)) * i / (2 * n_el))
                                        for i in range(1, 2 * n_el + 1)]
    chains = [BeamChain("fuselage", tuple(fus), FUS, mat, (0.0, 0.0, 1.0)),
              BeamChain("wing", tuple(wing), WING, mat),
              BeamChain("tip", tuple(tip), TIP, mat),
              BeamChain("tail", tuple(tail), TAIL, mat)]
    springs = [JointSpring(wing[-1], tip[0], (1.0, 0.3, 0.0), FOLD_K, "fold")]
    links = []
    if tail_mount == "spring":
        chains.insert(3, BeamChain("stub", (fus[7], top), FUS, mat))
        springs.append(JointSpring(top, tail[0], (0.0, 1.0, 0.0), PITCH_K, "tail pitch"))
    else:
        links.append(RigidLink(fus[7], (tail[0],), "123456", "tail mount"))
    spcs = [Constraint(fus[4], "123456")] + [Constraint(g, "246") for k, g in enumerate(fus) if k != 4]
    graph = FrameGraph(tuple(ids), np.array(xs), chains, rigid_links=links, springs=springs, spcs=spcs)
    al = AeroLayout([AeroSurface(n, s[4], s[5]) for n, s in SURFACES.items()])
    x_aero0 = np.concatenate([corner_grid(*s).reshape(-1, 3) for s in SURFACES.values()])
    return graph, al, x_aero0


def kernel(graph, al, x_aero0, mach):
    """The restrained StaticTrimModel of the same frame, lattice and splines (beam splines per section)."""
    splines = [Spline(n, tuple(range(al.box_slice(n).start, al.box_slice(n).stop)), graph.chain(c).nodes)
               for n, c in SPLINES.items()]
    return StaticTrimModel(FrameModel(graph), al, x_aero0, splines, mach, REFERENCE, symmetric=True)


def coupling_options(graph, al, x_aero0, hinge="fold", load_ref=None, **solver):
    """(FrameLayout, the coupling dict of StaticAeroelasticPoint) of the same model."""
    from aeroelastic_components.coupling.coupled import CouplingOptions
    fl = frame_layout(graph, SPLINES, hinge=hinge)
    return fl, dict(aero_layout=al, beam_layout=fl.layout, material=fl.material,
                    hinge_stiffness=float(fl.hinge_stiffness), load_ref=load_ref,
                    solver=CouplingOptions(coupling="linear", transfer="beam_spline", **solver),
                    symmetric=True, s_ref=REFERENCE.area, c_ref=REFERENCE.chord, x_aero0_ref=x_aero0, x_struct0_ref=fl.x_struct0, orientation=fl.orientation)
