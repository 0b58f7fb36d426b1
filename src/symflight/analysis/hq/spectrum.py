"""The eigen-decomposition of N state matrices, shared by the equivalent-system fits:
the modes they start from and the high-order responses they fit.

The states that nothing depends on — a column of A that is zero at every point, once the
states removed before are left out: x and y, then ψ, whose only effect was on x and y —
are integrators downstream of the aircraft: their eigenvalues are 0 and their block is
nilpotent (a Jordan chain: ψ drives x and y), which makes the full A's eigenvectors
defective.  The rest (:func:`core_states`) are decomposed once, A_core = V Λ V⁻¹, and a
response c (jωI − A)⁻¹ b + d whose c reads only core states is exactly
Σ_k (c v_k)(w_k b)/(jω − λ_k) + d (the removed states do not act on the core), for every ω
at the cost of one product; its residues' cancellation is checked point by point, and the
points where the eigenbasis is ill-conditioned are solved directly.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from symflight.analysis.hq.axes import structural_states
from symflight.analysis.hq.fit import siso_response

__all__ = ["CANCELLATION", "Modes", "core_states", "decomposition"]

#: the largest Σ|residue/(jω − λ)| / |G| at which a response is taken from the modes
#: (its rounding error is then below about 1e-11 relative), else solved
CANCELLATION = 1e4


_CACHE: list[tuple[np.ndarray, bytes, tuple[np.ndarray, np.ndarray, np.ndarray]]] = []
_CACHED = 4


def decomposition(A: np.ndarray, keep: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(λ (N, m), V (N, m, m), V⁻¹) of ``A[:, keep][:, :, keep]``, computed once for the
    same array ``A`` and states: the criteria of one stack (the equivalent systems' modes,
    the turbulence's modal Lyapunov solve) share it.  The last few are kept, each with
    its ``A`` (so that the array's identity is not reused while it is cached; criteria do
    not write into their stack)."""
    keep = np.asarray(keep, dtype=np.intp)
    key = keep.tobytes()
    for held, k, value in _CACHE:
        if held is A and k == key:
            return value
    core = A[:, keep][:, :, keep]
    lam, V = np.linalg.eig(core)
    value = (lam, V, np.linalg.inv(V) if keep.size else V)
    _CACHE.insert(0, (A, key, value))
    del _CACHE[_CACHED:]
    return value


def core_states(A: np.ndarray) -> np.ndarray:
    """The indices of the states something depends on: those left after removing, again
    and again, every state whose column of ``A`` (N, n, n) among the remaining states is
    zero at every point."""
    used = np.any(A != 0.0, axis=0)  # used[i, j]: state j acts on state i somewhere
    itself = np.diag(used).copy()
    np.fill_diagonal(used, False)
    keep = np.ones(A.shape[-1], bool)
    while True:
        acts = np.any(used[np.ix_(keep, keep)], axis=0) | itself[keep]
        if acts.all():
            return np.flatnonzero(keep)
        keep[np.flatnonzero(keep)[~acts]] = False


