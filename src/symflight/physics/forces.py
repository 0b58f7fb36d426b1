"""The force model: coefficients and thrust to forces and moments (CasADi expressions).

The aerodynamic coefficients (:mod:`symflight.physics.aero`) become wind-axis forces and
body-axis moments here, once, and wind-axis forces are rotated to body axes in one
place (:func:`wind_to_body`); the propulsion model (:mod:`symflight.physics.propulsion`)
gives the thrust and its moment.  The equations of motion receive forces and
moments, never coefficients.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import casadi as ca

from symflight.physics.aero import LONGITUDINAL, Aerodynamics

__all__ = [
    "AeroForces",
    "BodyForces",
    "aero_forces",
    "body_forces",
    "wind_to_body",
    "body_to_wind",
    "reference_arm",
]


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
    """L = q̄S·C_L, D = q̄S·C_D, M_A = q̄Sc·C_m for the given variables (α, δe, q̂, α̂̇ …),
    the moment moved from the data's reference point to the CG (:func:`reference_arm`)."""
    coeffs = aero.coefficients(p, variables, LONGITUDINAL)
    qS = qbar * p["geometry.S"]
    L, D = qS * coeffs["CL"], qS * coeffs["CD"]
    M = qS * p["geometry.c"] * coeffs["Cm"]
    arm = reference_arm(p)
    if arm is not None:  # the data's moment about the reference, moved to the CG: (r × F)_y
        force = wind_to_body(ca.vertcat(-D, 0, -L), variables["alpha"], 0.0)  # (β = 0)
        M = M + ca.cross(arm, force)[1]
    return AeroForces(L, D, M, coeffs)


def reference_arm(p: Mapping[str, ca.SX]) -> ca.SX | None:
    """r from the CG to the point the moment data are about (body axes, m), or None.

    ``aero.reference`` gives it directly: (x, y, z) from the CG, x forward, y right,
    z down.  Else ``aero.x_ref`` and ``mass.xcg``, both fractions of c aft of the mean
    chord's leading edge: body x points forward, so r = ((x_cg − x_ref)·c, 0, 0).  None
    (no transfer) without either.  The moments about the CG are then
    M_cg = M_ref + r × F (:func:`body_forces`; :func:`aero_forces` its y component).
    """
    if "aero.reference.x" in p:
        return ca.vertcat(p["aero.reference.x"], p["aero.reference.y"], p["aero.reference.z"])
    if "aero.x_ref" not in p or "mass.xcg" not in p:
        return None
    return ca.vertcat((p["mass.xcg"] - p["aero.x_ref"]) * p["geometry.c"], 0, 0)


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


def body_to_wind(force: ca.SX, alpha: ca.SX, beta: ca.SX) -> ca.SX:
    """A body-axis vector in wind axes: C_bwᵀ·F_b (the inverse of :func:`wind_to_body`)."""
    ca_, sa, cb, sb = ca.cos(alpha), ca.sin(alpha), ca.cos(beta), ca.sin(beta)
    C = ca.vertcat(
        ca.horzcat(ca_ * cb, sb, sa * cb),
        ca.horzcat(-ca_ * sb, cb, -sa * sb),
        ca.horzcat(-sa, 0, ca_),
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
    alpha, beta = variables["alpha"], variables["beta"]
    L, D = qS * coeffs["CL"], qS * coeffs["CD"]
    if aero.axes == "body":  # the data are the body-axis force; the side force from it
        force = qS * ca.vertcat(coeffs["CX"], coeffs.get("CY", 0.0), coeffs["CZ"])
        Y = body_to_wind(force, alpha, beta)[1]
    else:
        Y = qS * coeffs.get("CY", 0.0)
        force = wind_to_body(ca.vertcat(-D, Y, -L), alpha, beta)
    moment = qS * ca.vertcat(b * coeffs.get("Cl", 0.0), c * coeffs["Cm"], b * coeffs.get("Cn", 0.0))
    arm = reference_arm(p)
    if arm is not None:  # the data's moments about the reference, moved to the CG exactly
        moment = moment + ca.cross(arm, force)
    return BodyForces(L, D, Y, force, moment, coeffs)
