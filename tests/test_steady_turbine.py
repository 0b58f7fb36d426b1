"""``propulsion.steady_turbine``: JSBSim's turbine at steady N2, against JSBSim itself.

The 737's CFM56 (JSBSim's ``engine/CFM56.xml``: milthrust 20 000 lbf, bleed 0.04, its
IdleThrust and MilThrust tables) in a deck; ``propulsion/engine[0]/thrust-lbs`` of JSBSim
1.3.3 running the 737 with the engines at steady N2 equals the deck's thrust per engine
at the same Mach and altitude to 1e-10 (skipped without ``jsbsim``).  Without JSBSim:
the formula against an independent evaluation written here, the trim, the exponents
n_V and n_ρ against differences, and the one-line errors.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET  # noqa: S405 - the installed jsbsim package's own data
from pathlib import Path

import numpy as np
import pytest
import yaml

from symflight import build_model, trim
from symflight.errors import DeckError
from symflight.io.deck import load_deck_text
from symflight.physics.atmosphere import air_numeric

FT, LBF = 0.3048, 4.4482216152605
JSB = {"atmosphere": "jsbsim", "altitude": "geometric"}

#: the CFM56's tables as in JSBSim's engine/CFM56.xml (rows Mach, columns density altitude ft)
ALTS = [-10000, 0, 10000, 20000, 30000, 40000, 50000, 60000]
IDLE_MACH = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
IDLE = [
    [0.0420, 0.0436, 0.0528, 0.0694, 0.0899, 0.1183, 0.1467, 0.0],
    [0.0500, 0.0501, 0.0335, 0.0544, 0.0797, 0.1049, 0.1342, 0.0],
    [0.0040, 0.0047, 0.0020, 0.0272, 0.0595, 0.0891, 0.1203, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0276, 0.0718, 0.1073, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0174, 0.0468, 0.0900, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0422, 0.0700, 0.0],
]
MIL_MACH = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2]
MIL = [
    [1.2600, 1.0000, 0.7400, 0.5340, 0.3720, 0.2410, 0.1490, 0.0],
    [1.1710, 0.9340, 0.6970, 0.5060, 0.3550, 0.2310, 0.1430, 0.0],
    [1.1500, 0.9210, 0.6920, 0.5060, 0.3570, 0.2330, 0.1450, 0.0],
    [1.1810, 0.9510, 0.7210, 0.5320, 0.3780, 0.2480, 0.1540, 0.0],
    [1.2580, 1.0200, 0.7820, 0.5820, 0.4170, 0.2750, 0.1700, 0.0],
    [1.3690, 1.1200, 0.8710, 0.6510, 0.4750, 0.3150, 0.1950, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
]


def _table(mach: list, data: list) -> dict:
    return {"breakpoints": {"Mach": mach, "H": ALTS}, "units": {"H": "ft"}, "data": data}


def deck_tree(**propulsion: object) -> dict:
    """A 737-sized deck with two CFM56 at steady N2, JSBSim's atmosphere."""
    engine = {
        "milthrust": "20000 lbf",
        "count": 2,
        "bleed": 0.04,
        "idle": _table(IDLE_MACH, IDLE),
        "military": _table(MIL_MACH, MIL),
    }
    return {
        "name": "steady turbine test",
        "mass": {"m": "2579.8 slug", "Iyy": "2.5e6 slug ft^2"},
        "geometry": {"S": "1171 ft^2", "c": "12.31 ft", "b": "94.7 ft"},
        "atmosphere": {"model": "jsbsim", "altitude": "geometric"},
        "aero": {
            "rates": {"length": "c", "factor": 2, "speed": "airspeed"},
            "CL": {"zero": 0.2, "alpha": 5.0, "elevator": 0.4},
            "CD": {"zero": 0.02, "k2": 0.043},
            "Cm": {"zero": 0.0, "alpha": -1.2, "q": -15.0, "elevator": -1.4},
        },
        "propulsion": {"steady_turbine": {**engine, **propulsion}, "alpha_F": 0.0, "z_F": "1 ft"},
    }


