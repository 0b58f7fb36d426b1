"""1976 U.S. Standard Atmosphere (ISA) written with CasADi operations.

The model covers the seven layers of the 1976 U.S. Standard Atmosphere from
-5 000 m up to 84 852 m geopotential altitude (-5 km to 86 km geometric): the
standard tabulates its first layer (-6.5 K/km) below sea level down to -5 km, and
this is the range declared valid (:data:`ALTITUDE_RANGES`, :func:`altitude_range`;
the flight condition ``H`` is checked against it). Every
operation is a CasADi operation and the layer is selected with
:func:`casadi.if_else`, so the same code works on CasADi ``SX``/``MX`` symbols
(derivatives such as ``d rho / dH`` are exact through :func:`casadi.jacobian`)
and, through a cached :class:`casadi.Function`, on plain floats and NumPy arrays.

Outside the declared range the formulas still evaluate (callers that take a
flight condition refuse such altitudes):

* below -5 000 m the first (troposphere) layer goes on with its lapse rate of
  -6.5 K/km;
* above 84 852 m the last layer (lapse rate -2.0 K/km) is extended. This is not
  part of the standard; the temperature reaches zero near 178 km geopotential,
  beyond which the results are meaningless (NaN).

Within a layer the exact closed forms of the hydrostatic equation are used::

    gradient layer (L != 0):  T = T_b + L (H - H_b),  p = p_b (T / T_b) ** (-g0 / (R L))
    isothermal layer (L = 0): T = T_b,                p = p_b exp(-g0 (H - H_b) / (R T_b))

with density ``rho = p / (R T)`` and speed of sound ``a = sqrt(gamma R T)``.
The base pressures ``p_b`` are computed once at import from the layer table and
the sea-level pressure, so they cannot disagree with the formulas above.

Examples
--------
>>> import casadi as ca
>>> from symflight.physics.atmosphere import isa, isa_numeric
>>> round(isa_numeric(0.0).density, 4)
1.225
>>> H = ca.SX.sym("H")
>>> drho_dH = ca.jacobian(isa(H).density, H)
"""

from __future__ import annotations

import functools
import math
from itertools import pairwise
from typing import NamedTuple

import casadi as ca
import numpy as np

__all__ = [
    "ALTITUDE_MODES",
    "ALTITUDE_RANGES",
    "BASE_PRESSURES",
    "EARTH_RADIUS",
    "G0",
    "GAMMA_AIR",
    "H_MIN",
    "H_TOP",
    "LAYERS",
    "M0",
    "P0",
    "RHO0",
    "R_AIR",
    "R_STAR",
    "T0",
    "AtmosphereState",
    "JSBSIM_PRESSURES",
    "JSBSIM_TEMPERATURES",
    "altitude_range",
    "density_altitude",
    "jsbsim_atmosphere",
    "geometric_to_geopotential",
    "geopotential_to_geometric",
    "isa",
    "isa_numeric",
]

#: A scalar altitude or atmospheric quantity: a float or a CasADi expression.
Expr = float | ca.SX | ca.MX | ca.DM

# ---------------------------------------------------------------------------
# Constants (U.S. Standard Atmosphere 1976)
# ---------------------------------------------------------------------------

#: Standard gravitational acceleration [m/s^2], the 1976 standard's own g0: it defines the
#: geopotential altitude and the hydrostatic pressure law, so it stays this constant
#: whatever a deck's ``environment.gravity`` (the local g of the equations of motion) is.
G0: float = 9.80665
#: Universal gas constant as used by the 1976 standard [J/(kmol K)].
R_STAR: float = 8314.32
#: Sea-level mean molar mass of air [kg/kmol].
M0: float = 28.9644
#: Specific gas constant of air, ``R_STAR / M0`` [J/(kg K)] (about 287.05307).
R_AIR: float = R_STAR / M0
#: Ratio of specific heats of air [-].
GAMMA_AIR: float = 1.4
#: Sea-level temperature [K].
T0: float = 288.15
#: Sea-level pressure [Pa].
P0: float = 101325.0
#: Sea-level density [kg/m^3] (the tabulated value; the model gives 1.2250 to 5 digits).
RHO0: float = 1.225
#: Effective Earth radius used for the geopotential conversion [m].
EARTH_RADIUS: float = 6356766.0

