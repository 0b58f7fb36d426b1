"""Exact sensitivities of the trim and the modes against central differences of the whole
pipeline (re-trim with a changed deck value, re-linearize, re-label)."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
import yaml
from conftest import CONDITIONS, ROOT, deck_path

import symflight as sf
from symflight.analysis.sensitivity import sensitivities

PARAMS = [
    "mass.m",
    "mass.Iyy",
    "geometry.S",
    "geometry.c",
    "aero.CL.alpha",
    "aero.CL.q",
    "aero.Cm.alpha",
    "aero.Cm.q",
    "aero.Cm.alphadot",
    "aero.Cm.elevator",
    "aero.CD.k2",
    "propulsion.n_rho",
]
LATERAL = ["mass.Ixx", "mass.Izz", "aero.Cn.beta", "aero.Cn.r", "aero.Cl.p", "aero.CY.beta"]
FIGURES = ("wn", "zeta", "time_to_half", "period")


def _pipeline(deck, model, cond, path, value):
    built = sf.build_model(deck.with_overrides({path: value}), model)
    op = sf.trim(built, cond)
    return op, {m.name: m for m in sf.modes(sf.linearize(op))}


def _check(deck, model, cond, params, families):
    built = sf.build_model(deck, model)
    op = sf.trim(built, cond)
    sens = sensitivities(op, wrt=params)
    for j, path in enumerate(params):
        p = built.param(path)
        h = 1e-5 * max(abs(p), 1e-2)
        up, m_up = _pipeline(deck, model, cond, path, p + h)
        down, m_down = _pipeline(deck, model, cond, path, p - h)
        for family in families:
            for figure in FIGURES:
                a, b = getattr(m_up[family], figure), getattr(m_down[family], figure)
                if a is None or b is None:
                    continue
                fd = (a - b) / (2 * h)
                exact = sens.modes[f"{family}.{figure}"][j]
                y = getattr(m_up[family], figure)
                # relative 1e-6, on the scale of the elasticity (p/y)·dy/dp (FD noise below)
                assert abs(exact - fd) * abs(p) / abs(y) <= 1e-6 * max(abs(fd * p / y), 1.0), (
                    path,
                    family,
                    figure,
                    exact,
                    fd,
                )
        for name in ("alpha", "elevator", "throttle"):
            values = (up.states | up.controls, down.states | down.controls)
            fd = (values[0][name] - values[1][name]) / (2 * h)
            assert sens.trim[name][j] == pytest.approx(fd, rel=1e-6, abs=1e-9 / max(abs(p), 1e-2))


@pytest.mark.parametrize("deck", sorted(CONDITIONS))
def test_longitudinal_sensitivities_are_the_pipelines_derivatives(deck):
    _check(
        sf.load_deck(deck_path(deck)),
        None,
        CONDITIONS[deck][0],
        PARAMS,
        ("short_period", "phugoid", "height"),
    )


@pytest.mark.parametrize("deck", sorted(CONDITIONS))
def test_six_dof_sensitivities_in_a_turn(deck):
    cond = {**CONDITIONS[deck][0], "phi": 0.3}
    families = ("short_period", "dutch_roll", "roll", "spiral")
    _check(sf.load_deck(deck_path(deck)), "six_dof", cond, PARAMS[:4] + LATERAL, families)


def test_the_integrators_are_repeated_roots():
    model = sf.build_model(sf.load_deck(deck_path("a310.yaml")), "six_dof")
    sens = sensitivities(sf.trim(model, V=250, H=4000), wrt=["aero.Cn.r"])
    assert set(sens.repeated) == {"range", "heading"}
    assert all(v != v for v in sens.modes["range.wn"])  # NaN: no derivative of their own


def test_the_command_line(tmp_path):
    cmd = [sys.executable, "-m", "symflight", "sensitivity", "aircraft/a310.yaml"]
    cmd += ["-c", "V=250", "-c", "H=4000", "--of", "short_period.zeta,trim.alpha"]
    run = subprocess.run(
        [*cmd, "--wrt", "aero.Cm.q,mass.m", "--json"], capture_output=True, text=True, cwd=ROOT
    )
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout)
    rows = record["sensitivities"]
    assert {r["wrt"] for r in rows} == {"aero.Cm.q", "mass.m"} and len(rows) == 4
    assert set(rows[0]) == {"of", "wrt", "value", "elasticity", "unit"}
    assert record["modes"] and record["trim"]
    bad = subprocess.run([*cmd, "--wrt", "aero.Cm.qq"], capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2
    assert bad.stderr.strip() == (
        "symflight: error: --wrt aero.Cm.qq: unknown name; did you mean 'aero.Cm.q'?"
    )
    bad = subprocess.run([*cmd, "--top", "0"], capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2
    assert bad.stderr.strip() == "symflight: error: --top 0: expected a whole number >= 1"


def test_the_report_says_what_moves_each_mode():
    from symflight.report.data import stability_report

    report = stability_report(deck_path("a310.yaml"), {"V": 250, "H": 4000}, responses=False)
    entries = {e["mode"]: e["rows"] for e in report["sensitivities"]["modes"]}
    assert {"short_period", "phugoid"} <= set(entries)
    rows = entries["short_period"]
    assert len(rows) == 10 and not any(r["wrt"].startswith("aero.rates.") for r in rows)
    # the same numbers as the API's, ranked by |elasticity|
    model = sf.build_model(sf.load_deck(deck_path("a310.yaml")))
    sens = sensitivities(sf.trim(model, V=250, H=4000), wrt=[r["wrt"] for r in rows])
    for r in rows:
        j = sens.wrt.index(r["wrt"])
        assert r["value"] == pytest.approx(float(sens.modes[r["of"]][j]), rel=1e-12)
    assert [abs(r["elasticity"]) for r in rows] == sorted(
        (abs(r["elasticity"]) for r in rows), reverse=True
    )


@pytest.mark.parametrize("deck", sorted(CONDITIONS))
def test_cap_and_roll_time_constant(deck):
    """CAP = ω_sp²/(n/α) with n/α's own dependence on p, and τ_R = 1/|λ_R|."""
    d = sf.load_deck(deck_path(deck))
    cond = CONDITIONS[deck][0]
    model = sf.build_model(d, "six_dof")
    wrt = ["aero.CL.alpha", "mass.m", "aero.Cm.q", "aero.Cl.p", "mass.Ixx"]
    sens = sensitivities(sf.trim(model, cond), wrt=wrt)

    def figures(path, value):
        op, modes = _pipeline(d, "six_dof", cond, path, value)
        return modes["short_period"].wn ** 2 / op.outputs["n_alpha"], 1.0 / modes["roll"].wn

    for j, path in enumerate(wrt):
        p = model.param(path)
        h = 1e-5 * max(abs(p), 1e-2)
        (cap1, tau1), (cap0, tau0) = figures(path, p + h), figures(path, p - h)
        for name, fd, y in (
            ("CAP", (cap1 - cap0) / (2 * h), cap1),
            ("tau_R", (tau1 - tau0) / (2 * h), tau1),
        ):
            assert abs(sens.modes[name][j] - fd) * abs(p) / y <= 1e-6 * max(abs(fd * p / y), 1.0)


