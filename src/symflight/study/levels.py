"""MIL-F-8785C Levels for arrays of points: the longitudinal keyword form of ``assess``.

:func:`levels` is :func:`symflight.criteria.flying_qualities.assess` on the three longitudinal
criteria, with the inputs given by keyword.  A study calls ``assess`` with its model's
``criteria`` directly; this form stays for callers that name the inputs.  Each point
gets the Level that :func:`symflight.criteria.flying_qualities.assess_longitudinal` gives it
alone (the same evaluator); points it would refuse (not finite, or a frequency ≤ 0)
get 0.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from symflight.criteria.flying_qualities import assess, time_to_double_array

__all__ = ["levels", "time_to_double"]

_LONGITUDINAL = ("short_period_damping", "short_period_frequency", "phugoid_damping")

time_to_double = time_to_double_array
""":func:`symflight.criteria.flying_qualities.time_to_double_array` (inf where ζ ≥ 0)."""


def levels(
    *,
    zeta_sp: ArrayLike,
    omega_sp: ArrayLike,
    n_alpha: ArrayLike,
    zeta_p: ArrayLike,
    omega_p: ArrayLike,
    airplane_class: str,
    category: str,
) -> dict[str, np.ndarray]:
    """Levels of the three longitudinal criteria and the worst, for arrays of points.

    Parameters
    ----------
    zeta_sp, omega_sp : array_like
        Short-period damping ratio and natural frequency [rad/s].
    n_alpha : array_like
        Load factor per angle of attack [g/rad].
    zeta_p, omega_p : array_like
        Phugoid damping ratio and natural frequency [rad/s].
    airplane_class, category : str
        MIL-F-8785C airplane class and flight-phase category.

    Returns
    -------
    dict
        ``short_period_damping``, ``short_period_frequency``, ``phugoid_damping``,
        ``level`` (the worst) as int arrays (0 where not assessable), and ``CAP``.
    """
    values = {
        "short_period.zeta": zeta_sp,
        "short_period.wn": omega_sp,
        "n_alpha": n_alpha,
        "phugoid.zeta": zeta_p,
        "phugoid.wn": omega_p,
    }
    return assess(_LONGITUDINAL, values, category, airplane_class)
