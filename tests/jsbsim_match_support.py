"""The two sides of tests/test_jsbsim_match.py: an imported deck evaluated by symflight, and
JSBSim's own model (``tests/jsbsim_reference.py``) at the same states, in JSBSim's units
converted to SI here (the one place).

An aircraft is imported once per test module, through the command line's own function
(``symflight import-jsbsim AIRCRAFT --out DECK``), loaded with :func:`symflight.load_deck`
and built (``six_dof``); its harness is one subprocess (:func:`jsbsim_reference.session`,
JSBSim's own planet: the trims and Jacobians use its local gravity, which the deck's
``environment.gravity`` is then set to).
"""

from __future__ import annotations

import math
import re
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jsbsim_reference as jr
import numpy as np

import symflight as sf
from symflight.analysis.aero_values import aero_at
from symflight.analysis.validity import point_values
from symflight.cli import main
from symflight.cli.import_jsbsim_cmd import PARTS
from symflight.io.jsbsim.importer import import_aircraft

FT = 0.3048
LBF = 4.4482216152605  # N
LBFFT = LBF * FT  # N m
SLUG = LBF / FT  # kg
SLUGFT2 = SLUG * FT * FT  # kg m^2
INCH = 0.0254
#: held controls the aerodynamics read from the core, not from a summer (set from JSBSim)
CORE_VARIABLES = {"h_b_mac": "aero/h_b-mac-ft", "h_b_cg": "aero/h_b-cg-ft"}
#: the moment axes' scales (JSBSim's axis names) and the force axes
MOMENT_AXES = ("ROLL", "PITCH", "YAW")
FORCE_AXES = ("DRAG", "SIDE", "LIFT")
SCALE = {"CD": "S", "CY": "S", "CL": "S", "Cl": "b", "Cm": "c", "Cn": "b"}


@dataclass
class Case:
    """One imported aircraft: its deck, model, harness and the maps between them."""

    name: str
    path: Path
    deck: Any
    model: Any
    ref: jr.Reference
    sources: dict[str, list[str]]  # JSBSim function -> the deck's term paths
    functions: dict[str, str]  # JSBSim function -> the deck's aero.functions path
    held: dict[str, tuple[str, float]]  # deck control -> (JSBSim property, factor)
    controls: dict[str, str] = field(default_factory=dict)  # primary -> JSBSim property
    axis_of: dict[str, str] = field(default_factory=dict)  # JSBSim function -> its axis
    read_back: dict[str, str] = field(default_factory=dict)  # control -> a kept map's output
    free: dict[str, tuple] = field(default_factory=dict)  # summed property -> random range

    def param(self, path: str, default: float = 0.0) -> float:
        names = self.model.param_names
        return self.model.param(path) if path in names else default


def held_name(prop: str) -> tuple[str, float]:
    """The deck's name of a held JSBSim property and its factor (property = factor × value),
    as issue 19 names them: the namespace dropped, ``-deg``/``-rad`` dropped (deg: 180/π),
    the rest lower case with ``_`` for other characters."""
    head, _, rest = prop.partition("/")
    rest, factor = rest.lower(), 1.0
    if rest.endswith("-deg"):
        rest, factor = rest[:-4], 180.0 / math.pi
    elif rest.endswith("-rad"):
        rest = rest[:-4]
    name = re.sub("_+", "_", re.sub(r"[^a-z0-9]", "_", rest)).strip("_")
    return name, factor


def _maps(imported: Any) -> tuple[dict, dict]:
    sources: dict[str, list[str]] = {}
    functions: dict[str, str] = {}
    for key, text in imported.comments.items():
        if len(key) == 4 and key[0] == "aero" and key[2] == "terms" and text.startswith("aero/"):
            sources.setdefault(text, []).append(f"aero.{key[1]}.terms.{key[3]}")
        elif len(key) == 3 and key[:2] == ("aero", "functions"):
            found = re.search(r'name="([^"]+)"', text)
            if found:
                functions[found.group(1)] = f"aero.functions.{key[2]}"
    return sources, functions


