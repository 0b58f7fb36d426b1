"""Chunks of a study on a Dask distributed cluster (``--scheduler ADDRESS``).

The plan travels to the workers once (``Client.scatter``; it holds the validated
deck, never a path the workers would have to read); each worker rebuilds the
CasADi model from it the first time (``symflight.study.compute.context``, cached
per worker process) and returns the chunk's columns.  The client writes the chunk
files, so the workers need no shared file system.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..errors import StudyError
from .schema import Plan

__all__ = ["run_on_dask"]


def _chunk(plan: Plan, k: int) -> tuple[int, dict[str, np.ndarray]]:
    from .compute import compute_points, context

    start, stop = plan.chunk_range(k)
    return k, compute_points(context(plan), start, stop)


def run_on_dask(
    address: str, plan: Plan, todo: list[int], done: Callable[[int, dict[str, np.ndarray]], None]
) -> list[str]:
    """Run chunks ``todo`` on the scheduler at ``address``; ``done(k, columns)`` as they finish.

    Returns the errors of chunks that failed (the others are kept).
    """
    try:
        from distributed import Client, as_completed
    except ImportError:  # pragma: no cover - depends on the environment
        raise StudyError("--scheduler", "", "needs dask: pip install 'symflight[study]'") from None
    from .runner import deliver  # (the runner imports this module only when it needs it)

    try:
        client = Client(address, timeout="20s")
    except (OSError, TimeoutError) as exc:
        raise StudyError(
            "--scheduler",
            "",
            f"cannot reach the Dask scheduler at {address!r} ({type(exc).__name__}: {exc})",
        ) from None
    errors: list[str] = []
    try:
        if not todo:
            return errors
        remote_plan = client.scatter(plan, broadcast=True)
        futures = {client.submit(_chunk, remote_plan, k, pure=False): k for k in todo}
        for fut in as_completed(futures):
            deliver(futures[fut], fut, done, errors)
    finally:
        client.close()
    return errors