def test_sensitivities_follow_the_label_when_modes_cross():
    """C_nβ raises the Dutch roll's frequency past the short period's (A310, 6-DOF): the list
    order of the modes changes, the labelled sensitivities stay those of each mode."""
    deck = sf.load_deck(deck_path("a310.yaml"))
    cond = {"V": 250, "H": 4000}
    orders = []
    for cn_beta in (1.75, 2.4):
        d = deck.with_overrides({"aero.Cn.beta": cn_beta})
        op = sf.trim(sf.build_model(d, "six_dof"), cond)
        names = [m.name for m in sf.modes(sf.linearize(op))]
        orders.append(names.index("dutch_roll") < names.index("short_period"))
        sens = sensitivities(op, wrt=["aero.Cn.beta", "aero.Cm.q"])
        h = 1e-5
        _, up = _pipeline(d, "six_dof", cond, "aero.Cn.beta", cn_beta + h)
        _, down = _pipeline(d, "six_dof", cond, "aero.Cn.beta", cn_beta - h)
        for family in ("dutch_roll", "short_period"):
            fd = (up[family].wn - down[family].wn) / (2 * h)
            assert sens.modes[f"{family}.wn"][0] == pytest.approx(fd, rel=1e-6, abs=1e-9)
        assert abs(sens.modes["dutch_roll.wn"][0]) > 100 * abs(sens.modes["short_period.wn"][0])
    assert orders == [False, True]  # (the crossing: the Dutch roll becomes the faster)


