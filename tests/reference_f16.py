"""An independent numpy evaluation of the Stevens & Lewis F-16 model (complex-step safe).

Written from ``tests/data/f16_stevens_lewis.yaml`` (a copy of the project's data file) and the
book's Fortran (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed. 2016,
Sec. 3.5-3.6 and App. A: subroutines F, ADC, TGEAR, PDOT, RTAU, THRUST, CX, CY, CZ, CL, CM, CN,
DAMP, DLDA, DLDR, DNDA, DNDR), sharing no code with ``src/symflight``.

Book units throughout: states ``STATES`` (VT ft/s; alpha, beta, phi, theta, psi rad; P, Q, R
rad/s; north, east, alt ft; POW percent), controls ``CONTROLS`` (throttle 0-1; elevator,
aileron, rudder deg). ``xdot(x, u, xcg)`` is the book's ``XD`` of subroutine F.

Complex-step safety: every branch (table cells, clamps, ``SIGN``/``ABS``, the engine's
switches) looks at real parts only, and the value is interpolated linearly with the complex
argument inside the cell the real part selects, so ``Im f(x + i h e_k) / h`` is the exact
derivative of the piece the point lies in.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import least_squares

DATA_FILE = Path(__file__).resolve().parent / "data" / "f16_stevens_lewis.yaml"
STATES = ("VT", "alpha", "beta", "phi", "theta", "psi", "P", "Q", "R", "north", "east", "alt")
STATES += ("POW",)
CONTROLS = ("throttle", "elevator", "aileron", "rudder")
RTOD = 57.29578  # the book's DATA RTOD (not 180/pi)
FT = 0.3048  # m per ft
SLUG = 14.5939029372  # kg per slug
LBF = 4.4482216152605  # N per lbf


@cache
def load(path: str | Path = DATA_FILE) -> dict:
    """The data file's numbers in book units: mass (slug), g, J = (Ixx, Iyy, Izz, Ixz), hx,
    S, b, cbar, xcgr, rho0 and ``tables`` (numpy arrays as laid out in the file: 2-D tables
    ``[row][alpha]``, thrust ``[mach][alt]``)."""
    tree = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    aero, engine = tree["aero"], tree["engine"]["thrust"]
    tables = {name: np.asarray(aero[name]["data"], dtype=float) for name in _AERO_TABLES}
    tables |= {f"T_{k}": np.asarray(engine[k]["data"], dtype=float) for k in ("idle", "mil", "max")}
    mp, geo, atm = tree["mass_properties"], tree["geometry"], tree["atmosphere"]
    return {
        "mass": mp["mass_slug"],
        "g": mp["g0_ft_s2"],
        "J": (mp["Ixx_slug_ft2"], mp["Iyy_slug_ft2"], mp["Izz_slug_ft2"], mp["Ixz_slug_ft2"]),
        "hx": mp["engine_angular_momentum_hx_slug_ft2_s"],
        "S": geo["S_ft2"],
        "b": geo["b_ft"],
        "cbar": geo["cbar_ft"],
        "xcgr": geo["xcg_ref"],
        "rho0": atm["rho0_slug_ft3"],
        "tables": tables,
    }


_AERO_TABLES = ("CX", "CZ", "CM", "CL", "CN", "DLDA", "DLDR", "DNDA", "DNDR", "DAMP")


# ----------------------------------------------------------------- real-part helpers
def _re(z) -> float:
    return float(np.real(z))


def _abs(z):
    """ABS by the sign of the real part (analytic: keeps the complex perturbation)."""
    return z if _re(z) >= 0.0 else -z


def _sign(z) -> float:
    """Fortran ``SIGN(1.0, z)`` on the real part (+1 at 0)."""
    return 1.0 if _re(z) >= 0.0 else -1.0


def _cell(s, lo: int, hi: int, zero_to: int | None = None):
    """The book's index pattern ``K = INT(S)`` (toward 0), clamped to ``[lo, hi]``;
    ``L = K + INT(SIGN(1.1, S - K))``; returns ``(K, L, |S - K|)``."""
    k = int(_re(s))
    if zero_to is not None and k == 0:
        k = zero_to
    k = min(max(k, lo), hi)
    d = s - k
    return k, k + (1 if _re(d) >= 0.0 else -1), _abs(d)


# ----------------------------------------------------------------- tables (App. A)
def _alpha(alpha):
    """Alpha (deg) -> (column K, column L, weight) in the 12-column alpha grid -10..45."""
    k, k2, w = _cell(0.2 * alpha, -1, 8)
    return k + 2, k2 + 2, w  # Fortran A(-2:9) -> numpy 0..11


def _line(row, alpha):
    """One table row interpolated in alpha (1-D tables CZ, DAMP rows)."""
    k, k2, w = _alpha(alpha)
    return row[k] + w * (row[k2] - row[k])


def _table2(data, alpha, row_cell):
    """Bilinear: in alpha on rows M and N (``row_cell = (M, N, weight)`` numpy rows), then
    across rows, as CX, CM, CL, ..."""
    m, n, w = row_cell
    v = _line(data[m], alpha)
    return v + (_line(data[n], alpha) - v) * w


def _el_rows(el):
    """Elevator (deg) -> rows of the -24..24 grid: S = EL/12, M clamped to [-1, 1]."""
    m, n, w = _cell(el / 12.0, -1, 1)
    return m + 2, n + 2, w


def _beta_abs_rows(beta):
    """|beta| (deg) -> rows of the 0..30 grid: S = 0.2|beta|, M = 0 -> 1, M >= 6 -> 5."""
    return _cell(0.2 * _abs(beta), 1, 5, zero_to=1)


def _beta_rows(beta):
    """Beta (deg) -> rows of the -30..30 grid: S = 0.1 beta, M clamped to [-2, 2]."""
    m, n, w = _cell(0.1 * beta, -2, 2)
    return m + 3, n + 3, w


def cx(alpha, el, data=None):
    return _table2(_t(data)["CX"], alpha, _el_rows(el))


def cm(alpha, el, data=None):
    return _table2(_t(data)["CM"], alpha, _el_rows(el))


def cz(alpha, beta, el, data=None):
    return _line(_t(data)["CZ"], alpha) * (1.0 - (beta / 57.3) ** 2) - 0.19 * (el / 25.0)


def cy(beta, ail, rdr):
    return -0.02 * beta + 0.021 * (ail / 20.0) + 0.086 * (rdr / 30.0)


def cl(alpha, beta, data=None):
    return _table2(_t(data)["CL"], alpha, _beta_abs_rows(beta)) * _sign(beta)


def cn(alpha, beta, data=None):
    return _table2(_t(data)["CN"], alpha, _beta_abs_rows(beta)) * _sign(beta)


def control_table(name, alpha, beta, data=None):
    """DLDA, DLDR, DNDA or DNDR at (alpha, beta) deg."""
    return _table2(_t(data)[name], alpha, _beta_rows(beta))


def damp(alpha, data=None):
    """[CXq, CYr, CYp, CZq, Clr, Clp, Cmq, Cnr, Cnp] at alpha (deg)."""
    return [_line(row, alpha) for row in _t(data)["DAMP"]]


def _t(data):
    return (data or load())["tables"]


# ----------------------------------------------------------------- atmosphere, engine
def adc(vt, alt, data=None):
    """Subroutine ADC: ``(mach, qbar)`` (qbar in lbf/ft^2)."""
    tfac = 1.0 - 0.703e-5 * alt
    temp = 390.0 if _re(alt) >= 35000.0 else 519.0 * tfac
    rho = (data or load())["rho0"] * tfac**4.14
    return vt / np.sqrt(1.4 * 1716.3 * temp), 0.5 * rho * vt * vt


def tgear(thtl):
    """Throttle (0-1) -> commanded power (percent)."""
    return 64.94 * thtl if _re(thtl) <= 0.77 else 217.38 * thtl - 117.38


def rtau(dp):
    """Reciprocal time constant (1/s) of the power lag for the power error ``dp``."""
    if _re(dp) <= 25.0:
        return 1.0
    if _re(dp) >= 50.0:
        return 0.1
    return 1.9 - 0.036 * dp


def pdot(p3, p1):
    """Rate of actual power ``p3`` towards the commanded power ``p1`` (percent/s)."""
    if _re(p1) >= 50.0:
        p2, tau = (p1, 5.0) if _re(p3) >= 50.0 else (60.0, None)
    else:
        p2, tau = (40.0, 5.0) if _re(p3) >= 50.0 else (p1, None)
    if tau is None:
        tau = rtau(p2 - p3)
    return tau * (p2 - p3)


def _thrust_level(table, i, m, dh, dm):
    s = table[m, i] * (1.0 - dh) + table[m, i + 1] * dh  # table[i_mach][j_alt]
    t = table[m + 1, i] * (1.0 - dh) + table[m + 1, i + 1] * dh
    return s + (t - s) * dm


def thrust(power, alt, mach, data=None):
    """Subroutine THRUST (lbf): bilinear in (alt, Mach), linear extrapolation at the ends."""
    tab = _t(data)
    h, rm = 1e-4 * alt, 5.0 * mach
    # Fortran: I = INT(H) capped at 4, M = INT(RM) capped at 4, no lower clamp (I = 0 for
    # -10000 < alt < 0 already extrapolates linearly; below that the Fortran reads outside A)
    i, m = min(max(int(_re(h)), 0), 4), min(max(int(_re(rm)), 0), 4)
    dh, dm = h - i, rm - m
    tmil = _thrust_level(tab["T_mil"], i, m, dh, dm)
    if _re(power) < 50.0:
        tidl = _thrust_level(tab["T_idle"], i, m, dh, dm)
        return tidl + (tmil - tidl) * power * 0.02
    tmax = _thrust_level(tab["T_max"], i, m, dh, dm)
    return tmil + (tmax - tmil) * (power - 50.0) * 0.02


# ----------------------------------------------------------------- subroutine F
def coefficients(vt, alpha_deg, beta_deg, p, q, r, u, xcg=0.35, data=None):
    """Total body-axis coefficients ``(CXT, CYT, CZT, CLT, CMT, CNT)`` of subroutine F
    (damping and the c.g. shift included); angles in deg, rates in rad/s."""
    data = data or load()
    _, el, ail, rdr = u
    a, be = alpha_deg, beta_deg
    dail, drdr = ail / 20.0, rdr / 30.0
    cxt, cyt, czt = cx(a, el, data), cy(be, ail, rdr), cz(a, be, el, data)
    clt = cl(a, be, data) + control_table("DLDA", a, be, data) * dail
    clt = clt + control_table("DLDR", a, be, data) * drdr
    cmt = cm(a, el, data)
    cnt = cn(a, be, data) + control_table("DNDA", a, be, data) * dail
    cnt = cnt + control_table("DNDR", a, be, data) * drdr
    d = damp(a, data)
    tvt = 0.5 / vt
    b2v, cq = data["b"] * tvt, data["cbar"] * q * tvt
    cxt = cxt + cq * d[0]
    cyt = cyt + b2v * (d[1] * r + d[2] * p)
    czt = czt + cq * d[3]
    clt = clt + b2v * (d[4] * r + d[5] * p)
    dx = data["xcgr"] - xcg
    cmt = cmt + cq * d[6] + czt * dx
    cnt = cnt + b2v * (d[7] * r + d[8] * p) - cyt * dx * data["cbar"] / data["b"]
    return cxt, cyt, czt, clt, cmt, cnt


def _moment_rates(p, q, r, roll, pitch, yaw, data):
    """XD(7:9) of subroutine F (engine gyro HX along +x body): the 3rd-ed. code's inertia
    combinations, or the 2nd-ed. code's rounded C1..C9 when ``data`` carries them."""
    if "C" in data:
        return _moment_rates_rounded(p, q, r, roll, pitch, yaw, data)
    axx, ayy, azz, axz = data["J"]
    hx = data["hx"]
    xpq, gam = axz * (axx - ayy + azz), axx * azz - axz**2
    xqr, zpq, ypr = azz * (azz - ayy) + axz**2, (axx - ayy) * axx + axz**2, azz - axx
    pq, qr, qhx = p * q, q * r, q * hx
    pdot_ = (xpq * pq - xqr * qr + azz * roll + axz * (yaw + qhx)) / gam
    qdot_ = (ypr * p * r - axz * (p**2 - r**2) + pitch - r * hx) / ayy
    rdot_ = (zpq * pq - xpq * qr + axz * roll + axx * (yaw + qhx)) / gam
    return pdot_, qdot_, rdot_


