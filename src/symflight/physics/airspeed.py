"""True, equivalent and calibrated airspeed and Mach number, both ways (SI).

The flight condition may give the speed as exactly one of ``V`` (true airspeed),
``Mach``, ``EAS`` or ``CAS``; the trims always solve at a true airspeed, so the other
three are converted here, once, with the deck's standard atmosphere (:func:`true_airspeed`,
numpy, vectorised).  The model's outputs give the other direction (:func:`speeds`,
written with operations that work on CasADi symbols as well as on numbers).

* EAS = V·√(ρ/ρ₀).
* CAS from the impact pressure q_c (what a pitot tube measures):
  subsonic q_c = p[(1 + 0.2M²)^3.5 − 1]; supersonic (Rayleigh pitot formula, a normal
  shock ahead of the tube) q_c = p[166.9216·M⁷/(7M² − 1)^2.5 − 1]; then
  CAS = a₀√(5[(q_c/p₀ + 1)^(2/7) − 1]), the sea-level speed with the same q_c
  (valid while CAS < a₀ = 340.3 m/s, 661 kt, which every subsonic and most
  supersonic flight satisfies).
* From CAS to V the subsonic formulas are inverted in closed form; a CAS whose Mach
  number comes out above 1 is refused with a clear message rather than iterated
  through the Rayleigh formula.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["SPEEDS", "SpeedError", "true_airspeed", "speeds", "A0", "P0", "RHO0"]

#: the names a flight condition may give its speed by (exactly one of them)
SPEEDS: tuple[str, ...] = ("V", "Mach", "EAS", "CAS")
P0 = 101325.0
RHO0 = 1.225
#: sea-level speed of sound of the 1976 standard (γ = 1.4, R = 8314.32/28.9644, 288.15 K)
A0 = math.sqrt(1.4 * 8314.32 / 28.9644 * 288.15)
#: the Rayleigh pitot formula for γ = 1.4: p₀₂/p = 166.9216·M⁷/(7M²−1)^2.5 (= 1.2^3.5 at M 1)
_RAYLEIGH = 1.2**3.5 * 6.0**2.5


class SpeedError(ValueError):
    """A speed that cannot be converted (a CAS beyond the subsonic pitot formula)."""


def _impact_subsonic(mach: Any, pressure: Any) -> Any:
    return pressure * ((1.0 + 0.2 * mach**2) ** 3.5 - 1.0)


def _cas_from_impact(qc: Any) -> Any:
    return A0 * (5.0 * ((qc / P0 + 1.0) ** (2.0 / 7.0) - 1.0)) ** 0.5


def speeds(V: Any, density: Any, pressure: Any, sound: Any, if_else: Any = None) -> dict:
    """``{"Mach", "EAS", "CAS"}`` at true airspeed ``V`` (numbers, arrays or CasADi).

    Parameters
    ----------
    V, density, pressure, sound : float, array or casadi.SX
        True airspeed and the atmosphere's ρ, p and a at the altitude.
    if_else : callable, optional
        ``casadi.if_else`` for symbols (default: :func:`numpy.where`), which picks the
        subsonic or the Rayleigh pitot formula.
    """
    pick = if_else or np.where
    mach = V / sound
    sub = _impact_subsonic(mach, pressure)
    m2 = mach**2
    ratio = _RAYLEIGH * mach**7 / (7.0 * m2 - 1.0 + (m2 <= 1.0)) ** 2.5  # guarded below M 1
    qc = pick(mach <= 1.0, sub, pressure * (ratio - 1.0))
    return {"Mach": mach, "EAS": V * (density / RHO0) ** 0.5, "CAS": _cas_from_impact(qc)}


def true_airspeed(
    kind: str, value: Any, density: Any, pressure: Any, sound: Any, *, invalid: str = "raise"
) -> np.ndarray | float:
    """The true airspeed (m/s) of a speed given as ``kind`` (one of :data:`SPEEDS`).

    Vectorised over ``value`` and the atmosphere's arrays; ``invalid="nan"`` gives NaN
    where a CAS cannot be converted instead of raising (a study's points).

    Raises
    ------
    SpeedError
        A CAS at or above a₀, or one whose Mach number at this altitude is above 1
        (the subsonic pitot formula does not apply; give ``V`` or ``Mach`` instead).
    ValueError
        An unknown ``kind``.
    """
    value = np.asarray(value, dtype=float)
    if kind == "V":
        out = value
    elif kind == "Mach":
        out = value * sound
    elif kind == "EAS":
        out = value / np.sqrt(np.asarray(density, float) / RHO0)
    elif kind == "CAS":
        out = _cas_to_true(
            value, np.asarray(pressure, float), np.asarray(sound, float), invalid == "raise"
        )
    else:
        raise ValueError(f"unknown speed {kind!r}; expected one of {', '.join(SPEEDS)}")
    return float(out) if np.ndim(out) == 0 else out


def _cas_to_true(
    cas: np.ndarray, pressure: np.ndarray, sound: np.ndarray, strict: bool = True
) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        qc = P0 * ((1.0 + 0.2 * (cas / A0) ** 2) ** 3.5 - 1.0)
        mach = np.sqrt(5.0 * ((qc / pressure + 1.0) ** (2.0 / 7.0) - 1.0))
    bad = (cas >= A0) | ~(mach <= 1.0)
    if not strict:
        return np.where(bad, np.nan, mach * sound)
    if np.any(bad):
        k = int(np.argmax(np.broadcast_to(bad, np.broadcast(cas, mach).shape).ravel()))
        c = float(np.broadcast_to(cas, bad.shape).ravel()[k])
        m = float(np.broadcast_to(mach, bad.shape).ravel()[k])
        raise SpeedError(
            f"expected a subsonic calibrated airspeed CAS, found {c:g} m/s "
            f"(Mach {m:.3g} at this altitude; the subsonic pitot formula does not apply "
            "above Mach 1: give V or Mach instead)"
        )
    return mach * sound
