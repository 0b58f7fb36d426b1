"""The symflight exception family.

Every error a user can cause carries its fields (file, key path, line, what was
expected and what was found) and renders as one line.  All of them survive
pickling, so batch workers can send them back to the parent process.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

#: set (to "1") while a ``--verbose`` command runs: CVODES then prints its own warnings
#: (``cli.quiet`` sets it, ``symflight.analysis.simulate`` reads it)
VERBOSE_ENV = "SYMFLIGHT_VERBOSE"

__all__ = [
    "SymflightError",
    "VERBOSE_ENV",
    "DeckError",
    "StudyError",
    "UsageError",
    "TrimError",
    "shown",
    "one_line",
    "ECHO_LIMIT",
]

#: longest echo of a value found in a file or on the command line, in characters
ECHO_LIMIT = 60
#: longest key path and message of an error line (a safety net: messages echo values
#: through :func:`shown`, which keeps them far shorter)
_KEY_LIMIT = 120
_MESSAGE_LIMIT = 600


def one_line(text: str, limit: int | None = None) -> str:
    r"""``text`` with every non-printable character escaped (``\n``, ``\x01``), so that it
    stays on one line, and cut to ``limit`` characters (``…`` marks the cut).

    Examples
    --------
    >>> one_line("a\nb")
    'a\\nb'
    >>> one_line("abcdef", 4)
    'abc…'
    """
    text = str(text)
    if limit is not None and len(text) > 4 * limit:
        text = text[: 4 * limit]  # before escaping: a huge text is never copied whole
    if not text.isprintable():
        text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    if limit is not None and len(text) > limit:
        text = text[: limit - 1] + "…"
    return text


def shown(value: Any, limit: int = ECHO_LIMIT) -> str:
    """A value as messages echo it: one line, at most about ``limit`` characters.

    Strings are quoted (``'abc'``, control characters escaped), mappings and lists are
    named (``a mapping``, ``a list``), numbers written as Python writes them; what is
    longer than ``limit`` is cut (``'aaaa…' (10000 characters)``).

    Examples
    --------
    >>> shown("abc")
    "'abc'"
    >>> shown("x" * 100, 10)
    "'xxxxxxx…' (100 characters)"
    >>> shown({"a": 1})
    'a mapping'
    """
    if isinstance(value, str):
        head = repr(value[:limit])
        if len(value) <= limit and len(head) <= limit + 2:
            return head
        quote = head[0]
        return f"{quote}{head[1:-1][: limit - 3]}…{quote} ({len(value)} characters)"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list | tuple):
        return "a list"
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int) and value.bit_length() > 160:
        return f"an integer of {len(str(value)) if value.bit_length() < 14000 else 'many'} digits"
    if isinstance(value, int | float):
        return repr(value)
    if type(value).__module__ == "numpy":
        return one_line(str(value), limit)
    return one_line(f"{type(value).__name__} {value!r}", limit)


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
        source = one_line(self.source, _KEY_LIMIT)
        where = source if self.line is None else f"{source}:{self.line}"
        key, message = one_line(self.key, _KEY_LIMIT), one_line(self.message, _MESSAGE_LIMIT)
        return f"{where} {key}: {message}" if key else f"{where}: {message}"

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
        return f"{one_line(self.option, _KEY_LIMIT)}: {one_line(self.message, _MESSAGE_LIMIT)}"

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
    units : Mapping[str, str], optional
        The units people read the condition's other names in (held controls: ``deg``,
        ``%``), for the message.
    """

    def __init__(
        self,
        condition: Mapping[str, float],
        reason: str,
        status: str = "",
        needs: Mapping[str, float] | None = None,
        units: Mapping[str, str] | None = None,
    ) -> None:
        self.condition = dict(condition)
        self.reason = reason
        self.status = status
        self.needs = dict(needs or {})
        self.units = dict(units or {})
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = format_condition(self.condition, self.units)
        return f"no trim at {where}: {one_line(self.reason)}"

    def _fields(self) -> dict[str, Any]:
        return {
            "condition": self.condition,
            "reason": self.reason,
            "status": self.status,
            "needs": self.needs,
            "units": self.units,
        }


def format_condition(condition: Mapping[str, float], units: Mapping[str, str] | None = None) -> str:
    """Render a flight condition for messages: ``V=60 m/s, H=0 m, gamma=3 deg``.

    ``units`` gives the unit people read other names in (a deck's held controls:
    ``flap`` in ``deg``, a fraction in ``%``; :meth:`ModelSpec.units`); SI otherwise."""
    parts = []
    units = units or {}
    for name, value in condition.items():
        if name == "gamma":
            if value != 0.0:
                parts.append(f"gamma={math.degrees(value):.4g} deg")
        elif name in _ANGLES:
            parts.append(f"{name}={math.degrees(value):.4g} deg")
        elif name in _RATES:
            parts.append(f"{name}={math.degrees(value):.4g} deg/s")
        elif name == "V":
            parts.append(f"V={value:.4g} m/s")
        elif name == "H":
            parts.append(f"H={value:.6g} m")
        elif units.get(name) == "deg":
            parts.append(f"{name}={math.degrees(value):.4g} deg")
        elif units.get(name) == "%":
            parts.append(f"{name}={100.0 * value:.4g} %")
        else:
            parts.append(f"{name}={value:.6g}")
    return ", ".join(parts)


#: condition names that are angles (rad, shown in degrees) and angular rates
_ANGLES = ("phi", "beta")
_RATES = ("turn_rate", "pitch_rate")
