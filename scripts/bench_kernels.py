#!/usr/bin/env python3
"""Benchmark: each speed kernel of :mod:`symflight.analysis.kernels` beside its plain version.

Prints the best-of-7 time of each (µs a call) and what the kernel saves: the numbers the
kernels' docstrings quote.  Each pair gives the same numbers (checked here too).

Run: ``python scripts/bench_kernels.py``.
"""

from __future__ import annotations

import dataclasses
import os
import time
import timeit

import numpy as np

import symflight as sf
from symflight.analysis import kernels, modal
from symflight.analysis.modes import Mode

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def pair(kernel, plain, number: int, rounds: int = 15) -> tuple[float, float]:
    """The least CPU time of each in ``rounds`` rounds taken in turn (µs a call): the
    process's own time, so that other processes on the machine disturb it less."""
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(rounds):
        for fn, out in zip((kernel, plain), times, strict=True):
            out.append(timeit.timeit(fn, number=number, timer=time.process_time))
    return min(times[0]) / number * 1e6, min(times[1]) / number * 1e6


def row(name: str, times: tuple[float, float]) -> None:
    kernel, plain = times
    print(f"{name:<44} {kernel:9.2f} µs {plain:9.2f} µs   saves {plain - kernel:7.2f} µs")


def main() -> None:
    print(f"{'':<44} {'kernel':>12} {'plain':>12}")
    z, lo, hi = np.array([0.05, 1.6, -0.02]), np.array([-0.3, 0, -0.4]), np.array([0.4, 1, 0.4])
    assert np.array_equal(kernels.clip(z, lo, hi), np.clip(z, lo, hi))
    row(
        "clip (3 unknowns)",
        pair(lambda: kernels.clip(z, lo, hi), lambda: np.clip(z, lo, hi), 50_000),
    )
    a, (f0,) = np.array([0.1, -0.2, 0.3]), kernels.zero_d(0.0)
    row("zero_d: a > 0", pair(lambda: a > f0, lambda: a > 0.0, 50_000))

    model = sf.build_model(sf.load_deck(os.path.join(ROOT, "aircraft", "a310.yaml")))
    lin = sf.linearize(sf.trim(model, V=250, H=4000))
    constants = {
        k: v
        for k, v in vars(modal).items()
        if k.startswith("_") and isinstance(v, np.ndarray) and v.ndim == 0
    }
    scalars = {k: v.item() for k, v in constants.items()}
    before = sf.modes(lin)

    def plain() -> None:
        vars(modal).update(scalars)  # (the same constants as Python scalars)
        try:
            sf.modes(lin)
        finally:
            vars(modal).update(constants)

    e0 = np.array([-1 + 2j, -0.01 + 0.1j, -3 + 0j])
    e1, count = np.conj(e0), np.array([2, 2, 1])

    def plain_figures() -> None:
        vars(modal).update(scalars)
        try:
            modal.mode_figures(e0, e1, count)
        finally:
            vars(modal).update(constants)

    vars(modal).update(scalars)
    assert sf.modes(lin) == before
    vars(modal).update(constants)
    row(
        "zero_d: mode_figures (3 modes)",
        pair(lambda: modal.mode_figures(e0, e1, count), plain_figures, 3000),
    )
    row("zero_d: symflight.modes (the A310)", pair(lambda: sf.modes(lin), plain, 300))

    mode = before[0]
    names = tuple(f.name for f in dataclasses.fields(Mode))
    values = tuple(getattr(mode, n) for n in names)
    assert kernels.frozen(Mode, names, values) == Mode(*values)
    row(
        "frozen: a Mode",
        pair(lambda: kernels.frozen(Mode, names, values), lambda: Mode(*values), 20_000),
    )


if __name__ == "__main__":
    main()
