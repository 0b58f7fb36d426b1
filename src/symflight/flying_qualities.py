"""MIL-F-8785C flying-quality limits and Level assessment.

The limits of MIL-F-8785C (5 November 1980) are held as *data*: every number is
one row of :data:`LIMITS`, a :class:`Limit` that names the criterion, the
quantity, the Level, the allowed range, the paragraph and figure/table it comes
from, and the flight-phase categories and airplane classes it applies to.  The
assessment functions only read that table, so further criteria (lateral-
directional: Dutch roll 3.3.1.1, roll mode 3.3.1.2, spiral 3.3.1.3) are added by
appending rows and a thin function that calls the same evaluator.

Longitudinal criteria covered:

* ``short_period_damping`` -- 3.2.2.1.2, Table IV, on ``zeta_sp``.
* ``short_period_frequency`` -- 3.2.2.1.1, Figures 1-3, on ``CAP`` =
  omega_sp**2 / (n/alpha) [g^-1 s^-2] with floors on ``omega_sp`` [rad/s] and
  ``n_alpha`` [g/rad].
* ``phugoid_damping`` -- 3.2.1.2, on ``zeta_p`` (Levels 1 and 2) and on the time
  to double amplitude ``T2`` [s] (Level 3).

A Level is an int: 1, 2, 3, or 4 meaning "worse than Level 3".  All limits are
inclusive ("at least", "at most"); a value within a relative 1e-9 of a limit is
taken as on it, so that points computed exactly on a boundary (e.g. from
``omega = sqrt(CAP * n_alpha)``) are not lost to round-off.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from itertools import pairwise
from typing import Any

__all__ = [
    "AIRPLANE_CLASSES",
    "FLIGHT_PHASE_CATEGORIES",
    "LEVEL_NAMES",
    "LIMITS",
    "QUANTITY_UNITS",
    "WORSE_THAN_LEVEL_3",
    "ChartLine",
    "ChartRegion",
    "Limit",
    "ShortPeriodChart",
    "Verdict",
    "assess_longitudinal",
    "limits_for",
    "phugoid_damping",
    "short_period_chart",
    "short_period_damping",
    "short_period_frequency",
    "time_to_double",
    "worst_level",
]

AIRPLANE_CLASSES: tuple[str, ...] = ("I", "II-L", "II-C", "III", "IV")
"""Airplane classes of MIL-F-8785C 1.3 (II-L: land-based, II-C: carrier-based)."""

FLIGHT_PHASE_CATEGORIES: tuple[str, ...] = ("A", "B", "C")
"""Flight-phase categories of MIL-F-8785C 1.5."""

WORSE_THAN_LEVEL_3 = 4
"""The Level number used for "worse than Level 3"."""

LEVEL_NAMES: Mapping[int, str] = {
    1: "Level 1",
    2: "Level 2",
    3: "Level 3",
    WORSE_THAN_LEVEL_3: "worse than Level 3",
}

QUANTITY_UNITS: Mapping[str, str] = {
    "zeta_sp": "",
    "CAP": "g^-1 s^-2",
    "omega_sp": "rad/s",
    "n_alpha": "g/rad",
    "zeta_p": "",
    "T2": "s",
}
"""Units of each quantity named in :data:`LIMITS` ("" for dimensionless)."""

_REL_TOL = 1e-9
_LEVELS = (1, 2, 3)


@dataclass(frozen=True)
class Limit:
    """One MIL-F-8785C limit: the range a quantity must lie in for one Level.

    Parameters
    ----------
    criterion : str
        Criterion the limit belongs to, e.g. ``"short_period_damping"``.
    quantity : str
        Name of the limited quantity, a key of :data:`QUANTITY_UNITS`.
    level : int
        The Level (1, 2 or 3) this limit is a requirement of.
    minimum, maximum : float or None
        Inclusive bounds; ``None`` means unbounded on that side.
    paragraph : str
        MIL-F-8785C paragraph number, e.g. ``"3.2.2.1.2"``.
    source : str
        Table or figure in the specification the numbers come from.
    categories : tuple of str
        Flight-phase categories the limit applies to.
    classes : tuple of str
        Airplane classes the limit applies to.
    """

    criterion: str
    quantity: str
    level: int
    minimum: float | None
    maximum: float | None
    paragraph: str
    source: str
    categories: tuple[str, ...] = FLIGHT_PHASE_CATEGORIES
    classes: tuple[str, ...] = AIRPLANE_CLASSES

    def applies_to(self, category: str | None, airplane_class: str | None) -> bool:
        """Whether the limit applies; ``None`` for either argument matches any."""
        return (category is None or category in self.categories) and (
            airplane_class is None or airplane_class in self.classes
        )

    def describe(
        self, bound: str, category: str | None = None, airplane_class: str | None = None
    ) -> str:
        """Human text of one side of the limit.

        Parameters
        ----------
        bound : {"min", "max"}
            Which side of the limit to describe.
        category, airplane_class : str or None
            Context to print when the limit is restricted to some categories or classes.

        Returns
        -------
        str
            E.g. ``"Level 1 requires zeta_sp >= 0.35 (3.2.2.1.2, Cat A)"``.
        """
        value = self.minimum if bound == "min" else self.maximum
        if value is None:
            raise ValueError(f"limit has no {bound} bound")
        op = ">=" if bound == "min" else "<="
        unit = QUANTITY_UNITS.get(self.quantity, "")
        where = [self.paragraph]
        if category is not None and self.categories != FLIGHT_PHASE_CATEGORIES:
            where.append(f"Cat {category}")
        if airplane_class is not None and self.classes != AIRPLANE_CLASSES:
            where.append(f"Class {airplane_class}")
        unit_text = f" {unit}" if unit else ""
        return (
            f"Level {self.level} requires {self.quantity} {op} {value:g}{unit_text}"
            f" ({', '.join(where)})"
        )


# --------------------------------------------------------------------------- data
_AC = ("A", "C")
_CLASSES_C1 = ("I", "II-C", "IV")  # Cat C floors, Classes I, II-C and IV
_CLASSES_C2 = ("II-L", "III")  # Cat C floors, Classes II-L and III

_SPD = {
    "criterion": "short_period_damping",
    "quantity": "zeta_sp",
    "paragraph": "3.2.2.1.2",
    "source": "Table IV",
}
_SPF = {"criterion": "short_period_frequency", "paragraph": "3.2.2.1.1"}
_SPF_A = {**_SPF, "source": "Figure 1", "categories": ("A",)}
_SPF_B = {**_SPF, "source": "Figure 2", "categories": ("B",)}
_SPF_C = {**_SPF, "source": "Figure 3", "categories": ("C",)}
_PH = {"criterion": "phugoid_damping", "paragraph": "3.2.1.2", "source": "3.2.1.2"}

LIMITS: tuple[Limit, ...] = (
    # 3.2.2.1.2 Short-period damping, Table IV.
    Limit(**_SPD, level=1, minimum=0.35, maximum=1.30, categories=_AC),
    Limit(**_SPD, level=2, minimum=0.25, maximum=2.00, categories=_AC),
    Limit(**_SPD, level=3, minimum=0.15, maximum=None, categories=_AC),
    Limit(**_SPD, level=1, minimum=0.30, maximum=2.00, categories=("B",)),
    Limit(**_SPD, level=2, minimum=0.20, maximum=2.00, categories=("B",)),
    Limit(**_SPD, level=3, minimum=0.15, maximum=None, categories=("B",)),
    # 3.2.2.1.1 Short-period frequency and acceleration sensitivity, Cat A (Figure 1).
    Limit(**_SPF_A, quantity="CAP", level=1, minimum=0.28, maximum=3.6),
    Limit(**_SPF_A, quantity="CAP", level=2, minimum=0.16, maximum=10.0),
    Limit(**_SPF_A, quantity="CAP", level=3, minimum=0.16, maximum=None),
    Limit(**_SPF_A, quantity="omega_sp", level=1, minimum=1.0, maximum=None),
    Limit(**_SPF_A, quantity="omega_sp", level=2, minimum=0.6, maximum=None),
    # Cat B (Figure 2).
    Limit(**_SPF_B, quantity="CAP", level=1, minimum=0.085, maximum=3.6),
    Limit(**_SPF_B, quantity="CAP", level=2, minimum=0.038, maximum=10.0),
    Limit(**_SPF_B, quantity="CAP", level=3, minimum=0.038, maximum=None),
    # Cat C (Figure 3).
    Limit(**_SPF_C, quantity="CAP", level=1, minimum=0.16, maximum=3.6),
    Limit(**_SPF_C, quantity="CAP", level=2, minimum=0.096, maximum=10.0),
    Limit(**_SPF_C, quantity="CAP", level=3, minimum=0.096, maximum=None),
    Limit(**_SPF_C, quantity="omega_sp", level=1, minimum=0.87, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="n_alpha", level=1, minimum=2.7, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="omega_sp", level=2, minimum=0.6, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="n_alpha", level=2, minimum=1.7, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="omega_sp", level=3, minimum=0.6, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="omega_sp", level=1, minimum=0.7, maximum=None, classes=_CLASSES_C2),
    Limit(**_SPF_C, quantity="n_alpha", level=1, minimum=2.0, maximum=None, classes=_CLASSES_C2),
    Limit(**_SPF_C, quantity="omega_sp", level=2, minimum=0.4, maximum=None, classes=_CLASSES_C2),
    Limit(**_SPF_C, quantity="n_alpha", level=2, minimum=1.0, maximum=None, classes=_CLASSES_C2),
    # 3.2.1.2 Phugoid stability (all categories and classes).
    Limit(**_PH, quantity="zeta_p", level=1, minimum=0.04, maximum=None),
    Limit(**_PH, quantity="zeta_p", level=2, minimum=0.0, maximum=None),
    Limit(**_PH, quantity="T2", level=3, minimum=55.0, maximum=None),
)
"""Every MIL-F-8785C limit used by this module, one :class:`Limit` a row.

