"""An independent numpy evaluation of the longitudinal equations (complex-step safe).

Written straight from the equations in the issue, with its own ISA (1976 layers to
32 km, geopotential altitude); shares no code with symflight's CasADi model, so
complex-step derivatives of it check symflight's symbolic Jacobians.
"""

from __future__ import annotations

import numpy as np

G = 9.80665
R = 8314.32 / 28.9644
# base geopotential altitude, base temperature, lapse rate
LAYERS = [
    (0.0, 288.15, -0.0065),
    (11000.0, 216.65, 0.0),
    (20000.0, 216.65, 0.001),
    (32000.0, 228.65, 0.0028),
]


def density(H):
    """ISA density; H may be complex (layer chosen by its real part)."""
    p_b = 101325.0
    for k, (h_b, T_b, L) in enumerate(LAYERS):
        top = LAYERS[k + 1][0] if k + 1 < len(LAYERS) else np.inf
        h = H if np.real(H) < top else top
        if L != 0.0:
            T = T_b + L * (h - h_b)
            p = p_b * (T / T_b) ** (-G / (R * L))
        else:
            T = T_b + 0.0 * h
            p = p_b * np.exp(-G * (h - h_b) / (R * T_b))
        if np.real(H) < top:
            return p / (R * T)
        p_b = p


def xdot(x, u, d):
    """State derivative for states (V, gamma, q, alpha, H, x), controls (throttle, elevator).

    ``d`` is the deck's ``numbers`` mapping (dotted paths, SI).
    """
    V, gam, q, alpha, H, _ = x
    thr, de = u
    m, Iyy, S, c = d["mass.m"], d["mass.Iyy"], d["geometry.S"], d["geometry.c"]
    rho = density(H)
    qbar = 0.5 * rho * V**2
    k = d["aero.rates.factor"]
    Vs = d["aero.rates.speed"]
    scale = c / (k * Vs)
    T = (
        thr
        * d["propulsion.T_max"]
        * (rho / d["propulsion.rho_0"]) ** d["propulsion.n_rho"]
        * (V / d["propulsion.V_0"]) ** d["propulsion.n_V"]
    )
    aF = d["propulsion.alpha_F"]
    CL_static = (
        d["aero.CL.zero"]
        + d["aero.CL.alpha"] * alpha
        + d["aero.CL.elevator"] * de
        + d["aero.CL.q"] * q * scale
    )
    # gamma_dot = (L + T sin(a + aF))/(mV) - g cos(gamma)/V with L containing CL_ad * ad_hat,
    # ad = q - gamma_dot: solve the linear equation by hand.
    CLad = d["aero.CL.alphadot"]
    g0 = (qbar * S * CL_static + T * np.sin(alpha + aF)) / (m * V) - G * np.cos(gam) / V
    a = qbar * S * CLad * scale / (m * V)
    gdot = (g0 + a * q) / (1 + a)
    ad = q - gdot
    CL = CL_static + CLad * ad * scale
    CD = d["aero.CD.zero"] + d["aero.CD.k1"] * CL + d["aero.CD.k2"] * CL**2
    Cm = (
        d["aero.Cm.zero"]
        + d["aero.Cm.alpha"] * alpha
        + d["aero.Cm.elevator"] * de
        + d["aero.Cm.q"] * q * scale
        + d["aero.Cm.alphadot"] * ad * scale
    )
    D = qbar * S * CD
    MA = qbar * S * c * Cm
    MF = (d["propulsion.z_F"] * np.cos(aF) + d["propulsion.x_F"] * np.sin(aF)) * T
    return np.array(
        [
            (T * np.cos(alpha + aF) - D) / m - G * np.sin(gam),
            gdot,
            (MA + MF) / Iyy,
            ad,
            V * np.sin(gam),
            V * np.cos(gam),
        ]
    )


def complex_step_jacobians(x, u, d, h=1e-30):
    """A, B by complex step: Im f(x + i h e_j) / h (exact to rounding)."""
    x = np.asarray(x, dtype=complex)
    u = np.asarray(u, dtype=complex)
    A = np.zeros((6, 6))
    B = np.zeros((6, 2))
    for j in range(6):
        xp = x.copy()
        xp[j] += 1j * h
        A[:, j] = np.imag(xdot(xp, u, d)) / h
    for j in range(2):
        up = u.copy()
        up[j] += 1j * h
        B[:, j] = np.imag(xdot(x, up, d)) / h
    return A, B
