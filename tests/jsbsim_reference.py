"""The JSBSim reference harness: JSBSim's own model, evaluated exactly, for the comparison tests.

Not JSBSim's trim or linearization (FGTrim stops at about 1e-4 ft/s², FGLinearization's central
differences are off by 2e-6…8e-5): the aircraft's XML with its FCS replaced by plain summers,
on a non-rotating spherical planet without J2 (``tests/jsbsim_worker.py`` says exactly how),
evaluated in a subprocess per aircraft (JSBSim can crash on some models).  On it:

- :func:`evaluate` — forces, moments, accelerations and every aero function at given states;
- :func:`rates` — V̇, α̇, β̇, φ̇, θ̇, ψ̇, ṗ, q̇, ṙ, ḣ of an answer, by the flat-Earth kinematics
  (JSBSim's body accelerations there equal the flat-Earth rigid-body equations, with
  g = ``accelerations/gravity-ft_sec2``: ``tests/test_jsbsim_reference.py``);
- :func:`trim` — symflight's ``steady`` and ``bank`` trims, by Newton with a line search on
  JSBSim's own evaluation, to residuals of rounding;
- :func:`jacobian` — A over named states by one-sided differences on both sides with
  Richardson extrapolation, and central differences.

**JSBSim quirks met, and how they are handled** (1.3.3):

- FCS and systems: removed; plain summers write what the aero reads (see the worker).  The
  throttle with no FCS: ``FGFCS`` copies ``fcs/throttle-cmd-norm[i]`` to ``-pos-norm[i]`` every
  frame, so both are set.  Gear: the core's default ``gear/gear-pos-norm`` is 1 (down): set 0.
- Planet: a ``<planet>`` element in the aircraft file (rotation 0, J2 0, a = b) and
  ``simulation/gravity-model`` 0 (GM/r², radial).  Latitude 0.
- ICs: position first (a later ``ic/lat-geod-deg`` moves the velocity); velocity in the local
  frame (``ic/vn-fps``…: the body-axis setters drift by ~30 ulp over many states); the wind
  zeroed after ``run_ic`` (the IC makes a wind of ~1e-13 ft/s from its own rounding), so that
  a state's answer does not depend on the states before it (bit-identical on repeat).
- α̇ (``FGAuxiliary``) and ``aero/cl-squared`` (``FGAerodynamics``) come from the previous
  frame: ``run()`` with integration suspended until they settle (2–4 frames, ≤ 16 ulp).
- Turbines: with integration suspended (dt = 0) ``FGTurbine`` is in its trim phase and gives
  the steady thrust of the throttle whatever N2 (N2 is still set to its steady value):
  MilThrust·(1 − bleed)·(Idle + (1 − Idle)·Mil·N2norm²) (``FGTurbine::Trim``; CFM56's
  ``<bleed>`` is 0.04) — not MilThrust·(Idle + (Mil − Idle)·N2norm²).
- ``moments/*-aero-lbsft`` are about the CG (the axes' sums about AERORP plus r × F);
  ``forces/fwx-aero-lbs`` is the drag (aft positive), ``forces/fwz-aero-lbs`` the lift (up
  positive); ``inertia/ixz-slugs_ft2`` is the element J(1,3) itself (J ω̇ = M − ω × Jω with
  J[0][2] = that property checks to rounding).
- The altitude is quantised by the ECEF radius (ulp 3.7e-9 ft); the attitude quaternion's
  rounding puts ~3e-15 ft/s² into the accelerations: the floor of any difference quotient.

**Units** are JSBSim's: ft, s, rad, lbf, lbf·ft, slug, slug·ft².  A *state* is a dict: ``V``
(true airspeed, ft/s), ``alpha``, ``beta``, ``phi``, ``theta``, ``psi`` (rad), ``p``, ``q``, ``r``
(body rates, rad/s), ``h`` (geometric altitude above the sphere, ft), ``controls`` and ``held``
({JSBSim property: value}: surfaces in rad as the aero reads them, e.g.
``fcs/elevator-pos-rad``; ``throttle`` for every engine's ``fcs/throttle-pos-norm[i]``, or one
engine's ``fcs/throttle-pos-norm[i]``; held properties such as ``fcs/flap-pos-deg``), and
optionally ``frames`` (at least this many suspended frames, default 1).  Missing
angles, rates, controls and held properties are 0 (gear up, flaps and brakes retracted).
"""