def _held(model: Any, ref: jr.Reference) -> tuple[dict, dict, dict]:
    """(deck control -> (summed property, factor), deck control -> the property the aero reads
    that a kept static map writes, summed property -> its random range): a held control whose
    property is written by a map the harness keeps (the MD11's ``fcs/flap-pos-norm`` from
    ``fcs/flap-pos-deg``) is given the value JSBSim's map makes of a random input."""
    primary = set(ref.controls.values())
    by_name = {}
    for p in ref.info["summed"]:
        if p not in primary:  # (a name near a primary control's keeps its namespace)
            by_name[held_name(p)[0]] = by_name[f"{p.split('/')[0]}_{held_name(p)[0]}"] = p
    read = {}
    for p in ref.info["reads"]:
        read[held_name(p)[0]] = read[f"{p.split('/')[0]}_{held_name(p)[0]}"] = p
    held, read_back = {}, {}
    for c in model.control_names:
        if c in ("throttle", *ref.controls) or c in CORE_VARIABLES:
            continue
        candidates = list({p for n, p in by_name.items() if n == c})
        if not candidates and c in read:
            read_back[c] = read[c]
            continue
        assert len(candidates) == 1, f"{ref.aircraft}: held control {c}: found {candidates}"
        held[c] = (candidates[0], held_name(candidates[0])[1])
    used = {p for p, _ in held.values()}
    free = {
        p: (0.0, 30.0 if p.endswith("-deg") else 1.0)
        for p in ref.info["summed"]
        if p not in primary and p not in used
    }
    return held, read_back, free


def load_case(name: str, folder: Path) -> Case:
    """Import ``name`` with the command line into ``folder``, load, build, start its harness."""
    path = folder / f"{name}.yaml"
    assert main(["import-jsbsim", name, "--out", str(path), "--quiet"]) == 0
    deck = sf.load_deck(str(path))
    model = sf.build_model(deck, "six_dof")
    ref = jr.session(name)
    imported = import_aircraft(name, jr.default_root(), PARTS)
    sources, functions = _maps(imported)
    axis_of = {f: axis for axis, fs in ref.info["axes"].items() for f in fs}
    held, read_back, free = _held(model, ref)
    return Case(
        name, path, deck, model, ref, sources, functions, held, ref.controls, axis_of,
        read_back, free,
    )  # fmt: skip


# ------------------------------------------------------------------ random states
GENERIC = {
    "alpha": (math.radians(-5.0), math.radians(15.0)),
    "beta": (math.radians(-8.0), math.radians(8.0)),
    "Mach": (0.2, 0.85),
    "H": (1000.0 * FT, 40000.0 * FT),
}
_UNITS = {"deg": math.pi / 180.0, "ft": FT, "rad": 1.0, "m": 1.0}


def _tables(tree: Any) -> list[Mapping]:
    if isinstance(tree, Mapping):
        found = [tree] if "breakpoints" in tree and "data" in tree else []
        for v in tree.values():
            found += _tables(v)
        return found
    if isinstance(tree, list):
        return [t for v in tree for t in _tables(v)]
    return []


def table_range(tree: Any, variable: str) -> tuple[float, float]:
    """The generic range of ``variable`` narrowed to where every table of it has data (SI),
    unless that leaves less than a tenth of it."""
    lo, hi = GENERIC[variable]
    inner_lo, inner_hi = lo, hi
    for t in _tables(tree):
        bp = t["breakpoints"].get(variable)
        if bp:
            unit = _UNITS.get(
                (t.get("units") or {}).get(variable, "rad" if variable != "H" else "m")
            )
            inner_lo, inner_hi = max(inner_lo, bp[0] * unit), min(inner_hi, bp[-1] * unit)
    if inner_hi - inner_lo < 0.1 * (hi - lo):
        return lo, hi
    return inner_lo, inner_hi


def _speed_of_sound_ft(h_ft: float) -> float:
    """About JSBSim's a(h) (only to pick a speed near a Mach number)."""
    return math.sqrt(1.4 * 1716.49 * max(518.67 - 0.00356616 * h_ft, 389.97))


def random_states(case: Case, n: int) -> list[dict[str, Any]]:
    """``n`` states in JSBSim's units (the harness's), reproducible per aircraft."""
    rng = np.random.default_rng(zlib.crc32(case.name.encode()))
    tree = case.deck.to_dict()
    ranges = {v: table_range(tree, v) for v in GENERIC}
    out = []
    for _ in range(n):
        h = rng.uniform(*ranges["H"]) / FT
        s = {
            "V": rng.uniform(*ranges["Mach"]) * _speed_of_sound_ft(h),
            "h": h,
            "alpha": rng.uniform(*ranges["alpha"]),
            "beta": rng.uniform(*ranges["beta"]),
            "phi": rng.uniform(-1.0, 1.0),
            "theta": rng.uniform(-0.35, 0.35),
            "p": rng.uniform(-0.5, 0.5),
            "q": rng.uniform(-0.2, 0.2),
            "r": rng.uniform(-0.2, 0.2),
        }
        controls = {c: rng.uniform(*_limits(case, c)) for c in ("elevator", "aileron", "rudder")}
        if "throttle" in case.model.control_names:
            controls["throttle"] = rng.uniform(*_limits(case, "throttle"))
        held = {c: rng.uniform(*_limits(case, c)) for c in case.held}
        s["controls"] = {case.controls.get(c, c): v for c, v in controls.items()}
        s["held"] = {case.held[c][0]: v * case.held[c][1] for c, v in held.items()}
        s["held"].update({p: rng.uniform(*r) for p, r in case.free.items()})
        s["symflight"] = {**controls, **held}
        out.append(s)
    return out