# ------------------------------------------------------------------ every figure and Level
#: a dozen deck numbers of the course decks: mass, inertia, geometry, the thrust exponents,
#: the rate derivatives (q, α̇, p, r) and the static ones the criteria feel
LEVEL_PARAMS = [
    "mass.m",
    "mass.Iyy",
    "geometry.c",
    "aero.CL.alpha",
    "aero.CL.q",
    "aero.Cm.alpha",
    "aero.Cm.q",
    "aero.Cm.alphadot",
    "aero.CD.zero",
    "propulsion.n_rho",
    "propulsion.n_V",
    "aero.CD.k2",
]
LEVEL_PARAMS_6DOF = [
    "mass.m",
    "mass.Ixx",
    "mass.Izz",
    "geometry.b",
    "aero.Cm.q",
    "aero.Cl.p",
    "aero.Cn.r",
    "aero.Cn.beta",
    "aero.Cl.beta",
    "propulsion.n_rho",
]


def _pipeline_figures(deck, model, cond, overrides, category, airplane_class):
    """Every number :func:`sensitivities` differentiates, by the whole pipeline: rebuild,
    re-trim, re-linearize, re-label, re-judge (the Level margins of ``point_verdicts``)."""
    from symflight.analysis.modal import FIGURES as MODE_FIGURES
    from symflight.criteria import point_values, point_verdicts

    built = sf.build_model(_overridden(deck, overrides), model)
    assert all(built.param(k) == v for k, v in overrides.items() if ".data[" in k)
    op = sf.trim(built, cond)
    mode_list = sf.modes(sf.linearize(op))
    out = {}
    for mode in mode_list:
        for figure in MODE_FIGURES:
            out[f"{mode.name}.{figure}"] = getattr(mode, figure)
        out.update({f"{mode.name}.{k}": v for k, v in mode.ratios.items()})
        out[f"{mode.name}.cluster_sum"] = sum(mode.eigenvalues).real
    by = {mode.name: mode for mode in mode_list}
    if by.get("short_period") and by["short_period"].wn:
        out["CAP"] = by["short_period"].wn ** 2 / op.outputs["n_alpha"]
    if by.get("roll"):
        out["tau_R"] = 1.0 / abs(by["roll"].eigenvalues[0].real)
    verdicts = point_verdicts(
        built.spec.criteria, point_values(mode_list, op.outputs), category, airplane_class
    )
    scales = {}
    for v in verdicts:
        for key, prefix in (("margin", ""), ("failed_margin", "failed_")):
            if v["level"] is not None and v.get(key) is not None:
                out[f"{v['criterion']}.{key}"] = v[key]
                scales[f"{v['criterion']}.{key}"] = abs(v[f"{prefix}value"])
    known = {**op.outputs, **op.states, **op.controls}
    for name in built.trim_problem(op.trim).unknowns:
        out[f"trim.{name}"] = known[name]
    return out, scales


