"""The deck's schema: every section and key of an aircraft deck, validated strictly.

Plain Python (no CasADi expressions).  The classes below *are* the deck format
(:mod:`symflight.io.deck` loads a file against :class:`DeckSpec` and holds the result);
every numeric value is converted to SI units and radians by its field.  A coefficient
block is one generic schema built from the vocabulary's shorthand keys
(:data:`~symflight.physics.variables.POLYNOMIAL_TERMS`), with its tables and named
``terms:``; ``controls:`` takes the primary controls' limits and any other control by
name (:class:`HeldControl`).
"""

from __future__ import annotations

import functools
import math
import re
import typing
from collections.abc import Mapping
from typing import Annotated, Any

import numpy as np

from symflight.io.aerospec import (
    Reference,
    check_functions,
    check_term_variables,
    function_units,
)
from symflight.io.controlspec import (  # (the ranges re-exported: tests and pickles)
    KIND_DIMENSIONS,
    AileronRange,
    AlphaRange,
    BetaRange,
    Controls,
    ElevatorRange,
    HeldControl,
    HeldFraction,
    HeldNumber,
    RudderRange,
    ThrottleRange,
)
from symflight.io.lawspec import LAW_PATH, ControlLaws
from symflight.io.schema import (
    Choice,
    Field,
    FieldError,
    PlainValidator,
    Quantity,
    Strict,
    leaf_paths,
    model_of,
    model_validator,
)
from symflight.io.units import STANDARD_GRAVITY, QuantityError, parse_quantity
from symflight.physics.eom import names as eom_names
from symflight.physics.tables import Table
from symflight.physics.variables import (
    MAX_POWER,
    POLYNOMIAL_TERMS,
    REQUIRED_KEYS,
    TABLE_VARIABLES,
    abs_of,
)

__all__ = [
    "AileronRange",
    "AlphaRange",
    "BetaRange",
    "ElevatorRange",
    "RudderRange",
    "ThrottleRange",
    "DeckSpec",
    "DeckPaths",
    "Term",
    "HeldControl",
    "HeldFraction",
    "HeldNumber",
    "Controls",
    "leaf_valid",
    "Positive",
    "DECK_PATHS",
    "POSITIVE_PATHS",
    "TURBINE_TABLES",
    "STEADY_TURBINE_TABLES",
    "NO_PROPULSION",
    "AXES_FORCES",
]

Number = Quantity("dimensionless")
Derivative = Quantity("dimensionless")  # per radian; "0.087 /deg" is accepted too


class _PositiveMark:
    """Metadata of a :func:`Positive` field (read by :func:`leaf_valid`)."""


_POSITIVE = _PositiveMark()


@functools.cache
def Positive(dimension: str) -> Any:  # noqa: N802
    """A quantity that must be finite and > 0 (mass, inertia, area, length, thrust ...)."""
    return Annotated[Quantity(dimension, positive=True), _POSITIVE]


