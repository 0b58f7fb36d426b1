"""The declaration of a model plug-in: one object that every later stage reads.

A model (the equations of motion of :mod:`symflight.physics.eom.longitudinal`, a 6-DOF body
model, or a small model written in a test) is one :class:`ModelSpec`: its states,
controls and outputs (:class:`Signal`: name, SI unit, display unit, label), the
flight-condition vocabulary (:class:`ConditionVar`), its mode families
(:class:`ModeFamily`), the default and preset state selections, the trims it
supports (:class:`TrimSpec`: which condition values are given, which unknowns are
solved for, how the state is assembled and what the scaled residual is), the
flying-quality criteria and approximations that apply, and the time responses a
report shows.  Labels, units, column lists and mode families everywhere else come
from it; nothing downstream names a model's states by hand.

Plain Python: the callables receive and return CasADi expressions, but this module
does not import CasADi.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from symflight.io.units import DIMENSIONS

__all__ = [
    "Signal",
    "Bounds",
    "ConditionVar",
    "ModeFamily",
    "Unknown",
    "TrimSpec",
    "Response",
    "ModelSpec",
    "ROLES",
    "variant_of",
]

#: display unit -> factor from the SI unit it shows (value_shown = value_SI * factor)
DISPLAY_FACTORS: dict[tuple[str, str], float] = {
    ("rad", "deg"): 180.0 / math.pi,
    ("rad/s", "deg/s"): 180.0 / math.pi,
    ("-", "%"): 100.0,
    ("N", "kN"): 1e-3,
}


#: what a model may declare a signal for (:attr:`ModelSpec.roles`), and who reads it; a
#: part that needs a role the model does not declare is left out or shown without it
ROLES: dict[str, str] = {
    "airspeed": "the true airspeed V (m/s): the report's mode shapes show speeds divided "
    "by it, lengths times |λ|/V (without it: speeds in m/s, lengths times |λ|)",
    "n_alpha": "the load factor per angle of attack n/α (g/rad), the criteria's n_alpha: "
    "without it the short-period frequency (CAP) is not assessed, with a line saying so",
}


#: the unit a condition value is shown in (angles and rates in degrees)
_CONDITION_DISPLAY = {"rad": "deg", "rad/s": "deg/s"}


@dataclass(frozen=True)
class Signal:
    """A named signal (state, control or output) with its units and words.

    Attributes
    ----------
    name : str
        The name used in vectors, JSON, columns and options (``alpha``).
    unit : str
        SI unit (``rad``; ``-`` for dimensionless).
    label : str
        Words for people (``angle of attack``).
    symbol : str
        Unicode symbol for text (``α``); the name if empty.
    tex : str
        Its axis label (matplotlib mathtext allowed: ``angle of attack $\\alpha$``); the
        name if empty.
    display : str
        The unit people read it in (``deg``); the SI unit if empty.
    """

    name: str
    unit: str
    label: str
    symbol: str = ""
    tex: str = ""
    display: str = ""

    @property
    def text(self) -> str:
        """The symbol for text (the name if none was declared)."""
        return self.symbol or self.name

    @property
    def shown_unit(self) -> str:
        """The unit people read (``deg`` for an angle in rad)."""
        return self.display or self.unit

    def shown(self, value: float) -> float:
        """``value`` (SI) in :attr:`shown_unit`."""
        return value * DISPLAY_FACTORS.get((self.unit, self.shown_unit), 1.0)


@dataclass(frozen=True)
class Bounds:
    """The declared range of a condition value (SI), checked by its one parser.

    Attributes
    ----------
    minimum, maximum : float or None
        The ends (None: unbounded on that side).
    exclusive : bool
        The ends themselves are invalid (``minimum < v < maximum``); otherwise they
        are valid (``minimum <= v <= maximum``).
    text : str
        What is expected, in the message (``|gamma| < 90 deg``); default: the range
        written out (``from -5000 m to 84852 m``).
    note : str
        Why, in parentheses after it (``the 1976 standard atmosphere, geopotential``).
    """

    minimum: float | None = None
    maximum: float | None = None
    exclusive: bool = False
    text: str = ""
    note: str = ""

    def contains(self, value: float) -> bool:
        """Whether ``value`` (SI) is inside the range."""
        if self.exclusive:
            below = self.minimum is not None and not value > self.minimum
            above = self.maximum is not None and not value < self.maximum
        else:
            below = self.minimum is not None and not value >= self.minimum
            above = self.maximum is not None and not value <= self.maximum
        return not (below or above)


@dataclass(frozen=True)
class ConditionVar:
    """One flight-condition value a trim may take (``V``, ``H``, ``gamma`` …).

    Attributes
    ----------
    name : str
    dimension : str
        A key of :data:`symflight.io.units.DIMENSIONS` (``speed``): what units it takes.
    label : str
        Words (``true airspeed``).
    default : float or None
        Value when not given (SI); None means required.
    positive : bool
        Only values > 0 are valid (an airspeed).
    symbol, tex : str
        As :class:`Signal`.
    bounds : Bounds or callable or None
        The valid range, or ``bounds(options) -> Bounds | None`` when it depends on the
        deck's structural options (the altitude range of the atmosphere depends on
        ``altitude``: geopotential or geometric).  None: any finite value.
    """

    name: str
    dimension: str
    label: str
    default: float | None = None
    positive: bool = False
    symbol: str = ""
    tex: str = ""
    bounds: Bounds | Callable[[Mapping[str, Any]], Bounds | None] | None = None

    def bounds_for(self, options: Mapping[str, Any] | None = None) -> Bounds | None:
        """The valid range for a deck's structural ``options`` (the model's defaults if None)."""
        if self.bounds is None or isinstance(self.bounds, Bounds):
            return self.bounds
        return self.bounds(options or {})

    @property
    def unit(self) -> str:
        """The SI unit of the value."""
        return DIMENSIONS[self.dimension][2]

    @property
    def required(self) -> bool:
        return self.default is None


@dataclass(frozen=True)
class ModeFamily:
    """A kind of mode, recognised by the states that dominate its eigenvectors.

    Attributes
    ----------
    name : str
        ``short_period``: the mode's name in JSON, columns and reports.
    title : str
        Words (``short period``).
    states : tuple of str
        States whose participation marks the family.
    capacity : int
        How many eigenvalues it holds (2 for an oscillation, 1 for a real root).
    tex : str
        Its words in axis labels (``short-period``); the title if empty.
    kind : {"any", "real", "oscillatory"}
        The roots it may take: ``real`` roots only (the roll subsidence and the spiral),
        an ``oscillatory`` pair only (the coupled roll-spiral), or ``any``.
    ratios : tuple of (str, str, str)
        Eigenvector ratios reported with the mode: ``(figure, state, state)``, e.g.
        ``("phi_beta", "phi", "beta")`` for the Dutch roll's |φ/β|.
    axes : tuple of (str, str, str)
        ``(angle, x_rate, z_rate)``: measure the family's participation with the two body
        rates turned by the trim value of ``angle`` about the y-axis, ω_x' = x cos a +
        z sin a and ω_z' = −x sin a + z cos a (``("alpha", "p", "r")``: stability axes,
        p_s about the velocity vector and r_s about the stability z-axis, the vertical in
        level flight).  Empty: the states as they are.
    about : str
        ``x_rate`` or ``z_rate`` of ``axes`` (or empty): the family's score is its states'
        participation times the share of rotation about that turned axis,
        P(ω_about)/(P(ω_x') + P(ω_z')).  Two families about the two axes score
        complementary shares, so that of two real roots the one that rolls most about
        the velocity vector is the roll subsidence and the other the spiral, whatever
        their order.
    """

    name: str
    title: str
    states: tuple[str, ...]
    capacity: int
    tex: str = ""
    kind: str = "any"
    ratios: tuple[tuple[str, str, str], ...] = ()
    axes: tuple[str, ...] = ()
    about: str = ""


@dataclass(frozen=True)
class Unknown:
    """One value a trim solves for (a state or a control).

    Its bounds are the deck's ``controls.<name>.min/max`` for a control and
    ``limits.<name>.min/max`` for a state (:meth:`ModelSpec.bounds_paths`).

    Attributes
    ----------
    name : str
    guess : float
        Starting value when the trim has no estimate of its own.
    relaxed : tuple of float
        Bounds of the re-solve that explains an infeasible trim (wide, not infinite).
    diverged : float
        During Newton, |value| beyond this counts as divergence.
    limits : tuple of float, optional
        Fixed bounds (SI) for an unknown the deck has no limits for (the bank and pitch
        angles of a 6-DOF trim, a turn rate); None: the deck's.
    """

    name: str
    guess: float
    relaxed: tuple[float, float]
    diverged: float
    limits: tuple[float, float] | None = None


Expr = Any  # a CasADi expression (SX)
Exprs = Mapping[str, Expr]


@dataclass(frozen=True)
class TrimSpec:
    """A trim as data: what is given, what is solved for, and the equations.

    Attributes
    ----------
    name : str
        ``steady`` (level flight and climbs) …
    title : str
        Words for people.
    given : tuple of str
        The condition names it takes (a subset of the model's conditions).
    unknowns : tuple of Unknown
        What is solved for, in the order of the unknowns vector ``z``.
    assemble : callable
        ``assemble(z, condition, p) -> (x, u)``: dicts of expressions by name from the
        unknowns, the condition and the deck parameters (states and controls not
        named are 0).
    residual : callable
        ``residual(x, u, p, xdot) -> SX``: the scaled equilibrium equations (as many as
        unknowns), zero at the trim.
    guess : callable or None
        ``guess(condition, p, options, aero) -> {unknown: expr}``: a close starting
        point from the model's own equations (``aero`` evaluates the coefficients).
    constraints : callable or None
        ``constraints(outputs, condition) -> SX``: equations on the model's outputs
        besides the equilibrium (the flight-path angle of a 6-DOF trim, a centred
        slip ball, a load factor), scaled, appended to ``residual``.
    required : tuple of str
        The given names that must be present for this trim to be chosen (default: the
        given names without a default); see :meth:`ModelSpec.trim_for`.
    """

    name: str
    title: str
    given: tuple[str, ...]
    unknowns: tuple[Unknown, ...]
    assemble: Callable[[Exprs, Exprs, Exprs], tuple[dict[str, Expr], dict[str, Expr]]]
    residual: Callable[[Exprs, Exprs, Exprs, Exprs], Expr]
    guess: Callable[[Exprs, Exprs, Mapping[str, Any], Any], dict[str, Expr]] | None = None
    constraints: Callable[[Exprs, Exprs], Expr] | None = None
    required: tuple[str, ...] | None = None

    @functools.cached_property
    def unknown_names(self) -> tuple[str, ...]:
        return tuple(k.name for k in self.unknowns)


@dataclass(frozen=True)
class Response:
    """A time response a report shows: an initial perturbation or a held control step.

    Attributes
    ----------
    name : str
        Key of the response (``alpha``): file ``response_<name>.csv``.
    title : str
        Figure and section title.
    size : callable
        ``size(op, lin) -> ({state: δx0}, {control: step})``, optionally with a third item
        ``{control: (δ, width)}`` of pulses, or None when it does not apply (a state not in
        the linear model).
    states : tuple of str
        The states its figure shows (default: the model's ``response_states``).
    """

    name: str
    title: str
    size: Callable[[Any, Any], tuple[dict[str, float], dict[str, float]] | None]
    states: tuple[str, ...] = ()


@dataclass(frozen=True)
class ModelSpec:
    """The declaration of a model plug-in (see the module docstring).

    Attributes
    ----------
    name : str
        The deck's ``model`` value (``longitudinal``).
    title : str
        Words for people.
    states, controls, outputs : tuple of Signal
        In vector order.  ``outputs`` are the named auxiliary signals of ``equations``.
    conditions : tuple of ConditionVar
        Every flight-condition value any of its trims takes.
    mode_families : tuple of ModeFamily
    default_states : tuple of str
        The states of a linear model unless the user says otherwise.
    state_presets : mapping
        ``{preset: states}`` accepted by ``--states`` besides explicit lists.
    trims : tuple of TrimSpec
        The first is the default.
    equations : callable
        ``equations(x, u, p, options, aero) -> (xdot, outputs)``: dicts of expressions
        by name; ``aero`` is the deck's :class:`symflight.physics.aero.Aerodynamics`.
    requires : tuple of str
        Deck paths that must be set for this model (checked when it is built).
    criteria : tuple of str or None
        An explicit restriction: the names in :data:`symflight.criteria.CRITERIA` it
        judges, in order.  None (the default): every registered criterion whose inputs
        the model declares (its mode families and their figures, its outputs and roles,
        its responses), in registration order -- :func:`symflight.criteria.model_criteria`,
        which every consumer reads.
    approximations : callable or None
        ``approximations(outputs, params) -> {name: array}`` (vectorised), see
        :mod:`symflight.physics.eom.approximations`.
    responses : tuple of Response
        The report's time responses.
    trim_table : tuple of str
        The conditions, states, controls and outputs a report's trim table shows, in
        order (default: the conditions, then the trim's unknowns).
    response_states : tuple of str
        The states a time-response figure plots (default: the first four default states).
    exclusive : tuple of tuple of str
        Groups of condition names of which at most one may be given (the speeds ``V``,
        ``Mach``, ``EAS``, ``CAS``; a turn's ``turn_rate``, ``phi``, ``n``).
    roles : mapping of str to str
        ``{role: signal}``: which state or output is the airspeed and n/α (the keys of
        :data:`ROLES`), e.g. ``{"airspeed": "V", "n_alpha": "n_alpha"}``.  The report and
        the criteria read these values through :meth:`role` only; a criterion input that
        is a role (``n_alpha``) is the signal declared for it, any other the output of that
        name.  A role left out is one the model does not provide (a body-axis model has no
        V state and may declare its airspeed output; a model without n/α gets no CAP).
    linear_outputs : tuple of Signal
        Signals ``equations`` returns besides :attr:`outputs` that a linear model may take
        as outputs (``nz``, ``nz_pilot``, ``gamma_dot`` …: ``linearize(op, outputs=...)``,
        ``--outputs``), but that are not among the trim's outputs (its record, the trim
        table and a study's columns keep :attr:`outputs`).  Every state, every output and
        these are the choices (:attr:`linear_output_choices`).
    pilot_outputs : tuple of str
        The names of :attr:`linear_outputs` read at the pilot's station: asked for, they
        need the deck's ``geometry.pilot``.
    """

    name: str
    title: str
    states: tuple[Signal, ...]
    controls: tuple[Signal, ...]
    outputs: tuple[Signal, ...]
    conditions: tuple[ConditionVar, ...]
    mode_families: tuple[ModeFamily, ...]
    default_states: tuple[str, ...]
    trims: tuple[TrimSpec, ...]
    equations: Callable[..., tuple[dict[str, Expr], dict[str, Expr]]]
    state_presets: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    requires: tuple[str, ...] = ()
    criteria: tuple[str, ...] | None = None
    approximations: Callable[..., dict[str, Any]] | None = None
    responses: tuple[Response, ...] = ()
    trim_table: tuple[str, ...] = ()
    response_states: tuple[str, ...] = ()
    exclusive: tuple[tuple[str, ...], ...] = ()
    roles: Mapping[str, str] = field(default_factory=dict)
    linear_outputs: tuple[Signal, ...] = ()
    pilot_outputs: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        unknown = sorted(set(self.roles) - set(ROLES))
        if unknown:
            raise ValueError(f"unknown role(s) {unknown}; expected some of {sorted(ROLES)}")

    # ------------------------------------------------------------------ lookups
    @functools.cached_property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states)

    @functools.cached_property
    def control_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.controls)

    @functools.cached_property
    def output_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.outputs)

    @functools.cached_property
    def linear_output_names(self) -> tuple[str, ...]:
        """The names of :attr:`linear_outputs`."""
        return tuple(s.name for s in self.linear_outputs)

    @functools.cached_property
    def linear_output_choices(self) -> tuple[Signal, ...]:
        """What a linear model may take as outputs: every state (as an output of itself),
        every output and every :attr:`linear_outputs` signal, once each, in that order
        (the longitudinal model's state ``gamma`` is the state, the 6-DOF's the output)."""
        found: dict[str, Signal] = {}
        for s in (*self.states, *self.outputs, *self.linear_outputs):
            found.setdefault(s.name, s)
        return tuple(found.values())

    @functools.cached_property
    def condition_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.conditions)

    @property
    def default_trim(self) -> TrimSpec:
        return self.trims[0]

    def signal(self, name: str) -> Signal:
        """The state, control or output called ``name``."""
        for group in (self.states, self.controls, self.outputs, self.linear_outputs):
            for s in group:
                if s.name == name:
                    return s
        raise KeyError(name)

    def units(self) -> dict[str, str]:
        """``{name: the unit people read it in}`` (``deg``, ``%``; ``-`` for a plain number)
        of every state, control and output: how a one-line condition shows a held control
        (an angle in degrees, a fraction in %, a ``kind: number`` as it is)."""
        groups = (self.states, self.controls, self.outputs)
        return {s.name: s.shown_unit for g in groups for s in g}

    def condition(self, name: str) -> ConditionVar:
        """The condition value called ``name``."""
        for c in self.conditions:
            if c.name == name:
                return c
        raise KeyError(name)

    def family(self, name: str) -> ModeFamily:
        """The mode family called ``name``."""
        for f in self.mode_families:
            if f.name == name:
                return f
        raise KeyError(name)

    def role(self, name: str) -> str | None:
        """The state or output the model declares for role ``name`` (``airspeed`` ->
        ``V``), or None when it declares none (see :data:`ROLES`)."""
        return self.roles.get(name)

    def bounds_paths(self, name: str) -> tuple[str, str]:
        """Deck paths of the min and max of a trim unknown (control or state)."""
        base = f"controls.{name}" if name in self.control_names else f"limits.{name}"
        return f"{base}.min", f"{base}.max"

    def families_for(self, states: tuple[str, ...] | list[str]) -> tuple[ModeFamily, ...]:
        """The families that can be labelled with these states (a state of theirs is kept)."""
        return tuple(f for f in self.mode_families if any(s in states for s in f.states))

    def record(self) -> dict[str, Any]:
        """The declaration as JSON-ready data (what reports read their labels from)."""

        def sig(s: Signal | ConditionVar) -> dict[str, str]:
            unit = s.unit
            shown = s.shown_unit if isinstance(s, Signal) else _CONDITION_DISPLAY.get(unit, unit)
            return {
                "name": s.name,
                "label": s.label,
                "symbol": s.symbol or s.name,
                "unit": unit,
                "display": shown,
            }

        table = self.trim_table or (*self.condition_names, *self.default_trim.unknown_names)
        return {
            "name": self.name,
            "title": self.title,
            "signals": {
                s.name: sig(s)
                for s in (*self.conditions, *self.states, *self.controls, *self.outputs)
            },
            "families": [{"name": f.name, "title": f.title} for f in self.mode_families],
            "criteria": None if self.criteria is None else list(self.criteria),
            "trim_table": list(table),
            **(
                {"state_presets": {k: list(v) for k, v in self.state_presets.items()}}
                if self.state_presets
                else {}
            ),
        }

    def trim_for(self, names: Any) -> TrimSpec:
        """The trim a condition with these given ``names`` asks for.

        The first trim whose required names are all given and which takes every
        given name; when none fits, the first that takes them all, or the default trim
        (the vocabulary check of :func:`symflight.analysis.conditions.resolve` then names what
        is missing or unknown).
        """
        given = set(names)
        takes = [t for t in self.trims if given <= set(t.given)]
        for t in takes:
            required = t.required
            if required is None:
                required = tuple(n for n in t.given if self.condition(n).required)
            if set(required) <= given:
                return t
        # none has all it needs: the first that takes these names (its check names what
        # is missing), else the default (its check names the unknown name)
        return takes[0] if takes else self.default_trim

    def trim_spec(self, name: str | None = None) -> TrimSpec:
        """The trim called ``name`` (default: the first)."""
        if name is None:
            return self.default_trim
        for t in self.trims:
            if t.name == name:
                return t
        raise KeyError(name)


#: model variants made by :func:`variant_of`: key -> (the declaration, its variant)
_VARIANTS: dict[tuple, tuple[ModelSpec, ModelSpec]] = {}


def variant_of(spec: ModelSpec, key: tuple, make: Callable[[], ModelSpec]) -> ModelSpec:
    """``make()``, a variant of ``spec`` (a turbine's power state, a deck's held controls),
    made once per declaration and ``key``: the same object every time, so that what is
    compiled for it is compiled once.  The cache holds ``spec`` itself, so an ``id`` reused
    by a new declaration never returns another's variant."""
    found = _VARIANTS.get((id(spec), *key))
    if found is None or found[0] is not spec:
        found = _VARIANTS[(id(spec), *key)] = (spec, make())
    return found[1]
