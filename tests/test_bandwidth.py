"""MIL-STD-1797A bandwidth and phase delay: closed-form crossings, Levels, derivatives."""

import math

import numpy as np
import pytest
from hq_checks import central_differences

import symflight as sf
from symflight.analysis.hq import bandwidth as bw
from symflight.analysis.hq.registry import HQ_CRITERIA, stack_of
from symflight.criteria.bandwidth_limits import BANDWIDTH_REGIONS, region_level, regions_for


def attitude(K, wn, zeta, extra_pole=None):
    """θ/F_s = K wn² / (s (s² + 2ζ wn s + wn²)) [· p/(s + p)] as (A, b, c, d), stacked N = 1."""
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -(wn**2), -2 * zeta * wn]])
    b, c = np.array([0.0, 0.0, K * wn**2]), np.array([1.0, 0.0, 0.0])
    if extra_pole is not None:
        A = np.pad(A, ((0, 1), (0, 1)))
        A[3, 3], A[:3, 3] = -extra_pole, [0.0, 0.0, 1.0]
        A[2, :3] *= 1.0
        b = np.array([0.0, 0.0, 0.0, K * wn**2 * extra_pole])
        c = np.array([1.0, 0.0, 0.0, 0.0])
    return A[None], b[None], c[None], np.zeros(1)


def reference(K, wn, zeta, tau):
    """ω_180, ω_BW,phase, ω_BW,gain, τ_p of K wn² e^(−τs)/(s(s² + 2ζ wn s + wn²)) from the
    closed-form phase and gain, each crossing by Brent's method to 1e-15."""
    from scipy.optimize import brentq

    def phase(w):
        return -math.pi / 2 - math.atan2(2 * zeta * wn * w, wn**2 - w**2) - w * tau

    def gain(w):
        return K * wn**2 / (w * math.hypot(wn**2 - w**2, 2 * zeta * wn * w))

    opts = {"xtol": 1e-15, "rtol": 4 * np.finfo(float).eps}
    w180 = brentq(lambda w: phase(w) + math.pi, 0.5 * wn, 3 * wn, **opts)
    wph = brentq(lambda w: phase(w) + 3 * math.pi / 4, 0.05, w180, **opts)
    wg = brentq(lambda w: gain(w) - 10 ** (6 / 20) * gain(w180), 0.05 * wn, w180, **opts)  # 6 dB
    tau_p = -(phase(2 * w180) + math.pi) / (2 * w180)
    return w180, wph, wg, tau_p


@pytest.mark.parametrize(
    ("K", "wn", "zeta", "tau", "gain_limited"),
    [(1.0, 4.0, 0.7, 0.05, False), (1.0, 3.0, 0.15, 0.02, True)],
)
def test_crossings_of_an_analytic_response_with_an_exact_delay(K, wn, zeta, tau, gain_limited):
    A, b, c, d = attitude(K, wn, zeta)
    got = bw.crossings(bw.factor(A, b, c, d, delay=tau), 0.05, 1000.0)
    w180, wph, wg, tau_p = reference(K, wn, zeta, tau)
    for name, want in (
        ("omega_180", w180),
        ("omega_bw_phase", wph),
        ("omega_bw_gain", wg),
        ("tau_p", tau_p),
    ):
        assert got[name][0] == pytest.approx(want, rel=1e-9), name
    assert bool(got["gain_limited"][0]) is gain_limited
    assert got["omega_bw"][0] == pytest.approx(min(wg, wph), rel=1e-9)
    g180 = 20 * math.log10(K * wn**2 / (w180 * math.hypot(wn**2 - w180**2, 2 * zeta * wn * w180)))
    assert got["gain_180"][0] == pytest.approx(g180, rel=1e-9)


def test_phase_that_never_reaches_minus_180():
    # K a/(s (s + a)): the phase tends to −180° from above; ω_BW,phase = a exactly, τ_p = 0
    a = 2.5
    A = np.array([[[0.0, 1.0], [0.0, -a]]])
    got = bw.crossings(bw.factor(A, np.array([[0.0, a]]), np.array([[1.0, 0.0]]), np.zeros(1)))
    assert got["omega_bw_phase"][0] == pytest.approx(a, rel=1e-12)
    assert got["omega_bw"][0] == pytest.approx(a, rel=1e-12)
    assert got["tau_p"][0] == 0.0
    assert np.isnan(got["omega_180"][0]) and np.isnan(got["omega_bw_gain"][0])


def test_a_lightly_damped_mode_between_grid_points_keeps_the_branch():
    # ζ = 0.002: the pair's 180° happens within 0.4 % of ω_n, far less than a grid step
    A, b, c, d = attitude(1.0, 5.0, 0.002, extra_pole=40.0)
    f = bw.factor(A, b, c, d)
    got = bw.crossings(f, 0.1, 1000.0, grid=41)
    w = np.array([[4.9, 5.1]])
    phase = f.phase(w)[0][0]
    want = -np.pi / 2 - np.arctan2(2 * 0.002 * 5.0 * w[0], 25.0 - w[0] ** 2) - np.arctan(w[0] / 40)
    np.testing.assert_allclose(phase, want, rtol=1e-12)
    assert 4.9 < got["omega_180"][0] < 5.1


