"""Lower-order equivalent systems (LOES) of the augmented aircraft, and their Levels.

The high-order responses to the pilot's inputs (:mod:`symflight.analysis.hq.axes`: aft
stick, right stick, right pedal positive) are fitted over ``n`` log-spaced frequencies in
[``omega_low``, ``omega_high``] (0.1-10 rad/s, MIL-STD-1797A's band, and n = 20, about
the number of log-spaced frequencies of its practice; all three are options) with the
forms of MIL-STD-1797A's equivalent systems (4.2.1.2 pitch; its roll and
lateral-directional forms):

* pitch, q/F_s = K (s + 1/T_θ2) e^{−τ_e s} / (s² + 2ζ_sp ω_sp s + ω_sp²); with option
  ``simultaneous``, q/F_s and n_z/F_s = K_nz e^{−τ_e s} / (s² + 2ζ_sp ω_sp s + ω_sp²)
  together (n_z at the pilot, ``nz_pilot``, where the stack has it, else ``nz``), sharing
  ω_sp, ζ_sp and τ_e, the two mismatches summed; with option ``pitch_form``
  ``"phugoid"`` MIL-STD-1797A's form with the phugoid, K s (s + 1/T_θ1)(s + 1/T_θ2)
  e^{−τ_e s} / ((s² + 2ζ_p ω_p s + ω_p²)(s² + 2ζ_sp ω_sp s + ω_sp²)) (the derivative of
  its θ/F_s form), or ``"auto"``: that form where the short-period form's mismatch
  exceeds ``pitch_phugoid_mismatch`` (10) and it matches better (``loes.pitch.phugoid``
  = 1; at low speed the phugoid bends the low end of the band: the bare A310 6-DOF at
  250 m/s has M = 9.1 with the short-period form, 9e-7 with the phugoid's).  The
  default, ``"short_period"``, is issue 21's form;
* roll, p/F_as = K e^{−τ_e s} / (s + 1/τ_R); where the roll is coupled with the Dutch
  roll, K (s² + 2ζ_φω_φ s + ω_φ²) e^{−τ_e s} / ((s + 1/τ_R)(s² + 2ζ_dω_d s + ω_d²)).
  How that is decided (option ``roll_form``: ``"auto"``, ``"first_order"``,
  ``"coupled"``): in ``"auto"`` the first-order form is fitted first; where its mismatch
  exceeds ``roll_coupling_mismatch`` (10 by default) and the model has a Dutch roll, the
  coupled form is fitted from it and kept where it matches better
  (``loes.roll.coupled`` = 1);
* Dutch roll, β/F_rp = K e^{−τ_e s} / (s² + 2ζ_d ω_d s + ω_d²): MIL-STD-1797A's β/F_rp
  form (a cubic numerator over the spiral, roll and Dutch-roll roots) reduced to the
  Dutch-roll pair, its real numerator roots taken to cancel the spiral and roll roots.

The cost M = (20/n) Σ [(ΔG)² + 0.01745 (ΔΦ)²] (dB, degrees) is minimised by
Levenberg-Marquardt at the N points of the stack at once (:mod:`.fit`), warm-started from
the high-order model's own modes (the short-period pair, 1/T_θ2 from the α equation, the
roll root, the Dutch-roll pair: eigenvalues chosen by their participation in α and q, in
p, in β and r), with a status per point (``<axis>.status``, :data:`.fit.STATUS`: 0 converged, 1
iteration limit, 2 no such mode to start from, 3 non-finite, 4 no such input or output,
5 the fit left its mode for another, e.g. the phugoid, by more than a factor 3); the
values are NaN where it is not 0.  Switching forms (``"auto"``) at a mismatch threshold
makes the quantities jump there: a study that needs smooth columns fixes the form.

**Maximum unnoticeable added dynamics** (pitch): the ratio HOS/LOES at the fitting
frequencies must lie inside the envelopes of MIL-STD-1797A's LOES guidance (Hodgkinson,
Wood): gain between 20 log|L_g| and 20 log|U_g| dB, phase between ∠L_p and ∠U_p, with
U_g = (3.16s² + 31.61s + 22.79)/(s² + 27.14s + 1.84), L_g = (0.0955s² + 9.92s + 2.15)/(s²
+ 11.6s + 4.96),
U_p = (68.89s² + 1100.12s − 275.22)/(s² + 39.94s + 9.99) e^{0.006s},
L_p = (475.32s² + 184100s + 29456.1)/(s² + 11.66s + 0.0389) e^{−0.0072s}
(:func:`muad_bounds`).  ``loes.pitch.muad`` is 1 inside, 0 outside; ``muad_omega`` the
lowest fitting frequency that leaves them (NaN if none).  Checked against
OpenFlightAnalysis's ``LoesBound.m`` (UASLab, 2006, itself marked "TODO: check boundary
values"), which rounds L_g to 0.095 and 4.95, L_p to 29460 and 0.039, and drops both
delays; MIL-STD-1797A's own figure could not be read here.

**Levels** (``loes.<axis>.level``: the worst of the axis's rows), through the registered
MIL-F-8785C criteria and :func:`symflight.criteria.evaluate` (no number copied):

* pitch: ``short_period_damping`` (3.2.2.1.2, ζ_sp: ``level_damping``),
  ``short_period_frequency`` (3.2.2.1.1: CAP = ω_sp²/(n/α) with n/α = V/(g T_θ2), and the
  ω_sp and n/α floors: ``level_frequency``);
* roll: ``roll_mode`` (3.3.1.2, τ_R: ``level_roll_mode``);
* Dutch roll: ``dutch_roll`` (3.3.1.1, ζ_d, ζ_dω_d, ω_d with the ω_d²|φ/β| rise, |φ/β|
  from the high-order Dutch-roll eigenvector: ``level_dutch_roll``);
* every axis: τ_e by the equivalent-delay rows (MIL-F-8785C 3.5.3,
  :data:`symflight.criteria.equivalent_delay_limits.EQUIVALENT_DELAY_ROWS`:
  ``level_delay``).
  A row whose input is not finite (n/α with 1/T_θ2 ≤ 0) is left out of the worst.

The pitch axis's ``level`` is given only where its fit lies inside the MUAD envelopes
(``muad`` = 1): outside them the equivalent system does not stand for the aircraft (the
pilot would notice the dynamics it leaves out), so the Level is NaN and ``muad`` = 0,
``muad_omega`` say why; its rows' own Levels (``level_damping`` …) are still given.

:func:`derivative` is exact: the implicit function theorem on the fit's optimality
conditions (:func:`.fit.fit_derivative`), dG from (dA, dB, dC, dD).

Checked: the public copies of MIL-F-8785C and MIL-STD-1797A found here gave their cover
pages only, so the forms, weight, band, n and paragraphs are issue 21's and the standards'
as the author knows them, not re-read; the MUAD envelopes were compared (above).  1797A
lets the n_z delay differ from q's; here they share τ_e, as issue 21 asks.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from symflight import lazy
from symflight.analysis.hq.fit import (
    FIT_CHUNK,
    Factor,
    Fit,
    Form,
    fit,
    fit_derivative,
    gain_start,
    muad_bounds,
    muad_check,
    siso_response,
    siso_response_derivative,
    stack_chunks,
    stack_siso,
)
from symflight.analysis.hq.registry import HQCriterion, Stack, check_positive, register
from symflight.analysis.hq.spectrum import Modes
from symflight.criteria.equivalent_delay_limits import EQUIVALENT_DELAY_ROWS, delay_levels

__all__ = [
    "AXIS_NAMES",
    "CRITERION",
    "DEFAULTS",
    "FORMS",
    "QUANTITIES",
    "compute",
    "derivative",
    "equivalent_form",
    "fitting_omega",
    "muad_bounds",
    "stack_siso",
]

G0 = 9.80665  # m/s²: n/α in g
AXIS_NAMES = ("pitch", "roll", "dutch_roll")

DEFAULTS: dict[str, Any] = {
    "omega_low": 0.1,
    "omega_high": 10.0,
    "n": 20,
    "simultaneous": False,
    "pitch_form": "short_period",
    "pitch_phugoid_mismatch": 10.0,
    "roll_form": "auto",
    "roll_coupling_mismatch": 10.0,
    "max_iter": 100,
    "basis": "auto",
}
"""The options and their defaults."""

_K, _F2, _TAU = Factor("gain", (0,)), Factor("second", (2, 3), -1), Factor("delay", (4,))
_Q = (_K, Factor("first", (1,)), _F2, _TAU)
_ROLL = (_K, Factor("first", (1,), -1), Factor("delay", (2,)))
FORMS: dict[str, Form] = {
    "pitch": Form(("K", "z", "zeta", "omega", "tau"), (_Q,)),
    "pitch_nz": Form(
        ("K", "z", "zeta", "omega", "tau", "K_nz"), (_Q, (Factor("gain", (5,)), _F2, _TAU))
    ),
    "pitch_phugoid": Form(
        ("K", "z", "zeta", "omega", "tau", "z1", "zeta_p", "omega_p"),
        (
            (
                *_Q,
                Factor("origin", ()),
                Factor("first", (5,)),
                Factor("second", (6, 7), -1),
            ),
        ),
    ),
    "roll": Form(("K", "a", "tau"), (_ROLL,)),
    "roll_coupled": Form(
        ("K", "a", "tau", "zeta_phi", "omega_phi", "zeta_d", "omega_d"),
        ((*_ROLL, Factor("second", (3, 4), 1), Factor("second", (5, 6), -1)),),
    ),
    "dutch_roll": Form(
        ("K", "zeta", "omega", "tau"),
        ((_K, Factor("second", (1, 2), -1), Factor("delay", (3,))),),
    ),
}
"""The low-order forms by name (θ in this order)."""

#: axis -> the column of θ of its mode's frequency (the roll: 1/τ_R), and how far it may
#: leave its start (status 5: :func:`_stayed`; :func:`.fit.fit`'s ``leave``)
_SPEED = {"pitch": 3, "roll": 1, "dutch_roll": 2}
_LEFT = 3.0

#: form -> the columns of its θ in its axis's full layout (pitch: K, 1/T_θ2, ζ_sp, ω_sp,
#: τ_e, K_nz, 1/T_θ1, ζ_p, ω_p; roll: K, 1/τ_R, τ_e, ζ_φ, ω_φ, ζ_d, ω_d)
_COLUMNS = {
    "pitch": (0, 1, 2, 3, 4),
    "pitch_nz": (0, 1, 2, 3, 4, 5),
    "pitch_phugoid": (0, 1, 2, 3, 4, 6, 7, 8),
    "roll": (0, 1, 2),
    "roll_coupled": (0, 1, 2, 3, 4, 5, 6),
    "dutch_roll": (0, 1, 2, 3),
}
_WIDTH = {"pitch": 9, "roll": 7, "dutch_roll": 4}
_PAIRS = {"pitch": ((2, 3), (7, 8)), "roll": ((3, 4), (5, 6)), "dutch_roll": ((1, 2),)}

_UNITS = {
    "pitch": {
        "omega_sp": "rad/s", "zeta_sp": "", "T_theta2": "s", "tau_e": "s", "K": "1/s",
        "K_nz": "1/rad", "CAP": "g^-1 s^-2", "n_alpha": "g/rad", "phugoid": "",
        "T_theta1": "s", "zeta_p": "", "omega_p": "rad/s", "mismatch": "", "muad": "",
        "muad_omega": "rad/s", "status": "",
    },
    "roll": {
        "tau_R": "s", "tau_e": "s", "K": "1/s", "mismatch": "", "coupled": "",
        "zeta_phi": "", "omega_phi": "rad/s", "zeta_d": "", "omega_d": "rad/s", "status": "",
    },
    "dutch_roll": {
        "omega_d": "rad/s", "zeta_d": "", "tau_e": "s", "K": "1/s", "phi_beta": "rad/rad",
        "mismatch": "", "status": "",
    },
}  # fmt: skip
_LEVELS = {
    "pitch": ("level", "level_damping", "level_frequency", "level_delay"),
    "roll": ("level", "level_roll_mode", "level_delay"),
    "dutch_roll": ("level", "level_dutch_roll", "level_delay"),
}

QUANTITIES: dict[str, str] = {
    **{f"loes.{a}.{k}": u for a, units in _UNITS.items() for k, u in units.items()},
    **{f"loes.{a}.{k}": "" for a, names in _LEVELS.items() for k in names},
}
"""Every quantity :func:`compute` returns -> its SI unit (K of q/F_s and p/F_as in 1/s,
of β/F_rp in 1/s², K_nz in 1/rad: the pilot's inputs are the controls' radians)."""

#: the quantities without a derivative (beside the Levels)
_NO_DERIVATIVE = ("status", "coupled", "phugoid", "muad", "muad_omega", "phi_beta")


# --------------------------------------------------------------------- the responses
def fitting_omega(options: Mapping[str, Any]) -> np.ndarray:
    """The fitting frequencies: ``n`` log-spaced in [``omega_low``, ``omega_high``]."""
    o = _options(options)
    low, high = np.log10(float(o["omega_low"])), np.log10(float(o["omega_high"]))
    return np.logspace(low, high, int(o["n"]))


def _options(options: Mapping[str, Any]) -> dict[str, Any]:
    """The options with their defaults, checked (ValueError naming the first bad one)."""
    unknown = sorted(set(options) - set(DEFAULTS))
    if unknown:
        raise ValueError(f"unknown loes option {unknown[0]!r}; known: {', '.join(DEFAULTS)}")
    o = {**DEFAULTS, **options}
    check_positive(o, "omega_low", "omega_high", "pitch_phugoid_mismatch", "roll_coupling_mismatch")
    low, high = float(o["omega_low"]), float(o["omega_high"])
    if not (0.0 < low < high < np.inf):
        raise ValueError(f"loes needs 0 < omega_low < omega_high, found {low:g} and {high:g}")
    for key, least, most in (("n", 8, 2000), ("max_iter", 1, 100_000)):
        v = o[key]
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or not least <= v <= most:
            raise ValueError(
                f"loes option {key} must be an integer from {least} to {most}, found {v!r}"
            )
    if not isinstance(o["simultaneous"], bool | np.bool_):
        raise ValueError(
            f"loes option simultaneous must be true or false, found {o['simultaneous']!r}"
        )
    if o["pitch_form"] not in ("short_period", "auto", "phugoid"):
        raise ValueError(
            "loes option pitch_form must be short_period, auto or phugoid, "
            f"found {o['pitch_form']!r}"
        )
    if o["basis"] not in ("auto", "loes", "modes"):
        raise ValueError(f"loes option basis must be auto, loes or modes, found {o['basis']!r}")
    if o["roll_form"] not in ("auto", "first_order", "coupled"):
        raise ValueError(
            f"loes option roll_form must be auto, first_order or coupled, found {o['roll_form']!r}"
        )
    return o


def _channels(stack: Stack, axis: str, o: Mapping[str, Any]) -> list[str]:
    if axis == "pitch":
        nz = "nz_pilot" if "nz_pilot" in stack.output_names else "nz"
        return ["q", nz] if o["simultaneous"] else ["q"]
    return ["p"] if axis == "roll" else ["beta"]


def _responses(
    stack: Stack,
    axis: str,
    omega: np.ndarray,
    o: Mapping[str, Any],
    modes: Modes | None = None,
) -> list[tuple]:
    """Per channel: (G, x, y, sign, i, j) of the high-order response at ``omega``; with
    ``modes`` by them (x and y None), without on all the states (x and y for dG along any
    direction)."""
    out = []
    for output in _channels(stack, axis, o):
        A, b, c, d, sign, i, j = stack_siso(stack, "yaw" if axis == "dutch_roll" else axis, output)
        if modes is not None:
            out.append((modes.response(b, c, d, omega), None, None, sign, i, j))
            continue
        G, x, y = siso_response(A, b, c, d, omega)
        out.append((G, x, y, sign, i, j))
    return out


# ------------------------------------------------------------------ starting values
def _start(
    stack: Stack, modes: Modes, axis: str, G: list[np.ndarray], omega: np.ndarray
) -> np.ndarray:
    """θ₀ of an axis's (first) form at every point (NaN in a row: no such mode)."""
    N, names = stack.size, stack.state_names
    ones, zeros = np.ones(N), np.zeros(N)
    if axis == "pitch":
        zeta, w, _ = modes.pair(("alpha", "w", "q"))
        k = names.index("alpha") if "alpha" in names else None
        z = -stack.A[:, k, k] if k is not None else 0.5 * w
        z = np.where(z > 0.0, z, 0.5 * w)
        theta = np.column_stack([ones, z, zeta, w, zeros, ones][: 4 + len(G)])
        form = FORMS["pitch_nz" if len(G) == 2 else "pitch"]
        theta[:, 0], theta[:, 4] = gain_start(G[0], omega, form, theta, 0)
        if len(G) == 2:
            theta[:, 5] = gain_start(G[1], omega, form, theta, 1)[0]
        return theta
    if axis == "roll":
        a = -modes.real_root(("p",))
        zeta, w, _ = modes.pair(("p",))  # (a roll merged with another real root)
        theta = np.column_stack([ones, np.where(np.isfinite(a), a, zeta * w), zeros])
        theta[:, 0], theta[:, 2] = gain_start(G[0], omega, FORMS["roll"], theta, 0)
        return theta
    zeta, w, _ = modes.pair(("beta", "v", "r"))
    theta = np.column_stack([ones, zeta, w, zeros])
    theta[:, 0], theta[:, 3] = gain_start(G[0], omega, FORMS["dutch_roll"], theta, 0)
    return theta


