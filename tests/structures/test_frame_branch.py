"""Branched frame (wing with a kinked outer part, a tail boom and a fin) vs the closed-form tree solution."""
import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.structures import AL2024
from aeroelastic_components.structures.frame_graph import Constraint, FrameGraph
from aeroelastic_components.structures.frame_model import FrameModel
from tests.structures.frame_testlib import (STEEL, T_LOADS, T_POINTS, T_WING, chains_from_segments,
                                            frame_solve_bound, gamma, reaction_tolerance, t_segments,
                                            tree_closed_form)
from tests.tolerances import rel_tol

WING, POINTS, LOADS = T_WING, T_POINTS, T_LOADS
# the T frame with a steel boom (several materials in one frame)
SEGMENTS = t_segments(AL2024, STEEL)


def build(n_el):
    ids, x, chains, pid, _ = chains_from_segments(POINTS, SEGMENTS, n_el)
    graph = FrameGraph(ids, x, chains, spcs=[Constraint(pid["root"], "123456")])
    model = FrameModel(graph)
    f = np.zeros(graph.n_dof)
    for name, (F, M) in LOADS.items():
        d = graph.dof(pid[name], 0)
        f[d:d + 6] = np.concatenate([F, M])
    return graph, model, f, pid


@pytest.mark.parametrize("n_el", [1, 5])
def test_branched_frame_against_closed_form(n_el):
    graph, model, f, pid = build(n_el)
    q = model.solve_q(f)
    u = model.T @ q
    exact = tree_closed_form(POINTS, SEGMENTS, LOADS, "root")
    # the elements are nodally exact for end loads, so only round-off: the solve's bound |K^-1||dK||u|
    # (tests/tolerances.py via frame_solve_bound) plus the closed form's few dozen flops (gamma_50)
    du = frame_solve_bound(model, q)
    for name in ("J", "tip", "boom", "fin"):
        ut, tt = exact[name]
        i = graph.index(pid[name])
        assert_near_equal(u[6 * i:6 * i + 3], ut, rel_tol(du[6 * i:6 * i + 3], ut) + gamma(50))
        assert_near_equal(u[6 * i + 3:6 * i + 6], tt, rel_tol(du[6 * i + 3:6 * i + 6], tt) + gamma(50))


def test_branched_frame_root_reaction_and_root_loads_are_the_applied_resultant():
    """Statics: the clamp reaction balances every applied load (about the root); the root element carries it."""
    graph, model, f, pid = build(3)
    u = model.solve(f)
    R = model.reaction_resultant(u, f, np.zeros(3))
    F = sum(L[0] for L in LOADS.values())
    M = sum(L[1] + np.cross(np.asarray(POINTS[n]), L[0]) for n, L in LOADS.items())
    # the solve's backward error carried to the clamp by statics (frame_testlib.reaction_tolerance)
    tol_F, tol_M = reaction_tolerance(model, u, F, M, np.zeros(3))
    assert np.linalg.norm(R[:3] + F) <= tol_F
    assert np.linalg.norm(R[3:] + M) <= tol_M
    # the root element's internal resultants at its end A (the part beyond acting on the root side,
    # element axes; BeamModel.element_loads' sign) are the applied resultant about the root
    name = model.graph.chains[0].name
    Lam = model.element_sets[name].Lam[0]
    S = model.chain_internal_loads(u, name)[0, 0]
    assert np.linalg.norm(S[:3] - Lam @ F) <= tol_F
    assert np.linalg.norm(S[3:] - Lam @ M) <= tol_M