@pytest.mark.parametrize("category", ["A", "C"])
def test_levels_on_either_side_of_each_boundary(category):
    rows = regions_for(BANDWIDTH_REGIONS, "pitch", category)
    l1, l2 = (
        (rows[0].points[0][0], rows[0].points[2][1]),
        (rows[1].points[0][0], rows[1].points[2][1]),
    )
    eps = 1e-9
    cases = [
        ((l1[0] + eps, 0.0), 1), ((l1[0] - eps, 0.0), 2),
        ((l1[0] + 1.0, l1[1] - eps), 1), ((l1[0] + 1.0, l1[1] + eps), 2),
        ((l2[0] + eps, l1[1] + 0.01), 2), ((l2[0] - eps, 0.0), 4),
        ((l2[0] + 1.0, l2[1] - eps), 2), ((l2[0] + 1.0, l2[1] + eps), 4),
        ((l1[0], l1[1]), 1), ((np.nan, 0.1), np.nan),
    ]  # fmt: skip
    x = np.array([p[0] for p, _ in cases])
    y = np.array([p[1] for p, _ in cases])
    want = np.array([lv for _, lv in cases], dtype=float)
    np.testing.assert_array_equal(region_level(rows, x, y), want)
    assert np.isnan(region_level(regions_for(BANDWIDTH_REGIONS, "pitch", "B"), 7.0, 0.05))


@pytest.fixture(scope="module")
def f16():
    model = sf.build_model(sf.load_deck("aircraft/f16_sas.yaml"))
    return [sf.linearize(sf.trim(model, V=V, H=0.0)) for V in (153.0096, 180.0)]


def test_one_point_equals_its_point_in_a_stack(f16):
    both = bw.compute(stack_of(f16, category="A"), {})
    for k, lin in enumerate(f16):
        one = bw.compute(stack_of([lin], category="A"), {})
        for name, value in one.items():
            np.testing.assert_allclose(value[0], both[name][k], rtol=1e-12, equal_nan=True)
    assert HQ_CRITERIA["bandwidth"].compute is bw.compute


def test_derivatives_equal_central_differences(f16):
    stack = stack_of(f16, category="A")
    values = bw.compute(stack, {})
    rng = np.random.default_rng(21)
    mats = (stack.A, stack.B, stack.C, stack.D)
    dirs = tuple(rng.standard_normal((*M.shape, 2)) * np.abs(M)[..., None] for M in mats)
    got = bw.derivative(stack, values, dirs, {})
    fds = central_differences(bw.compute, stack, dirs, {})
    for k in range(2):
        for name, deriv in got.items():
            fd = fds[name][..., k]
            scale = np.abs(values[name]) + 1e-3
            np.testing.assert_allclose(deriv[:, k] / scale, fd / scale, atol=1e-6, err_msg=name)


def exact_delay_response(lin, tau, omega):
    """θ/F_s of the F-16 SAS with e^(−sτ) exactly at the elevator actuator's input (where
    the deck's Padé delay sits: the pilot's command and the laws' both delayed)."""
    A, B = np.asarray(lin.A, float), np.asarray(lin.B, float)
    act = lin.state_names.index("elevator.actuator")
    j = lin.input_names.index("elevator")
    rest = A.copy()
    rest[act] = 0.0
    rest[act, act] = A[act, act]
    loop = A - rest  # the actuator's input: the laws' feedback
    sign = -1.0  # the pilot's sign of this deck (aft stick: negative elevator)
    th = lin.state_names.index("theta")
    n = A.shape[0]
    out = []
    for w in omega:
        e = np.exp(-1j * w * tau)
        x = np.linalg.solve(1j * w * np.eye(n) - rest - e * loop, sign * e * B[:, j])
        out.append(x[th])
    return np.array(out)


