"""The two chart geometries of MIL-F-8785C, drawn from the same rows as the Levels.

:func:`short_period_chart` -- the Level regions of 3.2.2.1.1 (Figures 1-3) in the
log-log (n/α, ω_sp) plane: the CAP lines ω = sqrt(CAP n/α), the ω_sp and n/α floors, cut
to where they bound each Level.  :func:`dutch_roll_chart` -- Table VI (3.3.1.1) in the
(ω_nd, ζ_d) plane at the airplane's |φ/β|_d (:func:`dutch_roll_damping_required`).
Both read the registered rows (:func:`symflight.criteria.registry.limits_for`) and the
``dutch_roll`` criterion's own quantities, so a changed row moves the chart and the
Level together.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from symflight.criteria.evaluate import as_column, bound_at
from symflight.criteria.mil_f_8785c import dutch_roll_quantities
from symflight.criteria.registry import (
    CRITERIA,
    LEVELS,
    Limit,
    check_category,
    check_class,
    finite,
    limits_for,
)

__all__ = [
    "ChartLine",
    "ChartRegion",
    "DutchRollChart",
    "DutchRollChartLine",
    "ShortPeriodChart",
    "dutch_roll_chart",
    "dutch_roll_damping_required",
    "short_period_chart",
]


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


def _edges(
    rows: tuple[Limit, ...], x_range: tuple[float, float], w_range: tuple[float, float]
) -> tuple[list[_Edge], list[_Edge], tuple[float, float], tuple[Limit | None, Limit | None]]:
    """Candidate lower and upper edges of one Level's region, and its n/alpha cuts.

    Returns the lower edges (omega_sp floors and CAP minima, limits before the frame),
    the upper edges (CAP maxima), the n/alpha interval cut by the n/alpha limits and
    the limits that cut it on the left and right (None where the frame does).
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
    return lowers, uppers, (x_lo, x_hi), (x_lo_limit, x_hi_limit)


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
    lowers, uppers, (x_lo, x_hi), (x_lo_limit, x_hi_limit) = _edges(rows, x_range, w_range)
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


def _chart_line(
    level: int,
    limit: Limit,
    bound: str,
    pts: list[tuple[float, float]],
    category: str,
    airplane_class: str,
) -> ChartLine:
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


def _level_chart(
    level: int,
    rows: tuple[Limit, ...],
    frame: tuple[tuple[float, float], tuple[float, float]],
    points: int,
    context: tuple[str, str],
) -> tuple[list[ChartLine], ChartRegion]:
    """The lines and the region polygon of one Level of the short-period chart."""
    lower, upper, left, right = _region(rows, frame[0], frame[1], points)
    if not lower:
        return [], ChartRegion(level, (), ())
    lines = [
        _chart_line(level, edge.limit, edge.bound, pts, *context)
        for edge, pts in lower + upper
        if edge.limit is not None
    ]
    lower_pts = [p for _, pts in lower for p in pts]
    upper_pts = [p for _, pts in upper for p in pts]
    for side, bound, i in ((left, "min", 0), (right, "max", -1)):
        if side is not None:
            x = lower_pts[i][0]
            pts = [(x, lower_pts[i][1]), (x, upper_pts[i][1])]
            lines.append(_chart_line(level, side, bound, pts, *context))
    poly = lower_pts + upper_pts[::-1]
    poly = [p for i, p in enumerate(poly) if i == 0 or p != poly[i - 1]]
    return lines, ChartRegion(level, tuple(p[0] for p in poly), tuple(p[1] for p in poly))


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
    category = check_category(category)
    airplane_class = check_class(airplane_class)
    x_range = (float(n_alpha_range[0]), float(n_alpha_range[1]))
    w_range = (float(omega_range[0]), float(omega_range[1]))
    if not (0 < x_range[0] < x_range[1] and 0 < w_range[0] < w_range[1]):
        raise ValueError("n_alpha_range and omega_range must be increasing positive pairs")
    if points < 2:
        raise ValueError("points must be at least 2")
    criterion = CRITERIA["short_period_frequency"]
    lines: list[ChartLine] = []
    regions: list[ChartRegion] = []
    source = ""
    for level in LEVELS:
        rows = limits_for(
            criterion.name, category=category, airplane_class=airplane_class, level=level
        )
        source = rows[0].source
        context = (category, airplane_class)
        level_lines, region = _level_chart(level, rows, (x_range, w_range), points, context)
        lines += level_lines
        regions.append(region)
    return ShortPeriodChart(
        category,
        airplane_class,
        criterion.paragraph,
        source,
        x_range,
        w_range,
        tuple(lines),
        tuple(regions),
    )


