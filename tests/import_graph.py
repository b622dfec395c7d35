"""The first-party import graph of a source tree, read from the code without importing it.

``imports(root)`` lists every import statement of every module under the first-party packages
as an ``Import`` (importer, imported module, line, whether it sits inside a function); an
imported name resolves to the deepest first-party module it names (``from experiments.measure
import metrics`` is ``experiments.measure.metrics``, ``from scene.errors import UserError`` is
``scene.errors``). ``cycles`` gives the import circles: the strongly connected groups of
modules. Both take and return plain data, so the lint test and a one-off look at an older
checkout use the same code.

Example::

    edges = imports(Path("."))
    cycles(edges)                       # [] when no module imports itself round a circle
    [e for e in edges if e.in_function]  # the imports inside functions
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

PACKAGES = ("scene", "realtime", "reference", "experiments", "viewer", "waterbench")


@dataclass(frozen=True)
class Import:
    importer: str
    imported: str
    line: int
    in_function: bool
    first_party: bool


def modules(root: Path) -> dict[str, Path]:
    """Dotted module name -> file, for every module of the first-party packages."""
    found = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            parts = path.relative_to(root).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            found[name] = path
    return found


def _resolve(name: str, known: dict[str, Path]) -> str:
    """The deepest known module that ``name`` (a module or an attribute of one) names."""
    while name not in known and "." in name:
        name = name.rsplit(".", 1)[0]
    return name


def _targets(node: ast.AST, importer: str, known: dict[str, Path]) -> list[str]:
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    base = node.module or ""
    if node.level:
        package = importer.rsplit(".", node.level)[0]
        base = f"{package}.{base}" if base else package
    return [_resolve(f"{base}.{alias.name}", known) for alias in node.names]


def imports(root: Path) -> list[Import]:
    """Every import statement of the first-party modules under ``root``."""
    known = modules(root)
    edges = []
    for importer, path in known.items():
        tree = ast.parse(path.read_text())
        inside = {id(n) for f in ast.walk(tree)
                  if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef)
                  for n in ast.walk(f) if n is not f}
        for node in ast.walk(tree):
            if not isinstance(node, ast.Import | ast.ImportFrom):
                continue
            for target in _targets(node, importer, known):
                target = _resolve(target, known)
                first_party = target.split(".")[0] in PACKAGES
                edges.append(Import(importer, target, node.lineno, id(node) in inside,
                                    first_party))
    return edges


def cycles(edges: list[Import]) -> list[list[str]]:
    """The groups of first-party modules that import one another round a circle (Tarjan)."""
    graph: dict[str, set[str]] = {}
    for edge in edges:
        if edge.first_party and edge.imported != edge.importer:
            graph.setdefault(edge.importer, set()).add(edge.imported)
            graph.setdefault(edge.imported, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    groups = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for other in sorted(graph[node]):
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            group = []
            while True:
                member = stack.pop()
                group.append(member)
                if member == node:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return sorted(groups)


def room(module: str, rooms: tuple[str, ...]) -> str | None:
    """The longest of ``rooms`` (dotted prefixes) that holds ``module``."""
    holding = [r for r in rooms if module == r or module.startswith(r + ".")]
    return max(holding, key=len) if holding else None
