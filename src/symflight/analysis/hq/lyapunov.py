"""Batched Lyapunov equations of an aircraft driven by shaping filters, in modal form.

For N points at once (numpy, no loop over the points), the covariance P of the
block-triangular system z = (x, x_f),

    A_z = [[A, E], [0, F]],   A_z P + P A_zᵀ + [[0, 0], [0, W]] = 0,

block by block: the filters' P_ff (F P_ff + P_ff Fᵀ + W = 0: F is block-diagonal by noise
channel, each block of at most a few states, solved by its Kronecker form), then with
A = V Λ V⁻¹ the cross term P_xf (Λ Y + Y Fᵀ = −V⁻¹ E P_ff, one small solve per mode)
and the aircraft's P_xx (X_ij = −(V⁻¹ S V⁻ᴴ)_ij/(λ_i + λ̄_j), S = E P_fx + P_xf Eᵀ).  The
filters may be defective (the Dryden v and w filters have double poles): only A is
diagonalised.  :func:`modal_derivative` solves the derivative's equations the same way.

A point whose A is not safely diagonalisable (its eigenvector matrix's condition number,
estimated as ‖V‖_F ‖V⁻¹‖_F, above :data:`MAX_CONDITION`) is flagged; the caller solves it
by Bartels–Stewart instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CHUNK", "MAX_CONDITION", "Modal", "modal_covariance", "modal_derivative"]

#: the largest eigenvector condition number the modal solution is trusted at
MAX_CONDITION = 1e6

#: points solved together by :func:`modal_covariance` (a 10 000-point stack in 0.4 of the
#: time at once)
CHUNK = 1024


@dataclass(frozen=True)
class Modal:
    """The modal form of N aircraft matrices A and the filters' covariance.

    Attributes
    ----------
    lam, V, Vinv : numpy.ndarray
        (N, n), (N, n, n), (N, n, n): eigenvalues and eigenvectors of A.
    ok : numpy.ndarray
        (N,) bool: the points solved in modal form.
    P_ff : numpy.ndarray
        (N, n_f, n_f): the filters' covariance.
    """

    lam: np.ndarray
    V: np.ndarray
    Vinv: np.ndarray
    ok: np.ndarray
    P_ff: np.ndarray


def _groups(F: np.ndarray, W: np.ndarray) -> list[np.ndarray]:
    """The filters' independent blocks: connected components of F's and W's pattern."""
    link = (np.abs(F).max(axis=0) > 0) | (np.abs(W).max(axis=0) > 0)
    link = link | link.T
    n, seen, out = link.shape[0], np.zeros(link.shape[0], bool), []
    for start in range(n):
        if seen[start]:
            continue
        group, todo = [], [start]
        seen[start] = True
        while todo:
            i = todo.pop()
            group.append(i)
            for j in np.flatnonzero(link[i] & ~seen):
                seen[j] = True
                todo.append(j)
        out.append(np.array(sorted(group)))
    return out


def filter_covariance(F: np.ndarray, W: np.ndarray) -> np.ndarray:
    """P of F P + P Fᵀ + W = 0, (N, n_f, n_f), each independent block by its Kronecker form
    (I ⊗ F_b + F_b ⊗ I) vec P_b = −vec W_b (F is stable: the filters' poles are −V/L …)."""
    N, nf = F.shape[:2]
    P = np.zeros_like(F)
    for g in _groups(F, W):
        Fb, Wb = F[:, g][:, :, g], W[:, g][:, :, g]
        s = len(g)
        eye = np.eye(s)
        # rows (a, i) of F P + P Fᵀ, columns (j, b) of P: F[a, j] δ(i, b) + δ(a, j) F[i, b]
        K = np.einsum("naj,ib->naijb", Fb, eye) + np.einsum("aj,nib->naijb", eye, Fb)
        x = np.linalg.solve(K.reshape(N, s * s, s * s), -Wb.reshape(N, s * s, 1))
        P[np.ix_(np.arange(N), g, g)] = x.reshape(N, s, s)
    return P


def _lift(M: np.ndarray, ndim: int) -> np.ndarray:
    """(N, a, b) -> (N, 1, …, 1, a, b) with ``ndim`` dimensions in all (to broadcast)."""
    return M.reshape(M.shape[0], *(1,) * (ndim - M.ndim), *M.shape[1:])


