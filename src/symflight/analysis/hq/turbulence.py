"""RMS responses of the (augmented) aircraft in MIL-F-8785C 3.7 turbulence, exactly.

The aircraft δẋ = A δx + B_g g (the stack's A and its gust inputs, :class:`GustInputs`)
is flown through the Dryden gusts g = C_f x_f, ẋ_f = A_f x_f + B_f n of
:func:`symflight.physics.turbulence.filters` (n unit white noise; scales and intensities
at the point's altitude, :func:`symflight.physics.turbulence.scales`).  The covariance P
of the augmented state z = (δx, x_f),

    A_z P + P A_zᵀ + G Gᵀ = 0,   A_z = [[A, B_g C_f], [0, A_f]],   G = [[0], [B_f]],

is solved exactly — for all N points at once in modal form (the aircraft's A diagonalised,
the filters' block by its Kronecker form: :mod:`symflight.analysis.hq.lyapunov`), by
Bartels–Stewart (a real Schur form and LAPACK's ``trsyl``, in coordinates scaled by the
states' standard deviations) at a point whose A is not safely diagonalisable — and each
response y = c z has σ_y = √(c P cᵀ): n_z at the pilot's station (``nz_pilot``; ``nz``
without ``geometry.pilot``), α, β, φ, p, q, r, each control law's output (the model's output
named after the law; any other declared output too), each surface actuator's position
``<control>.actuator`` and its rate (the actuator state's row of [A, B_g C_f]). Only the
states the responses read, and those they read in turn, take part (x, y and ψ feed nothing:
dropped); an aircraft unstable in them has no stationary response: NaN,
``turbulence.stable`` = 0 and the reason in ``turbulence.max_real_root`` (the largest real
part of their roots, 1/s).

The derivative along a direction (dA, dB, dC, dD[, dB_g, dD_g]) is exact too:
A_z dP + dP A_zᵀ + dA_z P + P dA_zᵀ = 0 (the filters do not move: the speed and altitude
are the condition's), dσ = (2 dc P cᵀ + c dP cᵀ)/(2σ).

Quantities (SI): ``turbulence.rms.<response>`` (σ; nz in g, angles rad, rates rad/s, a
law's output and an actuator in its control's unit), ``turbulence.sigma_u/v/w`` (m/s) and
``turbulence.L_u/v/w`` (m) of the point, ``turbulence.exceedance`` (the intensity's
probability of exceedance), ``turbulence.stable``, ``turbulence.max_real_root``; in the
JSON block also ``turbulence.intensity``, the intensity's name.  Options: ``intensity``
(``light``, ``moderate``, ``severe``; default moderate), ``W20`` (m/s, the low-altitude
model's wind at 20 ft; default the intensity's).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from symflight.analysis.hq.lyapunov import Modal, modal_covariance, modal_derivative
from symflight.analysis.hq.registry import (
    GustInputs,
    HQCriterion,
    Stack,
    check_positive,
    register,
)
from symflight.analysis.hq.spectrum import decomposition
from symflight.analysis.sensitivity_cache import evaluate_points
from symflight.physics.gust_model import gust_model
from symflight.physics.turbulence import filters, probability, scales

__all__ = [
    "responses",
    "attach_gusts",
    "with_gusts",
    "gust_directions",
    "gust_directions_at",
    "compute",
    "derivative",
    "covariance",
    "outputs_needed",
    "TURBULENCE",
]

#: the states whose σ is reported where the model has them
STATE_RESPONSES = ("alpha", "beta", "phi", "p", "q", "r")


def outputs_needed(model: Any) -> tuple[str, ...]:
    """The declared outputs the criterion reads: the load factor at the pilot's station
    (at the CG without ``geometry.pilot``) and each control law's output."""
    pilot = any(k.startswith("geometry.pilot.") for k in model.param_names)
    laws = model.deck.laws[0] if model.deck.laws else ()
    names = tuple(law[0] for law in laws if law[0] in model.spec.output_names)
    return ("nz_pilot" if pilot else "nz", *names)


