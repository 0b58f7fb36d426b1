"""Where a time response may start and where it must stay: the limits of :func:`symflight.simulate`.

* :func:`check_limits` — a held control (trim + step) within the deck's
  ``controls.<name>.min/max``, the initial state (trim + perturbation) within the deck's
  ``limits.<name>.min/max`` and the model's flight-condition ranges, a perturbation at
  most :data:`PERTURBATION_RANGES` (or the trim speed): else a one-line ``UsageError``;
* :func:`validity_rules` and :func:`first_invalid` — the bounds a nonlinear response must
  stay inside along the run (the deck's ``limits.<state>`` and the ranges of
  :data:`VALIDITY_CONDITIONS`), and where a stretch of it first left them: a :class:`Cut`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from symflight.analysis.conditions import ConditionError, parse_value
from symflight.analysis.trim import OperatingPoint
from symflight.errors import UsageError

__all__ = [
    "Cut",
    "PERTURBATION_RANGES",
    "Rule",
    "VALIDITY_CONDITIONS",
    "check_limits",
    "first_invalid",
    "validity_rules",
]

#: condition ranges that bound the model's validity along a response (the atmosphere's
#: altitudes, V > 0, |β| < 90°); those of γ and φ only bound a trim (a loop or a roll past
#: 90° bank is still inside the equations)
VALIDITY_CONDITIONS = ("V", "H", "beta", "alpha")

#: the largest initial perturbation of a state, by SI unit: angles 180°, rates 360°/s,
#: a percentage 100 %; a speed at most the trim speed (see :func:`check_limits`)
PERTURBATION_RANGES: dict[str, float] = {"rad": math.pi, "rad/s": 2.0 * math.pi, "%": 100.0}


@dataclass(frozen=True)
class Cut:
    """Where a nonlinear response left the model's validity (or could not be integrated).

    Attributes
    ----------
    t : float
        The time (s) it left: the crossing, interpolated between the last valid and the
        first invalid output point, or the last point computed when the integrator failed.
    reason : str
        ``H < -5000 m (the 1976 standard atmosphere, geopotential altitude)``,
        ``alpha > 20 deg (limits.alpha)``, ``the state is not finite``, ``the integrator
        failed (CV_TOO_MUCH_WORK)``.
    """

    t: float
    reason: str

    @property
    def message(self) -> str:
        """``left the model's validity at t = 12.3 s: H < -5000 m (…)``."""
        return f"left the model's validity at t = {self.t:.4g} s: {self.reason}"


def _shown(signal: Any, value: float) -> str:
    """A value as people read it (``580.3 %``, ``23.1 deg``)."""
    return f"{signal.shown(value):.4g} {signal.shown_unit}".rstrip(" -")


def _deck_range(op: OperatingPoint, name: str) -> tuple[str, float | None, float | None]:
    """``(deck section, min, max)`` of a control (``controls.<name>``) or state (``limits``)."""
    lo_path, hi_path = op.model.spec.bounds_paths(name)
    numbers = op.model.deck.numbers
    return lo_path.rsplit(".", 1)[0], numbers.get(lo_path), numbers.get(hi_path)


def _outside(value: float, lo: float | None, hi: float | None) -> bool:
    return (lo is not None and value < lo) or (hi is not None and value > hi)


def _range_text(signal: Any, lo: float | None, hi: float | None) -> str:
    ends = (
        "-inf" if lo is None else _shown(signal, lo),
        "inf" if hi is None else _shown(signal, hi),
    )
    return f"{ends[0]} to {ends[1]}"