def _flag(value: Any) -> bool:
    """``true``/``false`` (also as text, for ``--set``)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.strip().lower() in ("true", "false"):
        return value.strip().lower() == "true"
    if isinstance(value, Mapping):
        found = "a mapping"
    elif isinstance(value, list):
        found = "a list"
    else:
        found = "nothing" if value is None else repr(value)[:60]
    raise ValueError(f"expected true or false, found {found}")


Flag = Annotated[bool, PlainValidator(_flag)]


# --------------------------------------------------------------------------- mass, geometry
class Mass(Strict):
    """``mass``: mass and inertia (body axes; Ixx, Izz, Ixz for the 6-DOF model); ``xcg``
    the CG as a fraction of c aft of the mean chord's leading edge (with ``aero.x_ref``).

    ``nonphysical: true`` keeps moments of inertia that violate the triangle
    inequalities (Ixx + Iyy >= Izz …) as given -- some JSBSim aircraft have them -- where
    they are otherwise refused."""

    m: Positive("mass")
    Iyy: Positive("inertia")
    xcg: Quantity("dimensionless") | None = None
    Ixx: Positive("inertia") | None = None
    Izz: Positive("inertia") | None = None
    Ixz: Quantity("inertia") | None = None
    nonphysical: Flag = False


class Pilot(Strict):
    """``geometry.pilot``: the pilot's station relative to the CG, body axes (x forward,
    y right, z down; lengths), where ``nz_pilot`` and ``ay_pilot`` are read."""

    x: Quantity("length")
    y: Quantity("length") = 0.0
    z: Quantity("length")


class Geometry(Strict):
    """``geometry``: reference area, mean aerodynamic chord, span; optionally the pilot's
    station (:class:`Pilot`)."""

    S: Positive("area")
    c: Positive("length")
    b: Positive("length") | None = None
    pilot: Pilot | None = None


# --------------------------------------------------------------------------- aerodynamics
def _rate_speed(value: Any) -> float | str:
    if value == "airspeed":
        return "airspeed"
    try:
        speed = parse_quantity(value, "speed")
    except ValueError:
        raise ValueError(
            f"expected a speed (e.g. '250 m/s') or 'airspeed', found {value!r}"
        ) from None
    if not (math.isfinite(speed) and speed > 0.0):
        raise ValueError(f"expected a positive speed or 'airspeed', found {value!r}")
    return speed


def _rate_factor(value: Any) -> float:
    if isinstance(value, bool) or value not in (1, 2, "1", "2"):
        raise ValueError(f"expected 1 or 2, found {value!r}")
    return float(value)


class Rates(Strict):
    """``aero.rates``: how rates are made non-dimensional, q̂ = q·ℓ/(k·V*).

    ``length`` ℓ is ``c`` (default) or ``b``; ``factor`` k is 1 or 2; ``speed`` V* is a
    constant reference speed (the course decks: V_ref) or ``airspeed`` (the current V).
    """

    length: Choice("c", "b") = "c"
    factor: Annotated[float, PlainValidator(_rate_factor)] = 1.0
    speed: Annotated[float | str, PlainValidator(_rate_speed)]


OptionalDerivative = Derivative | None


#: what a table term of an aerodynamic coefficient may be a function of (its breakpoints
#: and ``times``): the throttle is the turbine gearing's alone
AERO_TABLE_VARIABLES = tuple(v for v in TABLE_VARIABLES if v != "throttle")


def _check_table_variables(table: Table, allowed: tuple[str, ...], what: str, at: tuple) -> None:
    """Refuse a table whose breakpoints or ``times`` name a variable ``what`` has not, or
    whose ``times`` powers are not 1 … :data:`MAX_POWER` (FieldError at ``at``)."""
    for key in ("breakpoints", "times"):
        for name in getattr(table, key) or {}:
            inner = abs_of(name) or name
            if inner not in allowed and inner in TABLE_VARIABLES:  # (others: DeckSpec's)
                raise FieldError(
                    (*at, key, name),
                    f"expected a variable of {what}: {', '.join(allowed)}; found {name!r}",
                )
    _check_powers(table.times or {}, (*at, "times"))


def _known_variables(table: Table, known: tuple[str, ...], at: tuple) -> None:
    """Refuse a table naming a variable (or ``abs`` of one) that is not ``known``."""
    names = [*table.breakpoints, *(table.times or {}), *(table.units or {})]
    for name in [*names, *(table.symmetry or {})]:
        if (abs_of(name) or name) not in known:
            listed = ", ".join(known)
            raise FieldError(at, f"unknown table variable {name!r}; expected one of: {listed}")


def _held_units(table: Table, held: Mapping[str, HeldControl], at: tuple) -> None:
    """Refuse a table's unit for a declared control (or ``abs`` of one) that is not of the
    control's kind (``deg`` for a fraction, ``%`` for an angle)."""
    for name, unit in (table.units or {}).items():
        control = held.get(abs_of(name) or name)
        if control is None:
            continue
        kind = {"angle": "an angle", "number": "a number"}.get(control.kind, "a fraction")
        try:
            parse_quantity(f"1 {unit}", KIND_DIMENSIONS[control.kind])
        except QuantityError:
            raise FieldError(
                (*at, "units", name),
                f"expected a unit of {kind} (the declared control {abs_of(name) or name} is "
                f"{kind}), found {unit!r}",
            ) from None


def _check_powers(times: Mapping[str, int], at: tuple) -> None:
    for name, power in times.items():
        if not 1 <= power <= MAX_POWER:
            raise FieldError(
                (*at, name),
                f"expected a positive integer power (1 to {MAX_POWER}), found {power}",
            )


