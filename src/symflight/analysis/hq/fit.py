"""The equivalent-system fit: a low-order transfer function matched to a high-order
frequency response at N points at once, and its exact derivatives.

A form (:class:`Form`) is a product of factors of the Laplace variable s, each a function
of a few of the fit's parameters θ: a gain K, first-order terms (s + a), second-order
terms (s² + 2ζω s + ω²) and a pure delay e^{−τs}, each in the numerator or the
denominator.  Its logarithm is a sum, so the value, the gradient and the Hessian of
log L(jω; θ) are written out exactly, factor by factor (:func:`log_form`); a pure delay
is represented exactly (no Padé approximation).

The cost is MIL-STD-1797A's mismatch, for each fitted response c with n frequencies,

    M = Σ_c (20/n) Σ_i [(ΔG_i)² + 0.01745 (ΔΦ_i)²],

ΔG the gain difference in dB and ΔΦ the phase difference in degrees of the high-order
response G and the form L, i.e. a weighted sum of squares of the real and imaginary
parts of e_i = log G_i − log L_i (the phase unwrapped along ω from its principal value at
the lowest frequency).  :func:`fit` minimises it by Levenberg-Marquardt (Marquardt's
diagonal scaling; the exact Hessian where it is positive definite, Gauss-Newton's JᵀJ
elsewhere), vectorised over the N points, a bounded number of iterations, with a status
per point (:data:`STATUS`), and ends with two Newton steps on the gradient (the cost
cannot resolve θ below about √ε relative; the gradient can), so that the computed θ is
the optimum to rounding and its derivatives are those of the computed values.

:func:`fit_derivative` gives dθ along k directions dG of the high-order response by the
implicit function theorem on the optimality conditions ∇_θ M(θ; G) = 0:
dθ = −(∂²M/∂θ²)⁻¹ (∂²M/∂θ∂G) dG, with the exact Hessian (Gauss-Newton term plus the
residuals times the exact second derivatives of log L), and dM.  :func:`siso_response`
gives G(jω) = c (jωI − A)⁻¹ b + d and :func:`siso_response_derivative` its exact
dG = c R dA R b + dc R b + c R db + dd (R = (jωI − A)⁻¹).

Beside them: :func:`muad_bounds` (the maximum unnoticeable added dynamics envelopes of
MIL-STD-1797A's LOES guidance, see :mod:`symflight.analysis.hq.loes`).  The modes the fits
start from, and the responses by the eigenvalues, are :mod:`symflight.analysis.hq.spectrum`'s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from symflight.analysis.hq.axes import AXES, pilot_sign
from symflight.analysis.hq.registry import Stack

__all__ = [
    "Factor",
    "Form",
    "Fit",
    "STATUS",
    "fit",
    "fit_derivative",
    "gain_start",
    "log_form",
    "mismatch_weights",
    "muad_bounds",
    "muad_check",
    "siso_response",
    "siso_response_derivative",
    "stack_chunks",
    "FIT_CHUNK",
    "stack_siso",
    "status_reasons",
    "LEAVE_AFTER",
]

#: status code -> what it means (per point; the fit's values are NaN where it is not 0)
STATUS: dict[int, str] = {
    0: "converged",
    1: "iteration limit reached",
    2: "no starting values (the high-order model has no such mode)",
    3: "non-finite response or parameters",
    4: "the model has no such input, output or state",
    5: "the fit left the mode it started from (more than 3 times faster or slower)",
}

#: iterations after which :func:`fit`'s ``leave`` stops a point that left its mode (the
#: converging fits of the F-16 SAS envelope need 5-26, one 57)
LEAVE_AFTER = 20

#: phase weight of the mismatch, per degree squared (MIL-STD-1797A)
PHASE_WEIGHT = 0.01745
_DB = 20.0 / np.log(10.0)  # dB per neper
_DEG = 180.0 / np.pi


@dataclass(frozen=True)
class Factor:
    """One factor of a form.

    Attributes
    ----------
    kind : {"gain", "first", "second", "delay", "origin"}
        K; (s + a); (s² + 2ζω s + ω²); e^{−τ s}; s.
    params : tuple of int
        Indices into θ: (K,), (a,), (ζ, ω), (τ,), ().
    power : int
        +1 in the numerator, −1 in the denominator (the delay and the gain: +1).
    """

    kind: str
    params: tuple[int, ...]
    power: int = 1


@dataclass(frozen=True)
class Form:
    """A low-order form: its parameter names and one factor list per fitted response."""

    names: tuple[str, ...]
    channels: tuple[tuple[Factor, ...], ...]

    @property
    def size(self) -> int:
        """The number of parameters."""
        return len(self.names)


@dataclass(frozen=True, eq=False)
class Fit:
    """The fit at N points.

    Attributes
    ----------
    theta : numpy.ndarray
        (N, p) parameters (NaN where ``status`` is not 0).
    mismatch : numpy.ndarray
        (N,) the cost M (NaN where not converged).
    status : numpy.ndarray
        (N,) codes of :data:`STATUS`.
    iterations : numpy.ndarray
        (N,) Levenberg-Marquardt iterations used.
    """

    theta: np.ndarray
    mismatch: np.ndarray
    status: np.ndarray
    iterations: np.ndarray


# --------------------------------------------------------------- the high-order side
def siso_response(
    A: np.ndarray,
    b: np.ndarray,
    c: np.ndarray,
    d: np.ndarray,
    omega: np.ndarray,
    adjoint: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """G(jω) = c (jωI − A)⁻¹ b + d at N points and W frequencies.

    Parameters
    ----------
    A : numpy.ndarray
        (N, n, n).
    b, c : numpy.ndarray
        (N, n).
    d : numpy.ndarray
        (N,).
    omega : numpy.ndarray
        (W,) rad/s.
    adjoint : bool
        Also solve for y (the derivatives need it; the response does not).

    Returns
    -------
    G, x, y : numpy.ndarray
        (N, W) the response; (N, W, n) x = R b and y = Rᵀ cᵀ (None without ``adjoint``).
    """
    n = A.shape[-1]
    s = 1j * omega
    M = s[None, :, None, None] * np.eye(n) - A[:, None, :, :]
    x = np.linalg.solve(M, np.broadcast_to(b[:, None, :, None], (*M.shape[:3], 1)))[..., 0]
    G = np.einsum("nwi,ni->nw", x, c) + d[:, None]
    if not adjoint:
        return G, x, None
    Mt = np.swapaxes(M, -1, -2)
    y = np.linalg.solve(Mt, np.broadcast_to(c[:, None, :, None], (*M.shape[:3], 1)))[..., 0]
    return G, x, y


def stack_siso(
    stack: Stack, axis: str, output: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, int]:
    """(A, b, c, d, sign, i, j) of the response ``output`` to the pilot's input of ``axis``
    at every point (the pilot's sign applied to b and d; i the output's row of C, j the
    control's column of B).

    Raises
    ------
    KeyError
        If the stack has no such input, output or rate (the message names it).
    """
    control, rate = AXES[axis]
    for name, known, what in (
        (control, stack.input_names, "input"),
        (output, stack.output_names, "output"),
        (rate, stack.output_names, "output"),
    ):
        if name not in known:
            raise KeyError(f"the linear models have no {what} {name!r}")
    j, i = stack.input_names.index(control), stack.output_names.index(output)
    b = stack.B[:, :, j]
    sign = pilot_sign(stack.A, b, stack.C[:, stack.output_names.index(rate), :])
    return stack.A, sign[:, None] * b, stack.C[:, i, :], sign * stack.D[:, i, j], sign, i, j


CHUNK = 256
"""Points whose responses are solved at once (their (N, W, n, n) systems bound the memory)."""

FIT_CHUNK = 16384
"""Points fitted at once from the modes' responses (no (N, W, n, n) array: the memory is
about 2 kB a point; one chunk of a study's stack shares each iteration's fixed cost)."""


def stack_chunks(
    stack: Stack, dirs: tuple[np.ndarray, ...] = (), size: int | None = None
) -> list[Any]:
    """The stack (and directions) in pieces of at most ``size`` points (default
    :data:`CHUNK`)."""
    size = CHUNK if size is None else size
    if stack.size <= size:
        return [(stack, dirs) if dirs else stack]
    out = []
    for lo in range(0, stack.size, size):
        cut = slice(lo, lo + size)
        part = Stack(
            **{
                **vars(stack),
                **{k: getattr(stack, k)[cut] for k in "ABCD"},
                "condition": {k: np.asarray(v)[cut] for k, v in stack.condition.items()},
                "y0": {k: np.asarray(v)[cut] for k, v in stack.y0.items()},
            }
        )
        out.append((part, tuple(d[cut] for d in dirs)) if dirs else part)
    return out


def siso_response_derivative(
    x: np.ndarray,
    y: np.ndarray,
    dA: np.ndarray,
    db: np.ndarray,
    dc: np.ndarray,
    dd: np.ndarray,
) -> np.ndarray:
    """dG(jω) = c R dA R b + dc R b + c R db + dd along k directions: (N, W, k).

    ``x`` and ``y`` are :func:`siso_response`'s; dA (N, n, n, k), db and dc (N, n, k),
    dd (N, k)."""
    dG = np.einsum("nwi,nijk,nwj->nwk", y, dA, x)
    dG += np.einsum("nwi,nik->nwk", x, dc) + np.einsum("nwi,nik->nwk", y, db)
    return dG + dd[:, None, :]


# ------------------------------------------------------------------ the form's side
def _factor_terms(
    f: Factor, theta: np.ndarray, w: np.ndarray, order: int
) -> tuple[Any, Any, list[np.ndarray], list[list[np.ndarray]]]:
    """One factor at s = jω (``w`` (1, W) the frequencies): (v, d) with log of the factor
    = log v + d (v its value, d = −jτω of a delay, whose v is 1; else d = 0), (with
    ``order`` ≥ 1) the gradient of its log and (2) the Hessian in its own parameters:
    arrays broadcastable to (N, W) (a gain's are (N, 1), an origin's (1, W); a delay's
    Hessian is empty: it is linear)."""
    p = [theta[:, i][:, None] for i in f.params]
    if f.kind == "gain":
        K = p[0] + 0j
        return K, 0.0, [1.0 / K], [[-1.0 / K**2]]
    if f.kind == "delay":
        return 1.0, -1j * p[0] * w, [-1j * w], []
    if f.kind == "origin":
        return 1j * w, 0.0, [], []
    if f.kind == "first":
        v = p[0] + 1j * w
        if order == 0:
            return v, 0.0, [], []
        g = 1.0 / v
        return v, 0.0, [g], [[-g * g]]
    zeta, wn = p
    v = (wn * wn - w * w) + 2j * zeta * wn * w
    if order == 0:
        return v, 0.0, [], []
    inv = 1.0 / v
    gz, gw = 2j * wn * w * inv, (2j * zeta * w + 2.0 * wn) * inv
    if order == 1:
        return v, 0.0, [gz, gw], []
    cross = 2j * w * inv - gz * gw
    return v, 0.0, [gz, gw], [[-gz * gz, cross], [cross, 2.0 * inv - gw * gw]]


def _clog(v: Any) -> np.ndarray:
    """The principal log of v (complex, broadcast): ½ ln|v|² and arctan2 (branch (−π, π]),
    as ``np.log`` to rounding in a fraction of its time."""
    v = np.asarray(v, complex)
    out = np.empty(v.shape, complex)
    out.real = 0.5 * np.log(v.real * v.real + v.imag * v.imag)
    out.imag = np.arctan2(v.imag, v.real)
    return out


def log_form(
    form: Form, theta: np.ndarray, omega: np.ndarray, channel: int, hessian: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """log L(jω; θ) of one channel (the sum of its factors' principal logs), its gradient
    (N, W, p) and, with ``hessian``, its Hessian (N, W, p, p), exactly."""
    N, p = theta.shape
    w = np.asarray(omega, float)[None, :]
    value = np.zeros((N, w.size), complex)
    grad = np.zeros((N, w.size, p), complex)
    hess = np.zeros((N, w.size, p, p), complex) if hessian else None
    for f in form.channels[channel]:
        v, d, g, h = _factor_terms(f, theta, w, 2 if hessian else 1)
        value += f.power * (_clog(v) + d)
        for a, i in enumerate(f.params):
            grad[:, :, i] += f.power * g[a]
            for b, j in enumerate(f.params if (hess is not None and h) else ()):
                hess[:, :, i, j] += f.power * h[a][b]  # type: ignore[index]
    return value, grad, hess


def mismatch_weights(n: int) -> tuple[float, float]:
    """The weights (c_gain, c_phase) of Re e and Im e in the residual vector r, so that
    Σ r² = (20/n) Σ [(ΔG dB)² + 0.01745 (ΔΦ deg)²]."""
    scale = np.sqrt(20.0 / n)
    return scale * _DB, scale * np.sqrt(PHASE_WEIGHT) * _DEG


def _log_ratio(logG: Any, logL: Any) -> np.ndarray:
    """e = log G − log L with its imaginary part unwrapped along ω (from its principal
    value at the lowest frequency).  Only e modulo 2πj matters: the steps' wrapping does
    not depend on where the values were wrapped, so only the first column is, and the
    residuals pass log(G/L) with L's delays apart (one log a channel, not one a factor)."""
    e = np.asarray(logG - logL, complex)
    phase = e.imag
    step = np.diff(phase, axis=-1)
    step -= (2.0 * np.pi) * np.round(step * (0.5 / np.pi))
    first = np.mod(phase[..., :1] + np.pi, 2.0 * np.pi) - np.pi
    e.imag[..., :1] = first
    e.imag[..., 1:] = first + np.cumsum(step, axis=-1)
    return e


def _gram(Jt: np.ndarray) -> np.ndarray:
    """JᵀJ per point (N, p, p) of Jᵀ (N, p, R), by matmul (einsum's loop is 7× slower)."""
    return np.matmul(Jt, np.swapaxes(Jt, 1, 2))


def _positive_definite(M: np.ndarray) -> np.ndarray:
    """Whether each symmetric M (N, p, p) is positive definite: Cholesky's pivots, the
    points at once (a loop over p², not over N; NaN: not)."""
    N, p, _ = M.shape
    L = np.zeros((N, p, p))
    ok = np.ones(N, bool)
    for j in range(p):
        d = M[:, j, j] - np.einsum("nk,nk->n", L[:, j, :j], L[:, j, :j])
        ok &= d > 0.0
        L[:, j, j] = np.sqrt(np.where(d > 0.0, d, 1.0))
        below = M[:, j + 1 :, j] - np.einsum("nik,nk->ni", L[:, j + 1 :, :j], L[:, j, :j])
        L[:, j + 1 :, j] = below / L[:, j, j, None]
    return ok


def _jt(J: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Jᵀr per point (N, p) of Jᵀ (N, p, R)."""
    return np.matmul(J, r[..., None])[..., 0]


def _residuals(
    form: Form, theta: np.ndarray, G: Sequence[np.ndarray], omega: np.ndarray, order: int
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """r (N, R); with ``order`` ≥ 1 (∂r/∂θ)ᵀ (N, p, R); with 2 also S = Σ_i r_i ∂²r_i
    (N, p, p), the second-order part of the Hessian of M/2 (= −Re Σ_ω a ∂²log L with
    a = c_g² Re e − j c_p² Im e), summed factor by factor (no (N, W, p, p) array)."""
    cg, cp = mismatch_weights(omega.size)
    N, p = theta.shape
    W = omega.size
    w = np.asarray(omega, float)[None, :]
    r = np.empty((N, 2 * W * len(G)))
    J = np.empty((N, p, r.shape[1])) if order >= 1 else None
    S = np.zeros((N, p, p)) if order >= 2 else None
    for k, Gk in enumerate(G):
        terms = [(f, _factor_terms(f, theta, w, order)) for f in form.channels[k]]
        ratio, delay = Gk, 0.0  # (G/L with L's delays apart: one log a channel)
        for f, (v, d, _, _) in terms:
            ratio = ratio / v if f.power == 1 else ratio * v
            delay = delay + d
        e = _log_ratio(_clog(ratio), delay)
        re, im = slice(2 * k * W, (2 * k + 1) * W), slice((2 * k + 1) * W, (2 * k + 2) * W)
        r[:, re], r[:, im] = cg * e.real, cp * e.imag
        if J is None:
            continue
        a = cg * cg * e.real - 1j * (cp * cp * e.imag)
        grads: dict[int, Any] = {}
        for f, (_, _, g, h) in terms:
            for m, i in enumerate(f.params):
                grads[i] = grads.get(i, 0.0) + (g[m] if f.power == 1 else -g[m])
                for n, j in enumerate(f.params if (S is not None and h) else ()):
                    S[:, i, j] -= f.power * np.sum((a * h[m][n]).real, axis=1)  # type: ignore[index]
        for i in range(p):
            g = grads.get(i)
            if g is None:
                J[:, i, re] = J[:, i, im] = 0.0
            else:
                J[:, i, re], J[:, i, im] = -cg * g.real, -cp * g.imag
    return r, J, S


def fit(
    form: Form,
    G: Sequence[np.ndarray],
    omega: np.ndarray,
    theta0: np.ndarray,
    *,
    max_iter: int = 100,
    xtol: float = 1e-9,
    leave: tuple[int, float] | None = None,
) -> Fit:
    """Fit ``form`` to the responses ``G`` (one (N, W) array per channel) at N points.

    Parameters
    ----------
    form : Form
        The low-order form.
    G : sequence of numpy.ndarray
        The high-order responses at ``omega``, one per channel of the form.
    omega : numpy.ndarray
        (W,) the fitting frequencies, rad/s.
    theta0 : numpy.ndarray
        (N, p) starting values (a row with a NaN: not fitted, status 2).
    max_iter : int
        The bound on Levenberg-Marquardt iterations (status 1 beyond it).
    xtol : float
        Converged when an accepted step changes every parameter by less than ``xtol``
        relative to its size (plus 1e-6: a parameter at 0), when the predicted decrease
        is below rounding, when no step lowers the cost any more and the gradient is at
        rounding level, or when the cost is below 1e-26.
    leave : (int, float), optional
        ``(k, factor)``: a point still iterating after :data:`LEAVE_AFTER` iterations whose
        θ_k (its mode's frequency) lies more than ``factor`` times above or below its start
        is stopped there, status 5 — it is on its way to another mode's minimum (the
        phugoid's, …), which the criterion would refuse once converged, and such fits
        otherwise run to ``max_iter`` (a seventh of a 10 000-point F-16 study's points).

    Returns
    -------
    Fit
    """
    N = theta0.shape[0]
    theta = np.array(theta0, float)
    status = np.where(np.isfinite(theta).all(axis=1), 1, 2)
    resp = [np.asarray(g, complex) for g in G]
    bad = ~np.all([(np.isfinite(g) & (g != 0)).all(axis=1) for g in resp], axis=0)
    status[bad & (status == 1)] = 3
    lam = np.full(N, 1e-3)
    iterations = np.zeros(N, int)
    act = np.flatnonzero(status == 1)
    with np.errstate(all="ignore"):  # r, J and S at θ, carried from step to step
        start = _residuals(form, theta[act], [g[act] for g in resp], omega, 2)
    here = [np.zeros((N, *b.shape[1:])) for b in start]
    for a, b in zip(here, start, strict=True):
        a[act] = b
    for step in range(1, max_iter + 1):
        act = np.flatnonzero(status == 1)
        if act.size == 0:
            break
        done, theta[act], lam[act], now = _lm_step(
            form, theta[act], [g[act] for g in resp], omega, lam[act], xtol, [a[act] for a in here]
        )
        for a, b in zip(here, now, strict=True):
            a[act] = b
        iterations[act] += 1
        status[act[done]] = 0
        if leave is not None and step >= LEAVE_AFTER:  # (every active point took `step`)
            k, factor = leave
            with np.errstate(all="ignore"):
                ratio = np.abs(theta[act, k] / theta0[act, k])
            gone = (status[act] == 1) & ~((ratio >= 1.0 / factor) & (ratio <= factor))
            status[act[gone]] = 5
    done = np.flatnonzero(status == 0)
    if done.size:
        theta[done] = _polish(form, theta[done], [g[done] for g in resp], omega)
    status[(status == 0) & ~np.isfinite(theta).all(axis=1)] = 3
    with np.errstate(all="ignore"):
        r, _, _ = _residuals(form, np.nan_to_num(theta, nan=1.0), resp, omega, 0)
    mismatch = np.where(status == 0, np.sum(r * r, axis=1), np.nan)
    theta[status != 0] = np.nan
    return Fit(theta, mismatch, status, iterations)


def _lm_step(
    form: Form,
    theta: np.ndarray,
    G: Sequence[np.ndarray],
    omega: np.ndarray,
    lam: np.ndarray,
    xtol: float,
    here: Sequence[np.ndarray],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[np.ndarray]]:
    """One Levenberg-Marquardt step at the active points: (converged, θ, λ, (r, J, S) at
    the new θ), from (r, J, S) at θ (``here``).

    The step solves (H + λ diag(JᵀJ)) δ = −Jᵀr with H the exact Hessian of M/2
    (JᵀJ + Σ r ∂²r) where it is positive definite (Newton: quadratic convergence also
    for a non-zero mismatch), else the Gauss-Newton JᵀJ."""
    r, J, S = here
    cost = np.sum(r * r, axis=1)
    JTJ = _gram(J)
    full = JTJ + S
    with np.errstate(all="ignore"):
        pd = _positive_definite(full)
    hess = np.where(pd[:, None, None], full, JTJ)
    g = _jt(J, r)
    diag = np.einsum("nii->ni", JTJ)
    scale = np.maximum(diag, 1e-12 * np.max(diag, axis=1, keepdims=True) + 1e-300)
    lhs = hess + lam[:, None, None] * (scale[:, :, None] * np.eye(theta.shape[1]))
    with np.errstate(all="ignore"):
        step = -np.linalg.solve(lhs, g[..., None])[..., 0]
        trial = theta + step
        there = _residuals(form, trial, G, omega, 2)
        cost_t = np.sum(there[0] * there[0], axis=1)
    # (a cost within rounding of the last is accepted: it cannot tell θ apart below
    # about √ε relative; a predicted decrease below rounding is converged)
    ok = np.isfinite(cost_t) & (cost_t <= cost * (1.0 + 1e-12) + 1e-300)
    small = np.all(np.abs(step) <= xtol * (np.abs(theta) + 1e-6), axis=1)
    tiny = np.abs(np.einsum("ni,ni->n", g, step)) <= 1e-13 * cost
    # (no step lowers the cost: converged only where the gradient is at rounding level)
    flat = np.all(np.abs(g) * (np.abs(theta) + 1e-6) <= 1e-9 * (cost[:, None] + 1e-30), axis=1)
    stuck = (lam > 1e12) & flat
    theta = np.where(ok[:, None], trial, theta)
    lam = np.where(ok, np.maximum(lam / 10.0, 1e-15), lam * 4.0)
    for a, b in zip(here, there, strict=True):  # (``there`` is this step's own)
        np.copyto(b, a, where=~ok.reshape(-1, *[1] * (a.ndim - 1)))
    return (ok & (small | tiny)) | stuck | (cost < 1e-26), theta, lam, list(there)


def _polish(
    form: Form, theta: np.ndarray, G: Sequence[np.ndarray], omega: np.ndarray
) -> np.ndarray:
    """Two Newton steps on ∇_θ M = 0 at converged points (the cost cannot tell θ apart
    below about √ε relative; the gradient can): θ to rounding, so that the implicit
    function theorem's derivatives are those of the computed values.  A step is taken
    only where the Hessian is positive definite and the step is below 1e-6 relative."""
    for _ in range(2):
        r, J, S = _residuals(form, theta, G, omega, 2)
        assert J is not None and S is not None
        hess = _gram(J) + S
        g = _jt(J, r)
        with np.errstate(all="ignore"):
            pd = _positive_definite(hess)
            step = -np.linalg.solve(
                np.where(pd[:, None, None], hess, np.eye(theta.shape[1])), g[..., None]
            )[..., 0]
        near = np.all(np.abs(step) <= 1e-6 * (np.abs(theta) + 1e-6), axis=1)
        theta = np.where((pd & near & np.isfinite(step).all(axis=1))[:, None], theta + step, theta)
    return theta


def gain_start(
    G: np.ndarray, omega: np.ndarray, form: Form, theta: np.ndarray, channel: int
) -> tuple[np.ndarray, np.ndarray]:
    """K and τ from the response over the form with K = 1, τ = 0: the ratio's median
    magnitude with the sign of its real part at the lowest frequency, and the
    least-squares slope of its phase (at least 0)."""
    logL, _, _ = log_form(form, np.nan_to_num(theta, nan=1.0), omega, channel)
    with np.errstate(all="ignore"):
        ratio = G / np.exp(logL)
        K = np.median(np.abs(ratio), axis=1) * np.where(ratio[:, 0].real < 0.0, -1.0, 1.0)
        phase = np.unwrap(np.angle(ratio * np.sign(K)[:, None]), axis=1)
    return K, np.maximum(-(phase @ omega) / (omega @ omega), 0.0)


def fit_derivative(
    form: Form,
    G: Sequence[np.ndarray],
    omega: np.ndarray,
    theta: np.ndarray,
    dG: Sequence[np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """dθ (N, p, k) and dM (N, k) of a converged fit along k directions dG (one (N, W, k)
    array per channel), by the implicit function theorem on ∇_θ M = 0 (exact Hessian)."""
    cg, cp = mismatch_weights(omega.size)
    r, J, S = _residuals(form, theta, [np.asarray(g, complex) for g in G], omega, 2)
    assert J is not None and S is not None
    drs = []
    for g, dg in zip(G, dG, strict=True):
        rel = dg / g[..., None]
        drs += [cg * rel.real, cp * rel.imag]
    dr = np.concatenate(drs, axis=1)
    hess = _gram(J) + S
    rhs = np.matmul(J, dr)
    dtheta = -np.linalg.solve(hess, rhs)
    dM = 2.0 * np.einsum("nr,nrk->nk", r, dr + np.matmul(np.swapaxes(J, 1, 2), dtheta))
    return dtheta, dM


# -------------------------------------------------------------------------- MUAD
def muad_bounds(omega: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The MUAD envelopes at ``omega``: (lower gain, upper gain) in dB and (lower phase,
    upper phase) in degrees (see the module text)."""
    s = 1j * np.asarray(omega, float)

    def ratio(num: tuple[float, ...], den: tuple[float, ...]) -> np.ndarray:
        return np.polyval(num, s) / np.polyval(den, s)

    def phase(num: tuple[float, ...], den: tuple[float, ...], delay: float) -> np.ndarray:
        lead = np.angle(np.polyval(num, s)) - np.angle(np.polyval(den, s))
        return np.degrees(lead + delay * s.imag)

    lower_g = 20.0 * np.log10(np.abs(ratio((0.0955, 9.92, 2.15), (1.0, 11.6, 4.96))))
    upper_g = 20.0 * np.log10(np.abs(ratio((3.16, 31.61, 22.79), (1.0, 27.14, 1.84))))
    lower_p = phase((475.32, 184100.0, 29456.1), (1.0, 11.66, 0.0389), -0.0072)
    upper_p = phase((68.89, 1100.12, -275.22), (1.0, 39.94, 9.99), 0.006)
    return lower_g, upper_g, lower_p, upper_p


def muad_check(result: Fit, G: np.ndarray, omega: np.ndarray, form: Form) -> dict[str, np.ndarray]:
    """Whether HOS/LOES of q/F_s stays inside the MUAD envelopes, and where it leaves."""
    logL, _, _ = log_form(form, np.nan_to_num(result.theta, nan=1.0), omega, 0)
    e = np.log(G + 0j) - logL
    gain = 20.0 / np.log(10.0) * e.real
    phase = np.degrees(np.unwrap(np.angle(np.exp(1j * e.imag)), axis=1))
    lg, ug, lp, up = muad_bounds(omega)
    out = (gain < lg) | (gain > ug) | (phase < lp) | (phase > up)
    first = np.where(out.any(axis=1), omega[np.argmax(out, axis=1)], np.nan)
    ok = result.status == 0
    return {
        "muad": np.where(ok, (~out.any(axis=1)).astype(float), np.nan),
        "muad_omega": np.where(ok, first, np.nan),
    }


def status_reasons(values: Mapping[str, np.ndarray]) -> np.ndarray:
    """(N,) str: ``"<axis>: <why>"`` (:data:`STATUS`) of every ``….<axis>.status`` of
    ``values`` that is not 0, joined by ``"; "`` (``""`` where every fit converged)."""
    codes = {k.split(".")[-2]: np.asarray(v) for k, v in values.items() if k.endswith(".status")}
    n = max((v.size for v in codes.values()), default=0)
    out = np.full(n, "", dtype=object)
    for axis, code in codes.items():
        for k in np.flatnonzero(np.isfinite(code) & (code != 0)):
            why = f"{axis}: {STATUS.get(int(code[k]), 'unknown status')}"
            out[k] = f"{out[k]}; {why}" if out[k] else why
    return out
