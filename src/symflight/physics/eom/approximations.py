"""Analytic approximations of the modes, beside the exact eigenvalues.

The longitudinal ones below; the lateral ones (Dutch roll, roll subsidence, spiral) in
:func:`lateral_terms`.

Plain numpy, vectorised: every ``*_terms`` function takes scalars or arrays (one
entry per flight condition), so a study evaluates them for all its points at
once; :func:`approximations` wraps them for one :class:`~symflight.OperatingPoint`.

Short period (V̇ = 0, M_F = 0, small γ, α̇ effects neglected), states (q, α)::

    A = [[m_q/I_yy, m_α/I_yy], [1 − L_q/(mV), −(T + L_α)/(mV)]],  B = [m_δp/I_yy, −L_δp/(mV)]

with m_q = q̄Sc·C_mq·ℓ/(kV*), m_α = q̄Sc·C_mα, L_q = q̄S·C_Lq·ℓ/(kV*), L_α = q̄S·C_Lα,
m_δp = q̄Sc·C_mδp, L_δp = q̄S·C_Lδp (the deck's rate convention ℓ/(kV*), c/V_ref for
the course decks).

Phugoid and height mode (constant C_L and C_D, α set by the elevator), states
(V̄ = ΔV/V_E, ΔH, γ)::

    [[U_V, U_H, U_γ], [0, 0, V_E], [Γ_V, Γ_H, 0]]

U_V = (n_V − 2)g/(V_E E), U_H = (n_ρ − 1)ρ_H g/(V_E E), U_γ = −g/V_E,
Γ_V = 2g/V_E + (n_V − 2)g tan(α_E + α_F)/(V_E E),
Γ_H = [g/V_E + (n_ρ − 1)g tan(α_E + α_F)/(V_E E)]·ρ_H, E = L/D, ρ_H = (1/ρ)dρ/dH;
closed forms s₁ ≈ gρ_H(2n_ρ − n_V)/(V_E E(2g/V_E² − ρ_H)) (height mode),
ω_n ≈ √(g(2g/V_E² − ρ_H)), and the phugoid's real part from the trace,
σ ≈ (U_V − s₁)/2.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from symflight.io.units import STANDARD_GRAVITY

__all__ = [
    "short_period_terms",
    "phugoid_terms",
    "approximations",
    "Approximations",
    "longitudinal_approximations",
    "six_dof_approximations",
    "lateral_terms",
    "LATERAL_NOTE",
    "point_values",
    "ENGINE_NOTE",
    "SHORT_PERIOD_NOTE",
    "pair_roots",
    "divergence_note",
]

#: why the short-period approximation differs from the exact result
SHORT_PERIOD_NOTE = (
    "The 2x2 short-period model holds V constant and neglects C_m_alphadot "
    "(and C_L_alphadot), the thrust moment M_F, gravity and the coupling with the "
    "phugoid; the neglected C_m_alphadot adds damping (it enters q-dot through "
    "alphadot = q - gammadot), so the exact damping is usually higher than the "
    "approximation's."
)

#: how the engine type shapes the height mode
ENGINE_NOTE = (
    "The height-mode root s1 is proportional to (2 n_rho - n_V): the larger it is, "
    "the more damped the height mode. Typical values: rocket 0, supersonic jet 1, "
    "subsonic jet 2, turbofan 2-3, piston engine 3."
)


def short_period_terms(
    *,
    V: Any,
    rho: Any,
    T: Any,
    m: Any,
    Iyy: Any,
    S: Any,
    c: Any,
    rate_scale: Any,
    CL_alpha: Any,
    CL_q: Any,
    CL_elevator: Any,
    Cm_alpha: Any,
    Cm_q: Any,
    Cm_elevator: Any,
) -> dict[str, np.ndarray]:
    """The 2×2 short-period model, its characteristic polynomial, ω_n and ζ.

    All arguments are scalars or arrays (SI); ``rate_scale`` is ℓ/(kV*).

    Returns
    -------
    dict
        ``A`` (..., 2, 2) and ``B`` (..., 2) in states (q, α); ``c1``, ``c0`` of
        λ² + c1 λ + c0; ``wn`` = √c0 (NaN if c0 ≤ 0), ``zeta`` = c1/(2 wn);
        ``eigenvalues`` (..., 2) complex; the dimensional derivatives ``m_q``,
        ``m_alpha``, ``L_q``, ``L_alpha``, ``m_elevator``, ``L_elevator``.
    """
    V, rho, T = np.asarray(V, float), np.asarray(rho, float), np.asarray(T, float)
    qS = 0.5 * rho * V**2 * S
    m_q = qS * c * Cm_q * rate_scale
    m_a = qS * c * Cm_alpha
    L_q = qS * CL_q * rate_scale
    L_a = qS * CL_alpha
    m_de = qS * c * Cm_elevator
    L_de = qS * CL_elevator
    mV = m * V
    a11, a12 = m_q / Iyy, m_a / Iyy
    a21, a22 = 1.0 - L_q / mV, -(T + L_a) / mV
    A = np.stack([np.stack([a11, a12], -1), np.stack([a21 * np.ones_like(a11), a22], -1)], -2)
    B = np.stack([m_de / Iyy, -L_de / mV], -1)
    c1 = -m_q / Iyy + (L_a + T) / mV
    c0 = -m_a / Iyy - m_q * (T + L_a) / (Iyy * mV) + L_q * m_a / (Iyy * mV)
    with np.errstate(invalid="ignore", divide="ignore"):
        wn = np.where(c0 > 0, np.sqrt(np.abs(c0)), np.nan)
        zeta = c1 / (2.0 * wn)
    disc = np.sqrt((c1**2 - 4.0 * c0).astype(complex))
    eigs = np.stack([(-c1 + disc) / 2.0, (-c1 - disc) / 2.0], -1)
    return {
        "A": A,
        "B": B,
        "c1": c1,
        "c0": c0,
        "wn": wn,
        "zeta": zeta,
        "eigenvalues": eigs,
        "m_q": m_q,
        "m_alpha": m_a,
        "L_q": L_q,
        "L_alpha": L_a,
        "m_elevator": m_de,
        "L_elevator": L_de,
    }


def phugoid_terms(
    *,
    V: Any,
    E: Any,
    rho_H: Any,
    alpha: Any,
    alpha_F: Any,
    n_V: Any,
    n_rho: Any,
    g: Any = STANDARD_GRAVITY,
) -> dict[str, np.ndarray]:
    """The 3×3 phugoid/height-mode model and its closed-form roots.

    ``g`` is the acceleration of gravity (the deck's ``environment.gravity``; g_n by
    default), like the other inputs a scalar or an array.

    Returns
    -------
    dict
        ``A`` (..., 3, 3) in states (V̄, ΔH, γ); its ``eigenvalues`` (..., 3) sorted
        (complex pair first, positive imaginary part first, then the real root);
        the closed forms ``s1`` (height root), ``wn`` (phugoid ω_n), ``sigma``
        (phugoid real part, (trace − s1)/2), ``zeta`` = −σ/ω_n; and ``U_V``, ``U_H``,
        ``U_gamma``, ``Gamma_V``, ``Gamma_H``, ``engine_factor`` = 2n_ρ − n_V.
    """
    g = np.asarray(g, float)
    V, E, rho_H = np.asarray(V, float), np.asarray(E, float), np.asarray(rho_H, float)
    tan = np.tan(np.asarray(alpha, float) + alpha_F)
    U_V = (n_V - 2.0) * g / (V * E)
    U_H = (n_rho - 1.0) * rho_H * g / (V * E)
    U_g = -g / V
    G_V = 2.0 * g / V + (n_V - 2.0) * g * tan / (V * E)
    G_H = (g / V + (n_rho - 1.0) * g * tan / (V * E)) * rho_H
    zero = np.zeros_like(U_V)
    A = np.stack(
        [
            np.stack([U_V, U_H, U_g], -1),
            np.stack([zero, zero, V * np.ones_like(U_V)], -1),
            np.stack([G_V, G_H, zero], -1),
        ],
        -2,
    )
    eigs = np.linalg.eigvals(A)
    order = np.argsort(-np.abs(eigs.imag) * 1e6 - eigs.imag, axis=-1)
    eigs = np.take_along_axis(eigs, order, -1)
    bracket = 2.0 * g / V**2 - rho_H
    s1 = g * rho_H * (2.0 * n_rho - n_V) / (V * E * bracket)
    wn = np.sqrt(g * bracket)
    sigma = (U_V - s1) / 2.0
    return {
        "A": A,
        "eigenvalues": eigs,
        "s1": s1,
        "wn": wn,
        "sigma": sigma,
        "zeta": -sigma / wn,
        "U_V": U_V,
        "U_H": U_H,
        "U_gamma": U_g,
        "Gamma_V": G_V,
        "Gamma_H": G_H,
        "engine_factor": 2.0 * n_rho - n_V + zero,
    }


@dataclass(frozen=True)
class Approximations:
    """A model's analytic approximations: one vectorised evaluation and its columns.

    Attributes
    ----------
    evaluate : callable
        ``evaluate(values) -> {group: {name: array}}`` from ``values``, the states,
        controls, outputs and deck parameters by name (scalars or arrays).
    columns : tuple of (column, unit, group, key)
        The study columns: ``approx.short_period.wn`` is ``evaluate(...)["short_period"]["wn"]``.
    """

    evaluate: Any
    columns: tuple[tuple[str, str, str, str], ...]


def _longitudinal(values: Mapping[str, Any]) -> dict[str, dict[str, np.ndarray]]:
    """Both longitudinal approximations, from states, outputs and deck parameters."""
    v = values
    sp = short_period_terms(
        V=v["V"],
        rho=v["rho"],
        T=v["T"],
        m=v["mass.m"],
        Iyy=v["mass.Iyy"],
        S=v["geometry.S"],
        c=v["geometry.c"],
        rate_scale=v["rate_scale"],
        CL_alpha=v["CL_alpha"],
        CL_q=v["CL_q"],
        CL_elevator=v["CL_elevator"],
        Cm_alpha=v["Cm_alpha"],
        Cm_q=v["Cm_q"],
        Cm_elevator=v["Cm_elevator"],
    )
    with np.errstate(all="ignore"):
        ph = phugoid_terms(
            V=v["V"],
            E=v["L_over_D"],
            rho_H=v["rho_H"],
            alpha=v["alpha"],
            alpha_F=v["alpha_F"],
            n_V=v["n_V"],
            n_rho=v["n_rho"],
            g=v["environment.gravity"],
        )
    return {"short_period": sp, "phugoid_height": ph}


longitudinal_approximations = Approximations(
    evaluate=_longitudinal,
    columns=(
        ("approx.short_period.wn", "rad/s", "short_period", "wn"),
        ("approx.short_period.zeta", "-", "short_period", "zeta"),
        ("approx.phugoid.wn", "rad/s", "phugoid_height", "wn"),
        ("approx.phugoid.zeta", "-", "phugoid_height", "zeta"),
        ("approx.phugoid.sigma", "1/s", "phugoid_height", "sigma"),
        ("approx.height.eigenvalue", "1/s", "phugoid_height", "s1"),
    ),
)


#: why the lateral approximations differ from the exact modes
LATERAL_NOTE = (
    "The approximations neglect the product of inertia I_xz, the coupling of roll and "
    "yaw in the Dutch roll (the 2x2 (beta, r) model has no p or phi), gravity and the "
    "side force's rate terms in the Dutch roll, and the spiral's and roll mode's coupling "
    "with the Dutch roll beyond the quartic's last two coefficients; they are best when "
    "the Dutch roll is lightly coupled with roll (small |phi/beta|)."
)


def lateral_terms(
    *,
    V: Any,
    qbar: Any,
    m: Any,
    Ixx: Any,
    Izz: Any,
    S: Any,
    b: Any,
    rate_scale: Any,
    derivatives: Mapping[str, Any],
    g: Any = STANDARD_GRAVITY,
) -> dict[str, Any]:
    """The Dutch roll (β, r), roll subsidence (p) and spiral approximations.

    Dimensional derivatives Y_β = q̄S·C_Yβ/m, L_β = q̄Sb·C_lβ/I_xx, N_β = q̄Sb·C_nβ/I_zz
    (and the rate ones with ``rate_scale`` = b/(kV*)) of the lateral quartic with
    states (β, p, r, φ); then::

        Dutch roll: A_dr = [[Y_β/V, Y_r/V − 1], [N_β, N_r]]: ω_n² = det, 2ζω_n = −trace
        roll:       λ_R = L_p  (τ_R = −1/L_p)
        spiral:     λ_S = (g/V)(L_β N_r − L_r N_β)/(L_p N_β − L_β N_p + g L_β/V)

    the spiral from the quartic's last two coefficients (−E/D), the roll from its
    rolling moment alone.  ``derivatives`` holds ``CY_beta``, ``CY_r``, ``Cl_beta``,
    ``Cl_p``, ``Cl_r``, ``Cn_beta``, ``Cn_p``, ``Cn_r``; ``g`` is the acceleration of
    gravity (the deck's ``environment.gravity``; g_n by default).  Vectorised.
    """
    d = {k: np.asarray(v, float) for k, v in derivatives.items()}
    V, qbar = np.asarray(V, float), np.asarray(qbar, float)
    qS = qbar * S
    Y_b, Y_r = qS * d["CY_beta"] / m, qS * d["CY_r"] * rate_scale / m
    L_b = qS * b * d["Cl_beta"] / Ixx
    L_p, L_r = (qS * b * d[k] * rate_scale / Ixx for k in ("Cl_p", "Cl_r"))
    N_b = qS * b * d["Cn_beta"] / Izz
    N_p, N_r = (qS * b * d[k] * rate_scale / Izz for k in ("Cn_p", "Cn_r"))
    a11, a12 = Y_b / V, Y_r / V - 1.0
    det = a11 * N_r - a12 * N_b
    trace = a11 + N_r
    g = np.asarray(g, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        wn = np.where(det > 0, np.sqrt(np.abs(det)), np.nan)
        zeta = -trace / (2.0 * wn)
        spiral = (g / V) * (L_b * N_r - L_r * N_b) / (L_p * N_b - L_b * N_p + g * L_b / V)
        tau = -1.0 / L_p
    disc = np.sqrt((trace**2 - 4.0 * det).astype(complex))
    eigs = np.stack([(trace + disc) / 2.0, (trace - disc) / 2.0], -1)
    A = np.stack([np.stack([a11, a12], -1), np.stack([N_b, N_r], -1)], -2)
    return {
        "A": A,
        "wn": wn,
        "zeta": zeta,
        "eigenvalues": eigs,
        "roll": L_p,
        "tau_R": tau,
        "spiral": spiral,
        "Y_beta": Y_b,
        "L_beta": L_b,
        "L_p": L_p,
        "L_r": L_r,
        "N_beta": N_b,
        "N_p": N_p,
        "N_r": N_r,
    }


_LATERAL_INPUTS = ("CY_beta", "CY_r", "Cl_beta", "Cl_p", "Cl_r", "Cn_beta", "Cn_p", "Cn_r")


def _six_dof(values: Mapping[str, Any]) -> dict[str, dict[str, np.ndarray]]:
    """The longitudinal approximations and the lateral ones."""
    v = values
    lateral = lateral_terms(
        V=v["V"],
        qbar=v["qbar"],
        m=v["mass.m"],
        Ixx=v["mass.Ixx"],
        Izz=v["mass.Izz"],
        S=v["geometry.S"],
        b=v["geometry.b"],
        rate_scale=v["rate_scale_lateral"],
        derivatives={k: v[k] for k in _LATERAL_INPUTS},
        g=v["environment.gravity"],
    )
    return {**_longitudinal(v), "lateral": lateral}


six_dof_approximations = Approximations(
    evaluate=_six_dof,
    columns=(
        *longitudinal_approximations.columns,
        ("approx.dutch_roll.wn", "rad/s", "lateral", "wn"),
        ("approx.dutch_roll.zeta", "-", "lateral", "zeta"),
        ("approx.roll.eigenvalue", "1/s", "lateral", "roll"),
        ("approx.spiral.eigenvalue", "1/s", "lateral", "spiral"),
    ),
)


def point_values(op: Any) -> dict[str, Any]:
    """States, controls, outputs and deck parameters of one operating point, by name."""
    model = op.model
    params = dict(zip(model.param_names, map(float, model.param_values), strict=True))
    return {**params, **op.states, **op.controls, **op.outputs}


def approximations(op: Any) -> dict[str, dict[str, Any]]:
    """The model's approximations at one operating point, as plain floats/lists.

    Parameters
    ----------
    op : OperatingPoint

    Returns
    -------
    dict
        ``{"short_period": {...}, "phugoid_height": {...}}`` with the matrices as
        lists, eigenvalues as ``[re, im]`` pairs and the notes (empty if the model
        declares no approximations).
    """
    approx = op.model.spec.approximations
    if approx is None:
        return {}
    groups = approx.evaluate(point_values(op))
    out = {name: _plain(group) for name, group in groups.items()}
    if "short_period" in out:
        out["short_period"].update(states=["q", "alpha"], note=SHORT_PERIOD_NOTE)
    if "phugoid_height" in out:
        out["phugoid_height"].update(states=["V/V_E", "H", "gamma"], note=ENGINE_NOTE)
    if "lateral" in out:
        out["lateral"].update(states=["beta", "r"], note=LATERAL_NOTE)
    return out


def _plain(d: Mapping[str, np.ndarray]) -> dict[str, Any]:
    res: dict[str, Any] = {}
    for k, v in d.items():
        v = np.asarray(v)
        if np.iscomplexobj(v):
            res[k] = [[float(e.real), float(e.imag)] for e in v.ravel()]
        elif v.ndim == 0:
            res[k] = float(v)
        else:
            res[k] = v.tolist()
    return res


# ------------------------------------------------------------------ pairing with the exact
def pair_roots(approx: Any, exact: Any) -> np.ndarray:
    """For each approximate root, the exact root of the same mode it stands for.

    Vectorised over leading axes.  Of two approximate and two exact roots (a mode of two
    roots: a pair, or an overdamped or split mode), the one-to-one pairing of least total
    distance in the complex plane; otherwise each approximate root's nearest exact root.
    Absent exact roots are NaN.

    Parameters
    ----------
    approx : array_like
        ``(..., k)`` complex: the approximation's roots of one mode.
    exact : array_like
        ``(..., m)`` complex: the exact roots of the mode the labelling gave that name.

    Returns
    -------
    numpy.ndarray
        ``(..., k)`` indices into ``exact`` (−1 where no exact root is there).
    """
    a = np.asarray(approx, dtype=complex)
    e = np.asarray(exact, dtype=complex)
    with np.errstate(invalid="ignore"):
        d = np.abs(a[..., :, None] - e[..., None, :])  # (..., k, m)
    d = np.where(np.isnan(d), np.inf, d)
    nearest = np.argmin(d, axis=-1)
    nearest = np.where(np.isfinite(np.min(d, axis=-1, initial=np.inf)), nearest, -1)
    if a.shape[-1] != 2 or e.shape[-1] != 2:
        return nearest
    straight = d[..., 0, 0] + d[..., 1, 1]
    crossed = d[..., 0, 1] + d[..., 1, 0]
    both = np.isfinite(straight) | np.isfinite(crossed)
    one_to_one = np.where((crossed < straight)[..., None], [1, 0], [0, 1])
    return np.where(both[..., None], one_to_one, nearest)


def divergence_note(title: str, approx: Any, exact: Any, method: str) -> str | None:
    """A sentence naming the exact roots of a mode that diverge (None if none does).

    Each exact root is named with the approximate root paired with it
    (:func:`pair_roots`), and whether the approximation (``method``) shows the divergence.

    Parameters
    ----------
    title : str
        The mode's words (``short period``).
    approx, exact : sequence of complex
        The approximation's roots and the exact roots of the mode.
    method : str
        The approximation's name (``2×2 (q, α)``).
    """
    approx = [complex(z) for z in approx]
    exact = [complex(z) for z in exact]
    if not exact or not approx:
        return None
    index = pair_roots(approx, exact).tolist()
    by_exact = {j: approx[i] for i, j in enumerate(index) if j >= 0}
    parts = []
    for j, e in enumerate(exact):
        if not e.real > 0.0 or (e.imag < 0.0 and e.conjugate() in exact):
            continue  # (stable, or the second root of a pair)
        a = by_exact.get(j)
        root = _root_text(e)
        if a is None:
            parts.append(f"the exact root λ = {root} 1/s diverges (t₂ = {_double(e)} s)")
        elif a.real > 0.0:
            parts.append(
                f"the exact root λ = {root} 1/s diverges (t₂ = {_double(e)} s), as the "
                f"{method} model's {_root_text(a)} 1/s does"
            )
        else:
            parts.append(
                f"the exact root λ = {root} 1/s diverges (t₂ = {_double(e)} s), where the "
                f"{method} model's {_root_text(a)} 1/s is stable: the approximation "
                "misses the instability"
            )
    if not parts:
        return None
    return f"{title[:1].upper()}{title[1:]}: " + "; ".join(parts) + "."


def _root_text(z: complex) -> str:
    if z.imag == 0.0:
        return f"{z.real:+.4g}"
    return f"{z.real:+.4g} ± {abs(z.imag):.4g}j"


def _double(z: complex) -> str:
    return f"{np.log(2.0) / z.real:.3g}"
