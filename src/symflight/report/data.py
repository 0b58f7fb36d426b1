"""The numbers of a stability report, built only from the core's objects.

One source: every number comes from the core's :class:`~symflight.OperatingPoint`,
:class:`~symflight.LinearModel` and :class:`~symflight.Mode` objects (the same
record as ``symflight linearize --json``), :mod:`symflight.physics.eom.approximations`,
:mod:`symflight.criteria.flying_qualities` and :mod:`symflight.analysis.simulate`.  What is added
here is presentation (degrees, percent, the mode shapes rescaled for reading) and
the comparisons (percentage differences, nonlinear-vs-linear agreement).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from symflight import __version__
from symflight.analysis.linear import LinearModel, linearize
from symflight.analysis.modes import Mode, modes, second_order
from symflight.analysis.simulate import Simulation, simulate
from symflight.analysis.trim import OperatingPoint, resolve_condition, trim
from symflight.criteria import (
    AIRPLANE_CLASSES,
    CRITERIA,
    FLIGHT_PHASE_CATEGORIES,
    LEVEL_NAMES,
    WORSE_THAN_LEVEL_3,
    criteria_for,
    dutch_roll_chart,
    limits_table,
    point_values,
    point_verdicts,
    short_period_chart,
)
from symflight.errors import SymflightError, UsageError
from symflight.io.deck import Deck, load_deck
from symflight.io.records import linearization_record
from symflight.physics.eom.approximations import (
    ENGINE_NOTE,
    SHORT_PERIOD_NOTE,
    approximations,
    divergence_note,
    pair_roots,
)
from symflight.physics.eom.longitudinal import (
    ALPHA_PERTURBATION_DEG,
    ELEVATOR_STEP_LIFT_FRACTION,
    V_PERTURBATION_FRACTION,
)
from symflight.physics.model import build_model

__all__ = [
    "Report",
    "build_report",
    "stability_report",
    "normalise_class",
    "normalise_category",
    "flying_qualities_section",
    "mode_shape_scaled",
    "slugify",
    "ALPHA_PERTURBATION_DEG",
    "V_PERTURBATION_FRACTION",
    "ELEVATOR_STEP_LIFT_FRACTION",
    "N_ALPHA_NOTE",
]


N_ALPHA_NOTE = (
    "n/alpha = qbar S C_L_alpha / W (g/rad) is taken from the deck at the trim "
    "(dynamic pressure of the trim, the deck's C_L_alpha, weight m g)."
)

PHUGOID_NOTE = (
    "The 3×3 phugoid/height model holds C_L and C_D constant (α set by the elevator, "
    "i.e. the short period has settled) and uses E = L/D at the trim; the closed forms "
    "further assume the height root is small beside the phugoid."
)


@dataclass(frozen=True, eq=False)
class Report:
    """A built report: its JSON-ready ``data`` and the core objects it came from.

    Attributes
    ----------
    data : dict
        Every number the report shows (what :func:`stability_report` returns).
    op, lin : OperatingPoint, LinearModel
        The trim and the linear model (the one source of the numbers).
    modes : tuple of Mode
        ``modes(lin)``.
    simulations : dict
        ``{"alpha": Simulation, "V": Simulation, "elevator": Simulation}`` (the
        time series behind the response figures; empty if not asked for).
    """

    data: dict[str, Any]
    op: OperatingPoint
    lin: LinearModel
    modes: tuple[Mode, ...]
    simulations: dict[str, Simulation]


# ------------------------------------------------------------------ helpers
def slugify(name: str) -> str:
    """``"Airbus A310"`` -> ``"airbus-a310"``."""
    out = []
    for ch in name.lower():
        out.append(ch if ch.isascii() and ch.isalnum() else "-")
    slug = "-".join(part for part in "".join(out).split("-") if part)
    return slug or "aircraft"


def _normalise(value: str | None, choices: tuple[str, ...], option: str, what: str) -> str | None:
    if value is None:
        return None
    text = str(value).strip()
    for choice in choices:
        if text.upper() == choice.upper():
            return choice
    raise UsageError(option, f"unknown {what} {text!r}; expected one of: {', '.join(choices)}")


def normalise_class(value: str | None) -> str | None:
    """A MIL-F-8785C airplane class (``iii`` -> ``III``); UsageError if unknown."""
    return _normalise(value, AIRPLANE_CLASSES, "--class", "airplane class")


def normalise_category(value: str | None) -> str | None:
    """A MIL-F-8785C flight-phase category (``b`` -> ``B``); UsageError if unknown."""
    return _normalise(value, FLIGHT_PHASE_CATEGORIES, "--category", "flight-phase category")


def _pct(approx: float | None, exact: float | None) -> float | None:
    if approx is None or exact is None:
        return None
    if not (math.isfinite(approx) and math.isfinite(exact)) or exact == 0.0:
        return None
    return 100.0 * (approx - exact) / abs(exact)


def _f(value: Any) -> float | None:
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def _mode(mode_list: tuple[Mode, ...], name: str) -> Mode | None:
    return next((m for m in mode_list if m.name == name), None)


# ----------------------------------------------------------------- sections
_SUFFIX = {"deg": "_deg", "%": "_percent", "deg/s": "_deg_s"}
#: further names of summary entries (kept for readers of the JSON)
_ALIASES = {"thrust": "T"}


def _trim_summary(op: OperatingPoint) -> dict[str, Any]:
    """Every state, control and output of the trim, in the units people read.

    Keys are the signal's name, with ``_deg``/``_percent``/``_deg_s`` where the model
    declares it is read in degrees or percent (``alpha_deg``, ``throttle_percent``).
    """
    spec = op.model.spec
    values = {**op.states, **op.controls, **op.outputs}
    out: dict[str, Any] = {}
    for signal in (*spec.states, *spec.controls, *spec.outputs):
        suffix = _SUFFIX.get(signal.shown_unit, "")
        out[signal.name + suffix] = (
            signal.shown(values[signal.name]) if suffix else values[signal.name]
        )
    for alias, name in _ALIASES.items():
        if name in values:
            out[alias] = values[name]
    out.update(
        residual=op.residual,
        converged=op.converged,
        status=op.status,
        iterations=op.iterations,
        method=op.method,
    )
    return out


def _eigenvalue_table(mode_list: tuple[Mode, ...]) -> list[dict[str, Any]]:
    rows = []
    for m in mode_list:
        for e in m.eigenvalues:
            rows.append(
                {
                    "re": float(e.real),
                    "im": float(e.imag),
                    "mode": m.name,
                    "stable": bool(e.real < 0),
                    "oscillatory": bool(m.oscillatory and e.imag != 0.0),
                }
            )
    rows.sort(key=lambda r: (-abs(complex(r["re"], r["im"])), -r["im"]))
    return rows


def _scaled_label(symbol: str, unit: str) -> str:
    g = symbol
    return {"m/s": f"Δ{g}/V_E", "rad/s": f"{g}/|λ|", "m": f"Δ{g}·|λ|/V_E"}.get(unit, g)


def mode_shape_scaled(
    mode: Mode,
    state_names: tuple[str, ...],
    state_units: tuple[str, ...],
    V_E: float,
    symbols: Mapping[str, str] | None = None,
) -> dict[str, Any]:
    """The core's mode shape rescaled so that every component is an angle-like number.

    Speeds are divided by V_E, rates by |λ| (q/|λ| is the pitch-attitude amplitude a
    pitch rate implies), lengths multiplied by |λ|/V_E (the flight-path angle a
    height change implies); angles stay in radians.  Then the shape is normalised
    to its largest component (magnitude 1, phase 0).  Magnitudes are scaled copies
    of the core's ``Mode.shape`` and phases are the core's phases shifted by the
    reference component's: a change of units, not a second eigen-analysis.
    """
    lam = max(abs(e) for e in mode.eigenvalues)
    lam = lam if lam > 0 else 1.0
    scale = {"m/s": 1.0 / V_E, "rad": 1.0, "rad/s": 1.0 / lam, "m": lam / V_E}
    mags = {}
    for name, unit in zip(state_names, state_units, strict=True):
        mag, _ = mode.shape[name]
        mags[name] = mag * scale.get(unit, 1.0)
    ref = max(mags, key=lambda n: mags[n])
    ref_mag, ref_phase = mags[ref], mode.shape[ref][1]
    components = {}
    for name, unit in zip(state_names, state_units, strict=True):
        phase = math.remainder(mode.shape[name][1] - ref_phase, 2.0 * math.pi)
        components[name] = {
            "label": _scaled_label((symbols or {}).get(name, name), unit),
            "magnitude": mags[name] / ref_mag if ref_mag > 0 else 0.0,
            "phase_deg": math.degrees(phase) if mags[name] > 0 else 0.0,
        }
    return {"mode": mode.name, "reference": ref, "lambda_abs": lam, "components": components}


def _row(
    mode: str, quantity: str, unit: str, approx: Any, exact: Any, method: str
) -> dict[str, Any]:
    a, e = _f(approx), _f(exact)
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


def _approximations(
    op: OperatingPoint, lin: LinearModel, mode_list: tuple[Mode, ...]
) -> dict[str, Any]:
    """The approximations beside the exact modes, with the reasons they differ."""
    ap = approximations(op)
    if not {"short_period", "phugoid_height"} <= set(ap):
        return {"rows": []}
    sp, ph = ap["short_period"], ap["phugoid_height"]
    out = op.outputs
    exact = {name: _mode(mode_list, name) for name in ("short_period", "phugoid", "height")}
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
    dr, roll, spiral = (_mode(mode_list, n) for n in ("dutch_roll", "roll", "spiral"))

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
        mode = _mode(mode_list, name)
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
    out, V = op.outputs, op.states["V"]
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


def flying_qualities_section(
    short_period: Mode | None,
    phugoid: Mode | None,
    n_alpha: float,
    airplane_class: str,
    category: str,
    criteria: Sequence[str] | None = None,
    *,
    modes: Sequence[Mode] = (),
    outputs: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """MIL-F-8785C verdicts from the modes' ω_n, ζ (|φ/β| …) and the trim's n/α.

    Each criterion (by default those of :data:`~symflight.criteria.flying_qualities.CRITERIA`
    that judge the short period and the phugoid) is judged on the sources it names
    (``short_period.zeta``, ``dutch_roll.phi_beta``, ``n_alpha`` ...) with
    :func:`symflight.criteria.flying_qualities.point_verdicts`; ``modes`` are the other labelled
    modes (the lateral ones of a 6-DOF model).  A criterion whose mode is missing or
    has no ω_n gets ``level: None`` and a ``reason``.
    """
    if criteria is None:
        criteria = criteria_for(("short_period", "phugoid"))
    by_family = {m.name: m for m in (*modes, short_period, phugoid) if m is not None}
    values = point_values(by_family.values(), {**(outputs or {}), "n_alpha": n_alpha})
    verdicts = point_verdicts(criteria, values, category, airplane_class)
    levels = [v["level"] for v in verdicts if v["level"] is not None]
    worst = max(levels) if levels else None
    judged = [CRITERIA[c].family for c in criteria]
    warnings, diverges = _mode_warnings(by_family, dict.fromkeys(judged))
    if diverges:
        worst = WORSE_THAN_LEVEL_3
    sp_zeta = short_period.zeta if short_period else None
    sp_wn = short_period.wn if short_period else None
    return {
        "specification": "MIL-F-8785C (5 November 1980)",
        "airplane_class": airplane_class,
        "category": category,
        "inputs": {
            "zeta_sp": _f(sp_zeta),
            "omega_sp": _f(sp_wn),
            "n_alpha": _f(n_alpha),
            "CAP": _f(sp_wn**2 / n_alpha) if sp_wn and n_alpha else None,
            "zeta_p": _f(phugoid.zeta if phugoid else None),
            "omega_p": _f(phugoid.wn if phugoid else None),
            **_lateral_inputs(by_family, judged),
        },
        "n_alpha_note": N_ALPHA_NOTE,
        "verdicts": verdicts,
        "worst_level": worst,
        "worst_level_name": LEVEL_NAMES[worst] if worst else "not assessed",
        "warnings": warnings,
        "limits": limits_table(criteria, category, airplane_class),
    }


def _lateral_inputs(by_family: Mapping[str, Mode], judged: Sequence[str]) -> dict[str, Any]:
    """ζ_d, ω_d, |φ/β|, τ_R and the spiral's time to double, where the model judges them."""
    out: dict[str, Any] = {}
    dr = by_family.get("dutch_roll")
    if "dutch_roll" in judged:
        out["zeta_d"] = _f(dr.zeta if dr else None)
        out["omega_d"] = _f(dr.wn if dr else None)
        out["phi_beta"] = _f(dr.phi_beta if dr else None)
    roll = by_family.get("roll")
    if "roll" in judged:
        out["tau_R"] = _f(1.0 / roll.wn if roll and roll.wn else None)
    spiral = by_family.get("spiral")
    if "spiral" in judged:
        out["spiral_T2"] = _f(spiral.time_to_double if spiral else None)
    return out


