"""Safe YAML loading that remembers where every key stands.

Plain Python, no CasADi.  Used by the deck and the study loaders so that every
message can name the file, the key path and the line.

What a file can make the program do is bounded before anything is built from it: its
size (:data:`MAX_FILE_BYTES`), its characters (YAML's printable set), its nesting
(:data:`MAX_DEPTH`), what its aliases expand to (:data:`MAX_ALIAS_NODES`; a "billion
laughs" file is refused, not expanded) and its integers (within the range of floats).
libyaml's parser is used when PyYAML has it (about 8 times faster), PyYAML's own
otherwise; the checks and the results are the same.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import yaml

from symflight.errors import DeckError, one_line, shown

__all__ = [
    "load_yaml",
    "parse_yaml",
    "read_text",
    "line_of",
    "suggest",
    "join_path",
    "MAX_FILE_BYTES",
    "MAX_DEPTH",
    "MAX_ALIAS_NODES",
]

#: largest file read, in bytes (a deck is about 2 kB; parsing 1 MiB takes about 2 s)
MAX_FILE_BYTES = 1 << 20
#: deepest nesting of mappings and lists (a deck needs 4)
MAX_DEPTH = 50
#: most values that aliases (``*name``) may stand for in one file, counted expanded
MAX_ALIAS_NODES = 100_000
#: largest integer magnitude taken (beyond it, no float can hold the value)
_MAX_INT = 1 << 1024


class _Located(dict):
    """A mapping that remembers the line of each of its keys (1-based)."""

    line: int
    key_lines: dict[str, int]


class _Values:
    """Construction shared by the loaders: key lines, bounded integers, one-line errors."""

    def construct_object(self, node: yaml.Node, deep: bool = False) -> Any:
        """PyYAML's, with a value it cannot build (``2001-02-30``) a :class:`DeckError`."""
        try:
            return super().construct_object(node, deep=deep)
        except DeckError:
            raise
        except (ValueError, TypeError, OverflowError) as exc:
            found = shown(node.value) if isinstance(node.value, str) else "a value"
            raise DeckError(
                self.name,
                "",
                f"expected a valid {node.tag.rsplit(':', 1)[-1]}, found {found} "
                f"({one_line(str(exc), 80)})",
                node.start_mark.line + 1,
            ) from None


def _construct_mapping(loader: Any, node: yaml.MappingNode) -> _Located:
    loader.flatten_mapping(node)
    result = _Located()
    result.line = node.start_mark.line + 1
    result.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, str | int | float | bool) or key is None:
            raise DeckError(
                loader.name,
                "",
                f"expected a plain key, found {shown(key)}",
                key_node.start_mark.line + 1,
            )
        key = str(key)
        if key in result:
            loader.duplicates.append((result, key, key_node.start_mark.line + 1))
            continue
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_lines[key] = key_node.start_mark.line + 1
    return result


def _construct_int(loader: Any, node: yaml.ScalarNode) -> int:
    digits = len(node.value)
    if digits > 320 and not node.value.lstrip("+-").startswith("0"):
        value = None  # decimal, more digits than any float: not converted at all
    else:
        value = yaml.constructor.SafeConstructor.construct_yaml_int(loader, node)
    if value is None or abs(value) >= _MAX_INT:
        raise DeckError(
            loader.name,
            "",
            f"expected a number within ±1.8e308, found an integer of {digits} digits",
            node.start_mark.line + 1,
        )
    return value


class _LineLoader(_Values, yaml.SafeLoader):
    """``yaml.SafeLoader`` (never builds Python objects) that records key lines."""


if getattr(yaml, "__with_libyaml__", False):

    class _FastLineLoader(_Values, yaml.CSafeLoader):
        """The same on libyaml's parser (its syntax errors are worded by :class:`_LineLoader`)."""

else:  # pragma: no cover - PyYAML built without libyaml
    _FastLineLoader = _LineLoader  # type: ignore[misc]


for _loader in {_LineLoader, _FastLineLoader}:
    _loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
    _loader.add_constructor("tag:yaml.org,2002:int", _construct_int)


