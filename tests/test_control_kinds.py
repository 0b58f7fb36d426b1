"""The kinds of a declared control: ``angle`` (deg), ``fraction`` (%) and ``number``.

A ``number`` (JSBSim's ground-effect height ratio ``h_b_mac``, a gear position …) is
read, written and shown as a plain number: ``controls.h_b_mac: {min: 0, max: 100, value:
10, kind: number}``, ``-c h_b_mac=0.5``, the one-line condition ``h_b_mac=0.5`` (where a
fraction reads ``50 %``), the trim table, JSON, the report and studies.  Each kind's held
value acts as the same drag term folded into C_D0 (the reference, written here).  Also:
an engine-less deck's ``-c gamma=…`` says why it is not a condition (its trims glide).
"""

from __future__ import annotations

import json
import math

import pytest
import yaml
from conftest import ROOT
from test_no_propulsion import GLIDER  # (the same engine-less deck)

import symflight as sf
from symflight.analysis.conditions import ConditionError, parse_value
from symflight.cli import main
from symflight.io.deck import load_deck_text
from symflight.report.content import condition_text
from symflight.report.data import build_report
from symflight.study import load_study
from symflight.study.compute import compute_points, context

BASE = (ROOT / "aircraft" / "a310.yaml").read_text()
CD_LINE = "  CD: {zero: 0.0175, k1: 0, k2: 0.06}"
CD0 = 0.0175
#: the drag term's factor per unit of the control (C_D = C_D0 + K·ctl)
K = 0.002
CONDITION = {"V": 200.0, "H": 3000.0}
AT = ["-c", "V=200", "-c", "H=3000"]
NUMBER = "{min: 0, max: 100, value: 10, kind: number}"


def deck_text(control: str, name: str = "ctl") -> str:
    """The A310 with a declared control ``name`` (default ``ctl``) (``control``: its block) in a drag term."""
    assert CD_LINE in BASE and "controls:\n" in BASE
    text = BASE.replace(
        CD_LINE, f"{CD_LINE[:-1]}, terms: {{held: {{value: {K}, times: {{{name}: 1}}}}}}}}"
    )
    return text.replace("controls:\n", f"controls:\n  {name}: {control}\n")


