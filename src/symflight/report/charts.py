"""The report's MIL-F-8785C charts (short-period CAP chart, frequency-damping boxes, Dutch-roll
chart) and the sensitivity bars, drawn from the report dict."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from symflight.criteria import CRITERIA
from symflight.report.content import condition_text, mode_titles, pretty_limit
from symflight.report.plotting import (
    LEVEL_COLORS,
    LEVEL_LINES,
    WORSE_COLOR,
    label_inches,
    new_figure,
    no_minor_labels,
    style,
)

__all__ = [
    "short_period_chart_figure",
    "frequency_damping_figure",
    "dutch_roll_chart_figure",
    "sensitivity_figure",
    "sensitivity_levels_figure",
]


def _line_label(
    ax: Any, xs: Sequence[float], ys: Sequence[float], text: str, at: float, **kw: Any
) -> None:
    """Label a line at fraction ``at`` of its (log) length, rotated along it."""
    n = len(xs)
    i = min(max(int(at * (n - 1)), 0), n - 2)
    x0, y0, x1, y1 = xs[i], ys[i], xs[i + 1], ys[i + 1]
    p0 = ax.transData.transform((x0, y0))
    p1 = ax.transData.transform((x1, y1))
    angle = math.degrees(math.atan2(p1[1] - p0[1], p1[0] - p0[0]))
    if angle > 90:
        angle -= 180
    elif angle < -90:
        angle += 180
    xm, ym = math.sqrt(x0 * x1), math.sqrt(y0 * y1)
    ax.text(
        xm,
        ym,
        text,
        rotation=angle,
        rotation_mode="anchor",
        ha="center",
        va="bottom",
        fontsize=7.5,
        color="#333333",
        transform_rotates_text=False,
        **kw,
    )


def short_period_chart_figure(data: dict[str, Any]) -> Any:
    """The MIL-F-8785C short-period chart (log-log ω_sp vs n/α) with the aircraft point."""
    fq = data["flying_qualities"]
    chart = fq["chart"]
    with style():
        fig = new_figure(7.6, 6.2, left=0.8, top=0.7)
        ax = fig.subplots()
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(*chart["n_alpha_range"])
        ax.set_ylim(*chart["omega_range"])
        _chart_regions(ax, chart)
        _chart_lines(ax, chart)
        _chart_point(ax, data)
        _chart_frame(ax, data, chart, "short-period frequency", "upper left")
        ax.set_xlabel("n/α [g/rad]")
        ax.set_ylabel("ω_sp [rad/s]")
    return fig


def _chart_frame(ax: Any, data: dict[str, Any], chart: dict[str, Any], what: str, loc: str) -> None:
    """A MIL-F-8785C chart's frame: the worse-than-Level-3 background, the grid, the Level
    legend and the title (paragraph, category, class, point)."""
    from matplotlib.patches import Patch

    ax.set_facecolor(WORSE_COLOR)
    ax.grid(True, which="both", color="#ffffff", lw=0.6, alpha=0.9)
    no_minor_labels(ax)

    handles = [
        Patch(fc=LEVEL_COLORS[n], ec="#999999", lw=0.5, label=f"Level {n}") for n in (1, 2, 3)
    ]
    handles.append(Patch(fc=WORSE_COLOR, ec="#999999", lw=0.5, label="worse than Level 3"))
    ax.legend(handles=handles, loc=loc, framealpha=0.95)
    ax.set_title(
        f"MIL-F-8785C {chart['paragraph']} ({chart['source']}): {what}\n"
        f"Category {chart['category']}, Class {chart['airplane_class']} — "
        f"{data['aircraft']}, {condition_text(data)}"
    )


def _chart_regions(ax: Any, chart: dict[str, Any]) -> None:
    """The chart's Level regions, filled, Level 3 first."""
    from matplotlib.patches import Polygon

    for region in sorted(chart["regions"], key=lambda r: -r["level"]):
        if region["n_alpha"]:
            ax.add_patch(
                Polygon(
                    list(zip(region["n_alpha"], region["omega_sp"], strict=True)),
                    closed=True,
                    fc=LEVEL_COLORS[region["level"]],
                    ec="none",
                    zorder=1,
                )
            )


