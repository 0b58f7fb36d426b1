"""The report document's MIL-F-8785C section and its "what moves each mode and each Level"
section, from the report dict only."""

from __future__ import annotations

from typing import Any

from symflight.report.blocks import (
    CRITERION_TITLES,
    FIGURE_SYMBOLS,
    QUANTITY_SYMBOLS,
    UNIT_SYMBOLS,
    UNIT_TEXT,
    Block,
    Bullets,
    Heading,
    Paragraph,
    Table,
    figure_blocks,
    fmt,
    mode_titles,
    pretty_limit,
    signed,
)

__all__ = ["compliance_blocks", "sensitivity_blocks", "fq_unit"]


def _verdict_row(fq: dict[str, Any], v: dict[str, Any], where: str) -> tuple[str, ...]:
    """One verdict: criterion, value (with the other inputs), Level, limits, margin."""
    crit = CRITERION_TITLES.get(v["criterion"], v["criterion"])
    if v["level"] is None:
        return (f"{crit} ({where})", "–", "not assessed", v.get("reason", ""), "–", "–")
    q = v["quantity"]
    unit = UNIT_SYMBOLS.get(fq_unit(fq, q), "")
    value = f"{QUANTITY_SYMBOLS.get(q, q)} = {fmt(v['value'])}" + (f" {unit}" if unit else "")
    extra = [
        f"{QUANTITY_SYMBOLS.get(k, k)} {fmt(x)}"
        for k, x in v["inputs"].items()
        if k != q and not (k.startswith("zeta_omega_rise") and not x)  # (a rise of 0: no news)
    ]
    if extra:
        value += " (" + ", ".join(extra) + ")"
    munit = f" {unit}" if unit else ""
    return (
        f"{crit} ({where})",
        value,
        v["level_name"],
        pretty_limit(v["limit"]),
        signed(v["margin"]) + munit,
        pretty_limit(v["failed_limit"]),
    )


def _verdict_table(fq: dict[str, Any]) -> Table:
    sources = {lim["criterion"]: lim["source"] for lim in fq["limits"]}
    rows, kinds = [], []
    for v in fq["verdicts"]:
        para, src = v["paragraph"], sources.get(v["criterion"], "")
        where = f"{para}" + (f", {src}" if src and src != para else "")
        rows.append(_verdict_row(fq, v, where))
        kinds.append("levelx" if v["level"] is None else f"level{v['level']}")
    header = (
        "Criterion",
        "Value",
        "Level",
        "Deciding limit",
        "Margin",
        "Limit of the better Level that fails",
    )
    return Table(header, tuple(rows), align="llllrl", row_kinds=tuple(kinds))


def compliance_blocks(data: dict[str, Any]) -> list[Block]:
    fq = data["flying_qualities"]
    if not fq["verdicts"]:
        return []
    cls_src = "deck default" if fq.get("class_source") == "deck" else "given"
    cat_src = "deck default" if fq.get("category_source") == "deck" else "given"
    inputs = ", ".join(
        f"{QUANTITY_SYMBOLS.get(k, k)} = {fmt(v)}"
        + (f" {UNIT_SYMBOLS.get(fq_unit(fq, k), fq_unit(fq, k))}" if fq_unit(fq, k) else "")
        for k, v in fq["inputs"].items()
        if k != "omega_p"
    )
    note = fq["n_alpha_note"].replace("n/alpha", "n/α").replace("qbar", "q̄")
    notes = [Paragraph(note.replace("C_L_alpha", "C_Lα"), "note")] if note else []
    return [
        Heading(2, "5. MIL-F-8785C compliance", "compliance"),
        Paragraph(
            f"{fq['specification']}: airplane Class {fq['airplane_class']} ({cls_src}), "
            f"flight-phase Category {fq['category']} ({cat_src}). {inputs}."
        ),
        *notes,
        _verdict_table(fq),
        Bullets(tuple(f"Warning: {w}" for w in fq.get("warnings", ())), "warning"),
        Paragraph(
            "The deciding limit is, for Level N, the Level N boundary nearest to the value "
            "(the first one crossed on the way to Level N+1); the margin is the distance to "
            "it, positive on the allowed side. Phugoid Level 3 is judged on the time to "
            "double amplitude T₂ = 0.693/|ζω_n| when the phugoid is unstable.",
            "small",
        ),
        Paragraph(
            f"Overall: {fq['worst_level_name']}.", "summary level%s" % (fq["worst_level"] or "x")
        ),
        *figure_blocks(data, "sp_chart"),
        *figure_blocks(data, "dr_chart"),
        *figure_blocks(data, "freq_damping"),
    ]


