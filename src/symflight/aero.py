"""Aerodynamic coefficients from the deck's derivatives (CasADi expressions).

Linear derivatives and a quadratic drag polar today; a coefficient term that is a
lookup table (``casadi.interpolant``) slots in here later without touching the
equations of motion.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import casadi as ca

__all__ = ["LongitudinalCoefficients", "longitudinal_coefficients"]


class LongitudinalCoefficients(NamedTuple):
    """C_L, C_D, C_m as CasADi expressions."""

    CL: ca.SX
    CD: ca.SX
    Cm: ca.SX


def longitudinal_coefficients(
    p: Mapping[str, ca.SX],
    alpha: ca.SX,
    elevator: ca.SX,
    q_hat: ca.SX,
    alphadot_hat: ca.SX,
) -> LongitudinalCoefficients:
    """Longitudinal coefficients.

    C_L = C_L0 + C_Lα α + C_Lδp δp + C_Lq q̂ + C_Lα̇ α̂̇,
    C_m = C_m0 + C_mα α + C_mδp δp + C_mq q̂ + C_mα̇ α̂̇,
    C_D = C_D0 + k1 C_L + k2 C_L².

    Parameters
    ----------
    p : mapping
        Deck parameters by dotted path (symbols or numbers).
    alpha, elevator : SX
        Angle of attack and elevator deflection (rad).
    q_hat, alphadot_hat : SX
        Non-dimensional pitch rate and rate of change of angle of attack.
    """
    CL = (
        p["aero.CL.zero"]
        + p["aero.CL.alpha"] * alpha
        + p["aero.CL.elevator"] * elevator
        + p["aero.CL.q"] * q_hat
        + p["aero.CL.alphadot"] * alphadot_hat
    )
    Cm = (
        p["aero.Cm.zero"]
        + p["aero.Cm.alpha"] * alpha
        + p["aero.Cm.elevator"] * elevator
        + p["aero.Cm.q"] * q_hat
        + p["aero.Cm.alphadot"] * alphadot_hat
    )
    CD = p["aero.CD.zero"] + p["aero.CD.k1"] * CL + p["aero.CD.k2"] * CL**2
    return LongitudinalCoefficients(CL, CD, Cm)
