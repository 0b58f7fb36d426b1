"""JSBSim XML read safely: bounded, no DTD, no entities, ``file=`` includes spliced in.

Plain Python (no CasADi).  A file is read with :func:`symflight.io.yamlio.read_text`'s
bounds (at most :data:`~symflight.io.yamlio.MAX_FILE_BYTES`, UTF-8, printable) and parsed
by :mod:`defusedxml`'s expat parser with external entities forbidden and entity
declarations bounded: only internal entities whose values are plain text (no ``&``, no
``%``: so none expands into another, and a "billion laughs" is refused, never expanded),
at most :data:`MAX_ENTITIES` of at most :data:`MAX_ENTITY_CHARS` characters each, as
JSBSim's own ``systems/GNCUtilities.xml`` and ``Autopilot.xml`` declare
(``<!ENTITY on "1">``); parameter, external and unparsed entities are refused.  Nesting
deeper than :data:`MAX_DEPTH` elements is refused as it is met.  Every failure is a
:class:`~symflight.errors.DeckError`: one line naming the file (and the line where the
parser gives it).

:class:`Source` remembers the line of each element (:meth:`Source.line`), so that the
importer's messages can name the element of the refusal.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import defusedxml
import defusedxml.ElementTree as DET

from symflight.errors import DeckError, one_line
from symflight.io.yamlio import read_text

__all__ = [
    "MAX_DEPTH",
    "MAX_INCLUDES",
    "Aircraft",
    "Source",
    "load_aircraft",
    "parse_xml",
    "splice_includes",
]

#: deepest nesting of elements taken (a JSBSim aircraft needs about 12)
MAX_DEPTH = 60
#: most entity declarations in one file, and the longest value of one
MAX_ENTITIES = 100
MAX_ENTITY_CHARS = 200
#: most ``file=`` includes (and nested includes) spliced into one aircraft
MAX_INCLUDES = 200

#: elements whose ``file=`` names another kind of file (looked up by its own rule), not
#: an include
_NOT_INCLUDES = frozenset({"engine", "thruster", "system", "tank"})


class _Parser(DET.DefusedXMLParser):
    """defusedxml's parser, taking the flat internal entities of JSBSim's files only."""

    entities = 0

    def defused_entity_decl(
        self, name, is_parameter_entity, value, base, sysid, pubid, notation_name
    ) -> None:
        self.entities += 1
        flat = value is not None and "&" not in value and "%" not in value
        if (
            is_parameter_entity
            or not flat
            or sysid
            or pubid
            or notation_name
            or len(value) > MAX_ENTITY_CHARS
            or self.entities > MAX_ENTITIES
        ):
            raise defusedxml.EntitiesForbidden(name, value, base, sysid, pubid, notation_name)


class _LineBuilder(ET.TreeBuilder):
    """A tree builder that remembers each element's line and bounds the nesting."""

    def __init__(self, source: str, lines: dict[int, int]) -> None:
        super().__init__()
        self.source = source
        self.lines = lines
        self.depth = 0
        self.parser: DET.DefusedXMLParser | None = None

    def start(self, tag: str, attrs: dict[str, str]) -> ET.Element:
        line = self.parser.parser.CurrentLineNumber if self.parser is not None else None
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise DeckError(
                self.source,
                "",
                f"expected at most {MAX_DEPTH} levels of elements, found more",
                line,
            )
        element = super().start(tag, attrs)
        if line is not None:
            self.lines[id(element)] = line
        return element

    def end(self, tag: str) -> ET.Element:
        self.depth -= 1
        return super().end(tag)


@dataclass
class Source:
    """Where elements came from: each element's file and line (kept while it lives)."""

    files: dict[int, str] = field(default_factory=dict)
    lines: dict[int, int] = field(default_factory=dict)
    keep: list[ET.Element] = field(default_factory=list)

    def line(self, element: ET.Element) -> int | None:
        """The 1-based line of ``element`` in its file (None if unknown)."""
        return self.lines.get(id(element))

    def file(self, element: ET.Element, default: str = "") -> str:
        """The file ``element`` was read from (``default`` if unknown)."""
        return self.files.get(id(element), default)

    def where(self, element: ET.Element, default: str = "") -> str:
        """``file:line`` of ``element``."""
        line = self.line(element)
        name = self.file(element, default)
        return name if line is None else f"{name}:{line}"

    def adopt(self, root: ET.Element, path: str, lines: dict[int, int]) -> None:
        """Record the file and lines of every element under ``root``."""
        self.keep.append(root)  # (ids stay valid only while the elements live)
        for element in root.iter():
            self.files[id(element)] = path
            if id(element) in lines:
                self.lines[id(element)] = lines[id(element)]