Within one criterion, category and class the Levels are nested: a value meeting
the Level N rows of a quantity also meets its Level N+1 rows.
"""


# ------------------------------------------------------------------ validation
def _check_category(category: Any) -> str:
    if category not in FLIGHT_PHASE_CATEGORIES:
        raise ValueError(
            f"invalid flight-phase category {category!r}; valid categories are: "
            + ", ".join(FLIGHT_PHASE_CATEGORIES)
        )
    return category


def _check_class(airplane_class: Any) -> str:
    if airplane_class not in AIRPLANE_CLASSES:
        raise ValueError(
            f"invalid airplane class {airplane_class!r}; valid classes are: "
            + ", ".join(AIRPLANE_CLASSES)
        )
    return airplane_class


def _finite(name: str, value: Any, *, positive: bool = False) -> float:
    x = float(value)
    if not math.isfinite(x) or (positive and x <= 0.0):
        kind = "a positive finite" if positive else "a finite"
        raise ValueError(f"{name} must be {kind} number, got {value!r}")
    return x


def limits_for(
    criterion: str,
    *,
    category: str | None = None,
    airplane_class: str | None = None,
    level: int | None = None,
) -> tuple[Limit, ...]:
    """Rows of :data:`LIMITS` for a criterion, optionally filtered.

    Parameters
    ----------
    criterion : str
        Criterion name, e.g. ``"short_period_frequency"``.
    category : str, optional
        Flight-phase category; ``None`` keeps rows of every category.
    airplane_class : str, optional
        Airplane class; ``None`` keeps rows of every class.
    level : int, optional
        Keep only rows of this Level.

    Returns
    -------
    tuple of Limit
        The matching rows, in table order.

    Raises
    ------
    ValueError
        If the criterion, category or class is unknown.
    """
    if category is not None:
        _check_category(category)
    if airplane_class is not None:
        _check_class(airplane_class)
    rows = tuple(row for row in LIMITS if row.criterion == criterion)
    if not rows:
        names = sorted({row.criterion for row in LIMITS})
        raise ValueError(f"unknown criterion {criterion!r}; known criteria are: {', '.join(names)}")
    return tuple(
        row
        for row in rows
        if row.applies_to(category, airplane_class) and (level is None or row.level == level)
    )


# --------------------------------------------------------------------- verdicts
@dataclass(frozen=True)
class Verdict:
    """The Level a criterion gives, and the limits that decide it.

    Attributes
    ----------
    criterion : str
        ``"short_period_damping"``, ``"short_period_frequency"`` or ``"phugoid_damping"``.
    paragraph : str
        MIL-F-8785C paragraph of the criterion.
    quantity : str
        Quantity of the deciding limit (``"zeta_sp"``, ``"CAP"``, ``"omega_sp"``,
        ``"n_alpha"``, ``"zeta_p"`` or ``"T2"``).
    value : float
        Value of that quantity.
    level : int
        1, 2, 3, or 4 (:data:`WORSE_THAN_LEVEL_3`).
    level_name : str
        ``"Level 1"`` ... ``"Level 3"`` or ``"worse than Level 3"``.
    limit : str
        Text of the deciding limit, e.g.
        ``"Level 1 requires zeta_sp >= 0.35 (3.2.2.1.2, Cat A)"``.
        For Level N <= 3 it is the Level N boundary nearest to the value, i.e. the one
        that would be crossed first on the way to Level N+1 (margin >= 0).  For
        Level 4 it is the Level 3 limit most violated (margin < 0).
    limit_value : float
        The number in ``limit``.
    margin : float
        Signed distance from the value to ``limit_value`` in the quantity's units,
        positive on the allowed side.
    failed_limit : str or None
        For Level N >= 2, the Level N-1 limit the values violate (the reason the
        Level is not N-1); the most violated one if several are.  ``None`` for
        Level 1.  For Level 4 it is the same limit as ``limit``.
    failed_quantity, failed_value, failed_limit_value : str, float, float or None
        Quantity, its value and the limit number of ``failed_limit``.
    failed_margin : float or None
        Signed distance to ``failed_limit_value`` in that quantity's units (< 0).
    category, airplane_class : str or None
        The category and class assessed; ``None`` where the criterion does not
        depend on them.
    inputs : tuple of (str, float)
        Every quantity value the criterion was evaluated on (``T2`` only if finite).

    Notes
    -----
    "Nearest" and "most violated" compare limits by margin relative to the value,
    ``margin / |value|``, so limits on different quantities (CAP, omega_sp,
    n_alpha) can be ranked; within one quantity this is the same as comparing the
    margins themselves.  Ties go to the earlier row of :data:`LIMITS`.
    """

    criterion: str
    paragraph: str
    quantity: str
    value: float
    level: int
    level_name: str
    limit: str
    limit_value: float
    margin: float
    failed_limit: str | None = None
    failed_quantity: str | None = None
    failed_value: float | None = None
    failed_limit_value: float | None = None
    failed_margin: float | None = None
    category: str | None = None
    airplane_class: str | None = None
    inputs: tuple[tuple[str, float], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary of the verdict (``inputs`` as a dict)."""
        return {
            "criterion": self.criterion,
            "paragraph": self.paragraph,
            "quantity": self.quantity,
            "value": float(self.value),
            "level": int(self.level),
            "level_name": self.level_name,
            "limit": self.limit,
            "limit_value": float(self.limit_value),
            "margin": float(self.margin),
            "failed_limit": self.failed_limit,
            "failed_quantity": self.failed_quantity,
            "failed_value": None if self.failed_value is None else float(self.failed_value),
            "failed_limit_value": (
                None if self.failed_limit_value is None else float(self.failed_limit_value)
            ),
            "failed_margin": None if self.failed_margin is None else float(self.failed_margin),
            "category": self.category,
            "airplane_class": self.airplane_class,
            "inputs": {name: float(value) for name, value in self.inputs},
        }


