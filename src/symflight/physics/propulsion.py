"""Propulsion (CasADi expressions): the power-law thrust model of the course, the book's
turbine with its power lag, JSBSim's turbine at steady N2, or no engine."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import casadi as ca

from symflight.physics.atmosphere import density_altitude

__all__ = [
    "Thrust",
    "thrust",
    "thrust_line",
    "turbine_thrust",
    "power_rate",
    "commanded_power",
    "engine_thrust",
    "engine_kind",
    "steady_turbine_thrust",
    "thrust_exponents",
]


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


# --------------------------------------------------------------------------- the turbine
#: the power level (percent) at which the thrust switches from idle–military to
#: military–maximum, and the book's PDOT constants
SWITCH = 50.0
FAST_RATE = 5.0  # 1/s: the lag's rate above the switch (and when crossing it)


def commanded_power(engine: Mapping[str, Any], p: Mapping[str, ca.SX], throttle: ca.SX) -> ca.SX:
    """The commanded power level (percent) of the throttle: the deck's ``gearing`` table."""
    return engine["gearing"].value(p, {"throttle": throttle})


def _rtau(dp: ca.SX) -> ca.SX:
    """The book's RTAU: 1/s of the lag for a power error dp (1 to 25 %, 0.1 from 50 %)."""
    return ca.fmin(1.0, ca.fmax(0.1, 1.9 - 0.036 * dp))


def power_rate(power: ca.SX, command: ca.SX) -> ca.SX:
    """The book's PDOT: the power level's rate (percent/s) towards the command.

    Above the switch (both levels >= 50 %) the lag is fast (5/s); across it the level
    heads for 60 % (up) or 40 % (down) first; below, the rate depends on the error.
    """
    high_cmd, high_pow = command >= SWITCH, power >= SWITCH
    target = ca.if_else(
        high_cmd, ca.if_else(high_pow, command, 60.0), ca.if_else(high_pow, 40.0, command)
    )
    rate = ca.if_else(high_pow, FAST_RATE, _rtau(target - power))
    return rate * (target - power)


def turbine_thrust(
    engine: Mapping[str, Any], p: Mapping[str, ca.SX], power: ca.SX, mach: ca.SX, H: ca.SX
) -> ca.SX:
    """The book's THRUST (N): idle to military below 50 %, military to maximum above."""
    at = {"Mach": mach, "H": H}
    idle, mil, top = (engine[k].value(p, at) for k in ("idle", "military", "maximum"))
    low = idle + (mil - idle) * power * (1.0 / SWITCH)
    high = mil + (top - mil) * (power - SWITCH) * (1.0 / SWITCH)
    return ca.if_else(power < SWITCH, low, high)


def steady_turbine_thrust(
    engine: Mapping[str, Any], p: Mapping[str, ca.SX], throttle: ca.SX, mach: ca.SX, H: ca.SX
) -> ca.SX:
    """The thrust (N) of ``count`` JSBSim turbines at steady N2 (``propulsion.steady_turbine``).

    JSBSim 1.3.3's FGTurbine::Run (and ::Trim, the same formula) per engine::

        idlethrust = MilThrust · Idle(M, h)
        milthrust  = (MilThrust − idlethrust) · Mil(M, h)
        thrust     = (idlethrust + milthrust · N2norm²) · (1 − BleedDemand)

    so T = MilThrust·(1 − bleed)·(Idle + (1 − Idle)·Mil·N2norm²) — not
    MilThrust·(Idle + (Mil − Idle)·N2norm²): the military table scales what idle leaves.
    At steady state N2 = IdleN2 + throttle·(MaxN2 − IdleN2), so N2norm = (N2 − IdleN2)/
    (MaxN2 − IdleN2) is the throttle (0 … 1).  No power state: JSBSim's spool-up is a
    rate limit on N2 (``Seek``: N2 moves at most N2SpoolUp·dt per step towards its
    target and then stays there), not a lag, so it has no equilibrium dynamics of its
    own.  Not modelled (refused by the importer): the afterburner (throttle > 1, or
    above 0.99 with ``augmethod`` 1), water injection.  The direct thruster passes the
    thrust through (cos 0 of its reverser angle).  ``H`` is the density altitude the
    tables read (:func:`symflight.physics.atmosphere.density_altitude`).
    """
    at = {"Mach": mach, "H": H}
    idle, mil = (engine[k].value(p, at) for k in ("idle", "military"))
    top = p["propulsion.steady_turbine.milthrust"]
    idlethrust = top * idle
    milthrust = (top - idlethrust) * mil
    per_engine = (idlethrust + milthrust * throttle * throttle) * (
        1.0 - p["propulsion.steady_turbine.bleed"]
    )
    return p["propulsion.steady_turbine.count"] * per_engine


