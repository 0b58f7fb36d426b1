"""Two small dense-matrix steps in numpy alone: balancing and Hessenberg reduction.

``freq`` and ``loops`` need only these two of LAPACK's routines beyond numpy's; importing
``scipy.linalg`` for them costs about 0.2 s of a cold command whose target is 0.5 s (it
loads some 200 modules), so they are written here as LAPACK does them and checked against
``scipy.linalg.matrix_balance`` and ``scipy.linalg.hessenberg`` in
``tests/test_frequency.py``:

* :func:`balance` -- LAPACK's ``xGEBAL`` without permutation (Parlett and Reinsch, with
  the 0.95 rule of James, Langou and Lowery 2014, as LAPACK 3.5 on): a diagonal
  similarity D⁻¹ A D by powers of two (exact in floating point) that makes each row and
  column of the off-diagonal part about as large as the other;
* :func:`hessenberg` -- Householder reduction Qᵀ A Q = H, H upper Hessenberg, Q
  orthogonal (``xGEHRD`` unblocked).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["balance", "hessenberg"]

_RADIX = 2.0
_FACTOR = 0.95
_SFMIN1 = np.finfo(float).tiny / (np.finfo(float).eps / 2)  # dlamch('S') / dlamch('P')
_SFMAX1 = 1.0 / _SFMIN1
_SFMIN2 = _SFMIN1 * _RADIX
_SFMAX2 = 1.0 / _SFMIN2


def _factor(col: np.ndarray, row: np.ndarray, scale: float) -> float:
    """xGEBAL's scaling of row/column i (a power of two, 1.0 for none), from the column
    and the row (their 2-norms c, r with the diagonal, as LAPACK 3.5 on)."""
    c, r = math.sqrt(float(col @ col)), math.sqrt(float(row @ row))
    if c == 0.0 or r == 0.0 or not math.isfinite(c + r):
        return 1.0
    if c >= r / _RADIX and c / _RADIX < r:  # (neither loop below would run: f = 1)
        return 1.0
    ca, ra = float(np.abs(col).max()), float(np.abs(row).max())
    g, f, s = r / _RADIX, 1.0, c + r
    while not (c >= g or max(f, c, ca) >= _SFMAX2 or min(r, g, ra) <= _SFMIN2):
        f, c, ca = f * _RADIX, c * _RADIX, ca * _RADIX
        r, g, ra = r / _RADIX, g / _RADIX, ra / _RADIX
    g = c / _RADIX
    while not (g < r or max(r, ra) >= _SFMAX2 or min(f, c, g, ca) <= _SFMIN2):
        f, c, g, ca = f / _RADIX, c / _RADIX, g / _RADIX, ca / _RADIX
        r, ra = r * _RADIX, ra * _RADIX
    if c + r >= _FACTOR * s:
        return 1.0
    if f < 1.0 and scale < 1.0 and f * scale <= _SFMIN1:
        return 1.0
    if f > 1.0 and scale > 1.0 and scale >= _SFMAX1 / f:
        return 1.0
    return f


def balance(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(D⁻¹ A D, d): A balanced by the diagonal D = diag(d) of powers of two.

    Parameters
    ----------
    A : numpy.ndarray
        A real square matrix (not changed).

    Returns
    -------
    tuple of numpy.ndarray
        The balanced matrix and the scaling vector d (as ``scipy.linalg.matrix_balance(A,
        permute=False, separate=True)`` returns them).
    """
    B = np.array(A, dtype=float, copy=True)
    n = B.shape[0]
    d = np.ones(n)
    converged = False
    while not converged:
        converged = True
        for i in range(n):
            f = _factor(B[:, i], B[i, :], d[i])
            if f != 1.0:
                d[i] *= f
                B[i, :] /= f
                B[:, i] *= f
                converged = False
    return B, d


def hessenberg(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(H, Q) with A = Q H Qᵀ, H upper Hessenberg and Q orthogonal (Householder).

    Parameters
    ----------
    A : numpy.ndarray
        A real square matrix (not changed).

    Returns
    -------
    tuple of numpy.ndarray
        H (its entries below the first sub-diagonal exactly 0) and Q.
    """
    H = np.array(A, dtype=float, copy=True)
    n = H.shape[0]
    Q = np.eye(n)
    # (the same floating-point operations as the plain form — ‖x‖ = √(x·x) as numpy's norm
    # computes it, 2 (v wᵀ) = (2v) wᵀ exactly — in fewer numpy calls: a third of the time)
    for k in range(n - 2):
        v = H[k + 1 :, k].copy()  # (contiguous: the dot products numpy's norm takes)
        norm = math.sqrt(v @ v)
        if norm == 0.0:
            continue
        v[0] += math.copysign(norm, v[0])
        v /= math.sqrt(v @ v)
        v2 = 2.0 * v
        lower, right, basis = H[k + 1 :, :], H[:, k + 1 :], Q[:, k + 1 :]
        lower -= np.multiply.outer(v2, v @ lower)
        right -= np.multiply.outer(right @ v, v2)
        basis -= np.multiply.outer(basis @ v, v2)
        H[k + 2 :, k] = 0.0
    return H, Q
