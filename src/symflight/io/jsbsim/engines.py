"""The ``propulsion:`` block of an imported JSBSim aircraft: identical turbines on direct thrusters.

JSBSim's ``FGTurbine`` at steady state (its ``Run`` and ``Trim`` phases, N2 settled at
``IdleN2 + throttle·(MaxN2 − IdleN2)``, so N2norm = the throttle) gives, per engine,

    T = (MilThrust·Idle(M, h) + (MilThrust − MilThrust·Idle(M, h))·Mil(M, h)·N2norm²)·(1 − bleed)

with ``Idle``/``Mil`` its ``IdleThrust``/``MilThrust`` functions (tables of
``velocities/mach`` and ``atmosphere/density-altitude``, clamped at their ends) and
``bleed`` the engine's ``<bleed>`` (the bleed demand, 0 without it).  The deck's
``milthrust`` is the engine file's, and its ``bleed`` the engine's ``<bleed>`` (written
where the engine has one; ``propulsion.steady_turbine`` applies (1 − bleed)).  The
spool-up is a rate limit on N2 in JSBSim, not a lag: the imported deck has no power state.

A ``direct`` thruster's force is its thrust along body (cos p cos y, cos p sin y, −sin p)
(``FGForce::UpdateCustomTransformMatrix`` with orient roll, pitch p, yaw y; the roll
turns the force about its own line), acting at its ``<location>``; symflight's thrust line
(cos α_F cos β_F, sin β_F, −sin α_F cos β_F) is the same line with
α_F = atan2(sin p, cos p cos y) and β_F = asin(cos p sin y).  N identical engines (same
file, same orientation) at locations r_i give the force N·T along that line and the
moment Σ r_i × T = N·r̄ × T: the deck takes ``count`` = N and the mean location r̄
relative to the CG in body axes (x forward = −structural x, z down = −structural z).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from xml.etree.ElementTree import Element

from symflight.errors import DeckError
from symflight.io.jsbsim.tables import TableRefused, parse_table
from symflight.io.jsbsim.xmlunits import INCH_TO_FT, aircraft_name, number, triplet

__all__ = ["EngineResult", "engine_block", "table_block", "AUGMETHOD_1_THROTTLE"]

#: an ``augmethod`` 1 engine lights its afterburner above this throttle (FGTurbine: at
#: ThrottlePos > 0.99 with N2 > 97 %): the imported throttle stops there
AUGMETHOD_1_THROTTLE = 0.99

#: the JSBSim properties the thrust tables may read, and the deck variables they become
_TABLE_VARIABLES = {
    "velocities/mach": ("Mach", None),
    "atmosphere/density-altitude": ("H", "ft"),
}

#: engine elements refused, with the kind named in the message
_REFUSED_ENGINES = {
    "piston_engine": "a piston engine",
    "turboprop_engine": "a turboprop engine",
    "rocket_engine": "a rocket engine",
    "electric_engine": "an electric engine",
}


@dataclass(frozen=True)
class EngineResult:
    """The imported engines.

    Attributes
    ----------
    deck : dict or None
        The deck's ``propulsion:`` block; None for an aircraft without engines or refused.
    notes : list of str
        What was read (the engine file, count, bleed, afterburner left out).
    refusals : list of str
        One line per reason the engines cannot be imported (then ``deck`` is None).
    throttle_max : float or None
        The largest throttle the imported engines take (1, or 0.99 below an
        ``augmethod`` 1 afterburner); None without engines.
    """

    deck: dict | None
    notes: list[str] = field(default_factory=list)
    refusals: list[str] = field(default_factory=list)
    throttle_max: float | None = None


class _Refused(Exception):
    """One reason to refuse the engines (collected, not raised to the caller)."""


def table_block(table: Element, where: str, variables: dict[str, tuple[str, str | None]]) -> dict:
    """A JSBSim ``<table>`` of the engine as a deck table (``clamp: true``), read by the
    importer's one table reader (:func:`~symflight.io.jsbsim.tables.parse_table`).

    Parameters
    ----------
    table : Element
        The ``<table>``.
    where : str
        The element's path, for messages.
    variables : dict
        JSBSim property → (deck variable, unit of its breakpoints or None): the only
        properties a thrust table may read.

    Returns
    -------
    dict
        ``{breakpoints: {row: [...], column: [...]}, units: {...}, data: [[...]], clamp: true}``
        with ``data[i_row][j_column]``.
    """

    def variable(iv: Element) -> tuple[str, str | None, float]:
        prop = (iv.text or "").strip()
        if prop not in variables:
            raise _Refused(f"{where}: a thrust table of {prop!r} (expected one of "
                           f"{', '.join(variables)})")  # fmt: skip
        return (*variables[prop], 1.0)

    try:
        return parse_table(table, variable)
    except TableRefused as exc:
        raise _Refused(f"{where}: {exc.message}") from None


def _thrust_table(engine: Element, name: str, where: str) -> dict:
    for fn in engine.findall("function"):
        if fn.get("name") == name:
            body = [c for c in fn if c.tag not in ("description", "documentation")]
            if len(body) != 1 or body[0].tag != "table":
                raise _Refused(f"{where}/function[@name='{name}']: expected one <table>")
            return table_block(body[0], f"{where}/function[@name='{name}']", _TABLE_VARIABLES)
    raise _Refused(f"{where}: no <function name='{name}'>")


@dataclass(frozen=True)
class _Engine:
    file: str
    thruster: str
    location: tuple[float, float, float]  # structural, in
    orient: tuple[float, float, float]  # roll, pitch, yaw, rad


def _engine(root: Element, el: Element, where: str) -> _Engine:
    th = el.find("thruster")
    if th is None:
        raise _Refused(f"{where}: an engine without a <thruster>")
    loc = th.find("location")
    if th.find("pointing") is not None:
        raise _Refused(f"{where}/thruster/pointing: a fixed <pointing> nozzle is not imported")
    ori = th.find("orient")
    location = (0.0, 0.0, 0.0) if loc is None else triplet(root, loc, "IN", f"{where}/thruster")
    orient = (0.0, 0.0, 0.0) if ori is None else triplet(root, ori, "RAD", f"{where}/thruster")
    return _Engine(el.get("file", ""), th.get("file", ""), location, orient)


def _load(load_engine: Callable[[str], Element], name: str, where: str) -> Element:
    try:
        return load_engine(name)
    except DeckError:
        raise
    except (OSError, KeyError, ValueError) as exc:
        raise _Refused(f"{where}: cannot read {name!r} ({exc})") from None


def _check_turbine(root: Element, doc: Element, eng: _Engine, where: str) -> None:
    kind = _REFUSED_ENGINES.get(doc.tag)
    if kind is not None:
        raise _Refused(f"{where}: {kind} (<{doc.tag}> in {eng.file!r}) is not imported")
    if doc.tag != "turbine_engine":
        raise _Refused(f"{where}: <{doc.tag}> in {eng.file!r} is not imported")


def _check_thruster(doc: Element, eng: _Engine, where: str) -> None:
    if doc.tag != "direct":
        what = {"propeller": "a propeller", "nozzle": "a nozzle", "rotor": "a rotor"}
        raise _Refused(
            f"{where}/thruster: {what.get(doc.tag, f'<{doc.tag}>')} ({eng.thruster!r}) is "
            "not imported (direct thrusters only)"
        )


def _flags(root: Element, doc: Element, where: str) -> tuple[float, list[str]]:
    """The throttle's upper limit and the notes on afterburner and water injection."""
    augmented = number(root, doc, "augmented", "", where) or 0.0
    method = number(root, doc, "augmethod", "", where) or 0.0
    notes, top = [], 1.0
    if augmented == 1.0:
        if method == 1.0:
            top = AUGMETHOD_1_THROTTLE
        notes.append(
            f"propulsion: the afterburner (augmethod {int(method)}) is not imported: the "
            f"throttle stops at {top!r} (military power)"
        )
    if (number(root, doc, "injected", "", where) or 0.0) == 1.0:
        notes.append("propulsion: water injection is not imported (off, as JSBSim starts)")
    return top, notes


