"""Gibson's dropback: the pitch attitude after a step-and-hold of stick, exact.

At each of a stack's N points the linear model's response to a pulse of the pilot's pitch
input F_s (aft stick positive, :mod:`symflight.analysis.hq.axes`) of length T is computed
exactly, by matrix exponentials (e^M of the input-augmented matrix [[A, b], [0, 0]] t,
vectorised, checked against ``scipy.linalg.expm``; no ODE tolerance):

* q_ss -- the pitch rate at release, t = T (the held rate);
* q_peak -- the largest pitch rate during the hold, found on a grid of the hold and refined
  by Newton steps on q̇(t) = 0 (exact propagation, to rounding);
* dropback = θ(T) − θ(T + T_after): positive when the attitude drops back after release,
  negative when it keeps rising; ``dropback_ratio`` = dropback/q_ss (s),
  ``qpeak_ratio`` = q_peak/q_ss, ``q_overshoot`` = q_peak/q_ss − 1.

**The short-term response** (option ``speed``): by default the attitude response with the
speed and the altitude held (the states V, u, H of :data:`LONG_TERM` taken out), the
short-term response Gibson's criterion judges: with them free a low-speed phugoid within the
hold pulls the pitch rate back towards 0 before the release, so that q_ss is no steady rate
at all (the F-16 SAS at 300 ft/s, 30 000 ft: q_ss 0.001 of the input, DB/q_ss 1900 s;
held, 0.149 and 4.39 s); ``speed: free`` keeps the whole model.

**The pulse** (option ``pulse``, s; ``after``, s, the time after release at which the
attitude is read): Gibson's method holds the stick until the pitch rate is steady, then
releases it.  By default both are 5/σ, σ the slowest decay rate among the short-term poles
(those of modulus ≥ ``omega_low`` = 0.1 rad/s whose eigenvectors are more in α and q than
in V and H, :data:`SHORT_TERM`, so that the phugoid and the height mode, which a pilot's
attitude hold does not wait for, are left out at any speed) that take part in the pitch
rate's response (a share |residue/λ| of q/F_s's step of at least :data:`RESIDUE_SHARE` of
the largest: a lateral root coupled in at rounding level does not set a pitch hold): every
short-term transient of q has then decayed to e⁻⁵ = 0.7 % of its size.  For the classical
attitude response K(s + 1/T_θ2)/(s(s² + 2ζωs + ω²)) the ratio tends to T_θ2 − 2ζ/ω as the
pulse and the time after it grow (``tests/test_dropback.py`` checks both the exact
finite-pulse value and this limit).  Points whose short-term poles are not all stable have NaN.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from symflight.analysis.hq.axes import pilot_sign, structural_states
from symflight.analysis.hq.bandwidth import (
    OMEGA_LOW,
    by_chunks,
    chunks,
    output_weights,
    stack_siso,
)
from symflight.analysis.hq.registry import (
    HQCriterion,
    Stack,
    box_bounds,
    check_positive,
    register,
)
from symflight.criteria.bandwidth_limits import region_level
from symflight.criteria.dropback_limits import DROPBACK_REGIONS

__all__ = [
    "QUANTITIES",
    "SAMPLES",
    "expm",
    "RESIDUE_SHARE",
    "LONG_TERM",
    "SHORT_TERM",
    "pulse_length",
    "pulse_response",
    "compute",
    "time_history",
    "DROPBACK",
]

#: the quantities -> SI unit
QUANTITIES = {
    "dropback.dropback_ratio": "s",
    "dropback.qpeak_ratio": "",
    "dropback.q_overshoot": "",
    "dropback.q_ss": "rad/s",
    "dropback.pulse": "s",
    "dropback.level": "",
}
#: samples of the hold on which q's peak is bracketed
SAMPLES = 200


#: a short-term pole sets the pulse where its share of the pitch rate's step response,
#: |residue/λ| in q/F_s, is at least this fraction of the largest (the yaw damper's washout
#: root reaches the F-16's pitch through the engine's gyroscopic coupling at 1e-9 of the
#: short period's: it must not set the hold of a pitch input)
RESIDUE_SHARE = 1e-3

#: the states of the long-term motion: a pole whose eigenvector's participation is more in
#: these than in α and q is the phugoid's or the height mode's, which a pitch hold does not
#: wait for, whatever its frequency (the F-16 SAS's phugoid is 0.14 rad/s against a 1.3
#: rad/s short period at 300 ft/s, 30 000 ft)
LONG_TERM = ("V", "u", "H")
SHORT_TERM = ("alpha", "w", "q")


def _slowest(
    A: np.ndarray, b: np.ndarray, c: np.ndarray, names: Sequence[str], omega_low: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(λ, V, W = V⁻¹, the index of the slowest short-term pole that takes part in c's
    response to b (:data:`RESIDUE_SHARE`), whether every short-term pole is stable); a
    short-term pole: of modulus ≥ ``omega_low``, more in :data:`SHORT_TERM` than in
    :data:`LONG_TERM` (``names``: the states of A)."""
    lam, V = np.linalg.eig(np.asarray(A, dtype=float))
    W = np.linalg.inv(V)
    part = np.abs(V * np.swapaxes(W, -1, -2))  # (N, state, pole) participation factors
    share = [sum(part[:, k] for k, n in enumerate(names) if n in group)
             for group in (SHORT_TERM, LONG_TERM)]  # fmt: skip
    short = (np.abs(lam) >= omega_low) & ~(np.asarray(share[1]) > np.asarray(share[0]))
    with np.errstate(all="ignore"):
        amp = np.abs(np.einsum("ni,nij->nj", c, V) * np.einsum("nij,nj->ni", W, b) / lam)
    amp = np.where(np.isfinite(amp) & short, amp, 0.0)
    takes_part = short & (amp >= RESIDUE_SHARE * amp.max(axis=-1, keepdims=True))
    i = np.argmin(np.where(takes_part, -lam.real, np.inf), axis=-1)
    stable = np.all(~short | (lam.real < 0), axis=-1) & takes_part.any(axis=-1)
    return lam, V, W, i, stable


