"""The vectorised path against the single-point API: trims, A and B, modes, Levels, reasons."""

from __future__ import annotations

import itertools
import math
import textwrap

import numpy as np
import pytest

import symflight as sf
from symflight.analysis.linear import LinearModel
from symflight.analysis.modal import batch_modes
from symflight.criteria import (
    AIRPLANE_CLASSES,
    FLIGHT_PHASE_CATEGORIES,
    LIMITS,
    assess_longitudinal,
    levels,
)
from symflight.study import load_study
from symflight.study.compute import compute_points, context

FIGURES = ("wn", "zeta", "period", "settling_time", "time_to_half", "time_to_double")


def study(tmp_path, deck: str, body: str, name: str = "s.yaml"):
    from conftest import ROOT

    path = tmp_path / name
    path.write_text(f"aircraft: {ROOT / 'aircraft' / deck}\n" + textwrap.dedent(body).lstrip())
    plan = load_study(path)
    ctx = context(plan)
    return plan, ctx, compute_points(ctx, 0, plan.n_points)


def single(plan, cols, k):
    """``symflight linearize`` for point k alone: its own deck (with overrides) and trim."""
    overrides = {name: float(cols[name][k]) for name in plan.param_inputs}
    deck = sf.load_deck(plan.deck.source, {**plan.deck.overrides, **overrides})
    model = sf.build_model(deck)
    condition = {n: float(cols[n][k]) for n in plan.condition_names}
    return model, condition


def same(a, b, rtol=1e-12):
    a = np.nan if a is None else a
    return bool(np.isclose(a, b, rtol=rtol, atol=1e-15, equal_nan=True))


