"""Modes of a linear model: eigen-analysis, labelling by eigenvector content, figures.

Each eigenvalue's *participation factors* p_ki = |w_ik v_ki| (left and right
eigenvectors; independent of the states' units) say which states make up the
mode.  A mode is labelled by the family of states that dominates it (for the
longitudinal model: q and α → ``short_period``, V and γ → ``phugoid``, H →
``height``, x → ``range``), not by the eigenvalues' size; an overdamped short
period (two real roots dominated by q, α) is still one ``short_period`` mode.
Oscillatory pairs are placed before real roots, so a statically unstable airplane
(short period split into a fast subsidence and a divergence, phugoid and height
mode merged into one oscillation) gets ``short_period`` = the two real roots and
``phugoid`` = the oscillation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .linear import LinearModel

__all__ = ["Mode", "modes", "eigen", "modal_response", "ModalResponse", "second_order"]

_LN2 = math.log(2.0)
_IMAG_TOL = 1e-9


@dataclass(frozen=True)
class Mode:
    """One mode: its eigenvalues and second-order figures (SI, seconds, rad/s).

    Attributes
    ----------
    name : str
        ``short_period``, ``phugoid``, ``height``, ``range`` (or ``mode_<k>``).
    eigenvalues : tuple of complex
        One real root, two real roots, or a complex pair (positive imaginary first).
    wn, zeta : float or None
        Natural frequency (rad/s) and damping ratio; for one real root wn = |λ|
        and ζ = ±1; None for a zero root.
    period : float or None
        2π/(ωn√(1−ζ²)) for an oscillation, else None.
    settling_time : float or None
        4.6/(ζωn) (5 %), from the slowest root for real modes; None if not stable.
    time_to_half, time_to_double : float or None
        ln 2/|Re λ| of the slowest root, for a convergent / divergent mode.
    stable, oscillatory : bool
        All Re λ < 0; Im λ ≠ 0.
    participation : dict
        ``{state: share}`` (sums to 1) of the mode's first eigenvalue.
    shape : dict
        ``{state: (magnitude, phase_rad)}`` of the eigenvector, normalised to the
        largest component (in the linear model's SI units) with phase 0 there.
    """

    name: str
    eigenvalues: tuple[complex, ...]
    wn: float | None
    zeta: float | None
    period: float | None
    settling_time: float | None
    time_to_half: float | None
    time_to_double: float | None
    stable: bool
    oscillatory: bool
    participation: dict[str, float]
    shape: dict[str, tuple[float, float]]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (eigenvalues as ``[re, im]`` pairs)."""
        return {
            "name": self.name,
            "eigenvalues": [[float(e.real), float(e.imag)] for e in self.eigenvalues],
            "wn": self.wn,
            "zeta": self.zeta,
            "period": self.period,
            "settling_time": self.settling_time,
            "time_to_half": self.time_to_half,
            "time_to_double": self.time_to_double,
            "stable": self.stable,
            "oscillatory": self.oscillatory,
            "participation": self.participation,
            "shape": {k: [m, p] for k, (m, p) in self.shape.items()},
        }

    def summary(self) -> str:
        """One line for people."""
        lam = self.eigenvalues[0]
        lam_s = (
            f"{lam.real:.5g} ± {abs(lam.imag):.5g}j"
            if self.oscillatory
            else ", ".join(f"{e.real:.5g}" for e in self.eigenvalues)
        )

        def fmt(v: float | None, unit: str) -> str:
            return "-" if v is None else f"{v:.4g}{unit}"

        half = (
            f"t_half {fmt(self.time_to_half, ' s')}"
            if self.time_to_double is None
            else f"t_double {fmt(self.time_to_double, ' s')}"
        )
        return (
            f"{self.name:<13} λ = {lam_s:<24} wn {fmt(self.wn, ' rad/s'):<13} "
            f"zeta {fmt(self.zeta, ''):<8} T {fmt(self.period, ' s'):<9} "
            f"ts {fmt(self.settling_time, ' s'):<9} {half}"
            f"{'' if self.stable else '  UNSTABLE' if self.wn else '  neutral'}"
        )


def second_order(eigs: Sequence[complex]) -> dict[str, float | None]:
    """ωn, ζ, period, settling time and time to half/double of one mode's roots."""
    eigs = list(eigs)
    re = [e.real for e in eigs]
    slow = min(eigs, key=lambda e: abs(e.real))
    out: dict[str, float | None] = dict.fromkeys(
        ("wn", "zeta", "period", "settling_time", "time_to_half", "time_to_double")
    )
    if len(eigs) == 2 and abs(eigs[0].imag) > _IMAG_TOL:
        wn = abs(eigs[0])
        out["wn"], out["zeta"] = wn, -eigs[0].real / wn
        out["period"] = 2.0 * math.pi / abs(eigs[0].imag)
    elif len(eigs) == 2:
        product = re[0] * re[1]
        if product > 0:
            wn = math.sqrt(product)
            out["wn"], out["zeta"] = wn, -(re[0] + re[1]) / (2.0 * wn)
    else:
        if abs(re[0]) > 0.0:
            out["wn"], out["zeta"] = abs(re[0]), -math.copysign(1.0, re[0])
    sigma = slow.real
    if max(re) < 0:
        out["settling_time"] = 4.6 / -sigma
        out["time_to_half"] = _LN2 / -sigma
    elif sigma > 0 or max(re) > 0:
        fastest_unstable = max(re)
        out["time_to_double"] = _LN2 / fastest_unstable
    return out


def eigen(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, right eigenvectors (columns) and participation factors (states × modes).

    ``A`` may also be a stack ``(N, n, n)``; the results are then stacked too.
    """
    lam, V = np.linalg.eig(A)
    W = np.linalg.inv(V)
    P = np.abs(np.swapaxes(W, -1, -2) * V)
    P = P / np.maximum(P.sum(axis=-2, keepdims=True), np.finfo(float).tiny)
    return lam, V, P


def _groups(lam: np.ndarray) -> list[list[int]]:
    used: set[int] = set()
    groups = []
    order = sorted(range(len(lam)), key=lambda i: (-abs(lam[i]), -lam[i].imag))
    for i in order:
        if i in used:
            continue
        used.add(i)
        if abs(lam[i].imag) > _IMAG_TOL * max(1.0, abs(lam[i])):
            j = min(
                (k for k in range(len(lam)) if k not in used),
                key=lambda k: abs(lam[k] - np.conj(lam[i])),
            )
            used.add(j)
            pair = [i, j] if lam[i].imag > 0 else [j, i]
            groups.append(pair)
        else:
            groups.append([i])
    return groups


def modes(
    lin: LinearModel, families: dict[str, tuple[tuple[str, ...], int]] | None = None
) -> list[Mode]:
    """Eigen-analysis and labelled modes of a linear model.

    Parameters
    ----------
    lin : LinearModel
    families : dict, optional
        ``{mode name: (states, capacity)}``; default from the model's equations of
        motion (``MODE_FAMILIES``).

    Returns
    -------
    list of Mode
        Fastest first (by |λ|).
    """
    if families is None:
        families = lin.operating_point.model.module.MODE_FAMILIES
    names = list(lin.state_names)
    lam, V, P = eigen(lin.A)
    groups = _groups(lam)

    def score(group: list[int], family: str) -> float:
        states = [s for s in families[family][0] if s in names]
        return float(sum(P[names.index(s), i] for s in states for i in group)) / len(group)

    # Oscillatory pairs are placed first (best-scoring first), then the real roots fill the
    # capacity left: a statically unstable airplane's short period splits into two real
    # roots while the phugoid and height mode merge into a "third oscillatory mode", which
    # is then still called the phugoid rather than left unlabelled.
    candidates = sorted(
        ((score(g, f), gi, f) for gi, g in enumerate(groups) for f in families),
        key=lambda c: (len(groups[c[1]]) != 2 or abs(lam[groups[c[1]][0]].imag) <= 0.0, -c[0]),
    )
    capacity = {f: cap for f, (_, cap) in families.items()}
    members: dict[str, list[int]] = {}
    assigned: dict[int, str] = {}
    for sc, gi, fam in candidates:
        if gi in assigned or not sc > 0.0:  # (NaN scores are never assigned)
            continue
        size = len(groups[gi])
        if capacity[fam] >= size:
            capacity[fam] -= size
            assigned[gi] = fam
            members.setdefault(fam, []).append(gi)
    result: list[Mode] = []
    generic = 0
    labelled: list[tuple[str, list[int]]] = []
    for fam, gis in members.items():
        labelled.append((fam, [i for gi in gis for i in groups[gi]]))
    for gi, g in enumerate(groups):
        if gi not in assigned:
            generic += 1
            labelled.append((f"mode_{generic}", g))
    for name, idx in labelled:
        eigs = tuple(complex(lam[i]) for i in idx)
        if len(eigs) == 2 and eigs[0].imag < eigs[1].imag:
            eigs = (eigs[1], eigs[0])
            idx = [idx[1], idx[0]]
        figures = second_order(eigs)
        first = idx[0]
        vec = V[:, first]
        k = int(np.argmax(np.abs(vec)))
        vec = vec / vec[k]
        shape = {n: (float(abs(vec[j])), float(np.angle(vec[j]))) for j, n in enumerate(names)}
        participation = {n: float(P[j, first]) for j, n in enumerate(names)}
        result.append(
            Mode(
                name=name,
                eigenvalues=eigs,
                stable=all(e.real < 0 for e in eigs),
                oscillatory=any(abs(e.imag) > _IMAG_TOL for e in eigs),
                participation=participation,
                shape=shape,
                **figures,
            )
        )
    result.sort(key=lambda m: -max(abs(e) for e in m.eigenvalues))
    return result


@dataclass(frozen=True)
class ModalResponse:
    """X(t) = Σ_i v_i e^{λ_i t} β_i, by mode.

    Attributes
    ----------
    t : numpy.ndarray
        Times (s).
    total : numpy.ndarray
        ``(len(t), n_states)`` perturbation response (real).
    by_mode : dict
        ``{mode name: (len(t), n_states) array}``; they sum to ``total``.
    beta : numpy.ndarray
        Modal coordinates β = V⁻¹ x0 (complex).
    state_names : tuple of str
    """

    t: np.ndarray
    total: np.ndarray
    by_mode: dict[str, np.ndarray]
    beta: np.ndarray
    state_names: tuple[str, ...]


def modal_response(
    lin: LinearModel, x0: dict[str, float] | np.ndarray, t: np.ndarray
) -> ModalResponse:
    """Free response to an initial perturbation as a sum of modes.

    Parameters
    ----------
    lin : LinearModel
    x0 : dict or array
        Initial perturbation δx(0) (``{"alpha": 0.02}`` or a vector in state order).
    t : array
        Times (s).

    Returns
    -------
    ModalResponse
        With X(t) = Σ v_i e^{λ_i t} β_i and β = V⁻¹ δx(0).
    """
    names = lin.state_names
    if isinstance(x0, dict):
        unknown = set(x0) - set(names)
        if unknown:
            raise KeyError(f"unknown states {sorted(unknown)}; expected {list(names)}")
        x0 = np.array([float(x0.get(n, 0.0)) for n in names])
    x0 = np.asarray(x0, dtype=float)
    t = np.asarray(t, dtype=float)
    lam, V, _ = eigen(lin.A)
    beta = np.linalg.solve(V, x0)
    contrib = V[None, :, :] * (np.exp(np.outer(t, lam)) * beta)[:, None, :]  # (t, state, mode)
    by_mode: dict[str, np.ndarray] = {}
    for mode in modes(lin):
        idx = [int(np.argmin(np.abs(lam - e))) for e in mode.eigenvalues]
        by_mode[mode.name] = np.real(contrib[:, :, idx].sum(axis=2))
    return ModalResponse(t, np.real(contrib.sum(axis=2)), by_mode, beta, tuple(names))
