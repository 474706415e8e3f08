"""``socialmdp study serve STUDY``: a small local server for pilots.

It serves the study folder, and stores each submission (``POST /submit?participant=ID``, the CSV as the body)
as ``STUDY/data/<ID>.csv``: checked first (`socialmdp.study.data.parse_submission`; a malformed one is refused
with 400 and its one-line reason), written to a temporary file, then linked under its final name, which fails
if that name exists, so a submission appears whole or not at all and is never overwritten (409).
``GET /summary`` says who has finished; ``data/`` itself is not served.
"""

from __future__ import annotations

import contextlib
import json
import os
import sys
import tempfile
import threading
from collections import Counter
from functools import partial
from http import HTTPStatus
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

from socialmdp.atomic import default_file_mode
from socialmdp.study.data import MAX_SUBMISSION_BYTES, Study, load_study, parse_submission, submissions
from socialmdp.study.design import check_participant_id


def store_submission(study: Study, participant: str, body: bytes) -> Path:
    """Checks a submission and stores it as ``data/<participant>.csv``.

    Raises:
        ValueError: a bad id, text that is not UTF-8, or a malformed submission (the message says why).
        FileExistsError: this participant's submission is already stored.
    """
    check_participant_id(participant)
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError:
        raise ValueError("the submission is not UTF-8 text") from None
    parse_submission(text, study, participant, participant=participant)
    final = study.data_dir / f"{participant}.csv"
    if final.exists():
        raise FileExistsError(final)
    study.data_dir.mkdir(exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{participant}.", suffix=".tmp", dir=study.data_dir)
    try:
        os.fchmod(fd, default_file_mode())
        with os.fdopen(fd, "wb") as handle:
            handle.write(body)
            handle.flush()
            os.fsync(handle.fileno())
        os.link(name, final)  # atomic, and refuses an existing name: never an overwrite
    finally:
        os.unlink(name)
    return final


def summary(study: Study) -> dict:
    """Who has finished: ``{"finished": [ids], "count": n, "per_list": {list: n}, "lists": N}``."""
    done = submissions(study.data_dir, study) if study.data_dir.is_dir() else []
    per_list = Counter(s.list for s in done)
    return {"finished": [s.participant for s in done], "count": len(done),
            "per_list": {str(k): per_list.get(k, 0) for k in range(1, len(study.lists) + 1)},
            "lists": len(study.lists)}


class StudyHandler(SimpleHTTPRequestHandler):
    """Serves the study's files, ``POST /submit`` and ``GET /summary``."""

    study: Study
    lock = threading.Lock()

    def __init__(self, *args, study: Study, quiet: bool = False, **kwargs):
        self.study = study
        self.quiet = quiet
        super().__init__(*args, directory=str(study.folder), **kwargs)

    def log_message(self, format: str, *args) -> None:  # noqa: A002 (the base class's name)
        if not self.quiet:
            super().log_message(format, *args)

    def _reply(self, status: HTTPStatus, payload: dict) -> None:
        body = (json.dumps(payload) + "\n").encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def do_GET(self) -> None:
        path = urlsplit(self.path).path
        if path.rstrip("/") == "/summary":
            with self.lock:
                try:
                    self._reply(HTTPStatus.OK, summary(self.study))
                except ValueError as e:  # a file put in data/ by hand that is no submission
                    self._reply(HTTPStatus.INTERNAL_SERVER_ERROR, {"error": str(e)})
            return
        if self._in_data():
            self._reply(HTTPStatus.FORBIDDEN, {"error": "the data folder is not served"})
            return
        super().do_GET()

    def do_HEAD(self) -> None:
        if self._in_data():
            self.send_error(HTTPStatus.FORBIDDEN)
            return
        super().do_HEAD()

    def _in_data(self) -> bool:
        """Whether the request names the data folder or a file in it, however the path is spelled (the file
        the base class would serve, resolved)."""
        target = Path(self.translate_path(self.path)).resolve()
        data = self.study.data_dir.resolve()
        return target == data or data in target.parents

    def do_POST(self) -> None:
        url = urlsplit(self.path)
        if url.path != "/submit":
            self._reply(HTTPStatus.NOT_FOUND, {"error": f"no such endpoint {url.path}"})
            return
        participant = (parse_qs(url.query).get("participant") or [""])[0]
        try:
            check_participant_id(participant)
            length = int(self.headers.get("Content-Length") or "-1")
        except ValueError as e:
            self._reply(HTTPStatus.BAD_REQUEST, {"error": str(e)})
            return
        if not 0 < length <= MAX_SUBMISSION_BYTES:
            self._reply(HTTPStatus.BAD_REQUEST, {"error": f"a submission needs a Content-Length of 1 to "
                                                          f"{MAX_SUBMISSION_BYTES} bytes"})
            return
        body = self.rfile.read(length)
        with self.lock:
            try:
                path = store_submission(self.study, participant, body)
            except ValueError as e:
                self._reply(HTTPStatus.BAD_REQUEST, {"error": str(e)})
                self._note(f"refused a submission from {participant}: {e}")
                return
            except FileExistsError:
                self._reply(HTTPStatus.CONFLICT,
                            {"error": f"participant {participant} has already submitted"})
                self._note(f"refused a second submission from {participant}")
                return
            count = sum(1 for p in self.study.data_dir.glob("*.csv") if not p.name.startswith("."))
        self._reply(HTTPStatus.CREATED, {"stored": f"data/{path.name}"})
        self._note(f"stored {path.name} ({count} stored)")

    def _note(self, line: str) -> None:
        if not self.quiet:
            print(f"socialmdp study: {line}", file=sys.stderr, flush=True)


def make_server(folder: str | Path, host: str = "127.0.0.1", port: int = 8000,
                quiet: bool = False) -> ThreadingHTTPServer:
    """A server for the study in ``folder`` (``port`` 0: any free port; ``server.server_address``)."""
    study = load_study(folder)
    handler = partial(StudyHandler, study=study, quiet=quiet)
    try:
        return ThreadingHTTPServer((host, port), handler)
    except OSError as e:
        raise ValueError(f"cannot serve on {host}:{port}: {e.strerror}") from None


def serve(folder: str | Path, host: str = "127.0.0.1", port: int = 8000) -> int:
    """Serves until Ctrl-C, then prints who has finished."""
    server = make_server(folder, host, port)
    study = load_study(folder)
    bound_host, bound_port = server.server_address[:2]
    print(f"serving {folder} at http://{bound_host}:{bound_port}/index.html?participant=P001 "
          f"(submissions in {study.data_dir}; who has finished: /summary); Ctrl-C stops", flush=True)
    with contextlib.suppress(KeyboardInterrupt):
        server.serve_forever()
    server.server_close()
    done = summary(study)
    print(f"{done['count']} finished: {', '.join(done['finished']) or 'nobody yet'}")
    return 0