def _deck(**propulsion: object):  # noqa: ANN202
    return load_deck_text(yaml.safe_dump(deck_tree(**propulsion), sort_keys=False))


def _bilinear(mach_grid: list, data: list, mach: float, alt_ft: float) -> float:
    """Independent bilinear interpolation (inside the grid: no extrapolation needed)."""
    rows = np.array([np.interp(alt_ft, ALTS, row) for row in data])
    return float(np.interp(mach, mach_grid, rows))


def reference_thrust_lbf(mach: float, alt_ft: float, throttle: float, bleed: float = 0.04) -> float:
    """FGTurbine::Run at steady N2, written out: per engine, lbf."""
    idle = 20000.0 * _bilinear(IDLE_MACH, IDLE, mach, alt_ft)
    mil = (20000.0 - idle) * _bilinear(MIL_MACH, MIL, mach, alt_ft)
    return (idle + mil * throttle**2) * (1.0 - bleed)


def thrust_per_engine_lbf(model, mach: float, h_ft: float, throttle: float) -> float:  # noqa: ANN001
    """The deck's thrust (one engine of two) at Mach, geometric altitude h, throttle."""
    H = h_ft * FT
    V = mach * air_numeric(H, JSB).speed_of_sound
    x = model.state_vector({"V": V, "H": H})
    u = model.control_vector({"throttle": throttle})
    return model.output_values(x, u)["T"] / 2 / LBF


POINTS = [(0.2, 2000.0, 0.2), (0.5, 10000.0, 0.7), (0.78, 30000.0, 0.9), (0.3, 500.0, 1.0)]
POINTS += [(0.65, 25000.0, 0.45), (0.85, 37000.0, 0.05), (0.4, 15000.0, 0.0)]


def test_formula_against_the_written_out_turbine() -> None:
    model = build_model(_deck())
    for mach, h, throttle in POINTS:
        ours = thrust_per_engine_lbf(model, mach, h, throttle)
        assert ours == pytest.approx(reference_thrust_lbf(mach, h, throttle), rel=1e-12)
    # not the MilThrust·(Idle + (Mil − Idle)·N²): at 40 000 ft, M 0.2, full throttle
    # 0.1049 + 0.8951·0.231 = 0.3117 of milthrust, not 0.231
    mine = thrust_per_engine_lbf(model, 0.2, 40000.0, 1.0)
    assert mine == pytest.approx(20000 * 0.96 * (0.1049 + (1 - 0.1049) * 0.231), rel=1e-12)


@pytest.fixture(scope="module")
def jsbsim_thrust() -> list[tuple[float, ...]]:
    """JSBSim running the 737 with both CFM56 at steady N2: (Mach, h-sl-ft, throttle, lbf)."""
    jsbsim = pytest.importorskip("jsbsim")
    root = Path(jsbsim.get_default_root_dir())
    tree = ET.parse(root / "engine" / "CFM56.xml").getroot()  # noqa: S314
    assert float(tree.findtext("milthrust")) == 20000.0
    assert float(tree.findtext("bleed")) == 0.04
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.load_model("737")
    out = []
    for mach, h, throttle in POINTS:
        fdm["ic/h-sl-ft"], fdm["ic/mach"], fdm["ic/gamma-deg"] = h, mach, 0.0
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        for i in (0, 1):
            fdm[f"fcs/throttle-cmd-norm[{i}]"] = throttle
        previous, steps = None, 0
        while steps < 20000:  # N2 reaches its target exactly (Seek clamps on it)
            fdm.run()
            steps += 1
            n2 = fdm["propulsion/engine[0]/n2"]
            if n2 == previous and steps > 2:
                break
            previous = n2
        assert n2 == pytest.approx(60.0 + 40.0 * throttle, rel=1e-14)
        assert fdm["atmosphere/density-altitude"] == pytest.approx(
            fdm["position/h-sl-ft"], rel=1e-13, abs=1e-9
        )
        names = ("velocities/mach", "position/h-sl-ft", "fcs/throttle-pos-norm[0]")
        out.append((*(fdm[n] for n in names), fdm["propulsion/engine[0]/thrust-lbs"]))
    return out


