"""Choice of MuJoCo's off-screen OpenGL backend (EGL or OSMesa), made before ``import mujoco``."""

from __future__ import annotations

import argparse
import ctypes.util
import json
import os
import subprocess
import sys
import warnings
from collections.abc import Callable, Mapping, MutableMapping, Sequence
from dataclasses import dataclass
from typing import Any

#: Backends that render without a display, in the order tried when ``MUJOCO_GL`` is unset.
HEADLESS_BACKENDS: tuple[str, ...] = ("egl", "osmesa")

#: Debian packages that provide each backend (``apt-get install -y --no-install-recommends ...``).
DEBIAN_PACKAGES: Mapping[str, tuple[str, ...]] = {
    "egl": ("libegl1", "libopengl0", "libgl1-mesa-dri"),
    "osmesa": ("libosmesa6",),
}

#: Shared libraries each backend loads through PyOpenGL (names as ``ctypes.util.find_library`` takes them).
_LIBRARIES: Mapping[str, tuple[str, ...]] = {"egl": ("EGL", "OpenGL"), "osmesa": ("OSMesa",)}

#: Values of ``MUJOCO_GL`` that MuJoCo accepts but that need a window system (X11 or Wayland).
_WINDOWED_BACKENDS = ("glfw", "glx", "enable", "enabled", "on", "true", "1")

#: ``MUJOCO_GL`` value that makes ``import mujoco`` skip OpenGL entirely (physics still works).
_DISABLED = "disable"

#: A model small enough that creating its renderer tests the backend and little else.
_PROBE_XML = (
    '<mujoco><visual><global offwidth="16" offheight="16"/></visual>'
    '<worldbody><light pos="0 0 1"/><geom type="box" size=".1 .1 .1"/></worldbody></mujoco>'
)

# Run in a fresh interpreter by probe_backend(): imports mujoco under the MUJOCO_GL it is given, renders one
# tiny frame and prints what OpenGL says it is. It needs nothing but mujoco, so it runs from any folder.
_PROBE_SCRIPT = f"""
import json, sys
import mujoco
model = mujoco.MjModel.from_xml_string({_PROBE_XML!r})
data = mujoco.MjData(model)
mujoco.mj_forward(model, data)
with mujoco.Renderer(model, 16, 16) as renderer:
    renderer.update_scene(data)
    renderer.render()
    try:
        from OpenGL import GL
        info = {{"renderer": GL.glGetString(GL.GL_RENDERER).decode(),
                "vendor": GL.glGetString(GL.GL_VENDOR).decode()}}
    except Exception:
        info = {{}}
print(json.dumps(info))
"""


class RenderBackendError(RuntimeError):
    """No off-screen OpenGL backend works; the message says what was tried and what to install."""


@dataclass(frozen=True)
class BackendChoice:
    """The backend chosen for this process.

    Attributes:
        name: ``MUJOCO_GL`` value the process uses ("egl", "osmesa", or a windowed one the user asked for);
            "disable" when nothing can work, so that ``import mujoco`` still gives physics.
        requested: the user's ``MUJOCO_GL`` ("" when unset).
        problem: why rendering cannot work, or None when nothing is known to be wrong.
    """

    name: str
    requested: str
    problem: str | None = None


def _library_present(name: str) -> bool:
    return ctypes.util.find_library(name) is not None


