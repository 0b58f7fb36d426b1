"""One chunk of a study: points in, table columns out (no files, no processes).

:func:`compute_points` is the whole in-process computation — vectorised trim, exact
A and B, batched modes, approximations and Levels — for points ``start … stop-1``
of a :class:`~symflight.study.schema.Plan`.  The result is ``{column: array}``
with exactly the columns of :func:`~symflight.study.columns.column_units`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..approximations import phugoid_terms, short_period_terms
from ..model import Model, build_model
from .batch import BatchSolver
from .columns import column_units, families_for
from .eigen import batch_modes
from .levels import levels
from .schema import Plan

__all__ = ["Context", "context", "compute_points", "STATUS_OK", "STATUS_FAILED",
           "NATIVE_FROM"]

STATUS_OK = "ok"
STATUS_FAILED = "failed"


@dataclass(frozen=True, eq=False)
class Context:
    """What a process needs to compute chunks of one plan (built once per process)."""

    plan: Plan
    model: Model
    solver: BatchSolver
    families: dict[str, tuple[tuple[str, ...], int]]
    units: dict[str, str]
    strides: tuple[int, ...]


_CONTEXTS: dict[str, Context] = {}


def context(plan: Plan) -> Context:
    """The (cached) context of a plan in this process: model, solver, columns."""
    key = plan.fingerprint()
    found = _CONTEXTS.get(key)
    if found is None:
        if len(_CONTEXTS) > 4:
            _CONTEXTS.clear()
        model = build_model(plan.deck)
        solver = _solver(model, plan.states, plan.inputs, plan.n_points >= NATIVE_FROM)
        shape = plan.grid_shape
        strides = tuple(int(np.prod(shape[a + 1:], dtype=np.int64)) for a in range(len(shape)))
        found = _CONTEXTS[key] = Context(
            plan=plan,
            model=model,
            solver=solver,
            families=families_for(plan.deck.spec.model, plan.states),
            units=column_units(plan, model.output_names),
            strides=strides,
        )
    return found


#: studies of at least this many points compile their Functions to native code (about
#: 0.25 s once per model structure, then cached on disk); smaller ones use a cached
#: library if there is one, else CasADi's virtual machine
NATIVE_FROM = 5000

_SOLVERS: dict[tuple[int, tuple[str, ...], tuple[str, ...], bool], tuple[Any, BatchSolver]] = {}


def _solver(model: Model, states: tuple[str, ...], inputs: tuple[str, ...],
            compile_missing: bool) -> BatchSolver:
    """One solver per compiled model structure and state/input selection, per process."""
    key = (id(model.compiled), tuple(states), tuple(inputs), compile_missing)
    found = _SOLVERS.get(key)
    if found is None or found[0] is not model.compiled:
        if len(_SOLVERS) > 8:
            _SOLVERS.clear()
        found = _SOLVERS[key] = (model.compiled, BatchSolver(
            model, states, inputs, native=True, compile_missing=compile_missing))
    return found[1]


def compute_points(ctx: Context, start: int, stop: int, *, fallback: bool = True
                   ) -> dict[str, np.ndarray]:
    """Compute points ``start … stop-1`` of the context's plan; a point never raises.

    If the vectorised path fails for the chunk as a whole (it should not), the
    points are computed one by one so that one bad point cannot lose the others.
    """
    try:
        return _compute(ctx, start, stop, fallback=fallback)
    except Exception:  # noqa: BLE001
        if stop - start == 1:
            raise
    parts = []
    for k in range(start, stop):
        try:
            parts.append(_compute(ctx, k, k + 1, fallback=fallback))
        except Exception as exc:  # noqa: BLE001
            parts.append(_crashed(ctx, k, exc))
    return {name: np.concatenate([p[name] for p in parts]) for name in ctx.units}


def _crashed(ctx: Context, k: int, exc: Exception) -> dict[str, np.ndarray]:
    cols = _compute(ctx, k, k + 1, fallback=False, skip=True)
    cols["status"][:] = STATUS_FAILED
    cols["reason"][:] = f"error: {type(exc).__name__}: {exc}"
    return cols


def _compute(ctx: Context, start: int, stop: int, *, fallback: bool, skip: bool = False
             ) -> dict[str, np.ndarray]:
    plan, model, solver = ctx.plan, ctx.model, ctx.solver
    module = model.module
    pts = plan.points(start, stop, model.param_names, model.param_values)
    cond, params = pts["condition"], pts["params"]
    n = stop - start
    units = ctx.units
    cols: dict[str, np.ndarray] = {}
    cols["point"] = pts["index"]
    for j, name in enumerate(plan.condition_names):
        cols[name] = cond[:, j]
    for name in plan.param_inputs:
        cols[name] = params[:, model.param_names.index(name)]
    if plan.cases:
        cols["case"] = (np.array(plan.case_names, dtype=object)[pts["case"]]
                        if plan.case_names else pts["case"].astype(np.int64))
    if plan.sample_names:
        cols["sample"] = pts["sample"].astype(np.int64)
    if skip:
        tb = None
        ok = np.zeros(n, dtype=bool)
    else:
        tb = solver.trim(cond, params, grid_index=pts["grid_index"], strides=ctx.strides,
                         shape=plan.grid_shape, index=pts["index"], fallback=fallback)
        ok = tb.ok
    cols["status"] = np.where(ok, STATUS_OK, STATUS_FAILED).astype(object)
    cols["reason"] = tb.reason if tb is not None else np.full(n, "", dtype=object)
    cols["method"] = tb.method if tb is not None else np.full(n, "", dtype=object)
    cols["residual"] = tb.residual if tb is not None else np.full(n, np.nan)
    unknowns = module.TRIM_UNKNOWNS
    for j, name in enumerate(unknowns):
        cols[name] = tb.z[:, j] if tb is not None else np.full(n, np.nan)
    for j, name in enumerate(unknowns):
        cols[f"needs.{name}"] = tb.needs[:, j] if tb is not None else np.full(n, np.nan)

    # everything else only for trimmed points, scattered back into NaN-filled columns
    rows = np.flatnonzero(ok)
    sub = {}
    if rows.size:
        w_lin = tb.w_linear[rows] if tb.w_linear is not None else None
        sub = _trimmed(ctx, tb.z[rows], cond[rows], params[rows], w_lin)
    for name in units:
        if name in cols:
            continue
        kind = _kind(units[name], name)
        full = np.full(n, 0 if kind == "level" else (False if kind == "bool" else np.nan),
                       dtype=np.int64 if kind == "level" else (bool if kind == "bool" else float))
        if name in sub:
            full[rows] = sub[name]
        cols[name] = full
    return cols


def _kind(unit: str, name: str) -> str:
    if unit == "Level":
        return "level"
    if name.endswith((".stable", ".oscillatory")):
        return "bool"
    return "float"


def _trimmed(ctx: Context, z: np.ndarray, cond: np.ndarray, params: np.ndarray,
             w_linear: np.ndarray | None = None) -> dict[str, np.ndarray]:
    plan, model, solver = ctx.plan, ctx.model, ctx.solver
    A, B, y, x, u = solver.linear(z, cond, params, w_linear)
    out: dict[str, np.ndarray] = {}
    ynames = model.output_names
    Y = {name: y[:, j] for j, name in enumerate(ynames)}
    if "trim" in plan.outputs:
        out.update(Y)
    if "linear" in plan.outputs:
        for i, r in enumerate(plan.states):
            for j, c in enumerate(plan.states):
                out[f"A.{r}.{c}"] = A[:, i, j]
            for j, c in enumerate(plan.inputs):
                out[f"B.{r}.{c}"] = B[:, i, j]
    need_modes = "modes" in plan.outputs or "flying_qualities" in plan.outputs
    m = batch_modes(A, plan.states, ctx.families) if need_modes else {}
    if "modes" in plan.outputs:
        eig = m["eigenvalues"]
        for k in range(eig.shape[1]):
            out[f"eig{k + 1}.re"] = eig[:, k].real
            out[f"eig{k + 1}.im"] = eig[:, k].imag
        for fam, (_, cap) in ctx.families.items():
            e1, e2 = m[f"{fam}.e1"], m[f"{fam}.e2"]
            if cap == 1:
                out[f"{fam}.eigenvalue"] = e1.real
            else:
                out[f"{fam}.re1"], out[f"{fam}.im1"] = e1.real, e1.imag
                out[f"{fam}.re2"], out[f"{fam}.im2"] = e2.real, e2.imag
            for fig in ("wn", "zeta", "period", "settling_time", "time_to_half",
                        "time_to_double", "stable", "oscillatory"):
                out[f"{fam}.{fig}"] = m[f"{fam}.{fig}"]
        out["modes.unlabelled"] = m["unlabelled"].astype(float)
    p = {name: params[:, j] for j, name in enumerate(model.param_names)}
    if "approximations" in plan.outputs:
        sp = short_period_terms(
            V=x[:, model.state_names.index("V")], rho=Y["rho"], T=Y["T"], m=p["mass.m"],
            Iyy=p["mass.Iyy"], S=p["geometry.S"], c=p["geometry.c"],
            rate_scale=Y["rate_scale"], CL_alpha=p["aero.CL.alpha"], CL_q=p["aero.CL.q"],
            CL_elevator=p["aero.CL.elevator"], Cm_alpha=p["aero.Cm.alpha"],
            Cm_q=p["aero.Cm.q"], Cm_elevator=p["aero.Cm.elevator"],
        )
        with np.errstate(all="ignore"):
            ph = phugoid_terms(
                V=x[:, model.state_names.index("V")], E=Y["L_over_D"], rho_H=Y["rho_H"],
                alpha=x[:, model.state_names.index("alpha")], alpha_F=p["propulsion.alpha_F"],
                n_V=p["propulsion.n_V"], n_rho=p["propulsion.n_rho"],
            )
        out["approx.short_period.wn"] = sp["wn"]
        out["approx.short_period.zeta"] = sp["zeta"]
        out["approx.phugoid.wn"] = ph["wn"]
        out["approx.phugoid.zeta"] = ph["zeta"]
        out["approx.phugoid.sigma"] = ph["sigma"]
        out["approx.height.eigenvalue"] = ph["s1"]
    if "flying_qualities" in plan.outputs:
        nan = np.full(len(z), math.nan)
        lv = levels(
            zeta_sp=m.get("short_period.zeta", nan), omega_sp=m.get("short_period.wn", nan),
            n_alpha=Y["n_alpha"], zeta_p=m.get("phugoid.zeta", nan),
            omega_p=m.get("phugoid.wn", nan), airplane_class=plan.airplane_class,
            category=plan.category,
        )
        for key in ("short_period_damping", "short_period_frequency", "phugoid_damping",
                    "level"):
            out[f"fq.{key}"] = lv[key]
        out["fq.CAP"] = lv["CAP"]
    return out
