"""symflight import-jsbsim: safe XML, the aerodynamics as terms, refusals, the command.

The importer's parts from other modules (mass, engines, control map) are replaced by
the small fakes of tests/jsbsim_fakes.py where the real ones are missing, so that these
tests check the XML reading, the aerodynamics and the command on their own.
"""

from __future__ import annotations

import importlib
import math
import os
import sys
import types

import pytest
import yaml

from symflight.errors import DeckError

sys.path.insert(0, os.path.dirname(__file__))
import jsbsim_fakes as fakes  # noqa: E402

DATA = os.path.join(os.path.dirname(__file__), "data", "jsbsim")


def _install_fakes() -> None:
    for module, attr, fn in (
        ("mass", "mass_properties", fakes.mass),
        ("engines", "engine_block", fakes.engines),
        ("fcs", "control_map", fakes.controls),
    ):
        name = f"symflight.io.jsbsim.{module}"
        try:
            importlib.import_module(name)
        except ImportError:
            fake = types.ModuleType(name)
            setattr(fake, attr, fn)
            sys.modules[name] = fake


_install_fakes()

from symflight.cli import main  # noqa: E402
from symflight.io.jsbsim.importer import Parts, import_aircraft  # noqa: E402
from symflight.io.jsbsim.writer import deck_text  # noqa: E402
from symflight.io.jsbsim.xmlio import parse_xml  # noqa: E402

PARTS = Parts(fakes.mass, fakes.engines, fakes.controls)


def _data(name: str) -> str:
    return os.path.join(DATA, name)


def _error(capsys, *argv: str) -> str:
    status = main(["import-jsbsim", *argv])
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1, err
    return err.strip()


# ----------------------------------------------------------------- bad XML, one line each
@pytest.mark.parametrize(
    ("fixture", "expected"),
    [
        (
            "laughs.xml",
            "laughs.xml:4: expected plain XML, found the entity declaration 'lol2' (only up to 100 internal entities of plain text, at most 200 characters, are read) (refused: XML is parsed safely)",
        ),
        (
            "external.xml",
            "external.xml:2: expected plain XML, found the entity declaration 'ext' (only up to 100 internal entities of plain text, at most 200 characters, are read) (refused: XML is parsed safely)",
        ),
        (
            "external_ref.xml",
            "external_ref.xml:3: expected well-formed XML, found undefined entity",
        ),
        ("deep.xml", "deep.xml:3: expected at most 60 levels of elements, found more"),
        (
            "missing_include.xml",
            "missing_include.xml:14: <aerodynamics file='no_such_aero'>: expected an included file, found no {DATA}/no_such_aero.xml",
        ),
        (
            "unknown_property.xml",
            "unknown_aero.xml:8: <property>: expected a property the import knows, found 'aero/stall-hyst-norm' (aircraft unknown_property: refused)",
        ),
        (
            "fourd.xml",
            "fourd_aero.xml:33: <independentVar>: expected a table of 1 to 3 variables, found axis4 (aircraft fourd: refused)",
        ),
    ],
)
def test_bad_xml_is_one_line_exit_2(capsys, tmp_path, fixture, expected):
    out = tmp_path / "deck.yaml"
    err = _error(capsys, _data(fixture), "--out", str(out))
    assert err == f"symflight: error: {DATA}/" + expected.replace("{DATA}", DATA)
    assert not out.exists()


def test_unknown_aircraft_and_root(capsys, tmp_path):
    out = str(tmp_path / "d.yaml")
    root = str(tmp_path)
    os.mkdir(tmp_path / "aircraft")
    err = _error(capsys, "nonesuch", "--root", root, "--out", out)
    assert err == (
        f"symflight: error: nonesuch: expected an aircraft folder of {root}/aircraft with "
        "nonesuch.xml, found none"
    )
    err = _error(capsys, "737", "--root", "/no/such/root", "--out", out)
    assert (
        err
        == "symflight: error: --root: expected a JSBSim root with an aircraft/ folder, found '/no/such/root'"
    )


