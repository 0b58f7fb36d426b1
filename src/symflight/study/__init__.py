"""Batch studies over the flight envelope: a YAML file in, a table of trims, modes and Levels out.

>>> from symflight.study import load_study, run_study
>>> plan = load_study("aircraft/studies/a310_envelope.yaml")
>>> summary = run_study(plan, "out/a310_envelope")          # doctest: +SKIP

Modules: :mod:`.schema` (the file format), :mod:`.plan` (the resolved :class:`Plan`),
:mod:`.batch` (vectorised Newton trim of the model's ``TrimSpec`` with continuation
and IPOPT fallback, exact A and B), :mod:`.columns` (the table's columns, from the
model's declaration), :mod:`.compute` (one chunk: the batched modes of
:mod:`symflight.analysis.modal` and the Levels of
:func:`symflight.criteria.assess`),
:mod:`.storage` (atomic files, resume), :mod:`.runner` (processes, progress),
:mod:`.summary` (the counts and ``summary.json``), :mod:`.limits` (the sizes a study file
may ask for), :mod:`.dask_backend`, :mod:`.plots` (the plots and their checks).
"""

from typing import Any

from symflight import lazy
from symflight.study.plan import Plan
from symflight.study.schema import load_study

__all__ = ["Plan", "load_study", "run_study", "compute_points", "context"]

#: loaded on first use (:mod:`symflight.lazy`): ``import symflight.study`` stays the schema
_LAZY = {
    "run_study": "symflight.study.runner",
    "compute_points": "symflight.study.compute",
    "context": "symflight.study.compute",
}


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(name)
    return getattr(lazy.load(_LAZY[name]), name)
