"""Aerodynamics: each coefficient a sum of named terms (CasADi expressions).

A term is a deck constant times a product of variables (α, δe, q̂, α̂̇ … or another
coefficient, as the drag polar's C_L), in the manner of JSBSim's aircraft files:
``aero.Cm.alphadot`` is the term C_mα̇·α̂̇ of C_m, ``aero.CD.k2`` the term k2·C_L² of
C_D, ``aero.CL.zero`` the constant C_L0.  The deck keys are one notation for such
polynomial terms (:data:`~symflight.physics.variables.POLYNOMIAL_TERMS`); a lookup-table
term slots in beside them, and so does a named term of a coefficient's ``terms:``
(``aero.CL.terms.flap``: a value or a table times powers of any variable of
:mod:`symflight.physics.variables`, ``abs(δe)`` and ``CL_squared`` included).  Every term is
summed by the same code, and every derivative output (C_Lα, C_mq …) includes it.

Named functions (``aero.functions``: dimensionless sums of terms, JSBSim's
``aero/function/kCLge`` …) are evaluated first, in their order, and are variables of every
term after them (``times``, table breakpoints).

:func:`build_aerodynamics` reads which terms a deck has from its parameter paths;
:meth:`Aerodynamics.coefficients` evaluates them for given variables, and
:meth:`Aerodynamics.derivative` gives any ∂C/∂v exactly (``casadi.jacobian``), which
is how later stages get C_Lα, C_mq … without reading a deck path;
:meth:`Aerodynamics.term_values` gives every function, term and coefficient by its deck
path (:mod:`symflight.analysis.aero_values` evaluates them numerically).
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from symflight.physics.variables import (
    LATERAL_VARIABLES,
    POLYNOMIAL_TERMS,
    Factors,
    abs_of,
)

__all__ = [
    "Term",
    "TableTerm",
    "Derived",
    "Aerodynamics",
    "build_aerodynamics",
    "POLYNOMIAL_TERMS",
    "LONGITUDINAL",
    "LATERAL_VARIABLES",
    "BODY_DERIVED",
]

#: the coefficients of the longitudinal (symmetric) motion
LONGITUDINAL = ("CL", "CD", "Cm")


def _times(out: ca.SX, variables: Mapping[str, ca.SX], factors: Factors) -> ca.SX:
    """``out`` × Π variable^power."""
    for name, power in factors:
        v = variables[name]
        out = out * (v if power == 1 else v**power)
    return out


@dataclass(frozen=True)
class Term:
    """One term of a coefficient: the deck constant ``path`` times Π variable^power.

    ``key`` is the deck key of a shorthand term (``alpha``: ``aero.CL.alpha``) or
    ``terms.<name>`` of a named one (its constant ``aero.CL.terms.<name>.value``).
    """

    coefficient: str
    key: str
    factors: Factors

    @property
    def path(self) -> str:
        """The deck path of its constant (``aero.CL.alpha``, ``aero.CL.terms.flap.value``)."""
        suffix = ".value" if self.key.startswith("terms.") else ""
        return f"aero.{self.coefficient}.{self.key}{suffix}"

    @property
    def label(self) -> str:
        """The term's own deck path (``aero.CL.alpha``, ``aero.CL.terms.flap``)."""
        return f"aero.{self.coefficient}.{self.key}"

    def value(self, p: Mapping[str, ca.SX], variables: Mapping[str, ca.SX]) -> ca.SX:
        """The term's expression."""
        return _times(p[self.path], variables, self.factors)


