"""Batch rendering: jobs in worker processes, a manifest of finished videos, resume, a progress bar."""

from __future__ import annotations

import contextlib
import ctypes
import functools
import hashlib
import json
import multiprocessing
import os
import resource
import signal
import sys
import threading
import time
import traceback
from collections import Counter, deque
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

from socialmdp.command import warn
from socialmdp.run_store import record_digest
from socialmdp.stimuli import dask_cluster
from socialmdp.stimuli import previews as previews_module
from socialmdp.video import gl
from socialmdp.video.mp4 import partial_path, write_json_atomic
from socialmdp.video.variants import variant_stem

#: Version of the manifest layout.
MANIFEST_SCHEMA_VERSION = 1
#: Name of the manifest in the output folder.
MANIFEST_NAME = "manifest.json"
#: Lock file that keeps two runners out of one folder.
LOCK_NAME = ".batch.lock"

#: A job's work: ``fn(video_path, sidecar_path, **params) -> frames written`` (or a mapping with ``frames``
#: and ``timings``, seconds by stage, which go into the manifest entry, and ``variants``, stem -> frames of
#: the variant videos it wrote beside its own, each with its sidecar). It must write both files
#: through the atomic writers of :mod:`socialmdp.video.mp4`, and be importable by name (module level),
#: since workers are started with "spawn" (an EGL context does not survive ``fork``).
JobFunction = Callable[..., int]


@dataclass(frozen=True)
class Job:
    """One video to make.

    Attributes:
        stem: unique output name without suffix: the job writes ``<stem>.mp4`` and ``<stem>.json``.
        fn: module-level function, called as ``fn(video_path, sidecar_path, **params)``, returning the number
            of frames written.
        params: keyword arguments of ``fn``, picklable; JSON-like values make the best fingerprints.
        variants: names of the variants ``fn`` writes beside its video, as ``<stem>_<variant>.mp4`` and
            ``.json`` (``socialmdp.video.variants``); each gets its own manifest entry.
    """

    stem: str
    fn: JobFunction
    params: Mapping[str, Any] = field(default_factory=dict)
    variants: tuple[str, ...] = ()

    def fingerprint(self) -> str:
        """Returns a digest of the function's name and the parameters (with `Settings.record`, the key the run
        store names runs by: `socialmdp.run_store.record_digest`): a change means the video is redone."""
        spec = {"fn": f"{self.fn.__module__}.{self.fn.__qualname__}", "params": dict(self.params)}
        if self.variants:
            spec["variants"] = list(self.variants)
        return record_digest(spec)


@dataclass(frozen=True)
class BatchSummary:
    """What a batch run did.

    Attributes:
        done: stems rendered by this run, in completion order.
        skipped: stems already finished (files present, hashes matching the manifest).
        failed: stem -> error text, for jobs that raised or whose worker died.
        manifest: path of the manifest.
        seconds: wall time of the run.
    """

    done: tuple[str, ...]
    skipped: tuple[str, ...]
    failed: Mapping[str, str]
    manifest: Path
    seconds: float

    @property
    def ok(self) -> bool:
        """True when no job failed."""
        return not self.failed


