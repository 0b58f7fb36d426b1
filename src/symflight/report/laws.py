"""The numbers of the report's "Control laws" section (decks with ``control_laws`` only).

The laws as the deck writes them (from, blocks, to) and the surface actuators; the bare
airframe's modes (the same deck built with ``laws=False``, trimmed at the same condition)
beside the augmented model's; each law's loop broken at its control with its margins and
its open-loop curve for the Nichols chart (:func:`symflight.analysis.loops.law_loops`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from symflight.analysis.linear import linearize
from symflight.analysis.loops import law_loops
from symflight.analysis.modes import Mode, modes
from symflight.analysis.trim import OperatingPoint, trim
from symflight.errors import SymflightError
from symflight.physics.model import build_model

__all__ = ["laws_section", "has_laws"]


def has_laws(op: OperatingPoint) -> bool:
    """Whether the model flies with the deck's control laws (not ``--open-loop``)."""
    laws = op.model.deck.laws[0] if op.model.deck.laws else ()
    return bool(laws) and laws[0][0] in op.model.spec.output_names


def _block_text(block: Mapping[str, Any]) -> str:
    """``gain 0.3 s``, ``lag (tau 0.1 s, k 1)``: one block as the deck writes it."""
    (kind, value), *_ = block.items()
    if isinstance(value, Mapping):
        if "table" in value:
            return f"{kind} scheduled over {value['table'].get('over', '?')}"
        return f"{kind} (" + ", ".join(f"{k} {v}" for k, v in value.items()) + ")"
    return f"{kind} {value}"


def _laws_table(tree: Mapping[str, Any]) -> list[dict[str, Any]]:
    laws = tree.get("control_laws") or {}
    return [
        {
            "name": name,
            "from": law.get("from"),
            "blocks": [_block_text(b) for b in law.get("blocks") or ()],
            "to": law.get("to"),
        }
        for name, law in laws.items()
    ]


def _actuators(tree: Mapping[str, Any]) -> list[dict[str, Any]]:
    out = []
    for name, control in (tree.get("controls") or {}).items():
        if isinstance(control, Mapping) and ("actuator" in control or "delay" in control):
            act = control.get("actuator") or {}
            out.append(
                {
                    "control": name,
                    "actuator": {k: str(v) for k, v in act.items()},
                    "delay": None if control.get("delay") is None else str(control["delay"]),
                }
            )
    return out


def _mode_rows(mode_list: Sequence[Mode]) -> list[dict[str, Any]]:
    return [
        {
            "name": m.name,
            "eigenvalues": [[float(e.real), float(e.imag)] for e in m.eigenvalues],
            "wn": m.wn,
            "zeta": m.zeta,
        }
        for m in mode_list
    ]


def _open_loop(op: OperatingPoint) -> tuple[list[dict[str, Any]], str]:
    """The bare airframe's modes at the same condition, or none and why."""
    model = op.model
    try:
        bare = build_model(model.deck, model.eom, laws=False)
        bare_op = trim(bare, dict(op.condition))
        return _mode_rows(modes(linearize(bare_op))), ""
    except SymflightError as exc:
        return [], f"The bare airframe has no trim at this condition: {exc}"


def laws_section(op: OperatingPoint, mode_list: Sequence[Mode]) -> dict[str, Any]:
    """``{"laws", "actuators", "open_loop_modes", "closed_loop_modes", "open_loop_note",
    "loops"}`` of the report: ``loops`` as :meth:`symflight.analysis.loops.Loop.to_dict`
    (margins, transfer function, ``omega``, ``magnitude_db``, ``phase_deg``)."""
    tree = op.model.deck.tree
    open_modes, note = _open_loop(op)
    return {
        "laws": _laws_table(tree),
        "actuators": _actuators(tree),
        "open_loop_modes": open_modes,
        "open_loop_note": note,
        "closed_loop_modes": _mode_rows(mode_list),
        "loops": [loop.to_dict() for loop in law_loops(op)],
    }
