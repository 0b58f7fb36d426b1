"""Generated inputs for the command line, valid and broken, and the properties every run keeps.

Used by ``tests/test_fuzz.py`` (a bounded number of examples) and ``scripts/fuzz.py`` (as
many as asked).  Inputs start from the shipped decks, the golden studies and saved
``linearize --json`` files and are mutated by Hypothesis: keys deleted or renamed, types
changed, NaN/inf/1e308/negative/tiny values, absurd units, unicode and control-character
junk, long strings, deep nesting, on the text duplicate keys, aliases and alias bombs,
Python tags, truncation, invalid UTF-8; command lines with junk conditions, overrides,
names, options and output paths.

Each case runs ``symflight.cli.main(argv)`` in a forked child process (the parent's
imports and compiled models are inherited, so a case costs milliseconds to a second),
with its stdout and stderr file descriptors captured (so C-level output counts too), an
address-space limit and a wall-clock limit.  :func:`problems` lists what a run did wrong:
an exit status other than 0, 1 or 2; a traceback; for an error, anything but one line on
stderr (one-line ``symflight: warning:`` lines aside) or an internal error; CasADi's
messages; stdout of ``--json`` that is not one JSON object; too long; a crash.
"""

from __future__ import annotations

import json
import math
import os
import resource
import select
import signal
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[1]
#: the course decks the fuzzer mutates (and the F-16, a table deck, for the schema's tables)
DECKS = {
    p.name: p
    for p in sorted((ROOT / "aircraft").glob("*.yaml"))
    # (the F-16 and its augmented copies: tables; the A310 with a yaw damper: a310.yaml + a law)
    if p.name not in ("f16.yaml", "f16_sas.yaml", "f16_sas_scheduled.yaml", "a310_yd.yaml")
}
TABLE_DECK = ROOT / "aircraft" / "f16.yaml"
STUDIES = [
    ROOT / "tests" / "golden" / "study_small.yaml",
    ROOT / "tests" / "golden" / "study_mirage_samples.yaml",
    ROOT / "aircraft" / "studies" / "a310_envelope.yaml",
    ROOT / "aircraft" / "studies" / "a310_sensitivities.yaml",
]
GOLDEN = ROOT / "tests" / "golden" / "linearize_a310_V250_H4000.json"
#: the golden files ``check`` reads: ``linearize --json``, ``trim --json``, ``report.json``
GOLDENS = (
    GOLDEN,
    ROOT / "tests" / "golden" / "trim_a310_V250_H4000.json",
    ROOT / "tests" / "golden" / "report_vant_V33_H30.json",
)

#: seconds a case may take (the property "bounded time")
TIME_LIMIT = 20.0
#: what CasADi's integrators and IPOPT print themselves (never on symflight's stdout)
SOLVER_OUTPUT = ("[CVODES", "Internal t =", "mxstep", "mxhnil", "CV_TOO_MUCH", "[IDAS")
SOLVER_OUTPUT += ("This is Ipopt", "EXIT: ", "Ipopt is released", "[KINSOL")
#: address space of a case's process, bytes (a memory bomb fails instead of swapping)
MEMORY_LIMIT = 6 << 30
#: seconds a case of the slower kinds may take
TIME_LIMITS = {"report": 60.0, "study6": 60.0, "design": 40.0, "sensitivity": 40.0}
TIME_LIMITS |= {"simulate": 40.0, "set_table": 40.0, "table": 60.0, "six_dof": 40.0}

# ----------------------------------------------------------------------------- values
_SPECIAL = [
    float("nan"),
    float("inf"),
    float("-inf"),
    1e308,
    -1e308,
    5e-324,
    0,
    -1,
    -0.0,
    10**400,
    -(10**30),
    2**63,
    True,
    None,
    "",
    "abc",
    "nan",
    "-inf",
    "1e999 kg",
    "5 furlong",
    "3 kg",
    "2 deg",
    "-2 ft/min",
    "80 %",
    "1e-300 m",
    "NaN deg",
    "１２３",
    "٣",
    "1_000",
    "0x10",
    "1:30",
    "2001-02-30",
    "a\nb",
    "\x00\x01\x7f",
    "\u202e\u200b\ufeff",
    "x" * 5000,
    "9" * 400,
    "airspeed",
    [],
    {},
    [1, 2],
    {"a": 1},
    b"\x00\xff",
]

junk_scalar = st.one_of(
    st.sampled_from(_SPECIAL),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**20), max_value=10**20),
    st.text(max_size=30),
    st.booleans(),
)


