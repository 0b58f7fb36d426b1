"""Propulsion: the power-law thrust model of the course (CasADi expressions)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import casadi as ca

__all__ = ["Thrust", "thrust", "thrust_line"]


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
    _, moment = thrust_line(p, T, lateral=False)
    return Thrust(T, alpha_F, moment[1])


def thrust_line(p: Mapping[str, ca.SX], T: ca.SX, *, lateral: bool = True) -> tuple[ca.SX, ca.SX]:
    """The thrust force and its moment about the CG, body axes (3×1 each).

    The line is tilted nose-up by α_F and sideways by β_F, body direction
    (cos α_F cos β_F, sin β_F, −sin α_F cos β_F), through r_F = (x_F, y_F, z_F); the
    moment is r_F × F_T.  ``lateral=False`` takes β_F = y_F = 0 (the longitudinal
    model), where the pitching moment is (z_F cos α_F + x_F sin α_F)·T.
    """
    aF = p["propulsion.alpha_F"]
    bF = p.get("propulsion.beta_F", 0.0) if lateral else 0.0
    yF = p.get("propulsion.y_F", 0.0) if lateral else 0.0
    direction = ca.vertcat(ca.cos(aF) * ca.cos(bF), ca.sin(bF), -ca.sin(aF) * ca.cos(bF))
    force = T * direction
    arm = ca.vertcat(p["propulsion.x_F"], yF, p["propulsion.z_F"])
    return force, ca.cross(arm, force)
