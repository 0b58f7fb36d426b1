"""The report's figures (matplotlib, Agg, PNG bytes).

Every figure is drawn from the report dict (poles, mode shapes, MIL-F-8785C chart
and limits) or, for the time responses, from the :class:`~symflight.analysis.simulate.Simulation`
objects behind its ``simulations`` entries.  matplotlib is imported here only, and
only the object-oriented API is used (no pyplot, no GUI backend).
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import pickle
import sys
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from symflight.analysis.simulate import Simulation
from symflight.report.content import US_UNITS, condition_text, mode_titles, pretty_limit

__all__ = [
    "FigureSpec",
    "render_all",
    "pole_map",
    "short_period_chart_figure",
    "frequency_damping_figure",
    "phasor_figure",
    "response_figure",
    "png",
    "DPI",
]

DPI = 100
MODE_COLORS = {
    "short_period": "#1f5fa8",
    "phugoid": "#c0392b",
    "height": "#2e8b3a",
    "range": "#7f7f7f",
}
LEVEL_COLORS = {1: "#cfe8c4", 2: "#fbeeb0", 3: "#f9cf9f"}
WORSE_COLOR = "#f6dede"
LEVEL_LINES = {1: "-", 2: "--", 3: ":"}
NONLINEAR_STYLE = {"color": "#1f5fa8", "lw": 1.7, "label": "nonlinear (CasADi integrator)"}
LINEAR_STYLE = {"color": "#e67e22", "lw": 1.5, "ls": (0, (5, 3)), "label": "linear (A, B)"}

_RC = {
    "font.size": 9.5,
    "axes.titlesize": 10.5,
    "axes.labelsize": 9.5,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 8.5,
    "ytick.labelsize": 8.5,
    "axes.grid": True,
    "grid.color": "#d0d0d0",
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "path.simplify": True,
    "axes.titley": 1.0,  # a fixed title position: matplotlib's automatic one costs ~0.5 s
}


_STYLED = False


@contextlib.contextmanager
def _style() -> Iterator[None]:
    """The report's rcParams, set once however deeply figure functions nest (a copy costs)."""
    global _STYLED
    if _STYLED:
        yield
        return
    import matplotlib

    with matplotlib.rc_context(_RC):
        _STYLED = True
        try:
            yield
        finally:
            _STYLED = False


class FigureSpec(dict):
    """``{"name", "title", "caption", "png"}`` of one rendered figure."""


def _figure(width: float, height: float, **margins: float) -> Any:
    """A Figure with fixed margins (in inches; a layout engine would double the render time)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI)
    m = {
        "left": 0.75,
        "right": 0.2,
        "bottom": 0.55,
        "top": 0.6,
        "wspace": 0.3,
        "hspace": 0.3,
        **margins,
    }
    fig.subplots_adjust(
        left=m["left"] / width,
        right=1 - m["right"] / width,
        bottom=m["bottom"] / height,
        top=1 - m["top"] / height,
        wspace=m["wspace"],
        hspace=m["hspace"],
    )
    return fig


def png(fig: Any) -> bytes:
    """The figure as PNG bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def _f(x: float | None, digits: int = 3) -> str:
    return "–" if x is None else f"{x:.{digits}g}"


def _no_minor_labels(ax: Any) -> None:
    """No labels on log-axis minor ticks (they cost draw time and crowd the axis)."""
    from matplotlib.ticker import NullFormatter

    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())


# ------------------------------------------------------------------- poles
def _zeta_rays(ax: Any, rays: Sequence[tuple[float, str]], box: tuple[float, float, float]) -> None:
    """Lines of constant damping ratio from the origin to the frame, labelled inside it."""
    x_lo, _, y_hi = box
    for z, text in rays:
        s = math.sqrt(max(1.0 - z * z, 0.0))
        t_edge = min(-x_lo / z if z > 0 else math.inf, y_hi / s if s > 0 else math.inf)
        far = 3.0 * t_edge
        for sign in (1, -1):
            ax.plot([0, -z * far], [0, sign * s * far], color="#8a8a8a", lw=0.8, ls=":", zorder=1)
        t = 0.9 * t_edge  # label the lower ray: the mode labels sit by the upper poles
        ax.annotate(
            text,
            (-z * t, -s * t),
            fontsize=7.5,
            color="#606060",
            ha="left",
            va="center",
            xytext=(5, 0),
            textcoords="offset points",
            zorder=2,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8},
        )


