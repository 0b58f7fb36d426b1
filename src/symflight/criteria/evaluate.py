"""The one evaluator: a criterion's Levels at N points, and the limits that decide them.

:func:`evaluate` judges one registered criterion at N points against its rows of the
registry (:data:`symflight.criteria.registry.LIMITS`): the Level is the smallest N whose
rows are all met, and with ``detail`` the deciding and the failed limit of each point
(:class:`LimitChoice`); :meth:`Evaluation.verdict` is one point's :class:`Verdict`, and
:func:`evaluate_point` the N = 1 case with its inputs checked.  All limits are inclusive
("at least", "at most"); a value within a relative 1e-9 of a limit is taken as on it,
so that points computed exactly on a boundary (e.g. from ``omega = sqrt(CAP *
n_alpha)``) are not lost to round-off.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from symflight.criteria import registry
from symflight.criteria.registry import (
    CRITERIA,
    LEVEL_NAMES,
    LEVELS,
    NOT_ASSESSED,
    REL_TOL,
    WORSE_THAN_LEVEL_3,
    Criterion,
    Limit,
    finite,
    get_criterion,
    judged_in,
    row_indices,
)

__all__ = [
    "Evaluation",
    "LimitChoice",
    "Verdict",
    "as_column",
    "bound_at",
    "evaluate",
    "evaluate_point",
    "table_of",
]


# --------------------------------------------------------------------- verdicts
@dataclass(frozen=True)
class Verdict:
    """The Level a criterion gives at one point, and the limits that decide it.

    Attributes
    ----------
    criterion : str
        A key of :data:`CRITERIA` (``"short_period_damping"``, ``"dutch_roll"`` ...).
    paragraph : str
        MIL-F-8785C paragraph of the criterion.
    quantity : str
        Quantity of the deciding limit (``"zeta_sp"``, ``"CAP"``, ``"omega_sp"``,
        ``"n_alpha"``, ``"zeta_p"``, ``"T2"``, ``"zeta_d"``, ``"tau_R"`` ...).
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
        Every quantity value the criterion was evaluated on (the finite ones: not an
        infinite ``T2``, ``T2_s`` or ``tau_R``).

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


# -------------------------------------------------------------------- evaluator
_BOUNDS = np.array(["min", "max", ""])


@dataclass(frozen=True, eq=False)
class LimitChoice:
    """One side of one limit chosen at each point (the deciding or the failed limit).

    Attributes
    ----------
    row : numpy.ndarray of int
        Index into :data:`LIMITS`; -1 where there is none (not assessable, or Level 1
        for the failed limit).
    bound : numpy.ndarray of str
        ``"min"`` or ``"max"``; ``""`` where there is none.
    value : numpy.ndarray
        Value of the limited quantity (NaN where none).
    limit_value : numpy.ndarray
        The bound at that point (NaN where none).
    margin : numpy.ndarray
        Signed distance from ``value`` to ``limit_value``, positive on the allowed side
        (0 for a value inside by less than the 1e-9 tolerance); NaN where none.
    """

    row: np.ndarray
    bound: np.ndarray
    value: np.ndarray
    limit_value: np.ndarray
    margin: np.ndarray

    def limit(self, i: int) -> Limit | None:
        """The :class:`Limit` chosen at point ``i`` (None where there is none)."""
        k = int(self.row[i])
        return None if k < 0 else registry.LIMITS[k]


@dataclass(frozen=True, eq=False)
class _Table:
    """The bounds of one criterion in one category and class, one check a bound.

    ``K`` checks sorted by Level (stably: within a Level, :data:`LIMITS` order, ``min``
    before ``max``), so that each Level is a slice and ties go to the earlier row.
    """

    row: np.ndarray  # (K,) index into LIMITS
    upper: np.ndarray  # (K,) 1 for a max bound, 0 for a min
    # (quantity, bound, upper, offset, (ceiling, ceiling_scale) or None)
    checks: tuple[tuple[str, float, bool, str | None, tuple[float, str] | None], ...]
    levels: tuple[slice, ...]  # the checks of Level 1, 2, 3


_TABLES: dict[tuple[str, str | None, str | None], tuple[tuple[Limit, ...], _Table]] = {}