# ------------------------------------------------------------- Dutch-roll chart
@dataclass(frozen=True)
class DutchRollChartLine:
    """A stretch of a Level boundary on the Dutch-roll (omega_nd, zeta_d) chart.

    Attributes
    ----------
    level : int
        Level whose region this line bounds (the region, above and to the right of
        its lines, includes them).
    quantity : str
        Quantity of the row that forms it: ``"zeta_d"`` (a horizontal line),
        ``"zeta_omega_d"`` (the curve zeta_d = minimum / omega_nd, raised by the
        |phi/beta| rise and capped at 0.7 for Class III) or ``"omega_d"`` (vertical).
    bound : str
        ``"min"`` (every Table VI row is a minimum).
    limit_value : float
        The row's number (before any rise or ceiling).
    label : str
        Same text as :attr:`Verdict.limit` for this row.
    omega_n, zeta : tuple of float
        Points of the line [rad/s], [-].
    """

    level: int
    quantity: str
    bound: str
    limit_value: float
    label: str
    omega_n: tuple[float, ...]
    zeta: tuple[float, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "level": self.level,
            "quantity": self.quantity,
            "bound": self.bound,
            "limit_value": self.limit_value,
            "label": self.label,
            "omega_n": list(self.omega_n),
            "zeta": list(self.zeta),
        }


@dataclass(frozen=True)
class DutchRollChart:
    """Level boundaries of MIL-F-8785C Table VI in the (omega_nd, zeta_d) plane.

    Attributes
    ----------
    category, airplane_class : str
        What the chart is for.
    paragraph, source : str
        ``"3.3.1.1"`` and ``"Table VI"``.
    phi_beta : float
        The |phi/beta|_d the zeta_d*omega_nd minima are raised with (0: no rise).
    omega_range, zeta_range : tuple of float
        Chart frame [rad/s], [-].
    lines : tuple of DutchRollChartLine
        For each Level (1 first): the required minimum zeta_d against omega_nd, one line
        per governing row, from the omega_nd floor to the right edge, then the floor.
    """

    category: str
    airplane_class: str
    paragraph: str
    source: str
    phi_beta: float
    omega_range: tuple[float, float]
    zeta_range: tuple[float, float]
    lines: tuple[DutchRollChartLine, ...]

    def lines_for(self, level: int) -> tuple[DutchRollChartLine, ...]:
        """Lines bounding the region of one Level."""
        return tuple(line for line in self.lines if line.level == level)

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "category": self.category,
            "airplane_class": self.airplane_class,
            "paragraph": self.paragraph,
            "source": self.source,
            "phi_beta": self.phi_beta,
            "omega_range": list(self.omega_range),
            "zeta_range": list(self.zeta_range),
            "lines": [line.to_dict() for line in self.lines],
        }


def _zeta_required(rows: Sequence[Limit], omega: np.ndarray, phi_beta: np.ndarray) -> np.ndarray:
    """``(len(rows), N)``: the zeta_d each damping row requires at omega_nd (-inf for others)."""
    with np.errstate(all="ignore"):
        q = dutch_roll_quantities(
            {"zeta": np.zeros_like(omega), "omega_n": omega, "phi_beta": phi_beta}
        )
        q = {k: as_column(v, omega.size) for k, v in q.items()}
        out = np.full((len(rows), omega.size), -np.inf)
        for i, row in enumerate(rows):
            if row.minimum is None or row.quantity not in ("zeta_d", "zeta_omega_d"):
                continue
            cap = None if row.ceiling is None else (row.ceiling, str(row.ceiling_scale))
            limit = bound_at(float(row.minimum), row.offset, cap, q)
            out[i] = limit if row.quantity == "zeta_d" else limit / omega
    return out


def dutch_roll_damping_required(
    omega_d: ArrayLike, phi_beta: ArrayLike, category: str, airplane_class: str
) -> dict[int, np.ndarray]:
    """The minimum zeta_d of each Level of Table VI (3.3.1.1) at given omega_nd, |phi/beta|_d.

    The larger of the zeta_d minimum and (zeta_d*omega_nd minimum + its |phi/beta| rise)
    / omega_nd, the latter at most 0.7 for Class III: the governing damping requirement,
    from the same :data:`LIMITS` rows as the ``dutch_roll`` criterion (the omega_nd floor
    is not part of it).

    Parameters
    ----------
    omega_d : array_like
        Dutch-roll undamped natural frequencies [rad/s], > 0 (scalar or 1-d).
    phi_beta : array_like
        |phi/beta|_d [rad/rad], one or one per frequency.
    category, airplane_class : str
        Flight-phase category and airplane class.

    Returns
    -------
    dict of int to numpy.ndarray
        ``{1: zeta_min, 2: ..., 3: ...}``, 1-d, one value per frequency.
    """
    category, airplane_class = check_category(category), check_class(airplane_class)
    omega = as_column(omega_d, None)
    ratio = as_column(phi_beta, omega.size)
    out = {}
    for level in LEVELS:
        rows = limits_for(
            "dutch_roll", category=category, airplane_class=airplane_class, level=level
        )
        out[level] = _zeta_required(rows, omega, ratio).max(axis=0)
    return out