#: Layer table: ``(base geopotential altitude [m], base temperature [K], lapse rate [K/m])``.
LAYERS: tuple[tuple[float, float, float], ...] = (
    (0.0, 288.15, -0.0065),
    (11000.0, 216.65, 0.0),
    (20000.0, 216.65, 0.001),
    (32000.0, 228.65, 0.0028),
    (47000.0, 270.65, 0.0),
    (51000.0, 270.65, -0.0028),
    (71000.0, 214.65, -0.002),
)
#: Top of the standard (geopotential altitude [m]); the last layer is extended above it.
H_TOP: float = 84852.0

#: Bottom of the standard (geopotential altitude [m]): its first layer is tabulated from -5 km.
H_MIN: float = -5000.0

#: Accepted values of the ``altitude`` argument of :func:`isa` and :func:`isa_numeric`.
ALTITUDE_MODES: tuple[str, ...] = ("geopotential", "geometric")

#: The valid altitude range [m] in each altitude mode: where the 1976 standard defines the
#: atmosphere, -5 000 m ... 84 852 m geopotential, and in geometric altitude the standard's
#: own figures -5 km ... 86 km (3.9 m below and 0.05 m above the geopotential ends, on the
#: same layer formulas).
ALTITUDE_RANGES: dict[str, tuple[float, float]] = {
    "geopotential": (H_MIN, H_TOP),
    "geometric": (-5000.0, 86000.0),
}


def _layer_temperature(h: Expr, h_b: float, t_b: float, lapse: float) -> Expr:
    """Temperature within one layer (linear in geopotential altitude)."""
    if lapse == 0.0:  # decided on the table constant, never on ``h``
        return t_b + 0.0 * h
    return t_b + lapse * (h - h_b)


def _layer_pressure(
    h: Expr, temperature: Expr, h_b: float, t_b: float, lapse: float, p_b: float
) -> Expr:
    """Pressure within one layer from the exact hydrostatic closed form."""
    if lapse == 0.0:  # decided on the table constant, never on ``h``
        return p_b * ca.exp(-G0 * (h - h_b) / (R_AIR * t_b))
    return p_b * (temperature / t_b) ** (-G0 / (R_AIR * lapse))


def _compute_base_pressures() -> tuple[float, ...]:
    """Integrate the layer table upwards from ``P0`` with the closed forms."""
    pressures = [P0]
    for (h_b, t_b, lapse), (h_next, _, _) in pairwise(LAYERS):
        if lapse == 0.0:
            p_next = pressures[-1] * math.exp(-G0 * (h_next - h_b) / (R_AIR * t_b))
        else:
            t_next = t_b + lapse * (h_next - h_b)
            p_next = pressures[-1] * (t_next / t_b) ** (-G0 / (R_AIR * lapse))
        pressures.append(p_next)
    return tuple(pressures)


def _check_layer_table() -> None:
    """Check that base temperatures are continuous and altitudes increase."""
    for (h_b, t_b, lapse), (h_next, t_next, _) in pairwise(LAYERS):
        if not h_next > h_b:
            raise AssertionError("layer base altitudes must increase")
        if not math.isclose(t_b + lapse * (h_next - h_b), t_next, rel_tol=0.0, abs_tol=1e-9):
            raise AssertionError(f"temperature discontinuity at {h_next} m")


_check_layer_table()

#: Base pressure of each layer in :data:`LAYERS` [Pa], computed at import.
BASE_PRESSURES: tuple[float, ...] = _compute_base_pressures()


class AtmosphereState(NamedTuple):
    """Atmospheric state at one altitude.

    Attributes
    ----------
    temperature : float or casadi.SX or casadi.MX or casadi.DM or numpy.ndarray
        Static temperature [K].
    pressure : float or casadi.SX or casadi.MX or casadi.DM or numpy.ndarray
        Static pressure [Pa].
    density : float or casadi.SX or casadi.MX or casadi.DM or numpy.ndarray
        Density [kg/m^3].
    speed_of_sound : float or casadi.SX or casadi.MX or casadi.DM or numpy.ndarray
        Speed of sound [m/s].
    """

    temperature: Expr | np.ndarray
    pressure: Expr | np.ndarray
    density: Expr | np.ndarray
    speed_of_sound: Expr | np.ndarray


def geometric_to_geopotential(z: Expr) -> Expr:
    """Convert geometric altitude to geopotential altitude.

    Parameters
    ----------
    z : float or numpy.ndarray or casadi.SX or casadi.MX or casadi.DM
        Geometric altitude above mean sea level [m].

    Returns
    -------
    float or numpy.ndarray or casadi.SX or casadi.MX or casadi.DM
        Geopotential altitude ``H = r0 z / (r0 + z)`` [m] with
        ``r0 =`` :data:`EARTH_RADIUS`; same type as `z`.
    """
    return EARTH_RADIUS * z / (EARTH_RADIUS + z)