def _moment_rates_rounded(p, q, r, roll, pitch, yaw, data):
    """The 2nd-ed. Fortran's moment equations with its printed constants C1..C9."""
    c1, c2, c3, c4, c5, c6, c7, c8, c9 = data["C"]
    he = data["hx"]
    pdot_ = (c2 * p + c1 * r + c4 * he) * q + c3 * roll + c4 * yaw
    qdot_ = (c5 * p - c7 * he) * r + c6 * (r * r - p * p) + c7 * pitch
    rdot_ = (c8 * p - c2 * r + c9 * he) * q + c4 * roll + c9 * yaw
    return pdot_, qdot_, rdot_


#: the 2nd-ed. Fortran's rounded inertia constants (its listing of subroutine F)
C_2ND_ED = (-0.770, 0.02755, 1.055e-4, 1.642e-6, 0.9604, 1.759e-2, 1.792e-5, -0.7336, 1.587e-5)
#: the 2nd-ed. Fortran's RM = 1/mass (1/slug); 1/RM = 636.9427 rounds to the file's 636.94
RM_2ND_ED = 1.57e-3


def book_2nd_ed_data(path: str | Path = DATA_FILE) -> dict:
    """The data with the 2nd-ed. code's constants (mass 1/RM, C1..C9), which produced the
    printed Table 3.5-2 (reprinted in the 3rd ed.)."""
    data = dict(load(path))
    return data | {"mass": 1.0 / RM_2ND_ED, "C": C_2ND_ED}