@pytest.fixture(scope="module")
def a310_mass(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("a310")
    return study(
        tmp,
        "a310.yaml",
        """
        grid:
          V: {from: 90, to: 310, num: 45}
          H: [0, 5000, 11000]
          mass.m: [90 t, 140 t]
        outputs: [trim, linear, modes, approximations, flying_qualities]
        chunk: 100
    """,
    )


def test_sample_equals_single_point_linearize(a310_mass):
    plan, ctx, cols = a310_mass
    ok = np.flatnonzero(cols["status"] == "ok")
    assert 0.5 * plan.n_points < len(ok) < plan.n_points
    rng = np.random.default_rng(0)
    for k in rng.choice(ok, 25, replace=False):
        model, cond = single(plan, cols, k)
        op = sf.trim(model, cond)
        lin = sf.linearize(op, plan.states, plan.inputs)
        A = np.array([[cols[f"A.{r}.{c}"][k] for c in plan.states] for r in plan.states])
        B = np.array([[cols[f"B.{r}.{c}"][k] for c in plan.inputs] for r in plan.states])
        np.testing.assert_allclose(A, lin.A, rtol=1e-9, atol=1e-13 * np.abs(lin.A).max())
        np.testing.assert_allclose(B, lin.B, rtol=1e-9, atol=1e-13 * np.abs(lin.B).max())
        for name in ("alpha", "throttle", "elevator"):
            value = {**op.states, **op.controls}[name]
            assert math.isclose(cols[name][k], value, rel_tol=1e-9, abs_tol=1e-12)
        assert cols["residual"][k] <= sf.trim.__globals__["TRIM_TOLERANCE"]
        out = op.outputs
        for name in ("Mach", "qbar", "CL", "T", "n_alpha"):
            assert math.isclose(cols[name][k], out[name], rel_tol=1e-9)
        modes = {m.name: m for m in sf.modes(lin)}
        for fam, mode in modes.items():
            for fig in FIGURES:
                assert same(getattr(mode, fig), cols[f"{fam}.{fig}"][k], 1e-8), (fam, fig)
        verdicts = assess_longitudinal(
            zeta_sp=modes["short_period"].zeta,
            omega_sp=modes["short_period"].wn,
            n_alpha=out["n_alpha"],
            zeta_p=modes["phugoid"].zeta,
            omega_p=modes["phugoid"].wn,
            airplane_class=plan.airplane_class,
            category=plan.category,
        )
        got = [cols[f"fq.{v.criterion}"][k] for v in verdicts]
        assert got == [v.level for v in verdicts]


def test_failure_reasons_equal_trim(a310_mass):
    plan, ctx, cols = a310_mass
    failed = np.flatnonzero(cols["status"] == "failed")
    assert len(failed) > 10
    rng = np.random.default_rng(1)
    for k in rng.choice(failed, 12, replace=False):
        model, cond = single(plan, cols, k)
        with pytest.raises(sf.TrimError) as err:
            sf.trim(model, cond)
        assert cols["reason"][k] == err.value.reason
        assert np.isnan(cols["alpha"][k]) and np.isnan(cols["short_period.wn"][k])
        for name, value in err.value.needs.items():
            assert math.isclose(cols[f"needs.{name}"][k], value, rel_tol=1e-6, abs_tol=1e-9)


def test_ipopt_fallback_when_newton_fails(a310_mass, monkeypatch):
    plan, ctx, cols = a310_mass
    solver = ctx.solver
    real = type(solver).newton

    targets = cols["point"][:60][::3]
    keys = {(cols["V"][k], cols["H"][k], cols["mass.m"][k]) for k in targets}
    j = ctx.model.param_names.index("mass.m")

    def broken(self, z0, cond, params, w):
        z, res, done = real(self, z0, cond, params, w)
        for i in range(len(z)):  # pretend Newton failed on every third point
            if (cond[i, 0], cond[i, 1], params[i, j]) in keys:
                done[i] = False
        return z, res, done

    monkeypatch.setattr(type(solver), "newton", broken)
    again = compute_points(ctx, 0, 60)
    monkeypatch.undo()
    assert (again["method"][::3] == "ipopt").all()
    assert np.array_equal(again["status"], cols["status"][:60])
    assert np.array_equal(again["reason"], cols["reason"][:60])
    ok = again["status"] == "ok"
    np.testing.assert_allclose(again["alpha"][ok], cols["alpha"][:60][ok], rtol=1e-8)
    np.testing.assert_allclose(again["A.q.alpha"][ok], cols["A.q.alpha"][:60][ok], rtol=1e-8)


def test_one_crashing_point_does_not_lose_the_chunk(a310_mass, monkeypatch):
    plan, ctx, cols = a310_mass
    import symflight.study.compute as comp

    real = comp._trimmed

    def crash(ctx_, z, cond, params, *rest):
        if np.any(np.isclose(cond[:, 0], cols["V"][7])):
            raise RuntimeError("boom")
        return real(ctx_, z, cond, params, *rest)

    monkeypatch.setattr(comp, "_trimmed", crash)
    again = compute_points(ctx, 0, 20)
    assert again["status"][7] == "failed" and again["reason"][7] == "error: RuntimeError: boom"
    good = [k for k in range(20) if not np.isclose(cols["V"][k], cols["V"][7])]
    assert np.array_equal(again["status"][good], cols["status"][good])
    np.testing.assert_allclose(again["short_period.wn"][good], cols["short_period.wn"][good])


@pytest.mark.parametrize(
    ("deck", "states"),
    [
        ("mirage.yaml", "[V, gamma, q, H, alpha]"),
        ("vant.yaml", "[V, gamma, q, H, alpha]"),
        ("a310.yaml", "[V, gamma, q, alpha, H, x]"),  # with x: a zero root, the range mode
    ],
)
def test_modes_agree_with_modes_on_every_point(tmp_path, deck, states):
    speeds = {"mirage.yaml": (100, 340), "vant.yaml": (20, 45), "a310.yaml": (100, 300)}[deck]
    plan, ctx, cols = study(
        tmp_path,
        deck,
        f"""
        grid:
          V: {{from: {speeds[0]}, to: {speeds[1]}, num: 25}}
          H: [0, 3000, 9000]
          aero.Cm.q: [-40, -2, 0]
        states: {states}
    """,
    )
    ok = np.flatnonzero(cols["status"] == "ok")
    assert len(ok) > 20
    for k in ok:
        model, cond = single(plan, cols, k)
        lin = sf.linearize(sf.trim(model, cond), plan.states)
        got = {m.name: m for m in sf.modes(lin)}
        for fam in (f.name for f in model.spec.families_for(plan.states)):
            mode = got.get(fam)
            for fig in FIGURES:
                assert same(
                    None if mode is None else getattr(mode, fig), cols[f"{fam}.{fig}"][k], 1e-8
                ), (k, fam, fig)


def _scalar_families(lin, fams):
    return {m.name: m for m in sf.modes(lin, fams)}


def _families(names):
    """The longitudinal mode families that can be labelled with these states."""
    return sf.eom.get("longitudinal").families_for(names)


def test_batch_modes_on_random_matrices():
    """Stress the labelling (real pairs, complex pairs, unassigned groups) on random A."""
    names = ("V", "gamma", "q", "alpha", "H")
    rng = np.random.default_rng(3)
    A = rng.normal(size=(400, 5, 5)) * rng.choice([0.01, 1, 10], size=(400, 1, 5))
    fam5 = _families(names)
    got = batch_modes(A, names, fam5)
    for k in range(len(A)):
        lin = LinearModel(A[k], np.zeros((5, 1)), names, ("u",), ("",) * 5, ("",), None)
        modes = _scalar_families(lin, fam5)
        unlabelled = sum(1 for m in modes if m.startswith("mode_"))
        assert got["unlabelled"][k] == unlabelled
        for fam in (f.name for f in fam5):
            mode = modes.get(fam)
            if mode is None:
                assert got[f"{fam}.count"][k] == 0
                continue
            assert got[f"{fam}.count"][k] == len(mode.eigenvalues)
            assert same(mode.eigenvalues[0], got[f"{fam}.e1"][k], 1e-13)
            for fig in FIGURES:
                assert same(getattr(mode, fig), got[f"{fam}.{fig}"][k], 1e-13), (k, fam, fig)
            assert bool(got[f"{fam}.stable"][k]) == mode.stable
            assert bool(got[f"{fam}.oscillatory"][k]) == mode.oscillatory


def test_levels_equal_assess_longitudinal():
    from symflight.criteria import assess_longitudinal

    bounds = sorted({b for row in LIMITS for b in (row.minimum, row.maximum) if b is not None})
    rng = np.random.default_rng(5)
    zeta = np.concatenate([rng.uniform(-1.5, 2.5, 300), [b for b in bounds if b < 3]])
    n = len(zeta)
    omega = np.abs(rng.lognormal(0, 1, n)) + 1e-3
    n_alpha = np.abs(rng.lognormal(2, 1, n)) + 1e-3
    zeta_p = np.concatenate([rng.uniform(-0.3, 0.3, n - 5), [0.0, 0.04, -0.01, -1.0, -2.0]])
    omega_p = np.abs(rng.lognormal(-3, 0.5, n))
    for cls, cat in itertools.product(AIRPLANE_CLASSES, FLIGHT_PHASE_CATEGORIES):
        got = levels(
            zeta_sp=zeta,
            omega_sp=omega,
            n_alpha=n_alpha,
            zeta_p=zeta_p,
            omega_p=omega_p,
            airplane_class=cls,
            category=cat,
        )
        for k in range(n):
            v = assess_longitudinal(
                zeta_sp=zeta[k],
                omega_sp=omega[k],
                n_alpha=n_alpha[k],
                zeta_p=zeta_p[k],
                omega_p=omega_p[k],
                airplane_class=cls,
                category=cat,
            )
            assert [got[c.criterion][k] for c in v] == [c.level for c in v], (cls, cat, k)
            assert got["level"][k] == max(c.level for c in v)
    bad = levels(
        zeta_sp=np.array([np.nan]),
        omega_sp=np.array([1.0]),
        n_alpha=np.array([0.0]),
        zeta_p=np.array([0.1]),
        omega_p=np.array([0.1]),
        airplane_class="I",
        category="A",
    )
    assert bad["short_period_damping"][0] == 0 and bad["level"][0] == 0


@pytest.mark.parametrize(
    ("z", "reason"),
    [
        ((0.05, 1.28, 0.0), "needs throttle 1.28 (max 1)"),
        ((math.radians(24.1), 0.5, 0.0), "needs alpha 24.1° (limit 20°)"),
        ((0.05, 1.0 + 2e-9, 0.0), "needs throttle 1.000000002 (max 1)"),
        ((0.05, 1.0 + 1e-9, 0.0), ""),  # within the 1e-9 tolerance
        (
            (0.05, -0.5, math.radians(-25)),
            "needs throttle -0.5 (min 0); needs elevator -25° (min -20°)",
        ),
        (
            (math.radians(-10.5), 0.5, math.radians(21)),
            "needs alpha -10.5° (limit -10°); needs elevator 21° (max 20°)",
        ),
    ],
)
def test_limit_reasons(z, reason):
    """One implementation for one point and many: the text of each row, exactly."""
    from symflight.analysis.trim import limit_reasons

    spec = sf.eom.get("longitudinal")
    trim = spec.default_trim
    lo = np.array([[math.radians(-10), 0.0, math.radians(-20)]])
    hi = np.array([[math.radians(20), 1.0, math.radians(20)]])
    assert limit_reasons(spec, trim, np.array([z]), lo, hi) == [reason]
    many = limit_reasons(spec, trim, np.tile(z, (3, 1)), np.tile(lo, (3, 1)), np.tile(hi, (3, 1)))
    assert many == [reason] * 3


def test_batch_modes_on_degenerate_matrices():
    """Repeated, defective and zero roots take the eigenvector path: still as modes()."""
    names = ("V", "gamma", "q", "alpha", "H")
    fam5 = _families(names)
    rng = np.random.default_rng(11)
    A = rng.normal(size=(12, 5, 5))
    A[0] = np.eye(5)
    A[1] = np.diag([1.0, 1.0, -2.0, 3.0, -4.0])
    A[2] = -np.eye(5) + np.diag(np.ones(4), 1)
    A[3] = 0.0
    A[4, :, 3:] = 0.0  # a double zero root
    A[5, :, 4] = A[5, 4, :] = 0.0  # a single zero root
    A[6] = np.diag([-1.0, -1.0 + 1e-12, -3.0, 2.0, 0.5])
    got = batch_modes(A, names, fam5)
    for k in range(len(A)):
        lin = LinearModel(A[k], np.zeros((5, 1)), names, ("u",), ("",) * 5, ("",), None)
        modes = _scalar_families(lin, fam5)
        assert got["unlabelled"][k] == sum(1 for m in modes if m.startswith("mode_")), k
        for fam in (f.name for f in fam5):
            mode = modes.get(fam)
            assert got[f"{fam}.count"][k] == (0 if mode is None else len(mode.eigenvalues))
            if mode is not None:
                assert same(mode.eigenvalues[0], got[f"{fam}.e1"][k], 1e-13), (k, fam)


def test_limit_reasons_many_rows_as_one_by_one():
    """Reasons formatted once per distinct text are, row by row, the texts of the rows
    one at a time: values at rounding ties (x.xx5), next to the bound (more digits shown),
    carrying into a 4th digit (9.995), of either sign, over and under, one or two limits."""
    from symflight.analysis.trim import limit_reasons

    spec = sf.eom.get("longitudinal")
    trim = spec.default_trim
    rng = np.random.default_rng(7)
    n = 600
    throttle = np.concatenate(
        [
            1 + 10.0 ** rng.uniform(-8, 0.5, n // 3),  # near and far above max 1
            np.array([1.005, 1.015, 1.125, 1.0005, 9.995, 9.9951, 99.95, 1.25]).repeat(5),
            -(10.0 ** rng.uniform(-6, 1, n // 3)),  # below min 0
            rng.uniform(0, 1, n - 2 * (n // 3) - 40),  # inside
        ]
    )
    alpha = np.where(rng.random(n) < 0.3, np.radians(rng.uniform(-15, 30, n)), 0.05)
    elevator = np.where(rng.random(n) < 0.2, np.radians(rng.uniform(-25, 25, n)), 0.0)
    z = np.stack([alpha, throttle, elevator], axis=1)
    lo = np.tile([math.radians(-10), 0.0, math.radians(-20)], (n, 1))
    hi = np.tile([math.radians(20), 1.0, math.radians(20)], (n, 1))
    many = limit_reasons(spec, trim, z, lo, hi)
    one = [
        limit_reasons(spec, trim, z[k : k + 1], lo[k : k + 1], hi[k : k + 1])[0] for k in range(n)
    ]
    assert many == one
    assert sum(bool(t) for t in many) > n // 2  # (most rows fail a limit: a real test)
    assert len(set(many)) > 100
