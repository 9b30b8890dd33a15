"""Cantilever checks against beam theory (Timoshenko end loads are exact for any element count)."""
import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.structures import AL2024, BeamModel
from tests.structures.structures_testlib import SEC, straight_beam, tip_load, uniform
from tests.tolerances import beam_solve_bound

E, G = AL2024.E, AL2024.G
L = 2.0


def assert_solved_near(model, x, sec, u, i, expected):
    """u[i] == expected to the solve's round-off, the first-order bound |K^-1||dK||u|_i
    (tests/tolerances.py): the elements are exact for end loads, the closed form's few flops are far
    below it."""
    assert_near_equal(u[i], expected, beam_solve_bound(model, x, sec, u)[i] / abs(expected))


@pytest.mark.parametrize("n", [1, 2, 7, 40])
def test_tip_loads_exact_any_element_count(n):
    """Beam along global x with v = +y: element axes = global axes, so the formulas read directly.

    Plane 1 (y, I1, As1):  v = P L^3/(3 E I1) + P L/(G As1),  theta_z = P L^2/(2 E I1)
    Plane 2 (z, I2, As2):  w = P L^3/(3 E I2) + P L/(G As2),  theta_y = -P L^2/(2 E I2)
    Axial u = P L/(E A); torsion theta_x = T L/(G J).
    """
    lay, x = straight_beam(n, L, axis=(1, 0, 0))
    model = BeamModel(lay, AL2024, orientation=(0, 1, 0))
    sec = uniform(lay)
    P, T = 1.0e3, 250.0
    tip = 6 * n
    u = model.solve(x, sec, tip_load(lay, [0, P, 0, 0, 0, 0]))
    assert_solved_near(model, x, sec, u, tip + 1,
                       P * L ** 3 / (3 * E * SEC["I1"]) + P * L / (G * SEC["shear_area_1"]))
    assert_solved_near(model, x, sec, u, tip + 5, P * L ** 2 / (2 * E * SEC["I1"]))
    u = model.solve(x, sec, tip_load(lay, [0, 0, P, 0, 0, 0]))
    assert_solved_near(model, x, sec, u, tip + 2,
                       P * L ** 3 / (3 * E * SEC["I2"]) + P * L / (G * SEC["shear_area_2"]))
    assert_solved_near(model, x, sec, u, tip + 4, -P * L ** 2 / (2 * E * SEC["I2"]))
    u = model.solve(x, sec, tip_load(lay, [P, 0, 0, 0, 0, 0]))
    assert_solved_near(model, x, sec, u, tip, P * L / (E * SEC["A"]))
    u = model.solve(x, sec, tip_load(lay, [0, 0, 0, T, 0, 0]))
    assert_solved_near(model, x, sec, u, tip + 3, T * L / (G * SEC["J"]))
    # tip moment in plane 2: w = M L^2/(2EI2) with M about -y, theta_y = M L/(E I2)
    u = model.solve(x, sec, tip_load(lay, [0, 0, 0, 0, T, 0]))
    assert_solved_near(model, x, sec, u, tip + 4, T * L / (E * SEC["I2"]))
    assert_solved_near(model, x, sec, u, tip + 2, -T * L ** 2 / (2 * E * SEC["I2"]))


def test_euler_limit_infinite_shear_area():
    """shear_area = inf gives exactly P L^3/(3EI) (no shear term), and large finite As converges to it."""
    lay, x = straight_beam(5, L, axis=(1, 0, 0))
    model = BeamModel(lay, AL2024, orientation=(0, 1, 0))
    f = tip_load(lay, [0, 0, 1e3, 0, 0, 0])
    euler = 1e3 * L ** 3 / (3 * E * SEC["I2"])
    u_inf = model.solve(x, uniform(lay, shear_area_1=np.inf, shear_area_2=np.inf), f)
    assert_solved_near(model, x, uniform(lay, shear_area_1=np.inf, shear_area_2=np.inf), u_inf, -4, euler)
    u_big = model.solve(x, uniform(lay, shear_area_1=1e6, shear_area_2=1e6), f)
    assert_solved_near(model, x, uniform(lay, shear_area_1=1e6, shear_area_2=1e6), u_big, -4, euler + 1e3 * L / (G * 1e6))