def _mean_arm(engines: list[_Engine], cg: tuple[float, float, float]) -> tuple[float, ...]:
    """The engines' mean location relative to ``cg`` in body axes, ft."""
    n = len(engines)
    x = sum(INCH_TO_FT * (cg[0] - e.location[0]) for e in engines) / n
    y = sum(INCH_TO_FT * (e.location[1] - cg[1]) for e in engines) / n
    z = sum(INCH_TO_FT * (cg[2] - e.location[2]) for e in engines) / n
    return x, y, z


def _block(root: Element, load_engine: Callable[[str], Element], cg) -> EngineResult:
    els = root.findall("propulsion/engine")
    engines = [_engine(root, el, f"propulsion/engine[{i + 1}]") for i, el in enumerate(els)]
    where = "propulsion/engine[1]"
    doc = _load(load_engine, engines[0].file, where)
    for i, eng in enumerate(engines):
        w = f"propulsion/engine[{i + 1}]"
        _check_turbine(root, doc if i == 0 else _load(load_engine, eng.file, w), eng, w)
        _check_thruster(_load(load_engine, eng.thruster, w), eng, w)
        if (eng.file, eng.orient) != (engines[0].file, engines[0].orient):
            raise _Refused(
                f"{w}: engines differ ({eng.file!r} at orient {eng.orient} rad, "
                f"{engines[0].file!r} at {engines[0].orient} rad): identical engines only"
            )
    top, notes = _flags(root, doc, where)
    milthrust = number(root, doc, "milthrust", "LBS", engines[0].file) or 0.0
    bleed = number(root, doc, "bleed", "", engines[0].file) or 0.0
    _, pitch, yaw = engines[0].orient
    x, y, z = _mean_arm(engines, cg)
    turbine = {
        "milthrust": f"{milthrust!r} lbf",
        **({"bleed": bleed} if bleed else {}),
        "count": len(engines),
        "idle": _thrust_table(doc, "IdleThrust", engines[0].file),
        "military": _thrust_table(doc, "MilThrust", engines[0].file),
    }
    deck = {
        "steady_turbine": turbine,
        "alpha_F": f"{math.atan2(math.sin(pitch), math.cos(pitch) * math.cos(yaw)) + 0.0!r} rad",
        "beta_F": f"{math.asin(math.cos(pitch) * math.sin(yaw)) + 0.0!r} rad",
        "x_F": f"{x + 0.0!r} ft",
        "y_F": f"{y + 0.0!r} ft",
        "z_F": f"{z + 0.0!r} ft",
    }
    bled = f", bleed {bleed!r}" if bleed else ""
    notes.insert(
        0,
        f"propulsion: {len(engines)} × {engines[0].file!r} (turbine, direct thruster): "
        f"milthrust {milthrust!r} lbf{bled}, steady thrust, no power state (JSBSim's "
        "spool-up is a rate limit, not a lag)",
    )
    return EngineResult(deck=deck, notes=notes, refusals=[], throttle_max=top)


def engine_block(
    root: Element, load_engine: Callable[[str], Element], cg: tuple[float, float, float]
) -> EngineResult:
    """The ``propulsion:`` block of the aircraft ``root``.

    Parameters
    ----------
    root : Element
        The aircraft's ``<fdm_config>`` (includes spliced in).
    load_engine : callable
        ``load_engine(name)`` -> the Element of the engine or thruster file ``name``.
    cg : tuple of float
        The total CG (x, y, z), structural frame, inches (``MassResult.cg``).

    Returns
    -------
    EngineResult
        ``deck`` None for an engine-less aircraft (no refusals) or a refused one (one
        line per reason in ``refusals``, each naming the element and the aircraft).
    """
    if not root.findall("propulsion/engine"):
        return EngineResult(deck=None, notes=["propulsion: no engines"], refusals=[])
    try:
        return _block(root, load_engine, cg)
    except _Refused as exc:
        return EngineResult(deck=None, refusals=[f"{aircraft_name(root)}: {exc}"])