def table_of(criterion: str, category: str | None, airplane_class: str | None) -> _Table:
    """The checks of a criterion in a category and class, built once per registry table."""
    key = (criterion, category, airplane_class)
    cached = _TABLES.get(key)
    if cached is not None and cached[0] is registry.LIMITS:
        return cached[1]
    checks = []
    for i in row_indices(criterion, category, airplane_class):
        row = registry.LIMITS[i]
        cap = None
        if row.ceiling is not None and row.ceiling_scale is not None:
            cap = (float(row.ceiling), row.ceiling_scale)
        for side, bound in enumerate((row.minimum, row.maximum)):
            if bound is not None:
                ceiling = cap if side == 0 else None
                checks.append((row.level, i, side, float(bound), row.quantity, row.offset, ceiling))
    checks.sort(key=lambda c: c[0])
    levels = []
    for lvl in LEVELS:
        mine = [k for k, c in enumerate(checks) if c[0] == lvl]
        if not mine:
            where = f"{criterion}, Cat {category}, Class {airplane_class}"
            raise LookupError(f"no Level {lvl} limits for {where}")
        levels.append(slice(mine[0], mine[-1] + 1))
    table = _Table(
        row=np.array([c[1] for c in checks], dtype=int),
        upper=np.array([c[2] for c in checks], dtype=int),
        checks=tuple((c[4], c[3], bool(c[2]), c[5], c[6]) for c in checks),
        levels=tuple(levels),
    )
    _TABLES[key] = (registry.LIMITS, table)
    return table


@dataclass(frozen=True, eq=False)
class _Checks:
    """Every check of a :class:`_Table` at every point: ``(K, N)`` arrays.

    ``value``, ``limit`` and ``margin`` (positive on the allowed side; < 0 where met
    within the tolerance) are kept only for choosing the deciding and failed limits.
    """

    table: _Table
    met: np.ndarray
    value: np.ndarray | None = None
    limit: np.ndarray | None = None
    margin: np.ndarray | None = None


def bound_at(
    bound: float,
    offset: str | None,
    ceiling: tuple[float, str] | None,
    quantities: Mapping[str, np.ndarray],
) -> Any:
    """A bound at every point: plus its offset, at most its ceiling."""
    limit = bound if offset is None else bound + quantities[offset]
    if ceiling is not None:
        limit = np.minimum(limit, ceiling[0] * quantities[ceiling[1]])
    return limit


def _checks(table: _Table, quantities: Mapping[str, np.ndarray], n: int, keep: bool) -> _Checks:
    """Check every bound at every point, one bound at a time (N-long temporaries)."""
    shape = (len(table.checks), n)
    met = np.empty(shape, dtype=bool)
    if keep:
        values, limits, margins = np.empty(shape), np.empty(shape), np.empty(shape)
    with np.errstate(invalid="ignore"):
        for k, (name, bound, upper, offset, ceiling) in enumerate(table.checks):
            value = quantities[name]
            limit = bound_at(bound, offset, ceiling, quantities)
            margin = limit - value if upper else value - limit
            # (an infinitely violated bound, e.g. an infinite tau_R, is not met within the
            # tolerance of an infinite value)
            met[k] = (margin >= -REL_TOL * np.maximum(abs(limit), np.abs(value))) & (
                margin > -np.inf
            )
            if keep:
                values[k], limits[k], margins[k] = value, limit, margin
    if not keep:
        return _Checks(table, met)
    return _Checks(table, met, values, limits, margins)


def _levels(checks: _Checks, n: int) -> np.ndarray:
    """The smallest Level N whose checks are all met (4 if none), at every point."""
    level = np.full(n, WORSE_THAN_LEVEL_3)
    met = checks.met
    for lvl, rows in zip(reversed(LEVELS), reversed(checks.table.levels), strict=True):
        level = np.where(met[rows].all(axis=0), lvl, level)
    return level


