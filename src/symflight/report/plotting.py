"""The report's shared figure style: sizes, colours, rcParams, a Figure with fixed margins, PNG
bytes.  matplotlib is imported lazily (only when a figure is drawn), object-oriented API only.
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Iterator, Sequence
from typing import Any

__all__ = [
    "DPI",
    "MODE_COLORS",
    "LEVEL_COLORS",
    "WORSE_COLOR",
    "LEVEL_LINES",
    "NONLINEAR_STYLE",
    "LINEAR_STYLE",
    "RC",
    "style",
    "new_figure",
    "label_inches",
    "png",
    "num",
    "no_minor_labels",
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


RC = {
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
def style() -> Iterator[None]:
    """The report's rcParams, set once however deeply figure functions nest (a copy costs)."""
    global _STYLED
    if _STYLED:
        yield
        return
    import matplotlib

    with matplotlib.rc_context(RC):
        _STYLED = True
        try:
            yield
        finally:
            _STYLED = False


def new_figure(width: float, height: float, **margins: float) -> Any:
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


def label_inches(labels: Sequence[str], fontsize: float) -> float:
    """The width in inches of the widest of ``labels`` at ``fontsize`` points, plus the
    tick and its padding: the left margin a panel of such y tick labels needs."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextToPath

    prop, measure = FontProperties(size=fontsize), TextToPath()
    widest = max(
        (measure.get_text_width_height_descent(t, prop, ismath=False)[0] for t in labels),
        default=0.0,
    )
    return widest / 72.0 + 0.25


def png(fig: Any) -> bytes:
    """The figure as PNG bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def num(x: float | None, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits (``–`` for None)."""
    return "–" if x is None else f"{x:.{digits}g}"


def no_minor_labels(ax: Any) -> None:
    """No labels on log-axis minor ticks (they cost draw time and crowd the axis)."""
    from matplotlib.ticker import NullFormatter

    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())
