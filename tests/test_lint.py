"""Code health as part of the test suite: ruff (lint, complexity and formatting), the length
of functions, and no use of another symflight module's private names."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "symflight"

#: longest function or method body in src/, in lines (the docstring not counted)
MAX_BODY_LINES = 60

#: {qualified name: why it cannot reasonably be split}; an entry must still exist and still
#: be too long, so that the list cannot go stale
LONG_FUNCTIONS: dict[str, str] = {}


def _ruff(*args: str) -> subprocess.CompletedProcess[str]:
    ruff = shutil.which("ruff")
    if ruff is None:
        pytest.skip("ruff not installed (pip install -e '.[test]')")
    return subprocess.run([ruff, *args], capture_output=True, text=True, check=False, cwd=ROOT)


def test_ruff_clean():
    """``ruff check`` over the whole tree (with the mccabe complexity limit of pyproject)."""
    done = _ruff("check", "src", "tests", "scripts")
    assert done.returncode == 0, done.stdout + done.stderr
    assert sys.version_info >= (3, 11)


def test_ruff_format():
    """Every file is as ``ruff format`` writes it."""
    done = _ruff("format", "--check", "src", "tests", "scripts")
    assert done.returncode == 0, done.stdout + done.stderr


# ----------------------------------------------------------------- function length
def _modules(package: Path) -> Iterator[tuple[str, Path, ast.Module]]:
    """``(dotted module name, path, tree)`` of every module of the package."""
    for path in sorted(package.rglob("*.py")):
        parts = path.relative_to(package.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path, ast.parse(path.read_text(encoding="utf-8"), str(path))


def _body_lines(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """Lines from the first statement after the docstring to the end of the function."""
    body = fn.body
    if (
        len(body) > 1
        and isinstance(body[0], ast.Expr)
        and isinstance(body[0].value, ast.Constant)
        and isinstance(body[0].value.value, str)
    ):
        body = body[1:]
    return fn.end_lineno - body[0].lineno + 1


def _functions(node: ast.AST, prefix: str) -> Iterator[tuple[str, int]]:
    """``(qualified name, body lines)`` of every function and method under ``node``."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
            name = f"{prefix}.{child.name}"
            yield name, _body_lines(child)
            yield from _functions(child, f"{name}.<locals>")
        elif isinstance(child, ast.ClassDef):
            yield from _functions(child, f"{prefix}.{child.name}")
        else:
            yield from _functions(child, prefix)


def _function_lengths(package: Path) -> dict[str, int]:
    return {
        name: n for module, _, tree in _modules(package) for name, n in _functions(tree, module)
    }


def _length_problems(lengths: dict[str, int], allowed: dict[str, str]) -> list[str]:
    """The functions too long and not ``allowed``, and the ``allowed`` that are not (now)."""
    long = {name: n for name, n in lengths.items() if n > MAX_BODY_LINES}
    return [
        f"{name}: {n} body lines > {MAX_BODY_LINES}; split it"
        for name, n in sorted(long.items())
        if name not in allowed
    ] + [
        f"{name}: {'no such function' if name not in lengths else f'{lengths[name]} lines'}; "
        "remove it from LONG_FUNCTIONS"
        for name in sorted(allowed)
        if name not in long
    ]


def test_function_length():
    """No function or method in src/ is longer than ``MAX_BODY_LINES`` body lines (except the
    allowed ones of ``LONG_FUNCTIONS``)."""
    problems = _length_problems(_function_lengths(PACKAGE), LONG_FUNCTIONS)
    assert not problems, "\n  ".join(["function length:", *problems])


# ----------------------------------------------------------------- private names
def _resolve(module: str, is_package: bool, level: int, name: str | None) -> str:
    """The absolute module name of ``from <level dots><name> import ...`` in ``module``."""
    if level == 0:
        return name or ""
    base = module.split(".")
    if not is_package:
        base = base[:-1]
    base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _private_members(tree: ast.Module) -> set[str]:
    """Private names a module defines on its classes and instances (``_x`` fields, methods and
    ``self._x = ...``)."""
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                targets = []
                if isinstance(item, ast.AnnAssign | ast.Assign):
                    targets = [item.target] if isinstance(item, ast.AnnAssign) else item.targets
                    names |= {t.id for t in targets if isinstance(t, ast.Name)}
                elif isinstance(item, ast.FunctionDef | ast.AsyncFunctionDef):
                    names.add(item.name)
        elif (
            isinstance(node, ast.Attribute)
            and isinstance(node.ctx, ast.Store)
            and isinstance(node.value, ast.Name)
            and node.value.id == "self"
        ):
            names.add(node.attr)
    return {n for n in names if _private(n)}


