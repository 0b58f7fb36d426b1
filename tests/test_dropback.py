"""Gibson's dropback: exact pulse responses against closed forms, the long-pulse limit."""

import cmath
import math

import numpy as np
import pytest
from hq_checks import central_differences
from scipy import linalg
from scipy.optimize import brentq

import symflight as sf
from symflight.analysis.hq import dropback as db
from symflight.analysis.hq.registry import HQ_CRITERIA, Stack, stack_of
from symflight.criteria.bandwidth_limits import region_level
from symflight.criteria.dropback_limits import DROPBACK_REGIONS

K, T2, ZETA, WN = 2.0, 1.4, 0.6, 3.0


def short_period_stack(K=K, T2=T2, zeta=ZETA, wn=WN):
    """q/F_s = K(s + 1/T2)/(s² + 2ζωs + ω²), θ̇ = q: states (x1, x2, θ), outputs q, θ."""
    A = np.array([[0.0, 1.0, 0.0], [-(wn**2), -2 * zeta * wn, 0.0], [0.0, 0.0, 0.0]])
    cq = np.array([K / T2, K, 0.0])
    A[2, :2] = cq[:2]  # θ̇ = q
    B = np.array([[0.0], [1.0], [0.0]])
    C = np.vstack([cq, [0.0, 0.0, 1.0]])
    return Stack(A=A[None], B=B[None], C=C[None], D=np.zeros((1, 2, 1)),
                 state_names=("x1", "x2", "theta"), input_names=("elevator",),
                 output_names=("q", "theta"))  # fmt: skip


def closed_form(T, after, K=K, T2=T2, zeta=ZETA, wn=WN):
    """Residues of H(s)/s and H(s)/s² (H = q/F_s): q_ss, q_peak, dropback of a pulse."""
    a = 1 / T2
    p = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    H0 = K * a / wn**2
    dH0 = K / wn**2 - K * a * 2 * zeta * wn / wn**4

    def q_step(t):
        return H0 + 2 * (K * (p + a) / (p * (p - p.conjugate())) * cmath.exp(p * t)).real

    def theta_step(t):
        return (
            H0 * t + dH0 + 2 * (K * (p + a) / (p**2 * (p - p.conjugate())) * cmath.exp(p * t)).real
        )

    def impulse(t):
        return 2 * (K * (p + a) / (p - p.conjugate()) * cmath.exp(p * t)).real

    t = np.linspace(1e-6, T, 20001)
    k = int(np.argmax([q_step(x) for x in t]))
    tp = brentq(impulse, t[k - 1], t[k + 1], xtol=1e-15) if 0 < k < t.size - 1 else T
    dropback = theta_step(T) - (theta_step(T + after) - theta_step(after))
    return q_step(T), max(q_step(tp), q_step(T)), dropback


@pytest.mark.parametrize(("pulse", "after"), [(1.5, 2.0), (4.0, 3.0)])
def test_pulse_response_against_the_closed_form(pulse, after):
    got = db.compute(short_period_stack(), {"pulse": pulse, "after": after})
    q_ss, q_peak, dropback = closed_form(pulse, after)
    assert got["dropback.q_ss"][0] == pytest.approx(q_ss, rel=1e-9)
    assert got["dropback.qpeak_ratio"][0] == pytest.approx(q_peak / q_ss, rel=1e-9)
    assert got["dropback.dropback_ratio"][0] == pytest.approx(dropback / q_ss, rel=1e-9)
    assert got["dropback.q_overshoot"][0] == pytest.approx(q_peak / q_ss - 1, rel=1e-9)


def test_long_pulse_tends_to_the_classical_result():
    # DB/q_ss → T_θ2 − 2ζ/ω: residual transient e^(−ζω·30) ≈ 3e-24
    got = db.compute(short_period_stack(), {"pulse": 30.0, "after": 30.0})
    assert got["dropback.dropback_ratio"][0] == pytest.approx(T2 - 2 * ZETA / WN, rel=1e-9)