from __future__ import annotations

import atexit
import json
import math
import subprocess
import sys
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from jsbsim_worker import RADIUS_FT

WORKER = Path(__file__).with_name("jsbsim_worker.py")
#: the standard gravity g_n in ft/s² (symflight scales the ball row a_y by it)
STANDARD_GRAVITY_FT = 9.80665 / 0.3048
#: the state names a :func:`jacobian` may take, and the rates it differentiates
STATE_NAMES = ("V", "alpha", "beta", "p", "q", "r", "phi", "theta")
DEFAULT_STATES = ("V", "alpha", "theta", "q", "beta", "phi", "p", "r")
#: default difference steps: ``V`` relative to V, the others absolute (rad, rad/s)
DEFAULT_STEPS = {"V": 1e-4, "alpha": 1e-4, "beta": 1e-4, "phi": 1e-4, "theta": 1e-4}
DEFAULT_RATE_STEP = 1e-4


class JSBSimFailed(RuntimeError):
    """The worker crashed or answered an error (the message names the aircraft)."""


def default_root() -> str:
    """The data root of the installed ``jsbsim`` package."""
    import jsbsim

    return jsbsim.get_default_root_dir()


class Reference:
    """One worker subprocess holding the reference model of one aircraft.

    Parameters
    ----------
    aircraft : str
        A folder of ``root/aircraft`` (``"737"``, ``"f16"`` …).
    root : str, optional
        JSBSim's data root (default: the installed package's).
    GM : float, optional
        The planet's GM in ft³/s² (default JSBSim's, 1.40764417572e16).
    """

    def __init__(self, aircraft: str, root: str | None = None, GM: float | None = None) -> None:
        self.aircraft = aircraft
        self.root = root or default_root()
        self._log = tempfile.TemporaryFile(mode="w+")
        self._proc = subprocess.Popen(
            [sys.executable, str(WORKER)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self._log,
            text=True,
        )
        try:
            self.info: dict[str, Any] = self._ask(
                {"cmd": "init", "root": self.root, "aircraft": aircraft, "GM": GM}
            )
        except JSBSimFailed:
            self.close()
            raise
        self.aileron = next(
            (
                p
                for p in ("fcs/aileron-pos-rad", "fcs/left-aileron-pos-rad")
                if p in self.info["summed"]
            ),
            "fcs/left-aileron-pos-rad",
        )
        self.controls = {
            "elevator": "fcs/elevator-pos-rad",
            "aileron": self.aileron,
            "rudder": "fcs/rudder-pos-rad",
        }

    def _ask(self, request: dict) -> Any:
        proc = self._proc
        if proc.poll() is not None:
            raise JSBSimFailed(f"{self.aircraft}: the JSBSim worker has ended ({proc.returncode})")
        try:
            proc.stdin.write(json.dumps(request) + "\n")
            proc.stdin.flush()
            line = proc.stdout.readline()
        except BrokenPipeError:
            line = ""
        if not line:
            proc.wait()
            self._log.seek(0)
            tail = self._log.read()[-2000:]
            raise JSBSimFailed(f"{self.aircraft}: JSBSim crashed ({proc.returncode}): {tail}")
        reply = json.loads(line)
        if "error" in reply:
            raise JSBSimFailed(f"{self.aircraft}: {reply['error']}")
        return reply["ok"]

    def evaluate(self, states: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
        """JSBSim's answers at ``states`` (see the module text), in one request."""
        return self._ask({"cmd": "evaluate", "states": [_plain(s) for s in states]})

    def close(self) -> None:
        """End the worker."""
        if self._proc.poll() is None:
            try:
                self._proc.stdin.write(json.dumps({"cmd": "quit"}) + "\n")
                self._proc.stdin.close()
            except BrokenPipeError:
                pass
            self._proc.wait(timeout=30)
        self._log.close()

    def __enter__(self) -> Reference:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _plain(state: Mapping[str, Any]) -> dict[str, Any]:
    """A state as JSON (floats, not numpy scalars)."""
    out: dict[str, Any] = {}
    for k, v in state.items():
        out[k] = {p: float(x) for p, x in v.items()} if isinstance(v, Mapping) else float(v)
    return out


_SESSIONS: dict[tuple, Reference] = {}


def session(aircraft: str, root: str | None = None, GM: float | None = None) -> Reference:
    """The live :class:`Reference` of ``aircraft`` (started once, ended at exit)."""
    key = (aircraft, root, GM)
    ref = _SESSIONS.get(key)
    if ref is None or ref._proc.poll() is not None:
        ref = _SESSIONS[key] = Reference(aircraft, root, GM)
    return ref


@atexit.register
def _close_sessions() -> None:
    for ref in _SESSIONS.values():
        ref.close()
    _SESSIONS.clear()


def evaluate(
    aircraft: str, states: Sequence[Mapping[str, Any]], root: str | None = None
) -> list[dict[str, Any]]:
    """JSBSim's forces and moments about the CG (aero, propulsion, total: lbf, lbf·ft), body
    accelerations, α̇, β̇, ``aero/cl-squared``, q̄, Mach, every ``aero/function/*``,
    ``aero/coefficient/*`` and axis function (by its XML name), each engine's thrust,
    ``inertia/*``, ``accelerations/gravity-ft_sec2`` and the atmosphere, at each state.

    Each answer also holds the state read back (``velocities/*``, ``attitude/*``), JSBSim's
    Euler rates and ḣ, the value of every property the aero reads (``info["reads"]``, e.g.
    ``aero/h_b-mac-ft``, ``fcs/flap-pos-norm`` of a kept map), the summed properties' values and ``settle_frames``/``settle_change`` (the suspended frames run after
    ``run_ic`` until α̇ and ``cl-squared`` settle, and the last change).
    """
    return session(aircraft, root).evaluate(states)


def true_airspeed(
    aircraft: str,
    h: float,
    mach: float | None = None,
    kcas: float | None = None,
    root: str | None = None,
) -> float:
    """The true airspeed (ft/s) at geometric altitude h (ft) of a Mach number or a calibrated
    airspeed (kt), in JSBSim's own atmosphere (``velocities/mach``, ``velocities/vc-kts``)."""
    ref = session(aircraft, root)
    key, target = ("velocities/mach", mach) if mach is not None else ("velocities/vc-kts", kcas)
    V = [500.0, 700.0]
    vals = [a[key] for a in ref.evaluate([{"V": v, "h": h} for v in V])]
    for _ in range(30):  # the secant on JSBSim's answer (Mach is linear in V: one step)
        V.append(V[-1] + (target - vals[-1]) * (V[-1] - V[-2]) / (vals[-1] - vals[-2]))
        vals.append(ref.evaluate([{"V": V[-1], "h": h}])[0][key])
        if abs(vals[-1] - target) <= 1e-13 * abs(target) or V[-1] == V[-2]:
            break
    return V[-1]


# ------------------------------------------------------------------ kinematics
def rates(answer: Mapping[str, float]) -> dict[str, float]:
    """V̇, α̇, β̇, φ̇, θ̇, ψ̇, ṗ, q̇, ṙ, ḣ (ft/s², rad/s, rad/s², ft/s) of an answer.

    With u, v, w, p, q, r, φ, θ read back and u̇, v̇, ẇ, ṗ, q̇, ṙ JSBSim's accelerations::

        V = √(u² + v² + w²)      V̇ = (u u̇ + v v̇ + w ẇ)/V
        α̇ = (u ẇ − w u̇)/(u² + w²)      β̇ = (V v̇ − v V̇)/(V √(u² + w²))
        φ̇ = p + tan θ (q sin φ + r cos φ)      θ̇ = q cos φ − r sin φ
        ψ̇ = (q sin φ + r cos φ)/cos θ      ḣ = u sin θ − v sin φ cos θ − w cos φ cos θ
    """
    u, v, w = (answer[f"velocities/{a}-fps"] for a in "uvw")
    p, q, r = (answer[f"velocities/{a}-rad_sec"] for a in "pqr")
    ud, vd, wd = (answer[f"accelerations/{a}dot-ft_sec2"] for a in "uvw")
    phi, theta = answer["attitude/phi-rad"], answer["attitude/theta-rad"]
    V = math.sqrt(u * u + v * v + w * w)
    uw = u * u + w * w
    Vdot = (u * ud + v * vd + w * wd) / V
    vertical = q * math.sin(phi) + r * math.cos(phi)
    return {
        "V": Vdot,
        "alpha": (u * wd - w * ud) / uw,
        "beta": (V * vd - v * Vdot) / (V * math.sqrt(uw)),
        "phi": p + math.tan(theta) * vertical,
        "theta": q * math.cos(phi) - r * math.sin(phi),
        "psi": vertical / math.cos(theta),
        "p": answer["accelerations/pdot-rad_sec2"],
        "q": answer["accelerations/qdot-rad_sec2"],
        "r": answer["accelerations/rdot-rad_sec2"],
        "h": u * math.sin(theta)
        - v * math.sin(phi) * math.cos(theta)
        - w * math.cos(phi) * math.cos(theta),
    }


# ------------------------------------------------------------------ trims
TRIM_KINDS = {
    "steady": ("alpha", "beta", "theta", "throttle", "elevator", "aileron", "rudder"),
    "bank": ("alpha", "beta", "theta", "turn_rate", "throttle", "elevator", "aileron", "rudder"),
}
#: forward-difference steps of the trim's Newton Jacobian, and the largest Newton step
_TRIM_STEP = {"turn_rate": 1e-8}
_TRIM_MAX = {"throttle": 0.5, "turn_rate": 0.05}
#: a trim is ``converged`` at a scaled residual below this (measured: 5e-17…8.5e-15)
CONVERGED = 1e-9


def trim_state(
    ref: Reference, kind: str, z: Mapping[str, float], V: float, h: float, phi: float, held: Mapping
) -> dict[str, Any]:
    """The state of symflight's trim ``kind`` at the unknowns ``z``.

    In a turn the body rates are those of a rotation Ω about the vertical: p = −Ω sin θ,
    q = Ω sin φ cos θ, r = Ω cos φ cos θ; ``steady`` is wings level with p = q = r = 0.
    """
    theta = z["theta"]
    omega = z.get("turn_rate", 0.0)
    bank = phi if kind == "bank" else 0.0
    controls = {"throttle": z["throttle"], **{ref.controls[c]: z[c] for c in ref.controls}}
    return {
        "V": V,
        "h": h,
        "alpha": z["alpha"],
        "beta": z["beta"],
        "phi": bank,
        "theta": theta,
        "psi": 0.0,
        "p": -omega * math.sin(theta),
        "q": omega * math.sin(bank) * math.cos(theta),
        "r": omega * math.cos(bank) * math.cos(theta),
        "controls": controls,
        "held": dict(held),
    }


def trim_residual(kind: str, answer: Mapping[str, float]) -> np.ndarray:
    """symflight's scaled trim residual (``six_dof_trims._residual`` and its constraints).

    V̇/g, α̇V/g, β̇V/g, ṗI_xx/(mgb), q̇I_yy/(mgc), ṙI_zz/(mgb) with g JSBSim's local gravity,
    then γ − 0 (γ = asin(ḣ/V)) and, in ``bank``, the ball a_y/g_n (a_y = ``forces/fby-total``/m).
    """
    d = rates(answer)
    g = answer["accelerations/gravity-ft_sec2"]
    m = answer["inertia/mass-slugs"]
    V = answer["velocities/vt-fps"]
    b, c = answer["metrics/bw-ft"], answer["metrics/cbarw-ft"]
    weight = m * g
    rows = [
        d["V"] / g,
        d["alpha"] * V / g,
        d["beta"] * V / g,
        d["p"] * answer["inertia/ixx-slugs_ft2"] / (weight * b),
        d["q"] * answer["inertia/iyy-slugs_ft2"] / (weight * c),
        d["r"] * answer["inertia/izz-slugs_ft2"] / (weight * b),
        math.asin(d["h"] / V),
    ]
    if kind == "bank":
        rows.append(answer["forces/fby-total-lbs"] / m / STANDARD_GRAVITY_FT)
    return np.array(rows)


def _gm(gravity: float | None, h: float) -> float | None:
    """The planet's GM making the local gravity ``gravity`` at h (None: JSBSim's own)."""
    return None if gravity is None else gravity * (RADIUS_FT + h) ** 2


def _guess(kind: str, V: float, phi: float, g: float) -> dict[str, float]:
    bank = phi if kind == "bank" else 0.0
    z = {
        "alpha": 0.05,
        "beta": 0.0,
        "throttle": 0.5,
        "elevator": 0.0,
        "aileron": 0.0,
        "rudder": 0.0,
    }
    z["theta"] = z["alpha"] * math.cos(bank)
    if kind == "bank":
        z["turn_rate"] = g * math.tan(bank) / V
    return z


def _limited(names: Sequence[str], dz: np.ndarray) -> np.ndarray:
    """The Newton step scaled down so no unknown moves more than its limit (0.2 rad …)."""
    limits = np.array([_TRIM_MAX.get(n, 0.2) for n in names])
    worst = float(np.max(np.abs(dz) / limits))
    return dz / worst if worst > 1.0 else dz


def _newton_step(ref, kind, names, z, cond) -> tuple[np.ndarray, np.ndarray, dict]:
    """(residual, forward-difference Jacobian, answer) at ``z``: one batch of n + 1 states."""
    steps = np.array([_TRIM_STEP.get(n, 1e-7) for n in names])
    points = [z] + [z + steps[j] * np.eye(len(names))[j] for j in range(len(names))]
    answers = ref.evaluate(
        [trim_state(ref, kind, dict(zip(names, x, strict=True)), **cond) for x in points]
    )
    res = [trim_residual(kind, a) for a in answers]
    jac = np.column_stack([(res[j + 1] - res[0]) / steps[j] for j in range(len(names))])
    return res[0], jac, answers[0]


def _line_search(ref, kind, names, z, dz, r0, cond) -> tuple[np.ndarray, np.ndarray]:
    """The first of z + dz, z + dz/2 … (one batch) that lowers |r| enough, else the best."""
    lams = [0.5**k for k in range(8)]
    cands = [z + lam * dz for lam in lams]
    answers = ref.evaluate(
        [trim_state(ref, kind, dict(zip(names, x, strict=True)), **cond) for x in cands]
    )
    norms = [float(np.linalg.norm(trim_residual(kind, a))) for a in answers]
    n0 = float(np.linalg.norm(r0))
    for lam, x, n in zip(lams, cands, norms, strict=True):
        if n <= (1.0 - 1e-4 * lam) * n0:
            return x, np.array(n)
    best = int(np.argmin(norms))
    return cands[best], np.array(norms[best])


def trim(
    aircraft: str,
    kind: str,
    V: float,
    h: float,
    phi: float = 0.0,
    gravity: float | None = None,
    held: Mapping[str, float] | None = None,
    root: str | None = None,
    tol: float = 1e-14,
    max_iter: int = 40,
) -> dict[str, Any]:
    """symflight's trim ``kind`` (``steady`` or ``bank``) solved on JSBSim's evaluation.

    ``steady``: V, h, γ = 0 given, wings level (φ = p = q = r = 0); solves α, β, θ, throttle,
    elevator, aileron, rudder.  ``bank``: V, h, γ = 0 and φ given, ball centred (a_y = 0), the
    rates of a turn Ω about the vertical; solves α, β, θ, Ω and the four controls.  Newton with
    a forward-difference Jacobian and a backtracking line search, until the scaled residual
    (:func:`trim_residual`) is below ``tol`` in max norm or stops falling.

    Parameters
    ----------
    V, h : float
        True airspeed (ft/s) and geometric altitude (ft).
    phi : float
        Bank angle of ``bank`` (rad).
    gravity : float, optional
        The local gravity (ft/s²) wanted at h: the planet's GM is set to gravity·(R + h)².
        Default: JSBSim's own, GM/(R + h)².
    held : mapping, optional
        Held properties (``{"fcs/flap-pos-deg": 0.0}`` …).

    Returns
    -------
    dict
        ``unknowns`` (by symflight's names: alpha, beta, theta, turn_rate, throttle, elevator,
        aileron, rudder), ``state`` (a state for :func:`evaluate`/:func:`jacobian`),
        ``residual`` (scaled, as symflight orders it), ``max_residual``, ``converged``
        (max_residual ≤ 1e-9; the best point is returned either way), ``iterations``, ``history``,
        ``answer`` (JSBSim's full answer at the trim) and ``gravity`` (its local g, ft/s²).
    """
    if kind not in TRIM_KINDS:
        raise ValueError(f"trim kind {kind!r}: expected one of {sorted(TRIM_KINDS)}")
    ref = session(aircraft, root, _gm(gravity, h))
    names = TRIM_KINDS[kind]
    cond = {"V": V, "h": h, "phi": phi, "held": held or {}}
    z = np.array([_guess(kind, V, phi, gravity or 32.0)[n] for n in names])
    history: list[float] = []
    best = None
    for it in range(1, max_iter + 1):
        r, jac, answer = _newton_step(ref, kind, names, z, cond)
        history.append(float(np.max(np.abs(r))))
        if best is None or history[-1] < best[0]:
            best = (history[-1], z, r, answer)
        if history[-1] <= tol or (it > 3 and history[-1] >= 0.5 * min(history[-4:-1])):
            break
        dz = _limited(names, np.linalg.lstsq(jac, -r, rcond=None)[0])
        z, _ = _line_search(ref, kind, names, z, dz, r, cond)
    _, z, r, answer = best
    unknowns = dict(zip(names, (float(x) for x in z), strict=True))
    return {
        "kind": kind,
        "unknowns": unknowns,
        "state": trim_state(ref, kind, unknowns, **cond),
        "residual": [float(x) for x in r],
        "max_residual": float(np.max(np.abs(r))),
        "converged": bool(np.max(np.abs(r)) <= CONVERGED),
        "history": history,
        "iterations": len(history),
        "answer": answer,
        "gravity": answer["accelerations/gravity-ft_sec2"],
    }


# ------------------------------------------------------------------ A by differences
def _steps(
    state: Mapping[str, Any], names: Iterable[str], step: Mapping[str, float] | None
) -> dict:
    out = {}
    for n in names:
        s = (step or {}).get(n, DEFAULT_STEPS.get(n, DEFAULT_RATE_STEP))
        out[n] = s * state["V"] if n == "V" else s
    return out


def _rate_vector(answer: Mapping[str, float], names: Sequence[str]) -> np.ndarray:
    d = rates(answer)
    return np.array([d[n] for n in names])


def richardson(f0: np.ndarray, fh: Sequence[np.ndarray], h: float, side: int) -> np.ndarray:
    """One-sided derivative on ``side`` (±1) from f(x), f(x + s h), f(x + s h/2), f(x + s h/4):
    D(h) = (f(x + s h) − f(x))/(s h) = f′ + c₁h + c₂h² + …, twice extrapolated (error O(h³))."""
    d = [(fk - f0) / (side * h / 2**k) for k, fk in enumerate(fh)]
    r1 = [2.0 * d[k + 1] - d[k] for k in range(2)]
    return (4.0 * r1[1] - r1[0]) / 3.0


def central(fp: Sequence[np.ndarray], fm: Sequence[np.ndarray], h: float) -> np.ndarray:
    """Central derivative from f(x ± h), f(x ± h/2): C = (4C(h/2) − C(h))/3 (error O(h⁴))."""
    c = [(fp[k] - fm[k]) / (2.0 * h / 2**k) for k in range(2)]
    return (4.0 * c[1] - c[0]) / 3.0


def jacobian(
    aircraft: str,
    state: Mapping[str, Any],
    states: Sequence[str] = DEFAULT_STATES,
    side: int = +1,
    step: Mapping[str, float] | None = None,
    root: str | None = None,
    gravity: float | None = None,
) -> dict[str, Any]:
    """A = ∂ẋ/∂x over ``states`` (of V, α, β, p, q, r, φ, θ) at ``state``, the controls, h
    and ψ held, ẋ by :func:`rates` (V̇, α̇, θ̇, q̇, β̇, φ̇, ṗ, ṙ: JSBSim's accelerations and the
    flat-Earth kinematics).

    Every column from f(x), f(x ± h), f(x ± h/2), f(x ± h/4) (one batch of 6n + 1 states):
    ``plus`` and ``minus`` one-sided with Richardson extrapolation (:func:`richardson`),
    ``central`` (:func:`central`).  ``A`` is ``plus`` (side = +1), ``minus`` (−1) or
    ``central`` (0).  At a table breakpoint (the drag's |β| table at β = 0 in a ball-centred
    turn) the sides differ: symflight's ``abs(v)`` has slope +1 at 0, i.e. side +1.
    ``sides_differ`` is, per column, max |plus − minus| / max(|plus|, |minus|, tiny).

    ``step`` overrides the steps: ``V`` relative to V (default 1e-4), the others absolute
    (1e-4 rad, rad/s; the error of O(h³) is ~1e-12 relative there, and the rounding of JSBSim's
    attitude quaternion, ~3e-15 ft/s² in the accelerations, stays below ~1e-10).  ``gravity`` (ft/s² at the state's h) is :func:`trim`'s: the same planet.
    """
    if side not in (-1, 0, 1):
        raise ValueError(f"side {side!r}: expected +1, -1 or 0")
    names = list(states)
    unknown = [n for n in names if n not in STATE_NAMES]
    if unknown:
        raise ValueError(f"states {unknown}: expected names of {STATE_NAMES}")
    ref = session(aircraft, root, _gm(gravity, state["h"]))
    hs = _steps(state, names, step)
    points = [dict(state)]
    for n in names:
        for s in (1, -1):
            for k in range(3):
                points.append({**state, n: state.get(n, 0.0) + s * hs[n] / 2**k})
    f = [_rate_vector(a, names) for a in ref.evaluate(points)]
    f0, cols = f[0], {"plus": [], "minus": [], "central": []}
    for j, n in enumerate(names):
        fp, fm = f[1 + 6 * j : 4 + 6 * j], f[4 + 6 * j : 7 + 6 * j]
        cols["plus"].append(richardson(f0, fp, hs[n], +1))
        cols["minus"].append(richardson(f0, fm, hs[n], -1))
        cols["central"].append(central(fp, fm, hs[n]))
    mats = {k: np.column_stack(v) for k, v in cols.items()}
    scale = np.maximum(np.maximum(np.abs(mats["plus"]), np.abs(mats["minus"])).max(axis=0), 1e-300)
    return {
        "states": names,
        "A": mats[{1: "plus", -1: "minus", 0: "central"}[side]],
        **mats,
        "sides_differ": dict(
            zip(names, np.abs(mats["plus"] - mats["minus"]).max(axis=0) / scale, strict=True)
        ),
        "rates": dict(zip(names, f0, strict=True)),
        "steps": hs,
        "side": side,
    }
