"""What a deck's values must satisfy together (errors) and what is legal but implausible (warnings).

Each field of the deck schema (:mod:`symflight.io.deck`) checks itself: a finite number,
positive where declared.  This module holds the rest, as data read by every way a
value arrives (the deck file, ``--set``, a study's ``grid``, ``cases`` and
``samples``):

* :data:`RELATIONS` -- conditions between several values that no aircraft can violate:
  the triangle inequalities of the moments of inertia (Ixx + Iyy >= Izz and its
  permutations, when all three are given, unless ``mass.nonphysical: true`` keeps
  inertias that violate them as given: JSBSim's 787-8, MD11, global5000, A4 and
  f22), Ixz² <= Ixx·Izz, every range's min < max, and a throttle minimum >= 0 unless
  ``propulsion.reverse: true`` declares reverse thrust.  :func:`violations` evaluates
  them on scalars (a deck) or on arrays (the points of a study) alike.
* :func:`implausible` -- one-line warnings for values that are legal but that no
  airplane is likely to have: C_Lα <= 0, k2 < 0, C_D0 < 0, C_mα >= 0 (statically
  unstable airplanes exist), C_nβ < 0, damping of the wrong sign (C_mq, C_lp, C_nr > 0,
  as numbers or as the entries of a table term times the rate alone, :func:`damping_tables`),
  magnitudes far outside anything that flies (:data:`MAGNITUDES`, radii of gyration
  sqrt(I/m) outside 1 cm … 100 m, aerodynamic terms and table entries beyond
  :data:`AERO_MAGNITUDE`), a gravity outside 1 … 30 m/s² (:data:`GRAVITY_RANGE`), and
  angles beyond 90° (degrees written without ``deg`` are radians).
* :func:`implausible_change` -- the same checks on changed values (``design``'s freed
  numbers): what is newly implausible, and a derivative that changed sign.

Plain Python (no CasADi; the relations are written so that they take numpy arrays
too, without importing numpy for a deck).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "Relation",
    "RELATIONS",
    "MAGNITUDES",
    "GYRATION_RANGE",
    "GRAVITY_RANGE",
    "AERO_MAGNITUDE",
    "order_message",
    "violations",
    "implausible",
    "implausible_change",
    "damping_tables",
]

#: the flag that keeps moments of inertia violating the triangle inequalities as given
NONPHYSICAL = "mass.nonphysical"

#: relative slack of the inertia relations: a flat body meets them with equality, and a
#: unit conversion may move one side by an ulp
_SLACK = 1e-12


@dataclass(frozen=True)
class Relation:
    """A condition between deck values that every deck must meet.

    Attributes
    ----------
    key : str
        The deck path an error names (its key and line in the file).
    paths : tuple of str
        The numeric values it reads; it applies only when all are set.
    holds : callable
        ``holds(values) -> bool or bool array``: plain arithmetic and comparisons, so
        that it takes floats (a deck) and numpy arrays (the points of a study) alike.
    message : callable
        ``message(values) -> str``: what was expected and what was found (scalars).
    flags : tuple of str
        Non-numeric deck values it also reads (``propulsion.reverse``).
    options : tuple of str
        Flags it reads where given (False where not: ``mass.nonphysical``).
    """

    key: str
    paths: tuple[str, ...]
    holds: Callable[[Mapping[str, Any]], Any]
    message: Callable[[Mapping[str, Any]], str]
    flags: tuple[str, ...] = ()
    options: tuple[str, ...] = ()


def order_message(low: float, high: float, dimension: str) -> str:
    """``expected min < max, found min 20 deg >= max -20 deg`` (angles in degrees)."""
    unit = " deg" if dimension == "angle" else ""
    scale = 180.0 / math.pi if dimension == "angle" else 1.0
    return f"expected min < max, found min {low * scale:.6g}{unit} >= max {high * scale:.6g}{unit}"


def _triangle(big: str, a: str, b: str) -> Relation:
    paths = tuple(f"mass.{n}" for n in (a, b, big))
    pa, pb, pbig = paths

    def holds(v: Mapping[str, Any]) -> Any:
        return bool(v.get(NONPHYSICAL, False)) | (v[pbig] <= (v[pa] + v[pb]) * (1 + _SLACK))

    def message(v: Mapping[str, Any]) -> str:
        return (
            f"expected {big} <= {a} + {b} (the triangle inequality of moments of inertia), "
            f"found {big} {v[pbig]:.6g} > {a} + {b} {v[pa] + v[pb]:.6g} kg m^2"
        )

    return Relation(pbig, paths, holds, message, options=(NONPHYSICAL,))


def _product_of_inertia() -> Relation:
    paths = ("mass.Ixx", "mass.Izz", "mass.Ixz")

    def holds(v: Mapping[str, Any]) -> Any:
        ixz = v["mass.Ixz"]
        return ixz * ixz <= v["mass.Ixx"] * v["mass.Izz"] * (1 + _SLACK)

    def message(v: Mapping[str, Any]) -> str:
        return (
            "expected Ixz^2 <= Ixx·Izz (the inertia tensor is positive semi-definite), "
            f"found |Ixz| {abs(v['mass.Ixz']):.6g} > sqrt(Ixx·Izz) "
            f"{math.sqrt(v['mass.Ixx'] * v['mass.Izz']):.6g} kg m^2"
        )

    return Relation("mass.Ixz", paths, holds, message)


def _ordered(base: str, dimension: str) -> Relation:
    lo, hi = f"{base}.min", f"{base}.max"
    return Relation(
        base,
        (lo, hi),
        lambda v: v[lo] < v[hi],
        lambda v: order_message(v[lo], v[hi], dimension),
    )


def _reverse_thrust() -> Relation:
    path = "controls.throttle.min"

    def holds(v: Mapping[str, Any]) -> Any:
        return bool(v["propulsion.reverse"]) | (v[path] >= 0.0)

    def message(v: Mapping[str, Any]) -> str:
        return (
            "expected a throttle min >= 0 (or declare reverse thrust with "
            f"propulsion.reverse: true), found {v[path]:.6g}"
        )

    return Relation(path, (path,), holds, message, flags=("propulsion.reverse",))


def _no_afterburner() -> Relation:
    """A steady turbine's throttle is N2norm, 0 … 1: no afterburner above it."""
    path, engine = "controls.throttle.max", "propulsion.steady_turbine.milthrust"

    def holds(v: Mapping[str, Any]) -> Any:
        return v[path] <= 1.0

    def message(v: Mapping[str, Any]) -> str:
        return (
            "expected a throttle max <= 1 with propulsion.steady_turbine (N2norm 0 ... 1, "
            f"no afterburner), found {v[path]:.6g}"
        )

    return Relation(path, (path, engine), holds, message)


