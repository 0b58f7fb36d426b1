"""An imported deck as ordinary, readable YAML: a header, a comment on every block.

Plain Python.  Small mappings and lists are written inline (``{min: 0, max: 1}``), a
table one key a line, its 2-D and 3-D data one row a line; numbers as Python's ``repr``
(the shortest digits that read back to the same float: the XML's numbers exactly).
Text is quoted (JSON style, valid YAML) unless it reads back as the same plain text.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from typing import Any

from symflight.errors import one_line

__all__ = ["deck_text", "flow"]

_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_ .()^/*+-]*")
_QUANTITY = re.compile(r"-?[0-9][0-9.eE+-]* [A-Za-z][A-Za-z0-9^*/ ]*")
_RESERVED = {"true", "false", "yes", "no", "on", "off", "null", "~"}
#: the longest line written inline before a mapping is written one key a line
WIDTH = 96


def _scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"expected a finite number, found {value!r}")
        return repr(value)
    if value is None:
        return "null"
    text = str(value)
    if (
        (_PLAIN.fullmatch(text) or _QUANTITY.fullmatch(text))
        and text.strip() == text
        and text.lower() not in _RESERVED
    ):
        return text
    return json.dumps(text, ensure_ascii=False)


def flow(value: Any) -> str:
    """``value`` written inline (flow style)."""
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{_scalar(k)}: {flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(flow(v) for v in value) + "]"
    return _scalar(value)


def _comment(comments: Mapping[tuple, str], path: tuple) -> str:
    text = comments.get(path)
    return f"  # {one_line(text, 200)}" if text else ""


def _table_lines(key: str, table: Mapping[str, Any], indent: str, note: str) -> list[str]:
    lines = [f"{indent}{_scalar(key)}:{note}"]
    inner = indent + "  "
    for name, value in table.items():
        if name == "data" and value and isinstance(value[0], list):
            lines.append(f"{inner}data:")
            lines += _rows(value, inner + "  ")
        else:
            lines.append(f"{inner}{_scalar(name)}: {flow(value)}")
    return lines


def _rows(data: list, indent: str) -> list[str]:
    if data and isinstance(data[0], list) and data[0] and isinstance(data[0][0], list):
        lines = []
        for plane in data:
            lines.append(f"{indent}-")
            lines += _rows(plane, indent + "  ")
        return lines
    return [f"{indent}- {flow(row)}" for row in data]


def _lines(key: str, value: Any, indent: str, path: tuple, comments: Mapping) -> list[str]:
    note = _comment(comments, path)
    if isinstance(value, Mapping) and "breakpoints" in value and "data" in value:
        one = f"{indent}{_scalar(key)}: {flow(value)}"
        if len(one) <= WIDTH:
            return [one + note]
        return _table_lines(key, value, indent, note)
    if not isinstance(value, Mapping) or not value:
        return [f"{indent}{_scalar(key)}: {flow(value)}{note}"]
    one = f"{indent}{_scalar(key)}: {flow(value)}"
    nested = any(_comment(comments, (*path, k)) for k in value)
    if len(one) <= WIDTH and not nested:
        return [one + note]
    lines = [f"{indent}{_scalar(key)}:{note}"]
    for k, v in value.items():
        lines += _lines(k, v, indent + "  ", (*path, k), comments)
    return lines


def deck_text(deck: Mapping[str, Any], comments: Mapping[tuple, str], header: list[str]) -> str:
    """The YAML text of ``deck`` with ``header`` (comment lines) first and the comment of
    ``comments[path]`` on the line of each block ``path`` (a tuple of keys)."""
    lines = [f"# {line}".rstrip() for line in header]
    for key, value in deck.items():
        lines += _lines(key, value, "", (key,), comments)
    return "\n".join(lines) + "\n"
