"""Time responses: the CasADi integrator against the linear model, CSV, duration rule, CLI."""

from __future__ import annotations

import csv
import dataclasses
import math
import re

import numpy as np
import pytest

import symflight as sf
from symflight.analysis.modes import modal_response
from symflight.analysis.simulate import (
    Simulation,
    default_duration,
    nice_ceil,
    short_window,
    simulate,
    time_grid,
)
from symflight.cli import main
from symflight.errors import UsageError


@pytest.fixture(scope="module")
def a310():
    op = sf.trim(sf.build_model(sf.load_deck("aircraft/a310.yaml")), V=250, H=4000)
    lin = sf.linearize(op)
    return op, lin, sf.modes(lin)


def test_duration_rule_gives_400_s_for_the_a310_phugoid(a310):
    _, _, mode_list = a310
    phugoid = next(m for m in mode_list if m.name == "phugoid")
    assert phugoid.period == pytest.approx(112.5, abs=0.1)
    assert default_duration(mode_list) == 400.0  # 3.5 x 112.5 = 394 -> 400
    assert short_window(mode_list, 400.0) == 15.0  # 4 x 2.725 s = 10.9 -> 15


def test_duration_rule_for_the_vant_and_nice_numbers():
    op = sf.trim(sf.build_model(sf.load_deck("aircraft/vant.yaml")), V=33, H=500)
    mode_list = sf.modes(sf.linearize(op))
    # phugoid period 18.09 s -> 63.3 s -> 80 s
    assert default_duration(mode_list) == 80.0
    assert [nice_ceil(v) for v in (0.7, 1.0, 1.2, 2.6, 39, 394, 4100)] == [
        0.8,
        1.0,
        1.5,
        3.0,
        40.0,
        400.0,
        5000.0,
    ]
    with pytest.raises(ValueError):
        nice_ceil(0.0)


def test_time_grid_is_fine_then_coarse():
    t = time_grid(400.0, 15.0, fine=300, coarse=1200)
    assert t[0] == 0.0 and t[-1] == 400.0 and len(t) == 1501
    assert np.all(np.diff(t) > 0)
    assert np.diff(t)[0] == pytest.approx(0.05) and np.diff(t)[-1] == pytest.approx(385 / 1200)
    with pytest.raises(UsageError):
        time_grid(-1.0)


def test_small_perturbation_nonlinear_and_linear_agree(a310):
    """Δα(0) = 0.2°: every state within 0.5 % of its response amplitude (second-order error)."""
    op, lin, mode_list = a310
    sim = simulate(op, {"alpha": math.radians(0.2)}, lin=lin, mode_list=mode_list)
    assert sim.duration == 400.0
    rel = sim.relative_difference()
    assert max(rel.values()) < 5e-3, rel
    # the fast states agree far better than that
    assert rel["alpha"] < 1e-4 and rel["q"] < 1e-3
    # and the motion is real: α starts at +0.2° and the phugoid moves the altitude
    assert sim.deviation("alpha")[0] == pytest.approx(math.radians(0.2), rel=1e-12)
    assert sim.max_deviation()["H"] > 2.0


def test_large_perturbation_diverges_like_a_second_order_error(a310):
    """The nonlinear-linear gap grows with the square of the amplitude: its share doubles."""
    op, lin, mode_list = a310
    rel = {}
    for deg in (1.0, 2.0, 8.0):
        sim = simulate(op, {"alpha": math.radians(deg)}, lin=lin, mode_list=mode_list)
        rel[deg] = sim.relative_difference()
    for state in ("V", "H"):
        ratio = rel[2.0][state] / rel[1.0][state]
        assert 1.7 < ratio < 2.3, (state, ratio)
        assert rel[8.0][state] > 0.05  # 8°: the linear model is visibly off
    assert rel[8.0]["H"] > 4 * rel[1.0]["H"]


