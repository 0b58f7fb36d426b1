"""PNG plots of a study's columns: ``y`` against ``x``, one line per ``series`` value.

Axes are labelled with words and units: an input in the unit the study writes it in
(``V: {from: 300 ft/s …}`` is plotted in ft/s, its series values in the legend too),
``xunit``/``yunit`` for another unit of the same kind, else SI (a deck derivative per
radian in 1/rad); points that did not trim leave gaps; other inputs that vary (a third
grid axis) give further lines of the same colour.  Levels are whole numbers on a Level
axis: several series at one Level are drawn as concentric markers (the first largest),
never moved off it.
"""

from __future__ import annotations

import os
import re
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from symflight.analysis.conditions import parse_value
from symflight.errors import StudyError, shown
from symflight.io.deckpaths import deck_leaf
from symflight.io.units import DIMENSIONS, UNITS, split_quantity
from symflight.io.yamlio import suggest
from symflight.study.columns import column_units, columns
from symflight.study.plan import Plan, PlotSpec

__all__ = [
    "make_plots",
    "plot_figure",
    "plot_file_name",
    "check_plots",
    "shown_units",
    "validate_plots",
    "written_units",
    "MAX_LEGEND",
]

_STYLES = ("-", "--", ":", "-.")
#: with more numeric series than this, a colour bar stands for the legend
MAX_LEGEND = 12


def plot_file_name(plot: PlotSpec) -> str:
    if plot.file:
        name = plot.file
    else:
        ys = plot.y if isinstance(plot.y, list) else ([plot.y] if plot.y else [])
        head = "+".join(ys) + "-vs-" + plot.x if ys else f"hist-{plot.x}"
        name = head + (f"-by-{plot.series}" if plot.series else "")
    name = re.sub(r"[^A-Za-z0-9._+-]", "_", name)
    return name if name.endswith(".png") else name + ".png"


def _parse_input(plan: Plan, name: str, value: Any) -> float:
    if name in plan.condition_names:
        return parse_value(plan.model_spec.condition(name), value, plan.deck.options)
    return float(deck_leaf(name)(value))


def _input_values(plan: Plan, name: str) -> np.ndarray | None:
    """Every value the input ``name`` takes in the study (SI), or None for a sampled one."""
    if name in plan.sample_names:
        return None
    values = [a.values for a in plan.axes if a.name == name]
    values.append(np.array([c[name] for c in plan.cases if name in c], dtype=float))
    if name in plan.condition:
        values.append(np.array([plan.condition[name]]))
    if name in plan.deck.numbers and (not plan.cases or any(name not in c for c in plan.cases)):
        if not any(a.name == name for a in plan.axes):
            values.append(np.array([plan.deck.numbers[name]]))
    return np.unique(np.concatenate(values))


def _listing(values: np.ndarray, unit: str) -> str:
    """``0, 6000, 11000 m`` (at most eight values shown)."""
    shown_values = [_fmt(float(v)) for v in values[:8]]
    more = f" … ({len(values)} values)" if len(values) > 8 else ""
    return ", ".join(shown_values) + more + ("" if unit == "-" else f" {unit}")


def check_plots(plan: Plan) -> None:
    """Refuse, before anything is computed, a plot whose ``where`` value is not a value
    of a study input: not a value of that kind, of a sampled input (random draws never
    equal it), or none of the input's values (the plot would be empty).

    Raises
    ------
    StudyError
        ``study.yaml:9 plots[1].where.H: expected one of the study's values of H (0,
        6000, 11000 m), found '5 km'``.
    """
    for i, plot in enumerate(plan.plots):
        line = plan.plot_lines[i] if i < len(plan.plot_lines) else None
        for name, value in plot.where.items():
            key = f"plots[{i}].where.{name}"
            try:
                number = _parse_input(plan, name, value)
            except (ValueError, KeyError) as exc:  # QuantityError, ConditionError
                message = getattr(exc, "message", None) or str(exc)
                raise StudyError(plan.source, key, message, line) from None
            values = _input_values(plan, name)
            if values is None:
                raise StudyError(
                    plan.source,
                    key,
                    f"expected a grid, case or condition input, found {name!r}, which is "
                    "sampled (random draws never equal a given value)",
                    line,
                )
            if not np.isclose(values, number, rtol=1e-9, atol=0).any():
                unit = plan.input_units.get(name, "-")
                raise StudyError(
                    plan.source,
                    key,
                    f"expected one of the study's values of {name} ({_listing(values, unit)}), "
                    f"found {shown(value)}",
                    line,
                )