def pulse_length(
    A: np.ndarray,
    b: np.ndarray,
    c: np.ndarray,
    names: Sequence[str],
    omega_low: float = OMEGA_LOW,
) -> np.ndarray:
    """5/σ per point, σ the slowest decay rate of the short-term eigenvalues (``names``: A's
    states; :func:`_slowest`) that take part in the pitch rate's response (``c``, the q
    row, to ``b``: :data:`RESIDUE_SHARE`); NaN where a short-term eigenvalue is not stable."""
    return _pulse(_slowest(A, b, c, names, omega_low))


def _pulse(slowest: tuple[np.ndarray, ...]) -> np.ndarray:
    """5/σ of :func:`_slowest`'s eigenvalue (NaN where a short-term one is not stable)."""
    lam, _, _, i, stable = slowest
    sigma = -lam[np.arange(lam.shape[0]), i].real
    return np.where(stable & (sigma > 0), 5.0 / np.where(sigma > 0, sigma, 1.0), np.nan)


def expm(M: np.ndarray) -> np.ndarray:
    """e^M of each matrix of a stack (N, n, n): scaling and squaring with an 18-term Taylor
    series on ‖M/2^s‖₁ ≤ 1/2 (truncation 0.5¹⁹/19! ≈ 1.6e-23), vectorised over N
    (scipy.linalg.expm loops over a stack in Python: about 2 ms a matrix)."""
    M = np.asarray(M, dtype=float)
    norm = np.abs(M).sum(axis=-2).max(axis=-1)
    s = np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / 0.5))).astype(int)
    X = M / (2.0**s)[:, None, None]
    eye = np.broadcast_to(np.eye(M.shape[-1]), M.shape)
    E, term = eye.copy(), eye.copy()
    for k in range(1, 19):
        term = term @ X / k
        E = E + term
    for k in range(int(s.max(initial=0))):
        E = np.where((k < s)[:, None, None], E @ E, E)
    return E


