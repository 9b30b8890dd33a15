"""Validity flags in the app: run_static above divergence warns (summary first, valid JSON) and strict
raises; the issue's measured CLI commands and the seed's four cases."""
import json

import pytest

from tests.stability.test_validity import small  # noqa: F401 (fixture)
from aeroelastic_components.app.analysis import format_summary, run_static
from aeroelastic_components.app.cli import main
from aeroelastic_components.app.model_file import load_model
from aeroelastic_components.app.paper_cases import MODELS_DIR
from aeroelastic_components.coupling.static_model import FlightPoint
from aeroelastic_components.stability import validity

WINGBOX = MODELS_DIR / "atr72_wingbox.toml"


def test_run_static_above_divergence_warns_and_strict_raises(small):
    d, _, (q_div, _, _) = small
    model = load_model(WINGBOX)
    r = run_static(model, q=2.0 * q_div, alpha_deg=3.0, definition=d)
    assert r["converged"] and r["stable"] is False and r["q_divergence"] == pytest.approx(q_div, rel=1e-9)
    assert format_summary(r).startswith("WARNING: stable: false")
    json.dumps(r, allow_nan=False)                       # valid JSON: no inf / NaN in the flags
    with pytest.raises(validity.ValidityError, match="unstable"):
        run_static(model, q=2.0 * q_div, alpha_deg=3.0, definition=d, strict=True)
    ok = run_static(model, q=0.1 * q_div, alpha_deg=3.0, definition=d, strict=True)
    assert ok["stable"] is True and ok["small_deflection"] is True and ok["validity_reasons"] == []
    with pytest.raises(ValueError, match="strict must be True or False"):
        FlightPoint("p", alpha_deg=3.0, q=1e4, strict="yes")


def test_cli_measured_commands_and_the_seed_cases(tmp_path, capsys):
    # the two commands: unstable, divergence q in the summary and the JSON, exit code 0
    for args, q_div in ((["--q", "200000", "--cant", "45"], 128047.0), (["--q", "1000000"], 117399.0)):
        out = tmp_path / "r.json"
        assert main(["static", str(WINGBOX), *args, "--json", str(out)]) == 0
        text = capsys.readouterr().out
        r = json.loads(out.read_text())
        assert text.startswith("WARNING: stable: false") and r["stable"] is False
        # the --divergence figure of the same design (ARPACK tol 1e-10; printed to 6 digits)
        assert r["q_divergence"] == pytest.approx(q_div, rel=1e-5)
        assert main(["static", str(WINGBOX), *args, "--strict"]) == 2
        capsys.readouterr()
    # the seed's four flight cases (section 9) on the wing-box model: stable, small deflection
    for alpha, q in ((3.0, 11348.4), (3.0, 4604.32), (8.0, 11348.4), (8.0, 4604.32)):
        r = run_static(load_model(WINGBOX), alpha_deg=alpha, q=q, strict=True)
        assert r["stable"] is True and r["small_deflection"] is True
