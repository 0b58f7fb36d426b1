"""``atmosphere.model: jsbsim``: JSBSim 1.3.3's standard atmosphere, against JSBSim itself.

JSBSim's ``atmosphere/T-R``, ``P-psf``, ``rho-slugs_ft3`` and ``a-fps`` at 61 geometric
altitudes from 0 to 80 000 ft (``position/h-sl-ft``, the layer bases among them) equal
:func:`symflight.physics.atmosphere.jsbsim_atmosphere` converted back to JSBSim's units
to 1e-10 relative; ``atmosphere/density-altitude`` equals the geometric altitude on a
standard day (what :func:`density_altitude` returns).  Skipped without ``jsbsim``.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from symflight.physics.atmosphere import (
    JSBSIM_TEMPERATURES,
    air_numeric,
    density_altitude,
    geometric_to_geopotential,
    isa_numeric,
    jsbsim_atmosphere,
)

FT = 0.3048
SLUG_FT3 = 4.4482216152605 / FT / FT**3  # kg/m³ per slug/ft³
PSF = 4.4482216152605 / FT**2
#: the geopotential layer bases up to 80 000 ft (11 and 20 km), as geometric ft
BASES = [h * 20855531.49606299 / (20855531.49606299 - h) for h, _ in JSBSIM_TEMPERATURES[1:3]]
ALTITUDES = sorted({*np.linspace(0.0, 80000.0, 56).tolist(), *BASES, 1.0, 36089.2388, 79999.5})
#: beyond: below sea level (the first lapse rate goes on) and up to 290 000 ft
BEYOND = [-3000.0, -1000.0, 100000.0, 250000.0, 290000.0]


@pytest.fixture(scope="module")
def jsbsim_values() -> list[tuple[float, ...]]:
    """JSBSim's own numbers: (h-sl-ft, T-R, P-psf, rho-slugs_ft3, a-fps, density-altitude)."""
    jsbsim = pytest.importorskip("jsbsim")
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.load_model("SGS")  # (any aircraft: the atmosphere does not depend on it)
    out = []
    for h in [*ALTITUDES, *BEYOND]:
        fdm["ic/h-sl-ft"] = h
        fdm["ic/vc-kts"] = 60.0
        fdm.run_ic()
        names = ("position/h-sl-ft", "atmosphere/T-R", "atmosphere/P-psf")
        names += ("atmosphere/rho-slugs_ft3", "atmosphere/a-fps", "atmosphere/density-altitude")
        out.append(tuple(fdm[n] for n in names))
    return out


def _relative(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


def test_jsbsim_atmosphere_equals_jsbsim(jsbsim_values: list[tuple[float, ...]]) -> None:
    assert sum(0.0 <= v[0] <= 80000.0 for v in jsbsim_values) >= 50
    worst = 0.0
    for h_ft, t_r, p_psf, rho, a_fps, _ in jsbsim_values:
        atm = air_numeric(h_ft * FT, {"atmosphere": "jsbsim", "altitude": "geometric"})
        mine = (atm.temperature * 1.8, atm.pressure / PSF, atm.density / SLUG_FT3)
        mine += (atm.speed_of_sound / FT,)
        for ours, theirs in zip(mine, (t_r, p_psf, rho, a_fps), strict=True):
            worst = max(worst, _relative(ours, theirs))
    print(f"worst relative difference {worst:.2g}")
    assert worst <= 1e-10, worst


def test_density_altitude_is_the_geometric_altitude(jsbsim_values: list) -> None:
    """On a standard day JSBSim's density altitude is h-sl-ft to rounding (measured 1e-11 ft)."""
    for h_ft, *_, rho_altitude in jsbsim_values:
        assert abs(rho_altitude - h_ft) <= 1e-9 * max(1.0, h_ft)
        assert density_altitude(h_ft * FT, {"altitude": "geometric"}) == h_ft * FT
    h = 9000.0  # a geopotential deck's H: the engines read its geometric altitude
    z = float(density_altitude(h, {"altitude": "geopotential"}))
    assert geometric_to_geopotential(z) == pytest.approx(h, rel=1e-15)


def test_jsbsim_atmosphere_is_differentiable_and_near_the_standard() -> None:
    """Exact ∂ρ/∂H (against a central difference, 1e-7) and within JSBSim's constants of
    the 1976 standard (M_air 28.9645 against 28.9644, 2116.228 psf against 101 325 Pa:
    5e-6 in pressure, 2e-6 in density at sea level; the table's rounded breakpoints)."""
    H = ca.SX.sym("H")
    atm = jsbsim_atmosphere(H, "geometric")
    drho = ca.Function("d", [H], [ca.jacobian(atm.density, H)])
    rho = ca.Function("r", [H], [atm.density])
    for h in (500.0, 9000.0, 15000.0, 22000.0):
        step = 1e-2
        fd = (float(rho(h + step)) - float(rho(h - step))) / (2 * step)
        assert float(drho(h)) == pytest.approx(fd, rel=1e-7)
        ours = air_numeric(h, {"atmosphere": "jsbsim", "altitude": "geometric"})
        std = isa_numeric(h, "geometric")
        assert ours.temperature == pytest.approx(std.temperature, rel=1e-6)
        assert ours.density == pytest.approx(std.density, rel=2e-5)
    sea = air_numeric(0.0, {"atmosphere": "jsbsim"})
    assert sea.pressure == pytest.approx(2116.228 * PSF, rel=1e-15)
    assert sea.temperature == pytest.approx(288.15, rel=1e-15)
    assert math.isclose(sea.density, 1.225, rel_tol=2e-5)