@dataclass(frozen=True)
class TableTerm:
    """A lookup-table term: ``scale`` × table(variables) × Π variable^power.

    The table is a CasADi ``interpolant`` whose data are parameters (``<path>.data[k]``),
    so its Jacobian is exact: the slope of the cell the point lies in (the cell above, on
    a breakpoint).  A variable declared odd or even (the table given for it >= 0) is a
    branch, ``if_else(v >= 0, f(v), ±f(−v))``, not ``sign(v)·f(|v|)``: CasADi's derivative
    of ``fabs`` and ``sign`` at 0 is 0, which would make ∂C/∂v vanish at v = 0.
    """

    table: Any  # symflight.physics.tables.TableData

    @property
    def coefficient(self) -> str:
        return self.table.coefficient

    @property
    def factors(self) -> Factors:
        return tuple(self.table.times) + tuple((v, 1) for v in self.table.variables)

    @property
    def path(self) -> str:
        return self.table.path

    @property
    def label(self) -> str:
        """The term's own deck path: a named term's (``aero.CL.terms.ge``, its table and
        ``times``), else the table's (``aero.Cm.tables.base``)."""
        t = self.table
        return t.prefix if t.prefix.rpartition(".")[0].endswith(".terms") else t.path

    def _clamped(self, x: list[Any]) -> list[Any]:
        """Each input clamped to [first, last] breakpoint (``clamp: true``; JSBSim's
        tables): a branch, so the slope is exactly 0 outside and the inner cell's on an
        end breakpoint (JSBSim takes the left cell on an inner breakpoint, symflight the
        cell above: the same value)."""
        if not self.table.clamp:
            return x
        out = []
        for value, grid in zip(x, self.table.grid, strict=True):
            lo, hi, v = grid[0], grid[-1], ca.SX(value)
            out.append(ca.if_else(v < lo, lo, ca.if_else(v > hi, hi, v)))
        return out

    def _lookup(self, data: ca.SX) -> Any:
        """``x -> table(x)`` for a list of variables ``x``.

        A linear table (of any number of variables) and a one-variable B-spline are
        linear in their data: ``Σ_k w_k(x) data_k``, the weights ``w`` the tensor product
        of each variable's cardinal functions (a fixed interpolant of the identity's
        columns, the table's method), the first variable fastest as the data are.  The
        values and the Jacobian in x are those of CasADi's interpolant (to rounding), and
        the derivatives that interpolant gives as 0 are right: in the data (CasADi's
        interpolant with parametric data differentiates to 0 in them, which would drop
        every ``….data[k]`` sensitivity) and the mixed second derivatives (its n-d linear
        interpolant differentiates its Jacobian to 0, which would drop the ∂²C/∂α∂β of a
        bilinear table from a sensitivity's ∂A/∂z).
        """
        t = self.table
        name = t.path.replace(".", "_")
        grid = [list(g) for g in t.grid]
        if t.method != "linear" and len(grid) > 1:
            f = ca.interpolant(name, t.method, grid, 1)
            return lambda x: f(ca.vertcat(*x), data)
        cardinals = [
            ca.interpolant(f"{name}_w{k}", t.method, [b], np.eye(len(b)).ravel().tolist())
            for k, b in enumerate(grid)
        ]

        def lookup(x: list[Any]) -> Any:
            w = cardinals[0](x[0])
            for k in range(1, len(x)):  # the earlier variables fastest
                w = ca.kron(cardinals[k](x[k]), w)
            return ca.dot(w, data)

        return lookup

    def value(self, p: Mapping[str, ca.SX], variables: Mapping[str, ca.SX]) -> ca.SX:
        t = self.table
        lookup = self._lookup(ca.vertcat(*[p[k] for k in t.value_paths()]))

        def f(x: list[Any]) -> Any:
            return lookup(self._clamped(x))

        x = [variables[v] for v in t.variables]
        out = f(x)
        for name, kind in t.symmetry:
            j = t.variables.index(name)
            mirrored = list(x)
            mirrored[j] = -x[j]
            other = f(mirrored)
            out = ca.if_else(x[j] >= 0, out, -other if kind == "odd" else other)
        return _times(out * p[f"{t.path}.scale"], variables, t.times)


@dataclass(frozen=True)
class Derived:
    """A coefficient computed from others (body-axis data's wind-axis C_L and C_D).

    ``coefficient`` = ``function(values)`` with ``values`` the variables and the
    coefficients before it; ``uses`` names the coefficients it needs.
    """

    coefficient: str
    uses: tuple[str, ...]
    function: Any

    @property
    def factors(self) -> Factors:
        return tuple((name, 1) for name in self.uses)

    def value(self, p: Mapping[str, ca.SX], variables: Mapping[str, ca.SX]) -> ca.SX:
        return self.function(variables)


def _wind_lift(v: Mapping[str, ca.SX]) -> ca.SX:
    """C_L = −(C_wb·C_F)_z = C_X sin α − C_Z cos α (any β: the lift is normal to the
    velocity in the body x–z plane)."""
    return v["CX"] * ca.sin(v["alpha"]) - v["CZ"] * ca.cos(v["alpha"])


def _wind_drag(v: Mapping[str, ca.SX]) -> ca.SX:
    """C_D = −(C_wb·C_F)_x = −(C_X cos α cos β + C_Y sin β + C_Z sin α cos β)."""
    alpha, beta = v["alpha"], v.get("beta", 0.0)
    side = v["CY"] * ca.sin(beta) if "CY" in v and "beta" in v else 0.0
    return -(v["CX"] * ca.cos(alpha) * ca.cos(beta) + side + v["CZ"] * ca.sin(alpha) * ca.cos(beta))


#: the wind-axis coefficients of body-axis data, computed exactly from C_X, C_Y, C_Z
BODY_DERIVED = (
    ("CL", Derived("CL", ("CX", "CZ"), _wind_lift)),
    ("CD", Derived("CD", ("CX", "CZ"), _wind_drag)),  # (and C_Y, where it was evaluated)
)