def _overridden(deck, overrides):
    """The deck with ``{path: value}`` replaced; a table's data entry (``….data[k]``, k in
    the model's order: the first variable fastest), which ``--set`` does not reach, by
    writing the deck file again with that entry changed."""
    entries = {k: v for k, v in overrides.items() if ".data[" in k}
    if not entries:
        return deck.with_overrides(overrides)
    tree = yaml.safe_load(Path(deck.source).read_text())
    for path, value in entries.items():
        table_path, k = path[:-1].split(".data[")
        table = tree
        for part in table_path.split("."):
            table = table[part]
        shape = [len(points) for points in table["breakpoints"].values()]
        index, rest = [], int(k)
        for n in shape:
            index.append(rest % n)
            rest //= n
        row = table["data"]
        for i in index[:-1]:
            row = row[i]
        row[index[-1]] = value
    fd, name = tempfile.mkstemp(suffix=".yaml")
    try:
        with os.fdopen(fd, "w") as f:
            yaml.safe_dump(tree, f, sort_keys=False)
        changed = sf.load_deck(name)
    finally:
        os.unlink(name)
    rest = {k: v for k, v in overrides.items() if k not in entries}
    return changed.with_overrides(rest) if rest else changed


def _finite(*values):
    return all(v is not None and math.isfinite(v) for v in values)


def _errors(deck, model, cond, params, *, category=None, airplane_class=None, overrides=None):
    """``{name: worst error}`` of the exact sensitivities against central differences of the
    whole pipeline, each error relative on the scale of the elasticity: |exact − fd|·|p|/|y|
    over max(|fd·p/y|, 1) (y: the figure, a margin's quantity, a trim unknown ≥ 1e-3)."""
    overrides = dict(overrides or {})
    fq = deck.spec.flying_qualities
    context = (category or fq.category, airplane_class or fq.airplane_class)
    built = sf.build_model(_overridden(deck, overrides), model)
    op = sf.trim(built, cond)
    sens = sensitivities(op, wrt=params, category=context[0], airplane_class=context[1])
    targets = {**sens.modes, **{f"trim.{k}": v for k, v in sens.trim.items()}}
    worst: dict[str, float] = {}
    for j, path in enumerate(params):
        p = built.param(path)
        h = 1e-5 * max(abs(p), 1e-2)
        up, scales = _pipeline_figures(deck, model, cond, {**overrides, path: p + h}, *context)
        down, _ = _pipeline_figures(deck, model, cond, {**overrides, path: p - h}, *context)
        for name, exact in targets.items():
            exact = float(exact[j])
            if not _finite(up.get(name), down.get(name)):
                continue
            fd = (up[name] - down[name]) / (2 * h)
            mode = name.split(".")[0]
            assert math.isfinite(exact) or mode in sens.repeated, (path, name, exact, fd)
            if not math.isfinite(exact):
                continue
            floor = 1e-3 if name.startswith("trim.") else 1e-300
            y = max(scales.get(name, abs(up[name])), floor)
            ps = max(abs(p), 1e-2)
            err = abs(exact - fd) * ps / y / max(abs(fd * ps / y), 1.0)
            worst[name] = max(worst.get(name, 0.0), err)
    return worst, sens


def _assert_small(worst, tol=1e-6, **looser):
    bad = {k: e for k, e in worst.items() if e > looser.get(k, tol)}
    assert not bad, bad


