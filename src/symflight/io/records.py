"""Machine-readable records of results (the JSON that ``--json`` prints).

Plain Python: SI units and radians throughout; one place builds the record that the
command line prints, ``symflight check`` re-creates and reports embed.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # (types only: io stays below the analyses)
    from symflight.analysis.linear import LinearModel
    from symflight.analysis.modes import Mode
    from symflight.analysis.trim import OperatingPoint


__all__ = ["record_head", "trim_record", "linearization_record", "SCHEMA_VERSION"]

SCHEMA_VERSION = 1


def _finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


_INT = re.compile(r"[-+]?\d+")


def _number(value: Any) -> Any:
    """An override as given: a number where it was a plain number (``"0"`` -> 0)."""
    if not isinstance(value, str):
        return value
    text = value.strip()
    if _INT.fullmatch(text):
        return int(text)
    try:
        number = float(text)
    except ValueError:
        return value  # with a unit ("130 t") or a word: kept as text
    return number if math.isfinite(number) else value


def record_head(op: OperatingPoint, deck_path: str, overrides: Mapping[str, Any]) -> dict[str, Any]:
    """What every command's ``--json`` object opens with: the schema version, the aircraft,
    the deck, the model, the ``--set`` overrides and the flight condition."""
    return {
        "symflight": SCHEMA_VERSION,
        "aircraft": op.model.deck.name,
        "deck": deck_path,
        "model": op.model.eom,
        "set": {k: _number(v) for k, v in overrides.items()},
        "condition": dict(op.condition),
    }


def trim_record(op: OperatingPoint, deck_path: str, overrides: Mapping[str, Any]) -> dict[str, Any]:
    """The ``symflight trim --json`` object."""
    return {
        **record_head(op, deck_path, overrides),
        "trim": op.to_dict(),
        "outputs": {k: _finite(v) for k, v in op.outputs.items()},
        # where the trim leaves the deck's data or models (symflight.analysis.validity), as printed
        "warnings": op.warnings,
        "units": {
            "states": dict(zip(op.model.state_names, op.model.state_units, strict=True)),
            "controls": dict(zip(op.model.control_names, op.model.control_units, strict=True)),
        },
    }


def linearization_record(
    lin: LinearModel,
    mode_list: Sequence[Mode],
    deck_path: str,
    overrides: Mapping[str, Any],
) -> dict[str, Any]:
    """The ``symflight linearize --json`` object (also what ``symflight check`` compares).

    With declared outputs (``--outputs``) ``outputs`` is their names (beside ``states``
    and ``inputs``), with ``output_units``, ``y0``, ``C`` and ``D``; the trim's outputs
    are then ``trim_outputs``.  Without, the record is as it always was."""
    record = trim_record(lin.operating_point, deck_path, overrides)
    if lin.output_names:  # ("outputs" becomes the declared outputs' names, as "states")
        record["trim_outputs"] = record.pop("outputs")
    record.update(lin.to_dict())
    eigs = sorted(
        (complex(e) for m in mode_list for e in m.eigenvalues), key=lambda e: (-abs(e), -e.imag)
    )
    record["eigenvalues"] = [[e.real, e.imag] for e in eigs]
    record["modes"] = [m.to_dict() for m in mode_list]
    return record
