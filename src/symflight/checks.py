"""Checks for CI: golden linearizations and a finite-difference cross-check of A and B.

``compare_golden`` re-runs the deck and condition recorded in a saved
``symflight linearize --json`` output and lists every entry that moved;
``fd_jacobians`` is an independent Richardson-extrapolated central difference of
the compiled dynamics, to confirm the symbolic Jacobian.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .deck import load_deck
from .errors import DeckError, UsageError, shown
from .linear import LinearModel, linearize
from .model import build_model
from .modes import modes
from .records import linearization_record
from .trim import trim

__all__ = [
    "Difference",
    "compare_golden",
    "fd_jacobians",
    "fd_check",
    "rerun_record",
    "check_tolerance",
]


def check_tolerance(value: float, option: str, *, zero: bool = False) -> float:
    """A tolerance as a float: positive and finite (``zero`` allows 0, for an absolute one).

    A NaN tolerance would make every comparison false (``err > nan``: nothing ever
    fails), an infinite or negative one makes the check meaningless.

    Raises
    ------
    UsageError
        ``--rtol nan: expected a positive finite tolerance, found nan``.
    """
    number = float(value)
    if math.isfinite(number) and (number > 0.0 or (zero and number == 0.0)):
        return number
    what = "a non-negative" if zero else "a positive"
    raise UsageError(f"{option} {value:g}", f"expected {what} finite tolerance, found {value:g}")


@dataclass(frozen=True)
class Difference:
    """One entry that differs: where, the golden value, the new one, the relative change."""

    entry: str
    golden: float
    current: float

    @property
    def relative(self) -> float:
        scale = abs(self.golden)
        return abs(self.current - self.golden) / scale if scale > 0 else math.inf


def _resolve_deck(record: Mapping[str, Any], golden_path: str) -> str:
    """The deck of a record: as given (from here), beside the golden file, or absolute."""
    deck = record["deck"]
    if os.path.exists(deck):
        return deck
    beside = os.path.join(os.path.dirname(os.path.abspath(golden_path)), deck)
    if os.path.exists(beside):
        return beside
    resolved = record.get("deck_resolved")
    return resolved if isinstance(resolved, str) and os.path.exists(resolved) else deck


def read_golden(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a saved ``linearize --json`` record (one-line errors for bad files)."""
    source = os.fspath(path)
    try:
        with open(source, encoding="utf-8") as stream:
            record = json.load(stream)
    except FileNotFoundError:
        raise DeckError(source, "", "file not found") from None
    except json.JSONDecodeError as exc:
        raise DeckError(
            source, "", f"expected JSON, found a syntax error: {exc.msg}", exc.lineno
        ) from None
    if not isinstance(record, dict):
        raise DeckError(source, "", "expected a JSON object from 'symflight linearize --json'")
    for key in ("deck", "condition", "states", "inputs", "A", "B", "trim"):
        if key not in record:
            raise DeckError(
                source, key, "missing key (expected the output of 'symflight linearize --json')"
            )
    _check_record(record, source)
    return record


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _check_record(record: Mapping[str, Any], source: str) -> None:
    """The shapes and types of a golden record's entries (one line naming the key)."""

    def fail(key: str, expected: str) -> DeckError:
        found = record_at(key)
        return DeckError(source, key, f"expected {expected}, found {shown(found)}")

    def record_at(key: str) -> Any:
        value: Any = record
        for part in key.split("."):
            value = value.get(part) if isinstance(value, dict) else None
        return value

    if not isinstance(record["deck"], str):
        raise fail("deck", "a deck path")
    for key in ("set", "condition", "trim.states", "trim.controls"):
        value = record_at(key)
        if key == "set" and value is None:
            continue
        if not isinstance(value, dict) or (
            key != "set" and not all(_is_number(v) for v in value.values())
        ):
            raise fail(key, "a mapping" + ("" if key == "set" else " of numbers"))
    for key in ("states", "inputs"):
        names = record[key]
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise fail(key, "a list of names")
    _check_matrix(record, "A", len(record["states"]), len(record["states"]), source)
    _check_matrix(record, "B", len(record["states"]), len(record["inputs"]), source)
    eigs = record.get("eigenvalues", [])
    if not isinstance(eigs, list) or not all(
        isinstance(e, list) and len(e) == 2 and all(_is_number(x) for x in e) for e in eigs
    ):
        raise DeckError(
            source, "eigenvalues", f"expected a list of [re, im] pairs, found {shown(eigs)}"
        )


def _check_matrix(record: Mapping[str, Any], key: str, rows: int, cols: int, source: str) -> None:
    M = record[key]
    ok = (
        isinstance(M, list)
        and len(M) == rows
        and all(isinstance(r, list) and len(r) == cols and all(_is_number(v) for v in r) for r in M)
    )
    if not ok:
        raise DeckError(
            source, key, f"expected a {rows}×{cols} matrix of numbers, found {shown(M)}"
        )


def rerun_record(record: Mapping[str, Any], golden_path: str = ".") -> dict[str, Any]:
    """Re-run the deck, overrides, condition, states and inputs of a record."""
    deck = load_deck(_resolve_deck(record, golden_path), record.get("set") or {})
    name = record.get("model")  # (records before the 6-DOF model have the deck's)
    if name is not None and not isinstance(name, str):
        raise DeckError(golden_path, "model", f"expected a model name, found {shown(name)}")
    model = build_model(deck, name)
    op = trim(model, record["condition"])
    lin = linearize(op, record["states"], record["inputs"])
    return linearization_record(lin, modes(lin), record["deck"], record.get("set") or {})


