"""The planner reads as its equations: no function in socialmdp/planning/ longer than 60 lines, and
nested.py, the solver's main path, under 500 lines (issue 29). Read with `ast`, docstrings included."""

import ast
from pathlib import Path

PLANNING = Path(__file__).resolve().parents[2] / "socialmdp" / "planning"
MAX_FUNCTION_LINES = 60
MAX_NESTED_LINES = 500


def long_functions(source: str, limit: int = MAX_FUNCTION_LINES) -> list[tuple[str, int]]:
    """``(name, lines)`` of every function or method in ``source`` longer than ``limit`` lines, from its
    first decorator to its last line."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            first = min([node.lineno] + [d.lineno for d in node.decorator_list])
            if (lines := node.end_lineno - first + 1) > limit:
                out.append((node.name, lines))
    return out


def test_the_counter_sees_a_long_method_and_its_decorator():
    body = "\n".join(f"        x = {i}" for i in range(3))
    source = f"class A:\n    @staticmethod\n    def f():\n{body}\n"
    assert long_functions(source, limit=4) == [("f", 5)]
    assert long_functions(source, limit=5) == []


def test_no_planning_function_is_longer_than_60_lines():
    files = sorted(PLANNING.rglob("*.py"))
    assert len(files) > 5
    found = {f"{p.relative_to(PLANNING)}:{name}": n
             for p in files for name, n in long_functions(p.read_text())}
    assert found == {}


def test_nested_stays_under_500_lines():
    assert len((PLANNING / "nested.py").read_text().splitlines()) < MAX_NESTED_LINES