def test_steady_turbine_equals_jsbsim(jsbsim_thrust: list[tuple[float, ...]]) -> None:
    model = build_model(_deck())
    worst = 0.0
    for mach, h, throttle, lbf in jsbsim_thrust:
        ours = thrust_per_engine_lbf(model, mach, h, throttle)
        worst = max(worst, abs(ours - lbf) / abs(lbf))
    print(f"worst relative difference {worst:.2g}")
    assert worst <= 1e-10


def test_trim_and_thrust_exponents() -> None:
    """A level trim converges with the throttle solved; n_V, n_ρ equal differences of T."""
    model = build_model(_deck())
    op = trim(model, V=230.0, H=9000.0)
    assert op.converged and 0.0 < op.controls["throttle"] < 1.0
    out = op.outputs
    assert out["T"] == pytest.approx(out["D"], rel=0.02)  # (α small: T cos α ≈ D)
    x, u = op.x.copy(), op.u
    names = list(model.state_names)
    iV, iH = names.index("V"), names.index("H")

    def T(dV: float = 0.0, dH: float = 0.0) -> float:
        xx = x.copy()
        xx[iV] += dV
        xx[iH] += dH
        return model.output_values(xx, u)["T"]

    n_V = op.states["V"] * (T(1e-3) - T(-1e-3)) / 2e-3 / T()
    assert out["n_V"] == pytest.approx(n_V, rel=1e-6)
    # n_ρ = (ρ/T)(∂T/∂H)/(∂ρ/∂H): the tables' altitude moved at the trim's Mach number
    mach, throttle, h_ft = out["Mach"], op.controls["throttle"], 9000.0 / FT
    dT = (
        reference_thrust_lbf(mach, h_ft + 1.0, throttle)
        - reference_thrust_lbf(mach, h_ft - 1.0, throttle)
    ) / (2 * FT)
    drho = (air_numeric(9000.0 + FT, JSB).density - air_numeric(9000.0 - FT, JSB).density) / (
        2 * FT
    )
    n_rho = out["rho"] / reference_thrust_lbf(mach, h_ft, throttle) * dT / drho
    assert out["n_rho"] == pytest.approx(n_rho, rel=1e-6)


def test_no_thrust_has_zero_exponents() -> None:
    """At Mach 0.8 and 10 000 ft the CFM56's idle thrust is 0: at throttle 0, T = 0 and
    the exponents are 0 (not 0/0)."""
    model = build_model(_deck())
    H = 10000.0 * FT
    x = model.state_vector({"V": 0.8 * air_numeric(H, JSB).speed_of_sound, "H": H})
    out = model.output_values(x, model.control_vector({"throttle": 0.0}))
    assert out["T"] == 0.0 and out["n_V"] == 0.0 and out["n_rho"] == 0.0
    out = model.output_values(x, model.control_vector({"throttle": 0.5}))
    assert out["T"] > 0.0 and math.isfinite(out["n_V"]) and out["n_V"] != 0.0


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"count": 1.5}, "propulsion.steady_turbine.count: expected a whole number of engines"),
        ({"bleed": 1.2}, "propulsion.steady_turbine.bleed: expected a fraction 0 <= bleed < 1"),
        (
            {"idle": {"breakpoints": {"alpha": [0, 1]}, "data": [0.0, 0.1]}},
            "propulsion.steady_turbine.idle.breakpoints: expected a table of Mach and H",
        ),
        ({"milthrust": "-3 lbf"}, "propulsion.steady_turbine.milthrust"),
    ],
)
def test_bad_steady_turbine_is_one_line(change: dict, message: str) -> None:
    with pytest.raises(DeckError) as info:
        _deck(**change)
    text = str(info.value)
    assert message in text and "\n" not in text


def test_no_afterburner() -> None:
    tree = deck_tree()
    tree["controls"] = {"throttle": {"min": 0, "max": 1.2}}
    with pytest.raises(DeckError) as info:
        load_deck_text(yaml.safe_dump(tree, sort_keys=False))
    assert "controls.throttle.max: expected a throttle max <= 1 with propulsion.steady_turbine" in (
        str(info.value)
    )