def _limits(case: Case, control: str) -> tuple[float, float]:
    return case.param(f"controls.{control}.min"), case.param(f"controls.{control}.max")


# ------------------------------------------------------------------ symflight's side
def sf_state(s: Mapping[str, Any]) -> dict[str, float]:
    """A harness state as symflight's six_dof state (SI)."""
    names = ("alpha", "beta", "p", "q", "r", "phi", "theta", "psi")
    return {"V": s["V"] * FT, "H": s["h"] * FT, **{k: s.get(k, 0.0) for k in names}}


def params_with_gravity(model: Any, g: float) -> np.ndarray:
    p = np.array(model.param_values, dtype=float)
    p[model.param_names.index("environment.gravity")] = g
    return p


@dataclass
class SfPoint:
    terms: dict[str, float]
    force: np.ndarray  # aero, N, body
    moment: np.ndarray  # aero, N m, about the CG
    thrust: float  # N
    xdot: dict[str, float]
    qbar: float


def sf_point(case: Case, s: Mapping[str, Any], answer: Mapping[str, float]) -> SfPoint:
    """symflight at a harness state, gravity = JSBSim's local value there."""
    model = case.model
    controls = dict(s["symflight"])
    for c, prop in (*CORE_VARIABLES.items(), *case.read_back.items()):
        if c in model.control_names:
            controls[c] = answer[prop]
    states = sf_state(s)
    x, u = model.state_vector(states), model.control_vector(controls)
    p = params_with_gravity(model, answer["accelerations/gravity-ft_sec2"] * FT)
    y = np.asarray(model.outputs(x, u, p), dtype=float).ravel()
    outputs = dict(zip(model.output_names, map(float, y), strict=True))
    values = point_values(model, states, controls, outputs)
    found = aero_at(model, {k: float(np.asarray(v)) for k, v in values.items()}, outputs["qbar"])
    xdot = np.asarray(model.f(x, u, p), dtype=float).ravel()
    return SfPoint(
        found.terms,
        found.force,
        found.moment,
        outputs.get("T", 0.0),
        dict(zip(model.state_names, map(float, xdot), strict=True)),
        outputs["qbar"],
    )


def thrust_loads(case: Case, thrust: float) -> tuple[np.ndarray, np.ndarray]:
    """The thrust's force and moment about the CG (body, SI), from the deck's line."""
    a, b = case.param("propulsion.alpha_F"), case.param("propulsion.beta_F")
    direction = np.array([math.cos(a) * math.cos(b), math.sin(b), -math.sin(a) * math.cos(b)])
    arm = np.array([case.param(f"propulsion.{k}_F") for k in "xyz"])
    force = thrust * direction
    return force, np.cross(arm, force)


def _rel(diff: float, scale: float) -> float:
    return abs(diff) / scale if scale > 0.0 else abs(diff)


def compare_point(case: Case, s: Mapping[str, Any], a: Mapping[str, float]) -> dict[str, float]:
    """The worst relative differences at one state: ``terms`` (each JSBSim function against
    the sum of its imported terms × q̄S (·b, ·c̄), relative to the largest of them; each
    named function), ``aero`` and ``propulsion`` (force and moment, ∞-norm over the largest
    term of their sums) and ``rates`` (V̇, α̇, β̇, ṗ, q̇, ṙ)."""
    mine = sf_point(case, s, a)
    S, b, c = (case.param(f"geometry.{k}") for k in "Sbc")
    length = {"S": 1.0, "b": b, "c": c}
    worst = {"terms": 0.0, "functions": 0.0}
    axis_scale = {
        axis: max((abs(a[f]) for f in functions), default=0.0)
        for axis, functions in case.ref.info["axes"].items()
    }
    for source, paths in case.sources.items():
        parts = [mine.terms[p] * mine.qbar * S * length[SCALE[p.split(".")[1]]] for p in paths]
        unit = LBF if SCALE[paths[0].split(".")[1]] == "S" else LBFFT
        theirs = a[source] * unit
        axis = case.axis_of.get(source)
        scale = max([abs(x) for x in parts] + [abs(theirs), axis_scale.get(axis, 0.0) * unit])
        worst["terms"] = max(worst["terms"], _rel(sum(parts) - theirs, scale))
    for source, path in case.functions.items():
        theirs = a[source]
        worst["functions"] = max(worst["functions"], _rel(mine.terms[path] - theirs, abs(theirs)))
    worst.update(_loads(case, mine, a))
    worst["rates"] = _rates(case, mine, a)
    return worst