def read_text(source: str, error: type[DeckError] = DeckError) -> str:
    """The text of the file ``source``: at most :data:`MAX_FILE_BYTES`, UTF-8, printable.

    Raises
    ------
    DeckError
        (or ``error``) File missing, unreadable, too large, not UTF-8 or with control
        characters.
    """
    limit = f"{MAX_FILE_BYTES // 1024} kB"
    try:
        with open(source, "rb") as stream:
            data = stream.read(MAX_FILE_BYTES + 1)  # also ends /dev/zero and endless pipes
    except FileNotFoundError:
        raise error(source, "", "file not found") from None
    except OSError as exc:
        raise error(source, "", f"cannot read file ({exc.__class__.__name__}: {exc})") from None
    if len(data) > MAX_FILE_BYTES:
        raise error(source, "", f"expected a file of at most {limit}, found a larger one")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        found = data[exc.start : exc.start + 1]
        raise error(source, "", f"expected UTF-8 text, found the byte {found!r}", line) from None
    bad = yaml.reader.Reader.NON_PRINTABLE.search(text)
    if bad is not None:
        line = text.count("\n", 0, bad.start()) + 1
        char = bad.group()
        what = "control character" if ord(char) < 0x20 or 0x7F <= ord(char) < 0xA0 else "character"
        raise error(
            source,
            "",
            f"expected printable text, found the {what} {char!r} (U+{ord(char):04X})",
            line,
        )
    return text


def _bounded(text: str, source: str, error: type[DeckError], loader: type) -> None:
    """Refuse nesting beyond :data:`MAX_DEPTH`, recursive aliases and aliases that stand for
    more than :data:`MAX_ALIAS_NODES` values, from the event stream (nothing is built)."""
    sizes: dict[str, int] = {}  # anchor -> values the node stands for, expanded
    stack: list[list[Any]] = []  # open collections: [anchor, values so far]
    expanded = 0
    for event in yaml.parse(text, Loader=loader):
        line = event.start_mark.line + 1 if event.start_mark is not None else None
        if isinstance(event, yaml.CollectionStartEvent):
            if len(stack) >= MAX_DEPTH:
                raise error(
                    source, "", f"expected at most {MAX_DEPTH} levels of nesting, found more", line
                )
            stack.append([event.anchor, 1])
            continue
        if isinstance(event, yaml.CollectionEndEvent):
            anchor, size = stack.pop()
        elif isinstance(event, yaml.ScalarEvent):
            anchor, size = event.anchor, 1
        elif isinstance(event, yaml.AliasEvent):
            anchor, size = None, sizes.get(event.anchor, 1)
            if any(event.anchor == open_[0] for open_ in stack):
                name = one_line(event.anchor, 40)
                raise error(
                    source,
                    "",
                    f"expected an alias of a finished value, found *{name} inside &{name}",
                    line,
                )
            expanded += size
            if expanded > MAX_ALIAS_NODES:
                raise error(
                    source,
                    "",
                    f"expected aliases that stand for at most {MAX_ALIAS_NODES:,} values, "
                    f"found more (*{one_line(event.anchor, 40)})",
                    line,
                )
        else:
            continue
        if anchor is not None:
            sizes[anchor] = size
        if stack:
            stack[-1][1] += size


def load_yaml(path: str | os.PathLike[str], error: type[DeckError] = DeckError) -> _Located:
    """Read a YAML file safely into plain dicts/lists/scalars, keeping key lines.

    Parameters
    ----------
    path : path-like
        The file; its name appears in messages as given.
    error : type
        The :class:`DeckError` subclass to raise.

    Raises
    ------
    DeckError
        File missing, unreadable, larger than :data:`MAX_FILE_BYTES`, not UTF-8 or with
        control characters; YAML syntax error; nesting deeper than :data:`MAX_DEPTH`;
        aliases that are recursive or stand for more than :data:`MAX_ALIAS_NODES` values; an
        integer beyond the range of floats; a tag that would build a Python object; a value
        YAML cannot build (``2001-02-30``); duplicate keys; a top level that is not a
        mapping.
    """
    source = os.fspath(path)
    return parse_yaml(read_text(source, error), source, error)


