"""A model with a turbine engine: the power level as an extra state (any model plug-in).

A deck whose ``propulsion`` is a ``turbine`` (thrust tables with a power lag, the book's
F-16 engine) runs its model with one more state, ``power`` (percent): it follows the
throttle's commanded level with the lag of :func:`symflight.physics.propulsion.power_rate`, and
the thrust is read from the tables at that level.  :func:`with_turbine` derives that
model from the declaration of any model — its states, trims (which solve for ``power``
too, from one more equation: ṗower = 0), mode families (one more, ``engine``) — so that
every later stage reads the power state like any other.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import casadi as ca

from symflight.physics.eom.spec import (
    ModeFamily,
    ModelSpec,
    Signal,
    TrimSpec,
    Unknown,
    variant_of,
)
from symflight.physics.propulsion import commanded_power, power_rate

__all__ = ["with_turbine", "without_engine", "POWER", "GLIDE_GUESS"]

POWER = Signal("power", "%", "engine power level", "P", "power level", "%")
COMMAND = Signal("power_command", "%", "commanded power level", "P_c", "commanded power", "%")
ENGINE = ModeFamily("engine", "engine (power lag)", ("power",), 1, "engine", "real")
#: the power level a trim may use: wide (the throttle's limits bind first)
_POWER = Unknown("power", 50.0, (-1000.0, 1000.0), 1e4, limits=(-500.0, 500.0))


def _equations(base: Any) -> Any:
    def equations(
        x: Mapping[str, ca.SX],
        u: Mapping[str, ca.SX],
        p: Mapping[str, ca.SX],
        options: Mapping[str, Any],
        aero: Any,
    ) -> tuple[dict[str, ca.SX], dict[str, ca.SX]]:
        xdot, outputs = base(x, u, p, options, aero)
        command = commanded_power(dict(aero.engine), p, u["throttle"])
        xdot["power"] = power_rate(x["power"], command)
        outputs["power_command"] = command
        return xdot, outputs

    return equations


def _trim(trim: TrimSpec) -> TrimSpec:
    def assemble(z: Any, c: Any, p: Any) -> tuple[dict, dict]:
        x, u = trim.assemble(z, c, p)
        return {**x, "power": z["power"]}, u

    def residual(x: Any, u: Any, p: Any, xdot: Any) -> ca.SX:
        return ca.vertcat(trim.residual(x, u, p, xdot), xdot["power"] / 100.0)

    def guess(c: Any, p: Any, options: Any, aero: Any) -> dict:
        out = dict(trim.guess(c, p, options, aero)) if trim.guess else {}
        if "throttle" in out:
            out["power"] = commanded_power(dict(aero.engine), p, out["throttle"])
        return out

    return dataclasses.replace(
        trim,
        unknowns=(*trim.unknowns, _POWER),
        assemble=assemble,
        residual=residual,
        guess=guess,
    )


def with_turbine(spec: ModelSpec) -> ModelSpec:
    """``spec`` with the power level: one more state, output, family and trim unknown
    (made once per model declaration: :func:`~symflight.physics.eom.spec.variant_of`)."""
    return variant_of(spec, ("turbine",), lambda: _variant(spec))


def _variant(spec: ModelSpec) -> ModelSpec:
    presets = {k: tuple(v) for k, v in spec.state_presets.items()}
    if "all" in presets:
        presets["all"] = (*presets["all"], "power")
    return dataclasses.replace(
        spec,
        states=(*spec.states, POWER),
        outputs=(*spec.outputs, COMMAND),
        mode_families=(*spec.mode_families, ENGINE),
        default_states=(*spec.default_states, "power"),
        trims=tuple(_trim(t) for t in spec.trims),
        equations=_equations(spec.equations),
        state_presets=presets,
        trim_table=(*spec.trim_table, "power") if spec.trim_table else (),
    )


# --------------------------------------------------------------------------- no engine
#: the flight-path angle a glide's Newton starts from (rad): about L/D 20
GLIDE_GUESS = -0.05
_GAMMA = Unknown("gamma", GLIDE_GUESS, (-1.5, 1.5), math.pi / 2, limits=(-1.55, 1.55))


class _Symbols(dict):
    """A symbol for any name asked for (to read which outputs a constraint uses)."""

    def __missing__(self, key: str) -> ca.SX:
        self[key] = value = ca.SX.sym(key)
        return value


def _flight_path_rows(trim: TrimSpec) -> list[int]:
    """The rows of ``trim.constraints`` that pin the flight path to the given γ."""
    if trim.constraints is None:
        return []
    c = _Symbols({n: ca.SX.sym(n) for n in trim.given})
    rows = trim.constraints(_Symbols(), c)
    return [i for i in range(rows.numel()) if ca.depends_on(rows[i], c["gamma"])]


def _glide(trim: TrimSpec) -> TrimSpec:
    """``trim`` without its throttle: the flight-path angle is solved for instead of given.

    Where the trim sets γ in the state (the longitudinal model), γ takes the throttle's
    place among the unknowns; where a constraint pins the flight path to the given γ (the
    6-DOF trims: γ = asin(Ḣ/V)), that row goes with the throttle.  The throttle is 0.
    """
    pinned = _flight_path_rows(trim)
    unknowns = [k for k in trim.unknowns if k.name != "throttle"]
    if not pinned:
        unknowns.append(_GAMMA)

    def assemble(z: Any, c: Any, p: Any) -> tuple[dict, dict]:
        gamma = z["gamma"] if not pinned else 0.0
        x, u = trim.assemble({**z, "throttle": 0.0}, {**c, "gamma": gamma}, p)
        return x, {**u, "throttle": 0.0}

    def constraints(y: Any, c: Any) -> ca.SX:
        rows = trim.constraints(y, {**c, "gamma": 0.0})
        kept = [rows[i] for i in range(rows.numel()) if i not in pinned]
        return ca.vertcat(*kept) if kept else ca.SX(0, 1)

    def guess(c: Any, p: Any, options: Any, aero: Any) -> dict:
        out = dict(trim.guess({**c, "gamma": GLIDE_GUESS}, p, options, aero))
        out.pop("throttle", None)
        return out if pinned else {**out, "gamma": GLIDE_GUESS}

    return dataclasses.replace(
        trim,
        title=f"{trim.title}, gliding (no propulsion: γ solved for)",
        given=tuple(n for n in trim.given if n != "gamma"),
        unknowns=tuple(unknowns),
        assemble=assemble,
        constraints=constraints if trim.constraints is not None else None,
        guess=guess if trim.guess is not None else None,
        required=None if trim.required is None else tuple(n for n in trim.required if n != "gamma"),
    )


def without_engine(spec: ModelSpec) -> ModelSpec:
    """``spec`` for an engine-less deck (no ``propulsion``): every trim that solves for the
    throttle and is given γ glides instead (:func:`_glide`: γ solved for, the throttle at
    0); made once per model declaration."""
    return variant_of(spec, ("glide",), lambda: _glider(spec))


def _glider(spec: ModelSpec) -> ModelSpec:
    trims = tuple(
        _glide(t) if "throttle" in t.unknown_names and "gamma" in t.given else t for t in spec.trims
    )
    return dataclasses.replace(spec, trims=trims)