def attach_gusts(
    stack: Stack,
    model: Any,
    x: np.ndarray,
    u: np.ndarray,
    params: np.ndarray | None = None,
    compile_native: bool = False,
) -> Stack:
    """``stack`` with its gust inputs (:class:`GustInputs`) at its N points ``x`` (N, n_x),
    ``u`` (N, m), ``params`` (N, n_p; default the deck's): B_gust over the stack's states
    and D_gust over its outputs (states, outputs of the model and its linear outputs: the
    rows of C), exact (the gust-aware model is compiled on the first call for a structure,
    :func:`symflight.physics.gust_model.gust_model`).  For the generic wiring: a stack of
    :func:`symflight.analysis.hq.assess.point_stack` or ``study_stack`` and its points;
    evaluated in blocks (:func:`symflight.analysis.sensitivity_cache.evaluate_points`,
    as compiled C with ``compile_native``)."""
    gm = gust_model(model)
    x, u = np.atleast_2d(x), np.atleast_2d(u)
    N = x.shape[0]
    params = np.broadcast_to(
        model.param_values if params is None else params, (N, len(model.param_values))
    )
    rows = [model.state_names.index(s) for s in stack.state_names]
    out = gm.output_matrices(tuple(stack.output_names))
    params = np.ascontiguousarray(params, dtype=float)
    (B,) = evaluate_points(gm.jacobian.fn, x, u, params, compile_native)
    (D,) = evaluate_points(out.fn, x, u, params, compile_native)
    B = np.asarray(B, float)[:, rows]
    span = params[:, model.param_names.index("geometry.b")].astype(float)
    return dataclasses.replace(stack, gust=GustInputs(B, D, gm.gusts, span))


def with_gusts(stack: Stack, lins: Sequence[Any]) -> Stack:
    """``stack`` (made of ``lins`` by :func:`symflight.analysis.hq.registry.stack_of`) with
    its gust inputs (:func:`attach_gusts` at the linear models' trims)."""
    model = lins[0].operating_point.model
    x = np.stack([lin.operating_point.x for lin in lins])
    u = np.stack([lin.operating_point.u for lin in lins])
    return attach_gusts(stack, model, x, u)


