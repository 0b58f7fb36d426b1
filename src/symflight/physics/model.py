"""The CasADi model of a deck: named states, controls, parameters and compiled Functions.

This stage (with :mod:`trim` and :mod:`linear`) is where CasADi lives.  Every
numeric deck value is a *symbolic parameter* of the compiled functions, so a
``--set`` override or a study sweeping ``mass.m`` reuses the same compiled
dynamics; structural choices (rate convention, altitude kind, model) are settled
when the deck is loaded.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import casadi as ca
import numpy as np

from symflight.errors import DeckError
from symflight.io.deck import Deck
from symflight.io.lawspec import path_parts
from symflight.io.yamlio import line_of
from symflight.physics import eom as eom_registry
from symflight.physics.aero import Aerodynamics, build_aerodynamics
from symflight.physics.eom.controls import structural
from symflight.physics.eom.spec import ModelSpec, TrimSpec
from symflight.physics.laws import LawError

__all__ = ["Model", "build_model", "Compiled", "CompiledTrim", "Buffered"]


class Buffered:
    """A CasADi Function called through its ``FunctionBuffer``: the same evaluation (the
    same numbers, bit for bit) without the wrapper's argument conversion.

    A plain call ``fn(z, c, p)`` converts every argument to a DM and every result back,
    about 10–40 µs; here the inputs are copied into preallocated float arrays the buffer
    reads and the outputs read from those it writes, about 1–2 µs.  Each thread has its
    own buffer (a buffer is evaluation memory).  Pickles as its Function.
    """

    def __init__(self, fn: ca.Function) -> None:
        if not (
            fn.is_a("SXFunction") and all(fn.sparsity_in(i).is_dense() for i in range(fn.n_in()))
        ):
            raise ValueError(f"{fn.name()}: expected an SX Function of dense inputs")
        self.fn = fn
        self._local = threading.local()
        # per output: its shape, and where a sparse one's nonzeros go in the dense array
        self._out: list[tuple[tuple[int, int], np.ndarray | None]] = []
        for i in range(fn.n_out()):
            sp = fn.sparsity_out(i)
            flat = None if sp.is_dense() else np.array(sp.find(), dtype=np.intp)
            self._out.append(((sp.size2(), sp.size1()), flat))

    def __reduce__(self) -> tuple[Any, ...]:
        return (Buffered, (self.fn,))

    def _buffer(self) -> tuple[list[np.ndarray], list[np.ndarray], Any, Any]:
        fn = self.fn
        buf, evaluate = fn.buffer()
        args = [np.zeros(fn.nnz_in(i)) for i in range(fn.n_in())]
        res = [np.zeros(fn.nnz_out(i)) for i in range(fn.n_out())]
        for i, a in enumerate(args):
            buf.set_arg(i, memoryview(a))
        for i, r in enumerate(res):
            buf.set_res(i, memoryview(r))
        state = (args, res, evaluate, buf)  # (the buffer owns the evaluation memory)
        self._local.state = state
        return state

    def __call__(self, *inputs: Any) -> list[np.ndarray]:
        """The outputs: a column vector as a 1-D array, a matrix 2-D (dense).

        Each input is assigned as numpy does (``buffer[:] = value``: a number fills the
        whole input), so pass the Function's sizes.  (An SX Function's evaluation cannot
        fail: NaN and inf propagate.)
        """
        state = getattr(self._local, "state", None)
        args, res, evaluate, _ = state if state is not None else self._buffer()
        for a, v in zip(args, inputs, strict=True):
            a[:] = v
        evaluate()
        out = []
        for r, (shape, flat) in zip(res, self._out, strict=True):
            if flat is not None:
                dense = np.zeros(shape[0] * shape[1])
                dense[flat] = r
                out.append(dense.reshape(shape).T)
            elif shape[0] == 1:
                out.append(r.copy())
            else:
                out.append(r.reshape(shape).T.copy())
        return out


#: how many Newton evaluations :attr:`CompiledTrim.fast_start` makes (a trim from the
#: estimate usually needs 3)
NEWTON_UNROLLED = 4


@dataclass(frozen=True, eq=False)
class CompiledTrim:
    """One trim specification of a model structure, as CasADi Functions and expressions.

    ``z`` are the unknowns (:attr:`TrimSpec.unknowns` order), ``c`` the given condition
    values (:attr:`TrimSpec.given` order), ``p`` the deck parameters.  IPOPT
    (:func:`symflight.trim`) and the batch Newton solver of studies both start here.
    """

    spec: TrimSpec
    z: ca.SX
    c: ca.SX
    p: ca.SX
    x: ca.SX  # the full state assembled from (z, c, p)
    u: ca.SX
    r: ca.SX  # the scaled residual
    step: ca.SX  # one Newton step and the residual's max-norm: [z - J⁻¹r; max|r|]
    point: ca.Function  # (z, c, p) -> (x, u)
    residual: ca.Function  # (z, c, p) -> r
    guess: ca.Function | None  # (c, p) -> z, if the trim has an estimate of its own
    newton: ca.Function  # (z, c, p) -> (step, x, u): one Newton step and the point at z

    @property
    def unknowns(self) -> tuple[str, ...]:
        return self.spec.unknown_names

    @functools.cached_property
    def diverged(self) -> np.ndarray:
        """The size of each unknown beyond which Newton has diverged."""
        return np.array([k.diverged for k in self.spec.unknowns])

    @functools.cached_property
    def sound(self) -> np.ndarray:
        """``|z| <= sound`` everywhere: z finite and not diverged (:attr:`diverged`, the
        largest float where that is not finite)."""
        d = self.diverged
        return np.where(np.isfinite(d), d, np.finfo(float).max)

    @functools.cached_property
    def fast_newton(self) -> Buffered:
        """:attr:`newton` through its buffer (:class:`Buffered`): ``symflight.trim``'s."""
        return Buffered(self.newton)

    @functools.cached_property
    def fast_guess(self) -> Buffered | None:
        """:attr:`guess` through its buffer, if the trim has an estimate."""
        return None if self.guess is None else Buffered(self.guess)

    @functools.cached_property
    def fast_start(self) -> Buffered | None:
        """The estimate and the first :data:`NEWTON_UNROLLED` Newton evaluations in one call.

        ``(c, p, lo, hi) -> (g, S, X, U)``: the estimate ``g`` (:attr:`guess`), and from
        z₀ = clip(g, lo, hi) the rows k of ``S`` = :attr:`newton`'s step at z_k (z_(k+1)
        its first entries), of ``X`` and ``U`` the point at z_k: the same numbers as
        :attr:`newton` called again and again (the same operations), in one evaluation.
        None if the trim has no estimate.
        """
        if self.guess is None:
            return None
        lo, hi = (ca.SX.sym(n, self.z.numel()) for n in ("lo", "hi"))
        g = self.guess(self.c, self.p)
        z, rows = ca.fmin(ca.fmax(g, lo), hi), ([], [], [])
        for _ in range(NEWTON_UNROLLED):
            out = self.newton(z, self.c, self.p)
            for row, value in zip(rows, out, strict=True):
                row.append(value.T)
            z = out[0][:-1]
        return Buffered(
            ca.Function(
                "trim_start", [self.c, self.p, lo, hi], [g, *(ca.vertcat(*r) for r in rows)]
            )
        )

    @property
    def condition_names(self) -> tuple[str, ...]:
        return self.spec.given


