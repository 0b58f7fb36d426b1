"""The trims of the 6-DOF model, as data (:class:`~symflight.physics.eom.spec.TrimSpec`).

Every trim zeroes the six accelerations V̇, α̇, β̇, ṗ, q̇, ṙ (scaled: V̇/g, α̇V/g,
β̇V/g, ṗI_xx/(mgb), q̇I_yy/(mgc), ṙI_zz/(mgb)) and meets the flight path, γ = γ_given
(the model's output ``gamma`` = asin(Ḣ/V)); besides:

==============  ======================  =========================================
trim            given                   solved for (besides α, θ and the 4 controls)
==============  ======================  =========================================
``steady``      V, H, γ                 β (wings level, φ = 0)
``sideslip``    V, H, γ, β              φ
``turn``        … turn_rate Ω           β, φ; ball centred (a_y = 0)
``turn_beta``   … turn_rate, β          φ
``bank``        … phi                   β, Ω; ball centred
``bank_beta``   … phi, β                Ω
``load``        … n                     β, φ, Ω; ball centred; n = n_given
``load_beta``   … n, β                  φ, Ω; n = n_given
``pullup``      … pitch_rate q          β (wings level, p = r = 0)
==============  ======================  =========================================

In a turn the body rates are those of a steady rotation Ω about the vertical:
p = −Ω sin θ, q = Ω sin φ cos θ, r = Ω cos φ cos θ.  A pull-up is an instant: the
accelerations are zero, θ̇ = q is not.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import casadi as ca

from symflight.io.units import STANDARD_GRAVITY
from symflight.physics.eom import longitudinal as lon
from symflight.physics.eom.spec import TrimSpec, Unknown

__all__ = ["TRIMS"]

_DEG = math.pi / 180.0
_CONTROLS = ("throttle", "elevator", "aileron", "rudder")

_UNKNOWNS = {
    "alpha": Unknown("alpha", 0.05, (-60 * _DEG, 60 * _DEG), math.pi / 2),
    "beta": Unknown("beta", 0.0, (-80 * _DEG, 80 * _DEG), math.pi / 2),
    "phi": Unknown(
        "phi", 0.0, (-89.9 * _DEG, 89.9 * _DEG), math.pi / 2, limits=(-88 * _DEG, 88 * _DEG)
    ),
    "theta": Unknown(
        "theta", 0.0, (-89.9 * _DEG, 89.9 * _DEG), math.pi / 2, limits=(-88 * _DEG, 88 * _DEG)
    ),
    "turn_rate": Unknown("turn_rate", 0.0, (-20.0, 20.0), 50.0, limits=(-math.pi, math.pi)),
    "throttle": Unknown("throttle", 0.5, (-20.0, 20.0), 1e3),
    "elevator": Unknown("elevator", 0.0, (-80 * _DEG, 80 * _DEG), math.pi / 2),
    "aileron": Unknown("aileron", 0.0, (-80 * _DEG, 80 * _DEG), math.pi / 2),
    "rudder": Unknown("rudder", 0.0, (-80 * _DEG, 80 * _DEG), math.pi / 2),
}


def _residual(
    x: Mapping[str, ca.SX], u: Mapping[str, ca.SX], p: Mapping[str, ca.SX], xdot: Any
) -> ca.SX:
    """The six accelerations, dimensionless (g is the deck's ``environment.gravity``)."""
    g = p["environment.gravity"]
    weight = p["mass.m"] * g
    return ca.vertcat(
        xdot["V"] / g,
        xdot["alpha"] * x["V"] / g,
        xdot["beta"] * x["V"] / g,
        xdot["p"] * p["mass.Ixx"] / (weight * p["geometry.b"]),
        xdot["q"] * p["mass.Iyy"] / (weight * p["geometry.c"]),
        xdot["r"] * p["mass.Izz"] / (weight * p["geometry.b"]),
    )


def _rates(kind: str, omega: Any, phi: Any, theta: Any, c: Mapping[str, Any]) -> tuple:
    """(p, q, r) of a turn at Ω about the vertical, of a pull-up, or of straight flight."""
    if kind == "turn":
        return (
            -omega * ca.sin(theta),
            omega * ca.sin(phi) * ca.cos(theta),
            omega * ca.cos(phi) * ca.cos(theta),
        )
    if kind == "pullup":
        return 0.0, c["pitch_rate"], 0.0
    return 0.0, 0.0, 0.0


def _assembler(kind: str):
    """``assemble(z, c, p)`` of a trim of this kind (straight, turn or pull-up)."""

    def assemble(
        z: Mapping[str, ca.SX], c: Mapping[str, ca.SX], p: Mapping[str, ca.SX]
    ) -> tuple[dict[str, ca.SX], dict[str, ca.SX]]:
        phi = z["phi"] if "phi" in z else c.get("phi", 0.0)
        beta = z["beta"] if "beta" in z else c.get("beta", 0.0)
        omega = z["turn_rate"] if "turn_rate" in z else c.get("turn_rate", 0.0)
        theta = z["theta"]
        rp, rq, rr = _rates(kind, omega, phi, theta, c)
        x = {
            "V": c["V"],
            "alpha": z["alpha"],
            "beta": beta,
            "p": rp,
            "q": rq,
            "r": rr,
            "phi": phi,
            "theta": theta,
            "H": c["H"],
        }
        return x, {k: z[k] for k in _CONTROLS}

    return assemble


def _constraints(ball: bool, load: bool):
    """The flight path, and a centred ball and a given load factor where they apply.

    The ball row a_y = 0 is scaled by the fixed g_n, not the deck's gravity: a constraint
    sees the outputs and the condition only (``TrimSpec.constraints(y, c)``), and a
    constant row scale changes neither the solution nor a Newton step.
    """

    def constraints(y: Mapping[str, ca.SX], c: Mapping[str, ca.SX]) -> ca.SX:
        rows = [y["gamma"] - c["gamma"]]
        if ball:
            rows.append(y["ay"] / STANDARD_GRAVITY)
        if load:
            rows.append(y["n"] - c["n"])
        return ca.vertcat(*rows)

    return constraints


def _bank_and_rate(by: str, c: Mapping[str, ca.SX], g: ca.SX) -> tuple[Any, Any, Any]:
    """A coordinated-turn estimate (φ, Ω, n) from what is given (tan φ = VΩ/g)."""
    V = c["V"]
    if by == "turn_rate":
        phi = ca.atan(V * c["turn_rate"] / g)
        return phi, c["turn_rate"], 1.0 / ca.cos(phi)
    if by == "phi":
        return c["phi"], g * ca.tan(c["phi"]) / V, 1.0 / ca.cos(c["phi"])
    if by == "n":
        phi = ca.acos(1.0 / c["n"])
        return phi, g * ca.tan(phi) / V, c["n"]
    if by == "pitch_rate":
        return 0.0, 0.0, ca.cos(c["gamma"]) + V * c["pitch_rate"] / g
    return c.get("phi", 0.0), 0.0, 1.0


def _guesser(by: str, unknowns: tuple[str, ...]):
    """``guess(c, p, options, aero)``: the longitudinal estimate at the turn's load factor."""

    def guess(
        c: Mapping[str, ca.SX], p: Mapping[str, ca.SX], options: Mapping[str, Any], aero: Any
    ) -> dict[str, ca.SX]:
        phi, omega, n = _bank_and_rate(by, c, p["environment.gravity"])
        est = lon.estimate(c, p, options, aero, n)
        values = {
            "alpha": est["alpha"],
            "throttle": est["throttle"],
            "elevator": est["elevator"],
            "theta": est["alpha"] * ca.cos(phi) + c["gamma"],
            "phi": phi,
            "turn_rate": omega,
            "beta": 0.0,
            "aileron": 0.0,
            "rudder": 0.0,
        }
        return {k: values[k] * 1.0 for k in unknowns}

    return guess


def _trim(name: str, title: str, by: str | None, beta_given: bool) -> TrimSpec:
    turn = by in ("turn_rate", "phi", "n")
    kind = "turn" if turn else ("pullup" if by == "pitch_rate" else "straight")
    given = ["V", "H", "gamma", *([by] if by else []), *(["beta"] if beta_given else [])]
    solved = ["alpha"]
    if not beta_given:
        solved.append("beta")
    if by in ("turn_rate", "n") or (by is None and beta_given):
        solved.append("phi")
    solved.append("theta")
    if by in ("phi", "n"):
        solved.append("turn_rate")
    solved += list(_CONTROLS)
    return TrimSpec(
        name=name,
        title=title,
        given=tuple(given),
        unknowns=tuple(_UNKNOWNS[k] for k in solved),
        assemble=_assembler(kind),
        residual=_residual,
        guess=_guesser(by or "", tuple(solved)),
        constraints=_constraints(ball=turn and not beta_given, load=by == "n"),
        required=tuple(g for g in given if g != "gamma"),
    )


TRIMS = (
    _trim("steady", "steady straight flight, wings level (β solved)", None, False),
    _trim("sideslip", "steady straight sideslip (β given, φ solved)", None, True),
    _trim("turn", "steady ball-centred turn at a given turn rate", "turn_rate", False),
    _trim("turn_beta", "steady turn at a given turn rate and sideslip", "turn_rate", True),
    _trim("bank", "steady ball-centred turn at a given bank angle", "phi", False),
    _trim("bank_beta", "steady turn at a given bank angle and sideslip", "phi", True),
    _trim("load", "steady ball-centred turn at a given load factor", "n", False),
    _trim("load_beta", "steady turn at a given load factor and sideslip", "n", True),
    _trim("pullup", "pull-up at a given pitch rate, wings level (β solved)", "pitch_rate", False),
)