def _axis_terms(case: Case, a: Mapping[str, float], axes: tuple[str, ...]) -> float:
    return max((abs(a[f]) for ax in axes for f in case.ref.info["axes"].get(ax, [])), default=0.0)


def _loads(case: Case, mine: SfPoint, a: Mapping[str, float]) -> dict[str, float]:
    F = np.array([a[f"forces/fb{k}-aero-lbs"] for k in "xyz"]) * LBF
    M = np.array([a[f"moments/{k}-aero-lbsft"] for k in "lmn"]) * LBFFT
    arm = np.array([case.param(f"aero.reference.{k}") for k in "xyz"])
    f_scale = max(_axis_terms(case, a, FORCE_AXES) * LBF, np.abs(F).max())
    m_scale = max(
        _axis_terms(case, a, MOMENT_AXES) * LBFFT,
        np.abs(arm).max() * np.abs(F).max(),
        np.abs(M).max(),
    )
    out = {
        "aero_force": _rel(float(np.abs(mine.force - F).max()), f_scale),
        "aero_moment": _rel(float(np.abs(mine.moment - M).max()), m_scale),
    }
    Fp = np.array([a[f"forces/fb{k}-prop-lbs"] for k in "xyz"]) * LBF
    Mp = np.array([a[f"moments/{k}-prop-lbsft"] for k in "lmn"]) * LBFFT
    force, moment = thrust_loads(case, mine.thrust)
    t_scale = max(abs(mine.thrust), np.abs(Fp).max())
    arm_F = max(abs(case.param(f"propulsion.{k}_F")) for k in "xyz")
    out["prop_force"] = _rel(float(np.abs(force - Fp).max()), t_scale)
    out["prop_moment"] = _rel(
        float(np.abs(moment - Mp).max()), max(t_scale * arm_F, np.abs(Mp).max())
    )
    return out


def _rates(case: Case, mine: SfPoint, a: Mapping[str, float]) -> float:
    """V̇, V α̇, V β̇ over the largest specific force of their sums (g, the aero terms/m,
    T/m, V·|ω|); I ṗ, I q̇, I ṙ over the largest moment of theirs (the axes' terms, r × F,
    the thrust's, |ω × Jω|)."""
    d = jr.rates(a)
    m, g, V = (
        case.param("mass.m"),
        a["accelerations/gravity-ft_sec2"] * FT,
        a["velocities/vt-fps"] * FT,
    )
    w = np.array([a[f"velocities/{k}-rad_sec"] for k in "pqr"])
    aero_f = _axis_terms(case, a, FORCE_AXES) * LBF
    spec = max(g, aero_f / m, abs(mine.thrust) / m, V * np.abs(w).max())
    errs = [abs(mine.xdot["V"] - d["V"] * FT) / spec]
    errs += [V * abs(mine.xdot[k] - d[k]) / spec for k in ("alpha", "beta")]
    J = inertia_matrix(case)
    arm = np.array([case.param(f"aero.reference.{k}") for k in "xyz"])
    moments = max(
        _axis_terms(case, a, MOMENT_AXES) * LBFFT,
        np.abs(arm).max() * max(aero_f, 1e-300),
        np.abs(np.array([a[f"moments/{k}-prop-lbsft"] for k in "lmn"])).max() * LBFFT,
        np.abs(np.cross(w, J @ w)).max(),
    )
    for k, i in (("p", 0), ("q", 1), ("r", 2)):
        errs.append(J[i, i] * abs(mine.xdot[k] - d[k]) / moments)
    return float(max(errs))


def inertia_matrix(case: Case) -> np.ndarray:
    """J of the model, SI: [[I_xx, 0, −I_xz], [0, I_yy, 0], [−I_xz, 0, I_zz]]."""
    ixx, iyy, izz, ixz = (case.param(f"mass.{k}") for k in ("Ixx", "Iyy", "Izz", "Ixz"))
    return np.array([[ixx, 0.0, -ixz], [0.0, iyy, 0.0], [-ixz, 0.0, izz]])
