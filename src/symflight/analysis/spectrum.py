"""Eigen-decomposition of one matrix or a stack of N: eigenvalues, eigenvectors, participation.

* :func:`decompose` — λ, the right eigenvectors V and W = V⁻¹: the one eigen-decomposition
  (with the inverse) that :func:`eigen`, :func:`eigen_in_axes` and the sensitivities'
  derivatives (:mod:`symflight.analysis.sensitivity`) start from;
* :func:`eigen` — eigenvalues, right eigenvectors and participation factors
  p_ki = |w_ik v_ki| (left and right eigenvectors; independent of the states' units);
  :func:`eigen_in_axes` — also the participation with two rates turned by an angle (p, r
  by the trim α: stability axes); :func:`eigen_participation` — the same eigenvalues and
  participation factors without eigenvectors (from the adjugate; the study's fast path),
  NaN at points whose A is not finite;
* :func:`split_stack` — a stack's decomposition split across the cores;
* :func:`eigenvector_ratio` — |v_i / v_j| of a root's eigenvector by inverse iteration.

The labelling and the figures of the modes are :mod:`symflight.analysis.modal`'s.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from symflight.errors import SymflightError

if TYPE_CHECKING:
    from concurrent.futures import ThreadPoolExecutor

__all__ = [
    "ModesNotComputable",
    "check_finite",
    "THREAD_MIN",
    "Turn",
    "decompose",
    "eigen",
    "eigen_in_axes",
    "eigen_participation",
    "eigenvector_ratio",
    "modulus",
    "split_stack",
]

#: below this many matrices one thread does the eigen-decomposition of a stack
THREAD_MIN = 400
_TINY = np.finfo(float).tiny

#: a root whose condition number exceeds 1/_ILL (near-repeated, defective) or whose
#: adjugate loses more than 1/_CANCEL to cancellation takes the eigenvector path
_ILL = 1e-8
_CANCEL = 1e-6


def modulus(z: np.ndarray) -> np.ndarray:
    """|z| of a complex array as Python's ``abs(complex)`` and numpy's scalar ``abs`` give it.

    (``numpy.abs`` of a complex *array* may differ from them in the last bit.)
    """
    return np.hypot(z.real, z.imag)


class ModesNotComputable(ValueError, SymflightError):
    """The modes of a linear model cannot be computed (its A is not finite).

    Parameters
    ----------
    message : str
        What was found (the first non-finite entries of A).
    """

    def __init__(self, message: str) -> None:
        self.message = message
        super().__init__(message)

    def _fields(self) -> dict[str, str]:
        return {"message": self.message}


def check_finite(A: np.ndarray, state_names: Sequence[str]) -> None:
    """Raise :class:`ModesNotComputable` naming A's first non-finite entries, if any."""
    bad = np.argwhere(~np.isfinite(A))
    if not len(bad):
        return
    names = list(state_names)
    shown = ", ".join(f"A[{names[i]}, {names[j]}] = {A[i, j]}" for i, j in bad[:3].tolist())
    more = f" and {len(bad) - 3} more" if len(bad) > 3 else ""
    raise ModesNotComputable(
        f"the linear model is not finite ({shown}{more}): its modes cannot be computed "
        "(a deck value too large for the equations of motion?)"
    )