def gust_directions(
    stack: Stack, lins: Sequence[Any], dx: np.ndarray, du: np.ndarray, dp: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(dB_gust (N, n, k_g, K), dD_gust (N, p, k_g, K)) of the stack along K directions of
    each point's full state, controls and parameters (``dx`` (N, n_x, K), ``du`` (N, m, K),
    ``dp`` (N, n_p, K): a sensitivity's trim derivative), exact (forward mode): the
    directions :func:`derivative` takes beside (dA, dB, dC, dD)."""
    model = lins[0].operating_point.model
    x = np.stack([lin.operating_point.x for lin in lins])
    u = np.stack([lin.operating_point.u for lin in lins])
    return gust_directions_at(stack, model, (x, u, None), (dx, du, dp))


def gust_directions_at(
    stack: Stack, model: Any, point: tuple[Any, Any, Any], directions: tuple[Any, Any, Any]
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`gust_directions` at the points ``point`` = (x, u, params or None) (N, ·)."""
    x, u, params = point
    dx, du, dp = directions
    N, K = x.shape[0], dx.shape[-1]
    params = np.broadcast_to(
        model.param_values if params is None else params, (N, len(model.param_values))
    )
    fn = gust_model(model).directional(tuple(stack.output_names)).map(K)
    rows = [model.state_names.index(s) for s in stack.state_names]
    dBs, dDs = [], []
    for i in range(N):
        dB, dD = fn(x[i], u[i], params[i], dx[i], du[i], dp[i])
        k_g = np.asarray(dB).shape[1] // K
        dBs.append(np.asarray(dB).reshape(-1, K, k_g).transpose(0, 2, 1)[rows])
        dDs.append(np.asarray(dD).reshape(-1, K, k_g).transpose(0, 2, 1))
    return np.stack(dBs), np.stack(dDs)


def responses(stack: Stack) -> list[tuple[str, str, int]]:
    """``[(response name, kind, index)]``: kind ``"output"`` (a row of the stack's C),
    or ``"rate"`` (the derivative of the state ``index``)."""
    outs = stack.output_names
    out: list[tuple[str, str, int]] = []
    load = "nz_pilot" if "nz_pilot" in outs else "nz"
    names = [load] if load in outs else []
    names += [s for s in STATE_RESPONSES if s in outs]
    for n in outs:  # every other declared output: the laws' outputs (outputs_needed) …
        if n not in stack.state_names and n not in ("nz", "nz_pilot") and n not in names:
            names.append(n)
    out += [(n, "output", outs.index(n)) for n in names]
    for i, s in enumerate(stack.state_names):
        if s.endswith(".actuator"):
            tag = s.replace(".", "_")
            out.append((tag, "output", outs.index(s)))
            out.append((f"{tag}_rate", "rate", i))
    return out


def _kept(stack: Stack, rows: np.ndarray) -> np.ndarray:
    """Indices of the states the response rows read, closed under what those states read
    (over all points)."""
    A = np.abs(stack.A).max(axis=0) > 0
    keep = np.abs(rows).max(axis=(0, 1)) > 0
    while True:
        more = keep | A[keep].any(axis=0)
        if (more == keep).all():
            return np.flatnonzero(keep)
        keep = more


def _rows(stack: Stack, resp: list[tuple[str, str, int]]) -> tuple[np.ndarray, np.ndarray]:
    """(N, r, n) rows over the aircraft's states and (N, r, k) over the gusts."""
    C, Dg = stack.C, stack.gust.D
    R, G = [], []
    for _, kind, i in resp:
        if kind == "output":
            R.append(C[:, i, :])
            G.append(Dg[:, i, :])
        else:
            R.append(stack.A[:, i, :])
            G.append(stack.gust.B[:, i, :])
    return np.stack(R, axis=1), np.stack(G, axis=1)


def _solve(T: np.ndarray, Z: np.ndarray, R: np.ndarray, d: np.ndarray) -> np.ndarray:
    """X of A X + X Aᵀ = R where d⁻¹ A d = Z T Zᵀ (d a diagonal scaling, T real Schur):
    LAPACK trsyl in the scaled coordinates."""
    from scipy.linalg import lapack

    dd = np.outer(d, d)
    Y, scale, info = lapack.dtrsyl(T, T, Z.T @ (R / dd) @ Z, trana="N", tranb="T", isgn=1)
    if info < 0:
        raise ValueError(f"trsyl: argument {-info} is invalid")
    return (Z @ (Y / scale) @ Z.T) * dd


#: a scaling is kept while every standard deviation is within this factor of it
SCALING_SLACK = 30.0


def _lyapunov(A: np.ndarray, Q: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, ...]:
    """(P, T, Z, d) of A P + P Aᵀ + Q = 0, solved in coordinates scaled by d ≈ the states'
    standard deviations: the slow modes' large variances (V, H) then no longer set the
    rounding of the small ones (n_z, α: 1e-9 → 1e-13 on the F-16).  ``d`` is a guess (a
    neighbouring point's, or ones); where the solution's standard deviations are not
    within :data:`SCALING_SLACK` of it, the solve is made again with them."""
    from scipy.linalg import schur

    for _ in range(3):
        T, Z = schur(A / d[:, None] * d[None, :], output="real", check_finite=False)
        P = _solve(T, Z, -Q, d)
        sd = np.sqrt(np.maximum(np.diag(P), 0.0))
        if not sd.max() > 0:
            return P, T, Z, d
        sd = np.where(sd > 1e-12 * sd.max(), sd, 1.0)
        if np.all(np.abs(np.log(sd / d)) <= np.log(SCALING_SLACK)):
            return P, T, Z, d
        d = sd
    return P, T, Z, d


def covariance(stack: Stack, options: Mapping[str, Any]) -> dict[str, Any]:
    """The augmented systems and their covariances: ``{"A", "G", "c", "P"}`` (N, …) with
    the Schur forms ``"T", "Z"`` ({point: (n, n)} of the points solved by Bartels–Stewart)
    and scalings ``"d"`` of each point's solve, ``"stable"``,
    ``"max_real"``, the aircraft's ``"kept"`` states, ``"filters"``, ``"scales"`` and the
    ``"responses"`` (:func:`responses`)."""
    if stack.gust is None:
        raise ValueError("the stack has no gust inputs (analysis.hq.turbulence.with_gusts)")
    sc = scales(stack.condition["H"], options.get("intensity", "moderate"), options.get("W20"))
    f = filters(stack.condition["V"], sc, stack.gust.span, stack.gust.names)
    resp = responses(stack)
    R, Rg = _rows(stack, resp)
    kept = _kept(stack, R)
    A = stack.A[:, kept][:, :, kept]
    Bg = stack.gust.B[:, kept, :]
    N, n, nf = stack.size, len(kept), f.A.shape[1]
    Az = np.zeros((N, n + nf, n + nf))
    Az[:, :n, :n], Az[:, :n, n:], Az[:, n:, n:] = A, Bg @ f.C, f.A
    G = np.concatenate([np.zeros((N, n, f.B.shape[2])), f.B], axis=1)
    c = np.concatenate([R[:, :, kept], Rg @ f.C], axis=2)
    W = f.B @ f.B.transpose(0, 2, 1)
    P, modal = modal_covariance(A, Az[:, :n, n:], f.A, W, decomposition(stack.A, kept))
    max_real = modal.lam.real.max(axis=1) if n else np.full(N, -np.inf)
    stable = max_real < 0
    T: dict[int, np.ndarray] = {}  # (the Schur forms of the points solved by them only)
    Z: dict[int, np.ndarray] = {}
    d = np.ones(Az.shape[:2])
    guess = d[0]
    for i in np.flatnonzero(stable & ~modal.ok):  # (Bartels–Stewart where A is not safely
        # diagonalisable; each point's scaling guessed from the one before)
        P[i], T[i], Z[i], d[i] = _lyapunov(Az[i], G[i] @ G[i].T, guess)
        guess = d[i]
    return {"A": Az, "G": G, "c": c, "P": P, "T": T, "Z": Z, "d": d, "stable": stable,
            "max_real": max_real, "kept": kept, "filters": f, "scales": sc,
            "responses": resp, "modal": modal}  # fmt: skip


def compute(stack: Stack, options: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """σ of every response (:func:`responses`) and the point's scales and intensities."""
    cov = covariance(stack, options)
    var = np.sum((cov["c"] @ cov["P"]) * cov["c"], axis=-1)  # (c P cᵀ per row)
    sigma = np.sqrt(np.maximum(var, 0.0))
    out = {f"turbulence.rms.{name}": sigma[:, r] for r, (name, _, _) in enumerate(cov["responses"])}
    sc = cov["scales"]
    for k in "uvw":
        out[f"turbulence.sigma_{k}"] = np.asarray(getattr(sc, f"sigma_{k}"), float).reshape(-1)
        out[f"turbulence.L_{k}"] = np.asarray(getattr(sc, f"L_{k}"), float).reshape(-1)
    level = options.get("intensity", "moderate")
    out["turbulence.exceedance"] = np.full(stack.size, probability(level))
    out["turbulence.stable"] = cov["stable"].astype(float)
    out["turbulence.max_real_root"] = cov["max_real"]
    return out


def derivative(
    stack: Stack,
    values: Mapping[str, np.ndarray],
    directions: tuple[np.ndarray, ...],
    options: Mapping[str, Any],
) -> dict[str, np.ndarray]:
    """dσ along k directions (dA, dB, dC, dD) (each (N, …, k)), optionally with the gust
    inputs' (dB_g (N, n, k_g, k), dD_g (N, p, k_g, k); zero where not given)."""
    dA, _, dC, _ = directions[:4]
    K = dA.shape[-1]
    dBg = directions[4] if len(directions) > 4 else np.zeros((*stack.gust.B.shape, K))
    dDg = directions[5] if len(directions) > 5 else np.zeros((*stack.gust.D.shape, K))
    cov = covariance(stack, options)
    kept, resp, f = cov["kept"], cov["responses"], cov["filters"]
    n = len(kept)
    dR, dRg = [], []
    for _, kind, i in resp:
        src = (dC, dDg) if kind == "output" else (dA, dBg)
        dR.append(src[0][:, i][:, kept, :])
        dRg.append(np.einsum("ngk,ngj->njk", src[1][:, i], f.C))
    dc = np.concatenate([np.stack(dR, axis=1), np.stack(dRg, axis=1)], axis=2)  # (N, r, nz, K)
    dAz = np.zeros((*cov["A"].shape, K))
    dAz[:, :n, :n] = dA[:, kept][:, :, kept]
    dAz[:, :n, n:] = np.einsum("nigk,ngj->nijk", dBg[:, kept], f.C)
    P, c = cov["P"], cov["c"]
    dP = _covariance_derivative(cov, dAz)  # (N, K, nz, nz)
    dvar = 2 * np.einsum("nrak,nab,nrb->nrk", dc, P, c) + np.einsum("nra,nkab,nrb->nrk", c, dP, c)
    sigma = np.stack([values[f"turbulence.rms.{name}"] for name, _, _ in resp], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(sigma[..., None] > 0, dvar / (2 * sigma[..., None]), 0.0)
    out[~cov["stable"]] = np.nan
    return {f"turbulence.rms.{name}": out[:, r, :] for r, (name, _, _) in enumerate(resp)}


def _covariance_derivative(cov: Mapping[str, Any], dAz: np.ndarray) -> np.ndarray:
    """dP (N, K, nz, nz) along dA_z (N, nz, nz, K): in modal form where the covariance was
    (:func:`symflight.analysis.hq.lyapunov.modal_derivative`), else by Bartels–Stewart
    with the point's Schur form (A_z dP + dP A_zᵀ + dA_z P + P dA_zᵀ = 0)."""
    modal, P, Az = cov["modal"], cov["P"], cov["A"]
    n = len(cov["kept"])
    d = np.moveaxis(dAz, -1, 1)  # (N, K, nz, nz)
    dP = np.full(d.shape, np.nan)
    ok = modal.ok
    if ok.any():
        sub = Modal(modal.lam[ok], modal.V[ok], modal.Vinv[ok], ok[ok], modal.P_ff[ok])
        dP[ok] = modal_derivative(
            sub, P[ok], Az[ok, :n, n:], Az[ok, n:, n:], d[ok, :, :n, :n], d[ok, :, :n, n:]
        )
    for i in np.flatnonzero(cov["stable"] & ~ok):
        for k in range(d.shape[1]):
            S = d[i, k] @ P[i]
            dP[i, k] = _solve(cov["T"][i], cov["Z"][i], -(S + S.T), cov["d"][i])
    return dP


def _intensity_name(options: Mapping[str, Any]) -> str:
    """The intensity's name (``"moderate"``; a probability of exceedance as its text)."""
    level = options.get("intensity", "moderate")
    return level if isinstance(level, str) else f"{probability(level):g}"


def _check(options: Mapping[str, Any]) -> None:
    """The intensity is a name or a probability of exceedance of MIL-F-8785C's; W20 > 0."""
    probability(options.get("intensity", "moderate"))
    check_positive(options, "W20")


TURBULENCE = register(
    HQCriterion(
        name="turbulence",
        title="RMS responses in atmospheric turbulence (Dryden), MIL-F-8785C 3.7",
        quantities={
            **{f"turbulence.rms.{n}": "g" for n in ("nz", "nz_pilot")},
            **{f"turbulence.rms.{n}": "rad" for n in ("alpha", "beta", "phi")},
            **{f"turbulence.rms.{n}": "rad/s" for n in ("p", "q", "r")},
            **{f"turbulence.sigma_{k}": "m/s" for k in "uvw"},
            **{f"turbulence.L_{k}": "m" for k in "uvw"},
            "turbulence.exceedance": "",
            "turbulence.stable": "",
            "turbulence.max_real_root": "1/s",
        },
        outputs=outputs_needed,
        compute=compute,
        derivative=derivative,
        prepare=lambda stack, model, point, native: attach_gusts(stack, model, *point, native),
        directions=gust_directions_at,
        options={"intensity": "moderate", "W20": None},
        check=_check,
        labels=lambda options: {"turbulence.intensity": _intensity_name(options)},
    )
)