def sha256_file(path: Path, chunk: int = 1 << 20) -> str:
    """Returns the hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        while block := handle.read(chunk):
            digest.update(block)
    return digest.hexdigest()


def _outputs(out_dir: Path, stem: str) -> tuple[Path, Path]:
    return out_dir / f"{stem}.mp4", out_dir / f"{stem}.json"


def _preview_paths(out_dir: Path, stem: str) -> tuple[Path, Path]:
    return (out_dir / f"{stem}{previews_module.POSTER_SUFFIX}",
            out_dir / f"{stem}{previews_module.STRIP_SUFFIX}")


def _check_jobs(jobs: Sequence[Job]) -> None:
    seen: set[str] = set()
    for job in jobs:
        stem = job.stem
        if not stem or "/" in stem or "\\" in stem or stem.startswith(".") or ".partial" in stem:
            raise ValueError(
                f"job stem {stem!r} must be a plain file name (no '/', no leading '.', no '.partial')"
            )
        if stem == Path(MANIFEST_NAME).stem:
            raise ValueError(f"job stem {stem!r} would overwrite the manifest")
        if stem in seen:
            raise ValueError(
                f"job stem {stem!r} appears twice; stems name the output files and must be unique"
            )
        seen.add(stem)


class ManifestError(ValueError):
    """A damaged ``manifest.json``: not JSON (cut short, overwritten), or not the layout this runner
    writes."""


#: What every manifest entry names.
ENTRY_NAMES = ("id", "file", "sidecar")


def load_manifest(out_dir: Path) -> dict[str, dict[str, Any]]:
    """Reads ``manifest.json`` of a batch folder.

    Returns:
        Entries by job id; empty when there is no manifest yet.

    Raises:
        ManifestError: (a ValueError) naming the file: it is not JSON, not a manifest, or an entry lacks its
            id, file or sidecar.
        ValueError: the manifest has another schema version (a folder of another version of this package).
    """
    path = Path(out_dir) / MANIFEST_NAME
    if not path.exists():
        return {}
    try:
        payload = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ManifestError(f"{path} is not a manifest: not JSON ({err})") from None
    if not isinstance(payload, dict):
        raise ManifestError(f"{path} is not a manifest: a JSON {type(payload).__name__}, not an object")
    jobs = payload.get("jobs")
    if not isinstance(jobs, list):
        raise ManifestError(f"{path} is not a manifest: no 'jobs' list")
    if payload.get("schema_version") != MANIFEST_SCHEMA_VERSION:
        raise ValueError(
            f"{path}: schema_version {payload.get('schema_version')!r}, expected {MANIFEST_SCHEMA_VERSION}"
        )
    for i, entry in enumerate(jobs):
        if not (isinstance(entry, dict) and all(isinstance(entry.get(k), str) for k in ENTRY_NAMES)):
            raise ManifestError(f"{path}: jobs[{i}] is not an entry (it needs 'id', 'file' and 'sidecar')")
    return {entry["id"]: entry for entry in jobs}


def _load_or_set_aside(out_dir: Path) -> dict[str, dict[str, Any]]:
    """The manifest's entries; a damaged manifest is renamed ``manifest.json.damaged`` (kept for a look) and
    the set starts afresh: a video it listed is rendered again, since nothing else says it is complete."""
    try:
        return load_manifest(out_dir)
    except ManifestError as err:
        aside = out_dir / f"{MANIFEST_NAME}.damaged"
        os.replace(out_dir / MANIFEST_NAME, aside)
        warn(f"{err}; kept as {aside.name}, and every video is rendered again")
        return {}


def _write_manifest(out_dir: Path, entries: Mapping[str, Mapping[str, Any]]) -> None:
    payload = {"schema_version": MANIFEST_SCHEMA_VERSION, "jobs": [entries[k] for k in sorted(entries)]}
    write_json_atomic(out_dir / MANIFEST_NAME, payload)


def _files_match(out_dir: Path, stem: str, entry: Mapping[str, Any] | None) -> bool:
    if entry is None:
        return False
    video, sidecar = _outputs(out_dir, stem)
    if not (video.is_file() and sidecar.is_file()):
        return False
    if "poster" in entry and not all(p.is_file() for p in _preview_paths(out_dir, stem)):
        return False
    return sha256_file(video) == entry.get("sha256") and sha256_file(sidecar) == entry.get("sidecar_sha256")


def job_stems(job: Job) -> list[str]:
    """The stems a job writes: its own, then one per variant (``<stem>_mirror``, ...)."""
    return [job.stem, *(variant_stem(job.stem, v) for v in job.variants)]


def is_finished(out_dir: Path, job: Job, entry: Mapping[str, Any] | None,
                entries: Mapping[str, Mapping[str, Any]] | None = None) -> bool:
    """Tells whether a job's videos and sidecars (its variants' too) exist and match their manifest entries
    (hashes and fingerprint)."""
    if entry is None or entry.get("config") != job.fingerprint():
        return False
    others = entries or {}
    return all(_files_match(out_dir, stem, entry if stem == job.stem else others.get(stem))
               for stem in job_stems(job))


def _remove_job_partials(out_dir: Path, job: Job) -> None:
    for stem in job_stems(job):
        for path in (*_outputs(out_dir, stem), *_preview_paths(out_dir, stem)):
            partial_path(path).unlink(missing_ok=True)


def _remove_partials(out_dir: Path, jobs: Sequence[Job]) -> None:
    for job in jobs:
        _remove_job_partials(out_dir, job)
    for name in (MANIFEST_NAME, previews_module.CONTACT_SHEET_NAME):
        partial_path(out_dir / name).unlink(missing_ok=True)


def _remove_unlisted(out_dir: Path, jobs: Sequence[Job], entries: dict[str, dict[str, Any]]) -> None:
    """Removes the finished-looking files of interrupted jobs that their manifest entries do not list.

    A job interrupted between two of its renames (its video in place, its sidecar or poster not yet; or all
    its files, but no manifest entry) leaves complete files that nothing lists. Files that match their entry
    (an earlier video made with other settings, which this run would have replaced) are kept; an entry whose
    files were replaced is dropped from the manifest.
    """
    dropped = False
    for job in jobs:
        for stem in job_stems(job):
            if _files_match(out_dir, stem, entries.get(stem)):
                continue
            for path in (*_outputs(out_dir, stem), *_preview_paths(out_dir, stem)):
                path.unlink(missing_ok=True)
            dropped |= entries.pop(stem, None) is not None
    if dropped:
        _write_manifest(out_dir, entries)


class Terminated(SystemExit):
    """Raised by SIGTERM (in the runner and in its workers), so that ``with`` blocks remove partial files.

    A SystemExit with code 143 (128 + SIGTERM): uncaught, the process ends with that status and no traceback,
    as if killed by the signal, but only after the clean-up a Ctrl-C gets.
    """


def _on_sigterm(signum: int, frame: Any) -> None:
    raise Terminated(128 + signum)


@contextlib.contextmanager
def sigterm_unwinds() -> Iterator[None]:
    """Within the block SIGTERM raises :class:`Terminated` instead of ending the process on the spot.

    Only the main thread can set signal handlers; elsewhere the block changes nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