def _normalised(result: Fit, pairs: tuple[tuple[int, int], ...]) -> Fit:
    """(ζ, ω) and (−ζ, −ω) are one polynomial: the one with ω > 0."""
    theta = result.theta.copy()
    for iz, iw in pairs:
        neg = theta[:, iw] < 0.0
        theta[neg, iz], theta[neg, iw] = -theta[neg, iz], -theta[neg, iw]
    return Fit(theta, result.mismatch, result.status, result.iterations)


# ------------------------------------------------------------------------ the fits
def _padded(result: Fit, name: str, axis: str) -> Fit:
    """A fit of form ``name`` with θ in its axis's full layout (NaN where unused)."""
    theta = np.full((result.theta.shape[0], _WIDTH[axis]), np.nan)
    theta[:, list(_COLUMNS[name])] = result.theta
    return Fit(theta, result.mismatch, result.status, result.iterations)


def _merged(use: np.ndarray, richer: Fit, first: Fit) -> Fit:
    """``richer`` where ``use``, else ``first`` (both in the full layout)."""
    return Fit(
        np.where(use[:, None], richer.theta, first.theta),
        np.where(use, richer.mismatch, first.mismatch),
        np.where(use, richer.status, first.status),
        np.where(use, richer.iterations, first.iterations),
    )


