"""The independent F-16 reference (``reference_f16``) against the numbers Stevens & Lewis print.

Sources of the printed numbers (the book itself was not at hand; each value below is quoted
identically by several public ports of the model):

* Table 3.5-2 (check case of subroutine F, x_cg = 0.4; the same table in the 2nd and 3rd eds.):
  PineTreeLabs/archimedes ``docs/source/tutorials/f16/test_f16.py`` (test_352), the model test
  of AlexS12/FlightMechanicsSimulator.jl (cited there as 3rd ed. p. 185, with a second column
  for Morelli's data), a CasADi port's ``test_table_3_5_2`` (cited as p. 187), and Scilab,
  MATLAB and JavaScript ports: all thirteen values identical. The 2nd-ed. constants of the code
  that printed it (RM = 1.57e-3, C1..C9) are those of AeroBench's subf16 helper
  (``default_aircraft``).
* Table 3.6-3 (trim at 502 ft/s, sea level: x_cg 0.35 / 0.30 / 0.38, coordinated turn 0.3 rad/s
  and pull-up 0.3 rad/s at x_cg 0.30): AlexS12 ``test/f16/trimmer.jl`` (3rd ed. p. 195) and
  archimedes ``docs/source/tutorials/f16/_static/trim_cases.yaml``.
* Table 3.6-2 (level-flight trims 130..800 ft/s, sea level, x_cg 0.35; 3rd ed. p. 193):
  AlexS12 ``test/f16/trimmer.jl``.
* Coordinated-turn trim at x_cg 0.35 with seven digits (cited to Sec. 3.6 of the 3rd ed.):
  archimedes ``test_f16.py::test_362``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import reference_f16 as ref

# ----------------------------------------------------------------- Table 3.5-2
X_352 = [500.0, 0.5, -0.2, -1.0, 1.0, -1.0, 0.7, -0.8, 0.9, 1000.0, 900.0, 10000.0, 90.0]
U_352 = [0.9, 20.0, -15.0, -20.0]
XCG_352 = 0.4
#: printed XD(1..13); XD(12) = +248.1241 is the altitude rate (positive up) and is what the
#: direction cosines give (u sin(theta) - v sin(phi) cos(theta) - w cos(phi) cos(theta));
#: archimedes' note of a "sign slip" compares it with its NED *down* rate, -248.1241
XD_352 = [-75.23724, -0.8813491, -0.4759990, 2.505734, 0.3250820, 2.145926]
XD_352 += [12.62679, 0.9649671, 0.5809759, 342.4439, -266.7707, 248.1241, -58.68999]
MOMENT_ROWS = (6, 7, 8)


def _printed_ulp(value: float) -> float:
    """One unit in the last printed digit of a value printed with 7 significant digits."""
    return 10.0 ** (math.floor(math.log10(abs(value))) - 6)


def test_table_3_5_2_to_the_printed_digits_with_the_2nd_ed_constants():
    """With the constants of the code that printed the table (RM = 1.57e-3, rounded
    C1..C9) every row agrees to within two units of the last printed digit (the book ran in
    single precision; Q-dot is off by 1.8 units, all other rows by < 1)."""
    xd = ref.xdot(X_352, U_352, XCG_352, ref.book_2nd_ed_data())
    for k, (got, book) in enumerate(zip(xd, XD_352, strict=True)):
        assert abs(got - book) <= 2 * _printed_ulp(book), (ref.STATES[k], got, book)


def test_table_3_5_2_with_the_data_file_constants():
    """With the file's mass 636.94 slug and the exact inertia combinations (3rd-ed. code) the
    force/kinematic rows agree to 5e-6 and the moment rows to 2.5e-4 (the 2nd-ed. C1..C9 are
    rounded to 3-4 digits)."""
    xd = ref.xdot(X_352, U_352, XCG_352)
    for k, (got, book) in enumerate(zip(xd, XD_352, strict=True)):
        rtol = 2.5e-4 if k in MOMENT_ROWS else 5e-6
        assert got == pytest.approx(book, rel=rtol), (ref.STATES[k], got, book)


def test_altitude_rate_is_the_up_rate_of_the_direction_cosines():
    vt, alpha, beta, phi, theta = X_352[:5]
    u, v = vt * math.cos(alpha) * math.cos(beta), vt * math.sin(beta)
    w = vt * math.sin(alpha) * math.cos(beta)
    h_dot = u * math.sin(theta) - (v * math.sin(phi) + w * math.cos(phi)) * math.cos(theta)
    assert ref.xdot(X_352, U_352, XCG_352)[11] == pytest.approx(h_dot, rel=1e-12)
    assert h_dot == pytest.approx(248.1241, abs=1e-4)


def test_book_2nd_ed_constants_are_the_rounded_exact_ones():
    data = ref.load()
    axx, ayy, azz, axz = data["J"]
    gam = axx * azz - axz**2
    exact = ((ayy - azz) * azz - axz**2) / gam, (axx - ayy + azz) * axz / gam, azz / gam
    exact += axz / gam, (azz - axx) / ayy, axz / ayy, 1 / ayy
    exact += (axx * (axx - ayy) + axz**2) / gam, axx / gam
    for c, e in zip(ref.C_2ND_ED, exact, strict=True):
        assert c == pytest.approx(e, rel=6e-4)
    assert 1 / ref.RM_2ND_ED == pytest.approx(data["mass"], abs=0.005)


# ----------------------------------------------------------------- trims, Table 3.6-3
def _assert_printed(got: float, printed: float, digits_unit: float, name: str, ulps=1.0):
    assert abs(got - printed) <= ulps * digits_unit, (name, got, printed)


def _unit(printed: str) -> float:
    """One unit in the last digit of a number as printed (``"-1.931"`` -> 1e-3)."""
    mantissa, _, exponent = printed.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _check(got: float, printed: str, name: str, ulps=1.0):
    _assert_printed(got, float(printed), _unit(printed), name, ulps)


#: (x_cg, throttle, elevator deg, alpha rad) printed for level flight at 502 ft/s, sea level
LEVEL_363 = [
    (0.35, "0.1385", "-0.7588", "0.03691"),
    (0.30, "0.1485", "-1.931", "0.03936"),
    (0.38, "0.1325", "-0.05590", "0.03544"),
]


@pytest.mark.parametrize(("xcg", "throttle", "elevator", "alpha"), LEVEL_363)
def test_table_3_6_3_level_trims(xcg, throttle, elevator, alpha):
    """Throttle, elevator, alpha within one unit of the last printed digit; theta = alpha;
    aileron, rudder, beta (printed ~1e-7, the simplex's noise) vanish."""
    z, x, u = ref.trim(502.0, 0.0, xcg)
    _check(z[0], throttle, "throttle")
    _check(z[1], elevator, "elevator")
    _check(z[2], alpha, "alpha")
    assert x[4] == pytest.approx(z[2], abs=1e-15)
    assert np.abs(z[3:]).max() < 1e-12
    assert x[12] == pytest.approx(ref.tgear(z[0]))
    assert np.abs(ref.xdot(x, u, xcg)[[0, 1, 2, 6, 7, 8]]).max() < 1e-10


#: printed (value, unit of its last digit, ulps allowed) of the turn and pull-up columns
TURN_363 = {
    "throttle": ("0.8499", 1),
    "elevator": ("-6.256", 1),
    "alpha": ("0.2485", 1),
    "aileron": ("0.09891", 3),
    "rudder": ("-0.4218", 1),
    "beta": ("4.8e-4", 1),
    "phi": ("1.367", 1),
    "theta": ("0.05185", 1),
    "P": ("-0.01555", 1),
    "Q": ("0.2934", 1),
    "R": ("0.06071", 1),
}
PULLUP_363 = {
    "throttle": ("1.023", 1),
    "elevator": ("-7.082", 1),
    "alpha": ("0.3006", 1),
    "aileron": ("-6.2e-4", 2),
    "rudder": ("0.01655", 3),
    "beta": ("4.1e-5", 1),
}


def _named(z, x):
    names = dict(
        zip(("throttle", "elevator", "alpha", "aileron", "rudder", "beta"), z, strict=True)
    )
    return names | dict(zip(ref.STATES[3:9], x[3:9], strict=True))


@pytest.mark.parametrize(("kind", "printed"), [("turn_rate", TURN_363), ("pitch_rate", PULLUP_363)])
def test_table_3_6_3_turn_and_pull_up(kind, printed):
    """x_cg = 0.3, 502 ft/s, sea level, 0.3 rad/s. The small lateral controls of these
    asymmetric (engine-gyro) trims agree to 2-3 units of their last printed digit, the rest
    to one."""
    z, x, u = ref.trim(502.0, 0.0, 0.3, **{kind: 0.3})
    got = _named(z, x)
    for name, (value, ulps) in printed.items():
        _check(got[name], value, name, ulps)
    assert np.abs(ref.xdot(x, u, 0.3)[[0, 1, 2, 6, 7, 8]]).max() < 1e-10


def test_coordinated_turn_is_coordinated():
    """Turn rate 0.3 rad/s: psi-dot = 0.3, theta-dot = phi-dot = 0 at the trim, eq. (3.6-5)."""
    z, x, u = ref.trim(502.0, 0.0, 0.3, turn_rate=0.3)
    xd = ref.xdot(x, u, 0.3)
    assert xd[5] == pytest.approx(0.3, abs=1e-12)
    assert abs(xd[3]) < 1e-12 and abs(xd[4]) < 1e-12 and abs(xd[11]) < 1e-9


#: archimedes test_362 (x_cg 0.35, 0.3 rad/s turn; seven digits, agreeing with the exact
#: trim to ~1e-4, the tolerance of the simplex that produced them)
TURN_362 = {
    "alpha": 2.392628e-1,
    "beta": 5.061803e-4,
    "phi": 1.366289,
    "theta": 5.000808e-2,
    "P": -1.499617e-2,
    "Q": 2.933811e-1,
    "R": 6.084932e-2,
    "throttle": 8.349601e-1,
    "elevator": -1.481766,
    "aileron": 9.553108e-2,
    "rudder": -4.118124e-1,
}


def test_sec_3_6_turn_example_xcg_035():
    z, x, u = ref.trim(502.0, 0.0, 0.35, turn_rate=0.3)
    got = _named(z, x)
    for name, value in TURN_362.items():
        assert got[name] == pytest.approx(value, rel=2e-4), name
    assert x[12] == pytest.approx(6.412363e1, rel=2e-5)


# ----------------------------------------------------------------- Table 3.6-2
#: (VT ft/s, throttle, alpha deg, elevator deg), sea level, x_cg = 0.35, as printed (to three
#: digits; trailing zeros may have been dropped by the port, which only loosens the check)
LEVEL_362 = [
    (130, "0.816", "45.6", "20.1"),
    (140, "0.736", "40.3", "-1.36"),
    (150, "0.619", "34.6", "0.173"),
    (170, "0.464", "27.2", "0.621"),
    (200, "0.287", "19.7", "0.723"),
    (260, "0.148", "11.6", "-0.09"),
    (300, "0.122", "8.49", "-0.591"),
    (350, "0.107", "5.87", "-0.539"),
    (400, "0.108", "4.16", "-0.591"),
    (440, "0.113", "3.19", "-0.671"),
    (500, "0.137", "2.14", "-0.756"),
    (540, "0.16", "1.63", "-0.798"),
    (600, "0.2", "1.04", "-0.846"),
    (640, "0.23", "0.742", "-0.871"),
    (700, "0.282", "0.382", "-0.9"),
    (800, "0.378", "-0.045", "-0.943"),
]


@pytest.mark.parametrize(("vt", "throttle", "alpha_deg", "elevator"), LEVEL_362)
def test_table_3_6_2_level_trims(vt, throttle, alpha_deg, elevator):
    """Within one unit of the last printed digit (130 ft/s: alpha 45.6 deg lies beyond the
    alpha grid, i.e. on the extrapolated tables; started near the printed point because a
    second solution with elevator ~42 deg exists)."""
    z0 = [float(throttle), float(elevator), math.radians(float(alpha_deg)), 0.0, 0.0, 0.0]
    z, x, u = ref.trim(float(vt), 0.0, 0.35, z0=z0)
    _check(z[0], throttle, "throttle")
    _check(math.degrees(z[2]), alpha_deg, "alpha")
    _check(z[1], elevator, "elevator")
    assert np.abs(ref.xdot(x, u, 0.35)[[0, 1, 2, 6, 7, 8]]).max() < 1e-9


# ----------------------------------------------------------------- tables and engine
ALPHAS = np.arange(-10.0, 46.0, 5.0)
ELS, BETAS_ABS, BETAS = (
    (-24.0, -12.0, 0.0, 12.0, 24.0),
    np.arange(0.0, 31.0, 5.0),
    np.arange(-30.0, 31.0, 10.0),
)


def test_tables_hit_their_entries_at_the_breakpoints():
    t = ref.load()["tables"]
    for i, el in enumerate(ELS):
        for j, a in enumerate(ALPHAS):
            assert ref.cx(a, el) == pytest.approx(t["CX"][i, j], abs=1e-15)
            assert ref.cm(a, el) == pytest.approx(t["CM"][i, j], abs=1e-15)
    for j, a in enumerate(ALPHAS):
        assert ref.cz(a, 0.0, 0.0) == pytest.approx(t["CZ"][j], abs=1e-15)
        assert ref.damp(a) == pytest.approx(list(t["DAMP"][:, j]), abs=1e-15)
        for i, b in enumerate(BETAS_ABS):
            assert ref.cl(a, b) == pytest.approx(t["CL"][i, j], abs=1e-15)
            assert ref.cn(a, -b) == pytest.approx(-t["CN"][i, j], abs=1e-15)
        for i, b in enumerate(BETAS):
            for name in ("DLDA", "DLDR", "DNDA", "DNDR"):
                assert ref.control_table(name, a, b) == pytest.approx(t[name][i, j], abs=1e-15)


def test_tables_extrapolate_linearly_beyond_their_ends():
    """Every table continues its end interval: alpha 50 / -15 deg, elevator 30 deg, |beta| 35,
    beta -35 / 35 deg (the book's clamped indices with weights beyond 1)."""
    t = ref.load()["tables"]
    assert ref.cz(50.0, 0.0, 0.0) == pytest.approx(2 * t["CZ"][11] - t["CZ"][10])
    assert ref.cz(-15.0, 0.0, 0.0) == pytest.approx(2 * t["CZ"][0] - t["CZ"][1])
    assert ref.cx(0.0, 30.0) == pytest.approx(1.5 * t["CX"][4, 2] - 0.5 * t["CX"][3, 2])
    assert ref.cm(50.0, -30.0) == pytest.approx(
        1.5 * (2 * t["CM"][0, 11] - t["CM"][0, 10]) - 0.5 * (2 * t["CM"][1, 11] - t["CM"][1, 10])
    )
    assert ref.cl(0.0, 35.0) == pytest.approx(2 * t["CL"][6, 2] - t["CL"][5, 2])
    assert ref.control_table("DNDR", 0.0, -35.0) == pytest.approx(
        1.5 * t["DNDR"][0, 2] - 0.5 * t["DNDR"][1, 2]
    )
    assert ref.control_table("DLDA", 0.0, 35.0) == pytest.approx(
        1.5 * t["DLDA"][6, 2] - 0.5 * t["DLDA"][5, 2]
    )
    assert ref.damp(-12.5)[6] == pytest.approx(1.5 * t["DAMP"][6, 0] - 0.5 * t["DAMP"][6, 1])


def test_cl_cn_are_odd_in_beta_and_interpolate_between_cells():
    for a, b in [(7.0, 3.0), (22.0, 17.5), (41.0, 28.0)]:
        assert ref.cl(a, -b) == pytest.approx(-ref.cl(a, b), abs=1e-15)
        assert ref.cn(a, -b) == pytest.approx(-ref.cn(a, b), abs=1e-15)
    t = ref.load()["tables"]  # alpha 7 deg, beta 3 deg: bilinear in the (5..10) x (0..5) cell
    row0 = 0.6 * t["CN"][0, 3] + 0.4 * t["CN"][0, 4]
    row1 = 0.6 * t["CN"][1, 3] + 0.4 * t["CN"][1, 4]
    assert ref.cn(7.0, 3.0) == pytest.approx(0.4 * row0 + 0.6 * row1, abs=1e-15)


def test_thrust_tables_and_power_blend():
    t = ref.load()["tables"]
    for m, mach in enumerate((0.0, 0.2, 0.4, 0.6, 0.8, 1.0)):
        for i, alt in enumerate(range(0, 50001, 10000)):
            assert ref.thrust(0.0, alt, mach) == pytest.approx(t["T_idle"][m, i], abs=1e-9)
            assert ref.thrust(50.0, alt, mach) == pytest.approx(t["T_mil"][m, i], abs=1e-9)
            assert ref.thrust(100.0, alt, mach) == pytest.approx(t["T_max"][m, i], abs=1e-9)
    assert ref.thrust(25.0, 0.0, 0.0) == pytest.approx((1060 + 12680) / 2)
    assert ref.thrust(75.0, 0.0, 0.0) == pytest.approx((12680 + 20000) / 2)
    assert ref.thrust(50.0, 0.0, 1.1) == pytest.approx(11680 + 0.5 * (11680 - 12390))
    assert ref.thrust(50.0, 55000.0, 0.0) == pytest.approx(1400 + 0.5 * (1400 - 2450))
    assert ref.thrust(100.0, 5000.0, 0.3) == pytest.approx((21420 + 15700 + 22700 + 16860) / 4)


def test_adc_hand_values():
    mach, qbar = ref.adc(500.0, 0.0)
    assert mach == pytest.approx(500.0 / math.sqrt(1.4 * 1716.3 * 519.0))
    assert qbar == pytest.approx(0.5 * 2.377e-3 * 500.0**2)
    tfac = 1 - 0.703e-5 * 40000.0
    mach, qbar = ref.adc(600.0, 40000.0)  # T = 390 R above 35000 ft, rho still on tfac**4.14
    assert mach == pytest.approx(600.0 / math.sqrt(1.4 * 1716.3 * 390.0))
    assert qbar == pytest.approx(0.5 * 2.377e-3 * tfac**4.14 * 600.0**2)


@pytest.mark.parametrize(
    ("thtl", "cpow"), [(0.0, 0.0), (0.5, 32.47), (0.77, 50.0038), (0.9, 78.262), (1.0, 100.0)]
)
def test_tgear(thtl, cpow):
    assert ref.tgear(thtl) == pytest.approx(cpow, abs=1e-9)


#: (actual POW, commanded power, POW-dot) worked by hand from PDOT/RTAU
PDOT_CASES = [
    (90.0, 78.262, 5.0 * (78.262 - 90.0)),  # both >= 50: T = 5
    (60.0, 100.0, 5.0 * 40.0),
    (40.0, 80.0, 1.0 * 20.0),  # commanded >= 50, actual < 50: P2 = 60, dp = 20 -> RTAU 1
    (20.0, 80.0, (1.9 - 0.036 * 40.0) * 40.0),  # dp = 40 -> 0.46
    (5.0, 80.0, 0.1 * 55.0),  # dp = 55 -> 0.1
    (60.0, 30.0, 5.0 * (40.0 - 60.0)),  # commanded < 50, actual >= 50: P2 = 40, T = 5
    (10.0, 30.0, 1.0 * 20.0),  # both < 50: P2 = P1
    (40.0, 10.0, 1.0 * -30.0),  # negative dp -> RTAU 1
    (0.0, 45.0, (1.9 - 0.036 * 45.0) * 45.0),
]


@pytest.mark.parametrize(("p3", "p1", "rate"), PDOT_CASES)
def test_pdot_hand_values(p3, p1, rate):
    assert ref.pdot(p3, p1) == pytest.approx(rate, abs=1e-12)


def test_rtau_breakpoints():
    assert [ref.rtau(dp) for dp in (-10.0, 25.0, 37.5, 50.0, 80.0)] == pytest.approx(
        [1.0, 1.0, 1.9 - 0.036 * 37.5, 0.1, 0.1]
    )


# ----------------------------------------------------------------- derivatives, symmetry
def _complex_jacobian(x, u, xcg=0.35, data=None, h=1e-30):
    z = np.concatenate([x, u]).astype(complex)
    cols = []
    for k in range(z.size):
        dz = z.copy()
        dz[k] += 1j * h
        cols.append(ref.xdot(dz[:13], dz[13:], xcg, data).imag / h)
    return np.array(cols).T


def _central_jacobian(x, u, xcg=0.35, data=None, rel=1e-6):
    z = np.concatenate([x, u]).astype(float)
    cols = []
    for k in range(z.size):
        h = rel * max(1.0, abs(z[k]))
        zp, zm = z.copy(), z.copy()
        zp[k] += h
        zm[k] -= h
        fp, fm = ref.xdot(zp[:13], zp[13:], xcg, data), ref.xdot(zm[:13], zm[13:], xcg, data)
        cols.append((fp - fm) / (2 * h))
    return np.array(cols).T


#: states/controls inside table cells (no breakpoint within 1e-6 relative)
INTERIOR = [
    (
        [500.0, 0.5, -0.2, -1.0, 1.0, -1.0, 0.7, -0.8, 0.9, 1000.0, 900.0, 12000.0, 90.0],
        [0.9, 20.0, -15.0, -20.0],
        0.4,
    ),
    (
        [502.0, 0.0369, 0.01, 0.1, 0.04, 0.2, 0.01, 0.02, -0.03, 0.0, 0.0, 3000.0, 9.0],
        [0.14, -0.76, 1.0, 2.0],
        0.35,
    ),
    (
        [150.0, 0.62, 0.03, 0.0, 0.6, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 25000.0, 40.0],
        [0.6, 3.0, -1.0, 1.0],
        0.3,
    ),
    (
        [900.0, -0.1, -0.37, 0.3, -0.2, 2.0, -1.0, 0.5, 0.2, 0.0, 0.0, 43000.0, 70.0],
        [0.95, -27.0, 22.0, -31.0],
        0.38,
    ),  # alpha, beta, elevator, rudder beyond the tables
]


@pytest.mark.parametrize(("x", "u", "xcg"), INTERIOR)
def test_complex_step_equals_central_differences(x, u, xcg):
    jc, jd = _complex_jacobian(x, u, xcg), _central_jacobian(x, u, xcg)
    scale = np.maximum(np.abs(jc).max(axis=1, keepdims=True), 1e-12)
    assert np.abs(jc - jd).max() / scale.max() < 1e-6
    assert (np.abs(jc - jd) <= 1e-6 * scale + 1e-6 * np.abs(jc)).all()
    real_part = ref.xdot(np.asarray(x, complex), np.asarray(u, complex), xcg).real
    assert np.allclose(real_part, ref.xdot(x, u, xcg), rtol=1e-14, atol=0)


def test_complex_step_at_a_breakpoint_takes_the_upper_cell():
    """At alpha = 5 deg the book's index picks the cell 5..10 deg: the complex step gives its
    slope, the one-sided difference from above."""
    x = [500.0, 5.0 / ref.RTOD] + [0.0] * 10 + [50.0]
    assert x[1] * ref.RTOD == 5.0  # exactly the breakpoint after the book's deg conversion
    u = [0.3, 0.0, 0.0, 0.0]
    jc = _complex_jacobian(x, u)[:, 1]
    xp = list(x)
    xp[1] += 1e-7
    forward = (ref.xdot(xp, u) - ref.xdot(x, u)) / 1e-7
    assert np.allclose(jc, forward, rtol=1e-5, atol=1e-6)


def test_symmetric_flight_stays_symmetric():
    """Wings level, no sideslip, no P, R, aileron or rudder, and Q = 0: no lateral motion."""
    for vt, alpha, theta, alt, power, el in [
        (502.0, 0.04, 0.1, 0.0, 14.0, -0.8),
        (250.0, 0.3, 0.2, 20000.0, 70.0, 10.0),
    ]:
        x = [vt, alpha, 0.0, 0.0, theta, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, alt, power]
        xd = ref.xdot(x, [0.5, el, 0.0, 0.0], 0.3)
        assert np.abs(xd[[2, 3, 5, 6, 8, 10]]).max() == 0.0


def test_pitch_rate_couples_through_the_engine_gyro_only():
    """With Q != 0 the only lateral moments are the engine's HX terms."""
    data = ref.load()
    axx, _, azz, axz = data["J"]
    gam = axx * azz - axz**2
    q = 0.2
    x = [400.0, 0.1, 0.0, 0.0, 0.1, 0.0, 0.0, q, 0.0, 0.0, 0.0, 5000.0, 30.0]
    xd = ref.xdot(x, [0.4, -2.0, 0.0, 0.0])
    assert xd[6] == pytest.approx(axz * q * data["hx"] / gam, rel=1e-12)
    assert xd[8] == pytest.approx(axx * q * data["hx"] / gam, rel=1e-12)
    assert xd[2] == 0.0 and xd[3] == 0.0
    xd0 = ref.xdot(x, [0.4, -2.0, 0.0, 0.0], data=data | {"hx": 0.0})
    assert xd0[6] == 0.0 and xd0[8] == 0.0


def test_mirror_image_flight_mirrors_the_derivatives():
    """Without the engine gyro and with centred aileron and rudder, flipping beta, phi, psi,
    P, R and east flips the lateral derivatives and keeps the longitudinal ones (CY, CL, CN
    odd in beta; the DLDA..DNDR tables, not even in beta, multiply zero here)."""
    data = ref.load() | {"hx": 0.0}
    x = np.array([450.0, 0.2, 0.1, 0.3, 0.2, 0.4, 0.5, 0.1, -0.3, 10.0, 20.0, 8000.0, 60.0])
    u = np.array([0.7, -3.0, 0.0, 0.0])
    flip = np.array([1, 1, -1, -1, 1, -1, -1, 1, -1, 1, -1, 1, 1.0])
    xd = ref.xdot(x, u, 0.3, data)
    assert np.allclose(ref.xdot(x * flip, u, 0.3, data), xd * flip, rtol=1e-13, atol=1e-13)
    assert not np.allclose(ref.load()["tables"]["DLDA"], ref.load()["tables"]["DLDA"][::-1])


def test_si_helpers_round_trip():
    x_si, xd_si = ref.to_si(X_352, XD_352)
    assert x_si[0] == pytest.approx(500.0 * 0.3048) and xd_si[11] == pytest.approx(
        248.1241 * 0.3048
    )
    assert ref.from_si(x_si) == pytest.approx(X_352)
    si = ref.mass_properties_si()
    assert si["mass"] == pytest.approx(9295.44, rel=1e-5)  # 636.94 slug
    assert si["J"][0] == pytest.approx(12874.8, rel=1e-5) and si["b"] == pytest.approx(9.144)
    # the file's weight_lbf 20490.4459 is 32.17/RM (mass 636.9427), not 636.94*32.17 = 20490.36
    assert 32.17 / ref.RM_2ND_ED == pytest.approx(20490.4459, abs=1e-4)
    assert si["mass"] * 32.17 * ref.FT == pytest.approx(636.94 * 32.17 * ref.LBF, rel=1e-9)


def test_data_copy_is_the_shared_file():
    shared = Path("/work/shared/data/f16_stevens_lewis.yaml")
    if not shared.exists():
        pytest.skip("shared data file not mounted")
    assert ref.DATA_FILE.read_bytes() == shared.read_bytes()


def test_outputs_at_level_trim():
    """At a level trim W-dot = 0 with P = Q = 0, so the book's AN = -AZ/g equals cos(theta)."""
    z, x, u = ref.trim(502.0, 0.0, 0.35)
    out = ref.outputs(x, u, 0.35)
    assert out["AN"] == pytest.approx(math.cos(x[4]), rel=1e-12)
    assert abs(out["ALAT"]) < 1e-12
    assert out["THRUST"] == pytest.approx(
        ref.thrust(x[12], 0.0, 502.0 / math.sqrt(1.4 * 1716.3 * 519))
    )
    assert out["QBAR"] == pytest.approx(0.5 * 2.377e-3 * 502.0**2)
