"""What a study run produced: the counts of its table (trims, methods, failure reasons
grouped with the range of what they needed, validity warnings) and its ``summary.json``
and the text ``symflight study`` prints (:class:`Summary`)."""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from symflight.analysis.validity import validity
from symflight.study.compute import STATUS_OK
from symflight.study.storage import text_codes, to_numpy

__all__ = ["Summary", "reason_group", "validity_words"]


def validity_words(model: Any) -> list[str]:
    """The words of a model's validity checks, in the bit order of ``warnings.kinds``."""
    check = validity(model)
    return [check.describe(k) for k in range(len(check.checks))]


_NEEDS = re.compile(r"needs (\w+) (-?[0-9.e+-]+)(°?) \((\w+) (-?[0-9.e+-]+)°?\)")


def reason_group(reason: str) -> tuple[str, dict[str, float]]:
    """``needs throttle 1.28 (max 1)`` -> (``needs throttle > max 1``, {throttle: 1.28})."""
    needed: dict[str, float] = {}

    def sub(m: re.Match[str]) -> str:
        name, need, unit, word, lim = m.groups()
        needed[name] = float(need)
        sign = ">" if float(need) > float(lim) else "<"
        return f"needs {name} {sign} {word} {lim}{unit}"

    return _NEEDS.sub(sub, reason), needed


