"""The package's shape, kept so: no import circle, no module over 800 lines, no symflight
import inside a function except through :mod:`symflight.lazy` (and of a third-party
library only those it declares heavy), and every folder and top-level module in the table
of roles of ``symflight/__init__.py``.

The import graph is read from the source with :mod:`ast`.  An edge is every ``import`` and
``from … import`` of a symflight module that runs: at the top of a module, inside a
function, and the modules named by ``lazy.load("…")`` / ``lazy.command("…")``; imports
under ``if TYPE_CHECKING:`` are left out (they never run).  ``from symflight.a import b``
is an edge to the module ``symflight.a.b`` if that is a module, else to ``symflight.a``;
the parent packages an import initialises on the way are not edges (every module would
otherwise import ``symflight/__init__.py``).  Private names of other modules:
``tests/test_lint.py::test_no_private_imports``.
"""

from __future__ import annotations

import ast
import re
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "symflight"

#: the longest module in src/, in lines
MAX_MODULE_LINES = 800
#: the one module allowed to import symflight modules on first use
LAZY_MODULE = "symflight.lazy"


# --------------------------------------------------------------------------- reading
def _modules(package: Path) -> dict[str, Path]:
    """``{dotted name: path}`` of every module of ``package`` (a folder named symflight)."""
    out = {}
    for path in sorted(package.rglob("*.py")):
        parts = path.relative_to(package.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _type_checking(node: ast.AST) -> bool:
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def _walk(tree: ast.AST) -> Iterator[tuple[ast.AST, bool]]:
    """Every node that runs (not under ``if TYPE_CHECKING:``), with whether it is inside a
    function."""

    def visit(node: ast.AST, inside: bool) -> Iterator[tuple[ast.AST, bool]]:
        for child in ast.iter_child_nodes(node):
            if _type_checking(child):
                continue
            yield child, inside
            deeper = inside or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef)
            yield from visit(child, deeper)

    yield from visit(tree, False)


def _lazy_target(node: ast.AST) -> str | None:
    """``"symflight.x"`` of ``lazy.load("symflight.x")`` / ``lazy.command(...)``."""
    if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
        return None
    func = node.func
    if not (isinstance(func.value, ast.Name) and func.value.id == "lazy"):
        return None
    if func.attr in ("load", "command") and node.args:
        arg = node.args[0]
        if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
            return arg.value
    return None


def _dynamic_import(node: ast.AST) -> bool:
    """``importlib.import_module(…)`` or ``__import__(…)``."""
    if not isinstance(node, ast.Call):
        return False
    func = node.func
    if isinstance(func, ast.Name):
        return func.id in ("__import__", "import_module")
    return isinstance(func, ast.Attribute) and func.attr == "import_module"


def _targets(node: ast.AST, modules: dict[str, Path]) -> list[str]:
    """The symflight modules an import statement names."""
    names: list[str] = []
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
        names = [f"{node.module}.{a.name}" for a in node.names]
        names = [n if n in modules else node.module for n in names]
    return list(dict.fromkeys(n for n in names if n == "symflight" or n.startswith("symflight.")))


def _libraries(node: ast.AST) -> list[str]:
    """The third-party top-level packages an import statement names (not the standard
    library's, not symflight's)."""
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
        names = [node.module]
    else:
        return []
    tops = {n.split(".")[0] for n in names}
    return sorted(t for t in tops if t != "symflight" and t not in sys.stdlib_module_names)


class Graph:
    """The import graph of a package, and what its modules import where."""

    def __init__(self, package: Path) -> None:
        self.modules = _modules(package)
        self.edges: dict[str, set[str]] = {m: set() for m in self.modules}
        #: ``(module, line, what)`` of every symflight import inside a function, and every
        #: dynamic import, outside the lazy module
        self.in_functions: list[tuple[str, int, str]] = []
        #: ``(module, line, target)`` of every ``lazy.load``/``lazy.command``
        self.lazy: list[tuple[str, int, str]] = []
        #: ``(module, line, library)`` of every third-party import inside a function
        self.libraries: list[tuple[str, int, str]] = []
        for name, path in self.modules.items():
            tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
            for node, inside in _walk(tree):
                self._note(name, node, inside)

    def _note(self, name: str, node: ast.AST, inside: bool) -> None:
        lazy = _lazy_target(node)
        if lazy is not None:
            self.lazy.append((name, node.lineno, lazy))
            self._edge(name, lazy)
            return
        if name != LAZY_MODULE and _dynamic_import(node):
            self.in_functions.append((name, node.lineno, ast.unparse(node)))
            return
        for target in _targets(node, self.modules):
            self._edge(name, target)
            if inside and name != LAZY_MODULE:
                self.in_functions.append((name, node.lineno, target))
        if inside:
            self.libraries += [(name, node.lineno, lib) for lib in _libraries(node)]

    def _edge(self, name: str, target: str) -> None:
        while target and target not in self.modules:  # symflight.x.attr -> symflight.x
            target = target.rpartition(".")[0]
        if target and target != name:
            self.edges[name].add(target)

    def cycles(self) -> list[list[str]]:
        """The strongly connected components of more than one module (Tarjan)."""
        index: dict[str, int] = {}
        low: dict[str, int] = {}
        stack: list[str] = []
        on: set[str] = set()
        found: list[list[str]] = []

        def visit(v: str) -> None:
            index[v] = low[v] = len(index)
            stack.append(v)
            on.add(v)
            for w in sorted(self.edges[v]):
                if w not in index:
                    visit(w)
                    low[v] = min(low[v], low[w])
                elif w in on:
                    low[v] = min(low[v], index[w])
            if low[v] == index[v]:
                part = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    part.append(w)
                    if w == v:
                        break
                if len(part) > 1:
                    found.append(sorted(part))

        for v in sorted(self.modules):
            if v not in index:
                visit(v)
        return found

    def describe(self, part: list[str]) -> str:
        """One circle's files and who imports whom in it."""
        lines = []
        for m in part:
            inside = sorted(w for w in self.edges[m] if w in part)
            lines.append(f"{self.modules[m].relative_to(ROOT)} -> {', '.join(inside)}")
        return "\n    ".join(lines)