# --------------------------------------------------------------------------- the study file
def validate_plots(plan: Plan, fail: Any) -> None:
    """Every plot of the study file names existing columns, input values and units of the
    right kind (``fail(loc, message)`` makes the study file's one-line error)."""
    units = column_units(plan)
    for i, plot in enumerate(plan.plots):
        loc = ("plots", i)
        ys = plot.y if isinstance(plot.y, list) else ([] if plot.y is None else [plot.y])
        _check_plot_columns(plot, ys, units, loc, fail)
        for name, value in plot.where.items():
            if name not in plan.input_units:
                raise fail(
                    loc + ("where", name),
                    f"expected an input column; {suggest(name, list(plan.input_units))}",
                )
            if not isinstance(value, int | float | str) or isinstance(value, bool):
                raise fail(loc + ("where", name), f"expected a value, found {value!r}")
        for key, column in (("xunit", plot.x), ("yunit", ys[0] if ys else None)):
            unit = getattr(plot, key)
            if unit is not None and column is not None:
                _check_plot_unit(unit, column, units[column], loc + (key,), fail)
    check_plots(plan)  # where-values that are no value of their input


def _check_plot_columns(
    plot: PlotSpec, ys: list[Any], units: dict[str, str], loc: tuple[Any, ...], fail: Any
) -> None:
    cols = list(units)
    if plot.kind == "hist":
        if plot.x is None:
            raise fail(
                loc + ("x",),
                "missing required key: a histogram counts the column given as x"
                + (
                    f" (found y: {shown(ys[0])}; write x: {shown(ys[0])} instead)"
                    if len(ys) == 1
                    else ""
                ),
            )
        if ys:
            raise fail(
                loc + ("y",),
                f"a histogram counts only x ({plot.x}); remove y, or plot y against x "
                "with kind: line or scatter",
            )
    elif plot.x is None:
        raise fail(loc + ("x",), "missing required key (the column of the horizontal axis)")
    elif not ys:
        raise fail(loc + ("y",), "missing required key (a column or a list of columns)")
    for j, y in enumerate(ys):
        where = loc + ("y",) + ((j,) if isinstance(plot.y, list) else ())
        if not isinstance(y, str):
            raise fail(where, f"expected a column name, found {y!r}")
        if y not in units:
            raise fail(where, f"unknown column {y!r}; {suggest(y, cols)}")
    for key in ("x", "series"):
        name = getattr(plot, key)
        if name is not None and name not in units:
            raise fail(loc + (key,), f"unknown column {name!r}; {suggest(name, cols)}")


def _check_plot_unit(unit: str, column: str, si: str, loc: tuple[Any, ...], fail: Any) -> None:
    dims = [d for d, v in DIMENSIONS.items() if v[2] == si and d != "dimensionless"]
    if unit not in UNITS or UNITS[unit][0] not in dims:
        known = [u for u, (d, _) in UNITS.items() if d in dims]
        raise fail(
            loc,
            f"expected a unit for {column} [{si}]"
            + (f" ({', '.join(known)})" if known else " (this column has no other unit)")
            + f", found {unit!r}",
        )


def written_units(
    grid: Mapping[str, Any],
    cases: Sequence[Mapping[str, Any]],
    condition: Mapping[str, Any],
    si: Mapping[str, str],
) -> dict[str, str]:
    """The unit each input's values are written in, where they all name the same one.

    ``V: {from: 300 ft/s, to: 900 ft/s}`` gives ``ft/s``; bare numbers (SI) and values
    without a unit of the input's dimension are passed over; two different units give
    none (the plots are then in SI).
    """
    found: dict[str, set[str]] = {}

    def note(name: str, value: Any) -> None:
        if isinstance(value, list):
            for v in value:
                note(name, v)
        elif isinstance(value, Mapping):
            for key in ("from", "to", "step"):
                note(name, value.get(key))
        elif isinstance(value, str) and (parts := split_quantity(value)) and parts[2]:
            found.setdefault(name, set()).add(parts[2])

    for source in (grid, condition, *cases):
        for name, value in source.items() if isinstance(source, Mapping) else ():
            note(name, value)
    out = {}
    for name, units in found.items():
        unit = next(iter(units))
        if len(units) == 1 and name in si and _same_dimension(unit, si[name]):
            out[name] = unit
    return out