def _entries(record: Mapping[str, Any]) -> dict[str, float]:
    out: dict[str, float] = {}
    for section in ("states", "controls"):
        for name, value in record["trim"][section].items():
            out[f"trim.{section}.{name}"] = float(value)
    for matrix, rows, cols in (("A", "states", "states"), ("B", "states", "inputs")):
        for i, r in enumerate(record[rows]):
            for j, c in enumerate(record[cols]):
                out[f"{matrix}[{r},{c}]"] = float(record[matrix][i][j])
    for k, (re, im) in enumerate(record.get("eigenvalues", [])):
        out[f"eigenvalues[{k}].re"] = float(re)
        out[f"eigenvalues[{k}].im"] = float(im)
    return out


def compare_golden(
    path: str | os.PathLike[str], rtol: float = 1e-9, atol: float = 1e-12
) -> tuple[list[Difference], int]:
    """Entries that moved beyond ``|new - old| <= rtol·|old| + atol``.

    Returns
    -------
    differences : list of Difference
    compared : int
        How many entries were compared.
    """
    rtol = check_tolerance(rtol, "rtol")
    atol = check_tolerance(atol, "atol", zero=True)
    source = os.fspath(path)
    golden = read_golden(source)
    current = rerun_record(golden, source)
    if list(current["states"]) != list(golden["states"]) or list(current["inputs"]) != list(
        golden["inputs"]
    ):
        raise DeckError(source, "states", "the names recorded differ from the model's")
    old, new = _entries(golden), _entries(current)
    diffs = []
    for key in sorted(set(old) | set(new), key=lambda k: list(old).index(k) if k in old else 1e9):
        a, b = old.get(key, math.nan), new.get(key, math.nan)
        if not (abs(b - a) <= rtol * abs(a) + atol):
            diffs.append(Difference(key, a, b))
    return diffs, len(old)


def fd_jacobians(
    model: Any, x: np.ndarray, u: np.ndarray, rel_step: float = 1e-3
) -> tuple[np.ndarray, np.ndarray]:
    """A and B by Richardson-extrapolated central differences of the compiled f.

    D(h) = (f(x+h) − f(x−h))/(2h); the estimate (4·D(h/2) − D(h))/3 has error O(h⁴).
    The step is ``rel_step·max(1, |x_j|)`` per variable.
    """
    p = model.param_values

    def f(xv: np.ndarray, uv: np.ndarray) -> np.ndarray:
        return np.asarray(model.f(xv, uv, p)).ravel()

    def jac(which: int) -> np.ndarray:
        base = x if which == 0 else u
        cols = []
        for j in range(len(base)):
            h = rel_step * max(1.0, abs(base[j]))

            def d(step: float, j: int = j) -> np.ndarray:
                plus, minus = base.copy(), base.copy()
                plus[j] += step
                minus[j] -= step
                if which == 0:
                    return (f(plus, u) - f(minus, u)) / (2 * step)
                return (f(x, plus) - f(x, minus)) / (2 * step)

            cols.append((4 * d(h / 2) - d(h)) / 3)
        return np.column_stack(cols)

    return jac(0), jac(1)


def fd_check(
    lin: LinearModel, rtol: float = 1e-6, rel_step: float = 1e-3
) -> tuple[list[Difference], float]:
    """Compare a linear model's A and B with :func:`fd_jacobians`.

    An entry fails when ``|fd - exact| > rtol·(|exact| + 1e-6·max(|row|, |ẋ_i|))``, i.e.
    relative, with a floor from the largest entry of its row or the size of the state
    derivative itself (ẋ = V of a position at the trim: the differences' rounding is
    relative to it).

    Returns
    -------
    differences : list of Difference
    worst : float
        The largest such scaled error found.
    """
    rtol = check_tolerance(rtol, "rtol")
    rel_step = check_tolerance(rel_step, "rel_step")
    op = lin.operating_point
    model = op.model
    A_fd, B_fd = fd_jacobians(model, op.x, op.u, rel_step)
    si = [model.state_names.index(n) for n in lin.state_names]
    ui = [model.control_names.index(n) for n in lin.input_names]
    A_fd, B_fd = A_fd[np.ix_(si, si)], B_fd[np.ix_(si, ui)]
    size = np.abs(model.xdot(op.x, op.u))[si]
    diffs: list[Difference] = []
    worst = 0.0
    for name, exact, approx, cols in (
        ("A", lin.A, A_fd, lin.state_names),
        ("B", lin.B, B_fd, lin.input_names),
    ):
        for i, r in enumerate(lin.state_names):
            row = max(np.max(np.abs(lin.A[i])), np.max(np.abs(lin.B[i])), size[i], 1e-300)
            floor = 1e-6 * row
            for j, c in enumerate(cols):
                err = abs(approx[i, j] - exact[i, j]) / (abs(exact[i, j]) + floor)
                worst = max(worst, err)
                if err > rtol:
                    diffs.append(Difference(f"{name}[{r},{c}]", exact[i, j], approx[i, j]))
    return diffs, worst


def difference_table(
    diffs: Sequence[Difference], labels: tuple[str, str] = ("golden", "now")
) -> str:
    """The table printed by ``symflight check``."""
    width = max(12, *(len(d.entry) for d in diffs)) if diffs else 12
    lines = [f"{'entry':<{width}} {labels[0]:>22} {labels[1]:>22} {'rel. change':>12}"]
    for d in diffs:
        lines.append(
            f"{d.entry:<{width}} {d.golden:>22.15g} {d.current:>22.15g} {d.relative:>12.3e}"
        )
    return "\n".join(lines)
