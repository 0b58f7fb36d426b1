"""Lower-order equivalent systems (issue 21 items 1-2): fits, Levels and derivatives.

References are independent of the code under test: exact transfer functions times an
exact delay evaluated directly, python-control's poles and zeros of the two-state
short-period model, scipy.signal.freqs for the MUAD envelopes, the specification's rows
applied by hand, central differences of the whole computation.
"""

import control
import numpy as np
import pytest
from scipy import signal

import symflight as sf
from symflight.analysis.hq import fit as fit_module
from symflight.analysis.hq import loes
from symflight.analysis.hq.fit import STATUS, fit
from symflight.analysis.hq.registry import HQ_CRITERIA, Stack, stack_of
from symflight.criteria import equivalent_delay_limits as edl
from symflight.criteria.registry import CRITERIA

OMEGA = np.logspace(-1, 1, 20)
S = 1j * OMEGA


def _second(zeta, w):
    return S**2 + 2 * zeta * w * S + w**2


# ----------------------------------------------------------- exactly a LOES: recovered
PITCH_CASES = [  # K, 1/T_theta2, zeta, omega, tau
    (2.0, 1.3, 0.6, 3.0, 0.08),
    (0.5, 0.7, 0.3, 1.5, 0.0),
    (5.0, 2.0, 0.9, 6.0, 0.15),
    (1.2, 0.9, 0.45, 2.5, 0.25),
]


def _start_from(theta, factors):
    """A warm start as the modes would give it: off by the given factors, τ from 0."""
    start = np.array(theta, float) * factors
    return start[None, :]


@pytest.mark.parametrize("theta", PITCH_CASES)
def test_exact_pitch_loes_is_recovered(theta):
    K, z, zeta, w, tau = theta
    G = K * (S + z) * np.exp(-tau * S) / _second(zeta, w)
    result = fit(loes.FORMS["pitch"], [G[None]], OMEGA, _start_from(theta, [1.3, 0.8, 1.2, 0.9, 0]))
    assert result.status[0] == 0
    np.testing.assert_allclose(result.theta[0], theta, rtol=0, atol=1e-8)
    assert result.mismatch[0] < 1e-10


@pytest.mark.parametrize("theta", [(40.0, 3.5, 0.05), (2.7, 0.7, 0.0), (8.0, 1.5, 0.2)])
def test_exact_roll_loes_is_recovered(theta):
    K, a, tau = theta
    G = K * np.exp(-tau * S) / (S + a)
    result = fit(loes.FORMS["roll"], [G[None]], OMEGA, _start_from(theta, [0.7, 1.3, 0]))
    assert result.status[0] == 0
    np.testing.assert_allclose(result.theta[0], theta, rtol=0, atol=1e-8)
    assert result.mismatch[0] < 1e-10


def test_exact_coupled_roll_and_dutch_roll_loes_are_recovered():
    theta = (2.7, 1.4, 0.06, 0.3, 2.0, 0.12, 2.4)  # K, 1/tau_R, tau, zeta_phi, w_phi, zeta_d, w_d
    K, a, tau, zp, wp, zd, wd = theta
    G = K * _second(zp, wp) * np.exp(-tau * S) / ((S + a) * _second(zd, wd))
    start = _start_from(theta, [0.8, 1.2, 0, 1.3, 0.9, 0.8, 1.05])
    result = fit(loes.FORMS["roll_coupled"], [G[None]], OMEGA, start)
    assert result.status[0] == 0
    np.testing.assert_allclose(result.theta[0], theta, rtol=0, atol=1e-8)
    assert result.mismatch[0] < 1e-10
    theta = (-3.7, 0.38, 3.0, 0.11)  # K < 0: right pedal, nose right, beta negative
    K, zeta, w, tau = theta
    G = K * np.exp(-tau * S) / _second(zeta, w)
    result = fit(loes.FORMS["dutch_roll"], [G[None]], OMEGA, _start_from(theta, [0.8, 1.4, 0.9, 0]))
    assert result.status[0] == 0
    np.testing.assert_allclose(result.theta[0], theta, rtol=0, atol=1e-8)
    assert result.mismatch[0] < 1e-10


