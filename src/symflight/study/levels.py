"""MIL-F-8785C Levels for arrays of points, read from the same :data:`LIMITS` table.

:func:`levels` gives, for every point, the Level that
:func:`symflight.flying_qualities.assess_longitudinal` gives for that point alone
(the smallest N whose rows are all met, with the same inclusive 1e-9 relative
tolerance), without building a :class:`Verdict` per point.  Points whose inputs
``assess_longitudinal`` would refuse (not finite, or a frequency ≤ 0) get 0.
"""

from __future__ import annotations

import math

import numpy as np

from ..flying_qualities import _LEVELS, _REL_TOL, WORSE_THAN_LEVEL_3, limits_for

__all__ = ["levels", "time_to_double"]

_LN2 = math.log(2.0)


def time_to_double(zeta: np.ndarray, omega_n: np.ndarray) -> np.ndarray:
    """:func:`symflight.flying_qualities.time_to_double` on arrays (inf when ζ ≥ 0)."""
    zeta, omega_n = np.asarray(zeta, float), np.asarray(omega_n, float)
    with np.errstate(all="ignore"):
        osc = -zeta * omega_n
        fast = omega_n * (-zeta + np.sqrt(zeta * zeta - 1.0))
        rate = np.where(zeta > -1.0, osc, fast)
        return np.where(zeta >= 0.0, np.inf, _LN2 / rate)


def _level(criterion: str, values: dict[str, np.ndarray], category: str | None,
           airplane_class: str | None) -> np.ndarray:
    rows = limits_for(criterion, category=category, airplane_class=airplane_class)
    n = len(next(iter(values.values())))
    met = {lvl: np.ones(n, dtype=bool) for lvl in _LEVELS}
    with np.errstate(invalid="ignore"):
        for row in rows:
            value = values[row.quantity]
            for bound, limit in (("min", row.minimum), ("max", row.maximum)):
                if limit is None:
                    continue
                margin = value - limit if bound == "min" else limit - value
                met[row.level] &= margin >= -_REL_TOL * np.maximum(abs(limit), np.abs(value))
    level = np.full(n, WORSE_THAN_LEVEL_3)
    for lvl in reversed(_LEVELS):
        level = np.where(met[lvl], lvl, level)
    return level


def levels(*, zeta_sp: np.ndarray, omega_sp: np.ndarray, n_alpha: np.ndarray,
           zeta_p: np.ndarray, omega_p: np.ndarray, airplane_class: str, category: str
           ) -> dict[str, np.ndarray]:
    """Levels of the three longitudinal criteria and the worst, for arrays of points.

    Returns
    -------
    dict
        ``short_period_damping``, ``short_period_frequency``, ``phugoid_damping``,
        ``level`` (the worst) as int arrays (0 where not assessable), and ``CAP``.
    """
    zeta_sp, omega_sp, n_alpha, zeta_p, omega_p = (
        np.asarray(v, float) for v in (zeta_sp, omega_sp, n_alpha, zeta_p, omega_p))
    limits_for("short_period_damping", category=category, airplane_class=airplane_class)
    with np.errstate(all="ignore"):
        cap = omega_sp**2 / n_alpha
    ok_d = np.isfinite(zeta_sp)
    ok_f = np.isfinite(omega_sp) & (omega_sp > 0) & np.isfinite(n_alpha) & (n_alpha > 0)
    ok_p = np.isfinite(zeta_p) & np.isfinite(omega_p) & (omega_p > 0)
    d = _level("short_period_damping", {"zeta_sp": zeta_sp}, category, None)
    f = _level("short_period_frequency",
               {"CAP": cap, "omega_sp": omega_sp, "n_alpha": n_alpha}, category, airplane_class)
    p = _level("phugoid_damping",
               {"zeta_p": zeta_p, "omega_p": omega_p, "T2": time_to_double(zeta_p, omega_p)},
               None, None)
    d, f, p = np.where(ok_d, d, 0), np.where(ok_f, f, 0), np.where(ok_p, p, 0)
    worst = np.where(ok_d & ok_f & ok_p, np.maximum(np.maximum(d, f), p), 0)
    return {"short_period_damping": d, "short_period_frequency": f, "phugoid_damping": p,
            "level": worst, "CAP": np.where(ok_f, cap, np.nan)}