def test_no_jsbsim_and_no_root_asks_for_root(capsys, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "jsbsim", None)  # (import jsbsim now fails)
    err = _error(capsys, "737", "--out", str(tmp_path / "d.yaml"))
    assert err.startswith("symflight: error: --root: the jsbsim package is not installed: give")


def test_flat_internal_entities_are_read():
    """As JSBSim's own systems/GNCUtilities.xml declares them (<!ENTITY on "1">)."""
    root = parse_xml(_data("entities.xml"))
    assert [e.text for e in root.iter("value")] == ["1", "0"]


# ----------------------------------------------------------------- the tiny aircraft
def test_sum_expanded_rates_and_a_3d_table(tmp_path, capsys):
    out = tmp_path / "tiny.yaml"
    assert main(["import-jsbsim", _data("sum_term.xml"), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "sum_term: imported 4 terms (CL 2, Cm 2)" in printed
    text = out.read_text()
    assert text.startswith("# symflight deck imported from JSBSim aircraft 'sum_term'")
    assert "\n# This aircraft:\n#   imported 4 terms (CL 2, Cm 2)\n" in text
    deck = yaml.safe_load(text)
    assert deck["aero"]["CL"]["terms"] == {
        "CLalpha_1": {"value": 5.5, "times": {"alpha": 1}},
        "CLalpha_2": {"value": 0.25},
    }
    cm = deck["aero"]["Cm"]["terms"]
    assert cm["Cmq"] == {"value": -12.0, "times": {"q_hat": 1}}
    table = cm["Cm3"]["table"]
    # JSBSim's axes: row alpha (deg), column Mach, table beta -> data[k_beta][i_alpha][j_Mach]
    assert list(table["breakpoints"]) == ["beta", "alpha", "Mach"]
    assert table["breakpoints"] == {"beta": [-0.1, 0.1], "alpha": [-10.0, 10.0], "Mach": [0.2, 0.8]}
    assert table["units"] == {"beta": "rad", "alpha": "deg"}
    assert table["data"] == [[[1.0, 2.0], [3.0, 4.0]], [[5.0, 6.0], [7.0, 8.0]]]
    assert table["clamp"] is True
    # AERORP (110, 0, 2) in, CG (100, 0, 0) in, structural -> body: x forward, z down
    assert deck["aero"]["reference"] == {"x": "-10.0 in", "y": "0.0 in", "z": "-2.0 in"}
    assert deck["geometry"] == {"S": "200.0 ft^2", "b": "30.0 ft", "c": "7.0 ft"}
    assert deck["atmosphere"] == {"model": "jsbsim", "altitude": "geometric"}
    assert main(["import-jsbsim", _data("sum_term.xml"), "--out", str(out), "--quiet"]) == 0
    assert capsys.readouterr().out == ""


def test_refused_scale_and_unpaired_rate(tmp_path):
    text = open(_data("tiny_aero.xml")).read()
    base = open(_data("base.xml")).read()
    cases = {
        # q̄ twice
        "<property>aero/alpha-rad</property>": "<property>aero/qbar-psf</property>",
        # q without ci2vel
        "<property>aero/ci2vel</property>": "",
        # an operation the terms cannot hold
        "<sum>": "<quotient>",
    }
    messages = []
    for old, new in cases.items():
        changed = text.replace(old, new, 1).replace(
            "</sum>", "</quotient>" if new == "<quotient>" else "</sum>"
        )
        (tmp_path / "a.xml").write_text(changed)
        (tmp_path / "x.xml").write_text(base.replace('file="tiny_aero"', 'file="a"'))
        with pytest.raises(DeckError) as info:
            import_aircraft(str(tmp_path / "x.xml"), None, PARTS)
        messages.append(str(info.value).split(": ", 1)[1])
    assert messages == [
        "<function> 'aero/coefficient/CLalpha': expected a product with aero/qbar-psf·metrics/Sw-sqft exactly once each, found aero/qbar-psf^2·metrics/Sw-sqft (aircraft x: refused)",
        "<function> 'aero/coefficient/Cmq': expected each rate with its factor aero/ci2vel (p̂ = p·b/(2V), q̂ = q·c̄/(2V)), found 0 aero/ci2vel and 1 rates (aircraft x: refused)",
        "<quotient>: expected product, sum, difference, value, property, table or abs, found <quotient> (aircraft x: refused)",
    ]


# ----------------------------------------------------------------- JSBSim's own aircraft
jsbsim = pytest.importorskip("jsbsim")
ROOT = jsbsim.get_default_root_dir()


def _import(name: str):
    imported = import_aircraft(name, ROOT, PARTS)
    text = deck_text(imported.deck, imported.comments, imported.header)
    assert yaml.safe_load(text) == imported.deck  # the writer keeps every number exactly
    return imported


def _counts(imported) -> dict[str, int]:
    aero = imported.deck["aero"]
    return {c: len(aero[c]["terms"]) for c in ("CD", "CY", "CL", "Cl", "Cm", "Cn") if c in aero}


def test_737_terms_and_values():
    deck = _import("737").deck
    aero = deck["aero"]
    assert _counts(_import("737")) == {"CD": 9, "CY": 1, "CL": 3, "Cl": 5, "Cm": 4, "Cn": 3}
    assert aero["CD"]["terms"]["CD0"]["table"] == {
        "breakpoints": {"alpha": [-1.57, -0.26, 0.0, 0.26, 1.57]},
        "units": {"alpha": "rad"},
        "data": [1.5, 0.042, 0.021, 0.042, 1.5],
        "clamp": True,
    }
    assert aero["CD"]["terms"]["CDi"] == {"value": 0.043, "times": {"CL_squared": 1, "kCDge": 1}}
    assert aero["Cm"]["terms"]["Cmq"] == {"value": -27.0, "times": {"q_hat": 1}}
    assert aero["Cm"]["terms"]["Cmadot"] == {"value": -16.0, "times": {"alphadot_hat": 1}}
    assert aero["Cl"]["terms"]["Clp"] == {"value": -0.4, "times": {"p_hat": 1}}
    assert (
        aero["functions"]["kCDge"]["terms"]["table"]["table"]["breakpoints"]["h_b_mac"][-1] == 0.8
    )
    # out of ground effect: above the last breakpoint of every table of h_b_mac (1.1)
    assert deck["controls"]["h_b_mac"] == {"min": 0, "max": 100.0, "value": 10.0, "kind": "number"}
    assert deck["geometry"] == {"S": "1171.0 ft^2", "b": "94.7 ft", "c": "12.31 ft"}
    assert aero["rates"] == {"length": "c", "factor": 2, "speed": "airspeed"}


def test_f16_b747_sgs():
    assert _counts(_import("f16")) == {"CD": 8, "CY": 6, "CL": 6, "Cl": 8, "Cm": 4, "Cn": 8}
    assert _counts(_import("B747")) == {"CD": 8, "CY": 1, "CL": 4, "Cl": 5, "Cm": 4, "Cn": 4}
    sgs = _import("SGS")
    assert _counts(sgs) == {"CD": 3, "CY": 3, "CL": 2, "Cl": 6, "Cm": 5, "Cn": 5}
    assert "propulsion" not in sgs.deck


def test_missing_length_divides_and_other_length_scales():
    """OV10's Lde lacks S (q̄·δe·0.2 lbf): its value / S; mk82's yawing moments read c̄
    for b: their value × c̄/b."""
    ov10 = _import("OV10")
    lde = ov10.deck["aero"]["CL"]["terms"]["Lde"]
    S = float(ov10.deck["geometry"]["S"].split()[0])
    assert lde["value"] == 0.2 / S
    mk82 = _import("mk82")
    geometry = {k: float(v.split()[0]) for k, v in mk82.deck["geometry"].items()}
    cnb = mk82.deck["aero"]["Cn"]["terms"]["Cnbeta"]
    # (a table term: the ratio is its scale; the mk82's b = c̄ = 0.9 ft, so 1, left out)
    assert geometry["b"] == geometry["c"] == 0.9
    assert "scale" not in cnb["table"] and cnb["times"] == {"beta": 1}
    assert any("Cnbeta: reads metrics/cbarw-ft for metrics/bw-ft" in line for line in mk82.summary)


@pytest.mark.parametrize(
    ("aircraft", "expected"),
    [
        (
            "ZLT-NT",
            "ZLT-NT.xml:672: <buoyant_forces>: expected no <buoyant_forces>: buoyant forces (gas cells) have no model here (aircraft ZLT-NT: refused)",
        ),
        (
            "f22",
            "f22.xml:2041: <property>: expected a property the import knows, found 'aero/betadot-rad_sec' (aircraft f22: refused)",
        ),
        (
            "c172p",
            "c172p.xml: <engine file='eng_io320'>: expected a turbine, found <piston_engine> (aircraft c172p: refused)",
        ),
        (
            "fokker100",
            "fokker100.xml:734: <property>: expected a property the import knows, found 'propulsion/engine[0]/reverser-angle-rad' (aircraft fokker100: refused)",
        ),
        (
            "Concorde",
            "Concorde.xml:1341: <aero_ref_pt_shift_x>: expected no <aero_ref_pt_shift_x> (the import has no such model) (aircraft Concorde: refused)",
        ),
    ],
)
def test_refused_aircraft(aircraft, expected):
    with pytest.raises(DeckError) as info:
        import_aircraft(aircraft, ROOT, PARTS)
    assert str(info.value) == os.path.join(ROOT, "aircraft", aircraft, expected)


def test_control_map_factors_in_tables_and_products():
    """property = factor × variable: a table's breakpoints in the property become
    breakpoint / factor in the variable's unit (deg where the factor is 180/π), a product's
    value is multiplied by the factor."""
    import xml.etree.ElementTree as ET

    from symflight.io.jsbsim.aero import aero_block

    xml = """<aerodynamics><axis name="LIFT"><function name="aero/coefficient/CLde">
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property>
        <property>fcs/elevator-pos-norm</property>
        <table><independentVar>fcs/elevator-pos-norm</independentVar>
          <tableData> -1 0.5
                       1 0.25 </tableData></table>
        <table><independentVar>fcs/flap-pos-deg</independentVar>
          <tableData>  0 1.0
                      40 2.0 </tableData></table>
      </product></function></axis></aerodynamics>"""
    subs = {
        "fcs/elevator-pos-norm": ("elevator", 1 / 0.35),
        "fcs/flap-pos-deg": ("flap", 180 / math.pi),
    }
    kinds = {"elevator": "angle", "flap": "angle"}
    result = aero_block(ET.fromstring(xml), "x", subs, kinds, {"S": 1.0, "b": 1.0, "c": 1.0})
    term = result.deck["CL"]["terms"]["CLde"]
    assert term["table"]["breakpoints"] == {"elevator": [-1 / (1 / 0.35), 1 / (1 / 0.35)]}
    assert term["table"]["units"] == {"elevator": "rad"}
    assert term["table"]["scale"] == 1 / 0.35
    assert term["times"] == {"elevator": 1, "CLde_table2": 1}
    flap = result.deck["functions"]["CLde_table2"]["terms"]["table"]["table"]
    assert flap["breakpoints"] == {"flap": [0.0, 40.0]} and flap["units"] == {"flap": "deg"}


# ----------------------------------------------------------------- with the real parts
def _real_parts():
    """The command's parts (io/jsbsim/{mass,engines,fcs}.py), or skip while one is a fake."""
    for module in ("mass", "engines", "fcs"):
        if not getattr(sys.modules[f"symflight.io.jsbsim.{module}"], "__file__", None):
            pytest.skip(f"io/jsbsim/{module}.py is not on this branch yet")
    from symflight.cli.import_jsbsim_cmd import PARTS as parts

    return parts


def _features_present() -> bool:
    """Whether the deck features issue 19 adds (clamp, functions, reference, the JSBSim
    atmosphere, the steady turbine) are on this branch: a tiny deck with them loads."""
    from symflight.io.deck import load_deck_text

    text = open(_data("features.yaml")).read()
    try:
        load_deck_text(text, "features.yaml")
    except DeckError:
        return False
    return True


@pytest.mark.parametrize(
    "aircraft",
    [
        "737",
        "A320",
        "B747",
        "F4N",
        "f16",
        # (the control map names the SGS's held fcs/elevator-pos-norm
        # 'fcs_elevator_pos_norm': 'elevator_pos_norm' would read as a typo of 'elevator')
        "SGS",
    ],
)
def test_imported_decks_load(aircraft, tmp_path, capsys):
    """symflight import-jsbsim writes a deck symflight's loader takes (once the deck
    features of issue 19 are all merged)."""
    _real_parts()
    if not _features_present():
        pytest.skip("the deck features of issue 19 are not all on this branch yet")
    from symflight.io.deck import load_deck

    out = tmp_path / f"{aircraft}.yaml"
    assert main(["import-jsbsim", aircraft, "--out", str(out)]) == 0
    assert f"{aircraft}: wrote {out}" in capsys.readouterr().out
    deck = load_deck(str(out))
    assert deck is not None


def test_global5000_reads_the_systems_entities():
    """global5000's FCS includes systems/GNCUtilities.xml, whose DTD declares flat
    entities: the control map reads it."""
    imported = import_aircraft("global5000", ROOT, _real_parts())
    assert _counts(imported) == {"CD": 8, "CY": 1, "CL": 4, "Cl": 5, "Cm": 4, "Cn": 4}


IMPORTED = [
    "737", "787-8", "A320", "A4", "B747", "F4N", "F80C", "MD11", "OV10", "T37", "XB-70",
    "f15", "f16", "global5000", "t6texan2", "SGS", "minisgs", "sgs126", "sgs233", "Shuttle",
    "mk82",
]  # fmt: skip


@pytest.mark.parametrize("aircraft", IMPORTED)
def test_terms_equal_jsbsims_functions(aircraft):
    """Every imported term, evaluated independently (tests/jsbsim_terms_check.py: plain
    clamped multilinear interpolation) and times q̄S (·b, ·c̄), sums to JSBSim's own value
    of the function it came from, at three states: 1e-12 relative."""
    import json
    import subprocess

    script = os.path.join(os.path.dirname(__file__), "jsbsim_terms_check.py")
    done = subprocess.run(
        [sys.executable, script, aircraft], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-2000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["diffs"] == []
    assert result["compared"] >= 3 * 9  # (the mk82 has 10 functions)
    assert result["worst"] < 1e-12


def test_large_file_and_include_loop_are_one_line(capsys, tmp_path):
    big = tmp_path / "big.xml"
    big.write_text("<fdm_config>" + " " * (1 << 20) + "</fdm_config>")
    err = _error(capsys, str(big), "--out", str(tmp_path / "d.yaml"))
    assert err == f"symflight: error: {big}: expected a file of at most 1024 kB, found a larger one"
    loop = tmp_path / "loop.xml"
    loop.write_text('<fdm_config><aerodynamics file="loop"/></fdm_config>')
    err = _error(capsys, str(loop), "--out", str(tmp_path / "d.yaml"))
    assert err == f"symflight: error: {loop}:1: expected at most 200 file= includes, found more"