class _InterruptLatch:
    """Remembers a Ctrl-C, even where Python swallows the KeyboardInterrupt its handler raises.

    A SIGINT that lands in an at-fork hook (``logging._releaseLock`` runs in one whenever a subprocess is
    started, e.g. ffmpeg for a poster) or a finaliser raises there, and Python prints "Exception ignored in
    ..." and goes on: the render would finish with exit status 0. The latch makes the run stop at the next
    job boundary instead (`check`).
    """

    def __init__(self) -> None:
        self.hit = False

    def handler(self, signum: int, frame: Any) -> None:
        self.hit = True
        raise KeyboardInterrupt

    def check(self) -> None:
        """Raises KeyboardInterrupt if a Ctrl-C came (again, if it was swallowed)."""
        if self.hit:
            raise KeyboardInterrupt


@contextlib.contextmanager
def _sigint_latch() -> Iterator[_InterruptLatch]:
    """Within the block Ctrl-C also sets the latch it yields (only where SIGINT has Python's default handler,
    in the main thread: an ignored or custom SIGINT is left alone)."""
    latch = _InterruptLatch()
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield latch
        return
    signal.signal(signal.SIGINT, latch.handler)
    try:
        yield latch
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)


#: True in a batch worker process (set by its initializer).
_IN_WORKER = False


def _init_worker(parent_pid: int) -> None:
    global _IN_WORKER
    _IN_WORKER = True
    # Ctrl-C reaches the whole process group: only the parent acts on it, and stops workers with SIGTERM.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _on_sigterm)
    if sys.platform.startswith("linux"):
        # A parent killed outright (SIGKILL) cannot stop its workers: have the kernel send SIGTERM instead,
        # so that no orphan keeps rendering into the folder that the next run resumes.
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # 1 = PR_SET_PDEATHSIG
    if os.getppid() != parent_pid:
        os._exit(1)  # the parent died before prctl took effect


def _kill_children() -> None:
    """SIGKILL this process's child processes (Linux: read from /proc) and reap them."""
    children: set[int] = set()
    with contextlib.suppress(OSError):
        for task in Path("/proc/self/task").iterdir():
            children.update(int(pid) for pid in (task / "children").read_text().split())
    for pid in children:
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)