def _closeness(value: np.ndarray, margin: np.ndarray, met: np.ndarray) -> np.ndarray:
    """``margin / |value|``: how near each check is to failing (negative: failed)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        close = margin / np.abs(value)
    on_zero = np.where(margin == 0.0, 0.0, np.copysign(np.inf, margin))
    close = np.where(value == 0.0, on_zero, close)
    return np.where(np.isinf(value), np.where(met, np.inf, -np.inf), close)


def _choose(checks: _Checks, margin: np.ndarray, k: np.ndarray) -> list[LimitChoice]:
    """The checks ``k[j]`` (one per point, -1 for none) as :class:`LimitChoice` s."""
    none = k < 0
    kk = np.maximum(k, 0)
    cols = np.arange(k.shape[1])
    table = checks.table
    assert checks.value is not None and checks.limit is not None
    row, bound = table.row[kk], _BOUNDS[table.upper[kk]]
    value, limit, margin = checks.value[kk, cols], checks.limit[kk, cols], margin[kk, cols]
    if none.any():
        row[none], bound[none] = -1, ""
        for a in (value, limit, margin):
            a[none] = np.nan
    return [LimitChoice(*parts) for parts in zip(row, bound, value, limit, margin, strict=True)]


def _decide(checks: _Checks, level: np.ndarray) -> list[LimitChoice]:
    """Deciding and failed checks (nearest, most violated; ties to the earlier row)."""
    assert checks.value is not None and checks.margin is not None
    met = checks.met
    margin = np.where(met, np.maximum(checks.margin, 0.0), checks.margin)  # 0 within tolerance
    close = _closeness(checks.value, margin, met)
    nearest = np.zeros((WORSE_THAN_LEVEL_3 + 1, level.size), dtype=int)
    violated = np.zeros_like(nearest)
    for lvl, rows in zip(LEVELS, checks.table.levels, strict=True):
        nearest[lvl] = rows.start + np.argmin(close[rows], axis=0)
        violated[lvl] = rows.start + np.argmin(np.where(met[rows], np.inf, close[rows]), axis=0)
    nearest[WORSE_THAN_LEVEL_3] = violated[3]
    cols = np.arange(level.size)
    deciding = np.where(level > 0, nearest[level, cols], -1)
    failed = np.where(level >= 2, violated[np.maximum(level - 1, 0), cols], -1)
    return _choose(checks, margin, np.stack([deciding, failed]))


def as_column(value: Any, n: int | None) -> np.ndarray:
    """A scalar or 1-d array as a float array of length n (n None: its own length)."""
    a = np.asarray(value, dtype=float)
    if a.ndim > 1:
        raise ValueError(f"inputs must be scalars or 1-d arrays, found shape {a.shape}")
    if a.ndim == 0 or (a.size == 1 and n is not None and n != 1):
        return np.full(1 if n is None else n, a.reshape(-1)[0])
    if n is not None and a.size != n:
        raise ValueError(f"inputs must have one length, found {a.size} and {n}")
    return a


def _arrays(inputs: Mapping[str, Any], names: Iterable[str]) -> dict[str, np.ndarray]:
    raw = {name: np.asarray(inputs[name], dtype=float) for name in names}
    n = max(a.size if a.ndim else 1 for a in raw.values())
    return {name: as_column(a, n) for name, a in raw.items()}


def _assessable(crit: Criterion, arrays: Mapping[str, np.ndarray]) -> np.ndarray:
    """Points whose inputs are all finite, and > 0 where the criterion says so."""
    ok = np.ones(len(next(iter(arrays.values()))), dtype=bool)
    for name, a in arrays.items():
        ok &= np.isfinite(a)
        if name in crit.positive:
            ok &= a > 0.0
    return ok


def _quantities(
    crit: Criterion, inputs: Mapping[str, Any], arrays: Mapping[str, np.ndarray], scalar: bool
) -> dict[str, np.ndarray]:
    """The criterion's quantities as length-N arrays.

    A single point with valid inputs is computed on Python floats, so that it gets
    exactly the numbers of scalar arithmetic (``x**2`` of a float is C ``pow``, of an
    array a multiplication: they differ in the last bit for about 0.1 % of values).
    """
    n = len(next(iter(arrays.values())))
    args = {k: float(inputs[k]) for k in crit.inputs} if scalar else arrays
    with np.errstate(all="ignore"):
        raw = crit.compute(args)
    return {q: as_column(v, n) for q, v in raw.items()}


@dataclass(frozen=True, eq=False)
class Evaluation:
    """One criterion judged at N points.

    Attributes
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    category, airplane_class : str or None
        Context judged in (None where the criterion does not depend on it).
    quantities : mapping of str to numpy.ndarray
        The criterion's quantities at every point (meaningless where not assessable).
    assessable : numpy.ndarray of bool
        Points whose inputs are finite (and > 0 where the criterion requires it).
    level : numpy.ndarray of int
        1, 2, 3 or 4; 0 (:data:`NOT_ASSESSED`) where not assessable.
    deciding, failed : LimitChoice or None
        The deciding and the failed limit at every point; None unless evaluated with
        ``detail=True``.
    """

    criterion: str
    category: str | None
    airplane_class: str | None
    quantities: Mapping[str, np.ndarray]
    assessable: np.ndarray
    level: np.ndarray
    deciding: LimitChoice | None = None
    failed: LimitChoice | None = None

    def verdict(self, i: int = 0) -> Verdict:
        """The :class:`Verdict` at point ``i``.

        Raises
        ------
        ValueError
            If the point is not assessable or the evaluation has no detail.
        """
        if self.deciding is None or self.failed is None:
            raise ValueError("verdict() needs an evaluation with detail=True")
        if not self.assessable[i]:
            raise ValueError(f"point {i} of {self.criterion} is not assessable")
        level = int(self.level[i])
        deciding, failed = self.deciding.limit(i), self.failed.limit(i)
        assert deciding is not None

        def text(limit: Limit, choice: LimitChoice) -> str:
            return limit.describe(str(choice.bound[i]), self.category, self.airplane_class)

        def number(choice: LimitChoice, name: str) -> float | None:
            return None if failed is None else float(getattr(choice, name)[i])

        return Verdict(
            criterion=self.criterion,
            paragraph=CRITERIA[self.criterion].paragraph,
            quantity=deciding.quantity,
            value=float(self.deciding.value[i]),
            level=level,
            level_name=LEVEL_NAMES[level],
            limit=text(deciding, self.deciding),
            limit_value=float(self.deciding.limit_value[i]),
            margin=float(self.deciding.margin[i]),
            failed_limit=None if failed is None else text(failed, self.failed),
            failed_quantity=None if failed is None else failed.quantity,
            failed_value=number(self.failed, "value"),
            failed_limit_value=number(self.failed, "limit_value"),
            failed_margin=number(self.failed, "margin"),
            category=self.category,
            airplane_class=self.airplane_class,
            inputs=tuple(
                (q, float(v[i])) for q, v in self.quantities.items() if math.isfinite(v[i])
            ),
        )


def evaluate(
    criterion: str,
    inputs: Mapping[str, ArrayLike],
    category: str | None = None,
    airplane_class: str | None = None,
    *,
    detail: bool = True,
) -> Evaluation:
    """Judge one criterion at N points against its :data:`LIMITS` rows.

    The Level is the smallest N whose rows are all met (each row checked against its
    quantity, both bounds inclusive with a 1e-9 relative tolerance), 4 if Level 3 is
    not met, 0 where the point is not assessable.  With ``detail``, the deciding
    limit is, for Level N <= 3, the Level N bound nearest to the value; for Level 4
    the Level 3 bound most violated; the failed limit (Level >= 2) is the most
    violated Level N-1 bound.  Nearness is ``margin / |value|``; ties go to the
    earlier row (and ``min`` before ``max``).

    Parameters
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    inputs : mapping of str to array_like
        The criterion's inputs by its own input names (``Criterion.inputs`` keys):
        scalars or 1-d arrays of one length.
    category, airplane_class : str or None
        Required where the criterion depends on them, ignored otherwise.
    detail : bool
        Also choose the deciding and failed limits (the Levels alone are faster).

    Returns
    -------
    Evaluation

    Raises
    ------
    ValueError
        If the criterion, a needed category or class is unknown, or inputs are not
        scalars or 1-d arrays of one length.
    LookupError
        If a Level has no rows in this category and class.
    """
    crit = get_criterion(criterion)
    category, airplane_class = judged_in(crit, category, airplane_class)
    table = table_of(crit.name, category, airplane_class)
    arrays = _arrays(inputs, crit.inputs)
    ok = _assessable(crit, arrays)
    scalar = all(np.ndim(inputs[k]) == 0 for k in crit.inputs) and bool(ok.all())
    quantities = _quantities(crit, inputs, arrays, scalar)
    n = len(ok)
    checks = _checks(table, quantities, n, detail)
    level = np.where(ok, _levels(checks, n), NOT_ASSESSED)
    deciding, failed = _decide(checks, level) if detail else (None, None)
    return Evaluation(crit.name, category, airplane_class, quantities, ok, level, deciding, failed)


# ------------------------------------------------------------ single points
def evaluate_point(
    criterion: str, inputs: Mapping[str, Any], category: Any, airplane_class: Any
) -> Verdict:
    """The :class:`Verdict` of one point (:func:`evaluate`, N = 1): the category, the class,
    then each input is checked (a ValueError names the first that is not a valid number)."""
    crit = get_criterion(criterion)
    category, airplane_class = judged_in(crit, category, airplane_class)
    x = {name: finite(name, inputs[name], positive=name in crit.positive) for name in crit.inputs}
    return evaluate(crit.name, x, category, airplane_class).verdict(0)
