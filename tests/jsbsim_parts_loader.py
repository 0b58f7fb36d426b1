"""A small JSBSim XML loader for the tests of io/jsbsim's mass, engines and controls.

(The importer's own loader is io/jsbsim/xmlio.py; these tests must not depend on it.)
``file=`` includes of other elements are spliced in; engines, thrusters and systems are
found as JSBSim finds them: ``<ac>/Engines`` (any case) then ``<root>/engine``;
``<ac>``, ``<ac>/Systems``, ``<ac>/systems`` then ``<root>/systems`` (FGFCS::FindFullPathName:
the aircraft folder first -- the global5000's ``<autopilot file="global5000ap">`` is there).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ET = pytest.importorskip("defusedxml.ElementTree")
jsbsim = pytest.importorskip("jsbsim")

ROOT = Path(jsbsim.get_default_root_dir())

#: the aircraft the importer takes (issue 19), and the T38 (refused: normalised surfaces)
IMPORTABLE = ["737", "787-8", "A320", "A4", "B747", "F4N", "F80C", "MD11", "OV10", "T37",
              "XB-70", "f15", "f16", "f22", "global5000", "t6texan2", "SGS", "minisgs",
              "sgs126", "sgs233", "Shuttle", "mk82"]  # fmt: skip


def _xml(path: Path):
    return ET.parse(str(path), forbid_entities=False).getroot()  # trusted data


def _splice(el, base: Path) -> None:
    for ch in list(el):
        f = ch.get("file")
        if f and ch.tag not in ("engine", "thruster", "system", "autopilot", "flight_control"):
            p = base / (f if f.endswith(".xml") else f + ".xml")
            sub = _xml(p)
            _splice(sub, p.parent)
            ch.extend(list(sub))
        _splice(ch, base)


def aircraft(name: str):
    """The ``<fdm_config>`` of aircraft ``name`` with its includes spliced in."""
    path = ROOT / "aircraft" / name / f"{name}.xml"
    root = _xml(path)
    _splice(root, path.parent)
    return root


def _find(dirs: list[Path], name: str):
    for d in dirs:
        p = d / (name if name.endswith(".xml") else name + ".xml")
        if p.is_file():
            return _xml(p)
    raise FileNotFoundError(name)


def engine_loader(name: str):
    """``load_engine`` for aircraft ``name``."""
    ac = ROOT / "aircraft" / name
    dirs = [ac / d for d in os.listdir(ac) if d.lower() == "engines" and (ac / d).is_dir()]
    return lambda file: _find([*dirs, ROOT / "engine"], file)


def system_loader(name: str):
    """``load_system`` for aircraft ``name``."""
    ac = ROOT / "aircraft" / name
    return lambda file: _find([ac, ac / "Systems", ac / "systems", ROOT / "systems"], file)
