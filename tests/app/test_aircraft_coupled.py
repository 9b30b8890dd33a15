"""``aeroelastic static --coupled``: the shipped restrained kinked ATR 72 (version 2: two wing sections on
one chain, a fold spring, an aileron) through the coupled groups equals the trim kernel on the same
model, and a model the coupled point does not run is refused by name.

The kernel at (ANGLEA = sin a, q cos a), its displacements and forces divided by cos a: the exact
counterpart of the coupled point at (a, q) on flat surfaces (tests/coupling/test_branched_coupling.py)."""
import json
from dataclasses import replace

import numpy as np
import pytest

from aeroelastic_components.app.aircraft_analysis import trim_model
from aeroelastic_components.app.aircraft_coupled import run_aircraft_coupled
from aeroelastic_components.app.cli import main
from aeroelastic_components.app.model_file import ModelFileError, load_model
from aeroelastic_components.structures.frame_graph import Constraint, FrameGraph

MODEL = "problems/models/atr72_kinked.toml"


@pytest.fixture(scope="module")
def kinked():
    return load_model(MODEL)


def test_coupled_kinked_atr72_equals_the_kernel(kinked, tmp_path, capsys):
    out = tmp_path / "coupled.json"
    assert main(["static", MODEL, "--coupled", "--json", str(out)]) == 0
    assert "coupled groups" in capsys.readouterr().out
    r = json.loads(out.read_text())
    trim = trim_model(kinked)
    a = np.radians(r["alpha_deg"])
    fixed = {v: 0.0 for v in trim.variables} | {"ANGLEA": np.sin(a)}
    res = trim.solve(kinked.trim.q * np.cos(a), fixed)
    lift_k = res.resultants["aero"][:3] @ np.array([-np.sin(a), 0.0, np.cos(a)]) / np.cos(a)
    u_k = res.u.reshape(-1, 6) / np.cos(a)
    u_c = np.array([r["displacements"][str(g)] for g in kinked.graph.node_ids])
    # the same linear equations solved in two orders: round-off (measured on this 602-element, 800-box
    # model: lift 4e-14, CM 1e-12, hinge moment 7e-14, displacements 1e-11 of the largest); 1e-10 is the
    # issue's bound, far below any modelling difference (the alpha linearisation alone: 4e-3 in lift)
    assert r["lift"] == pytest.approx(lift_k, rel=1e-10)
    assert r["CM"] == pytest.approx(res.coefficients["CMY"], rel=1e-10)
    assert r["hinge_moments"]["AILERON"] == pytest.approx(res.hinge_moments["AILERON"] / np.cos(a), rel=1e-10)
    assert np.max(np.abs(u_c - u_k)) <= 1e-10 * np.max(np.abs(u_k))


def test_coupled_refuses_a_free_flying_model(kinked):
    g = kinked.graph
    free = FrameGraph(g.node_ids, g.x, g.chains, springs=g.springs, masses=g.masses,
                      spcs=[Constraint(g.node_ids[0], "1246")], suport=[Constraint(g.node_ids[0], "35")])
    with pytest.raises(ModelFileError, match="suport: a free-flying model"):
        run_aircraft_coupled(replace(kinked, graph=free))
    with pytest.raises(ModelFileError, match=r"trim.fixed: \['PITCH'\] must be 0"):
        run_aircraft_coupled(replace(kinked, trim=replace(kinked.trim, fixed=kinked.trim.fixed + (("PITCH", 0.1),))))