def _plot_poles(
    ax: Any,
    data: dict[str, Any],
    names: set[str],
    avoid: Sequence[tuple] = (),
    below: float | None = None,
) -> None:
    """The poles of the ``names`` modes (only those with |λ| < ``below`` if given), each
    mode labelled where its label overlaps none other (nor the boxes ``avoid``, in axes
    fractions); unstable modes first, so that theirs get the first free places.

    The axes' limits must be set first (labels are placed in axes fractions).
    """
    titles = mode_titles(data)
    placed: list[tuple[float, float, float, float]] = list(avoid)
    to_axes = ax.transLimits  # data -> axes fraction, for the limits already set
    for m in sorted(data["modes"], key=lambda m: bool(m["stable"])):
        if m["name"] not in names:
            continue
        color = MODE_COLORS.get(m["name"], "#444444")
        eigs = [e for e in m["eigenvalues"] if below is None or math.hypot(*e) < below]
        if not eigs:
            continue
        ax.scatter(
            [e[0] for e in eigs],
            [e[1] for e in eigs],
            marker="x",
            s=70,
            lw=2.0,
            color=color,
            zorder=5,
            label=titles.get(m["name"], m["name"]),
        )
        top = max(eigs, key=lambda e: e[1])
        if m["oscillatory"]:
            text = f"{titles.get(m['name'], m['name'])}\nω_n {_f(m['wn'])} rad/s, ζ {_f(m['zeta'])}"
        else:
            roots = ", ".join(_f(e[0]) for e in eigs)  # (a split pair: both real roots)
            text = f"{titles.get(m['name'], m['name'])}\nλ = {roots} 1/s"
        anchor = to_axes.transform((top[0], top[1]))
        fx, fy, ha, va = _free_spot(anchor, text, placed)
        ax.annotate(
            text,
            (top[0], top[1]),
            xytext=(fx, fy),
            textcoords="axes fraction",
            fontsize=8.5,
            color=color,
            ha=ha,
            va=va,
            zorder=6,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.8},
        )


#: a label's size in axes fractions per character and per line (8.5 pt on a 4.5 in axes)
_CHAR_W, _LINE_H = 0.016, 0.065


def _free_spot(
    anchor: Any, text: str, placed: list[tuple[float, float, float, float]]
) -> tuple[float, float, str, str]:
    """Where a label next to ``anchor`` (axes fractions) overlaps no label in ``placed``.

    Tries above right, above left, below right, below left (then further up); appends
    the chosen box to ``placed``.
    """
    lines = text.split("\n")
    w, h = max(len(line) for line in lines) * _CHAR_W, len(lines) * _LINE_H
    x, y = float(anchor[0]), float(anchor[1])
    tries = [(sx, sy) for sy in (1, -1, 3, -3, 6, -6, 9, -9) for sx in (1, -1)]

    def box_of(sx: int, sy: int) -> tuple[float, float, float, float]:
        x0 = x + 0.015 if sx > 0 else x - 0.015 - w
        y0 = y + 0.02 * sy if sy > 0 else y + 0.02 * sy - h
        return (x0, y0, x0 + w, y0 + h)

    def free(box: tuple[float, ...]) -> bool:
        inside = box[0] >= -0.02 and box[2] <= 1.02 and box[1] >= -0.02 and box[3] <= 1.02
        return inside and not any(_overlap(box, other) for other in placed)

    sx, sy = next((t for t in tries if free(box_of(*t))), tries[0])
    placed.append(box_of(sx, sy))
    return (
        x + 0.015 if sx > 0 else x - 0.015,
        y + 0.02 * sy,
        "left" if sx > 0 else "right",
        "bottom" if sy > 0 else "top",
    )


def _overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _limits(points: list[list[float]]) -> tuple[float, float, float]:
    """(x_lo, x_hi, y_hi) framing the poles, with room on the right for their labels."""
    re = [p[0] for p in points]
    re_min, re_max = min(min(re), 0.0), max(max(re), 0.0)
    im_max = max(abs(p[1]) for p in points)
    width = max(re_max - re_min, 0.15 * im_max, 1e-12)
    y_hi = max(1.35 * im_max, 0.6 * width)
    return re_min - 0.35 * width, re_max + 0.9 * width, y_hi