def write(tmp_path, control: str, name: str = "ctl"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(deck_text(control, name))
    return path


def folded_alpha(x_si: float) -> float:
    """The trim's α of the plain A310 with the term's drag at ``x_si`` folded into C_D0."""
    deck = sf.load_deck(ROOT / "aircraft" / "a310.yaml", {"aero.CD.zero": CD0 + K * x_si})
    return sf.trim(sf.build_model(deck), **CONDITION).states["alpha"]


#: kind, the control's block, -c value (None: the deck's value), its SI value, the
#: condition as the one-line trim text shows it, the trim table's row
KINDS = [
    (
        "angle",
        "{min: 0 deg, max: 40 deg}",
        "10deg",
        math.radians(10),
        "ctl=10 deg",
        ["10.0000", "deg"],
    ),
    (
        "angle",
        "{min: 0 deg, max: 40 deg, value: 5 deg}",
        None,
        math.radians(5),
        "ctl=5 deg",
        ["5.0000", "deg"],
    ),
    ("fraction", "{min: 0, max: 1}", "0.5", 0.5, "ctl=50 %", ["50.000", "%"]),
    ("fraction", "{min: 0 %, max: 100 %}", "25%", 0.25, "ctl=25 %", ["25.000", "%"]),
    ("number", NUMBER, "0.5", 0.5, "ctl=0.5", ["0.5"]),
    ("number", NUMBER, "2.25", 2.25, "ctl=2.25", ["2.25"]),
    ("number", "{min: 0, max: 100, value: 4, kind: number}", None, 4.0, "ctl=4", ["4"]),
    ("number", "{min: -1, max: 1, kind: number}", "-0.125", -0.125, "ctl=-0.125", ["-0.125"]),
]


@pytest.mark.parametrize(("kind", "block", "given", "si", "line", "row"), KINDS)
def test_the_kinds_through_symflight_trim(tmp_path, capsys, kind, block, given, si, line, row):
    path = write(tmp_path, block)
    deck = sf.load_deck(path)
    assert deck.held_controls[0][:2] == ("ctl", kind)
    argv = ["trim", str(path), *AT, *(["-c", f"ctl={given}"] if given is not None else [])]
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1] == f"trim at V=200 m/s, H=3000 m, {line}"
    (shown,) = [r.split()[1:] for r in lines if r.split()[:1] == ["ctl"]]
    assert shown == row
    assert main([*argv, "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["condition"]["ctl"] == pytest.approx(si, rel=1e-15)
    assert record["trim"]["controls"]["ctl"] == pytest.approx(si, rel=1e-15)
    assert record["units"]["controls"]["ctl"] == ("rad" if kind == "angle" else "-")
    # the held value acts: the trim's α is that of C_D0 raised by K·ctl (to rounding)
    assert record["trim"]["states"]["alpha"] == pytest.approx(folded_alpha(si), abs=1e-12)


def test_the_one_line_trim_text_and_the_written_deck(tmp_path):
    path = write(tmp_path, NUMBER, "h_b_mac")
    deck = sf.load_deck(path)
    assert deck.held_controls == (("h_b_mac", "number", 0.0, 100.0, 10.0),)
    op = sf.trim(sf.build_model(deck), **CONDITION, h_b_mac="0.5")
    assert str(op).startswith("trim of Airbus A310 at V=200 m/s, H=3000 m, h_b_mac=0.5: ")
    dumped = deck.spec.model_dump()["controls"]["h_b_mac"]
    assert dumped == {"min": 0.0, "max": 100.0, "value": 10.0, "kind": "number"}
    # written back, it reads the same (a number stays a number, not a fraction)
    tree = yaml.safe_load(path.read_text())
    tree["controls"]["h_b_mac"] = dumped
    again = load_deck_text(yaml.safe_dump(tree, sort_keys=False), "again.yaml")
    assert again.held_controls == deck.held_controls
    # without kind: number the same numbers read as a fraction (as before)
    inferred = sf.load_deck(write(tmp_path, "{min: 0, max: 100, value: 10}", "h_b_mac"))
    assert inferred.held_controls == (("h_b_mac", "fraction", 0.0, 100.0, 10.0),)


def _number_var(tmp_path):
    model = sf.build_model(sf.load_deck(write(tmp_path, NUMBER, "h_b_mac")))
    return model.spec.condition("h_b_mac"), model.options


@pytest.mark.parametrize(
    ("text", "value"), [("0.5", 0.5), (2, 2.0), ("1e-3", 1e-3), (" 7 ", 7.0), ("100", 100.0)]
)
def test_c_parsing_of_a_number(tmp_path, text, value):
    var, options = _number_var(tmp_path)
    assert parse_value(var, text, options) == value


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("5deg", "expected a number, found '5deg' (an angle)"),
        ("3 ft", "expected a number, found '3 ft' (a length)"),
        ("abc", "expected a number, found 'abc'"),
        ("150", "expected a held control h_b_mac from 0 to 100, found '150'"),
        ("-1", "expected a held control h_b_mac from 0 to 100, found '-1'"),
        ("nan", "expected a finite number, found 'nan'"),
    ],
)
def test_bad_number_values_are_one_line_errors(tmp_path, capsys, text, message):
    var, options = _number_var(tmp_path)
    with pytest.raises(ConditionError) as info:
        parse_value(var, text, options)
    assert info.value.message == message
    path = tmp_path / "h_b_mac.yaml"
    assert main(["trim", str(path), *AT, "-c", f"h_b_mac={text}"]) == 2
    assert capsys.readouterr().err == f"symflight: error: -c h_b_mac={text}: {message}\n"


