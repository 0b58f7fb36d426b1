"""Speed kernels: the few small-array idioms that beat the plain call, each measured.

One trim, its linearization and its modes take well under a millisecond
(``scripts/bench_core.py``); at that size most of numpy's time is its per-call overhead
(Python-level wrappers, converting Python scalars), not arithmetic.  The idioms below cut
that overhead where a single point pays it, and only there; each gives the plain
version's numbers exactly.  ``scripts/bench_kernels.py`` times each beside its plain
version (the least CPU time of 15 rounds taken in turn); the savings quoted are its on the
shared 2-core development machine (Python 3.11), the plain version's time in brackets.
"""

from __future__ import annotations

from typing import Any, TypeVar

import numpy as np

__all__ = ["clip", "zero_d", "frozen"]

T = TypeVar("T")


def clip(z: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``np.clip(z, lo, hi)`` as two ufunc calls, without ``np.clip``'s Python-level wrappers.

    Saves ~1.2 µs a call (1.1 µs against 2.3 µs for 3 unknowns): the trim's start.
    """
    return np.minimum(np.maximum(z, lo), hi)


def zero_d(*values: Any, dtype: Any = None) -> tuple[np.ndarray, ...]:
    """Constants as 0-d arrays: a ufunc takes a 0-d array faster than a Python scalar (no
    conversion), with the same value and result dtype (float64, or ``dtype``: intp).

    Saves ~0.3 µs an operation (0.5 µs against 0.8 µs for ``a > 0.0``): ~8 µs of
    :func:`~symflight.analysis.modal.mode_figures`' 46 µs, 5–30 µs of :func:`symflight.modes`'
    ~420 µs on the A310 (the labelling and the figures use them throughout).
    """
    return tuple(np.array(v, dtype=dtype) for v in values)


def frozen(cls: type[T], names: tuple[str, ...], values: tuple[Any, ...]) -> T:
    """An instance of the frozen dataclass ``cls`` with fields ``names`` set to ``values``,
    without the generated ``__init__``'s ``object.__setattr__`` per field.

    Saves ~0.7 µs a :class:`~symflight.analysis.modes.Mode` (1.6 µs against 2.4 µs), 4–8 of
    them a point.  (No ``__post_init__`` runs: for dataclasses without one.)
    """
    obj = object.__new__(cls)
    obj.__dict__.update(zip(names, values, strict=True))
    return obj