def _coefficient_unit(table: Table, at: tuple) -> None:
    """An aerodynamic table's data are coefficients: no unit, or per angle (``/deg``)."""
    if table.data_unit is None:
        return
    try:
        parse_quantity(f"1 {table.data_unit}", "dimensionless")
    except QuantityError:
        raise FieldError(
            (*at, "data_unit"),
            "expected a coefficient's unit (none, or per angle such as '/deg'), found "
            f"{table.data_unit!r}",
        ) from None


class Term(Strict):
    """One named term of a coefficient's ``terms:``: a ``value`` (a number) or a ``table``
    (as a coefficient's ``tables``), times Π variable^power of ``times`` (any variable
    of :mod:`symflight.physics.variables`: ``alpha``, a declared control, ``abs(elevator)``,
    ``CL_squared`` …; checked against the deck's controls by :class:`DeckSpec`)."""

    value: Number | None = None
    table: Table | None = None
    times: dict[str, int] | None = None

    @model_validator(mode="after")
    def _check(self) -> Term:
        if (self.value is None) == (self.table is None):
            found = "both" if self.value is not None else "neither"
            raise ValueError(f"expected a value or a table, found {found}")
        _check_powers(self.times or {}, ("times",))
        if self.table is not None:
            _check_table_variables(
                self.table, AERO_TABLE_VARIABLES, "an aerodynamic table", ("table",)
            )
            _coefficient_unit(self.table, ("table",))
        return self


class _Terms(Strict):
    """A coefficient block: its ``REQUIRED`` derivatives must be given unless it has tables
    or named terms."""

    REQUIRED: typing.ClassVar[tuple[str, ...]] = ()

    @model_validator(mode="after")
    def _required(self) -> Strict:
        if not self.tables and not self.terms:
            for name in type(self).REQUIRED:
                if getattr(self, name) is None:
                    raise FieldError((name,), "missing required key")
        for name, table in (self.tables or {}).items():
            at = ("tables", name)
            _check_table_variables(table, AERO_TABLE_VARIABLES, "an aerodynamic table", at)
            _coefficient_unit(table, at)
        return self


#: the schema class name and words of each coefficient block (its keys and required ones:
#: :data:`~symflight.physics.variables.POLYNOMIAL_TERMS`, ``REQUIRED_KEYS``)
_COEFFICIENTS = {
    "CL": ("CL", "``aero.CL``: C_L = zero + alpha·α + elevator·δp + q·q̂ + alphadot·α̂̇"),
    "CD": ("CD", "``aero.CD``: the polar C_D = zero + k1·C_L + k2·C_L²"),
    "Cm": ("Cm", "``aero.Cm``: C_m = zero + alpha·α + elevator·δp + q·q̂ + alphadot·α̂̇"),
    "CY": ("SideForce", "``aero.CY``: C_Y = zero + beta·β + p·p̂ + r·r̂ + aileron·δa + rudder·δr"),
    "Cl": ("RollingMoment", "``aero.Cl``: C_l = zero + beta·β + p·p̂ + r·r̂ + aileron·δa + …"),
    "Cn": ("YawingMoment", "``aero.Cn``: C_n = zero + beta·β + p·p̂ + r·r̂ + aileron·δa + …"),
    "CX": ("BodyX", "``aero.CX`` (body axes): C_X = zero + alpha·α + elevator·δp + q·q̂ + …"),
    "CZ": ("BodyZ", "``aero.CZ`` (body axes): C_Z = zero + alpha·α + elevator·δp + q·q̂ + …"),
}


def _coefficient_schema(coefficient: str) -> type[Strict]:
    """The schema of one coefficient block, from its shorthand keys: a key it requires is
    optional (None) so that tables or terms may stand for it; the others default to 0."""
    name, doc = _COEFFICIENTS[coefficient]
    required = REQUIRED_KEYS[coefficient]
    annotations: dict[str, Any] = {}
    namespace: dict[str, Any] = {"REQUIRED": required, "__module__": __name__}
    for key in POLYNOMIAL_TERMS[coefficient]:
        annotations[key] = OptionalDerivative if key in required else Derivative
        namespace[key] = None if key in required else 0.0
    annotations["tables"] = dict[str, Table] | None
    annotations["terms"] = dict[str, Term] | None
    namespace.update(tables=None, terms=None, __annotations__=annotations)
    namespace["__doc__"] = f"{doc} (+ tables, + named terms)."
    cls = type(name, (_Terms,), namespace)
    cls.__qualname__ = name
    return cls


