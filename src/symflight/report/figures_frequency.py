"""Frequency-domain figures: a Bode plot of one input's responses (magnitude and phase
against log ω, one line per output) and a Nichols chart of loops (open-loop gain against
phase, the critical point and the margins marked), on the style of :mod:`.plotting`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from symflight.report.plotting import new_figure, no_minor_labels, style

__all__ = ["bode_figure", "nichols_figure", "LINE_COLORS"]

#: one colour per line, in order
LINE_COLORS = ("#1f5fa8", "#c0392b", "#2e8b3a", "#8e44ad", "#e67e22", "#16a085", "#7f7f7f")


def bode_figure(response: Any, title: str, margins: Any | None = None) -> Any:
    """Magnitude (dB) and unwrapped phase (deg) of a
    :class:`~symflight.analysis.frequency.FrequencyResponse` against ω (log scale); with
    ``margins`` (a loop's :class:`~symflight.analysis.margins.Margins`) every crossing
    drawn as a vertical line, the reported ones solid and labelled (:func:`_mark_bode`)."""
    with style():
        fig = new_figure(7.5, 6.0, left=0.85, top=0.5, hspace=0.12)
        mag_ax, phase_ax = fig.subplots(2, 1, sharex=True)
        for k, name in enumerate(response.outputs):
            color = LINE_COLORS[k % len(LINE_COLORS)]
            unit = f"{response.output_units[k]}/{response.input_unit}"
            label = f"{name}/{response.input} [{unit}]"
            mag_ax.plot(response.omega, response.magnitude_db[k], color=color, lw=1.6, label=label)
            phase_ax.plot(response.omega, response.phase_deg[k], color=color, lw=1.6)
        mag_ax.set_xscale("log")
        mag_ax.set_ylabel("magnitude [dB]")
        phase_ax.set_ylabel("phase [deg]")
        phase_ax.set_xlabel("frequency ω [rad/s]")
        _phase_ticks(phase_ax, response.phase_deg)
        phase_ax.set_xlim(response.omega[0], response.omega[-1])
        for ax in (mag_ax, phase_ax):
            no_minor_labels(ax)
        if margins is not None:
            _mark_bode(mag_ax, phase_ax, response, margins)
        mag_ax.legend(loc="best", frameon=False)
        fig.suptitle(title, fontsize=11, x=0.01, y=0.995, ha="left", va="top")
    return fig


def _mark_bode(mag_ax: Any, phase_ax: Any, response: Any, m: Any) -> None:
    """0 dB and the −180° + k·360° lines; each gain crossover (red) and phase crossover
    (green) as a dotted vertical line, the reported one solid with its margin."""
    mag_ax.axhline(0.0, color="#888888", lw=0.8)
    phases = response.phase_deg[np.isfinite(response.phase_deg)]
    for turn in _critical_phases([("", phases, phases)]):
        phase_ax.axhline(turn, color="#888888", lw=0.8)
    marks = (
        (m.gain_crossovers, m.gain_crossover, "#c0392b", f"PM {m.phase_margin:.3g}°"),
        (m.phase_crossovers, m.phase_crossover, "#2e8b3a", f"GM {m.gain_margin_db:.3g} dB"),
    )
    for crossings, reported, color, text in marks:
        for w in crossings:
            main = w == reported
            for ax in (mag_ax, phase_ax):
                ax.axvline(w, color=color, lw=1.2 if main else 0.8, ls="-" if main else ":")
            if main:
                phase_ax.annotate(text, (w, 0.0), xycoords=("data", "axes fraction"),
                                  xytext=(3, 4), textcoords="offset points", color=color,
                                  fontsize=8.5)  # fmt: skip


def _phase_ticks(ax: Any, phase: np.ndarray) -> None:
    """Ticks at multiples of 45° or 90° (the crossings readers look for)."""
    from matplotlib.ticker import MultipleLocator

    finite = phase[np.isfinite(phase)]
    span = float(finite.max() - finite.min()) if finite.size else 0.0
    ax.yaxis.set_major_locator(MultipleLocator(45 if span <= 360 else 90 if span <= 900 else 180))


def nichols_figure(
    loops: Sequence[tuple[str, np.ndarray, np.ndarray]],
    title: str,
    margins: Sequence[Any | None] = (),
) -> Any:
    """Open-loop gain (dB) against phase (deg) of each ``(label, phase_deg, magnitude_db)``
    loop, the critical point (−180°, 0 dB) marked; with ``margins`` (one
    :class:`~symflight.analysis.margins.Margins` or None per loop) the gain margin drawn
    as a vertical bar at −180° and the phase margin as a horizontal bar at 0 dB."""
    with style():
        fig = new_figure(7.0, 5.6, left=0.85, top=0.6)
        ax = fig.subplots()
        for k, (label, phase, magnitude) in enumerate(loops):
            color = LINE_COLORS[k % len(LINE_COLORS)]
            ax.plot(phase, magnitude, color=color, lw=1.6, label=label)
            m = margins[k] if k < len(margins) else None
            if m is not None:
                _mark_margins(ax, m, color, phase, magnitude)
        ax.axhline(0.0, color="#888888", lw=0.8)
        for turn in _critical_phases(loops):
            ax.axvline(turn, color="#bbbbbb", lw=0.8, ls=":")
            ax.plot([turn], [0.0], marker="+", color="#a01c1c", ms=12, mew=2)
        ax.set_xlabel("open-loop phase [deg]")
        ax.set_ylabel("open-loop gain [dB]")
        ax.legend(loc="best", frameon=False)
        fig.suptitle(title, fontsize=11, x=0.01, y=0.995, ha="left", va="top")
    return fig


def _critical_phases(loops: Sequence[tuple[str, np.ndarray, np.ndarray]]) -> list[float]:
    """−180° + k·360° within the phases drawn (−180° when none is)."""
    phases = np.concatenate([np.asarray(p, dtype=float) for _, p, _ in loops] or [np.zeros(0)])
    phases = phases[np.isfinite(phases)]
    if not phases.size:
        return [-180.0]
    low, high = math.ceil((phases.min() + 180) / 360), math.floor((phases.max() + 180) / 360)
    return [360.0 * k - 180.0 for k in range(low, high + 1)] or [-180.0]


def _mark_margins(ax: Any, m: Any, color: str, phase: Any = None, magnitude: Any = None) -> None:
    """The gain margin (a bar at −180° from the curve to 0 dB) and the phase margin (a bar
    at 0 dB from −180° to the curve), each labelled; with the curve (``phase``,
    ``magnitude``) at the critical phase −180° + k·360° where the curve makes that margin
    (an unwrapped phase may cross 0 dB far from −180°)."""
    gm_at, pm_at = _critical_at(m, phase, magnitude)
    for turn in {gm_at, pm_at} - {-180.0}:  # (a critical point beyond the curve's phases)
        ax.plot([turn], [0.0], marker="+", color="#a01c1c", ms=12, mew=2)
    if math.isfinite(m.gain_margin) and m.gain_margin > 0:
        gm_db = 20 * math.log10(m.gain_margin)
        ax.plot([gm_at, gm_at], [-gm_db, 0], color=color, lw=3, alpha=0.6)
        ax.annotate(f"GM {gm_db:.3g} dB", (gm_at, -gm_db / 2), xytext=(6, 0),
                    textcoords="offset points", color=color, fontsize=8.5, va="center")  # fmt: skip
    if math.isfinite(m.phase_margin):
        ax.plot([pm_at, pm_at + m.phase_margin], [0, 0], color=color, lw=3, alpha=0.6)
        ax.annotate(f"PM {m.phase_margin:.3g}°", (pm_at + m.phase_margin / 2, 0), xytext=(0, 6),
                    textcoords="offset points", color=color, fontsize=8.5, ha="center")  # fmt: skip


def _critical_at(m: Any, phase: Any, magnitude: Any) -> tuple[float, float]:
    """The critical phases (−180° + k·360°) of the gain and the phase margins' bars: where
    the curve crosses that phase at the gain margin's gain, and where it crosses 0 dB at
    the phase margin's phase (−180° without the curve)."""
    if phase is None or magnitude is None:
        return -180.0, -180.0
    p, g = np.asarray(phase, dtype=float), np.asarray(magnitude, dtype=float)
    gm_at = pm_at = -180.0
    if math.isfinite(m.phase_margin):
        k = np.flatnonzero(np.diff(np.sign(g)) != 0)
        if k.size:
            t = g[k] / (g[k] - g[k + 1])
            at = p[k] + t * (p[k + 1] - p[k])
            target = -180.0 + m.phase_margin
            best = at[np.argmin(np.abs((at - target + 180) % 360 - 180))]
            pm_at = 360.0 * round((best - m.phase_margin + 180.0) / 360.0) - 180.0
    if math.isfinite(m.gain_margin) and m.gain_margin > 0:
        turns = (p + 180.0) / 360.0
        k = np.flatnonzero(np.floor(turns[:-1]) != np.floor(turns[1:]))
        if k.size:
            c = 360.0 * np.maximum(np.floor(turns[k]), np.floor(turns[k + 1])) - 180.0
            t = (c - p[k]) / (p[k + 1] - p[k])
            at = g[k] + t * (g[k + 1] - g[k])
            gm_at = float(c[np.argmin(np.abs(at + 20 * math.log10(m.gain_margin)))])
    return gm_at, pm_at
