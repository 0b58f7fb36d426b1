"""An independent numpy evaluation of the 6-DOF equations (complex-step safe).

Written straight from the 6-DOF specification (flat Earth, no wind), sharing no code with
``src/symflight``; only the ISA ``density(H)`` of the longitudinal reference is reused (test
code). Every operation works on complex numbers, so ``Im f(x + i h e_k) / h`` gives exact
derivatives; branches look only at real parts.

States ``STATES`` (V, alpha, beta, p, q, r, phi, theta, psi, x, y, H), controls ``CONTROLS``
(throttle, elevator, aileron, rudder); ``d`` maps dotted deck paths to SI numbers.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml
from reference_model import density
from scipy.optimize import least_squares

G = 9.80665
STATES = ("V", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi", "x", "y", "H")
CONTROLS = ("throttle", "elevator", "aileron", "rudder")
#: keys without a default (everything else defaults to 0)
REQUIRED = (
    "mass.m",
    "mass.Ixx",
    "mass.Iyy",
    "mass.Izz",
    "geometry.S",
    "geometry.c",
    "geometry.b",
    "aero.rates.factor",
    "aero.rates.speed",
    "propulsion.T_max",
    "propulsion.rho_0",
    "propulsion.V_0",
)


def _g(d, key):
    """Deck number ``key``; 0 when missing unless it is required."""
    return d[key] if key in REQUIRED else d.get(key, 0.0)


# ----------------------------------------------------------------- decks
AIRCRAFT = Path(__file__).resolve().parent.parent / "aircraft"
#: the units met in the shipped decks -> SI factor
_UNITS = {"": 1.0, "deg": math.pi / 180.0, "rad": 1.0, "kg": 1.0, "kg m^2": 1.0, "m": 1.0}
_UNITS.update({"m^2": 1.0, "m/s": 1.0, "N": 1.0, "kg/m^3": 1.0})
_SECTIONS = ("mass", "geometry", "aero", "propulsion")
_LAT_NAMES = ("beta", "p", "r", "aileron", "rudder")
#: lateral course data (SI, per rad): b, Ixx, Izz, Ixz, then CY, Cl, Cn (beta, p, r, da, dr)
LATERAL = {
    "a310": (
        (6.61, 5.55e6, 14.51e6, -3.3e4),
        {"CY": (-1.5, 0, 0, 0.05, 0.3), "Cl": (-1.3, -6.5, 1.45, -0.33, 0.25)}
        | {"Cn": (1.75, -0.75, -3.75, -0.125, -1)},
    ),
    "vant": (
        (2.486, 1.05, 4.512, 0.1497),
        {"CY": (-0.1305, 0, 0.05935, 0, 0.0968), "Cl": (-0.0684, -0.23295, 0.0583, -0.167, 0.0128)}
        | {"Cn": (0.0399, -0.0384, -0.0579, 0.0109, -0.0501)},
    ),
    "mirage": (
        (5.25, 0.9e4, 6e4, 1.8e3),
        {"CY": (-0.6, 0, 0, 0.01, 0.075), "Cl": (0, -0.125, 0.03, -0.30, 0.018)}
        | {"Cn": (0.15, 0.0275, -0.35, 0, -0.085)},
    ),
}


def _quantity(value):
    """A yaml scalar in SI: a number or ``"<number> <unit>"`` of ``_UNITS``; None otherwise."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        return float(value)
    number, _, unit = str(value).strip().partition(" ")
    try:
        number = float(number)
    except ValueError:
        return None  # a name, such as ``rates.length: c``
    if unit.strip() not in _UNITS:
        raise ValueError(f"unit of {value!r} not in the reference's table {sorted(_UNITS)}")
    return number * _UNITS[unit.strip()]


def _flatten(tree, prefix=""):
    out = {}
    for key, value in tree.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flatten(value, path + "."))
        elif (number := _quantity(value)) is not None:
            out[path] = number
    return out


def load_yaml_numbers(path):
    """The deck's mass/geometry/aero/propulsion numbers by dotted path, SI."""
    tree = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    return _flatten({k: tree[k] for k in _SECTIONS if k in tree})