def geopotential_to_geometric(h: Expr) -> Expr:
    """Convert geopotential altitude to geometric altitude.

    Parameters
    ----------
    h : float or numpy.ndarray or casadi.SX or casadi.MX or casadi.DM
        Geopotential altitude [m].

    Returns
    -------
    float or numpy.ndarray or casadi.SX or casadi.MX or casadi.DM
        Geometric altitude ``z = r0 H / (r0 - H)`` [m] with
        ``r0 =`` :data:`EARTH_RADIUS`; same type as `h`. Inverse of
        :func:`geometric_to_geopotential`.
    """
    return EARTH_RADIUS * h / (EARTH_RADIUS - h)


def altitude_range(altitude: str = "geopotential") -> tuple[float, float]:
    """The valid altitude range ``(lowest, highest)`` [m] of the model (:data:`ALTITUDE_RANGES`).

    Parameters
    ----------
    altitude : {"geopotential", "geometric"}, optional
        Kind of altitude. Default ``"geopotential"``.

    Raises
    ------
    ValueError
        If `altitude` is not one of :data:`ALTITUDE_MODES`.
    """
    _check_altitude_mode(altitude)
    return ALTITUDE_RANGES[altitude]


def _check_altitude_mode(altitude: object) -> None:
    if not isinstance(altitude, str) or altitude not in ALTITUDE_MODES:
        allowed = ", ".join(repr(m) for m in ALTITUDE_MODES)
        raise ValueError(f"altitude must be one of {allowed}; got {altitude!r}")


def _isa_expr(h: Expr) -> AtmosphereState:
    """Evaluate the model on a CasADi expression of geopotential altitude."""
    temperature = None
    pressure = None
    # Build the nested selection from the top layer downwards:
    #   if H < H_1: layer 0 elif H < H_2: layer 1 ... else: last layer.
    # Layer 0 therefore also covers H < 0 and the last layer H > H_TOP.
    for i in reversed(range(len(LAYERS))):
        h_b, t_b, lapse = LAYERS[i]
        t_i = _layer_temperature(h, h_b, t_b, lapse)
        p_i = _layer_pressure(h, t_i, h_b, t_b, lapse, BASE_PRESSURES[i])
        if temperature is None:
            temperature, pressure = t_i, p_i
        else:
            upper_base = LAYERS[i + 1][0]
            temperature = ca.if_else(h < upper_base, t_i, temperature)
            pressure = ca.if_else(h < upper_base, p_i, pressure)
    density = pressure / (R_AIR * temperature)
    speed_of_sound = ca.sqrt(GAMMA_AIR * R_AIR * temperature)
    return AtmosphereState(temperature, pressure, density, speed_of_sound)


def isa(h: Expr, altitude: str = "geopotential") -> AtmosphereState:
    """International Standard Atmosphere (U.S. Standard Atmosphere 1976).

    Parameters
    ----------
    h : float or casadi.SX or casadi.MX or casadi.DM
        Altitude above mean sea level [m]. A CasADi expression (scalar, or a
        matrix evaluated element-wise) gives CasADi expressions whose
        derivatives with respect to `h` are exact. A float, int or NumPy array
        is evaluated numerically through :func:`isa_numeric`.
    altitude : {"geopotential", "geometric"}, optional
        Kind of altitude `h` is. ``"geometric"`` altitudes are converted with
        :func:`geometric_to_geopotential` first. Default ``"geopotential"``.

    Returns
    -------
    AtmosphereState
        ``(temperature [K], pressure [Pa], density [kg/m^3], speed_of_sound [m/s])``,
        of the same kind as `h` (CasADi expressions, or floats / NumPy arrays).

    Raises
    ------
    ValueError
        If `altitude` is not one of :data:`ALTITUDE_MODES`.

    Notes
    -----
    The layer is selected with :func:`casadi.if_else`; a layer boundary belongs
    to the layer above it. The first layer holds below 0 m (the standard's
    -5 km to 0 m and, outside the declared range, further down), and above
    84 852 m geopotential the last layer (-2.0 K/km) is extended, which is
    usable until the temperature approaches zero (about 178 km geopotential).
    :func:`altitude_range` gives the declared valid range.
    """
    _check_altitude_mode(altitude)
    if not isinstance(h, (ca.SX, ca.MX, ca.DM)):
        return isa_numeric(h, altitude)
    if altitude == "geometric":
        h = geometric_to_geopotential(h)
    return _isa_expr(h)


