"""The wheel ships every MJCF of models/ (package data `socialmdp.models`), and an installed copy renders."""

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


SOURCES = ("pyproject.toml", "setup.py", "README.md", "socialmdp", "controllers", "models")
"""What the wheel is built from (copied, so that the build leaves no build/ or egg-info in the checkout)."""


def clean_env() -> dict[str, str]:
    """The environment without PYTHONPATH (which points at the checkout: an installed copy is tested)."""
    return {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}


def build_wheel(out: Path) -> Path:
    """``pip wheel`` of a copy of the checkout, offline (the venv's setuptools builds it)."""
    import setuptools

    if int(setuptools.__version__.split(".")[0]) < 77:
        pytest.skip(f"setuptools {setuptools.__version__} < 77 cannot read the PEP 639 license field offline")
    src = out / "src"
    src.mkdir()
    for name in SOURCES:
        copy = shutil.copytree if (ROOT / name).is_dir() else shutil.copy2
        copy(ROOT / name, src / name, **({"ignore": shutil.ignore_patterns("__pycache__")}
                                         if (ROOT / name).is_dir() else {}))
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                           "-w", str(out), str(src)], capture_output=True, text=True, timeout=600,
                          env=clean_env())
    assert done.returncode == 0, done.stderr[-2000:]
    (wheel,) = out.glob("socialmdp-*.whl")
    return wheel


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    return build_wheel(tmp_path_factory.mktemp("wheel"))


def test_the_wheel_holds_every_mjcf_and_data_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    models = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "models").rglob("*.xml"))
    assert models and {f"socialmdp/{m}" for m in models} <= names
    assert {"socialmdp/world/layouts/default.txt", "socialmdp/scenarios/data/scenarios_72.csv",
            "controllers/gains.toml", "socialmdp/env/mujoco_world.py", "socialmdp/study/web/index.html",
            "socialmdp/study/web/plugin-video-steps.js", "socialmdp/study/web/package-lock.json"} <= names


@pytest.mark.slow
@pytest.mark.render
def test_a_fresh_venv_with_the_wheel_renders_stills(wheel, tmp_path):
    """Not editable: the wheel into a new venv (its dependencies read from this venv's site-packages)."""
    venv = tmp_path / "venv"
    env = clean_env()
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300, env=env)
    py = venv / "bin" / "python"
    subprocess.run([str(py), "-m", "pip", "install", "-q", "--no-deps", str(wheel)], check=True, timeout=600,
                   env=env)
    site = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True, env=env).stdout.strip()
    Path(site, "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env["MUJOCO_GL"] = os.environ.get("MUJOCO_GL", "egl")
    out = tmp_path / "stills"
    done = subprocess.run([str(venv / "bin" / "socialmdp"), "stills", "--out", str(out), "--size", "160x128",
                           "--preset", "fast"], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.glob("*.png")) == ["still_S35_stage.png", "still_S35_top.png"]
    where = subprocess.run([str(py), "-c", "import socialmdp.physical.assets as a; print(a.MODELS_DIR)"],
                           cwd=tmp_path, env=env, capture_output=True, text=True, check=True).stdout
    assert str(venv) in where  # the packaged models, not the checkout's