def _zeta_limit(data: dict[str, Any], criterion: str, quantity: str) -> float | None:
    rows = [
        r
        for r in data["flying_qualities"]["limits"]
        if r["criterion"] == criterion
        and r["quantity"] == quantity
        and r["level"] == 1
        and r["minimum"] is not None
    ]
    return rows[0]["minimum"] if rows else None


def pole_map(data: dict[str, Any]) -> Any:
    """Eigenvalues in the complex plane, modes labelled; right: zoom on the slow modes."""
    with _style():
        fig = _figure(10.5, 4.6, left=0.7, right=0.25, top=0.65, wspace=0.22)
        ax1, ax2 = fig.subplots(1, 2)
        mags = {m["name"]: max(math.hypot(*e) for e in m["eigenvalues"]) for m in data["modes"]}
        fastest = max(mags.values()) if mags else 1.0
        limit = 0.2 * fastest  # the zoom holds every root below it (a split pair's slow one)
        slow = {n for n, v in mags.items() if v < limit}
        partly = {
            m["name"]
            for m in data["modes"]
            if min(math.hypot(*e) for e in m["eigenvalues"]) < limit
        }
        pts = [e for m in data["modes"] for e in m["eigenvalues"]]
        box = _limits(pts)
        z_sp = _zeta_limit(data, "short_period_damping", "zeta_sp")
        if z_sp:
            _zeta_rays(ax1, [(z_sp, f"ζ = {z_sp:g} (short period, Level 1 min.)")], box)
        ax1.set_xlim(box[0], box[1])
        ax1.set_ylim(-box[2], box[2])
        note = _zoom_slow(ax1, ax2, data, (slow, partly, limit), box) if partly else None
        if not partly:
            ax2.set_visible(False)
        _plot_poles(ax1, data, set(mags) - slow, [note] if note else [])
        ax1.set_title("All eigenvalues")
        for ax in (ax1, ax2):
            ax.axhline(0, color="black", lw=0.8, zorder=2)
            ax.axvline(0, color="black", lw=0.8, zorder=2)
            ax.set_xlabel("Re λ [1/s]")
            ax.set_ylabel("Im λ [rad/s]")
            ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))
        fig.suptitle(f"Pole map — {data['aircraft']}, {condition_text(data)}", fontsize=11)
    return fig


def _zoom_slow(
    ax1: Any,
    ax2: Any,
    data: dict[str, Any],
    which: tuple[set[str], set[str], float],
    box: tuple[float, float, float],
) -> tuple[float, float, float, float]:
    """The slow roots: marked in a box on ``ax1`` (framed by ``box``), zoomed on ``ax2``.

    ``which`` is (the modes all of whose roots are slow, the modes with a slow root, the
    |λ| below which a root is slow): the zoom holds every root below that, of whatever
    mode (the slow root of a split short period too).  Returns the box (axes fractions of
    ``ax1``) its note takes."""
    from matplotlib.patches import Rectangle

    slow, partly, limit = which
    z_ph = _zeta_limit(data, "phugoid_damping", "zeta_p")
    spts = [
        e
        for m in data["modes"]
        if m["name"] in partly
        for e in m["eigenvalues"]
        if math.hypot(*e) < limit
    ]
    sbox = _limits(spts)
    ax1.scatter(
        [e[0] for e in spts],
        [e[1] for e in spts],
        marker="x",
        s=30,
        lw=1.2,
        color="#555555",
        zorder=4,
    )
    w = max(sbox[1] - sbox[0], (box[1] - box[0]) * 0.03)
    h = max(2 * sbox[2], 2 * box[2] * 0.05)
    ax1.add_patch(
        Rectangle((sbox[0], -h / 2), w, h, fill=False, ec="#555555", lw=0.9, ls="--", zorder=3)
    )
    corner = (sbox[0] + w, -h / 2)
    ax1.annotate(
        "slow modes\n(zoom, right)",
        corner,
        xytext=(6, -6),
        textcoords="offset points",
        fontsize=8,
        color="#555555",
        ha="left",
        va="top",
    )
    if z_ph:
        _zeta_rays(ax2, [(z_ph, f"ζ = {z_ph:g} (phugoid, Level 1 min.)")], sbox)
    ax2.set_xlim(sbox[0], sbox[1])
    ax2.set_ylim(-sbox[2], sbox[2])
    _plot_poles(ax2, data, partly, below=limit)
    ax2.set_title("Zoom on the slow modes")
    fx, fy = ax1.transLimits.transform(corner)  # the note's box, for ax1's labels to avoid
    x0, top = fx + 0.012, fy - 0.015
    return (x0, top - 2 * _LINE_H, x0 + 13 * _CHAR_W, top)