@pytest.mark.parametrize(
    ("block", "message"),
    [
        (
            "{min: 0, max: 100, kind: numbr}",
            "controls.h_b_mac.kind: expected one of 'angle', 'fraction', 'number', "
            "found 'numbr' (did you mean 'number'?)",
        ),
        (
            "{min: 0, max: 100, value: 5 deg, kind: number}",
            "controls.h_b_mac.value: expected a number, found '5 deg' (an angle)",
        ),
        (
            "{min: 0, max: 100, value: 150, kind: number}",
            "controls.h_b_mac.value: expected a value from min 0 to max 100, found 150",
        ),
        (
            "{min: 10, max: 1, kind: number}",
            "controls.h_b_mac: expected min < max, found min 10 >= max 1",
        ),
    ],
)
def test_bad_number_controls_in_a_deck_are_one_line(tmp_path, block, message):
    with pytest.raises(sf.DeckError) as info:
        load_deck_text(deck_text(block, "h_b_mac"), "d.yaml")
    text = str(info.value)
    assert "\n" not in text and text.endswith(message), text


def test_a_table_unit_of_the_wrong_kind_for_a_number(tmp_path):
    text = deck_text(NUMBER, "h_b_mac").replace(
        f"held: {{value: {K}, times: {{h_b_mac: 1}}}}",
        "g: {table: {breakpoints: {h_b_mac: [0, 1]}, units: {h_b_mac: deg}, data: [0, 1]}}",
    )
    with pytest.raises(sf.DeckError) as info:
        load_deck_text(text, "d.yaml")
    assert str(info.value).endswith(
        "aero.CD.terms.g.table.units.h_b_mac: expected a unit of a number (the declared "
        "control h_b_mac is a number), found 'deg'"
    )


@pytest.mark.parametrize(
    "inputs",
    ["grid:\n  h_b_mac: [0.5, 2.25]\n", "cases:\n  - {h_b_mac: 0.5}\n  - {h_b_mac: 2.25}\n"],
)
def test_a_study_over_a_number_control(tmp_path, inputs):
    path = write(tmp_path, NUMBER, "h_b_mac")
    study = tmp_path / "s.yaml"
    study.write_text(
        f"aircraft: {path}\n{inputs}condition: {{V: 200 m/s, H: 3000 m}}\noutputs: [trim]\n"
    )
    plan = load_study(study)
    assert "h_b_mac" in plan.condition_names and plan.input_units["h_b_mac"] == "-"
    cols = compute_points(context(plan), 0, plan.n_points)
    for k, value in enumerate((0.5, 2.25)):
        assert cols["h_b_mac"][k] == value
        assert cols["alpha"][k] == pytest.approx(folded_alpha(value), abs=1e-12)


def test_a_study_refuses_a_number_in_degrees(tmp_path):
    path = write(tmp_path, NUMBER, "h_b_mac")
    study = tmp_path / "s.yaml"
    study.write_text(
        f"aircraft: {path}\ngrid:\n  h_b_mac: [0.5, 2 deg]\n"
        "condition: {V: 200 m/s, H: 3000 m}\noutputs: [trim]\n"
    )
    with pytest.raises(sf.StudyError) as info:
        load_study(study)
    assert str(info.value).endswith("grid.h_b_mac[1]: expected a number, found '2 deg' (an angle)")


def test_the_report_shows_a_number_as_one_and_a_fraction_in_percent(tmp_path):
    number = sf.load_deck(write(tmp_path, NUMBER, "h_b_mac"))
    fraction = sf.load_deck(write(tmp_path, "{min: 0, max: 1}", "gear"))
    a = build_report(number, {**CONDITION, "h_b_mac": 0.5}, responses=False).data
    b = build_report(fraction, {**CONDITION, "gear": 0.5}, responses=False).data
    assert a["trim_summary"]["h_b_mac"] == 0.5 and "h_b_mac_percent" not in a["trim_summary"]
    assert b["trim_summary"]["gear_percent"] == pytest.approx(50.0, rel=1e-15)
    assert a["declaration"]["signals"]["h_b_mac"]["display"] == "-"
    assert condition_text(a).endswith("h_b_mac = 0.5")
    assert condition_text(b).endswith("gear = 50 %")


