"""Tests for :mod:`symflight.physics.atmosphere` (1976 U.S. Standard Atmosphere).

Agreement with the independent ``ambiance`` package (geometric altitudes -5 km to
80 km, measured on a 200 001-point grid):

==============  ===================  ==========
quantity        max relative error   tolerance
==============  ===================  ==========
temperature     2.2e-16              1e-12
pressure        9.1e-6               1.2e-5
density         8.4e-6               1.2e-5
speed of sound  3.5e-7               4e-7
==============  ===================  ==========

The pressure/density differences are entirely due to ``ambiance``'s constants,
not to the model: ``ambiance`` uses R = 287.05287 J/(kg K) instead of the 1976
value R*/M0 = 8314.32/28.9644 = 287.05307 (3.5e-7 in the speed of sound, 7e-7 in
density and a few 1e-6 in the pressure exponents), and it hard-codes layer base
pressures rounded to six digits (e.g. 22632 Pa instead of 22632.064 Pa, up to
7.7e-6 off its own closed forms). Our base pressures are checked separately
against the seven-digit values published in the 1976 standard, to 1e-6.
"""

from __future__ import annotations

from itertools import pairwise

import ambiance
import casadi as ca
import numpy as np
import pytest

from symflight.physics.atmosphere import (
    ALTITUDE_MODES,
    ALTITUDE_RANGES,
    BASE_PRESSURES,
    EARTH_RADIUS,
    G0,
    GAMMA_AIR,
    H_MIN,
    H_TOP,
    LAYERS,
    P0,
    R_AIR,
    RHO0,
    T0,
    AtmosphereState,
    altitude_range,
    geometric_to_geopotential,
    geopotential_to_geometric,
    isa,
    isa_numeric,
)

FIELDS = AtmosphereState._fields
AMBIANCE_ATTRS = {
    "temperature": "temperature",
    "pressure": "pressure",
    "density": "density",
    "speed_of_sound": "speed_of_sound",
}
# Relative tolerances against ambiance (see module docstring for measured values).
AMBIANCE_RTOL = {
    "temperature": 1e-12,
    "pressure": 1.2e-5,
    "density": 1.2e-5,
    "speed_of_sound": 4e-7,
}

# Internal layer boundaries (geopotential, m).
BOUNDARIES = [layer[0] for layer in LAYERS[1:]]

# fmt: off
GEOMETRIC_ALTITUDES = [
    -5000.0, -4000.0, -2500.0, -1000.0, -1.0, 0.0, 1.0, 500.0, 1000.0, 2000.0, 3000.0,
    5000.0, 8000.0, 10000.0, 11000.0, 11019.0, 11020.0, 12000.0, 15000.0, 18000.0,
    20000.0, 20063.0, 20064.0, 25000.0, 30000.0, 32000.0, 32161.0, 32162.0, 35000.0,
    40000.0, 45000.0, 47000.0, 47350.0, 47351.0, 50000.0, 51000.0, 51412.0, 51413.0,
    55000.0, 60000.0, 65000.0, 70000.0, 71000.0, 71802.0, 71803.0, 75000.0, 78000.0,
    80000.0,
]
# fmt: on


def _ambiance(z_geometric):
    atm = ambiance.Atmosphere(z_geometric)
    return {name: np.asarray(getattr(atm, attr)) for name, attr in AMBIANCE_ATTRS.items()}


def _rel_err(value, ref):
    return np.abs(np.asarray(value, dtype=float) / np.asarray(ref, dtype=float) - 1.0)


# ---------------------------------------------------------------------------
# Constants and layer table
# ---------------------------------------------------------------------------