def _run_job(job: Job, out_dir: Path, with_previews: bool = True) -> dict[str, Any]:
    """Runs one job in a worker and returns its manifest entry (with its poster and step strip)."""
    video, sidecar = _outputs(out_dir, job.stem)
    start, cpu_start = time.perf_counter(), _cpu_seconds()
    try:
        result = job.fn(video, sidecar, **job.params)
    except Terminated:
        if not _IN_WORKER:
            raise  # in the runner's own process: its clean-up runs on the way up
        # The job's writers have removed their partial files on the way up, but a SIGTERM that lands while
        # a writer starts its encoder leaves that encoder behind, unknown to the writer: it would outlive
        # this worker and write its partial file after the runner's clean-up. Stop it, then clean up here.
        _kill_children()
        _remove_job_partials(out_dir, job)
        os._exit(143)
    seconds = time.perf_counter() - start
    details = result if isinstance(result, Mapping) else {"frames": result}
    frames, timings = details.get("frames"), details.get("timings")
    missing = [p.name for p in (video, sidecar) if not p.is_file()]
    if missing:
        raise RuntimeError(
            f"job {job.stem}: {job.fn.__qualname__} returned without writing {', '.join(missing)}"
        )
    if not isinstance(frames, int) or frames <= 0:
        raise RuntimeError(
            f"job {job.stem}: {job.fn.__qualname__} returned {frames!r}, expected the frame count"
        )
    entry = {
        "id": job.stem,
        "file": video.name,
        "sidecar": sidecar.name,
        "frames": frames,
        "sha256": sha256_file(video),
        "sidecar_sha256": sha256_file(sidecar),
        "seconds": round(seconds, 3),
        "config": job.fingerprint(),
    }
    if timings is not None:
        entry["timings"] = {name: round(float(value), 3) for name, value in timings.items()}
    if with_previews:
        start = time.perf_counter()
        poster, strip = previews_module.write_previews(video, sidecar, openings=details.get("openings"))
        entry.update(poster=poster.name, strip=strip.name,
                     preview_seconds=round(time.perf_counter() - start, 3))
    variants = details.get("variants") or {}
    if variants:
        entry["variants"] = [_variant_entry(out_dir, job, stem, n, with_previews)
                             for stem, n in variants.items()]
    entry["cpu_seconds"] = round(_cpu_seconds() - cpu_start, 3)
    return entry


def _cpu_seconds() -> float:
    """User and system seconds of this process and of its finished children (the encoder, the previews'
    decoder): a job's CPU, unlike its wall time, does not grow with what else the machine runs."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _variant_entry(out_dir: Path, job: Job, stem: str, frames: int, with_previews: bool) -> dict[str, Any]:
    """The manifest entry of a variant a job wrote beside its video (``<stem>.mp4`` and ``.json``)."""
    video, sidecar = _outputs(out_dir, stem)
    missing = [p.name for p in (video, sidecar) if not p.is_file()]
    if missing:
        raise RuntimeError(f"job {job.stem}: variant {stem} lacks {', '.join(missing)}")
    entry: dict[str, Any] = {"id": stem, "variant_of": job.stem, "file": video.name, "sidecar": sidecar.name,
                             "frames": int(frames), "sha256": sha256_file(video),
                             "sidecar_sha256": sha256_file(sidecar), "config": job.fingerprint()}
    if with_previews:
        poster, strip = previews_module.write_previews(video, sidecar)
        entry.update(poster=poster.name, strip=strip.name)
    return entry


class ProgressBar:
    """A one-line progress bar on a terminal; one line per finished job elsewhere (logs, pipes)."""

    def __init__(self, total: int, stream: TextIO | None = None, width: int = 30) -> None:
        """Starts the clock.

        Args:
            total: number of jobs to run (skipped ones excluded).
            stream: where to write; default ``sys.stderr``.
            width: characters of the bar.
        """
        self.total = total
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.count = 0
        self.failed = 0
        self.start = time.perf_counter()
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def line(self, last: str = "") -> str:
        """Returns the bar's text, e.g. ``[#######------] 3/8 12 s, ETA 20 s  s03``."""
        elapsed = time.perf_counter() - self.start
        filled = int(self.width * self.count / self.total) if self.total else self.width
        eta = (
            f", ETA {elapsed / self.count * (self.total - self.count):.0f} s"
            if 0 < self.count < self.total
            else ""
        )
        failed = f", {self.failed} failed" if self.failed else ""
        bar = "#" * filled + "-" * (self.width - filled)
        return f"[{bar}] {self.count}/{self.total} {elapsed:.0f} s{eta}{failed}  {last}".rstrip()

    def advance(self, stem: str, ok: bool = True) -> None:
        """Counts one finished (or failed) job and redraws."""
        self.count += 1
        self.failed += not ok
        text = self.line(stem if ok else f"{stem} FAILED")
        self.stream.write(f"\r{text}\x1b[K" if self.tty else text + "\n")
        self.stream.flush()

    def close(self) -> None:
        """Ends the bar's line on a terminal."""
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


