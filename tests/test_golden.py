"""Golden files: today's numbers, frozen, so that a refactor can be checked against them.

Every entry of ``tests/golden/MANIFEST.json`` is a ``symflight`` command line and the
file it produced (stdout of ``trim``/``linearize --json``, ``report.json`` of ``report``,
``results.csv``/``summary.json`` of ``study``).  Each test re-runs one command with the
current code, in process through ``symflight.cli.main(argv)`` from the repository root,
and compares the output with the golden file:

* JSON: every key of the golden object must still exist (new keys may be added; none
  removed or renamed), lists keep their length, booleans, integers, strings and nulls are
  equal, and numbers agree to :data:`RTOL` relative with an absolute floor of
  :data:`ATOL`:  ``|a - b| <= RTOL * max(|a|, |b|) + ATOL``.  Keys in
  :data:`SKIPPED_KEYS` (timings, version strings, output paths) are not compared; the
  few exceptions to the tolerance are :data:`ABS_FLOORS` and :data:`SIMULATION_RTOL`.
* CSV (study tables): the same columns (new ones allowed) and rows, every cell equal
  with the same tolerance; an empty cell is NaN and NaN equals NaN; text cells are equal.

A failure names the golden file and the key path (or row and column) of the first
difference.  The golden files are written by ``tests/golden/regenerate.py``: run it only
when a change of the numbers is intended (see its docstring).
"""

from __future__ import annotations

import contextlib
import copy
import csv
import io
import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from symflight.cli import main

GOLDEN = Path(__file__).resolve().parent / "golden"
MANIFEST = json.loads((GOLDEN / "MANIFEST.json").read_text(encoding="utf-8"))
ENTRIES: list[dict[str, Any]] = MANIFEST["entries"]

#: relative tolerance of every number
RTOL = 1e-9
#: absolute floor, for the values that are zero only to rounding (trim residuals ~1e-16 …
#: 2e-13, alphadot ~1e-15, Cm ~1e-18, A entries such as dV̇/dH ~1e-20): SI units, so it is
#: 1e-12 of whatever unit the quantity has
ATOL = 1e-12
#: absolute floors of particular keys (JSON key or last dotted part of a CSV column), for
#: quantities that are zero to rounding on a large scale: the aerodynamic/thrust pitching
#: moments in N m balance to ~1e-10 of terms of ~1e5 … 1e6 N m (the Mirage's M_A at trim is
#: -3.2e-11 N m, and a one-ulp change of V moves it by 200 %)
ABS_FLOORS = {"M_A": 1e-6, "M_F": 1e-6}
#: report.json ``simulations[*]``: max_deviation, max_difference and relative_difference
#: summarise CVODES runs (tolerances 1e-10); the nonlinear-minus-linear differences are
#: small, and a one-ulp change of V or mass.m moves them by up to 3.5e-7 relative (measured
#: on all four report goldens), so these are compared to this relative tolerance instead
SIMULATION_RTOL = 1e-5
SIMULATION_KEYS = frozenset({"max_deviation", "max_difference", "relative_difference"})
#: keys not compared, wherever they appear, and why.  Compared although they look like
#: environment: ``deck`` (the DECK argument as given, ``aircraft/a310.yaml``, the same from
#: the repository root) and the report's relative file names (``response_alpha.csv``).
SKIPPED_KEYS = {
    "solve_time": "trim.solve_time: IPOPT wall-clock time of the run",
    "time": "study summary.json: wall-clock time of the run",
    "generator": "report.json report.generator: 'symflight <version>', changes with a version bump",
    "table": "study summary.json: path of the results table in the run's --out folder",
    "plots": "study summary.json: paths of the plots in the run's --out folder",
    "evaluation": "study summary.json: 'CasADi VM' or 'native code', depends on a C compiler "
    "and the native-code cache (the numbers are the same either way)",
    "deck_resolved": "the absolute path of the deck the run read (the F-16's tables sit "
    "beside it): a path of the machine, not a number",
}

_RUNS: dict[tuple[str, ...], tuple[int, str, str, Path]] = {}


@pytest.fixture(scope="module")
def out_root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("golden-runs")


def run(argv: list[str], out_root: Path) -> tuple[int, str, str, Path]:
    """``main(argv)`` in process, once per distinct argv ({out}: a fresh folder)."""
    key = tuple(argv)
    if key not in _RUNS:
        folder = out_root / f"out-{len(_RUNS)}"
        args = [str(folder) if a == "{out}" else a for a in argv]
        stdout, stderr = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            code = main(args)
        _RUNS[key] = (code, stdout.getvalue(), stderr.getvalue(), folder)
    return _RUNS[key]


