"""Aerodynamics: each coefficient a sum of named terms (CasADi expressions).

A term is a deck constant times a product of variables (α, δe, q̂, α̂̇ … or another
coefficient, as the drag polar's C_L), in the manner of JSBSim's aircraft files:
``aero.Cm.alphadot`` is the term C_mα̇·α̂̇ of C_m, ``aero.CD.k2`` the term k2·C_L² of
C_D, ``aero.CL.zero`` the constant C_L0.  The deck keys are one notation for such
polynomial terms; a lookup-table term slots in beside them.

:func:`build_aerodynamics` reads which terms a deck has from its parameter paths;
:meth:`Aerodynamics.coefficients` evaluates them for given variables, and
:meth:`Aerodynamics.derivative` gives any ∂C/∂v exactly (``casadi.jacobian``), which
is how later stages get C_Lα, C_mq … without reading a deck path.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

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

Factors = tuple[tuple[str, int], ...]

#: the longitudinal derivatives: deck key -> the variable its constant multiplies
_DERIVATIVES: dict[str, Factors] = {
    "zero": (),
    "alpha": (("alpha", 1),),
    "elevator": (("elevator", 1),),
    "q": (("q_hat", 1),),
    "alphadot": (("alphadot_hat", 1),),
}

#: the lateral-directional derivatives (p̂ = p·b/(kV*), r̂ = r·b/(kV*))
_LATERAL: dict[str, Factors] = {
    "zero": (),
    "beta": (("beta", 1),),
    "p": (("p_hat", 1),),
    "r": (("r_hat", 1),),
    "aileron": (("aileron", 1),),
    "rudder": (("rudder", 1),),
}

#: coefficient -> deck key -> the variables (with powers) its constant multiplies
POLYNOMIAL_TERMS: dict[str, dict[str, Factors]] = {
    "CL": _DERIVATIVES,
    "CD": {"zero": (), "k1": (("CL", 1),), "k2": (("CL", 2),)},
    "Cm": _DERIVATIVES,
    "CY": _LATERAL,
    "Cl": _LATERAL,
    "Cn": _LATERAL,
    "CX": _DERIVATIVES,
    "CZ": _DERIVATIVES,
}
#: the coefficients of the longitudinal (symmetric) motion
LONGITUDINAL = ("CL", "CD", "Cm")
#: the variables of the asymmetric motion: 0 in symmetric flight, which is what a term in
#: them reads where a longitudinal model or estimate does not pass them (a C_m table of
#: α and β, a C_Z term times δa: their symmetric-flight value)
LATERAL_VARIABLES = ("beta", "p_hat", "r_hat", "aileron", "rudder")


def _times(out: ca.SX, variables: Mapping[str, ca.SX], factors: Factors) -> ca.SX:
    """``out`` × Π variable^power."""
    for name, power in factors:
        v = variables[name]
        out = out * (v if power == 1 else v**power)
    return out


@dataclass(frozen=True)
class Term:
    """One term of a coefficient: the deck constant ``path`` times Π variable^power."""

    coefficient: str
    key: str
    factors: Factors

    @property
    def path(self) -> str:
        """The deck path of its constant (``aero.CL.alpha``)."""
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
        f = self._lookup(ca.vertcat(*[p[k] for k in t.value_paths()]))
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
    """

    axes: str
    terms: tuple[tuple[str, tuple[Term, ...]], ...]
    engine: tuple[tuple[str, TableTerm], ...] = ()  # a turbine's tables (idle, military …)

    @property
    def names(self) -> tuple[str, ...]:
        """The coefficient names (``CL``, ``CD``, ``Cm``)."""
        return tuple(name for name, _ in self.terms)

    @property
    def variables(self) -> tuple[str, ...]:
        """The variables the terms need (coefficients excluded), in first-use order."""
        seen: dict[str, None] = {}
        for _, terms in self.terms:
            for term in terms:
                for name, _ in term.factors:
                    if name not in self.names:
                        seen[name] = None
        return tuple(seen)

    def _closure(self, names: set[str]) -> set[str]:
        """``names`` and the coefficients their terms use (C_D's polar uses C_L)."""
        out = set(names)
        for name, terms in reversed(self.terms):
            if name in out:
                out |= {v for term in terms for v, _ in term.factors if v in self.names}
        return out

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
        before it.
        """
        values: dict[str, ca.SX] = {**dict.fromkeys(LATERAL_VARIABLES, 0.0), **variables}
        out: dict[str, ca.SX] = {}
        wanted = None if names is None else self._closure(set(names))
        for name, terms in self.terms:
            if wanted is not None and name not in wanted:
                continue
            total = terms[0].value(p, values) if terms else ca.SX(0)
            for term in terms[1:]:
                total = total + term.value(p, values)
            out[name] = values[name] = total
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
    param_names: Iterable[str], axes: str = "wind", tables: Iterable[Any] = ()
) -> Aerodynamics:
    """The terms a deck has, from its parameter paths (``aero.<coefficient>.<key>``).

    ``axes`` (the deck's ``aero.axes``): with ``body`` data, C_L and C_D are derived
    exactly from C_X, C_Y, C_Z (:data:`BODY_DERIVED`), so that everything downstream
    (the longitudinal equations, n/α, the estimates) reads the same names.
    """
    present = set(param_names)
    derived = dict(BODY_DERIVED) if axes == "body" else {}
    by_coefficient: dict[str, list[TableTerm]] = {}
    for table in tables:
        by_coefficient.setdefault(table.coefficient, []).append(TableTerm(table))
    engine = tuple((t.table.name, t) for t in by_coefficient.pop("turbine", ()))
    terms = []
    for coefficient in _ORDER[axes]:
        if coefficient in derived:
            terms.append((coefficient, (derived[coefficient],)))
            continue
        keys = POLYNOMIAL_TERMS[coefficient]
        found = tuple(
            Term(coefficient, key, factors)
            for key, factors in keys.items()
            if f"aero.{coefficient}.{key}" in present
        ) + tuple(by_coefficient.get(coefficient, ()))
        if found or coefficient in LONGITUDINAL or coefficient in ("CX", "CZ"):
            terms.append((coefficient, found))
    return Aerodynamics(axes, tuple(terms), engine)
