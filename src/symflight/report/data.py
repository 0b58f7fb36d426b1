"""The numbers of a stability report, built only from the core's objects.

One source: every number comes from the core's :class:`~symflight.OperatingPoint`,
:class:`~symflight.LinearModel` and :class:`~symflight.Mode` objects (the same
record as ``symflight linearize --json``), :mod:`symflight.approximations`,
:mod:`symflight.flying_qualities` and :mod:`symflight.simulate`.  What is added
here is presentation (degrees, percent, the mode shapes rescaled for reading) and
the comparisons (percentage differences, nonlinear-vs-linear agreement).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import __version__
from ..approximations import ENGINE_NOTE, SHORT_PERIOD_NOTE, approximations
from ..atmosphere import G0
from ..deck import Deck, load_deck
from ..errors import UsageError
from ..flying_qualities import (
    AIRPLANE_CLASSES,
    FLIGHT_PHASE_CATEGORIES,
    LEVEL_NAMES,
    QUANTITY_UNITS,
    WORSE_THAN_LEVEL_3,
    limits_for,
    phugoid_damping,
    short_period_chart,
    short_period_damping,
    short_period_frequency,
    worst_level,
)
from ..linear import LinearModel, linearize
from ..model import build_model
from ..modes import Mode, modes
from ..records import linearization_record
from ..simulate import Simulation, simulate
from ..trim import OperatingPoint, trim
from ..units import QuantityError, parse_quantity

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

#: initial angle-of-attack perturbation of the first time response (degrees)
ALPHA_PERTURBATION_DEG = 1.0
#: initial airspeed perturbation of the second time response, as a fraction of V_E
V_PERTURBATION_FRACTION = 0.04
#: the elevator step is sized for a quasi-steady lift change of this fraction of the trim C_L
ELEVATOR_STEP_LIFT_FRACTION = 0.05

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


def _parse_condition(op_model: Any, condition: Mapping[str, Any]) -> dict[str, float]:
    module = op_model.module
    out: dict[str, float] = {}
    for name, value in condition.items():
        if name not in module.CONDITION:
            raise UsageError(
                "condition", f"unknown condition {name!r}; expected one of {list(module.CONDITION)}"
            )
        try:
            out[name] = parse_quantity(value, module.CONDITION_UNITS[name])
        except QuantityError as exc:
            raise UsageError(f"condition {name}", str(exc)) from None
    return out


# ----------------------------------------------------------------- sections
def _trim_summary(op: OperatingPoint) -> dict[str, Any]:
    s, c, o = op.states, op.controls, op.outputs
    return {
        "V": s["V"],
        "H": s["H"],
        "gamma_deg": math.degrees(s["gamma"]),
        "Mach": o["Mach"],
        "qbar": o["qbar"],
        "rho": o["rho"],
        "alpha_deg": math.degrees(s["alpha"]),
        "theta_deg": math.degrees(o["theta"]),
        "elevator_deg": math.degrees(c["elevator"]),
        "throttle_percent": 100.0 * c["throttle"],
        "thrust": o["T"],
        "CL": o["CL"],
        "CD": o["CD"],
        "L_over_D": o["L_over_D"],
        "n_alpha": o["n_alpha"],
        "residual": op.residual,
        "converged": op.converged,
        "status": op.status,
        "iterations": op.iterations,
    }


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


_GREEK = {"alpha": "α", "gamma": "γ", "theta": "θ", "q": "q", "V": "V", "H": "H"}


def _scaled_label(name: str, unit: str) -> str:
    g = _GREEK.get(name, name)
    return {"m/s": f"Δ{g}/V_E", "rad/s": f"{g}/|λ|", "m": f"Δ{g}·|λ|/V_E"}.get(unit, g)


def mode_shape_scaled(
    mode: Mode, state_names: tuple[str, ...], state_units: tuple[str, ...], V_E: float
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
            "label": _scaled_label(name, unit),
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
    """ω_n, ζ of a complex pair given as [re, im]; (None, None) if real."""
    if pair is None or pair[1] == 0.0:
        return None, None
    wn = math.hypot(pair[0], pair[1])
    return wn, -pair[0] / wn


def _approximations(
    op: OperatingPoint, lin: LinearModel, mode_list: tuple[Mode, ...]
) -> dict[str, Any]:
    ap = approximations(op)
    sp, ph = ap["short_period"], ap["phugoid_height"]
    model, out, st = op.model, op.outputs, op.states
    p = model.param
    rows: list[dict[str, Any]] = []

    exact_sp = _mode(mode_list, "short_period")
    sp_eig = sp["eigenvalues"][0]
    e_sp = exact_sp.eigenvalues[0] if exact_sp else None
    rows += [
        _row("short_period", "omega_n", "rad/s", sp["wn"], exact_sp and exact_sp.wn, "2×2 (q, α)"),
        _row("short_period", "zeta", "-", sp["zeta"], exact_sp and exact_sp.zeta, "2×2 (q, α)"),
        _row("short_period", "Re lambda", "1/s", sp_eig[0], e_sp and e_sp.real, "2×2 (q, α)"),
        _row("short_period", "Im lambda", "rad/s", sp_eig[1], e_sp and abs(e_sp.imag),
             "2×2 (q, α)"),
    ]

    exact_ph = _mode(mode_list, "phugoid")
    e_ph = exact_ph.eigenvalues[0] if exact_ph else None
    pair = ph["eigenvalues"][0] if ph["eigenvalues"][0][1] != 0.0 else None
    wn3, zeta3 = _second_order(pair)
    rows += [
        _row("phugoid", "omega_n", "rad/s", wn3, exact_ph and exact_ph.wn, "3×3 (V/V_E, H, γ)"),
        _row("phugoid", "omega_n", "rad/s", ph["wn"], exact_ph and exact_ph.wn,
             "closed form √(g(2g/V_E² − ρ_H))"),
        _row("phugoid", "zeta", "-", zeta3, exact_ph and exact_ph.zeta, "3×3 (V/V_E, H, γ)"),
        _row("phugoid", "zeta", "-", ph["zeta"], exact_ph and exact_ph.zeta,
             "closed form −σ/ω_n"),
        _row("phugoid", "Re lambda", "1/s", pair and pair[0], e_ph and e_ph.real,
             "3×3 (V/V_E, H, γ)"),
        _row("phugoid", "Re lambda", "1/s", ph["sigma"], e_ph and e_ph.real,
             "closed form σ = (U_V − s₁)/2"),
    ]
    exact_h = _mode(mode_list, "height")
    e_h = exact_h.eigenvalues[0].real if exact_h else None
    real3 = [e for e in ph["eigenvalues"] if e[1] == 0.0]
    rows += [
        _row("height", "lambda", "1/s", real3[0][0] if real3 else None, e_h,
             "3×3 (V/V_E, H, γ)"),
        _row("height", "lambda", "1/s", ph["s1"], e_h,
             "closed form s₁ = gρ_H(2n_ρ − n_V)/(V_E E(2g/V_E² − ρ_H))"),
    ]

    # why the short period differs: what this deck has that the 2x2 model neglects
    reasons: list[str] = []
    qS = out["qbar"] * p("geometry.S")
    Iyy, V = p("mass.Iyy"), st["V"]
    cm_ad, cl_ad = p("aero.Cm.alphadot"), p("aero.CL.alphadot")
    if cm_ad != 0.0 and sp["wn"] and math.isfinite(sp["wn"]):
        m_ad = qS * p("geometry.c") * cm_ad * out["rate_scale"]
        zeta_with = (sp["c1"] - m_ad / Iyy) / (2.0 * sp["wn"])
        reasons.append(
            f"C_mα̇ = {cm_ad:g}: its pitch damping −m_α̇/I_yy = "
            f"{-m_ad / Iyy:.4g} 1/s is missing from the 2×2 model's 2ζω_n = "
            f"{sp['c1']:.4g} 1/s; adding it gives ζ ≈ {zeta_with:.4g}"
            + (f" (exact {exact_sp.zeta:.4g})." if exact_sp and exact_sp.zeta is not None
               else ".")
        )
    if cl_ad != 0.0:
        reasons.append(f"C_Lα̇ = {cl_ad:g} is neglected by the 2×2 model.")
    if out["M_F"] != 0.0:
        reasons.append(
            f"M_F = {out['M_F'] / 1e3:.4g} kN m at the trim (z_F = {p('propulsion.z_F'):g} m, "
            f"x_F = {p('propulsion.x_F'):g} m): the trimmed aerodynamic moment M_A = −M_F is not "
            "zero, so the pitching moment changes with speed (∂M_A/∂V = 2M_A/V), a coupling "
            "with the phugoid that the 2×2 model (V constant, M_F = 0) ignores."
        )
    if abs(st["gamma"]) > 1e-12:
        reasons.append(
            f"γ = {math.degrees(st['gamma']):.3g}°: the 2×2 model assumes a small "
            "flight-path angle (gravity terms dropped)."
        )
    if exact_ph and exact_sp and exact_ph.wn and exact_sp.wn:
        ratio = exact_ph.wn / exact_sp.wn
        reasons.append(
            f"Frequency separation ω_p/ω_sp = {ratio:.3g}: "
            + ("the modes are well apart, so holding V constant is sound."
               if ratio < 0.1 else "the modes are close, so holding V constant is questionable.")
        )
    if not reasons:
        reasons.append("This deck meets the 2×2 model's assumptions; the differences are the "
                       "residual coupling with the phugoid.")

    ph_reasons: list[str] = []
    if exact_ph is not None:
        shape = mode_shape_scaled(exact_ph, lin.state_names, lin.state_units, V)
        comp = shape["components"]
        if {"alpha", "V", "gamma"} <= set(comp) and comp["gamma"]["magnitude"] > 0:
            a_over_g = comp["alpha"]["magnitude"] / comp["gamma"]["magnitude"]
            lift_alpha = p("aero.CL.alpha") * comp["alpha"]["magnitude"] / out["CL"]
            lift_speed = 2.0 * comp["V"]["magnitude"]
            ph_reasons.append(
                f"In the exact phugoid α is not constant (the elevator is fixed, not α): "
                f"the mode shape gives |α|/|γ| = {a_over_g:.3g}, so the lift change "
                f"C_Lα·Δα/C_L is {lift_alpha / lift_speed:.3g} times the speed term 2ΔV/V_E "
                f"(the pitch damping C_mq = {p('aero.Cm.q'):g}, C_Lq = {p('aero.CL.q'):g} and "
                "the speed–moment coupling set α in the mode); the 3×3 model takes it as 0."
            )
    ph_reasons.append(
        f"E = L/D = {out['L_over_D']:.4g} and ρ_H = {out['rho_H']:.4g} 1/m at the trim; the "
        f"density gradient adds −ρ_H/(2g/V_E²) = {-out['rho_H'] / (2 * G0 / V**2):.3g} "
        "(relative) to the stiffness term of ω_n² = g(2g/V_E² − ρ_H)."
    )

    n_V, n_rho = p("propulsion.n_V"), p("propulsion.n_rho")
    factor = 2.0 * n_rho - n_V
    return {
        "rows": rows,
        "short_period": {**sp, "note": SHORT_PERIOD_NOTE, "reasons": reasons},
        "phugoid_height": {**ph, "note": PHUGOID_NOTE},
        "phugoid_reasons": ph_reasons,
        "engine": {
            "n_V": n_V,
            "n_rho": n_rho,
            "factor": factor,
            "note": ENGINE_NOTE,
            "text": f"This deck: n_V = {n_V:g}, n_ρ = {n_rho:g}, so 2n_ρ − n_V = {factor:g}.",
        },
    }


def flying_qualities_section(
    short_period: Mode | None,
    phugoid: Mode | None,
    n_alpha: float,
    airplane_class: str,
    category: str,
) -> dict[str, Any]:
    """MIL-F-8785C verdicts from the modes' ω_n, ζ and the trim's n/α.

    The short period is judged on its ``Mode.zeta`` and ``Mode.wn`` (3.2.2.1.1,
    3.2.2.1.2), the phugoid on its ``Mode.zeta`` and ``Mode.wn`` (3.2.1.2), with
    :mod:`symflight.flying_qualities`.  A criterion whose mode is missing or has no
    ω_n gets ``level: None`` and a ``reason``.
    """
    verdicts: list[dict[str, Any]] = []
    assessed = []

    def add(criterion: str, paragraph: str, fn: Any, *args: Any) -> None:
        try:
            v = fn(*args)
        except (ValueError, TypeError) as exc:
            verdicts.append({"criterion": criterion, "paragraph": paragraph, "level": None,
                             "level_name": "not assessed", "reason": str(exc)})
            return
        assessed.append(v)
        verdicts.append(v.to_dict())

    sp_zeta = short_period.zeta if short_period else None
    sp_wn = short_period.wn if short_period else None
    ph_zeta = phugoid.zeta if phugoid else None
    ph_wn = phugoid.wn if phugoid else None
    add("short_period_damping", "3.2.2.1.2", short_period_damping, sp_zeta, category)
    add("short_period_frequency", "3.2.2.1.1", short_period_frequency, sp_wn, n_alpha, category,
        airplane_class)
    add("phugoid_damping", "3.2.1.2", phugoid_damping, ph_zeta, ph_wn)
    worst = worst_level(assessed) if assessed else None
    warnings = []
    for label, mode in (("short period", short_period), ("phugoid", phugoid)):
        if mode is None:
            warnings.append(f"No mode is labelled {label}; its criteria are not assessed.")
        elif not mode.oscillatory and not mode.stable:
            # an aperiodic divergence (e.g. C_m_alpha > 0): no Level of 3.2.2.1 or 3.2.1.2 admits it
            roots = ", ".join(f"{e.real:.4g}" for e in mode.eigenvalues)
            warnings.append(
                f"The {label} is not oscillatory and diverges (real roots λ = {roots} 1/s, "
                f"time to double {mode.time_to_double:.3g} s): worse than Level 3."
            )
            worst = WORSE_THAN_LEVEL_3
        elif len(mode.eigenvalues) == 1:
            lam = mode.eigenvalues[0].real
            warnings.append(
                f"The {label} is a single real root (λ = {lam:.4g} 1/s), judged with "
                f"ω_n = |λ| and ζ = {mode.zeta:g} (the convention for one real root): the "
                "mode has split or diverges; read its verdict with the pole map."
            )
    limits = [
        {
            "criterion": row.criterion,
            "quantity": row.quantity,
            "unit": QUANTITY_UNITS.get(row.quantity, ""),
            "level": row.level,
            "minimum": row.minimum,
            "maximum": row.maximum,
            "paragraph": row.paragraph,
            "source": row.source,
        }
        for criterion in ("short_period_damping", "short_period_frequency", "phugoid_damping")
        for row in limits_for(criterion, category=category, airplane_class=airplane_class)
    ]
    return {
        "specification": "MIL-F-8785C (5 November 1980)",
        "airplane_class": airplane_class,
        "category": category,
        "inputs": {
            "zeta_sp": _f(sp_zeta),
            "omega_sp": _f(sp_wn),
            "n_alpha": _f(n_alpha),
            "CAP": _f(sp_wn**2 / n_alpha) if sp_wn and n_alpha else None,
            "zeta_p": _f(ph_zeta),
            "omega_p": _f(ph_wn),
        },
        "n_alpha_note": N_ALPHA_NOTE,
        "verdicts": verdicts,
        "worst_level": worst,
        "worst_level_name": LEVEL_NAMES[worst] if worst else "not assessed",
        "warnings": warnings,
        "limits": limits,
    }


def _chart(fq: dict[str, Any]) -> dict[str, Any]:
    n_a, w = fq["inputs"]["n_alpha"], fq["inputs"]["omega_sp"]
    x_range = (min(1.0, n_a / 2.0) if n_a else 1.0, max(100.0, 2.0 * n_a) if n_a else 100.0)
    w_range = (min(0.1, w / 2.0) if w else 0.1, max(100.0, 2.0 * w) if w else 100.0)
    chart = short_period_chart(fq["category"], fq["airplane_class"], n_alpha_range=x_range,
                               omega_range=w_range)
    return chart.to_dict()


def _elevator_step(op: OperatingPoint, lin: LinearModel) -> float | None:
    """Elevator step (rad) for a quasi-steady lift change of ELEVATOR_STEP_LIFT_FRACTION · C_L.

    The α it needs, Δα = fraction · C_L / C_Lα, is turned into elevator with the
    quasi-steady gain of the (q, α) block of the core's A and B (nose up: Δα > 0),
    then rounded to two significant digits in degrees.
    """
    names = lin.state_names
    if not {"q", "alpha"} <= set(names) or "elevator" not in lin.input_names:
        return None
    idx = [names.index("q"), names.index("alpha")]
    A_sp = lin.A[np.ix_(idx, idx)]
    b = lin.B[idx, lin.input_names.index("elevator")]
    try:
        gain = -np.linalg.solve(A_sp, b)[1]  # Δα_ss per radian of elevator
    except np.linalg.LinAlgError:
        return None
    cl_alpha = op.model.param("aero.CL.alpha")
    target = ELEVATOR_STEP_LIFT_FRACTION * abs(op.outputs["CL"]) / cl_alpha if cl_alpha else 0.0
    target = max(target, math.radians(0.05))
    if gain == 0.0 or not math.isfinite(gain):
        return None
    step_deg = math.degrees(target / gain)
    return math.radians(float(f"{step_deg:.2g}"))


def _simulations(op: OperatingPoint, lin: LinearModel, mode_list: tuple[Mode, ...]
                 ) -> dict[str, Simulation]:
    sims: dict[str, Simulation] = {}
    names = lin.state_names
    if "alpha" in names:
        sims["alpha"] = simulate(op, {"alpha": math.radians(ALPHA_PERTURBATION_DEG)}, lin=lin,
                                 mode_list=mode_list)
    if "V" in names:
        dv = float(f"{V_PERTURBATION_FRACTION * op.states['V']:.2g}")
        sims["V"] = simulate(op, {"V": dv}, lin=lin, mode_list=mode_list)
    step = _elevator_step(op, lin)
    if step is not None:
        sims["elevator"] = simulate(op, steps={"elevator": step}, lin=lin, mode_list=mode_list)
    return sims


_SIM_TITLES = {
    "alpha": "Initial angle-of-attack perturbation",
    "V": "Initial airspeed perturbation",
    "elevator": "Elevator step (held, throttle fixed)",
}


# ------------------------------------------------------------------- build
def build_report(
    deck: str | os.PathLike[str] | Deck,
    condition: Mapping[str, Any],
    *,
    airplane_class: str | None = None,
    category: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    responses: bool = True,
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
        Run the three time responses (α and V perturbation, elevator step).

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
    model = build_model(deck_obj)
    op = trim(model, _parse_condition(model, condition))
    lin = linearize(op)
    mode_list = tuple(modes(lin))

    data = linearization_record(lin, list(mode_list), deck_obj.source, dict(deck_obj.overrides))
    V_E = op.states["V"]
    fq = flying_qualities_section(
        _mode(mode_list, "short_period"), _mode(mode_list, "phugoid"), op.outputs["n_alpha"],
        cls, cat,
    )
    fq["class_source"] = "option" if airplane_class else "deck"
    fq["category_source"] = "option" if category else "deck"
    fq["chart"] = _chart(fq)
    sims = _simulations(op, lin, mode_list) if responses else {}
    data.update(
        {
            "report": {"kind": "stability report", "generator": f"symflight {__version__}"},
            "trim_summary": _trim_summary(op),
            "eigenvalue_table": _eigenvalue_table(mode_list),
            "mode_shapes": [
                mode_shape_scaled(m, lin.state_names, lin.state_units, V_E) for m in mode_list
            ],
            "approximations": _approximations(op, lin, mode_list),
            "flying_qualities": fq,
            "simulations": [
                {"name": name, "title": _SIM_TITLES[name], "csv": f"response_{name}.csv",
                 **sim.summary()}
                for name, sim in sims.items()
            ],
            "figures": [],
        }
    )
    return Report(data=data, op=op, lin=lin, modes=mode_list, simulations=sims)


def stability_report(
    deck: str | os.PathLike[str] | Deck,
    condition: Mapping[str, Any],
    *,
    airplane_class: str | None = None,
    category: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    responses: bool = True,
) -> dict[str, Any]:
    """Every number of the stability report for one flight condition, without writing files.

    The dict is what ``symflight report --format json`` writes (there, ``figures``
    also lists the figure files): the ``symflight linearize --json`` record (trim,
    outputs, A, B, eigenvalues, modes) plus ``trim_summary``, ``eigenvalue_table``,
    ``mode_shapes``, ``approximations``, ``flying_qualities`` and ``simulations``.
    See :func:`build_report` for the parameters.

    Examples
    --------
    >>> r = stability_report("aircraft/a310.yaml", {"V": 250, "H": 4000})
    >>> r["flying_qualities"]["worst_level"]
    1
    """
    return build_report(
        deck, condition, airplane_class=airplane_class, category=category,
        overrides=overrides, responses=responses,
    ).data