@dataclass(frozen=True, eq=False)
class Compiled:
    """The CasADi Functions of one model structure (shared by decks of the same shape)."""

    f: ca.Function  # (x, u, p) -> xdot
    jacobians: ca.Function  # (x, u, p) -> (A, B)
    outputs: ca.Function  # (x, u, p) -> y
    residual: ca.Function  # (x, u, p) -> scaled residual of the default trim
    output_names: tuple[str, ...]
    trims: Mapping[str, CompiledTrim] = field(default_factory=dict)
    #: (x, u, p) symbols and every signal a linear model may output, by name: the states,
    #: the outputs and the model's ``linear_outputs`` (:meth:`output_matrices`)
    signals: tuple[ca.SX, ca.SX, ca.SX, Mapping[str, ca.SX]] | None = field(
        default=None, repr=False
    )

    @functools.cached_property
    def fast_jacobians(self) -> Buffered:
        """:attr:`jacobians` through its buffer (:class:`Buffered`): ``linearize``'s."""
        return Buffered(self.jacobians)

    @functools.cached_property
    def _output_matrices(self) -> dict[tuple[str, ...], Buffered]:
        return {}

    def output_matrices(self, names: tuple[str, ...]) -> Buffered:
        """``(x, u, p) -> [y, C, D]`` of the signals ``names`` (:attr:`signals`): their
        values and exact Jacobians C = ∂y/∂x, D = ∂y/∂u, compiled once per selection."""
        found = self._output_matrices.get(names)
        if found is None:
            x, u, p, exprs = self.signals
            y = ca.vertcat(*(exprs[n] for n in names))
            fn = ca.Function(
                "output_matrices",
                [x, u, p],
                [y, ca.densify(ca.jacobian(y, x)), ca.densify(ca.jacobian(y, u))],
                ["x", "u", "p"],
                ["y", "C", "D"],
            )
            found = self._output_matrices[names] = Buffered(fn)
        return found