@pytest.mark.parametrize("model", [None, "six_dof"])
@pytest.mark.parametrize("deck", sorted(CONDITIONS))
def test_every_figure_and_level_margin_is_the_pipelines_derivative(deck, model):
    """All of a point's sensitivities (mode figures, settling and doubling times, |φ/β|,
    CAP, τ_R, every assessed criterion's deciding and failed margins, the trim) against
    central differences of the whole pipeline, in the deck's category and class."""
    params = LEVEL_PARAMS if model is None else LEVEL_PARAMS_6DOF
    d = sf.load_deck(deck_path(deck))
    worst, sens = _errors(d, model, CONDITIONS[deck][0], params)
    _assert_small(worst)
    margins = {k for k in worst if k.endswith("margin")}
    assessed = {"short_period_damping", "short_period_frequency", "phugoid_damping"}
    if model == "six_dof":
        assessed |= {"dutch_roll", "roll_mode"}
        assert {"dutch_roll.phi_beta", "tau_R"} <= set(worst)
    assert {f"{c}.margin" for c in assessed} <= margins and "CAP" in worst
    assert {k for k in sens.modes if k.endswith("failed_margin")} <= margins
    assert any(k.endswith(".settling_time_2pct") for k in worst)


def test_the_margins_follow_the_given_category_and_class():
    """The margins are those of the context asked for: the Mirage as a Class IV fighter in
    Category A (not its deck's), with the failed margin of a Level 2 or 3 verdict."""
    d = sf.load_deck(deck_path("mirage.yaml"))
    params = ["mass.m", "aero.Cm.q", "aero.CL.alpha", "mass.Iyy"]
    worst, sens = _errors(
        d, None, {"V": 250.0, "H": 4000.0}, params, category="A", airplane_class="IV"
    )
    _assert_small(worst)
    assert "short_period_damping.failed_margin" in worst


# ------------------------------------------------------------------ two real roots, double roots
def _pair(deck, overrides, cond, family="short_period"):
    op = sf.trim(sf.build_model(deck.with_overrides(overrides)), cond)
    return op, {m.name: m for m in sf.modes(sf.linearize(op))}[family]


def _discriminant(deck, path, value, cond):
    """(λ₁ − λ₂)² of the short period: < 0 a pair, > 0 two real roots, smooth in p."""
    a, b = _pair(deck, {path: value}, cond)[1].eigenvalues
    return ((a - b) ** 2).real


def _double_root(deck, path, lo, hi, cond):
    """The deck value between lo and hi where the short period's roots coincide (regula
    falsi, Illinois, on the discriminant: a bisection that converges in a few steps)."""
    f_lo, f_hi = _discriminant(deck, path, lo, cond), _discriminant(deck, path, hi, cond)
    assert f_lo * f_hi < 0
    for _ in range(30):
        mid = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        f_mid = _discriminant(deck, path, mid, cond)
        if f_mid * f_hi < 0:
            lo, f_lo = hi, f_hi
        else:
            f_lo *= 0.5
        hi, f_hi = mid, f_mid
        if abs(hi - lo) < 1e-13 * abs(hi) or f_mid == 0.0:
            break
    return hi


def test_a_critically_damped_pair_has_finite_frequency_and_damping_derivatives():
    """The A310's short period splits into two real roots between C_mq = −40 and −60; at the
    double root (and just either side of it: a pair, two real roots) ω_n = √(λ₁λ₂) and
    ζ = −(λ₁ + λ₂)/(2ω_n) have derivatives though each root has none (it moves as √(p − p*)).

    The tolerance is looser than elsewhere: near the double root the eigenvector basis is
    ill-conditioned (the two eigenvectors are ~1e-7 apart), each root's derivative is ~1e7
    times the pair's and the product's derivative is their difference, so rounding is
    amplified (by ~1/|λ₁ − λ₂| ≈ 1e7 at worst); measured: 5e-11 at the double root and beside
    it, against 1e-5 allowed.  (Giving each root half the pair's summed derivative, as the
    code once did, drops the finite (λ₁ − λ₂)(dλ₁ − dλ₂) term of d(λ₁λ₂): ω_n's derivative
    came out 3 times the true one and ζ's 0.)"""
    deck = sf.load_deck(deck_path("a310.yaml"))
    cond = {"V": 250.0, "H": 4000.0}
    star = _double_root(deck, "aero.Cm.q", -40.0, -60.0, cond)
    params = ["aero.Cm.q", "mass.Iyy", "mass.m", "aero.Cm.alphadot"]
    for cm_q in (star, star * (1 - 1e-9), star * (1 + 1e-9)):
        op, mode = _pair(deck, {"aero.Cm.q": cm_q}, cond)
        a, b = mode.eigenvalues
        assert abs(a - b) < 1e-4 * abs(a)  # (1e-7 at the double root)
        sens = sensitivities(op, wrt=params)
        assert "short_period" not in sens.repeated
        for j, path in enumerate(params):
            p = op.model.param(path)
            h = 1e-5 * max(abs(p), 1e-2)
            fd = []
            for sign in (1, -1):
                over = {"aero.Cm.q": cm_q, path: p + sign * h}  # (path may be aero.Cm.q)
                x, y = _pair(deck, over, cond)[1].eigenvalues
                wn = math.sqrt((x * y).real)
                fd.append((wn, -(x + y).real / (2 * wn)))
            for k, figure in enumerate(("wn", "zeta")):
                d = (fd[0][k] - fd[1][k]) / (2 * h)
                exact = sens.modes[f"short_period.{figure}"][j]
                scale = max(abs(d * p / fd[0][k]), 1.0) * abs(fd[0][k] / p)
                assert abs(exact - d) <= 1e-5 * scale, (cm_q, path, figure, exact, d)