def test_constants():
    assert G0 == 9.80665
    assert R_AIR == pytest.approx(8314.32 / 28.9644, rel=1e-15)
    assert R_AIR == pytest.approx(287.05307, rel=1e-7)
    assert GAMMA_AIR == 1.4
    assert RHO0 == 1.225
    assert EARTH_RADIUS == 6356766.0
    assert len(LAYERS) == 7
    assert all(len(layer) == 3 for layer in LAYERS)
    assert len(BASE_PRESSURES) == len(LAYERS)
    assert BASE_PRESSURES[0] == P0 == 101325.0
    assert LAYERS[0][:2] == (0.0, T0)


def test_layer_temperatures_continuous():
    for (h_b, t_b, lapse), (h_next, t_next, _) in pairwise(LAYERS):
        assert t_b + lapse * (h_next - h_b) == pytest.approx(t_next, abs=1e-10)


def test_base_pressures_match_published_1976_values():
    # U.S. Standard Atmosphere 1976, Table 4 (7 significant digits), plus the top.
    published = [101325.0, 22632.06, 5474.889, 868.0187, 110.9063, 66.93887, 3.956420]
    np.testing.assert_allclose(BASE_PRESSURES, published, rtol=1e-6)
    top = isa_numeric(H_TOP)
    assert top.temperature == pytest.approx(186.946, rel=1e-12)
    assert top.pressure == pytest.approx(0.3733836, rel=1e-6)


def test_base_pressures_are_the_model_values_at_layer_bases():
    for (h_b, t_b, _), p_b in zip(LAYERS, BASE_PRESSURES, strict=True):
        state = isa_numeric(h_b)
        assert state.temperature == pytest.approx(t_b, rel=1e-14)
        assert state.pressure == pytest.approx(p_b, rel=1e-14)


# ---------------------------------------------------------------------------
# Sea level, altitude conversion, API behaviour
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("altitude", ALTITUDE_MODES)
def test_sea_level_golden_values(altitude):
    state = isa_numeric(0.0, altitude)
    assert isinstance(state, AtmosphereState)
    assert state.temperature == pytest.approx(288.15, rel=1e-14)
    assert state.pressure == pytest.approx(101325.0, rel=1e-14)
    assert state.density == pytest.approx(1.225, rel=1e-4)
    assert state.density == pytest.approx(RHO0, rel=1e-4)
    assert state.speed_of_sound == pytest.approx(340.294, abs=5e-4)


def test_altitude_conversion():
    z = np.array([-5000.0, 0.0, 11000.0, 86000.0])
    h = geometric_to_geopotential(z)
    np.testing.assert_allclose(h, EARTH_RADIUS * z / (EARTH_RADIUS + z), rtol=1e-15)
    np.testing.assert_allclose(geopotential_to_geometric(h), z, rtol=1e-12, atol=1e-9)
    assert geopotential_to_geometric(H_TOP) == pytest.approx(86000.0, abs=1.0)
    assert geometric_to_geopotential(0.0) == 0.0
    # Symbolic: exact inverse and derivative dH/dz = (r0 / (r0 + z))^2.
    zs = ca.SX.sym("z")
    roundtrip = ca.Function("rt", [zs], [geopotential_to_geometric(geometric_to_geopotential(zs))])
    assert float(roundtrip(12345.0)) == pytest.approx(12345.0, rel=1e-13)
    dh_dz = ca.Function("d", [zs], [ca.jacobian(geometric_to_geopotential(zs), zs)])
    assert float(dh_dz(20000.0)) == pytest.approx(
        (EARTH_RADIUS / (EARTH_RADIUS + 20000.0)) ** 2, rel=1e-14
    )


@pytest.mark.parametrize("bad", ["Geometric", "geodetic", "", "km", None, 1])
def test_bad_altitude_mode_raises(bad):
    with pytest.raises(ValueError, match="geopotential.*geometric"):
        isa(1000.0, bad)
    with pytest.raises(ValueError, match="geopotential.*geometric"):
        isa(ca.SX.sym("h"), altitude=bad)
    with pytest.raises(ValueError, match="geopotential.*geometric"):
        isa_numeric(1000.0, altitude=bad)