def fq_unit(fq: dict[str, Any], quantity: str) -> str:
    """The unit of a flying-quality quantity, from the report's own limit table."""
    for lim in fq["limits"]:
        if lim["quantity"] == quantity:
            return lim["unit"]
    return ""


def sensitivity_blocks(data: dict[str, Any]) -> list[Block]:
    """7. What moves each mode and each Level: the largest elasticities of each mode's ω_n
    and ζ, and the deck numbers that move each verdict's Level margins most."""
    sens = data.get("sensitivities") or {}
    if not sens.get("modes") and not sens.get("verdicts"):
        return []
    titles = mode_titles(data)
    rows = []
    for entry in sens["modes"]:
        for r in entry["rows"]:
            figure = r["of"].rsplit(".", 1)[1]
            rows.append(
                (
                    titles.get(entry["mode"], entry["mode"]),
                    FIGURE_SYMBOLS.get("omega_n" if figure == "wn" else figure, figure),
                    r["wrt"],
                    signed(r["elasticity"], 3),
                    fmt(r["value"]),
                    r["unit"],
                )
            )
    return [
        Heading(2, "7. What moves each mode and each Level", "sensitivities"),
        Paragraph(sens["note"], "note"),
        Table(
            ("Mode", "Figure", "Deck number", "Elasticity", "∂y/∂p", "Unit"),
            tuple(rows),
            align="lllrrl",
        ),
        *figure_blocks(data, "sensitivities"),
        *_verdict_sensitivities(sens.get("verdicts") or [], sens.get("verdict_note", "")),
        *figure_blocks(data, "sensitivity_levels"),
    ]


def _verdict_sensitivities(entries: list[dict[str, Any]], note: str) -> list[Block]:
    """The table of what moves each verdict's Level margins (one group per margin)."""
    rows = []
    for e in entries:
        goal = "" if e["margin_of"] == "margin" else "to regain: "
        unit = UNIT_SYMBOLS.get(e["unit"], UNIT_TEXT.get(e["unit"], e["unit"]))
        head = (
            f"{CRITERION_TITLES.get(e['criterion'], e['criterion'])}: {e['level_name']}",
            goal + pretty_limit(e["limit"]),
            signed(e["margin"]) + (f" {unit}" if unit.strip("–") else ""),
        )
        for i, r in enumerate(e["rows"]):
            rows.append(
                (
                    *(head if i == 0 else ("", "", "")),
                    r["wrt"],
                    signed(r["effect"], 3),
                    r["gain"],
                    fmt(r["value"]),
                    r["unit"].replace("g^-1 s^-2", "g⁻¹ s⁻²"),
                )
            )
    if not rows:
        return []
    header = ("Verdict", "Limit", "Margin", "Deck number", "Effect", "To gain", "∂margin/∂p")
    return [
        Paragraph(note, "note"),
        Table(
            (*header, "Unit"),
            tuple(rows),
            align="llrlrlrl",
            caption="Effect = |p|·∂margin/∂p / |limit| (dimensionless): the change of the "
            "margin, as a fraction of the limit, per unit relative change of p. To gain: the "
            "way to move p that increases the margin (the sign of the effect).",
        ),
    ]
