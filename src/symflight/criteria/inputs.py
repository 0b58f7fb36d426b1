"""The criteria's inputs, gathered in one place for one point and for N points.

A criterion declares where each input comes from (:class:`~symflight.criteria.registry.Source`):
a mode figure ``"<family>.<figure>"``, a model output, or a figure of a time or
frequency response.  :func:`criterion_values` gathers them by their source text from the
figures of the labelled modes, the model outputs and (for the criteria that read them) the
responses' figures -- arrays of N for a study chunk
(:func:`symflight.analysis.modal.batch_modes` gives the figures by name), floats for one
point, where :func:`point_values` first reads the figures off the
:class:`~symflight.Mode` objects (:func:`mode_figures`): the N = 1 case.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from symflight.criteria.registry import CRITERIA, Source, get_criterion

__all__ = ["criterion_values", "mode_figures", "needed_sources", "point_values"]


def needed_sources(criteria: Iterable[str] | None = None) -> tuple[Source, ...]:
    """Every source the criteria read (their inputs, then what excuses them), once each.

    Parameters
    ----------
    criteria : iterable of str, optional
        Registered criterion names (default: every registered criterion).

    Returns
    -------
    tuple of Source
        In the criteria's order.
    """
    names = tuple(CRITERIA) if criteria is None else tuple(criteria)
    found: dict[str, Source] = {}
    for name in names:
        for source in get_criterion(name).sources:
            found.setdefault(source.text, source)
    return tuple(found.values())


def criterion_values(
    figures: Mapping[str, Any],
    outputs: Mapping[str, Any] | None = None,
    responses: Mapping[str, Any] | None = None,
    criteria: Iterable[str] | None = None,
) -> dict[str, Any]:
    """The criteria's inputs by source text, from mode figures, outputs and responses.

    Parameters
    ----------
    figures : mapping
        Mode figures by ``"<family>.<figure>"`` (``"short_period.zeta"``): floats of one
        point or arrays of N (:func:`~symflight.analysis.modal.batch_modes`).
    outputs : mapping, optional
        Model outputs by name (``{"n_alpha": ...}``), all passed on as given.
    responses : mapping, optional
        Figures of time and frequency responses by ``"<response>.<figure>"``.
    criteria : iterable of str, optional
        The criteria whose sources to gather (default: every registered criterion).

    Returns
    -------
    dict
        The outputs, then every mode or response source of the criteria that ``figures``
        or ``responses`` holds; a missing one is left out (its criteria are then not
        assessed).
    """
    values = dict(outputs or {})
    for source in needed_sources(criteria):
        held = figures if source.kind == "mode" else responses
        if source.kind != "output" and held is not None and source.key in held:
            values[source.text] = held[source.key]
    return values


def mode_figures(modes: Iterable[Any], criteria: Iterable[str] | None = None) -> dict[str, Any]:
    """The figures the criteria read off labelled modes, by ``"<family>.<figure>"``.

    Parameters
    ----------
    modes : iterable of Mode or None
        Labelled modes (anything with ``name`` and the figures, e.g. ``wn``, ``zeta``);
        None entries are skipped.
    criteria : iterable of str, optional
        As for :func:`criterion_values`.
    """
    wanted = [s for s in needed_sources(criteria) if s.kind == "mode"]
    out: dict[str, Any] = {}
    for mode in modes:
        if mode is None:
            continue
        for source in wanted:
            if source.name == mode.name:
                # a figure its family does not declare (|φ/β| without a β state): None
                out[source.key] = getattr(mode, source.figure, None)
    return out


def point_values(modes: Iterable[Any], outputs: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The sources of one point by name, from its modes and its model outputs.

    :func:`criterion_values` of the modes' figures (:func:`mode_figures`): the N = 1 case
    of what a study chunk gathers.

    Parameters
    ----------
    modes : iterable of Mode or None
        Labelled modes (anything with ``name`` and the figures, e.g. ``wn``, ``zeta``);
        None entries are skipped, so a missing mode leaves its sources out.
    outputs : mapping, optional
        Model outputs by name (``{"n_alpha": ...}``).

    Returns
    -------
    dict
        ``{"short_period.zeta": ..., "short_period.wn": ..., "n_alpha": ...}``: every
        ``"<family>.<figure>"`` source of the registered criteria that a mode provides,
        and the outputs.
    """
    return criterion_values(mode_figures(modes), outputs)
