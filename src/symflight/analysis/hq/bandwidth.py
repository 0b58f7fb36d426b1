"""MIL-STD-1797A bandwidth and phase delay of θ/F_s (pitch) and φ/F_as (roll), exact.

For the response of the attitude (θ, φ: states; in a model without θ, such as the
``longitudinal`` one, θ = γ + α, :data:`SYNTHESISED`) to the pilot's input of the axis
(:mod:`symflight.analysis.hq.axes`: aft stick / right stick positive), at each of a
stack's N points:

* ω_180 -- the lowest frequency ≥ ``omega_low`` at which the phase is −180°;
* ω_BW,phase -- the lowest frequency ≥ ``omega_low`` at which the phase is −135° (45° of
  phase margin if the pilot closed the loop there);
* ω_BW,gain -- the highest frequency below ω_180 at which the gain is 6 dB above the gain
  at ω_180 (6 dB of gain margin);
* ω_BW = the lesser of the two (MIL-STD-1797A Appendix A 4.2.1.2: "gain-margin limited"
  where ω_BW,gain is the lesser -- ``gain_limited`` = 1 -- else "phase-margin limited");
* τ_p = −(Φ(2ω_180) + 180°)/(57.3 · 2ω_180), here −(Φ(2ω_180) + π)/(2ω_180) in radians.

**The phase** is continuous in ω, from its low-frequency end: each point's transfer function
is factored, G(s) = k Π(s − z)/Π(s − p) (the poles the eigenvalues of A reduced to the
states on a path from the input to the output, the zeros those of the zero dynamics on the
kernel of [c; cA; …; cA^(r−1)], k the first non-zero Markov parameter, positive for the
pilot's sign), and Φ(ω) = Σ arg(jω − z) − Σ arg(jω − p) − ωτ with each factor's angle
continuous in ω (a root in the right half-plane on the branch around π); the whole curve
is then shifted by a multiple of 360° so that Φ(0+) lies in (−180°, 180°] (as
:func:`symflight.analysis.frequency.unwrapped_phase`).  No grid decides a branch, so a
lightly damped mode between two grid points cannot flip it.  The crossings are searched
from ``omega_low`` (default 0.1 rad/s, the low end of the specification's equivalent-
system range) upwards, so that the phugoid's and the height mode's phase excursions below
it are not taken for the short-term response.

**Crossings exactly**: bracketed on a log grid (``omega_low`` … ``omega_high``,
``grid`` points), then safeguarded Newton steps in ln ω on the analytic phase and log-gain
and their exact ω-derivatives, vectorised over the N points, to rounding.

**Special cases** (the specification's wording was not available to check; these are this
module's rules, stated): where the phase never reaches −180° (relative degree ≤ 2 and no
delay: the phase tends to −90°·r from above) ω_180, the gain at ω_180 and ω_BW,gain are
NaN, ω_BW = ω_BW,phase and τ_p = 0 (its limit as ω_180 → ∞); where the gain below ω_180 is
nowhere 6 dB above the gain at ω_180, ω_BW,gain is NaN and ω_BW = ω_BW,phase; where the
phase is already below −135° (or −180°) at ``omega_low``, or crosses beyond
``omega_high``, that quantity is NaN.

**Delays**: a deck's delays (``controls.<name>.delay``, ``<law>.delay``) are Padé states of
the linear model, so τ_p is that of the Padé model.  With the F-16 SAS and
``controls.elevator.delay: 0.02 s`` (order 2) the difference from the exact delay (e^(−sτ)
in the loop, ``tests/test_bandwidth.py``) is measured there.  The core
(:func:`factor` … :func:`crossings`) also takes a pure delay multiplier e^(−sτ) exactly
(``delay``), for delays the model does not hold.

**Derivatives** (:func:`derivative`) of ω_180, ω_BW,phase, ω_BW,gain, ω_BW and τ_p by the
implicit function theorem on the crossing equations: Φ(ω_180; p) = −π gives
dω_180 = −∂Φ/∂p / ∂Φ/∂ω, with ∂Φ/∂p = Im(dG/G), ∂ln|G|/∂p = Re(dG/G) and
dG = c R dA R b + c R db + dc R b + dd, R = (jωI − A)⁻¹, ∂G/∂ω = −j c R² b.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np

from symflight.analysis.hq.axes import AXES, pilot_sign, structural_states
from symflight.analysis.hq.registry import HQCriterion, Stack, box_bounds, register
from symflight.criteria.bandwidth_limits import (
    BANDWIDTH_REGIONS,
    OPEN,
    region_level,
    regions_for,
)
from symflight.errors import UsageError

__all__ = [
    "OMEGA_LOW",
    "SIX_DB",
    "OMEGA_HIGH",
    "GRID",
    "ATTITUDE",
    "QUANTITIES",
    "STACK_QUANTITIES",
    "Factored",
    "SYNTHESISED",
    "output_weights",
    "stack_siso",
    "chunks",
    "by_chunks",
    "CHUNK",
    "factor",
    "crossings",
    "compute",
    "derivative",
    "BANDWIDTH",
]

#: 6 dB of gain margin in nepers (the log gain's unit here): 6/20 · ln 10 = 0.6908, not
#: ln 2 = 0.6931 (a factor of 2 is 6.02 dB)
SIX_DB = 6.0 / 20.0 * np.log(10.0)

#: the crossings' search range (rad/s) and its bracketing grid's size
OMEGA_LOW, OMEGA_HIGH, GRID = 0.1, 1000.0, 161
#: axis -> the attitude state whose response to the pilot's input is judged
ATTITUDE = {"pitch": "theta", "roll": "phi"}
_NAMES = ("omega_bw", "omega_bw_gain", "omega_bw_phase", "omega_180", "tau_p", "gain_180")
#: the quantities of one axis -> SI unit
QUANTITIES = {
    "omega_bw": "rad/s",
    "omega_bw_gain": "rad/s",
    "omega_bw_phase": "rad/s",
    "omega_180": "rad/s",
    "tau_p": "s",
    "gain_180": "dB",
    "gain_limited": "",
    "level": "",
}
#: points evaluated together (the grid's intermediates are CHUNK × GRID × roots: ~10 MB)
CHUNK = 256
#: quantities of the stack -> SI unit
STACK_QUANTITIES = {"bandwidth.pade_states": ""}


def chunks(size: int, chunk: int = CHUNK) -> list[slice]:
    """Slices of ``size`` points, ``chunk`` at a time (the memory of a large stack bounded)."""
    return [slice(k, min(k + chunk, size)) for k in range(0, max(size, 1), chunk)]


def by_chunks(fn: Any, chunk: int) -> Any:
    """``fn(stack, values, dirs, options)`` evaluated ``chunk`` points at a time and joined
    (a derivative's intermediates are chunk × k matrices); per-point options sliced."""

    def run(stack: Stack, values: Mapping[str, np.ndarray], dirs: tuple, options: Mapping):
        parts = []
        for at in chunks(stack.size, chunk):
            sub = replace(
                stack,
                A=stack.A[at], B=stack.B[at], C=stack.C[at], D=stack.D[at],
                condition={k: np.asarray(v)[at] for k, v in stack.condition.items()},
                y0={k: np.asarray(v)[at] for k, v in stack.y0.items()},
            )  # fmt: skip
            opts = {k: np.asarray(v)[at] if np.ndim(v) else v for k, v in options.items()}
            vals = {k: np.asarray(v)[at] for k, v in values.items()}
            parts.append(fn(sub, vals, tuple(d[at] for d in dirs), opts))
        return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]} if parts else {}

    return run


