"""No import cycles inside socialmdp: read every import with `ast` (function-level ones too, not
``if TYPE_CHECKING:`` blocks) and look for a cycle in the module graph, then in the package graph.

The package graph joins each module to its unit: a top-level module (``socialmdp.settings``) or package
(``socialmdp.world``, whatever lies under it). An import of a lower unit from a higher one is fine; a cycle
between units means one of them is both above and below the other, which is fixed by moving the thing to
its owner. Imports inside functions count as much as imports at the top of a module: a lazy import that
dodges a package cycle hides the layering, it does not fix it. The one such import left, in a module that
issue 29's item 4 moves, is listed in `LAZY_BACK_EDGES` with its reason, and the list may only shrink (a
listed edge that no longer exists fails the test).
"""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "socialmdp"


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip.update(id(n) for n in ast.walk(node))
    return skip


def _function_nodes(tree: ast.AST) -> set[int]:
    inside = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            inside.update(id(n) for n in ast.walk(node) if n is not node)
    return inside


def imports_of(path: Path, modules: set[str], functions: bool = True) -> set[str]:
    """The socialmdp modules ``path`` imports (``from a import b`` counts ``a.b`` when that is a module);
    with ``functions=False`` only those a module imports when it is loaded (none inside a function)."""
    tree = ast.parse(path.read_text())
    skip = _type_checking_nodes(tree) | (set() if functions else _function_nodes(tree))
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name in modules)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module in modules:
            subs = {f"{node.module}.{a.name}" for a in node.names} & modules
            out.update(subs or {node.module})
    return out


def graph(functions: bool = True) -> dict[str, set[str]]:
    files = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    modules = set(files)
    return {m: imports_of(p, modules, functions) - {m} for m, p in files.items()}


def unit(module: str) -> str:
    """The top-level package or module of socialmdp that ``module`` belongs to (``socialmdp`` itself for
    its ``__init__``)."""
    return ".".join(module.split(".")[:2])


def package_graph(edges: dict[str, set[str]],
                  drop: set[tuple[str, str]] = frozenset()) -> dict[str, set[str]]:
    """The module graph ``edges`` joined by `unit`, without the edges ``(module, unit)`` of ``drop``.

    The package file ``socialmdp/__init__.py`` is left out: it is no unit of the layering.
    """
    out: dict[str, set[str]] = {}
    for m, targets in edges.items():
        if m == PACKAGE.name:
            continue
        out.setdefault(unit(m), set()).update(
            unit(n) for n in targets if unit(n) != unit(m) and (m, unit(n)) not in drop)
    return out


def find_cycle(edges: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        stack.append(m)
        for n in sorted(edges.get(m, ())):
            if state.get(n) == 1:
                return stack[stack.index(n):] + [n]
            if n not in state and (cycle := visit(n)):
                return cycle
        stack.pop()
        state[m] = 2
        return None

    for m in sorted(edges):
        if m not in state and (cycle := visit(m)):
            return cycle
    return None


def test_the_cycle_finder_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


KNOWN_EDGES: set[tuple[str, str]] = set()
"""Function-level imports that close a cycle, left to their owner (none left)."""


def test_socialmdp_has_no_import_cycle():
    edges = graph()
    for a, b in KNOWN_EDGES:
        edges[a].discard(b)
    assert "socialmdp.inference.cli" in edges and "socialmdp.world.pushing" in edges["socialmdp.world.layout"]
    assert find_cycle(edges) is None


LAZY_BACK_EDGES: dict[tuple[str, str], str] = {
    ("socialmdp.inference.cli", "socialmdp.study"):
        "the evaluate command reads a study's data, and the study's analysis imports the observers: the "
        "command belongs above both (issue 29 item 4 takes the commands out of inference/)",
}
"""Imports inside functions that close a package cycle, ``(module, unit it imports)``: modules to move."""


def test_the_package_graph_joins_modules_by_unit():
    edges = {"socialmdp.a.x": {"socialmdp.b.y", "socialmdp.a.z"}, "socialmdp.a.z": set(),
             "socialmdp.b.y": {"socialmdp.c"}, "socialmdp.c": set()}
    assert package_graph(edges) == {"socialmdp.a": {"socialmdp.b"}, "socialmdp.b": {"socialmdp.c"},
                                    "socialmdp.c": set()}
    assert package_graph(edges, {("socialmdp.a.x", "socialmdp.b")}) == {
        "socialmdp.a": set(), "socialmdp.b": {"socialmdp.c"}, "socialmdp.c": set()}


def test_no_package_imports_another_that_imports_it_when_loaded():
    """Module-level imports, no exception: loading any package never needs a package above it."""
    packages = package_graph(graph(functions=False))
    assert {"socialmdp.goals", "socialmdp.world", "socialmdp.video"} <= set(packages)
    assert "socialmdp.world" in packages["socialmdp.rewards"]
    assert find_cycle(packages) is None


def test_no_package_cycle_through_imports_inside_functions():
    edges = graph()
    for module, target in LAZY_BACK_EDGES:
        assert target in {unit(n) for n in edges[module]}, f"{module} no longer imports {target}: unlist it"
    assert find_cycle(package_graph(edges, set(LAZY_BACK_EDGES))) is None