def _paths(tree: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key path of a tree of dicts and lists (containers included)."""
    out = []
    items = (
        tree.items()
        if isinstance(tree, dict)
        else enumerate(tree)
        if isinstance(tree, list)
        else ()
    )
    for key, value in items:
        out.append((*prefix, key))
        out.extend(_paths(value, (*prefix, key)))
    return out


def _parent(tree: Any, path: tuple[Any, ...]) -> Any:
    node = tree
    for part in path[:-1]:
        node = node[part]
    return node


def _nested(depth: int) -> Any:
    value: Any = 1
    for i in range(depth):
        value = [value] if i % 2 else {"k": value}
    return value


@st.composite
def tree_mutation(draw: st.DrawFn, tree: Any) -> Any:
    """One change of a loaded YAML tree (in place; returns it)."""
    paths = _paths(tree)
    if not paths or not isinstance(tree, dict):
        return tree
    path = draw(st.sampled_from(paths))
    parent, key = _parent(tree, path), path[-1]
    op = draw(st.sampled_from(["delete", "rename", "junk", "junk", "junk", "scale", "add", "nest"]))
    if op == "delete":
        del parent[key]
    elif op == "rename" and isinstance(parent, dict):
        new = draw(
            st.sampled_from([f"{key}x", str(key)[:-1], str(key).upper(), "a\nb", "", "\u00e9"])
            | st.text(max_size=8)
        )
        parent[new] = parent.pop(key)
    elif (
        op == "scale" and isinstance(parent[key], int | float) and not isinstance(parent[key], bool)
    ):
        parent[key] = parent[key] * draw(st.sampled_from([-1, 0, 1e6, 1e-6, 1e300, 3.2]))
    elif op == "add" and isinstance(parent, dict):
        parent[draw(st.text(min_size=1, max_size=10))] = draw(junk_scalar)
    elif op == "nest":
        parent[key] = _nested(draw(st.integers(10, 120)))
    else:
        parent[key] = draw(junk_scalar)
    return tree


_BOMB = "".join(
    f"{n}: &{n} [" + ",".join([f"*{p}"] * 9) + "]\n"
    for p, n in zip("abcdefgh", "bcdefghi", strict=True)
)


@st.composite
def text_mutation(draw: st.DrawFn, text: str) -> bytes:
    """One change of a file's text (duplicate keys, aliases, tags, truncation, junk)."""
    lines = text.splitlines(keepends=True) or ["\n"]
    i = draw(st.integers(0, len(lines) - 1))
    op = draw(
        st.sampled_from(
            ["truncate", "duplicate", "tag", "bomb", "alias", "deep", "chars", "bytes", "bom"]
        )
    )
    if op == "truncate":
        return text.encode()[: draw(st.integers(0, len(text.encode())))]
    if op == "duplicate":
        lines.insert(i, lines[i])
    elif op == "tag":
        lines[i] = lines[i].replace(": ", ": !!python/object/apply:os.system ['true'] #", 1)
    elif op == "bomb":
        lines.append('a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n' + _BOMB)
        lines.append(draw(st.sampled_from(["name: *i\n", "? *i\n: 1\n", "grid: *i\n"])))
    elif op == "alias":
        lines.insert(0, "x-shared: &shared {min: 0, max: 1}\n")
        lines.append("y-shared: *shared\n")
    elif op == "deep":
        depth = draw(st.integers(40, 3000))
        lines.append("deep: " + "[" * depth + "]" * depth + "\n")
    elif op == "chars":
        junk = draw(st.text(min_size=1, max_size=5))
        pos = draw(st.integers(0, len(lines[i])))
        lines[i] = lines[i][:pos] + junk + lines[i][pos:]
    elif op == "bytes":
        data = "".join(lines).encode()
        pos = draw(st.integers(0, len(data)))
        return data[:pos] + draw(st.binary(min_size=1, max_size=4)) + data[pos:]
    else:
        return b"\xef\xbb\xbf" + "".join(lines).replace("\n", "\r\n").encode()
    return "".join(lines).encode()


def _dump(tree: Any) -> str:
    try:
        return yaml.safe_dump(tree, allow_unicode=True, sort_keys=False, width=1000)
    except (yaml.YAMLError, ValueError, TypeError):
        return yaml.safe_dump({"unrepresentable": True})


@st.composite
def mutated_file(draw: st.DrawFn, base: Path, rewrite: Any = None) -> bytes:
    """A file made from ``base``: as it is, or with up to three tree changes and at most one
    change of its text.  ``rewrite(tree)`` adjusts the tree first (absolute deck paths)."""
    text = base.read_text(encoding="utf-8")
    tree = yaml.safe_load(text)
    if rewrite is not None:
        rewrite(tree)
    changes = draw(st.sampled_from([0, 0, 0, 1, 1, 2, 3]))
    for _ in range(changes):
        tree = draw(tree_mutation(tree))
    text = _dump(tree)
    if draw(st.integers(0, 5)) == 0:
        return draw(text_mutation(text))
    return text.encode()


# ----------------------------------------------------------------------------- command lines
_CONDITIONS = {
    "V": ["250", "33", "200 kt", "0", "-5", "1e6", "1e-300", "nan", "inf", "abc", "5 furlong"],
    "H": ["4000", "0", "13000ft", "-20000", "-4999", "80000", "1e308", "nan", "", "3 kg"],
    "gamma": ["0", "3deg", "3.2", "-1.6", "100 deg", "nan"],
}
_SET_PATHS = [
    "mass.m",
    "mass.Iyy",
    "geometry.b",
    "geometry.S",
    "aero.CL.alpha",
    "aero.CD.k2",
    "aero.Cm.alpha",
    "aero.Cm.alphadot",
    "aero.rates.speed",
    "propulsion.n_rho",
    "propulsion.T_max",
    "controls.throttle.min",
    "limits.alpha.max",
    "aero.Cm",
    "nope",
    "mass.m.x",
]
_SET_VALUES = ["0", "-1", "1e300", "5e-324", "nan", "abc", "130 t", "-1e3", "2 deg", "airspeed"]


@st.composite
def conditions(draw: st.DrawFn) -> list[str]:
    """``-c NAME=VALUE`` options, mostly sensible, sometimes junk or incomplete."""
    argv: list[str] = []
    for name, values in _CONDITIONS.items():
        if draw(st.integers(0, 12)) == 0:
            continue  # missing (gamma has a default; V and H do not)
        sensible = values[0] if draw(st.booleans()) else values[1]
        if draw(st.integers(0, 3)):
            value = sensible
        else:
            value = draw(st.sampled_from(values) | st.text(max_size=6))
        argv += ["-c", f"{name}={value}"]
    if draw(st.integers(0, 9)) == 0:
        argv += ["-c", draw(st.sampled_from(["Vx=3", "V", "=1", "H=1=2", "V=250"]))]
    return argv


@st.composite
def overrides(draw: st.DrawFn) -> list[str]:
    argv: list[str] = []
    for _ in range(draw(st.sampled_from([0, 0, 0, 1, 1, 2]))):
        path = draw(st.sampled_from(_SET_PATHS))
        value = draw(st.sampled_from(_SET_VALUES) | st.text(min_size=1, max_size=6))
        argv += ["--set", f"{path}={value}"]
    return argv


@dataclass
class Case:
    """One generated run: the files to write (name -> bytes) and the argv, where
    ``{dir}`` stands for the case's own temporary folder."""

    kind: str
    argv: list[str]
    files: dict[str, bytes] = field(default_factory=dict)

    def show(self, limit: int = 400) -> str:
        """The case, for a report: argv and the start of each file."""
        parts = [" ".join(repr(a) if not a.isprintable() or " " in a else a for a in self.argv)]
        for name, data in self.files.items():
            parts.append(f"--- {name} ({len(data)} bytes)\n{data[:limit]!r}")
        return "\n".join(parts)


def _deck_arg(draw: st.DrawFn) -> tuple[str, dict[str, bytes]]:
    """The DECK argument: a shipped deck, or a mutated copy written by the case."""
    name = draw(st.sampled_from(sorted(DECKS)))
    if draw(st.integers(0, 3)) == 0:
        return str(DECKS[name]), {}
    if draw(st.integers(0, 30)) == 0:
        return draw(st.sampled_from(["/dev/zero", "/nonexistent.yaml", "{dir}", ""])), {}
    return "{dir}/deck.yaml", {"deck.yaml": draw(mutated_file(DECKS[name]))}


#: conditions inside (or at the edge of) each shipped deck's envelope
_ENVELOPE = {
    "a310.yaml": (["250", "200", "486 kt", "100", "330"], ["4000", "0", "13000ft", "-3000"]),
    "mirage.yaml": (["250", "200", "300"], ["4000", "3000", "11 km"]),
    "vant.yaml": (["33", "28", "60 kt", "15"], ["30", "500", "0"]),
}
_SANE_SET = ["aero.Cm.alphadot=0", "mass.m=1.1e5", "limits.alpha.max=15deg", "aero.CD.k2=0.07"]
_COMMANDS = ["trim", "trim", "linearize", "linearize", "check", "report", "simulate"]
_COMMANDS += ["sensitivity", "design"]
_DESIGNS = [
    ["--target", "short_period.zeta=0.5", "--free", "aero.Cm.q"],
    ["--target", "level=1", "--free", "aero.Cm.q:-30:0,mass.xcg", "--max-time", "4"],
    ["--target", "short_period.zeta=9", "--free", "aero.Cm.q:-9:-7", "--max-time", "3"],
    ["--target", "dutch_roll.zeta>=0.3", "--free", "aero.Cn.r", "--max-time", "4"],
    ["--target", "nope=1", "--free", "aero.Cm.q"],
    ["--target", "CAP<=1e9", "--free", "aero.Cm.q::", "--at", "V=1e4"],
    ["--target", "short_period.zeta=0.5", "--free", "mass.m:1:2,aero.Cm.q", "--max-time", "0"],
]


@st.composite
def clean_deck_case(draw: st.DrawFn) -> Case:
    """A valid command line on a shipped deck (it may still find no trim: exit 1)."""
    name = draw(st.sampled_from(sorted(DECKS)))
    speeds, heights = _ENVELOPE[name]
    command = draw(st.sampled_from(_COMMANDS))
    argv = [command, str(DECKS[name]), "-c", f"V={draw(st.sampled_from(speeds))}"]
    argv += ["-c", f"H={draw(st.sampled_from(heights))}"]
    if draw(st.booleans()):
        argv += ["-c", f"gamma={draw(st.sampled_from(['0', '3deg', '-2deg']))}"]
    for item in draw(st.lists(st.sampled_from(_SANE_SET), max_size=2, unique=True)):
        argv += ["--set", item]
    if command in ("trim", "linearize") and draw(st.booleans()):
        argv.append("--json")
    extra = {
        "check": [["--fd"]],
        "linearize": [[], ["--states", "V,gamma,q,alpha,H"], ["--mat", "{dir}/lin"]],
        "report": [["--out", "{dir}/r", "--format", "json"]],
        "simulate": [["--out", "{dir}/s", "--duration", "30", "--perturb", "alpha=1deg"]],
        "sensitivity": [
            ["--of", "short_period.zeta,trim.alpha"],
            ["--wrt", "aero.Cm.q,mass.m", "--json"],
            ["--of", "nope"],
            ["--wrt", ""],
            ["--top", "-3"],
        ],
        "design": _DESIGNS,
    }.get(command, [[]])
    return Case(command, argv + draw(st.sampled_from(extra)))


#: 6-DOF conditions: sensible first, then junk (two of one group, out of range, no unit)
_LATERAL = {
    "turn_rate": ["3deg/s", "0.05", "-2deg/s", "90deg/s", "nan", "3 kg"],
    "phi": ["30deg", "-20deg", "0", "89.9deg", "95deg", "1.6", "abc"],
    "n": ["1.5", "2", "1", "0.5", "1e9", "-2"],
    "beta": ["2deg", "-3deg", "0", "40deg", "91deg", "nan"],
    "pitch_rate": ["2deg/s", "-1deg/s", "1e6", "inf"],
    "Mach": ["0.7", "0.3", "3", "0", "-1"],
    "EAS": ["200kt", "150", "0", "1e5"],
    "CAS": ["210kt", "100", "700kt", "-1"],
}


@st.composite
def six_dof_case(draw: st.DrawFn) -> Case:
    """A 6-DOF command line: turns, sideslips, pull-ups, Mach/EAS/CAS, sensible or not."""
    name = draw(st.sampled_from(sorted(DECKS)))
    speeds, heights = _ENVELOPE[name]
    command = draw(st.sampled_from(_COMMANDS))
    model = draw(st.sampled_from(["six_dof"] * 6 + ["longitudinal", "sixdof", ""]))
    argv = [command, str(DECKS[name]), "--model", model, "-c", f"H={heights[0]}"]
    if draw(st.integers(0, 6)):
        argv += ["-c", f"V={speeds[len(speeds) // 2]}"]
    for key in draw(st.lists(st.sampled_from(sorted(_LATERAL)), max_size=2, unique=True)):
        values = _LATERAL[key]
        value = values[0] if draw(st.integers(0, 2)) else draw(st.sampled_from(values))
        argv += ["-c", f"{key}={value}"]
    if command in ("trim", "linearize") and draw(st.booleans()):
        argv.append("--json")
    extra = {
        "check": [["--fd"]],
        "linearize": [[], ["--states", "lateral"], ["--states", "beta,p,r,phi"], ["--states", "?"]],
        "report": [["--out", "{dir}/r", "--format", "json"]],
        "simulate": [
            ["--out", "{dir}/s", "--duration", "20", "--pulse", "aileron=2deg,1s"],
            ["--out", "{dir}/s", "--duration", "20", "--step", "rudder=1deg", "--states", "all"],
            ["--out", "{dir}/s", "--duration", "20", "--pulse", "aileron=2deg"],
            ["--out", "{dir}/s", "--duration", "5", "--pulse", "rudder=1deg,9s"],
            ["--out", "{dir}/s", "--duration", "20", "--perturb", "beta=1deg"],
        ],
        "design": _DESIGNS,
        "sensitivity": [["--of", "dutch_roll.zeta,roll.time_to_half", "--wrt", "aero.Cn.r"]],
    }.get(command, [[]])
    return Case("six_dof", argv + draw(st.sampled_from(extra)))


@st.composite
def deck_case(draw: st.DrawFn) -> Case:
    """``trim`` / ``linearize`` / ``report`` / ``simulate`` / ``check --fd`` of a deck, valid
    (two in five) or broken anywhere."""
    if draw(st.integers(0, 4)) < 2:
        return draw(clean_deck_case())
    deck, files = _deck_arg(draw)
    command = draw(st.sampled_from(_COMMANDS))
    argv = [command, deck, *draw(conditions()), *draw(overrides())]
    if command == "check":
        argv += ["--fd", "--rtol", draw(st.sampled_from(["1e-6", "1e-6", "nan", "-1", "abc"]))]
    elif command in ("trim", "linearize") and draw(st.booleans()):
        argv.append("--json")
    if command == "linearize":
        argv += draw(linear_options())
    elif command == "report":
        argv += ["--out", "{dir}/report", "--format", draw(st.sampled_from(["json", "md", "pdf"]))]
        argv += draw(st.sampled_from([[], ["--class", "IV"], ["--category", "D"]]))
    elif command == "simulate":
        argv += ["--out", "{dir}/sim"] + draw(simulate_options())
    return Case(command, argv, files)


@st.composite
def linear_options(draw: st.DrawFn) -> list[str]:
    argv: list[str] = []
    if draw(st.integers(0, 3)) == 0:
        argv += ["--states", draw(st.sampled_from(["V,gamma,q,alpha,H", "V,V", "q,alpha", "x,,"]))]
    if draw(st.integers(0, 5)) == 0:
        argv += ["--inputs", draw(st.sampled_from(["throttle", "rudder", "elevator,throttle"]))]
    if draw(st.integers(0, 4)) == 0:
        argv += [
            "--mat",
            draw(
                st.sampled_from(
                    ["{dir}/out.mat", "{dir}/out", "{dir}/", "/nonexistent/x.mat", "{dir}/f/x.mat"]
                )
            ),
        ]
    return argv


@st.composite
def simulate_options(draw: st.DrawFn) -> list[str]:
    argv: list[str] = []
    if draw(st.booleans()):
        argv += ["--perturb", draw(st.sampled_from(["alpha=2deg", "V=1", "q=nan", "zz=1"]))]
    if draw(st.booleans()):
        argv += ["--step", draw(st.sampled_from(["elevator=-0.1deg", "throttle=500%", "x=1"]))]
    argv += ["--duration", draw(st.sampled_from(["20", "60", "0", "-5", "nan", "1e9", "abc"]))]
    return argv


def _absolute_deck(source: Path) -> Any:
    def rewrite(tree: Any) -> None:
        if isinstance(tree, dict) and isinstance(tree.get("aircraft"), str):
            tree["aircraft"] = str((source.parent / tree["aircraft"]).resolve())

    return rewrite


@st.composite
def study_case(draw: st.DrawFn) -> Case:
    """``symflight study`` of a mutated study file, with junk options now and then."""
    base = draw(st.sampled_from(STUDIES))
    rewrite, files = _absolute_deck(base), {}
    deck = draw(st.integers(0, 9))
    if deck < 2:  # the study's deck is broken, or not a deck at all
        text = yaml.safe_load(base.read_text(encoding="utf-8"))
        source = (base.parent / text["aircraft"]).resolve()
        files["deck.yaml"] = draw(mutated_file(source))
        aircraft = "deck.yaml" if deck else draw(st.sampled_from(["/dev/zero", "", "."]))
        rewrite = lambda tree: tree.__setitem__("aircraft", aircraft)  # noqa: E731
    data = draw(mutated_file(base, rewrite))
    files["study.yaml"] = data
    argv = ["study", "{dir}/study.yaml", "--out", "{dir}/out"]
    option = draw(st.integers(0, 12))
    if option == 0:
        argv += ["--workers", draw(st.sampled_from(["2", "0", "-1", "abc"]))]
    elif option == 1:
        argv[3] = draw(st.sampled_from(["{dir}/study.yaml", "{dir}/study.yaml/x", ""]))
    elif option == 2:
        argv += ["--scheduler", draw(st.sampled_from(["notaurl", "tcp://host", "x://y:1"]))]
    elif option == 3:
        argv.append("--resume")
    return Case("study", argv, files)


@st.composite
def check_case(draw: st.DrawFn) -> Case:
    """``symflight check GOLDEN.json`` of a mutated saved ``linearize``/``trim``/report JSON."""
    record = json.loads(draw(st.sampled_from(GOLDENS)).read_text(encoding="utf-8"))
    record["deck"] = str(ROOT / record["deck"])
    for _ in range(draw(st.integers(0, 2))):
        record = draw(tree_mutation(record))
    text = json.dumps(record, default=str, allow_nan=True)
    if draw(st.integers(0, 4)) == 0:
        text = text[: draw(st.integers(0, len(text)))]
    argv = ["check", "{dir}/golden.json"] + draw(
        st.sampled_from(
            [
                [],
                ["--rtol", "1e-9"],
                ["--rtol", "nan"],
                ["--atol", "-1"],
                ["--only", "modes,levels"],
                ["--only", "A,bogus"],
            ]
        )
    )
    return Case("check", argv, {"golden.json": text.encode()})


@st.composite
def argv_case(draw: st.DrawFn) -> Case:
    """Command lines that are wrong as command lines."""
    argv = draw(
        st.sampled_from(
            [
                [],
                ["frobnicate"],
                ["--version"],
                ["trim"],
                ["trim", "--help"],
                ["linearize", str(DECKS["a310.yaml"]), "--bogus"],
                ["study"],
                ["check"],
                ["trim", str(DECKS["a310.yaml"]), "-c", "V=250", "-c", "H=4000", "--set"],
            ]
        )
    )
    extra = draw(st.lists(st.text(max_size=10), max_size=2))
    return Case("argv", argv + extra)


# ----------------------------------------------------------------------------- new surfaces
#: leave out the slow cases (F-16 reports away from its quickest condition, reports and
#: simulations of mutated F-16 tables: 10-30 s each here, bounded by the responses' computing
#: budget, not failures) so that the test suite's examples stay quick; ``scripts/fuzz.py
#: --slow`` sets it False to run them too
SKIP_SLOW = True

#: every shipped deck, the F-16 included, and conditions inside each one's envelope
ALL_DECKS = {**DECKS, TABLE_DECK.name: TABLE_DECK}
_F16_SPEEDS = ["502ft/s", "600ft/s", "400ft/s", "800ft/s"]
_ENVELOPE_6 = {**_ENVELOPE, "f16.yaml": (_F16_SPEEDS, ["0", "10000ft", "20000ft"])}

#: values for table data, --set on table entries and extreme options
_EXTREME = ["1e300", "-1e300", "nan", "inf", "-inf", "-1", "0", "-5", "5e-324", "1e-300"]
_EXTREME += ["abc", "2 deg", "3 lbf", "1e999", "0.1", "", "1e6", "-1e6"]
_TABLE_JUNK = [math.nan, math.inf, -math.inf, 1e300, -1e300, 0, -1, 1e6, "abc", None, "3 deg"]
_TABLE_JUNK += [True, [], 5e-324, {"a": 1}, "1e999"]
#: aero coefficients whose tables the longitudinal estimate evaluates
_LONGITUDINAL = ("CX", "CZ", "Cm", "CL", "CD")


def _pick(draw: st.DrawFn, sensible: list[Any], junk: list[Any], odds: int = 4) -> Any:
    """A sensible value, or junk once in ``odds`` (so that combinations stay valid often
    enough to reach the numerics)."""
    junky = draw(st.sampled_from([False] * (odds - 1) + [True]))  # (not biased to an end)
    return draw(st.sampled_from(junk if junky else sensible))


def _skip(slow: bool) -> None:
    """Reject a generated input of a slow case (while SKIP_SLOW)."""
    from hypothesis import assume

    assume(not (SKIP_SLOW and slow))


def _table_paths(tree: Any) -> list[tuple[Any, ...]]:
    """Key paths of every table of a deck tree (``("aero", "Cn", "tables", "r")`` …)."""
    out: list[tuple[Any, ...]] = []
    aero = tree.get("aero") if isinstance(tree, dict) else None
    for coef, block in aero.items() if isinstance(aero, dict) else ():
        tables = block.get("tables") if isinstance(block, dict) else None
        if isinstance(tables, dict):
            out += [("aero", coef, "tables", name) for name in tables]
    propulsion = tree.get("propulsion") if isinstance(tree, dict) else None
    turbine = propulsion.get("turbine") if isinstance(propulsion, dict) else None
    if isinstance(turbine, dict):
        out += [("propulsion", "turbine", n) for n, t in turbine.items() if isinstance(t, dict)]
    return out


def _node(tree: Any, path: tuple[Any, ...]) -> Any:
    for part in path:
        tree = tree[part]
    return tree


def _table_variables(table: dict) -> list[str]:
    names = [*(table.get("breakpoints") or {})] if isinstance(table, dict) else []
    times = table.get("times") if isinstance(table, dict) else None
    return names + [*(times if isinstance(times, dict) else {})]


_TABLE_OPS = ["entry", "entry", "rows", "scale", "breakpoint", "breakpoint", "variable"]
_TABLE_OPS += ["units", "times", "times", "method", "data_unit", "symmetry", "factor", "move"]
_TABLE_OPS += ["delete", "tree"]


def _flat_entries(data: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(data, list):
        return [p for i, row in enumerate(data) for p in _flat_entries(row, (*prefix, i))]
    return [prefix] if prefix else []


def _mutate_data(draw: st.DrawFn, table: dict, op: str) -> None:
    data = table.get("data")
    entries = _flat_entries(data)
    if op == "entry" and entries:
        at = draw(st.sampled_from(entries))
        numbers = [1e300, -1e300, 0, -1, 1e6, 5e-324, 10.0, -3.0]
        _node(data, at[:-1])[at[-1]] = _pick(draw, numbers, _TABLE_JUNK)
    elif op == "rows" and isinstance(data, list) and data:
        kind = draw(st.sampled_from(["drop", "append", "scalar", "ragged"]))
        if kind == "drop":
            del data[draw(st.integers(0, len(data) - 1))]
        elif kind == "append":
            data.append(data[-1])
        elif kind == "scalar":
            table["data"] = 1.0
        elif isinstance(data[0], list) and data[0]:
            data[0].pop()
    elif op == "scale" and entries:
        factor = draw(st.sampled_from([-1, 0, 1e6, 1e-6, 1e300]))
        for at in entries:
            parent = _node(data, at[:-1])
            if isinstance(parent[at[-1]], int | float):
                parent[at[-1]] = parent[at[-1]] * factor


def _mutate_breakpoints(draw: st.DrawFn, table: dict, op: str) -> None:
    points = table.get("breakpoints")
    if not isinstance(points, dict) or not points:
        return
    name = draw(st.sampled_from(sorted(points, key=str)))
    values = points[name]
    if op == "variable":
        new = draw(st.sampled_from([*TABLE_VARIABLE_NAMES, "gamma", "V", "", "ALPHA"]))
        points[new] = points.pop(name)
        if isinstance(table.get("units"), dict) and name in table["units"]:
            table["units"][new] = table["units"].pop(name)
        return
    if not isinstance(values, list) or not values:
        return
    kind = draw(st.sampled_from(["reverse", "repeat", "drop", "junk", "one", "empty", "shift"]))
    if kind == "reverse":
        values.reverse()
    elif kind == "repeat":
        values[1 % len(values)] = values[0]
    elif kind == "drop":
        values.pop(draw(st.integers(0, len(values) - 1)))
    elif kind == "junk":
        values[draw(st.integers(0, len(values) - 1))] = draw(st.sampled_from(_TABLE_JUNK))
    elif kind == "one":
        points[name] = values[:1]
    elif kind == "empty":
        points[name] = []
    else:
        points[name] = [v * 1e6 if isinstance(v, int | float) else v for v in values]


#: the variables a table may use (as tables.TABLE_VARIABLES, listed here so that the
#: generator does not import the package)
TABLE_VARIABLE_NAMES = ["alpha", "beta", "elevator", "aileron", "rudder", "q_hat", "p_hat"]
TABLE_VARIABLE_NAMES += ["r_hat", "alphadot_hat", "Mach", "H", "throttle"]


def _mutate_options(draw: st.DrawFn, table: dict, op: str) -> None:
    names = [*(table.get("breakpoints") or {})] or ["alpha"]
    if op == "units":
        unit = draw(st.sampled_from(["rad", "deg", "ft", "m", "kg", "furlong", "", None, 5, "%"]))
        table["units"] = {draw(st.sampled_from(names)): unit} if unit != "%" else "deg"
    elif op == "times":
        power = draw(st.sampled_from([1, 2, 0, 3, -1, -2, True, 1.5, "2", 100, None, 1e300]))
        name = draw(st.sampled_from([*TABLE_VARIABLE_NAMES, "nope"]))
        table["times"] = {name: power} if draw(st.integers(0, 5)) else [name]
    elif op == "method":
        table["method"] = draw(st.sampled_from(["bspline", "bspline", "cubic", "", None, 1]))
    elif op == "data_unit":
        table["data_unit"] = draw(st.sampled_from(["lbf", "N", "kN", "kg", "", 5, None, "deg"]))
    elif op == "symmetry":
        kind = draw(st.sampled_from(["odd", "even", "other", 1]))
        table["symmetry"] = {draw(st.sampled_from([*names, "beta"])): kind}
    elif op == "factor":
        table["scale"] = draw(st.sampled_from([0, -1, 1e300, math.nan, "2 deg", "abc", 1.1]))


@st.composite
def table_mutation(draw: st.DrawFn, tree: Any) -> Any:
    """One change of a table of a deck tree: an entry, a row, the breakpoints, a variable,
    units, ``times``, ``method``, ``data_unit``, ``symmetry``, ``scale``; a table moved to
    another coefficient or deleted; or any change of the tree."""
    paths = _table_paths(tree)
    op = draw(st.sampled_from(_TABLE_OPS))
    if not paths or op == "tree":
        return draw(tree_mutation(tree))
    path = draw(st.sampled_from(paths))
    table = _node(tree, path)
    if op in ("entry", "rows", "scale"):
        _mutate_data(draw, table, op)
    elif op in ("breakpoint", "variable"):
        _mutate_breakpoints(draw, table, op)
    elif op == "move" and path[0] == "aero":
        coef = draw(st.sampled_from(["CX", "CZ", "Cm", "CY", "Cl", "Cn", "CL"]))
        block = tree["aero"].setdefault(coef, {})
        if isinstance(block, dict):
            block.setdefault("tables", {})[f"{path[-1]}_moved"] = json.loads(json.dumps(table))
    elif op == "delete":
        del _node(tree, path[:-1])[path[-1]]
    else:
        _mutate_options(draw, table, op)
    return tree


@st.composite
def mutated_tables(draw: st.DrawFn) -> bytes:
    """The F-16 deck with one to three table changes (inputs of known failures skipped)."""
    tree = yaml.safe_load(TABLE_DECK.read_text(encoding="utf-8"))
    for _ in range(draw(st.sampled_from([1, 1, 2, 3]))):
        tree = draw(table_mutation(tree))
    text = _dump(tree)
    if draw(st.integers(0, 9)) == 0:
        return draw(text_mutation(text))
    return text.encode()


_F16_CONDITIONS = [["-c", "V=502ft/s", "-c", "H=0"], ["-c", "V=600ft/s", "-c", "H=10000ft"]]
_F16_CONDITIONS += [["-c", "Mach=0.6", "-c", "H=20000ft"], ["-c", "V=800ft/s", "-c", "H=0"]]


@st.composite
def table_case(draw: st.DrawFn) -> Case:
    """A command on a mutated F-16 deck (tables, breakpoints, ``times``, interpolation,
    ``data_unit``), at a condition inside its envelope."""
    command = draw(st.sampled_from(["trim", "trim", "linearize", "linearize", "check"] + _MORE))
    # slow: a mutated F-16's five responses (Cn's base table even in beta: 17 s, cut at
    # |beta| > 30 deg); once CVODES's messages and exit 2 after minutes (issue 17)
    _skip(command in ("report", "simulate"))
    argv = [command, "{dir}/deck.yaml", *draw(st.sampled_from(_F16_CONDITIONS))]
    argv += draw(st.sampled_from(_TABLE_OPTIONS[command]))
    return Case("table", argv, {"deck.yaml": draw(mutated_tables())})


_MORE = ["sensitivity", "report", "simulate"]
_TABLE_OPTIONS = {
    "trim": [[], ["--json"], ["--model", "longitudinal"]],
    "linearize": [[], ["--states", "lateral"], ["--json"], ["--model", "longitudinal"]],
    "check": [["--fd"]],
    "sensitivity": [["--wrt", "aero.Cn.tables.r.data[3],aero.Cm.tables.base.data[20]"]],
    "report": [["--out", "{dir}/r", "--format", "json"]],
    "simulate": [["--out", "{dir}/s", "--duration", "5", "--pulse", "aileron=1deg,1s"]],
}


#: table entries and table numbers as --set paths (valid, out of range, malformed)
_TABLE_SETS = [
    "aero.Cn.tables.r.data[3]",
    "aero.Cn.tables.r.data[11]",
    "aero.Cm.tables.base.data[59]",
    "aero.CX.tables.q.data[0]",
    "aero.Cl.tables.base.data[83]",
    "aero.Cl.tables.p.data[5]",
    "aero.CZ.tables.base.data[4]",
    "propulsion.turbine.military.data[5]",
    "propulsion.turbine.gearing.data[1]",
    "aero.Cn.tables.r.scale",
    "aero.CZ.tables.beta2.scale",
    "aero.Cn.tables.r.data[12]",
    "aero.Cn.tables.r.data[-1]",
    "aero.Cn.tables.r.data[x]",
    "aero.Cn.tables.r.data[3][0]",
    "aero.Cn.tables.r.data",
    "aero.Cn.tables.nope.data[0]",
    "aero.Cn.tables.r.breakpoints.alpha[0]",
    "aero.Cn.tables.r.times.r_hat",
    "aero.Cn.tables.r.data[99999999999999999999]",
]
_SET_COMMANDS = ["trim", "linearize", "linearize", "sensitivity", "check", "simulate", "report"]


@st.composite
def set_table_case(draw: st.DrawFn) -> Case:
    """``--set`` on F-16 table entries and table numbers, with extreme values."""
    command = draw(st.sampled_from(_SET_COMMANDS))
    argv = [command, str(TABLE_DECK), *draw(st.sampled_from(_F16_CONDITIONS))]
    for _ in range(draw(st.sampled_from([1, 1, 1, 2]))):
        path = draw(st.sampled_from(_TABLE_SETS))
        value = draw(st.sampled_from(_EXTREME))
        argv += ["--set", f"{path}={value}"]
    argv += {
        "linearize": ["--json"],
        "sensitivity": ["--wrt", "aero.Cn.tables.r.data[3],aero.Cm.q", "--top", "3"],
        "check": ["--fd"],
        "simulate": ["--out", "{dir}/s", "--duration", "5", "--pulse", "aileron=1deg,1s"],
        "report": ["--out", "{dir}/r", "--format", "json"],
    }.get(command, [])
    return Case("set_table", argv)


def _deck_and_condition(draw: st.DrawFn, model: bool = True) -> list[str]:
    """A shipped deck (the F-16 too), its model now and then, a condition in its envelope."""
    name = draw(st.sampled_from(sorted(ALL_DECKS)))
    speeds, heights = _ENVELOPE_6[name]
    argv = [str(ALL_DECKS[name])]
    if model and name != "f16.yaml" and draw(st.booleans()):
        argv += ["--model", "six_dof"]
    argv += [
        "-c",
        f"V={draw(st.sampled_from(speeds))}",
        "-c",
        f"H={draw(st.sampled_from(heights))}",
    ]
    return argv


_OF = ["short_period.zeta", "trim.alpha", "trim.elevator", "short_period.wn", "phugoid.wn"]
_OF_6 = ["dutch_roll.zeta", "roll.time_to_half", "dutch_roll.wn", "trim.alpha", "trim.phi"]
_OF_JUNK = ["spiral.time_to_double", "trim.throttle", "CAP", "nope", "short_period", ""]
_OF_JUNK += ["trim.nope", "dutch_roll.level", "all", "trim.power", "x" * 300]
_WRT = ["aero.Cm.q", "mass.m", "aero.Cm.alpha", "mass.Iyy", "geometry.S", "aero.CD.k2"]
_WRT_6 = ["aero.Cn.r", "aero.Cl.p", "mass.Izz", "mass.Ixz", "aero.Cn.beta", "mass.m"]
_WRT_F16 = ["aero.Cn.tables.r.data[3]", "aero.Cm.tables.base.data[0]", "aero.Cn.tables.r.scale"]
_WRT_F16 += ["propulsion.turbine.military.data[2]", "mass.xcg", "aero.x_ref", "mass.m"]
_WRT_JUNK = ["all", "nope", "aero.Cm", "mass.m.x", "", "aero.rates.speed", "limits.alpha.max"]
_WRT_JUNK += ["aero.Cn.tables.r.data[12]", "propulsion.turbine.gearing.data[0]", "geometry.b"]


def _one_for(draw: st.DrawFn, argv: list[str], names: tuple[list[str], ...], odds: int = 4) -> str:
    """A name for the deck and model of ``argv`` from the longitudinal, 6-DOF or F-16 list
    of ``names``, or from the last, junk (once in ``odds``)."""
    longitudinal, six_dof, f16, junk = names
    sensible = f16 if "f16" in argv[1] else six_dof if "six_dof" in argv else longitudinal
    return _pick(draw, sensible, junk, odds)


def _names_for(
    draw: st.DrawFn, argv: list[str], names: tuple[list[str], ...], odds: int = 4
) -> str:
    """1-3 comma-separated names of :func:`_one_for`."""
    count = draw(st.integers(1, 3))
    picked = [_one_for(draw, argv, names, odds) for _ in range(count)]
    return ",".join(dict.fromkeys(picked))  # (each once: "given twice" is tested elsewhere)


@st.composite
def sensitivity_case(draw: st.DrawFn) -> Case:
    """``symflight sensitivity`` of any deck and model, with names valid or not."""
    argv = ["sensitivity", *_deck_and_condition(draw)]
    if draw(st.integers(0, 3)):
        argv += ["--of", _names_for(draw, argv, (_OF, _OF_6, _OF_6, _OF_JUNK))]
    if draw(st.integers(0, 3)):
        argv += ["--wrt", _names_for(draw, argv, (_WRT, _WRT_6, _WRT_F16, _WRT_JUNK))]
    if draw(st.booleans()):
        argv += ["--top", _pick(draw, ["3", "1", "100000"], ["0", "-3", "x"])]
    if draw(st.integers(0, 5)) == 0:
        argv += ["--set", f"{draw(st.sampled_from(_SET_PATHS))}={draw(st.sampled_from(_EXTREME))}"]
    argv += draw(st.sampled_from([[], ["--json"]]))
    return Case("sensitivity", argv)


_TARGETS = ["short_period.zeta=0.5", "CAP<=3.6", "level=1", "CAP>=0.3", "phugoid.zeta>=0.04"]
_TARGETS += ["short_period.zeta>=0.3", "short_period.zeta=0.6", "short_period.wn>=1"]
_TARGETS += ["short_period.zeta>=0.35", "trim.alpha<=0.1"]
_TARGETS_6 = ["dutch_roll.zeta>=0.19", "roll.time_to_half<=1", "dutch_roll.level=1", "level=1"]
_TARGETS_6 += ["spiral.time_to_double>=20", "dutch_roll.zeta=0.3"]
_TARGETS_F16 = ["dutch_roll.zeta>=0.19", "roll.time_to_half<=1", "dutch_roll.zeta=0.3"]
_TARGETS_F16 += ["dutch_roll.level=1", "spiral.time_to_double>=20", "trim.alpha<=0.1"]
_TARGETS_JUNK = ["short_period.zeta=nan", "short_period.zeta=1e300", "dutch_roll.zeta>=-1"]
_TARGETS_JUNK += ["x=1", "=1", "short_period.zeta", "short_period.wn=1e-300", "level=0"]
_TARGETS_JUNK += ["dutch_roll.level=4", "roll.time_to_half=-1", "trim.alpha<=5deg", "CAP<>1"]
_FREE = ["aero.Cm.q", "aero.Cm.alpha:-3:", "mass.Iyy", "aero.Cm.q::", "aero.Cm.q:-30:0"]
_FREE_6 = ["aero.Cn.r", "aero.Cn.r:-5:0", "aero.Cl.p", "aero.Cn.beta::1e300", "mass.Ixx"]
_FREE_F16 = ["aero.Cm.tables.q.data[4]", "aero.Cn.tables.r.scale:0.5:2", "mass.xcg"]
_FREE_F16 += ["aero.Cn.tables.r.data[3]"]
_FREE_JUNK = ["aero.Cm.q:0:-1", "aero.Cm.q:nan:", "aero.Cm.q:1e300:", "aero.Cm.q:a:b", "nope"]
_FREE_JUNK += ["", "aero.Cm.q,aero.Cm.q", "geometry.S:100m^2:300m^2", "aero.Cm", "mass.m"]
#: --free bounds that leave out the deck's own value (known: a "met" outside its bounds)
_FREE_OUTSIDE = ["mass.m:400t:500t", "mass.m:1:2", "aero.Cm.q:-30:-20", "aero.Cm.q:5:9"]


@st.composite
def design_case(draw: st.DrawFn) -> Case:
    """``symflight design``: targets, freed numbers with bounds, extra conditions, --write."""
    argv = ["design", *_deck_and_condition(draw)]
    targets = _names_for(draw, argv, (_TARGETS, _TARGETS_6, _TARGETS_F16, _TARGETS_JUNK), 8)
    for target in _pick(draw, [targets.split(",")], [[]], 10):
        argv += ["--target", target]
    free = _names_for(draw, argv, (_FREE, _FREE_6, _FREE_F16, _FREE_JUNK + _FREE_OUTSIDE), 8)
    argv += _pick(draw, [["--free", free]], [[]], 10)
    if draw(st.integers(0, 3)) == 0:
        argv += ["--at", _pick(draw, ["V=200", "V=200,H=0"], ["V=1e4", "x=1", "V=nan"], 8)]
    write = _pick(draw, [None, None, "{dir}/new.yaml"], ["{dir}/f/x.yaml", "{dir}", ""], 8)
    if write is not None:
        argv += ["--write", write]
    argv += ["--max-time", _pick(draw, ["3", "2", "4"], ["0", "-1", "nan", "1e-9", "1"], 8)]
    argv += _pick(draw, [[], ["--json"], ["--json"], ["--class", "IV"]], [["--category", "Z"]], 8)
    return Case("design", argv)


_PERTURB = ["alpha=1deg", "V=1", "q=1deg/s", "alpha=-2deg", "V=-3", "q=-0.5deg/s"]
_PERTURB_6 = ["beta=1deg", "p=5deg/s", "r=-2deg/s", "phi=5deg", "alpha=1deg", "psi=1deg"]
_PERTURB_F16 = [*_PERTURB_6, "power=5"]
_PERTURB_JUNK = ["alpha=90deg", "V=-1", "q=0", "x=5e-324", "alpha=nan", "V=inf", "nope=1"]
_PERTURB_JUNK += ["alpha=2 kg", "alpha=", "=1", "q=1e6", "p=1e300", "power=1e300", "V=-1e300"]
_PERTURB_JUNK += ["alpha=1e3deg", "y=1", "phi=180deg", "power=-100"]
_CONTROLS = ["elevator", "aileron", "rudder", "throttle"]
_PULSES = ["2deg,1s", "-1deg,0.5s", "1deg,2s", "5%,2s"]
_PULSES_JUNK = ["0,1s", "2deg,0s", "2deg,-1s", "2deg,1e9", "2deg,nan", "2deg", "2deg,1 kg"]
_PULSES_JUNK += ["1e300,1s", "90deg,1s", "nan,1s", ",", "2deg,1s,3", "200%,1s"]
_DURATIONS = ["5", "10", "20", "30s"]
_DURATIONS_JUNK = ["7min", "0.001", "1e-300", "1e9", "0", "-1", "nan", "inf", "abc", "100"]
_DURATIONS_JUNK += ["3 kg", "100000"]
_SIM_STATES = ["V,gamma,q,alpha,H", "q,alpha", "V,gamma,q,alpha,H,x"]
_SIM_STATES_6 = ["lateral", "all", "beta,p,r,phi", "beta,p,r,phi,psi,y"]
_SIM_STATES_JUNK = ["longitudinal", "V,V", "", "nope", "lateral", "V,alpha,q", "x,,"]
_PERTURBS = (_PERTURB, _PERTURB_6, _PERTURB_F16, _PERTURB_JUNK)
_STATES = (_SIM_STATES, _SIM_STATES_6, _SIM_STATES_6, _SIM_STATES_JUNK)
_LONG_ONLY = {"V", "alpha", "q", "gamma", "theta", "H", "x", "longitudinal"}


@st.composite
def simulate_case(draw: st.DrawFn) -> Case:
    """``symflight simulate`` of any deck and model: perturbations, pulses, steps,
    durations and --states, extreme values included."""
    deck = _deck_and_condition(draw)
    argv = ["simulate", *deck, "--out", "{dir}/s"]
    for _ in range(draw(st.sampled_from([0, 1, 1, 2]))):
        argv += ["--perturb", _one_for(draw, argv, _PERTURBS)]
    if draw(st.booleans()):
        control = _pick(draw, _CONTROLS, ["nope", "Elevator"])
        argv += ["--pulse", f"{control}={_pick(draw, _PULSES, _PULSES_JUNK)}"]
    if draw(st.integers(0, 3)) == 0:
        value = _pick(draw, ["-0.5deg", "1deg", "5%"], ["1e300", "nan", "200%", "0", "-5%"])
        argv += ["--step", f"{draw(st.sampled_from(_CONTROLS))}={value}"]
    if draw(st.booleans()):
        argv += ["--states", _one_for(draw, argv, _STATES)]
    if draw(st.integers(0, 5)):
        argv += ["--duration", _pick(draw, _DURATIONS, _DURATIONS_JUNK)]
    return Case("simulate", argv)


_LATERAL_SENSIBLE = [[], [], ["-c", "phi=20deg"], ["-c", "beta=2deg"], ["-c", "turn_rate=2deg/s"]]
_LATERAL_SENSIBLE += [["-c", "n=1.5"], ["-c", "pitch_rate=1deg/s"]]


@st.composite
def report_case(draw: st.DrawFn) -> Case:
    """``symflight report`` of any deck and model, with turns and sideslips, the class,
    category, formats and output folder valid or not."""
    deck = _deck_and_condition(draw)
    argv = ["report", *deck]
    lateral: list[str] = []
    if "six_dof" in argv or "f16" in deck[0]:
        lateral = draw(st.sampled_from(_LATERAL_SENSIBLE))
        argv += lateral
    # slow: the F-16's responses away from 502 ft/s at sea level wings level (400 ft/s at
    # 20 000 ft: 10 s, once > 5 min in CVODES before the responses were cut, issue 17)
    _skip("f16" in deck[0] and argv[2:6] + lateral != ["-c", "V=502ft/s", "-c", "H=0"])
    out = draw(st.sampled_from(["{dir}/r", "{dir}/r", "{dir}/r", "{dir}/f", "{dir}/f/x", ""]))
    argv += ["--out", out]
    formats = ["json", "json", "json", "md", "html,md,json", "pdf", "", "json,json", "JSON"]
    argv += ["--format", draw(st.sampled_from(formats))]
    if draw(st.integers(0, 3)) == 0:
        argv += ["--class", draw(st.sampled_from(["I", "II-L", "IV", "V", ""]))]
    if draw(st.integers(0, 3)) == 0:
        argv += ["--category", draw(st.sampled_from(["A", "C", "D", "b"]))]
    return Case("report", argv)


#: 6-DOF study grid axes: a name and values (sensible first)
_STUDY_AXES = {
    "V": ["[200 m/s, 250 m/s]", "[250]", "{from: 150, to: 250, num: 3}", "[0, 1e6]"],
    "Mach": ["[0.6, 0.7]", "[0.3]", "[-1, 3]"],
    "EAS": ["[150, 200]", "[0, 1e5]"],
    "CAS": ["[200 kt, 300 kt]", "[-1]"],
    "phi": ["[0 deg, 20 deg]", "[30 deg]", "[89.9 deg, 95 deg]", "[nan]"],
    "n": ["[1.2, 1.5]", "[1]", "[0.5, 1e9]"],
    "turn_rate": ["[1 deg/s, 3 deg/s]", "[90 deg/s]"],
    "beta": ["[-2 deg, 3 deg]", "[0]", "[40 deg, 91 deg]"],
    "pitch_rate": ["[1 deg/s]", "[1e6]"],
    "H": ["[0, 5000]", "[3000 m]", "[-20000, 1e308]"],
}
_STUDY_OUTPUTS = ["[trim, modes]", "[trim, modes, flying_qualities]", "[trim]", "[modes]"]
_STUDY_OUTPUTS += ["[trim, modes, approximations, flying_qualities]", "[trim, modes, linear]"]
_STUDY_OUTPUTS += ["[trim, modes, sensitivities]"]


@st.composite
def six_dof_study_text(draw: st.DrawFn) -> str:
    """A 6-DOF study: a shipped deck, a grid of one or two axes over speeds (V, Mach, EAS,
    CAS), turns, sideslips and pull-ups, outputs and sensitivities."""
    name = draw(st.sampled_from(sorted(ALL_DECKS)))
    axes = draw(st.lists(st.sampled_from(sorted(_STUDY_AXES)), min_size=1, max_size=2, unique=True))
    lines = [f"aircraft: {ALL_DECKS[name]}", "model: six_dof", "grid:"]
    for axis in axes:
        values = _STUDY_AXES[axis]
        lines.append(
            f"  {axis}: {values[0] if draw(st.integers(0, 2)) else draw(st.sampled_from(values))}"
        )
    condition = {"H": "3000 m"} if "H" not in axes else {}
    if not {"V", "Mach", "EAS", "CAS"} & set(axes):
        condition["V"] = "600 ft/s" if name == "f16.yaml" else _ENVELOPE[name][0][0]
    lines.append("condition: {" + ", ".join(f"{k}: {v}" for k, v in condition.items()) + "}")
    outputs = draw(st.sampled_from(_STUDY_OUTPUTS))
    lines.append(f"outputs: {outputs}")
    if "sensitivities" in outputs:
        of = draw(st.sampled_from(["[dutch_roll.zeta]", "[roll.time_to_half, trim.alpha]", "[x]"]))
        wrt = draw(st.sampled_from(["[aero.Cn.r]", "[mass.Izz, aero.Cl.p]", "[nope]"]))
        lines.append(f"sensitivities: {{of: {of}, wrt: {wrt}}}")
    if draw(st.booleans()):
        lines.append("flying_qualities: {class: IV, category: A}")
    if draw(st.integers(0, 2)) == 0:
        y = draw(st.sampled_from(["dutch_roll.zeta", "roll.time_to_half", "fq.dutch_roll", "nope"]))
        lines.append(f"plots:\n  - {{y: {y}, x: {axes[0]}}}")
    return "\n".join(lines) + "\n"


@st.composite
def six_dof_study_case(draw: st.DrawFn) -> Case:
    """``symflight study`` of a generated 6-DOF study, mutated now and then."""
    text = draw(six_dof_study_text())
    data = text.encode()
    if draw(st.integers(0, 3)) == 0:
        tree = yaml.safe_load(text)
        data = _dump(draw(tree_mutation(tree))).encode()
    argv = ["study", "{dir}/study.yaml", "--out", "{dir}/out", "--workers", "1"]
    return Case("study6", argv, {"study.yaml": data})


def cases() -> st.SearchStrategy[Case]:
    """Every kind of case, in proportion."""
    return st.one_of(
        deck_case(),
        deck_case(),
        deck_case(),
        six_dof_case(),
        table_case(),
        set_table_case(),
        sensitivity_case(),
        design_case(),
        simulate_case(),
        report_case(),
        six_dof_study_case(),
        study_case(),
        check_case(),
        argv_case(),
    )


# ----------------------------------------------------------------------------- running
@dataclass
class Outcome:
    """What a case did: exit status (None if killed), output, seconds, how it ended."""

    code: int | None
    stdout: str
    stderr: str
    seconds: float
    ended: str  # "exit", "timeout" or "signal N"


def _child(argv: list[str], out_fd: int, err_fd: int, folder: str) -> None:  # pragma: no cover
    """In the forked process: run the command with fds 1 and 2 on the capture files (and
    native code, if a case compiles any, cached in the case's folder, not the suite's)."""
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    os.environ["SYMFLIGHT_CACHE_DIR"] = os.path.join(folder, ".cache")
    os.dup2(out_fd, 1)
    os.dup2(err_fd, 2)
    sys.stdout = open(1, "w", encoding="utf-8", errors="backslashreplace", closefd=False)
    sys.stderr = open(2, "w", encoding="utf-8", errors="backslashreplace", closefd=False)
    code = 3
    try:
        from symflight.cli import main

        code = main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except BaseException:  # noqa: BLE001 - a traceback is what the parent looks for
        import traceback

        traceback.print_exc()
        code = 4
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:  # noqa: BLE001
                pass
        os._exit(code)


def time_limit(case: Case, default: float | None = None) -> float:
    """Seconds ``case`` may take: ``default``, or its kind's (:data:`TIME_LIMITS`)."""
    return default if default is not None else TIME_LIMITS.get(case.kind, TIME_LIMIT)


def run_case(case: Case, limit: float | None = None) -> Outcome:
    """Run ``case`` in a forked child of this process, in a fresh temporary folder (killed
    after ``limit`` s, default :func:`time_limit`)."""
    limit = time_limit(case, limit)
    with tempfile.TemporaryDirectory(prefix="symflight-fuzz-") as folder:
        (Path(folder) / "f").write_text("a file, not a folder\n")
        for name, data in case.files.items():
            (Path(folder) / name).write_bytes(data)
        argv = [a.replace("{dir}", folder) for a in case.argv]
        out, err = Path(folder) / ".stdout", Path(folder) / ".stderr"
        with open(out, "wb") as out_stream, open(err, "wb") as err_stream:
            sys.stdout.flush()
            sys.stderr.flush()
            started = time.perf_counter()
            pid = os.fork()
            if pid == 0:  # pragma: no cover - the child
                os.chdir(folder)  # whatever a case writes by default stays in it
                _child(argv, out_stream.fileno(), err_stream.fileno(), folder)
            ended, code = _wait(pid, limit)
            seconds = time.perf_counter() - started
        return Outcome(code, _read(out, folder), _read(err, folder), seconds, ended)


def _read(path: Path, folder: str) -> str:
    """A captured stream (its first 20 MB: a 6-DOF ``sensitivity --json`` alone is some
    300 kB), with the case's folder written ``{dir}``."""
    return path.read_bytes()[:20_000_000].decode("utf-8", "replace").replace(folder, "{dir}")


def _wait(pid: int, time_limit: float) -> tuple[str, int | None]:
    """Wait for the child ``pid`` at most ``time_limit`` s: (how it ended, exit status)."""
    deadline = time.monotonic() + time_limit
    delay = 0.001
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            return "timeout", None
        select.select([], [], [], delay)
        delay = min(delay * 2, 0.05)
    if os.WIFSIGNALED(status):
        return f"signal {os.WTERMSIG(status)}", None
    return "exit", os.WEXITSTATUS(status)


def _message_lines(stderr: str) -> list[str]:
    """The lines of stderr that are not one-line warnings or study progress."""
    return [
        line
        for line in stderr.splitlines()
        if line.strip() and not line.startswith(("symflight: warning:", "study: "))
    ]


#: commands whose exit status 1 is a result printed on stdout, not an error: a golden file
#: that differs, design targets that cannot be met
_RESULT_1 = ("check", "design")


def problems(case: Case, outcome: Outcome, limit: float | None = None) -> list[str]:
    """What the run of ``case`` did wrong (empty: nothing)."""
    found = []
    if outcome.ended != "exit":
        found.append(f"ended by {outcome.ended} after {outcome.seconds:.1f} s")
    elif outcome.code not in (0, 1, 2):
        found.append(f"exit status {outcome.code}")
    if outcome.seconds > time_limit(case, limit):
        found.append(f"took {outcome.seconds:.1f} s")
    if "Traceback" in outcome.stderr or "Traceback" in outcome.stdout:
        found.append("a traceback")
    if "CasADi - " in outcome.stderr or "CasADi - " in outcome.stdout:
        found.append("CasADi's messages shown")
    if any(marker in outcome.stdout for marker in SOLVER_OUTPUT) and "--verbose" not in case.argv:
        found.append("CVODES's or IPOPT's own output shown")
    lines = _message_lines(outcome.stderr)
    command = case.argv[0] if case.argv else ""
    if outcome.code == 1 and command == "study":
        found.append("study not finished (a chunk failed): " + _not_finished(outcome.stdout))
    elif (outcome.code == 2 or (outcome.code == 1 and command not in _RESULT_1)) and len(
        lines
    ) != 1:
        found.append(f"{len(lines)} lines on stderr for an error, not one")
    if any(("internal error" in line or ": out of " in line) for line in lines):
        found.append("an internal error")
    if outcome.code == 0 and lines and case.kind != "argv":
        found.append(f"stderr not empty on success: {lines[0][:120]!r}")
    if outcome.code == 0 and "--json" in case.argv:
        try:
            record = json.loads(outcome.stdout)
        except ValueError:
            found.append("stdout of --json is not one JSON object")
        else:
            found += _design_problems(command, record)
    return found


def _design_problems(command: str, record: Any) -> list[str]:
    """A wrong answer of ``design --json``: targets met with a freed number outside its
    bounds (relative 1e-9)."""
    design = record.get("design") if command == "design" and isinstance(record, dict) else None
    if not isinstance(design, dict) or not design.get("met"):
        return []
    out = []
    for free in design.get("free") or []:
        after, low, high = free.get("after"), free.get("low"), free.get("high")
        slack = 1e-9 * max(abs(after or 0.0), 1e-300)
        if (low is not None and after < low - slack) or (high is not None and after > high + slack):
            out.append(
                f"design: targets met with {free.get('path')} = {after} outside [{low}, {high}]"
            )
    return out


def _not_finished(stdout: str) -> str:
    return next((line.strip() for line in stdout.splitlines() if "NOT FINISHED" in line), "")


def warm_up(kinds: tuple[str, ...] = ()) -> None:
    """Build the shipped decks' models in this process once, so that forked cases inherit
    them (a case then costs its own work only); for the new surfaces' ``kinds`` also the
    6-DOF models, the F-16 and their modes (a ``linearize`` of each, output discarded)."""
    import symflight as sf

    for path in DECKS.values():
        try:
            model = sf.build_model(sf.load_deck(path))
            sf.trim(model, {"V": 250.0 if "vant" not in path.name else 33.0, "H": 1000.0})
        except Exception:  # noqa: BLE001 - a deck that cannot trim there still warms up
            pass
    if set(kinds) <= {"deck", "study", "check", "argv"}:
        return
    runs = [[str(TABLE_DECK), "-c", "V=502ft/s", "-c", "H=0"]]
    for name, path in DECKS.items():
        runs.append([str(path), "--model", "six_dof", "-c", f"V={_ENVELOPE[name][0][0]}"])
        runs[-1] += ["-c", f"H={_ENVELOPE[name][1][0]}"]
    for argv in runs:
        _quietly(["linearize", *argv])
    if set(kinds) & {"sensitivity", "design", "report", "table", "set_table"}:
        for argv in runs:  # the sensitivities' Functions, built once (F-16: some 10 s)
            _quietly(["sensitivity", *argv, "--top", "1"])


def _quietly(argv: list[str]) -> None:
    """Run the command line in this process with its output (C-level too) discarded."""
    from symflight.cli import main

    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        main(argv)
    except BaseException:  # noqa: BLE001 - warming up only
        pass
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, null):
            os.close(fd)