# ------------------------------------------------------------------ eigen-analysis
def decompose(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues λ, right eigenvectors V (columns) and their inverse W = V⁻¹ (rows: the
    left eigenvectors scaled so that W V = I), of ``(n, n)`` or a stack ``(N, n, n)``.

    ``numpy.linalg.eig``'s order; real arrays where every eigenvalue is real.

    Raises
    ------
    numpy.linalg.LinAlgError
        If the eigenvectors are singular (a defective matrix).
    """
    lam, V = np.linalg.eig(A)
    return lam, V, np.linalg.inv(V)


def eigen(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, right eigenvectors and participation factors.

    Parameters
    ----------
    A : numpy.ndarray
        ``(n, n)``, or a stack ``(N, n, n)``.

    Returns
    -------
    lam : numpy.ndarray
        Eigenvalues ``(n,)`` (``(N, n)``), as ``numpy.linalg.eig`` orders them.
    V : numpy.ndarray
        Right eigenvectors (columns).
    P : numpy.ndarray
        Participation factors (states × modes), each column summing to 1.

    Raises
    ------
    numpy.linalg.LinAlgError
        If the eigenvectors are singular (a defective matrix).
    """
    lam, V, W = decompose(A)
    P = np.abs(W.swapaxes(-1, -2) * V)
    P = P / np.maximum(np.add.reduce(P, axis=-2, keepdims=True), _TINY)
    return lam, V, P


#: a turn of two body rates by a trim angle: (row of the x rate, row of the z rate, the
#: angle (N,) in rad); see :attr:`symflight.physics.eom.spec.ModeFamily.axes`
Turn = tuple[int, int, np.ndarray]


def eigen_in_axes(
    A: np.ndarray, turn: Turn
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`eigen`, and the participation factors with two rates turned by an angle.

    Parameters
    ----------
    A : numpy.ndarray
        ``(n, n)``, or a stack ``(N, n, n)``.
    turn : tuple
        ``(i, j, angle)``: rows i and j (the body rates p and r) are replaced by the
        participation of ω_x' = x cos a + z sin a and ω_z' = −x sin a + z cos a (a the
        angle: ``()`` or ``(N,)``); see :attr:`~symflight.physics.eom.spec.ModeFamily.axes`.

    Returns
    -------
    lam, V, P : numpy.ndarray
        As :func:`eigen`.
    Pt : numpy.ndarray
        The participation factors in the turned axes, each column summing to 1.
    """
    lam, V, W = decompose(A)
    Wt = W.swapaxes(-1, -2)
    i, j, _ = turn
    prod = Wt * V
    size = np.abs(prod)
    total = np.add.reduce(size, axis=-2)
    P = size / np.maximum(total[..., None, :], _TINY)
    cross = Wt[..., i, :] * V[..., j, :] + Wt[..., j, :] * V[..., i, :]
    return lam, V, P, _turned(size, total, prod, cross, turn)


def _turned(
    size: np.ndarray, total: np.ndarray, prod: np.ndarray, cross: np.ndarray, turn: Turn
) -> np.ndarray:
    """Participation in turned axes from the terms w_k v_k (``prod``, states × roots; their
    moduli ``size`` and its column sums ``total``) and w_i v_j + w_j v_i (``cross``):
    w_x' v_x' = c² w_i v_i + cs (w_i v_j + w_j v_i) + s² w_j v_j (and the like for z'), in
    any common scale (the adjugate's diagonal serves)."""
    i, j, angle = turn
    c, s = np.cos(angle), np.sin(angle)
    c, s = np.asarray(c)[..., None], np.asarray(s)[..., None]
    pi, pj = prod[..., i, :], prod[..., j, :]
    cs = c * s * cross
    ti = np.abs(c * c * pi + cs + s * s * pj)
    tj = np.abs(s * s * pi - cs + c * c * pj)
    turned_total = total - size[..., i, :] - size[..., j, :] + ti + tj
    P = size / np.maximum(turned_total[..., None, :], _TINY)
    P[..., i, :] = ti / np.maximum(turned_total, _TINY)
    P[..., j, :] = tj / np.maximum(turned_total, _TINY)
    return P


@functools.lru_cache(maxsize=1)
def _pool() -> ThreadPoolExecutor:
    from concurrent.futures import ThreadPoolExecutor  # (only studies need it)

    return ThreadPoolExecutor(_workers(), thread_name_prefix="eig")


def _workers() -> int:
    return max(1, min(4, os.cpu_count() or 1))


# a forked process inherits the pool object but none of its threads: it makes its own
os.register_at_fork(after_in_child=_pool.cache_clear)


def split_stack(fn: Callable[..., tuple], A: np.ndarray, *more: np.ndarray) -> list[tuple]:
    """``fn(A, *more)`` over the stack, split across the cores (LAPACK releases the GIL).

    ``more``: arrays of the same length split alike.  Returns the parts' results.
    """
    workers = _workers()
    if len(A) < THREAD_MIN or workers == 1:
        return [fn(A, *more)]
    parts = (np.array_split(x, workers) for x in (A, *more))
    return list(_pool().map(fn, *parts))


def _eig(A: np.ndarray, turn: Turn | None = None) -> tuple[np.ndarray, ...]:
    """Eigenvalues and participation factors by :func:`eigen_in_axes` (:func:`eigen`).

    Returns ``(lam, P)``, and the turned participation ``Pt`` with ``turn``.  A stack whose
    eigenvectors are singular somewhere goes one matrix at a time, NaN participation
    where they are.  (Called from the worker threads of :func:`split_stack`: it never
    submits to the pool.)
    """
    n_out = 2 if turn is None else 3

    def one(a: np.ndarray, t: Turn | None) -> tuple[np.ndarray, ...]:
        if t is None:
            lam, _, P = eigen(a)
            return lam, P
        lam, _, P, Pt = eigen_in_axes(a, t)
        return lam, P, Pt

    try:
        return one(A, turn)
    except np.linalg.LinAlgError:
        out = [np.linalg.eig(A)[0], *(np.full(A.shape, np.nan) for _ in range(n_out - 1))]
        for k in range(len(A)):
            t = None if turn is None else (turn[0], turn[1], turn[2][k : k + 1])
            try:
                got = one(A[k : k + 1], t)
            except np.linalg.LinAlgError:
                continue
            for whole, part in zip(out, got, strict=True):
                whole[k] = part[0]
        return tuple(out)


def eigen_participation(A: np.ndarray, turn: Turn | None = None) -> tuple[np.ndarray, ...]:
    """Eigenvalues and participation factors of a stack, without eigenvectors.

    For a simple eigenvalue λ, adj(λI − A) = p'(λ) v wᵀ / (wᵀ v), so the
    participation |w_k v_k| / Σ|w_j v_j| is |adj(λI − A)_kk| / Σ_j |adj(λI − A)_jj|.
    The adjugate is Σ_j B_j λ^(n−1−j) with the Faddeev–LeVerrier matrices B_j
    (B_0 = I, B_j = A B_(j−1) + c_j I): n − 2 batched matmuls and a polynomial
    evaluation instead of eigenvectors and their inverse.  Points with (nearly)
    repeated or non-finite eigenvalues take :func:`eigen` (NaN participation where
    even that fails).  Stacks of :data:`THREAD_MIN` or more are split across the cores.

    Parameters
    ----------
    A : numpy.ndarray
        ``(N, n, n)``.
    turn : tuple, optional
        ``(i, j, angle (N,))``: also the participation with rates i and j turned by the
        angle (:func:`eigen_in_axes`), from adj_ij + adj_ji.

    Returns
    -------
    lam : numpy.ndarray
        ``(N, n)`` eigenvalues (``numpy.linalg.eigvals`` order).
    P : numpy.ndarray
        ``(N, n, n)`` participation factors (states × modes).
    Pt : numpy.ndarray
        With ``turn``: ``(N, n, n)``, the participation factors in the turned axes.
    """
    if turn is not None:
        turn = (turn[0], turn[1], np.broadcast_to(np.asarray(turn[2], dtype=float), (len(A),)))
    finite = np.logical_and.reduce(np.isfinite(A).reshape(len(A), -1), axis=1)
    if not finite.all():  # (no eigenvalues of a non-finite A: NaN there, the others kept)
        out = [np.full(A.shape[:2], np.nan + 0j)]
        out += [np.full(A.shape, np.nan) for _ in range(1 + (turn is not None))]
        if finite.any():
            sub = None if turn is None else (turn[0], turn[1], turn[2][finite])
            for whole, part in zip(out, eigen_participation(A[finite], sub), strict=True):
                whole[finite] = part
        return tuple(out)
    if turn is None:
        parts = split_stack(_adjugate_participation, A)
    else:
        parts = split_stack(functools.partial(_adjugate_turned, turn[0], turn[1]), A, turn[2])
    if len(parts) == 1:
        return parts[0]
    return tuple(np.concatenate(q) for q in zip(*parts, strict=True))


def _adjugate_turned(i: int, j: int, A: np.ndarray, angle: np.ndarray) -> tuple[np.ndarray, ...]:
    return _adjugate_participation(A, (i, j, angle))


def _adjugate_diagonals(A: np.ndarray, cross: tuple[int, int] | None = None) -> np.ndarray:
    """D[:, k, j] = B_j[k, k] for k < n and D[:, n, j] = (n − j) c_j (for p'(λ)); with
    ``cross`` (i, k) also D[:, n + 1, j] = B_j[i, k] + B_j[k, i]."""
    N, n = A.shape[0], A.shape[1]
    D = np.empty((N, n + 1 + (cross is not None), n))
    D[:, :n, 0] = 1.0
    D[:, n, 0] = n
    B = np.array(A, dtype=float)  # A B_0
    if cross is not None:
        i, k = cross
        D[:, n + 1, 0] = 0.0
    for j in range(1, n):
        d = np.diagonal(B, axis1=1, axis2=2)  # a view: diag(A B_(j-1)), then diag(B_j)
        c = d.sum(axis=1) * (-1.0 / j)
        B.reshape(N, n * n)[:, :: n + 1] += c[:, None]  # B_j = A B_(j-1) + c_j I
        D[:, :n, j] = d
        D[:, n, j] = (n - j) * c
        if cross is not None:
            D[:, n + 1, j] = B[:, i, k] + B[:, k, i]
        if j < n - 1:
            B = np.matmul(A, B)
    return D


def _adjugate_participation(A: np.ndarray, turn: Turn | None = None) -> tuple[np.ndarray, ...]:
    """:func:`_adjugate_part` where the roots are distinct, :func:`_eig` where two are equal
    (decoupled integrators: x, y, ψ of the 6-DOF model), whose adjugate vanishes there."""
    lam = np.linalg.eigvals(A)
    ordered = np.sort(lam, axis=1)
    equal = np.logical_or.reduce(ordered[:, 1:] == ordered[:, :-1], axis=1)
    if not equal.any():
        return _adjugate_part(A, lam, turn)
    if equal.all():
        return _eig(A, turn)
    out = [
        np.empty(lam.shape, complex),
        *(np.empty(A.shape) for _ in range(1 + (turn is not None))),
    ]
    for rows in (equal, ~equal):
        sub = None if turn is None else (turn[0], turn[1], turn[2][rows])
        got = _eig(A[rows], sub) if rows is equal else _adjugate_part(A[rows], lam[rows], sub)
        for whole, part in zip(out, got, strict=True):
            whole[rows] = part
    return tuple(out)


def _adjugate_part(A: np.ndarray, lam: np.ndarray, turn: Turn | None) -> tuple[np.ndarray, ...]:
    n = A.shape[1]
    D = _adjugate_diagonals(A, None if turn is None else turn[:2])
    with np.errstate(all="ignore"):
        # adj(λ_i I − A)_kk = Σ_j D[k, j] λ_i^(n-1-j): one real matmul on the (re, im) view
        powers = np.empty((A.shape[0], n, n), complex)
        powers[:, n - 1] = 1.0
        for j in range(n - 2, -1, -1):
            powers[:, j] = powers[:, j + 1] * lam
        adj = np.matmul(D, powers.view(float)).view(complex)
        slope = np.abs(adj[:, n])  # |p'(λ)| = |trace adj(λI − A)|
        P = np.abs(adj[:, :n])
        total = P.sum(axis=1)
        # the size of the adjugate's terms at the largest |λ|
        top = np.abs(lam).max(axis=1)
        size = np.abs(D[:, :n]).sum(axis=1)
        terms = size[:, 0]
        for j in range(1, n):
            terms = terms * top + size[:, j]
        # the eigenvalue's condition number is ≥ total/|p'(λ)|, and total/terms is about
        # Π|λ_i − λ_j|/|λ|max^(n-1): ill-conditioned, defective, (nearly) repeated roots
        # and sums lost to rounding take the eigenvector path
        good = (slope > _ILL * total) & (total > _CANCEL * terms[:, None]) & np.isfinite(total)
        bad = ~good.all(axis=1)
        out = [lam, P / np.maximum(total, _TINY)[:, None, :]]
        if turn is not None:
            out.append(_turned(P, total, adj[:, :n], adj[:, n + 1], turn))
    if bad.any():
        sub = None if turn is None else (turn[0], turn[1], turn[2][bad])
        out[0] = lam.copy()
        for whole, part in zip(out, _eig(A[bad], sub), strict=True):
            whole[bad] = part
    return tuple(out)


# ------------------------------------------------------------------ eigenvector ratios
#: the shift of the inverse iteration, relative to 1 + |λ| (A − λI itself is singular)
_SHIFT = 1e-9


def eigenvector_ratio(A: np.ndarray, lam: np.ndarray, i: int, j: int) -> np.ndarray:
    """``|v_i / v_j|`` of the right eigenvector v of each root ``lam`` (the Dutch roll's |φ/β|).

    Two steps of inverse iteration with a shift a relative 1e-9 off the root: the other
    eigenvalues' share falls by (shift/gap)² ≈ 1e-18, so the ratio is exact to rounding
    for a simple root.  Vectorised over ``A`` (N, n, n) and ``lam`` (N,); NaN where the
    root is NaN (absent).
    """
    N, n = A.shape[0], A.shape[1]
    out = np.full(N, np.nan)
    ok = np.isfinite(lam)
    if not ok.any():
        return out
    roots = lam[ok]
    shift = roots + _SHIFT * (1.0 + np.abs(roots))
    M = A[ok].astype(complex) - shift[:, None, None] * np.eye(n)
    v = np.broadcast_to(np.arange(1.0, n + 1.0) + 0.5j, (len(roots), n))
    with np.errstate(all="ignore"):
        for _ in range(2):
            v = np.linalg.solve(M, v[..., None])[..., 0]
            v = v / np.abs(v).max(axis=1, keepdims=True)
        out[ok] = np.abs(v[:, i]) / np.abs(v[:, j])
    return out