def test_wing_axes_flapwise_is_plane_2():
    """Default v = +x for a wing along +y: element z = y x x = -z global; a global +z tip force bends plane 2 (I2)."""
    lay, x = straight_beam(3, L)
    model = BeamModel(lay, AL2024)
    u = model.solve(x, uniform(lay), tip_load(lay, [0, 0, 1e3, 0, 0, 0]))
    assert_solved_near(model, x, uniform(lay), u, -4,
                       1e3 * L ** 3 / (3 * E * SEC["I2"]) + 1e3 * L / (G * SEC["shear_area_2"]))
    assert_solved_near(model, x, uniform(lay), u, -3, 1e3 * L ** 2 / (2 * E * SEC["I2"]))   # rotation about +x (tip up)


def test_distributed_load_convergence(capsys):
    """Uniform w with lumped nodal loads (w L/n, half at the tip) -> wL^4/(8EI); the error falls as h^2."""
    w = 500.0
    exact = w * L ** 4 / (8 * E * SEC["I2"])
    errors = []
    ns = [2, 4, 8, 16, 32]
    for n in ns:
        lay, x = straight_beam(n, L, axis=(1, 0, 0))
        model = BeamModel(lay, AL2024, orientation=(0, 1, 0))
        f = np.zeros(lay.n_dof)
        f[2::6] = w * L / n
        f[2] = 0.0
        f[-4] = 0.5 * w * L / n
        u = model.solve(x, uniform(lay, shear_area_1=np.inf, shear_area_2=np.inf), f)
        errors.append(abs(u[-4] - exact) / exact)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    with capsys.disabled():
        print("\ndistributed load, tip deflection vs wL^4/8EI:")
        for n, e in zip(ns, errors):
            print(f"  n = {n:3d}  rel. error = {e:.3e}")
        print("  observed convergence order:", np.round(orders, 3))
    assert np.all(np.abs(orders - 2.0) < 0.1)
    assert errors[-1] < 1e-3


def test_unsymmetric_bending_I12():
    """I12 != 0 (Euler): tip load Fz along element z deflects out of the load plane.

    Energy with C = D^-1, D = E[[I2, -I12], [-I12, I1]] (unsymmetric bending, Megson ch. 16):
        w_tip = Fz L^3 I1 / (3 E (I1 I2 - I12^2)),  v_tip = -Fz L^3 I12 / (3 E (I1 I2 - I12^2))
    so the deflection direction satisfies v/w = -I12/I1 (not along the load).
    """
    I1, I2, I12 = 4e-5, 1.2e-5, 0.6e-5
    lay, x = straight_beam(4, L, axis=(1, 0, 0))
    model = BeamModel(lay, AL2024, orientation=(0, 1, 0))
    sec = uniform(lay, I1=I1, I2=I2, I12=I12, shear_area_1=np.inf, shear_area_2=np.inf)
    Fz = 1e3
    u = model.solve(x, sec, tip_load(lay, [0, 0, Fz, 0, 0, 0]))
    det = I1 * I2 - I12 ** 2
    assert_solved_near(model, x, sec, u, -4, Fz * L ** 3 * I1 / (3 * E * det))
    assert_solved_near(model, x, sec, u, -5, -Fz * L ** 3 * I12 / (3 * E * det))
    du = beam_solve_bound(model, x, sec, u)      # a ratio: the two components' relative bounds add
    assert_near_equal(u[-5] / u[-4], -I12 / I1, du[-5] / abs(u[-5]) + du[-4] / abs(u[-4]))