def _dutch_roll_level_lines(
    level: int,
    context: tuple[str, str],
    omega_range: tuple[float, float],
    phi_beta: float,
    zeta_top: float,
    points: int,
) -> list[DutchRollChartLine]:
    """The lines of one Level: the governing damping rows from the floor, then the floor."""
    rows = limits_for("dutch_roll", category=context[0], airplane_class=context[1], level=level)
    floors = [r for r in rows if r.quantity == "omega_d" and r.minimum is not None]
    floor = max(floors, key=lambda r: float(r.minimum or 0.0)) if floors else None
    w0 = max(omega_range[0], float(floor.minimum or 0.0) if floor else 0.0)
    if w0 >= omega_range[1]:
        return []
    omega = np.array(_geom(w0, omega_range[1], points))
    req = _zeta_required(rows, omega, np.full(omega.size, phi_beta))
    governing = np.argmax(req, axis=0)
    zeta = req[governing, np.arange(omega.size)]
    lines = []
    starts = [0, *(np.flatnonzero(np.diff(governing)) + 1).tolist()]
    for a, b in zip(starts, [*starts[1:], omega.size], strict=True):
        row = rows[int(governing[a])]
        end = min(b + 1, omega.size)  # share the next run's first point: no gaps
        lines.append(_dutch_roll_line(level, row, context, omega[a:end], zeta[a:end]))
    if floor is not None and w0 == floor.minimum:
        w = np.array([w0, w0])
        lines.append(_dutch_roll_line(level, floor, context, w, np.array([zeta[0], zeta_top])))
    return lines


def _dutch_roll_line(
    level: int, row: Limit, context: tuple[str, str], omega: np.ndarray, zeta: np.ndarray
) -> DutchRollChartLine:
    assert row.minimum is not None
    return DutchRollChartLine(
        level,
        row.quantity,
        "min",
        float(row.minimum),
        row.describe("min", *context),
        tuple(float(w) for w in omega),
        tuple(float(z) for z in zeta),
    )


def dutch_roll_chart(
    category: str,
    airplane_class: str,
    *,
    phi_beta: float = 0.0,
    omega_range: tuple[float, float] = (0.1, 10.0),
    zeta_range: tuple[float, float] = (0.0, 1.0),
    points: int = 81,
) -> DutchRollChart:
    """Level boundaries for drawing Table VI (3.3.1.1) in the (omega_nd, zeta_d) plane.

    Built from the same :data:`LIMITS` rows as the ``dutch_roll`` criterion: for each
    Level, the required minimum zeta_d (:func:`dutch_roll_damping_required`, at the
    given |phi/beta|_d) from the omega_nd floor to the right edge of the frame, and the
    floor itself as a vertical line up to the top of the frame.  The Level N region is
    above the curve and right of the floor.

    Parameters
    ----------
    category, airplane_class : str
        Flight-phase category and airplane class.
    phi_beta : float, optional
        |phi/beta|_d [rad/rad] of the airplane (default 0: no rise of the minima).
    omega_range, zeta_range : tuple of float, optional
        Chart frame [rad/s] (increasing, positive) and [-] (increasing).
    points : int, optional
        Points of the curves across the frame, geometrically spaced (>= 2).

    Returns
    -------
    DutchRollChart
    """
    context = (check_category(category), check_class(airplane_class))
    w_range = (float(omega_range[0]), float(omega_range[1]))
    z_range = (float(zeta_range[0]), float(zeta_range[1]))
    if not (0 < w_range[0] < w_range[1] and z_range[0] < z_range[1]):
        raise ValueError("omega_range must be an increasing positive pair, zeta_range increasing")
    if points < 2:
        raise ValueError("points must be at least 2")
    ratio = abs(finite("phi_beta", phi_beta))
    lines = []
    for level in LEVELS:
        lines += _dutch_roll_level_lines(level, context, w_range, ratio, z_range[1], points)
    crit = CRITERIA["dutch_roll"]
    return DutchRollChart(
        *context, crit.paragraph, "Table VI", ratio, w_range, z_range, tuple(lines)
    )