# ----------------------------------------------------------------- the SISO of a stack
#: an attitude a model may not hold as a state or output -> its sum of outputs (the
#: longitudinal model's wings-level plane: θ = γ + α)
SYNTHESISED = {"theta": ("gamma", "alpha")}


def output_weights(names: tuple[str, ...], output: str) -> np.ndarray | None:
    """The weights w (p,) of the output rows whose sum w·y is ``output``: its own row, else
    the rows :data:`SYNTHESISED` lists (θ = γ + α); None where neither is there."""
    w = np.zeros(len(names))
    if output in names:
        w[names.index(output)] = 1.0
        return w
    parts = SYNTHESISED.get(output, ())
    if not parts or not all(x in names for x in parts):
        return None
    for x in parts:
        w[names.index(x)] = 1.0
    return w


def stack_siso(stack: Stack, axis: str, output: str) -> tuple[np.ndarray, ...]:
    """(A, b, c, d) of ``output``'s response to the pilot's input of ``axis`` at every
    point of ``stack``, the pilot's sign applied to b and d: (N,n,n), (N,n), (N,n), (N,);
    ``output`` a state or declared output, or θ = γ + α where the model has no θ
    (:func:`output_weights`).

    Raises
    ------
    KeyError
        If the stack has no such control or output.
    """
    control, rate = AXES[axis]
    w = output_weights(stack.output_names, output)
    for name, known, ok in (
        (control, stack.input_names, control in stack.input_names),
        (output, stack.output_names, w is not None),
        (rate, stack.output_names, rate in stack.output_names),
    ):
        if not ok:
            raise KeyError(f"the linear models have no {name!r} (they have {', '.join(known)})")
    j = stack.input_names.index(control)
    A = np.asarray(stack.A, dtype=float)
    b = np.asarray(stack.B, dtype=float)[:, :, j]
    C = np.asarray(stack.C, dtype=float)
    sign = pilot_sign(A, b, C[:, stack.output_names.index(rate)])
    c = np.einsum("p,npi->ni", w, C)
    d = np.einsum("p,np->n", w, np.asarray(stack.D, dtype=float)[:, :, j])
    return A, sign[:, None] * b, c, sign * d