@dataclass(frozen=True)
class _Check:
    """One side of one limit checked against a value."""

    limit: Limit
    bound: str
    value: float
    limit_value: float
    margin: float
    met: bool

    @property
    def closeness(self) -> float:
        if math.isinf(self.value):
            return math.inf if self.met else -math.inf
        if self.value != 0.0:
            return self.margin / abs(self.value)
        return 0.0 if self.margin == 0.0 else math.copysign(math.inf, self.margin)


def _checks(limit: Limit, value: float) -> list[_Check]:
    out = []
    for bound, bound_value in (("min", limit.minimum), ("max", limit.maximum)):
        if bound_value is None:
            continue
        margin = value - bound_value if bound == "min" else bound_value - value
        met = margin >= -_REL_TOL * max(abs(bound_value), abs(value))
        out.append(
            _Check(limit, bound, value, bound_value, max(margin, 0.0) if met else margin, met)
        )
    return out


def _evaluate(
    criterion: str,
    values: Mapping[str, float],
    category: str | None,
    airplane_class: str | None,
) -> Verdict:
    """Level of ``values`` against the :data:`LIMITS` rows of ``criterion``.

    The Level is the smallest N whose rows are all met by ``values``; each row
    is checked against ``values[row.quantity]``.
    """
    rows = limits_for(criterion, category=category, airplane_class=airplane_class)
    by_level = {
        n: [c for row in rows if row.level == n for c in _checks(row, values[row.quantity])]
        for n in _LEVELS
    }
    for n in _LEVELS:
        if not by_level[n]:
            raise LookupError(
                f"no Level {n} limits for {criterion}, Cat {category}, Class {airplane_class}"
            )
    level = next((n for n in _LEVELS if all(c.met for c in by_level[n])), WORSE_THAN_LEVEL_3)

    def pick(checks: Iterable[_Check]) -> _Check:
        return min(checks, key=lambda c: c.closeness)

    if level <= 3:
        deciding = pick(by_level[level])
    else:
        deciding = pick(c for c in by_level[3] if not c.met)
    failed = None if level == 1 else pick(c for c in by_level[level - 1] if not c.met)

    def text(c: _Check) -> str:
        return c.limit.describe(c.bound, category, airplane_class)

    return Verdict(
        criterion=criterion,
        paragraph=rows[0].paragraph,
        quantity=deciding.limit.quantity,
        value=deciding.value,
        level=level,
        level_name=LEVEL_NAMES[level],
        limit=text(deciding),
        limit_value=deciding.limit_value,
        margin=deciding.margin,
        failed_limit=None if failed is None else text(failed),
        failed_quantity=None if failed is None else failed.limit.quantity,
        failed_value=None if failed is None else failed.value,
        failed_limit_value=None if failed is None else failed.limit_value,
        failed_margin=None if failed is None else failed.margin,
        category=category,
        airplane_class=airplane_class,
        inputs=tuple((k, float(v)) for k, v in values.items() if math.isfinite(v)),
    )