def test_exact_simultaneous_pitch_loes_is_recovered():
    theta = (2.0, 1.3, 0.6, 3.0, 0.08, 0.4)  # ..., K_nz
    K, z, zeta, w, tau, Kn = theta
    q = K * (S + z) * np.exp(-tau * S) / _second(zeta, w)
    nz = Kn * np.exp(-tau * S) / _second(zeta, w)
    start = _start_from(theta, [1.3, 0.8, 1.2, 0.9, 0, 0.7])
    result = fit(loes.FORMS["pitch_nz"], [q[None], nz[None]], OMEGA, start)
    assert result.status[0] == 0
    np.testing.assert_allclose(result.theta[0], theta, rtol=0, atol=1e-8)
    assert result.mismatch[0] < 1e-10


def test_bounded_iterations_give_a_status_never_a_hang():
    K, z, zeta, w, tau = PITCH_CASES[0]
    G = (K * (S + z) * np.exp(-tau * S) / _second(zeta, w))[None]
    result = fit(
        loes.FORMS["pitch"],
        [G],
        OMEGA,
        _start_from(PITCH_CASES[0], [2, 0.5, 1.5, 0.5, 0]),
        max_iter=2,
    )
    assert result.status[0] == 1 and STATUS[1] == "iteration limit reached"
    assert np.isnan(result.theta).all() and np.isnan(result.mismatch[0])
    nothing = fit(loes.FORMS["pitch"], [G], OMEGA, np.full((1, 5), np.nan))
    assert nothing.status[0] == 2


# ------------------------------------------------------- stacks built in the tests
def _stack(A, B, states, inputs, V=200.0, category="B", airplane_class="I"):
    """One-point stack whose outputs are the states."""
    A, B = np.asarray(A, float)[None], np.asarray(B, float)[None]
    n, m = A.shape[1], B.shape[2]
    return Stack(
        A=A,
        B=B,
        C=np.eye(n)[None],
        D=np.zeros((1, n, m)),
        state_names=tuple(states),
        input_names=tuple(inputs),
        output_names=tuple(states),
        condition={"V": np.array([V]), "H": np.array([0.0])},
        category=category,
        airplane_class=airplane_class,
    )


def _short_period(z, zeta, w, K):
    """(alpha, q) with q/delta = K (s + z)/(s^2 + 2 zeta w s + w^2) exactly."""
    a22 = z - 2 * zeta * w
    return [[-z, 1.0], [-z * a22 - w**2, a22]], [[0.0], [K]]


def test_a_bare_two_state_short_period_is_its_own_loes():
    """The (alpha, q) part of the bare A310's 6-DOF model: q/F_s exactly second order, so
    its LOES is its own mode and zero, with no delay (python-control as the reference)."""
    lin = sf.linearize(
        sf.trim(sf.build_model(sf.load_deck("aircraft/a310.yaml"), "six_dof"), V=250.0, H=4000.0)
    )
    idx = [lin.state_names.index(s) for s in ("alpha", "q")]
    A = lin.A[np.ix_(idx, idx)]
    B = lin.B[idx][:, [lin.input_names.index("elevator")]]
    v = loes.compute(_stack(A, B, ("alpha", "q"), ("elevator",), V=250.0), {})
    sys = control.ss(A, B, [[0.0, 1.0]], [[0.0]])
    pole = sys.poles()[np.argmax(sys.poles().imag)]
    zero = sys.zeros()
    assert v["loes.pitch.status"][0] == 0
    assert v["loes.pitch.mismatch"][0] < 1e-10
    assert abs(v["loes.pitch.tau_e"][0]) < 1e-10
    assert v["loes.pitch.omega_sp"][0] == pytest.approx(abs(pole), rel=1e-8)
    assert v["loes.pitch.zeta_sp"][0] == pytest.approx(-pole.real / abs(pole), rel=1e-8)
    assert 1.0 / v["loes.pitch.T_theta2"][0] == pytest.approx(-zero.real[0], rel=1e-8)
    assert v["loes.pitch.muad"][0] == 1.0
    # no aileron, no rudder: the lateral axes are not assessed, and say why
    assert v["loes.roll.status"][0] == 4 and np.isnan(v["loes.roll.tau_R"][0])
    assert np.isnan(v["loes.dutch_roll.level"][0])


