"""Tests of the off-screen backend choice and of the ``--check`` entry point's errors."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import socialmdp  # noqa: E402
from socialmdp.video import gl  # noqa: E402

PACKAGE_PARENT = Path(socialmdp.__file__).resolve().parents[1]
OSMESA_INSTALLED = subprocess.run(["dpkg", "-s", "libosmesa6"], capture_output=True).returncode == 0 or bool(
    gl.ctypes.util.find_library("OSMesa")
)


def run_check(tmp_path: Path, **env: str | None) -> subprocess.CompletedProcess[str]:
    """Runs ``python -m socialmdp.video.gl --check`` with ``env`` changes (None removes a variable)."""
    environ = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    environ["PYTHONPATH"] = str(PACKAGE_PARENT)
    for key, value in env.items():
        if value is None:
            environ.pop(key, None)
        else:
            environ[key] = value
    return subprocess.run(
        [sys.executable, "-m", "socialmdp.video.gl", "--check"],
        cwd=tmp_path,
        env=environ,
        capture_output=True,
        text=True,
        timeout=120,
    )


def libraries(*present: str):
    return lambda name: name in present


def test_unset_defaults_to_egl():
    choice = gl.choose_backend({}, libraries("EGL", "OpenGL", "OSMesa"))
    assert (choice.name, choice.problem) == ("egl", None)


def test_unset_falls_back_to_osmesa_without_egl_libraries():
    choice = gl.choose_backend({}, libraries("OSMesa"))
    assert (choice.name, choice.problem) == ("osmesa", None)


def test_nothing_installed_names_both_package_sets():
    choice = gl.choose_backend({}, libraries())
    assert choice.name == "disable"
    assert "libegl1 libopengl0 libgl1-mesa-dri" in choice.problem
    assert "libosmesa6" in choice.problem


def test_user_choice_is_honoured_not_replaced():
    choice = gl.choose_backend({"MUJOCO_GL": "OSMesa "}, libraries("EGL", "OpenGL"))
    assert choice.requested == "osmesa"
    assert "libosmesa6" in choice.problem  # no silent switch to egl


def test_glfw_needs_a_display():
    assert "window system" in gl.choose_backend({"MUJOCO_GL": "glfw"}, libraries()).problem
    assert gl.choose_backend({"MUJOCO_GL": "glfw", "DISPLAY": ":0"}, libraries()).problem is None


def test_unknown_value_is_refused():
    assert "not a backend" in gl.choose_backend({"MUJOCO_GL": "vulkan"}, libraries("EGL", "OpenGL")).problem


@pytest.mark.parametrize(
    ("backend", "error", "package"),
    [
        ("egl", "AttributeError: 'NoneType' object has no attribute 'eglQueryString'", "libegl1"),
        ("egl", "AttributeError: 'NoneType' object has no attribute 'glGetError'", "libopengl0"),
        ("osmesa", "AttributeError: 'NoneType' object has no attribute 'glGetError'", "libosmesa6"),
        ("egl", "ImportError: Cannot initialize a EGL device display ... PLATFORM_DEVICE", "libgl1-mesa-dri"),
        ("glfw", "GLFWError: DISPLAY environment variable is missing", "MUJOCO_GL=egl"),
    ],
)
def test_diagnose_names_the_fix(backend, error, package):
    advice = gl.diagnose(backend, error)
    assert package in advice
    assert error.splitlines()[-1] in advice  # the raw error is kept for the curious


@pytest.mark.render
def test_check_succeeds_by_default(tmp_path):
    done = run_check(tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[0] in gl.HEADLESS_BACKENDS


def test_check_glfw_without_display_exits_2(tmp_path):
    done = run_check(tmp_path, MUJOCO_GL="glfw")
    assert done.returncode == 2, done.stdout + done.stderr
    assert "MUJOCO_GL=glfw" in done.stderr and "libegl1" in done.stderr
    assert "Traceback" not in done.stderr


def test_check_osmesa(tmp_path):
    done = run_check(tmp_path, MUJOCO_GL="osmesa")
    if OSMESA_INSTALLED:
        assert done.returncode == 0, done.stderr
        assert done.stdout.startswith("osmesa")
    else:
        assert done.returncode == 2, done.stdout + done.stderr
        assert "libosmesa6" in done.stderr
        assert "Traceback" not in done.stderr


@pytest.mark.render
def test_check_falls_back_when_egl_has_no_driver(tmp_path):
    # An empty glvnd vendor list leaves libEGL without any driver: EGL is installed but cannot work.
    done = run_check(tmp_path, __EGL_VENDOR_LIBRARY_FILENAMES="/nonexistent.json")
    if OSMESA_INSTALLED:
        assert done.returncode == 0, done.stderr
        assert done.stdout.startswith("osmesa")
    else:
        assert done.returncode == 2, done.stdout + done.stderr
        assert "MUJOCO_GL=egl" in done.stderr and "MUJOCO_GL=osmesa" in done.stderr
        assert "libgl1-mesa-dri" in done.stderr and "libosmesa6" in done.stderr


@pytest.mark.render
def test_contradicting_pyopengl_platform_is_removed(tmp_path):
    done = run_check(tmp_path, MUJOCO_GL="egl", PYOPENGL_PLATFORM="osmesa")
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("egl")
    assert "PYOPENGL_PLATFORM" in done.stderr  # said out loud, not silently


@pytest.mark.render
def test_mujoco_imported_first_without_mujoco_gl_still_renders_headless(tmp_path):
    # MuJoCo imported with MUJOCO_GL unset would use GLFW, which needs a display; gl.py switches it to EGL.
    script = (
        "import mujoco\n"
        "from socialmdp.video.render import FrameRenderer\n"
        'model = mujoco.MjModel.from_xml_string(\'<mujoco><worldbody><light pos="0 0 1"/>'
        '<geom type="box" size=".1 .1 .1"/></worldbody></mujoco>\')\n'
        "with FrameRenderer(model, width=32, height=32) as frames:\n"
        "    print(frames.render(mujoco.MjData(model)).mean(), frames.backend)\n"
    )
    environ = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    environ["PYTHONPATH"] = str(PACKAGE_PARENT)
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, env=environ, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    mean, backend = done.stdout.split(maxsplit=1)
    assert float(mean) > 5 and backend.split()[0] in gl.HEADLESS_BACKENDS
