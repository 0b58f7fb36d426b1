"""The report's analytic approximations beside the exact modes, and why they differ.

The approximations are the model's own (:attr:`~symflight.physics.eom.spec.ModelSpec.
approximations`, :mod:`symflight.physics.eom.approximations`); a model that declares none
has no such section (``{"rows": []}``).  Each row pairs an approximate root with the exact
root of the same labelled mode.
"""

from __future__ import annotations

import math
from typing import Any

from symflight.analysis.linear import LinearModel
from symflight.analysis.modes import Mode, second_order
from symflight.analysis.trim import OperatingPoint
from symflight.physics.eom.approximations import (
    ENGINE_NOTE,
    SHORT_PERIOD_NOTE,
    approximations,
    divergence_note,
    pair_roots,
)
from symflight.report.shapes import find_mode, finite, mode_shape_scaled, role_value

__all__ = ["approximation_section", "PHUGOID_NOTE"]


PHUGOID_NOTE = (
    "The 3×3 phugoid/height model holds C_L and C_D constant (α set by the elevator, "
    "i.e. the short period has settled) and uses E = L/D at the trim; the closed forms "
    "further assume the height root is small beside the phugoid."
)


def _row(
    mode: str, quantity: str, unit: str, approx: Any, exact: Any, method: str
) -> dict[str, Any]:
    a, e = finite(approx), finite(exact)
    return {
        "mode": mode,
        "quantity": quantity,
        "unit": unit,
        "approximation": a,
        "exact": e,
        "difference_percent": _pct(a, e),
        "method": method,
    }


def _second_order(pair: list[float] | None) -> tuple[float | None, float | None]:
    """ω_n, ζ of a complex pair given as [re, im]
    (:func:`symflight.analysis.modes.second_order`)."""
    if pair is None or pair[1] == 0.0:
        return None, None
    figures = second_order([complex(pair[0], pair[1]), complex(pair[0], -pair[1])])
    return figures["wn"], figures["zeta"]


def approximation_section(
    op: OperatingPoint, lin: LinearModel, mode_list: tuple[Mode, ...]
) -> dict[str, Any]:
    """The approximations beside the exact modes, with the reasons they differ."""
    ap = approximations(op)
    if not {"short_period", "phugoid_height"} <= set(ap):
        return {"rows": []}
    sp, ph = ap["short_period"], ap["phugoid_height"]
    out = op.outputs
    exact = {name: find_mode(mode_list, name) for name in ("short_period", "phugoid", "height")}
    n_V, n_rho = out["n_V"], out["n_rho"]
    factor = 2.0 * n_rho - n_V
    result = {
        "rows": _short_period_rows(sp, exact["short_period"]) + _phugoid_rows(ph, exact),
        "short_period": {
            **sp,
            "note": SHORT_PERIOD_NOTE,
            "reasons": _short_period_reasons(op, sp, exact),
        },
        "divergent": _divergent(ap, mode_list),
        "phugoid_height": {**ph, "note": PHUGOID_NOTE},
        "phugoid_reasons": _phugoid_reasons(op, lin, exact["phugoid"]),
        "engine": {
            "n_V": n_V,
            "n_rho": n_rho,
            "factor": factor,
            "note": ENGINE_NOTE,
            "text": f"This deck: n_V = {n_V:g}, n_ρ = {n_rho:g}, so 2n_ρ − n_V = {factor:g}.",
        },
    }
    if "lateral" in ap:
        result["rows"] += _lateral_rows(ap["lateral"], mode_list)
        result["lateral"] = ap["lateral"]
    return result


def _lateral_rows(la: dict[str, Any], mode_list: tuple[Mode, ...]) -> list[dict[str, Any]]:
    """Dutch roll ω_n, ζ; roll and spiral roots: approximation beside the exact mode."""
    dr, roll, spiral = (find_mode(mode_list, n) for n in ("dutch_roll", "roll", "spiral"))

    def root(mode: Mode | None) -> float | None:
        return mode.eigenvalues[0].real if mode else None

    return [
        _row("dutch_roll", "omega_n", "rad/s", la["wn"], dr and dr.wn, "2×2 (β, r)"),
        _row("dutch_roll", "zeta", "-", la["zeta"], dr and dr.zeta, "2×2 (β, r)"),
        _row("roll", "lambda", "1/s", la["roll"], root(roll), "λ_R = L_p"),
        _row("spiral", "lambda", "1/s", la["spiral"], root(spiral), "quartic −E/D"),
    ]