def parse_xml(path: str, source: Source | None = None) -> ET.Element:
    """The root element of the XML file ``path``, parsed safely.

    Parameters
    ----------
    path : str
        The file; its name appears in messages as given.
    source : Source, optional
        Where to record the file and line of every element.

    Raises
    ------
    DeckError
        The file is missing, unreadable, too large, not UTF-8 text; it declares an
        entity other than a flat internal one, or refers to an external entity; elements
        nest deeper than :data:`MAX_DEPTH`; it is not well-formed XML.
    """
    text = read_text(path)
    lines: dict[int, int] = {}
    builder = _LineBuilder(path, lines)
    parser = _Parser(target=builder, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    builder.parser = parser
    try:
        parser.feed(text)
        root = parser.close()
    except DeckError:
        raise
    except defusedxml.EntitiesForbidden as exc:
        what = (
            f"the entity declaration {one_line(exc.name, 40)!r} (only up to {MAX_ENTITIES} "
            f"internal entities of plain text, at most {MAX_ENTITY_CHARS} characters, are read)"
        )
        raise DeckError(path, "", _refused(what), _line(parser)) from None
    except defusedxml.ExternalReferenceForbidden:
        raise DeckError(path, "", _refused("an external entity"), _line(parser)) from None
    except ET.ParseError as exc:
        line = exc.position[0] if exc.position else None
        message = str(exc).split(": line", 1)[0]
        raise DeckError(path, "", f"expected well-formed XML, found {message}", line) from None
    if source is not None:
        source.adopt(root, path, lines)
    return root


def _refused(what: str) -> str:
    return f"expected plain XML, found {what} (refused: XML is parsed safely)"


def _line(parser: DET.DefusedXMLParser) -> int | None:
    try:
        return parser.parser.CurrentLineNumber
    except AttributeError:  # pragma: no cover - the parser already closed
        return None


def _include_path(base: str, name: str) -> str:
    return os.path.join(base, name if name.endswith(".xml") else name + ".xml")


def splice_includes(root: ET.Element, path: str, source: Source, count: list[int]) -> None:
    """Replace each child's ``file=`` include by the children of the included file's root
    (recursively, relative to the including file's folder), as JSBSim reads them."""
    base = os.path.dirname(path)
    for child in list(root):
        name = child.get("file")
        if name and child.tag not in _NOT_INCLUDES:
            count[0] += 1
            if count[0] > MAX_INCLUDES:
                raise DeckError(
                    path,
                    "",
                    f"expected at most {MAX_INCLUDES} file= includes, found more",
                    source.line(child),
                )
            target = _include_path(base, name)
            if not os.path.isfile(target):
                raise DeckError(
                    source.where(child, path),
                    "",
                    f"<{child.tag} file={name!r}>: expected an included file, found no {target}",
                )
            sub = parse_xml(target, source)
            splice_includes(sub, target, source, count)
            child.extend(list(sub))
            for key, value in sub.attrib.items():
                child.attrib.setdefault(key, value)
        splice_includes(child, path, source, count)


@dataclass
class Aircraft:
    """An aircraft's ``<fdm_config>`` (includes spliced in) and where to find its files.

    ``name`` is its name (the folder's), ``path`` the aircraft XML file, ``folder`` its
    folder and ``root`` the JSBSim root (``aircraft/``, ``engine/``, ``systems/``) or None.
    """

    name: str
    path: str
    folder: str
    root_dir: str | None
    root: ET.Element
    source: Source

    def load_system(self, name: str) -> ET.Element:
        """The root of the system file ``name``: ``<ac>/Systems``, ``<ac>/systems``, then
        ``<root>/systems/`` (JSBSim's order)."""
        folders = [os.path.join(self.folder, "Systems"), os.path.join(self.folder, "systems")]
        if self.root_dir is not None:
            folders.append(os.path.join(self.root_dir, "systems"))
        return self._load(name, folders, "system")

    def load_engine(self, name: str) -> ET.Element:
        """The root of the engine or thruster file ``name``: ``<ac>/Engines`` (any case),
        then ``<root>/engine/``."""
        folders = [
            os.path.join(self.folder, entry)
            for entry in sorted(_listdir(self.folder))
            if entry.lower() == "engines"
        ]
        if self.root_dir is not None:
            folders.append(os.path.join(self.root_dir, "engine"))
        return self._load(name, folders, "engine")

    def _load(self, name: str, folders: list[str], kind: str) -> ET.Element:
        if not name or "/" in name or "\\" in name or name.startswith("."):
            raise DeckError(self.path, "", f"expected a {kind} file's name, found {name!r}")
        for folder in folders:
            target = _include_path(folder, name)
            if os.path.isfile(target):
                element = parse_xml(target, self.source)
                splice_includes(element, target, self.source, [0])
                return element
        looked = ", ".join(folders) or "no folder"
        raise DeckError(self.path, "", f"expected the {kind} file {name!r}, found none in {looked}")


def _listdir(folder: str) -> list[str]:
    try:
        return [e for e in os.listdir(folder) if os.path.isdir(os.path.join(folder, e))]
    except OSError:
        return []


def load_aircraft(aircraft: str, root_dir: str | None) -> Aircraft:
    """The aircraft ``aircraft``: a folder name under ``<root_dir>/aircraft/`` or the path of
    an aircraft XML file.

    Raises
    ------
    DeckError
        No such aircraft; a file that cannot be read or parsed safely; a missing include;
        a root element that is not ``<fdm_config>``.
    """
    if aircraft.endswith(".xml") or os.path.isfile(aircraft):
        path = aircraft
        name = os.path.splitext(os.path.basename(path))[0]
    else:
        if root_dir is None or "/" in aircraft or aircraft.startswith("."):
            raise DeckError(aircraft, "", "expected an aircraft XML file, found none")
        folder = os.path.join(root_dir, "aircraft", aircraft)
        path = os.path.join(folder, aircraft + ".xml")
        name = aircraft
        if not os.path.isfile(path):
            raise DeckError(
                aircraft,
                "",
                f"expected an aircraft folder of {os.path.join(root_dir, 'aircraft')} "
                f"with {aircraft}.xml, found none",
            )
    source = Source()
    root = parse_xml(path, source)
    if root.tag != "fdm_config":
        raise DeckError(
            path,
            "",
            f"expected a JSBSim aircraft (<fdm_config>), found <{one_line(root.tag, 40)}>",
            1,
        )
    splice_includes(root, path, source, [0])
    return Aircraft(name, path, os.path.dirname(path), root_dir, root, source)
