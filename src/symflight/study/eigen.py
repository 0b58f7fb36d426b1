"""Batched eigen-analysis and mode labelling that agrees with :func:`symflight.modes`.

One ``numpy.linalg.eigvals`` on the stacked matrices and participation factors
from the adjugate (no eigenvectors, see :func:`_eig_participation`), then the
same steps as :func:`symflight.modes` — pairing of complex conjugates, greedy
assignment of root groups to mode families by participation score and capacity
(in a few array operations where the spectrum is plain, :func:`_label_plain`),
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

from ..modes import _IMAG_TOL, eigen

__all__ = ["batch_modes", "second_order"]

_LN2 = math.log(2.0)


#: below this many matrices one thread does the eigen-decomposition
_THREAD_MIN = 400


@functools.lru_cache(maxsize=1)
def _pool() -> ThreadPoolExecutor:
    return ThreadPoolExecutor(max(1, min(4, os.cpu_count() or 1)), thread_name_prefix="eig")


# a forked process inherits the pool object but none of its threads: it makes its own
os.register_at_fork(after_in_child=_pool.cache_clear)


def _split(fn, A: np.ndarray) -> list:
    """``fn`` over the stack, split across the cores (LAPACK releases the GIL): its results."""
    workers = _pool()._max_workers
    if len(A) < _THREAD_MIN or workers == 1:
        return [fn(A)]
    return list(_pool().map(fn, np.array_split(A, workers)))


def _eig(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and participation factors by :func:`symflight.modes.eigen`.

    A stack whose eigenvectors are singular somewhere goes one matrix at a time, NaN
    participation where they are.  (Called from the worker threads of :func:`_split`:
    it never submits to the pool.)
    """
    try:
        lam, _, P = eigen(A)
    except np.linalg.LinAlgError:
        lam = np.linalg.eig(A)[0]
        P = np.full(A.shape, np.nan)
        for k in range(len(A)):
            try:
                lam[k], _, P[k] = eigen(A[k])
            except np.linalg.LinAlgError:
                pass
    return lam, P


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
    parts = _split(_eig_participation_part, A)  # (numpy releases the GIL: both cores)
    if len(parts) == 1:
        return parts[0]
    return np.concatenate([q[0] for q in parts]), np.concatenate([q[1] for q in parts])