# --------------------------------------------------------------------------- comparison
def _fmt(path: tuple[Any, ...]) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "(top level)"


def _tolerance(path: tuple[Any, ...]) -> tuple[float, float]:
    names = [p for p in path if isinstance(p, str)]
    rtol = RTOL
    if names and names[0] == "simulations" and SIMULATION_KEYS.intersection(names):
        rtol = SIMULATION_RTOL
    last = names[-1].rsplit(".", 1)[-1] if names else ""
    return rtol, ABS_FLOORS.get(last, ATOL)


def _close(a: float, b: float, rtol: float, atol: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= rtol * max(abs(a), abs(b)) + atol


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def diff_json(golden: Any, new: Any, path: tuple[Any, ...] = ()) -> Iterator[str]:
    """Every difference of ``new`` from ``golden`` (see the module docstring), in order."""
    if isinstance(golden, dict):
        yield from _diff_object(golden, new, path)
    elif isinstance(golden, list):
        yield from _diff_list(golden, new, path)
    elif isinstance(golden, float):
        yield from _diff_float(golden, new, path)
    elif isinstance(golden, bool) or golden is None or isinstance(golden, str):
        if type(new) is not type(golden) or new != golden:
            yield f"{_fmt(path)}: golden {golden!r}, now {new!r}"
    elif isinstance(golden, int):
        if isinstance(new, bool) or not isinstance(new, int) or new != golden:
            yield f"{_fmt(path)}: golden {golden!r}, now {new!r}"
    else:  # pragma: no cover - json.load gives no other types
        raise TypeError(f"{_fmt(path)}: unexpected golden type {type(golden).__name__}")


def _diff_object(golden: dict, new: Any, path: tuple[Any, ...]) -> Iterator[str]:
    if not isinstance(new, dict):
        yield f"{_fmt(path)}: golden is an object, now {type(new).__name__} {new!r:.80}"
        return
    for key, value in golden.items():
        if key in SKIPPED_KEYS:
            continue
        if key not in new:
            yield f"{_fmt((*path, key))}: missing (removed or renamed)"
            continue
        yield from diff_json(value, new[key], (*path, key))


def _diff_list(golden: list, new: Any, path: tuple[Any, ...]) -> Iterator[str]:
    if not isinstance(new, list):
        yield f"{_fmt(path)}: golden is a list, now {type(new).__name__} {new!r:.80}"
    elif len(golden) != len(new):
        yield f"{_fmt(path)}: golden has {len(golden)} items, now {len(new)}"
    else:
        for i, (g, n) in enumerate(zip(golden, new, strict=True)):
            yield from diff_json(g, n, (*path, i))


def _diff_float(golden: float, new: Any, path: tuple[Any, ...]) -> Iterator[str]:
    if not _is_number(new):
        yield f"{_fmt(path)}: golden {golden!r}, now {new!r} (not a number)"
        return
    rtol, atol = _tolerance(path)
    if not _close(golden, float(new), rtol, atol):
        scale = max(abs(golden), abs(new))
        rel = abs(golden - new) / scale if scale else 0.0
        yield (
            f"{_fmt(path)}: golden {golden!r}, now {new!r} (relative difference {rel:.3g}; "
            f"tolerance {rtol:g} relative + {atol:g})"
        )


def _cell_number(text: str) -> float | None:
    if text == "":
        return math.nan  # pyarrow writes a null (NaN) as an empty field
    try:
        return float(text)
    except ValueError:
        return None


def diff_csv(golden_text: str, new_text: str) -> Iterator[str]:
    """Every difference of the ``new`` table from the ``golden`` one, in order."""
    golden = list(csv.reader(io.StringIO(golden_text)))
    new = list(csv.reader(io.StringIO(new_text)))
    if not golden:
        return
    if not new:
        yield "(table): empty"
        return
    g_head, n_head = golden[0], new[0]
    missing = [c for c in g_head if c not in n_head]
    for column in missing:
        yield f"column {column!r}: missing (removed or renamed)"
    if len(golden) != len(new):
        yield f"(table): golden has {len(golden) - 1} rows, now {len(new) - 1}"
        return
    index = {c: n_head.index(c) for c in g_head if c in n_head}
    for r, (g_row, n_row) in enumerate(zip(golden[1:], new[1:], strict=True)):
        point = f" (point {g_row[g_head.index('point')]})" if "point" in g_head else ""
        for j, column in enumerate(g_head):
            if column not in index:
                continue
            g, n = g_row[j], n_row[index[column]]
            if g == n:
                continue
            gx, nx = _cell_number(g), _cell_number(n)
            rtol, atol = _tolerance((column,))
            if gx is not None and nx is not None and _close(gx, nx, rtol, atol):
                continue
            yield f"row {r}{point}, column {column!r}: golden {g!r}, now {n!r}"


def _report(name: str, differences: list[str]) -> str:
    shown = "\n  ".join(differences[1:6])
    more = f"\n  … and {len(differences) - 6} more" if len(differences) > 6 else ""
    others = (
        f"\n{len(differences) - 1} more difference(s):\n  {shown}{more}"
        if len(differences) > 1
        else ""
    )
    return f"{name}: first difference at {differences[0]}{others}"


# --------------------------------------------------------------------------- the tests
@pytest.mark.parametrize("entry", ENTRIES, ids=[e["file"] for e in ENTRIES])
def test_golden(entry: dict[str, Any], out_root: Path) -> None:
    name = entry["file"]
    code, stdout, stderr, folder = run(entry["argv"], out_root)
    assert code == entry["exit_code"], (
        f"{name}: exit status {code}, golden {entry['exit_code']}\n{stderr}"
    )
    if entry["output"] == "stdout":
        text = stdout
    else:
        path = folder / entry["output"]
        assert path.is_file(), f"{name}: the run wrote no {entry['output']} in its --out folder"
        text = path.read_text(encoding="utf-8")
    golden_text = (GOLDEN / name).read_text(encoding="utf-8")
    if name.endswith(".csv"):
        differences = list(diff_csv(golden_text, text))
    else:
        try:
            new = json.loads(text)
        except json.JSONDecodeError as exc:
            pytest.fail(f"{name}: the output is not JSON ({exc}): {text[:200]!r}")
        differences = list(diff_json(json.loads(golden_text), new))
    if differences:
        pytest.fail(_report(name, differences), pytrace=False)


def test_manifest_lists_every_golden_file() -> None:
    listed = {e["file"] for e in ENTRIES}
    present = {p.name for p in GOLDEN.iterdir() if p.suffix in (".json", ".csv")}
    present.discard("MANIFEST.json")
    assert listed == present
    assert len(listed) == len(ENTRIES), "a golden file is listed twice"


def test_comparison_catches_changes() -> None:
    """The comparison itself: tolerance, removed keys, lengths, key paths in messages."""
    golden = json.loads((GOLDEN / "report_a310_V250_H4000.json").read_text(encoding="utf-8"))
    assert list(diff_json(golden, golden)) == []
    new = copy.deepcopy(golden)
    new["extra"] = 1  # new keys are allowed
    new["trim"]["solve_time"] = 99.0  # skipped
    new["modes"][1]["zeta"] *= 1 + 5e-10  # within the tolerance
    assert list(diff_json(golden, new)) == []
    new["modes"][1]["zeta"] *= 1 + 1e-8
    assert [d.split(":")[0] for d in diff_json(golden, new)] == ["modes[1].zeta"]
    new = copy.deepcopy(golden)
    del new["outputs"]["Mach"]
    new["A"][2].append(0.0)
    new["trim"]["converged"] = 1
    found = [d.split(":")[0] for d in diff_json(golden, new)]
    assert found == ["trim.converged", "outputs.Mach", "A[2]"]
    new = copy.deepcopy(golden)
    new["simulations"][1]["max_difference"]["V"] *= 1 + 1e-6  # SIMULATION_RTOL
    new["outputs"]["M_A"] += 1e-7  # ABS_FLOORS
    new["outputs"]["alphadot"] = 5e-13  # ATOL
    assert list(diff_json(golden, new)) == []
    table = "point,V,status,alpha\n0,150,ok,0.5\n1,300,failed,\n"
    assert (
        list(
            diff_csv(
                table,
                table.replace("point,", "point,new,")
                .replace("\n0,", "\n0,x,")
                .replace("\n1,", "\n1,y,"),
            )
        )
        == []
    )
    assert list(diff_csv(table, table.replace("0.5", "0.500000001"))) == [
        "row 0 (point 0), column 'alpha': golden '0.5', now '0.500000001'"
    ]
    assert list(diff_csv(table, table.replace("0.5", "0.50000000000001"))) == []
    assert list(diff_csv(table, table.replace(",failed,", ",failed,1.0"))) == [
        "row 1 (point 1), column 'alpha': golden '', now '1.0'"
    ]
