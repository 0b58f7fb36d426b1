"""Write a deck with only some values changed: comments, order and layout kept.

Plain Python (no CasADi).  :func:`edit_deck_text` finds each changed value's scalar in
the YAML text (PyYAML's composer gives every node's span) and replaces that span only;
every other character of the file stays as it was.  A value the file does not give (a
default) is inserted into its parent mapping, in the mapping's style (a new line at its
keys' indentation, or ``, key: value`` in a flow mapping ``{...}``); missing parent
mappings are created.

Values are given in SI units and radians (as :attr:`symflight.io.deck.Deck.parameters` and a
model's ``param_names`` have them) and written in the unit the file used (``-2 deg``,
``150 t``, ``-0.0076 /deg``), with the shortest digits that read back to the given
float: exactly where a float in that unit converts to it (always for SI units), else to
the nearest float the unit can give (within 1 ulp).  The result is loaded and validated
before it is returned.
"""

from __future__ import annotations

import contextlib
import json
import math
import numbers
import os
import re
import stat
import tempfile
from collections.abc import Callable, Iterator, Mapping
from decimal import Decimal
from typing import Any

import yaml

from symflight.errors import DeckError, shown
from symflight.io.deck import DECK_PATHS, Deck, check_path, load_deck_text
from symflight.io.lawspec import path_parts
from symflight.io.units import UNITS, parse_quantity, split_quantity
from symflight.io.yamlio import read_text, suggest

__all__ = ["edit_deck_text", "write_deck"]

#: what ``changes`` may give for a path: a number (SI), text or a flag
Value = float | int | str | bool

_MERGE = "tag:yaml.org,2002:merge"
_PLAIN_TEXT = re.compile(r"[A-Za-z_][A-Za-z0-9_ .+\-/^²³°%*·]*")


def edit_deck_text(text: str, changes: Mapping[str, Value], source: str = "<deck>") -> str:
    """The deck ``text`` with the values of ``changes`` replaced, every other byte kept.

    Parameters
    ----------
    text : str
        A valid deck (YAML).
    changes : mapping
        ``{dotted path: new value}``; paths as :attr:`~symflight.io.deck.Deck.parameters` and
        :data:`~symflight.io.deck.DECK_PATHS` name them (``mass.m``, ``aero.Cm.q``,
        ``aero.Cm.tables.base.scale``, ``aero.Cm.tables.base.data[7]``); numbers in SI
        units and radians, text (``flying_qualities.class: II-L``) or true/false.  A value
        equal to the deck's leaves the text untouched.
    source : str
        The deck's name in messages.

    Returns
    -------
    str
        The new text; it loads as the original deck with exactly these values changed
        (numbers read back exactly, or within 1 ulp where the file's unit cannot give the
        float exactly).

    Raises
    ------
    DeckError
        The text is not a valid deck; a path is not a deck value (``unknown key; did you
        mean 'alpha'?``); a value is not finite or not of a written kind; the value sits
        behind a YAML alias, anchor, tag or merge key; the changed deck is not valid (the
        schema's message, e.g. ``expected a positive mass, found '-1 kg'``).
    """
    deck = load_deck_text(text, source)
    out = text
    for path, value in changes.items():
        parts, data_unit = _target(deck, path, value, source)
        if not _same(deck, path, value):
            out = _edit(out, parts, value, data_unit, path, source)
    if out != text:
        _verify(deck, load_deck_text(out, source), changes, source)
    return out


def write_deck(
    deck_path: str | os.PathLike[str],
    changes: Mapping[str, Value],
    out_path: str | os.PathLike[str],
) -> None:
    """Write the deck file ``deck_path`` with ``changes`` applied to ``out_path``.

    See :func:`edit_deck_text`.  The file is written atomically (a temporary file beside
    it, then renamed over it): a reader never sees half a deck, and a failure leaves
    ``out_path`` as it was.  ``out_path`` may be ``deck_path`` itself (the deck is then
    edited in place); it keeps its permissions, a new file gets the input deck's.

    Raises
    ------
    DeckError
        As :func:`edit_deck_text`; the input cannot be read, or the output written.
    """
    source = os.fspath(deck_path)
    target = os.fspath(out_path)
    text = edit_deck_text(read_text(source), changes, source)
    mode = stat.S_IMODE(os.stat(target if os.path.exists(target) else source).st_mode)
    try:
        _write_atomic(target, text, mode)
    except OSError as exc:
        raise DeckError(
            target, "", f"cannot write file ({exc.__class__.__name__}: {exc})"
        ) from None


def _write_atomic(path: str, text: str, mode: int) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(
        prefix=f".{os.path.basename(path)}.", suffix=".tmp", dir=folder
    )
    try:
        with os.fdopen(fd, "wb") as stream:
            stream.write(text.encode("utf-8"))
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise


