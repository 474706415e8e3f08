"""Import house rules, read with `ast`: no socialmdp in controllers/, mujoco only in physical code."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def imported_modules(source: str) -> set[str]:
    """Top-level names of every module a source imports.

    Reads ``import a.b``, ``from a.b import c`` (at any depth, also inside functions) and
    ``importlib.import_module("a")`` / ``__import__("a")`` with a literal name. Relative imports are skipped:
    they stay inside their own package.
    """
    names = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant):
            func = node.func
            called = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
            if called in ("import_module", "__import__") and isinstance(node.args[0].value, str):
                names.add(node.args[0].value.split(".")[0])
    return names


def offenders(folder: Path, forbidden: str, skip: tuple[Path, ...] = ()) -> list[str]:
    """Python files under ``folder`` (not under any of ``skip``) that import ``forbidden``."""
    files = [p for p in sorted(folder.rglob("*.py")) if not any(s in p.parents for s in skip)]
    assert files, f"no Python files under {folder}"
    return [str(p.relative_to(ROOT)) for p in files if forbidden in imported_modules(p.read_text())]


@pytest.mark.parametrize("source", [
    "import mujoco",
    "import mujoco.viewer as v",
    "from mujoco import MjModel",
    "def f():\n    from mujoco import rollout\n",
    "import importlib\nm = importlib.import_module('mujoco')",
    "m = __import__('mujoco')",
])
def test_the_reader_sees_every_form_of_import(source):
    assert "mujoco" in imported_modules(source)


def test_the_reader_ignores_relative_imports_and_look_alikes():
    assert imported_modules("from . import mujoco\nfrom .mujoco import x\nmujoco_free = 1\n") == set()


def test_controllers_never_import_socialmdp():
    assert offenders(ROOT / "controllers", "socialmdp") == []


MUJOCO_PACKAGES = ("physical", "video", "stimuli", "env")
"""The only packages of socialmdp that may import MuJoCo: the bridge, the frames and video files, the stimulus
videos, and MujocoWorld."""


def test_only_the_mujoco_packages_import_mujoco():
    skip = tuple(ROOT / "socialmdp" / name for name in MUJOCO_PACKAGES)
    assert offenders(ROOT / "socialmdp", "mujoco", skip=skip) == []


def test_tests_outside_physical_and_controllers_never_import_mujoco():
    """The planner's tests run without MuJoCo."""
    skip = tuple(ROOT / "tests" / name for name in MUJOCO_PACKAGES + ("controllers",))
    assert offenders(ROOT / "tests", "mujoco", skip=skip) == []


@pytest.mark.parametrize("package", ["physical", "video", "stimuli"])
def test_mujoco_package_inits_stay_import_free(package):
    """gl.py must choose MUJOCO_GL before mujoco loads, so these package files import nothing."""
    tree = ast.parse((ROOT / "socialmdp" / package / "__init__.py").read_text())
    assert not [n for n in ast.walk(tree) if isinstance(n, ast.Import | ast.ImportFrom)]