def _has_display(environ: Mapping[str, str]) -> bool:
    return bool(environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"))


def install_hint(backend: str) -> str:
    """Returns the apt-get line that installs what ``backend`` needs.

    Args:
        backend: "egl" or "osmesa".
    """
    return "apt-get install -y --no-install-recommends " + " ".join(DEBIAN_PACKAGES[backend])


def missing_libraries(backend: str, library_present: Callable[[str], bool] = _library_present) -> list[str]:
    """Lists the shared libraries ``backend`` needs that the dynamic loader cannot find.

    Args:
        backend: "egl" or "osmesa".
        library_present: test for one library name (injected by tests).

    Returns:
        Library names such as ``["OSMesa"]``; empty when all are found. A found library does not prove the
        backend works (Mesa's DRI drivers, for instance, are only checked by a probe).
    """
    return [lib for lib in _LIBRARIES[backend] if not library_present(lib)]


def choose_backend(
    environ: Mapping[str, str], library_present: Callable[[str], bool] = _library_present
) -> BackendChoice:
    """Decides which backend to use from the environment, without importing mujoco or changing anything.

    A ``MUJOCO_GL`` set by the user is honoured (a windowed one only with a display); unset, EGL is the
    default and OSMesa the fallback when EGL's libraries are missing.

    Args:
        environ: the process environment (``os.environ`` or a test's dict).
        library_present: test for one shared library name (injected by tests).

    Returns:
        The choice; ``problem`` is set when rendering is known not to work.
    """
    requested = environ.get("MUJOCO_GL", "").strip().lower()
    if requested in (_DISABLED, "disabled", "off", "false", "0"):
        return BackendChoice(_DISABLED, requested, f"rendering is disabled by MUJOCO_GL={requested!r}")
    if requested in HEADLESS_BACKENDS:
        missing = missing_libraries(requested, library_present)
        if missing:
            return BackendChoice(
                _DISABLED,
                requested,
                f"MUJOCO_GL={requested} needs the shared libraries {', '.join(missing)}, which are not "
                f"installed; install them with `{install_hint(requested)}`" + _other_backend_hint(requested),
            )
        return BackendChoice(requested, requested)
    if requested in _WINDOWED_BACKENDS:
        if _has_display(environ):
            return BackendChoice(requested, requested)
        return BackendChoice(
            requested,
            requested,
            f"MUJOCO_GL={requested} needs a window system, but DISPLAY and WAYLAND_DISPLAY are unset; "
            f"use a headless backend: MUJOCO_GL=egl (`{install_hint('egl')}`) "
            f"or osmesa (`{install_hint('osmesa')}`)",
        )
    if requested:
        return BackendChoice(
            _DISABLED,
            requested,
            f"MUJOCO_GL={requested!r} is not a backend; use egl or osmesa (headless), or glfw with a display",
        )
    tried = []
    for name in HEADLESS_BACKENDS:
        missing = missing_libraries(name, library_present)
        if not missing:
            return BackendChoice(name, requested)
        tried.append(f"{name} (missing {', '.join(missing)}: `{install_hint(name)}`)")
    return BackendChoice(
        _DISABLED, requested, "no off-screen OpenGL backend is installed; tried " + "; ".join(tried)
    )


def _other_backend_hint(backend: str) -> str:
    others = [b for b in HEADLESS_BACKENDS if b != backend]
    return "".join(f", or use MUJOCO_GL={b} (`{install_hint(b)}`)" for b in others)


_choice: BackendChoice | None = None
_description: str | None = None


def select_backend(environ: MutableMapping[str, str] = os.environ) -> BackendChoice:
    """Sets ``MUJOCO_GL`` (and clears a contradicting ``PYOPENGL_PLATFORM``) for this process, once.

    Must run before ``import mujoco``; importing this module does it. It never raises: when no backend can
    work, ``MUJOCO_GL`` becomes "disable" so that physics-only code still imports mujoco, and
    :func:`require_backend` raises :class:`RenderBackendError` with the reason. If mujoco was imported
    first with ``MUJOCO_GL`` unset and there is no display, its Renderers are switched to EGL (or OSMesa),
    which works as long as no Renderer was made before.

    Args:
        environ: the environment to read and update.

    Returns:
        The choice made (the same object on every later call).
    """
    global _choice
    if _choice is not None:
        return _choice
    if "mujoco" in sys.modules:
        _choice = _choose_after_import(environ)
        return _choice
    choice = choose_backend(environ)
    pyopengl = environ.get("PYOPENGL_PLATFORM", "")
    if pyopengl and choice.name in HEADLESS_BACKENDS and pyopengl.strip().lower() != choice.name:
        warnings.warn(
            f"PYOPENGL_PLATFORM={pyopengl} contradicts MUJOCO_GL={choice.name} and would break it; "
            "ignoring PYOPENGL_PLATFORM",
            RuntimeWarning,
            stacklevel=2,
        )
        del environ["PYOPENGL_PLATFORM"]
    environ["MUJOCO_GL"] = choice.name
    _choice = choice
    return _choice


def mujoco_gl_context() -> Any:
    """MuJoCo's module that holds the GLContext class its Renderer uses (moved in MuJoCo 4), or None."""
    for name in ("mujoco.rendering.classic.gl_context", "mujoco.gl_context"):
        module = sys.modules.get(name)
        if module is not None and hasattr(module, "GLContext"):
            return module
    return None


def _choose_after_import(environ: MutableMapping[str, str]) -> BackendChoice:
    """Backend choice when mujoco was imported first and so read ``MUJOCO_GL`` before this module could.

    A MuJoCo imported with ``MUJOCO_GL`` unset uses GLFW, which cannot work without a display. Rendering can
    still be switched to EGL or OSMesa before the first Renderer exists: MuJoCo's Renderer takes its context
    class from its ``gl_context`` module when it is made, and PyOpenGL picks its platform when first imported.
    """
    module = mujoco_gl_context()
    imported_with = str(getattr(module, "_MUJOCO_GL", environ.get("MUJOCO_GL", ""))).strip().lower()
    if imported_with or _has_display(environ) or not sys.platform.startswith("linux"):
        return choose_backend({**environ, "MUJOCO_GL": imported_with})
    late = (
        "mujoco was imported before socialmdp.video.gl, with MUJOCO_GL unset (GLFW, which needs a display)"
    )
    choice = choose_backend({k: v for k, v in environ.items() if k != "MUJOCO_GL"})
    if choice.problem:
        return BackendChoice(choice.name, "", f"{late}; {choice.problem}")
    if module is None or ("OpenGL" in sys.modules and environ.get("PYOPENGL_PLATFORM") != choice.name):
        return BackendChoice(
            "glfw",
            "",
            f"{late}, and OpenGL is already loaded; import socialmdp.video.gl first or set "
            f"MUJOCO_GL={choice.name}",
        )
    environ["MUJOCO_GL"] = choice.name
    if environ.get("PYOPENGL_PLATFORM", "").lower() not in ("", choice.name):
        del environ["PYOPENGL_PLATFORM"]
    try:
        if choice.name == "egl":
            from mujoco.egl import GLContext
        else:
            from mujoco.osmesa import GLContext
    except Exception as err:  # missing GL pieces surface here as AttributeError or ImportError
        return BackendChoice(
            choice.name, "", f"{late}; " + diagnose(choice.name, f"{type(err).__name__}: {err}")
        )
    module.GLContext = GLContext  # the Renderers made from now on use the headless context
    return choice


def diagnose(backend: str, error: str) -> str:
    """Turns an OpenGL failure's text into advice that names the Debian packages to install.

    Args:
        backend: the ``MUJOCO_GL`` value that failed.
        error: the exception's text (``f"{type(e).__name__}: {e}"``).

    Returns:
        One or two sentences; the raw error is kept at the end.
    """
    if "eglQueryString" in error:
        advice = f"libEGL is missing: `{install_hint('egl')}`"
    elif "glGetError" in error and backend == "osmesa":
        advice = f"libOSMesa is missing: `{install_hint('osmesa')}`"
    elif "glGetError" in error:
        advice = f"libOpenGL is missing (libopengl0): `{install_hint('egl')}`"
    elif "EGL device display" in error or "PLATFORM_DEVICE" in error:
        advice = (
            f"no EGL device: Mesa's software drivers are missing (libgl1-mesa-dri): `{install_hint('egl')}`"
        )
    elif "DISPLAY" in error or "platform library has not been loaded" in error or "GLFW" in error:
        advice = f"MUJOCO_GL={backend or 'unset (glfw)'} needs a display; set MUJOCO_GL=egl (or osmesa)"
    elif "PYOPENGL_PLATFORM" in error:
        advice = f"PYOPENGL_PLATFORM contradicts MUJOCO_GL={backend}; unset PYOPENGL_PLATFORM"
    elif backend in DEBIAN_PACKAGES:
        advice = f"MUJOCO_GL={backend} failed; check `{install_hint(backend)}`" + _other_backend_hint(backend)
    else:
        advice = f"MUJOCO_GL={backend or 'unset'} failed; use MUJOCO_GL=egl (`{install_hint('egl')}`)"
    return f"{advice} [{error.strip().splitlines()[-1] if error.strip() else 'no error text'}]"


def describe(backend: str, info: Mapping[str, str]) -> str:
    """Formats a backend name and its OpenGL strings as "egl (llvmpipe (...), Mesa/X.org)".

    Args:
        backend: the ``MUJOCO_GL`` value.
        info: ``renderer`` and ``vendor`` strings from :func:`current_context_info` (may be empty).
    """
    details = ", ".join(v for v in (info.get("renderer"), info.get("vendor")) if v)
    return f"{backend} ({details})" if details else backend


def probe_backend(backend: str, timeout: float = 60.0) -> str:
    """Renders one tiny frame in a fresh interpreter with ``MUJOCO_GL=backend``.

    The backend is fixed per process when mujoco is imported, so testing another one needs a subprocess
    (about one second).

    Args:
        backend: the ``MUJOCO_GL`` value to try.
        timeout: seconds before the probe counts as failed.

    Returns:
        A description such as "egl (llvmpipe (LLVM 15.0.6, 256 bits), Mesa/X.org)".

    Raises:
        RenderBackendError: the backend does not work; the message says what to install.
    """
    env = dict(os.environ, MUJOCO_GL=backend)
    if env.get("PYOPENGL_PLATFORM", "").lower() not in ("", backend):
        del env["PYOPENGL_PLATFORM"]
    try:
        done = subprocess.run(
            [sys.executable, "-c", _PROBE_SCRIPT], env=env, capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired as err:
        raise RenderBackendError(
            f"MUJOCO_GL={backend}: a 16x16 test render took over {timeout:.0f} s"
        ) from err
    if done.returncode != 0:
        raise RenderBackendError(f"MUJOCO_GL={backend}: " + diagnose(backend, done.stderr))
    lines = done.stdout.strip().splitlines()
    return describe(backend, json.loads(lines[-1]) if lines else {})


def resolve_backend(environ: MutableMapping[str, str] = os.environ, timeout: float = 60.0) -> str:
    """Finds a working backend by probing in subprocesses, and sets ``MUJOCO_GL`` to it.

    For a parent process (CLI, batch runner) before it starts workers, which inherit ``MUJOCO_GL``. The user's
    ``MUJOCO_GL`` (as it was before :func:`select_backend` filled in a default) is the only one tried; unset,
    EGL then OSMesa.

    Args:
        environ: the environment to read and update.
        timeout: seconds allowed to each probe.

    Returns:
        The working backend's description.

    Raises:
        RenderBackendError: nothing works; the message names every backend tried and its packages.
    """
    if environ is os.environ and _choice is not None:
        requested = _choice.requested
    else:
        requested = environ.get("MUJOCO_GL", "").strip().lower()
    choice = choose_backend({**environ, "MUJOCO_GL": requested})
    if choice.requested and choice.problem:
        raise RenderBackendError(choice.problem)
    candidates = [choice.requested] if choice.requested else list(HEADLESS_BACKENDS)
    failures = []
    for name in candidates:
        try:
            description = probe_backend(name, timeout)
        except RenderBackendError as err:
            failures.append(str(err))
            continue
        environ["MUJOCO_GL"] = name
        if environ.get("PYOPENGL_PLATFORM", "").lower() not in ("", name):
            del environ["PYOPENGL_PLATFORM"]
        return description
    raise RenderBackendError("no off-screen OpenGL backend works; tried " + "; ".join(failures))


def require_backend() -> str:
    """Checks in this process that rendering works, once, and describes the backend.

    Imports mujoco (after :func:`select_backend`) and renders one 16x16 frame, then asks OpenGL for its
    renderer and vendor strings.

    Returns:
        A description such as "egl (llvmpipe (LLVM 15.0.6, 256 bits), Mesa/X.org)".

    Raises:
        RenderBackendError: rendering cannot work here; the message says what was tried and what to install.
    """
    global _description
    if _description is not None:
        return _description
    choice = select_backend()
    if choice.problem:
        raise RenderBackendError(choice.problem)
    try:
        import mujoco

        model = mujoco.MjModel.from_xml_string(_PROBE_XML)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        with mujoco.Renderer(model, 16, 16) as renderer:
            renderer.update_scene(data)
            renderer.render()
            info = current_context_info()
    except Exception as err:  # OpenGL fails in many ways (AttributeError, FatalError, ...): name the fix
        raise RenderBackendError(
            f"MUJOCO_GL={choice.name}: " + diagnose(choice.name, f"{type(err).__name__}: {err}")
        ) from err
    _description = describe(choice.name, info)
    return _description


def current_context_info() -> dict[str, str]:
    """Asks the current OpenGL context for ``GL_RENDERER`` and ``GL_VENDOR``.

    Returns:
        ``{"renderer": ..., "vendor": ...}``, or an empty dict when there is no current context or no
        PyOpenGL.
    """
    try:
        from OpenGL import GL

        return {
            "renderer": GL.glGetString(GL.GL_RENDERER).decode(),
            "vendor": GL.glGetString(GL.GL_VENDOR).decode(),
        }
    except Exception:  # no current context, or PyOpenGL without GL: the backend name alone will do
        return {}


def exit_unless_backend_works() -> str:
    """For the CLI: returns the backend description, or exits with status 2 and the reason on stderr.

    When ``MUJOCO_GL`` is unset and mujoco is not imported yet, EGL and then OSMesa are probed in subprocesses
    first, so that a broken EGL falls back to OSMesa.

    Returns:
        The description of the working backend.
    """
    global _choice
    try:
        choice = select_backend()
        if "mujoco" not in sys.modules and not choice.requested:
            # select_backend() chose the default from libraries alone; let the probes pick what really works.
            resolve_backend()
            _choice = BackendChoice(os.environ["MUJOCO_GL"], "")
        return require_backend()
    except RenderBackendError as err:
        print(f"socialmdp: cannot render off-screen: {err}", file=sys.stderr)
        raise SystemExit(2) from err


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m socialmdp.video.gl``.

    Args:
        argv: command-line arguments without the program name.

    Returns:
        0 when rendering works (exit status 2 is raised through SystemExit otherwise).
    """
    parser = argparse.ArgumentParser(prog="python -m socialmdp.video.gl", description=__doc__)
    parser.add_argument(
        "--check", action="store_true", help="render a test frame; exit 2 with advice if it fails"
    )
    args = parser.parse_args(argv)
    if not args.check:
        choice = select_backend()
        print(f"MUJOCO_GL={choice.name}" + (f" (problem: {choice.problem})" if choice.problem else ""))
        return 0
    print(exit_unless_backend_works())
    return 0


select_backend()

if __name__ == "__main__":
    raise SystemExit(main())