@pytest.fixture(scope="module")
def a310_six_dof():
    model = sf.build_model(sf.load_deck("aircraft/a310.yaml"), "six_dof")
    return sf.linearize(sf.trim(model, V=250.0, H=4000.0), outputs=["nz"])


def test_the_bare_a310_six_dof_loes_is_near_its_modes(a310_six_dof):
    """Measured: omega_sp 2.646 (mode 2.578), zeta 0.431 (0.4475), tau_e -0.0045 s,
    M 9.1 (the phugoid at 0.056 rad/s bends the low end of the band); roll 0.689 s (mode
    1/1.4247 = 0.702 s), Dutch roll 2.438 rad/s, 0.115 (mode 2.429, 0.117)."""
    v = loes.compute(stack_of([a310_six_dof]), {})
    modes = {m.name: m for m in sf.modes(a310_six_dof)}
    sp, dr, roll = modes["short_period"], modes["dutch_roll"], modes["roll"]
    assert v["loes.pitch.status"][0] == 0 and v["loes.pitch.mismatch"][0] < 10.0
    assert v["loes.pitch.omega_sp"][0] == pytest.approx(sp.wn, rel=0.03)
    assert v["loes.pitch.zeta_sp"][0] == pytest.approx(sp.zeta, rel=0.04)
    assert abs(v["loes.pitch.tau_e"][0]) < 0.005
    assert v["loes.roll.tau_R"][0] == pytest.approx(1.0 / roll.wn, rel=0.03)
    assert v["loes.dutch_roll.omega_d"][0] == pytest.approx(dr.wn, rel=0.01)
    assert v["loes.dutch_roll.zeta_d"][0] == pytest.approx(dr.zeta, rel=0.03)
    assert v["loes.dutch_roll.mismatch"][0] < 2.0 and v["loes.roll.mismatch"][0] < 1.0


def test_with_the_phugoid_the_bare_a310_loes_is_its_modes(a310_six_dof):
    """MIL-STD-1797A's pitch form with the phugoid pair and 1/T_theta1 is the 6-DOF
    airframe's q/F_s but for the height mode: measured omega_sp and zeta_sp within 1.5e-5
    of the short-period mode's, the phugoid's within 2e-3, tau_e -1.6e-6 s, M 9e-7."""
    v = loes.compute(stack_of([a310_six_dof]), {"pitch_form": "phugoid"})
    modes = {m.name: m for m in sf.modes(a310_six_dof)}
    sp, ph = modes["short_period"], modes["phugoid"]
    assert v["loes.pitch.status"][0] == 0 and v["loes.pitch.phugoid"][0] == 1.0
    assert v["loes.pitch.mismatch"][0] < 2e-6
    assert abs(v["loes.pitch.tau_e"][0]) < 5e-6
    assert v["loes.pitch.omega_sp"][0] == pytest.approx(sp.wn, rel=3e-5)
    assert v["loes.pitch.zeta_sp"][0] == pytest.approx(sp.zeta, rel=3e-5)
    assert v["loes.pitch.omega_p"][0] == pytest.approx(ph.wn, rel=3e-3)
    assert v["loes.pitch.zeta_p"][0] == pytest.approx(ph.zeta, rel=3e-3)
    assert v["loes.pitch.muad"][0] == 1.0  # (the ratio HOS/LOES is within 1e-4 of 1)
    # "auto" takes it where the short-period form's mismatch (9.1) is above the option
    auto = loes.compute(
        stack_of([a310_six_dof]), {"pitch_form": "auto", "pitch_phugoid_mismatch": 5}
    )
    assert auto["loes.pitch.phugoid"][0] == 1.0
    assert auto["loes.pitch.omega_sp"][0] == pytest.approx(v["loes.pitch.omega_sp"][0], rel=1e-9)


@pytest.fixture(scope="module")
def f16_sas():
    model = sf.build_model(sf.load_deck("aircraft/f16_sas.yaml"))
    return sf.linearize(sf.trim(model, V=153.0096, H=0.0), outputs=["nz"])


