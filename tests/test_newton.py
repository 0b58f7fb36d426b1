"""One Newton for the single point and the batch, conditions resolved once, the speed kernels."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import deck_path

import symflight as sf
from symflight.analysis import kernels, newton
from symflight.analysis import trim as trim_module
from symflight.analysis.modes import Mode
from symflight.analysis.newton import NEWTON_MAXIT, TRIM_TOLERANCE, solve_batch, solve_point
from symflight.analysis.trim import Condition, resolve_for
from symflight.cli.common import parse_condition
from symflight.study.batch import BatchSolver

LIMIT = np.array([1e6])


def _sqrt_step(z: np.ndarray, target: float = 2.0) -> np.ndarray:
    """Newton on z² = target, as a trim step: [z − r/r'; |r|] (r scaled by 1/target)."""
    r = (z * z - target) / target
    return np.concatenate([z - (z * z - target) / (2 * z), np.abs(r)], axis=-1)


def _point(z: np.ndarray):
    return _sqrt_step(z), z, z


def test_the_stopping_rule():
    assert newton.finished(1e-14, math.inf)  # below the tight tolerance
    assert not newton.finished(1e-10, 1e-9)  # still halving
    assert newton.finished(1e-10, 1.5e-10)  # stopped halving, inside the tolerance
    assert not newton.finished(1e-8, 1e-8)  # stopped halving, outside
    got = newton.finished(np.array([1e-14, 1e-10, 1e-8]), np.array([1.0, 1.5e-10, 1e-8]))
    assert got.tolist() == [True, True, False]
    limit = np.array([1.0, 2.0])
    z = np.array([[0.5, 1.5], [0.5, 2.5], [np.nan, 0.0], [0.0, 0.0]])
    r = np.array([1.0, 1.0, 1.0, np.inf])
    assert newton.sound(z, r, limit).tolist() == [True, False, False, False]
    assert newton.inside(np.array([[1.0 + 5e-10], [1.0 + 2e-9]]), 0.0, 1.0).tolist() == [
        True,
        False,
    ]


def test_one_point_and_a_batch_of_one_take_the_same_steps():
    z0 = np.array([3.0])
    z, x, _, r, k = solve_point(_point, z0, LIMIT)
    zb, rb, done = solve_batch(lambda zs: _sqrt_step(zs), z0[None, :], LIMIT)
    assert done.tolist() == [True]
    assert zb[0, 0] == z[0] == x[0]
    assert rb[0] == r <= 1e-13
    assert abs(z[0] - math.sqrt(2.0)) < 1e-13
    assert k == 5  # 3 → 1.83 → 1.46 → 1.4149 → 1.414213564 → 1.41421356237311 (r ≈ 2e-14)
    # a stack: each row as it would go alone, the finished ones dropped on the way
    starts = np.array([[3.0], [1.5], [100.0], [-2.0]])
    zs, rs, dones = solve_batch(lambda zz: _sqrt_step(zz), starts, LIMIT)
    for row in range(len(starts)):
        alone = solve_point(_point, starts[row], LIMIT)
        assert dones[row] and zs[row, 0] == alone[0][0] and rs[row] == alone[3]


def test_the_evaluations_made_already_are_the_first_steps():
    z0 = np.array([3.0])
    rows, z = [], z0
    for _ in range(2):
        out = _sqrt_step(z)
        rows.append(out)
        z = out[:-1]
    S = np.array(rows)
    calls = []

    def step(z: np.ndarray):
        calls.append(float(z[0]))
        return _point(z)

    got = solve_point(step, z0, LIMIT, (S, S[:, :1], S[:, :1]))
    assert got[0][0] == solve_point(_point, z0, LIMIT)[0][0]
    assert calls[0] == S[1, 0]  # the third evaluation is the first one made here


def test_unsound_steps_and_the_last_iterate():
    # a step out of bounds: no solution (the callers fall back)
    assert solve_point(_point, np.array([1e-9]), LIMIT) is None
    z, _, done = solve_batch(lambda zz: _sqrt_step(zz), np.array([[1e-9]]), LIMIT)
    assert not done[0]

    # a step that cuts the residual to 0.4 of it (so it keeps halving): above 1e-13 after
    # NEWTON_MAXIT steps, so the single point gives up (IPOPT takes it) and the batch
    # judges the last iterate (4e-13, inside the tolerance)
    def slow(z: np.ndarray) -> np.ndarray:
        return np.concatenate([0.4 * z, np.abs(z)], axis=-1)

    z0 = np.array([1e-12 / 0.4 ** (NEWTON_MAXIT - 1)])
    assert solve_point(lambda z: (slow(z), z, z), z0, LIMIT) is None
    zb, rb, done = solve_batch(slow, z0[None, :], LIMIT)
    assert done[0] and rb[0] == pytest.approx(4e-13, rel=1e-9) and rb[0] <= TRIM_TOLERANCE


@pytest.mark.parametrize(("eom", "condition"), [(None, {}), ("six_dof", {"phi": 0.5})])
def test_trim_and_study_newton_agree(eom, condition):
    model = sf.build_model(sf.load_deck(deck_path("a310.yaml")), eom)
    points = [{"V": v, "H": h, **condition} for v in (150.0, 250.0) for h in (0.0, 8000.0)]
    spec = trim_module.resolve_for(model, points[0]).trim
    solver = BatchSolver(model, model.state_names, model.control_names, trim_spec=spec)
    cond = np.array([[resolve_for(model, p)[n] for n in solver.condition_names] for p in points])
    params = np.repeat(model.param_values[None, :], len(points), axis=0)
    batch = solver.trim(cond, params)
    *_, x, u = solver.linear(batch.z, cond, params, batch.w_linear)
    for k, p in enumerate(points):
        op = sf.trim(model, p)
        assert op.method == "newton" and batch.method[k] == "newton" and batch.ok[k]
        assert np.max(np.abs(x[k] - op.x)) <= 1e-12 and np.max(np.abs(u[k] - op.u)) <= 1e-12


def test_a_resolved_condition_is_not_resolved_again(monkeypatch):
    model = sf.build_model(sf.load_deck(deck_path("a310.yaml")))
    calls = []
    real = trim_module.resolve

    def counted(*args, **kw):
        calls.append(args[1])
        return real(*args, **kw)

    monkeypatch.setattr(trim_module, "resolve", counted)
    cond = parse_condition(model, ["Mach=0.7", "H=4000"])
    assert isinstance(cond, Condition) and cond.trim == "steady" and len(calls) == 1
    assert set(cond) == {"V", "H", "gamma"}  # the Mach as the true airspeed
    op = sf.trim(model, cond)
    assert len(calls) == 1 and type(op.condition) is dict and op.condition == cond
    by_keywords = sf.trim(model, V=cond["V"], H=4000)
    assert len(calls) == 2
    assert np.array_equal(op.x, by_keywords.x) and np.array_equal(op.u, by_keywords.u)
    # another model structure, or more keywords: resolved again
    six = sf.build_model(sf.load_deck(deck_path("a310.yaml")), "six_dof")
    sf.trim(six, cond)
    sf.trim(model, cond, gamma=0.01)
    assert len(calls) == 4


def test_the_kernels_give_the_plain_versions_numbers():
    z, lo, hi = np.array([-1.0, 0.5, 3.0]), np.zeros(3), np.ones(3)
    assert np.array_equal(kernels.clip(z, lo, hi), np.clip(z, lo, hi))
    f0, i2 = kernels.zero_d(0.0), kernels.zero_d(2, dtype=np.intp)
    assert f0[0].ndim == 0 and f0[0].dtype == np.float64 and i2[0].dtype == np.intp
    a = np.array([-1.0, 1.0])
    assert np.array_equal(a > f0[0], a > 0.0)
    names = tuple(f.name for f in dataclasses.fields(Mode))
    values = ("m", (-1 + 1j, -1 - 1j), *range(len(names) - 2))
    assert kernels.frozen(Mode, names, values) == Mode(*values)
    with pytest.raises(dataclasses.FrozenInstanceError):
        kernels.frozen(Mode, names, values).name = "other"


# ------------------------------------------------ rounding noise at a kink is 0
def test_snap_sets_rounding_noise_to_zero_only():
    z = np.array([-4e-23, 3e-16, 0.0, 2e-15, -0.3, 1e-300])
    out = newton.snap(z)
    assert out.tolist() == [0.0, 0.0, 0.0, 2e-15, -0.3, 0.0]
    same = np.array([0.1, 0.0, -2.0])
    assert newton.snap(same) is same  # nothing to snap: the very array


def test_a_symmetric_trim_sits_exactly_on_the_abs_beta_kink():
    """The imported 737's drag has a table of |β|; its wings-level trim solves β, aileron and
    rudder to rounding noise (±1e-24), whose sign used to choose the side of the kink in A.
    Snapped to 0, β is exactly 0 and ∂V̇/∂β takes the slope above (abs(v)' = +1 at 0): the
    drag's slope, so V̇ falls as β grows, in the point and in the batch alike."""
    model = sf.build_model(sf.load_deck(deck_path("jsbsim/737.yaml")))
    op = sf.trim(model, Mach=0.78, H=9144.0)
    assert (op.states["beta"], op.controls["aileron"], op.controls["rudder"]) == (0.0, 0.0, 0.0)
    lin = sf.linearize(op)
    dV_dbeta = lin.A[lin.state_names.index("V"), lin.state_names.index("beta")]
    assert dV_dbeta == pytest.approx(-5.534646107152791, rel=1e-9)
    point = {"Mach": 0.78, "H": 9144.0}
    spec = trim_module.resolve_for(model, point).trim
    solver = BatchSolver(model, model.state_names, model.control_names, trim_spec=spec)
    cond = np.array([[resolve_for(model, point)[n] for n in solver.condition_names]])
    params = model.param_values[None, :]
    batch = solver.trim(cond, params)
    *_, x, u = solver.linear(batch.z, cond, params, batch.w_linear)
    assert batch.ok[0] and x[0][model.state_names.index("beta")] == 0.0
    assert np.array_equal(x[0], op.x) and np.array_equal(u[0], op.u)