def _short_period_rows(sp: dict[str, Any], exact: Mode | None) -> list[dict[str, Any]]:
    """ω_n, ζ and each root beside the exact root of the same mode (:func:`pair_roots`): a
    pair's Re and Im λ, or each real root of an overdamped or split short period."""
    method = "2×2 (q, α)"
    approx = [complex(*z) for z in sp["eigenvalues"]]
    rows = [
        _row("short_period", "omega_n", "rad/s", sp["wn"], exact and exact.wn, method),
        _row("short_period", "zeta", "-", sp["zeta"], exact and exact.zeta, method),
    ]
    if exact is None or exact.oscillatory:
        e = exact.eigenvalues[0] if exact else None
        j = int(pair_roots([e], approx)[0]) if e is not None else -1  # (into approx)
        a = approx[j] if j >= 0 else approx[0]
        rows += [
            _row("short_period", "Re lambda", "1/s", a.real, e and e.real, method),
            _row("short_period", "Im lambda", "rad/s", abs(a.imag), e and abs(e.imag), method),
        ]
        return rows
    for i, j in enumerate(pair_roots(approx, list(exact.eigenvalues)).tolist()):
        quantity = "lambda" if approx[i].imag == 0.0 else "Re lambda"
        exact_root = exact.eigenvalues[j].real if j >= 0 else None
        rows.append(_row("short_period", quantity, "1/s", approx[i].real, exact_root, method))
    return rows


def _divergent(ap: dict[str, Any], mode_list: tuple[Mode, ...]) -> list[str]:
    """Sentences naming each exact root that diverges, beside its approximation."""
    titles = {"short_period": "short period", "phugoid": "phugoid", "height": "height mode"}
    approx = {
        "short_period": ([complex(*z) for z in ap["short_period"]["eigenvalues"]], "2×2 (q, α)"),
        "phugoid": ([complex(*z) for z in ap["phugoid_height"]["eigenvalues"][:2]], "3×3"),
        "height": ([complex(*z) for z in ap["phugoid_height"]["eigenvalues"][2:]], "3×3"),
    }
    la = ap.get("lateral")
    if la:
        titles.update(roll="roll subsidence", spiral="spiral")
        approx["roll"] = ([complex(la["roll"])], "λ_R = L_p")
        approx["spiral"] = ([complex(la["spiral"])], "quartic −E/D")
    notes = []
    for name, (roots, method) in approx.items():
        mode = find_mode(mode_list, name)
        if mode is not None and all(math.isfinite(abs(z)) for z in roots):
            note = divergence_note(titles[name], roots, mode.eigenvalues, method)
            notes += [note] if note else []
    return notes


def _phugoid_rows(ph: dict[str, Any], exact: dict[str, Mode | None]) -> list[dict[str, Any]]:
    exact_ph, exact_h = exact["phugoid"], exact["height"]
    e_ph = exact_ph.eigenvalues[0] if exact_ph else None
    pair = ph["eigenvalues"][0] if ph["eigenvalues"][0][1] != 0.0 else None
    wn3, zeta3 = _second_order(pair)
    three = "3×3 (V/V_E, H, γ)"
    e_h = exact_h.eigenvalues[0].real if exact_h else None
    real3 = [e for e in ph["eigenvalues"] if e[1] == 0.0]
    wn_x, zeta_x = (exact_ph and exact_ph.wn), (exact_ph and exact_ph.zeta)
    return [
        _row("phugoid", "omega_n", "rad/s", wn3, wn_x, three),
        _row("phugoid", "omega_n", "rad/s", ph["wn"], wn_x, "closed form √(g(2g/V_E² − ρ_H))"),
        _row("phugoid", "zeta", "-", zeta3, zeta_x, three),
        _row("phugoid", "zeta", "-", ph["zeta"], zeta_x, "closed form −σ/ω_n"),
        _row("phugoid", "Re lambda", "1/s", pair and pair[0], e_ph and e_ph.real, three),
        _row(
            "phugoid",
            "Re lambda",
            "1/s",
            ph["sigma"],
            e_ph and e_ph.real,
            "closed form σ = (U_V − s₁)/2",
        ),
        _row("height", "lambda", "1/s", real3[0][0] if real3 else None, e_h, three),
        _row(
            "height",
            "lambda",
            "1/s",
            ph["s1"],
            e_h,
            "closed form s₁ = gρ_H(2n_ρ − n_V)/(V_E E(2g/V_E² − ρ_H))",
        ),
    ]