def test_the_augmented_f16_has_an_equivalent_delay(f16_sas):
    """The surface actuators (tau 0.0495 s) show as a delay of every axis: measured
    tau_e 0.031 s (pitch), 0.047 s (roll), 0.028 s (Dutch roll), all Level 1."""
    v = loes.compute(stack_of([f16_sas]), {})
    for axis in ("pitch", "roll", "dutch_roll"):
        assert v[f"loes.{axis}.status"][0] == 0, axis
        assert 0.02 < v[f"loes.{axis}.tau_e"][0] < 0.0495, axis
        assert v[f"loes.{axis}.level_delay"][0] == 1
    assert v["loes.pitch.tau_e"][0] == pytest.approx(0.0315, abs=5e-4)
    assert v["loes.roll.coupled"][0] == 0.0


def test_a_fit_that_leaves_its_mode_is_not_assessed():
    """The A310 with its yaw damper at 130 m/s: the short-period form's best match is the
    phugoid (omega 0.16 rad/s, from the short period's 1.4): status 5, NaN, no Level."""
    model = sf.build_model(sf.load_deck("aircraft/a310_yd.yaml"))
    lin = sf.linearize(sf.trim(model, V=130.0, H=4000.0), outputs=["nz"])
    v = loes.compute(stack_of([lin]), {})
    assert v["loes.pitch.status"][0] == 5 and "left the mode" in STATUS[5]
    assert np.isnan(v["loes.pitch.omega_sp"][0]) and np.isnan(v["loes.pitch.level"][0])
    assert fit_module.status_reasons(v).tolist() == [f"pitch: {STATUS[5]}"]
    assert v["loes.dutch_roll.status"][0] == 0 and v["loes.roll.status"][0] == 0


def test_one_point_equals_the_same_point_in_a_stack_of_five(f16_sas, monkeypatch):
    rng = np.random.default_rng(7)
    one = stack_of([f16_sas])
    five = stack_of([f16_sas] * 5)
    A = five.A * (1.0 + 0.02 * rng.standard_normal(five.A.shape))
    A[2] = one.A[0]
    five = Stack(**{**vars(five), "A": A})
    v1, v5 = loes.compute(one, {}), loes.compute(five, {})
    for name, value in v1.items():
        np.testing.assert_allclose(v5[name][2], value[0], rtol=1e-12, atol=0, err_msg=name)
    # in pieces of two points (a large study's stack): the same numbers
    dirs = tuple(M[..., None] * np.ones((*M.shape, 2)) for M in (five.A, five.B, five.C, five.D))
    d5 = loes.derivative(five, v5, dirs, {})
    monkeypatch.setattr(fit_module, "CHUNK", 2)
    monkeypatch.setattr(loes, "FIT_CHUNK", 2)
    assert len(fit_module.stack_chunks(five)) == 3
    v5c = loes.compute(five, {})
    d5c = loes.derivative(five, v5c, dirs, {})
    for name, value in v5.items():
        np.testing.assert_allclose(v5c[name], value, rtol=1e-12, atol=0, err_msg=name)
    for name, value in d5.items():
        np.testing.assert_allclose(d5c[name], value, rtol=1e-9, atol=0, err_msg=name)


# ------------------------------------------------------------------------- Levels
def test_levels_are_the_specifications_rows_by_hand():
    # zeta 0.3 in Cat A: below 0.35 (Level 1), above 0.25 (Level 2) -> 2 (3.2.2.1.2);
    # n/alpha = V/(g T) = 200 * 1.2 / 9.80665 = 24.47, CAP = 9/24.47 = 0.368 in
    # [0.28, 3.6], omega_sp 3 >= 1.0 -> 1 (3.2.2.1.1); tau_e 0 -> 1; worst: 2
    A, B = _short_period(1.2, 0.3, 3.0, 4.0)
    v = loes.compute(_stack(A, B, ("alpha", "q"), ("elevator",), 200.0, "A", "IV"), {})
    n_alpha = 200.0 * 1.2 / 9.80665
    assert v["loes.pitch.n_alpha"][0] == pytest.approx(n_alpha, rel=1e-9)
    assert v["loes.pitch.CAP"][0] == pytest.approx(9.0 / n_alpha, rel=1e-9)
    assert v["loes.pitch.level_damping"][0] == 2
    assert v["loes.pitch.level_frequency"][0] == 1
    assert v["loes.pitch.level_delay"][0] == 1
    assert v["loes.pitch.level"][0] == 2
    # CAP 9/24.47 in Cat A but omega_sp 0.9 < 1.0: Level 2 by the frequency floor
    A, B = _short_period(0.1, 0.5, 0.9, 4.0)
    v = loes.compute(_stack(A, B, ("alpha", "q"), ("elevator",), 200.0, "A", "IV"), {})
    assert v["loes.pitch.level_frequency"][0] == 2 and v["loes.pitch.level"][0] == 2


