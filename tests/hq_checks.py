"""Shared checks of the handling-qualities criteria's tests: central differences of a
criterion's ``compute`` along directions of the stack's matrices."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np


def central_differences(
    compute: Callable[..., Mapping[str, np.ndarray]],
    stack: Any,
    dirs: tuple[np.ndarray, ...],
    options: Mapping[str, Any],
    h: float = 1e-6,
) -> dict[str, np.ndarray]:
    """{quantity: (N, k)} (f(M + h D_k) − f(M − h D_k))/(2h) of ``compute(stack, options)``
    along each of the k directions ``dirs`` = (dA, dB, dC, dD) (each (…, k))."""
    mats = (stack.A, stack.B, stack.C, stack.D)
    columns: dict[str, list[np.ndarray]] = {}
    for k in range(dirs[0].shape[-1]):
        moved = [
            compute(dataclasses.replace(stack, **{n: M + s * h * D[..., k]
                    for n, M, D in zip("ABCD", mats, dirs, strict=True)}), options)
            for s in (1.0, -1.0)
        ]  # fmt: skip
        for name in moved[0]:
            fd = (np.asarray(moved[0][name], float) - np.asarray(moved[1][name], float)) / (2 * h)
            columns.setdefault(name, []).append(fd)
    return {name: np.stack(cols, axis=-1) for name, cols in columns.items()}
