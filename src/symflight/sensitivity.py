"""Exact sensitivities of the trim and of every mode to every deck number.

At a trim r(z; c, p) = 0 the unknowns move with a deck parameter p by the implicit
function theorem, dz/dp = −(∂r/∂z)⁻¹ ∂r/∂p, and the state matrix by its *total*
derivative dA/dp = ∂A/∂p + ∂A/∂z·dz/dp (all from CasADi, exact to rounding).  A simple
eigenvalue then moves by dλ/dp = wᴴ (dA/dp) v / (wᴴ v) (v, w its right and left
eigenvectors), and each mode's figures by the chain rule: for λ = σ + iω_d,
ω_n = |λ|, ζ = −σ/|λ|, the period 2π/|ω_d|, the settling time 4.6/(−σ), the times to
half and double ln 2/|σ|.  Repeated eigenvalues (the integrators' zero roots, a double
root) have no derivative of their own: their sensitivities are NaN and the mode is
flagged.  A trim here is square (as many equations as unknowns, none on a limit: a limit
that binds means there is no trim), so no active limit has to be held fixed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .modal import SETTLING

__all__ = ["Sensitivities", "sensitivities", "FIGURE_NAMES"]

#: the mode figures whose derivatives are given, by name (as in ``linearize --json``)
FIGURE_NAMES = ("wn", "zeta", "period", "settling_time", "time_to_half", "time_to_double")
_REPEAT = 1e-7  # relative distance under which two eigenvalues count as repeated


@dataclass(frozen=True)
class Sensitivities:
    """The derivatives of one operating point's trim and modes w.r.t. deck parameters.

    Attributes
    ----------
    wrt : tuple of str
        The deck paths, in column order.
    values : dict
        ``{path: value}`` of the parameters (SI).
    trim : dict
        ``{unknown: array over wrt}``: dz/dp (``alpha``, ``elevator``, ``throttle`` …).
    modes : dict
        ``{"<mode>.<figure>": array over wrt}``: d(figure)/dp; NaN where not defined.
    figures : dict
        ``{"<mode>.<figure>": value}`` at the point, for the elasticities.
    repeated : tuple of str
        Modes with a repeated eigenvalue (no derivative of their own).
    """

    wrt: tuple[str, ...]
    values: dict[str, float]
    trim: dict[str, np.ndarray]
    modes: dict[str, np.ndarray]
    figures: dict[str, float]
    repeated: tuple[str, ...] = field(default=())
    units: dict[str, str] = field(default_factory=dict)  # of every figure, unknown and path

    def rows(self, of: Sequence[str] | None = None) -> list[dict[str, Any]]:
        """``[{"of", "wrt", "value", "elasticity", "unit"}]``, largest |elasticity| first."""
        targets = {**self.modes, **{f"trim.{k}": v for k, v in self.trim.items()}}
        values = self.figures  # (mode figures, CAP, τ_R and trim.<unknown>)
        names = list(of) if of is not None else list(targets)
        out = []
        for name in names:
            for j, path in enumerate(self.wrt):
                d = float(targets[name][j])
                y, p = values.get(name, math.nan), self.values[path]
                elasticity = d * p / y if y and math.isfinite(y) else math.nan
                unit = _per(self.units.get(name, "-"), self.units.get(path, "-"))
                out.append(
                    {"of": name, "wrt": path, "value": d, "elasticity": elasticity, "unit": unit}
                )
        key = [abs(r["elasticity"]) if math.isfinite(r["elasticity"]) else -1.0 for r in out]
        return [r for _, r in sorted(zip(key, out, strict=True), key=lambda t: -t[0])]


#: the SI unit of each mode figure
FIGURE_UNITS = {
    "wn": "rad/s",
    "zeta": "-",
    "period": "s",
    "settling_time": "s",
    "time_to_half": "s",
    "time_to_double": "s",
}


def _per(num: str, den: str) -> str:
    """The unit of d(num)/d(den)."""
    if den == "-":
        return num
    den = f"({den})" if " " in den or "/" in den else den
    return f"1/{den}" if num == "-" else f"{num}/{den}"


def _units(model: Any, figures: Sequence[str], unknowns: Sequence[str], wrt: Sequence[str]):
    from .study.schema import deck_unit

    out = {f: FIGURE_UNITS.get(f.rsplit(".", 1)[-1], "-") for f in figures}
    out.update({"CAP": "1/(g s^2)", "tau_R": "s"})
    out.update({f"trim.{k}": model.spec.signal(k).unit for k in unknowns})
    for path in wrt:
        try:
            out[path] = deck_unit(path)
        except (KeyError, ValueError):  # a table's data entry: the data's own unit
            out[path] = "-"
    return out


def _functions(model: Any, problem: Any, states: tuple[str, ...]) -> Any:
    """One CasADi Function: (z, c, p) -> (∂r/∂z, ∂r/∂p, A, ∂vec A/∂z, ∂vec A/∂p)."""
    import casadi as ca

    z, c, p = problem.z, problem.c, problem.p
    A_full = model.jacobians(problem.x, problem.u, p)[0]
    idx = [model.state_names.index(s) for s in states]
    A = A_full[idx, idx]
    vecA = ca.vec(A)
    y = model.outputs(problem.x, problem.u, p)
    outs = [ca.jacobian(problem.r, z), ca.jacobian(problem.r, p), A]
    outs += [ca.jacobian(vecA, z), ca.jacobian(vecA, p), ca.jacobian(y, z), ca.jacobian(y, p)]
    return ca.Function("sensitivity", [z, c, p], [ca.densify(o) for o in outs])


_CACHE: dict[tuple, tuple[Any, Any]] = {}


def _function(model: Any, problem: Any, states: tuple[str, ...]) -> Any:
    key = (id(problem), states)
    found = _CACHE.get(key)
    if found is None or found[0] is not problem:
        found = _CACHE[key] = (problem, _functions(model, problem, states))
    return found[1]


def _unknown_values(op: Any, names: Sequence[str]) -> np.ndarray:
    values = {**op.outputs, **op.states, **op.controls}
    return np.array([values[n] for n in names])


def sensitivities(op: Any, lin: Any = None, wrt: Sequence[str] | None = None) -> Sensitivities:
    """Exact sensitivities at a trim (see the module text).

    Parameters
    ----------
    op : OperatingPoint
    lin : LinearModel, optional
        Whose states the modes are of (default ``linearize(op)``).
    wrt : sequence of str, optional
        Deck paths (default: every numeric parameter of the model).
    """
    from .linear import linearize
    from .modes import modes

    model = op.model
    lin = lin or linearize(op)
    problem = model.trim_problem(op.trim)
    wrt = tuple(wrt) if wrt is not None else tuple(model.param_names)
    cols = [model.param_names.index(w) for w in wrt]
    z = _unknown_values(op, problem.unknowns)
    c = [op.condition[n] for n in problem.condition_names]
    fn = _function(model, problem, lin.state_names)
    Jz, Jp, A, dAz, dAp, dyz, dyp = (np.asarray(v) for v in fn(z, c, model.param_values))
    try:
        dz = -np.linalg.solve(Jz, Jp[:, cols])  # (n_z, n_wrt)
    except np.linalg.LinAlgError:
        from .errors import UsageError

        raise UsageError("sensitivity", "the trim's Jacobian is singular here") from None
    n = A.shape[0]
    dA = (dAp[:, cols] + dAz @ dz).reshape(n, n, len(cols), order="F")  # vec is column-major
    lam, V = np.linalg.eig(A)
    W = np.linalg.inv(V)  # rows: left eigenvectors with wᴴv = 1
    dlam = np.einsum("ki,ijm,jk->km", W, dA, V)  # (n_eig, n_wrt)
    mode_list = modes(lin)
    out_modes, figures, repeated = _mode_derivatives(mode_list, lam, dlam)
    dy = dyp[:, cols] + dyz @ dz  # the outputs' total derivatives (n/α, C_L, T …)
    outputs = dict(zip(model.output_names, dy, strict=True))
    _criteria_derivatives(out_modes, figures, outputs, op.outputs)
    figures.update({f"trim.{k}": float(v) for k, v in zip(problem.unknowns, z, strict=True)})
    return Sensitivities(
        wrt=wrt,
        values={w: float(model.param_values[j]) for w, j in zip(wrt, cols, strict=True)},
        trim={k: dz[i] for i, k in enumerate(problem.unknowns)},
        modes=out_modes,
        figures=figures,
        repeated=tuple(repeated),
        units=_units(model, list(out_modes), problem.unknowns, wrt),
    )


def _criteria_derivatives(modes: dict, figures: dict, d_out: dict, out: dict) -> None:
    """CAP = ω_sp²/(n/α) (with n/α's own dependence), τ_R = 1/|λ_R|, beside the figures."""
    if "short_period.wn" in modes and "n_alpha" in d_out:
        w, n_a = figures["short_period.wn"], out["n_alpha"]
        if w == w and n_a:
            figures["CAP"] = w * w / n_a
            modes["CAP"] = (
                2.0 * w * modes["short_period.wn"] / n_a - w * w * d_out["n_alpha"] / n_a**2
            )
    if "roll.wn" in modes and figures.get("roll.wn"):
        w = figures["roll.wn"]
        figures["tau_R"] = 1.0 / w
        modes["tau_R"] = -modes["roll.wn"] / w**2


def _mode_derivatives(mode_list: Sequence[Any], lam: np.ndarray, dlam: np.ndarray) -> tuple:
    """Each labelled mode's figures and their derivatives, from its first root."""
    out: dict[str, np.ndarray] = {}
    figures: dict[str, float] = {}
    repeated = []
    scale = np.maximum(1.0, np.abs(lam))
    for mode in mode_list:
        root = mode.eigenvalues[0]
        k = int(np.argmin(np.abs(lam - root)))
        near = np.abs(lam - lam[k]) <= _REPEAT * scale[k]
        if near.sum() > 1:
            repeated.append(mode.name)
        d = dlam[k] if near.sum() == 1 else np.full(dlam.shape[1], np.nan + 0j)
        for name, value in _figure_derivatives(lam[k], d, mode).items():
            out[f"{mode.name}.{name}"] = value
            figures[f"{mode.name}.{name}"] = getattr(mode, name)
    return out, {k: (math.nan if v is None else float(v)) for k, v in figures.items()}, repeated


def _figure_derivatives(lam: complex, d: np.ndarray, mode: Any) -> dict[str, np.ndarray]:
    """d(ω_n, ζ, T, t_s, t½, t₂) from dλ (a complex pair's upper root, or a real root)."""
    sigma, wd = lam.real, abs(lam.imag)
    ds = d.real
    r = abs(lam)
    nan = np.full(d.shape, np.nan)
    if mode.oscillatory:
        dwd = np.sign(lam.imag) * d.imag
        dwn = (sigma * ds + lam.imag * d.imag) / r
        dzeta = -(ds * r - sigma * dwn) / r**2
        dperiod = -2.0 * math.pi / wd**2 * dwd
    else:
        dwn = np.sign(sigma) * ds if sigma else nan
        dzeta = np.zeros(d.shape)
        dperiod = nan
    half = -math.log(2.0) * np.sign(sigma) * ds / sigma**2 if sigma else nan
    return {
        "wn": dwn,
        "zeta": dzeta,
        "period": dperiod,
        "settling_time": SETTLING["settling_time"] * ds / sigma**2 if sigma < 0 else nan,
        "time_to_half": half if sigma < 0 else nan,
        "time_to_double": half if sigma > 0 else nan,
    }