def _same_dimension(unit: str, si: str) -> bool:
    """``ft/s`` is a unit of what ``m/s`` measures (not ``%`` of a number)."""
    return unit in UNITS and any(
        UNITS[unit][0] == d and v[2] == si and d not in ("dimensionless", "fraction")
        for d, v in DIMENSIONS.items()
    )


def _scale(unit: str | None, si: str) -> tuple[float, str]:
    if unit is None:
        return 1.0, si
    return 1.0 / UNITS[unit][1], unit


def shown_units(plan: Plan, plot: PlotSpec) -> dict[str, str]:
    """The unit each column of ``plot`` is drawn in, where it is not SI: the plot's
    ``xunit``/``yunit``, else the unit the study writes the input in."""
    shown_in = dict(plan.display_units)
    if plot.xunit is not None and plot.x is not None:
        shown_in[plot.x] = plot.xunit
    if plot.yunit is not None:
        shown_in.update(dict.fromkeys(_ys(plot), plot.yunit))
    return shown_in


def _in_unit(value: Any, factor: float) -> Any:
    """A series value in the unit it is shown in (names, such as case names, as they are)."""
    return value * factor if isinstance(value, float | int | np.number) else value


def _fmt(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float | np.floating) else str(v)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def make_plots(
    plan: Plan, data: dict[str, np.ndarray], units: dict[str, str], out: Path
) -> list[Path]:
    """Draw every plot of the plan from ``data`` (``{column: array}``); returns the files."""
    plt = _pyplot()
    paths = []
    for plot in plan.plots:
        fig = plot_figure(plan, plot, data, units)
        paths.append(_save(plt, fig, out / plot_file_name(plot)))
    return paths


def plot_figure(
    plan: Plan, plot: PlotSpec, data: dict[str, np.ndarray], units: dict[str, str]
) -> Any:
    """The matplotlib Figure (Agg) of one plot of ``plan`` from ``data``, not saved.

    Parameters
    ----------
    plan : Plan
    plot : PlotSpec
        One of ``plan.plots``.
    data : dict
        ``{column: array}`` of the study's rows (SI).
    units : dict
        ``{column: SI unit}`` (:func:`symflight.study.columns.column_units`).
    """
    words = {c.name: c.words or c.name for c in columns(plan)}
    varying = [
        n
        for n in [a.name for a in plan.axes] + list(plan.param_inputs)
        if n in data and len(np.unique(data[n])) > 1
    ]
    return _draw(_pyplot(), plan, plot, data, units, words, varying)


def _describe(words: dict[str, str], column: str) -> str:
    return words.get(column, column)


def _ys(plot: PlotSpec) -> list[str]:
    return plot.y if isinstance(plot.y, list) else ([plot.y] if plot.y else [])


def _draw(
    plt: Any,
    plan: Plan,
    plot: PlotSpec,
    data: dict[str, np.ndarray],
    units: dict[str, str],
    words: dict[str, str],
    varying: list[str],
) -> Any:
    """The figure of one plot: its series, axis labels, title and legend."""
    sel = np.ones(len(data["status"]), dtype=bool)
    for name, value in plot.where.items():
        sel &= np.isclose(data[name], _parse_input(plan, name, value), rtol=1e-9, atol=0)
    shown_in = shown_units(plan, plot)
    xs, xu = _scale(shown_in.get(plot.x), units[plot.x])
    fig, ax = plt.subplots(figsize=(7.5, 4.8), dpi=120)
    series_vals = [None]
    ss = 1.0
    if plot.series:
        series_vals = list(np.unique(data[plot.series][sel]))
        ss, _ = _scale(shown_in.get(plot.series), units[plot.series])
    others = [n for n in varying if n not in (plot.x, plot.series) and n not in plot.where]
    colors, scale = _palette(plt, [_in_unit(v, ss) for v in series_vals])
    ok = data["status"] == "ok"
    for si, sval in enumerate(series_vals):
        rows = sel.copy()
        if plot.series:
            rows &= data[plot.series] == sval
        s_label = (
            f"{plot.series} = {_fmt(_in_unit(sval, ss))}" if plot.series and scale is None else None
        )
        if s_label and not (rows & ok).any():
            s_label += " (no trim)"
        if plot.kind == "hist":
            vals = data[plot.x][rows & ok] * xs
            vals = vals[np.isfinite(vals)]
            ax.hist(vals, bins=30, alpha=0.6, color=colors[si], label=s_label)
            continue
        groups = _groups(data, others, rows)
        series = _Series(si, len(series_vals), colors[si], s_label, scale is None)
        _draw_series(ax, plot, data, units, shown_in, words, ok, xs, groups, series)
    _label_axes(ax, plot, units, shown_in, words, xu)
    ax.set_title(_title(plan, plot, words))
    ax.grid(True, alpha=0.35)
    if scale is None:
        _legend(ax, plot, data, (units, shown_in), words, series_vals, sel, ok)
    else:
        _colorbar(fig, ax, plot, scale, _unit_label(plot.series, units, shown_in), words)
    fig.tight_layout()
    return fig