def _refit(
    first: Fit,
    start: np.ndarray,
    G: list[np.ndarray],
    omega: np.ndarray,
    o: Mapping[str, Any],
    names: tuple[str, str, str],
    choice: str,
    limit: float,
) -> tuple[Fit, np.ndarray]:
    """The richer form ``names[1]`` fitted from ``start`` where the first form's mismatch
    exceeds ``limit`` (``choice`` ``"auto"``) or everywhere (``names[2]``), and kept where
    it converges and matches better (``"auto"``); (fit, where the richer form is used)."""
    axis, name, forced = names
    if choice == "auto":
        start[first.mismatch <= limit] = np.nan
    richer = _padded(
        fit(FORMS[name], G, omega, start, max_iter=int(o["max_iter"]), leave=(_SPEED[axis], _LEFT)),
        name,
        axis,
    )
    if choice == forced:
        return richer, np.ones(first.status.shape, bool)
    use = (richer.status == 0) & ~(richer.mismatch >= first.mismatch)
    return _merged(use, richer, first), use


def _fit_pitch(
    stack: Stack,
    modes: Modes,
    G: list[np.ndarray],
    omega: np.ndarray,
    theta0: np.ndarray,
    o: Mapping[str, Any],
) -> tuple[Fit, np.ndarray]:
    """The pitch fit and where it is the form with the phugoid (``pitch_form``)."""
    name = "pitch_nz" if len(G) == 2 else "pitch"
    first = _padded(
        fit(
            FORMS[name],
            G,
            omega,
            theta0,
            max_iter=int(o["max_iter"]),
            leave=(_SPEED["pitch"], _LEFT),
        ),
        name,
        "pitch",
    )
    if len(G) == 2 or o["pitch_form"] == "short_period":
        return first, np.zeros(stack.size, bool)
    zeta, w, _ = modes.pair(("V", "u"))
    k = stack.state_names.index("V") if "V" in stack.state_names else None
    z1 = -stack.A[:, k, k] if k is not None else 0.5 * w
    base = np.where(np.isfinite(first.theta[:, :5]), first.theta[:, :5], theta0[:, :5])
    start = np.column_stack([base, np.where(z1 > 0.0, z1, 0.5 * w), zeta, w])
    limit = float(o["pitch_phugoid_mismatch"])
    names = ("pitch", "pitch_phugoid", "phugoid")
    return _refit(first, start, G[:1], omega, o, names, o["pitch_form"], limit)


