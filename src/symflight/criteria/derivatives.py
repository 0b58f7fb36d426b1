"""Exact derivatives of a criterion's quantities and Level margins (complex steps).

The sensitivities and the design search differentiate the Levels through the
criterion's own vectorised ``compute`` and its rows' offsets and ceilings: each input
moved along ``m`` tangents at once by a complex step of 1e-30, so the derivatives are
exact to rounding on the side of every branch the point is on.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from symflight.criteria import registry
from symflight.criteria.evaluate import Evaluation, bound_at, evaluate, table_of
from symflight.criteria.registry import Criterion, get_criterion, judged_in

__all__ = ["Check", "level_checks", "quantity_derivatives", "verdict_derivatives"]

_STEP = 1e-30  # the complex step: f(x + i h dx) = f(x) + i h f'(x) dx to rounding


@dataclass(frozen=True, eq=False)
class Check:
    """One side of one limit at one point, and its margin's derivatives.

    Attributes
    ----------
    criterion, row, bound, level, quantity :
        The criterion, the index into :data:`LIMITS`, ``"min"`` or ``"max"``, the
        Level the limit is a requirement of, the limited quantity.
    text : str
        :meth:`Limit.describe` of that side.
    value, limit_value, margin : float
        The quantity, the bound at the point (offset and ceiling applied) and the
        signed distance between them, positive on the allowed side.
    d_value, d_margin : numpy.ndarray
        Their derivatives along each tangent (``(m,)``).
    """

    criterion: str
    row: int
    bound: str
    level: int
    quantity: str
    text: str
    value: float
    limit_value: float
    margin: float
    d_value: np.ndarray
    d_margin: np.ndarray


def _complex_quantities(
    crit: Criterion, inputs: Mapping[str, ArrayLike], tangents: Mapping[str, ArrayLike]
) -> dict[str, np.ndarray]:
    """The criterion's quantities at inputs + i·h·tangent, complex each: ``(m,)`` at one
    point, ``(N, m)`` for inputs ``(N,)`` of N points with tangents ``(N, m)``."""
    lead = np.broadcast_shapes(*(np.shape(inputs[k]) for k in crit.inputs))
    m = _directions(tangents)
    shape = (*lead, max(m, 1))  # (no directions at all: one of zeros, for the values)
    x = {
        k: np.asarray(inputs[k], dtype=float)[..., None]
        + 1j * _STEP * np.broadcast_to(tangents.get(k, 0.0) if m else 0.0, shape)
        for k in crit.inputs
    }
    with np.errstate(all="ignore"):
        raw = crit.compute(x)
    return {q: np.broadcast_to(np.asarray(v, complex), shape) for q, v in raw.items()}


def _directions(tangents: Mapping[str, ArrayLike]) -> int:
    """How many directions the tangents hold (their last axis)."""
    return max((np.shape(t)[-1] if np.ndim(t) else 1 for t in tangents.values()), default=1)


def level_checks(
    criterion: str,
    inputs: Mapping[str, float],
    tangents: Mapping[str, ArrayLike],
    category: str | None = None,
    airplane_class: str | None = None,
) -> list[Check]:
    """Every bound of a criterion at one point, with exact derivatives of its margin.

    The derivatives are complex steps through the criterion's own ``compute`` and the
    bound's offset and ceiling (both analytic on the side of every branch the point is
    on), so CAP's n/α, the Dutch-roll limit's rise with ω_nd²|φ/β|_d and a ceiling all
    move the margin as they move the Level.

    Parameters
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    inputs : mapping of str to float
        The criterion's inputs by its own names (as for :func:`evaluate`).
    tangents : mapping of str to array_like
        ``d(input)/dp`` along ``m`` directions (missing: 0).
    category, airplane_class : str or None
        As for :func:`evaluate`.

    Returns
    -------
    list of Check
        In the table's order: by Level, then :data:`LIMITS` order, ``min`` before ``max``.
    """
    crit = get_criterion(criterion)
    category, airplane_class = judged_in(crit, category, airplane_class)
    table = table_of(crit.name, category, airplane_class)
    q = _complex_quantities(crit, inputs, tangents)
    m = _directions(tangents)
    out = []
    with np.errstate(all="ignore"):
        for k, (name, bound, upper, offset, ceiling) in enumerate(table.checks):
            row = registry.LIMITS[int(table.row[k])]
            value = q[name]
            limit = np.broadcast_to(bound_at(bound, offset, ceiling, q), value.shape)
            margin = limit - value if upper else value - limit
            side = "max" if upper else "min"
            out.append(
                Check(
                    crit.name,
                    int(table.row[k]),
                    side,
                    row.level,
                    name,
                    row.describe(side, category, airplane_class),
                    float(value[0].real),
                    float(limit[0].real),
                    float(margin[0].real),
                    value.imag[:m] / _STEP,
                    margin.imag[:m] / _STEP,
                )
            )
    return out


def quantity_derivatives(
    criterion: str, inputs: Mapping[str, ArrayLike], tangents: Mapping[str, ArrayLike]
) -> dict[str, np.ndarray]:
    """``{quantity: d(quantity)}`` of a criterion (CAP, τ_R, T2 …) along the tangents.

    Parameters
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    inputs : mapping
        The criterion's inputs by its own names: floats (one point) or ``(N,)`` arrays.
    tangents : mapping
        ``d(input)/dp``: ``(m,)`` (one point) or ``(N, m)`` (missing: 0).

    Returns
    -------
    dict
        ``(m,)`` or ``(N, m)`` each (whatever the point's branch, assessable or not).
    """
    q = _complex_quantities(get_criterion(criterion), inputs, tangents)
    m = _directions(tangents)
    return {name: v.imag[..., :m] / _STEP for name, v in q.items()}


def verdict_derivatives(
    criterion: str,
    inputs: Mapping[str, float],
    tangents: Mapping[str, ArrayLike],
    category: str | None = None,
    airplane_class: str | None = None,
    evaluation: Evaluation | None = None,
) -> dict[str, np.ndarray]:
    """d(margin) of a point's deciding limit, and of its failed limit if it has one.

    The limits are those :func:`evaluate` chooses at the point (held fixed: a margin
    is differentiable while the same limit decides); ``evaluation`` is that evaluation
    if the caller has it already.

    Returns
    -------
    dict
        ``{"margin": (m,)}``, plus ``"failed_margin"`` for Level 2 and worse.
    """
    ev = evaluation or evaluate(criterion, dict(inputs), category, airplane_class)
    if not ev.assessable[0]:
        raise ValueError(f"{criterion} cannot be assessed at this point")
    checks = {
        (c.row, c.bound): c
        for c in level_checks(criterion, inputs, tangents, category, airplane_class)
    }
    out = {}
    for key, choice in (("margin", ev.deciding), ("failed_margin", ev.failed)):
        assert choice is not None
        if choice.row[0] >= 0:
            out[key] = checks[(int(choice.row[0]), str(choice.bound[0]))].d_margin
    return out
