"""The package has no import cycles: one idea per module, each depending on the ones below it.

The graph is read from the sources (ast), not from a running interpreter: every ``import`` and
``from ... import`` of a ``ridelab`` module, at module level and inside functions alike (a
function-local import only hides a cycle, it does not remove it), except the imports under
``if TYPE_CHECKING:`` (never run). Function-local imports are allowed to close a cycle only in
the command line (``ridelab/cli/``, which loads the library lazily by design) and in
``ridelab/_lazy.py``.

The same holds one level up: the packages and top-level modules directly below ``ridelab``
(``ridelab.simulation``, ``ridelab.linear``, ...) import each other without a cycle, so each
package sits on the ones below it (the command line, which reaches every package lazily,
excepted). A cycle of packages through modules that do not form a cycle themselves still
ties the packages together: ``simulation`` running a controller that ``controllers`` build
on the simulation's own hook, or a model's summary calling an analysis of that model.
"""

from __future__ import annotations

import ast
import functools
import itertools
from pathlib import Path

import ridelab

ROOT = Path(ridelab.__file__).parent
LAZY_ALLOWED = ("ridelab.cli", "ridelab._lazy")


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST, top: bool = True) -> list[tuple[ast.AST, bool]]:
    """(import node, at module level) for every import not under ``if TYPE_CHECKING``."""
    found: list[tuple[ast.AST, bool]] = []
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, ast.If) and _is_type_checking(node):
            found += [(n, top) for n in node.orelse if isinstance(n, ast.Import | ast.ImportFrom)]
            continue
        if isinstance(node, ast.Import | ast.ImportFrom):
            found.append((node, top))
        else:
            inner = top and not isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef |
                                           ast.Lambda)
            found += _imports(node, inner)
    return found


def _lazy_names(files: dict[str, Path]) -> dict[str, dict[str, str]]:
    """Package -> {name: the module that defines it} of the packages whose names load on
    first use (``lazy_exports(__name__, {".module": ("name", ...)})``, `ridelab._lazy`)."""
    lazy: dict[str, dict[str, str]] = {}
    for name, path in files.items():
        if path.name != "__init__.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Call) and getattr(node.func, "id", "") == "lazy_exports"
                    and len(node.args) == 2 and isinstance(node.args[1], ast.Dict)):
                for key, value in zip(node.args[1].keys, node.args[1].values, strict=True):
                    assert isinstance(key, ast.Constant)
                    assert isinstance(value, ast.Tuple)
                    module = name + key.value if key.value.startswith(".") else key.value
                    for item in value.elts:
                        assert isinstance(item, ast.Constant)
                        lazy.setdefault(name, {})[item.value] = module
    return lazy


