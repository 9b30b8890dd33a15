"""International Standard Atmosphere (ICAO Doc 7488, ISO 2533) up to 20 km, and the
dynamic pressure q = 0.5 gamma p M^2 of the reference paper's eq. (19)-(21).

Plain numpy and complex-safe, so the OpenMDAO component in ``flight_conditions.py``
can check its analytic partials by complex step.
"""
import numpy as np

GAMMA = 1.4                 # ratio of specific heats of air
R_AIR = 287.05287           # J/(kg K), ISA specific gas constant
G0 = 9.80665                # m/s^2
T0 = 288.15                 # K, sea-level temperature
P0 = 101325.0               # Pa, sea-level pressure
LAPSE = 0.0065              # K/m, troposphere lapse rate
H_TROPOPAUSE = 11000.0      # m
H_MAX = 20000.0             # m, geometric; the isothermal layer reaches 20 km geopotential
R_EARTH = 6356766.0         # m, effective Earth radius of the geopotential altitude (US Std 1976)
T11 = T0 - LAPSE * H_TROPOPAUSE
P11 = P0 * (T11 / T0) ** (G0 / (R_AIR * LAPSE))


def check_altitude(altitude):
    """Raise ValueError unless every altitude lies in the covered range [0, 20000] m."""
    h = np.real(np.asarray(altitude))
    if not np.all(np.isfinite(h)) or np.any(h < 0.0) or np.any(h > H_MAX):
        raise ValueError(f"altitude must lie in [0, {H_MAX:.0f}] m (ISA troposphere and "
                         f"lower stratosphere), got {altitude!r}")


def geopotential(altitude):
    """Geopotential altitude H = r0 z / (r0 + z) (m) of a geometric altitude z (m)."""
    return R_EARTH * altitude / (R_EARTH + altitude)


def isa(altitude):
    """ISA temperature (K), pressure (Pa) and density (kg/m^3) at a geometric altitude (m).

    With the geopotential altitude h: troposphere T = T0 - L h, p = p0 (T/T0)^(g0/(R L));
    isothermal layer (h 11-20 km) p = p11 exp(-g0 (h - 11000) / (R T11)). At 7000 m this
    gives p = 41105.25 Pa, which the reference paper rounds to 41110 Pa.
    """
    check_altitude(altitude)
    h = geopotential(np.asarray(altitude))
    tropo = np.real(h) <= H_TROPOPAUSE
    T = np.where(tropo, T0 - LAPSE * h, T11 + 0.0 * h)
    p = np.where(tropo, P0 * (T / T0) ** (G0 / (R_AIR * LAPSE)),
                 P11 * np.exp(-G0 * (h - H_TROPOPAUSE) / (R_AIR * T11)))
    return T, p, p / (R_AIR * T)


def dynamic_pressure(p, mach):
    """q = 0.5 gamma p M^2 (Pa), the reference paper's eq. (19): the same as 0.5 rho V^2 with V = M a."""
    return 0.5 * GAMMA * p * mach ** 2


def speed_of_sound(T):
    """a = sqrt(gamma R T) (m/s)."""
    return np.sqrt(GAMMA * R_AIR * T)