def _palette(plt: Any, series_vals: list[Any]) -> tuple[list[Any], Any]:
    """A colour per series, and the colour scale (a ``ScalarMappable``) when there are more
    than :data:`MAX_LEGEND` numeric series (None: the legend names them)."""
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    values = np.asarray(series_vals)
    if len(series_vals) <= MAX_LEGEND or not np.issubdtype(values.dtype, np.number):
        return [cycle[i % len(cycle)] for i in range(len(series_vals))], None
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    finite = values[np.isfinite(values)]
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    scale = ScalarMappable(Normalize(lo, hi if hi > lo else lo + 1.0), plt.get_cmap("viridis"))
    return [scale.to_rgba(v) for v in values], scale


def _unit_label(column: str, units: dict[str, str], shown_in: dict[str, str]) -> str:
    """The unit ``column`` is drawn in (``ft``, ``m``, ``-``)."""
    return shown_in.get(column) or units[column]


def _colorbar(
    fig: Any, ax: Any, plot: PlotSpec, scale: Any, unit: str, words: dict[str, str]
) -> None:
    """The colour bar of a plot with many series (and a legend of its y columns, if several)."""
    label = _describe(words, plot.series) + (f" [{unit}]" if unit != "-" else "")
    fig.colorbar(scale, ax=ax, label=label)
    if ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize="small", loc="best")


class _Series(NamedTuple):
    """One series of a plot: its place among the plot's series, colour and legend label;
    ``legend`` is false when a colour bar names the series."""

    index: int
    count: int
    color: Any
    label: str | None
    legend: bool = True


def _groups(data: dict[str, np.ndarray], others: list[str], rows: np.ndarray) -> list[list[int]]:
    """The indices of ``rows`` grouped by the values of the ``others`` inputs (a line each)."""
    keys = [tuple(data[n][k] for n in others) for k in np.flatnonzero(rows)]
    groups: dict[tuple, list[int]] = {}
    for key, k in zip(keys, np.flatnonzero(rows), strict=True):
        groups.setdefault(key, []).append(k)
    return list(groups.values())


def _draw_series(
    ax: Any,
    plot: PlotSpec,
    data: dict[str, np.ndarray],
    units: dict[str, str],
    shown_in: dict[str, str],
    words: dict[str, str],
    ok: np.ndarray,
    xs: float,
    groups: list[list[int]],
    series: _Series,
) -> None:
    """The lines (or points) of one series: one per y column and group of ``groups``."""
    ys = _ys(plot)
    si, n_series, color, s_label, legend = series
    for yi, y in enumerate(ys):
        ysc, _ = _scale(shown_in.get(y), units[y])
        label = s_label
        if len(ys) > 1 and (legend or si == 0):
            label = _describe(words, y) + (f", {s_label}" if s_label else "")
        for gi, idx in enumerate(groups):
            idx = np.array(idx)
            idx = idx[np.argsort(data[plot.x][idx], kind="stable")]
            xv = data[plot.x][idx] * xs
            yv = np.where(ok[idx], data[y][idx].astype(float), np.nan) * ysc
            lab = label if gi == 0 else None
            level = units[y] == "Level"
            if plot.kind == "scatter":
                marker = "|" if level and n_series > 1 else "os^v"[yi % 4]
                style = _level_style(si, n_series, color) if level else {"s": 10, "color": color}
                ax.scatter(xv, yv, label=lab, marker=marker, **style)
            else:
                ax.plot(
                    xv,
                    yv,
                    _STYLES[yi % len(_STYLES)],
                    color=color,
                    label=lab,
                    marker="." if len(xv) < 25 else None,
                    **(_line_style(si, n_series) if level else {}),
                )


