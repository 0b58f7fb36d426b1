"""The force model: coefficients and thrust to forces and moments (CasADi expressions).

The aerodynamic coefficients (:mod:`symflight.aero`) become wind-axis forces and
body-axis moments here, once, and wind-axis forces are rotated to body axes in one
place (:func:`wind_to_body`); the propulsion model (:mod:`symflight.propulsion`)
gives the thrust and its moment.  The equations of motion receive forces and
moments, never coefficients.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import casadi as ca

from .aero import LONGITUDINAL, Aerodynamics

__all__ = ["AeroForces", "BodyForces", "aero_forces", "body_forces", "wind_to_body"]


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
    coeffs = aero.coefficients(p, variables, LONGITUDINAL)
    qS = qbar * p["geometry.S"]
    return AeroForces(
        qS * coeffs["CL"], qS * coeffs["CD"], qS * p["geometry.c"] * coeffs["Cm"], coeffs
    )


def wind_to_body(force: ca.SX, alpha: ca.SX, beta: ca.SX) -> ca.SX:
    """A wind-axis vector in body axes: C_bw·F_w (rotation by β about z, then α about y).

    ``C_bw = [[cα cβ, −cα sβ, −sα], [sβ, cβ, 0], [sα cβ, −sα sβ, cα]]``; with
    F_w = (−D, Y, −L) this gives X = −D cα + L sα, Z = −D sα − L cα at β = 0.
    """
    ca_, sa, cb, sb = ca.cos(alpha), ca.sin(alpha), ca.cos(beta), ca.sin(beta)
    C = ca.vertcat(
        ca.horzcat(ca_ * cb, -ca_ * sb, -sa),
        ca.horzcat(sb, cb, 0),
        ca.horzcat(sa * cb, -sa * sb, ca_),
    )
    return ca.mtimes(C, force)


class BodyForces(NamedTuple):
    """The aerodynamic forces of the 6-DOF model.

    ``L, D, Y`` (N) act in wind axes; ``force`` (3×1, N) is F_w = (−D, Y, −L) rotated to
    body axes; ``moment`` (3×1, N m) is (q̄Sb·C_l, q̄Sc·C_m, q̄Sb·C_n) about the CG.
    """

    L: ca.SX
    D: ca.SX
    Y: ca.SX
    force: ca.SX
    moment: ca.SX
    coefficients: dict[str, ca.SX]


def body_forces(
    aero: Aerodynamics,
    p: Mapping[str, ca.SX],
    variables: Mapping[str, ca.SX],
    qbar: ca.SX,
) -> BodyForces:
    """All six coefficients to forces and moments, for α, β, δe, δa, δr, p̂, q̂, r̂, α̂̇."""
    coeffs = aero.coefficients(p, variables)
    qS = qbar * p["geometry.S"]
    b, c = p["geometry.b"], p["geometry.c"]
    L, D, Y = qS * coeffs["CL"], qS * coeffs["CD"], qS * coeffs.get("CY", 0.0)
    force = wind_to_body(ca.vertcat(-D, Y, -L), variables["alpha"], variables["beta"])
    moment = qS * ca.vertcat(b * coeffs.get("Cl", 0.0), c * coeffs["Cm"], b * coeffs.get("Cn", 0.0))
    return BodyForces(L, D, Y, force, moment, coeffs)