def _imports(
    module: str, is_package: bool, tree: ast.Module, known: set[str]
) -> tuple[list[tuple[int, str]], dict[str, str], set[str]]:
    """The private symflight names ``module`` imports (``(line, name)``), the local names
    bound to symflight modules (``{local: module}``) and the names it imports from
    elsewhere."""
    private: list[tuple[int, str]] = []
    bound: dict[str, str] = {}
    outside: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            source = _resolve(module, is_package, node.level, node.module)
            for alias in node.names:
                local, full = alias.asname or alias.name, f"{source}.{alias.name}"
                if source.split(".")[0] != "symflight":
                    outside.add(local)
                elif full in known:
                    bound[local] = full
                elif _private(alias.name) and source != module:
                    private.append((node.lineno, full))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] != "symflight":
                    outside.add(alias.asname or alias.name.split(".")[0])
                    continue
                if alias.asname:
                    bound[alias.asname] = alias.name
                if _private(alias.name.split(".")[-1]):
                    private.append((node.lineno, alias.name))
    return private, bound, outside


def _private_uses(package: Path) -> list[str]:
    modules = list(_modules(package))
    known = {name for name, _, _ in modules}
    members = {name: _private_members(tree) for name, _, tree in modules}
    found = []
    for module, path, tree in modules:
        where = path.relative_to(package.parents[1])
        private, bound, outside = _imports(module, path.name == "__init__.py", tree, known)
        found += [f"{where}:{line}: imports {name}" for line, name in private]
        # a private member of a class of another module, not on this module's own classes
        foreign = set().union(*(m for name, m in members.items() if name != module))
        foreign -= members[module]
        mine = {n.name for n in tree.body if isinstance(n, ast.ClassDef)} | outside
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Attribute) and _private(node.attr)):
                continue
            base = node.value.id if isinstance(node.value, ast.Name) else None
            if base in bound and bound[base] != module:
                found.append(f"{where}:{node.lineno}: uses {bound[base]}.{node.attr}")
            elif node.attr in foreign and base not in mine | {"self", "cls"}:
                found.append(
                    f"{where}:{node.lineno}: uses {ast.unparse(node)} "
                    "(a private member of another symflight module's class)"
                )
    return found


def test_no_private_imports():
    """No module uses another symflight module's private names: ``from .x import _y``,
    ``x._y`` for a symflight module ``x``, or ``obj._y`` for a private member of a class of
    another module."""
    found = _private_uses(PACKAGE)
    assert not found, "private names of other modules:\n  " + "\n  ".join(found)


# ----------------------------------------------------------------- the checks themselves
def test_checks_find_offenders(tmp_path):
    """The length and private-name checks flag what they should (and not the allowed)."""
    package = tmp_path / "src" / "symflight"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("")
    (package / "a.py").write_text(
        "_TOL = 1e-9\n\n\nclass Deck:\n    _tree: dict\n\n    def _load(self):\n"
        "        self._cache = None\n"
    )
    body = "".join(f"    x{i} = {i}\n" for i in range(MAX_BODY_LINES))
    (package / "sub" / "b.py").write_text(
        "from collections import namedtuple\n\nfrom .. import a\nfrom ..a import _TOL, Deck\n"
        "import symflight.a as sa\n\n\n"
        f'def short(deck, other):\n    """Docstring."""\n{body}'
        "    return deck._tree, a._TOL, sa._TOL, other._cache, Deck._load, namedtuple._x\n\n\n"
        f"def long():\n{body}    return _TOL\n"
    )
    found = [f.split(": ", 1)[1] for f in _private_uses(package)]
    assert found == [
        "imports symflight.a._TOL",
        "uses deck._tree (a private member of another symflight module's class)",
        "uses symflight.a._TOL",
        "uses symflight.a._TOL",
        "uses other._cache (a private member of another symflight module's class)",
        "uses Deck._load (a private member of another symflight module's class)",
    ]
    lengths = _function_lengths(package)
    assert lengths["symflight.sub.b.short"] == MAX_BODY_LINES + 1
    assert lengths["symflight.a.Deck._load"] == 1
    assert _length_problems(lengths, {"symflight.sub.b.short": "why", "symflight.gone": "why"}) == [
        f"symflight.sub.b.long: {MAX_BODY_LINES + 1} body lines > {MAX_BODY_LINES}; split it",
        "symflight.gone: no such function; remove it from LONG_FUNCTIONS",
    ]
    assert _length_problems(lengths, {"symflight.a.Deck._load": "why"})[-1] == (
        "symflight.a.Deck._load: 1 lines; remove it from LONG_FUNCTIONS"
    )