#: every relation, in the order they are checked (the order of the deck's keys)
RELATIONS: tuple[Relation, ...] = (
    _triangle("Iyy", "Ixx", "Izz"),
    _triangle("Ixx", "Iyy", "Izz"),
    _triangle("Izz", "Ixx", "Iyy"),
    _product_of_inertia(),
    _reverse_thrust(),
    _no_afterburner(),
    _ordered("controls.throttle", "fraction"),
    _ordered("controls.elevator", "angle"),
    _ordered("limits.alpha", "angle"),
)


def violations(values: Mapping[str, Any]) -> Iterator[tuple[Relation, Any]]:
    """The relations that fail, with where: ``(relation, bool or bool array of failures)``.

    Parameters
    ----------
    values : mapping
        ``{deck path: value}``: floats (a deck) or arrays that broadcast together (the
        points of a study); None where a value is not set (its relations do not apply).
    """
    for relation in RELATIONS:
        if any(values.get(p) is None for p in relation.paths + relation.flags):
            continue
        if all(isinstance(values[p], int | float) for p in relation.paths):
            if not relation.holds(values):  # floats: NaN compares false, so it fails
                yield relation, True
            continue
        with np.errstate(invalid="ignore", over="ignore"):
            failed = ~np.asarray(relation.holds(values), dtype=bool)
        if failed.any():
            yield relation, failed