def test_two_real_roots_of_a_split_short_period():
    """C_mq = −80 splits the A310's short period into two stable real roots: ω_n = √(λ₁λ₂),
    ζ > 1, and the settling times of the slower root, all exact."""
    deck = sf.load_deck(deck_path("a310.yaml"))
    over = {"aero.Cm.q": -80.0}
    params = ["mass.m", "mass.Iyy", "aero.Cm.q", "aero.Cm.alpha", "aero.CL.alpha"]
    worst, sens = _errors(deck, None, {"V": 250.0, "H": 4000.0}, params, overrides=over)
    _assert_small(worst)
    assert sens.figures["short_period.zeta"] > 1.0
    assert {"short_period.wn", "short_period.zeta", "short_period.settling_time"} <= set(worst)


def test_the_integrators_cluster_sum_is_the_derivative_of_their_roots_sum():
    """The 6-DOF A310's range and heading roots are a triple zero (x, y, ψ feed nothing
    back): no derivative per root (NaN), but the sum of the cluster's roots has one, which
    central differences of the sum of the three roots give (0 to rounding)."""
    deck = sf.load_deck(deck_path("a310.yaml"))
    cond = {"V": 250.0, "H": 4000.0, "phi": 0.3}
    params = ["mass.m", "aero.Cn.r", "aero.Cl.p"]
    op = sf.trim(sf.build_model(deck, "six_dof"), cond)
    sens = sensitivities(op, wrt=params)
    assert set(sens.repeated) == {"range", "heading"}
    for j, path in enumerate(params):
        p = op.model.param(path)
        h = 1e-5 * abs(p)
        sums = []
        for value in (p + h, p - h):
            modes = _pipeline(deck, "six_dof", cond, path, value)[1]
            sums.append(sum(modes["range"].eigenvalues + modes["heading"].eigenvalues).real)
        fd = (sums[0] - sums[1]) / (2 * h)
        for name in ("range", "heading"):
            assert sens.modes[f"{name}.cluster_sum"][j] == pytest.approx(fd, abs=1e-9 / abs(p))
            assert math.isnan(sens.modes[f"{name}.wn"][j])


# ------------------------------------------------------------------ the F-16
#: a dozen F-16 numbers: mass, inertia, the CG, span, table data the trim point uses (it
#: lies at α ∈ [0°, 5°], δe ∈ [−12°, 0°]: C_Z base[3] is α = 5°; C_m base (δe × α, stored
#: δe fastest) [2 + 5·3] is δe = 0°, α = 5°; the pitch-damping table C_mq [3] is α = 5°),
#: the roll and yaw damping tables' scales, C_Yβ and the turbine's military thrust
F16_PARAMS = [
    "mass.m",
    "mass.Iyy",
    "mass.Ixx",
    "mass.xcg",
    "geometry.b",
    "aero.CZ.tables.base.data[3]",
    "aero.Cm.tables.base.data[17]",
    "aero.Cm.tables.q.data[3]",
    "aero.Cl.tables.p.scale",
    "aero.Cn.tables.r.scale",
    "aero.CY.beta",
    "propulsion.turbine.military.scale",
]


