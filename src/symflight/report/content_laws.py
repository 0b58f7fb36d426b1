"""The report document's "Control laws" section, from the report dict only (its
``control_laws`` entry: :func:`symflight.report.laws.laws_section`); no blocks at all for
a report without it."""

from __future__ import annotations

import math
from typing import Any

from symflight.report.blocks import (
    Block,
    Heading,
    Paragraph,
    Table,
    figure_blocks,
    fmt,
    mode_titles,
)

__all__ = ["control_law_blocks"]


def _roots(eigenvalues: list[list[float]]) -> str:
    re, im = eigenvalues[0]
    if len(eigenvalues) == 2 and im != 0:
        return f"{fmt(re)} ± {fmt(abs(im))}j"
    return ", ".join(fmt(e[0]) if e[1] == 0 else f"{fmt(e[0])} ± {fmt(abs(e[1]))}j"
                     for e in eigenvalues if e[1] >= 0)  # fmt: skip


def _modes_table(data: dict[str, Any], section: dict[str, Any]) -> Table:
    """Open- and closed-loop modes side by side, by name (closed-loop order first)."""
    titles = mode_titles(data)
    opened = {m["name"]: m for m in section["open_loop_modes"]}
    closed = {m["name"]: m for m in section["closed_loop_modes"]}
    names = [*closed, *(n for n in opened if n not in closed)]
    rows, kinds = [], []
    for name in names:
        both = [m for m in (opened.get(name), closed.get(name)) if m is not None]
        kinds.append("bad" if any(e[0] > 0 for m in both for e in m["eigenvalues"]) else "")
        cells = [titles.get(name, name)]
        for m in (opened.get(name), closed.get(name)):
            cells += (
                ["–", "–", "–"]
                if m is None
                else [_roots(m["eigenvalues"]), fmt(m["wn"]), fmt(m["zeta"])]
            )
        rows.append(tuple(cells))
    return Table(
        (
            "Mode",
            "Open loop λ [1/s]",
            "ω_n [rad/s]",
            "ζ",
            "Closed loop λ [1/s]",
            "ω_n [rad/s]",
            "ζ",
        ),
        tuple(rows),
        align="lrrrrrr",
        row_kinds=tuple(kinds),
        caption="Open loop: the bare airframe (--open-loop, laws=False), trimmed at the same "
        "condition; closed loop: with the control laws and surface actuators (the modes above). "
        "Rows with a root in the right half-plane, open or closed loop, are marked.",
    )


def _db(x: Any) -> str:
    if x is None or not math.isfinite(x):
        return "∞"
    return fmt(20 * math.log10(x), 4) if x > 0 else "−∞"


def _at(text: str, value: Any, omega: Any) -> str:
    """``24.66 dB at 12.09``, or ``∞ (no crossing)``."""
    if value is None or not math.isfinite(value) or omega is None or not math.isfinite(omega):
        return "∞ (no crossing)"
    return f"{text} at {fmt(omega)}"


def _crossings(omegas: list[float], reported: Any) -> str:
    return ", ".join(f"{fmt(w)}{' †' if w == reported else ''}" for w in omegas) or "none"


def _margins_table(section: dict[str, Any]) -> Table:
    rows = []
    for loop in section["loops"]:
        m = loop["margins"]
        low, high = m["disk_gain_margin"]
        rows.append(
            (
                f"{loop['law']} ({loop['signal']} → {loop['control']})",
                _at(_db(m["gain_margin"]) + " dB", m["gain_margin"], m["phase_crossover"]),
                _at(f"{fmt(m['phase_margin_deg'])}°", m["phase_margin_deg"], m["gain_crossover"]),
                f"{fmt(m['delay_margin'])} s",
                f"{fmt(m['disk_margin'])}: {_db(low)} … {_db(high)} dB, "
                f"±{fmt(m['disk_phase_margin_deg'])}°",
                _crossings(m["gain_crossovers"], m["gain_crossover"]),
                _crossings(m["phase_crossovers"], m["phase_crossover"]),
                "yes" if m["stable"] else "NO",
            )
        )
    return Table(
        (
            "Loop",
            "Gain margin [rad/s]",
            "Phase margin [rad/s]",
            "Delay margin",
            "Disk margin α: gains, phase",
            "Gain crossovers [rad/s]",
            "Phase crossovers [rad/s]",
            "Stable",
        ),
        tuple(rows),
        align="lrrrrrrl",
        row_kinds=tuple("" if lp["margins"]["stable"] else "bad" for lp in section["loops"]),
        caption="Each law's loop broken at its control (at the surface actuator's input), "
        "the other laws closed: L = −K·G, negative feedback. The reported crossing is marked "
        "†: the gain margin closest to 1 in ratio, the phase margin smallest in magnitude; "
        "the delay margin the smallest PM/ω; the disk margin symmetric (α = 1/max|S − ½|).",
    )


def control_law_blocks(data: dict[str, Any]) -> list[Block]:
    """The "Control laws" section: the laws, the actuators, open- and closed-loop modes,
    the margins and a Nichols chart per law; [] without ``control_laws``."""
    section = data.get("control_laws")
    if not section:
        return []
    laws = Table(
        ("Law", "From", "Blocks (in series)", "To"),
        tuple(
            (law["name"], law["from"], " → ".join(law["blocks"]) or "–", law["to"])
            for law in section["laws"]
        ),
        align="llll",
    )
    out: list[Block] = [
        Heading(2, "8. Control laws", "control-laws"),
        Paragraph(
            "Each law's output is added to its control's command (the pilot's input plus every "
            "law on that control); B's inputs are the pilot's commands."
        ),
        laws,
    ]
    if section["actuators"]:
        out.append(
            Table(
                ("Control", "Surface actuator", "Delay"),
                tuple(
                    (
                        a["control"],
                        ", ".join(f"{k} {v}" for k, v in a["actuator"].items()) or "–",
                        a["delay"] or "–",
                    )
                    for a in section["actuators"]
                ),
                align="lll",
            )
        )
    out += [Heading(3, "Open- and closed-loop modes", "law-modes"), _modes_table(data, section)]
    if section.get("open_loop_note"):
        out.append(Paragraph(section["open_loop_note"], "note"))
    out += [Heading(3, "Loop margins", "law-margins"), _margins_table(section)]
    for loop in section["loops"]:
        out += figure_blocks(data, f"nichols_{loop['law']}")
    return out
