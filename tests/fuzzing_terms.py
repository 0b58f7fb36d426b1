"""Generated inputs for issue 18's surfaces: declared (held) controls and named terms.

Decks are the shipped ones with ``controls:`` entries added (a flap in degrees, a
speedbrake in percent, and junk: names of states, flight conditions, outputs and
variables, odd units, min > max, a value outside its range, YAML booleans, nothing,
lists) and ``terms:`` added to the coefficients (variables of the vocabulary, declared
controls, ``abs()`` of them and of nonsense, ``CL_squared`` in every coefficient,
powers 0, negative, huge, fractional, boolean; a value, a table, both or neither;
tables whose breakpoints name a declared control or ``abs()``, with ``units:``).  Command
lines give the held controls as ``-c`` (units, out of range, NaN/inf), ``--set`` the
terms' values and the controls' ranges, ``--wrt`` and ``--free`` named terms, and
studies vary a held control in ``grid``, ``cases`` and ``samples``.  The cases are
:class:`fuzzing.Case` and keep :func:`fuzzing.problems`'s properties; each file is
written as YAML flow text, so that ``yes``, ``~`` and ``.inf`` reach the parser as
written.
"""

from __future__ import annotations

from typing import Any

from fuzzing import _ENVELOPE, DECKS, TIME_LIMITS, Case
from fuzzing import _pick as _pick_or_junk
from hypothesis import strategies as st

from symflight.physics.variables import abs_of

TIME_LIMITS.update(terms=40.0, study_held=60.0)


def _pick(draw: st.DrawFn, sensible: list, junk: list, odds: int = 4) -> Any:
    """:func:`fuzzing._pick`; never junk where ``odds`` is 0."""
    return (
        draw(st.sampled_from(sensible)) if odds == 0 else _pick_or_junk(draw, sensible, junk, odds)
    )


#: declared controls: sensible (flap in degrees, speedbrake in percent), then junk
_CONTROLS_SENSIBLE = [
    "flap: {min: 0 deg, max: 40 deg, value: 0 deg}",
    "flap: {min: 0 deg, max: 40 deg, value: 10 deg}",
    "speedbrake: {min: 0 %, max: 100 %}",
    "speedbrake: {min: 0, max: 1, value: 0.25}",
    "slat: {min: -5 deg, max: 25 deg}",
]
_CONTROL_NAMES_JUNK = ["V", "H", "alpha", "Mach", "q", "gamma", "phi", "n", "EAS", "CL"]
_CONTROL_NAMES_JUNK += ["CL_squared", "abs(flap)", "yes", "~", "1", "''", "_x", "throttle_"]
_CONTROL_NAMES_JUNK += ["theta", "x", "rho", "p_hat", "elevatr", "'a b'", "T", "beta", "u"]
_CONTROL_BODIES_JUNK = [
    "{min: 40 deg, max: 0 deg}",
    "{min: 0 deg, max: 0 deg}",
    "{min: 0 deg, max: 40 deg, value: 50 deg}",
    "{min: 0 deg, max: 40 deg, value: -1 deg}",
    "{min: 0 kg, max: 40 kg}",
    "{min: 0 deg, max: 40 %}",
    "{min: 0 %, max: 150 %, value: 120 %}",
    "{min: nan, max: 1}",
    "{min: 0, max: .inf}",
    "{min: yes, max: no}",
    "{min: ~, max: 1}",
    "{min: [1], max: 1}",
    "~",
    "yes",
    "[0, 1]",
    "3",
    "{min: 0 deg, max: 40 deg, value: yes}",
    "{min: 0 deg, max: 40 deg, value: 1e400}",
    "{min: -1e308, max: 1e308}",
    "{min: 0 deg/s, max: 1 deg/s}",
    "{min: 0 deg, max: 40 deg, kind: fraction}",
    "{min: 0, max: 1, kind: angle}",
    "{min: 0 deg, max: 40 deg, extra: 1}",
    "{}",
]
#: the variables of a term: the vocabulary, the declared controls, abs(), junk
_VARIABLES = ["alpha", "beta", "elevator", "aileron", "rudder", "q_hat", "p_hat", "r_hat"]
_VARIABLES += ["alphadot_hat", "Mach", "H", "throttle", "flap", "speedbrake", "slat"]
_VARIABLES += ["abs(elevator)", "abs(flap)", "abs(beta)", "CL_squared", "abs(Mach)"]
_VARIABLES_JUNK = ["abs(abs(flap))", "abs()", "abs(nope)", "'abs(flap'", "ABS(flap)", "V"]
_VARIABLES_JUNK += ["abs(CL_squared)", "nope", "''", "~", "yes", "1", "'abs( flap )'", "CL"]
#: the controls a generated deck may declare
_DECLARABLE = ("flap", "speedbrake", "slat")
_POWERS = ["1", "1", "2", "3"]
_POWERS_JUNK = ["0", "-1", "11", "10", "1e9", "2.5", "2.0", "true", "~", "'1'", "[1]", "nan"]
_COEFFICIENTS = ["CL", "CD", "Cm", "CY", "Cl", "Cn"]
#: the first line of each coefficient in the shipped course decks (where terms go)
_TABLE_BREAKPOINTS = ["flap", "speedbrake", "abs(flap)", "alpha", "Mach", "abs(alpha)", "H"]
_TABLE_BREAKPOINTS_JUNK = ["CL_squared", "abs(abs(alpha))", "abs()", "throttle", "nope", "V"]
_UNITS = {"flap": "deg", "abs(flap)": "deg", "alpha": "deg", "speedbrake": "'%'", "H": "m"}
_UNITS_JUNK = ["kg", "'%'", "deg", "m/s", "~", "''"]