@pytest.mark.parametrize("altitude", ALTITUDE_MODES)
def test_symbolic_float_and_numeric_paths_agree(altitude):
    hs = ca.SX.sym("h")
    hm = ca.MX.sym("h")
    f_sx = ca.Function("f_sx", [hs], list(isa(hs, altitude)))
    f_mx = ca.Function("f_mx", [hm], list(isa(hm, altitude)))
    for h in [-4000.0, 0.0, 15000.0, 33000.0, 49000.0, 60000.0, 80000.0, 90000.0]:
        ref = isa_numeric(h, altitude)
        from_float = isa(h, altitude)
        from_dm = isa(ca.DM(h), altitude)
        for k, name in enumerate(FIELDS):
            assert isinstance(getattr(from_float, name), float)
            assert getattr(from_float, name) == getattr(ref, name)
            for value in (float(f_sx(h)[k]), float(f_mx(h)[k]), float(getattr(from_dm, name))):
                assert value == pytest.approx(getattr(ref, name), rel=1e-14)


def test_isa_numeric_array_shapes():
    h = np.array([[0.0, 5000.0, 11000.0], [25000.0, 50000.0, 80000.0]])
    state = isa_numeric(h)
    for k, name in enumerate(FIELDS):
        value = getattr(state, name)
        assert isinstance(value, np.ndarray)
        assert value.shape == h.shape
        for idx in np.ndindex(h.shape):
            assert value[idx] == pytest.approx(isa_numeric(float(h[idx]))[k], rel=1e-15)
    assert isinstance(isa_numeric(np.float64(100.0)).pressure, float)
    assert isinstance(isa_numeric(100).pressure, float)
    assert isa_numeric([0.0, 1.0]).density.shape == (2,)
    assert isa(np.array([0.0, 1.0])).density.shape == (2,)
    assert isa_numeric(np.array([])).temperature.shape == (0,)


# ---------------------------------------------------------------------------
# Agreement with ambiance
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("z", GEOMETRIC_ALTITUDES)
def test_matches_ambiance_geometric(z):
    ref = _ambiance(z)
    state = isa_numeric(z, altitude="geometric")
    for name in FIELDS:
        err = _rel_err(getattr(state, name), ref[name])
        assert err.max() <= AMBIANCE_RTOL[name], (name, z, float(err.max()))


@pytest.mark.parametrize("z", GEOMETRIC_ALTITUDES)
def test_matches_ambiance_geopotential(z):
    h = geometric_to_geopotential(z)
    ref = _ambiance(z)
    state = isa_numeric(h)  # default mode is geopotential
    for name in FIELDS:
        err = _rel_err(getattr(state, name), ref[name])
        assert err.max() <= AMBIANCE_RTOL[name], (name, z, float(err.max()))


@pytest.mark.parametrize("altitude", ALTITUDE_MODES)
def test_matches_ambiance_dense(altitude):
    z = np.linspace(-5000.0, 80000.0, 20001)
    h = z if altitude == "geometric" else geometric_to_geopotential(z)
    ref = _ambiance(z)
    state = isa_numeric(h, altitude)
    for name in FIELDS:
        err = _rel_err(getattr(state, name), ref[name])
        assert err.max() <= AMBIANCE_RTOL[name], (name, float(err.max()), z[err.argmax()])


def test_declared_range_is_the_standards_and_matches_ambiance_at_its_bottom():
    """-5 000 m ... 84 852 m geopotential (-5 ... 86 km geometric), from below sea level.

    ``ambiance`` tabulates the same first layer from -5000 m geopotential (its ``H_min``),
    so the model is compared with it at the bottom of the range in both modes.
    """
    assert H_MIN == -5000.0 == ambiance.CONST.H_min
    assert altitude_range() == ALTITUDE_RANGES["geopotential"] == (-5000.0, H_TOP)
    assert altitude_range("geometric") == (-5000.0, 86000.0)
    assert geometric_to_geopotential(86000.0) == pytest.approx(H_TOP, abs=0.05)
    for h, mode in ((-5000.0, "geopotential"), (-5000.0, "geometric"), (-2500.0, "geometric")):
        z = h if mode == "geometric" else geopotential_to_geometric(h)
        ref = _ambiance(z)
        state = isa_numeric(h, mode)
        for name in FIELDS:
            assert _rel_err(getattr(state, name), ref[name]).max() <= AMBIANCE_RTOL[name]
    # the first layer below sea level: 320.65 K at -5000 m geopotential (288.15 + 6.5 * 5)
    assert isa_numeric(-5000.0).temperature == pytest.approx(320.65, abs=1e-12)
    with pytest.raises(ValueError):
        altitude_range("pressure")