def test_linear_response_matches_the_core_modal_response(a310):
    op, lin, mode_list = a310
    x0 = {"alpha": math.radians(1.0), "V": 3.0}
    sim = simulate(op, x0, lin=lin, mode_list=mode_list)
    modal = modal_response(lin, x0, sim.t)
    scale = np.abs(modal.total).max(axis=0)
    err = np.abs(sim.linear - sim.trim - modal.total).max(axis=0) / scale
    assert err.max() < 1e-8, dict(zip(lin.state_names, err, strict=True))


def test_elevator_step_linear_response_reaches_the_linear_steady_state(a310):
    op, lin, _ = a310
    step = -math.radians(0.1)
    t = np.linspace(0.0, 30000.0, 3001)
    sim = simulate(op, steps={"elevator": step}, lin=lin, t=t)
    du = np.array([0.0, step])
    x_ss = -np.linalg.solve(lin.A, lin.B @ du)
    np.testing.assert_allclose(sim.linear[-1] - sim.trim, x_ss, rtol=1e-6, atol=1e-9)
    # the nonlinear run settles on a new equilibrium close to it (2nd-order difference)
    assert sim.nonlinear[-1, sim.index("alpha")] - sim.trim[sim.index("alpha")] == pytest.approx(
        x_ss[lin.state_names.index("alpha")], rel=0.05
    )
    np.testing.assert_allclose(sim.u, sim.u_trim + du)


def test_result_is_immutable_and_csv_has_names_units_and_values(a310, tmp_path):
    op, lin, mode_list = a310
    sim = simulate(op, {"alpha": math.radians(1.0)}, duration=20.0, lin=lin, mode_list=mode_list)
    assert isinstance(sim, Simulation)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sim.t = None  # type: ignore[misc]
    path = tmp_path / "sim.csv"
    sim.to_csv(path)
    with open(path) as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:6] == ["t [s]", "V [m/s]", "gamma [rad]", "q [rad/s]", "alpha [rad]", "H [m]"]
    assert rows[0][6] == "V_linear [m/s]" and rows[0][-2:] == ["throttle [-]", "elevator [rad]"]
    assert len(rows) == len(sim.t) + 1
    first = [float(v) for v in rows[1]]
    assert first[0] == 0.0
    assert first[4] == pytest.approx(op.states["alpha"] + math.radians(1.0), rel=1e-9)
    assert float(rows[-1][0]) == 20.0


def test_bad_names_are_usage_errors(a310):
    op, lin, _ = a310
    with pytest.raises(UsageError, match="unknown state 'alfa'; did you mean 'alpha'"):
        simulate(op, {"alfa": 0.01}, lin=lin)
    with pytest.raises(UsageError, match="unknown control"):
        simulate(op, steps={"rudder": 0.01}, lin=lin)
    with pytest.raises(UsageError, match="positive duration"):
        simulate(op, {"alpha": 0.01}, duration=0.0, lin=lin)


# ------------------------------------------------------------------- CLI
A310 = ["aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000"]