def _navigation(uu, vv, ww, phi, theta, psi):
    """XD(10:12): north, east and altitude rates (book's direction cosines)."""
    sth, cth, sph, cph = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    spsi, cpsi = np.sin(psi), np.cos(psi)
    t1, t2, t3 = sph * cpsi, cph * sth, sph * spsi
    s1, s2, s3 = cth * cpsi, cth * spsi, t1 * sth - cph * spsi
    s4, s5, s6 = t3 * sth + cph * cpsi, sph * cth, t2 * cpsi + t3
    s7, s8 = t2 * spsi - t1, cph * cth
    north = uu * s1 + vv * s3 + ww * s6
    east = uu * s2 + vv * s4 + ww * s7
    return north, east, uu * sth - vv * s5 - ww * s8


def xdot(x, u, xcg=0.35, data=None):
    """Subroutine F: the 13 state derivatives (book order and units) at state ``x`` and
    controls ``u = (throttle, elevator deg, aileron deg, rudder deg)``; complex-step safe."""
    data = data or load()
    vt, alpha, beta, phi, theta, psi, p, q, r, _, _, alt, power = x
    mass, gd = data["mass"], data["g"]
    mach, qbar = adc(vt, alt, data)
    pow_dot = pdot(power, tgear(u[0]))
    t = thrust(power, alt, mach, data)
    cxt, cyt, czt, clt, cmt, cnt = coefficients(
        vt, alpha * RTOD, beta * RTOD, p, q, r, u, xcg, data
    )
    cbta = np.cos(beta)
    uu, vv, ww = vt * np.cos(alpha) * cbta, vt * np.sin(beta), vt * np.sin(alpha) * cbta
    sth, cth, sph, cph = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    qs = qbar * data["S"]
    udot = r * vv - q * ww - gd * sth + (qs * cxt + t) / mass
    vdot = p * ww - r * uu + gd * cth * sph + qs * cyt / mass
    wdot = q * uu - p * vv + gd * cth * cph + qs * czt / mass
    dum = uu * uu + ww * ww
    vt_dot = (uu * udot + vv * vdot + ww * wdot) / vt
    alpha_dot = (uu * wdot - ww * udot) / dum
    beta_dot = (vt * vdot - vv * vt_dot) * cbta / dum
    qsph = q * sph
    phi_dot = p + (sth / cth) * (qsph + r * cph)
    theta_dot = q * cph - r * sph
    psi_dot = (qsph + r * cph) / cth
    rates = _moment_rates(
        p, q, r, qs * data["b"] * clt, qs * data["cbar"] * cmt, qs * data["b"] * cnt, data
    )
    nav = _navigation(uu, vv, ww, phi, theta, psi)
    out = [vt_dot, alpha_dot, beta_dot, phi_dot, theta_dot, psi_dot, *rates, *nav, pow_dot]
    return np.array(out, dtype=complex if np.iscomplexobj(np.asarray(out)) else float)