def _chart_lines(ax: Any, chart: dict[str, Any]) -> None:
    """The chart's limit lines, each distinct limit labelled once."""
    labelled: set[tuple[str, float]] = set()
    for line in chart["lines"]:
        ax.plot(
            line["n_alpha"],
            line["omega_sp"],
            color="#303030",
            ls=LEVEL_LINES[line["level"]],
            lw=1.2,
            zorder=3,
        )
    # label each distinct limit once (lines of several Levels may coincide)
    for line in chart["lines"]:
        key = (line["quantity"], line["limit_value"])
        if key in labelled:
            continue
        labelled.add(key)
        if line["quantity"] == "CAP":
            text = f"CAP = {line['limit_value']:g} g⁻¹s⁻²"
            _line_label(ax, line["n_alpha"], line["omega_sp"], text, 0.82)
        elif line["quantity"] == "omega_sp":
            ax.text(
                line["n_alpha"][0] * 1.08,
                line["limit_value"] * 1.04,
                f"ω_sp = {line['limit_value']:g} rad/s",
                fontsize=7.5,
                color="#333333",
                va="bottom",
                zorder=4,
            )
        elif line["quantity"] == "n_alpha":
            ax.text(
                line["limit_value"] * 1.04,
                line["omega_sp"][-1] / 1.08,
                f"n/α = {line['limit_value']:g}",
                fontsize=7.5,
                rotation=90,
                color="#333333",
                va="top",
                ha="left",
                zorder=4,
            )


def _chart_point(ax: Any, data: dict[str, Any]) -> None:
    """The aircraft on the short-period chart, labelled with its values and Level."""
    fq = data["flying_qualities"]
    chart = fq["chart"]
    inp = fq["inputs"]
    sfc = next((v for v in fq["verdicts"] if v["criterion"] == "short_period_frequency"), None)
    if inp["omega_sp"] and inp["n_alpha"]:
        ax.plot(
            [inp["n_alpha"]],
            [inp["omega_sp"]],
            marker="*",
            ms=17,
            mfc="#1f5fa8",
            mec="black",
            mew=0.8,
            zorder=6,
            ls="none",
        )
        level = sfc["level_name"] if sfc and sfc.get("level") else "not assessed"
        caps = [
            ln["limit_value"]
            for ln in chart["lines"]
            if ln["quantity"] == "CAP" and ln["level"] == 1
        ]
        cap = inp["CAP"]
        # put the label on the side with more room inside the Level 1 band (log scale)
        up = (
            not caps or cap <= 0 or math.log(max(caps) / cap) >= math.log(cap / min(caps))
            if caps
            else True
        )
        ax.annotate(
            f"{data['aircraft']}\nω_sp = {inp['omega_sp']:.3g} rad/s\n"
            f"n/α = {inp['n_alpha']:.3g} g/rad\nCAP = {inp['CAP']:.3g} g⁻¹s⁻² → {level}",
            (inp["n_alpha"], inp["omega_sp"]),
            xytext=(-14, 12 if up else -12),
            textcoords="offset points",
            ha="right",
            va="bottom" if up else "top",
            fontsize=8.5,
            zorder=7,
            bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#1f5fa8", "lw": 0.8},
        )


def _range(
    limits: list[dict[str, Any]], criterion: str, quantity: str, level: int
) -> tuple[float | None, float | None] | None:
    rows = [
        r
        for r in limits
        if r["criterion"] == criterion and r["quantity"] == quantity and r["level"] == level
    ]
    if not rows:
        return None
    lo = max((r["minimum"] for r in rows if r["minimum"] is not None), default=None)
    hi = min((r["maximum"] for r in rows if r["maximum"] is not None), default=None)
    return lo, hi