def _flow(A: np.ndarray, b: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """e^(A t) and ∫₀ᵗ e^(A s) ds b per point (t (N,)), by one e^M of [[A, b], [0, 0]] t."""
    N, n = b.shape
    M = np.zeros((N, n + 1, n + 1))
    M[:, :n, :n], M[:, :n, n] = A, b
    E = expm(M * np.where(np.isfinite(t), t, 0.0)[:, None, None])
    return E[:, :n, :n], E[:, :n, n]


def _stepped(A, b, cq, dq, h: np.ndarray, samples: int) -> tuple[np.ndarray, Any]:
    """q at the ``samples`` + 1 instants k h of the hold and a function of k giving x there,
    by exact steps x_(k+1) = e^(A h) x_k + ∫₀ʰ e^(A s) ds b."""
    N, n = b.shape
    step, forced = _flow(A, b, h)
    xs = np.zeros((samples + 1, N, n))
    for k in range(1, samples + 1):
        xs[k] = (step @ xs[k - 1][..., None])[..., 0] + forced
    q = np.einsum("ni,kni->nk", cq, xs) + dq[:, None]
    return q, lambda k: xs[k, np.arange(N)]


def _modal(eig: tuple, b, cq, dq, h: np.ndarray, samples: int) -> tuple[np.ndarray, Any]:
    """:func:`_stepped`'s q and x from A = V Λ V⁻¹ (``eig`` (λ, V, V⁻¹)): x(kh) = V
    diag(g S_k) V⁻¹ b with g = (e^(λh) − 1)/λ (h at λ = 0) and S_k = Σ_(i<k) e^(iλh)
    (S_(k+1) = S_k e^(λh) + 1: no cancellation for a slow root)."""
    lam, V, W = eig
    z = np.einsum("nij,nj->ni", W, b)
    lh = lam * h[:, None]
    g = np.where(lh == 0, h[:, None], np.expm1(lh) / np.where(lam == 0, 1.0, lam))
    E, w = np.exp(lh), np.einsum("ni,nij->nj", cq, V) * g * z
    S = np.zeros((samples + 1, *lam.shape), complex)
    for k in range(1, samples + 1):
        S[k] = S[k - 1] * E + 1.0
    q = np.einsum("knj,nj->nk", S, w).real + dq[:, None]
    rows = np.arange(lam.shape[0])
    return q, lambda k: np.einsum("nij,nj->ni", V, S[k, rows] * g * z).real


def _peak(A, b, cq, dq, T: np.ndarray, samples: int, eig: tuple | None = None) -> tuple:
    """max of q(t) = cq x(t) + dq over the hold [0, T] (x(0) = 0, unit input), its time and
    whether it lies inside the hold (else at its end or start): the best
    of ``samples`` exact instants (:func:`_stepped`, or :func:`_modal` with ``eig``), refined
    by Newton steps on q̇ = 0 in the exact power series
    q(t_k + s) = q_k + Σ sʲ/j! cq Aʲ⁻¹ (A x_k + b) (30 terms; |s| ≤ the step)."""
    N, n = b.shape
    h = np.where(np.isfinite(T), T, 1.0) / samples
    if eig is None:
        q, x_at = _stepped(A, b, cq, dq, h, samples)
    else:
        q, x_at = _modal(eig, b, cq, dq, h, samples)
    k = np.argmax(q, axis=1)
    inner = (k > 0) & (k < samples)
    v = np.einsum("nij,nj->ni", A, x_at(k)) + b
    m = []
    for _ in range(30):
        m.append(np.einsum("ni,ni->n", cq, v))
        v = np.einsum("nij,nj->ni", A, v)
    m = np.stack(m, axis=1)  # m[:, j-1] = cq A^(j-1) (A x_k + b)
    fact = np.cumprod(np.arange(1, 31, dtype=float))
    s = np.zeros(N)
    for _ in range(8):
        powers = s[:, None] ** np.arange(30)[None, :]
        qd = (m * powers / np.concatenate([[1.0], fact[:-1]])).sum(1)
        qdd = (m[:, 1:] * powers[:, :-1] / np.concatenate([[1.0], fact[:-2]])).sum(1)
        with np.errstate(divide="ignore", invalid="ignore"):
            new = s - qd / qdd
        s = np.where(np.isfinite(new) & (np.abs(new) <= h), new, s)
    gain = (m * s[:, None] ** np.arange(1, 31)[None, :] / fact).sum(1)
    best = q[np.arange(N), k] + np.where(inner, gain, 0.0)
    t_peak = np.where(inner, k * h + s, np.where(k == 0, 0.0, T))
    return np.maximum(best, q.max(axis=1)), t_peak, inner


#: the largest ‖V‖‖V⁻¹‖ (Frobenius) at which a point's pitch rate on the hold's instants is
#: taken from its eigen-decomposition (rounding below about 1e-11 relative), else stepped
MODAL_CONDITION = 1e5


def pulse_response(
    A: np.ndarray,
    b: np.ndarray,
    c_theta: np.ndarray,
    c_q: np.ndarray,
    d_q: np.ndarray,
    pulse: np.ndarray,
    after: np.ndarray,
    samples: int = SAMPLES,
    eig: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> dict[str, np.ndarray]:
    """q_ss, q_peak, θ at release and θ at ``after`` s after release of a unit pulse of
    length ``pulse`` (per point, (N,)); A (N,n,n), b, c_θ, c_q (N,n), d_q (N,).

    The states at release and after it by matrix exponentials (θ's difference, the dropback,
    cancels: it needs them to rounding); with ``eig`` (A's λ, V, V⁻¹) the pitch rate on
    the hold's instants, where q peaks, from the eigen-decomposition at the points whose
    eigenbasis is well conditioned (:data:`MODAL_CONDITION`), by exact steps elsewhere."""
    A, b = np.asarray(A, float), np.asarray(b, float)
    pulse = np.broadcast_to(np.asarray(pulse, float), (A.shape[0],))
    after = np.broadcast_to(np.asarray(after, float), (A.shape[0],))
    _, xT = _flow(A, b, pulse)
    E_after, _ = _flow(A, b, after)
    x_end = np.einsum("nij,nj->ni", E_after, xT)
    q_peak = np.empty(A.shape[0])
    good = np.zeros(A.shape[0], bool)
    if eig is not None:
        cond = np.linalg.norm(eig[1], axis=(1, 2)) * np.linalg.norm(eig[2], axis=(1, 2))
        good = np.isfinite(cond) & (cond <= MODAL_CONDITION)
    for rows, e in ((np.flatnonzero(good), True), (np.flatnonzero(~good), False)):
        if rows.size:
            part = tuple(x[rows] for x in eig) if e else None  # type: ignore[union-attr]
            args = (A[rows], b[rows], c_q[rows], d_q[rows], pulse[rows], samples, part)
            q_peak[rows] = _peak(*args)[0]
    return {
        "q_ss": np.einsum("ni,ni->n", c_q, xT) + d_q,
        "q_peak": q_peak,
        "theta_release": np.einsum("ni,ni->n", c_theta, xT),
        "theta_end": np.einsum("ni,ni->n", c_theta, x_end),
    }


def compute(stack: Stack, options: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """``dropback.*`` at each point of ``stack`` (:data:`QUANTITIES`); options ``pulse``
    and ``after`` (s; default 5/σ each, see the module's docstring), ``omega_low``."""
    if not _judged(stack):
        return {}
    A, b, c_theta, c_q, d_q, auto, _, slowest = _pitch(stack, options)
    pulse = np.asarray(options.get("pulse", auto), dtype=float)
    after = np.asarray(options.get("after", auto), dtype=float)
    pulse = np.broadcast_to(pulse, auto.shape)
    after = np.broadcast_to(after, auto.shape)
    lam, V, W = slowest[:3]
    parts = [
        pulse_response(
            A[at], b[at], c_theta[at], c_q[at], d_q[at], pulse[at], after[at],
            eig=(lam[at], V[at], W[at]),
        )
        for at in chunks(stack.size)
    ]  # fmt: skip
    r = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = (r["theta_release"] - r["theta_end"]) / r["q_ss"]
        peak = r["q_peak"] / r["q_ss"]
    ok = np.isfinite(auto) & (r["q_ss"] > 0)
    ratio, peak = np.where(ok, ratio, np.nan), np.where(ok, peak, np.nan)
    return {
        "dropback.dropback_ratio": ratio,
        "dropback.qpeak_ratio": peak,
        "dropback.q_overshoot": peak - 1.0,
        "dropback.q_ss": np.where(ok, r["q_ss"], np.nan),
        "dropback.pulse": np.broadcast_to(pulse, ratio.shape).astype(float),
        "dropback.level": region_level(DROPBACK_REGIONS, ratio, peak),
    }


def _judged(stack: Stack) -> bool:
    """Whether the stack has the pilot's pitch input, q and θ (or γ and α: θ = γ + α)."""
    theta = output_weights(stack.output_names, "theta")
    return theta is not None and "q" in stack.output_names and "elevator" in stack.input_names


def _pitch(stack: Stack, options: Mapping[str, Any]) -> tuple[Any, ...]:
    """The reduced pitch system (A, b, c_θ, c_q, d_q), the default pulse 5/σ, the states
    kept and :func:`_slowest`'s eigen-decomposition (for the pulse's derivative)."""
    A, b, c_theta, _ = stack_siso(stack, "pitch", "theta")
    _, _, c_q, d_q = stack_siso(stack, "pitch", "q")
    keep = structural_states(A, b, c_theta)  # every state q sees, θ sees
    if options.get("speed", "held") == "held":  # (the short-term response: V and H held)
        keep = np.array([k for k in keep if stack.state_names[k] not in LONG_TERM], int)
    A, b, c_theta, c_q = A[:, keep][:, :, keep], b[:, keep], c_theta[:, keep], c_q[:, keep]
    names = [stack.state_names[k] for k in keep]
    slowest = _slowest(A, b, c_q, names, float(options.get("omega_low", OMEGA_LOW)))
    return A, b, c_theta, c_q, d_q, _pulse(slowest), keep, slowest


def time_history(
    stack: Stack, options: Mapping[str, Any], point: int = 0, samples: int = 400
) -> dict[str, np.ndarray]:
    """t (s), q (rad/s) and θ (rad) of point ``point``'s pulse response (unit pulse of the
    pilot's input, exact at every sample), the pulse and the time after release (s)."""
    A, b, c_theta, c_q, d_q, auto, _, _ = _pitch(stack, options)
    sl = slice(point, point + 1)
    A, b, c_theta, c_q, d_q = A[sl], b[sl], c_theta[sl], c_q[sl], d_q[sl]
    pulse = float(np.broadcast_to(options.get("pulse", auto), auto.shape)[point])
    after = float(np.broadcast_to(options.get("after", auto), auto.shape)[point])
    ts, qs, ths = [0.0], [float(d_q[0])], [0.0]
    x = np.zeros(b.shape)
    for start, span, u in ((0.0, pulse, 1.0), (pulse, after, 0.0)):
        step, forced = _flow(A, b, np.array([span / samples]))
        for k in range(1, samples + 1):
            x = (step @ x[..., None])[..., 0] + u * forced
            ts.append(start + k * span / samples)
            qs.append(float(np.einsum("ni,ni->n", c_q, x)[0] + u * d_q[0]))
            ths.append(float(np.einsum("ni,ni->n", c_theta, x)[0]))
    return {"t": np.array(ts), "q": np.array(qs), "theta": np.array(ths),
            "pulse": np.array(pulse), "after": np.array(after)}  # fmt: skip


# ----------------------------------------------------------------- derivatives
def _flow_derivative(M: np.ndarray, dM: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, ...]:
    """e^(M t) (N, m, m) and its derivatives along dM (N, m, m, k) at fixed t: the upper
    right block of e^([[M, dM], [0, M]] t) (Van Loan 1978), (N, k, m, m)."""
    N, m, _, k = dM.shape
    big = np.zeros((N, k, 2 * m, 2 * m))
    big[:, :, :m, :m] = big[:, :, m:, m:] = M[:, None]
    big[:, :, :m, m:] = np.moveaxis(dM, -1, 1)
    E = expm((big * t[:, None, None, None]).reshape(N * k, 2 * m, 2 * m)).reshape(big.shape)
    return E[:, 0, :m, :m], E[:, :, :m, m:]


def _pulse_sensitivity(slowest: tuple[np.ndarray, ...], dA: np.ndarray) -> np.ndarray:
    """d(5/σ) along dA (N, k): σ = −Re λ of :func:`_slowest`'s eigenvalue, dλ = w dA v /
    (w v) with v, w its right and left eigenvectors."""
    lam, V, W, i, _ = slowest
    n = np.arange(lam.shape[0])
    v, w = V[n, :, i], W[n, i, :]
    dlam = np.einsum("ni,nijk,nj->nk", w, dA, v) / np.einsum("ni,ni->n", w, v)[:, None]
    sigma = -lam[n, i].real
    return 5.0 / sigma[:, None] ** 2 * dlam.real  # d(5/σ) = −5/σ² dσ, dσ = −Re dλ


def _reduced_directions(stack: Stack, dirs: tuple[np.ndarray, ...], keep: np.ndarray) -> tuple:
    """dA, db (pilot's sign), dc_θ, dc_q, dd_q of the reduced pitch system."""
    dA, dB, dC, dD = dirs
    sign = pilot_sign(
        np.asarray(stack.A, float),
        np.asarray(stack.B, float)[:, :, stack.input_names.index("elevator")],
        np.asarray(stack.C, float)[:, stack.output_names.index("q")],
    )
    j = stack.input_names.index("elevator")
    w, iq = output_weights(stack.output_names, "theta"), stack.output_names.index("q")
    return (
        dA[:, keep][:, :, keep],
        sign[:, None, None] * dB[:, keep, j, :],
        np.einsum("p,npik->nik", w, dC[:, :, keep, :]),
        dC[:, iq, keep, :],
        sign[:, None] * dD[:, iq, j, :],
    )


def _derivative(
    stack: Stack,
    values: Mapping[str, np.ndarray],
    dirs: tuple[np.ndarray, ...],
    options: Mapping[str, Any],
) -> dict[str, np.ndarray]:
    """Exact derivatives (N, k) of ``dropback.{dropback_ratio, qpeak_ratio, q_overshoot,
    q_ss}`` along the directions (dA, dB, dC, dD): the matrix exponentials' by Van Loan's
    block matrix, the default pulse's 5/σ by the eigenvalue's first-order perturbation,
    q_peak's at its (stationary) time; NaN where the quantity is."""
    if not values.get("dropback.dropback_ratio", np.zeros(0)).size:
        return {}
    A, b, c_t, c_q, d_q, auto, keep, slowest = _pitch(stack, options)
    dA, db, dc_t, dc_q, dd_q = _reduced_directions(stack, dirs, keep)
    N, n = b.shape
    d_auto = _pulse_sensitivity(slowest, dA)
    T = np.broadcast_to(np.asarray(options.get("pulse", auto), float), (N,))
    after = np.broadcast_to(np.asarray(options.get("after", auto), float), (N,))
    dT = d_auto if "pulse" not in options else np.zeros_like(d_auto)
    d_after = d_auto if "after" not in options else np.zeros_like(d_auto)
    M = np.zeros((N, n + 1, n + 1))
    M[:, :n, :n], M[:, :n, n] = A, b
    dM = np.zeros((N, n + 1, n + 1, dA.shape[-1]))
    dM[:, :n, :n], dM[:, :n, n] = dA, db
    E, dE = _flow_derivative(M, dM, T)
    x, dx = (
        E[:, :n, n],
        dE[:, :, :n, n] + (np.einsum("nij,nj->ni", A, E[:, :n, n]) + b)[:, None] * dT[..., None],
    )  # (N, k, n)
    F, dF = _flow_derivative(M, dM, after)
    x_end = np.einsum("nij,nj->ni", F[:, :n, :n], x)
    dx_end = np.einsum("nkij,nj->nki", dF[:, :, :n, :n], x)
    dx_end += np.einsum("nij,nkj->nki", F[:, :n, :n], dx)
    dx_end += np.einsum("nij,nj->ni", A, x_end)[:, None] * d_after[..., None]
    q_ss = np.einsum("ni,ni->n", c_q, x) + d_q
    dq_ss = np.einsum("nik,ni->nk", dc_q, x) + np.einsum("ni,nki->nk", c_q, dx) + dd_q
    drop = np.einsum("ni,ni->n", c_t, x - x_end)
    ddrop = np.einsum("nik,ni->nk", dc_t, x - x_end) + np.einsum("ni,nki->nk", c_t, dx - dx_end)
    q_pk, t_pk, inner = _peak(A, b, c_q, d_q, T, SAMPLES)
    P, dP = _flow_derivative(M, dM, t_pk)
    dq_pk = np.einsum("nik,ni->nk", dc_q, P[:, :n, n]) + dd_q
    dq_pk = dq_pk + np.einsum("ni,nki->nk", c_q, dP[:, :, :n, n])
    dq_pk = np.where(inner[:, None], dq_pk, dq_ss)
    ratio = (ddrop * q_ss[:, None] - drop[:, None] * dq_ss) / q_ss[:, None] ** 2
    peak = (dq_pk * q_ss[:, None] - q_pk[:, None] * dq_ss) / q_ss[:, None] ** 2
    out = {
        "dropback.dropback_ratio": ratio,
        "dropback.qpeak_ratio": peak,
        "dropback.q_overshoot": peak,
        "dropback.q_ss": dq_ss,
    }
    return {k: np.where(np.isfinite(values[k])[:, None], v, np.nan) for k, v in out.items()}


#: the derivatives' points at a time (Van Loan's matrices: chunk × k of (2n+2)²)
derivative = by_chunks(_derivative, 32)
derivative.__doc__ = _derivative.__doc__


def _outputs(model: Any) -> tuple[str, ...]:
    """No declared output is needed: θ and q are states."""
    return ()


def _level_bounds(name: str, level: int, category: str) -> tuple | None:
    """``dropback.level`` ≤ ``level`` as bounds on the dropback and q_peak ratios: the
    Level's region of Gibson's chart (a rectangle; the regions are nested), None where
    there is none of that Level."""
    rows = [r for r in DROPBACK_REGIONS if r.level == level]
    names = ("dropback.dropback_ratio", "dropback.qpeak_ratio")
    return box_bounds(rows[0].points, names) if rows else None


def _check(options: Mapping[str, Any]) -> None:
    """``pulse``, ``after`` and ``omega_low`` > 0; ``speed`` held or free."""
    check_positive(options, "pulse", "after", "omega_low")
    if options.get("speed", "held") not in ("held", "free"):
        raise ValueError(f"option speed: expected held or free, found {options['speed']!r}")


DROPBACK = register(
    HQCriterion(
        name="dropback",
        title="Gibson's dropback (Gibson 1999; AGARD-CP-333)",
        quantities=QUANTITIES,
        outputs=_outputs,
        compute=compute,
        derivative=derivative,
        # (pulse and after None: 5/σ of the slowest short-term root at each point)
        options={"pulse": None, "after": None, "omega_low": OMEGA_LOW, "speed": "held"},
        check=_check,
        level_bounds=_level_bounds,
    )
)
