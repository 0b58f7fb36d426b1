"""A JSBSim aircraft as a deck: the blocks gathered, the refusals one line each.

Plain Python.  :func:`import_aircraft` reads the aircraft (:mod:`.xmlio`), asks the
control map (``fcs.control_map``) what the surfaces and the other properties the
aerodynamics read are, builds the ``aero:`` block (:mod:`.aero`), the ``mass:`` block
(``mass.mass_properties``), the ``propulsion:`` block (``engines.engine_block``) and the
geometry and reference point from ``<metrics>``, and returns the deck as a dict with a
comment naming the source element of every block (:class:`Imported`; written by
:mod:`.writer`).  The three parts are passed in (:class:`Parts`), so that each can be
tested, and replaced, alone.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from symflight.errors import DeckError, one_line
from symflight.io.jsbsim.aero import CONTROL_PREFIXES, Refused, aero_block, properties_read
from symflight.io.jsbsim.xmlio import Aircraft, load_aircraft
from symflight.io.jsbsim.xmlunits import factor
from symflight.physics.variables import PRIMARY_CONTROLS

__all__ = ["Imported", "Parts", "import_aircraft", "REFUSED_ELEMENTS"]

#: top-level elements whose presence refuses the aircraft -> why
REFUSED_ELEMENTS = {
    "buoyant_forces": "buoyant forces (gas cells) have no model here",
}
#: top-level elements left out with a note -> what
LEFT_OUT = {
    "ground_reactions": "the landing gear (ground reactions): in flight only",
    "external_reactions": "external forces",
    "flight_control": "the FCS (bypassed: the surfaces are the deck's controls)",
    "autopilot": "the autopilot",
    "system": "the systems",
    "input": "the input port",
    "output": "the outputs",
}
#: the deck's unit of a geometry value, in the unit JSBSim converts it to (its own factors)
_DECK_UNIT = {"FT2": "ft^2", "FT": "ft"}


@dataclass
class Parts:
    """The importer's parts from ``io/jsbsim``: ``mass(root)``, ``engines(root,
    load_engine, cg)`` and ``controls(root, load_system, aero_properties)`` (see
    ``mass.mass_properties``, ``engines.engine_block``, ``fcs.control_map``)."""

    mass: Callable[[ET.Element], Any]
    engines: Callable[[ET.Element, Callable[[str], ET.Element], tuple], Any]
    controls: Callable[[ET.Element, Callable[[str], ET.Element], list[str]], Any]


@dataclass
class Imported:
    """An imported aircraft: ``deck`` (the dict), ``comments`` (deck path -> the source
    element), ``header`` (the deck's first comment lines), ``summary`` (what was imported
    and left out, one line each), ``name`` and ``path`` (its XML file)."""

    name: str
    path: str
    deck: dict
    comments: dict[tuple, str] = field(default_factory=dict)
    header: list[str] = field(default_factory=list)
    summary: list[str] = field(default_factory=list)


def _refuse(ac: Aircraft, element: ET.Element | None, message: str) -> DeckError:
    where = ac.source.where(element, ac.path) if element is not None else ac.path
    tag = f"<{element.tag}>" if element is not None else ""
    name = element.get("name") if element is not None else None
    what = f"{tag} {name!r}" if name else tag
    return DeckError(where, "", f"{what}: {message} (aircraft {ac.name}: refused)".lstrip(": "))


def _number(ac: Aircraft, element: ET.Element) -> float:
    try:
        return float((element.text or "").strip())
    except ValueError:
        raise _refuse(ac, element, "expected a number") from None


def _geometry(ac: Aircraft) -> tuple[dict, ET.Element, dict[str, float]]:
    metrics = ac.root.find("metrics")
    if metrics is None:
        raise _refuse(ac, ac.root, "expected <metrics>, found none")
    out, feet = {}, {}
    for key, tag, target in (
        ("S", "wingarea", "FT2"),
        ("b", "wingspan", "FT"),
        ("c", "chord", "FT"),
    ):
        element = metrics.find(tag)
        if element is None:
            raise _refuse(ac, metrics, f"expected <{tag}>, found none")
        unit = (element.get("unit") or target).strip().upper()
        # (in ft and ft², converted with JSBSim's own factors: the values its metrics/* hold)
        feet[key] = _number(ac, element) * factor(ac.root, f"metrics/{tag}", unit, target)
        out[key] = f"{feet[key]!r} {_DECK_UNIT[target]}"
    return out, metrics, feet


def _location_in(ac: Aircraft, location: ET.Element) -> tuple[float, float, float]:
    unit = (location.get("unit") or "IN").strip().upper()
    scale = factor(ac.root, "metrics/location", unit, "IN")  # (JSBSim's, as mass.py's CG)
    values = []
    for axis in "xyz":
        element = location.find(axis)
        values.append(0.0 if element is None else _number(ac, element) * scale)
    return values[0], values[1], values[2]


def _reference(ac: Aircraft, metrics: ET.Element, cg: tuple[float, float, float]) -> dict:
    """AERORP relative to the CG in body axes (structural x aft, z up -> x forward, z
    down), in inches."""
    for location in metrics.findall("location"):
        if (location.get("name") or "").strip().upper() == "AERORP":
            x, y, z = _location_in(ac, location)
            body = (-(x - cg[0]), y - cg[1], -(z - cg[2]))
            return {axis: f"{v + 0.0!r} in" for axis, v in zip("xyz", body, strict=True)}
    raise _refuse(ac, metrics, 'expected <location name="AERORP">, found none')


def _kinds(controls: Mapping[str, Any]) -> dict[str, str]:
    kinds = dict(PRIMARY_CONTROLS)
    for name, block in controls.items():
        text = " ".join(str(v) for v in (block or {}).values()) if isinstance(block, dict) else ""
        kinds.setdefault(name, "angle" if ("deg" in text or "rad" in text) else "fraction")
    return kinds


def _first_refusal(ac: Aircraft, refusals: list[str]) -> None:
    if refusals:
        raise DeckError(ac.path, "", f"{one_line(refusals[0], 300)} (aircraft {ac.name}: refused)")


def _refused_elements(ac: Aircraft) -> None:
    for tag, why in REFUSED_ELEMENTS.items():
        element = ac.root.find(tag)
        if element is not None and len(element):
            raise _refuse(ac, element, f"expected no <{tag}>: {why}")
    if ac.root.find("aerodynamics") is None:
        raise _refuse(ac, ac.root, "expected <aerodynamics>, found none")


def _aero(ac: Aircraft, controls: Any, feet: dict[str, float]) -> Any:
    aerodynamics = ac.root.find("aerodynamics")
    kinds = _kinds(controls.controls)
    try:
        return aero_block(aerodynamics, ac.name, controls.substitutions, kinds, feet)
    except Refused as exc:
        raise _refuse(ac, exc.element, exc.message) from None


def import_aircraft(
    aircraft: str, root_dir: str | None, parts: Parts, command: str = ""
) -> Imported:
    """Import the JSBSim aircraft ``aircraft`` (a folder name under ``<root_dir>/aircraft``
    or an aircraft XML file) as a deck.

    Parameters
    ----------
    aircraft : str
        Folder name or path.
    root_dir : str or None
        The JSBSim root (``aircraft/``, ``engine/``, ``systems/``).
    parts : Parts
        The mass, engine and control-map parts.
    command : str
        The command line, for the deck's header.

    Raises
    ------
    DeckError
        One line naming the file (line), the element and the aircraft: unreadable or
        unsafe XML, a missing include, an element or engine the import refuses.
    """
    ac = load_aircraft(aircraft, root_dir)
    _refused_elements(ac)
    aerodynamics = ac.root.find("aerodynamics")
    mass, engines = _mass_and_engines(ac, parts)
    read = [p for p in properties_read(aerodynamics) if p.startswith(CONTROL_PREFIXES)]
    controls = parts.controls(ac.root, ac.load_system, read)
    _first_refusal(ac, list(controls.refusals))
    geometry, metrics, feet = _geometry(ac)
    aero = _aero(ac, controls, feet)
    aero.deck = {
        **{k: aero.deck[k] for k in ("axes", "rates")},
        "reference": _reference(ac, metrics, mass.cg),
        **aero.deck,
    }
    deck: dict = {
        "name": f"{ac.name} (JSBSim)",
        "model": "six_dof",
        "mass": mass.deck,
        "geometry": geometry,
    }
    deck["atmosphere"] = {"model": "jsbsim", "altitude": "geometric"}
    deck["aero"] = aero.deck
    if engines.deck is not None:
        deck["propulsion"] = engines.deck
    top = engines.throttle_max if engines.deck is not None else None
    deck["controls"] = _controls(controls.controls, aero.held, top)
    out = Imported(ac.name, ac.path, deck)
    out.comments = _comments(aero.comments, deck)
    out.summary = _summary(ac, aero, mass, engines, controls)
    prefix = f"{ac.name}: "
    out.header = [
        *header(ac, command, engines.deck is not None),
        "This aircraft:",
        *(f"  {line.removeprefix(prefix)}" for line in out.summary),
    ]
    return out


def _mass_and_engines(ac: Aircraft, parts: Parts) -> tuple[Any, Any]:
    """The mass and engine parts' results; the engines' refusal first (a propeller refuses
    the aircraft whatever its mass balance), then the mass's."""
    try:
        mass, refused = parts.mass(ac.root), None
    except DeckError as exc:
        mass, refused = None, exc
    cg = (0.0, 0.0, 0.0) if mass is None else tuple(mass.cg)
    engines = parts.engines(ac.root, ac.load_engine, cg)
    _first_refusal(ac, list(engines.refusals))
    if refused is not None:
        raise refused
    return mass, engines