class FolderBusy(ValueError):
    """Another runner is writing to the folder: a user's mistake (one line and exit status 2 on the command
    line), and nothing of the folder is touched."""


@contextlib.contextmanager
def _folder_lock(out_dir: Path) -> Iterator[None]:
    """Holds ``.batch.lock`` of ``out_dir`` for the block and removes it after.

    Raises:
        FolderBusy: another process holds it.
    """
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock, one runner per folder is then the user's care
        yield
        return
    path = out_dir / LOCK_NAME
    while True:
        handle = open(path, "a")  # noqa: SIM115 (held for the block); "a": never truncates another's lock
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            raise FolderBusy(f"another render is writing to {out_dir} (it holds {path}); wait for it to end, "
                             "or give another --out") from None
        # The runner that held it may have removed it between our open and our lock: lock the file that is
        # there now, or two runners would each hold a lock of their own.
        with contextlib.suppress(FileNotFoundError):
            if os.stat(path).st_ino == os.fstat(handle.fileno()).st_ino:
                break
        handle.close()
    try:
        yield  # the kernel releases the lock when this process ends, however it ends
    finally:
        path.unlink(missing_ok=True)
        handle.close()


def _stop_workers(workers: Sequence[multiprocessing.process.BaseProcess], timeout: float) -> None:
    for proc in workers:
        if proc.is_alive():
            proc.terminate()  # SIGTERM: the job unwinds and its writers remove their partial files
    deadline = time.monotonic() + timeout
    for proc in workers:
        proc.join(max(0.0, deadline - time.monotonic()))
        if proc.is_alive():
            proc.kill()
            proc.join()


def run_batch(
    jobs: Sequence[Job],
    out_dir: str | os.PathLike[str],
    *,
    workers: int | None = None,
    progress: bool | TextIO = True,
    check_backend: bool = True,
    previews: bool = True,
    scheduler: str | None = None,
    retries: int = 2,
) -> BatchSummary:
    """Makes every job's video and sidecar in ``out_dir``, skipping those already finished.

    A job counts as finished when the manifest has its entry, its fingerprint (function and parameters) is
    unchanged and the files' SHA-256 match; anything else is redone. Partial files left by a killed run are
    removed first. The manifest is rewritten atomically after each finished job, so a run killed at any point
    loses at most the jobs in flight. On Ctrl-C or SIGTERM the workers are stopped (their partial files
    removed), the manifest keeps what finished, and KeyboardInterrupt (or :class:`Terminated`, exit status
    143) is raised again.

    Args:
        jobs: the jobs, with unique stems.
        out_dir: output folder (created if needed); one runner at a time (a lock file enforces it).
        workers: worker processes (spawn context); default ``os.cpu_count()``, at most one per job to run;
            0 runs the jobs in this process, one after the other (for debugging).
        progress: True for a bar on stderr, False for none, or a text stream to write it to.
        check_backend: before starting workers, find a working OpenGL backend by a probe render in a
            subprocess and pass it to the workers through ``MUJOCO_GL`` (about a second); raises
            ``gl.RenderBackendError`` when there is none.
        previews: after each video, write its poster and step strip (:mod:`socialmdp.stimuli.previews`),
            and at the end the batch's ``contact_sheet.png``.
        scheduler: None for the local process pool (``workers``); "local" for a Dask ``LocalCluster`` of
            ``workers`` processes made for this run; or a Dask scheduler's address, "tcp://HOST:8786", whose
            workers see ``out_dir`` under the same path (a shared folder). One Dask task per video; see
            :mod:`socialmdp.stimuli.dask_cluster`.
        retries: with Dask, times a job that raised is run again (a worker that died is replaced and its
            job rescheduled by Dask itself, up to ``distributed.scheduler.allowed-failures`` times).

    Returns:
        What was done, skipped and failed.

    Raises:
        ValueError: duplicate or unusable stems.
        FolderBusy: another runner holds the folder (a ValueError).
        ValueError: the folder's manifest has another schema version. (A damaged manifest is set aside as
            ``manifest.json.damaged``, with a warning, and the set rendered afresh.)
        gl.RenderBackendError: no OpenGL backend works (with ``check_backend``).
        KeyboardInterrupt: the run was interrupted (after cleaning up).
        Terminated: the run got SIGTERM (after cleaning up).
    """
    _check_jobs(jobs)
    out = Path(out_dir)
    with _made_for_the_run(out):
        return _run_batch(jobs, out, workers=workers, progress=progress, check_backend=check_backend,
                          previews=previews, scheduler=scheduler, retries=retries)


