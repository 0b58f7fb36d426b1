"""Vectorised trim and exact linearization of many flight conditions at once.

The trim residual, its Jacobian in the unknowns and a Newton step are built once
as CasADi expressions; the parts that depend only on the condition and the deck
parameters (atmosphere, dynamic pressure, thrust lapse …) are split off with
``casadi.extract_parametric`` and evaluated once per point, the rest once per
Newton iteration.  Every Function is evaluated for all points of a chunk in one
call (``Function.map`` through zero-copy buffers on numpy arrays).

Newton starts from the default guess of :func:`symflight.trim`; points that do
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
import threading
from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

from ..errors import TrimError
from ..model import Model
from ..trim import RELAXED_BOUNDS, TRIM_TOLERANCE, _distinct, trim

__all__ = ["Mapped", "BatchSolver", "TrimBatch", "limit_reasons"]

#: Newton stops when the scaled residual is below this (the floor is ~1e-16)
_TIGHT = 1e-13
_MAXIT = 30
#: |unknown| beyond this during Newton counts as divergence
_DIVERGED = {"alpha": math.pi / 2, "throttle": 1e3, "elevator": math.pi / 2}
_DEFAULT_GUESS = {"alpha": 0.05, "throttle": 0.5, "elevator": 0.0}  # as symflight.trim


_RAD2DEG = 180.0 / math.pi  # (math.degrees multiplies by this)


def limit_reasons(unknowns: Sequence[str], z: np.ndarray, lo: np.ndarray, hi: np.ndarray
                  ) -> list[str]:
    """:func:`symflight.trim.limit_reason` for rows of ``z``, ``lo``, ``hi`` (n, n_unknowns).

    The violations are found on the arrays; only they are formatted, one by one, with
    the same text (the tests compare both).
    """
    over = z > hi + 1e-9
    viol = over | (z < lo - 1e-9)
    deg = [u != "throttle" for u in unknowns]
    scale = np.where(deg, _RAD2DEG, 1.0)
    ks, js = np.nonzero(viol)
    value = (z[ks, js] * scale[js]).tolist()
    bound = (np.where(over, hi, lo)[ks, js] * scale[js]).tolist()
    heads = [(f"needs {u} ", "°" if d else "",
              ("limit", "limit") if u == "alpha" else ("max", "min"))
             for u, d in zip(unknowns, deg, strict=True)]
    texts = [""] * len(z)
    for k, j, v, b, o in zip(ks.tolist(), js.tolist(), value, bound, over[ks, js].tolist(),
                             strict=True):
        head, unit, words = heads[j]
        need, lim = _distinct(v, b)
        text = f"{head}{need}{unit} ({words[0] if o else words[1]} {lim}{unit})"
        texts[k] = f"{texts[k]}; {text}" if texts[k] else text
    return texts


class Mapped:
    """A CasADi Function evaluated for ``n`` points in one call.

    Arguments and results are C-contiguous ``(n, nnz)`` float arrays (which is the
    column-major ``nnz × n`` layout of ``Function.map``), passed without copies
    through ``Function.buffer``.  The map has a fixed block size (creating a map
    costs time proportional to its size), so ``n`` points take ⌈n/block⌉ calls; the
    last block is padded.  Outputs must be dense.

    With ``native`` the Function runs as compiled C where that is available
    (:func:`symflight.study.native.native`; ``compile_missing``: compile it if it is
    not cached yet), else in CasADi's virtual machine — the same numbers either way.
    Pickling sends the symbolic Function; the receiving process decides again.
    Each thread evaluates through its own buffer, so threads may share a Mapped.
    """

    BLOCK = 256

    def __init__(self, fn: ca.Function, *, native: bool = False,
                 compile_missing: bool = True, compiled: ca.Function | None = None) -> None:
        self.fn = fn
        self._options = {"native": native or compiled is not None,
                         "compile_missing": compile_missing}
        self._in = [fn.nnz_in(i) for i in range(fn.n_in())]
        self._out = [fn.nnz_out(i) for i in range(fn.n_out())]
        self._local = threading.local()  # one buffer per thread (Dask workers run threads)
        if compiled is None and native:
            from .native import native as to_native

            compiled = to_native(fn, compile_missing=compile_missing)
        #: the Function evaluated: compiled C (``compiled``, or looked up), or ``fn`` itself
        self.run = compiled if compiled is not None else fn
        self.native = compiled is not None

    def __getstate__(self) -> dict[str, Any]:
        return {"fn": self.fn, "options": self._options}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(state["fn"], **state.get("options", {}))

    def __call__(self, *args: np.ndarray) -> list[np.ndarray]:
        n = int(args[0].shape[0])
        block = self.BLOCK
        outs = [np.empty((n, k)) for k in self._out]
        if n == 0:
            return outs
        buffer = getattr(self._local, "buffer", None)
        if buffer is None:
            buffer = self._local.buffer = self.run.map(block).buffer()
        buf, trigger = buffer
        ins = []
        for i, a in enumerate(args):
            a = np.ascontiguousarray(a, dtype=float)
            if a.shape != (n, self._in[i]):
                raise ValueError(f"{self.fn.name()} input {i}: expected {(n, self._in[i])}, "
                                 f"found {a.shape}")
            ins.append(a)
        full = n - n % block
        for s in range(0, full, block):
            for i, a in enumerate(ins):
                if self._in[i]:
                    buf.set_arg(i, memoryview(a[s:s + block]))
            for i, o in enumerate(outs):
                if self._out[i]:
                    buf.set_res(i, memoryview(o[s:s + block]))
            trigger()
        if full < n:
            rest = n - full
            pad_in = [np.concatenate([a[full:], np.repeat(a[-1:], block - rest, axis=0)])
                      for a in ins]
            pad_out = [np.empty((block, k)) for k in self._out]
            for i, a in enumerate(pad_in):
                if self._in[i]:
                    buf.set_arg(i, memoryview(a))
            for i, o in enumerate(pad_out):
                if self._out[i]:
                    buf.set_res(i, memoryview(o))
            trigger()
            for o, po in zip(outs, pad_out, strict=True):
                o[full:] = po[:rest]
        return outs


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
        available (:mod:`symflight.study.native`); the numbers are the same.
    compile_missing : bool
        With ``native``: compile what is not cached yet (else use only the cache).
    """

    def __init__(self, model: Model, states: Sequence[str], inputs: Sequence[str], *,
                 native: bool = False, compile_missing: bool = True) -> None:
        module = model.module
        self.model = model
        self.unknowns = tuple(module.TRIM_UNKNOWNS)
        self.condition_names = tuple(module.CONDITION)
        self.states = tuple(states)
        self.inputs = tuple(inputs)
        nz, nc, n_p = len(self.unknowns), len(self.condition_names), len(model.param_names)
        z = ca.SX.sym("z", nz)
        c = ca.SX.sym("c", nc)
        p = ca.SX.sym("p", n_p)
        x, u = self._assemble(z, c)
        r = model.residual(x, u, p)
        J = ca.jacobian(r, z)
        out = ca.vertcat(z - ca.solve(J, r), ca.mmax(ca.fabs(r)))
        # exact A, B (the model's own Jacobian Function, composed) and the outputs, at the
        # trim: the same expressions in (z, c, p)
        A, B = model.jacobians(x, u, p)
        si = [model.state_names.index(s) for s in self.states]
        ui = [model.control_names.index(s) for s in self.inputs]
        y = model.outputs(x, u, p)
        lin = ca.vertcat(ca.vec(A[si, si].T), ca.vec(B[si, ui].T), y)
        self._sizes = (len(si) ** 2, len(si) * len(ui), y.numel())
        # the equations of motion's own starting point (as symflight.trim uses), if any
        guess_fn = model.compiled.trim_guess
        guess = guess_fn(c, p) if guess_fn is not None else ca.SX(0, 1)
        self._has_guess = guess_fn is not None
        # what depends only on the condition and the parameters (the atmosphere, dynamic
        # pressure, thrust lapse …) is split off, once for the Newton step and once for
        # A, B, y, and evaluated once per point by one Function with the starting guess
        # (common subexpressions shared)
        cp = ca.vertcat(c, p)
        e, syms, pexprs = ca.extract_parametric(out, cp)
        e_lin, syms_lin, pexprs_lin = ca.extract_parametric(lin, cp)
        w, pw = self._stack(syms, pexprs)
        w_lin, pw_lin = self._stack(syms_lin, pexprs_lin)
        self._nw = (pw.numel(), pw_lin.numel())  # the step's and A/B/y's parts of w
        fns = [
            ca.Function("trim_param", [c, p], [ca.vertcat(*ca.cse(
                [ca.densify(pw), ca.densify(pw_lin), ca.densify(guess)]))]),
            ca.Function("trim_step", [z, c, p, w], [ca.cse(ca.densify(e))]),
            ca.Function("linear", [z, c, p, w_lin], [ca.cse(ca.densify(e_lin))]),
        ]
        compiled: list[Any] = [None] * len(fns)
        if native:  # the three in one library: one compiler run
            from .native import native_all

            compiled = native_all(fns, compile_missing=compile_missing) or compiled
        self._param, self._step, self._linear = (
            Mapped(fn, compiled=cfn, compile_missing=compile_missing)
            for fn, cfn in zip(fns, compiled, strict=True))
        #: "native code" (compiled C, :mod:`symflight.study.native`), "CasADi VM", or
        #: "partly native code"
        parts = [self._param.native, self._step.native, self._linear.native]
        self.native = all(parts)
        self.evaluation = ("native code" if self.native else
                           "partly native code" if any(parts) else "CasADi VM")
        # bounds of the unknowns, by parameter index (as symflight.trim reads them)
        self._bounds = []
        for name in self.unknowns:
            base = f"controls.{name}" if name in model.control_names else f"limits.{name}"
            self._bounds.append((model.param_names.index(base + ".min"),
                                 model.param_names.index(base + ".max")))
        self._diverged = np.array([_DIVERGED.get(n, 1e6) for n in self.unknowns])
        self._guess = np.array([_DEFAULT_GUESS.get(n, 0.0) for n in self.unknowns])

    @staticmethod
    def _stack(syms: list[Any], exprs: list[Any]) -> tuple[Any, Any]:
        if syms:
            return ca.vertcat(*syms), ca.vertcat(*exprs)
        return ca.SX.sym("w", 0), ca.SX(0, 1)  # pragma: no cover - (the atmosphere is one)

    def parametric(self, cond: np.ndarray, params: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Per-point values of the parametric parts: (Newton step's, A/B/y's, guess)."""
        out = self._param(cond, params)[0]
        nw, nl = self._nw
        guess = out[:, nw + nl:] if self._has_guess else None
        return out[:, :nw], out[:, nw:nw + nl], guess

    # ------------------------------------------------------------------ helpers
    def _assemble(self, z: Any, c: Any) -> tuple[Any, Any]:
        model = self.model

        def pick(name: str) -> Any:
            if name in self.unknowns:
                return z[self.unknowns.index(name)]
            if name in self.condition_names:
                return c[self.condition_names.index(name)]
            return 0.0

        return (ca.vertcat(*[pick(n) for n in model.state_names]),
                ca.vertcat(*[pick(n) for n in model.control_names]))

    def point_vectors(self, z: np.ndarray, cond: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Full state and control vectors (n, n_x), (n, n_u) of trimmed points."""
        model = self.model
        n = len(z)
        x = np.zeros((n, len(model.state_names)))
        u = np.zeros((n, len(model.control_names)))
        for target, names in ((x, model.state_names), (u, model.control_names)):
            for j, name in enumerate(names):
                if name in self.unknowns:
                    target[:, j] = z[:, self.unknowns.index(name)]
                elif name in self.condition_names:
                    target[:, j] = cond[:, self.condition_names.index(name)]
        return x, u

    def bounds(self, params: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lo = np.stack([params[:, i] for i, _ in self._bounds], axis=1)
        hi = np.stack([params[:, j] for _, j in self._bounds], axis=1)
        return lo, hi

    # ------------------------------------------------------------------ Newton
    def newton(self, z0: np.ndarray, cond: np.ndarray, params: np.ndarray, w: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vectorised Newton from ``z0``; returns (z, residual, converged)."""
        n = len(z0)
        z = np.array(z0, dtype=float)
        res = np.full(n, np.inf)
        done = np.zeros(n, dtype=bool)
        act = np.arange(n)
        # the active points' arrays, compressed only when the active set shrinks
        zs, cs, ps, ws = z, cond, params, w
        prev = np.full(n, np.inf)
        for _ in range(_MAXIT):
            if act.size == 0:
                break
            out = self._step(zs, cs, ps, ws)[0]
            r, znew = out[:, -1], out[:, :-1]
            res[act] = r
            finished = (r <= _TIGHT) | ((r >= 0.5 * prev) & (r <= TRIM_TOLERANCE))
            bad = ~(np.isfinite(znew).all(axis=1) & np.isfinite(r)) | (
                np.abs(znew) > self._diverged).any(axis=1)
            done[act[finished]] = True
            move = ~finished & ~bad
            if move.all():
                zs, prev = znew, r
            else:
                act = act[move]
                zs, cs, ps, ws, prev = znew[move], cs[move], ps[move], ws[move], r[move]
            z[act] = zs
        if act.size:  # out of iterations: judge the last iterate
            r = self._step(zs, cs, ps, ws)[0][:, -1]
            res[act] = r
            done[act[r <= TRIM_TOLERANCE]] = True
        done &= np.isfinite(z).all(axis=1)
        return z, res, done

    def trim(self, cond: np.ndarray, params: np.ndarray, *, grid_index: np.ndarray | None = None,
             strides: Sequence[int] = (), shape: Sequence[int] = (),
             index: np.ndarray | None = None, neighbours: bool = True,
             fallback: bool = True) -> TrimBatch:
        """Trim ``n`` points: vectorised Newton, continuation, then IPOPT.

        Parameters
        ----------
        cond : (n, n_condition) array
            The flight conditions (SI) in ``CONDITION`` order.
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
        lo, hi = self.bounds(params)

        def inside(zz: np.ndarray, rows: np.ndarray) -> np.ndarray:
            return ((zz >= lo[rows] - 1e-9) & (zz <= hi[rows] + 1e-9)).all(axis=1)

        ok = conv & inside(z, np.arange(n))
        # continuation: restart failed points from trimmed neighbours along the grid
        if neighbours and grid_index is not None and index is not None and len(strides):
            start = int(index[0]) if n else 0
            for _ in range(8):
                todo = np.flatnonzero(~conv)
                if todo.size == 0:
                    break
                seed = np.full((todo.size, z.shape[1]), np.nan)
                for a, (stride, size) in enumerate(zip(strides, shape, strict=True)):
                    for step in (-1, 1):
                        g = grid_index[todo, a] + step
                        row = index[todo] + step * stride - start
                        valid = (g >= 0) & (g < size) & (row >= 0) & (row < n)
                        valid[valid] &= ok[row[valid]]
                        take = valid & np.isnan(seed[:, 0])
                        seed[take] = z[row[take]]
                has = ~np.isnan(seed[:, 0])
                if not has.any():
                    break
                rows = todo[has]
                z2, r2, c2 = self.newton(seed[has], cond[rows], params[rows], w[rows])
                if not c2.any():
                    break
                got = rows[c2]
                z[got], res[got], conv[got] = z2[c2], r2[c2], True
                ok[got] = inside(z2[c2], got)
        # then from the nearest trimmed point of the chunk (cases, samples)
        todo = np.flatnonzero(~conv)
        if neighbours and todo.size and ok.any():
            seeds_from = np.flatnonzero(ok)
            feats = np.concatenate([cond, params], axis=1)
            scale = np.ptp(feats, axis=0)
            scale[scale == 0] = 1.0
            f_ok = feats[seeds_from] / scale
            for block in np.array_split(todo, max(1, todo.size // 256)):
                d = ((feats[block][:, None, :] / scale - f_ok[None, :, :]) ** 2).sum(-1)
                nearest = seeds_from[np.argmin(d, axis=1)]
                z2, r2, c2 = self.newton(z[nearest], cond[block], params[block], w[block])
                got = block[c2]
                z[got], res[got], conv[got] = z2[c2], r2[c2], True
                ok[got] = inside(z2[c2], got)
        method = np.full(n, "newton", dtype=object)
        reason = np.full(n, "", dtype=object)
        needs = np.full_like(z, np.nan)
        # limits: a converged Newton solution outside them is the unconstrained trim
        rlo = np.array([RELAXED_BOUNDS.get(u, (-1e3, 1e3))[0] for u in self.unknowns])
        rhi = np.array([RELAXED_BOUNDS.get(u, (-1e3, 1e3))[1] for u in self.unknowns])
        explained = np.zeros(n, dtype=bool)
        cand = np.flatnonzero(conv & ~ok)
        if cand.size:
            zc = z[cand]
            relaxed = ((zc >= np.minimum(rlo, lo[cand])) & (zc <= np.maximum(rhi, hi[cand]))
                       ).all(axis=1)
            rows = cand[relaxed]
            texts = limit_reasons(self.unknowns, z[rows], lo[rows], hi[rows])
            has = np.array([bool(t) for t in texts], dtype=bool)
            if has.any():
                got = rows[has]
                reason[got] = [t for t in texts if t]
                needs[got] = z[got]
                explained[got] = True
        # the rest: the single-point IPOPT trim (whose TrimError says why)
        for k in np.flatnonzero(~ok & ~explained):
            if not fallback:
                reason[k] = "Newton did not converge"
                continue
            method[k] = "ipopt"
            guess = None
            if ok.any():
                near = np.flatnonzero(ok)
                guess = dict(zip(self.unknowns, z[near[np.argmin(np.abs(near - k))]], strict=True))
            zk, rk, text, nk = self.single(cond[k], params[k], guess)
            if text is None:
                z[k], res[k], ok[k] = zk, rk, True
            else:
                reason[k] = text
                if nk is not None:
                    needs[k] = nk
        z[~ok] = np.nan
        res = np.where(ok, res, np.where(np.isfinite(res), res, np.nan))
        return TrimBatch(z=z, ok=ok, residual=res, method=method, reason=reason, needs=needs,
                         w_linear=w_lin)

    def single(self, cond: np.ndarray, params: np.ndarray, guess: dict[str, float] | None
               ) -> tuple[np.ndarray | None, float, str | None, np.ndarray | None]:
        """One point through :func:`symflight.trim` (IPOPT): (z, residual, reason, needs)."""
        model = dataclasses.replace(self.model, param_values=np.array(params, dtype=float))
        condition = dict(zip(self.condition_names, map(float, cond), strict=True))
        try:
            op = trim(model, condition, initial=guess)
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
    def linear(self, z: np.ndarray, cond: np.ndarray, params: np.ndarray,
               w_linear: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Exact A (n, ns, ns), B (n, ns, ni), outputs y (n, ny) and x, u at trimmed points.

        ``w_linear`` (from :attr:`TrimBatch.w_linear`, the same rows) saves evaluating
        the parametric parts again.
        """
        x, u = self.point_vectors(z, cond)
        if w_linear is None:
            w_linear = self.parametric(cond, params)[1]
        out = self._linear(z, cond, params, w_linear)[0]
        na, nb, _ = self._sizes
        ns, ni = len(self.states), len(self.inputs)
        return (out[:, :na].reshape(-1, ns, ns), out[:, na:na + nb].reshape(-1, ns, ni),
                out[:, na + nb:], x, u)