def _fit_roll(
    stack: Stack,
    modes: Modes,
    G: np.ndarray,
    omega: np.ndarray,
    theta0: np.ndarray,
    o: Mapping[str, Any],
) -> tuple[Fit, np.ndarray]:
    """The roll fit and where it is the form coupled with the Dutch roll (``roll_form``)."""
    first = _padded(
        fit(
            FORMS["roll"],
            [G],
            omega,
            theta0,
            max_iter=int(o["max_iter"]),
            leave=(_SPEED["roll"], _LEFT),
        ),
        "roll",
        "roll",
    )
    if o["roll_form"] == "first_order":
        return first, np.zeros(stack.size, bool)
    zeta, w, _ = modes.pair(("beta", "v", "r"))
    base = np.where(np.isfinite(first.theta[:, :3]), first.theta[:, :3], theta0)
    start = np.column_stack([base, zeta, 0.9 * w, zeta, w])
    limit = float(o["roll_coupling_mismatch"])
    return _refit(
        first, start, [G], omega, o, ("roll", "roll_coupled", "coupled"), o["roll_form"], limit
    )


def _stayed(result: Fit, theta0: np.ndarray, axis: str) -> Fit:
    """Status 5 where the fit's mode is more than 3 times faster or slower than the
    high-order mode it started from (a minimum of another mode: the phugoid …)."""
    k = _SPEED[axis]
    with np.errstate(all="ignore"):
        ratio = np.abs(result.theta[:, k] / theta0[:, k])
    left = (result.status == 0) & ~((ratio >= 1.0 / _LEFT) & (ratio <= _LEFT))
    theta = np.where(left[:, None], np.nan, result.theta)
    mismatch = np.where(left, np.nan, result.mismatch)
    return Fit(theta, mismatch, np.where(left, 5, result.status), result.iterations)