def _level_style(index: int, count: int, color: Any) -> dict[str, Any]:
    """Markers of series ``index`` of ``count`` on a Level axis: vertical bars centred on
    the exact Level, the first the tallest and drawn first, so that series at the same
    Level nest (none hidden, none moved off its Level, dense grids stay apart)."""
    if count <= 1:
        return {"s": 30, "color": color, "zorder": 3}
    height = 26.0 - index * 20.0 / (count - 1)  # 26 … 6 pt
    return {"s": height**2, "color": color, "linewidths": 2.4, "zorder": 3 + index}


def _line_style(index: int, count: int) -> dict[str, Any]:
    """A line of Levels: widths falling with the series' index (narrower ones on top)."""
    if count <= 1:
        return {}
    return {"linewidth": 1.2 + 5.0 * (1 - index / (count - 1)), "zorder": 3 + index}


def _label_axes(
    ax: Any,
    plot: PlotSpec,
    units: dict[str, str],
    shown_in: dict[str, str],
    words: dict[str, str],
    xu: str,
) -> None:
    ys = _ys(plot)
    ax.set_xlabel(f"{_describe(words, plot.x)} [{xu}]")
    if plot.kind == "hist":
        from matplotlib.ticker import MaxNLocator

        ax.set_ylabel("points")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # (counts)
        return
    _, yu = _scale(shown_in.get(ys[0]), units[ys[0]])
    if yu == "Level":
        ax.set_ylabel(_describe(words, ys[0]))
        ax.set_yticks([1, 2, 3, 4], ["Level 1", "Level 2", "Level 3", "worse"])
        ax.set_ylim(0.5, 4.5)
    else:
        ax.set_ylabel(f"{_describe(words, ys[0]).replace(' (approx.)', '')} [{yu}]")


#: the characters of a made title's line (about the figure's width at the title's size)
TITLE_WIDTH = 72


def _title(plan: Plan, plot: PlotSpec, words: dict[str, str]) -> str:
    """The plot's ``title``, or one made of the aircraft, the columns and the ``where``."""
    if plot.title is not None:
        return plot.title
    ys = _ys(plot)
    what = (
        _describe(words, ys[0])
        if len(ys) == 1
        else (" and ".join(ys) if ys else f"distribution of {_describe(words, plot.x)}")
    )
    title = f"{plan.deck.name}: {what}" + (f" vs {_describe(words, plot.x)}" if ys else "")
    if plot.where:
        title += " (" + ", ".join(f"{k} = {v}" for k, v in plot.where.items()) + ")"
    return textwrap.fill(title, TITLE_WIDTH)  # (a long deck name stays inside the figure)


def _legend(
    ax: Any,
    plot: PlotSpec,
    data: dict[str, np.ndarray],
    unit_maps: tuple[dict[str, str], dict[str, str]],
    words: dict[str, str],
    series_vals: list[Any],
    sel: np.ndarray,
    ok: np.ndarray,
) -> None:
    """The legend, if anything is labelled: one entry a series (titled with the series
    column, its values in the unit the series is shown in) when the plot has at most
    one y column."""
    handles, labels = ax.get_legend_handles_labels()
    if not labels:
        return
    legend_title = None
    if plot.series and len(_ys(plot)) <= 1:
        units, shown_in = unit_maps
        unit = _unit_label(plot.series, units, shown_in)
        ss, _ = _scale(shown_in.get(plot.series), units[plot.series])
        legend_title = _describe(words, plot.series) + (f" [{unit}]" if unit != "-" else "")
        for h, sval in zip(handles, series_vals, strict=False):
            rows = sel & (data[plot.series] == sval) & ok
            h.set_label(_fmt(_in_unit(sval, ss)) + ("" if rows.any() else " (no trim)"))
    legend = ax.legend(
        title=legend_title,
        fontsize="small",
        title_fontsize="small",
        loc="best",
        ncol=2 if len(labels) > 6 else 1,
    )
    ys = _ys(plot)
    if ys and unit_maps[0][ys[0]] == "Level" and len(series_vals) > 1:
        for handle in legend.legend_handles:  # (nested bars of several heights: one here)
            if hasattr(handle, "set_sizes"):
                handle.set_sizes([64.0])


def _save(plt: Any, fig: Any, path: Path) -> Path:
    """Write the figure to ``path`` atomically (a temporary file, then a rename)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    fig.savefig(tmp, format="png")
    plt.close(fig)
    os.replace(tmp, path)
    return path