def test_cli_simulate_writes_csv_and_plot(tmp_path, capsys):
    out = tmp_path / "sim"
    rc = main(
        [
            "simulate",
            *A310,
            "--perturb",
            "alpha=2deg",
            "--duration",
            "400",
            "--step",
            "elevator=-0.1deg",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    text = capsys.readouterr().out
    assert "400 s" in text and "wrote" in text
    csv_file, png_file = out / "simulation.csv", out / "simulation.png"
    assert csv_file.stat().st_size > 10_000
    assert png_file.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png_file.stat().st_size > 20_000


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--perturb", "alfa=2deg"], "--perturb alfa=2deg: unknown state 'alfa'; did you mean"),
        (["--perturb", "alpha=2furlong"], "unknown unit 'furlong'"),
        (["--perturb", "V=3deg"], "expected a speed"),
        (["--step", "rudder=1deg"], "unknown control 'rudder'"),
        (["--perturb", "alpha=1deg", "--duration", "-5"], "expected a positive, finite time"),
        (["--perturb", "alpha=1deg", "--duration", "5 kg"], "expected a time"),
        ([], "nothing to simulate"),
    ],
)
def test_cli_simulate_bad_options_one_line_exit_2(extra, message, tmp_path, capsys):
    rc = main(["simulate", *A310, *extra, "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert rc == 2
    assert message in err
    assert err.count("\n") == 1 and err.startswith("symflight: error: ")


# ------------------------------------------------- trim trajectory, validity, cuts
def test_linear_response_carries_the_trim_trajectory():
    """--perturb x=100 in straight flight: the linear x is 100 + 250 t like the nonlinear one
    (it stayed at 100 m, "96 %"), and states that do not move show no relative error."""
    op = sf.trim(sf.build_model(sf.load_deck("aircraft/a310.yaml")), V=250, H=4000)
    lin = sf.linearize(op, states="V,gamma,q,alpha,H,x")
    sim = simulate(op, {"x": 100.0}, duration=10.0, lin=lin)
    j = sim.index("x")
    assert sim.linear[-1, j] == pytest.approx(op.states["x"] + 100.0 + 250.0 * 10.0, abs=1e-6)
    assert sim.nonlinear[-1, j] == pytest.approx(sim.linear[-1, j], abs=1e-6)
    assert sim.trim_rate[j] == pytest.approx(250.0, rel=1e-12)
    rel = sim.relative_difference()
    assert rel["x"] < 1e-9
    assert rel["V"] is None and rel["alpha"] is None and rel["H"] is None  # rounding only
    assert sim.max_deviation()["x"] == pytest.approx(100.0, abs=1e-6)


def test_six_dof_turn_heading_follows_the_trim_turn_rate():
    """In a 30° banked turn ψ moves at Ω = g tan φ / V: linear and nonlinear ψ agree (they
    were 100-40 000 % apart), and the trim rates come from f(x0, u0)."""
    m = sf.build_model(sf.load_deck("aircraft/a310.yaml"), "six_dof")
    op = sf.trim(m, V=250, H=4000, phi=math.radians(30))
    sim = simulate(op, {"beta": math.radians(0.2)}, duration=100.0)
    omega = sim.trim_rate[sim.index("psi")]
    assert omega == pytest.approx(9.80665 * math.tan(math.radians(30)) / 250.0, rel=2e-3)
    rel = sim.relative_difference()
    # x and y of the deviation turn with the trim's heading (Jacobian along the circle)
    assert rel["psi"] < 3e-3 and rel["x"] < 0.01 and rel["y"] < 0.01 and rel["beta"] < 1e-3
    assert sim.max_deviation()["x"] > 20.0 and sim.max_deviation()["y"] > 20.0  # real motion
    # the trim path itself: ψ0 + Ω t around a circle of radius V/Ω
    ref = sim.reference()
    assert ref[-1, sim.index("psi")] == pytest.approx(op.states["psi"] + 100.0 * omega, rel=1e-6)
    radius = np.hypot(*(ref[:, [sim.index("x"), sim.index("y")]] - ref[0, [9, 10]]).T).max()
    assert radius == pytest.approx(2 * 250.0 / omega * math.sin(min(omega * 100.0, math.pi) / 2),
                                   rel=1e-3)  # fmt: skip
    assert sim.max_deviation()["psi"] < math.radians(0.5)


def test_first_invalid_interpolates_the_crossing():
    from symflight.analysis.response_limits import first_invalid

    t = np.array([1.0, 2.0, 3.0])
    rows = np.array([[0.0, -4000.0], [0.0, -4800.0], [0.0, -5400.0]])
    rules = [(1, "min", -5000.0, False, "H < -5000 m")]
    k, cut = first_invalid(t, rows, rules, (0.0, np.array([0.0, -3000.0])))
    assert k == 2 and cut.reason == "H < -5000 m"
    assert cut.t == pytest.approx(2.0 + 200.0 / 600.0, rel=1e-12)
    assert first_invalid(t[:2], rows[:2], rules, (0.0, rows[0])) is None
    rows[0, 0] = np.nan
    k, cut = first_invalid(t, rows, rules, (0.0, rows[1]))
    assert k == 0 and cut.reason == "the state is not finite" and cut.t == 1.0


def test_six_dof_rudder_step_is_cut_where_it_leaves_the_atmosphere():
    """The A310 6-DOF report's 1° rudder step dives to H = -27 187 m at 417 m/s: now it ends
    where H passes the atmosphere's -5000 m, at t = 70.7 s of 400 s."""
    m = sf.build_model(sf.load_deck("aircraft/a310.yaml"), "six_dof")
    op = sf.trim(m, V=250, H=4000)
    sim = simulate(op, steps={"rudder": math.radians(1.0)})
    assert sim.cut is not None and sim.planned_duration == 400.0
    assert sim.cut.reason.startswith("H < -5000 m")
    assert sim.cut.t == pytest.approx(70.68, abs=0.05)
    assert sim.t[-1] <= sim.cut.t < sim.t[-1] + 0.35
    assert sim.nonlinear[:, sim.index("H")].min() >= -5000.0
    assert sim.warning == f"left the model's validity at t = {sim.cut.t:.4g} s: {sim.cut.reason}"
    assert sim.summary()["cut"]["t"] == sim.cut.t and len(sim.linear) == len(sim.t)


def test_a_failing_integrator_keeps_what_was_computed(a310, monkeypatch):
    """CVODES failing after t = 2 s: the points before it are kept, the cut says why."""
    from symflight.analysis import simulate as sim_mod

    op, lin, mode_list = a310
    real = sim_mod._Integration._call

    def failing(self, start, grid, x, u):
        if grid[-1] > 2.0 + 1e-9:
            raise RuntimeError('CVode returned "CV_TOO_MUCH_WORK". Consult CVODES documentation.')
        return real(self, start, grid, x, u)

    monkeypatch.setattr(sim_mod._Integration, "_call", failing)
    sim = simulate(op, {"alpha": math.radians(1.0)}, lin=lin, mode_list=mode_list)
    assert sim.t[-1] == pytest.approx(2.0, abs=1e-9) and len(sim.t) == 41
    assert sim.cut.t == pytest.approx(2.0, abs=1e-9)
    assert sim.cut.reason == "the integrator failed (CV_TOO_MUCH_WORK)"
    ref = simulate(op, {"alpha": math.radians(1.0)}, lin=lin, t=sim.t)
    np.testing.assert_allclose(sim.nonlinear, ref.nonlinear, rtol=1e-7, atol=1e-8)


def test_a_time_budget_cuts_the_run(a310):
    op, lin, mode_list = a310
    sim = simulate(op, {"alpha": 0.01}, lin=lin, mode_list=mode_list, budget=0.0)
    assert sim.cut.reason.startswith("stopped after") and 0 < sim.t[-1] < 400.0


@pytest.mark.parametrize(
    "perturb, message",
    [
        ({"q": 1e6}, "expected a perturbation of q from -360 deg/s to 360 deg/s"),
        ({"alpha": 4.0}, "expected a perturbation of alpha from -180 deg to 180 deg"),
        ({"V": 300.0}, "expected a perturbation of V from -250 m/s to 250 m/s (the trim speed)"),
    ],
)
def test_perturbations_are_range_checked(a310, perturb, message):
    op, lin, _ = a310
    with pytest.raises(UsageError, match=re.escape(message)):
        simulate(op, perturb, lin=lin)


def test_cli_simulate_q_1e6_is_refused_in_one_line(tmp_path, capsys):
    rc = main(["simulate", *A310, "--perturb", "q=1e6", "--duration", "5", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1
    assert err.startswith("symflight: error: --perturb q=1e6: expected a perturbation of q from")


def test_cli_simulate_six_dof_longitudinal_states_plots_them(tmp_path, capsys):
    """It ended in ``internal error: ValueError: bottom cannot be >= top``."""
    rc = main(
        ["simulate", "aircraft/a310.yaml", "--model", "six_dof", "-c", "V=250", "-c", "H=4000",
         "--states", "longitudinal", "--perturb", "V=1", "--duration", "5", "--out", str(tmp_path)]
    )  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    assert (tmp_path / "simulation.png").stat().st_size > 20_000


def test_cli_simulate_cut_response_warns_once_and_exits_0(tmp_path, capsys):
    rc = main(
        ["simulate", "aircraft/a310.yaml", "--model", "six_dof", "-c", "V=250", "-c", "H=4000",
         "--step", "rudder=1deg", "--duration", "100", "--out", str(tmp_path)]
    )  # fmt: skip
    captured = capsys.readouterr()
    assert rc == 0
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "symflight: warning: the response left the model's validity at t = 70.6"
    )
    assert "H < -5000 m" in lines[0] and "CVODES" not in captured.err.replace("(CVODES)", "")
    rows = list(csv.reader(open(tmp_path / "simulation.csv")))
    assert 70.0 < float(rows[-1][0]) < 70.7


def test_cli_simulate_nothing_integrated_exits_1(tmp_path, capsys, monkeypatch):
    from symflight.analysis import simulate as sim_mod

    def failing(self, start, grid, x, u):
        raise RuntimeError('CVode returned "CV_CONV_FAILURE".')

    monkeypatch.setattr(sim_mod._Integration, "_call", failing)
    rc = main(["simulate", *A310, "--perturb", "alpha=1deg", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1
    assert err == (
        "symflight: error: nothing could be integrated: left the model's validity at t = 0 s: "
        "the integrator failed (CV_CONV_FAILURE)\n"
    )


def test_cli_simulate_shows_a_dash_for_a_relative_error_of_rounding(tmp_path, capsys):
    rc = main(
        ["simulate", *A310, "--perturb", "x=100", "--states", "V,gamma,q,alpha,H,x",
         "--duration", "10", "--out", str(tmp_path)]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert rc == 0
    rows = {line.split()[0]: line for line in out.splitlines() if line.startswith("  ")}
    assert rows["V"].rstrip().endswith("—") and rows["x"].rstrip().endswith("0.00%")


def test_progress_is_shown_on_a_terminal_only():
    import io

    from symflight.cli.simulate_cmd import _Progress

    class Tty(io.StringIO):
        def isatty(self):
            return True

    tty, pipe = Tty(), io.StringIO()
    with _Progress(tty) as progress:
        progress(189.0, 420.0)
    assert tty.getvalue() == "\rintegrating:  45 % (t = 189 s of 420 s)\r\033[K"
    with _Progress(pipe) as progress:
        assert progress is None
    assert pipe.getvalue() == ""


def test_simulation_title_has_units_and_us_units_for_a_us_deck():
    from symflight.cli.simulate_cmd import condition_title

    assert condition_title({"V": 250.0, "H": 4000.0}) == "V=250 m/s, H=4000 m"
    assert condition_title({"V": 99.06, "H": 9144.0}, us=True) == (
        "V=99.06 m/s (325 ft/s), H=9144 m (30000 ft)"
    )


def test_verbose_lets_cvodes_speak_and_quiet_does_not(monkeypatch):
    import os

    from symflight.cli.quiet import VERBOSE_ENV, quiet

    monkeypatch.delenv(VERBOSE_ENV, raising=False)
    with quiet(enabled=False):
        assert os.environ[VERBOSE_ENV] == "1"
    assert VERBOSE_ENV not in os.environ
    with quiet(enabled=True):
        assert VERBOSE_ENV not in os.environ