#: every key of the model besides ``REQUIRED`` (a full deck lists them all, 0 when absent)
OPTIONAL = (
    ("mass.Ixz",)
    + tuple(f"aero.{c}.{n}" for c in ("CL", "Cm") for n in ("zero", "alpha", "elevator", "q"))
    + ("aero.CL.alphadot", "aero.Cm.alphadot", "aero.CD.zero", "aero.CD.k1", "aero.CD.k2")
    + tuple(f"aero.{c}.{n}" for c in ("CY", "Cl", "Cn") for n in _LAT_NAMES)
    + tuple(f"propulsion.{k}" for k in ("n_V", "n_rho", "alpha_F", "beta_F", "x_F", "y_F", "z_F"))
)


def _deck(name):
    d = dict.fromkeys(OPTIONAL, 0.0) | load_yaml_numbers(AIRCRAFT / f"{name}.yaml")
    (b, Ixx, Izz, Ixz), coeffs = LATERAL[name]
    d.update({"geometry.b": b, "mass.Ixx": Ixx, "mass.Izz": Izz, "mass.Ixz": Ixz})
    for coeff, values in coeffs.items():
        d.update({f"aero.{coeff}.{n}": float(v) for n, v in zip(_LAT_NAMES, values, strict=True)})
    return d


DECKS = {name: _deck(name) for name in LATERAL}


# ----------------------------------------------------------------- equations
def _lon_coeff(d, name, alpha, de, qh, adh):
    return (
        _g(d, f"aero.{name}.zero")
        + _g(d, f"aero.{name}.alpha") * alpha
        + _g(d, f"aero.{name}.elevator") * de
        + _g(d, f"aero.{name}.q") * qh
        + _g(d, f"aero.{name}.alphadot") * adh
    )


def _lat_coeff(d, name, beta, ph, rh, da, dr):
    values = (beta, ph, rh, da, dr)
    return sum(_g(d, f"aero.{name}.{n}") * v for n, v in zip(_LAT_NAMES, values, strict=True))


def _aero(x, u, d, adot, rho):
    """Aerodynamic coefficients, body forces and moments, with ``adot`` in α̂̇."""
    V, al, be, p, q, r = x[:6]
    _, de, da, dr = u
    S, c, b = d["geometry.S"], d["geometry.c"], d["geometry.b"]
    scale = 1.0 / (d["aero.rates.factor"] * d["aero.rates.speed"])
    qh, ph, rh, adh = q * c * scale, p * b * scale, r * b * scale, adot * c * scale
    CL = _lon_coeff(d, "CL", al, de, qh, adh)
    CD = _g(d, "aero.CD.zero") + _g(d, "aero.CD.k1") * CL + _g(d, "aero.CD.k2") * CL**2
    Cm = _lon_coeff(d, "Cm", al, de, qh, adh)
    CY = _lat_coeff(d, "CY", be, ph, rh, da, dr)
    Cl = _lat_coeff(d, "Cl", be, ph, rh, da, dr)
    Cn = _lat_coeff(d, "Cn", be, ph, rh, da, dr)
    qbar = 0.5 * rho * V**2
    D, Y, L = qbar * S * CD, qbar * S * CY, qbar * S * CL
    ca, sa, cb, sb = np.cos(al), np.sin(al), np.cos(be), np.sin(be)
    # F_b = C_bw (-D, Y, -L)
    F = (
        -ca * cb * D - ca * sb * Y + sa * L,
        -sb * D + cb * Y,
        -sa * cb * D - sa * sb * Y - ca * L,
    )
    M = (qbar * S * b * Cl, qbar * S * c * Cm, qbar * S * b * Cn)
    coeffs = {"CL": CL, "CD": CD, "Cm": Cm, "CY": CY, "Cl": Cl, "Cn": Cn}
    return {"F_aero": F, "M_aero": M, "qbar": qbar, "L": L, "D": D, "Y": Y, **coeffs}


