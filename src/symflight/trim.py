"""Trim: the equilibrium at a flight condition, solved as a CasADi ``nlpsol`` with IPOPT.

The result is an immutable :class:`OperatingPoint` that :func:`symflight.linearize`
accepts directly.  When no trim exists inside the deck's limits, the problem is
solved again without them to say which limit would be violated and by how much.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from .errors import TrimError, UsageError, format_condition
from .model import Compiled, Model

__all__ = [
    "OperatingPoint",
    "trim",
    "limit_reason",
    "TRIM_TOLERANCE",
    "DEFAULT_SOLVER_OPTIONS",
    "RELAXED_BOUNDS",
]

#: a trim is reported as converged only if the scaled residual is at most this
TRIM_TOLERANCE = 1e-9

#: IPOPT options; merged as ``{**DEFAULT_SOLVER_OPTIONS, **solver_options}``
DEFAULT_SOLVER_OPTIONS: dict[str, Any] = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "print_time": False,
    "ipopt.tol": 1e-12,
    "ipopt.constr_viol_tol": 1e-12,
    "ipopt.max_iter": 200,
}

#: bounds of the re-solve that explains an infeasible trim
RELAXED_BOUNDS = {
    "alpha": (-math.radians(60), math.radians(60)),
    "throttle": (-20.0, 20.0),
    "elevator": (-math.radians(80), math.radians(80)),
}


@dataclass(frozen=True, eq=False)
class OperatingPoint:
    """A trimmed flight condition.

    Attributes
    ----------
    model : Model
        The model that was trimmed.
    condition : dict
        The requested flight condition (SI, radians): ``V``, ``H``, ``gamma``.
    x, u : numpy.ndarray
        Full state and control vectors (the model's order).
    residual : float
        Max-norm of the scaled equilibrium equations at (x, u).
    converged : bool
        Solver success and ``residual <= TRIM_TOLERANCE``.
    status : str
        IPOPT's return status.
    iterations : int
        IPOPT iterations.
    solve_time : float
        Wall time of the solve, seconds.
    """

    model: Model = field(repr=False)
    condition: dict[str, float]
    x: np.ndarray
    u: np.ndarray
    residual: float
    converged: bool
    status: str
    iterations: int
    solve_time: float

    @property
    def states(self) -> dict[str, float]:
        """``{state name: value}`` (SI, radians)."""
        return dict(zip(self.model.state_names, map(float, self.x), strict=True))

    @property
    def controls(self) -> dict[str, float]:
        """``{control name: value}`` (SI, radians; throttle as a fraction)."""
        return dict(zip(self.model.control_names, map(float, self.u), strict=True))

    @property
    def outputs(self) -> dict[str, float]:
        """Named outputs at the trim (rho, Mach, qbar, CL, CD, T, L, D, n_alpha, ...)."""
        return self.model.output_values(self.x, self.u)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: states, controls, residual, converged, solver statistics."""
        return {
            "states": self.states,
            "controls": self.controls,
            "residual": self.residual,
            "converged": self.converged,
            "status": self.status,
            "iterations": self.iterations,
            "solve_time": self.solve_time,
        }

    def __str__(self) -> str:
        s, c = self.states, self.controls
        return (
            f"trim of {self.model.deck.name} at {format_condition(self.condition)}: "
            f"alpha={math.degrees(s['alpha']):.4f} deg, throttle={100 * c['throttle']:.3f} %, "
            f"elevator={math.degrees(c['elevator']):.4f} deg, residual={self.residual:.1e}"
            f"{'' if self.converged else ' (NOT converged)'}"
        )


@functools.lru_cache(maxsize=32)
def _solver(
    compiled: Compiled,
    state_names: tuple[str, ...],
    control_names: tuple[str, ...],
    unknowns: tuple[str, ...],
    condition_names: tuple[str, ...],
    n_params: int,
    options: tuple[tuple[str, Any], ...],
) -> tuple[ca.Function, ca.Function]:
    z = ca.SX.sym("z", len(unknowns))
    cond = ca.SX.sym("condition", len(condition_names))
    p = ca.SX.sym("p", n_params)
    x, u = _assemble(z, cond, state_names, control_names, unknowns, condition_names)
    g = compiled.residual(x, u, p)
    nlp = {"x": z, "p": ca.vertcat(cond, p), "f": ca.SX(0), "g": g}  # square feasibility problem
    solver = ca.nlpsol("trim", "ipopt", nlp, dict(options))
    point = ca.Function("point", [z, cond], [x, u], ["z", "condition"], ["x", "u"])
    return solver, point


def _assemble(z, cond, state_names, control_names, unknowns, condition_names):
    def pick(name: str) -> Any:
        if name in unknowns:
            return z[unknowns.index(name)]
        if name in condition_names:
            return cond[condition_names.index(name)]
        return 0.0

    x = ca.vertcat(*[pick(n) for n in state_names])
    u = ca.vertcat(*[pick(n) for n in control_names])
    return x, u


def _bounds(model: Model, unknowns: tuple[str, ...]) -> tuple[list[float], list[float]]:
    lo, hi = [], []
    for name in unknowns:
        base = f"controls.{name}" if name in model.control_names else f"limits.{name}"
        lo.append(model.param(base + ".min"))
        hi.append(model.param(base + ".max"))
    return lo, hi


def _condition(model: Model, condition: Mapping[str, float]) -> dict[str, float]:
    spec = model.module.CONDITION
    unknown = set(condition) - set(spec)
    if unknown:
        raise UsageError(
            "condition", f"unknown condition {sorted(unknown)[0]!r}; expected one of {list(spec)}"
        )
    out: dict[str, float] = {}
    for name, default in spec.items():
        value = condition.get(name, default)
        if value is None:
            raise UsageError("condition", f"missing {name!r} (expected {list(spec)})")
        value = float(value)
        if not math.isfinite(value):
            raise UsageError("condition", f"expected a finite {name}, found {value}")
        out[name] = value
    if out.get("V", 1.0) <= 0.0:
        raise UsageError("condition", f"expected a positive airspeed V, found {out['V']:g} m/s")
    return out


def trim(
    model: Model,
    condition: Mapping[str, float] | None = None,
    *,
    initial: OperatingPoint | Mapping[str, float] | None = None,
    solver_options: Mapping[str, Any] | None = None,
    **condition_kw: float,
) -> OperatingPoint:
    """Find the equilibrium (V̇ = γ̇ = q̇ = 0, q = 0) at a flight condition.

    Parameters
    ----------
    model : Model
        From :func:`symflight.build_model`.
    condition : mapping, optional
        ``{"V": 250, "H": 4000, "gamma": 0}`` in SI and radians (keywords work too).
    initial : OperatingPoint or mapping, optional
        Starting guess for the unknowns (``alpha``, ``throttle``, ``elevator``).
    solver_options : mapping, optional
        IPOPT/nlpsol options, merged over :data:`DEFAULT_SOLVER_OPTIONS`.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    TrimError
        No trim inside the deck's limits (the message says which limit and by how
        much), or the solver failed.
    UsageError
        A missing, unknown or non-finite condition value.

    Examples
    --------
    >>> op = trim(build_model(load_deck("aircraft/a310.yaml")), V=250, H=4000)
    """
    cond = _condition(model, {**(condition or {}), **condition_kw})
    module = model.module
    unknowns = tuple(module.TRIM_UNKNOWNS)
    condition_names = tuple(cond)
    options = {**DEFAULT_SOLVER_OPTIONS, **(solver_options or {})}
    solver, point = _solver(
        model.compiled,
        model.state_names,
        model.control_names,
        unknowns,
        condition_names,
        len(model.param_names),
        tuple(sorted(options.items())),
    )
    lo, hi = _bounds(model, unknowns)
    z0 = _initial_guess(model, unknowns, lo, hi, initial, [cond[n] for n in condition_names])
    P = np.concatenate([[cond[n] for n in condition_names], model.param_values])

    start = time.perf_counter()
    sol = solver(x0=z0, p=P, lbx=lo, ubx=hi, lbg=0.0, ubg=0.0)
    elapsed = time.perf_counter() - start
    stats = solver.stats()
    z = np.asarray(sol["x"]).ravel()
    x, u = (np.asarray(v).ravel() for v in point(z, [cond[n] for n in condition_names]))
    residual = float(np.max(np.abs(np.asarray(model.residual(x, u, model.param_values)))))
    success = bool(stats.get("success", False))
    converged = success and residual <= TRIM_TOLERANCE
    if not converged:
        raise _explain(
            model, cond, solver, point, unknowns, condition_names, P, z0, lo, hi, stats, residual
        )
    return OperatingPoint(
        model=model,
        condition=cond,
        x=x,
        u=u,
        residual=residual,
        converged=converged,
        status=str(stats.get("return_status", "")),
        iterations=int(stats.get("iter_count", 0)),
        solve_time=elapsed,
    )


def _initial_guess(model, unknowns, lo, hi, initial, condition) -> np.ndarray:
    guess = {"alpha": 0.05, "throttle": 0.5, "elevator": 0.0}
    if initial is None and model.compiled.trim_guess is not None:
        z = np.asarray(model.compiled.trim_guess(condition, model.param_values)).ravel()
        if np.all(np.isfinite(z)):
            guess.update(zip(unknowns, map(float, z), strict=True))
    if isinstance(initial, OperatingPoint):
        guess.update(initial.states)
        guess.update(initial.controls)
    elif initial is not None:
        guess.update({k: float(v) for k, v in initial.items()})
    z0 = np.array([guess.get(n, 0.0) for n in unknowns], dtype=float)
    return np.clip(z0, lo, hi)


def _explain(
    model, cond, solver, point, unknowns, condition_names, P, z0, lo, hi, stats, residual
) -> TrimError:
    status = str(stats.get("return_status", ""))
    rlo = [min(RELAXED_BOUNDS.get(n, (-1e3, 1e3))[0], lo[i]) for i, n in enumerate(unknowns)]
    rhi = [max(RELAXED_BOUNDS.get(n, (-1e3, 1e3))[1], hi[i]) for i, n in enumerate(unknowns)]
    sol = solver(x0=z0, p=P, lbx=rlo, ubx=rhi, lbg=0.0, ubg=0.0)
    z = np.asarray(sol["x"]).ravel()
    x, u = (np.asarray(v).ravel() for v in point(z, [cond[n] for n in condition_names]))
    relaxed_residual = float(np.max(np.abs(np.asarray(model.residual(x, u, model.param_values)))))
    if not (solver.stats().get("success", False) and relaxed_residual <= TRIM_TOLERANCE):
        return TrimError(
            cond,
            f"no equilibrium found even without the deck's limits (IPOPT: {status})",
            status,
        )
    needs = dict(zip(unknowns, map(float, z), strict=True))
    reason = limit_reason(unknowns, z, lo, hi)
    if not reason:
        return TrimError(
            cond,
            f"IPOPT did not converge inside the limits ({status}, residual {residual:.1e})",
            status,
            needs,
        )
    return TrimError(cond, reason, status, needs)


def limit_reason(
    unknowns: Sequence[str], z: Sequence[float], lo: Sequence[float], hi: Sequence[float]
) -> str:
    """Which limits an unconstrained trim ``z`` violates: ``needs throttle 1.28 (max 1)``.

    Parameters
    ----------
    unknowns : sequence of str
        Names of the trim unknowns (``alpha``, ``throttle``, ``elevator``).
    z, lo, hi : sequences of float
        The unconstrained solution and the deck's bounds (SI, radians).

    Returns
    -------
    str
        The violations joined by ``"; "``; empty if ``z`` is inside the limits.
    """
    violations = []
    for i, name in enumerate(unknowns):
        value = float(z[i])
        if value > hi[i] + 1e-9:
            bound, word = float(hi[i]), ("limit" if name == "alpha" else "max")
        elif value < lo[i] - 1e-9:
            bound, word = float(lo[i]), ("limit" if name == "alpha" else "min")
        else:
            continue
        if name != "throttle":
            need, lim = _distinct(math.degrees(value), math.degrees(bound))
            violations.append(f"needs {name} {need}° ({word} {lim}°)")
        else:
            need, lim = _distinct(value, bound)
            violations.append(f"needs {name} {need} ({word} {lim})")
    return "; ".join(violations)


def _distinct(value: float, limit: float) -> tuple[str, str]:
    """Format a needed value and its limit with 3 significant digits, more if they'd look equal."""
    for digits in range(3, 10):
        a, b = f"{value:.{digits}g}", f"{limit:.{digits}g}"
        if a != b:
            return a, f"{limit:.3g}"
    return f"{value:.10g}", f"{limit:.3g}"