@st.composite
def control_entry(draw: st.DrawFn, junky: bool = True) -> str:
    """One ``controls:`` entry (sensible three times in five; always unless ``junky``)."""
    if not junky or draw(st.integers(0, 4)) < 3:
        return draw(st.sampled_from(_CONTROLS_SENSIBLE))
    name = draw(st.sampled_from(_CONTROL_NAMES_JUNK + ["flap", "speedbrake"]))
    body = _pick(
        draw, ["{min: 0 deg, max: 40 deg}", "{min: 0 %, max: 100 %}"], _CONTROL_BODIES_JUNK, 2
    )
    return f"{name}: {body}"


@st.composite
def times_text(draw: st.DrawFn, held: tuple[str, ...] = (), junky: bool = True) -> str:
    """A term's ``times``: a flow mapping of variables (the vocabulary's and the ``held``
    controls') to powers, or junk where ``junky``."""
    odds = 4 if junky else 0
    variables = [v for v in _VARIABLES if v not in _DECLARABLE] + [
        *held,
        *(f"abs({h})" for h in held),
    ]
    if junky and draw(st.integers(0, 12)) == 0:
        return draw(st.sampled_from(["~", "[]", "{}", "3", "yes"]))
    count = draw(st.integers(0, 3))
    items = []
    for _ in range(count):
        variable = _pick(draw, variables, _VARIABLES_JUNK + list(_DECLARABLE), odds)
        power = _pick(draw, _POWERS, _POWERS_JUNK, odds)
        items.append(f"{variable}: {power}")
    return "{" + ", ".join(items) + "}"


@st.composite
def table_text(draw: st.DrawFn, held: tuple[str, ...] = (), junky: bool = True) -> str:
    """A one-dimensional table, its breakpoint a variable (a declared control, abs()…)."""
    odds = 4 if junky else 0
    sensible = [v for v in _TABLE_BREAKPOINTS if (abs_of(v) or v) not in _DECLARABLE]
    sensible += [*held, *(f"abs({h})" for h in held)]
    variable = _pick(draw, sensible, _TABLE_BREAKPOINTS_JUNK + list(_DECLARABLE), odds)
    points = _pick(draw, ["[0, 40]", "[0, 1]", "[-10, 0, 10]"], ["[1, 0]", "[0]", "[]"], odds)
    size = points.count(",") + 1 if points != "[]" else 0
    data = ["[]", "[0.1]", "[0, 0.1]", "[0, 0.1, 0.2]"][size]
    data = _pick(draw, [data], ["[0, nan]", "[1]", "[0, 1e300]", "~"], odds)
    parts = [f"breakpoints: {{{variable}: {points}}}", f"data: {data}"]
    if variable in _UNITS and draw(st.booleans()):
        unit = _pick(draw, [_UNITS[variable]], _UNITS_JUNK, odds)
        parts.append(f"units: {{{variable}: {unit}}}")
    if junky and draw(st.integers(0, 5)) == 0:
        parts.append(f"symmetry: {{{variable}: {draw(st.sampled_from(['odd', 'even', 'x']))}}}")
    return "{" + ", ".join(parts) + "}"