CL, CD, Cm, SideForce, RollingMoment, YawingMoment, BodyX, BodyZ = (
    _coefficient_schema(c) for c in _COEFFICIENTS
)


class Function(Strict):
    """One named function of ``aero.functions``: a dimensionless sum of ``terms`` (each a
    :class:`Term`, as a coefficient's), evaluated before the coefficients; its name is a
    variable of any term after it and may be a table's breakpoint variable."""

    terms: dict[str, Term]

    @model_validator(mode="after")
    def _some(self) -> Function:
        if not self.terms:
            raise FieldError(("terms",), "expected at least one term, found none")
        return self


#: the force coefficients each choice of ``aero.axes`` needs
AXES_FORCES = {"wind": ("CL", "CD"), "body": ("CX", "CZ")}


class Aero(Strict):
    """``aero``: coefficient derivatives by coefficient, then by variable.

    Each coefficient block takes its shorthand keys (``alpha``, ``q`` …), ``tables`` and
    named ``terms`` (:class:`Term`: ``{flap: {value: 0.9, times: {flap: 1}}}``); all are
    terms of one sum (:mod:`symflight.physics.aero`).

    ``axes`` says which force coefficients the data give: ``wind`` (default) lift and
    drag ``CL``, ``CD`` (and the side force ``CY``) in wind axes, or ``body`` the
    body-axis ``CX``, ``CZ`` (and ``CY``); the moments ``Cl``, ``Cm``, ``Cn`` are body
    axes either way.  The lateral-directional ``CY``, ``Cl``, ``Cn`` are needed by the
    6-DOF model only (their rates p̂ = p·b/(kV*), r̂ = r·b/(kV*) use the span).
    ``x_ref`` is the point the moment data are referred to, as a fraction of c
    aft of the leading edge of the mean chord; with ``mass.xcg`` the moments are
    transferred to the CG exactly (r × F).  ``reference`` (:class:`Reference`) gives that
    point in 3-D instead, from the CG (not with ``x_ref``).  ``functions``
    (:class:`Function`) are named dimensionless functions, sums of terms.
    """

    axes: Choice("wind", "body") = "wind"
    rates: Rates
    CL: CL | None = None
    CD: CD | None = None
    CX: BodyX | None = None
    CZ: BodyZ | None = None
    Cm: Cm
    CY: SideForce | None = None
    Cl: RollingMoment | None = None
    Cn: YawingMoment | None = None
    x_ref: Quantity("dimensionless") | None = None
    reference: Reference | None = None
    functions: dict[str, Function] | None = None

    @model_validator(mode="after")
    def _one_reference(self) -> Aero:
        if self.reference is not None and self.x_ref is not None:
            raise FieldError(
                ("reference",),
                "expected either reference (from the CG) or x_ref (a fraction of c), found both",
            )
        return self

    @model_validator(mode="after")
    def _forces(self) -> Aero:
        need, other = AXES_FORCES[self.axes], AXES_FORCES["body" if self.axes == "wind" else "wind"]
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(
                f"expected {' and '.join(need)} with axes: {self.axes} (or axes: "
                f"{'body' if self.axes == 'wind' else 'wind'} with {' and '.join(other)}), "
                f"found no {missing[0]}"
            )
        extra = [k for k in other if getattr(self, k) is not None]
        if extra:
            raise ValueError(
                f"expected {' and '.join(need)} with axes: {self.axes}, found {extra[0]} too "
                f"(a {'body' if self.axes == 'wind' else 'wind'}-axis coefficient)"
            )
        return self


# --------------------------------------------------------------------------- propulsion
#: the thrust tables of a turbine, and the throttle gearing
TURBINE_TABLES = ("idle", "military", "maximum", "gearing")


def _thrust_unit(table: Table, key: str) -> None:
    try:
        parse_quantity(f"1 {table.data_unit or 'N'}", "force")
    except QuantityError as exc:
        raise FieldError((key, "data_unit"), str(exc)) from None


