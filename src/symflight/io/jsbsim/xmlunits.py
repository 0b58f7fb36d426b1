"""JSBSim's unit conversions, with its own factors, and the reading of numbers from XML.

JSBSim converts every ``unit=`` attribute with the table of ``FGXMLElement.cpp`` (built
by the same arithmetic here, so a converted value is the very float JSBSim computes);
an element without ``unit`` is already in the unit asked for.  A value JSBSim has no
factor for is refused in one line naming the element and the aircraft.
"""

from __future__ import annotations

import math
from xml.etree.ElementTree import Element

from symflight.errors import DeckError

__all__ = ["SLUG_TO_LB", "INCH_TO_FT", "factor", "number", "triplet", "refuse", "aircraft_name"]

#: FGJSBBase::slugtolb (lbtoslug is its inverse, 1/slugtolb)
SLUG_TO_LB = 32.174049
#: FGJSBBase::inchtoft
INCH_TO_FT = 1.0 / 12.0


def _table() -> dict[tuple[str, str], float]:
    """The conversions symflight's importer needs, as ``FGXMLElement.cpp`` builds them."""
    c: dict[tuple[str, str], float] = {}
    c["M", "FT"] = 3.2808399
    c["FT", "M"] = 1.0 / c["M", "FT"]
    c["CM", "FT"] = 0.032808399
    c["FT", "CM"] = 1.0 / c["CM", "FT"]
    c["KM", "FT"] = 3280.8399
    c["FT", "KM"] = 1.0 / c["KM", "FT"]
    c["FT", "IN"] = 12.0
    c["IN", "FT"] = 1.0 / c["FT", "IN"]
    c["IN", "M"] = c["IN", "FT"] * c["FT", "M"]
    c["M", "IN"] = c["M", "FT"] * c["FT", "IN"]
    c["M2", "FT2"] = c["M", "FT"] * c["M", "FT"]
    c["FT2", "M2"] = 1.0 / c["M2", "FT2"]
    c["FT2", "IN2"] = 144.0
    c["IN2", "FT2"] = 1.0 / c["FT2", "IN2"]
    c["LBS", "KG"] = 0.45359237
    c["KG", "LBS"] = 1.0 / c["LBS", "KG"]
    c["SLUG", "KG"] = 14.59390
    c["KG", "SLUG"] = 1.0 / c["SLUG", "KG"]
    c["SLUG", "LBS"] = c["SLUG", "KG"] / c["LBS", "KG"]
    c["LBS", "SLUG"] = 1.0 / c["SLUG", "LBS"]
    c["SLUG*FT2", "KG*M2"] = 1.35594
    c["KG*M2", "SLUG*FT2"] = 1.0 / c["SLUG*FT2", "KG*M2"]
    c["RAD", "DEG"] = 180.0 / math.pi
    c["DEG", "RAD"] = 1.0 / c["RAD", "DEG"]
    c["N", "LBS"] = 0.22482
    c["LBS", "N"] = 1.0 / c["N", "LBS"]
    for unit in ("M", "KM", "FT", "IN", "M2", "FT2", "KG", "LBS", "SLUG*FT2", "KG*M2"):
        c[unit, unit] = 1.0
    for unit in ("DEG", "RAD", "N"):
        c[unit, unit] = 1.0
    return c


_CONVERT = _table()


def aircraft_name(root: Element) -> str:
    """The aircraft's name as its ``<fdm_config name=...>`` gives it (the messages' source)."""
    return f"JSBSim aircraft {root.get('name', '?')!r}"


def refuse(root: Element, where: str, message: str) -> DeckError:
    """The one-line error about element ``where`` of the aircraft ``root``."""
    return DeckError(aircraft_name(root), where, message)


def factor(root: Element, where: str, unit: str | None, target: str) -> float:
    """The factor JSBSim multiplies a value in ``unit`` by to have it in ``target``.

    Examples
    --------
    >>> from xml.etree.ElementTree import fromstring
    >>> factor(fromstring("<fdm_config name='x'/>"), "a", "FT", "IN")
    12.0
    >>> factor(fromstring("<fdm_config name='x'/>"), "a", None, "IN")
    1.0
    """
    if unit is None or unit == "":
        return 1.0
    try:
        return _CONVERT[unit, target]
    except KeyError:
        raise refuse(root, where, f"unit {unit!r} cannot be converted to {target}") from None


def _float(root: Element, where: str, el: Element) -> float:
    text = (el.text or "").strip()
    try:
        return float(text)
    except ValueError:
        raise refuse(root, where, f"expected a number, found {text[:40]!r}") from None


def number(root: Element, parent: Element, tag: str, target: str, where: str) -> float | None:
    """The number in ``parent``'s child ``tag``, converted to ``target``; None without it.

    As JSBSim's ``FindElementValueAsNumberConvertTo``: value × factor(unit → target).
    """
    el = parent.find(tag)
    if el is None:
        return None
    path = f"{where}/{tag}"
    value = _float(root, path, el)
    scale = factor(root, path, el.get("unit"), target)
    return value if scale == 1.0 else value * scale


def triplet(root: Element, el: Element, target: str, where: str) -> tuple[float, float, float]:
    """A ``<location>``/``<orient>`` element's (x, y, z) (or roll, pitch, yaw) in ``target``.

    As JSBSim's ``FindElementTripletConvertTo``: the element's ``unit`` for all three, a
    missing component 0.
    """
    scale = factor(root, where, el.get("unit"), target)
    out = []
    for tag, alt in (("x", "roll"), ("y", "pitch"), ("z", "yaw")):
        item = el.find(tag)
        if item is None:
            item = el.find(alt)
        if item is None:
            out.append(0.0)
            continue
        value = _float(root, f"{where}/{item.tag}", item)
        out.append(value if el.get("unit") in (None, "") else value * scale)
    return out[0], out[1], out[2]
