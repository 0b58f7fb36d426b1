"""The force model: coefficients and thrust to forces and moments (CasADi expressions).

The aerodynamic coefficients (:mod:`symflight.aero`) become wind-axis forces and a
body-axis pitching moment here, once; the propulsion model
(:mod:`symflight.propulsion`) gives the thrust and its moment.  The equations of
motion receive forces and moments, never coefficients.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import casadi as ca

from .aero import Aerodynamics

__all__ = ["AeroForces", "aero_forces"]


class AeroForces(NamedTuple):
    """Lift L and drag D (N, wind axes), pitching moment M_A (N m) and the coefficients."""

    L: ca.SX
    D: ca.SX
    M_A: ca.SX
    coefficients: dict[str, ca.SX]


def aero_forces(
    aero: Aerodynamics,
    p: Mapping[str, ca.SX],
    variables: Mapping[str, ca.SX],
    qbar: ca.SX,
) -> AeroForces:
    """L = q̄S·C_L, D = q̄S·C_D, M_A = q̄Sc·C_m for the given variables (α, δe, q̂, α̂̇ …)."""
    coeffs = aero.coefficients(p, variables)
    qS = qbar * p["geometry.S"]
    return AeroForces(
        qS * coeffs["CL"], qS * coeffs["CD"], qS * p["geometry.c"] * coeffs["Cm"], coeffs
    )