class Turbine(Strict):
    """``propulsion.turbine``: the engine of Stevens & Lewis (and the shape of JSBSim's).

    ``idle``, ``military``, ``maximum``: thrust tables of Mach and H (``data_unit`` the
    force unit, e.g. lbf); ``gearing``: the commanded power level (percent) as a table of
    the throttle (the book's 64.94·δt to 0.77, then 217.38·δt − 117.38).  The power level
    is a state (``power``, percent) that follows the command with the book's lag (PDOT):
    below and above 50 % the thrust interpolates between idle and military, military and
    maximum.
    """

    idle: Table
    military: Table
    maximum: Table
    gearing: Table

    @model_validator(mode="after")
    def _check(self) -> Turbine:
        for key in TURBINE_TABLES:
            _known_variables(getattr(self, key), tuple(TABLE_VARIABLES), (key,))
        for key in TURBINE_TABLES[:3]:
            table = getattr(self, key)
            if not set(table.breakpoints) <= {"Mach", "H"}:
                raise FieldError((key, "breakpoints"), "expected a table of Mach and H")
            _check_table_variables(table, ("Mach", "H"), "a thrust table", (key,))
            _thrust_unit(table, key)
        if list(self.gearing.breakpoints) != ["throttle"]:
            raise FieldError(("gearing", "breakpoints"), "expected a table of throttle")
        _check_table_variables(self.gearing, ("throttle",), "the gearing", ("gearing",))
        _coefficient_unit(self.gearing, ("gearing",))
        return self


STEADY_TURBINE_TABLES = ("idle", "military")  # (JSBSim's IdleThrust and MilThrust)


class SteadyTurbine(Strict):
    """``propulsion.steady_turbine``: ``count`` JSBSim turbines at steady N2 (``milthrust``
    a force, ``bleed`` the fraction lost, ``idle``, ``military`` dimensionless tables of Mach
    and H): :func:`symflight.physics.propulsion.steady_turbine_thrust`."""

    milthrust: Quantity("force", positive=True)  # (not among POSITIVE_PATHS: as the tables)
    count: Quantity("dimensionless", positive=True) = 1.0
    bleed: Number = 0.0
    idle: Table
    military: Table

    @model_validator(mode="after")
    def _check(self) -> SteadyTurbine:
        whole, fraction = self.count == int(self.count), 0.0 <= self.bleed < 1.0
        wanted = ("a whole number of engines", "a fraction 0 <= bleed < 1")
        for key, ok, want in zip(("count", "bleed"), (whole, fraction), wanted, strict=True):
            if not ok:
                raise FieldError((key,), f"expected {want}, found {getattr(self, key):g}")
        for key, table in ((k, getattr(self, k)) for k in STEADY_TURBINE_TABLES):
            _known_variables(table, tuple(TABLE_VARIABLES), (key,))
            if not set(table.breakpoints) <= {"Mach", "H"} or table.times:
                raise FieldError((key, "breakpoints"), "expected a table of Mach and H")
            _coefficient_unit(table, (key,))
        return self


_POWER_LAW = ("T_max", "V_0", "n_V", "n_rho")


class Propulsion(Strict):
    """``propulsion``: T = throttle·T_max·(ρ/rho_0)^n_rho·(V/V_0)^n_V, inclined alpha_F;
    or a ``turbine`` (power lag) or ``steady_turbine`` (JSBSim's), along the same line; none
    without ``propulsion`` (:data:`NO_PROPULSION`: no thrust, the throttle has no effect).

    ``reverse: true`` declares reverse thrust: only then may ``controls.throttle.min``
    be below 0 (a negative throttle is a negative thrust).
    """

    T_max: Positive("force") | None = None
    rho_0: Positive("density") = 1.225
    V_0: Positive("speed") | None = None
    n_V: Number | None = None
    n_rho: Number | None = None
    turbine: Turbine | None = None
    steady_turbine: SteadyTurbine | None = None
    alpha_F: Quantity("angle") = 0.0
    beta_F: Quantity("angle") = 0.0
    x_F: Quantity("length") = 0.0
    y_F: Quantity("length") = 0.0
    z_F: Quantity("length") = 0.0
    h_x: Quantity("angular_momentum") = 0.0  # the engine rotor's, along body x (6-DOF)
    reverse: Flag = False

    @model_validator(mode="after")
    def _model(self) -> Propulsion:
        if self.turbine is not None and self.steady_turbine is not None:
            raise FieldError(("steady_turbine",), "expected one engine model, found turbine too")
        if self.turbine is None and self.steady_turbine is None:
            for name in _POWER_LAW:
                if getattr(self, name) is None:
                    raise FieldError((name,), "missing required key")
        return self

    @property
    def engine(self) -> str:
        """``turbine``, ``steady_turbine``, ``power_law`` or ``none`` (no ``propulsion``)."""
        kinds = [k for k in ("turbine", "steady_turbine") if getattr(self, k) is not None]
        return kinds[0] if kinds else "none" if self.T_max is None else "power_law"