def test_default_pulse_is_five_slowest_time_constants():
    got = db.compute(short_period_stack(), {})
    assert got["dropback.pulse"][0] == pytest.approx(5.0 / (ZETA * WN), rel=1e-12)


def test_expm_equals_scipy():
    lin = sf.linearize(sf.trim(sf.build_model(sf.load_deck("aircraft/f16_sas.yaml")),
                               V=153.0096, H=0.0))  # fmt: skip
    A = np.asarray(lin.A, float)
    for t in (0.01, 3.85):
        want = linalg.expm(A * t)
        got = db.expm((A * t)[None])[0]
        assert np.max(np.abs(got - want)) <= 1e-12 * np.max(np.abs(want))


def test_levels_on_either_side_of_the_satisfactory_region():
    x = np.array([0.0, -1e-9, 0.25, 0.25 + 1e-9, 0.1, 0.1, np.nan])
    y = np.array([1.0, 1.5, 2.0, 2.0, 3.0, 3.0 + 1e-9, 1.5])
    np.testing.assert_array_equal(region_level(DROPBACK_REGIONS, x, y), [1, 2, 1, 2, 1, 2, np.nan])


def test_one_point_equals_its_point_in_a_stack():
    model = sf.build_model(sf.load_deck("aircraft/f16_sas.yaml"))
    lins = [sf.linearize(sf.trim(model, V=V, H=0.0)) for V in (153.0096, 180.0)]
    both = db.compute(stack_of(lins), {})
    for k, lin in enumerate(lins):
        one = db.compute(stack_of([lin]), {})
        for name, value in one.items():
            np.testing.assert_allclose(value[0], both[name][k], rtol=1e-12)
    assert HQ_CRITERIA["dropback"].compute is db.compute


def test_time_history_and_figure_agree_with_the_values():
    from symflight.report import figures_dropback

    stack = short_period_stack()
    values = db.compute(stack, {"pulse": 1.5, "after": 2.0})
    h = db.time_history(stack, {"pulse": 1.5, "after": 2.0}, samples=300)
    q_ss, q_peak, dropback = closed_form(1.5, 2.0)
    assert h["q"][300] == pytest.approx(q_ss, rel=1e-9)  # the release
    assert h["theta"][300] - h["theta"][-1] == pytest.approx(dropback, rel=1e-9)
    assert h["q"].max() <= q_peak * (1 + 1e-12)
    fig = figures_dropback.figure(stack, values, {"pulse": 1.5, "after": 2.0})
    point = fig.axes[1].lines[-1]
    assert float(point.get_xdata()[0]) == values["dropback.dropback_ratio"][0]


@pytest.mark.parametrize("options", [{}, {"pulse": 2.0, "after": 1.5}])
def test_derivatives_equal_central_differences(options):

    model = sf.build_model(sf.load_deck("aircraft/f16_sas.yaml"))
    stack = stack_of([sf.linearize(sf.trim(model, V=V, H=0.0)) for V in (153.0096, 180.0)])
    values = db.compute(stack, options)
    rng = np.random.default_rng(8)
    mats = (stack.A, stack.B, stack.C, stack.D)
    dirs = tuple(rng.standard_normal((*M.shape, 2)) * np.abs(M)[..., None] for M in mats)
    got = db.derivative(stack, values, dirs, options)
    fds = central_differences(db.compute, stack, dirs, options)
    for k in range(2):
        for name, deriv in got.items():
            fd = fds[name][..., k]
            scale = np.abs(values[name]) + 1e-3
            np.testing.assert_allclose(deriv[:, k] / scale, fd / scale, atol=1e-6, err_msg=name)
    assert HQ_CRITERIA["dropback"].derivative is db.derivative