def _short_period_reasons(
    op: OperatingPoint, sp: dict[str, Any], exact: dict[str, Mode | None]
) -> list[str]:
    """Why the short period differs: what this deck has that the 2x2 model neglects."""
    out, st, p = op.outputs, op.states, op.model.param
    exact_sp, exact_ph = exact["short_period"], exact["phugoid"]
    reasons: list[str] = []
    qS = out["qbar"] * p("geometry.S")
    Iyy = p("mass.Iyy")
    cm_ad, cl_ad = out["Cm_alphadot"], out["CL_alphadot"]
    if cm_ad != 0.0 and sp["wn"] and math.isfinite(sp["wn"]):
        m_ad = qS * p("geometry.c") * cm_ad * out["rate_scale"]
        zeta_with = (sp["c1"] - m_ad / Iyy) / (2.0 * sp["wn"])
        reasons.append(
            f"C_mα̇ = {cm_ad:g}: its pitch damping −m_α̇/I_yy = "
            f"{-m_ad / Iyy:.4g} 1/s is missing from the 2×2 model's 2ζω_n = "
            f"{sp['c1']:.4g} 1/s; adding it gives ζ ≈ {zeta_with:.4g}"
            + (f" (exact {exact_sp.zeta:.4g})." if exact_sp and exact_sp.zeta is not None else ".")
        )
    if cl_ad != 0.0:
        reasons.append(f"C_Lα̇ = {cl_ad:g} is neglected by the 2×2 model.")
    if out["M_F"] != 0.0:
        reasons.append(
            f"M_F = {out['M_F'] / 1e3:.4g} kN m at the trim{_thrust_arm(op)}: the trimmed "
            "aerodynamic moment M_A = −M_F is not zero, so the pitching moment changes with "
            "speed (∂M_A/∂V = 2M_A/V), a coupling with the phugoid that the 2×2 model "
            "(V constant, M_F = 0) ignores."
        )
    gamma = st["gamma"] if "gamma" in st else out.get("gamma", 0.0)  # (a 6-DOF output)
    if abs(gamma) > 1e-12:
        reasons.append(
            f"γ = {math.degrees(gamma):.3g}°: the 2×2 model assumes a small "
            "flight-path angle (gravity terms dropped)."
        )
    if exact_ph and exact_sp and exact_ph.wn and exact_sp.wn:
        ratio = exact_ph.wn / exact_sp.wn
        reasons.append(
            f"Frequency separation ω_p/ω_sp = {ratio:.3g}: "
            + (
                "the modes are well apart, so holding V constant is sound."
                if ratio < 0.1
                else "the modes are close, so holding V constant is questionable."
            )
        )
    if exact_sp and any(e.real > 0.0 for e in exact_sp.eigenvalues):
        reasons.append(
            "The exact short period has a divergent root: the 2×2 model's roots are to be "
            "read beside the exact root of the same mode (each row pairs the nearest), "
            "not as a prediction of its stability."
        )
    if not reasons:
        reasons.append(
            "This deck meets the 2×2 model's assumptions; the differences are the "
            "residual coupling with the phugoid."
        )
    return reasons


def _thrust_arm(op: OperatingPoint) -> str:
    """`` (z_F = 2 m, x_F = 0.5 m)`` where the deck places the thrust line by those keys."""
    names = op.model.param_names
    if "propulsion.z_F" not in names or "propulsion.x_F" not in names:
        return ""
    p = op.model.param
    return f" (z_F = {p('propulsion.z_F'):g} m, x_F = {p('propulsion.x_F'):g} m)"


def _phugoid_reasons(op: OperatingPoint, lin: LinearModel, exact_ph: Mode | None) -> list[str]:
    out, V = op.outputs, role_value(op, "airspeed")
    reasons: list[str] = []
    if exact_ph is not None:
        shape = mode_shape_scaled(exact_ph, lin.state_names, lin.state_units, V)
        comp = shape["components"]
        if {"alpha", "V", "gamma"} <= set(comp) and comp["gamma"]["magnitude"] > 0:
            a_over_g = comp["alpha"]["magnitude"] / comp["gamma"]["magnitude"]
            lift_alpha = out["CL_alpha"] * comp["alpha"]["magnitude"] / out["CL"]
            lift_speed = 2.0 * comp["V"]["magnitude"]
            reasons.append(
                f"In the exact phugoid α is not constant (the elevator is fixed, not α): "
                f"the mode shape gives |α|/|γ| = {a_over_g:.3g}, so the lift change "
                f"C_Lα·Δα/C_L is {lift_alpha / lift_speed:.3g} times the speed term 2ΔV/V_E "
                f"(the pitch damping C_mq = {out['Cm_q']:g}, C_Lq = {out['CL_q']:g} and "
                "the speed–moment coupling set α in the mode); the 3×3 model takes it as 0."
            )
    g = op.model.param("environment.gravity")
    reasons.append(
        f"E = L/D = {out['L_over_D']:.4g} and ρ_H = {out['rho_H']:.4g} 1/m at the trim; the "
        f"density gradient adds −ρ_H/(2g/V_E²) = {-out['rho_H'] / (2 * g / V**2):.3g} "
        "(relative) to the stiffness term of ω_n² = g(2g/V_E² − ρ_H)."
    )
    return reasons


def _pct(approx: float | None, exact: float | None) -> float | None:
    if approx is None or exact is None:
        return None
    if not (math.isfinite(approx) and math.isfinite(exact)) or exact == 0.0:
        return None
    return 100.0 * (approx - exact) / abs(exact)