# -------------------------------------------------------------------- criteria
def short_period_damping(zeta: float, category: str) -> Verdict:
    """Level of the short-period damping ratio (3.2.2.1.2, Table IV).

    Parameters
    ----------
    zeta : float
        Short-period damping ratio zeta_sp.
    category : {"A", "B", "C"}
        Flight-phase category.

    Returns
    -------
    Verdict
        Criterion ``"short_period_damping"`` on quantity ``"zeta_sp"``.

    Raises
    ------
    ValueError
        If the category is invalid or ``zeta`` is not finite.
    """
    category = _check_category(category)
    values = {"zeta_sp": _finite("zeta", zeta)}
    return _evaluate("short_period_damping", values, category, None)


def short_period_frequency(
    omega_sp: float, n_alpha: float, category: str, airplane_class: str
) -> Verdict:
    """Level of the short-period frequency (3.2.2.1.1, Figures 1-3).

    The Level is the worst of the CAP = omega_sp**2 / (n/alpha) limits and the
    omega_sp and n/alpha floors of the category and class.

    Parameters
    ----------
    omega_sp : float
        Short-period undamped natural frequency [rad/s], > 0.
    n_alpha : float
        Load factor per angle of attack n/alpha [g/rad], > 0.
    category : {"A", "B", "C"}
        Flight-phase category.
    airplane_class : {"I", "II-L", "II-C", "III", "IV"}
        Airplane class.

    Returns
    -------
    Verdict
        Criterion ``"short_period_frequency"``; its quantity is whichever of
        ``"CAP"``, ``"omega_sp"``, ``"n_alpha"`` carries the deciding limit, and
        ``inputs`` holds all three.

    Raises
    ------
    ValueError
        If the category or class is invalid or an input is not a positive finite number.
    """
    category = _check_category(category)
    airplane_class = _check_class(airplane_class)
    omega = _finite("omega_sp", omega_sp, positive=True)
    n_a = _finite("n_alpha", n_alpha, positive=True)
    values = {"CAP": omega**2 / n_a, "omega_sp": omega, "n_alpha": n_a}
    return _evaluate("short_period_frequency", values, category, airplane_class)


