"""Batched eigen-analysis and mode labelling that agrees with :func:`symflight.modes`.

One ``numpy.linalg.eigvals`` on the stacked matrices and participation factors
from the adjugate (no eigenvectors, see :func:`_eig_participation`), then the
same steps as :func:`symflight.modes` — pairing of complex conjugates, greedy
assignment of root groups to mode families by participation score and capacity,
second-order figures — each written as array operations over all points (loops
run over the few eigenvalues and candidates, never over points).  The results are
the same numbers as ``modes()`` gives one point at a time (the tests compare them).
"""

from __future__ import annotations

import functools
import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..modes import _IMAG_TOL

__all__ = ["batch_modes", "second_order"]

_LN2 = math.log(2.0)


#: below this many matrices one thread does the eigen-decomposition
_THREAD_MIN = 2000


@functools.lru_cache(maxsize=1)
def _pool() -> ThreadPoolExecutor:
    return ThreadPoolExecutor(max(1, min(4, os.cpu_count() or 1)), thread_name_prefix="eig")


def _split(fn, A: np.ndarray):
    """``fn`` over the stack, split across the cores (LAPACK releases the GIL)."""
    workers = _pool()._max_workers
    if len(A) < _THREAD_MIN or workers == 1:
        return fn(A)
    return list(_pool().map(fn, np.array_split(A, workers)))


