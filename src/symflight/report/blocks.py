"""The report document's building blocks: headings, paragraphs, tables and figure places,
the number formats, and the words and symbols read from the report's own declaration."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from symflight.criteria import CRITERIA
from symflight.physics.eom.spec import DISPLAY_FACTORS

__all__ = [
    "Heading",
    "Paragraph",
    "Bullets",
    "Table",
    "FigureRef",
    "Block",
    "fmt",
    "signed",
    "pretty_limit",
    "mode_titles",
    "signal_of",
    "in_display",
    "figure_blocks",
    "UNIT_TEXT",
    "QUANTITY_SYMBOLS",
    "UNIT_SYMBOLS",
    "FIGURE_SYMBOLS",
    "CRITERION_TITLES",
]


UNIT_TEXT = {"-": "–", "kg/m^3": "kg/m³"}


#: the symbols of the criteria's quantities (their keys in ``flying_qualities``)
QUANTITY_SYMBOLS = {
    "zeta_sp": "ζ_sp",
    "CAP": "CAP",
    "omega_sp": "ω_sp",
    "n_alpha": "n/α",
    "zeta_p": "ζ_p",
    "T2": "T₂",
    "omega_p": "ω_p",
    "zeta_d": "ζ_d",
    "omega_d": "ω_nd",
    "zeta_omega_d": "ζ_dω_nd",
    "phi_beta": "|φ/β|_d",
    "omega_d2_phi_beta": "ω_nd²|φ/β|_d",
    "zeta_omega_rise_1": "rise L1",
    "zeta_omega_rise_2": "rise L2",
    "zeta_omega_rise_3": "rise L3",
    "tau_R": "τ_R",
    "lambda_R": "λ_R",
    "T2_s": "T₂ (spiral)",
    "lambda_s": "λ_s",
    "zeta_omega_RS": "ζ_RSω_nRS",
    "spiral_T2": "T₂ (spiral)",
}


UNIT_SYMBOLS = {"g^-1 s^-2": "g⁻¹ s⁻²", "rad/s": "rad/s", "g/rad": "g/rad", "s": "s", "": ""}


FIGURE_SYMBOLS = {
    "omega_n": "ω_n",
    "zeta": "ζ",
    "Re lambda": "Re λ",
    "Im lambda": "Im λ",
    "lambda": "λ",
}


CRITERION_TITLES = {name: c.title for name, c in CRITERIA.items()}


@dataclass(frozen=True)
class Heading:
    level: int
    text: str
    anchor: str = ""


@dataclass(frozen=True)
class Paragraph:
    text: str
    kind: str = ""  # "", "note", "summary", "small"


@dataclass(frozen=True)
class Bullets:
    items: tuple[str, ...]
    kind: str = ""


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""
    align: str = ""  # one letter per column: l or r (default: first l, others r)
    row_kinds: tuple[str, ...] = field(default=())  # CSS class per row ("level1" ...)
    kind: str = ""


@dataclass(frozen=True)
class FigureRef:
    name: str
    file: str
    title: str
    caption: str


Block = Heading | Paragraph | Bullets | Table | FigureRef


def fmt(value: Any, digits: int = 4) -> str:
    """A number for people: ``digits`` significant digits, ``–`` for None/NaN."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    x = float(value)
    if not math.isfinite(x):
        return "–" if math.isnan(x) else ("∞" if x > 0 else "−∞")
    if x == 0.0:
        return "0"
    return f"{x:.{digits}g}"


def signed(value: Any, digits: int = 4) -> str:
    text = fmt(value, digits)
    return text if text.startswith(("-", "–")) or text == "0" else "+" + text


def pretty_limit(text: str | None) -> str:
    """A limit's text for people (≥, ≤, ζ_sp …); ``–`` for none."""
    if not text:
        return "–"
    for a, b in ((">=", "≥"), ("<=", "≤"), ("g^-1 s^-2", "g⁻¹ s⁻²")):
        text = text.replace(a, b)
    for k, v in QUANTITY_SYMBOLS.items():
        text = text.replace(f" {k} ", f" {v} ")
    return text


def mode_titles(data: dict[str, Any]) -> dict[str, str]:
    """``{mode: title}`` of the report's model (capitalised), from its declaration."""
    families = data.get("declaration", {}).get("families", ())
    return {f["name"]: f["title"][:1].upper() + f["title"][1:] for f in families}


def signal_of(data: dict[str, Any], name: str) -> dict[str, str]:
    signals = data.get("declaration", {}).get("signals", {})
    return signals.get(
        name, {"name": name, "label": name, "symbol": name, "unit": "", "display": ""}
    )


def in_display(sig: dict[str, str], value: float) -> float:
    """A value (SI) in the unit the declaration says people read it in (as
    :meth:`symflight.physics.eom.spec.Signal.shown` converts it)."""
    return value * DISPLAY_FACTORS.get((sig["unit"], sig["display"]), 1.0)


def figure_blocks(data: dict[str, Any], name: str) -> list[Block]:
    for fig in data.get("figures", []):
        if fig["name"] == name:
            return [FigureRef(name, fig["file"], fig["title"], fig["caption"])]
    return []