def test_pade_phase_delay_against_the_exact_delay(f16):
    from scipy.optimize import brentq

    pade = sf.linearize(
        sf.trim(sf.build_model(sf.load_deck("aircraft/f16_sas.yaml",
                                            {"controls.elevator.delay": "0.02 s"})),
                V=153.0096, H=0.0)
    )  # fmt: skip
    got = bw.compute(stack_of([pade], category="A"), {})
    assert got["bandwidth.pade_states"][0] == 2.0  # controls.elevator.delay: order 2
    w = np.logspace(-1, 2, 30001)
    G = exact_delay_response(f16[0], 0.02, w)
    lowG = exact_delay_response(f16[0], 0.0, np.array([1.0]))
    s = bw.stack_siso(stack_of([f16[0]]), "pitch", "theta")
    ref = s[2][0] @ np.linalg.solve(1j * np.eye(s[0].shape[1]) - s[0][0], s[1][0])
    assert abs(lowG[0] - ref) < 1e-12 * abs(ref)  # the construction, without delay
    phase = np.unwrap(np.angle(G))
    f0 = bw.factor(*s)
    phase += f0.phase(np.array([w[0]]))[0][0] - phase[0]  # the same branch at 0.1 rad/s
    i = np.argmax(phase <= -np.pi)

    def ph(x):
        return np.interp(x, w, phase) + np.pi

    w180 = brentq(ph, w[i - 1], w[i])
    tau_p = -(np.interp(2 * w180, w, phase) + np.pi) / (2 * w180)
    assert got["bandwidth.pitch.omega_180"][0] == pytest.approx(w180, rel=1e-3)
    assert got["bandwidth.pitch.tau_p"][0] == pytest.approx(tau_p, abs=2e-4)
    print(f"Padé(2): ω_180 {got['bandwidth.pitch.omega_180'][0]:.5f}, τ_p "
          f"{got['bandwidth.pitch.tau_p'][0]:.5f}; exact: {w180:.5f}, {tau_p:.5f}")  # fmt: skip


def test_figure_marks_the_constructions(f16):
    from symflight.report import figures_bandwidth

    stack = stack_of(f16[:1], category="A")
    values = bw.compute(stack, {})
    fig = figures_bandwidth.figure(stack, values, {})
    phase_ax = fig.axes[2]
    xs = {round(float(line.get_xdata()[0]), 9) for line in phase_ax.lines[1:]}
    for name in ("omega_180", "omega_bw_phase", "omega_bw_gain"):
        assert round(float(values[f"bandwidth.pitch.{name}"][0]), 9) in xs
    assert round(2 * float(values["bandwidth.pitch.omega_180"][0]), 9) in xs


def analytic_stack(K, wn, zeta, extra_pole):
    """θ/F_s = K wn² p/(s (s² + 2ζ wn s + wn²)(s + p)) as a Stack (states θ, q, q̇, lag)."""
    from symflight.analysis.hq.registry import Stack

    A, b, _, _ = attitude(K, wn, zeta, extra_pole=extra_pole)
    names = ("theta", "q", "qdot", "lag")
    return Stack(A=A, B=b[..., None], C=np.eye(4)[None], D=np.zeros((1, 4, 1)),
                 state_names=names, input_names=("elevator",), output_names=names,
                 category="A")  # fmt: skip


@pytest.mark.parametrize(("zeta", "limited"), [(0.15, 1.0), (0.7, 0.0)])
def test_derivatives_gain_and_phase_limited(zeta, limited):
    stack = analytic_stack(1.0, 3.0, zeta, 30.0)
    values = bw.compute(stack, {})
    assert values["bandwidth.pitch.gain_limited"][0] == limited
    rng = np.random.default_rng(5)
    mats = (stack.A, stack.B, stack.C, stack.D)
    dirs = tuple(rng.standard_normal((*M.shape, 3)) * (M != 0)[..., None] for M in mats)
    got = bw.derivative(stack, values, dirs, {})
    fds = central_differences(bw.compute, stack, dirs, {})
    for k in range(3):
        for name in ("omega_180", "omega_bw_gain", "omega_bw_phase", "omega_bw", "tau_p"):
            key = f"bandwidth.pitch.{name}"
            fd = fds[key][..., k]
            assert got[key][0, k] == pytest.approx(fd[0], rel=1e-6, abs=1e-9), name


def test_bad_options_end_in_one_line():
    from symflight.errors import UsageError

    stack = analytic_stack(1.0, 3.0, 0.7, 30.0)
    for options in ({"omega_low": 10.0, "omega_high": 1.0}, {"omega_low": "x"}, {"grid": 5}):
        with pytest.raises(UsageError, match="bandwidth options"):
            bw.compute(stack, options)
    assert bw.compute(stack, {})["bandwidth.pade_states"][0] == 0.0


@pytest.mark.parametrize("axis", ["pitch", "roll"])
def test_factored_response_equals_the_direct_solve(f16, axis):
    from symflight.analysis.frequency import evaluate, transfer_function, unwrapped_phase

    A, b, c, d = bw.stack_siso(stack_of(f16[:1]), axis, bw.ATTITUDE[axis])
    f = bw.factor(A, b, c, d)
    w = np.logspace(-2, 2, 200)
    G = evaluate(A[0], b[0][:, None], c[0][None, :], np.array([[d[0]]]), w)[:, 0, 0]
    mine = np.exp(f.log_gain(w[None, :])[0][0] + 1j * f.phase(w[None, :])[0][0])
    np.testing.assert_allclose(mine, G, rtol=1e-9)
    # the branch: that of symflight freq's unwrapped phase (from its first point)
    ref = unwrapped_phase(G, w, transfer_function(A[0], b[0], c[0], d[0]))
    np.testing.assert_allclose(f.phase(w[None, :])[0][0], ref, atol=1e-9)