# ------------------------------------------------------------------ an engine-less deck
GLIDE = "(the deck has no propulsion: γ is solved for, the trims glide)"


@pytest.mark.parametrize("model", ["longitudinal", "six_dof"])
def test_a_gliders_gamma_says_why(tmp_path, capsys, model):
    path = tmp_path / "glider.yaml"
    path.write_text(yaml.safe_dump(GLIDER, sort_keys=False))
    argv = ["trim", str(path), "--model", model, "-c", "V=30", "-c", "H=1000", "-c", "gamma=0"]
    assert main(argv) == 2
    assert capsys.readouterr().err == (
        "symflight: error: -c gamma=0: unknown condition 'gamma'; expected one of: V, H, "
        f"Mach, EAS, CAS {GLIDE}\n"
    )
    with pytest.raises(sf.UsageError, match=r"the trims glide\)$"):
        sf.trim(sf.build_model(sf.load_deck(path), model), V=30.0, H=1000.0, gamma=0.0)
    # a powered deck's unknown name keeps its message (no such note)
    assert main(["trim", str(ROOT / "aircraft" / "a310.yaml"), *AT, "-c", "gama=0"]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'gamma'?" in err and "propulsion" not in err


@pytest.mark.parametrize(
    ("inputs", "where"),
    [
        ("condition: {V: 30, H: 1000, gamma: 0}\n", "condition.gamma: unknown condition"),
        (
            "condition: {V: 30, H: 1000}\ngrid: {gamma: [0, 1]}\n",
            "grid.gamma: unknown condition or deck path",
        ),
    ],
)
def test_a_gliders_gamma_in_a_study_says_why(tmp_path, inputs, where):
    path = tmp_path / "glider.yaml"
    path.write_text(yaml.safe_dump(GLIDER, sort_keys=False))
    study = tmp_path / "s.yaml"
    study.write_text(f"aircraft: {path}\n{inputs}outputs: [trim]\n")
    with pytest.raises(sf.StudyError) as info:
        load_study(study)
    assert f"{where} {GLIDE}; expected one of: V, H, Mach, EAS, CAS" in str(info.value)


def test_an_imported_ground_effect_height_is_a_number(tmp_path, capsys):
    """The imported 737's h_b_mac (kind: number): ``-c h_b_mac=0.5`` reads 0.5, in ground
    effect (JSBSim's kCLge 1.019 and kCDge 0.928 there: less α than out of it)."""
    pytest.importorskip("jsbsim")
    out = tmp_path / "737.yaml"
    assert main(["import-jsbsim", "737", "--out", str(out)]) == 0
    capsys.readouterr()
    deck = sf.load_deck(out)
    (ge,) = [h for h in deck.held_controls if h[0] == "h_b_mac"]
    assert ge == ("h_b_mac", "number", 0.0, 100.0, 10.0)
    argv = ["trim", str(out), "-c", "V=120", "-c", "H=300", "--json"]
    assert main([*argv, "-c", "h_b_mac=0.5"]) == 0
    near = json.loads(capsys.readouterr().out)
    assert main(argv) == 0
    far = json.loads(capsys.readouterr().out)
    assert near["condition"]["h_b_mac"] == 0.5 and far["condition"]["h_b_mac"] == 10.0
    assert near["trim"]["states"]["alpha"] < far["trim"]["states"]["alpha"]
    assert main(["trim", str(out), "-c", "V=120", "-c", "H=300", "-c", "h_b_mac=0.5"]) == 0
    assert capsys.readouterr().out.splitlines()[1].endswith(", h_b_mac=0.5")