def _axis_fit(
    stack: Stack, modes: Modes, axis: str, o: Mapping[str, Any]
) -> tuple[Fit, np.ndarray, list, np.ndarray]:
    """(fit, richer, responses, ω) of one axis (richer: where the pitch form has the
    phugoid, the roll's is coupled with the Dutch roll), θ in the axis's full layout."""
    omega = fitting_omega(o)
    resp = _responses(stack, axis, omega, o, modes)
    G = [r[0] for r in resp]
    theta0 = _start(stack, modes, axis, G, omega)
    if axis == "roll":
        result, richer = _fit_roll(stack, modes, G[0], omega, theta0, o)
    elif axis == "pitch":
        result, richer = _fit_pitch(stack, modes, G, omega, theta0, o)
    else:
        result = fit(
            FORMS[axis], G, omega, theta0, max_iter=int(o["max_iter"]), leave=(_SPEED[axis], _LEFT)
        )
        result, richer = _padded(result, axis, axis), np.zeros(stack.size, bool)
    result = _stayed(_normalised(result, _PAIRS[axis]), theta0, axis)
    return result, richer & (result.status == 0), resp, omega


# ------------------------------------------------------------------- the quantities
def _values(axis: str, result: Fit, richer: np.ndarray, stack: Stack) -> dict[str, np.ndarray]:
    """The axis's quantities (not its Levels nor MUAD) from its fit."""
    t, N = result.theta, stack.size
    common = {"mismatch": result.mismatch, "status": result.status.astype(float)}
    if axis == "pitch":
        V = np.asarray(stack.condition.get("V", np.full(N, np.nan)), float)
        n_alpha = V * t[:, 1] / G0
        return {
            "omega_sp": t[:, 3],
            "zeta_sp": t[:, 2],
            "T_theta2": 1.0 / t[:, 1],
            "tau_e": t[:, 4],
            "K": t[:, 0],
            "K_nz": t[:, 5],
            "CAP": t[:, 3] ** 2 / n_alpha,
            "n_alpha": n_alpha,
            "phugoid": np.where(result.status == 0, richer.astype(float), np.nan),
            "T_theta1": 1.0 / t[:, 6],
            "zeta_p": t[:, 7],
            "omega_p": t[:, 8],
            **common,
        }
    if axis == "roll":
        return {
            "tau_R": 1.0 / t[:, 1],
            "tau_e": t[:, 2],
            "K": t[:, 0],
            "coupled": np.where(result.status == 0, richer.astype(float), np.nan),
            **{
                k: t[:, 3 + m] for m, k in enumerate(("zeta_phi", "omega_phi", "zeta_d", "omega_d"))
            },
            **common,
        }
    return {"omega_d": t[:, 2], "zeta_d": t[:, 1], "tau_e": t[:, 3], "K": t[:, 0], **common}