@contextlib.contextmanager
def _made_for_the_run(out: Path) -> Iterator[None]:
    """Makes ``out`` (and its parents) for the block; a folder it made is removed again if the run fails
    before writing anything into it (an unreachable scheduler, no OpenGL), so a refusal leaves nothing."""
    missing = []
    probe = out
    while not probe.exists() and probe != probe.parent:
        missing.append(probe)
        probe = probe.parent
    out.mkdir(parents=True, exist_ok=True)
    try:
        yield
    except BaseException:
        for folder in missing:  # innermost first; stops at the first that holds something
            try:
                folder.rmdir()
            except OSError:
                break
        raise


def _run_batch(jobs: Sequence[Job], out: Path, *, workers: int | None, progress: bool | TextIO,
               check_backend: bool, previews: bool, scheduler: str | None, retries: int) -> BatchSummary:
    """`run_batch` in a folder that exists."""
    start = time.perf_counter()
    with sigterm_unwinds(), _sigint_latch() as interrupted, _folder_lock(out):
        _remove_partials(out, jobs)
        entries = _load_or_set_aside(out)
        todo = [job for job in jobs if not is_finished(out, job, entries.get(job.stem), entries)]
        todo_stems = {job.stem for job in todo}
        skipped = tuple(job.stem for job in jobs if job.stem not in todo_stems)
        changed = [job.stem for job in todo if job.stem in entries
                   and entries[job.stem].get("config") != job.fingerprint()]
        if changed:
            warn(f"{len(changed)} video(s) of {out} were made with other settings and are rendered again, "
                 f"replacing them: {', '.join(changed[:3])}{', ...' if len(changed) > 3 else ''}")
        if todo and check_backend:
            gl.resolve_backend()
        stream = None if progress is False else (sys.stderr if progress is True else progress)
        bar = ProgressBar(len(todo), stream) if stream is not None else None
        done: list[str] = []
        failed: dict[str, str] = {}

        def finish(job: Job, entry: dict[str, Any] | None, error: str | None) -> None:
            if entry is not None:
                for variant in entry.get("variants", ()):
                    entries[variant["id"]] = variant
                entries[job.stem] = {**entry, "variants": [v["id"] for v in entry.get("variants", ())]}
                _write_manifest(out, entries)
                done.append(job.stem)
            else:
                entries.pop(job.stem, None)
                failed[job.stem] = error or "unknown error"
            if bar is not None:
                bar.advance(job.stem, ok=entry is not None)
            interrupted.check()  # a Ctrl-C that Python swallowed while the job ran stops the run here

        run = functools.partial(_run_job, out_dir=out, with_previews=previews)
        try:
            if not todo:
                pass
            elif scheduler is not None:
                dask_cluster.run_on_dask(todo, run, finish, scheduler, workers=workers, retries=retries,
                                         describe=error_text)
            elif workers == 0:
                _run_serially(todo, run, finish)
            else:
                def after_death(job: Job) -> None:
                    _stop_stray_writers(out, job)
                    _remove_job_partials(out, job)

                _run_in_pool(todo, run, min(workers or os.cpu_count() or 1, len(todo)), finish, after_death)
            interrupted.check()  # swallowed during the last job: still an interrupted run
        except (KeyboardInterrupt, Terminated):
            _remove_partials(out, todo)
            _remove_unlisted(out, [job for job in todo if job.stem not in done], entries)
            raise
        finally:
            if bar is not None:
                bar.close()
        if previews:
            previews_module.write_contact_sheet(out, [job.stem for job in jobs if job.stem in entries])
    return BatchSummary(tuple(done), skipped, failed, out / MANIFEST_NAME, time.perf_counter() - start)


def error_text(err: BaseException) -> str:
    """The last line of an exception's report, e.g. ``RuntimeError: no scene today``."""
    last = traceback.format_exception_only(type(err), err)[-1].strip()
    return last


#: ``run(job) -> manifest entry``: :func:`_run_job` bound to the output folder; picklable.
JobRunner = Callable[[Job], dict[str, Any]]
#: ``finish(job, entry, error)``: records a finished job (entry) or a failed one (error text).
Finisher = Callable[[Job, "dict[str, Any] | None", "str | None"], None]


