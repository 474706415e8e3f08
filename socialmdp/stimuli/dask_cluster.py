"""Batch jobs on a Dask cluster: one task per video, on a LocalCluster or a scheduler on other machines.

The runner (:func:`socialmdp.stimuli.batch.run_batch` with ``scheduler=``) stays the only writer of the
manifest: workers render a video, its sidecar and previews into the shared output folder (atomically, as in
the local pool) and send back the manifest entry, with SHA-256 and timings; the runner records it. So
resuming works from any machine that sees the folder: a finished video is one whose files match its entry.

Workers are processes (``processes=True``) with one thread each, so each renders in its own process and makes
its own OpenGL context per video (an EGL context does not cross a fork or a thread). Dask spawns its worker
processes (``distributed.worker.multiprocessing-method`` is "spawn" by default), which re-import
``__main__``: a script that starts a batch keeps it under ``if __name__ == "__main__":``.

Several machines::

    dask scheduler --port 8786                                   # on one machine
    dask worker tcp://HOST:8786 --nworkers 2 --nthreads 1         # on each machine, in the repository
    socialmdp render --all --levels 1,2 --scheduler tcp://HOST:8786 --out /shared/renders

Failures: a job that raises is run again ``retries`` times (``Client.submit(retries=...)``); a worker that
dies (crash, kill, out of memory) is replaced by its nanny and Dask reschedules its job elsewhere, up to
``distributed.scheduler.allowed-failures`` (3) deaths, then reports it failed (``KilledWorker``). A job
killed mid-video leaves only a ``.partial`` file, which the retry overwrites and the runner removes.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the runner imports this module: no import back at run time
    from socialmdp.stimuli.batch import Finisher, Job, JobRunner

#: What ``scheduler=`` takes for a cluster made on this machine for one run.
LOCAL = "local"
#: Protocols of a Dask scheduler's address.
PROTOCOLS = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
#: How long the runner tries to reach a scheduler before it says it cannot.
CONNECT_TIMEOUT = "10s"


def check_scheduler(scheduler: str) -> str:
    """Refuses an address that is neither "local" nor like tcp://HOST:8786 (checked before any work).

    Raises:
        ValueError: naming the address and the form it should have.
    """
    from urllib.parse import urlsplit

    if scheduler == LOCAL:
        return scheduler
    form = "'local' or an address like tcp://HOST:8786"
    try:
        parts = urlsplit(scheduler)
        port = parts.port
    except ValueError:
        raise ValueError(f"--scheduler {scheduler!r} must be {form} (bad port)") from None
    if parts.scheme not in PROTOCOLS or not (parts.hostname or parts.scheme == "inproc"):
        raise ValueError(f"--scheduler {scheduler!r} must be {form} (protocols: {', '.join(PROTOCOLS)})")
    if parts.scheme in ("tcp", "tls") and port is None:
        raise ValueError(f"--scheduler {scheduler!r} names no port; e.g. {parts.scheme}://{parts.hostname}:8786")
    return scheduler


def _run_on_worker(run: JobRunner, job: Job) -> dict[str, Any]:
    """The Dask task: runs one job in the worker's process and names the worker in its entry."""
    entry = run(job)
    entry["host"] = socket.gethostname()
    entry["pid"] = os.getpid()
    return entry


@contextlib.contextmanager
def client_for(scheduler: str, workers: int | None = None) -> Any:
    """A Dask client: of a new LocalCluster of ``workers`` processes ("local"), or of a running scheduler.

    Raises:
        ValueError: ``scheduler`` is neither "local" nor an address like "tcp://HOST:8786", or the scheduler
            cannot be reached within `CONNECT_TIMEOUT`.
    """
    from distributed import Client, LocalCluster

    if scheduler == LOCAL:
        n = workers or os.cpu_count() or 1
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                          silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
            yield client
        return
    check_scheduler(scheduler)
    try:
        # Its connection attempts are logged on the way (dozens of lines): the one line below says it all.
        with _quiet("distributed"):
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as err:
        raise ValueError(f"--scheduler {scheduler}: cannot reach it within {CONNECT_TIMEOUT} ({err}); is "
                         "`dask scheduler` running there, and the port open?") from None
    with client:
        yield client


@contextlib.contextmanager
def _quiet(name: str):
    """Silences the ``name`` logger below CRITICAL within the block."""
    log = logging.getLogger(name)
    level = log.level
    log.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        log.setLevel(level)


def run_on_dask(
    todo: Sequence[Job],
    run: JobRunner,
    finish: Finisher,
    scheduler: str,
    *,
    workers: int | None = None,
    retries: int = 2,
    describe: Callable[[BaseException], str] = repr,
) -> None:
    """Submits one task per job and records each as it completes.

    Args:
        todo: jobs to run.
        run: runs one job and returns its manifest entry (picklable).
        finish: called in this process with each job's entry or error.
        scheduler: "local" or a scheduler's address.
        workers: processes of a local cluster (default one per core).
        retries: re-runs of a job that raised.
        describe: turns a job's exception into the error text given to ``finish``.

    On Ctrl-C or SIGTERM the tasks are cancelled (a local cluster is shut down with its workers; on a remote
    one a video under way finishes but is not recorded, so a resumed run redoes it) and the exception
    goes on.
    """
    from distributed import as_completed

    with client_for(scheduler, workers) as client:
        futures = {}
        try:
            for job in todo:
                # pure=False: the same job submitted again (a resumed run) is run, not looked up.
                future = client.submit(_run_on_worker, run, job, key=f"render-{job.stem}-{job.fingerprint()}",
                                       retries=retries, pure=False)
                futures[future] = job
            for future in as_completed(futures):
                job = futures[future]
                try:
                    entry = future.result()
                except Exception as err:
                    finish(job, None, describe(err))
                else:
                    finish(job, entry, None)
        except BaseException:
            client.cancel(list(futures), force=True)
            raise