# --------------------------------------------------------------------------- what to edit
def _target(
    deck: Deck, path: str, value: Any, source: str
) -> tuple[tuple[str | int, ...], str | None]:
    """The node path of ``path`` in the file (keys, list indices) and its data unit."""
    _check_value(path, value, source)
    entry = deck.table_entry(path, source)
    if entry is not None:
        keys, table = entry
        return keys, deck.values.get(f"{table.path}.data_unit")
    current = deck.values.get(path)
    if isinstance(current, list | dict):
        what = "a list" if isinstance(current, list) else "a mapping"
        raise DeckError(source, path, f"expected a path to a single value, found {what}")
    if path not in deck.parameters and path not in DECK_PATHS:
        if ".tables." not in path:
            check_path(path, source)
        known = [p for p in deck.parameters if ".tables." in p and "[" not in p]
        hint = suggest(path, known) if known else "the deck has no tables"
        raise DeckError(source, path, f"unknown table value; {hint}")
    return path_parts(path), None  # (a control law's blocks[k]: a list index)


def _check_value(path: str, value: Any, source: str) -> None:
    if isinstance(value, bool | str):
        return
    if not isinstance(value, numbers.Real):
        raise DeckError(
            source, path, f"expected a number, text or true/false, found {shown(value)}"
        )
    if not math.isfinite(value):
        raise DeckError(source, path, f"expected a finite number, found {float(value)!r}")


def _same(deck: Deck, path: str, value: Any) -> bool:
    """Whether the deck already has ``value`` at ``path`` (nothing to write)."""
    if isinstance(value, bool | str):
        return deck.values.get(path) is not None and deck.values.get(path) == value
    current = deck.parameters.get(path)
    return current is not None and current == float(value)


def _verify(old: Deck, new: Deck, changes: Mapping[str, Any], source: str) -> None:
    """The new deck is the old one with ``changes`` (a safety net: raises if not)."""
    for path, value in changes.items():
        if isinstance(value, bool | str):
            continue
        got = new.parameters.get(path)
        if got is None or abs(got - float(value)) > math.ulp(float(value)):
            raise DeckError(source, path, f"expected to read back {value!r}, read {got!r}")
    for path, value in old.parameters.items():
        if path not in changes and new.parameters.get(path) != value:
            raise DeckError(source, path, "changed by the edit of another value")


# --------------------------------------------------------------------------- the YAML nodes
def _compose(text: str) -> tuple[yaml.MappingNode, dict[int, int]]:
    """The node tree of ``text`` and how many times each node is reached (aliases)."""
    loader = yaml.SafeLoader(text)
    try:
        root = loader.get_single_node()
    finally:
        loader.dispose()
    counts: dict[int, int] = {}
    stack = [root]
    while stack:
        node = stack.pop()
        counts[id(node)] = counts.get(id(node), 0) + 1
        if isinstance(node, yaml.MappingNode):
            stack.extend(n for pair in node.value for n in pair)
        elif isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
    return root, counts


def _locate(
    root: yaml.Node, parts: tuple[str | int, ...], counts: dict[int, int], path: str, source: str
) -> tuple[yaml.Node, tuple[str | int, ...]]:
    """The node of ``parts``, or the deepest mapping on the way and the parts it lacks."""
    node = root
    for depth, part in enumerate(parts):
        if counts.get(id(node), 1) > 1:
            raise _refused(path, source, "a YAML alias")
        if isinstance(part, int):
            node = node.value[part]
            continue
        if not isinstance(node, yaml.MappingNode):
            raise _refused(path, source, f"a value where {part!r} should be a key")
        if any(key.tag == _MERGE for key, _ in node.value):
            raise _refused(path, source, "a YAML merge key (<<)")
        found = [v for k, v in node.value if isinstance(k, yaml.ScalarNode) and k.value == part]
        if not found:
            return node, parts[depth:]
        node = found[0]
    if counts.get(id(node), 1) > 1:
        raise _refused(path, source, "a YAML alias")
    return node, ()


def _refused(path: str, source: str, what: str) -> DeckError:
    return DeckError(
        source, path, f"expected a plain value to edit, found {what} (edit it by hand)"
    )


def _edit(
    text: str, parts: tuple, value: Any, data_unit: str | None, path: str, source: str
) -> str:
    root, counts = _compose(text)
    node, missing = _locate(root, parts, counts, path, source)
    if missing:
        return _insert(text, root, node, missing, _scalar_text(value, None, "", "", True))
    span = text[node.start_mark.index : node.end_mark.index]
    # (a plain value folded over lines -- ``Ixz: 982.0\n    slug ft^2`` in a flow mapping
    # wrapped at the line width -- is one value: the new one replaces it on one line)
    folded = "\n" in span and node.style not in (None, "")
    if not isinstance(node, yaml.ScalarNode) or span[:1] in ("&", "!", "*") or folded:
        raise _refused(path, source, "a YAML anchor, tag or a value on several lines")
    if node.style in ("|", ">"):
        raise _refused(path, source, "a block scalar")
    quote = node.style if node.style in ('"', "'") else ""
    number, sep, unit = split_quantity(node.value) or (None, "", "")
    new = quote + _scalar_text(value, number, sep, unit, not quote, data_unit) + quote
    if not span:  # an empty value (``xcg:``): after its colon
        new = " " + new if text[node.start_mark.index - 1 : node.start_mark.index] == ":" else new
    return text[: node.start_mark.index] + new + text[node.end_mark.index :]