def time_to_double(zeta: float, omega_n: float) -> float:
    """Time to double amplitude of a second-order mode [s].

    Parameters
    ----------
    zeta : float
        Damping ratio.
    omega_n : float
        Undamped natural frequency [rad/s], > 0.

    Returns
    -------
    float
        ``ln 2 / |zeta * omega_n|`` for an unstable oscillation (-1 < zeta < 0);
        ``ln 2 / lambda`` with ``lambda = omega_n * (|zeta| + sqrt(zeta**2 - 1))``,
        the faster divergent root, for zeta <= -1; ``inf`` when zeta >= 0.
        (ln 2 = 0.693...)
    """
    zeta = _finite("zeta", zeta)
    omega_n = _finite("omega_n", omega_n, positive=True)
    if zeta >= 0.0:
        return math.inf
    if zeta > -1.0:
        rate = -zeta * omega_n
    else:
        rate = omega_n * (-zeta + math.sqrt(zeta * zeta - 1.0))
    return math.log(2.0) / rate


def phugoid_damping(zeta: float, omega_n: float) -> Verdict:
    """Level of phugoid stability (3.2.1.2).

    A stable or neutral phugoid (zeta >= 0) is judged on zeta_p (Level 1:
    >= 0.04, Level 2: >= 0); an unstable one fails Level 2 and is judged on its
    time to double amplitude T2 (Level 3: >= 55 s), see :func:`time_to_double`.

    Parameters
    ----------
    zeta : float
        Phugoid damping ratio zeta_p.
    omega_n : float
        Phugoid undamped natural frequency [rad/s], > 0.

    Returns
    -------
    Verdict
        Criterion ``"phugoid_damping"``, quantity ``"zeta_p"`` or ``"T2"``.

    Raises
    ------
    ValueError
        If ``zeta`` is not finite or ``omega_n`` is not a positive finite number.
    """
    zeta = _finite("zeta", zeta)
    omega_n = _finite("omega_n", omega_n, positive=True)
    values = {"zeta_p": zeta, "omega_p": omega_n, "T2": time_to_double(zeta, omega_n)}
    return _evaluate("phugoid_damping", values, None, None)


