"""Chunks of a study on a Dask distributed cluster (``--scheduler ADDRESS``).

The plan travels to the workers once (``Client.scatter``; it holds the validated
deck, never a path the workers would have to read); each worker rebuilds the
CasADi model from it the first time (``symflight.study.compute.context``, cached
per worker process) and returns the chunk's columns.  The client writes the chunk
files, so the workers need no shared file system.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from symflight.errors import StudyError, UsageError, shown
from symflight.study.compute import compute_points, context
from symflight.study.plan import Plan

__all__ = ["run_on_dask", "connect", "check_address", "CONNECT_TIMEOUT"]

#: seconds to wait for the scheduler before giving up (a wrong address fails this fast)
CONNECT_TIMEOUT = 5.0

_ADDRESS = re.compile(
    r"^(?:(?P<scheme>tcp|tls|ws|wss|ucx)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+)"
    r":(?P<port>[0-9]{1,5})$"
)


def check_address(address: str) -> None:
    """Refuse a scheduler address that is not ``[tcp://]host:port`` (cheap: no dask import).

    Raises
    ------
    UsageError
        ``--scheduler notaurl: expected an address such as tcp://host:8786, found 'notaurl'``.
    """
    match = _ADDRESS.match(address)
    if match is None or not 0 < int(match.group("port")) < 65536:
        raise UsageError(
            f"--scheduler {address}",
            f"expected an address such as tcp://host:8786, found {shown(address)}",
        )


def _chunk(plan: Plan, k: int) -> tuple[int, dict[str, np.ndarray]]:
    start, stop = plan.chunk_range(k)
    return k, compute_points(context(plan), start, stop)


def connect(address: str) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address``, within
    :data:`CONNECT_TIMEOUT` seconds.

    Raises
    ------
    UsageError
        A malformed address (:func:`check_address`).
    StudyError
        dask is not installed, or the scheduler does not answer in time.
    """
    check_address(address)
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - depends on the environment
        raise StudyError("--scheduler", "", "needs dask: pip install 'symflight[study]'") from None
    try:
        return Client(address, timeout=f"{CONNECT_TIMEOUT}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise StudyError(
            "--scheduler", "", f"cannot reach the Dask scheduler at {shown(address)} ({exc})"
        ) from None


#: times a study waits for a lost scheduler to come back (its chunks then run again)
RECONNECTS = 3
#: seconds to wait each time for the scheduler to answer again and for a worker to join it
RECONNECT_TIMEOUT = 60.0


def run_on_dask(
    address: str | Any,
    plan: Plan,
    todo: list[int],
    done: Callable[[int, dict[str, np.ndarray]], None],
) -> list[str]:
    """Run chunks ``todo`` on the scheduler at ``address`` (or on a client of
    :func:`connect`, which stays open); ``done(k, columns)`` as they finish.

    Returns the errors of chunks that failed (the others are kept).  A worker that dies
    costs only its chunks: the scheduler runs them again elsewhere.  A scheduler that is
    lost (and restarts at the same address) costs only the chunks not yet delivered: the
    client reconnects, waits for a worker (:data:`RECONNECT_TIMEOUT`, up to
    :data:`RECONNECTS` times) and submits them again; if it does not come back, they are
    the errors (and ``--resume`` computes them later).
    """
    client = connect(address) if isinstance(address, str) else address
    errors: list[str] = []
    try:
        remaining = list(todo)
        for attempt in range(RECONNECTS + 1):
            remaining = _round(client, plan, remaining, done, errors)
            if not remaining:
                break
            if attempt == RECONNECTS or not _back(client):
                errors += [f"chunk {k}: the Dask scheduler was lost" for k in remaining]
                break
    finally:
        if client is not address:
            client.close()
    return errors


def _round(
    client: Any,
    plan: Plan,
    todo: list[int],
    done: Callable[[int, dict[str, np.ndarray]], None],
    errors: list[str],
) -> list[int]:
    """Submit the chunks ``todo`` and deliver them as they finish; returns those lost
    with the scheduler (their futures cancelled)."""
    from distributed import as_completed

    if not todo:
        return []
    remote_plan = client.scatter(plan, broadcast=True)
    futures = {client.submit(_chunk, remote_plan, k, pure=False): k for k in todo}
    lost = []
    for fut in as_completed(futures):
        k = futures[fut]
        try:
            _, cols = fut.result()
        except Exception as exc:  # noqa: BLE001 - other chunks go on
            if fut.status == "cancelled" or _connection_lost(exc) or client.status != "running":
                lost.append(k)  # (with the scheduler gone its results cannot be fetched)
            else:
                errors.append(f"chunk {k}: {type(exc).__name__}: {exc}")
            continue
        done(k, cols)
    return sorted(lost)


def _connection_lost(exc: BaseException) -> bool:
    """Whether ``exc`` says the connection to the cluster was lost (not the chunk's fault)."""
    import asyncio
    import concurrent.futures

    from distributed.comm.core import CommClosedError

    lost = (CommClosedError, asyncio.CancelledError, concurrent.futures.CancelledError)
    return isinstance(exc, lost)


def _back(client: Any) -> bool:
    """Whether the client's scheduler answers again, with a worker, in time."""
    deadline = time.monotonic() + RECONNECT_TIMEOUT
    while client.status != "running":
        if client.status in ("closed", "closing") or time.monotonic() > deadline:
            return False
        time.sleep(0.1)
    try:
        client.wait_for_workers(1, timeout=max(0.1, deadline - time.monotonic()))
    except (TimeoutError, OSError):
        return False
    return True