def _cross(modal: Modal, F: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Y of A Y + Y Fᵀ = R ((N, …, n, n_f), real), in modal form: (λ_i I + F) (V⁻¹Y)_iᵀ =
    (V⁻¹R)_iᵀ per mode i, block by block of F (a filter's one or two states: no
    (N, n, n_f, n_f) system)."""
    rhs = _lift(modal.Vinv, R.ndim) @ R
    Y = np.empty(rhs.shape, complex)
    for g in _groups(F, np.zeros_like(F[:1])):
        s = len(g)
        M = modal.lam[..., None, None] * np.eye(s) + F[:, g][:, :, g][:, None]  # (N, n, s, s)
        M = M.reshape(M.shape[0], *(1,) * (rhs.ndim - 3), *M.shape[1:])
        part = rhs[..., g]
        if s == 1:
            Y[..., g] = part / M[..., 0]
        elif s == 2:  # (Cramer's rule: the Dryden v and w filters)
            a, b, c, d = M[..., 0, 0], M[..., 0, 1], M[..., 1, 0], M[..., 1, 1]
            det = a * d - b * c
            Y[..., g[0]] = (d * part[..., 0] - b * part[..., 1]) / det
            Y[..., g[1]] = (a * part[..., 1] - c * part[..., 0]) / det
        else:
            M = np.broadcast_to(M, (*part.shape, s))
            Y[..., g] = np.linalg.solve(M, part[..., None])[..., 0]
    return (_lift(modal.V, Y.ndim) @ Y).real


def _aircraft(modal: Modal, S: np.ndarray) -> np.ndarray:
    """X of A X + X Aᵀ = S ((N, …, n, n), real), in modal form."""
    Vinv, V, lam = _lift(modal.Vinv, S.ndim), _lift(modal.V, S.ndim), modal.lam
    St = Vinv @ S @ np.swapaxes(Vinv.conj(), -1, -2)
    denom = _lift(lam[:, :, None] + lam[:, None, :].conj(), S.ndim)
    return (V @ (St / denom) @ np.swapaxes(V.conj(), -1, -2)).real


def modal_covariance(
    A: np.ndarray,
    E: np.ndarray,
    F: np.ndarray,
    W: np.ndarray,
    eig: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, Modal]:
    """(P (N, n + n_f, n + n_f), the modal form) of the block system (module text); P is NaN
    at the points not :attr:`Modal.ok` (and where A is unstable).  ``eig``: A's (λ, V, V⁻¹)
    where already computed."""
    N, n = A.shape[:2]
    P_ff = filter_covariance(F, W)
    if eig is None:
        lam, V = np.linalg.eig(A)
        Vinv = np.linalg.inv(V)
    else:
        lam, V, Vinv = eig
    cond = np.linalg.norm(V, axis=(1, 2)) * np.linalg.norm(Vinv, axis=(1, 2))
    ok = (cond < MAX_CONDITION) & (lam.real.max(axis=1) < 0)
    modal = Modal(lam, V, Vinv, ok, P_ff)
    P = np.empty((N, n + F.shape[1], n + F.shape[1]))
    for lo in range(0, N, CHUNK):  # (the (N, n, n) complex products stay in cache)
        at = slice(lo, lo + CHUNK)
        part = Modal(lam[at], V[at], Vinv[at], ok[at], P_ff[at])
        P_xf = _cross(part, F[at], -(E[at] @ P_ff[at]))
        S = E[at] @ P_xf.transpose(0, 2, 1)
        P_xx = _aircraft(part, -(S + S.transpose(0, 2, 1)))
        P[at] = np.block([[P_xx, P_xf], [P_xf.transpose(0, 2, 1), P_ff[at]]])
    P[~ok] = np.nan
    return P, modal


def modal_derivative(
    modal: Modal, P: np.ndarray, E: np.ndarray, F: np.ndarray, dA: np.ndarray, dE: np.ndarray
) -> np.ndarray:
    """dP (N, K, n + n_f, n + n_f) along K directions (dA (N, K, n, n), dE (N, K, n, n_f))
    of the aircraft's rows of A_z (the filters do not move: dP_ff = 0)."""
    n = dA.shape[-1]
    P_xx, P_xf, P_ff = P[:, None, :n, :n], P[:, None, :n, n:], P[:, None, n:, n:]
    R_xf = dA @ P_xf + dE @ P_ff
    dP_xf = _cross(modal, F, -R_xf)
    R_xx = dA @ P_xx + dE @ P_xf.transpose(0, 1, 3, 2)
    S = R_xx + R_xx.transpose(0, 1, 3, 2)
    T = E[:, None] @ dP_xf.transpose(0, 1, 3, 2)
    dP_xx = _aircraft(modal, -(S + T + T.transpose(0, 1, 3, 2)))
    zero = np.zeros((*dA.shape[:2], F.shape[-1], F.shape[-1]))
    return np.concatenate(
        [
            np.concatenate([dP_xx, dP_xf], axis=3),
            np.concatenate([dP_xf.transpose(0, 1, 3, 2), zero], axis=3),
        ],
        axis=2,
    )