def check_limits(
    op: OperatingPoint,
    perturbation: Mapping[str, float],
    steps: Mapping[str, float],
    written: Mapping[str, str] | None = None,
) -> None:
    """Refuse a held control outside the deck's limits, or an initial state outside its ranges.

    Parameters
    ----------
    op : OperatingPoint
        The trim.
    perturbation, steps : mapping
        ``{state: δ}`` and ``{control: δ}`` in SI.
    written : mapping, optional
        ``{name: option as written}`` (``--step throttle=500%``) for the messages;
        default ``--step <name>`` / ``--perturb <name>``.

    Raises
    ------
    UsageError
        ``--step throttle=500%: the held throttle 580.3 % is outside controls.throttle
        (0 % to 100 %): trim 80.35 % + step 500 %``, and the like; a perturbation larger
        than :data:`PERTURBATION_RANGES` (angles 180°, rates 360°/s, 100 %) or, for a
        speed, than the trim speed.
    """
    spec, written = op.model.spec, written or {}
    for name, delta in steps.items():
        signal, trim_value = spec.signal(name), op.controls[name]
        section, lo, hi = _deck_range(op, name)
        if _outside(trim_value + delta, lo, hi):
            raise UsageError(
                written.get(name, f"--step {name}"),
                f"the held {name} {_shown(signal, trim_value + delta)} is outside {section} "
                f"({_range_text(signal, lo, hi)}): trim {_shown(signal, trim_value)} + step "
                f"{_shown(signal, delta)}",
            )
    for name, delta in perturbation.items():
        signal, trim_value = spec.signal(name), op.states[name]
        option = written.get(name, f"--perturb {name}")
        how = f"trim {_shown(signal, trim_value)} + perturbation {_shown(signal, delta)}"
        largest = abs(trim_value) if signal.unit == "m/s" else PERTURBATION_RANGES.get(signal.unit)
        if largest is not None and not abs(delta) <= largest:
            what = " (the trim speed)" if signal.unit == "m/s" else ""
            raise UsageError(
                option,
                f"expected a perturbation of {name} from {_shown(signal, -largest)} to "
                f"{_shown(signal, largest)}{what}, found {_shown(signal, delta)}",
            )
        section, lo, hi = _deck_range(op, name)
        if _outside(trim_value + delta, lo, hi):
            raise UsageError(
                option,
                f"the initial {name} {_shown(signal, trim_value + delta)} is outside {section} "
                f"({_range_text(signal, lo, hi)}): {how}",
            )
        if name in spec.condition_names:
            try:
                parse_value(spec.condition(name), trim_value + delta, op.model.options)
            except ConditionError as exc:
                raise UsageError(option, f"{how}: {exc.message}") from None


#: one rule of validity: (state column, "min"/"max", bound, exclusive, reason)
Rule = tuple[int, str, float, bool, str]


def validity_rules(op: OperatingPoint) -> list[Rule]:
    """The bounds a nonlinear response must stay inside: the deck's ``limits.<state>`` and
    the ranges of :data:`VALIDITY_CONDITIONS` (the atmosphere's altitudes, V > 0, |β| < 90°)."""
    model, spec = op.model, op.model.spec
    rules: list[Rule] = []
    for j, name in enumerate(model.state_names):
        signal = spec.signal(name)
        section, lo, hi = _deck_range(op, name)
        for side, bound in (("min", lo), ("max", hi)):
            if bound is not None:
                sign = "<" if side == "min" else ">"
                rules.append(
                    (j, side, bound, False, f"{name} {sign} {_shown(signal, bound)} ({section})")
                )
        if name not in VALIDITY_CONDITIONS or name not in spec.condition_names:
            continue
        var = spec.condition(name)
        bounds = var.bounds_for(dict(model.options))
        if var.positive:
            rules.append((j, "min", 0.0, True, f"{name} <= 0"))
        if bounds is None:
            continue
        note = f" ({bounds.note})" if bounds.note else ""
        for side, bound in (("min", bounds.minimum), ("max", bounds.maximum)):
            if bound is not None:
                sign = ("<" if side == "min" else ">") + ("=" if bounds.exclusive else "")
                reason = f"{name} {sign} {_shown(signal, bound)}{note}"
                rules.append((j, side, bound, bounds.exclusive, reason))
    return rules


def first_invalid(
    t: np.ndarray, rows: np.ndarray, rules: Sequence[Rule], before: tuple[float, np.ndarray]
) -> tuple[int, Cut] | None:
    """The first row of ``rows`` (states at ``t``) outside ``rules``, and where it crossed.

    ``before`` is the last valid ``(t, x)``; the crossing time is interpolated linearly
    between it and the first invalid row.  None if every row is valid.
    """
    if not len(t):
        return None
    bad = ~np.all(np.isfinite(rows), axis=1)
    found = (int(np.argmax(bad)), Cut(float(t[int(np.argmax(bad))]), "the state is not finite"))
    if not bad.any():
        found = (len(t), Cut(math.inf, ""))
    with np.errstate(invalid="ignore"):
        for j, side, bound, exclusive, reason in rules:
            x = rows[:, j]
            if side == "min":
                out = x <= bound if exclusive else x < bound
            else:
                out = x >= bound if exclusive else x > bound
            k = int(np.argmax(out))
            if out.any() and k < found[0]:
                t0, x0 = (before[0], before[1][j]) if k == 0 else (t[k - 1], rows[k - 1, j])
                share = (bound - x0) / (x[k] - x0) if x[k] != x0 else 1.0
                found = (k, Cut(float(t0 + min(max(share, 0.0), 1.0) * (t[k] - t0)), reason))
    return None if found[0] == len(t) else found
