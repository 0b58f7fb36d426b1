"""What the libraries print while a command runs: nothing, unless ``--verbose``.

CasADi writes its evaluation warnings (``CasADi - … WARNING("… NaN detected …")``, one per
failed evaluation, hundreds for a trim at an absurd condition) through Python's
``sys.stderr``; :func:`quiet` drops those lines from ``sys.stdout`` and ``sys.stderr`` for
the duration of a command and lets everything else through as it is written (a progress
bar stays live).  CVODES' own warnings (``Internal t = … and h = … are such that
t + h = t``, ``mxstep``) are switched off in :mod:`symflight.analysis.simulate` unless
``--verbose`` sets :data:`VERBOSE_ENV`.  Python warnings become one line each
(``symflight: warning: …``); the ``RuntimeWarning`` of numpy's overflowing or invalid
arithmetic is not shown (its NaN results are what the command reports on).

Plain Python, no CasADi.
"""

from __future__ import annotations

import contextlib
import os
import sys
import warnings
from collections.abc import Iterator
from typing import Any, TextIO

from symflight.errors import VERBOSE_ENV, one_line

__all__ = ["quiet", "DROPPED_PREFIX", "VERBOSE_ENV"]


#: lines that begin with this are dropped (CasADi's logger writes every message so)
DROPPED_PREFIX = "CasADi - "


class _Filtered:
    """A text stream that writes to ``target`` every line but those starting with
    :data:`DROPPED_PREFIX`; only the start of a line that may still become one is held."""

    def __init__(self, target: TextIO) -> None:
        self._target = target
        self._held = ""  # the start of the current line, while it may be a dropped one
        self._state = "start"  # start of a line | "pass" (written through) | "drop"

    def write(self, text: str) -> int:
        if self._state == "pass" and "\n" not in text:  # the middle of a line let through
            self._target.write(text)
            return len(text)
        if self._state != "drop" and not self._held and DROPPED_PREFIX[0] not in text:
            self._target.write(text)  # no line in it can be a dropped one
            if text:
                self._state = "start" if text.endswith("\n") else "pass"
            return len(text)
        rest = text
        while rest:
            cut = rest.find("\n") + 1 or len(rest)
            self._feed(rest[:cut])
            rest = rest[cut:]
        return len(text)

    def _feed(self, piece: str) -> None:
        """One piece of text with at most one newline, at its end."""
        ends = piece.endswith("\n")
        if self._state == "pass":
            self._target.write(piece)
        elif self._state == "start":
            line = self._held + piece
            if line.startswith(DROPPED_PREFIX):
                self._held, self._state = "", "drop"
            elif DROPPED_PREFIX.startswith(line) and not ends:
                self._held = line
                return
            else:
                self._held, self._state = "", "pass"
                self._target.write(line)
        if ends:
            self._state = "start"

    def flush(self) -> None:
        self._target.flush()

    def release(self) -> None:
        """Write what is held (the command ended in the middle of a line)."""
        if self._held:
            self._target.write(self._held)
            self._held = ""
        self._target.flush()

    def __getattr__(self, name: str) -> Any:  # isatty, fileno, encoding ...
        return getattr(self._target, name)


def _one_line_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    stream = file if file is not None else sys.stderr
    try:
        stream.write(f"symflight: warning: {one_line(str(message), 300)}\n")
    except (OSError, ValueError):  # pragma: no cover - stderr closed
        pass


@contextlib.contextmanager
def quiet(enabled: bool = True) -> Iterator[None]:
    """Drop CasADi's messages from stdout and stderr and show warnings as one line each
    (``enabled``); with ``enabled`` false (``--verbose``), change nothing."""
    if not enabled:
        saved_env = os.environ.get(VERBOSE_ENV)
        os.environ[VERBOSE_ENV] = "1"  # the libraries' own messages too (CVODES' warnings)
        try:
            yield
        finally:
            if saved_env is None:
                os.environ.pop(VERBOSE_ENV, None)
            else:  # pragma: no cover - nested
                os.environ[VERBOSE_ENV] = saved_env
        return
    out, err = _Filtered(sys.stdout), _Filtered(sys.stderr)
    saved = sys.stdout, sys.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        warnings.showwarning = _one_line_warning
        sys.stdout, sys.stderr = out, err  # type: ignore[assignment]
        try:
            yield
        finally:
            if sys.stdout is out:
                sys.stdout = saved[0]
            if sys.stderr is err:
                sys.stderr = saved[1]
            out.release()
            err.release()