@dataclass
class Summary:
    """What a study run produced (also written as ``summary.json``)."""

    name: str
    aircraft: str
    points: int = 0
    converged: int = 0
    methods: Counter = field(default_factory=Counter)
    failed: int = 0
    reasons: dict[str, int] = field(default_factory=dict)
    needed: dict[str, dict[str, list[float]]] = field(default_factory=dict)
    computed: int = 0
    time: float = 0.0
    #: seconds from the start of the computing to the last chunk written (the clock of the
    #: progress lines: both give points/s as computed / compute_time)
    compute_time: float = 0.0
    workers: str = ""
    #: why fewer processes ran than ``--workers`` asked for (empty if as asked)
    workers_note: str = ""
    #: how the Functions ran: "native code" or "CasADi VM" (see symflight.analysis.native)
    evaluation: str = ""
    table: list[str] = field(default_factory=list)
    plots: list[str] = field(default_factory=list)
    missing_chunks: list[int] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    columns: int = 0
    #: factor from SI to the unit a reason shows a trim unknown in (degrees for angles)
    shown: dict[str, float] = field(default_factory=dict, repr=False)
    #: the validity checks in words (bit k of ``warnings.kinds``: check k)
    checks: list[str] = field(default_factory=list, repr=False)
    #: points with validity warnings, and how many points fail each check (by its words)
    warned: int = 0
    warnings: dict[str, int] = field(default_factory=dict)

    def consume(self, t: Any) -> None:
        """Count the rows of the Arrow table ``t`` (a chunk of the results, in order).

        The text columns are read as codes into their few distinct texts
        (:func:`~symflight.study.storage.text_codes`): each distinct text is decoded, and
        each distinct reason parsed, once."""
        codes, texts = text_codes(t.column("status"))
        ok = np.isin(codes, [i for i, s in enumerate(texts) if s == STATUS_OK])
        n_ok = int(np.count_nonzero(ok))
        self.points += len(ok)
        self.converged += n_ok
        self.failed += len(ok) - n_ok
        if n_ok:
            codes, texts = text_codes(t.column("method"), np.flatnonzero(ok))
            for text, count in zip(texts, np.bincount(codes).tolist(), strict=True):
                self.methods[text] += count
        bad = np.flatnonzero(~ok)
        if bad.size:
            self._failures(t, bad)
        if self.checks and "warnings.kinds" in t.column_names:
            self._warnings(to_numpy(t.column("warnings.kinds")))

    def _warnings(self, kinds: np.ndarray) -> None:
        """Count the points with validity warnings and each check's (the column's bits)."""
        kinds = np.asarray(kinds, dtype=np.int64)
        self.warned += int(np.count_nonzero(kinds))
        bits = np.left_shift(np.int64(1), np.arange(len(self.checks), dtype=np.int64))
        counts = np.count_nonzero((kinds[:, None] & bits[None, :]) != 0, axis=0)
        for k in np.flatnonzero(counts).tolist():
            words = self.checks[k]
            self.warnings[words] = self.warnings.get(words, 0) + int(counts[k])

    def _failures(self, t: Any, rows: np.ndarray) -> None:
        """Group the failed ``rows`` of ``t`` by reason, with the ranges of values needed
        (the needs.* columns, as the reason shows them; else the reason's own number).
        Each distinct reason is parsed once; the rows are grouped on its code."""
        codes, reasons = text_codes(t.column("reason"), rows)
        groups: dict[str, int] = {}  # group -> its number, in the order of its first row
        numbers: dict[str, dict[str, list[float]]] = {}  # group -> name -> reasons' numbers
        of_text = []  # the group number of each distinct reason
        for r in reasons:
            group, named = reason_group(r or "")
            of_text.append(groups.setdefault(group, len(groups)))
            for name, value in named.items():  # (a group's text names the same quantities)
                numbers.setdefault(group, {}).setdefault(name, []).append(value)
        of_row = np.asarray(of_text, dtype=np.int64)[codes]
        counts = np.bincount(of_row, minlength=len(groups)).tolist()
        for (group, g), count in zip(groups.items(), counts, strict=True):
            self.reasons[group] = self.reasons.get(group, 0) + count
            for name, values in numbers.get(group, {}).items():
                column = f"needs.{name}"
                if column in t.column_names:
                    values = to_numpy(t.column(column))[rows[of_row == g]]
                    values = values * self.shown.get(name, 1.0)
                lo, hi = float(np.min(values)), float(np.max(values))
                lo_hi = self.needed.setdefault(group, {}).setdefault(name, [lo, hi])
                lo_hi[0], lo_hi[1] = min(lo_hi[0], lo), max(lo_hi[1], hi)

    def forget_results(self) -> None:
        """Drop the counts of the rows consumed (a run that did not finish reports none)."""
        self.points = self.converged = self.failed = self.warned = 0
        self.methods, self.reasons, self.needed, self.warnings = Counter(), {}, {}, {}

    def text(self) -> str:
        lines = [f"study {self.name}: {self.aircraft}, {self.points} points"]
        how = ", ".join(
            f"{n} {_METHOD.get(m, m)}"
            for m, n in sorted(self.methods.items(), key=lambda kv: -kv[1])
        )
        lines.append(f"  converged {self.converged}" + (f" ({how})" if how else ""))
        lines.append(f"  failed    {self.failed}")
        for group, count in sorted(self.reasons.items(), key=lambda kv: -kv[1]):
            ranges = self.needed.get(group, {})
            extra = "; ".join(f"{n} needed {_g(a)} … {_g(b)}" for n, (a, b) in ranges.items())
            lines.append(f"    {count:>7}  {group}" + (f"  ({extra})" if extra else ""))
        lines += self._warning_lines()
        rate = self.computed / self.compute_time if self.compute_time > 0 else 0.0
        lines.append(
            f"  time {self.time:.2f} s; {self.computed} points computed in this run in "
            f"{self.compute_time:.2f} s ({rate:.0f} points/s; {self.workers}"
            + (f", {self.evaluation})" if self.evaluation else ")")
        )
        if self.workers_note:
            lines.append(f"  {self.workers_note}")
        if self.missing_chunks:
            lines.append(
                f"  NOT FINISHED: {len(self.missing_chunks)} chunks failed "
                f"({self.errors[0] if self.errors else ''}); run again with --resume"
            )
        for path in self.table:
            lines.append(f"table {path} ({self.points} rows, {self.columns} columns)")
        for path in self.plots:
            lines.append(f"plot  {path}")
        return "\n".join(lines)

    def _warning_lines(self) -> list[str]:
        """``  warnings  N points`` and one line per check with its count (most first)."""
        if not self.warned:
            return []
        lines = [f"  warnings  {self.warned} points with validity warnings"]
        for words, count in sorted(self.warnings.items(), key=lambda kv: -kv[1]):
            lines.append(f"    {count:>7}  {words}")
        return lines

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "aircraft": self.aircraft,
            "points": self.points,
            "converged": self.converged,
            "methods": dict(self.methods),
            "failed": self.failed,
            "reasons": self.reasons,
            "needed": self.needed,
            "warned": self.warned,
            "warnings": self.warnings,
            "computed": self.computed,
            "time": self.time,
            "compute_time": self.compute_time,
            "workers": self.workers,
            "workers_note": self.workers_note,
            "evaluation": self.evaluation,
            "table": self.table,
            "plots": self.plots,
            "missing_chunks": self.missing_chunks,
            "errors": self.errors,
        }


_METHOD = {"newton": "by vectorised Newton", "ipopt": "by IPOPT"}


def _g(v: float) -> str:
    return f"{v:.6g}"
