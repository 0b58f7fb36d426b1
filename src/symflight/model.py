"""The CasADi model of a deck: named states, controls, parameters and compiled Functions.

This stage (with :mod:`trim` and :mod:`linear`) is where CasADi lives.  Every
numeric deck value is a *symbolic parameter* of the compiled functions, so a
``--set`` override or a study sweeping ``mass.m`` reuses the same compiled
dynamics; structural choices (rate convention, altitude kind, model) are settled
when the deck is loaded.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from . import eom as eom_registry
from .deck import Deck

__all__ = ["Model", "build_model"]


@dataclass(frozen=True, eq=False)
class Compiled:
    """The CasADi Functions of one model structure (shared by decks of the same shape)."""

    f: ca.Function  # (x, u, p) -> xdot
    jacobians: ca.Function  # (x, u, p) -> (A, B)
    outputs: ca.Function  # (x, u, p) -> y
    residual: ca.Function  # (x, u, p) -> scaled trim residual
    output_names: tuple[str, ...]
    trim_guess: ca.Function | None = None  # (condition, p) -> trim unknowns, if the EOM has one


@functools.lru_cache(maxsize=32)
def _compile(
    eom_name: str, options: tuple[tuple[str, str], ...], param_names: tuple[str, ...]
) -> Compiled:
    module = eom_registry.get(eom_name)
    state_names = [s[0] for s in module.STATES]
    control_names = [c[0] for c in module.CONTROLS]
    x = ca.SX.sym("x", len(state_names))
    u = ca.SX.sym("u", len(control_names))
    p = ca.SX.sym("p", len(param_names))
    xs = {n: x[i] for i, n in enumerate(state_names)}
    us = {n: u[i] for i, n in enumerate(control_names)}
    ps = {n: p[i] for i, n in enumerate(param_names)}
    xdot_d, outputs_d = module.equations(xs, us, ps, dict(options))
    xdot = ca.vertcat(*[xdot_d[n] for n in state_names])
    y = ca.vertcat(*outputs_d.values())
    r = module.trim_residual(xs, us, ps, xdot_d)
    names = ["x", "u", "p"]
    guess = None
    if hasattr(module, "trim_guess"):
        c = ca.SX.sym("condition", len(module.CONDITION))
        cs = {n: c[i] for i, n in enumerate(module.CONDITION)}
        g = module.trim_guess(cs, ps, dict(options))
        guess = ca.Function(
            "trim_guess", [c, p], [ca.vertcat(*[g[n] for n in module.TRIM_UNKNOWNS])],
            ["condition", "p"], ["z"],
        )
    return Compiled(
        f=ca.Function("f", [x, u, p], [xdot], names, ["xdot"]),
        jacobians=ca.Function(
            "jacobians", [x, u, p], [ca.jacobian(xdot, x), ca.jacobian(xdot, u)], names, ["A", "B"]
        ),
        outputs=ca.Function("outputs", [x, u, p], [y], names, ["y"]),
        residual=ca.Function("residual", [x, u, p], [r], names, ["r"]),
        output_names=tuple(outputs_d),
        trim_guess=guess,
    )


@dataclass(frozen=True, eq=False)
class Model:
    """A deck compiled to CasADi symbolic dynamics ẋ = f(x, u; p).

    Attributes
    ----------
    deck : Deck
        The deck it was built from (with its overrides).
    eom : str
        The equations-of-motion kind (``longitudinal``).
    state_names, state_units, control_names, control_units : tuple of str
        Names and SI units, in vector order.
    param_names : tuple of str
        Dotted deck paths of the symbolic parameters; ``param_values`` holds the deck's.
    f, jacobians, outputs, residual : casadi.Function
        ``f(x, u, p) -> xdot``; ``jacobians(x, u, p) -> (A, B)`` (exact, symbolic);
        ``outputs(x, u, p) -> y`` named by ``output_names``; ``residual`` the scaled
        trim equations.
    """

    deck: Deck
    eom: str
    state_names: tuple[str, ...]
    state_units: tuple[str, ...]
    control_names: tuple[str, ...]
    control_units: tuple[str, ...]
    param_names: tuple[str, ...]
    param_values: np.ndarray
    options: tuple[tuple[str, str], ...]
    compiled: Compiled = field(repr=False)

    @property
    def module(self) -> Any:
        """The equations-of-motion module."""
        return eom_registry.get(self.eom)

    @property
    def f(self) -> ca.Function:
        return self.compiled.f

    @property
    def jacobians(self) -> ca.Function:
        return self.compiled.jacobians

    @property
    def outputs(self) -> ca.Function:
        return self.compiled.outputs

    @property
    def residual(self) -> ca.Function:
        return self.compiled.residual

    @property
    def output_names(self) -> tuple[str, ...]:
        return self.compiled.output_names

    def param(self, path: str) -> float:
        """The value of one deck parameter (SI)."""
        return float(self.param_values[self.param_names.index(path)])

    def state_vector(self, values: dict[str, float]) -> np.ndarray:
        """A state vector from ``{name: value}`` (missing names are 0)."""
        unknown = set(values) - set(self.state_names)
        if unknown:
            raise KeyError(f"unknown states {sorted(unknown)}; expected {list(self.state_names)}")
        return np.array([float(values.get(n, 0.0)) for n in self.state_names])

    def control_vector(self, values: dict[str, float]) -> np.ndarray:
        """A control vector from ``{name: value}`` (missing names are 0)."""
        unknown = set(values) - set(self.control_names)
        if unknown:
            raise KeyError(
                f"unknown controls {sorted(unknown)}; expected {list(self.control_names)}"
            )
        return np.array([float(values.get(n, 0.0)) for n in self.control_names])

    def xdot(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The state derivative at (x, u) with the deck's parameters."""
        return np.asarray(self.f(x, u, self.param_values)).ravel()

    def output_values(self, x: np.ndarray, u: np.ndarray) -> dict[str, float]:
        """The named outputs (rho, Mach, qbar, CL, CD, T, L, D, n_alpha, ...) at (x, u)."""
        y = np.asarray(self.outputs(x, u, self.param_values)).ravel()
        return dict(zip(self.output_names, map(float, y), strict=True))

    def __repr__(self) -> str:
        return (
            f"Model({self.deck.name!r}, {self.eom}, states={list(self.state_names)}, "
            f"controls={list(self.control_names)}, {len(self.param_names)} parameters)"
        )


def build_model(deck: Deck) -> Model:
    """Compile a deck into its CasADi model.

    Parameters
    ----------
    deck : Deck
        A loaded deck (see :func:`symflight.load_deck`).

    Returns
    -------
    Model
    """
    module = eom_registry.get(deck.spec.model)
    numbers = deck.numbers
    speed = deck.spec.aero.rates.speed
    options = (
        ("altitude", deck.spec.atmosphere.altitude),
        ("rate_length", deck.spec.aero.rates.length),
        ("rate_speed", "airspeed" if speed == "airspeed" else "reference"),
    )
    param_names = tuple(numbers)
    compiled = _compile(module.NAME, options, param_names)
    return Model(
        deck=deck,
        eom=module.NAME,
        state_names=tuple(s[0] for s in module.STATES),
        state_units=tuple(s[1] for s in module.STATES),
        control_names=tuple(c[0] for c in module.CONTROLS),
        control_units=tuple(c[1] for c in module.CONTROLS),
        param_names=param_names,
        param_values=np.array([numbers[n] for n in param_names]),
        options=options,
        compiled=compiled,
    )