#: families whose verdicts need an oscillation (an aperiodic divergence is worse than Level 3)
_OSCILLATORY = ("short_period", "phugoid", "dutch_roll")
#: families that may be absent without a word (the coupled roll-spiral: usually none)
_OPTIONAL = ("roll_spiral",)


def _mode_warnings(
    by_family: Mapping[str, Mode], families: Mapping[str, None]
) -> tuple[list[str], bool]:
    """Warnings about missing, divergent or split modes; whether one diverges aperiodically."""
    warnings = []
    diverges = False
    coupled = "roll_spiral" in by_family
    for family in families:
        mode = by_family.get(family)
        label = _FAMILY_WORDS.get(family, family.replace("_", " "))
        if mode is None:
            if family not in _OPTIONAL and not (coupled and family in ("roll", "spiral")):
                warnings.append(f"No mode is labelled {label}; its criteria are not assessed.")
        elif family in _OPTIONAL or family not in _OSCILLATORY:
            continue
        elif not mode.oscillatory and not mode.stable:
            # an aperiodic divergence (e.g. C_m_alpha > 0): no Level admits it
            roots = ", ".join(f"{e.real:.4g}" for e in mode.eigenvalues)
            warnings.append(
                f"The {label} is not oscillatory and diverges (real roots λ = {roots} 1/s, "
                f"time to double {mode.time_to_double:.3g} s): worse than Level 3."
            )
            diverges = True
        elif len(mode.eigenvalues) == 1:
            lam = mode.eigenvalues[0].real
            warnings.append(
                f"The {label} is a single real root (λ = {lam:.4g} 1/s), judged with "
                f"ω_n = |λ| and ζ = {mode.zeta:g} (the convention for one real root): the "
                "mode has split or diverges; read its verdict with the pole map."
            )
    return warnings, diverges


