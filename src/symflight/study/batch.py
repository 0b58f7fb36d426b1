"""Vectorised trim and exact linearization of many flight conditions at once.

The trim residual, its Jacobian in the unknowns and a Newton step are built once
as CasADi expressions; the parts that depend only on the condition and the deck
parameters (atmosphere, dynamic pressure, thrust lapse …) are split off with
``casadi.extract_parametric`` and evaluated once per point, the rest once per
Newton iteration.  Every Function is evaluated for all points of a chunk in one
call (``Function.map`` through zero-copy buffers on numpy arrays).

The trim is the model's trim specification (:class:`~symflight.physics.model.CompiledTrim`,
the same one :func:`symflight.trim` solves with IPOPT).  Newton starts from its own
estimate (or the unknowns' default guesses); points that do
not converge are restarted from converged neighbours along the grid
(continuation), then from the nearest converged point of the chunk, and last by
the single-point IPOPT :func:`symflight.trim` — whose :class:`TrimError` reason is
what a failed point records.  A Newton solution outside the deck's limits is
reported with the same one-line reason ``trim`` gives (``needs throttle 1.28
(max 1)``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

from symflight.analysis.native import Mapped, native_all
from symflight.analysis.newton import inside, solve_batch
from symflight.analysis.trim import limit_reasons, relaxed_bounds, trim
from symflight.errors import TrimError
from symflight.physics.model import Model

__all__ = ["BatchSolver", "TrimBatch"]


@dataclasses.dataclass
class TrimBatch:
    """Trim results of ``n`` points (unknowns in ``TRIM_UNKNOWNS`` order)."""

    z: np.ndarray  # (n, n_unknowns), NaN where failed
    ok: np.ndarray  # (n,) bool: trimmed inside the limits
    residual: np.ndarray  # (n,)
    method: np.ndarray  # (n,) object: "newton" / "ipopt"
    reason: np.ndarray  # (n,) object: "" or TrimError's reason
    needs: np.ndarray  # (n, n_unknowns): the unconstrained solution where one exists
    #: (n, k) the parametric part of A, B and the outputs (for :meth:`BatchSolver.linear`)
    w_linear: np.ndarray | None = None


@dataclasses.dataclass
class _State:
    """The trim of a chunk while it is being solved (arrays over its points)."""

    z: np.ndarray
    res: np.ndarray
    conv: np.ndarray  # Newton converged
    ok: np.ndarray  # converged inside the limits
    lo: np.ndarray
    hi: np.ndarray

    def inside(self, z: np.ndarray, rows: np.ndarray) -> np.ndarray:
        return inside(z, self.lo[rows], self.hi[rows])

    def take(self, rows: np.ndarray, z: np.ndarray, res: np.ndarray) -> None:
        """Points ``rows`` converged to ``z`` by a restart."""
        self.z[rows], self.res[rows], self.conv[rows] = z, res, True
        self.ok[rows] = self.inside(z, rows)


class BatchSolver:
    """The vectorised trim and linearization of one model structure.

    Parameters
    ----------
    model : Model
        Its compiled Functions are used symbolically; its parameter *values* are not
        (every point brings its own parameter vector).
    states, inputs : sequence of str
        Rows/columns of the A and B returned by :meth:`linear`.
    native : bool
        Run the Functions as compiled C where a compiler (or a cached library) is
        available (:mod:`symflight.analysis.native`); the numbers are the same.
    compile_missing : bool
        With ``native``: compile what is not cached yet (else use only the cache).
    """

    def __init__(
        self,
        model: Model,
        states: Sequence[str],
        inputs: Sequence[str],
        *,
        native: bool = False,
        compile_missing: bool = True,
        trim_spec: str | None = None,
    ) -> None:
        self.model = model
        self.problem = problem = model.trim_problem(trim_spec)
        self.unknowns = problem.unknowns
        self.condition_names = problem.condition_names
        self.states = tuple(states)
        self.inputs = tuple(inputs)
        fns = self._functions(problem)
        compiled: list[Any] = [None] * len(fns)
        if native:  # the three in one library: one compiler run
            compiled = native_all(fns, compile_missing=compile_missing) or compiled
        self._param, self._step, self._linear = (
            Mapped(fn, compiled=cfn, compile_missing=compile_missing)
            for fn, cfn in zip(fns, compiled, strict=True)
        )
        #: "native code" (compiled C, :mod:`symflight.analysis.native`), "CasADi VM", or
        #: "partly native code"
        parts = [self._param.native, self._step.native, self._linear.native]
        self.native = all(parts)
        self.evaluation = (
            "native code" if self.native else "partly native code" if any(parts) else "CasADi VM"
        )
        # bounds of the unknowns, by parameter index (as symflight.trim reads them), or
        # the unknown's fixed limits (a 6-DOF trim's bank and pitch angles, a turn rate)
        spec = model.spec
        self._bounds = [
            k.limits or tuple(model.param_names.index(p) for p in spec.bounds_paths(k.name))
            for k in problem.spec.unknowns
        ]
        self._fixed = [k.limits is not None for k in problem.spec.unknowns]
        self._guess = np.array([k.guess for k in problem.spec.unknowns])

    def _functions(self, problem: Any) -> list[ca.Function]:
        """The parametric part, the Newton step and A/B/outputs as CasADi Functions.

        What depends only on the condition and the parameters (the atmosphere, dynamic
        pressure, thrust lapse …) is split off, once for the Newton step and once for
        A, B, y, and evaluated once per point by one Function with the starting guess
        (common subexpressions shared).
        """
        model = self.model
        z, c, p, x, u = problem.z, problem.c, problem.p, problem.x, problem.u
        out = problem.step  # the Newton step of symflight.trim, on a whole chunk
        # exact A, B (the model's own Jacobian Function, composed) and the outputs, at the
        # trim: the same expressions in (z, c, p)
        A, B = model.jacobians(x, u, p)
        si = [model.state_names.index(s) for s in self.states]
        ui = [model.control_names.index(s) for s in self.inputs]
        y = model.outputs(x, u, p)
        # with the full x and u of the trim's assembly, so one call gives everything
        lin = ca.vertcat(ca.vec(A[si, si].T), ca.vec(B[si, ui].T), y, x, u)
        self._sizes = (len(si) ** 2, len(si) * len(ui), y.numel(), x.numel())
        guess = problem.guess(c, p) if problem.guess is not None else ca.SX(0, 1)
        self._has_guess = problem.guess is not None
        cp = ca.vertcat(c, p)
        e, syms, pexprs = ca.extract_parametric(out, cp)
        e_lin, syms_lin, pexprs_lin = ca.extract_parametric(lin, cp)
        w, pw = self._stack(syms, pexprs)
        w_lin, pw_lin = self._stack(syms_lin, pexprs_lin)
        self._nw = (pw.numel(), pw_lin.numel())  # the step's and A/B/y's parts of w
        return [
            ca.Function(
                "trim_param",
                [c, p],
                [ca.vertcat(*ca.cse([ca.densify(pw), ca.densify(pw_lin), ca.densify(guess)]))],
            ),
            ca.Function("trim_step", [z, c, p, w], [ca.cse(ca.densify(e))]),
            ca.Function("linear", [z, c, p, w_lin], [ca.cse(ca.densify(e_lin))]),
        ]

    @staticmethod
    def _stack(syms: list[Any], exprs: list[Any]) -> tuple[Any, Any]:
        if syms:
            return ca.vertcat(*syms), ca.vertcat(*exprs)
        return ca.SX.sym("w", 0), ca.SX(0, 1)  # pragma: no cover - (the atmosphere is one)

    def parametric(
        self, cond: np.ndarray, params: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Per-point values of the parametric parts: (Newton step's, A/B/y's, guess)."""
        out = self._param(cond, params)[0]
        nw, nl = self._nw
        guess = out[:, nw + nl :] if self._has_guess else None
        return out[:, :nw], out[:, nw : nw + nl], guess

    # ------------------------------------------------------------------ helpers
    def bounds(self, params: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = params.shape[0]

        def side(e: int) -> np.ndarray:
            return np.stack(
                [
                    np.full(n, b[e]) if fixed else params[:, b[e]]
                    for b, fixed in zip(self._bounds, self._fixed, strict=True)
                ],
                axis=1,
            )

        return side(0), side(1)

    # ------------------------------------------------------------------ Newton
    def newton(
        self, z0: np.ndarray, cond: np.ndarray, params: np.ndarray, w: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vectorised Newton from ``z0`` (:func:`symflight.analysis.newton.solve_batch`);
        returns (z, residual, converged)."""
        return solve_batch(self._newton_step, z0, self.problem.sound, cond, params, w)

    def _newton_step(self, z: np.ndarray, *args: np.ndarray) -> np.ndarray:
        return self._step(z, *args)[0]

    def trim(
        self,
        cond: np.ndarray,
        params: np.ndarray,
        *,
        grid_index: np.ndarray | None = None,
        strides: Sequence[int] = (),
        shape: Sequence[int] = (),
        index: np.ndarray | None = None,
        neighbours: bool = True,
        fallback: bool = True,
    ) -> TrimBatch:
        """Trim ``n`` points: vectorised Newton, continuation, then IPOPT.

        Parameters
        ----------
        cond : (n, n_condition) array
            The flight conditions (SI) in the trim's ``given`` order.
        params : (n, n_params) array
            Each point's deck parameters.
        grid_index, strides, shape, index : optional
            The points' grid indices, the flat-index stride and length of each grid
            axis, and the points' flat indices (for continuation from neighbours).
        """
        n = len(cond)
        w, w_lin, g = self.parametric(cond, params)
        z0 = np.repeat(self._guess[None, :], n, axis=0)
        if g is not None:
            finite = np.isfinite(g).all(axis=1)
            z0[finite] = g[finite]
        z, res, conv = self.newton(z0, cond, params, w)
        st = _State(z, res, conv, np.zeros(n, dtype=bool), *self.bounds(params))
        st.ok = conv & st.inside(z, np.arange(n))
        if neighbours and grid_index is not None and index is not None and len(strides):
            self._continue_grid(st, cond, params, w, grid_index, strides, shape, index)
        if neighbours:
            self._continue_nearest(st, cond, params, w)
        method = np.full(n, "newton", dtype=object)
        reason = np.full(n, "", dtype=object)
        needs = np.full_like(st.z, np.nan)
        explained = self._explain_limits(st, reason, needs)
        for k in np.flatnonzero(~st.ok & ~explained):
            if not fallback:
                reason[k] = "Newton did not converge"
                continue
            method[k] = "ipopt"
            self._ipopt(st, k, cond, params, reason, needs)
        st.z[~st.ok] = np.nan
        res = np.where(st.ok, st.res, np.where(np.isfinite(st.res), st.res, np.nan))
        return TrimBatch(
            z=st.z,
            ok=st.ok,
            residual=res,
            method=method,
            reason=reason,
            needs=needs,
            w_linear=w_lin,
        )

    def _continue_grid(
        self, st: _State, cond, params, w, grid_index, strides, shape, index
    ) -> None:
        """Restart failed points from trimmed neighbours along the grid (continuation)."""
        n = len(cond)
        start = int(index[0]) if n else 0
        for _ in range(8):
            todo = np.flatnonzero(~st.conv)
            if todo.size == 0:
                break
            seed = np.full((todo.size, st.z.shape[1]), np.nan)
            for a, (stride, size) in enumerate(zip(strides, shape, strict=True)):
                for step in (-1, 1):
                    g = grid_index[todo, a] + step
                    row = index[todo] + step * stride - start
                    valid = (g >= 0) & (g < size) & (row >= 0) & (row < n)
                    valid[valid] &= st.ok[row[valid]]
                    take = valid & np.isnan(seed[:, 0])
                    seed[take] = st.z[row[take]]
            has = ~np.isnan(seed[:, 0])
            if not has.any():
                break
            rows = todo[has]
            z2, r2, c2 = self.newton(seed[has], cond[rows], params[rows], w[rows])
            if not c2.any():
                break
            st.take(rows[c2], z2[c2], r2[c2])

    def _continue_nearest(self, st: _State, cond, params, w) -> None:
        """Restart failed points from the nearest trimmed point of the chunk (cases, samples)."""
        todo = np.flatnonzero(~st.conv)
        if not (todo.size and st.ok.any()):
            return
        seeds_from = np.flatnonzero(st.ok)
        feats = np.concatenate([cond, params], axis=1)
        scale = np.ptp(feats, axis=0)
        scale[scale == 0] = 1.0
        f_ok = feats[seeds_from] / scale
        for block in np.array_split(todo, max(1, todo.size // 256)):
            d = ((feats[block][:, None, :] / scale - f_ok[None, :, :]) ** 2).sum(-1)
            nearest = seeds_from[np.argmin(d, axis=1)]
            z2, r2, c2 = self.newton(st.z[nearest], cond[block], params[block], w[block])
            st.take(block[c2], z2[c2], r2[c2])

    def _explain_limits(self, st: _State, reason: np.ndarray, needs: np.ndarray) -> np.ndarray:
        """A converged Newton solution outside the limits is the unconstrained trim: say so."""
        explained = np.zeros(len(st.z), dtype=bool)
        cand = np.flatnonzero(st.conv & ~st.ok)
        if not cand.size:
            return explained
        spec = self.problem.spec
        zc = st.z[cand]
        rlo, rhi = relaxed_bounds(spec, st.lo[cand], st.hi[cand])
        rows = cand[((zc >= rlo) & (zc <= rhi)).all(axis=1)]
        texts = limit_reasons(self.model.spec, spec, st.z[rows], st.lo[rows], st.hi[rows])
        has = np.array([bool(t) for t in texts], dtype=bool)
        if has.any():
            got = rows[has]
            reason[got] = [t for t in texts if t]
            needs[got] = st.z[got]
            explained[got] = True
        return explained

    def _ipopt(self, st: _State, k: int, cond, params, reason, needs) -> None:
        """Point ``k`` by the single-point IPOPT trim, from the nearest trimmed point."""
        guess = None
        if st.ok.any():
            near = np.flatnonzero(st.ok)
            guess = dict(zip(self.unknowns, st.z[near[np.argmin(np.abs(near - k))]], strict=True))
        zk, rk, text, nk = self.single(cond[k], params[k], guess)
        if text is None:
            st.z[k], st.res[k], st.ok[k] = zk, rk, True
        else:
            reason[k] = text
            if nk is not None:
                needs[k] = nk

    def single(
        self, cond: np.ndarray, params: np.ndarray, guess: dict[str, float] | None
    ) -> tuple[np.ndarray | None, float, str | None, np.ndarray | None]:
        """One point through :func:`symflight.trim` (IPOPT): (z, residual, reason, needs)."""
        model = dataclasses.replace(self.model, param_values=np.array(params, dtype=float))
        condition = dict(zip(self.condition_names, map(float, cond), strict=True))
        try:
            op = trim(model, condition, initial=guess, spec=self.problem.spec.name)
        except TrimError as exc:
            needs = None
            if exc.needs:
                needs = np.array([exc.needs.get(u, np.nan) for u in self.unknowns])
            return None, math.nan, exc.reason, needs
        except Exception as exc:  # noqa: BLE001 - a crash of one point never stops the study
            return None, math.nan, f"error: {type(exc).__name__}: {exc}", None
        values = {**op.states, **op.controls}
        return np.array([values[u] for u in self.unknowns]), op.residual, None, None

    # ------------------------------------------------------------------ A, B, y
    def linear(
        self,
        z: np.ndarray,
        cond: np.ndarray,
        params: np.ndarray,
        w_linear: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Exact A (n, ns, ns), B (n, ns, ni), outputs y (n, ny) and x, u at trimmed points.

        ``w_linear`` (from :attr:`TrimBatch.w_linear`, the same rows) saves evaluating
        the parametric parts again.
        """
        if w_linear is None:
            w_linear = self.parametric(cond, params)[1]
        out = self._linear(z, cond, params, w_linear)[0]
        na, nb, ny, nx = self._sizes
        ns, ni = len(self.states), len(self.inputs)
        k = na + nb + ny
        return (
            out[:, :na].reshape(-1, ns, ns),
            out[:, na : na + nb].reshape(-1, ns, ni),
            out[:, na + nb : k],
            out[:, k : k + nx],
            out[:, k + nx :],
        )