# -------------------------------------------------------- MIL-F-8785C charts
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
    with _style():
        fig = _figure(7.6, 6.2, left=0.8, top=0.7)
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
    _no_minor_labels(ax)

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
    with _style():
        fig = _figure(7.6, 5.4, left=0.8, top=0.7)
        ax = fig.subplots()
        ax.set_yscale("log")
        z_max = max(2.6, 1.15 * (z_sp or 0.0))
        w_lo, w_hi = _omega_frame(lims, n_a, w_sp)
        ax.set_xlim(0.0, z_max)
        ax.set_ylim(w_lo, w_hi)
        _no_minor_labels(ax)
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


# ---------------------------------------------------------------- phasors
#: points between a phasor plot's title and its axes, clear of the 90° tick label
PHASOR_TITLE_PAD = 22.0


def phasor_figure(data: dict[str, Any], mode_name: str) -> Any:
    """Polar plot of one oscillatory mode's scaled shape (magnitude, phase)."""

    shape = next(s for s in data["mode_shapes"] if s["mode"] == mode_name)
    mode = next(m for m in data["modes"] if m["name"] == mode_name)
    color = MODE_COLORS.get(mode_name, "#333333")
    with _style():
        fig = _figure(4.4, 4.4, left=0.45, right=0.45, bottom=0.45, top=0.75)
        ax = fig.add_subplot(projection="polar")
        ax.set_ylim(0, 1.45)
        ax.set_yticks([0.25, 0.5, 0.75, 1.0])
        ax.set_yticklabels(["", "0.5", "", "1"], fontsize=7.5, color="#777777")
        ax.set_rlabel_position(-22)
        ax.set_xticks(np.radians(np.arange(0, 360, 45)))
        ax.set_xticklabels(
            [f"{d}°" for d in (0, 45, 90, 135, 180, -135, -90, -45)], fontsize=7.5, color="#999999"
        )
        ax.tick_params(axis="x", pad=1)
        arrows = [
            (c["label"], c["magnitude"], math.radians(c["phase_deg"]))
            for c in shape["components"].values()
        ]
        small = _phasor_arrows(ax, arrows, color)
        e = mode["eigenvalues"][0]
        ax.set_title(
            f"{mode_titles(data).get(mode_name, mode_name)} mode shape\n"
            f"λ = {e[0]:.4g} ± {abs(e[1]):.4g}j",
            fontsize=10,
            pad=PHASOR_TITLE_PAD,
        )
        if small:
            fig.text(
                0.02,
                0.01,
                "below 0.03, not drawn: " + ", ".join(small),
                fontsize=7.5,
                color="#555555",
                ha="left",
                va="bottom",
            )
    return fig


def _phasor_arrows(ax: Any, arrows: list[tuple[str, float, float]], color: str) -> list[str]:
    """Draw the ``(label, magnitude, phase)`` arrows, labelled; returns the labels of those too
    small to draw."""
    small = []
    for label, r, th in arrows:
        if r < 0.03:
            small.append(label)
            continue
        ax.annotate(
            "",
            xy=(th, r),
            xytext=(0, 0),
            arrowprops={
                "arrowstyle": "-|>",
                "color": color,
                "lw": 1.6,
                "shrinkA": 0,
                "shrinkB": 0,
            },
        )
        # label beyond the tip; pushed sideways off a longer arrow at a close angle
        ux, uy = math.cos(th), math.sin(th)
        dx, dy = 7 * ux, 7 * uy
        side = 0.0
        for other, r2, th2 in arrows:
            d = math.remainder(th - th2, 2 * math.pi)
            if other != label and r2 > r and abs(d) < math.radians(25):
                side = 1.0 if d >= 0 else -1.0
        dx, dy = dx - 11 * side * uy, dy + 11 * side * ux
        ha = "left" if dx > 3 else "right" if dx < -3 else "center"
        va = "bottom" if dy > 3 else "top" if dy < -3 else "center"
        ax.annotate(
            label,
            (th, r),
            xytext=(dx, dy),
            textcoords="offset points",
            ha=ha,
            va=va,
            fontsize=9,
            color="black",
            bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none", "alpha": 0.85},
        )
    return small