_FAMILY_WORDS = {"short_period": "short period", "dutch_roll": "Dutch roll"}


#: deck numbers that are conventions, not design choices (their elasticities say little)
_CONVENTIONS = ("aero.rates.", "propulsion.rho_0", "propulsion.V_0", "environment.")
#: rows per mode and figure in the report's "What moves each mode"
SENSITIVITY_ROWS = 5


def _sensitivities(
    op: OperatingPoint,
    lin: LinearModel,
    mode_list: tuple[Mode, ...],
    verdicts: Sequence[Mapping[str, Any]] = (),
    context: tuple[str, str] | None = None,
) -> dict:
    """Per mode, the deck numbers with the largest elasticities of its ω_n and ζ; per
    assessed verdict, those that move its Level margins most (:func:`_verdict_rows`).

    ``verdicts`` are the report's (``flying_qualities.verdicts``) and ``context`` their
    ``(category, airplane_class)``, so the margins differentiated are those shown.
    """
    from symflight.analysis.sensitivity import sensitivities

    wrt = [n for n in op.model.param_names if not n.startswith(_CONVENTIONS) and ".data[" not in n]
    category, airplane_class = context or (None, None)
    try:
        sens = sensitivities(
            op,
            lin,
            wrt,
            category=category,
            airplane_class=airplane_class,
            mode_list=mode_list,
            outputs=(),
        )
    except SymflightError as exc:
        return {"modes": [], "verdicts": [], "note": str(exc), "verdict_note": ""}
    out = []
    for mode in mode_list:
        if mode.name in sens.repeated or mode.wn is None:
            continue
        figures = ("wn", "zeta") if mode.oscillatory else ("wn",)
        rows = sens.rows([f"{mode.name}.{f}" for f in figures])
        # (a mode no deck number moves, e.g. a fixed engine lag, has no rows to show)
        rows = [r for r in rows if math.isfinite(r["elasticity"]) and r["elasticity"] != 0.0]
        if rows:
            out.append({"mode": mode.name, "rows": rows[: SENSITIVITY_ROWS * 2]})
    return {
        "modes": out,
        "verdicts": _verdict_rows(sens, verdicts),
        "note": "Elasticity (p/y)·∂y/∂p: the per-cent change of the mode's ω_n or ζ per "
        "per-cent change of the deck number, exact (through the trim, implicit function "
        "theorem, and the eigenvalue derivative wᴴ dA v / wᴴ v).",
        "verdict_note": VERDICT_NOTE,
    }


