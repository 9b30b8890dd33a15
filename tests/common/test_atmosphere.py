"""ISA and dynamic pressure against the seed's eq. (19)-(21), Table 4 and the ISA tables."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from aeroelastic_components.common import atmosphere as atm
from aeroelastic_components.common.flight_conditions import FlightConditions
from tests.tolerances import gamma


def test_seed_dynamic_pressures():
    # seed eq. (20): 0.5 * 1.4 * 101325 * 0.4^2 = 11348.4 Pa
    T, p, rho = atm.isa(0.0)
    assert_near_equal(atm.dynamic_pressure(p, 0.4), 11348.4, 1e-6)
    assert_near_equal(rho, 1.225, 1e-4)
    # seed eq. (21) uses p = 41110 Pa at 7000 m: exact with that pressure ...
    # q = gamma p M^2 / 2: 3 roundings, and 4604.32 itself rounded: gamma_4
    assert_near_equal(atm.dynamic_pressure(41110.0, 0.4), 4604.32, gamma(4))
    # ... and ISA gives 41105.25 Pa at 7000 m, which the seed rounds to 4 significant figures
    # (41110 Pa): q agrees to 1.2e-4 relative, so test at 2e-4
    T, p, rho = atm.isa(7000.0)
    assert_near_equal(p, 41105.25, 1e-6)       # US Std 1976 table at 7 km: 4.1105E+04 Pa
    assert_near_equal(atm.dynamic_pressure(p, 0.4), 4604.32, 2e-4)
    assert_near_equal(rho, 0.59, 2e-3)          # Table 4: 0.59 kg/m^3 at 7000 m


def test_isa_table_values():
    # US Standard Atmosphere 1976 tables, geometric altitude: 11 km 216.774 K 22700 Pa; 20 km 216.65 K 5529.3 Pa
    T, p, rho = atm.isa(np.array([11000.0, 20000.0]))
    assert_near_equal(T, [216.774, 216.65], 1e-5)
    assert_near_equal(p, [22700.0, 5529.3], 2e-4)


@pytest.mark.parametrize("h", [-1.0, 20001.0, np.nan])
def test_altitude_out_of_range(h):
    with pytest.raises(ValueError, match="altitude"):
        atm.isa(h)


@pytest.mark.parametrize("h", [3000.0, 15000.0])
def test_flight_conditions_partials(h):
    prob = om.Problem()
    prob.model.add_subsystem("fc", FlightConditions(), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("altitude", h)
    prob.set_val("mach", 0.4)
    prob.run_model()
    # the same 4 roundings and a sqrt on each side: gamma_5 a side
    assert_near_equal(prob.get_val("v"), 0.4 * np.sqrt(1.4 * atm.R_AIR * prob.get_val("T")), 2 * gamma(5))
    # complex step: no cancellation; the analytic partials of the standard atmosphere (exp, pow):
    # ~20 roundings of O(1) relative terms, gamma_20 ~ 2e-15; 1e-10 far below a wrong term, kept
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-10)


def test_flight_conditions_rejects_supersonic():
    prob = om.Problem()
    prob.model.add_subsystem("fc", FlightConditions(), promotes=["*"])
    prob.setup()
    prob.set_val("mach", 1.2)
    with pytest.raises(Exception, match="mach"):
        prob.run_model()
