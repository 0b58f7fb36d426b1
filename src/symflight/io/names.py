"""Names people type and file names made from them: an aircraft's slug for a default output
folder, and the MIL-F-8785C airplane class and flight-phase category of ``--class`` and
``--category`` (any case), checked against the criteria's vocabulary."""

from __future__ import annotations

from symflight.criteria import AIRPLANE_CLASSES, FLIGHT_PHASE_CATEGORIES
from symflight.errors import UsageError

__all__ = ["slugify", "normalise_class", "normalise_category"]


def slugify(name: str) -> str:
    """``"Airbus A310"`` -> ``"airbus-a310"``."""
    out = []
    for ch in name.lower():
        out.append(ch if ch.isascii() and ch.isalnum() else "-")
    slug = "-".join(part for part in "".join(out).split("-") if part)
    return slug or "aircraft"


def _normalise(value: str | None, choices: tuple[str, ...], option: str, what: str) -> str | None:
    if value is None:
        return None
    text = str(value).strip()
    for choice in choices:
        if text.upper() == choice.upper():
            return choice
    raise UsageError(option, f"unknown {what} {text!r}; expected one of: {', '.join(choices)}")


def normalise_class(value: str | None) -> str | None:
    """A MIL-F-8785C airplane class (``iii`` -> ``III``); UsageError if unknown."""
    return _normalise(value, AIRPLANE_CLASSES, "--class", "airplane class")


def normalise_category(value: str | None) -> str | None:
    """A MIL-F-8785C flight-phase category (``b`` -> ``B``); UsageError if unknown."""
    return _normalise(value, FLIGHT_PHASE_CATEGORIES, "--category", "flight-phase category")