def test_longitudinal_theta_is_gamma_plus_alpha():
    # the longitudinal model holds no θ: θ = γ + α; its pitch criteria equal the 6-DOF's
    from symflight.analysis.hq import bandwidth as bw

    deck = sf.load_deck("aircraft/a310.yaml")
    out = []
    for model in ("longitudinal", "six_dof"):
        stack = stack_of([sf.linearize(sf.trim(sf.build_model(deck, model), V=250.0, H=4000.0))])
        out.append({**bw.compute(stack, {}), **db.compute(stack, {})})
    assert "theta" not in sf.build_model(deck, "longitudinal").spec.state_names
    for name in ("bandwidth.pitch.omega_bw_phase", "dropback.dropback_ratio",
                 "dropback.qpeak_ratio", "dropback.q_ss"):  # fmt: skip
        assert out[0][name][0] == pytest.approx(out[1][name][0], rel=1e-10), name


def test_the_short_term_response_holds_the_speed_and_ignores_coupled_lateral_roots():
    """On the scheduled F-16 SAS at 300 ft/s, 30 000 ft the phugoid (0.14 rad/s) is within
    the hold: with the speed free it pulls q back to 0.1 % of the input before release
    (DB/q_ss in the thousands); held (the default) the short-term response has a steady
    rate. At 502 ft/s the yaw damper's washout root, coupled in by the engine at 1e-9 of the
    short period, no longer sets the pulse (5/σ of the short period, 1.86 s)."""
    from symflight.analysis.hq.assess import handling_qualities

    deck = sf.load_deck("aircraft/f16_sas_scheduled.yaml")
    op = sf.trim(sf.build_model(deck), V=91.44, H=9144.0)
    held = handling_qualities(op, "dropback").values
    free = handling_qualities(op, "dropback", {"dropback": {"speed": "free"}}).values
    assert free["dropback.q_ss"][0] < 2e-3 and free["dropback.dropback_ratio"][0] > 100
    assert held["dropback.q_ss"][0] == pytest.approx(0.1488, abs=1e-4)
    assert held["dropback.dropback_ratio"][0] == pytest.approx(4.388, abs=1e-3)
    op = sf.trim(sf.build_model(sf.load_deck("aircraft/f16_sas.yaml")), V=153.0096, H=0.0)
    v = handling_qualities(op, "dropback").values
    sp = next(m for m in sf.modes(sf.linearize(op)) if m.name == "short_period")
    assert v["dropback.pulse"][0] == pytest.approx(5.0 / -sp.eigenvalues[0].real, rel=2e-3)


def test_the_peak_from_the_modes_equals_the_stepped_one_and_a_defective_point_is_stepped():
    # the F-16 SAS at two speeds: q on the hold's instants from A = V Λ V⁻¹ against exact
    # steps by e^(A h) (the default without an eigen-decomposition)
    model = sf.build_model(sf.load_deck("aircraft/f16_sas.yaml"))
    stack = stack_of([sf.linearize(sf.trim(model, V=V, H=0.0)) for V in (153.0096, 250.0)])
    A, b, c_t, c_q, d_q, auto, _, slowest = db._pitch(stack, {})
    eig = slowest[:3]
    modal = db.pulse_response(A, b, c_t, c_q, d_q, auto, auto, eig=eig)
    stepped = db.pulse_response(A, b, c_t, c_q, d_q, auto, auto)
    for name, value in stepped.items():
        np.testing.assert_allclose(modal[name], value, rtol=1e-12, atol=0, err_msg=name)
    # a Jordan block (a repeated pole, V singular): the modal path is refused there
    J = np.array([[[-2.0, 1.0], [0.0, -2.0]]])
    lam, V = np.linalg.eig(J)
    W = np.linalg.inv(V)
    assert not np.linalg.norm(V) * np.linalg.norm(W) <= db.MODAL_CONDITION
    bj, cj, dj = np.array([[0.0, 1.0]]), np.array([[1.0, 0.0]]), np.zeros(1)
    eigj = (lam, V, W)
    got = db.pulse_response(J, bj, cj, cj, dj, np.array([3.0]), np.array([1.0]), eig=eigj)
    # q = x1, the step response of 1/(s + 2)²: 1/4 − (1/4 + t/2) e^(−2t), rising to the
    # release at t = 3
    assert got["q_peak"][0] == pytest.approx(0.25 - 1.75 * math.exp(-6.0), rel=1e-12)
