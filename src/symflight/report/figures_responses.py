"""The report's time-response figures: nonlinear beside linear, from the
:class:`~symflight.analysis.simulate.Simulation` objects behind its ``simulations``."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from symflight.analysis.simulate import Simulation, nice_ceil
from symflight.report.content import US_UNITS
from symflight.report.plotting import LINEAR_STYLE, NONLINEAR_STYLE, new_figure, style

__all__ = ["response_figure", "perturbation_label", "SLOW_START"]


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


def perturbation_label(sim: Simulation, spec: Any) -> str:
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

    rows = _response_states(sim, spec, states)
    end = sim.planned_duration or sim.duration
    if sim.cut is not None and sim.cut.t > 0:  # the whole run would squeeze what was computed
        end = min(end, nice_ceil(1.25 * sim.cut.t))
    two = short is not None and short < 0.8 * end
    with style():
        fig = new_figure(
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
        _response_frame(fig, axes, sim, f"{title}: {perturbation_label(sim, spec)}")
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