@functools.cache
def _isa_function(altitude: str) -> ca.Function:
    """Build (once per altitude mode) a scalar CasADi Function of the model."""
    h = ca.SX.sym("h")
    state = isa(h, altitude)
    return ca.Function(
        f"isa_{altitude}",
        [h],
        list(state),
        ["h"],
        list(AtmosphereState._fields),
    )


def isa_numeric(h: float | np.ndarray, altitude: str = "geopotential") -> AtmosphereState:
    """Numerical International Standard Atmosphere.

    Evaluates the same model as :func:`isa` through a cached
    :class:`casadi.Function` (one per altitude mode).

    Parameters
    ----------
    h : float or array_like
        Altitude above mean sea level [m].
    altitude : {"geopotential", "geometric"}, optional
        Kind of altitude `h` is. Default ``"geopotential"``.

    Returns
    -------
    AtmosphereState
        ``(temperature [K], pressure [Pa], density [kg/m^3], speed_of_sound [m/s])``
        as Python floats if `h` is a scalar, else as NumPy arrays of the shape
        of `h`.

    Raises
    ------
    ValueError
        If `altitude` is not one of :data:`ALTITUDE_MODES`.
    """
    _check_altitude_mode(altitude)
    if isinstance(h, ca.DM):
        h = h.full()
    h_arr = np.asarray(h, dtype=float)
    function = _isa_function(altitude)
    if h_arr.ndim == 0:
        values = function(float(h_arr))
        return AtmosphereState(*(float(v) for v in values))
    if h_arr.size == 0:
        return AtmosphereState(*(np.empty(h_arr.shape) for _ in AtmosphereState._fields))
    mapped = function.map(h_arr.size)
    values = mapped(ca.DM(h_arr.reshape(1, -1)))
    return AtmosphereState(*(np.asarray(v.full()).reshape(h_arr.shape) for v in values))


# --------------------------------------------------------------------------- the book's
#: Stevens & Lewis's atmosphere (their subroutine ADC, US units): ρ₀ slug/ft³, T₀ °R
_SL_RHO0, _SL_T0, _SL_T_STRATO, _SL_H_TROPO = 2.377e-3, 519.0, 390.0, 35000.0
_FT, _SLUG_FT3, _PSF = 0.3048, 515.3788183931962, 4.4482216152605 / 0.3048**2


def stevens_lewis(h: Expr) -> AtmosphereState:
    """The simple atmosphere of Stevens & Lewis's F-16 code (subroutine ADC), in SI.

    T = 519·(1 − 0.703e-5 h) °R (390 °R from 35 000 ft), ρ = 2.377e-3·(1 − 0.703e-5 h)^4.14
    slug/ft³, a = √(1.4·1716.3·T) ft/s, p = 1715·ρ·T lbf/ft², h in ft: what the book's
    printed checks were computed with (the 1976 standard differs by 4e-5 in density at
    sea level and about 1e-3 at 10 000 ft).  CasADi operations, so ∂ρ/∂H is exact.
    """
    h_ft = h / _FT
    tfac = 1.0 - 0.703e-5 * h_ft
    T = ca.if_else(h_ft >= _SL_H_TROPO, _SL_T_STRATO, _SL_T0 * tfac)
    rho = _SL_RHO0 * tfac**4.14
    return AtmosphereState(
        T * (5.0 / 9.0),
        1715.0 * rho * T * _PSF,
        rho * _SLUG_FT3,
        ca.sqrt(1.4 * 1716.3 * T) * _FT,
    )


