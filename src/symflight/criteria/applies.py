"""Which registered criteria a model judges: those whose inputs it provides.

A model judges, by default, every registered criterion (:data:`~symflight.criteria.
registry.CRITERIA`, in registration order) whose inputs are all provided by its
declaration (:class:`~symflight.physics.eom.spec.ModelSpec`):

==================================  ============================================================
input source (:class:`Source`)      provided when the model declares
==================================  ============================================================
``<family>.<figure>``               the mode family, and the figure is a mode figure
                                    (:data:`~symflight.analysis.modal.FIGURES`) or one of the
                                    family's eigenvector ``ratios`` (``dutch_roll.phi_beta``)
``<output>``                        the signal of that role (:data:`~symflight.physics.eom.spec.
                                    ROLES`: ``n_alpha``), else an output of that name
``time_response:<name>.<figure>``   a :class:`~symflight.physics.eom.spec.Response` of that name
``frequency_response:…``            (no model declares frequency responses yet: never)
==================================  ============================================================

What excuses a criterion (``excused_by``) is not an input: it need not be provided.  A
model's ``ModelSpec.criteria`` is an explicit restriction, used as given (its order, and
criteria it cannot provide every input of: the report then says which is missing);
``None`` means every registered criterion that applies, so that a new criterion handed to
:func:`~symflight.criteria.registry.register` is judged by every model that provides its
inputs, with no model edited.
"""

from __future__ import annotations

from typing import Any

from symflight.analysis.modal import FIGURES
from symflight.criteria.registry import CRITERIA, Criterion, Source, get_criterion
from symflight.physics.eom.spec import ROLES, ModelSpec

__all__ = ["applies", "model_criteria", "provides"]


def provides(spec: ModelSpec, source: Source) -> bool:
    """Whether the model's declaration provides one criterion input (see the module text).

    Parameters
    ----------
    spec : ModelSpec
        The model's declaration.
    source : Source
        A parsed input (:func:`~symflight.criteria.registry.parse_source`).
    """
    if source.kind == "mode":
        family = _family(spec, source.name)
        ratios = () if family is None else tuple(r[0] for r in family.ratios)
        return family is not None and (source.figure in FIGURES or source.figure in ratios)
    if source.kind == "output":
        if source.name in ROLES:
            return spec.role(source.name) is not None
        return source.name in spec.output_names
    if source.kind == "time_response":
        return any(r.name == source.name for r in spec.responses)
    return False  # (a frequency response: none is declared by a model yet)


def applies(criterion: Criterion | str, spec: ModelSpec) -> bool:
    """Whether the model provides every input of a criterion (its ``excused_by`` aside).

    Parameters
    ----------
    criterion : Criterion or str
        The criterion or its registered name.
    spec : ModelSpec
        The model's declaration.
    """
    crit = get_criterion(criterion) if isinstance(criterion, str) else criterion
    return all(provides(spec, source) for source in crit.sources[: len(crit.inputs)])


def model_criteria(spec: ModelSpec) -> tuple[str, ...]:
    """The criteria a model judges, in order.

    Parameters
    ----------
    spec : ModelSpec
        The model's declaration.

    Returns
    -------
    tuple of str
        ``spec.criteria`` when the model restricts them (as given); else every registered
        criterion that :func:`applies` to it, in :data:`CRITERIA` order (read at call
        time, so a criterion registered later is included).

    Raises
    ------
    ValueError
        If the restriction names a criterion that is not registered.
    """
    if spec.criteria is not None:
        return tuple(get_criterion(name).name for name in spec.criteria)
    return tuple(name for name, crit in CRITERIA.items() if applies(crit, spec))


def _family(spec: ModelSpec, name: str) -> Any:
    return next((f for f in spec.mode_families if f.name == name), None)
