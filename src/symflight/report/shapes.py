"""Small readers of the report's core objects: a model's declared roles, a labelled mode
by name, finite numbers, and the mode shapes rescaled for reading."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from symflight.analysis.modes import Mode
from symflight.analysis.trim import OperatingPoint

__all__ = [
    "role_value",
    "find_mode",
    "finite",
    "mode_shape_scaled",
]


def role_value(op: OperatingPoint, role: str) -> float | None:
    """The trim value of the signal the model declares for ``role`` (``airspeed`` -> the
    state or output ``V``), or None when it declares none
    (:meth:`~symflight.physics.eom.spec.ModelSpec.role`)."""
    name = op.model.spec.role(role)
    if name is None:
        return None
    values = {**op.outputs, **op.states}
    return float(values[name]) if name in values else None


def find_mode(mode_list: Sequence[Mode], name: str) -> Mode | None:
    """The labelled mode called ``name``, or None."""
    return next((m for m in mode_list if m.name == name), None)


def finite(value: Any) -> float | None:
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def _scaled_label(symbol: str, unit: str, by_speed: bool = True) -> str:
    g = symbol
    if not by_speed:  # (a model that declares no airspeed: speeds and lengths as they are)
        return {"m/s": f"Δ{g}", "rad/s": f"{g}/|λ|", "m": f"Δ{g}·|λ|"}.get(unit, g)
    return {"m/s": f"Δ{g}/V_E", "rad/s": f"{g}/|λ|", "m": f"Δ{g}·|λ|/V_E"}.get(unit, g)


def mode_shape_scaled(
    mode: Mode,
    state_names: tuple[str, ...],
    state_units: tuple[str, ...],
    V_E: float | None,
    symbols: Mapping[str, str] | None = None,
) -> dict[str, Any]:
    """The core's mode shape rescaled so that every component is an angle-like number.

    Speeds are divided by V_E, rates by |λ| (q/|λ| is the pitch-attitude amplitude a
    pitch rate implies), lengths multiplied by |λ|/V_E (the flight-path angle a
    height change implies); angles stay in radians.  Then the shape is normalised
    to its largest component (magnitude 1, phase 0).  Magnitudes are scaled copies
    of the core's ``Mode.shape`` and phases are the core's phases shifted by the
    reference component's: a change of units, not a second eigen-analysis.  With
    ``V_E`` None (a model that declares no airspeed role) speeds are left in m/s and
    lengths multiplied by |λ| (in m/s).
    """
    lam = max(abs(e) for e in mode.eigenvalues)
    lam = lam if lam > 0 else 1.0
    speed = 1.0 if V_E is None else V_E
    scale = {"m/s": 1.0 / speed, "rad": 1.0, "rad/s": 1.0 / lam, "m": lam / speed}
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
            "label": _scaled_label((symbols or {}).get(name, name), unit, V_E is not None),
            "magnitude": mags[name] / ref_mag if ref_mag > 0 else 0.0,
            "phase_deg": math.degrees(phase) if mags[name] > 0 else 0.0,
        }
    return {"mode": mode.name, "reference": ref, "lambda_abs": lam, "components": components}
