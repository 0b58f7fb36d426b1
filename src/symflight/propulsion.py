"""Propulsion: the power-law thrust model of the course (CasADi expressions)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import casadi as ca

__all__ = ["Thrust", "thrust"]


class Thrust(NamedTuple):
    """Thrust magnitude T (N), its inclination alpha_F (rad) and pitching moment M_F (N m)."""

    T: ca.SX
    alpha_F: ca.SX
    M_F: ca.SX


def thrust(p: Mapping[str, ca.SX], throttle: ca.SX, V: ca.SX, rho: ca.SX) -> Thrust:
    """T = π·T_max·(ρ/ρ_0)^n_ρ·(V/V_0)^n_V and M_F = (z_F cos α_F + x_F sin α_F)·T.

    Parameters
    ----------
    p : mapping
        Deck parameters by dotted path.
    throttle : SX
        Throttle setting π (0…1).
    V, rho : SX
        True airspeed (m/s) and air density (kg/m³).
    """
    T = (
        throttle
        * p["propulsion.T_max"]
        * (rho / p["propulsion.rho_0"]) ** p["propulsion.n_rho"]
        * (V / p["propulsion.V_0"]) ** p["propulsion.n_V"]
    )
    alpha_F = p["propulsion.alpha_F"]
    arm = p["propulsion.z_F"] * ca.cos(alpha_F) + p["propulsion.x_F"] * ca.sin(alpha_F)
    return Thrust(T, alpha_F, arm * T)
