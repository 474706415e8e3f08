"""Atomic file writes: a file appears under its final name only when it is complete.

One mechanism for every writer in the package (trajectories, evaluation results, sidecars,
manifests, stills): write to a temporary file in the same folder (so the rename is atomic),
rename it over the final name, and remove the temporary file on any failure, Ctrl-C included.
Files get the mode a plain ``open()`` would give them (0666 less the user's umask), not the 0600 of
``tempfile.mkstemp``, so a trajectory is as readable as the video beside it.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np


def current_umask() -> int:
    """Returns the process's umask without changing it (from /proc where it can, else by setting it back)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def default_file_mode() -> int:
    """Mode of a new file under the current umask: ``0o666 & ~umask`` (0644 under the usual 022)."""
    return 0o666 & ~current_umask()


def replace_durably(tmp: Path, final: Path) -> None:
    """Flush ``tmp`` to disk, then rename it over ``final``."""
    with open(tmp, "rb") as handle:
        os.fsync(handle.fileno())
    os.replace(tmp, final)


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], None], *, tmp: Path | None = None,
                 durable: bool = False) -> Path:
    """Call ``write(temporary_path)``, then move the result to ``path``.

    Args:
        path: The final file name; its folder is created.
        write: Writes the whole file at the path it is given.
        tmp: The temporary name (default: a unique name in the same folder that keeps the
            extension, since some writers pick the format from it).
        durable: fsync before the rename.

    Returns:
        ``path`` as a Path.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if tmp is None:
        fd, name = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp" + path.suffix, dir=path.parent)
        os.fchmod(fd, default_file_mode())  # mkstemp makes 0600 whatever the umask says
        os.close(fd)
        tmp = Path(name)
    try:
        write(tmp)
        if durable:
            replace_durably(tmp, path)
        else:
            os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _to_json(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"value of type {type(value).__name__} is not JSON-serialisable: {value!r}")


def write_json_atomic(path: str | os.PathLike[str], data: Any, *, tmp: Path | None = None,
                      durable: bool = False, allow_nan: bool = True) -> Path:
    """Write ``data`` as indented JSON atomically; numpy arrays and scalars become lists and numbers.

    The text is made before anything touches the disk, so a value that cannot be written
    (TypeError, or ValueError for NaN with ``allow_nan=False``) leaves nothing behind.
    """
    text = json.dumps(data, indent=1, default=_to_json, allow_nan=allow_nan) + "\n"
    return atomic_write(path, lambda p: p.write_text(text, encoding="utf-8"), tmp=tmp, durable=durable)