def outputs(x, u, xcg=0.35, data=None):
    """The book's COMMON/OUTPUT extras: ``{"AN": normal load factor (g, positive up),
    "ALAT": lateral (g), "QBAR": lbf/ft^2, "MACH": -, "THRUST": lbf}``."""
    data = data or load()
    vt, alpha, beta, *_ = x
    p, q, r, alt, power = x[6], x[7], x[8], x[11], x[12]
    mach, qbar = adc(vt, alt, data)
    _, cyt, czt, *_ = coefficients(vt, alpha * RTOD, beta * RTOD, p, q, r, u, xcg, data)
    rmqs = qbar * data["S"] / data["mass"]
    return {
        "AN": -rmqs * czt / data["g"],
        "ALAT": rmqs * cyt / data["g"],
        "QBAR": qbar,
        "MACH": mach,
        "THRUST": thrust(power, alt, mach, data),
    }


# ----------------------------------------------------------------- SI helper
_SI_STATE = np.array([FT, 1, 1, 1, 1, 1, 1, 1, 1, FT, FT, FT, 1.0])


def to_si(x, xd=None):
    """States (and optionally their derivatives) from book units to SI (ft -> m)."""
    x_si = np.asarray(x) * _SI_STATE
    return x_si if xd is None else (x_si, np.asarray(xd) * _SI_STATE)