def parse_yaml(text: str, source: str, error: type[DeckError] = DeckError) -> _Located:
    """The checks and the result of :func:`load_yaml` for a text already read.

    Parameters
    ----------
    text : str
        The YAML document (as :func:`read_text` returns it).
    source : str
        The name messages give it (a file path, ``<deck>``).
    error : type
        The :class:`DeckError` subclass to raise.
    """
    try:
        data, duplicates = _parse(text, source, error, _FastLineLoader)
    except yaml.YAMLError as exc:
        raise _yaml_error(_in_words(exc, text, source, error), source, error) from None
    if duplicates:
        mapping, key, line = duplicates[0]
        path = _path_to(data, mapping) or ()
        raise error(
            source,
            join_path((*path, key)),
            f"duplicate key (first given on line {mapping.key_lines[key]})",
            line,
        )
    if not isinstance(data, dict):
        found = "an empty file" if data is None else f"{type(data).__name__} {shown(data)}"
        if isinstance(data, list):
            found = f"list {one_line(repr(data[:20]), 60)}"
        raise error(source, "", f"expected a mapping of keys at the top level, found {found}", 1)
    return data


def _parse(
    text: str, source: str, error: type[DeckError], cls: type
) -> tuple[Any, list[tuple[_Located, str, int]]]:
    """The data of ``text`` (after :func:`_bounded`) and the duplicate keys found."""
    loader = None
    try:
        _bounded(text, source, error, cls)
        loader = cls(text)
        loader.name = source
        loader.duplicates = []
        return loader.get_single_data(), loader.duplicates
    except DeckError as exc:
        raise error(exc.source, exc.key, exc.message, exc.line) from None
    except (ValueError, TypeError, OverflowError) as exc:  # pragma: no cover - safety net
        raise error(source, "", f"expected valid YAML values ({one_line(str(exc), 80)})") from None
    finally:
        if loader is not None:
            loader.dispose()


def _in_words(
    exc: yaml.YAMLError, text: str, source: str, error: type[DeckError]
) -> yaml.YAMLError:
    """PyYAML's own error for ``text`` (libyaml words syntax errors differently)."""
    if _FastLineLoader is _LineLoader:  # pragma: no cover - PyYAML without libyaml
        return exc
    try:
        _parse(text, source, error, _LineLoader)
    except yaml.YAMLError as python_exc:
        return python_exc
    return exc  # pragma: no cover - the parsers disagree


def _yaml_error(exc: yaml.YAMLError, source: str, error: type[DeckError]) -> DeckError:
    """The one-line :class:`DeckError` of a PyYAML error."""
    if isinstance(exc, yaml.constructor.ConstructorError):
        mark = exc.problem_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or "cannot construct value"
        if "could not determine a constructor" in problem:
            tag = one_line(problem.split("tag", 1)[-1].strip(), 80)
            problem = (
                f"expected plain YAML data, found the tag {tag} (refused: YAML is loaded safely)"
            )
        return error(source, "", one_line(problem, 200), line)
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        what = " ".join(filter(None, [exc.context, exc.problem]))
        return error(source, "", f"YAML syntax error: {one_line(what, 200)}", line)
    return error(source, "", f"YAML error: {one_line(str(exc), 200)}")


def line_of(tree: Mapping[str, Any], loc: tuple[str | int, ...]) -> int | None:
    """The line of the deepest key of ``loc`` present in ``tree`` (None if unknown)."""
    line = getattr(tree, "line", None)
    node: Any = tree
    for part in loc:
        if isinstance(node, _Located) and str(part) in node:
            line = node.key_lines.get(str(part), line)
            node = node[str(part)]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
            line = getattr(node, "line", line)
        else:
            break
    return line


def suggest(word: str, choices: list[str]) -> str:
    """``did you mean 'alphadot'?`` or the list of valid names."""
    import difflib  # (only for a message: not loaded by a run without errors)

    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    if close:
        return f"did you mean {close[0]!r}?"
    return "expected one of: " + ", ".join(choices)


def join_path(loc: tuple[str | int, ...]) -> str:
    """``('aero', 'Cm', 'alpha')`` -> ``aero.Cm.alpha``; list indices as ``[3]``.

    A key that is empty or holds characters that are not printable (a newline) is written
    as Python would quote it (``'a\\nb'``), so that a message stays on one line.
    """
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            text = str(part)
            if not text or not text.isprintable():
                text = repr(text)
            out += ("." if out else "") + text
    return out


def _path_to(tree: Any, target: Any, path: tuple[str | int, ...] = ()) -> tuple | None:
    if tree is target:
        return path
    items = (
        tree.items()
        if isinstance(tree, dict)
        else enumerate(tree)
        if isinstance(tree, list)
        else ()
    )
    for key, value in items:
        found = _path_to(value, target, (*path, key))
        if found is not None:
            return found
    return None