def assess_longitudinal(
    *,
    zeta_sp: float,
    omega_sp: float,
    n_alpha: float,
    zeta_p: float,
    omega_p: float,
    airplane_class: str,
    category: str,
) -> list[Verdict]:
    """All longitudinal verdicts for one flight condition.

    Parameters
    ----------
    zeta_sp, omega_sp : float
        Short-period damping ratio and natural frequency [rad/s].
    n_alpha : float
        Load factor per angle of attack [g/rad].
    zeta_p, omega_p : float
        Phugoid damping ratio and natural frequency [rad/s].
    airplane_class : {"I", "II-L", "II-C", "III", "IV"}
        Airplane class.
    category : {"A", "B", "C"}
        Flight-phase category.

    Returns
    -------
    list of Verdict
        Short-period damping, short-period frequency and phugoid verdicts, in that order.
    """
    _check_class(airplane_class)
    _check_category(category)
    return [
        short_period_damping(zeta_sp, category),
        short_period_frequency(omega_sp, n_alpha, category, airplane_class),
        phugoid_damping(zeta_p, omega_p),
    ]


def worst_level(verdicts: Iterable[Verdict]) -> int:
    """Worst (largest) Level among verdicts.

    Raises
    ------
    ValueError
        If there are no verdicts.
    """
    levels = [v.level for v in verdicts]
    if not levels:
        raise ValueError("worst_level() needs at least one verdict")
    return max(levels)


# ----------------------------------------------------------------------- chart
@dataclass(frozen=True)
class ChartLine:
    """A stretch of a Level boundary on the short-period chart.

    Attributes
    ----------
    level : int
        Level whose region this line bounds (the region includes the line).
    quantity : str
        ``"CAP"``, ``"omega_sp"`` or ``"n_alpha"``.
    bound : {"min", "max"}
        Side of the limit; the Level N region is on the ``>=`` side of a min.
    limit_value : float
        The limit number.
    label : str
        Same text as :attr:`Verdict.limit` for this limit.
    n_alpha, omega_sp : tuple of float
        Points of the line [g/rad], [rad/s]; straight between points on log-log axes.
    """

    level: int
    quantity: str
    bound: str
    limit_value: float
    label: str
    n_alpha: tuple[float, ...]
    omega_sp: tuple[float, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "level": self.level,
            "quantity": self.quantity,
            "bound": self.bound,
            "limit_value": self.limit_value,
            "label": self.label,
            "n_alpha": list(self.n_alpha),
            "omega_sp": list(self.omega_sp),
        }


