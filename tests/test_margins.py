"""Loop margins (symflight.analysis.margins): analytic loops, a delay, and python-control's
``stability_margins`` and ``disk_margins`` where it is installed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from symflight.analysis.margins import loop_margins


def _companion(num, den):
    """A state-space realisation (controllable canonical form) of num(s)/den(s), proper."""
    num, den = np.atleast_1d(np.asarray(num, float)), np.asarray(den, float)
    num, den = num / den[0], den / den[0]
    n = den.size - 1
    num = np.concatenate([np.zeros(n + 1 - num.size), num])
    d = num[0]
    rest = num[1:] - d * den[1:]
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1] = -den[:0:-1]
    b = np.eye(n)[-1]
    return A, b[:, None], rest[::-1][None, :], np.array([[d]])


def _series(first, second):
    """second ∘ first (the output of ``first`` into ``second``)."""
    A1, B1, C1, D1 = first
    A2, B2, C2, D2 = second
    n1, n2 = A1.shape[0], A2.shape[0]
    A = np.block([[A1, np.zeros((n1, n2))], [B2 @ C1, A2]])
    return A, np.vstack([B1, B2 @ D1]), np.hstack([D2 @ C1, C2]), D2 @ D1


def _pade(tau, order=4):
    """The [order/order] Padé approximation of e^(−τs) (numerator den(−s))."""
    k = np.arange(order + 1)
    coef = np.array(
        [math.factorial(2 * order - j) * math.factorial(order)
         / (math.factorial(2 * order) * math.factorial(j) * math.factorial(order - j)) for j in k]
    )  # fmt: skip
    den = (coef * tau**k)[::-1]  # highest power first
    num = den * (-1.0) ** k[::-1]
    return num, den


@pytest.mark.parametrize("K", [0.5, 1.0, 2.0, 5.0])
def test_k_over_s_s1_s2(K):
    """L = K/(s(s + 1)(s + 2)): L(jω) is real where ω² = 2, there L = −K/6."""
    m = loop_margins(*_companion([K], [1, 3, 2, 0]))
    assert m.gain_margin == pytest.approx(6 / K, rel=1e-9)
    assert m.phase_crossover == pytest.approx(math.sqrt(2), rel=1e-9)
    assert m.stable is True
    # the gain crossover: K² = ω²(ω² + 1)(ω² + 4), a cubic in ω²
    w2 = [r.real for r in np.roots([1, 5, 4, -(K**2)]) if abs(r.imag) < 1e-12 and r.real > 0]
    wc = math.sqrt(w2[0])
    pm = 180 - 90 - math.degrees(math.atan(wc) + math.atan(wc / 2))
    assert m.gain_crossover == pytest.approx(wc, rel=1e-9)
    assert m.phase_margin == pytest.approx(pm, rel=1e-9)
    assert m.delay_margin == pytest.approx(math.radians(pm) / wc, rel=1e-9)
    assert m.gain_margins == (m.gain_margin,) and m.phase_crossovers == (m.phase_crossover,)


def test_an_unstable_loop_has_no_delay_or_disk_margin():
    m = loop_margins(*_companion([10.0], [1, 3, 2, 0]))
    assert m.stable is False and m.gain_margin == pytest.approx(0.6, rel=1e-9)
    assert m.phase_margin < 0 and m.delay_margin == 0.0 and m.disk_margin == 0.0
    assert np.max(m.closed_loop_poles.real) > 0


def test_delay_margin_of_an_integrator_and_of_a_delay():
    """K/s: PM = 90° at ω = K, the delay margin π/(2K); a delay τ in the loop (a Padé
    approximation: an all-pass, so the crossover stays at K) takes τ from it."""
    K, tau = 2.0, 0.05
    integrator = _companion([K], [1, 0])
    m = loop_margins(*integrator)
    assert m.gain_crossover == pytest.approx(K, rel=1e-12)
    assert m.phase_margin == pytest.approx(90.0, rel=1e-12)
    assert m.delay_margin == pytest.approx(math.pi / (2 * K), rel=1e-12)
    assert math.isinf(m.gain_margin) and math.isnan(m.phase_crossover)
    num, den = _pade(tau)
    delayed = loop_margins(*_series(_companion(num, den), integrator))
    pade_phase = -2 * np.angle(np.polyval(den, 1j * K))  # its exact phase at ω = K
    assert delayed.gain_crossover == pytest.approx(K, rel=1e-10)
    assert delayed.delay_margin == pytest.approx((math.pi / 2 + pade_phase) / K, rel=1e-9)
    assert delayed.delay_margin == pytest.approx(math.pi / (2 * K) - tau, rel=1e-9)


def test_disk_margin_of_analytic_loops():
    # K/s: S − ½ = (s − K)/(2(s + K)), of modulus ½ everywhere: α = 2, gains 0…∞, 90°
    m = loop_margins(*_companion([3.0], [1, 0]))
    assert m.disk_margin == pytest.approx(2.0, rel=1e-12)
    low, high = m.disk_gain_margin
    assert low <= 1e-12 and high >= 1e12 and m.disk_phase_margin == pytest.approx(90)
    # a static gain k: α = 2(1 + k)/|1 − k|
    m = loop_margins(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[0.5]])
    assert m.disk_margin == pytest.approx(6.0, rel=1e-12)
    # K/(s(s + 1)(s + 2)), K = 1: the peak of |S − ½| against a fine scan written here
    m = loop_margins(*_companion([1.0], [1, 3, 2, 0]))
    w = np.geomspace(1e-3, 1e3, 400_001)
    s = 1j * w
    L = 1 / (s * (s + 1) * (s + 2))
    assert m.disk_margin == pytest.approx(1 / np.max(np.abs(1 / (1 + L) - 0.5)), rel=1e-9)
    a = m.disk_margin / 2
    assert m.disk_gain_margin[1] == pytest.approx((1 + a) / (1 - a), rel=1e-12)
    assert m.disk_phase_margin == pytest.approx(math.degrees(2 * math.atan(a)), rel=1e-12)


def test_disk_margin_of_a_narrow_resonance():
    """L = 50/(s² + 2e-4 s + 100): S − ½ peaks at ω ≈ √150 in a band of about 1e-4 rad/s."""
    m = loop_margins(*_companion([50.0], [1, 2e-4, 100]))
    w = np.linspace(12.2, 12.3, 2_000_001)
    s = 1j * w
    S = (s**2 + 2e-4 * s + 100) / (s**2 + 2e-4 * s + 150)
    k = np.argmax(np.abs(S - 0.5))
    assert m.stable and m.disk_frequency == pytest.approx(w[k], abs=1e-7)
    assert m.disk_margin == pytest.approx(1 / np.abs(S - 0.5)[k], rel=1e-6)


LOOPS = {
    "K/(s(s+1)(s+2)), K=2": ([2.0], [1, 3, 2, 0]),
    # stable only between two gains: its gain margin is a reduction, 0.208
    "conditionally stable": (30 * np.polymul([1, 1], [1, 1]), np.polymul([1, 0, 0, 0], [1, 10])),
    "lightly damped, integrator": (
        [0.2, 0.2],
        np.polymul([1, 0], np.polymul([1, 0.08, 4], [1, 0.5])),
    ),
    "lead-lag": (np.polymul([2.0, 1.0], [3.0]), np.polymul([0.1, 1.0], [1, 1.2, 1.0])),
    "D != 0": ([0.5, 2.0, 3.0, 4.0], [1.0, 3.0, 4.0, 2.0]),
}


@pytest.mark.parametrize("name", list(LOOPS))
def test_agrees_with_python_control(name):
    control = pytest.importorskip("control")
    num, den = LOOPS[name]
    sys = control.ss(control.tf(num, den))
    m = loop_margins(sys.A, sys.B, sys.C, sys.D)
    gm, pm, _, wpc, wgc, _ = control.stability_margins(sys)
    for mine, theirs in ((m.gain_margin, gm), (m.phase_crossover, wpc),
                         (m.phase_margin, pm), (m.gain_crossover, wgc)):  # fmt: skip
        if math.isfinite(theirs):
            assert mine == pytest.approx(theirs, rel=1e-6, abs=1e-9), name
        else:
            assert not math.isfinite(mine), name
    all_gm, _, _, all_wpc, all_wc, _ = control.stability_margins(sys, returnall=True)
    assert np.allclose(m.gain_crossovers, np.sort(all_wc), rtol=1e-6)
    real = all_gm < 1e9  # (python-control also finds L ≈ 0 real far up: 3.4e7 rad/s here)
    all_gm, all_wpc = all_gm[real], all_wpc[real]
    order = np.argsort(all_wpc)
    assert np.allclose(m.phase_crossovers, all_wpc[order], rtol=1e-6)
    assert np.allclose(m.gain_margins, all_gm[order], rtol=1e-6)
    assert m.stable
    # the disk margin: on a dense grid that holds the frequency found here, python-control's
    # worst case over the grid is that frequency's value (a larger peak elsewhere would show)
    grid = np.unique(np.concatenate([np.geomspace(1e-3, 1e3, 20_000), [m.disk_frequency]]))
    grid = grid[np.isfinite(grid) & (grid > 0)]
    dm, dgm, dpm = control.disk_margins(sys, grid)
    assert dm == pytest.approx(m.disk_margin, rel=1e-6), name
    if m.disk_margin < 2:
        assert dgm == pytest.approx(20 * math.log10(m.disk_gain_margin[1]), rel=1e-6), name
        assert dpm == pytest.approx(m.disk_phase_margin, rel=1e-6), name


def test_nichols_chart_marks_the_margins():
    from symflight.analysis import frequency as fr
    from symflight.report.figures_frequency import nichols_figure
    from symflight.report.plotting import png

    loop = _companion([2.0], [1, 3, 2, 0])
    m = loop_margins(*loop)
    w = fr.omega_grid(0.05, 20, 200)
    G = fr.evaluate(*loop, w)[:, 0, 0]
    tf = fr.transfer_function(loop[0], loop[1][:, 0], loop[2][0], loop[3][0, 0])
    phase = np.degrees(fr.unwrapped_phase(G, w, tf))
    fig = nichols_figure([("K = 2", phase, 20 * np.log10(np.abs(G)))], "Nichols", [m])
    bars = {tuple(np.round(np.concatenate(ln.get_data()), 9)) for ln in fig.axes[0].lines}
    gm_db = 20 * math.log10(3.0)  # 6/K
    assert (-180.0, -180.0, round(-gm_db, 9), 0.0) in bars
    assert (-180.0, round(-180 + m.phase_margin, 9), 0.0, 0.0) in bars
    assert png(fig)[:4] == b"\x89PNG"