def _controls(
    controls: Mapping[str, Any], held: Mapping[str, dict], throttle_max: float | None
) -> dict:
    """The deck's controls: the throttle (with engines: up to the engines' ``throttle_max``,
    0.99 below an ``augmethod`` 1 afterburner), the map's, then the held ones."""
    out: dict = {}
    if throttle_max is not None and "throttle" not in controls:
        out["throttle"] = {"min": 0, "max": 1 if throttle_max == 1.0 else throttle_max}
    out.update(controls)
    for name, block in held.items():
        out.setdefault(name, block)
    return out


def _comments(aero: Mapping[tuple, str], deck: Mapping[str, Any]) -> dict[tuple, str]:
    out = {
        ("mass",): "<mass_balance>: empty weight + point masses + tanks",
        ("geometry",): "<metrics>: wingarea, wingspan, chord",
        ("atmosphere",): "JSBSim's standard atmosphere, geometric altitude",
        ("aero", "reference"): '<location name="AERORP"> relative to the CG, body axes',
        ("controls",): "the surfaces the aerodynamics read; the FCS bypassed",
    }
    if "propulsion" in deck:
        out[("propulsion",)] = "<propulsion>: the engines at steady state"
    for name in deck.get("controls", {}):
        if name.startswith("h_b_"):
            out[("controls", name)] = f"held: aero/h_b-{name[4:]}-ft, out of ground effect"
    out.update(aero)
    return out