@dataclass(frozen=True)
class ChartRegion:
    """The closed region of one Level, clipped to the chart frame.

    ``n_alpha`` and ``omega_sp`` are the polygon vertices in order (first
    vertex not repeated): the lower boundary left to right, then the upper one
    right to left.  Empty tuples if the Level has no area inside the frame.
    """

    level: int
    n_alpha: tuple[float, ...]
    omega_sp: tuple[float, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {"level": self.level, "n_alpha": list(self.n_alpha), "omega_sp": list(self.omega_sp)}


@dataclass(frozen=True)
class ShortPeriodChart:
    """Level boundaries of the MIL-F-8785C short-period chart (log-log omega_sp vs n/alpha).

    Attributes
    ----------
    category, airplane_class : str
        What the chart is for.
    paragraph, source : str
        ``"3.2.2.1.1"`` and ``"Figure 1"`` / ``"Figure 2"`` / ``"Figure 3"``.
    n_alpha_range, omega_range : tuple of float
        Chart frame [g/rad], [rad/s].
    lines : tuple of ChartLine
        Every limit-formed stretch of boundary of each Level region (frame edges
        excluded), Level 1 first.  Lines of different Levels may coincide.
    regions : tuple of ChartRegion
        Level 1, 2 and 3 regions; the Level N region contains the Level N-1 one.
    """

    category: str
    airplane_class: str
    paragraph: str
    source: str
    n_alpha_range: tuple[float, float]
    omega_range: tuple[float, float]
    lines: tuple[ChartLine, ...]
    regions: tuple[ChartRegion, ...]

    def lines_for(self, level: int) -> tuple[ChartLine, ...]:
        """Lines bounding the region of one Level."""
        return tuple(line for line in self.lines if line.level == level)

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "category": self.category,
            "airplane_class": self.airplane_class,
            "paragraph": self.paragraph,
            "source": self.source,
            "n_alpha_range": list(self.n_alpha_range),
            "omega_range": list(self.omega_range),
            "lines": [line.to_dict() for line in self.lines],
            "regions": [region.to_dict() for region in self.regions],
        }


@dataclass(frozen=True)
class _Edge:
    """Candidate lower/upper boundary: omega = c (kind "const") or sqrt(c * n_alpha)."""

    kind: str
    c: float
    limit: Limit | None  # None for a chart-frame edge
    bound: str

    def omega(self, x: float) -> float:
        return math.sqrt(self.c * x) if self.kind == "cap" else self.c


_Piece = tuple[_Edge, list[tuple[float, float]]]


def _geom(a: float, b: float, n: int) -> list[float]:
    pts = [a * (b / a) ** (i / (n - 1)) for i in range(n)]
    pts[-1] = b
    return pts


def _region(
    rows: tuple[Limit, ...],
    x_range: tuple[float, float],
    w_range: tuple[float, float],
    points: int,
) -> tuple[list[_Piece], list[_Piece], Limit | None, Limit | None]:
    """Lower and upper boundary pieces of one Level's region, and its limit-formed sides.

    The lower boundary is the highest of the omega_sp floor, the CAP-min line and the
    frame; the upper one the lowest of the CAP-max line and the frame; the n/alpha
    limits cut the sides.  Both are monotonic in n/alpha, so the region is one piece.
    """
    lowers = [_Edge("frame", w_range[0], None, "min")]
    uppers = [_Edge("frame", w_range[1], None, "max")]
    x_lo, x_hi = x_range
    x_lo_limit = x_hi_limit = None
    for row in rows:
        for bound, v in (("min", row.minimum), ("max", row.maximum)):
            if v is None:
                continue
            if row.quantity == "n_alpha":
                if bound == "min" and v >= x_lo:
                    x_lo, x_lo_limit = v, row
                elif bound == "max" and v <= x_hi:
                    x_hi, x_hi_limit = v, row
                continue
            edge = _Edge("const" if row.quantity == "omega_sp" else "cap", v, row, bound)
            (lowers if bound == "min" else uppers).insert(0, edge)
    if x_lo >= x_hi:
        return [], [], x_lo_limit, x_hi_limit
    cuts = {x_lo, x_hi}
    edges = lowers + uppers
    for e1 in edges:
        for e2 in edges:
            if e1.kind != "cap" and e2.kind == "cap":
                x = e1.c**2 / e2.c
                if x_lo < x < x_hi:
                    cuts.add(x)
    span = math.log(x_range[1] / x_range[0])
    lower_pieces: list[_Piece] = []
    upper_pieces: list[_Piece] = []
    first_x = None
    last_x = None
    for a, b in pairwise(sorted(cuts)):
        xm = math.sqrt(a * b)
        low = max(lowers, key=lambda e: e.omega(xm))  # first maximum: limits before frame
        up = min(uppers, key=lambda e: e.omega(xm))
        if low.omega(xm) >= up.omega(xm):
            continue
        first_x = a if first_x is None else first_x
        last_x = b
        n = max(2, math.ceil(points * math.log(b / a) / span) + 1)
        xs = _geom(a, b, n)
        for pieces, edge in ((lower_pieces, low), (upper_pieces, up)):
            pts = [(x, edge.omega(x)) for x in xs]
            if pieces and pieces[-1][0] == edge:
                pieces[-1][1].extend(pts[1:])
            else:
                pieces.append((edge, pts))
    if first_x is None:
        return [], [], None, None
    left = x_lo_limit if first_x == x_lo else None
    right = x_hi_limit if last_x == x_hi else None
    return lower_pieces, upper_pieces, left, right