def _level_of(level: np.ndarray) -> np.ndarray:
    """The evaluator's Levels with 0 (not assessable) as NaN."""
    return np.where(level > 0, level, np.nan).astype(float)


def _levels(axis: str, v: Mapping[str, np.ndarray], stack: Stack) -> dict[str, np.ndarray]:
    """The axis's Levels by the registered rows (see the module text)."""
    fq = lazy.load("symflight.criteria")
    cat, cls = stack.category, stack.airplane_class

    def judge(name: str, inputs: Mapping[str, np.ndarray]) -> np.ndarray:
        return _level_of(fq.evaluate(name, inputs, cat, cls, detail=False).level)

    out = {"level_delay": delay_levels(v["tau_e"])}
    if axis == "pitch":
        out["level_damping"] = judge("short_period_damping", {"zeta": v["zeta_sp"]})
        sp = {"omega_sp": v["omega_sp"], "n_alpha": v["n_alpha"]}
        out["level_frequency"] = judge("short_period_frequency", sp)
    elif axis == "roll":
        a = 1.0 / v["tau_R"]
        roll = {"zeta": np.where(a > 0.0, 1.0, -1.0), "omega_n": np.abs(a)}
        out["level_roll_mode"] = judge("roll_mode", roll)
    else:
        dr = {"zeta": v["zeta_d"], "omega_n": v["omega_d"], "phi_beta": v["phi_beta"]}
        out["level_dutch_roll"] = judge("dutch_roll", dr)
    worst = np.fmax.reduce(np.stack(list(out.values())), axis=0)
    out["level"] = np.where(v["status"] == 0, worst, np.nan)
    return out


def _missing(axis: str, N: int) -> dict[str, np.ndarray]:
    """An axis the model cannot fit (no such input or output): NaN, status 4."""
    out = {k: np.full(N, np.nan) for k in (*_UNITS[axis], *_LEVELS[axis])}
    out["status"] = np.full(N, 4.0)
    return out