def test_roll_and_dutch_roll_levels_by_hand():
    # p/F_as = 3/(s + 0.8): tau_R 1.25 s, Cat A Class IV: > 1.0 (Level 1), <= 1.4 -> 2
    v = loes.compute(_stack([[-0.8]], [[3.0]], ("p",), ("aileron",), 200.0, "A", "IV"), {})
    assert v["loes.roll.tau_R"][0] == pytest.approx(1.25, rel=1e-9)
    assert v["loes.roll.level_roll_mode"][0] == 2 and v["loes.roll.level"][0] == 2
    # beta/F_rp = -c/(s^2 + 2 zeta w s + w^2), zeta 0.05, w 1.2 with phi' = 0.6 beta
    # (|phi/beta| = 0.6/1.2 = 0.5, w^2 |phi/beta| < 20: no rise): Cat B zeta_d 0.05 < 0.08
    # but >= 0.02, zeta w 0.06 >= 0.05, w >= 0.4 -> Level 2 (3.3.1.1)
    zeta, w = 0.05, 1.2
    A = [[0.0, -1.0, 0.0], [w**2, -2 * zeta * w, 0.0], [0.6, 0.0, 0.0]]
    B = [[0.0], [2.0], [0.0]]
    v = loes.compute(_stack(A, B, ("beta", "r", "phi"), ("rudder",), 200.0, "B", "I"), {})
    assert v["loes.dutch_roll.omega_d"][0] == pytest.approx(w, rel=1e-9)
    assert v["loes.dutch_roll.zeta_d"][0] == pytest.approx(zeta, rel=1e-8)
    assert v["loes.dutch_roll.K"][0] == pytest.approx(-2.0, rel=1e-9)
    assert v["loes.dutch_roll.phi_beta"][0] == pytest.approx(0.5, rel=1e-9)
    assert v["loes.dutch_roll.level_dutch_roll"][0] == 2 and v["loes.dutch_roll.level"][0] == 2


def test_equivalent_delay_rows_are_the_specification_numbers():
    assert edl.EQUIVALENT_DELAY_ROWS == ((1, 0.10), (2, 0.20), (3, 0.25))
    rows = edl.equivalent_delay_limits()
    assert [(r.level, r.minimum, r.maximum, r.paragraph) for r in rows] == [
        (1, None, 0.10, "3.5.3"),
        (2, None, 0.20, "3.5.3"),
        (3, None, 0.25, "3.5.3"),
    ]
    got = edl.delay_levels([0.0, 0.1, 0.1 + 1e-6, 0.2, 0.25, 0.2501, -0.01, np.nan])
    np.testing.assert_array_equal(got, [1, 1, 2, 2, 3, 4, 1, np.nan])
    assert "equivalent_delay" not in CRITERIA  # the registry stays MIL-F-8785C's


# ---------------------------------------------------------------------------- MUAD
def test_muad_envelopes_equal_the_transfer_functions():
    w = np.logspace(-1, 1, 7)
    lg, ug, lp, up = loes.muad_bounds(w)

    def db(num, den):
        return 20 * np.log10(np.abs(signal.freqs(num, den, w)[1]))

    def deg(num, den, delay):
        return np.degrees(np.unwrap(np.angle(signal.freqs(num, den, w)[1])) + delay * w)

    np.testing.assert_allclose(lg, db([0.0955, 9.92, 2.15], [1, 11.6, 4.96]), atol=1e-12)
    np.testing.assert_allclose(ug, db([3.16, 31.61, 22.79], [1, 27.14, 1.84]), atol=1e-12)
    np.testing.assert_allclose(
        lp, deg([475.32, 184100, 29456.1], [1, 11.66, 0.0389], -0.0072), atol=1e-9
    )
    np.testing.assert_allclose(
        up, deg([68.89, 1100.12, -275.22], [1, 39.94, 9.99], 0.006), atol=1e-9
    )
    assert (lg < 0).all() and (ug > 0).all() and (lp < 0).all() and (up > 0).all()


