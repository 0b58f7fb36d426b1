"""The report's figures of the modes: the pole map (with the slow modes enlarged) and the
mode-shape phasors, drawn from the report dict."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from symflight.report.content import condition_text, mode_titles
from symflight.report.plotting import MODE_COLORS, new_figure, num, style

__all__ = ["pole_map", "phasor_figure"]

#: the size of one character and one line of a label (axes fraction), for placing them
_CHAR_W, _LINE_H = 0.016, 0.065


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
            title = titles.get(m["name"], m["name"])
            text = f"{title}\nω_n {num(m['wn'])} rad/s, ζ {num(m['zeta'])}"
        else:
            roots = ", ".join(num(e[0]) for e in eigs)  # (a split pair: both real roots)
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
    with style():
        fig = new_figure(10.5, 4.6, left=0.7, right=0.25, top=0.65, wspace=0.22)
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


#: points between a phasor plot's title and its axes, clear of the 90° tick label
PHASOR_TITLE_PAD = 22.0


def phasor_figure(data: dict[str, Any], mode_name: str) -> Any:
    """Polar plot of one oscillatory mode's scaled shape (magnitude, phase)."""

    shape = next(s for s in data["mode_shapes"] if s["mode"] == mode_name)
    mode = next(m for m in data["modes"] if m["name"] == mode_name)
    color = MODE_COLORS.get(mode_name, "#333333")
    with style():
        fig = new_figure(4.4, 4.4, left=0.45, right=0.45, bottom=0.45, top=0.75)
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