def _run_serially(todo: Sequence[Job], run: JobRunner, finish: Finisher) -> None:
    for job in todo:
        try:
            entry = run(job)
        except Exception as err:
            finish(job, None, error_text(err))
        else:
            finish(job, entry, None)


#: Times a job's worker may die while the job runs alone before the job is reported failed.
ALONE_DEATHS = 2


def _run_in_pool(todo: Sequence[Job], run: JobRunner, workers: int, finish: Finisher,
                 after_death: Callable[[Job], None] = lambda job: None) -> None:
    """Runs the jobs on ``workers`` spawned processes, one job per worker at a time.

    A worker that dies (a crash, ``kill -9``, the out-of-memory killer) breaks the whole pool, and the pool
    cannot say which job killed it. So only the jobs that were running are affected: each is run again in a
    new pool, alone, one after the other, which tells the job that kills its worker from the others; a job
    whose worker dies while it runs alone `ALONE_DEATHS` times is reported failed, and the other jobs go on.
    ``after_death(job)`` cleans up after a job whose worker died, before it runs again.
    """
    before = set(multiprocessing.active_children())
    queue: deque[Job] = deque(todo)
    suspects: deque[Job] = deque()  # were running when a worker died: each runs again, alone
    deaths: Counter[str] = Counter()
    executor: ProcessPoolExecutor | None = None
    pending: dict[Future[dict[str, Any]], Job] = {}
    try:
        while queue or suspects or pending:
            if executor is None:
                executor = ProcessPoolExecutor(max_workers=workers,
                                               mp_context=multiprocessing.get_context("spawn"),
                                               initializer=_init_worker, initargs=(os.getpid(),))
            if suspects:
                if not pending:
                    job = suspects.popleft()
                    pending[executor.submit(run, job)] = job
            else:
                while queue and len(pending) < workers:
                    job = queue.popleft()
                    pending[executor.submit(run, job)] = job
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            broken = [job for future in finished if (job := _record(future, pending.pop(future), finish))]
            if not broken:
                continue
            # The pool is broken: every job still in flight fails the same way (or finished just before).
            finished, _ = wait(pending)
            broken += [job for future in finished if (job := _record(future, pending.pop(future), finish))]
            executor.shutdown(wait=True)
            executor = None
            for job in broken:
                after_death(job)
            if len(broken) == 1:  # it ran alone: its own worker died
                (job,) = broken
                deaths[job.stem] += 1
                if deaths[job.stem] >= ALONE_DEATHS:
                    finish(job, None, f"its worker process died {deaths[job.stem]} times while it ran alone "
                                      "(a crash, a kill or out of memory)")
                    continue
            suspects.extend(broken)
    except BaseException:
        # No Future.cancel() here: the executor's manager thread marks every pending future broken once the
        # workers are gone, and on a cancelled one that raises InvalidStateError, whose traceback it prints.
        _stop_workers([p for p in multiprocessing.active_children() if p not in before], timeout=10.0)
        if executor is not None:
            executor.shutdown(wait=False)
        raise
    if executor is not None:
        executor.shutdown(wait=True)


def _record(future: Future[dict[str, Any]], job: Job, finish: Finisher) -> Job | None:
    """Records a finished future's job (entry or error); returns the job when its worker died instead."""
    try:
        entry = future.result()
    except BrokenProcessPool:
        return job
    except Exception as err:
        finish(job, None, error_text(err))
    else:
        finish(job, entry, None)
    return None


def _stop_stray_writers(out_dir: Path, job: Job) -> None:
    """Kills encoders still writing a job's partial files after its worker died (Linux: from /proc).

    A worker killed outright cannot stop its ffmpeg, which finishes the partial video on its own; the job's
    next attempt would write the same file. Only processes whose command line names one of the job's partial
    files are touched.
    """
    partials = [partial_path(p) for stem in job_stems(job) for p in _outputs(out_dir, stem)]
    names = {str(name) for p in partials for name in (p, p.absolute(), p.resolve())}  # ffmpeg's is absolute
    with contextlib.suppress(OSError):
        for proc in Path("/proc").iterdir():
            if not proc.name.isdigit() or int(proc.name) == os.getpid():
                continue
            with contextlib.suppress(OSError):
                args = (proc / "cmdline").read_bytes().split(b"\0")
                if any(a.decode(errors="replace") in names for a in args):
                    os.kill(int(proc.name), signal.SIGKILL)
