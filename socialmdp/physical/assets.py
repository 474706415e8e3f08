"""The one loader for the MJCF files under ``models/``: every model path is resolved and checked here."""

from __future__ import annotations

import hashlib
import importlib.util
from functools import lru_cache
from pathlib import Path

import mujoco


def _models_dir() -> Path:
    """The repository's top-level ``models/`` in a source checkout (or an editable install); in an installed
    wheel, the copy shipped as the package data ``socialmdp.models`` (``setup.py`` maps it there)."""
    source = Path(__file__).resolve().parents[2] / "models"
    if source.is_dir():
        return source
    spec = importlib.util.find_spec("socialmdp.models")
    if spec is not None and spec.submodule_search_locations:
        return Path(next(iter(spec.submodule_search_locations)))
    return source  # missing: model_path names it


MODELS_DIR = _models_dir()
"""The ``models/`` folder (robots, objects, landmarks, obstacles, arena, tabletop)."""


@lru_cache(maxsize=1)
def physical_inputs_digest() -> str:
    """16 hex digits of the SHA-256 over what a physical run depends on beyond its settings: every file
    under ``models/`` but the READMEs (the MJCF, meshes, textures) and the controllers' gains
    (`controllers.factory.GAINS_FILE`), each with its name. Stored physical runs and rendered videos carry
    it, so that a new physics step or gain makes them run again instead of being reused."""
    from controllers.factory import GAINS_FILE

    files = sorted((p.relative_to(MODELS_DIR).as_posix(), p) for p in MODELS_DIR.rglob("*")
                   if p.is_file() and p.suffix != ".md")
    digest = hashlib.sha256()
    for name, path in [*files, ("controllers/gains.toml", GAINS_FILE)]:
        digest.update(name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def model_path(*parts: str) -> Path:
    """The path of a file under ``models/``, checked to exist.

    Args:
        *parts: Path components below ``models/``, e.g. ``("objects", "axe.xml")``.

    Returns:
        The absolute path.

    Raises:
        FileNotFoundError: naming the full path that does not exist.
    """
    path = MODELS_DIR.joinpath(*parts)
    if not path.is_file():
        raise FileNotFoundError(
            f"model file {str(path)!r} does not exist (models folder: {str(MODELS_DIR)!r})")
    return path


def load_spec(*parts: str) -> mujoco.MjSpec:
    """Parse a model file under ``models/`` into a fresh, editable `mujoco.MjSpec`.

    Each call returns a new spec, so one file can be attached several times (``MjSpec.attach`` consumes
    the child it attaches).

    Raises:
        FileNotFoundError: naming the path, when the file does not exist.
        ValueError: naming the path and MuJoCo's message, when the file does not parse.
    """
    path = model_path(*parts)
    try:
        return mujoco.MjSpec.from_file(str(path))
    except Exception as error:  # MuJoCo raises a bare ValueError/mujoco.FatalError with its own text.
        raise ValueError(f"cannot parse model file {str(path)!r}: {error}") from error


def arena_spec() -> mujoco.MjSpec:
    """``models/arena/arena.xml``: floor, lights, cameras, wall and cell-line classes."""
    return load_spec("arena", "arena.xml")


def robot_spec(robot: str = "diffdrive") -> mujoco.MjSpec:
    """``models/robots/<robot>/<robot>.xml``."""
    return load_spec("robots", robot, f"{robot}.xml")


def object_spec(name: str) -> mujoco.MjSpec:
    """``models/objects/<name>.xml`` for ``name`` in ``axe``, ``log``, ``bucket``."""
    return load_spec("objects", f"{name}.xml")


def landmark_spec(name: str) -> mujoco.MjSpec:
    """``models/landmarks/<name>.xml`` for ``name`` in ``tree``, ``construction_site``."""
    return load_spec("landmarks", f"{name}.xml")


def obstacle_spec(name: str) -> mujoco.MjSpec:
    """``models/obstacles/<name>.xml`` for ``name`` in ``cone`` (what a layout's ``#`` cell holds)."""
    return load_spec("obstacles", f"{name}.xml")