def header(ac: Aircraft, command: str, engines: bool) -> list[str]:
    """The deck's first comment lines: the source, the command and the traps."""
    path = ac.path
    if ac.root_dir is not None:
        inside = os.path.relpath(os.path.abspath(ac.path), os.path.abspath(ac.root_dir))
        path = path if inside.startswith("..") else inside
    lines = [
        f"symflight deck imported from JSBSim aircraft {ac.name!r} ({path})"
        + (f" by `{command}`" if command else ""),
        "The FCS is bypassed: elevator, aileron and rudder are the surface positions (rad)",
        "the aerodynamics read, with the position limits the FCS gives them; every other",
        "property the aerodynamics read that the FCS or a system writes is a held control",
        "(set it with -c NAME=VALUE).",
    ]
    if engines:
        lines += [
            "throttle is the engines' throttle position as the engine model reads it (0 idle,",
            "1 military, all engines together), not the pilot's command through the FCS: an",
            "FCS may scale it (the f16's doubles it, so JSBSim's own f16 trims at half this",
            "throttle). Steady thrust only: the spool-up is a rate limit in JSBSim, no lag here.",
        ]
    lines += [
        "Left out: the landing gear, the FCS and the systems. JSBSim's tables clamp at their",
        "ends (clamp: true) and take the cell below on a breakpoint; the slopes here there",
        "are the cell above's (abs(v) too: +1 at v = 0).",
    ]
    return lines


def _summary(ac: Aircraft, aero: Any, mass: Any, engines: Any, controls: Any) -> list[str]:
    counts = ", ".join(f"{c} {n}" for c, n in aero.counts.items())
    lines = [f"{ac.name}: imported {sum(aero.counts.values())} terms ({counts})"]
    functions = aero.deck.get("functions", {})
    if functions:
        lines.append(f"{ac.name}: functions: {', '.join(functions)}")
    held = [n for n in controls.controls if n not in PRIMARY_CONTROLS] + list(aero.held)
    if held:
        lines.append(f"{ac.name}: held controls: {', '.join(dict.fromkeys(held))}")
    for note in [*aero.notes, *mass.notes, *engines.notes]:
        lines.append(f"{ac.name}: note: {note}")
    for warning in controls.warnings:
        lines.append(f"{ac.name}: warning: {warning}")
    for tag, what in LEFT_OUT.items():
        if ac.root.find(tag) is not None:
            lines.append(f"{ac.name}: left out: {what}")
    return lines