#: an engine-less deck's ``propulsion`` (the key omitted): every key at its default, no engine
NO_PROPULSION: Propulsion = object.__new__(Propulsion)
NO_PROPULSION.__dict__.update((n, f.value_default()) for n, f in Propulsion.model_fields.items())


class Limits(Strict):
    """``limits``: the ranges of angle of attack (−10°…20° by default) and sideslip
    (±30°, 6-DOF) the trim may use."""

    alpha: AlphaRange = AlphaRange()
    beta: BetaRange = BetaRange()


class Atmosphere(Strict):
    """``atmosphere``: the ISA 1976 (``model: standard``); altitude H taken as geopotential
    (default) or geometric.  ``model: stevens_lewis`` is the simple atmosphere of Stevens &
    Lewis's F-16 code, what the book's printed checks were computed with; ``jsbsim`` JSBSim's."""

    altitude: Choice("geopotential", "geometric") = "geopotential"
    model: Choice("standard", "stevens_lewis", "jsbsim") = "standard"


class Environment(Strict):
    """``environment``: the local acceleration of gravity g (default g_n = 9.80665 m/s²).

    Every weight m·g of the models is p["environment.gravity"]; the atmosphere keeps the
    1976 standard's own g0 in its hydrostatic formulas (a constant of the standard).
    """

    gravity: Positive("acceleration") = STANDARD_GRAVITY


class FlyingQualities(Strict):
    """``flying_qualities``: MIL-F-8785C airplane class and flight-phase category defaults."""

    airplane_class: Choice("I", "II-L", "II-C", "III", "IV") = Field("I", alias="class")
    category: Choice("A", "B", "C") = "B"


def _model_name(value: Any) -> str:
    """A registered model plug-in (:func:`symflight.physics.eom.register`)."""
    return Choice(*eom_names()).__metadata__[0].func(value)


class DeckSpec(Strict):
    """The whole deck, top level."""

    name: str
    description: str = ""
    model: Annotated[str, PlainValidator(_model_name)] = "longitudinal"
    mass: Mass
    geometry: Geometry
    aero: Aero
    propulsion: Propulsion = NO_PROPULSION
    controls: Controls = Controls()
    limits: Limits = Limits()
    atmosphere: Atmosphere = Atmosphere()
    environment: Environment = Environment()
    flying_qualities: FlyingQualities = FlyingQualities()
    #: ``control_laws`` (:mod:`symflight.io.lawspec`): an optional section, validated
    #: beside the fields (so that the messages listing the deck's keys stay as they were)
    control_laws: typing.ClassVar[ControlLaws | None] = None

    @classmethod
    def _validate(cls, tree: Any, loc: tuple, errors: list) -> Any:
        if isinstance(tree, cls) or not isinstance(tree, Mapping) or "control_laws" not in tree:
            return super()._validate(tree, loc, errors)
        laws = ControlLaws._validate(tree["control_laws"], (*loc, "control_laws"), errors)
        rest = {k: v for k, v in tree.items() if k != "control_laws"}
        instance = super()._validate(rest, loc, errors)
        if instance is not None and laws is not None:
            object.__setattr__(instance, "__dict__", {**instance.__dict__, "control_laws": laws})
        return instance

    def model_dump(self, *, by_alias: bool = False) -> dict[str, Any]:
        """The fields, then the control laws where the deck has them (as in files)."""
        fields = type(self).model_fields
        out = {
            ((fields[k].alias if k in fields else None) or k) if by_alias else k: (
                v.model_dump(by_alias=by_alias) if isinstance(v, Strict) else v
            )
            for k, v in self.__dict__.items()
        }
        return out

    @model_validator(mode="after")
    def _functions(self) -> DeckSpec:
        """The functions' names (:func:`~symflight.io.aerospec.check_functions`: no
        variable's, coefficient's or declared control's, no cycle)."""
        check_functions(self.aero, self.controls.held)
        return self

    @model_validator(mode="after")
    def _table_variables(self) -> DeckSpec:
        """Every variable of an aerodynamic table is the vocabulary's, a declared control or
        a function (dimensionless: no unit)."""
        held = self.controls.held
        functions = tuple(self.aero.functions or {})
        known = (*TABLE_VARIABLES, *held, *functions)
        for coefficient, at, table in _aero_tables(self.aero):
            where = ("aero", *coefficient.split("."), *at)
            _known_variables(table, known, where)
            _held_units(table, held, where)
            function_units(table, functions, where)
        return self

    @model_validator(mode="after")
    def _term_variables(self) -> DeckSpec:
        """Every variable of a named term's ``times`` is the vocabulary's, a declared
        control's or a function's (:func:`~symflight.io.aerospec.check_term_variables`)."""
        check_term_variables(self.aero, self.controls.held)
        return self