VERDICT_NOTE = (
    "Effect on a Level margin: |p|·∂margin/∂p / |limit|, the change of the margin as a "
    "fraction of the limit's value per unit relative change of the deck number p (+0.5: "
    "raising p by 1 % of |p| adds 0.5 % of the limit to the margin; < 0: lowering p gains "
    "margin); |value| stands in for a limit of 0. A margin's own elasticity would explode "
    "where the margin is near 0. "
    "The margin is the signed distance to the deciding limit (keeping the Level), and for "
    "Level 2 and worse also to the failed limit (regaining the better Level), positive on "
    "the allowed side; exact, through the trim, the modes and the criterion, with the "
    "limit held (valid while the same limit decides)."
)


def _verdict_rows(sens: Any, verdicts: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per assessed verdict and margin, the deck numbers that move that margin most.

    Parameters
    ----------
    sens : Sensitivities
        At the report's point, category and class.
    verdicts : sequence of dict
        The report's verdicts (:meth:`~symflight.criteria.flying_qualities.Verdict.to_dict`).

    Returns
    -------
    list of dict
        ``{"criterion", "margin_of" ("margin" or "failed_margin"), "level_name",
        "limit", "limit_value", "margin", "unit", "scale", "rows"}`` with ``rows`` the
        :data:`SENSITIVITY_ROWS` largest ``|effect|`` first: ``{"of", "wrt", "value"
        (∂margin/∂p), "effect" (|p|·∂margin/∂p / scale), "gain" ("increase" or
        "decrease": the way to move p to gain margin), "unit" (of ∂margin/∂p)}``.
    """
    out = []
    for v in verdicts:
        if v.get("level") is None:
            continue
        for key, prefix in (("margin", ""), ("failed_margin", "failed_")):
            name = f"{v['criterion']}.{key}"
            margin, limit_value = v.get(key), v.get(f"{prefix}limit_value")
            if name not in sens.modes or margin is None or not math.isfinite(margin):
                continue
            value = v["value"] if key == "margin" else v["failed_value"]
            scale = abs(limit_value) or abs(value) or 1.0
            rows = []
            for r in sens.rows([name]):
                effect = r["value"] * abs(sens.values[r["wrt"]]) / scale
                if math.isfinite(effect) and effect != 0.0:
                    gain = "increase" if r["value"] > 0 else "decrease"
                    rows.append({**_without(r, "elasticity"), "effect": effect, "gain": gain})
            rows.sort(key=lambda r: -abs(r["effect"]))
            out.append(
                {
                    "criterion": v["criterion"],
                    "margin_of": key,
                    "level_name": v["level_name"],
                    "limit": v[f"{prefix}limit"],
                    "limit_value": limit_value,
                    "margin": margin,
                    "unit": sens.units.get(name, "-"),
                    "scale": scale,
                    "rows": rows[:SENSITIVITY_ROWS],
                }
            )
    return out


def _without(row: Mapping[str, Any], key: str) -> dict[str, Any]:
    return {k: v for k, v in row.items() if k != key}


def _dutch_roll_chart(fq: dict[str, Any]) -> dict[str, Any]:
    """Table VI's Level boundaries in the (ω_nd, ζ_d) plane, at the aircraft's |φ/β|."""
    w, ratio = fq["inputs"].get("omega_d"), fq["inputs"].get("phi_beta")
    w_range = (min(0.1, w / 2.0) if w else 0.1, max(10.0, 2.0 * w) if w else 10.0)
    chart = dutch_roll_chart(
        fq["category"], fq["airplane_class"], phi_beta=ratio or 0.0, omega_range=w_range
    )
    return chart.to_dict()


def _chart(fq: dict[str, Any]) -> dict[str, Any]:
    n_a, w = fq["inputs"]["n_alpha"], fq["inputs"]["omega_sp"]
    x_range = (min(1.0, n_a / 2.0) if n_a else 1.0, max(100.0, 2.0 * n_a) if n_a else 100.0)
    w_range = (min(0.1, w / 2.0) if w else 0.1, max(100.0, 2.0 * w) if w else 100.0)
    chart = short_period_chart(
        fq["category"], fq["airplane_class"], n_alpha_range=x_range, omega_range=w_range
    )
    return chart.to_dict()


#: seconds of computing a report's time response may take before it is cut there
RESPONSE_BUDGET = 30.0


def _simulations(
    op: OperatingPoint, lin: LinearModel, mode_list: tuple[Mode, ...]
) -> dict[str, Simulation]:
    """The model's declared time responses (those that apply to this linear model)."""
    sims: dict[str, Simulation] = {}
    for response in op.model.spec.responses:
        size = response.size(op, lin)
        if size is not None:
            perturb, steps, *pulses = size  # (a third item: pulses {control: (δ, width)})
            sims[response.name] = simulate(
                op,
                perturb,
                steps,
                lin=lin,
                mode_list=mode_list,
                pulses=pulses[0] if pulses else None,
                budget=RESPONSE_BUDGET,
            )
    return sims


#: unit words that make a deck a US-unit one (its mass and geometry written in them)
_US_WORDS = ("ft", "slug", "lb", "lbf", "lbm", "in", "nmi", "kt", "mi")


def us_units(deck: Deck) -> bool:
    """Whether the deck's mass and geometry are written in US units (``636.94 slug``,
    ``300 ft^2``): its report then shows ft and ft/s beside SI."""
    import re

    words = []
    for section in ("mass", "geometry"):
        for value in dict(deck.tree.get(section) or {}).values():
            if isinstance(value, str):
                words += re.findall(r"[A-Za-z]+", value)
    return any(w in _US_WORDS for w in words)


def response_warnings(op: OperatingPoint, sims: Mapping[str, Simulation]) -> list[str]:
    """One line per response cut where it left the model's validity (report ``warnings``):
    ``Rudder step (held): left the model's validity at t = 34.03 s: alpha < -20 deg …``."""
    titles = _titles(op)
    return [f"{titles.get(n, n)}: {sim.warning}" for n, sim in sims.items() if sim.warning]


def _titles(op: OperatingPoint) -> dict[str, str]:
    return {r.name: r.title for r in op.model.spec.responses}


# ------------------------------------------------------------------- build
def build_report(
    deck: str | os.PathLike[str] | Deck,
    condition: Mapping[str, Any],
    *,
    airplane_class: str | None = None,
    category: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    responses: bool = True,
    model: str | None = None,
) -> Report:
    """Trim, linearize, analyse and (optionally) simulate one flight condition.

    Parameters
    ----------
    deck : path or Deck
        The aircraft deck (a path is loaded with ``overrides``).
    condition : mapping
        ``{"V": 250, "H": 4000}`` (SI) or with units ``{"V": "486 kt", "H": "13000 ft"}``.
    airplane_class, category : str, optional
        MIL-F-8785C class (I, II-L, II-C, III, IV) and category (A, B, C); default
        the deck's ``flying_qualities``.
    overrides : mapping, optional
        Deck overrides ``{"aero.Cm.alphadot": 0}`` (as ``--set``).
    responses : bool
        Run the model's time responses (α and V perturbation, elevator step).
    model : str, optional
        A registered model plug-in to use instead of the deck's ``model``.

    Returns
    -------
    Report
    """
    overrides = dict(overrides or {})
    if isinstance(deck, Deck):
        deck_obj = deck.with_overrides(overrides) if overrides else deck
    else:
        deck_obj = load_deck(deck, overrides)
    cls = normalise_class(airplane_class) or deck_obj.spec.flying_qualities.airplane_class
    cat = normalise_category(category) or deck_obj.spec.flying_qualities.category
    built = build_model(deck_obj, model)
    op = trim(built, resolve_condition(built, condition))
    lin = linearize(op)
    mode_list = tuple(modes(lin))

    data = linearization_record(lin, list(mode_list), deck_obj.source, dict(deck_obj.overrides))
    # data["warnings"]: the report's one list, from the trim's validity (analysis.validity)
    V_E = op.states["V"]
    symbols = {n: built.spec.signal(n).text for n in lin.state_names}
    fq = flying_qualities_section(
        _mode(mode_list, "short_period"),
        _mode(mode_list, "phugoid"),
        op.outputs["n_alpha"],
        cls,
        cat,
        criteria=built.spec.criteria,
        modes=mode_list,
        outputs=op.outputs,
    )
    fq["class_source"] = "option" if airplane_class else "deck"
    fq["category_source"] = "option" if category else "deck"
    fq["chart"] = _chart(fq)
    if "dutch_roll" in built.spec.criteria:
        fq["dutch_roll_chart"] = _dutch_roll_chart(fq)
    sims = _simulations(op, lin, mode_list) if responses else {}
    data.update(
        {
            "report": {"kind": "stability report", "generator": f"symflight {__version__}"},
            "declaration": op.model.spec.record(),
            "trim_summary": _trim_summary(op),
            "eigenvalue_table": _eigenvalue_table(mode_list),
            "mode_shapes": [
                mode_shape_scaled(m, lin.state_names, lin.state_units, V_E, symbols)
                for m in mode_list
            ],
            "approximations": _approximations(op, lin, mode_list),
            "sensitivities": _sensitivities(op, lin, mode_list, fq["verdicts"], (cat, cls)),
            "flying_qualities": fq,
            "simulations": [
                {
                    "name": name,
                    "title": _titles(op)[name],
                    "csv": f"response_{name}.csv",
                    **sim.summary(),
                }
                for name, sim in sims.items()
            ],
            "figures": [],
        }
    )
    data["us_units"] = us_units(deck_obj)
    data.setdefault("warnings", []).extend(response_warnings(op, sims))
    return Report(data=data, op=op, lin=lin, modes=mode_list, simulations=sims)


def stability_report(
    deck: str | os.PathLike[str] | Deck,
    condition: Mapping[str, Any],
    *,
    airplane_class: str | None = None,
    category: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    responses: bool = True,
    model: str | None = None,
) -> dict[str, Any]:
    """Every number of the stability report for one flight condition, without writing files.

    The dict is what ``symflight report --format json`` writes (there, ``figures``
    also lists the figure files): the ``symflight linearize --json`` record (trim,
    outputs, A, B, eigenvalues, modes) plus ``trim_summary``, ``eigenvalue_table``,
    ``mode_shapes``, ``approximations``, ``flying_qualities`` and ``simulations`` (each
    with ``cut``: where it left the model's validity, or None), ``warnings`` (one list of
    lines, for every part of the report to append to: a response cut there, …) and
    ``us_units`` (the deck is written in US units: its tables show them beside SI).
    See :func:`build_report` for the parameters.

    Examples
    --------
    >>> r = stability_report("aircraft/a310.yaml", {"V": 250, "H": 4000})
    >>> r["flying_qualities"]["worst_level"]
    1
    """
    return build_report(
        deck,
        condition,
        airplane_class=airplane_class,
        category=category,
        overrides=overrides,
        responses=responses,
        model=model,
    ).data