# ----------------------------------------------------------------- factored form
@dataclass(frozen=True)
class Factored:
    """G(s) = k Π(s − z)/Π(s − p) e^(−sτ) at N points, the roots padded with NaN.

    Attributes
    ----------
    zeros, poles : numpy.ndarray
        (N, nz), (N, np) complex; NaN entries are absent roots.
    gain : numpy.ndarray
        (N,) k, the first non-zero Markov parameter.
    delay : numpy.ndarray
        (N,) τ, s.
    shift : numpy.ndarray
        (N,) the multiple of 2π that puts Φ(0+) in (−π, π].
    """

    zeros: np.ndarray
    poles: np.ndarray
    gain: np.ndarray
    delay: np.ndarray
    shift: np.ndarray

    @cached_property
    def _roots(self) -> tuple[np.ndarray, ...]:
        """The roots in pairs of like kind (zeros with zeros, poles with poles), (N, 1, R)
        each: a = |Re r|, Im r and s = −1 where Re r > 0 (1 else) of each pair's first
        and second root, the pair's weight (+1 zeros, −1 poles), and π Σ ±[Re r > 0]
        (N, 1).  An absent root (padding, or the odd one out) is a = 1, s = 0: its
        factor is 1 + j0 at every ω and adds nothing."""

        def halves(roots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            roots = roots[:, np.any(np.isfinite(roots), axis=0)]  # (all-padding columns)
            if roots.shape[1] % 2:
                roots = np.concatenate([roots, np.full((roots.shape[0], 1), np.nan)], axis=1)
            return roots[:, 0::2], roots[:, 1::2]

        (z1, z2), (p1, p2) = halves(self.zeros), halves(self.poles)
        first, second = np.concatenate([z1, p1], axis=1), np.concatenate([z2, p2], axis=1)
        weight = np.concatenate([np.ones(z1.shape[1]), -np.ones(p1.shape[1])])
        out = []
        for r in (first, second):
            there = np.isfinite(r)
            out += [np.where(there, np.abs(r.real), 1.0), np.where(there, r.imag, 0.0)]
            out.append(np.where(there, np.where(r.real > 0, -1.0, 1.0), 0.0))
        rhp = sum(
            w * np.sum(np.isfinite(r) & (r.real > 0), axis=1)
            for w, r in ((1.0, self.zeros), (-1.0, self.poles))
        )
        return (*(x[:, None, :] for x in out), weight, np.pi * rhp[:, None])

    def _terms(
        self, omega: np.ndarray, part: str, slope: bool = True
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """Σ ± arg(jω − r) and its ω-derivative (``part`` "phase"), or Σ ± ln|jω − r| and
        its derivative ("gain"), at ω (N,) or (N, K); without ``slope`` the derivative is
        None (a grid's values only).

        A root's angle is arctan2(s (ω − Im r), |Re r|) + π [Re r > 0] (a right-half-plane
        root on the branch around π, s = −1 there); two roots' angles, each in
        (−π/2, π/2], add to the angle of the product of their factors
        (|Re r| + j s (ω − Im r)), which lies in (−π, π): one arctan2 (and one log) a
        pair."""
        w = np.asarray(omega, dtype=float)
        flat = w.ndim == 1
        a1, b1, s1, a2, b2, s2, weight, rhp = self._roots
        w = (w[:, None] if flat else w)[..., None]
        y1, y2 = s1 * (w - b1), s2 * (w - b2)
        m1, m2 = a1 * a1 + y1 * y1, a2 * a2 + y2 * y2
        if part == "phase":
            value = np.arctan2(a1 * y2 + a2 * y1, a1 * a2 - y1 * y2)
            total = value @ weight + rhp
            d = ((s1 * a1 / m1 + s2 * a2 / m2) @ weight) if slope else None
        else:
            total = 0.5 * (np.log(m1 * m2) @ weight)
            d = ((y1 * s1 / m1 + y2 * s2 / m2) @ weight) if slope else None
        if flat:
            return total[:, 0], None if d is None else d[:, 0]
        return total, d

    def take(self, rows: np.ndarray) -> Factored:
        """The points ``rows`` only."""
        return Factored(
            *(getattr(self, k)[rows] for k in ("zeros", "poles", "gain", "delay", "shift"))
        )

    def _per_point(self, x: np.ndarray, omega: np.ndarray) -> np.ndarray:
        return x[:, None] if np.ndim(omega) == 2 else x

    def phase(self, omega: np.ndarray, slope: bool = True) -> tuple[np.ndarray, Any]:
        """Φ(ω) (rad) and dΦ/dω (None without ``slope``); ``omega`` (N,) or (N, K)."""
        angle, d = self._terms(omega, "phase", slope)
        tau = self._per_point(self.delay, omega)
        k = self._per_point(np.where(self.gain < 0, np.pi, 0.0) + self.shift, omega)
        return angle + k - tau * omega, None if d is None else d - tau

    def log_gain(self, omega: np.ndarray, slope: bool = True) -> tuple[np.ndarray, Any]:
        """ln|G(jω)| and its ω-derivative (None without ``slope``); ``omega`` (N,) or
        (N, K)."""
        lg, d = self._terms(omega, "gain", slope)
        return lg + self._per_point(np.log(np.abs(self.gain)), omega), d

    def phase_at_infinity(self) -> np.ndarray:
        """lim Φ(ω) for ω → ∞ (−∞ with a delay)."""
        nz = np.isfinite(self.zeros).sum(-1)
        n_p = np.isfinite(self.poles).sum(-1)
        base = self.shift + np.where(self.gain < 0, np.pi, 0.0) + (nz - n_p) * np.pi / 2
        return np.where(self.delay > 0, -np.inf, base)


def _relative_degree(A: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> tuple:
    """Per point: the relative degree r and the gain k (d, else c A^(r−1) b); r = −1 where
    the response vanishes."""
    n = A.shape[-1]
    r = np.where(np.abs(d) > 0, 0, -1)
    k = np.where(r == 0, d, 0.0)
    v = b.copy()
    for order in range(1, n + 1):
        m = np.einsum("ni,ni->n", c, v)
        scale = np.linalg.norm(c, axis=-1) * np.linalg.norm(v, axis=-1)
        hit = (r < 0) & (np.abs(m) > 1e-11 * np.maximum(scale, np.finfo(float).tiny))
        r, k = np.where(hit, order, r), np.where(hit, m, k)
        if (r >= 0).all():
            break
        v = np.einsum("nij,nj->ni", A, v)
    return r, k


def _zeros(A: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, r: int) -> np.ndarray:
    """The n − r zeros of points of one relative degree r: the eigenvalues of the output-
    zeroing closed loop on the kernel of [c; cA; …; cA^(r−1)] (r = 0: of A − b c/d)."""
    n = A.shape[-1]
    if r == 0:
        return np.linalg.eigvals(A - b[:, :, None] * c[:, None, :] / d[:, None, None])
    rows, w = [], c
    for _ in range(r):
        rows.append(w / np.linalg.norm(w, axis=-1, keepdims=True))
        last = w
        w = np.einsum("ni,nij->nj", w, A)
    wb = np.einsum("ni,ni->n", last, b)
    closed = A - b[:, :, None] * w[:, None, :] / wb[:, None, None]
    if r >= n:
        return np.zeros((A.shape[0], 0), dtype=complex)
    _, _, vh = np.linalg.svd(np.stack(rows, axis=1), full_matrices=True)
    basis = np.swapaxes(vh[:, r:, :], 1, 2)
    return np.linalg.eigvals(np.swapaxes(basis, 1, 2) @ closed @ basis)


def _balanced(A: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, ...]:
    """One diagonal similarity by powers of two for all points (from their largest
    entries): exact, the transfer functions unchanged."""
    from scipy import linalg

    if A.shape[-1] == 0:
        return A, b, c
    _, (scale, _) = linalg.matrix_balance(np.abs(A).max(axis=0), permute=False, separate=True)
    return A * (1 / scale)[:, None] * scale[None, :], b / scale, c * scale


def factor(
    A: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, delay: Any = 0.0
) -> Factored:
    """The factored form of c (sI − A)⁻¹ b + d, times e^(−s·delay), at N points.

    Parameters
    ----------
    A, b, c, d : numpy.ndarray
        (N, n, n), (N, n), (N, n), (N,).
    delay : float or numpy.ndarray
        A pure delay τ ≥ 0 (s), exact.
    """
    A, b, c = (np.asarray(x, dtype=float) for x in (A, b, c))
    d = np.asarray(d, dtype=float).reshape(-1)
    N = A.shape[0]
    keep = structural_states(A, b, c)
    A, b, c = _balanced(A[:, keep][:, :, keep], b[:, keep], c[:, keep])
    n = A.shape[-1]
    poles = np.linalg.eigvals(A) if n else np.zeros((N, 0), dtype=complex)
    r, k = _relative_degree(A, b, c, d)
    zeros = np.full((N, n), np.nan, dtype=complex)
    for order in np.unique(r[r >= 0]):
        at = np.flatnonzero(r == order)
        z = _zeros(A[at], b[at], c[at], d[at], int(order))
        zeros[at[:, None], np.arange(z.shape[1])[None, :]] = z
    zeros[r < 0] = np.nan
    delay = np.broadcast_to(np.asarray(delay, dtype=float), (N,)).copy()
    raw = Factored(zeros, poles, k, delay, np.zeros(N))
    roots = np.abs(np.concatenate([zeros, poles], axis=1))
    small = np.where(np.isfinite(roots) & (roots > 1e-9), roots, np.inf).min(axis=1)
    w0 = 1e-3 * np.minimum(OMEGA_LOW, small)
    start = raw.phase(w0)[0]
    shift = -2 * np.pi * np.ceil((start - np.pi) / (2 * np.pi))
    return Factored(zeros, poles, k, delay, shift)


# ----------------------------------------------------------------- the crossings
def _newton(fun: Any, lo: np.ndarray, hi: np.ndarray, iterations: int = 60) -> np.ndarray:
    """Roots of ``fun(ω) -> (f, df/dω)`` bracketed by [lo, hi] (f changes sign), by
    Newton steps in ln ω kept inside the shrinking bracket (bisection otherwise); NaN
    where the bracket is NaN."""
    ok = np.isfinite(lo) & np.isfinite(hi)
    a, z = np.log(np.where(ok, lo, 1.0)), np.log(np.where(ok, hi, 2.0))
    fa = fun(np.exp(a))[0]
    x = 0.5 * (a + z)
    for _ in range(iterations):
        f, df = fun(np.exp(x))
        left = np.sign(f) == np.sign(fa)
        a, fa = np.where(left, x, a), np.where(left, f, fa)
        z = np.where(left, z, x)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = x - f / (df * np.exp(x))
        tiny = np.abs(step - x) <= 1e-13 * np.maximum(1.0, np.abs(x))
        # (a step of rounding size is taken even where x just became the bracket's end:
        # bisecting there would throw the converged root away for ~40 halvings)
        inside = np.isfinite(step) & ((step > np.minimum(a, z)) & (step < np.maximum(a, z)) | tiny)
        new = np.where(f == 0, x, np.where(inside, step, 0.5 * (a + z)))
        if np.all(~ok | (np.abs(new - x) <= 1e-13 * np.maximum(1.0, np.abs(x)))):
            x = new
            break
        x = new
    return np.where(ok, np.exp(x), np.nan)


def _first_below(values: np.ndarray, level: float, grid: np.ndarray) -> tuple:
    """Per row, the bracket [grid[i−1], grid[i]] of the first i with values ≤ level (NaN
    where none, or where the first value already is)."""
    below = values <= level
    i = np.argmax(below, axis=1)
    found = below.any(axis=1) & (i > 0)
    lo = np.where(found, grid[np.maximum(i - 1, 0)], np.nan)
    hi = np.where(found, grid[i], np.nan)
    return lo, hi


#: grid columns evaluated at a time (a point's columns past what it needs are not)
BLOCK = 16


def _phase_grid(f: Factored, grid: np.ndarray) -> np.ndarray:
    """Φ on the grid (N, W), block after block of :data:`BLOCK` columns, each only at the
    points whose phase has not yet reached −π (−inf past that: the first crossings below
    −π and −3π/4 lie before it, and nothing else reads those columns)."""
    N = f.gain.size
    out = np.full((N, grid.size), -np.inf)
    rows = np.arange(N)
    for lo in range(0, grid.size, BLOCK):
        if rows.size == 0:
            break
        w = grid[lo : lo + BLOCK]
        sub = f.take(rows) if rows.size < N else f
        out[rows, lo : lo + w.size] = sub.phase(np.broadcast_to(w, (rows.size, w.size)), False)[0]
        rows = rows[~np.any(out[rows, lo : lo + w.size] <= -np.pi, axis=1)]
    return out


def _gain_grid(f: Factored, grid: np.ndarray, w180: np.ndarray) -> np.ndarray:
    """ln|G| on the grid (N, W) where the grid lies below ω_180 (−inf elsewhere), block
    after block of :data:`BLOCK` columns, each only at the points that need it."""
    N = f.gain.size
    out = np.full((N, grid.size), -np.inf)
    for lo in range(0, grid.size, BLOCK):
        w = grid[lo : lo + BLOCK]
        rows = np.flatnonzero(np.isfinite(w180) & (w180 > w[0]))
        if rows.size == 0:
            break
        sub = f.take(rows) if rows.size < N else f
        out[rows, lo : lo + w.size] = sub.log_gain(np.broadcast_to(w, (rows.size, w.size)), False)[
            0
        ]
    return out


def _gain_bracket(f: Factored, grid: np.ndarray, w180: np.ndarray, level: np.ndarray) -> tuple:
    """The bracket of the highest ω < ω_180 where ln|G| falls through ``level``."""
    lg = _gain_grid(f, grid, w180) - level[:, None]
    lg = np.where(grid[None, :] < w180[:, None], lg, -1.0)
    down = (lg[:, :-1] >= 0) & (lg[:, 1:] < 0)
    last = grid.size - 2 - np.argmax(down[:, ::-1], axis=1)
    found = down.any(axis=1) & np.isfinite(w180)
    lo = np.where(found, grid[last], np.nan)
    hi = np.where(found, np.minimum(grid[np.minimum(last + 1, grid.size - 1)], w180), np.nan)
    return lo, hi


def crossings(
    f: Factored, omega_low: float = OMEGA_LOW, omega_high: float = OMEGA_HIGH, grid: int = GRID
) -> dict[str, np.ndarray]:
    """ω_180, ω_BW,phase, ω_BW,gain, ω_BW, τ_p and the gain at ω_180 (dB) of each point
    (see the module's docstring for the definitions and the special cases)."""
    w = np.logspace(np.log10(omega_low), np.log10(omega_high), grid)
    phase = _phase_grid(f, w)
    out: dict[str, np.ndarray] = {}
    for name, level in (("omega_180", -np.pi), ("omega_bw_phase", -0.75 * np.pi)):
        lo, hi = _first_below(phase, level, w)
        out[name] = _newton(lambda x, lv=level: _shifted(f.phase(x), lv), lo, hi)
    w180 = out["omega_180"]
    safe = np.where(np.isfinite(w180), w180, 1.0)
    g180 = f.log_gain(safe)[0]
    lo, hi = _gain_bracket(f, w, w180, g180 + SIX_DB)
    out["omega_bw_gain"] = _newton(lambda x: _shifted(f.log_gain(x), g180 + SIX_DB), lo, hi)
    out["gain_180"] = np.where(np.isfinite(w180), 20 * g180 / np.log(10.0), np.nan)
    never = ~np.isfinite(w180) & (f.phase_at_infinity() >= -np.pi - 1e-9) & (phase[:, 0] > -np.pi)
    tau = -(f.phase(2 * safe)[0] + np.pi) / (2 * safe)
    out["tau_p"] = np.where(np.isfinite(w180), tau, np.where(never, 0.0, np.nan))
    gain, ph = out["omega_bw_gain"], out["omega_bw_phase"]
    out["omega_bw"] = np.where(np.isfinite(gain) & (gain < ph), gain, ph)
    out["gain_limited"] = np.where(np.isfinite(ph), (np.isfinite(gain) & (gain < ph)) * 1.0, np.nan)
    return out


def _shifted(pair: tuple[np.ndarray, np.ndarray], level: Any) -> tuple[np.ndarray, np.ndarray]:
    return pair[0] - level, pair[1]


# ----------------------------------------------------------------- the criterion
def _options(options: Mapping[str, Any]) -> tuple[float, float, int]:
    """(omega_low, omega_high, grid) from ``options``.

    Raises
    ------
    UsageError
        A bound not a positive finite number, low ≥ high, or grid not a whole number ≥ 11.
    """
    low, high = options.get("omega_low", OMEGA_LOW), options.get("omega_high", OMEGA_HIGH)
    grid = options.get("grid", GRID)
    where = f"bandwidth options omega_low={low}, omega_high={high}, grid={grid}"
    try:
        low, high = float(low), float(high)
    except (TypeError, ValueError):
        raise UsageError(where, "expected frequencies in rad/s") from None
    if not (np.isfinite(low) and np.isfinite(high) and 0 < low < high):
        raise UsageError(where, f"expected 0 < omega_low < omega_high, found {low} and {high}")
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or not 11 <= grid <= 20001:
        raise UsageError(where, f"expected grid a whole number from 11 to 20001, found {grid!r}")
    return low, high, int(grid)


def _axes(stack: Stack) -> list[str]:
    """The axes the stack can judge: its pilot input, rate and attitude exist."""
    return [
        axis
        for axis, out in ATTITUDE.items()
        if AXES[axis][0] in stack.input_names
        and output_weights(stack.output_names, out) is not None
        and AXES[axis][1] in stack.output_names
    ]


def compute(stack: Stack, options: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """``bandwidth.<axis>.<quantity>`` at each point of ``stack`` (see
    :data:`QUANTITIES`), and ``bandwidth.pade_states``: how many states of the model are
    Padé delay states (``<control>.delay.k``, ``<law>.delay.k``; τ_p is then that of the
    Padé model); options ``omega_low``, ``omega_high`` (rad/s), ``grid``."""
    low, high, grid = _options(options)
    pade = sum(".delay." in name for name in stack.state_names)
    out: dict[str, np.ndarray] = {"bandwidth.pade_states": np.full(stack.size, float(pade))}
    for axis in _axes(stack):
        A, b, c, d = stack_siso(stack, axis, ATTITUDE[axis])
        parts = [
            crossings(factor(A[at], b[at], c[at], d[at]), low, high, grid)
            for at in chunks(stack.size)
        ]
        values = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        rows = regions_for(BANDWIDTH_REGIONS, axis, stack.category)
        values["level"] = region_level(rows, values["omega_bw"], values["tau_p"])
        for name in QUANTITIES:
            out[f"bandwidth.{axis}.{name}"] = values[name]
    return out


def _response(A: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, w: np.ndarray):
    """G(jω), ∂G/∂ω and the vectors x = R b, y = Rᵀ cᵀ at one ω per point."""
    n = A.shape[-1]
    M = 1j * np.where(np.isfinite(w), w, 1.0)[:, None, None] * np.eye(n) - A
    x = np.linalg.solve(M, b[..., None].astype(complex))[..., 0]
    y = np.linalg.solve(np.swapaxes(M, 1, 2), c[..., None].astype(complex))[..., 0]
    G = np.einsum("ni,ni->n", c, x) + d
    return G, -1j * np.einsum("ni,ni->n", y, x), x, y


def _dG(x, y, dirs: tuple[np.ndarray, ...], j: int, w: np.ndarray, sign: np.ndarray):
    """dG along the k directions (N, k): y (dA) x + y (db) + (dc) x + dd, the output row
    the sum w·C (:func:`output_weights`)."""
    dA, dB, dC, dD = dirs
    out = np.einsum("ni,nijk,nj->nk", y, dA, x)
    out = out + sign[:, None] * np.einsum("ni,nik->nk", y, dB[:, :, j, :])
    out = out + np.einsum("p,npik,ni->nk", w, dC, x)
    return out + sign[:, None] * np.einsum("p,npk->nk", w, dD[:, :, j, :])


def derivative(
    stack: Stack,
    values: Mapping[str, np.ndarray],
    dirs: tuple[np.ndarray, ...],
    options: Mapping[str, Any],
) -> dict[str, np.ndarray]:
    """Exact derivatives (N, k) of ``bandwidth.<axis>.{omega_180, omega_bw_phase,
    omega_bw_gain, omega_bw, tau_p}`` along the k directions (dA, dB, dC, dD) by the
    implicit function theorem (module docstring); NaN where the quantity is."""
    out: dict[str, np.ndarray] = {}
    for axis in _axes(stack):
        at = {name: np.asarray(values[f"bandwidth.{axis}.{name}"], float) for name in _NAMES}
        for name, value in _axis_derivative(stack, axis, at, dirs).items():
            ok = np.isfinite(at[name])[:, None]
            out[f"bandwidth.{axis}.{name}"] = np.where(ok, value.real, np.nan)
    return out


def _axis_derivative(
    stack: Stack, axis: str, at: Mapping[str, np.ndarray], dirs: tuple[np.ndarray, ...]
) -> dict[str, np.ndarray]:
    """One axis's derivatives from its values ``at``."""
    A, b, c, d = stack_siso(stack, axis, ATTITUDE[axis])
    sign = _sign(stack, axis)
    j = stack.input_names.index(AXES[axis][0])
    wts = output_weights(stack.output_names, ATTITUDE[axis])

    def partials(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """dG/G along the directions (N, k) and (∂G/∂ω)/G (N,) at ω."""
        G, Gw, x, y = _response(A, b, c, d, w)
        return _dG(x, y, dirs, j, wts, sign) / G[:, None], Gw / G

    r180, s180 = partials(at["omega_180"])
    d180 = -r180.imag / s180.imag[:, None]
    rph, sph = partials(at["omega_bw_phase"])
    dph = -rph.imag / sph.imag[:, None]
    rg, sg = partials(at["omega_bw_gain"])
    dgain = (r180.real + s180.real[:, None] * d180 - rg.real) / sg.real[:, None]
    u = 2 * at["omega_180"]
    ru, su = partials(u)
    du = 2 * d180
    dtau = -(ru.imag + su.imag[:, None] * du) / u[:, None]
    dtau = dtau - (at["tau_p"] / u)[:, None] * du  # + (Φ(u) + π)/u² du, Φ(u) + π = −τ_p u
    found = np.isfinite(at["omega_180"])[:, None]
    limited = (at["omega_bw_gain"] < at["omega_bw_phase"])[:, None]
    return {
        "omega_180": d180,
        "omega_bw_phase": dph,
        "omega_bw_gain": dgain,
        "omega_bw": np.where(limited, dgain, dph),
        "tau_p": np.where(found, dtau, np.where(at["tau_p"][:, None] == 0, 0.0, np.nan)),
    }


def _sign(stack: Stack, axis: str) -> np.ndarray:
    """The pilot's sign per point (constant along any direction: no derivative)."""
    control, rate = AXES[axis]
    j = stack.input_names.index(control)
    C = np.asarray(stack.C, dtype=float)
    b = np.asarray(stack.B, dtype=float)[:, :, j]
    return pilot_sign(np.asarray(stack.A, float), b, C[:, stack.output_names.index(rate)])


def _outputs(model: Any) -> tuple[str, ...]:
    """No declared output is needed: θ and φ are states."""
    return ()


def _level_bounds(name: str, level: int, category: str) -> tuple | None:
    """``bandwidth.<axis>.level`` ≤ ``level`` as bounds on ω_BW and τ_p: the Level's
    region of the chart (a rectangle, open to the right; the regions are nested), None
    where the category or axis has no region of that Level."""
    axis = name.split(".")[1]
    rows = [r for r in regions_for(BANDWIDTH_REGIONS, axis, category) if r.level == level]
    names = (f"bandwidth.{axis}.omega_bw", f"bandwidth.{axis}.tau_p")
    return box_bounds(rows[0].points, names, OPEN) if rows else None


BANDWIDTH = register(
    HQCriterion(
        name="bandwidth",
        title="Bandwidth and phase delay, MIL-STD-1797A Appendix A 4.2.1.2",
        quantities={
            **{
                f"bandwidth.{axis}.{name}": unit
                for axis in ATTITUDE
                for name, unit in QUANTITIES.items()
            },
            **STACK_QUANTITIES,
        },
        outputs=_outputs,
        compute=compute,
        derivative=derivative,
        options={"omega_low": OMEGA_LOW, "omega_high": OMEGA_HIGH, "grid": GRID},
        check=_options,
        level_bounds=_level_bounds,
    )
)