class _LazyTrims(Mapping):
    """``{trim name: CompiledTrim}``, each compiled on first access, then kept."""

    def __init__(self, specs: Mapping[str, TrimSpec], build: Any) -> None:
        self._specs, self._build, self._done = specs, build, {}

    def __getitem__(self, name: str) -> CompiledTrim:
        if name not in self._done:
            self._done[name] = self._build(self._specs[name])
        return self._done[name]

    def __iter__(self) -> Any:
        return iter(self._specs)

    def __len__(self) -> int:
        return len(self._specs)


def _by_name(names: Sequence[str], vector: ca.SX) -> dict[str, ca.SX]:
    # (vertsplit: one call for the 2071 parameters of the F-16's tables, 8x faster than
    # indexing them one by one)
    return dict(zip(names, ca.vertsplit(vector) if vector.numel() else [], strict=True))


def _vector(names: Sequence[str], values: Mapping[str, Any]) -> ca.SX:
    return ca.vertcat(*[values.get(n, 0.0) for n in names])


def _compile_trim(
    spec: ModelSpec,
    trim: TrimSpec,
    f: ca.Function,
    outputs: ca.Function,
    param_names: tuple[str, ...],
    options: Mapping[str, str],
    aero: Aerodynamics,
) -> CompiledTrim:
    z = ca.SX.sym("z", len(trim.unknowns))
    c = ca.SX.sym("condition", len(trim.given))
    p = ca.SX.sym("p", len(param_names))
    zs, cs, ps = _by_name(trim.unknown_names, z), _by_name(trim.given, c), _by_name(param_names, p)
    xd, ud = trim.assemble(zs, cs, ps)
    x, u = _vector(spec.state_names, xd), _vector(spec.control_names, ud)
    xdot = _by_name(spec.state_names, f(x, u, p))
    r = trim.residual(_by_name(spec.state_names, x), _by_name(spec.control_names, u), ps, xdot)
    if trim.constraints is not None:
        y = _by_name(spec.output_names, outputs(x, u, p))
        r = ca.vertcat(r, trim.constraints(y, cs))
    guess = None
    if trim.guess is not None:
        g = trim.guess(cs, ps, options, aero)
        guess = ca.Function(
            "trim_guess", [c, p], [_vector(trim.unknown_names, g)], ["condition", "p"], ["z"]
        )
    step = ca.vertcat(z - ca.solve(ca.jacobian(r, z), r), ca.mmax(ca.fabs(r)))
    return CompiledTrim(
        spec=trim,
        z=z,
        c=c,
        p=p,
        x=x,
        u=u,
        r=r,
        step=step,
        point=ca.Function("point", [z, c, p], [x, u], ["z", "condition", "p"], ["x", "u"]),
        residual=ca.Function("trim_residual", [z, c, p], [r], ["z", "condition", "p"], ["r"]),
        guess=guess,
        newton=ca.Function(
            "newton_step", [z, c, p], [step, x, u], ["z", "condition", "p"], ["step", "x", "u"]
        ),
    )


def _aerodynamics(
    param_names: tuple[str, ...], options: tuple[tuple[str, Any], ...]
) -> Aerodynamics:
    """The aerodynamic terms of a deck's structure (its parameters and options)."""
    settings = dict(options)
    return build_aerodynamics(
        param_names,
        settings.get("axes", "wind"),
        settings.get("tables", ()),
        settings.get("terms", ()),
        settings.get("functions", ()),
    )