def _omega_frame(
    lims: list[dict[str, Any]], n_a: float | None, w_sp: float | None
) -> tuple[float, float]:
    """ω range of the frequency-damping chart: the Level 3 floor to the Level 2 ceiling, ×2.5."""
    lows, highs = [], []
    for level in (1, 2, 3):
        cap = _range(lims, "short_period_frequency", "CAP", level)
        wf = _range(lims, "short_period_frequency", "omega_sp", level)
        if cap and n_a:
            if cap[0] is not None:
                lows.append(math.sqrt(cap[0] * n_a))
            if cap[1] is not None:
                highs.append(math.sqrt(cap[1] * n_a))
        if wf and wf[0] is not None:
            lows.append(wf[0])
    if w_sp:
        lows.append(w_sp)
        highs.append(w_sp)
    lo = min(lows) / 2.5 if lows else 0.1
    hi = max(highs) * 2.5 if highs else 100.0
    return lo, hi


def frequency_damping_figure(data: dict[str, Any]) -> Any:
    """ω_sp against ζ_sp with the Level boxes at the aircraft's n/α (Table IV and Figures 1–3)."""
    from matplotlib.patches import Patch

    fq = data["flying_qualities"]
    lims = fq["limits"]
    inp = fq["inputs"]
    n_a, w_sp, z_sp = inp["n_alpha"], inp["omega_sp"], inp["zeta_sp"]
    with style():
        fig = new_figure(7.6, 5.4, left=0.8, top=0.7)
        ax = fig.subplots()
        ax.set_yscale("log")
        z_max = max(2.6, 1.15 * (z_sp or 0.0))
        w_lo, w_hi = _omega_frame(lims, n_a, w_sp)
        ax.set_xlim(0.0, z_max)
        ax.set_ylim(w_lo, w_hi)
        no_minor_labels(ax)
        ax.set_facecolor(WORSE_COLOR)
        _level_boxes(ax, lims, n_a, z_max, (w_lo, w_hi))
        if w_sp and z_sp is not None:
            _frequency_damping_point(ax, data, z_max)
        handles = [
            Patch(fc=LEVEL_COLORS[n], ec="#303030", ls=LEVEL_LINES[n], label=f"Level {n}")
            for n in (1, 2, 3)
        ]
        handles.append(Patch(fc=WORSE_COLOR, ec="#999999", lw=0.5, label="worse than Level 3"))
        ax.legend(handles=handles, loc="lower right", framealpha=0.95)
        ax.set_xlabel("short-period damping ratio ζ_sp [–]")
        ax.set_ylabel("short-period frequency ω_sp [rad/s]")
        ax.set_title(
            f"Short-period frequency and damping, Category {fq['category']}, "
            f"Class {fq['airplane_class']}\n"
            f"ω limits at n/α = {n_a:.3g} g/rad (ω = √(CAP·n/α) and floors), ζ limits Table IV"
        )
    return fig


def _level_boxes(
    ax: Any, lims: list[dict[str, Any]], n_a: float | None, z_max: float, frame: tuple[float, float]
) -> None:
    """The Level boxes (ζ limits × ω limits at ``n_a``) of the frequency-damping chart,
    Level 3 first; ``frame``: its ω range."""
    from matplotlib.patches import Rectangle

    w_lo, w_hi = frame
    for level in (3, 2, 1):
        z = _range(lims, "short_period_damping", "zeta_sp", level)
        cap = _range(lims, "short_period_frequency", "CAP", level)
        wf = _range(lims, "short_period_frequency", "omega_sp", level)
        nf = _range(lims, "short_period_frequency", "n_alpha", level)
        if z is None or cap is None or not n_a:
            continue
        if nf is not None and nf[0] is not None and n_a < nf[0]:
            continue  # the n/α floor already fails this Level: no box
        z0, z1 = z[0] or 0.0, z[1] if z[1] is not None else z_max
        w0 = math.sqrt(cap[0] * n_a) if cap[0] is not None else w_lo
        if wf is not None and wf[0] is not None:
            w0 = max(w0, wf[0])
        w1 = math.sqrt(cap[1] * n_a) if cap[1] is not None else w_hi
        ax.add_patch(
            Rectangle(
                (z0, w0),
                z1 - z0,
                w1 - w0,
                fc=LEVEL_COLORS[level],
                ec="#303030",
                ls=LEVEL_LINES[level],
                lw=1.1,
                zorder=1,
            )
        )
        ax.text(
            z1 - 0.02 * z_max if z[1] is not None else z_max * 0.98,
            w1 / 1.08,
            f"Level {level}",
            ha="right",
            va="top",
            fontsize=8,
            color="#333333",
            zorder=2,
        )