def short_period_chart(
    category: str,
    airplane_class: str,
    *,
    n_alpha_range: tuple[float, float] = (1.0, 100.0),
    omega_range: tuple[float, float] = (0.1, 100.0),
    points: int = 41,
) -> ShortPeriodChart:
    """Level boundaries for drawing the MIL-F-8785C short-period chart.

    Built from the same :data:`LIMITS` rows as :func:`short_period_frequency`:
    for each Level, the CAP lines omega = sqrt(CAP * n/alpha), the omega_sp floor
    and the n/alpha floor, cut to where they actually bound the Level's region.

    Parameters
    ----------
    category : {"A", "B", "C"}
        Flight-phase category.
    airplane_class : {"I", "II-L", "II-C", "III", "IV"}
        Airplane class.
    n_alpha_range : tuple of float, optional
        Chart frame in n/alpha [g/rad], default 1 to 100.
    omega_range : tuple of float, optional
        Chart frame in omega_sp [rad/s], default 0.1 to 100.
    points : int, optional
        Points per CAP line across the full n/alpha range (lines are straight on
        log-log axes, so few are needed; more help linear axes).

    Returns
    -------
    ShortPeriodChart
        Lines and region polygons in (n/alpha, omega_sp) coordinates.

    Examples
    --------
    >>> chart = short_period_chart("A", "IV")
    >>> for line in chart.lines:  # doctest: +SKIP
    ...     plt.loglog(line.n_alpha, line.omega_sp, label=line.label)
    """
    category = _check_category(category)
    airplane_class = _check_class(airplane_class)
    x_range = (float(n_alpha_range[0]), float(n_alpha_range[1]))
    w_range = (float(omega_range[0]), float(omega_range[1]))
    if not (0 < x_range[0] < x_range[1] and 0 < w_range[0] < w_range[1]):
        raise ValueError("n_alpha_range and omega_range must be increasing positive pairs")
    if points < 2:
        raise ValueError("points must be at least 2")

    def line(level: int, limit: Limit, bound: str, pts: list[tuple[float, float]]) -> ChartLine:
        value = limit.minimum if bound == "min" else limit.maximum
        assert value is not None
        return ChartLine(
            level,
            limit.quantity,
            bound,
            value,
            limit.describe(bound, category, airplane_class),
            tuple(p[0] for p in pts),
            tuple(p[1] for p in pts),
        )

    lines: list[ChartLine] = []
    regions: list[ChartRegion] = []
    source = ""
    for level in _LEVELS:
        rows = limits_for(
            "short_period_frequency", category=category, airplane_class=airplane_class, level=level
        )
        source = rows[0].source
        lower, upper, left, right = _region(rows, x_range, w_range, points)

        if not lower:
            regions.append(ChartRegion(level, (), ()))
            continue
        for edge, pts in lower + upper:
            if edge.limit is not None:
                lines.append(line(level, edge.limit, edge.bound, pts))
        lower_pts = [p for _, pts in lower for p in pts]
        upper_pts = [p for _, pts in upper for p in pts]
        for side, bound, i in ((left, "min", 0), (right, "max", -1)):
            if side is not None:
                x = lower_pts[i][0]
                lines.append(line(level, side, bound, [(x, lower_pts[i][1]), (x, upper_pts[i][1])]))
        poly = lower_pts + upper_pts[::-1]
        poly = [p for i, p in enumerate(poly) if i == 0 or p != poly[i - 1]]
        regions.append(ChartRegion(level, tuple(p[0] for p in poly), tuple(p[1] for p in poly)))
    return ShortPeriodChart(
        category,
        airplane_class,
        "3.2.2.1.1",
        source,
        x_range,
        w_range,
        tuple(lines),
        tuple(regions),
    )