def _thrust(V, rho, throttle, d):
    """Thrust magnitude, body force and moment about the CG."""
    T = (
        throttle
        * d["propulsion.T_max"]
        * (rho / d["propulsion.rho_0"]) ** _g(d, "propulsion.n_rho")
        * (V / d["propulsion.V_0"]) ** _g(d, "propulsion.n_V")
    )
    aF, bF = _g(d, "propulsion.alpha_F"), _g(d, "propulsion.beta_F")
    Fx, Fy, Fz = T * np.cos(aF) * np.cos(bF), T * np.sin(bF), -T * np.sin(aF) * np.cos(bF)
    xF, yF, zF = _g(d, "propulsion.x_F"), _g(d, "propulsion.y_F"), _g(d, "propulsion.z_F")
    M = (yF * Fz - zF * Fy, zF * Fx - xF * Fz, xF * Fy - yF * Fx)
    return T, (Fx, Fy, Fz), M


def _rotational(pqr, M, d):
    """(ṗ, q̇, ṙ) from J ω̇ = M − ω × (J ω), the 3×3 system written out."""
    p, q, r = pqr
    Ixx, Iyy, Izz, Ixz = d["mass.Ixx"], d["mass.Iyy"], d["mass.Izz"], _g(d, "mass.Ixz")
    hx, hy, hz = Ixx * p - Ixz * r, Iyy * q, Izz * r - Ixz * p
    rhs = (M[0] - (q * hz - r * hy), M[1] - (r * hx - p * hz), M[2] - (p * hy - q * hx))
    det = Ixx * Izz - Ixz**2
    return (Izz * rhs[0] + Ixz * rhs[2]) / det, rhs[1] / Iyy, (Ixz * rhs[0] + Ixx * rhs[2]) / det


def _navigation(x, uvw):
    """Euler-angle rates (3-2-1) and NED position rates (ẋ, ẏ, Ḣ)."""
    p, q, r, phi, th, psi = x[3:9]
    u, v, w = uvw
    cf, sf, ct, st = np.cos(phi), np.sin(phi), np.cos(th), np.sin(th)
    cp, sp = np.cos(psi), np.sin(psi)
    euler = (p + np.tan(th) * (q * sf + r * cf), q * cf - r * sf, (q * sf + r * cf) / ct)
    xd = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    yd = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    Hd = st * u - sf * ct * v - cf * ct * w
    return euler, (xd, yd, Hd)


def _evaluate(x, u, d, adot):
    """Everything at state ``x``, controls ``u``, with the trial α̇ ``adot`` in the aero."""
    V, al, be, p, q, r, phi, th = x[:8]
    m = d["mass.m"]
    ub, vb, wb = V * np.cos(al) * np.cos(be), V * np.sin(be), V * np.sin(al) * np.cos(be)
    rho = density(x[11])
    out = _aero(x, u, d, adot, rho)
    T, FT, MT = _thrust(V, rho, u[0], d)
    X, Yb, Z = (fa + ft for fa, ft in zip(out["F_aero"], FT, strict=True))
    Mtot = tuple(ma + mt for ma, mt in zip(out["M_aero"], MT, strict=True))
    udot = r * vb - q * wb + X / m - G * np.sin(th)
    vdot = p * wb - r * ub + Yb / m + G * np.sin(phi) * np.cos(th)
    wdot = q * ub - p * vb + Z / m + G * np.cos(phi) * np.cos(th)
    Vdot = (ub * udot + vb * vdot + wb * wdot) / V
    uw2 = ub**2 + wb**2
    alphadot = (ub * wdot - wb * udot) / uw2
    betadot = (V * vdot - vb * Vdot) / (V * np.sqrt(uw2))
    pdot, qdot, rdot = _rotational((p, q, r), Mtot, d)
    euler, pos = _navigation(x, (ub, vb, wb))
    f = (Vdot, alphadot, betadot, pdot, qdot, rdot, *euler, *pos)
    out.update({"xdot": np.array(f), "alphadot": alphadot, "thrust": T, "rho": rho})
    out.update({"X": X, "Yb": Yb, "Z": Z, "M": Mtot, "uvw": (ub, vb, wb)})
    out.update({"n": -Z / (m * G), "ay": Yb / m, "ax": X / m, "gamma_sin": pos[2] / V})
    return out