GRAPH = Graph(PACKAGE)


# --------------------------------------------------------------------------- the rules
def test_the_import_graph_has_no_circle():
    found = GRAPH.cycles()
    assert not found, "import circles:\n  " + "\n  ".join(
        f"{len(p)} modules:\n    {GRAPH.describe(p)}" for p in found
    )


def test_no_module_is_longer_than_800_lines():
    long = {
        str(path.relative_to(ROOT)): n
        for path in GRAPH.modules.values()
        if (n := len(path.read_text(encoding="utf-8").splitlines())) > MAX_MODULE_LINES
    }
    assert not long, f"modules over {MAX_MODULE_LINES} lines: {long}"


def test_no_symflight_import_inside_a_function():
    """Imports go at the top; a module loaded on first use goes through symflight.lazy,
    which says why (third-party libraries such as matplotlib may be imported late)."""
    found = [
        f"{GRAPH.modules[m].relative_to(ROOT)}:{line}: {what}"
        for m, line, what in GRAPH.in_functions
    ]
    assert not found, f"{len(found)} imports inside functions:\n  " + "\n  ".join(found)


def test_only_the_declared_heavy_libraries_are_imported_inside_functions():
    """matplotlib, pyarrow … may be imported where they are used (symflight.lazy.HEAVY
    says why each); numpy and CasADi go at the top."""
    from symflight import lazy

    found = [
        f"{GRAPH.modules[m].relative_to(ROOT)}:{line}: {lib}"
        for m, line, lib in GRAPH.libraries
        if lib not in lazy.HEAVY
    ]
    assert not found, "libraries imported inside functions, not in HEAVY:\n  " + "\n  ".join(found)


def test_every_lazy_module_is_declared_and_exists():
    from symflight import lazy

    assert set(lazy.LAZY) <= set(GRAPH.modules), set(lazy.LAZY) - set(GRAPH.modules)
    assert all(isinstance(why, str) and why for why in lazy.LAZY.values())
    undeclared = [f"{m}:{line}: {t}" for m, line, t in GRAPH.lazy if t not in lazy.LAZY]
    assert not undeclared, undeclared
    with pytest.raises(ValueError, match="not declared"):
        lazy.load("symflight.errors")  # (a lazy import says why, or is not one)
    with pytest.raises(ValueError, match="not declared"):
        lazy.command("symflight.cli.nothing")
    assert lazy.load("symflight.report.data").__name__ == "symflight.report.data"


ROLE = re.compile(r"^\* ``([\w/.]+)`` -- \S")


def _declared_roles() -> set[str]:
    import symflight

    return {m.group(1) for line in symflight.__doc__.splitlines() if (m := ROLE.match(line))}


def _present(package: Path) -> set[str]:
    """The top-level modules and every folder (package) below ``package``."""
    out = {p.name for p in package.glob("*.py") if p.name != "__init__.py"}
    out |= {
        str(p.parent.relative_to(package)) + "/"
        for p in package.rglob("__init__.py")
        if p.parent != package
    }
    return out


def test_the_folders_are_the_declared_roles():
    """A new folder or top-level module says what it is for in symflight/__init__.py."""
    declared, present = _declared_roles(), _present(PACKAGE)
    assert present - declared == set(), "not in symflight/__init__.py's table of roles"
    assert declared - present == set(), "in the table of roles, but not in the package"


# --------------------------------------------------------------------------- the checks
def test_the_checks_find_what_they_should(tmp_path):
    """A circle through a function's import, an import inside a function, a lazy load and
    an undeclared folder are found; TYPE_CHECKING imports and third-party ones are not."""
    package = tmp_path / "symflight"
    (package / "sub").mkdir(parents=True)
    files = {
        "__init__.py": "",
        "lazy.py": "import importlib\ndef load(n):\n    return importlib.import_module(n)\n",
        "a.py": "from symflight.sub import b\n",
        "sub/__init__.py": "",
        "sub/b.py": "def f():\n    from symflight import a\n    import numpy.linalg, json\n",
        "c.py": (
            "from typing import TYPE_CHECKING\nfrom symflight import lazy\n"
            "if TYPE_CHECKING:\n    from symflight import a\n"
            "def g():\n    return lazy.load('symflight.d')\n"
        ),
        "d.py": "import importlib\nx = importlib.import_module('json')\n",
    }
    for name, text in files.items():
        (package / name).write_text(text)
    graph = Graph(package)
    assert graph.cycles() == [["symflight.a", "symflight.sub.b"]]
    assert graph.edges["symflight.c"] == {"symflight.lazy", "symflight.d"}
    assert graph.lazy == [("symflight.c", 6, "symflight.d")]
    assert graph.in_functions == [
        ("symflight.d", 2, "importlib.import_module('json')"),
        ("symflight.sub.b", 2, "symflight.a"),
    ]
    assert graph.libraries == [("symflight.sub.b", 3, "numpy")]
    assert _present(package) == {"lazy.py", "a.py", "c.py", "d.py", "sub/"}