# --------------------------------------------------------------------------- the new text
def _scalar_text(
    value: Any, like: str | None, sep: str, unit: str, bare: bool, data_unit: str | None = None
) -> str:
    """``value`` as the file will hold it: a number in ``unit`` as ``like`` was written
    (``sep`` between them), or a bare number in ``data_unit`` (a table's), or text."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        plain = _PLAIN_TEXT.fullmatch(value) and yaml.safe_load(value) == value
        return value if plain else json.dumps(value, ensure_ascii=False)
    factor = parse_quantity(f"1 {data_unit}", UNITS[data_unit][0]) if data_unit else 1.0

    def to_si(number: str) -> float:
        if unit:
            return parse_quantity(f"{number}{sep}{unit}", UNITS[unit][0])
        return parse_quantity(number) * factor  # (as tables.table_data converts the data)

    number = _shortest(float(value), to_si, like, bare and not unit)
    return f"{number}{sep}{unit}"


def _shortest(si: float, to_si: Callable[[str], float], like: str | None, bare: bool) -> str:
    """The shortest number text that reads back as ``si`` (else the nearest one)."""
    best: tuple[tuple[bool, float, int], str] | None = None
    for candidate in _candidates(si / to_si("1")):
        text = _number_text(candidate, like, bare)
        got = to_si(text)
        key = (got != si, abs(got - si), len(text))
        if best is None or key < best[0]:
            best = (key, text)
    assert best is not None
    return best[1]


def _candidates(x: float) -> Iterator[float]:
    """``x``, its neighbours (a few ulps) and its roundings to 1…17 significant digits."""
    yield x
    up = down = x
    for _ in range(3):
        up, down = math.nextafter(up, math.inf), math.nextafter(down, -math.inf)
        yield up
        yield down
    for digits in range(1, 18):
        yield float(f"{x:.{digits}g}")


def _number_text(x: float, like: str | None, bare: bool) -> str:
    """Python's shortest digits of ``x`` (with an exponent where ``like`` has one)."""
    text = repr(x)
    if text.endswith(".0"):
        text = text[:-2]  # 150000.0 -> 150000
    if like is not None and "e" in like.lower() and "e" not in text and x != 0.0:
        text = format(Decimal(text).normalize(), "e").replace("e+", "e")  # 9.8e6
    if bare and "e" in text:  # what YAML reads as a float: 1.0e+06, not the text '1e6'
        mantissa, exponent = text.split("e")
        mantissa += "" if "." in mantissa else ".0"
        text = f"{mantissa}e{exponent if exponent[0] in '+-' else '+' + exponent}"
    return text


def _insert(
    text: str, root: yaml.MappingNode, mapping: yaml.MappingNode, keys: tuple, value: str
) -> str:
    """``text`` with ``keys[0]: {keys[1]: ... value}`` added to ``mapping`` in its style."""
    if mapping.flow_style:
        entry = f"{keys[0]}: " + "".join(f"{{{k}: " for k in keys[1:]) + value
        entry += "}" * (len(keys) - 1)
        if not mapping.value:
            at = mapping.end_mark.index - 1  # before the "}" of "{}"
            return text[:at] + entry + text[at:]
        at = mapping.value[-1][1].end_mark.index
        return text[:at] + ", " + entry + text[at:]
    newline = "\r\n" if "\r\n" in text else "\n"
    indent, step = mapping.value[0][0].start_mark.column, _indent_step(root)
    lines = [" " * (indent + i * step) + f"{k}:" for i, k in enumerate(keys)]
    lines[-1] += f" {value}"
    at = _line_end(text, _content_end(mapping))
    return text[:at] + newline + newline.join(lines) + text[at:]


def _indent_step(root: yaml.MappingNode) -> int:
    """How far the file indents a block mapping inside another (2 if it never does)."""
    for key, value in root.value:
        if isinstance(value, yaml.MappingNode) and not value.flow_style and value.value:
            return max(value.value[0][0].start_mark.column - key.start_mark.column, 1)
    return 2


def _content_end(node: yaml.Node) -> int:
    """Where the last value of a block collection ends (not its trailing comments)."""
    while isinstance(node, yaml.CollectionNode) and not node.flow_style and node.value:
        last = node.value[-1]
        if isinstance(last, tuple):  # a mapping's (key, value)
            key, last = last
            if isinstance(last, yaml.ScalarNode) and last.end_mark.index == last.start_mark.index:
                return key.end_mark.index  # (an empty value)
        node = last
    return node.end_mark.index


def _line_end(text: str, index: int) -> int:
    """The end of the line holding ``index`` (before its line break)."""
    if index > 0 and text[index - 1] == "\n":
        index -= 1  # a value that ends with its line (a block scalar): that line
    end = text.find("\n", index)
    if end < 0:
        return len(text)
    return end - 1 if end > 0 and text[end - 1] == "\r" else end