def _total(terms: tuple[Any, ...], p: Mapping[str, ca.SX], values: Mapping[str, ca.SX]) -> ca.SX:
    """The sum of the terms, in their order."""
    total = terms[0].value(p, values) if terms else ca.SX(0)
    for term in terms[1:]:
        total = total + term.value(p, values)
    return total


def _absolute(values: dict[str, ca.SX], names: Iterable[str]) -> None:
    """``values[abs(v)]`` for each name: v for v >= 0, −v below (the slope from above at
    v = 0, not ``fabs``'s 0)."""
    for name in names:
        v = values[abs_of(name)]
        values[name] = ca.if_else(v >= 0, v, -v)


@dataclass(frozen=True)
class Aerodynamics:
    """The coefficients of a deck as sums of terms, in evaluation order.

    Attributes
    ----------
    axes : str
        ``wind``: lift, drag and side-force coefficients C_L, C_D, C_Y (wind axes) and
        the moment coefficients C_l, C_m, C_n (body axes).
    terms : tuple of (str, tuple of Term)
        ``(coefficient, its terms)``; a coefficient may use the ones before it.
    functions : tuple of (str, tuple of Term)
        ``aero.functions``: ``(name, its terms)``, named dimensionless functions evaluated
        before the coefficients in this order (each may use the ones before it); a name is
        a variable of any term after it.
    """

    axes: str
    terms: tuple[tuple[str, tuple[Term, ...]], ...]
    engine: tuple[tuple[str, TableTerm], ...] = ()  # a turbine's tables (idle, military …)
    functions: tuple[tuple[str, tuple[Any, ...]], ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        """The coefficient names (``CL``, ``CD``, ``Cm``)."""
        return tuple(name for name, _ in self.terms)

    @property
    def function_names(self) -> tuple[str, ...]:
        """The named functions (``aero.functions``), in evaluation order."""
        return tuple(name for name, _ in self.functions)

    @property
    def variables(self) -> tuple[str, ...]:
        """The variables the terms need (coefficients and functions excluded), in
        first-use order."""
        seen: dict[str, None] = {}
        computed = {*self.names, *self.function_names}
        for _, terms in (*self.functions, *self.terms):
            for term in terms:
                for name, _ in term.factors:
                    if name not in computed and (abs_of(name) or name) not in computed:
                        seen[name] = None
        return tuple(seen)

    @functools.cached_property
    def absolute(self) -> tuple[str, ...]:
        """The ``abs(<variable>)`` the terms use (of a function: :attr:`absolute_functions`)."""
        return tuple(n for n in self.variables if abs_of(n))

    @functools.cached_property
    def absolute_functions(self) -> dict[str, str]:
        """``{function: abs(function)}`` for the functions whose ``abs`` a term uses."""
        names = set(self.function_names)
        used = {
            v for _, terms in (*self.functions, *self.terms) for t in terms for v, _ in t.factors
        }
        return {abs_of(v): v for v in used if abs_of(v) in names}

    def _closure(self, names: set[str]) -> set[str]:
        """``names`` and the coefficients their terms use (C_D's polar uses C_L)."""
        out = set(names)
        for name, terms in reversed(self.terms):
            if name in out:
                out |= {v for term in terms for v, _ in term.factors if v in self.names}
        return out

    def _inputs(self, p: Mapping[str, ca.SX], variables: Mapping[str, ca.SX]) -> dict[str, ca.SX]:
        """The variables, the lateral ones 0 where not given, their ``abs``, and every
        function evaluated in order (its ``abs`` after it)."""
        values: dict[str, ca.SX] = {**dict.fromkeys(LATERAL_VARIABLES, 0.0), **variables}
        _absolute(values, self.absolute)  # |v|: the slope from above at v = 0
        for name, terms in self.functions:
            values[name] = _total(terms, p, values)
            if name in self.absolute_functions:
                _absolute(values, (self.absolute_functions[name],))
        return values

    def coefficients(
        self,
        p: Mapping[str, ca.SX],
        variables: Mapping[str, ca.SX],
        names: Iterable[str] | None = None,
    ) -> dict[str, ca.SX]:
        """``{coefficient: expression}`` for the given variables (by name).

        ``names`` limits it to some coefficients (the longitudinal model asks for
        :data:`LONGITUDINAL` only, and passes no sideslip or roll rate: the
        :data:`LATERAL_VARIABLES` it does not pass are 0); a coefficient may use the ones
        before it, and every one the functions (``aero.functions``, evaluated first).
        """
        values = self._inputs(p, variables)
        out: dict[str, ca.SX] = {}
        wanted = None if names is None else self._closure(set(names))
        for name, terms in self.terms:
            if wanted is not None and name not in wanted:
                continue
            out[name] = values[name] = _total(terms, p, values)
        return out

    def term_values(
        self, p: Mapping[str, ca.SX], variables: Mapping[str, ca.SX]
    ) -> dict[str, ca.SX]:
        """Every named function, term and coefficient as ``{deck path: expression}``.

        ``aero.functions.<name>`` (the function's sum) and each of its terms
        (``aero.functions.<name>.terms.<term>``); each coefficient's terms, by their own
        deck path (``aero.CL.alpha``, ``aero.CD.tables.base``, ``aero.CL.terms.flap``:
        the constant or table times its ``times``), and the coefficient itself
        (``aero.CL``).  A derived coefficient (C_L, C_D of body-axis data) has no terms of
        its own: only its total.  A path given twice (never, in a valid deck) keeps the last.
        """
        values = self._inputs(p, variables)
        out: dict[str, ca.SX] = {}
        for name, terms in self.functions:
            for term in terms:
                out[term.label] = term.value(p, values)
            out[f"aero.functions.{name}"] = values[name]
        for name, terms in self.terms:
            for term in terms:
                label = getattr(term, "label", None)
                if label is not None:
                    out[label] = term.value(p, values)
            out[f"aero.{name}"] = values[name] = _total(terms, p, values)
        return out

    def derivatives(
        self,
        p: Mapping[str, ca.SX],
        variables: Mapping[str, ca.SX],
        wanted: Iterable[tuple[str, str]],
    ) -> dict[tuple[str, str], ca.SX]:
        """Exact ∂C/∂v for ``(coefficient, variable)`` pairs, at the given variables."""
        wanted = list(wanted)
        names = sorted({v for _, v in wanted})
        syms = {n: ca.SX.sym(n) for n in names}
        coeffs = self.coefficients(p, {**variables, **syms}, {c for c, _ in wanted})
        free = ca.vertcat(*syms.values())
        values = ca.vertcat(*[variables[n] for n in names])
        out = {}
        for coefficient, variable in wanted:
            d = ca.jacobian(coeffs[coefficient], syms[variable])
            out[(coefficient, variable)] = ca.substitute(d, free, values)
        return out


#: the coefficients in evaluation order, by the deck's force axes (derived ones included)
_ORDER = {
    "wind": ("CL", "CD", "Cm", "CY", "Cl", "Cn"),
    "body": ("CX", "CZ", "CY", "CL", "CD", "Cm", "Cl", "Cn"),
}


def build_aerodynamics(
    param_names: Iterable[str],
    axes: str = "wind",
    tables: Iterable[Any] = (),
    terms: Iterable[tuple[str, str, Factors]] = (),
    functions: Iterable[str] = (),
) -> Aerodynamics:
    """The terms a deck has, from its parameter paths (``aero.<coefficient>.<key>``).

    ``axes`` (the deck's ``aero.axes``): with ``body`` data, C_L and C_D are derived
    exactly from C_X, C_Y, C_Z (:data:`BODY_DERIVED`), so that everything downstream
    (the longitudinal equations, n/α, the estimates) reads the same names.  Each
    coefficient's terms: its shorthand keys (:data:`POLYNOMIAL_TERMS`) that are set,
    its tables (``tables``: :class:`~symflight.physics.tables.TableData`, named terms'
    tables too), then its named terms ``(coefficient, name, factors)`` of ``terms:``.
    ``functions``: the names of ``aero.functions`` in evaluation order; their terms and
    tables are those whose coefficient is ``functions.<name>``.
    """
    present = set(param_names)
    derived = dict(BODY_DERIVED) if axes == "body" else {}
    by_coefficient: dict[str, list[Any]] = {}
    for table in tables:
        by_coefficient.setdefault(table.coefficient, []).append(TableTerm(table))
    for coefficient, name, factors in terms:
        by_coefficient.setdefault(coefficient, []).append(
            Term(coefficient, f"terms.{name}", factors)
        )
    engine = tuple(  # an engine's tables (the turbine's or the steady turbine's)
        (t.table.name, t) for e in ("turbine", "steady_turbine") for t in by_coefficient.pop(e, ())
    )
    named = tuple((name, tuple(by_coefficient.pop(f"functions.{name}", ()))) for name in functions)
    out = []
    for coefficient in _ORDER[axes]:
        if coefficient in derived:
            out.append((coefficient, (derived[coefficient],)))
            continue
        keys = POLYNOMIAL_TERMS[coefficient]
        found = tuple(
            Term(coefficient, key, factors)
            for key, factors in keys.items()
            if f"aero.{coefficient}.{key}" in present
        ) + tuple(by_coefficient.get(coefficient, ()))
        if found or coefficient in LONGITUDINAL or coefficient in ("CX", "CZ"):
            out.append((coefficient, found))
    return Aerodynamics(axes, tuple(out), engine, named)
