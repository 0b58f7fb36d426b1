"""The symflight exception family.

Every error a user can cause carries its fields (file, key path, line, what was
expected and what was found) and renders as one line.  All of them survive
pickling, so batch workers can send them back to the parent process.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["SymflightError", "DeckError", "StudyError", "UsageError", "TrimError"]


class SymflightError(Exception):
    """Base class of every error raised on purpose by symflight."""

    def __reduce__(self) -> tuple[Any, ...]:  # pragma: no cover - exercised via pickle tests
        return (_rebuild, (type(self), self._fields()))

    def _fields(self) -> dict[str, Any]:
        return {"message": str(self)}


def _rebuild(cls: type[SymflightError], fields: dict[str, Any]) -> SymflightError:
    return cls(**fields)


class DeckError(ValueError, SymflightError):
    """A bad input file (deck or study) or a bad override of one of its keys.

    Parameters
    ----------
    source : str
        Where the value came from: the file path as given, or ``--set``/``-c``.
    key : str
        Dotted key path inside the file (``aero.Cm.alpha``); empty for the whole file.
    message : str
        What was expected and what was found.
    line : int, optional
        1-based line in ``source`` where YAML places the key.

    Examples
    --------
    >>> str(DeckError("aircraft/a310.yaml", "aero.Cm.alpha", "expected a number, found 'abc'", 12))
    "aircraft/a310.yaml:12 aero.Cm.alpha: expected a number, found 'abc'"
    """

    def __init__(self, source: str, key: str, message: str, line: int | None = None) -> None:
        self.source = source
        self.key = key
        self.message = message
        self.line = line
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = self.source if self.line is None else f"{self.source}:{self.line}"
        return f"{where} {self.key}: {self.message}" if self.key else f"{where}: {self.message}"

    def _fields(self) -> dict[str, Any]:
        return {"source": self.source, "key": self.key, "message": self.message, "line": self.line}


class StudyError(DeckError):
    """A bad study file (same fields and format as :class:`DeckError`)."""


class UsageError(ValueError, SymflightError):
    """A malformed command-line argument or API argument.

    Parameters
    ----------
    option : str
        The option as the user wrote it (``-c H=13000 furlong``, ``--states``).
    message : str
        What was expected and what was found.
    """

    def __init__(self, option: str, message: str) -> None:
        self.option = option
        self.message = message
        super().__init__(self.__str__())

    def __str__(self) -> str:
        return f"{self.option}: {self.message}"

    def _fields(self) -> dict[str, Any]:
        return {"option": self.option, "message": self.message}


class TrimError(SymflightError):
    """No equilibrium exists (or none was found) at the requested flight condition.

    Parameters
    ----------
    condition : Mapping[str, float]
        The flight condition in SI units and radians (``V``, ``H``, ``gamma``).
    reason : str
        One line saying why, e.g. ``needs throttle 1.84 (max 1)``.
    status : str
        The solver's return status.
    needs : Mapping[str, float], optional
        The values an unconstrained trim would need (SI, radians), when one exists.
    """

    def __init__(
        self,
        condition: Mapping[str, float],
        reason: str,
        status: str = "",
        needs: Mapping[str, float] | None = None,
    ) -> None:
        self.condition = dict(condition)
        self.reason = reason
        self.status = status
        self.needs = dict(needs or {})
        super().__init__(self.__str__())

    def __str__(self) -> str:
        return f"no trim at {format_condition(self.condition)}: {self.reason}"

    def _fields(self) -> dict[str, Any]:
        return {
            "condition": self.condition,
            "reason": self.reason,
            "status": self.status,
            "needs": self.needs,
        }


def format_condition(condition: Mapping[str, float]) -> str:
    """Render a flight condition for messages: ``V=60 m/s, H=0 m, gamma=3 deg``."""
    import math

    parts = []
    for name, value in condition.items():
        if name == "gamma":
            if value != 0.0:
                parts.append(f"gamma={math.degrees(value):.4g} deg")
        elif name == "V":
            parts.append(f"V={value:.4g} m/s")
        elif name == "H":
            parts.append(f"H={value:.6g} m")
        else:
            parts.append(f"{name}={value:.6g}")
    return ", ".join(parts)