def _frequency_damping_point(ax: Any, data: dict[str, Any], z_max: float) -> None:
    """The aircraft on the frequency-damping chart, labelled with its values and Levels."""
    fq = data["flying_qualities"]
    inp = fq["inputs"]
    w_sp, z_sp = inp["omega_sp"], inp["zeta_sp"]
    ax.plot(
        [z_sp], [w_sp], marker="*", ms=17, mfc="#1f5fa8", mec="black", mew=0.8, ls="none", zorder=6
    )
    levels = {v["criterion"]: v.get("level_name", "") for v in fq["verdicts"]}
    right = z_sp < 0.6 * z_max
    ax.annotate(
        f"{data['aircraft']}\nζ_sp = {z_sp:.3g} ({levels.get('short_period_damping')})\n"
        f"ω_sp = {w_sp:.3g} rad/s ({levels.get('short_period_frequency')})",
        (z_sp, w_sp),
        xytext=(14, 14) if right else (-14, 14),
        textcoords="offset points",
        ha="left" if right else "right",
        va="bottom",
        fontsize=8.5,
        zorder=7,
        bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#1f5fa8", "lw": 0.8},
    )


def sensitivity_figure(data: dict[str, Any]) -> Any:
    """Bars of the largest elasticities of each mode's ω_n and ζ, one panel per mode."""

    verdicts = data["flying_qualities"]["verdicts"]
    judged = {CRITERIA[v["criterion"]].family for v in verdicts if v["criterion"] in CRITERIA}
    entries = [e for e in data["sensitivities"]["modes"] if e["rows"] and e["mode"] in judged]
    entries = entries or [e for e in data["sensitivities"]["modes"] if e["rows"]][:2]
    titles = mode_titles(data)
    panels = []
    for entry in entries:
        rows = entry["rows"][:6][::-1]  # (the table has them all)
        labels = [f"{r['wrt']} → {'ω_n' if r['of'].endswith('.wn') else 'ζ'}" for r in rows]
        panels.append((entry, rows, labels))
    with style():
        # (long deck paths, an imported deck's: a wider left margin, the panels as wide)
        left = max(2.4, label_inches([t for p in panels for t in p[2]], 8))
        fig = new_figure(5.6 + left, 1.15 + 1.5 * len(entries), left=left, top=0.7, hspace=0.55)
        axes = np.atleast_1d(fig.subplots(len(entries), 1))
        for ax, (entry, rows, labels) in zip(axes, panels, strict=True):
            values = [r["elasticity"] for r in rows]
            ax.barh(range(len(rows)), values, color=_bar_colors(values))
            ax.set_yticks(range(len(rows)), labels, fontsize=8)
            ax.axvline(0.0, color="black", lw=0.8)
            ax.set_title(titles.get(entry["mode"], entry["mode"]), fontsize=10, loc="left")
            ax.grid(True, axis="x", alpha=0.4)
        axes[-1].set_xlabel("elasticity (p/y)·∂y/∂p")
        fig.suptitle(f"What moves each mode — {data['aircraft']}, {condition_text(data)}")
    return fig


