"""A built model's aerodynamics evaluated at a point, numerically: every named function and
term by its deck path, and the aerodynamic force and moment about the CG in body axes.

What a comparison with another implementation of the same data needs (JSBSim's functions
of the same names, an independent hand computation): :func:`aero_at` takes the
aerodynamic variables themselves (α, β, p̂, q̂, r̂, α̂̇, Mach, H, the controls by name, and
q̄), :func:`term_values` and :func:`aero_loads` a state and controls of the model, from
which the variables are those the model's equations read
(:func:`symflight.analysis.validity.point_values`: q̂ = q·ℓ/(kV*), α̂̇ from the model's
exact α̇, Mach and q̄ from its atmosphere).  Each model's evaluation is one CasADi
Function of the variables and the deck's parameters, built on first use and kept.
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from symflight.analysis.validity import point_values
from symflight.physics.forces import body_forces
from symflight.physics.variables import abs_of

__all__ = ["AeroValues", "aero_variables", "aero_at", "aero_point", "term_values", "aero_loads"]


class AeroValues(NamedTuple):
    """The aerodynamics at one point.

    ``terms``: ``{deck path: value}`` of every function (``aero.functions.kCLge``), its
    terms (``aero.functions.kCLge.terms.ge``), every coefficient's terms (``aero.CL.alpha``,
    ``aero.CD.tables.base``, ``aero.CL.terms.flap``) and every coefficient (``aero.CL``),
    dimensionless; ``force`` (N) and ``moment`` (N m, about the CG): the aerodynamic force
    and moment in body axes (x forward, y right, z down), the moment data moved from their
    reference point by r × F.
    """

    terms: dict[str, float]
    force: np.ndarray
    moment: np.ndarray


class _Evaluator(NamedTuple):
    names: tuple[str, ...]  # the variables, in the Function's input order
    paths: tuple[str, ...]  # the terms, in its output order
    function: ca.Function  # (v, qbar, p) -> (terms, force, moment)


def _variables(aero: Any) -> tuple[str, ...]:
    """The variables the terms read (``abs(v)``: v), with α and β (the axes' rotation)."""
    names = dict.fromkeys(("alpha", "beta"))
    names.update(dict.fromkeys(abs_of(v) or v for v in aero.variables))
    return tuple(names)


def _build(model: Any) -> _Evaluator:
    aero = model.aero
    names = _variables(aero)
    v = ca.SX.sym("v", len(names))
    qbar = ca.SX.sym("qbar")
    p = ca.SX.sym("p", len(model.param_names))
    ps = {n: p[i] for i, n in enumerate(model.param_names)}
    ps.setdefault("geometry.b", ca.SX(0.0))  # (a longitudinal deck: no lateral moments)
    vs = {n: v[i] for i, n in enumerate(names)}
    terms = aero.term_values(ps, vs)
    loads = body_forces(aero, ps, vs, qbar)
    function = ca.Function(
        "aero_values",
        [v, qbar, p],
        [ca.vertcat(*terms.values()), loads.force, loads.moment],
        ["v", "qbar", "p"],
        ["terms", "force", "moment"],
    )
    return _Evaluator(names, tuple(terms), function)


_CACHE: weakref.WeakKeyDictionary[Any, _Evaluator] = weakref.WeakKeyDictionary()


def _evaluator(model: Any) -> _Evaluator:
    found = _CACHE.get(model)
    if found is None:
        found = _CACHE[model] = _build(model)
    return found


def aero_variables(model: Any) -> tuple[str, ...]:
    """The aerodynamic variables a built model's terms read (what :func:`aero_at` takes):
    α and β, then those of the terms (``abs(v)`` as v), in first-use order."""
    return _evaluator(model).names


def aero_at(model: Any, variables: Mapping[str, float], qbar: float = 0.0) -> AeroValues:
    """The aerodynamics of a built model at given aerodynamic variables.

    Parameters
    ----------
    model : Model
        A built model (:func:`symflight.build_model`); its deck's parameters are used.
    variables : mapping
        The variables by name (SI, rad): ``alpha``, ``beta``, ``p_hat``, ``q_hat``,
        ``r_hat``, ``alphadot_hat``, ``Mach``, ``H``, the controls (``elevator``, a held
        ``flap`` …); a variable the terms read and not given is 0, a name they do not
        read is ignored (:func:`aero_variables` lists those they read).
    qbar : float
        The dynamic pressure (Pa) of the force and moment (the terms do not need it).

    Returns
    -------
    AeroValues
    """
    ev = _evaluator(model)
    v = [float(variables.get(n, 0.0)) for n in ev.names]
    terms, force, moment = ev.function(v, qbar, model.param_values)
    values = np.asarray(terms, dtype=float).ravel()
    return AeroValues(
        dict(zip(ev.paths, map(float, values), strict=True)),
        np.asarray(force, dtype=float).ravel(),
        np.asarray(moment, dtype=float).ravel(),
    )


def aero_point(
    model: Any, states: Mapping[str, float], controls: Mapping[str, float]
) -> AeroValues:
    """The aerodynamics of a built model at a state and controls (missing names are 0).

    The variables are those the model's equations read there: q̂, p̂, r̂ with the deck's
    rate convention, α̂̇ from the model's own α̇ (solved exactly where C_Lα̇ ≠ 0), Mach and
    q̄ from its atmosphere; a longitudinal model's β, p̂, r̂ are 0.
    """
    x, u = model.state_vector(dict(states)), model.control_vector(dict(controls))
    outputs = model.output_values(x, u)
    values = point_values(
        model,
        dict(zip(model.state_names, map(float, x), strict=True)),
        dict(zip(model.control_names, map(float, u), strict=True)),
        outputs,
    )
    return aero_at(model, {k: float(np.asarray(v)) for k, v in values.items()}, outputs["qbar"])


def term_values(
    model: Any, states: Mapping[str, float], controls: Mapping[str, float]
) -> dict[str, float]:
    """Every named function, term and coefficient of a built model at a state and controls,
    as ``{deck path: value}`` (:func:`aero_point`'s ``terms``)."""
    return aero_point(model, states, controls).terms


def aero_loads(
    model: Any, states: Mapping[str, float], controls: Mapping[str, float]
) -> tuple[np.ndarray, np.ndarray]:
    """The aerodynamic force (N) and moment about the CG (N m), body axes, at a state and
    controls of a built model (:func:`aero_point`)."""
    found = aero_point(model, states, controls)
    return found.force, found.moment