def _axis(stack: Stack, modes: Modes, axis: str, o: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """Every quantity of one axis."""
    try:
        result, coupled, resp, omega = _axis_fit(stack, modes, axis, o)
    except KeyError:
        return _missing(axis, stack.size)
    v = _values(axis, result, coupled, stack)
    if axis == "pitch":  # (against the form each point was fitted with)
        for name, where in (("pitch", ~coupled), ("pitch_phugoid", coupled)):
            theta = result.theta[:, list(_COLUMNS[name])]
            part = Fit(theta, result.mismatch, result.status, result.iterations)
            for k, x in muad_check(part, resp[0][0], omega, FORMS[name]).items():
                v[k] = np.where(where, x, v.get(k, np.nan))
    if axis == "dutch_roll":
        _, _, index = modes.pair(("beta", "v", "r"))
        v["phi_beta"] = np.where(result.status == 0, modes.ratio(index, "phi", "beta"), np.nan)
    v.update(_levels(axis, v, stack))
    if axis == "pitch":  # (a fit outside the MUAD envelopes judges nothing)
        v["level"] = np.where(v["muad"] == 1, v["level"], np.nan)
    return v


def compute(stack: Stack, options: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The LOES of every axis at every point of ``stack``: {``"loes.<axis>.<q>"``: (N,)}.

    Parameters
    ----------
    stack : Stack
        N linear models (the pilot's inputs among their inputs, q, p, β, r among their
        outputs; ``nz``/``nz_pilot`` for ``simultaneous``); ``condition["V"]`` for n/α.
    options : mapping
        :data:`DEFAULTS`' keys.

    Returns
    -------
    dict of str to numpy.ndarray
        :data:`QUANTITIES`, SI; NaN where not assessed (``status`` says why).

    Raises
    ------
    ValueError
        If an option is unknown or out of range.
    """
    o = _options(options)
    parts = []
    for part in stack_chunks(stack, size=FIT_CHUNK):
        modes = Modes(part.A, part.state_names)
        out: dict[str, np.ndarray] = {}
        for axis in AXIS_NAMES:
            for name, value in _axis(part, modes, axis, o).items():
                out[f"loes.{axis}.{name}"] = np.asarray(value, dtype=float)
        parts.append(out)
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


# ------------------------------------------------------------------ the derivatives
def _theta_of(axis: str, values: Mapping[str, np.ndarray]) -> np.ndarray:
    """θ of the axis's fit in its full layout, back from its quantities."""
    v = {
        k.split(".")[-1]: np.asarray(x, float)
        for k, x in values.items()
        if k.startswith(f"loes.{axis}.")
    }
    if axis == "pitch":
        cols = [v["K"], 1.0 / v["T_theta2"], v["zeta_sp"], v["omega_sp"], v["tau_e"], v["K_nz"]]
        return np.column_stack([*cols, 1.0 / v["T_theta1"], v["zeta_p"], v["omega_p"]])
    if axis == "roll":
        rest = [v[k] for k in ("zeta_phi", "omega_phi", "zeta_d", "omega_d")]
        return np.column_stack([v["K"], 1.0 / v["tau_R"], v["tau_e"], *rest])
    return np.column_stack([v["K"], v["zeta_d"], v["omega_d"], v["tau_e"]])


def equivalent_form(
    values: Mapping[str, np.ndarray], axis: str, point: int = 0
) -> tuple[Form, np.ndarray] | None:
    """The form and θ (1, p) an axis was fitted with at one point, from :func:`compute`'s
    values (None where it was not fitted): what a figure draws."""
    one = {k: np.asarray(x, float).reshape(-1)[point : point + 1] for k, x in values.items()}
    if not one.get(f"loes.{axis}.status", np.array([np.nan]))[0] == 0:
        return None
    theta = _theta_of(axis, one)
    channels = 2 if np.isfinite(one.get("loes.pitch.K_nz", np.array([np.nan]))[0]) else 1
    for mask, name in _groups(axis, one, channels):
        if mask[0]:
            form = FORMS[name]
            if name == "pitch_nz":
                return FORMS["pitch"], theta[:, :5]
            return form, theta[:, list(_COLUMNS[name])]
    return None


def _dG(resp: list[tuple], dirs: tuple[np.ndarray, ...]) -> list[np.ndarray]:
    """dG (N, W, k) of each channel along the directions (dA, dB, dC, dD)."""
    dA, dB, dC, dD = dirs
    out = []
    for _, x, y, sign, i, j in resp:
        db = sign[:, None, None] * dB[:, :, j, :]
        dd = sign[:, None] * dD[:, i, j, :]
        out.append(siso_response_derivative(x, y, dA, db, dC[:, i, :, :], dd))
    return out


def _d_quantities(
    axis: str, theta: np.ndarray, dt: np.ndarray, dM: np.ndarray, V: np.ndarray
) -> dict[str, np.ndarray]:
    """d(quantity) (N, k) from θ and dθ (N, width, k) in the axis's full layout, dM (N, k)."""
    d = {"mismatch": dM}
    if axis == "pitch":
        z, w = theta[:, 1, None], theta[:, 3, None]
        d.update(K=dt[:, 0], zeta_sp=dt[:, 2], omega_sp=dt[:, 3], tau_e=dt[:, 4], K_nz=dt[:, 5])
        d.update(T_theta2=-dt[:, 1] / z**2, n_alpha=V[:, None] * dt[:, 1] / G0)
        d["CAP"] = (w**2 * G0 / (V[:, None] * z)) * (2.0 * dt[:, 3] / w - dt[:, 1] / z)
        d.update(T_theta1=-dt[:, 6] / theta[:, 6, None] ** 2, zeta_p=dt[:, 7], omega_p=dt[:, 8])
        return d
    if axis == "roll":
        d.update(K=dt[:, 0], tau_R=-dt[:, 1] / theta[:, 1, None] ** 2, tau_e=dt[:, 2])
        for m, k in enumerate(("zeta_phi", "omega_phi", "zeta_d", "omega_d")):
            d[k] = dt[:, 3 + m]
        return d
    d.update(K=dt[:, 0], zeta_d=dt[:, 1], omega_d=dt[:, 2], tau_e=dt[:, 3])
    return d


def _groups(axis: str, values: Mapping[str, np.ndarray], channels: int) -> list[tuple]:
    """(points, form) of each form the axis's points were fitted with."""
    N = np.size(values[f"loes.{axis}.mismatch"])
    ok = np.isfinite(values[f"loes.{axis}.mismatch"])
    if axis == "dutch_roll":
        return [(ok, "dutch_roll")]
    flag, richer, plain = {
        "pitch": ("phugoid", "pitch_phugoid", "pitch_nz" if channels == 2 else "pitch"),
        "roll": ("coupled", "roll_coupled", "roll"),
    }[axis]
    used = np.asarray(values.get(f"loes.{axis}.{flag}", np.zeros(N)), float) == 1.0
    return [(ok & used, richer), (ok & ~used, plain)]


def _axis_derivative(
    stack: Stack, axis: str, values: Mapping[str, np.ndarray], dirs: tuple, o: Mapping[str, Any]
) -> dict[str, np.ndarray]:
    """d(quantity) of one axis along the k directions (NaN where the fit failed)."""
    N, k = stack.size, dirs[0].shape[-1]
    omega = fitting_omega(o)
    try:
        resp = _responses(stack, axis, omega, o)
    except KeyError:
        return {}
    G, dG = [r[0] for r in resp], _dG(resp, dirs)
    theta = _theta_of(axis, values)
    V = np.asarray(stack.condition.get("V", np.full(N, np.nan)), float)
    names = [q for q in _UNITS[axis] if q not in _NO_DERIVATIVE]
    out = {f"loes.{axis}.{q}": np.full((N, k), np.nan) for q in names}
    for mask, name in _groups(axis, values, len(G)):
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            continue
        cols = list(_COLUMNS[name])
        channels = 1 if name == "pitch_phugoid" else len(G)
        Gi, dGi = [g[idx] for g in G[:channels]], [g[idx] for g in dG[:channels]]
        dt, dM = fit_derivative(FORMS[name], Gi, omega, theta[idx][:, cols], dGi)
        full = np.full((idx.size, _WIDTH[axis], k), np.nan)
        full[:, cols] = dt
        for q, dq in _d_quantities(axis, theta[idx], full, dM, V[idx]).items():
            out[f"loes.{axis}.{q}"][idx] = dq
    return out


def derivative(
    stack: Stack,
    values: Mapping[str, np.ndarray],
    dirs: tuple[np.ndarray, ...],
    options: Mapping[str, Any],
) -> dict[str, np.ndarray]:
    """Exact derivatives of the LOES quantities along k directions of the matrices.

    Parameters
    ----------
    stack : Stack
        The stack :func:`compute` was given.
    values : mapping
        :func:`compute`'s result on it (the fit's parameters are read back from it).
    dirs : tuple of numpy.ndarray
        (dA, dB, dC, dD), shapes (N, n, n, k), (N, n, m, k), (N, p, n, k), (N, p, m, k).
    options : mapping
        As given to :func:`compute`.

    Returns
    -------
    dict of str to numpy.ndarray
        {name: (N, k)} for every continuous quantity (not the Levels, statuses, MUAD,
        |φ/β| nor ``coupled``); NaN where the fit failed.
    """
    o = _options(options)
    parts, lo = [], 0
    for part, d in stack_chunks(stack, tuple(dirs)):
        cut = {k: np.asarray(v)[lo : lo + part.size] for k, v in values.items()}
        out: dict[str, np.ndarray] = {}
        for axis in AXIS_NAMES:
            out.update(_axis_derivative(part, axis, cut, d, o))
        parts.append(out)
        lo += part.size
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


# ---------------------------------------------------------------------- registration
def _outputs(model: Any) -> tuple[str, ...]:
    """``nz_pilot`` where the deck has ``geometry.pilot``, else ``nz`` (if the model has
    it): the n_z of the simultaneous pitch fit."""
    names = getattr(model.spec, "linear_output_names", ())
    geometry = getattr(model.deck.spec, "geometry", None)
    pilot = getattr(geometry, "pilot", None) is not None
    if pilot and "nz_pilot" in names:
        return ("nz_pilot",)
    return ("nz",) if "nz" in names else ()


def _level_bounds(name: str, level: int, category: str) -> tuple | None:
    """``loes.<axis>.level_delay`` ≤ ``level`` as the bound on τ_e of
    :data:`~symflight.criteria.equivalent_delay_limits.EQUIVALENT_DELAY_ROWS`; None for the
    other Levels (MIL-F-8785C's, judged)."""
    axis, which = name.split(".")[1:3]
    rows = dict(EQUIVALENT_DELAY_ROWS)
    if which != "level_delay" or level not in rows:
        return None
    return ((f"loes.{axis}.tau_e", "<=", rows[level]),)


CRITERION = register(
    HQCriterion(
        name="loes",
        title="Lower-order equivalent systems, MIL-STD-1797A 4.2.1.2 (MIL-F-8785C 3.5.3)",
        quantities=QUANTITIES,
        outputs=_outputs,
        compute=compute,
        derivative=derivative,
        options=DEFAULTS,
        check=_options,
        level_bounds=_level_bounds,
    )
)
"""The registered criterion."""
