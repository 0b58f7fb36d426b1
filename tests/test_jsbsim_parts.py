"""The JSBSim importer's mass, engines and controls (io/jsbsim/{mass,engines,fcs}.py).

With ``jsbsim`` and ``defusedxml`` installed (skipped without): mass, CG and inertia
against JSBSim's own ``inertia/*`` after loading each importable aircraft (in a
subprocess per aircraft: JSBSim can crash on some models), the engine blocks and the
control maps of the acceptance aircraft against values read off the XML by hand.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from jsbsim_parts_loader import (
    IMPORTABLE,
    ROOT,
    aircraft,
    engine_loader,
    system_loader,
)

from symflight.io.jsbsim.engines import engine_block
from symflight.io.jsbsim.fcs import control_map
from symflight.io.jsbsim.mass import mass_properties

_PROPS = ["mass-slugs", "cg-x-in", "cg-y-in", "cg-z-in", "ixx-slugs_ft2", "iyy-slugs_ft2",
          "izz-slugs_ft2", "ixz-slugs_ft2", "ixy-slugs_ft2", "iyz-slugs_ft2"]  # fmt: skip

_SCRIPT = """
import json, sys, jsbsim
fdm = jsbsim.FGFDMExec(sys.argv[1]); fdm.set_debug_level(0)
fdm.load_model(sys.argv[2]); fdm.run_ic()
print(json.dumps({p: fdm["inertia/" + p] for p in sys.argv[3:]}))
"""


def _jsbsim_inertia(name: str) -> dict[str, float]:
    out = subprocess.run(
        [sys.executable, "-c", _SCRIPT, str(ROOT), name, *_PROPS],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("name", IMPORTABLE)
def test_mass_cg_inertia_equal_jsbsims(name):
    """m, CG, Ixx … Iyz equal JSBSim's inertia/* after run_ic: 1e-12 relative."""
    ref = _jsbsim_inertia(name)
    r = mass_properties(aircraft(name))
    j = r.inertia
    ours = {
        "mass-slugs": float(r.deck["m"].split()[0]),
        "cg-x-in": r.cg[0], "cg-y-in": r.cg[1], "cg-z-in": r.cg[2],
        "ixx-slugs_ft2": j[0][0], "iyy-slugs_ft2": j[1][1], "izz-slugs_ft2": j[2][2],
        "ixz-slugs_ft2": j[0][2], "ixy-slugs_ft2": -j[0][1], "iyz-slugs_ft2": -j[1][2],
    }  # fmt: skip
    scale = {"cg": max(abs(r.cg[0]), 1.0), "i": j[0][0] + j[1][1] + j[2][2]}
    for key, value in ours.items():
        ref_value = ref[key]
        size = scale["cg"] if key.startswith("cg") else scale["i"] if key[0] == "i" else ref_value
        assert abs(value - ref_value) <= 1e-12 * abs(size), (key, value, ref_value)
    # the deck's Ixz is minus JSBSim's J(1,3) (symflight's J = [[Ixx, 0, -Ixz], ...])
    assert float(r.deck["Ixz"].split()[0]) == pytest.approx(
        -ref["ixz-slugs_ft2"], rel=1e-12, abs=1e-9
    )
    for key in ("Ixx", "Iyy", "Izz"):
        assert r.deck[key].endswith(" slug ft^2")


def test_mass_ixz_signs_and_the_dropped_ixy():
    """737 deck Ixz −19 109, B747 +970 000 (issue 19); the 787-8's 0.015 Ixy dropped with a note."""
    assert float(mass_properties(aircraft("737")).deck["Ixz"].split()[0]) == pytest.approx(
        -19109, abs=1
    )
    assert mass_properties(aircraft("B747")).deck["Ixz"] == "970000.0 slug ft^2"
    notes = mass_properties(aircraft("787-8")).notes
    assert any("Ixy of 0.015488805" in n and "dropped" in n for n in notes)