def _eig(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, eigenvectors and participation factors as :func:`symflight.modes.eigen`."""
    parts = _split(np.linalg.eig, A)
    if isinstance(parts, list):
        lam = np.concatenate([q[0] for q in parts])
        V = np.concatenate([q[1] for q in parts])
    else:
        lam, V = parts
    try:
        W = np.linalg.inv(V)
    except np.linalg.LinAlgError:  # a defective matrix somewhere: go one by one
        W = np.full_like(V, np.nan)
        for k in range(len(V)):
            try:
                W[k] = np.linalg.inv(V[k])
            except np.linalg.LinAlgError:
                pass
    P = np.abs(np.swapaxes(W, 1, 2) * V)
    P = P / np.maximum(P.sum(axis=1, keepdims=True), np.finfo(float).tiny)
    return lam, V, P


#: a root whose condition number exceeds 1/_ILL (near-repeated, defective) or whose
#: adjugate loses more than 1/_CANCEL to cancellation takes the eigenvector path
_ILL = 1e-8
_CANCEL = 1e-6


def _eig_participation(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and participation factors without eigenvectors.

    For a simple eigenvalue λ, adj(λI − A) = p'(λ) v wᵀ / (wᵀ v), so the
    participation |w_k v_k| / Σ|w_j v_j| is |adj(λI − A)_kk| / Σ_j |adj(λI − A)_jj|.
    The adjugate is Σ_j B_j λ^(n−1−j) with the Faddeev–LeVerrier matrices B_j
    (B_0 = I, B_j = A B_(j−1) + c_j I): n − 2 batched matmuls and a polynomial
    evaluation instead of eigenvectors and their inverse.  Points with (nearly)
    repeated or non-finite eigenvalues take :func:`_eig` (as ``modes()``).
    """
    N, n = A.shape[0], A.shape[1]
    parts = _split(np.linalg.eigvals, A)
    lam = np.concatenate(parts) if isinstance(parts, list) else parts
    # D[:, k, j] = B_j[k, k] for k < n; D[:, n, j] = trace B_j (for p'(λ))
    D = np.empty((N, n + 1, n))
    D[:, :n, 0] = 1.0
    D[:, n, 0] = n
    B = np.array(A, dtype=float)  # A B_0
    for j in range(1, n):
        d = np.diagonal(B, axis1=1, axis2=2)  # a view: diag(A B_(j-1)), then diag(B_j)
        c = d.sum(axis=1) * (-1.0 / j)
        B.reshape(N, n * n)[:, ::n + 1] += c[:, None]  # B_j = A B_(j-1) + c_j I
        D[:, :n, j] = d
        D[:, n, j] = (n - j) * c
        if j < n - 1:
            B = np.matmul(A, B)
    with np.errstate(all="ignore"):
        # adj(λ_i I − A)_kk = Σ_j D[k, j] λ_i^(n-1-j): one real matmul on the (re, im) view
        powers = np.empty((N, n, n), complex)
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
        P = P / np.maximum(total, np.finfo(float).tiny)[:, None, :]
    if bad.any():
        lam_b, _, P_b = _eig(A[bad])
        lam = lam.copy()
        lam[bad], P[bad] = lam_b, P_b
    return lam, P


def second_order(e0: np.ndarray, e1: np.ndarray, count: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`symflight.modes.second_order` for arrays of one- or two-root modes.

    ``count`` (0, 1 or 2) says how many of ``e0``, ``e1`` are roots; NaN where the
    scalar function gives None.
    """
    n = len(e0)
    nan = np.full(n, np.nan)
    out = {k: nan.copy() for k in
           ("wn", "zeta", "period", "settling_time", "time_to_half", "time_to_double")}
    two, one = count == 2, count == 1
    re0, re1 = e0.real, e1.real
    with np.errstate(all="ignore"):
        osc = two & (np.abs(e0.imag) > _IMAG_TOL)
        wn = np.abs(e0)
        out["wn"][osc] = wn[osc]
        out["zeta"][osc] = -re0[osc] / wn[osc]
        out["period"][osc] = 2.0 * math.pi / np.abs(e0.imag[osc])
        product = re0 * re1
        real2 = two & ~osc & (product > 0)
        w2 = np.sqrt(product[real2])
        out["wn"][real2] = w2
        out["zeta"][real2] = -(re0[real2] + re1[real2]) / (2.0 * w2)
        single = one & (np.abs(re0) > 0.0)
        out["wn"][single] = np.abs(re0[single])
        out["zeta"][single] = -np.copysign(1.0, re0[single])
        slow = np.where(two & (np.abs(re1) < np.abs(re0)), re1, re0)
        top = np.where(two, np.maximum(re0, re1), re0)
        has = count > 0
        stable = has & (top < 0)
        out["settling_time"][stable] = 4.6 / -slow[stable]
        out["time_to_half"][stable] = _LN2 / -slow[stable]
        grows = has & ~stable & ((slow > 0) | (top > 0))
        out["time_to_double"][grows] = _LN2 / top[grows]
    return out


def batch_modes(A: np.ndarray, state_names: tuple[str, ...],
                families: dict[str, tuple[tuple[str, ...], int]]) -> dict[str, np.ndarray]:
    """Eigenvalues and labelled modes of stacked matrices ``A`` (N, n, n).

    Returns
    -------
    dict
        ``eigenvalues`` (N, n) complex, sorted by (−|λ|, −Im λ) as in the JSON record;
        for each family ``f``: ``f.count`` (roots it holds), ``f.e1``, ``f.e2``
        (complex, NaN where absent; positive imaginary part first), the figures
        ``f.wn`` … ``f.time_to_double``, ``f.stable``, ``f.oscillatory``; and
        ``unlabelled`` (root groups no family took).
    """
    N, n = A.shape[0], A.shape[1]
    names = list(state_names)
    fams = list(families)
    F = len(fams)
    rows = np.arange(N)
    if N == 0:
        lam = np.zeros((0, n), complex)
        P = np.zeros((0, n, n))
    else:
        lam, P = _eig_participation(A)
    absl = np.abs(lam)
    order = np.lexsort((-lam.imag, -absl), axis=-1) if N else np.zeros((0, n), int)

    # root groups (a real root, or a complex pair with the positive imaginary part first)
    used = np.zeros((N, n), dtype=bool)
    g_first = np.full((N, n), -1)
    g_second = np.full((N, n), -1)
    g_count = np.zeros(N, dtype=int)
    for t in range(n):
        i = order[:, t]
        fresh = ~used[rows, i]
        used[rows[fresh], i[fresh]] = True
        li = lam[rows, i]
        cplx = fresh & (np.abs(li.imag) > _IMAG_TOL * np.maximum(1.0, np.abs(li)))
        d = np.abs(lam - np.conj(li)[:, None])
        d[used] = np.inf
        j = np.argmin(d, axis=1)
        cplx &= np.isfinite(d[rows, j])
        used[rows[cplx], j[cplx]] = True
        pos_imag = li.imag > 0
        first = np.where(cplx & ~pos_imag, j, i)
        second = np.where(cplx, np.where(pos_imag, j, i), -1)
        r = rows[fresh]
        g_first[r, g_count[r]] = first[fresh]
        g_second[r, g_count[r]] = second[fresh]
        g_count[r] += 1

    # scores: mean participation of the family's states in the group (modes() order of sums)
    pair = g_second >= 0
    size = np.where(pair, 2, 1)
    S = np.full((N, n, F), -np.inf)
    for fi, fam in enumerate(fams):
        states = [s for s in families[fam][0] if s in names]
        acc = np.zeros((N, n))
        for s in states:
            ps = P[:, names.index(s), :]
            acc = acc + np.take_along_axis(ps, np.maximum(g_first, 0), axis=1)
            acc = acc + np.where(pair, np.take_along_axis(ps, np.maximum(g_second, 0), axis=1),
                                 0.0)
        score = acc / size
        valid = np.arange(n)[None, :] < g_count[:, None]
        S[:, :, fi] = np.where(valid, score, -np.inf)
    S = S.reshape(N, n * F)
    # as modes(): oscillatory pairs first (best score first), then the real roots
    real_root = np.repeat(~pair, F, axis=1)
    rank = np.lexsort((-S, real_root), axis=-1) if N else np.zeros((0, n * F), int)
    capacity = np.tile(np.array([families[f][1] for f in fams]), (N, 1))
    maxcap = max((families[f][1] for f in fams), default=0)
    assigned = np.full((N, n), -1)
    members = np.full((N, F, max(maxcap, 1)), -1)
    n_members = np.zeros((N, F), dtype=int)
    for k in range(n * F):
        cand = rank[:, k]
        gi, fi = cand // F, cand % F
        sc = S[rows, cand]
        sz = size[rows, gi]
        take = ~((assigned[rows, gi] >= 0) | ~(sc > 0.0)) & (capacity[rows, fi] >= sz)
        r = rows[take]
        capacity[r, fi[take]] -= sz[take]
        assigned[r, gi[take]] = fi[take]
        members[r, fi[take], n_members[r, fi[take]]] = gi[take]
        n_members[r, fi[take]] += 1

    result: dict[str, np.ndarray] = {
        "eigenvalues": np.take_along_axis(lam, order, axis=1),
        "unlabelled": g_count - (assigned >= 0).sum(axis=1),
    }
    nan = np.full(N, np.nan + 0j)
    for fi, fam in enumerate(fams):
        roots: list[np.ndarray] = []  # eigenvalue indices in modes() order, -1 = none
        for slot in range(members.shape[2]):
            g = members[:, fi, slot]
            has = g >= 0
            gg = np.maximum(g, 0)
            roots.append(np.where(has, g_first[rows, gg], -1))
            roots.append(np.where(has, g_second[rows, gg], -1))
        idx = np.stack(roots, axis=1)
        # compact: drop the -1 holes keeping order (at most 'capacity' roots remain)
        keyed = np.where(idx >= 0, np.arange(idx.shape[1])[None, :], idx.shape[1] + 1)
        idx = np.take_along_axis(idx, np.argsort(keyed, axis=1, kind="stable"), axis=1)
        count = (idx >= 0).sum(axis=1)
        e = [np.where(idx[:, m] >= 0, lam[rows, np.maximum(idx[:, m], 0)], nan)
             for m in range(min(2, idx.shape[1]))]
        while len(e) < 2:
            e.append(nan.copy())
        e0, e1 = e
        swap = (count == 2) & (e0.imag < e1.imag)
        e0, e1 = np.where(swap, e1, e0), np.where(swap, e0, e1)
        figures = second_order(e0, e1, count)
        re_all = np.stack([e0.real, np.where(count == 2, e1.real, -np.inf)], axis=1)
        im_all = np.stack([e0.imag, np.where(count == 2, e1.imag, 0.0)], axis=1)
        result[f"{fam}.count"] = count
        result[f"{fam}.e1"] = e0
        result[f"{fam}.e2"] = np.where(count == 2, e1, nan)
        for key, value in figures.items():
            result[f"{fam}.{key}"] = value
        result[f"{fam}.stable"] = (count > 0) & (re_all < 0).all(axis=1)
        result[f"{fam}.oscillatory"] = (count > 0) & (np.abs(im_all) > _IMAG_TOL).any(axis=1)
    return result
