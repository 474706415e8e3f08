"""Atomic file writes: a file appears under its final name only when it is complete.

One mechanism for every writer in the package (trajectories, evaluation results, sidecars,
manifests, stills): write to a temporary file in the same folder (so the rename is atomic),
rename it over the final name, and remove the temporary file on any failure, Ctrl-C included.
New files get the mode a plain ``open()`` would give them (0666 less the user's umask), not the 0600 of
``tempfile.mkstemp``, so a trajectory is as readable as the video beside it. Only a regular file is ever
replaced: a symlink is followed (its target is written, the link kept), an existing file keeps its mode (and,
for root, its owner), a file with several hard links is rewritten in place once the new contents are complete
(so every link sees them), and a FIFO, device node, socket or folder is refused (`output_target`).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import shutil
import stat
import tempfile
from collections.abc import Callable, Mapping, Sequence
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


_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def file_kind(mode: int) -> str:
    """What a ``st_mode`` is, in words: "a regular file", "a FIFO (named pipe)", "a character device", ..."""
    for test, name in _KINDS:
        if test(mode):
            return name
    return "a regular file" if stat.S_ISREG(mode) else "not a regular file"


def output_target(path: str | os.PathLike[str]) -> Path:
    """The file a write to ``path`` replaces: ``path``, or the file its symlinks point to.

    Raises:
        ValueError: the target exists and is not a regular file (a FIFO, a device node such as /dev/null, a
            socket, a folder): writing must not replace it, and a rename would.
    """
    path = Path(path)
    target = path
    if path.is_symlink():
        _refuse_process_links(path)
        target = Path(os.path.realpath(path))
    try:
        mode = os.stat(target).st_mode
    except (FileNotFoundError, NotADirectoryError):  # a new file (or one inside a file: the writer says so)
        return target
    if not stat.S_ISREG(mode):
        via = f" (the symlink points to {str(target)!r})" if target != path else ""
        raise ValueError(f"{str(path)!r} is {file_kind(mode)}{via}, not a regular file: give a file name")
    return target


def _refuse_process_links(path: Path) -> None:
    """Refuses a symlink chain through /proc (``/dev/stdout`` -> ``/proc/self/fd/1``): it leads to whatever a
    process has open (a redirected log, a terminal), which a rename would replace, not write."""
    hop = path
    for _ in range(40):  # the kernel's own limit on a chain
        if not hop.is_symlink():
            return
        link = Path(os.readlink(hop))
        hop = link if link.is_absolute() else hop.parent / link
        if hop.parts[1:2] == ("proc",):
            raise ValueError(f"{str(path)!r} leads to a process's open file ({hop}), not a regular file: "
                             "give a file name, or leave --out out and redirect")


def replace_durably(tmp: Path, final: Path) -> None:
    """Flush ``tmp`` to disk, then rename it over ``final``."""
    with open(tmp, "rb") as handle:
        os.fsync(handle.fileno())
    os.replace(tmp, final)


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], None], *, tmp: Path | None = None,
                 durable: bool = False) -> Path:
    """Call ``write(temporary_path)``, then move the result to ``path``.

    Args:
        path: The final file name; its folder is created. A symlink is followed; an existing file keeps its
            mode, and one with several hard links is overwritten in place (see the module docstring).
        write: Writes the whole file at the path it is given.
        tmp: The temporary name (default: a unique name in the same folder that keeps the
            extension, since some writers pick the format from it).
        durable: fsync before the rename.

    Returns:
        ``path`` as a Path.

    Raises:
        ValueError: ``path`` is (or links to) something other than a regular file (`output_target`).
    """
    path = Path(path)
    final = output_target(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    existing = final.stat() if final.exists() else None
    if tmp is None:
        fd, name = tempfile.mkstemp(prefix=final.name + ".", suffix=".tmp" + final.suffix, dir=final.parent)
        os.close(fd)
        tmp = Path(name)
    elif final != path:
        tmp = final.parent / tmp.name  # beside the file it replaces, so that the rename stays atomic
    try:
        write(tmp)
        if existing is not None and existing.st_nlink > 1:
            shutil.copyfile(tmp, final)  # the same inode: every hard link sees the new contents
            tmp.unlink()
            return path
        _take_mode(tmp, existing)
        if durable:
            replace_durably(tmp, final)
        else:
            os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _take_mode(tmp: Path, existing: os.stat_result | None) -> None:
    """Gives ``tmp`` the mode (and, as root, the owner) of the file it replaces, else the umask's mode."""
    if existing is None:
        os.chmod(tmp, default_file_mode())  # mkstemp makes 0600 whatever the umask says
        return
    os.chmod(tmp, stat.S_IMODE(existing.st_mode))
    if os.geteuid() == 0:
        with contextlib.suppress(OSError):
            os.chown(tmp, existing.st_uid, existing.st_gid)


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


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` so that a reader never sees a partial file."""
    return atomic_write(path, lambda p: p.write_text(text))


def write_csv_atomic(path: str | os.PathLike[str], rows: Sequence[Mapping[str, object]]) -> Path:
    """Write ``rows`` (at least one; the first one's keys are the header) as CSV atomically."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    return write_text_atomic(path, buf.getvalue())


def _first_existing(path: Path) -> Path:
    probe = path
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    return probe


def _check_writable_parent(path: Path, flag: str) -> None:
    holder = _first_existing(path.parent)
    if not holder.is_dir():
        raise ValueError(f"{flag} {str(path)!r} is inside {str(holder)!r}, which is a file, not a folder")
    if not os.access(holder, os.W_OK | os.X_OK):
        raise ValueError(f"{flag} {str(path)!r}: cannot write in {str(holder)!r} (read-only)")


def check_output_file(path: str | os.PathLike[str], flag: str = "--out") -> Path:
    """Refuses, naming the flag and the path, an output file that cannot be written.

    A symlink is checked at its target (the file a write follows it to); nothing but a regular file is ever
    replaced (`socialmdp.atomic.output_target`).

    Raises:
        ValueError: the path is a folder, a FIFO, a device node or a socket, lies inside a file, or its folder
            (or the file) is read-only or takes no new files (e.g. under /proc).
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{flag} {str(path)!r} is a folder; give a file name, "
                         f"e.g. {str(path / 'out.json')!r}")
    try:
        target = output_target(path)
    except ValueError as err:
        raise ValueError(f"{flag} {err}") from None
    _check_writable_parent(target, flag)
    if target.exists() and not os.access(target, os.W_OK):
        raise ValueError(f"{flag} {str(path)!r} is read-only")
    if target.parent.is_dir():
        _probe_new_file(target.parent, path, flag)
    return path


def _probe_new_file(folder: Path, path: Path, flag: str) -> None:
    """Makes and removes an empty file in ``folder``: some folders pass `os.access` and take no files
    (/proc, /sys, a read-only mount seen as root)."""
    try:
        fd, name = tempfile.mkstemp(prefix=".socialmdp-probe-", dir=folder)
    except OSError as err:
        raise ValueError(f"{flag} {str(path)!r}: cannot create a file in {str(folder)!r} "
                         f"({err.strerror})") from None
    os.close(fd)
    os.unlink(name)


def check_output_dir(path: str | os.PathLike[str], flag: str = "--out") -> Path:
    """Refuses, naming the flag and the path, an output folder that cannot be made or written.

    Raises:
        ValueError: the path is a file, lies inside a file, or the folder (or the one it would be made in)
            is read-only.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ValueError(f"{flag} {str(path)!r} is a file, not a folder")
    if path.is_dir():
        if not os.access(path, os.W_OK | os.X_OK):
            raise ValueError(f"{flag} {str(path)!r}: cannot write in it (read-only)")
        return path
    _check_writable_parent(path, flag)
    return path
