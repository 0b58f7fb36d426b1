"""The columns of a study's results table: names, SI units, descriptions.

One row per point.  The columns depend only on the plan (the deck's model, the
inputs that vary, the ``outputs`` groups, ``states`` and ``inputs``), so plots are
checked against them before anything is computed.
"""

from __future__ import annotations

from typing import Any

from ..eom import get as get_eom

__all__ = [
    "column_units",
    "families_for",
    "OUTPUT_UNITS",
    "MODE_FIGURES",
    "describe",
]

#: units of the model's named outputs (see ``eom.longitudinal.equations``)
OUTPUT_UNITS: dict[str, str] = {
    "rho": "kg/m^3", "rho_H": "1/m", "a": "m/s", "Mach": "-", "qbar": "Pa", "CL": "-",
    "CD": "-", "Cm": "-", "T": "N", "L": "N", "D": "N", "M_A": "N m", "M_F": "N m",
    "alphadot": "rad/s", "theta": "rad", "n_alpha": "g/rad", "L_over_D": "-",
    "rate_scale": "s",
}

#: mode figure -> unit (NaN in the table where :class:`~symflight.Mode` has None)
MODE_FIGURES: dict[str, str] = {
    "wn": "rad/s", "zeta": "-", "period": "s", "settling_time": "s", "time_to_half": "s",
    "time_to_double": "s",
}

_APPROX = {
    "approx.short_period.wn": "rad/s",
    "approx.short_period.zeta": "-",
    "approx.phugoid.wn": "rad/s",
    "approx.phugoid.zeta": "-",
    "approx.phugoid.sigma": "1/s",
    "approx.height.eigenvalue": "1/s",
}

_FQ = {
    "fq.short_period_damping": "Level",
    "fq.short_period_frequency": "Level",
    "fq.phugoid_damping": "Level",
    "fq.level": "Level",
    "fq.CAP": "1/(g s^2)",
}

_WORDS = {
    "V": "true airspeed $V$", "H": "altitude $H$", "gamma": r"flight-path angle $\gamma$",
    "alpha": r"angle of attack $\alpha$", "throttle": "throttle", "elevator": "elevator",
    "wn": r"$\omega_n$", "zeta": r"$\zeta$", "period": "period", "settling_time": "settling time",
    "time_to_half": "time to half", "time_to_double": "time to double",
    "eigenvalue": "root $s_1$", "sigma": r"$\sigma$", "re1": r"Re $\lambda$",
    "im1": r"Im $\lambda$", "short_period": "short-period", "phugoid": "phugoid",
    "height": "height-mode", "Mach": "Mach number", "qbar": "dynamic pressure",
    "L_over_D": "L/D", "T": "thrust", "n_alpha": r"$n/\alpha$", "CL": "$C_L$", "CD": "$C_D$",
}


def families_for(model_name: str, states: tuple[str, ...]
                 ) -> dict[str, tuple[tuple[str, ...], int]]:
    """The mode families that can be labelled with these states (those with a state in them)."""
    families = get_eom(model_name).MODE_FAMILIES
    return {f: (s, cap) for f, (s, cap) in families.items() if any(x in states for x in s)}


def _rate_unit(num: str, den: str) -> str:
    if num == den:
        return "1/s"
    if den == "-":
        return f"{num}/s"
    return f"{num}/({den} s)" if num != "-" else f"1/({den} s)"


def column_units(plan: Any, output_names: tuple[str, ...] | None = None) -> dict[str, str]:
    """``{column: SI unit}`` of the results table, in table order."""
    from ..model import build_model

    module = get_eom(plan.deck.spec.model)
    if output_names is None:
        output_names = build_model(plan.deck).output_names
    states = dict((s[0], s[1]) for s in module.STATES)
    controls = dict((c[0], c[1]) for c in module.CONTROLS)
    units: dict[str, str] = {"point": "-"}
    for name in module.CONDITION:
        units[name] = plan.input_units[name]
    for name in plan.param_inputs:
        units[name] = plan.input_units[name]
    if plan.cases:
        units["case"] = "-"
    if plan.sample_names:
        units["sample"] = "-"
    units.update({"status": "-", "reason": "-", "method": "-", "residual": "-"})
    for name in module.TRIM_UNKNOWNS:
        units[name] = states.get(name) or controls[name]
    for name in module.TRIM_UNKNOWNS:
        units[f"needs.{name}"] = states.get(name) or controls[name]
    if "trim" in plan.outputs:
        for name in output_names:
            units[name] = OUTPUT_UNITS.get(name, "")
    if "linear" in plan.outputs:
        for r in plan.states:
            for c in plan.states:
                units[f"A.{r}.{c}"] = _rate_unit(states[r], states[c])
        for r in plan.states:
            for c in plan.inputs:
                units[f"B.{r}.{c}"] = _rate_unit(states[r], controls[c])
    if "modes" in plan.outputs:
        for k in range(1, len(plan.states) + 1):
            units[f"eig{k}.re"] = "1/s"
            units[f"eig{k}.im"] = "1/s"
        for fam, (_, cap) in families_for(plan.deck.spec.model, plan.states).items():
            if cap == 1:
                units[f"{fam}.eigenvalue"] = "1/s"
            else:
                for j in range(1, cap + 1):
                    units[f"{fam}.re{j}"] = "1/s"
                    units[f"{fam}.im{j}"] = "1/s"
            for fig, unit in MODE_FIGURES.items():
                units[f"{fam}.{fig}"] = unit
            units[f"{fam}.stable"] = "-"
            units[f"{fam}.oscillatory"] = "-"
        units["modes.unlabelled"] = "-"
    if "approximations" in plan.outputs:
        units.update(_APPROX)
    if "flying_qualities" in plan.outputs:
        units.update(_FQ)
    return units


def describe(column: str) -> str:
    """Words for an axis label: ``short_period.wn`` -> ``short period ω_n``."""
    parts = column.split(".")
    if parts[0] == "approx" and len(parts) == 3:
        return f"{_WORDS.get(parts[1], parts[1])} {_WORDS.get(parts[2], parts[2])} (approx.)"
    if len(parts) == 2 and parts[0] in _WORDS and parts[1] in _WORDS:
        return f"{_WORDS[parts[0]]} {_WORDS[parts[1]]}"
    if parts[0] == "fq" and len(parts) == 2:
        return "MIL-F-8785C " + ("Level" if parts[1] == "level" else
                                 parts[1].replace("_", " ") + " Level")
    return _WORDS.get(column, column)