def test_the_f16_tables_engine_and_split_short_period():
    """The F-16 (tabular aerodynamics, 6-DOF with the engine's power state) at 150 m/s,
    3000 m: every sensitivity, of the trim (power included), the modes (the short period is
    two real roots, one unstable: its time to double and root sum), |φ/β|, τ_R and the
    Level margins (the Dutch roll's Level 2 and its failed Level 1 limit)."""
    deck = sf.load_deck(deck_path("f16.yaml"))
    cond = {"V": 150.0, "H": 3000.0}
    worst, sens = _errors(deck, None, cond, F16_PARAMS)
    _assert_small(worst)
    alpha, elevator = math.degrees(sens.figures["trim.alpha"]), sens.figures["trim.elevator"]
    assert 0.0 < alpha < 5.0 and -12.0 < math.degrees(elevator) < 0.0  # (the cell above)
    assert {"trim.power", "short_period.time_to_double", "short_period.cluster_sum"} <= set(worst)
    assert {"dutch_roll.failed_margin", "dutch_roll.phi_beta", "tau_R"} <= set(worst)
    for path in F16_PARAMS[5:8]:  # the table entries move the modes, the base ones the trim
        j = sens.wrt.index(path)
        assert sens.modes["phugoid.wn"][j] != 0.0
        assert (sens.trim["alpha"][j] != 0.0) == (".base." in path)  # (C_mq·q̂: q̂ = 0 here)


# ------------------------------------------------------------------ units, the command line
def test_the_units_of_the_rows():
    """d(figure)/d(deck number) in the figure's unit over the number's (SI)."""
    model = sf.build_model(sf.load_deck(deck_path("a310.yaml")), "six_dof")
    wrt = ["mass.m", "mass.Izz", "geometry.c", "aero.Cn.r", "propulsion.alpha_F"]
    sens = sensitivities(sf.trim(model, V=250, H=4000), wrt=wrt)
    of = ["short_period.wn", "dutch_roll.margin", "short_period_frequency.margin"]
    of += ["CAP", "roll_mode.margin", "trim.alpha", "phugoid.period", "dutch_roll.phi_beta"]
    units = {(r["of"], r["wrt"]): r["unit"] for r in sens.rows([*of, "trim.throttle"])}
    assert units[("short_period.wn", "mass.m")] == "rad/s/kg"
    assert units[("short_period.wn", "mass.Izz")] == "rad/s/(kg m^2)"
    assert units[("dutch_roll.margin", "aero.Cn.r")] == "-"  # (ζ_d per a number of 1)
    assert units[("dutch_roll.margin", "mass.Izz")] == "1/(kg m^2)"
    assert units[("short_period_frequency.margin", "geometry.c")] == "g^-1 s^-2/m"
    assert units[("CAP", "mass.m")] == "1/(g s^2)/kg"
    assert units[("roll_mode.margin", "mass.m")] == "s/kg"
    assert units[("trim.alpha", "propulsion.alpha_F")] == "rad/rad"
    assert units[("trim.throttle", "geometry.c")] == "1/m"
    assert units[("phugoid.period", "aero.Cn.r")] == "s"
    assert units[("dutch_roll.phi_beta", "mass.m")] == "rad/rad/kg"