# --------------------------------------------------------------------------- warnings
#: ``(path, lowest, highest, unit)``: a value outside this range (SI) is far from anything
#: that flies (a paper dart to an An-225, rocket speeds; a mistaken unit or exponent is
#: the usual cause).  Radii of gyration are :data:`GYRATION_RANGE`.
MAGNITUDES: tuple[tuple[str, float, float, str], ...] = (
    ("mass.m", 0.01, 1e6, "kg"),
    ("geometry.S", 1e-4, 1e4, "m^2"),
    ("geometry.c", 0.01, 100.0, "m"),
    ("geometry.b", 0.01, 1000.0, "m"),
    ("aero.rates.speed", 0.1, 3000.0, "m/s"),
    ("propulsion.T_max", 0.01, 1e7, "N"),
    ("propulsion.V_0", 0.1, 3000.0, "m/s"),
    ("propulsion.rho_0", 1e-3, 10.0, "kg/m^3"),
    ("propulsion.x_F", -1000.0, 1000.0, "m"),
    ("propulsion.y_F", -1000.0, 1000.0, "m"),
    ("propulsion.z_F", -1000.0, 1000.0, "m"),
    ("propulsion.n_V", -10.0, 10.0, ""),
    ("propulsion.n_rho", -10.0, 10.0, ""),
)
#: radius of gyration sqrt(I/m) [m] of each moment of inertia (a 20 kg UAV: 0.23 m; the
#: A310: 9 m)
GYRATION_RANGE: tuple[float, float] = (0.01, 100.0)
#: ``environment.gravity`` [m/s²] outside this range is no planet an airplane flies on (the
#: Moon 1.62, Mars 3.71, Earth 9.78 … 9.83); a bare 32.17 is m/s², not ft/s²
GRAVITY_RANGE: tuple[float, float] = (1.0, 30.0)
#: an aerodynamic coefficient term (a deck constant or a table entry; per rad, per unit
#: rate q̂ = q·ℓ/(kV*), or plain) beyond this magnitude flies nowhere: the shipped decks
#: reach 38 (the F-16's C_Zq(α) table), airplanes' pitch damping C_mq some −5 … −40
AERO_MAGNITUDE = 100.0
#: the largest thrust in a turbine's thrust tables [N] (the upper end of T_max's range)
_THRUST_MAGNITUDE = 1e7
_TURBINE_THRUST = tuple(f"propulsion.turbine.{k}.data[" for k in ("idle", "military", "maximum"))
#: deck angles (limits, thrust inclination) beyond this are suspect [rad]
_ANGLE_MAGNITUDE = math.pi / 2
_ANGLES = (
    "controls.elevator.min",
    "controls.elevator.max",
    "controls.aileron.min",
    "controls.aileron.max",
    "controls.rudder.min",
    "controls.rudder.max",
    "limits.alpha.min",
    "limits.alpha.max",
    "limits.beta.min",
    "limits.beta.max",
    "propulsion.alpha_F",
    "propulsion.beta_F",
)
#: ``(path, test, words)``: implausible signs
_SIGNS: tuple[tuple[str, Callable[[float], bool], str], ...] = (
    (
        "aero.CL.alpha",
        lambda x: x <= 0.0,
        "lift slope C_Lα = {x:g} /rad is not positive: lift falls as α grows "
        "(implausible; check the sign)",
    ),
    (
        "aero.CD.zero",
        lambda x: x < 0.0,
        "zero-lift drag C_D0 = {x:g} is negative (implausible; check the sign)",
    ),
    (
        "aero.CD.k2",
        lambda x: x < 0.0,
        "induced-drag factor k2 = {x:g} is negative: drag falls as lift grows "
        "(implausible; check the sign)",
    ),
    (
        "aero.Cm.alpha",
        lambda x: x >= 0.0,
        "C_mα = {x:g} /rad is not negative: the airplane is statically unstable in pitch "
        "(legal; check the sign)",
    ),
    (
        "aero.Cn.beta",
        lambda x: x < 0.0,
        "C_nβ = {x:g} /rad is negative: the airplane is statically unstable in yaw "
        "(legal; check the sign)",
    ),
    (
        "aero.Cm.q",
        lambda x: x > 0.0,
        "pitch damping C_mq = {x:g} is positive: the pitch rate would feed itself "
        "(implausible; check the sign)",
    ),
    (
        "aero.Cl.p",
        lambda x: x > 0.0,
        "roll damping C_lp = {x:g} is positive: the roll rate would feed itself "
        "(implausible; check the sign)",
    ),
    (
        "aero.Cn.r",
        lambda x: x > 0.0,
        "yaw damping C_nr = {x:g} is positive: the yaw rate would feed itself "
        "(implausible; check the sign)",
    ),
)