def test_ambiance_speed_of_sound_difference_is_only_the_gas_constant():
    z = np.linspace(-5000.0, 80000.0, 1001)
    ratio = isa_numeric(z, "geometric").speed_of_sound / _ambiance(z)["speed_of_sound"]
    np.testing.assert_allclose(ratio, np.sqrt(R_AIR / 287.05287), rtol=1e-13)


# ---------------------------------------------------------------------------
# Layer boundaries and extrapolation
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("h_b", BOUNDARIES)
def test_continuity_at_layer_boundaries(h_b):
    delta = 1e-7
    below = isa_numeric(h_b - delta)
    at = isa_numeric(h_b)
    above = isa_numeric(h_b + delta)
    for name in FIELDS:
        lo, mid, hi = getattr(below, name), getattr(at, name), getattr(above, name)
        assert lo == pytest.approx(hi, rel=1e-9), name
        assert lo == pytest.approx(mid, rel=1e-9), name
    # The closed form of the layer below, evaluated exactly at the boundary, matches
    # the next base pressure (no jump from the nested if_else selection).
    index = BOUNDARIES.index(h_b)
    h_prev, t_prev, lapse = LAYERS[index]
    t = t_prev + lapse * (h_b - h_prev)
    if lapse == 0.0:
        p = BASE_PRESSURES[index] * np.exp(-G0 * (h_b - h_prev) / (R_AIR * t_prev))
    else:
        p = BASE_PRESSURES[index] * (t / t_prev) ** (-G0 / (R_AIR * lapse))
    assert p == pytest.approx(BASE_PRESSURES[index + 1], rel=1e-14)


@pytest.mark.parametrize("altitude", ALTITUDE_MODES)
def test_continuity_dense_scan(altitude):
    # No jumps anywhere: relative change between neighbouring points of a fine grid
    # is bounded by the largest logarithmic slope (~2e-4 per m) times the spacing.
    h = np.linspace(-6000.0, 90000.0, 960001)  # 0.1 m spacing
    state = isa_numeric(h, altitude)
    for name in FIELDS:
        value = getattr(state, name)
        assert np.all(np.isfinite(value))
        assert np.max(np.abs(np.diff(value) / value[:-1])) < 0.1 * 2.5e-4, name


def test_extrapolation_below_sea_level_and_above_top():
    low = isa_numeric(-5000.0)
    assert low.temperature == pytest.approx(288.15 + 0.0065 * 5000.0, rel=1e-14)
    t_low = 288.15 + 0.0065 * 5000.0
    assert low.pressure == pytest.approx(
        P0 * (t_low / 288.15) ** (G0 / (R_AIR * 0.0065)), rel=1e-13
    )
    assert low.pressure > P0
    high = isa_numeric(H_TOP + 5000.0)
    assert high.temperature == pytest.approx(186.946 - 0.002 * 5000.0, rel=1e-13)
    assert 0.0 < high.pressure < isa_numeric(H_TOP).pressure
    top_geometric = isa_numeric(86000.0, "geometric")
    assert top_geometric.temperature == pytest.approx(186.946, abs=2e-3)


# ---------------------------------------------------------------------------
# Exact derivatives
# ---------------------------------------------------------------------------


