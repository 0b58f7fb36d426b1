"""Longitudinal point-mass + pitch equations of the course (flat Earth, no wind).

States ``V, gamma, q, alpha, H, x``; controls ``throttle, elevator``::

    V̇  = (T cos(α + α_F) − D)/m − g sin γ
    γ̇  = (L + T sin(α + α_F))/(m V) − g cos γ / V
    q̇  = (M_A + M_F)/I_yy
    α̇  = q − γ̇
    Ḣ  = V sin γ,   ẋ = V cos γ

With C_Lα̇ ≠ 0, α̇ appears on both sides of the γ̇ equation (through L).  The
relation is linear in α̇, so it is solved exactly and symbolically: with
L = L|α̂̇=0 + q̄S·∂C_L/∂α̂̇·α̂̇ and α̂̇ = α̇·ℓ/(kV*), writing a = q̄S·∂C_L/∂α̂̇·ℓ/(kV*)/(mV),
γ̇ = (γ̇₀ + a q)/(1 + a) where γ̇₀ is γ̇ without the α̇ term.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import casadi as ca

from ..aero import longitudinal_coefficients
from ..atmosphere import G0, isa
from ..propulsion import thrust

NAME = "longitudinal"

#: (name, SI unit, description), in state-vector order
STATES: tuple[tuple[str, str, str], ...] = (
    ("V", "m/s", "true airspeed"),
    ("gamma", "rad", "flight-path angle"),
    ("q", "rad/s", "pitch rate"),
    ("alpha", "rad", "angle of attack"),
    ("H", "m", "altitude"),
    ("x", "m", "horizontal distance"),
)
CONTROLS: tuple[tuple[str, str, str], ...] = (
    ("throttle", "-", "throttle setting (0...1)"),
    ("elevator", "rad", "elevator deflection"),
)
#: flight-condition names a trim takes, with defaults (None = required)
CONDITION: dict[str, float | None] = {"V": None, "H": None, "gamma": 0.0}
CONDITION_UNITS: dict[str, str] = {"V": "speed", "H": "length", "gamma": "angle"}
#: what a trim solves for (states, then controls)
TRIM_UNKNOWNS: tuple[str, ...] = ("alpha", "throttle", "elevator")
#: the default states of a linear model (x is a pure integrator with no feedback)
DEFAULT_LINEAR_STATES: tuple[str, ...] = ("V", "gamma", "q", "alpha", "H")
#: mode name -> (states whose participation marks it, how many eigenvalues it holds)
MODE_FAMILIES: dict[str, tuple[tuple[str, ...], int]] = {
    "short_period": (("q", "alpha"), 2),
    "phugoid": (("V", "gamma"), 2),
    "height": (("H",), 1),
    "range": (("x",), 1),
}


def equations(
    x: Mapping[str, ca.SX],
    u: Mapping[str, ca.SX],
    p: Mapping[str, ca.SX],
    options: Mapping[str, Any],
) -> tuple[dict[str, ca.SX], dict[str, ca.SX]]:
    """State derivatives and named outputs as CasADi expressions.

    Parameters
    ----------
    x, u : mapping
        States and controls by name.
    p : mapping
        Deck parameters by dotted path (symbols).
    options : mapping
        Structural deck choices settled at load: ``altitude`` ("geopotential" or
        "geometric"), ``rate_speed`` ("reference" or "airspeed"), ``rate_length``
        ("c" or "b").

    Returns
    -------
    xdot : dict
        ``{state name: derivative}``.
    outputs : dict
        Named auxiliary signals (rho, a, Mach, qbar, CL, CD, Cm, T, L, D, M_A, M_F,
        alphadot, theta, n_alpha, L_over_D, residual scale factors).
    """
    V, gamma, q, alpha, H = x["V"], x["gamma"], x["q"], x["alpha"], x["H"]
    throttle, elevator = u["throttle"], u["elevator"]
    m, Iyy, S, c = p["mass.m"], p["mass.Iyy"], p["geometry.S"], p["geometry.c"]

    atm = isa(H, options["altitude"])
    rho = atm.density
    rho_H = ca.jacobian(rho, H) / rho  # (1/ρ) dρ/dH, exact
    qbar = 0.5 * rho * V**2

    length = c if options["rate_length"] == "c" else p["geometry.b"]
    v_star = V if options["rate_speed"] == "airspeed" else p["aero.rates.speed"]
    rate_scale = length / (p["aero.rates.factor"] * v_star)  # q̂ = q * rate_scale

    prop = thrust(p, throttle, V, rho)
    T, alpha_F = prop.T, prop.alpha_F

    # Solve the α̇ implicit relation exactly: the coefficients are affine in α̂̇.
    adh = ca.SX.sym("alphadot_hat")
    coeffs = longitudinal_coefficients(p, alpha, elevator, q * rate_scale, adh)
    CL_0 = ca.substitute(coeffs.CL, adh, 0)
    CL_adh = ca.jacobian(coeffs.CL, adh)
    gdot_0 = (qbar * S * CL_0 + T * ca.sin(alpha + alpha_F)) / (m * V) - G0 * ca.cos(gamma) / V
    a = qbar * S * CL_adh * rate_scale / (m * V)
    gamma_dot = (gdot_0 + a * q) / (1 + a)
    alpha_dot = q - gamma_dot

    CL, CD, Cm = (ca.substitute(expr, adh, alpha_dot * rate_scale) for expr in coeffs)
    L = qbar * S * CL
    D = qbar * S * CD
    M_A = qbar * S * c * Cm

    xdot = {
        "V": (T * ca.cos(alpha + alpha_F) - D) / m - G0 * ca.sin(gamma),
        "gamma": gamma_dot,
        "q": (M_A + prop.M_F) / Iyy,
        "alpha": alpha_dot,
        "H": V * ca.sin(gamma),
        "x": V * ca.cos(gamma),
    }
    outputs = {
        "rho": rho,
        "rho_H": rho_H,
        "a": atm.speed_of_sound,
        "Mach": V / atm.speed_of_sound,
        "qbar": qbar,
        "CL": CL,
        "CD": CD,
        "Cm": Cm,
        "T": T,
        "L": L,
        "D": D,
        "M_A": M_A,
        "M_F": prop.M_F,
        "alphadot": alpha_dot,
        "theta": gamma + alpha,
        "L_over_D": CL / CD,
        # n/α = q̄ S C_Lα / W in g per radian (from the deck derivative at trim)
        "n_alpha": qbar * S * p["aero.CL.alpha"] / (m * G0),
        "rate_scale": rate_scale,
    }
    return xdot, outputs


def trim_residual(
    x: Mapping[str, ca.SX],
    u: Mapping[str, ca.SX],
    p: Mapping[str, ca.SX],
    xdot: Mapping[str, ca.SX],
) -> ca.SX:
    """The equilibrium equations, made dimensionless: V̇/g, γ̇·V/g, q̇·I_yy/(m g c).

    Zero at a trim (then α̇ = 0 too, since q = 0).
    """
    V = x["V"]
    return ca.vertcat(
        xdot["V"] / G0,
        xdot["gamma"] * V / G0,
        xdot["q"] * p["mass.Iyy"] / (p["mass.m"] * G0 * p["geometry.c"]),
    )


def trim_guess(
    condition: Mapping[str, ca.SX], p: Mapping[str, ca.SX], options: Mapping[str, Any]
) -> dict[str, ca.SX]:
    """A close starting point for the trim unknowns, from the linear derivatives.

    Lift balances the weight's normal component (C_L* = mg cos γ/(q̄S)), thrust
    balances drag plus the weight's along-track component, and the aerodynamic moment
    balances the thrust's; the thrust's share of the lift is neglected.  Not the trim,
    but close to it (a few 1e-4 rad for the shipped decks), so Newton needs fewer steps.
    """
    V, H, gamma = condition["V"], condition["H"], condition["gamma"]
    m, S, c = p["mass.m"], p["geometry.S"], p["geometry.c"]
    rho = isa(H, options["altitude"]).density
    qS = 0.5 * rho * V**2 * S
    CL = m * G0 * ca.cos(gamma) / qS
    D = qS * (p["aero.CD.zero"] + p["aero.CD.k1"] * CL + p["aero.CD.k2"] * CL**2)
    T = D + m * G0 * ca.sin(gamma)  # thrust along the path, before the inclination
    alpha_F = p["propulsion.alpha_F"]
    arm = p["propulsion.z_F"] * ca.cos(alpha_F) + p["propulsion.x_F"] * ca.sin(alpha_F)
    Cm = -arm * T / (qS * c)  # the aerodynamic moment that balances the thrust's
    CLa, CLd, CL0 = p["aero.CL.alpha"], p["aero.CL.elevator"], p["aero.CL.zero"]
    Cma, Cmd, Cm0 = p["aero.Cm.alpha"], p["aero.Cm.elevator"], p["aero.Cm.zero"]
    det = CLa * Cmd - CLd * Cma
    safe = ca.if_else(det == 0, 1.0, det)
    alpha = ca.if_else(det == 0, 0.05, ((CL - CL0) * Cmd - CLd * (Cm - Cm0)) / safe)
    elevator = ca.if_else(det == 0, 0.0, (CLa * (Cm - Cm0) - Cma * (CL - CL0)) / safe)
    full = (
        p["propulsion.T_max"]
        * (rho / p["propulsion.rho_0"]) ** p["propulsion.n_rho"]
        * (V / p["propulsion.V_0"]) ** p["propulsion.n_V"]
    )
    throttle = T / (full * ca.cos(alpha + alpha_F))
    return {"alpha": alpha, "throttle": throttle, "elevator": elevator}