#: the damping derivatives: a table term of this coefficient times its rate alone is this
#: derivative as a function of the table's variables (the F-16's C_mq(α))
_DAMPING = {
    ("Cm", "q_hat"): "aero.Cm.q",
    ("Cl", "p_hat"): "aero.Cl.p",
    ("Cn", "r_hat"): "aero.Cn.r",
}


def damping_tables(tables: Iterable[Any]) -> dict[str, str]:
    """``{table path: derivative path}`` of the tables that are a damping derivative.

    Parameters
    ----------
    tables : iterable of TableData
        A deck's tables (:attr:`symflight.io.deck.Deck.tables`, their structures).
    """
    out = {}
    for table in tables:
        times = getattr(table, "times", ())
        if len(times) == 1 and times[0][1] == 1:
            found = _DAMPING.get((table.coefficient, times[0][0]))
            if found is not None:
                out[table.path] = found
    return out


def _damping_entries(
    values: Mapping[str, Any], damping: Mapping[str, str]
) -> Iterator[tuple[str, str]]:
    """A damping table's entries of the wrong sign (times the table's scale): one line per
    table, naming the entry (one), the scale (a negative scale) or the table (several)."""
    if not damping:
        return
    words = {path: text for path, _, text in _SIGNS}
    entries: dict[str, list[tuple[str, float]]] = {}
    for path in values:
        table, dot, _ = path.partition(".data[")
        x = _number(values, path) if dot and table in damping else None
        if x is not None:
            entries.setdefault(table, []).append((path, x))
    for table, found in entries.items():
        scale = _number(values, f"{table}.scale")
        scale = 1.0 if scale is None else scale
        wrong = [(path, x * scale) for path, x in found if x * scale > 0.0]
        if not wrong:
            continue
        path, largest = max(wrong, key=lambda w: w[1])
        text = words[damping[table]].format(x=largest)
        if len(wrong) == 1:
            yield path, text
            continue
        where = f"{table}.scale" if scale < 0.0 else table
        yield where, f"{len(wrong)} of its {len(found)} entries, the largest: {text}"


def _number(values: Mapping[str, Any], path: str) -> float | None:
    value = values.get(path)
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def _magnitudes(values: Mapping[str, Any]) -> Iterator[tuple[str, str]]:
    flagged = set()
    for path, low, high, unit in MAGNITUDES:
        x = _number(values, path)
        if x is not None and not low <= x <= high:
            flagged.add(path)
            u = f" {unit}" if unit else ""
            yield (
                path,
                f"{x:g}{u} is far outside anything that flies ({low:g}{u} to {high:g}{u})",
            )
    m = _number(values, "mass.m")
    low, high = GYRATION_RANGE
    for name in ("Ixx", "Iyy", "Izz"):
        inertia = _number(values, f"mass.{name}")
        if m is None or inertia is None or m <= 0.0 or inertia <= 0.0 or "mass.m" in flagged:
            continue  # an implausible mass is said once, not again for each inertia
        k = math.sqrt(inertia / m) if math.isfinite(inertia / m) else math.inf
        if not low <= k <= high:
            yield (
                f"mass.{name}",
                f"{inertia:g} kg m^2 gives a radius of gyration sqrt({name}/m) = {k:.3g} m, "
                f"far outside anything that flies ({low:g} m to {high:g} m)",
            )
    yield from _coefficients(values)


def _coefficients(values: Mapping[str, Any]) -> Iterator[tuple[str, str]]:
    """Aerodynamic terms (constants, table entries and scales) and turbine thrusts beyond
    anything that flies (an entry that is not a finite number: a table entry set to inf)."""
    limit = f"{AERO_MAGNITUDE:g}"
    for path in values:
        x = _number(values, path)
        if x is None:
            continue
        if path.startswith("aero.") and not path.startswith("aero.rates."):
            if not abs(x) <= AERO_MAGNITUDE:
                yield path, f"{x:g} is far outside any airplane's coefficients (|x| > {limit})"
        elif path.startswith(_TURBINE_THRUST) and not abs(x) <= _THRUST_MAGNITUDE:
            yield (
                path,
                (
                    f"{x:g} N is far outside anything that flies (thrust up to "
                    f"{_THRUST_MAGNITUDE:g} N)"
                ),
            )


