"""Bounds on what a study file can make symflight do, checked before anything is drawn.

A study file is a few lines; what it asks for can be 10¹⁰ random draws or a grid axis of
10⁹ values, which the loader would allocate (80 GB) before the point limit is checked.
:func:`check_study_tree` estimates, from the loaded YAML tree alone, the points, the
values held in memory (grid axes and the samples array, 8 bytes each), the chunk size
and the number of plots, and refuses what is beyond :data:`MAX_POINTS`,
:data:`MAX_DRAWN_VALUES`, :data:`MAX_CHUNK` or :data:`MAX_PLOTS` with the usual one-line
error.  It only looks at values of the expected types; everything else is left to the
schema, which words its own errors.

Plain Python, no CasADi.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from symflight.errors import StudyError, shown
from symflight.io.units import DIMENSIONS, QuantityError, parse_quantity
from symflight.io.yamlio import join_path, line_of

__all__ = [
    "MAX_POINTS",
    "MAX_DRAWN_VALUES",
    "MAX_CHUNK",
    "MAX_PLOTS",
    "check_study_tree",
]

#: most points of one study (the same limit as the study schema's)
MAX_POINTS = 100_000_000
#: most values drawn when the study is loaded: grid axes plus samples × varied paths
#: (8 bytes each: 400 MB)
MAX_DRAWN_VALUES = 50_000_000
#: most points per chunk (a chunk's columns are in memory at once: about 1 kB a point)
MAX_CHUNK = 1_000_000
#: most plots of one study (each takes about 0.2 s)
MAX_PLOTS = 200


def _count(value: Any) -> int | None:
    """A whole number as YAML gives it (``40``, ``1e10``), else None (the schema decides)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    if isinstance(value, float) and not (math.isfinite(value) and value.is_integer()):
        return None
    return int(value)


def _span_count(span: Mapping[str, Any]) -> int | None:
    """How many values ``{from, to, num}`` or ``{from, to, step}`` stands for, if known."""
    if "num" in span:
        return _count(span["num"])
    if not all(k in span for k in ("from", "to", "step")):
        return None
    for dimension in DIMENSIONS:
        try:
            start, stop, step = (parse_quantity(span[k], dimension) for k in ("from", "to", "step"))
        except QuantityError:
            continue
        if not all(math.isfinite(v) for v in (start, stop, step)) or step == 0.0:
            return None
        return max(1, int(abs((stop - start) / step)) + 1)
    return None


def _axes(tree: Mapping[str, Any]) -> list[tuple[tuple[Any, ...], int]]:
    """``(key path, number of values)`` of every grid axis whose size is known."""
    grid = tree.get("grid")
    if not isinstance(grid, Mapping):
        return []
    out = []
    for name, value in grid.items():
        loc: tuple[Any, ...] = ("grid", name)
        if isinstance(value, list):
            out.append((loc, len(value)))
        elif isinstance(value, Mapping):
            count = _span_count(value)
            if count is not None:
                out.append((loc + (("num",) if "num" in value else ("step",)), count))
        else:
            out.append((loc, 1))
    return out


def _samples(tree: Mapping[str, Any], fail: Any) -> tuple[int, int]:
    """``(num, varied paths)`` of ``samples`` (``(1, 0)`` without); a negative seed fails."""
    samples = tree.get("samples")
    if not isinstance(samples, Mapping):
        return 1, 0
    seed = _count(samples.get("seed"))
    if seed is not None and seed < 0:
        raise fail(
            ("samples", "seed"), f"expected a whole number >= 0, found {shown(samples['seed'])}"
        )
    num = _count(samples.get("num"))
    vary = samples.get("vary")
    return (num if num is not None and num > 0 else 1), (
        len(vary) if isinstance(vary, Mapping) else 0
    )


def check_study_tree(tree: Mapping[str, Any], source: str) -> None:
    """Refuse a study whose points, drawn values, chunk or plots are beyond the limits.

    Parameters
    ----------
    tree : mapping
        The study file as :func:`symflight.io.yamlio.load_yaml` returns it.
    source : str
        The file name for messages.

    Raises
    ------
    StudyError
        ``study.yaml:4 samples.num: expected at most 100,000,000 points, found
        10,000,000,000 (grid 1 × cases 1 × samples 10,000,000,000)``.
    """

    def fail(loc: tuple[Any, ...], message: str) -> StudyError:
        return StudyError(source, join_path(loc), message, line_of(tree, loc))

    axes = _axes(tree)
    num, varied = _samples(tree, fail)
    cases = tree.get("cases")
    n_cases = len(cases) if isinstance(cases, list) and cases else 1
    n_grid = math.prod(n for _, n in axes)
    points = n_grid * n_cases * num
    if points > MAX_POINTS:
        biggest = max(
            [(n, loc) for loc, n in axes] + [(num, ("samples", "num")), (n_cases, ("cases",))]
        )[1]
        raise fail(
            biggest,
            f"expected at most {MAX_POINTS:,} points, found {points:,} (grid {n_grid:,} × "
            f"cases {n_cases:,} × samples {num:,})",
        )
    drawn = sum(n for _, n in axes) + num * varied
    if drawn > MAX_DRAWN_VALUES:
        loc = ("samples", "num") if num * varied > MAX_DRAWN_VALUES // 2 else axes[0][0]
        raise fail(
            loc,
            f"expected at most {MAX_DRAWN_VALUES:,} values drawn (grid values and samples × "
            f"varied paths, {8 * MAX_DRAWN_VALUES // 2**20} MiB), found {drawn:,}",
        )
    chunk = _count(tree.get("chunk"))
    if chunk is not None and chunk > MAX_CHUNK:
        raise fail(("chunk",), f"expected at most {MAX_CHUNK:,} points a chunk, found {chunk:,}")
    plots = tree.get("plots")
    if isinstance(plots, list) and len(plots) > MAX_PLOTS:
        raise fail(("plots",), f"expected at most {MAX_PLOTS} plots, found {len(plots)}")