def _eig_participation_part(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    N, n = A.shape[0], A.shape[1]
    lam = np.linalg.eigvals(A)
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
        lam_b, P_b = _eig(A[bad])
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

    Points whose spectrum is plain — complex roots in exact conjugate pairs, all roots
    distinct, finite scores, and each family's best group alone in it and within its
    capacity (the usual case) — are labelled by :func:`_label_plain` in a few array
    operations; the others by :func:`_label_greedy`, the step-by-step greedy
    assignment of ``modes()``.  Both give ``modes()``'s labels.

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
    specs = [([names.index(s) for s in families[f][0] if s in names], families[f][1])
             for f in fams]
    if N == 0:
        lam = np.zeros((0, n), complex)
        P = np.zeros((0, n, n))
    else:
        lam, P = _eig_participation(A)
    order = np.lexsort((-lam.imag, -np.abs(lam)), axis=-1) if N else np.zeros((0, n), int)
    ls = np.take_along_axis(lam, order, axis=1)
    plain, e0, e1, count, unlabelled = _label_plain(ls, np.take_along_axis(
        P, order[:, None, :], axis=2), specs)
    rest = np.flatnonzero(~plain)
    if rest.size:
        g = _label_greedy(lam[rest], P[rest], order[rest], specs)
        e0[rest], e1[rest], count[rest], unlabelled[rest] = g
    result: dict[str, np.ndarray] = {"eigenvalues": ls, "unlabelled": unlabelled}
    nan = np.full(N, np.nan + 0j)
    for fi, fam in enumerate(fams):
        c, a, b = count[:, fi], e0[:, fi], e1[:, fi]
        figures = second_order(a, b, c)
        two = c == 2
        re_all = np.stack([a.real, np.where(two, b.real, -np.inf)], axis=1)
        im_all = np.stack([a.imag, np.where(two, b.imag, 0.0)], axis=1)
        result[f"{fam}.count"] = c
        result[f"{fam}.e1"] = a
        result[f"{fam}.e2"] = np.where(two, b, nan)
        for key, value in figures.items():
            result[f"{fam}.{key}"] = value
        result[f"{fam}.stable"] = (c > 0) & (re_all < 0).all(axis=1)
        result[f"{fam}.oscillatory"] = (c > 0) & (np.abs(im_all) > _IMAG_TOL).any(axis=1)
    return result


def _label_plain(ls: np.ndarray, ps: np.ndarray, specs: list[tuple[list[int], int]]):
    """Labels of the points with a plain spectrum, and which points those are.

    ``ls`` (N, n) are the eigenvalues sorted by (−|λ|, −Im λ), ``ps`` (N, n, n) the
    participation factors with their columns in the same order.  On a plain point the
    greedy assignment of ``modes()`` reduces to "every group to its best family", and
    the groups are the sorted positions: a real root, or a pair at t, t + 1 (positive
    imaginary part first).  Returns (plain, e0, e1, count, unlabelled) with (N, F)
    e0, e1, count, meaningful where ``plain``.
    """
    N, n = ls.shape
    F = len(specs)
    rows = np.arange(N)
    im = ls.imag
    cplx = np.abs(im) > _IMAG_TOL * np.maximum(1.0, np.abs(ls))
    first = cplx & (im > 0)
    second = cplx & ~first
    plain = np.isfinite(ls).all(axis=1) & ~first[:, -1] & ~second[:, 0]
    if n > 1:
        plain &= (second[:, 1:] == first[:, :-1]).all(axis=1)
        plain &= (~first[:, :-1] | (ls[:, 1:] == np.conj(ls[:, :-1]))).all(axis=1)
        plain &= (ls[:, 1:] != ls[:, :-1]).all(axis=1)
    start = ~second
    size = np.where(first, 2, 1)
    nxt = np.zeros_like(ps)
    nxt[:, :, :-1] = ps[:, :, 1:]
    # scores in modes()'s order of sums (first root, then its partner, state by state)
    S = np.empty((N, n, F))
    for fi, (states, _) in enumerate(specs):
        acc = np.zeros((N, n))
        for k in states:
            acc = acc + ps[:, k, :]
            acc = acc + np.where(first, nxt[:, k, :], 0.0)
        S[:, :, fi] = acc / size
    plain &= np.isfinite(np.where(start[:, :, None], S, 0.0)).all(axis=(1, 2))
    best = np.argmax(S, axis=2) if F else np.zeros((N, n), int)
    top = np.take_along_axis(S, best[:, :, None], axis=2)[:, :, 0] if F else np.zeros((N, n))
    assigned = np.where(start & (top > 0.0), best, -1)
    e0 = np.full((N, F), np.nan + 0j)
    e1 = np.full((N, F), np.nan + 0j)
    count = np.zeros((N, F), dtype=int)
    for fi, (_, cap) in enumerate(specs):
        member = assigned == fi
        k = member.sum(axis=1)
        t = np.argmax(member, axis=1)
        sz = size[rows, t]
        has = k == 1
        plain &= (k <= 1) & (~has | (sz <= cap))
        e0[has, fi] = ls[rows[has], t[has]]
        pair = has & (sz == 2)
        e1[pair, fi] = ls[rows[pair], t[pair] + 1]
        count[has, fi] = sz[has]
    unlabelled = start.sum(axis=1) - (assigned >= 0).sum(axis=1)
    return plain, e0, e1, count, unlabelled


def _label_greedy(lam: np.ndarray, P: np.ndarray, order: np.ndarray,
                  specs: list[tuple[list[int], int]]):
    """``modes()``'s labelling step by step: (e0, e1, count, unlabelled), (N, F) each."""
    N, n = lam.shape
    F = len(specs)
    rows = np.arange(N)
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
    valid = np.arange(n)[None, :] < g_count[:, None]
    for fi, (states, _) in enumerate(specs):
        acc = np.zeros((N, n))
        for k in states:
            ps = P[:, k, :]
            acc = acc + np.take_along_axis(ps, np.maximum(g_first, 0), axis=1)
            acc = acc + np.where(pair, np.take_along_axis(ps, np.maximum(g_second, 0), axis=1),
                                 0.0)
        S[:, :, fi] = np.where(valid, acc / size, -np.inf)
    S = S.reshape(N, n * F)
    # as modes(): oscillatory pairs first (best score first), then the real roots
    real_root = np.repeat(~pair, F, axis=1)
    rank = np.lexsort((-S, real_root), axis=-1) if N else np.zeros((0, n * F), int)
    capacity = np.tile(np.array([cap for _, cap in specs], dtype=int), (N, 1))
    maxcap = max((cap for _, cap in specs), default=0)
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

    e0 = np.full((N, F), np.nan + 0j)
    e1 = np.full((N, F), np.nan + 0j)
    count = np.zeros((N, F), dtype=int)
    nan = np.full(N, np.nan + 0j)
    for fi in range(F):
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
        c = (idx >= 0).sum(axis=1)
        e = [np.where(idx[:, m] >= 0, lam[rows, np.maximum(idx[:, m], 0)], nan)
             for m in range(min(2, idx.shape[1]))]
        while len(e) < 2:
            e.append(nan.copy())
        a, b = e
        swap = (c == 2) & (a.imag < b.imag)
        e0[:, fi], e1[:, fi] = np.where(swap, b, a), np.where(swap, a, b)
        count[:, fi] = c
    return e0, e1, count, g_count - (assigned >= 0).sum(axis=1)
