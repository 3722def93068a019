"""The project's own imports, read with ast (nothing is imported): no import cycle, and no
arrow up the layers of docs/architecture.md: clipformat/ imports no other package of the
project; generator/ neither suites/ nor benchmark/; suites/ (suite production) not
benchmark/ (scoring); detector_adapters/ only clipformat/ (not generator/, suites/ or benchmark/).

Every import counts, also one inside a function: a deferred import hides a cycle from the
interpreter, not from the reader.
"""
import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("clipformat", "generator", "suites", "benchmark", "detector_adapters")
UPWARD = {  # package: the packages it must not import
    "clipformat": {"generator", "suites", "benchmark", "detector_adapters"},
    "generator": {"suites", "benchmark", "detector_adapters"},
    "suites": {"benchmark", "detector_adapters"},
    "detector_adapters": {"generator", "suites", "benchmark"},
}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def project_modules() -> dict[str, Path]:
    return {module_name(p): p for package in PACKAGES for p in sorted((REPO / package).rglob("*.py"))}


def absolute(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    """The module an `from ... import` names, with its dots resolved against `module`."""
    if not node.level:
        return node.module or ""
    base = module.split(".")
    base = base if is_package else base[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imported_by(module: str, path: Path, known: dict) -> set[str]:
    """The project modules `module` imports. `from pkg import sub` of a submodule is an arrow
    to pkg.sub only (pkg's __init__ runs before any of its submodules, an arrow of its own)."""
    targets = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            source = absolute(node, module, path.name == "__init__.py")
            names = {f"{source}.{alias.name}" for alias in node.names}
            submodules = names & known.keys()
            targets.update(submodules if submodules == names else submodules | {source})
    return {t for t in targets if t in known and t != module}


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    known = project_modules()
    return {module: imported_by(module, path, known) for module, path in known.items()}


def cycles(graph: dict[str, set[str]]) -> list[frozenset]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(frozenset(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_walk_sees_the_imports_it_should(graph):
    assert "benchmark.metrics" in graph["benchmark.leaderboard"]
    assert "benchmark.harness" in graph["benchmark.commands.run"]  # relative, two dots
    assert "suites.loader" in graph["suites.cache"]  # absolute


def test_no_import_cycle(graph):
    assert not cycles(graph), f"import cycles: {sorted(sorted(c) for c in cycles(graph))}"


def test_a_cycle_is_found():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [frozenset("abc")]


@pytest.mark.parametrize("package", sorted(UPWARD))
def test_no_import_up_the_layers(graph, package):
    forbidden = UPWARD[package]
    arrows = sorted(f"{m} -> {t}" for m, targets in graph.items() if m.split(".")[0] == package
                    for t in targets if t.split(".")[0] in forbidden)
    assert not arrows, f"{package} imports {sorted(forbidden)}: {arrows}"