# --------------------------------------------------------------------- derivatives
@pytest.mark.parametrize(
    ("which", "options"),
    [
        ("f16", {}),
        ("a310", {}),
        ("f16", {"simultaneous": True}),
        ("a310", {"pitch_form": "phugoid"}),
    ],
)
def test_derivatives_equal_central_differences(which, options, f16_sas, a310_six_dof):
    """The augmented F-16 (first-order roll), the bare A310 (its roll coupled with the
    Dutch roll: the seven-parameter form), the simultaneous q, n_z fit and the pitch form
    with the phugoid."""
    lin = f16_sas if which == "f16" else a310_six_dof
    stack = stack_of([lin])
    rng = np.random.default_rng(3)
    k = 2
    # every entry of the matrices changed relative to itself (a deck parameter's change
    # moves the non-zero entries), the output rows of q, p, beta too
    dirs = tuple(
        M[..., None] * rng.standard_normal((*M.shape, k))
        for M in (stack.A, stack.B, stack.C, stack.D)
    )
    values = loes.compute(stack, options)
    got = loes.derivative(stack, values, dirs, options)
    assert values["loes.roll.coupled"][0] == (1.0 if which == "a310" else 0.0)
    assert "loes.pitch.tau_e" in got and "loes.pitch.level" not in got
    h = 1e-6
    for j in range(k):
        plus, minus = (
            {
                n: M + sgn * h * d[..., j]
                for n, M, d in zip("ABCD", (stack.A, stack.B, stack.C, stack.D), dirs, strict=True)
            }
            for sgn in (1, -1)
        )
        vp = loes.compute(Stack(**{**vars(stack), **plus}), options)
        vm = loes.compute(Stack(**{**vars(stack), **minus}), options)
        for name, d in got.items():
            fd = (vp[name][0] - vm[name][0]) / (2 * h)
            if not np.isfinite(values[name][0]):
                continue
            scale = max(abs(fd), abs(values[name][0]), 1e-3)
            assert abs(d[0, j] - fd) <= 1e-6 * scale, (name, d[0, j], fd)


# ------------------------------------------------------------------ the criterion
def test_registered_with_its_quantities_and_options(f16_sas):
    crit = HQ_CRITERIA["loes"]
    assert crit.compute is loes.compute and crit.derivative is loes.derivative
    for name in ("omega_sp", "zeta_sp", "T_theta2", "tau_e", "mismatch", "level", "CAP", "muad"):
        assert f"loes.pitch.{name}" in crit.quantities
    assert crit.quantities["loes.roll.tau_R"] == "s"
    assert crit.outputs(sf.build_model(sf.load_deck("aircraft/f16_sas.yaml"))) == ("nz",)
    stack = stack_of([f16_sas])
    assert set(loes.compute(stack, {})) == set(crit.quantities)
    with pytest.raises(ValueError, match="unknown loes option 'omega'"):
        loes.compute(stack, {"omega": 1})
    with pytest.raises(ValueError, match="omega_low < omega_high"):
        loes.compute(stack, {"omega_low": 10.0, "omega_high": 1.0})
    narrow = loes.compute(
        stack, {"omega_low": 0.5, "omega_high": 8.0, "n": 30, "simultaneous": True}
    )
    assert narrow["loes.pitch.status"][0] == 0 and np.isfinite(narrow["loes.pitch.K_nz"][0])


def test_the_figure_draws_every_axis(f16_sas):
    from symflight.report import figures_loes

    stack = stack_of([f16_sas])
    fig = figures_loes.figure(stack, loes.compute(stack, {}), {})
    axes = fig.get_axes()
    assert len(axes) == 6
    # high order, LOES (and the two MUAD envelopes in pitch) in each magnitude panel
    assert [len(ax.get_lines()) for ax in axes[:3]] == [4, 2, 2]
    assert "τ_e 0.0315 s" in axes[0].get_title()