# --------------------------------------------------------------------------- JSBSim's
#: JSBSim 1.3.3's constants (FGJSBBase, FGAtmosphere, FGStandardAtmosphere), in its own
#: English units: ft per m, slug per kg, R* (ft lbf/(R mol)), M_air (slug/mol), g0 (ft/s²),
#: R_dry = R*/M_air (ft lbf/(slug R)), the ISA 1976 Earth radius (ft), sea-level pressure (psf)
JSBSIM_FTTOM, JSBSIM_KGTOSLUG = 0.3048, 0.06852168
JSBSIM_RSTAR = 8.31432 * JSBSIM_KGTOSLUG / (JSBSIM_FTTOM * JSBSIM_FTTOM * 1.8)
JSBSIM_MAIR = 28.9645 * JSBSIM_KGTOSLUG / 1000.0
JSBSIM_RDRY = JSBSIM_RSTAR / JSBSIM_MAIR
JSBSIM_G0 = 9.80665 / JSBSIM_FTTOM
JSBSIM_RADIUS = 6356766.0 / JSBSIM_FTTOM
JSBSIM_P0, JSBSIM_GAMMA = 2116.228, 1.4
#: FGStandardAtmosphere's StdAtmosTemperatureTable: (geopotential altitude ft, T °R)
JSBSIM_TEMPERATURES: tuple[tuple[float, float], ...] = (
    (0.0000, 518.67),
    (36089.2388, 389.97),
    (65616.7979, 389.97),
    (104986.8766, 411.57),
    (154199.4751, 487.17),
    (167322.8346, 487.17),
    (232939.6325, 386.37),
    (278385.8268, 336.5028),
    (298556.4304, 336.5028),
)
#: its lapse rates (°R/ft), each from the table's neighbours as CalculateLapseRates does
JSBSIM_LAPSE: tuple[float, ...] = tuple(
    (t1 - t0) / (h1 - h0) for (h0, t0), (h1, t1) in pairwise(JSBSIM_TEMPERATURES)
)


def _jsbsim_pressure_breakpoints() -> tuple[float, ...]:
    """CalculatePressureBreakpoints on a standard day (psf), the same operations."""
    out = [JSBSIM_P0]
    for (h_b, t_b), (h_up, _), lapse in zip(
        JSBSIM_TEMPERATURES, JSBSIM_TEMPERATURES[1:], JSBSIM_LAPSE, strict=False
    ):
        dh = h_up - h_b
        if lapse != 0.0:
            out.append(out[-1] * (t_b / (t_b + lapse * dh)) ** (JSBSIM_G0 / (JSBSIM_RDRY * lapse)))
        else:
            out.append(out[-1] * math.exp(-JSBSIM_G0 * dh / (JSBSIM_RDRY * t_b)))
    return tuple(out)


#: the base pressure (psf) of each layer of :data:`JSBSIM_TEMPERATURES`
JSBSIM_PRESSURES: tuple[float, ...] = _jsbsim_pressure_breakpoints()


def _jsbsim_layers(h_ft: Expr) -> tuple[Expr, Expr]:
    """T (°R) and p (psf) at geopotential altitude ``h_ft`` (ft), JSBSim's formulas:
    GetTemperature (the table interpolated, clamped above its top, the first lapse rate
    below 0) and GetPressure (the layer whose base is the highest at or below h; the
    last, isothermal, layer goes on above the table)."""
    table, n = JSBSIM_TEMPERATURES, len(JSBSIM_TEMPERATURES)
    temperature = pressure = None
    for b in reversed(range(n - 1)):
        (h_b, t_b), (h_up, t_up), lapse = table[b], table[b + 1], JSBSIM_LAPSE[b]
        t_i = (h_ft - h_b) / (h_up - h_b) * (t_up - t_b) + t_b  # FGTable::GetValue
        dh = h_ft - h_b
        if lapse != 0.0:  # (decided on the table's constants, never on h)
            factor = t_b / (t_b + lapse * dh)
            p_i = JSBSIM_PRESSURES[b] * factor ** (JSBSIM_G0 / (JSBSIM_RDRY * lapse))
        else:
            p_i = JSBSIM_PRESSURES[b] * ca.exp(-JSBSIM_G0 * dh / (JSBSIM_RDRY * t_b))
        if temperature is None:  # the top layer: the table clamps, the pressure goes on
            temperature, pressure = ca.if_else(h_ft < h_up, t_i, t_up), p_i
        else:
            temperature = ca.if_else(h_ft < h_up, t_i, temperature)
            pressure = ca.if_else(h_ft < h_up, p_i, pressure)
    below = table[0][1] + h_ft * JSBSIM_LAPSE[0]  # GeoPotAlt < 0
    return ca.if_else(h_ft < 0.0, below, temperature), pressure


