"""``aeroelastic static --lift`` / flight.lift: a SOL 144-style trimmed analysis of a model file.

Independent check: the trimmed alpha, given back as a plain (untrimmed) analysis, reproduces the
target lift and every functional of the trimmed run.
"""
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from aeroelastic_components.app.analysis import run_static
from aeroelastic_components.app.cli import main
from aeroelastic_components.app.model_file import ModelFileError, load_model, parse_model

MODEL = """
[wing]
semi_span = 13.5
root_chord = 2.57
tip_chord = 1.53
le_sweep_deg = 1.1
chordwise_boxes = 4
spanwise_boxes = 12
[winglet]
span = 1.5
root_chord = 1.53
tip_chord = 0.72
le_sweep_deg = 26.25
cant_deg = 30.0
chordwise_boxes = 4
spanwise_boxes = 4
[structure]
elements = { wing = 24, winglet = 6 }
[flight]
mach = 0.4
q = 11348.4
alpha_deg = 4.0
lift = 150000.0
"""
KEYS = ("CL", "CDi", "hinge_moment", "failure", "max_translation", "root_bending_moment")


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    path = tmp_path_factory.mktemp("trim") / "model.toml"
    path.write_text(MODEL)
    return path


def test_trimmed_static_analysis_reaches_the_lift(model):
    m = load_model(model)
    trimmed = run_static(m)
    assert trimmed["converged"] and trimmed["trimmed"] and trimmed["trim_iterations"] <= 4
    assert_near_equal(trimmed["lift"], 150e3, 1e-8)   # TrimNewton stops below 1e-9 relative lift error
    # the trimmed alpha as an untrimmed analysis (the model without flight.lift)
    untrimmed_model = dict(m, flight=dict(m["flight"], lift=None, alpha_deg=trimmed["alpha_deg"]))
    plain = run_static(untrimmed_model)
    assert not plain["trimmed"]
    for key in KEYS + ("lift",):
        assert_near_equal(plain[key], trimmed[key], 1e-7)


def test_cli_lift_overrides_the_model(model, capsys):
    assert main(["static", str(model), "--lift", "120000"]) == 0
    out = capsys.readouterr().out
    assert "trimmed to lift 120000.0 N" in out and "trim converged" in out


def test_flight_lift_out_of_range_is_named():
    with pytest.raises(ModelFileError, match="flight.lift"):
        parse_model({"wing": {"semi_span": 10.0, "root_chord": 2.0, "tip_chord": 1.0},
                     "flight": {"q": 5000.0, "lift": 1e12}})
