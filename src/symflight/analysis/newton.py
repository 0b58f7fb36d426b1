"""Newton's method on a compiled trim: one step, one stopping rule, for one point or many.

The step is the compiled trim's (:attr:`~symflight.physics.model.CompiledTrim.step`:
``[z − J⁻¹r; max|r|]`` at z, the same CasADi expression for :func:`symflight.trim` and
the studies' :class:`~symflight.study.batch.BatchSolver`).  The rules are written once
here and both drivers read them:

* an iterate is **finished** when its scaled residual is at most :data:`NEWTON_TIGHT`
  (the floor is ~1e-16), or has stopped halving and is at most :data:`TRIM_TOLERANCE`;
* a step is **sound** when the residual is finite and every unknown stays within its
  size of divergence (:attr:`~symflight.physics.model.CompiledTrim.sound`); an unsound
  step ends the point's Newton (the callers fall back: continuation, IPOPT);
* at most :data:`NEWTON_MAXIT` steps;
* a solution counts as inside the deck's limits within :data:`LIMIT_SLACK`;
* an unknown that finishes within :data:`ZERO_SNAP` of 0 is 0 (:func:`snap`): rounding
  noise such as a symmetric aircraft's β of ±4e-23 rad would otherwise choose the side of
  a kink at 0 (``abs(beta)``, a table's breakpoint at 0, a symmetry) by its sign, and
  with it a column of A.

:func:`solve_point` drives one point (Python floats: the single trim's ~2 steps cost
microseconds, and the first steps may come evaluated already, from the estimate:
:attr:`~symflight.physics.model.CompiledTrim.fast_start`); :func:`solve_batch` drives a
stack of points through a mapped step, the active points compressed only when some
finish.  The one difference is what happens after the last step: the batch judges the
last iterate (one more evaluation; a point that is not finished goes on to continuation
from its neighbours), the single point gives up (IPOPT solves it).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = [
    "TRIM_TOLERANCE",
    "NEWTON_TIGHT",
    "NEWTON_MAXIT",
    "LIMIT_SLACK",
    "finished",
    "bounded",
    "sound",
    "inside",
    "snap",
    "ZERO_SNAP",
    "solve_point",
    "solve_batch",
]

#: a trim is reported as converged only if the scaled residual is at most this
TRIM_TOLERANCE = 1e-9
#: Newton stops when the scaled residual is below this (the floor is ~1e-16)
NEWTON_TIGHT = 1e-13
#: the most Newton steps a point takes
NEWTON_MAXIT = 30
#: a solution this far outside a limit still counts as inside
LIMIT_SLACK = 1e-9
#: an unknown this close to 0 at a finished iterate is rounding noise: it is set to 0
ZERO_SNAP = 1e-15


def finished(r: Any, prev: Any) -> Any:
    """Whether iterates of residual ``r`` (the previous one's ``prev``) are the solution.

    Python floats give a bool, arrays an array of them.
    """
    return (r <= NEWTON_TIGHT) | ((r >= 0.5 * prev) & (r <= TRIM_TOLERANCE))


def bounded(znew: np.ndarray, limit: np.ndarray) -> Any:
    """Whether steps to ``znew`` (last axis: the unknowns) stay bounded: ``|znew| <= limit``
    (:attr:`CompiledTrim.sound`; NaN is not)."""
    return np.logical_and.reduce(np.abs(znew) <= limit, axis=-1)


def sound(znew: np.ndarray, r: Any, limit: np.ndarray) -> Any:
    """Whether steps to ``znew`` from residuals ``r`` are sound: ``r`` finite and the step
    :func:`bounded`."""
    return np.isfinite(r) & bounded(znew, limit)


def inside(z: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> Any:
    """Whether solutions ``z`` (last axis: the unknowns) are inside ``[lo, hi]`` (within
    :data:`LIMIT_SLACK`)."""
    return np.logical_and.reduce((z >= lo - LIMIT_SLACK) & (z <= hi + LIMIT_SLACK), axis=-1)


def snap(z: np.ndarray) -> np.ndarray:
    """``z`` with the unknowns within :data:`ZERO_SNAP` of 0 set to 0 (a copy; ``z``
    itself where there are none)."""
    tiny = (np.abs(z) < ZERO_SNAP) & (z != 0.0)
    if not tiny.any():
        return z
    return np.where(tiny, 0.0, z)


def solve_point(
    step: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]],
    z0: np.ndarray,
    limit: np.ndarray,
    first: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, int] | None:
    """Newton's method on one point from ``z0``.

    Parameters
    ----------
    step : callable
        ``step(z) -> (out, x, u)``: ``out`` the step ``[z − J⁻¹r; max|r|]`` at z, and the
        point's full state and controls there.
    z0 : numpy.ndarray
        The start (the unknowns).
    limit : numpy.ndarray
        :attr:`CompiledTrim.sound`.
    first : tuple, optional
        ``(S, X, U)``: the first evaluations from ``z0`` by row, made already.

    Returns
    -------
    tuple or None
        ``(z, x, u, residual, steps)`` at the finished iterate, or None if a step was not
        sound or :data:`NEWTON_MAXIT` steps did not finish.
    """
    S, X, U = first if first is not None else ((), (), ())
    made = len(S)
    # whether each step made already is bounded, in one go (:func:`sound`: with r finite)
    fine = bounded(S[:, :-1], limit).tolist() if made else []
    z, prev = z0, math.inf
    for k in range(NEWTON_MAXIT):
        out, x, u = (S[k], X[k], U[k]) if k < made else step(z)
        r, znew = float(out[-1]), out[:-1]  # (r: the residual's max-norm at z)
        if finished(r, prev):
            zero = snap(z)
            if zero is not z:  # (its state, controls and residual evaluated there)
                out, x, u = step(zero)
                z, r = zero, float(out[-1])
            return z, x, u, r, k
        if not (math.isfinite(r) and (fine[k] if k < made else bounded(znew, limit))):
            return None
        z, prev = znew, r
    return None


def solve_batch(
    step: Callable[..., np.ndarray], z0: np.ndarray, limit: np.ndarray, *args: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton's method on ``n`` points at once from ``z0`` (n, m).

    Parameters
    ----------
    step : callable
        ``step(z, *args) -> out`` (k, m + 1): the steps ``[z − J⁻¹r; max|r|]`` of k points,
        their rows of ``args`` beside them.
    z0 : numpy.ndarray
        ``(n, m)`` the starts.
    limit : numpy.ndarray
        :attr:`CompiledTrim.sound`.
    *args : numpy.ndarray
        ``(n, …)`` each: the points' other inputs of ``step`` (condition, parameters …).

    Returns
    -------
    z, residual, converged : numpy.ndarray
        ``(n, m)``, ``(n,)``, ``(n,)``: each point's last iterate, its residual and
        whether it finished (the last iterate judged by :data:`TRIM_TOLERANCE`).
    """
    n = len(z0)
    z = np.array(z0, dtype=float)
    res = np.full(n, np.inf)
    done = np.zeros(n, dtype=bool)
    act = np.arange(n)
    # the active points' arrays, compressed only when the active set shrinks
    zs, rest = z, args
    prev = np.full(n, np.inf)
    for _ in range(NEWTON_MAXIT):
        if act.size == 0:
            break
        out = step(zs, *rest)
        r, znew = out[:, -1], out[:, :-1]
        res[act] = r
        stop = finished(r, prev)
        done[act[stop]] = True
        move = ~stop & sound(znew, r, limit)
        if move.all():
            zs, prev = znew, r
        else:
            act = act[move]
            zs, prev, rest = znew[move], r[move], tuple(a[move] for a in rest)
        z[act] = zs
    if act.size:  # out of iterations: judge the last iterate
        r = step(zs, *rest)[:, -1]
        res[act] = r
        done[act[r <= TRIM_TOLERANCE]] = True
    done &= np.isfinite(z).all(axis=1)
    z[done] = snap(z[done])  # (a change of ~1e-23 leaves the residual as it was)
    return z, res, done