# -------------------------------------------------------------- responses
def _response_states(
    sim: Simulation, spec: Any, wanted: Sequence[str] = ()
) -> list[tuple[str, str, float]]:
    """(state, axis label, factor to the unit shown) of the states a response plots:
    ``wanted`` (a response's own), else the model's ``response_states``; the simulation's
    first four states where none of those is in it (a 6-DOF run of longitudinal states)."""
    names = [n for n in (wanted or spec.response_states or spec.default_states[:4])]
    names = [n for n in names if n in sim.state_names] or list(sim.state_names[:4])
    out = []
    for name in names:
        signal = spec.signal(name)
        out.append((name, f"Δ{signal.text} [{signal.shown_unit}]", signal.shown(1.0)))
    return out


def _perturbation_label(sim: Simulation, spec: Any) -> str:
    parts = []
    for name, value in sim.perturbation.items():
        signal = spec.signal(name)
        unit = "°" if signal.shown_unit == "deg" else f" {signal.shown_unit}"
        parts.append(f"Δ{signal.text}(0) = {signal.shown(value):+.3g}{unit}")
    for name, value in sim.steps.items():
        signal = spec.signal(name)
        unit = "°" if signal.shown_unit == "deg" else f" {signal.shown_unit}"
        parts.append(f"{signal.label} step {signal.shown(value):+.3g}{unit} at t = 0")
    for name, (value, width) in getattr(sim, "pulses", {}).items():
        signal = spec.signal(name)
        unit = "°" if signal.shown_unit == "deg" else f" {signal.shown_unit}"
        parts.append(f"{signal.label} pulse {signal.shown(value):+.3g}{unit} for {width:g} s")
    return ", ".join(parts) or "no perturbation"


def _dwarfed(t: np.ndarray, nl: np.ndarray, li: np.ndarray, short: float) -> bool:
    """Whether the fast transient (t ≤ short) is over 4 times the slow motion after it."""
    late = t > short
    if not late.any():
        return False
    peak = max(np.max(np.abs(nl)), np.max(np.abs(li)))
    late_peak = max(np.max(np.abs(nl[late])), np.max(np.abs(li[late])))
    return bool(late_peak > 0 and peak > 4.0 * late_peak)