def implausible(
    values: Mapping[str, Any], damping: Mapping[str, str] | None = None
) -> list[tuple[str, str]]:
    """Warnings for legal but implausible deck values: ``[(deck path, message)]``.

    Parameters
    ----------
    values : mapping
        ``{deck path: value}`` in SI (:attr:`symflight.io.deck.Deck.values`; table entries
        by their ``….data[k]`` paths, :attr:`~symflight.io.deck.Deck.parameters`).
    damping : mapping, optional
        :func:`damping_tables`: the tables whose entries are a damping derivative, checked
        for its sign like the derivative.

    Returns
    -------
    list of (str, str)
        In the order of :data:`_SIGNS`, then magnitudes, gravity, then angles; empty for the
        shipped decks.
    """
    out: list[tuple[str, str]] = []
    for path, test, words in _SIGNS:
        x = _number(values, path)
        if x is not None and test(x):
            out.append((path, words.format(x=x)))
    out.extend(_damping_entries(values, damping or {}))
    out.extend(_magnitudes(values))
    g = _number(values, "environment.gravity")
    low, high = GRAVITY_RANGE
    if g is not None and not low <= g <= high:
        out.append(
            (
                "environment.gravity",
                f"g = {g:g} m/s^2 is outside {low:g} to {high:g} m/s^2 (standard "
                "9.80665; a bare number is m/s^2, so 32.17 ft/s^2 needs its unit)",
            )
        )
    for path in _ANGLES:
        x = _number(values, path)
        if x is not None and abs(x) > _ANGLE_MAGNITUDE:
            out.append(
                (
                    path,
                    f"{x:g} rad ({math.degrees(x):.4g} deg) is beyond 90 deg "
                    "(a bare number is radians: degrees written without 'deg'?)",
                )
            )
    return out


#: the deck keys of an aerodynamic coefficient's derivatives (per rad or per unit rate)
_DERIVATIVE_KEYS = frozenset(
    {"alpha", "elevator", "q", "alphadot", "beta", "p", "r", "aileron", "rudder"}
)


def _derivative(path: str, tabled: set[str]) -> bool:
    """Whether a deck path is an aerodynamic derivative: ``aero.Cm.q``, or an entry or the
    scale of a table term times a variable (``aero.Cm.tables.q.data[3]``, C_mq(α))."""
    if not path.startswith("aero."):
        return False
    table, dot, _ = path.partition(".data[")
    if dot or path.endswith(".scale"):
        return (table if dot else path.removesuffix(".scale")) in tabled
    return path.rsplit(".", 1)[-1] in _DERIVATIVE_KEYS


def implausible_change(
    values: Mapping[str, Any], changes: Mapping[str, float], tables: Iterable[Any] = ()
) -> list[tuple[str, str]]:
    """Warnings for changed values (``design``'s freed numbers): ``[(deck path, message)]``.

    What :func:`implausible` says of the changed values and did not say of the old ones
    (the same ranges), then every changed aerodynamic derivative whose sign flipped (a
    damping derivative that went positive is another airplane: the design met its targets
    by reversing the physics, which is seldom what was meant).

    Parameters
    ----------
    values : mapping
        ``{deck path: value}`` before the change (SI; table entries by their
        ``….data[k]`` paths where they may change).
    changes : mapping
        ``{deck path: new value}`` (SI).
    tables : iterable of TableData, optional
        The deck's tables: which are damping derivatives (:func:`damping_tables`) and which
        are derivatives at all (a term times a variable, whose entries' signs are checked).
    """
    tables = list(tables)
    damping = damping_tables(tables)
    tabled = {t.path for t in tables if getattr(t, "times", ())}
    before = set(implausible(values, damping))
    out = [w for w in implausible({**values, **changes}, damping) if w not in before]
    for path, new in changes.items():
        old = _number(values, path)
        if not _derivative(path, tabled) or old is None or old * new >= 0.0:
            continue
        out.append(
            (
                path,
                f"changed sign, {old:g} -> {new:g} (a derivative of the other sign is "
                "another airplane; check that this is what was meant)",
            )
        )
    return out