@st.composite
def term_text(draw: st.DrawFn, held: tuple[str, ...] = (), junky: bool = True) -> str:
    """One named term: ``name: {value: …, times: {…}}`` or with a table (both, neither)."""
    odds = 4 if junky else 0
    name = _pick(draw, ["x", "x", "flap", "wave", "alpha", "zero"], ["~", "'a.b'", "1"], odds)
    shape = _pick(draw, ["value"] * 2 + ["table"], ["both", "neither", "junk"], odds)
    value = _pick(draw, ["0.1", "-0.05", "0.9", "1e-3"], ["nan", ".inf", "1e400", "yes"], odds)
    parts = []
    if shape in ("value", "both"):
        parts.append(f"value: {value}")
    if shape in ("table", "both"):
        parts.append(f"table: {draw(table_text(held, junky))}")
    if shape != "junk" and draw(st.integers(0, 3)):
        parts.append(f"times: {draw(times_text(held, junky))}")
    if shape == "junk":
        return (
            f"{name}: {draw(st.sampled_from(['~', '3', '[1]', '{valeu: 1}', '{value: 1, x: 2}']))}"
        )
    return f"{name}: {{{', '.join(parts)}}}"


def _with_terms(text: str, coefficient: str, terms: list[str]) -> str:
    """The deck ``text`` with ``terms`` added to the flow mapping of ``coefficient``."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith(f"  {coefficient}: {{") and line.rstrip().endswith("}"):
            lines[i] = line.rstrip()[:-1] + ", terms: {" + ", ".join(terms) + "}}"
            break
    return "\n".join(lines) + "\n"


@st.composite
def held_deck(draw: st.DrawFn) -> tuple[str, bytes, list[str]]:
    """(deck name, deck text with declared controls and named terms, the held names)."""
    name = draw(st.sampled_from(sorted(DECKS)))
    text = DECKS[name].read_text()
    junky = draw(st.integers(0, 2)) == 0  # (else every part sensible: the numerics run)
    entries = draw(st.lists(control_entry(junky), min_size=0, max_size=3))
    if not junky:  # one entry per name
        entries = list({e.split(":")[0]: e for e in entries}.values())
    if entries:
        text = text.replace("controls:\n", "controls:\n" + "".join(f"  {e}\n" for e in entries), 1)
    held = sorted({e.split(":")[0] for e in entries} & set(_DECLARABLE))
    for coefficient in draw(st.lists(st.sampled_from(_COEFFICIENTS), max_size=3, unique=True)):
        terms = draw(st.lists(term_text(tuple(held), junky), min_size=1, max_size=3))
        if not junky:
            terms = list({t.split(":")[0]: t for t in terms}.values())
        text = _with_terms(text, coefficient, terms)
    return name, text.encode(), held


#: a held control's value on the command line, by kind (sensible first)
_HELD_VALUES = {
    "flap": ["10deg", "0", "40 deg", "20°", "0.1"],
    "speedbrake": ["50%", "0.5", "100 %", "0"],
    "slat": ["5deg", "-5deg", "25deg"],
}
_HELD_JUNK = ["nan", "inf", "-inf", "1e400", "50deg", "-1deg", "150%", "20 kg", "abc", ""]
_HELD_JUNK += ["1e-320", "2 deg/s", "nan%", "1deg,2deg", "-0"]


@st.composite
def held_condition(draw: st.DrawFn, held: list[str]) -> list[str]:
    """``-c`` of held controls (declared or not: flap, speedbrake), sensible or junk."""
    argv: list[str] = []
    names = held + ["flap", "speedbrake"] if draw(st.integers(0, 5)) == 0 else held
    for name in draw(st.lists(st.sampled_from(names), max_size=2, unique=True)) if names else []:
        value = _pick(draw, _HELD_VALUES.get(name, ["1"]), _HELD_JUNK, 3)
        argv += ["-c", f"{name}={value}"]
    return argv


_TERM_PATHS = ["aero.CL.terms.x.value", "aero.CD.terms.x.value", "aero.Cm.terms.flap.value"]
_TERM_PATHS += ["controls.flap.value", "controls.flap.max", "controls.speedbrake.value"]
_TERM_PATHS += ["aero.CL.terms.x.times.flap", "aero.CL.terms.x", "aero.CL.terms", "controls.flap"]
_TERM_PATHS += ["aero.CL.terms.x.table.scale", "aero.CL.terms.nope.value"]
_TERM_SET_VALUES = ["1.0", "0", "-0.1", "nan", "abc", "1e300", "2 deg", "10deg", "50%", "2"]
_COMMANDS = ["trim", "trim", "linearize", "linearize", "sensitivity", "design", "check"]
_COMMANDS += ["report", "simulate"]


def _command_options(draw: st.DrawFn, command: str) -> list[str]:
    path = draw(st.sampled_from(_TERM_PATHS))
    if command == "sensitivity":
        return ["--wrt", path, "--top", "3"]
    if command == "design":
        free = path + draw(st.sampled_from(["", "", ":-1:1", ":1:-1", ":nan:"]))
        return ["--target", "short_period.zeta=0.5", "--free", free, "--max-time", "3"]
    if command == "linearize":
        return draw(st.sampled_from([[], ["--inputs", "throttle,elevator,flap"], ["--json"]]))
    if command == "check":
        return ["--fd"]
    if command == "report":
        return ["--out", "{dir}/r", "--format", "json"]
    if command == "simulate":
        pulse = draw(st.sampled_from(["flap=2deg,1s", "speedbrake=10%,1s", "elevator=1deg,1s"]))
        return ["--out", "{dir}/s", "--duration", "5", "--pulse", pulse]
    return draw(st.sampled_from([[], ["--json"], ["--model", "six_dof"]]))


@st.composite
def terms_case(draw: st.DrawFn) -> Case:
    """A command line on a deck with declared controls and named terms."""
    name, data, held = draw(held_deck())
    speeds, heights = _ENVELOPE[name]
    command = draw(st.sampled_from(_COMMANDS))
    argv = [command, "{dir}/deck.yaml", "-c", f"V={speeds[0]}", "-c", f"H={heights[0]}"]
    argv += draw(held_condition(held))
    if draw(st.integers(0, 2)) == 0:
        path = draw(st.sampled_from(_TERM_PATHS))
        argv += ["--set", f"{path}={draw(st.sampled_from(_TERM_SET_VALUES))}"]
    if command != "check" and draw(st.integers(0, 5)) == 0:
        argv += ["--model", "six_dof"] if "--model" not in argv else []
    argv += _command_options(draw, command)
    if command == "design" and draw(st.integers(0, 2)) == 0:
        argv += ["--write", "{dir}/designed.yaml"]
    return Case("terms", argv, {"deck.yaml": data})


_STUDY_CONTROLS = "  flap: {min: 0 deg, max: 40 deg}\n  speedbrake: {min: 0 %, max: 100 %}\n"
_STUDY_VALUES = ["[0 deg, 20 deg]", "{from: 0 deg, to: 40 deg, num: 3}", "[10 deg]"]
_STUDY_VALUES_JUNK = ["[50 deg]", "[nan]", "[yes]", "[~]", "[1 kg]", "[]", "3 deg", "[0, 0.3]"]
_STUDY_FRACTIONS = ["[0 %, 50 %]", "[0.5]", "[150 %]", "[50]", "[20 deg]"]


@st.composite
def held_study_case(draw: st.DrawFn) -> Case:
    """``symflight study`` varying a held control: a grid, cases or samples (a deck that
    declares a flap and a speedbrake, with terms in them, and now and then one more)."""
    name = draw(st.sampled_from(sorted(DECKS)))
    text = DECKS[name].read_text().replace("controls:\n", "controls:\n" + _STUDY_CONTROLS, 1)
    text = _with_terms(text, "CL", ["flap: {value: 0.9, times: {flap: 1}}"])
    extra = [draw(term_text())] if draw(st.integers(0, 3)) == 0 else []
    text = _with_terms(text, "CD", ["brake: {value: 0.02, times: {speedbrake: 1}}", *extra])
    data, held = text.encode(), ["flap", "speedbrake"]
    speeds, heights = _ENVELOPE[name]
    control = draw(st.sampled_from([*held, "flap", "speedbrake"]))
    values = _pick(draw, _STUDY_VALUES, _STUDY_VALUES_JUNK + _STUDY_FRACTIONS, 3)
    if control == "speedbrake":
        values = draw(st.sampled_from(_STUDY_FRACTIONS))
    lines = ["aircraft: deck.yaml", f"condition: {{V: {speeds[0]}, H: {heights[0]}}}"]
    shape = draw(st.sampled_from(["grid", "grid", "cases", "samples"]))
    if shape == "grid":
        lines.append(f"grid: {{{control}: {values}}}")
    elif shape == "cases":
        first = values.strip("[]").split(",")[0] or "~"
        lines.append(f"cases: [{{{control}: {first}}}, {{{control}: 0, H: {heights[-1]}}}]")
        lines[1] = f"condition: {{V: {speeds[0]}}}"
    else:
        high = draw(st.sampled_from(["20 deg", "80 deg", "0.5", "nan", "50 %"]))
        dist = f"{{dist: uniform, low: 0, high: {high}}}"
        lines.append(f"samples: {{num: 3, seed: 1, vary: {{{control}: {dist}}}}}")
    lines.append(f"outputs: {draw(st.sampled_from(['[trim]', '[trim, modes]']))}")
    argv = ["study", "{dir}/study.yaml", "--out", "{dir}/out", "--workers", "1"]
    text = "\n".join(lines) + "\n"
    return Case("study_held", argv, {"deck.yaml": data, "study.yaml": text.encode()})