def _solved(x, u, d):
    """The evaluation at the exact α̇: α̇(trial) = a + b·trial is affine, α̇ = a/(1 − b)."""
    x = np.asarray(x)
    u = np.asarray(u)
    a = _evaluate(x, u, d, 0.0)["alphadot"]
    b = _evaluate(x, u, d, 1.0)["alphadot"] - a
    return _evaluate(x, u, d, a / (1.0 - b))


def xdot(x, u, d):
    """The 12 state derivatives, in the order of ``STATES`` (the last is Ḣ)."""
    return _solved(x, u, d)["xdot"]


def outputs(x, u, d):
    """Outputs: ``n`` (−Z/(m g)), ``ay`` (Y_b/m), ``ax``, ``gamma_sin`` (Ḣ/V), ``thrust``,
    ``alphadot``, ``qbar``, ``rho``, ``L``, ``D``, ``Y`` (wind axes), the coefficients, the body
    forces ``X``, ``Yb``, ``Z``, the moments ``M`` and the body velocities ``uvw``."""
    out = _solved(x, u, d)
    out.pop("xdot")
    out.pop("F_aero")
    out.pop("M_aero")
    return out


def jacobians(x, u, d, h=1e-30):
    """A = ∂ẋ/∂x (12×12), B = ∂ẋ/∂u (12×4) by complex step."""
    x = np.asarray(x, dtype=complex)
    u = np.asarray(u, dtype=complex)
    A = np.zeros((len(STATES), len(STATES)))
    B = np.zeros((len(STATES), len(CONTROLS)))
    for j in range(len(STATES)):
        xp = x.copy()
        xp[j] += 1j * h
        A[:, j] = np.imag(xdot(xp, u, d)) / h
    for j in range(len(CONTROLS)):
        up = u.copy()
        up[j] += 1j * h
        B[:, j] = np.imag(xdot(x, up, d)) / h
    return A, B


# ----------------------------------------------------------------- trims
_TRIM_KEYS = {
    "level": ({"V", "H"}, {"gamma"}),
    "sideslip": ({"V", "H", "beta"}, {"gamma"}),
    "turn": ({"V", "H"}, {"gamma", "beta", "turn_rate", "phi", "n"}),
    "pullup": ({"V", "H", "pitch_rate"}, {"gamma"}),
}
_BASE_UNKNOWNS = ("alpha", "beta", "theta", "throttle", "elevator", "aileron", "rudder")


def _check_condition(kind, cond):
    if kind not in _TRIM_KEYS:
        raise ValueError(f"unknown trim kind {kind!r}; one of {sorted(_TRIM_KEYS)}")
    required, optional = _TRIM_KEYS[kind]
    missing, extra = required - set(cond), set(cond) - required - optional
    if missing or extra:
        raise TypeError(f"trim {kind!r}: missing {sorted(missing)}, unexpected {sorted(extra)}")
    if kind == "turn" and sum(k in cond for k in ("turn_rate", "phi", "n")) != 1:
        raise TypeError("trim 'turn' takes exactly one of turn_rate, phi, n")


def _trim_setup(kind, cond):
    """(fixed values, unknown names, extra equations) of a trim."""
    _check_condition(kind, cond)
    fixed = {"phi": 0.0, "Omega": 0.0, "pitch_rate": 0.0, "gamma": 0.0, "beta": 0.0}
    fixed.update({k: float(v) for k, v in cond.items()})
    unknowns = list(_BASE_UNKNOWNS)
    extras = []
    if kind == "sideslip":
        unknowns[unknowns.index("beta")] = "phi"
    if kind == "turn":
        if "beta" in cond:
            unknowns.remove("beta")
        else:
            extras.append("ay")
        if "turn_rate" in cond:
            fixed["Omega"] = fixed.pop("turn_rate")
            unknowns.append("phi")
        elif "phi" in cond:
            unknowns.append("Omega")
        else:
            unknowns += ["phi", "Omega"]
            extras.append("n")
    return fixed, unknowns, extras


def _trim_point(vals):
    """(x, u) of a trim from its values; rates p, q, r of a turn Ω about the vertical (plus a
    pull-up pitch rate)."""
    Om, phi, th = vals["Omega"], vals["phi"], vals["theta"]
    p = -Om * np.sin(th)
    q = Om * np.sin(phi) * np.cos(th) + vals["pitch_rate"]
    r = Om * np.cos(phi) * np.cos(th)
    x = [vals["V"], vals["alpha"], vals["beta"], p, q, r, phi, th, 0.0, 0.0, 0.0, vals["H"]]
    u = [vals[k] for k in CONTROLS]
    return np.array(x), np.array(u)


