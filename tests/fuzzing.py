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
DECKS = {p.name: p for p in sorted((ROOT / "aircraft").glob("*.yaml")) if p.name != "f16.yaml"}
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
#: address space of a case's process, bytes (a memory bomb fails instead of swapping)
MEMORY_LIMIT = 6 << 30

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
    }.get(command, [[]])
    return Case(command, argv + draw(st.sampled_from(extra)))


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


def cases() -> st.SearchStrategy[Case]:
    """Every kind of case, in proportion."""
    return st.one_of(
        deck_case(),
        deck_case(),
        deck_case(),
        six_dof_case(),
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


def run_case(case: Case, time_limit: float = TIME_LIMIT) -> Outcome:
    """Run ``case`` in a forked child of this process, in a fresh temporary folder."""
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
            ended, code = _wait(pid, time_limit)
            seconds = time.perf_counter() - started
        return Outcome(code, _read(out, folder), _read(err, folder), seconds, ended)


def _read(path: Path, folder: str) -> str:
    """A captured stream (its first 200 kB), with the case's folder written ``{dir}``."""
    return path.read_bytes()[:200_000].decode("utf-8", "replace").replace(folder, "{dir}")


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


def problems(case: Case, outcome: Outcome, time_limit: float = TIME_LIMIT) -> list[str]:
    """What the run of ``case`` did wrong (empty: nothing)."""
    found = []
    if outcome.ended != "exit":
        found.append(f"ended by {outcome.ended} after {outcome.seconds:.1f} s")
    elif outcome.code not in (0, 1, 2):
        found.append(f"exit status {outcome.code}")
    if outcome.seconds > time_limit:
        found.append(f"took {outcome.seconds:.1f} s")
    if "Traceback" in outcome.stderr or "Traceback" in outcome.stdout:
        found.append("a traceback")
    if "CasADi - " in outcome.stderr or "CasADi - " in outcome.stdout:
        found.append("CasADi's messages shown")
    lines = _message_lines(outcome.stderr)
    command = case.argv[0] if case.argv else ""
    if outcome.code == 1 and command == "study":
        found.append("study not finished (a chunk failed): " + _not_finished(outcome.stdout))
    elif (outcome.code == 2 or (outcome.code == 1 and command != "check")) and len(lines) != 1:
        found.append(f"{len(lines)} lines on stderr for an error, not one")
    if any(("internal error" in line or ": out of " in line) for line in lines):
        found.append("an internal error")
    if outcome.code == 0 and lines and case.kind != "argv":
        found.append(f"stderr not empty on success: {lines[0][:120]!r}")
    if outcome.code == 0 and "--json" in case.argv:
        try:
            json.loads(outcome.stdout)
        except ValueError:
            found.append("stdout of --json is not one JSON object")
    return found


def _not_finished(stdout: str) -> str:
    return next((line.strip() for line in stdout.splitlines() if "NOT FINISHED" in line), "")


def warm_up() -> None:
    """Build the shipped decks' models in this process once, so that forked cases inherit
    them (a case then costs its own work only)."""
    import symflight as sf

    for path in DECKS.values():
        try:
            model = sf.build_model(sf.load_deck(path))
            sf.trim(model, {"V": 250.0 if "vant" not in path.name else 33.0, "H": 1000.0})
        except Exception:  # noqa: BLE001 - a deck that cannot trim there still warms up
            pass