@functools.lru_cache(maxsize=32)
def _compile(
    eom_name: str, options: tuple[tuple[str, str], ...], param_names: tuple[str, ...]
) -> Compiled:
    spec = eom_registry.get(eom_name, options)
    aero = _aerodynamics(param_names, options)
    x = ca.SX.sym("x", len(spec.states))
    u = ca.SX.sym("u", len(spec.controls))
    p = ca.SX.sym("p", len(param_names))
    xs, us, ps = (
        _by_name(spec.state_names, x),
        _by_name(spec.control_names, u),
        _by_name(param_names, p),
    )
    xdot_d, outputs_d = spec.equations(xs, us, ps, dict(options), aero)
    missing = {*spec.output_names, *spec.linear_output_names} ^ set(outputs_d)
    if missing:
        raise ValueError(
            f"model {eom_name!r}: outputs declared and returned differ: {sorted(missing)}"
        )
    xdot = _vector(spec.state_names, xdot_d)
    y = _vector(spec.output_names, outputs_d)
    names = ["x", "u", "p"]
    f = ca.Function("f", [x, u, p], [xdot], names, ["xdot"])
    default = spec.default_trim
    r = default.residual(xs, us, ps, xdot_d)
    outputs = ca.Function("outputs", [x, u, p], [y], names, ["y"])
    trims = _LazyTrims(  # each trim compiled when first asked for (a command uses one)
        {t.name: t for t in spec.trims},
        lambda t: _compile_trim(spec, t, f, outputs, param_names, dict(options), aero),
    )
    AB = ca.jacobian(xdot, ca.vertcat(x, u))  # (one Jacobian, split: a fifth faster)
    A, B = ca.horzsplit(AB, [0, x.numel(), x.numel() + u.numel()])
    return Compiled(
        f=f,
        jacobians=ca.Function("jacobians", [x, u, p], [A, B], names, ["A", "B"]),
        outputs=outputs,
        residual=ca.Function("residual", [x, u, p], [r], names, ["r"]),
        output_names=spec.output_names,
        trims=trims,
        signals=(x, u, p, {**outputs_d, **xs}),
    )


@dataclass(frozen=True, eq=False)
class Model:
    """A deck compiled to CasADi symbolic dynamics ẋ = f(x, u; p).

    Attributes
    ----------
    deck : Deck
        The deck it was built from (with its overrides).
    eom : str
        The model plug-in's name (``longitudinal``); :attr:`spec` is its declaration.
    state_names, state_units, control_names, control_units : tuple of str
        Names and SI units, in vector order.
    param_names : tuple of str
        Dotted deck paths of the symbolic parameters; ``param_values`` holds the deck's.
    f, jacobians, outputs, residual : casadi.Function
        ``f(x, u, p) -> xdot``; ``jacobians(x, u, p) -> (A, B)`` (exact, symbolic);
        ``outputs(x, u, p) -> y`` named by ``output_names``; ``residual`` the scaled
        equations of the default trim.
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

    @functools.cached_property
    def spec(self) -> ModelSpec:
        """The model plug-in's declaration (states, conditions, families, trims …), for this
        deck's structure (with a turbine: the variant with the power state); looked up once."""
        return eom_registry.get(self.eom, self.options)

    @functools.cached_property
    def aero(self) -> Aerodynamics:
        """The deck's aerodynamic terms (functions, coefficients), as the model's equations
        read them (:func:`symflight.physics.aero.build_aerodynamics`)."""
        return _aerodynamics(self.param_names, self.options)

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

    @property
    def fast_jacobians(self) -> Buffered:
        """:attr:`jacobians` called through its buffer: ``(x, u, p) -> [A, B]`` arrays."""
        return self.compiled.fast_jacobians

    def output_matrices(self, names: Sequence[str]) -> Buffered:
        """``(x, u, p) -> [y, C, D]``: the values of the signals ``names`` (states, outputs
        and the model's ``linear_outputs``: :attr:`ModelSpec.linear_output_choices`) and
        their exact Jacobians C = ∂y/∂x, D = ∂y/∂u over all states and controls."""
        return self.compiled.output_matrices(tuple(names))

    @functools.cached_property
    def param_dm(self) -> ca.DM:
        """``param_values`` as a CasADi DM, converted once (a Function call then skips the
        numpy conversion of every parameter: about 10 µs of each call)."""
        return ca.DM(self.param_values)

    def trim_problem(self, name: str | None = None) -> CompiledTrim:
        """The compiled trim specification ``name`` (default: the model's first)."""
        return self.compiled.trims[self.spec.trim_spec(name).name]

    def param(self, path: str) -> float:
        """The value of one deck parameter (SI)."""
        return float(self.param_values[self.param_names.index(path)])

    def bounds(self, trim: TrimSpec) -> tuple[np.ndarray, np.ndarray]:
        """The deck's bounds (min, max) of a trim's unknowns."""
        at = self._bounds_at.get(trim.unknowns)
        if at is None:
            at = self._bounds_at[trim.unknowns] = self._bounds_index(trim)
        deck, index, fixed = at
        lo, hi = fixed[0].copy(), fixed[1].copy()
        lo[deck], hi[deck] = self.param_values[index[0]], self.param_values[index[1]]
        return lo, hi

    def _bounds_index(self, trim: TrimSpec) -> tuple[np.ndarray, tuple, tuple]:
        """Which unknowns take the deck's bounds, their parameter indices, the fixed ones."""
        deck = np.array([k.limits is None for k in trim.unknowns], dtype=bool)
        paths = [self.spec.bounds_paths(k.name) for k in trim.unknowns if k.limits is None]
        index = tuple(
            np.array([self.param_names.index(path[k]) for path in paths], dtype=np.intp)
            for k in (0, 1)
        )
        fixed = tuple(
            np.array([(k.limits or (np.nan, np.nan))[e] for k in trim.unknowns]) for e in (0, 1)
        )
        return deck, index, fixed

    @functools.cached_property
    def _bounds_at(self) -> dict[tuple, tuple]:
        """The parameter indices of the bounds of each trim's unknowns, found once."""
        return {}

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


