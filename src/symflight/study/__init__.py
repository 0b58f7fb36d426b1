"""Batch studies over the flight envelope: a YAML file in, a table of trims, modes and Levels out.

>>> from symflight.study import load_study, run_study
>>> plan = load_study("aircraft/studies/a310_envelope.yaml")
>>> summary = run_study(plan, "out/a310_envelope")          # doctest: +SKIP

Modules: :mod:`.schema` (the file format and the resolved :class:`Plan`),
:mod:`.batch` (vectorised Newton trim of the model's ``TrimSpec`` with continuation
and IPOPT fallback, exact A and B), :mod:`.columns` (the table's columns, from the
model's declaration), :mod:`.compute` (one chunk: the batched modes of
:mod:`symflight.analysis.modal` and the Levels of
:func:`symflight.criteria.assess`),
:mod:`.storage` (atomic files, resume), :mod:`.runner` (processes, progress, summary),
:mod:`.dask_backend`, :mod:`.plots`.
"""

from symflight.study.schema import Plan, load_study

__all__ = ["Plan", "load_study", "run_study", "compute_points", "context"]


def __getattr__(name: str):
    # keep ``import symflight.study`` light: the runner pulls in more
    if name == "run_study":
        from symflight.study.runner import run_study

        return run_study
    if name in ("compute_points", "context"):
        from symflight.study import compute

        return getattr(compute, name)
    raise AttributeError(name)