def sensitivity_levels_figure(data: dict[str, Any]) -> Any:
    """Bars of the deck numbers that move each verdict's Level margin most, one panel each.

    The bar is |p|·∂margin/∂p / |limit| (``effect``): to the right (blue), raising the deck
    number gains margin; to the left (red), lowering it does.
    """

    entries = [e for e in data["sensitivities"]["verdicts"] if e["rows"]]
    with style():
        # (long deck paths, an imported deck's: a wider left margin, the panels as wide)
        left = max(2.3, label_inches([f"{r['wrt']} ↑" for e in entries for r in e["rows"]], 8))
        width = 6.1 + left
        heights = [0.45 + 0.24 * len(e["rows"]) for e in entries]
        fig = new_figure(
            width, 1.1 + sum(heights) + 0.62 * len(entries), left=left, right=0.35, top=0.85
        )
        gap = 0.62 * len(entries) / sum(heights)  # 0.62 in between panels, for the titles
        grid = fig.add_gridspec(len(entries), 1, height_ratios=heights, hspace=gap)
        for k, entry in enumerate(entries):
            ax = fig.add_subplot(grid[k])
            rows = entry["rows"][::-1]
            values = [r["effect"] for r in rows]
            labels = [f"{r['wrt']} {'↑' if r['gain'] == 'increase' else '↓'}" for r in rows]
            ax.barh(range(len(rows)), values, color=_bar_colors(values), height=0.7)
            ax.set_yticks(range(len(rows)), labels, fontsize=8)
            ax.set_ylim(-0.6, len(rows) - 0.4)
            ax.axvline(0.0, color="black", lw=0.8)
            ax.grid(True, axis="x", alpha=0.4)
            ax.tick_params(axis="x", labelsize=8)
            crit = CRITERIA[entry["criterion"]].title if entry["criterion"] in CRITERIA else ""
            level, limit = entry["level_name"], pretty_limit(entry["limit"])
            goal = "to regain: " if entry["margin_of"] == "failed_margin" else ""
            head = "" if not goal and limit.startswith(level) else f"{level}; "
            title = ax.set_title(
                f"{crit or entry['criterion']} — {head}{goal}{limit}, "
                f"margin {entry['margin']:+.3g}",
                fontsize=8.5,
                loc="left",
            )
            title.set_x(-(left - 0.15) / (width - left - 0.35))
        ax.set_xlabel("|p|·∂margin/∂p / |limit|   (↑: raise p to gain margin, ↓: lower it)")
        fig.suptitle(f"What moves each Level — {data['aircraft']}, {condition_text(data)}")
    return fig


def _bar_colors(values: Sequence[float]) -> list[str]:
    return ["#1f5fa8" if v >= 0 else "#c0392b" for v in values]


def dutch_roll_chart_figure(data: dict[str, Any]) -> Any:
    """MIL-F-8785C Table VI in the (ω_nd, ζ_d) plane (log ω) with the aircraft's point."""
    fq = data["flying_qualities"]
    chart = fq["dutch_roll_chart"]
    with style():
        fig = new_figure(7.6, 5.6, left=0.8, top=0.7)
        ax = fig.subplots()
        ax.set_xscale("log")
        ax.set_xlim(*chart["omega_range"])
        ax.set_ylim(*chart["zeta_range"])
        top = chart["zeta_range"][1]
        for level in (3, 2, 1):
            for line in chart["lines"]:
                if line["level"] == level and line["quantity"] != "omega_d":
                    ax.fill_between(
                        line["omega_n"], line["zeta"], top, fc=LEVEL_COLORS[level], lw=0, zorder=1
                    )
        for line in chart["lines"]:
            ax.plot(
                line["omega_n"],
                line["zeta"],
                color="#303030",
                ls=LEVEL_LINES[line["level"]],
                lw=1.2,
                zorder=3,
            )
        _dutch_roll_point(ax, data)
        _chart_frame(ax, data, chart, "Dutch roll", "upper right")
        ax.set_xlabel("ω_nd [rad/s]")
        ax.set_ylabel("ζ_d")
    return fig


def _dutch_roll_point(ax: Any, data: dict[str, Any]) -> None:
    fq = data["flying_qualities"]
    inp = fq["inputs"]
    w, z = inp.get("omega_d"), inp.get("zeta_d")
    if not (w and z is not None):
        return
    verdict = next((v for v in fq["verdicts"] if v["criterion"] == "dutch_roll"), None)
    level = verdict["level_name"] if verdict and verdict.get("level") else "not assessed"
    ax.plot([w], [z], marker="*", ms=17, mfc="#1f5fa8", mec="black", mew=0.8, zorder=6, ls="none")
    ax.annotate(
        f"{data['aircraft']}\nω_nd = {w:.3g} rad/s\nζ_d = {z:.3g}\n"
        f"|φ/β| = {inp.get('phi_beta') or 0:.3g} → {level}",
        (w, z),
        xytext=(14, 12),
        textcoords="offset points",
        ha="left",
        va="bottom",
        fontsize=8.5,
        zorder=7,
        bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#1f5fa8", "lw": 0.8},
    )