@functools.cache  # read once for all the tests (the sources do not change during a run)
def import_graph() -> dict[str, dict[str, bool]]:
    """Module -> {imported ridelab module: True when imported at module level}. A name
    imported from a lazy package is an import of the module that defines it."""
    files = {_module_name(p): p for p in ROOT.rglob("*.py")}
    lazy = _lazy_names(files)
    graph: dict[str, dict[str, bool]] = {}
    for name, path in files.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        edges: dict[str, bool] = {}
        for node, top in _imports(ast.parse(path.read_text(), str(path))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            else:
                assert isinstance(node, ast.ImportFrom)
                if node.level:
                    base = package.split(".")
                    base = base[:len(base) - node.level + 1]
                    stem = ".".join(base + ([node.module] if node.module else []))
                else:
                    stem = node.module or ""
                subs = []
                for alias in node.names:
                    if alias.name in lazy.get(stem, {}):
                        subs.append(lazy[stem][alias.name])
                    elif f"{stem}.{alias.name}" in files:
                        subs.append(f"{stem}.{alias.name}")
                targets = subs if subs and len(subs) == len(node.names) else [stem, *subs]
            for target in targets:
                if target in files and target != name:
                    edges[target] = edges.get(target, False) or top
        graph[name] = edges
    return graph


def _cycles(graph: dict[str, dict[str, bool]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each as one
    cycle through its members."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(_path(graph, sorted(component)))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _path(graph: dict[str, dict[str, bool]], members: list[str]) -> list[str]:
    """A shortest cycle through the first member, within the component (breadth first)."""
    start, inside = members[0], set(members)
    parents: dict[str, str] = {}
    queue = [start]
    while queue:
        v = queue.pop(0)
        for w in sorted(graph[v]):
            if w == start:
                path = [v]
                while path[-1] != start:
                    path.append(parents[path[-1]])
                return [*reversed(path), start]
            if w in inside and w not in parents:
                parents[w] = v
                queue.append(w)
    return members


def _allowed(graph: dict[str, dict[str, bool]]) -> dict[str, dict[str, bool]]:
    """The graph without the function-local imports of the command line and `_lazy`."""
    return {v: {w: top for w, top in edges.items()
                if top or not v.startswith(LAZY_ALLOWED)}
            for v, edges in graph.items()}


def package_graph(graph: dict[str, dict[str, bool]]
                  ) -> tuple[dict[str, dict[str, bool]], dict[tuple[str, str], list[str]]]:
    """The graph of the packages and top-level modules below ``ridelab`` (``ridelab`` itself
    one of them), and for each edge between two of them the module imports behind it."""
    def package(module: str) -> str:
        return ".".join(module.split(".")[:2])

    packages: dict[str, dict[str, bool]] = {package(v): {} for v in graph}
    behind: dict[tuple[str, str], list[str]] = {}
    for v, edges in graph.items():
        for w, top in edges.items():
            a, b = package(v), package(w)
            if a != b:
                packages[a][b] = packages[a].get(b, False) or top
                behind.setdefault((a, b), []).append(f"{v} -> {w}")
    return packages, behind


def test_the_graph_sees_module_and_function_imports():
    graph = import_graph()
    assert graph["ridelab.simulation.engine"]["ridelab.simulation.kernel"] is True
    assert graph["ridelab.cli.sim"]["ridelab.simulation.run"] is False  # lazy name, in a function
    assert "ridelab.vehicle" not in graph["ridelab.budget"]  # under TYPE_CHECKING only
    looped = {"a": {"b": True}, "b": {"c": False}, "c": {"a": True}, "d": {"a": True}}
    assert _cycles(looped) == [["a", "b", "c", "a"]]


def test_no_import_cycles():
    cycles = _cycles(_allowed(import_graph()))
    assert not cycles, "import cycles:\n" + "\n".join(" -> ".join(c) for c in cycles)


def test_the_package_graph_collapses_modules_into_their_packages():
    modules = {"ridelab.a.x": {"ridelab.b.y": False}, "ridelab.b.y": {"ridelab.c": True},
               "ridelab.c": {"ridelab.a.z": True}, "ridelab.a.z": {}}
    packages, behind = package_graph(modules)
    assert packages == {"ridelab.a": {"ridelab.b": False}, "ridelab.b": {"ridelab.c": True},
                        "ridelab.c": {"ridelab.a": True}}
    assert behind[("ridelab.c", "ridelab.a")] == ["ridelab.c -> ridelab.a.z"]
    assert _cycles(packages) == [["ridelab.a", "ridelab.b", "ridelab.c", "ridelab.a"]]
    assert not _cycles(modules)  # no cycle of modules: the packages' cycle is what fails


def test_no_package_cycles():
    packages, behind = package_graph(_allowed(import_graph()))
    packages = {v: {w: t for w, t in e.items() if w != "ridelab.cli"}
                for v, e in packages.items() if v != "ridelab.cli"}
    cycles = _cycles(packages)
    lines = []
    for cycle in cycles:
        lines.append(" -> ".join(cycle))
        lines += [f"    {edge}" for a, b in itertools.pairwise(cycle)
                  for edge in behind[(a, b)]]
    assert not cycles, "package import cycles:\n" + "\n".join(lines)