class Modes:
    """The eigenvalues of N state matrices (N, n, n) on their core states
    (:func:`core_states`), each one's participation in named states (|w_ik v_ki|
    normalised over the states): the modes the fits start from; and the responses by
    them (:meth:`response`).

    Attributes
    ----------
    keep : numpy.ndarray
        The core states' indices.
    lam : numpy.ndarray
        (N, m) the eigenvalues of the core.
    V, W : numpy.ndarray
        (N, m, m) the right eigenvectors (columns) and their inverse (left, rows).
    names : tuple of str
        The core states' names.
    """

    def __init__(self, A: np.ndarray, state_names: Sequence[str]) -> None:
        self.keep = core_states(A)
        self.lam, self.V, self.W = decomposition(A, self.keep)
        P = np.abs(self.V * np.swapaxes(self.W, -1, -2))  # P[n, state, eigenvalue]
        self.P = P / np.maximum(P.sum(axis=1, keepdims=True), 1e-300)
        self.names = tuple(state_names[k] for k in self.keep)
        self.all_names, self.A = tuple(state_names), A
        self.outside = np.ones(A.shape[-1], bool)  # (the states left out of the core)
        self.outside[self.keep] = False
        self.rows = np.arange(self.lam.shape[0])
        scale = 1e-9 * np.abs(self.lam) + 1e-12
        self.osc, self.real = self.lam.imag > scale, np.abs(self.lam.imag) <= scale

    def response(
        self, b: np.ndarray, c: np.ndarray, d: np.ndarray, omega: np.ndarray
    ) -> np.ndarray:
        """G(jω) = c (jωI − A)⁻¹ b + d (N, W) of the state matrices A the modes are of, as
        Σ_k (c v_k)(w_k b)/(jω − λ_k) + d; where that sum cancels by more than
        :data:`CANCELLATION` (an ill-conditioned eigenbasis) or ``c`` reads a state
        outside the core, by :func:`~symflight.analysis.hq.fit.siso_response`'s solves on
        the structurally minimal states."""
        A, s = self.A, 1j * np.asarray(omega, float)
        N = A.shape[0]
        G = np.full((N, s.size), np.nan, complex)
        slow = np.any(c[:, self.outside] != 0.0, axis=1)
        fast = np.flatnonzero(~slow)
        if fast.size and self.keep.size:
            cv = np.einsum("ni,nik->nk", c[fast][:, self.keep], self.V[fast])
            wb = np.einsum("nki,ni->nk", self.W[fast], b[fast][:, self.keep])
            resid = (cv * wb)[:, None, :] / (s[None, :, None] - self.lam[fast][:, None, :])
            G[fast] = resid.sum(axis=-1) + d[fast, None]
            size = np.abs(resid).sum(axis=-1) + np.abs(d[fast, None])
            with np.errstate(all="ignore"):
                bad = ~np.all(size <= CANCELLATION * np.abs(G[fast]), axis=1)
            slow[fast[bad]] = True
        elif fast.size:
            G[fast] = d[fast, None] + 0j
        rows = np.flatnonzero(slow)
        if rows.size:
            keep = structural_states(A[rows], b[rows], c[rows])
            At, bt, ct = A[rows][:, keep][:, :, keep], b[rows][:, keep], c[rows][:, keep]
            G[rows] = siso_response(At, bt, ct, d[rows], s.imag, adjoint=False)[0]
        return G

    def score(self, states: tuple[str, ...]) -> np.ndarray:
        rows = [self.names.index(s) for s in states if s in self.names]
        return self.P[:, rows, :].sum(axis=1) if rows else np.zeros(self.lam.shape)

    def pair(self, states: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ζ, ω, index) of the oscillatory pair most made of ``states``, else of the two
        real roots most made of them (index −1); NaN where none holds 5 % of them."""
        score, lam, rows = self.score(states), self.lam, self.rows
        best = np.argmax(np.where(self.osc, score, -1.0), axis=1)
        ok = self.osc[rows, best] & (score[rows, best] > 0.05)
        root = lam[rows, best]
        omega = np.where(ok, np.abs(root), np.nan)
        zeta = np.where(ok, -root.real / np.where(ok, np.abs(root), 1.0), np.nan)
        if lam.shape[1] >= 2:
            top = np.argsort(np.where(self.real, -score, np.inf), axis=1)[:, :2]
            r1, r2 = lam[rows, top[:, 0]].real, lam[rows, top[:, 1]].real
            use = ~ok & self.real[rows, top[:, 0]] & self.real[rows, top[:, 1]] & (r1 * r2 > 0)
            w2 = np.where(use, np.sqrt(np.abs(r1 * r2)), 1.0)
            omega = np.where(use, w2, omega)
            zeta = np.where(use, -(r1 + r2) / (2.0 * w2), zeta)
        return zeta, omega, np.where(ok, best, -1)

    def real_root(self, states: tuple[str, ...]) -> np.ndarray:
        """The real eigenvalue most made of ``states`` (NaN where none holds 5 %)."""
        score, rows = self.score(states), self.rows
        best = np.argmax(np.where(self.real, score, -1.0), axis=1)
        ok = self.real[rows, best] & (score[rows, best] > 0.05)
        return np.where(ok, self.lam[rows, best].real, np.nan)

    def ratio(self, index: np.ndarray, top: str, bottom: str) -> np.ndarray:
        """|v_top / v_bottom| of eigenvector ``index`` (NaN where −1 or a state is missing);
        a state outside the core by its row of (λI − A) v = 0 (it follows the core)."""
        if top not in self.all_names or bottom not in self.all_names:
            return np.full(index.shape, np.nan)
        v = self.vector(np.maximum(index, 0))
        with np.errstate(all="ignore"):
            r = np.abs(v[:, self.all_names.index(top)] / v[:, self.all_names.index(bottom)])
        return np.where(index >= 0, r, np.nan)

    def vector(self, index: np.ndarray) -> np.ndarray:
        """The right eigenvector ``index`` (N,) of each point over all the states (N, n):
        the core's, and the removed states' from (λ − A_rr) v_r = A_rc v_c."""
        A = self.A
        N, n = A.shape[0], A.shape[-1]
        lam = self.lam[self.rows, index]
        v = np.zeros((N, n), complex)
        v[:, self.keep] = self.V[self.rows, :, index]
        out = np.flatnonzero(self.outside)
        if out.size:
            Arr = A[:, out][:, :, out]
            rhs = np.einsum("nij,nj->ni", A[:, out][:, :, self.keep], v[:, self.keep])
            zero = lam == 0.0  # (the removed block's own eigenvalue: no such vector)
            M = np.where(zero, 1.0, lam)[:, None, None] * np.eye(out.size) - Arr
            with np.errstate(all="ignore"):
                v[:, out] = np.linalg.solve(M, rhs[..., None])[..., 0]
            v[zero] = np.nan
        return v
