"""Safe YAML loading that remembers where every key stands.

Plain Python, no CasADi.  Used by the deck and the study loaders so that every
message can name the file, the key path and the line.
"""

from __future__ import annotations

import difflib
import os
from collections.abc import Mapping
from typing import Any

import yaml

from .errors import DeckError

__all__ = ["load_yaml", "line_of", "suggest", "join_path"]


class _Located(dict):
    """A mapping that remembers the line of each of its keys (1-based)."""

    line: int
    key_lines: dict[str, int]


class _LineLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` (never builds Python objects) that records key lines."""


def _construct_mapping(loader: _LineLoader, node: yaml.MappingNode) -> _Located:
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
                f"expected a plain key, found {key!r}",
                key_node.start_mark.line + 1,
            )
        key = str(key)
        if key in result:
            loader.duplicates.append((result, key, key_node.start_mark.line + 1))
            continue
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_lines[key] = key_node.start_mark.line + 1
    return result


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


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
        File missing or unreadable, YAML syntax error, a tag that would build a
        Python object, duplicate keys, or a top level that is not a mapping.
    """
    source = os.fspath(path)
    try:
        with open(source, encoding="utf-8") as stream:
            text = stream.read()
    except FileNotFoundError:
        raise error(source, "", "file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(source, "", f"cannot read file ({exc.__class__.__name__}: {exc})") from None
    loader = _LineLoader(text)
    loader.name = source
    loader.duplicates = []
    try:
        data = loader.get_single_data()
    except DeckError as exc:
        raise error(exc.source, exc.key, exc.message, exc.line) from None
    except yaml.constructor.ConstructorError as exc:
        mark = exc.problem_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or "cannot construct value"
        if "could not determine a constructor" in problem:
            tag = problem.split("tag", 1)[-1].strip()
            problem = (
                f"expected plain YAML data, found the tag {tag} (refused: YAML is loaded safely)"
            )
        raise error(source, "", problem, line) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        what = " ".join(filter(None, [exc.context, exc.problem]))
        raise error(source, "", f"YAML syntax error: {what}", line) from None
    except yaml.YAMLError as exc:
        raise error(source, "", f"YAML error: {exc}") from None
    finally:
        loader.dispose()
    if loader.duplicates:
        mapping, key, line = loader.duplicates[0]
        path = _path_to(data, mapping) or ()
        raise error(
            source,
            join_path((*path, key)),
            f"duplicate key (first given on line {mapping.key_lines[key]})",
            line,
        )
    if not isinstance(data, dict):
        found = "an empty file" if data is None else f"{type(data).__name__} {data!r}"
        raise error(source, "", f"expected a mapping of keys at the top level, found {found}", 1)
    return data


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
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    if close:
        return f"did you mean {close[0]!r}?"
    return "expected one of: " + ", ".join(choices)


def join_path(loc: tuple[str | int, ...]) -> str:
    """``('aero', 'Cm', 'alpha')`` -> ``aero.Cm.alpha``; list indices as ``[3]``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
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