def _slow_only(
    ax: Any, t: np.ndarray, nl: np.ndarray, li: np.ndarray, start: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``t``, ``nl``, ``li`` from ``start`` on, the earlier part of ``ax`` greyed and noted."""
    # the slow motion only: the fast transient is in the left panel
    keep = t >= start
    tt, nl, li = t[keep], nl[keep], li[keep]
    ax.axvspan(0, start, color="#ececec", lw=0, zorder=0)
    ax.text(
        0.99,
        0.96,
        f"from t = {start:g} s (fast transient: left panel)",
        transform=ax.transAxes,
        ha="right",
        va="top",
        fontsize=7.5,
        color="#555555",
        bbox={
            "boxstyle": "round,pad=0.15",
            "fc": "white",
            "ec": "none",
            "alpha": 0.85,
        },
    )
    return tt, nl, li


#: where a long-term panel starts when the fast transient would dwarf the slow motion, as a
#: share of the short-term window: the two panels overlap over the last fifth of it
SLOW_START = 0.8


def response_figure(
    sim: Simulation,
    title: str,
    short: float | None,
    spec: Any,
    states: Sequence[str] = (),
    us_units: bool = False,
) -> Any:
    """The response's states (``states``, default the model's ``response_states``) against
    time: nonlinear (solid) and linear (dashed), two time windows; a response cut where it
    left the model's validity is drawn up to there, the rest of the run shaded and noted.
    With ``us_units`` a length or speed also has an axis in ft or ft/s on the right."""
    from symflight.analysis.simulate import nice_ceil

    rows = _response_states(sim, spec, states)
    end = sim.planned_duration or sim.duration
    if sim.cut is not None and sim.cut.t > 0:  # the whole run would squeeze what was computed
        end = min(end, nice_ceil(1.25 * sim.cut.t))
    two = short is not None and short < 0.8 * end
    with _style():
        fig = _figure(
            11.0 if two else 7.5,
            1.95 * len(rows) + 1.0,
            left=0.8,
            right=0.75 if us_units else 0.2,
            top=RESPONSE_TOP + (LINE if sim.cut is not None else 0.0),
            bottom=0.55,
            wspace=0.32 if us_units else 0.2,
            hspace=0.12,
        )
        axes = fig.subplots(len(rows), 2 if two else 1, squeeze=False, sharex="col")
        windows = (
            [(short, f"first {short:g} s (short-term)"), (end, f"0–{end:g} s (long-term)")]
            if two
            else [(end, f"0–{end:g} s")]
        )
        for col, (stop, wtitle) in enumerate(windows):
            slow = SLOW_START * short if two and col == 1 else None
            for row, state in enumerate(rows):
                ax = axes[row][col]
                _response_panel(ax, sim, state, stop, slow)
                if us_units:
                    _us_axis(ax, spec.signal(state[0]), state[2])
                if row == 0:
                    ax.set_title(wtitle)
            axes[-1][col].set_xlabel("time t [s]")
        _response_frame(fig, axes, sim, f"{title}: {_perturbation_label(sim, spec)}")
    return fig


def _response_panel(
    ax: Any, sim: Simulation, state: tuple[str, str, float], stop: float, slow: float | None
) -> None:
    """One state's nonlinear and linear deviation up to ``stop`` (from ``slow`` on, greyed
    before it, where the fast transient would dwarf the rest), and the cut if any."""
    import matplotlib

    name, label, factor = state
    mask = sim.t <= stop * (1 + 1e-9)
    t = sim.t[mask]
    nl = sim.deviation(name, "nonlinear")[mask] * factor
    li = sim.deviation(name, "linear")[mask] * factor
    if slow is not None and _dwarfed(t, nl, li, slow):
        t, nl, li = _slow_only(ax, t, nl, li, slow)
    ax.plot(t, nl, **NONLINEAR_STYLE)
    ax.plot(t, li, **LINEAR_STYLE)
    ax.axhline(0, color="#888888", lw=0.6)
    ax.set_xlim(0, stop)
    ax.set_ylabel(label)
    ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5))
    if sim.cut is not None and sim.cut.t < stop:
        ax.axvspan(sim.cut.t, stop, color="#f6dede", lw=0, zorder=0)
        ax.axvline(sim.cut.t, color="#a01c1c", lw=1.0, ls=":")


#: the response figures' top margin (title, legend line, the panels' titles) and one more
#: line for the note of a cut response, in inches
RESPONSE_TOP = 1.0
LINE = 0.25


def _us_axis(ax: Any, signal: Any, factor: float) -> None:
    """A right-hand axis in ft or ft/s for a length or a speed (nothing for other units)."""
    us = US_UNITS.get(signal.unit)
    if us is None:
        return
    k = us[1] / factor
    right = ax.secondary_yaxis("right", functions=(lambda v: v * k, lambda v: v / k))
    right.set_ylabel(f"[{us[0]}]", fontsize=8)
    right.tick_params(labelsize=7.5)


def _response_frame(fig: Any, axes: Any, sim: Simulation, title: str) -> None:
    """Title, then the legend, then (for a cut response) the note of where it left the model,
    each on a line of its own above the panels (a long title never runs into the legend)."""
    height = fig.get_figheight()
    fig.suptitle(title, fontsize=11, x=0.01, y=0.995, ha="left", va="top")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="upper left",
        ncol=2,
        frameon=False,
        bbox_to_anchor=(0.0, 1.0 - 0.24 / height),
        borderaxespad=0.3,
    )
    if sim.cut is not None:
        fig.text(
            0.01,
            0.995 - (0.3 + LINE) / height,
            f"Cut: {sim.cut.message}; shaded: not computed",
            fontsize=9,
            color="#a01c1c",
            ha="left",
            va="top",
            fontweight="bold",
        )


# --------------------------------------------------------------- all of it
def render_all(report: Any, parallel: bool | None = None) -> list[FigureSpec]:
    """Every report figure: ``[{"name", "title", "caption", "png"}]`` in report order.

    With ``parallel`` (default: on Linux with two or more CPUs) the three time-response
    figures, about half the drawing time, are drawn in a forked child process while
    this one draws the others; if the child fails they are drawn here instead.
    """
    jobs = _jobs(report)
    if parallel is None:
        parallel = sys.platform == "linux" and (os.cpu_count() or 1) > 1
    heavy = [j for j in jobs if j[0].startswith("response_")]
    done: dict[str, bytes] = {}
    with _style():
        if parallel and len(heavy) > 1:
            child = _fork_render(heavy)
            for job in jobs:
                if job not in heavy:
                    done[job[0]] = png(job[3]())
            done.update(_collect(child))
        for job in jobs:
            if job[0] not in done:
                done[job[0]] = png(job[3]())
    return [FigureSpec(name=n, title=t, caption=c, png=done[n]) for n, t, c, _ in jobs]


def _fork_render(jobs: list[tuple[str, str, str, Any]]) -> tuple[int, int] | None:
    """Fork a child that draws ``jobs`` and pickles ``{name: png}`` into a pipe."""
    try:
        rd, wr = os.pipe()
        pid = os.fork()
    except OSError:
        return None
    if pid == 0:  # child: draw, write, leave without running any exit handlers
        code = 1
        try:
            os.close(rd)
            blob = pickle.dumps({name: png(make()) for name, _, _, make in jobs})
            with os.fdopen(wr, "wb") as fh:
                fh.write(blob)
            code = 0
        finally:
            os._exit(code)
    os.close(wr)
    return pid, rd


def _collect(child: tuple[int, int] | None) -> dict[str, bytes]:
    if child is None:
        return {}
    pid, rd = child
    with os.fdopen(rd, "rb") as fh:
        blob = fh.read()
    _, status = os.waitpid(pid, 0)
    if status != 0 or not blob:
        return {}
    try:
        return dict(pickle.loads(blob))
    except Exception:  # pragma: no cover - a truncated pipe: draw them here
        return {}


def _jobs(report: Any) -> list[tuple[str, str, str, Any]]:
    """``[(name, title, caption, make_figure)]`` of the report, in report order."""
    data = report.data
    jobs: list[tuple[str, str, str, Any]] = [
        (
            "pole_map",
            "Pole map",
            "Eigenvalues of A in the complex plane, labelled by mode (ω_n, ζ); dotted rays are "
            "lines of constant damping ratio. Right: the slow modes, enlarged.",
            lambda: pole_map(data),
        )
    ]
    for m in data["modes"]:
        if m["oscillatory"]:
            title = mode_titles(data).get(m["name"], m["name"])
            jobs.append(
                (
                    f"phasor_{m['name']}",
                    f"{title} phasors",
                    f"{title}: eigenvector components (scaled as in the mode-shape table) as "
                    "phasors; the angle is the phase relative to the largest component.",
                    lambda name=m["name"]: phasor_figure(data, name),
                )
            )
    jobs += _chart_jobs(data)
    jobs += _dutch_roll_chart_jobs(data)
    if (data.get("sensitivities") or {}).get("modes"):
        jobs.append(
            (
                "sensitivities",
                "What moves each mode",
                "The deck numbers with the largest elasticities of each mode's ω_n and ζ "
                "(exact, through the trim).",
                lambda: sensitivity_figure(data),
            )
        )
    if any(e["rows"] for e in (data.get("sensitivities") or {}).get("verdicts", ())):
        jobs.append(
            (
                "sensitivity_levels",
                "What moves each Level",
                "The deck numbers that move each verdict's Level margin most: the change of "
                "the margin as a fraction of the limit per unit relative change of the deck "
                "number (exact, through the trim); > 0: raising it gains margin.",
                lambda: sensitivity_levels_figure(data),
            )
        )
    jobs += _response_jobs(report)
    return jobs


def _chart_jobs(data: dict[str, Any]) -> list[tuple[str, str, str, Any]]:
    """The short-period charts, where the short-period criteria were assessed."""
    fq = data["flying_qualities"]
    judged = {v["criterion"] for v in fq["verdicts"] if v.get("level") is not None}
    if not {"short_period_damping", "short_period_frequency"} <= judged or "chart" not in fq:
        return []
    jobs: list[tuple[str, str, str, Any]] = []
    jobs.append(
        (
            "sp_chart",
            "MIL-F-8785C short-period chart",
            f"{fq['chart']['source']} of MIL-F-8785C for Category {fq['category']}, Class "
            f"{fq['airplane_class']}: Level boundaries drawn from the same limit table as the "
            "verdicts (CAP lines ω = √(CAP·n/α), ω_sp and n/α floors), and the aircraft's point.",
            lambda: short_period_chart_figure(data),
        )
    )
    jobs.append(
        (
            "freq_damping",
            "Short-period frequency–damping chart",
            "Level boxes: ζ_sp limits of Table IV and ω_sp limits at the aircraft's n/α; the star "
            "is the aircraft.",
            lambda: frequency_damping_figure(data),
        )
    )
    return jobs


def sensitivity_figure(data: dict[str, Any]) -> Any:
    """Bars of the largest elasticities of each mode's ω_n and ζ, one panel per mode."""
    from symflight.criteria import CRITERIA

    verdicts = data["flying_qualities"]["verdicts"]
    judged = {CRITERIA[v["criterion"]].family for v in verdicts if v["criterion"] in CRITERIA}
    entries = [e for e in data["sensitivities"]["modes"] if e["rows"] and e["mode"] in judged]
    entries = entries or [e for e in data["sensitivities"]["modes"] if e["rows"]][:2]
    titles = mode_titles(data)
    with _style():
        fig = _figure(8.0, 1.15 + 1.5 * len(entries), left=2.4, top=0.7, hspace=0.55)
        axes = np.atleast_1d(fig.subplots(len(entries), 1))
        for ax, entry in zip(axes, entries, strict=True):
            rows = entry["rows"][:6][::-1]  # (the table has them all)
            labels = [f"{r['wrt']} → {'ω_n' if r['of'].endswith('.wn') else 'ζ'}" for r in rows]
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
    from symflight.criteria import CRITERIA

    entries = [e for e in data["sensitivities"]["verdicts"] if e["rows"]]
    width, left = 8.4, 2.3
    with _style():
        heights = [0.45 + 0.24 * len(e["rows"]) for e in entries]
        fig = _figure(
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


def _dutch_roll_chart_jobs(data: dict[str, Any]) -> list[tuple[str, str, str, Any]]:
    """The Dutch-roll chart, where the Dutch roll was assessed."""
    fq = data["flying_qualities"]
    judged = {v["criterion"] for v in fq["verdicts"] if v.get("level") is not None}
    if "dutch_roll" not in judged or "dutch_roll_chart" not in fq:
        return []
    chart = fq["dutch_roll_chart"]
    return [
        (
            "dr_chart",
            "MIL-F-8785C Dutch-roll chart",
            f"{chart['source']} ({chart['paragraph']}) of MIL-F-8785C for Category "
            f"{fq['category']}, Class {fq['airplane_class']}: the minimum ζ_d of each Level "
            f"(the larger of the ζ_d and ζ_dω_nd rows, the latter raised for "
            f"|φ/β| = {chart['phi_beta']:.3g}) right of the ω_nd floors, drawn from the same "
            "limit table as the verdicts, and the aircraft's point.",
            lambda: dutch_roll_chart_figure(data),
        )
    ]


def dutch_roll_chart_figure(data: dict[str, Any]) -> Any:
    """MIL-F-8785C Table VI in the (ω_nd, ζ_d) plane (log ω) with the aircraft's point."""
    fq = data["flying_qualities"]
    chart = fq["dutch_roll_chart"]
    with _style():
        fig = _figure(7.6, 5.6, left=0.8, top=0.7)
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


def _response_jobs(report: Any) -> list[tuple[str, str, str, Any]]:
    data = report.data
    jobs: list[tuple[str, str, str, Any]] = []
    spec = report.op.model.spec
    titles = {r.name: f"Response: {r.title[:1].lower()}{r.title[1:]}" for r in spec.responses}
    shown = {r.name: r.states for r in spec.responses}
    short = _short_window(report)
    where = f"{data['aircraft']}, {condition_text(data)}"
    us = bool(data.get("us_units"))
    for sim_data in data.get("simulations", []):
        name = sim_data["name"]
        sim = report.simulations[name]
        title = titles.get(name, name)
        cut = f" {sim.cut.message[:1].upper()}{sim.cut.message[1:]}: cut there." if sim.cut else ""
        states = shown.get(name, ())
        jobs.append(
            (
                f"response_{name}",
                title,
                f"{title} ({_perturbation_label(sim, spec)}): nonlinear model (solid) and "
                "linear model (dashed), deviations from the trim trajectory; left the fast "
                f"transient, right the whole run.{cut} Data in " + sim_data["csv"] + ".",
                lambda sim=sim, states=states: response_figure(sim, where, short, spec, states, us),
            )
        )
    return jobs


def _short_window(report: Any) -> float | None:
    from symflight.analysis.simulate import short_window

    sims = list(report.simulations.values())
    if not sims:
        return None
    return short_window(report.modes, sims[0].planned_duration or sims[0].duration)