def exact_delay_model(model: Model) -> Model:
    """The same model with each transport delay as a port instead of its Padé states (the
    model :mod:`symflight.analysis.delayed` integrates with exact delays): its controls end
    with each delay's output ``<base>.out``, its outputs with each delay's input
    ``<base>.in`` (:func:`symflight.physics.laws.augment.delay_ports`).

    Parameters
    ----------
    model : Model
        A model built with the deck's control laws (``build_model(deck)``).

    Returns
    -------
    Model
        Compiled once per structure, as any model.
    """
    options = (*model.options, ("exact_delays", True))
    spec = eom_registry.get(model.eom, options)
    compiled = _compile(spec.name, _structure(options), model.param_names)
    return replace(
        model,
        control_names=spec.control_names,
        control_units=tuple(c.unit for c in spec.controls),
        options=options,
        compiled=compiled,
    )


def _structure(options: tuple[tuple[str, Any], ...]) -> tuple[tuple[str, Any], ...]:
    """The deck's options as the compiled model is keyed on them: a held control's name
    and kind, not its value or range (those are a trim's condition values)."""
    return tuple((k, structural(v) if k == "controls" else v) for k, v in options)


def _law_error(deck: Deck, exc: LawError) -> DeckError:
    """A control law's error at its key, with the key's line in the file."""
    line = line_of(deck.tree, path_parts(exc.key)) if deck.tree is not None else None
    return DeckError(deck.source, exc.key, exc.message, line)


def build_model(deck: Deck, model: str | None = None, *, laws: bool = True) -> Model:
    """Compile a deck into its CasADi model.

    Parameters
    ----------
    deck : Deck
        A loaded deck (see :func:`symflight.load_deck`).
    model : str, optional
        A registered model plug-in (:func:`symflight.physics.eom.register`) to use instead of
        the deck's ``model``.
    laws : bool
        With the deck's ``control_laws`` and surface actuators (the augmented model,
        :mod:`symflight.physics.laws`); False: the bare airframe (``--open-loop``).

    Returns
    -------
    Model

    Raises
    ------
    DeckError
        The deck lacks a value the model needs.
    """
    name = model or deck.spec.model
    options = deck.options if laws else tuple(o for o in deck.options if o[0] != "laws")
    try:
        spec = eom_registry.get(name, options)
    except LawError as exc:
        raise _law_error(deck, exc) from None
    except ValueError as exc:
        raise DeckError(deck.source, "model", str(exc)) from None
    # (a coefficient made of tables or named terms needs none of the shorthand keys)
    tabled = {t.coefficient for t, _ in deck.tables} | {c for c, _, _ in deck.terms}
    for path in spec.requires:
        parts = path.split(".")
        if path not in deck.numbers and not (parts[0] == "aero" and parts[1] in tabled):
            raise DeckError(deck.source, path, f"missing required key (the {name} model needs it)")
    numbers = deck.parameters  # (a table's data: parameters too, after the numbers)
    param_names = tuple(numbers)
    try:
        compiled = _compile(spec.name, _structure(options), param_names)
    except LawError as exc:  # (an algebraic loop: found as the equations are built)
        raise _law_error(deck, exc) from None
    return Model(
        deck=deck,
        eom=spec.name,
        state_names=spec.state_names,
        state_units=tuple(s.unit for s in spec.states),
        control_names=spec.control_names,
        control_units=tuple(c.unit for c in spec.controls),
        param_names=param_names,
        param_values=np.array([numbers[n] for n in param_names]),
        options=options,
        compiled=compiled,
    )