def _aero_tables(aero: Aero) -> list[tuple[str, tuple[str, ...], Table]]:
    """``(coefficient, key path below it, table)`` of every coefficient's tables and named
    terms' tables, and the functions' (coefficient ``functions.<name>``)."""
    out = [
        (f"functions.{f}", ("terms", name, "table"), term.table)
        for f, function in (aero.functions or {}).items()
        for name, term in function.terms.items()
        if term.table is not None
    ]
    for coefficient in POLYNOMIAL_TERMS:
        block = getattr(aero, coefficient)
        if block is None:
            continue
        out += [(coefficient, ("tables", n), t) for n, t in (block.tables or {}).items()]
        for name, term in (block.terms or {}).items():
            if term.table is not None:
                out.append((coefficient, ("terms", name, "table"), term.table))
    return out


class DeckPaths(tuple):
    """The dotted key paths of a deck's schema; ``in`` also accepts the paths of what a
    deck names itself: a declared control's ``controls.<name>.min`` (``max``, ``value``,
    ``kind``) and a named term's ``aero.<coefficient>.terms.<name>.value`` (or its
    table's ``….table.scale``), a function's term's ``aero.functions.<f>.terms.<name>.value``
    (``….table.scale``)."""

    __slots__ = ()
    _NAMED = re.compile(
        r"controls\.(?!(?:throttle|elevator|aileron|rudder)\.)[A-Za-z_]\w*\.(min|max|value|kind)"
        r"|aero\.(?:"
        + "|".join(POLYNOMIAL_TERMS)
        + r")\.terms\.[A-Za-z_]\w*\.(?:value|table\.scale)"
        r"|aero\.functions\.[A-Za-z]\w*\.terms\.[A-Za-z_]\w*\.(?:value|table\.scale)"
    )

    def __contains__(self, path: object) -> bool:
        if tuple.__contains__(self, path):
            return True
        if isinstance(path, str) and LAW_PATH.fullmatch(path) is not None:
            return True  # (a control law's number: symflight.io.lawspec)
        return isinstance(path, str) and self._NAMED.fullmatch(path) is not None


#: every valid dotted key path of a deck (see :class:`DeckPaths`)
DECK_PATHS: DeckPaths = DeckPaths(leaf_paths(DeckSpec))


def _positive_paths(model: Any, prefix: str = "") -> list[str]:
    out = []
    for name, info in model.model_fields.items():
        path = f"{prefix}{info.alias or name}"
        sub = model_of(info.annotation)
        if sub is not None:
            out.extend(_positive_paths(sub, path + "."))
        elif _POSITIVE in [*info.metadata, *_metadata(info.annotation)]:
            out.append(path)
    return out


def _metadata(annotation: Any) -> list[Any]:
    found = list(getattr(annotation, "__metadata__", ()))
    for arg in typing.get_args(annotation):
        found.extend(_metadata(arg))
    return found


#: the deck paths whose values must be > 0 (the :func:`Positive` fields)
POSITIVE_PATHS: frozenset[str] = frozenset(_positive_paths(DeckSpec))


def leaf_valid(path: str, values: Any) -> Any:
    """Which of ``values`` (SI, a float or an array) the field ``path`` accepts (vectorised).

    The same rules as the schema's field (finite; > 0 for :data:`POSITIVE_PATHS`), for
    values that did not come through it, such as a study's random draws.
    """
    values = np.asarray(values, dtype=float)
    ok = np.isfinite(values)
    if path in POSITIVE_PATHS:
        ok &= values > 0.0
    return ok