def engine_kind(p: Mapping[str, Any], aero: Any) -> str:
    """The deck's engine, from its structure: ``turbine``, ``steady_turbine`` (their tables
    in ``aero.engine``), ``power_law`` (``propulsion.T_max``) or ``none`` (no propulsion)."""
    if aero.engine:
        return aero.engine[0][1].table.coefficient
    return "power_law" if "propulsion.T_max" in p else "none"


def engine_thrust(
    p: Mapping[str, ca.SX],
    x: Mapping[str, ca.SX],
    u: Mapping[str, ca.SX],
    atm: Any,
    aero: Any,
    options: Mapping[str, Any] | None = None,
) -> Thrust:
    """The deck's engine at the state: the power law of the throttle, the turbine at the
    power level ``x["power"]`` (its tables in ``aero.engine``), the steady turbine at the
    throttle (its tables read the density altitude of ``x["H"]``, ``options`` the deck's
    altitude kind), on the same thrust line; no thrust without propulsion."""
    V, rho = x["V"], atm.density
    kind = engine_kind(p, aero)
    if kind == "power_law":
        return thrust(p, u["throttle"], V, rho)
    if kind == "none":
        return Thrust(ca.SX(0.0), ca.SX(0.0), ca.SX(0.0))
    mach = V / atm.speed_of_sound
    if kind == "steady_turbine":
        H = density_altitude(x["H"], dict(options or {}))
        T = steady_turbine_thrust(dict(aero.engine), p, u["throttle"], mach, H)
    else:
        T = turbine_thrust(dict(aero.engine), p, x["power"], mach, x["H"])
    _, moment = thrust_line(p, T, lateral=False)
    return Thrust(T, p["propulsion.alpha_F"], moment[1])


def thrust_exponents(
    p: Mapping[str, ca.SX],
    x: Mapping[str, ca.SX],
    atm: Any,
    aero: Any,
    u: Mapping[str, ca.SX] | None = None,
    options: Mapping[str, Any] | None = None,
) -> dict[str, ca.SX]:
    """The thrust's local exponents n_V = (V/T)∂T/∂V and n_ρ = (ρ/T)∂T/∂ρ.

    The power law's at full throttle; a turbine's at its power level, a steady turbine's
    at the throttle ``u["throttle"]`` (full throttle without ``u``), with H through the
    density (∂T/∂ρ = (∂T/∂H)/(∂ρ/∂H)) and V through the Mach number; 0 and 0 without
    an engine, or where a steady turbine gives no thrust (idle 0 at throttle 0).
    """
    V, H, rho = x["V"], x["H"], atm.density
    kind = engine_kind(p, aero)
    if kind == "none":
        return {"n_V": ca.SX(0.0), "n_rho": ca.SX(0.0)}
    if kind in ("turbine", "steady_turbine"):
        v, h = ca.SX.sym("V"), ca.SX.sym("H")
        mach, engine = v / atm.speed_of_sound, dict(aero.engine)
        if kind == "turbine":
            T = turbine_thrust(engine, p, x["power"], mach, h)
        else:
            throttle = 1.0 if u is None else u["throttle"]
            at = density_altitude(h, dict(options or {}))
            T = steady_turbine_thrust(engine, p, throttle, mach, at)
        drho_dH = ca.jacobian(rho, H)
        exps = ca.vertcat(v * ca.jacobian(T, v) / T, rho * ca.jacobian(T, h) / (drho_dH * T))
        if kind == "steady_turbine":  # (idle thrust 0 at throttle 0: no thrust, 0 and 0)
            exps = ca.if_else(T == 0.0, ca.SX.zeros(2), exps)
        exps = ca.substitute(exps, ca.vertcat(v, h), ca.vertcat(V, H))
        return {"n_V": exps[0], "n_rho": exps[1]}
    v, r = ca.SX.sym("V"), ca.SX.sym("rho")
    full = thrust(p, 1.0, v, r).T
    exps = ca.vertcat(v * ca.jacobian(full, v) / full, r * ca.jacobian(full, r) / full)
    exps = ca.substitute(exps, ca.vertcat(v, r), ca.vertcat(V, rho))
    return {"n_V": exps[0], "n_rho": exps[1]}