def from_si(x_si):
    """States from SI back to the book's units."""
    return np.asarray(x_si) / _SI_STATE


def mass_properties_si(data=None) -> dict:
    """Mass (kg), inertias (kg m^2; Ixz in the book's sign convention), HX (kg m^2/s), S (m^2),
    b, cbar (m) of the data."""
    data = data or load()
    inertia = SLUG * FT**2
    return {
        "mass": data["mass"] * SLUG,
        "J": tuple(j * inertia for j in data["J"]),
        "hx": data["hx"] * inertia,
        "S": data["S"] * FT**2,
        "b": data["b"] * FT,
        "cbar": data["cbar"] * FT,
    }


# ----------------------------------------------------------------- trim (Sec. 3.6)
def turn_constraint(alpha, beta, vt, turn_rate, g, gamma=0.0):
    """Bank angle of the coordinated turn, eq. (3.6-5) of the book (rad)."""
    big_g = turn_rate * vt / g
    a = 1.0 - big_g * np.tan(alpha) * np.sin(beta)
    b = np.sin(gamma) / np.cos(beta)
    c = 1.0 + big_g**2 * np.cos(beta) ** 2
    num = (a - b**2) + b * np.tan(alpha) * np.sqrt(c * (1.0 - b**2) + big_g**2 * np.sin(beta) ** 2)
    den = a**2 - b**2 * (1.0 + c * np.tan(alpha) ** 2)
    return np.arctan(big_g * np.cos(beta) / np.cos(alpha) * num / den)


def climb_constraint(alpha, beta, phi, gamma=0.0):
    """Pitch angle for the flight-path angle ``gamma``, eq. (3.6-3) of the book (rad)."""
    a = np.cos(alpha) * np.cos(beta)
    b = np.sin(phi) * np.sin(beta) + np.cos(phi) * np.sin(alpha) * np.cos(beta)
    sg = np.sin(gamma)
    return np.arctan((a * b + sg * np.sqrt(a**2 - sg**2 + b**2)) / (a**2 - sg**2))


def trim_state(z, vt, alt, turn_rate=0.0, pitch_rate=0.0, gamma=0.0, data=None):
    """``(x, u)`` of the trim unknowns ``z = (throttle, elevator, alpha, aileron, rudder,
    beta)`` under the book's constraints: POW = TGEAR(throttle); a coordinated turn at
    ``turn_rate`` (psi-dot, rad/s) with P, Q, R from the Euler kinematics, or a pull-up at
    ``pitch_rate`` (Q, theta = alpha + gamma, wings level); wings level and steady otherwise."""
    data = data or load()
    thtl, el, alpha, ail, rdr, beta = z
    if pitch_rate:
        phi, theta = 0.0, alpha + gamma
        p, q, r = 0.0, pitch_rate, 0.0
    else:
        phi = turn_constraint(alpha, beta, vt, turn_rate, data["g"], gamma)
        theta = climb_constraint(alpha, beta, phi, gamma)
        p = -turn_rate * np.sin(theta)
        q = turn_rate * np.sin(phi) * np.cos(theta)
        r = turn_rate * np.cos(phi) * np.cos(theta)
    x = [vt, alpha, beta, phi, theta, 0.0, p, q, r, 0.0, 0.0, alt, tgear(thtl)]
    return np.array(x), np.array([thtl, el, ail, rdr])


def trim(vt, alt=0.0, xcg=0.35, turn_rate=0.0, pitch_rate=0.0, gamma=0.0, data=None, z0=None):
    """Solve the book's trim (VT-, alpha-, beta-, P-, Q-, R-dot = 0) for ``z = (throttle,
    elevator deg, alpha rad, aileron deg, rudder deg, beta rad)`` from the guess ``z0``;
    returns ``(z, x, u)``."""
    data = data or load()
    cond = {"turn_rate": turn_rate, "pitch_rate": pitch_rate, "gamma": gamma, "data": data}

    def residual(z):
        x, u = trim_state(z, vt, alt, **cond)
        xd = xdot(x, u, xcg, data)
        return np.array([xd[0] / vt, *xd[1:3], *xd[6:9]])

    z0 = np.array([0.5, -2.0, 0.1, 0.0, 0.0, 0.0] if z0 is None else z0, dtype=float)
    sol = least_squares(residual, z0, xtol=1e-15, ftol=1e-15, gtol=1e-15, method="lm")
    x, u = trim_state(sol.x, vt, alt, **cond)
    return sol.x, x, u