def jsbsim_atmosphere(h: Expr, altitude: str = "geometric") -> AtmosphereState:
    """JSBSim 1.3.3's standard atmosphere (FGStandardAtmosphere, a standard day), in SI.

    Its own English-unit constants (:data:`JSBSIM_RDRY` = R*/M_air with M_air = 28.9645,
    g0 = 9.80665/0.3048 ft/s², sea-level 2116.228 psf and 518.67 °R), its temperature
    table in geopotential ft (:data:`JSBSIM_TEMPERATURES`, lapse rates from its rows), its
    pressure breakpoints integrated upwards as CalculatePressureBreakpoints does, the
    geopotential altitude H = r₀z/(r₀ + z) with r₀ = 6 356 766 m in ft, ρ = p/(R_dry T) and
    a = √(1.4 R_dry T) (dry air: no vapour) — what JSBSim's ``atmosphere/T-R``, ``P-psf``,
    ``rho-slugs_ft3`` and ``a-fps`` give at ``position/h-sl-ft`` = z, to 1e-10 relative
    (``tests/test_jsbsim_atmosphere.py``), converted to K, Pa, kg/m³, m/s.  CasADi
    operations, so ∂ρ/∂H is exact.

    Parameters
    ----------
    h : float or casadi.SX or casadi.MX or casadi.DM
        Altitude (m): geometric (JSBSim's ``position/h-sl-ft``, the deck's
        ``atmosphere.altitude: geometric``) or geopotential.
    altitude : {"geometric", "geopotential"}
        What `h` is.
    """
    _check_altitude_mode(altitude)
    z_ft = h / _FT
    if altitude == "geometric":
        h_ft = (z_ft * JSBSIM_RADIUS) / (JSBSIM_RADIUS + z_ft)  # GeopotentialAltitude
    else:
        h_ft = z_ft
    t_r, p_psf = _jsbsim_layers(h_ft)
    rho = p_psf / (JSBSIM_RDRY * t_r)
    sound = ca.sqrt(JSBSIM_GAMMA * JSBSIM_RDRY * t_r)
    return AtmosphereState(t_r / 1.8, p_psf * _PSF, rho * _SLUG_FT3, sound * _FT)


def density_altitude(h: Expr, options: dict | None = None) -> Expr:
    """The density altitude (m) a JSBSim engine's tables read (``atmosphere/density-altitude``),
    at the deck's altitude ``h``.

    On a standard day JSBSim's CalculateDensityAltitude inverts its own density law and
    returns the geometric altitude: measured against ``position/h-sl-ft`` from 0 to
    80 000 ft it equals it to 1.3e-10 ft (2e-15 relative), so this is the geometric altitude of
    ``h`` — ``h`` itself with ``atmosphere.altitude: geometric``, r₀H/(r₀ − H) with
    ``geopotential``.  No aerodynamic vocabulary: the engines' tables read it as ``H``.
    """
    options = options or {}
    if options.get("altitude", "geopotential") == "geometric":
        return h
    return geopotential_to_geometric(h)


#: the atmosphere models a deck may choose (``atmosphere.model``)
MODELS = ("standard", "stevens_lewis", "jsbsim")


def air(h: Expr, options: dict | None = None) -> AtmosphereState:
    """The deck's atmosphere at ``h``: the 1976 standard (with its ``altitude`` kind),
    the book's (``atmosphere.model: stevens_lewis``) or JSBSim's (``jsbsim``), as CasADi
    expressions."""
    options = options or {}
    model = options.get("atmosphere", "standard")
    if model == "stevens_lewis":
        return stevens_lewis(h)
    if model == "jsbsim":
        return jsbsim_atmosphere(h, options.get("altitude", "geopotential"))
    return isa(h, options.get("altitude", "geopotential"))


@functools.lru_cache(maxsize=4)
def _air_function(model: str, altitude: str) -> ca.Function:
    h = ca.SX.sym("h")
    state = air(h, {"atmosphere": model, "altitude": altitude})
    return ca.Function(f"air_{model}_{altitude}", [h], list(state))


def air_numeric(h: float | np.ndarray, options: dict | None = None) -> AtmosphereState:
    """:func:`air` for numbers or arrays (a condition's Mach, EAS or CAS conversion)."""
    options = options or {}
    model = options.get("atmosphere", "standard")
    altitude = options.get("altitude", "geopotential")
    if model == "standard":
        return isa_numeric(h, altitude)
    h_arr = np.asarray(h, dtype=float)
    fn = _air_function(model, altitude)
    values = fn.map(max(h_arr.size, 1))(ca.DM(h_arr.reshape(1, -1)))
    out = [np.asarray(v.full()).reshape(h_arr.shape) for v in values]
    return AtmosphereState(*(float(v) if h_arr.ndim == 0 else v for v in out))