def _trim_residual(z, d, fixed, unknowns, extras):
    """Scaled equations: accelerations / g, angular accelerations × I/(m g length),
    Ḣ/V − sin γ, then a_y/g and n − n_given when asked."""
    vals = fixed | dict(zip(unknowns, z, strict=True))
    x, u = _trim_point(vals)
    out = _solved(x, u, d)
    f = out["xdot"]
    V, m, b, c = vals["V"], d["mass.m"], d["geometry.b"], d["geometry.c"]
    res = [f[0] / G, f[1] * V / G, f[2] * V / G]
    res += [f[3] * d["mass.Ixx"] / (m * G * b), f[4] * d["mass.Iyy"] / (m * G * c)]
    res += [f[5] * d["mass.Izz"] / (m * G * b), out["gamma_sin"] - np.sin(vals["gamma"])]
    if "ay" in extras:
        res.append(out["ay"] / G)
    if "n" in extras:
        res.append(out["n"] - vals["n"])
    return np.array(res)


def _trim_guess(kind, d, fixed, unknowns):
    V, H, gam = fixed["V"], fixed["H"], fixed["gamma"]
    phi = fixed["phi"]
    if "n" in fixed:
        if not fixed["n"] > 1.0:
            raise ValueError(f"a turn needs n > 1, not {fixed['n']}")
        phi = math.acos(1.0 / fixed["n"])
    elif fixed["Omega"] != 0.0:
        phi = math.atan(fixed["Omega"] * V / G)
    n = math.cos(gam) / math.cos(phi) + fixed["pitch_rate"] * V / G
    CL = n * d["mass.m"] * G / (0.5 * np.real(density(H)) * V**2 * d["geometry.S"])
    alpha = (CL - _g(d, "aero.CL.zero")) / d["aero.CL.alpha"]
    Cm_de = _g(d, "aero.Cm.elevator")
    de = -(_g(d, "aero.Cm.zero") + _g(d, "aero.Cm.alpha") * alpha) / Cm_de if Cm_de else 0.0
    guess = {"alpha": alpha, "beta": 0.0, "theta": alpha + gam, "throttle": 0.5}
    guess.update({"elevator": de, "aileron": 0.0, "rudder": 0.0, "phi": phi})
    guess["Omega"] = G * math.tan(phi) / V
    return np.array([guess[k] for k in unknowns])


def trim(kind, d, **condition):
    """Trimmed ``(x, u)``.

    kinds and condition keywords (SI, rad, rad/s):
      ``level``: V, H, gamma=0 (φ = p = q = r = ψ = 0);
      ``sideslip``: V, H, beta, gamma=0 (φ unknown);
      ``turn``: V, H, gamma=0, exactly one of turn_rate (Ω) / phi / n, optional beta (without
      it the turn is ball-centred, a_y = 0);
      ``pullup``: V, H, pitch_rate, gamma=0 (φ = p = r = 0).
    """
    fixed, unknowns, extras = _trim_setup(kind, condition)
    z0 = _trim_guess(kind, d, fixed, unknowns)

    def fun(z):
        return np.real(_trim_residual(z, d, fixed, unknowns, extras))

    def jac(z, h=1e-30):
        cols = []
        for j in range(len(z)):
            zp = np.asarray(z, dtype=complex).copy()
            zp[j] += 1j * h
            cols.append(np.imag(_trim_residual(zp, d, fixed, unknowns, extras)) / h)
        return np.array(cols).T

    sol = least_squares(fun, z0, jac=jac, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    z = sol.x
    for _ in range(3):  # Newton polish with the exact Jacobian
        z = z - np.linalg.solve(jac(z), fun(z))
    if not np.max(np.abs(fun(z))) <= 1e-11:
        raise RuntimeError(f"trim {kind!r} {condition} did not converge: {fun(z)}")
    return _trim_point(fixed | dict(zip(unknowns, z, strict=True)))
