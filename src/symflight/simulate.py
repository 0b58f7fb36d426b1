"""Time responses: the nonlinear model (a CasADi integrator) beside the linear model.

From a trim, an initial perturbation of some states (by name, SI and radians) and
optional control steps (applied at t = 0 and held), :func:`simulate` integrates

* the full nonlinear dynamics ``model.f(x, u, p)`` with ``casadi.integrator``
  (CVODES, BDF, tolerances 1e-10), output on a time grid, and
* the linear model δẋ = A δx + B δu of the same trim on the same grid, exactly:
  ``[δx; 1](t + h) = expm([[A, B δu], [0, 0]] h) [δx; 1](t)``,

and returns an immutable :class:`Simulation` with names and units.  Both carry
absolute values (trim + perturbation), so the two are compared state by state.

Duration rule (:func:`default_duration`): 3.5 periods of the slowest oscillatory
mode, or, with no oscillation, 3 time constants 3/|σ| of the slowest non-zero
real root; never more than 5 times the shortest time to double amplitude of an
unstable mode; rounded up to 1, 1.5, 2, 3, 4, 5, 6 or 8 × 10^k seconds.  For the
A310 at 250 m/s and 4000 m (phugoid period 112.5 s) this gives 400 s.

The grid is fine over the fast modes' transient (:func:`short_window`, e.g. 15 s
for the A310's short period, 300 intervals) and coarser after it (1200 intervals),
so the short period is resolved without thousands of output points.  A run is at
most :data:`MAX_DURATION` (1e5 s, about 28 h; the default rule is capped there too),
so that no input makes the integration run unbounded.

Limits (:func:`check_limits`): a held control (trim + step) must stay within the
deck's ``controls.<name>.min/max`` (a throttle step to 500 % is refused), and the
initial state (trim + perturbation) within the deck's ``limits.<name>.min/max``
(α within ``limits.alpha``) and within the model's flight-condition ranges (V > 0,
|γ| < 90°, H inside the atmosphere model).  Both are errors: the deck's data are
declared for that range only.  Where the response itself leaves ``limits.<name>``
later in the run, :func:`limit_excursions` says so (the command line prints it as a
warning; the run stands).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import SymflightError, UsageError
from .linear import LinearModel, linearize
from .modes import Mode, modes
from .trim import OperatingPoint

__all__ = [
    "Simulation",
    "SimulationError",
    "simulate",
    "check_limits",
    "limit_excursions",
    "MAX_DURATION",
    "default_duration",
    "short_window",
    "time_grid",
    "nice_ceil",
    "INTEGRATOR_OPTIONS",
]

#: options of ``casadi.integrator`` (CVODES)
INTEGRATOR_OPTIONS: dict[str, Any] = {"abstol": 1e-10, "reltol": 1e-10, "max_num_steps": 100000}

_NICE = (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)

#: the longest run (s): 1e5 s (27.8 h), some 900 phugoid periods of the A310, in about a
#: second; CVODES' work grows with the length, so a longer request is refused
MAX_DURATION = 1e5


class SimulationError(SymflightError):
    """The nonlinear integration failed (e.g. the perturbation is far too large)."""

    def __init__(self, message: str) -> None:
        self.message = message
        super().__init__(message)

    def _fields(self) -> dict[str, Any]:
        return {"message": self.message}


def nice_ceil(value: float) -> float:
    """The smallest of 1, 1.5, 2, 3, 4, 5, 6, 8 × 10^k that is ≥ value (value > 0)."""
    if not value > 0 or not math.isfinite(value):
        raise ValueError(f"expected a positive finite number, found {value!r}")
    exp = math.floor(math.log10(value))
    for m in _NICE:
        candidate = m * 10.0**exp
        if candidate >= value * (1 - 1e-12):
            return float(f"{candidate:.12g}")
    return 10.0 ** (exp + 1)  # pragma: no cover - 10.0 in _NICE always matches


def default_duration(mode_list: Sequence[Mode]) -> float:
    """Simulation length (s) from the slowest mode (rule in the module docstring)."""
    oscillatory = [m for m in mode_list if m.oscillatory and m.period]
    if oscillatory:
        raw = 3.5 * max(m.period for m in oscillatory)
    else:
        rates = [abs(e.real) for m in mode_list for e in m.eigenvalues if abs(e.real) > 1e-9]
        raw = 3.0 / min(rates) if rates else 60.0
    doubles = [m.time_to_double for m in mode_list if m.time_to_double]
    if doubles:
        raw = min(raw, 5.0 * min(doubles))
    return min(nice_ceil(raw), MAX_DURATION)


def short_window(mode_list: Sequence[Mode], duration: float) -> float:
    """Length (s) of the fast transient: 4 periods or 1.2 settling times of the fastest
    oscillation (the short period, or the Dutch roll; the fastest mode if none oscillates —
    a 6-DOF model's roll subsidence is faster than both and over in a fraction of a second).

    Rounded up like :func:`default_duration` and never longer than ``duration``.
    """
    if not mode_list:
        return duration
    candidates = [m for m in mode_list if m.oscillatory] or list(mode_list)
    fastest = max(candidates, key=lambda m: max(abs(e) for e in m.eigenvalues))
    raw = 0.0
    if fastest.period:
        raw = 4.0 * fastest.period
    if fastest.settling_time:
        raw = max(raw, 1.2 * fastest.settling_time)
    if raw <= 0.0:
        lam = max(abs(e) for e in fastest.eigenvalues)
        raw = 5.0 / lam if lam > 0 else duration
    return min(nice_ceil(raw), duration)


def time_grid(
    duration: float, fine_until: float | None = None, fine: int = 300, coarse: int = 1200
) -> np.ndarray:
    """Output times: ``fine`` intervals up to ``fine_until``, ``coarse`` intervals after it.

    Raises
    ------
    UsageError
        ``duration`` not positive and finite, or beyond :data:`MAX_DURATION`.
    """
    if not duration > 0 or not math.isfinite(duration):
        raise UsageError("--duration", f"expected a positive duration, found {duration!r} s")
    if duration > MAX_DURATION:
        raise UsageError("--duration", duration_message(duration))
    if fine_until is None or fine_until >= duration * (1 - 1e-12):
        return np.linspace(0.0, duration, fine + coarse + 1)
    first = np.linspace(0.0, fine_until, fine + 1)
    second = np.linspace(fine_until, duration, coarse + 1)[1:]
    return np.concatenate([first, second])


def duration_message(duration: float) -> str:
    """``expected at most 100000 s (27.8 h), found 1e+09 s``."""
    return (
        f"expected at most {MAX_DURATION:g} s ({MAX_DURATION / 3600:.3g} h), found {duration:g} s"
    )


@dataclass(frozen=True, eq=False)
class Simulation:
    """A nonlinear and a linear time response on one grid.

    Attributes
    ----------
    t : numpy.ndarray
        Times (s), shape ``(n,)``.
    state_names, state_units : tuple of str
        The linear model's states (e.g. ``V, gamma, q, alpha, H``) and SI units.
    trim : numpy.ndarray
        Their trim values.
    nonlinear, linear : numpy.ndarray
        ``(n, n_states)`` absolute values (trim + perturbation) of the nonlinear
        integration and of the linear model.
    input_names, input_units : tuple of str
        The controls; ``u_trim`` their trim values, ``u`` the values held during the run.
    perturbation, steps : dict
        ``{name: δ}`` initial state perturbation and control steps (SI, radians).
    pulses : dict
        ``{control: (δ, width)}``: δ added from t = 0 to t = width (s), then removed.
    """

    t: np.ndarray
    state_names: tuple[str, ...]
    state_units: tuple[str, ...]
    trim: np.ndarray
    nonlinear: np.ndarray
    linear: np.ndarray
    input_names: tuple[str, ...]
    input_units: tuple[str, ...]
    u_trim: np.ndarray
    u: np.ndarray
    perturbation: dict[str, float] = field(default_factory=dict)
    steps: dict[str, float] = field(default_factory=dict)
    integrator: str = "cvodes"
    pulses: dict[str, tuple[float, float]] = field(default_factory=dict)

    def controls_at(self, t: np.ndarray) -> np.ndarray:
        """``(len(t), n_controls)``: the held controls plus the pulses still on at ``t``."""
        u = np.tile(self.u, (len(t), 1))
        for name, (delta, width) in self.pulses.items():
            u[:, self.input_names.index(name)] += np.where(np.asarray(t) < width, delta, 0.0)
        return u

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def index(self, name: str) -> int:
        """Column of a state."""
        return self.state_names.index(name)

    def deviation(self, name: str, which: str = "nonlinear") -> np.ndarray:
        """Response of one state minus its trim value (``which``: nonlinear or linear)."""
        values = self.nonlinear if which == "nonlinear" else self.linear
        j = self.index(name)
        return values[:, j] - self.trim[j]

    def max_deviation(self) -> dict[str, float]:
        """``{state: max |x_nonlinear(t) − x_trim|}``."""
        dev = np.abs(self.nonlinear - self.trim)
        return dict(zip(self.state_names, map(float, dev.max(axis=0)), strict=True))

    def max_difference(self) -> dict[str, float]:
        """``{state: max |x_nonlinear(t) − x_linear(t)|}``."""
        diff = np.abs(self.nonlinear - self.linear)
        return dict(zip(self.state_names, map(float, diff.max(axis=0)), strict=True))

    def relative_difference(self) -> dict[str, float]:
        """``{state: max |nonlinear − linear| / max |nonlinear − trim|}`` (0 if no motion)."""
        out = {}
        dev, diff = self.max_deviation(), self.max_difference()
        for name in self.state_names:
            out[name] = diff[name] / dev[name] if dev[name] > 0 else 0.0
        return out

    def summary(self) -> dict[str, Any]:
        """JSON-ready numbers of the run (no time series)."""
        return {
            "perturbation": dict(self.perturbation),
            "steps": dict(self.steps),
            **({"pulses": {k: list(v) for k, v in self.pulses.items()}} if self.pulses else {}),
            "duration": self.duration,
            "points": int(len(self.t)),
            "integrator": self.integrator,
            "states": list(self.state_names),
            "units": list(self.state_units),
            "max_deviation": self.max_deviation(),
            "max_difference": self.max_difference(),
            "relative_difference": self.relative_difference(),
        }

    def columns(self) -> list[tuple[str, np.ndarray]]:
        """``[(header, column)]``: t, the nonlinear states, the linear states, the controls."""
        cols: list[tuple[str, np.ndarray]] = [("t [s]", self.t)]
        for j, (n, u) in enumerate(zip(self.state_names, self.state_units, strict=True)):
            cols.append((f"{n} [{u}]", self.nonlinear[:, j]))
        for j, (n, u) in enumerate(zip(self.state_names, self.state_units, strict=True)):
            cols.append((f"{n}_linear [{u}]", self.linear[:, j]))
        held = self.controls_at(self.t)
        for j, (n, u) in enumerate(zip(self.input_names, self.input_units, strict=True)):
            cols.append((f"{n} [{u}]", held[:, j]))
        return cols

    def to_csv(self, path: Any) -> None:
        """Write the columns of :meth:`columns` (absolute values, SI, radians) as CSV."""
        cols = self.columns()
        data = np.column_stack([c for _, c in cols])
        header = ",".join(h for h, _ in cols)
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.10g")


def _linear_response(A: np.ndarray, Bu: np.ndarray, dx0: np.ndarray, t: np.ndarray) -> np.ndarray:
    """δx(t) of δẋ = A δx + Bu (constant), exact on the grid through cached matrix exponentials."""
    from scipy.linalg import expm

    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = A
    M[:n, n] = Bu
    z = np.concatenate([dx0, [1.0]])
    out = np.empty((len(t), n))
    out[0] = dx0
    cache: dict[float, np.ndarray] = {}
    for k in range(1, len(t)):
        h = float(t[k] - t[k - 1])
        key = float(f"{h:.9g}")
        phi = cache.get(key)
        if phi is None:
            phi = cache[key] = expm(M * h)
        z = phi @ z
        out[k] = z[:n]
    return out


def _check_names(
    values: Mapping[str, float], allowed: Sequence[str], option: str, what: str
) -> dict[str, float]:
    from .yamlio import suggest

    out = {}
    for name, value in values.items():
        if name not in allowed:
            raise UsageError(option, f"unknown {what} {name!r}; {suggest(name, list(allowed))}")
        value = float(value)
        if not math.isfinite(value):
            raise UsageError(option, f"expected a finite {what} value for {name!r}, found {value}")
        out[name] = value
    return out


def _shown(signal: Any, value: float) -> str:
    """A value as people read it (``580.3 %``, ``23.1 deg``)."""
    return f"{signal.shown(value):.4g} {signal.shown_unit}".rstrip(" -")


def _deck_range(op: OperatingPoint, name: str) -> tuple[str, float | None, float | None]:
    """``(deck section, min, max)`` of a control (``controls.<name>``) or state (``limits``)."""
    lo_path, hi_path = op.model.spec.bounds_paths(name)
    numbers = op.model.deck.numbers
    return lo_path.rsplit(".", 1)[0], numbers.get(lo_path), numbers.get(hi_path)


def _outside(value: float, lo: float | None, hi: float | None) -> bool:
    return (lo is not None and value < lo) or (hi is not None and value > hi)


def _range_text(signal: Any, lo: float | None, hi: float | None) -> str:
    ends = (
        "-inf" if lo is None else _shown(signal, lo),
        "inf" if hi is None else _shown(signal, hi),
    )
    return f"{ends[0]} to {ends[1]}"


def check_limits(
    op: OperatingPoint,
    perturbation: Mapping[str, float],
    steps: Mapping[str, float],
    written: Mapping[str, str] | None = None,
) -> None:
    """Refuse a held control outside the deck's limits, or an initial state outside its ranges.

    Parameters
    ----------
    op : OperatingPoint
        The trim.
    perturbation, steps : mapping
        ``{state: δ}`` and ``{control: δ}`` in SI.
    written : mapping, optional
        ``{name: option as written}`` (``--step throttle=500%``) for the messages;
        default ``--step <name>`` / ``--perturb <name>``.

    Raises
    ------
    UsageError
        ``--step throttle=500%: the held throttle 580.3 % is outside controls.throttle
        (0 % to 100 %): trim 80.35 % + step 500 %``, and the like.
    """
    from .conditions import ConditionError, parse_value

    spec, written = op.model.spec, written or {}
    for name, delta in steps.items():
        signal, trim_value = spec.signal(name), op.controls[name]
        section, lo, hi = _deck_range(op, name)
        if _outside(trim_value + delta, lo, hi):
            raise UsageError(
                written.get(name, f"--step {name}"),
                f"the held {name} {_shown(signal, trim_value + delta)} is outside {section} "
                f"({_range_text(signal, lo, hi)}): trim {_shown(signal, trim_value)} + step "
                f"{_shown(signal, delta)}",
            )
    for name, delta in perturbation.items():
        signal, trim_value = spec.signal(name), op.states[name]
        option = written.get(name, f"--perturb {name}")
        how = f"trim {_shown(signal, trim_value)} + perturbation {_shown(signal, delta)}"
        section, lo, hi = _deck_range(op, name)
        if _outside(trim_value + delta, lo, hi):
            raise UsageError(
                option,
                f"the initial {name} {_shown(signal, trim_value + delta)} is outside {section} "
                f"({_range_text(signal, lo, hi)}): {how}",
            )
        if name in spec.condition_names:
            try:
                parse_value(spec.condition(name), trim_value + delta, op.model.options)
            except ConditionError as exc:
                raise UsageError(option, f"{how}: {exc.message}") from None


def limit_excursions(sim: Simulation, op: OperatingPoint) -> list[str]:
    """Where the nonlinear response leaves the deck's ``limits.<state>`` range, one line each.

    ``alpha passes limits.alpha max 20 deg at t = 0.84 s (up to 23.1 deg)``: the response
    is computed on with the deck's data; the command line prints it as a warning.
    """
    out = []
    for j, name in enumerate(sim.state_names):
        section, lo, hi = _deck_range(op, name)
        x = sim.nonlinear[:, j]
        signal = op.model.spec.signal(name)
        for side, bound, beyond, extreme in (
            ("max", hi, x > (hi if hi is not None else np.inf), np.max(x)),
            ("min", lo, x < (lo if lo is not None else -np.inf), np.min(x)),
        ):
            if bound is not None and beyond.any():
                first = float(sim.t[int(np.argmax(beyond))])
                out.append(
                    f"{name} passes {section} {side} {_shown(signal, bound)} at t = {first:.4g} s"
                    f" (up to {_shown(signal, float(extreme))})"
                )
    return out


def simulate(
    op: OperatingPoint,
    perturbation: Mapping[str, float] | None = None,
    steps: Mapping[str, float] | None = None,
    duration: float | None = None,
    *,
    lin: LinearModel | None = None,
    mode_list: Sequence[Mode] | None = None,
    t: np.ndarray | None = None,
    pulses: Mapping[str, tuple[float, float]] | None = None,
) -> Simulation:
    """Nonlinear and linear response from a trim to a perturbation, control steps and pulses.

    Parameters
    ----------
    op : OperatingPoint
        The trim (from :func:`symflight.trim`).
    perturbation : mapping, optional
        Initial ``{state: δ}`` in SI and radians, e.g. ``{"alpha": math.radians(2)}``;
        states of the linear model only.
    steps : mapping, optional
        ``{control: δ}`` applied at t = 0 and held, e.g. ``{"elevator": -math.radians(1)}``.
    duration : float, optional
        Seconds; default :func:`default_duration` of the linear model's modes.
    lin : LinearModel, optional
        The linear model to compare with (default ``linearize(op)``).
    mode_list : sequence of Mode, optional
        Its modes (default ``modes(lin)``), used for the duration and the grid.
    t : array, optional
        The output times (starting at 0); default :func:`time_grid`.
    pulses : mapping, optional
        ``{control: (δ, width)}``: δ applied from t = 0 to ``width`` seconds, then removed
        (an aileron pulse).  Both models are integrated piecewise, restarting at each
        pulse's end, so the discontinuity costs no accuracy.

    Returns
    -------
    Simulation

    Raises
    ------
    UsageError
        An unknown state or control, a non-finite value, a duration not positive or
        beyond :data:`MAX_DURATION`, a pulse width not inside the run, a held or pulsed
        control outside the deck's limits or an initial state outside its ranges
        (:func:`check_limits`).
    SimulationError
        The integrator failed.
    """
    model = op.model
    lin = linearize(op) if lin is None else lin
    names = lin.state_names
    pert = _check_names(dict(perturbation or {}), names, "--perturb", "state")
    step = _check_names(dict(steps or {}), lin.input_names, "--step", "control")
    pulse = _check_pulses(dict(pulses or {}), lin.input_names)
    pulsed = {k: step.get(k, 0.0) + d for k, (d, _) in pulse.items()}
    check_limits(op, pert, step)
    check_limits(op, {}, pulsed, {k: f"--pulse {k}" for k in pulsed})
    if t is None:
        mode_list = modes(lin) if mode_list is None else mode_list
        if duration is None:
            duration = default_duration(mode_list)
        duration = float(duration)
        t = time_grid(duration, short_window(mode_list, duration) if mode_list else None)
    t = np.asarray(t, dtype=float)
    if t[0] != 0.0 or np.any(np.diff(t) <= 0):
        raise UsageError("t", "expected increasing output times starting at 0")
    for name, (_, width) in pulse.items():
        if not width < t[-1]:
            raise UsageError("--pulse", f"the {name} pulse ({width:g} s) outlasts the run")

    x0 = op.x.copy()
    for name, value in pert.items():
        x0[model.state_names.index(name)] += value
    du = np.array([step.get(n, 0.0) for n in lin.input_names])
    segments = _segments(t, pulse, lin.input_names)
    nonlinear = _nonlinear(op, x0, du, segments, lin.input_names)[
        :, [model.state_names.index(n) for n in names]
    ]
    if not np.all(np.isfinite(nonlinear)):
        raise SimulationError("the nonlinear response is not finite; try a smaller perturbation")
    dx0 = np.array([pert.get(n, 0.0) for n in names])
    linear = lin.x0 + _linear_piecewise(lin, dx0, du, segments)
    return Simulation(
        t=t,
        state_names=tuple(names),
        state_units=tuple(lin.state_units),
        trim=lin.x0,
        nonlinear=nonlinear,
        linear=linear,
        input_names=tuple(lin.input_names),
        input_units=tuple(lin.input_units),
        u_trim=lin.u0,
        u=lin.u0 + du,
        perturbation=pert,
        steps=step,
        integrator="cvodes",
        pulses=pulse,
    )


def _check_pulses(
    pulses: Mapping[str, tuple[float, float]], allowed: Sequence[str]
) -> dict[str, tuple[float, float]]:
    amplitudes = _check_names({k: v[0] for k, v in pulses.items()}, allowed, "--pulse", "control")
    out = {}
    for name, delta in amplitudes.items():
        width = float(pulses[name][1])
        if not (math.isfinite(width) and width > 0.0):
            raise UsageError(
                "--pulse", f"expected a positive pulse width for {name!r}, found {width}"
            )
        out[name] = (delta, width)
    return out


#: one stretch of constant controls: (output times inside it, its end, the control offsets)
Segment = tuple[np.ndarray, float, np.ndarray]


def _segments(
    t: np.ndarray, pulses: Mapping[str, tuple[float, float]], controls: Sequence[str]
) -> list[Segment]:
    """The run cut at each pulse's end: each stretch's output times (t0 < t <= end)."""
    ends = sorted({w for _, w in pulses.values()} | {float(t[-1])})
    out, start = [], 0.0
    for end in ends:
        offset = np.zeros(len(controls))
        for name, (delta, width) in pulses.items():
            if width > start:
                offset[list(controls).index(name)] += delta
        inside = t[(t > start) & (t <= end)]
        out.append((inside, end, offset))
        start = end
    return out


def _nonlinear(
    op: OperatingPoint,
    x0: np.ndarray,
    du: np.ndarray,
    segments: list[Segment],
    names: Sequence[str],
) -> np.ndarray:
    """CVODES stretch by stretch; the states at the output times (first row: t = 0)."""
    import casadi as ca

    model = op.model
    xs = ca.SX.sym("x", len(model.state_names))
    us = ca.SX.sym("u", len(model.control_names))
    dae = {"x": xs, "p": us, "ode": model.f(xs, us, model.param_values)}
    rows, x, start = [x0], x0, 0.0
    for times, end, offset in segments:
        u = op.u.copy()
        for j, name in enumerate(names):
            u[model.control_names.index(name)] += du[j] + offset[j]
        grid = np.unique(np.append(times, end))
        try:
            integrator = ca.integrator("simulate", "cvodes", dae, start, grid, INTEGRATOR_OPTIONS)
            xf = np.asarray(integrator(x0=x, p=u)["xf"]).T
        except RuntimeError as exc:
            first = str(exc).strip().splitlines()[-1] if str(exc).strip() else "failed"
            raise SimulationError(
                f"the nonlinear integration failed ({first}); try a smaller perturbation or step"
            ) from None
        keep = np.isin(grid, times)
        rows.extend(xf[keep])
        x, start = xf[-1], end
    return np.asarray(rows)


def _linear_piecewise(
    lin: LinearModel, dx0: np.ndarray, du: np.ndarray, segments: list[Segment]
) -> np.ndarray:
    """δx(t) of the linear model, exact stretch by stretch (constant controls in each)."""
    rows, dx, start = [dx0], dx0, 0.0
    for times, end, offset in segments:
        local = np.unique(np.concatenate([[0.0], times - start, [end - start]]))
        out = _linear_response(lin.A, lin.B @ (du + offset), dx, local)
        keep = np.isin(local, times - start)
        rows.extend(out[keep])
        dx, start = out[-1], end
    return np.asarray(rows)