@pytest.mark.parametrize(
    ("name", "which"),
    [("787-8", "Izz <= Ixx + Iyy"), ("A4", "Iyy <= Ixx + Izz"), ("MD11", "Izz <= Ixx + Iyy"),
     ("f22", "Izz <= Ixx + Iyy"), ("global5000", "Izz <= Ixx + Iyy")],
)  # fmt: skip
def test_jsbsim_inertias_no_rigid_body_has_are_noted(name, which):
    """Five importable aircraft's JSBSim inertias violate a triangle inequality (the data's,
    reproduced exactly above); the note says so (symflight's deck loader refuses them)."""
    notes = [n for n in mass_properties(aircraft(name)).notes if "violates" in n]
    assert len(notes) == 1 and f"violates {which} (" in notes[0]


def test_the_other_inertias_are_physical():
    for name in set(IMPORTABLE) - {"787-8", "A4", "MD11", "f22", "global5000"}:
        assert not [n for n in mass_properties(aircraft(name)).notes if "violates" in n], name


def _engines(name):
    root = aircraft(name)
    return engine_block(root, engine_loader(name), mass_properties(root).cg)


def test_737_engine_block():
    """Two CFM56 at (540, ±193, −40) in, CG from the mass balance; milthrust and bleed as
    the engine file has them (20000 lbf, 0.04)."""
    r = _engines("737")
    cg = mass_properties(aircraft("737")).cg
    d = r.deck
    assert d["steady_turbine"]["milthrust"] == "20000.0 lbf"
    assert d["steady_turbine"]["bleed"] == 0.04
    assert "milthrust 20000.0 lbf, bleed 0.04," in r.notes[0]
    assert d["steady_turbine"]["count"] == 2
    assert d["alpha_F"] == "0.0 rad" and d["beta_F"] == "0.0 rad"
    assert float(d["x_F"].split()[0]) == pytest.approx((cg[0] - 540) / 12, rel=1e-14)
    assert float(d["z_F"].split()[0]) == pytest.approx((cg[2] + 40) / 12, rel=1e-14)
    assert d["y_F"] == "0.0 ft"
    idle = d["steady_turbine"]["idle"]
    assert idle["breakpoints"]["Mach"] == [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    assert idle["breakpoints"]["H"] == [
        -10000.0,
        0.0,
        10000.0,
        20000.0,
        30000.0,
        40000.0,
        50000.0,
        60000.0,
    ]
    assert idle["units"] == {"H": "ft"} and idle["clamp"] is True
    assert idle["data"][1] == [0.0500, 0.0501, 0.0335, 0.0544, 0.0797, 0.1049, 0.1342, 0.0]
    mil = d["steady_turbine"]["military"]
    assert mil["data"][6] == [0.0] * 8 and mil["breakpoints"]["Mach"][-1] == 1.2
    assert r.throttle_max == 1.0 and r.refusals == []


@pytest.mark.parametrize(
    ("name", "milthrust", "count", "x_in", "z_in", "top"),
    [
        ("f16", 17800.0, 1, [0.0], [0.0], 1.0),
        ("B747", 58000.0, 4, [1356, 996, 996, 1356], [-97, -121, -121, -97], 1.0),
        ("MD11", 60200.0, 3, [1325.48, 140.83, 1325.48], [-40, 60, -40], 1.0),
        ("F4N", 10000.0, 2, [190, 190], [-18.9, -18.9], 0.99),
    ],
)
def test_engine_blocks(name, milthrust, count, x_in, z_in, top):
    """The mean thruster location relative to the CG, body axes; the afterburner left out."""
    r = _engines(name)
    cg = mass_properties(aircraft(name)).cg
    t = r.deck["steady_turbine"]
    assert t["milthrust"] == f"{milthrust!r} lbf" and t["count"] == count
    assert "bleed" not in t  # (no <bleed> in these engines)
    x = sum((cg[0] - v) / 12 for v in x_in) / count
    z = sum((cg[2] - v) / 12 for v in z_in) / count
    assert float(r.deck["x_F"].split()[0]) == pytest.approx(x, rel=1e-13, abs=1e-13)
    assert float(r.deck["z_F"].split()[0]) == pytest.approx(z, rel=1e-13, abs=1e-13)
    assert float(r.deck["y_F"].split()[0]) == pytest.approx(-cg[1] / 12, abs=1e-13)
    assert r.throttle_max == top
    if name in ("f16", "F4N"):
        assert any("afterburner" in n for n in r.notes)


def test_pitched_thruster_is_alpha_F():
    """The F80C's thruster pitched 0.03 deg: α_F = 0.03 deg (FGForce: (cos p, 0, −sin p))."""
    d = _engines("F80C").deck
    assert float(d["alpha_F"].split()[0]) == pytest.approx(math.radians(0.03), rel=1e-15)


@pytest.mark.parametrize(
    ("name", "line"),
    [
        (
            "c172p",
            "JSBSim aircraft 'c172': propulsion/engine[1]: a piston engine (<piston_engine> in 'eng_io320') is not imported",
        ),
        (
            "X15",
            "JSBSim aircraft 'North American X-15': propulsion/engine[1]: a rocket engine (<rocket_engine> in 'XLR99') is not imported",
        ),
    ],
)
def test_engine_refusals(name, line):
    root = aircraft(name)
    r = engine_block(root, engine_loader(name), (0.0, 0.0, 0.0))
    assert r.deck is None and r.refusals == [line]


def test_engineless_aircraft_have_no_propulsion():
    r = _engines("SGS")
    assert r.deck is None and r.refusals == [] and r.throttle_max is None


def _controls(name):
    root = aircraft(name)
    aero = root.find("aerodynamics")
    props = {(e.text or "").strip() for e in aero.iter() if e.tag in ("property", "independentVar")}
    return control_map(
        root, system_loader(name), props, engines=bool(root.findall("propulsion/engine"))
    )


_DEG = 180.0 / math.pi


def test_737_control_map():
    r = _controls("737")
    assert r.substitutions == {
        "fcs/elevator-pos-rad": ("elevator", 1.0),
        "fcs/left-aileron-pos-rad": ("aileron", 1.0),
        "fcs/rudder-pos-rad": ("rudder", 1.0),
        "fcs/mag-elevator-pos-rad": ("abs(elevator)", 1.0),
        "fcs/flap-pos-norm": ("flap_pos_norm", 1.0),
        "fcs/speedbrake-pos-norm": ("speedbrake_pos_norm", 1.0),
        "fcs/spoiler-pos-norm": ("spoiler_pos_norm", 1.0),
        "gear/gear-pos-norm": ("gear_pos_norm", 1.0),
    }
    c = r.controls
    assert c["throttle"] == {"min": 0.0, "max": 1.0}
    assert c["elevator"] == {"min": "-0.3 rad", "max": "0.3 rad"}
    assert c["aileron"] == {"min": "-0.35 rad", "max": "0.35 rad"}
    assert c["gear_pos_norm"] == {"min": 0.0, "max": 1.0, "value": 0.0}
    assert r.warnings == [
        "JSBSim aircraft '737': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: "
        "fcs/rudder-pos-rad ← 'Rudder Control' ← 'Rudder Sum' ← 'Yaw Damper Final' ← "
        "'Yaw Damper' ← velocities/r-aero-rad_sec; JSBSim's own modes include this feedback, "
        "the imported deck's (FCS bypassed) do not"
    ]
    assert r.refusals == []


def test_normalised_elevator_maps():
    """787-8: the normalisation has no <domain> (default ±1): norm = rad; global5000: rad/0.35."""
    s787, sg5 = _controls("787-8").substitutions, _controls("global5000").substitutions
    # the global5000's elevator is fed the climb rate by its autopilot's altitude hold,
    # through a switch that is off unless engaged: the chain says so
    assert (
        "fcs/elevator-pos-rad ← 'Elevator Control' ← 'Pitch Trim Sum' ← 'fcs/elevator' ← "
        "'fcs/altitude-hold-pid' ← 'fcs/ap-alt-hold-switch' (a switch) ← 'fcs/hdot-error' ← "
        "velocities/h-dot-fps;"
    ) in _controls("global5000").warnings[1]
    assert s787["fcs/elevator-pos-norm"] == ("elevator", 1.0)
    assert sg5["fcs/elevator-pos-norm"] == ("elevator", 1 / 0.35)
    assert s787["fcs/flap-pos-deg"] == ("flap_pos", _DEG)
    assert _controls("787-8").controls["flap_pos"] == {
        "min": "0.0 deg",
        "max": "35.0 deg",
        "value": "0.0 deg",
    }


def test_f16_control_map():
    r = _controls("f16")
    s = r.substitutions
    assert s["fcs/aileron-pos-rad"] == ("aileron", 1.0)
    assert s["fcs/lef-pos-rad"] == ("lef_pos", 1.0)
    assert s["fcs/flaperon-mix-rad"] == ("flaperon_mix", 1.0)
    assert s["fcs/speedbrake-pos-rad"] == ("speedbrake_pos", 1.0)
    assert r.controls["elevator"] == {"min": "-0.436 rad", "max": "0.436 rad"}
    assert r.controls["rudder"] == {"min": "-0.524 rad", "max": "0.524 rad"}
    assert r.warnings[2] == (
        "JSBSim aircraft 'General Dynamics F-16A': the aero reads fcs/speedbrake-pos-rad, "
        "which no FCS or system component writes (0.0 in JSBSim): held control "
        "speedbrake_pos at 0.0"
    )
    # the leading- and trailing-edge flaps are switches on α and the calibrated airspeed
    assert r.warnings[1] == (
        "JSBSim aircraft 'General Dynamics F-16A': fcs/lef-pos-rad (held control lef_pos) is "
        "fed a state through the FCS: fcs/lef-pos-rad ← 'fcs/lef-pos-rad' (a switch on "
        "aero/alpha-rad) ← aero/alpha-rad; the deck holds it at its value"
    )
    assert "(a switch on velocities/vc-kts) ← velocities/vc-kts;" in r.warnings[0]
    fed = [w.split(": ", 1)[1].split(" (")[0] for w in r.warnings]
    assert fed[:2] + fed[3:] == [
        "fcs/flaperon-mix-rad", "fcs/lef-pos-rad", "elevator", "aileron", "rudder"
    ]  # fmt: skip
    assert "← aero/alpha-rad;" in r.warnings[3]


def test_f4n_and_b747_control_maps():
    f4n, b747 = _controls("F4N"), _controls("B747")
    assert f4n.substitutions["systems/BLC/active"] == ("blc_active", 1.0)
    assert f4n.controls["blc_active"] == {"min": 0.0, "max": 1.0, "value": 0.0}
    assert f4n.controls["elevator"] == {"min": "-0.35 rad", "max": "0.3 rad"}
    assert b747.controls["elevator"] == {"min": "-0.35 rad", "max": "0.175 rad"}
    assert b747.substitutions["fcs/flap-pos-deg"] == ("flap_pos", _DEG)
    assert b747.controls["flap_pos"] == {"min": "0.0 deg", "max": "30.0 deg", "value": "0.0 deg"}
    assert len(f4n.warnings) == 2 and len(b747.warnings) == 1
    assert f4n.warnings[0] == (  # the boundary-layer control switches on the engine's N2
        "JSBSim aircraft 'F4N': systems/BLC/active (held control blc_active) is fed the "
        "engines through the FCS: systems/BLC/active ← 'systems/BLC/switch' (a switch on "
        "propulsion/engine[0]/n2) ← propulsion/engine[0]/n2; the deck holds it at its value"
    )
    assert "Yaw Damper Beta' ← aero/beta-rad" in b747.warnings[0]


def test_an_unwritten_gear_is_held_down_as_jsbsim_keeps_it():
    """sgs233: nothing writes gear/gear-pos-norm, JSBSim's FGFCS keeps it at 1 (fixed gear)."""
    r = _controls("sgs233")
    assert r.controls["gear_pos_norm"] == {"min": 0.0, "max": 1.0, "value": 1.0}
    assert (
        "JSBSim aircraft 'sgs233': the aero reads gear/gear-pos-norm, which no FCS or system "
        "component writes (1.0 in JSBSim): held control gear_pos_norm at 1.0"
    ) in r.warnings


def test_f22_thrust_norm_is_held_with_a_warning_that_the_engines_feed_it():
    r = _controls("F22".lower())
    assert r.substitutions["fcs/thrust-norm"] == ("thrust_norm", 1.0)
    assert r.controls["thrust_norm"] == {"min": 0.0, "max": 1.5, "value": 0.0}
    assert (
        "JSBSim aircraft 'General Dynamics F-22A': fcs/thrust-norm (held control thrust_norm) "
        "is fed the engines through the FCS: fcs/thrust-norm ← 'fcs/thrust-normalized' ← "
        "propulsion/engine/thrust-lbs; the deck holds it at its value"
    ) in r.warnings


def test_t38_refused():
    r = _controls("T38")
    assert r.refusals[0] == (
        "JSBSim aircraft 'T38': the aero reads fcs/elevator-pos-norm, which the FCS does not "
        "derive statically from a surface position (written from fcs/pitch-feel): the "
        "surfaces cannot be bypassed"
    )


_THRUST_SCRIPT = """
import json, sys, jsbsim
fdm = jsbsim.FGFDMExec(sys.argv[1]); fdm.set_debug_level(0); fdm.load_model(sys.argv[2])
fdm["ic/h-sl-ft"] = float(sys.argv[3]); fdm["ic/mach"] = float(sys.argv[4])
fdm["propulsion/set-running"] = -1
n = fdm.get_propulsion().get_num_engines()
for i in range(n):
    fdm[f"fcs/throttle-cmd-norm[{i}]"] = float(sys.argv[5])
fdm.run_ic()  # integration suspended: FGTurbine's Trim phase, N2 at its steady value
keys = ["forces/fbx-prop-lbs", "forces/fby-prop-lbs", "forces/fbz-prop-lbs",
        "moments/l-prop-lbsft", "moments/m-prop-lbsft", "moments/n-prop-lbsft",
        "velocities/mach", "atmosphere/density-altitude", "fcs/throttle-pos-norm"]
print(json.dumps({k: fdm[k] for k in keys}))
"""


def _clamped(table: dict, mach: float, h_ft: float) -> float:
    """JSBSim's 2-D table lookup: bilinear in the cell, clamped at the ends (no extrapolation)."""
    rows, cols = table["breakpoints"]["Mach"], table["breakpoints"]["H"]

    def cell(bps, x):
        x = min(max(x, bps[0]), bps[-1])
        i = max(k for k in range(len(bps) - 1) if bps[k] <= x) if x < bps[-1] else len(bps) - 2
        return i, (x - bps[i]) / (bps[i + 1] - bps[i])

    (i, fr), (j, fc) = cell(rows, mach), cell(cols, h_ft)
    d = table["data"]
    top = d[i][j] + fc * (d[i][j + 1] - d[i][j])
    bottom = d[i + 1][j] + fc * (d[i + 1][j + 1] - d[i + 1][j])
    return top + fr * (bottom - top)


@pytest.mark.parametrize(
    "name", ["737", "B747", "MD11", "F80C", "f16", "787-8", "global5000", "A4"]
)
@pytest.mark.parametrize(
    ("h_ft", "mach", "throttle"), [(12000.0, 0.55, 0.7), (30000.0, 0.78, 0.9), (0.0, 0.2, 0.3)]
)
def test_engine_block_forces_and_moments_equal_jsbsims(name, h_ft, mach, throttle):
    """The block's steady thrust along its line through r̄, summed: JSBSim's propulsion
    forces and moments about the CG (forces/f*-prop-lbs, moments/*-prop-lbsft), 1e-10.

    The deck's throttle is the engines' position: the f16's FCS doubles the pilot's
    command (afterburner above 0.5), so JSBSim is given half of it there."""
    command = throttle / 2 if name == "f16" else throttle
    out = subprocess.run(
        [sys.executable, "-c", _THRUST_SCRIPT, str(ROOT), name, str(h_ft), str(mach), str(command)],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    ref = json.loads(out.stdout.strip().splitlines()[-1])
    d = _engines(name).deck
    t = d["steady_turbine"]
    m, h = ref["velocities/mach"], ref["atmosphere/density-altitude"]
    mt, n2 = float(t["milthrust"].split()[0]), ref["fcs/throttle-pos-norm"]
    assert n2 == pytest.approx(throttle, rel=1e-15)
    idle = mt * _clamped(t["idle"], m, h)
    bleed = t.get("bleed", 0.0)  # (the 737's CFM56: 0.04)
    per_engine = (idle + (mt - idle) * _clamped(t["military"], m, h) * n2 * n2) * (1 - bleed)
    total = t["count"] * per_engine
    a, b = float(d["alpha_F"].split()[0]), float(d["beta_F"].split()[0])
    f = (total * math.cos(a) * math.cos(b), total * math.sin(b), -total * math.sin(a) * math.cos(b))
    r = [float(d[k].split()[0]) for k in ("x_F", "y_F", "z_F")]
    mom = (r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0])
    scale_f, scale_m = abs(total), abs(total) * max(1.0, math.hypot(*r))
    for k, v in zip(("fbx", "fby", "fbz"), f, strict=True):
        assert abs(v - ref[f"forces/{k}-prop-lbs"]) <= 1e-10 * scale_f, (k, v, ref)
    for k, v in zip("lmn", mom, strict=True):
        assert abs(v - ref[f"moments/{k}-prop-lbsft"]) <= 1e-10 * scale_m, (k, v, ref)


_BASE = Path(__file__).resolve().parents[1] / "aircraft" / "a310.yaml"
_UNPHYSICAL = {"787-8", "A4", "MD11", "f22", "global5000"}


@pytest.mark.parametrize("name", IMPORTABLE)
def test_the_blocks_load_with_symflights_deck_loader(name):
    """The A310 deck with an imported aircraft's ``mass:`` (where physical) and
    ``controls:`` loads: names, kinds, units and ranges are what the loader takes."""
    yaml = pytest.importorskip("yaml")
    from symflight.io.deck import load_deck_text

    root = aircraft(name)
    deck = yaml.safe_load(_BASE.read_text())
    r = _controls(name)
    controls = dict(r.controls)
    for k in ("elevator", "aileron", "rudder"):
        controls.setdefault(k, deck["controls"][k])
    deck["controls"] = controls
    mass = mass_properties(root)
    if name not in _UNPHYSICAL:
        deck["mass"] = mass.deck
    loaded = load_deck_text(yaml.safe_dump(deck, sort_keys=False, allow_unicode=True), name)

    def si(v):  # "40.0 deg" -> rad, "0.4 rad" -> 0.4, fractions as they are
        if not isinstance(v, str):
            return v
        number, unit = v.split()
        return float(number) * (math.pi / 180 if unit == "deg" else 1.0)

    expected = tuple(
        (
            k,
            "angle" if isinstance(c["min"], str) else "fraction",
            si(c["min"]),
            si(c["max"]),
            si(c["value"]),
        )
        for k, c in controls.items()
        if k not in ("throttle", "elevator", "aileron", "rudder")
    )
    assert loaded.held_controls == expected
    for k in ("throttle", "elevator", "aileron", "rudder"):
        if k in r.controls:
            for end in ("min", "max"):
                assert loaded.values[f"controls.{k}.{end}"] == si(r.controls[k][end]), (k, end)
    if name not in _UNPHYSICAL:
        slug = 14.593902937206364  # kg, symflight's slug
        assert loaded.values["mass.m"] == pytest.approx(
            float(mass.deck["m"].split()[0]) * slug, rel=1e-15
        )