def test_the_command_line_gives_level_margins():
    cmd = [sys.executable, "-m", "symflight", "sensitivity", "aircraft/a310.yaml"]
    cmd += ["-c", "V=250", "-c", "H=4000", "--model", "six_dof"]
    cmd += ["--of", "dutch_roll.margin,short_period_damping.margin"]
    cmd += ["--wrt", "aero.Cn.r,mass.Izz,geometry.c", "--json"]
    run = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    rows = json.loads(run.stdout)["sensitivities"]
    units = {(r["of"], r["wrt"]): r["unit"] for r in rows}
    assert len(rows) == 6 and set(units) == {
        (of, wrt)
        for of in ("dutch_roll.margin", "short_period_damping.margin")
        for wrt in ("aero.Cn.r", "mass.Izz", "geometry.c")
    }
    assert units[("dutch_roll.margin", "mass.Izz")] == "1/(kg m^2)"
    assert units[("short_period_damping.margin", "geometry.c")] == "1/m"
    assert units[("dutch_roll.margin", "aero.Cn.r")] == "-"
    model = sf.build_model(sf.load_deck(deck_path("a310.yaml")), "six_dof")
    sens = sensitivities(sf.trim(model, V=250, H=4000), wrt=["aero.Cn.r", "mass.Izz", "geometry.c"])
    for r in rows:
        exact = sens.modes[r["of"]][sens.wrt.index(r["wrt"])]
        assert r["value"] == pytest.approx(float(exact), rel=1e-9)
    # (in level flight a lateral number does not move the short period)
    lateral = {r["wrt"]: r["value"] for r in rows if r["of"] == "short_period_damping.margin"}
    assert lateral["aero.Cn.r"] == pytest.approx(0.0, abs=1e-9)


def test_the_report_says_what_moves_each_level():
    """§7's verdict rows: per assessed verdict (in the report's own category and class) the
    deck numbers that move its deciding and failed margins most, by |p|·∂margin/∂p/|limit|."""
    from symflight.report.data import SENSITIVITY_ROWS, stability_report

    cond = {"V": 200.0, "H": 3000.0}
    report = stability_report(
        deck_path("mirage.yaml"),
        cond,
        category="B",
        airplane_class="IV",
        model="six_dof",
        responses=False,
    )
    verdicts = {v["criterion"]: v for v in report["flying_qualities"]["verdicts"]}
    entries = report["sensitivities"]["verdicts"]
    shown = {(e["criterion"], e["margin_of"]) for e in entries}
    for name, v in verdicts.items():
        if v["level"] is not None and v["margin"] is not None and math.isfinite(v["margin"]):
            assert (name, "margin") in shown
        if v.get("failed_margin") is not None:
            assert (name, "failed_margin") in shown
    model = sf.build_model(sf.load_deck(deck_path("mirage.yaml")), "six_dof")
    wrt = sorted({r["wrt"] for e in entries for r in e["rows"]})
    sens = sensitivities(sf.trim(model, cond), wrt=wrt, category="B", airplane_class="IV")
    for e in entries:
        v = verdicts[e["criterion"]]
        prefix = "" if e["margin_of"] == "margin" else "failed_"
        assert e["limit"] == v[f"{prefix}limit"] and e["margin"] == v[e["margin_of"]]
        assert e["margin"] == pytest.approx(sens.figures[f"{e['criterion']}.{e['margin_of']}"])
        assert 0 < len(e["rows"]) <= SENSITIVITY_ROWS
        effects = [abs(r["effect"]) for r in e["rows"]]
        assert effects == sorted(effects, reverse=True)
        for r in e["rows"]:
            j = sens.wrt.index(r["wrt"])
            d = float(sens.modes[r["of"]][j])
            assert r["value"] == pytest.approx(d, rel=1e-12)
            assert r["effect"] == pytest.approx(d * abs(sens.values[r["wrt"]]) / e["scale"])
            assert r["gain"] == ("increase" if d > 0 else "decrease")
    # Category B, not the deck's A: the short-period damping limits of Category B
    assert "Cat B" in verdicts["short_period_damping"]["limit"]