def _jacobian_function(altitude, sym=ca.SX):
    h = sym.sym("h")
    state = isa(h, altitude)
    outputs = [ca.jacobian(getattr(state, name), h) for name in FIELDS]
    return ca.Function("isa_jac", [h], outputs)


def _layer_of(h):
    index = 0
    for i, (h_b, _, _) in enumerate(LAYERS):
        if h >= h_b:
            index = i
    return index


# Geopotential altitudes at least 100 m from any boundary, covering every layer and
# both extrapolated regions.
# fmt: off
DERIVATIVE_ALTITUDES = [
    -4900.0, -2000.0, 0.5e3, 5000.0, 10500.0, 11500.0, 15000.0, 19500.0, 20500.0, 26000.0,
    31500.0, 32500.0, 40000.0, 46500.0, 47500.0, 49000.0, 50500.0, 51500.0, 60000.0,
    70500.0, 71500.0, 78000.0, 84000.0, 86000.0, 95000.0,
]
# fmt: on


@pytest.mark.parametrize("sym", [ca.SX, ca.MX])
@pytest.mark.parametrize("h", DERIVATIVE_ALTITUDES)
def test_density_derivative_matches_central_difference(h, sym):
    jac = _jacobian_function("geopotential", sym)
    exact = float(jac(h)[FIELDS.index("density")])
    step = 1.0
    fd = (isa_numeric(h + step).density - isa_numeric(h - step).density) / (2 * step)
    assert exact < 0.0
    assert exact == pytest.approx(fd, rel=1e-7)


@pytest.mark.parametrize("h", DERIVATIVE_ALTITUDES)
def test_density_derivative_analytic_identity(h):
    jac = _jacobian_function("geopotential")
    state = isa_numeric(h)
    lapse = LAYERS[_layer_of(h)][2]
    t = state.temperature
    drho_dh = float(jac(h)[FIELDS.index("density")])
    if lapse == 0.0:
        expected = -G0 / (R_AIR * t)
    else:
        expected = -(G0 / (R_AIR * t) + lapse / t)
    assert drho_dh / state.density == pytest.approx(expected, rel=1e-12)
    # Hydrostatic equation dp/dH = -rho g0, and dT/dH = L.
    dp_dh = float(jac(h)[FIELDS.index("pressure")])
    assert dp_dh == pytest.approx(-state.density * G0, rel=1e-12)
    assert float(jac(h)[FIELDS.index("temperature")]) == pytest.approx(lapse, abs=1e-15)


@pytest.mark.parametrize("z", [-3000.0, 5000.0, 15000.0, 40000.0, 60000.0, 79000.0])
def test_density_derivative_geometric_mode(z):
    jac = _jacobian_function("geometric")
    exact = float(jac(z)[FIELDS.index("density")])
    step = 1.0
    fd = (
        isa_numeric(z + step, "geometric").density - isa_numeric(z - step, "geometric").density
    ) / (2 * step)
    assert exact == pytest.approx(fd, rel=1e-7)
    # Chain rule through dH/dz = (r0 / (r0 + z))^2.
    h = geometric_to_geopotential(z)
    dgeo = float(_jacobian_function("geopotential")(h)[FIELDS.index("density")])
    assert exact == pytest.approx(dgeo * (EARTH_RADIUS / (EARTH_RADIUS + z)) ** 2, rel=1e-12)


def test_derivatives_finite_everywhere():
    # Unselected if_else branches (e.g. negative powers' bases) must not leak NaN.
    h = ca.SX.sym("h")
    rho = isa(h).density
    drho = ca.jacobian(rho, h)
    d2rho = ca.jacobian(drho, h)
    f = ca.Function("f", [h], [rho, drho, d2rho])
    grid = np.concatenate([np.linspace(-6000.0, 100000.0, 2001), BOUNDARIES, [H_TOP]])
    for value in f.map(grid.size)(grid.reshape(1, -1)):
        assert np.all(np.isfinite(value.full()))
