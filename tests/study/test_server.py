"""The pilot server: serves the study, stores each complete submission once and atomically, refuses the rest
with 400 (or 409 for a second one) and stores nothing, and keeps data/ private."""

import json
import urllib.error
import urllib.request

import pytest

from tests.study.conftest import answers_csv


@pytest.fixture
def server(served):
    return served


def post(url: str, body: bytes) -> tuple[int, dict]:
    req = urllib.request.Request(url, data=body, method="POST", headers={"Content-Type": "text/csv"})
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


def get(url: str) -> tuple[int, bytes]:
    try:
        with urllib.request.urlopen(url, timeout=10) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def test_a_submission_is_stored_once_and_never_overwritten(server, study):
    text = answers_csv(study, "P001", 3)
    status, reply = post(f"{server}/submit?participant=P001", text.encode())
    assert status == 201 and reply == {"stored": "data/P001.csv"}
    assert (study / "data" / "P001.csv").read_text() == text
    status, reply = post(f"{server}/submit?participant=P001", answers_csv(study, "P001", 2).encode())
    assert status == 409 and "already submitted" in reply["error"]
    assert (study / "data" / "P001.csv").read_text() == text
    status, body = get(f"{server}/summary")
    assert status == 200
    assert json.loads(body) == {"finished": ["P001"], "count": 1, "per_list": {"1": 0, "2": 0, "3": 1},
                                "lists": 3}


@pytest.mark.parametrize("participant, edit, message", [
    ("P001", lambda t: t.replace(",91,", ",250,", 1), "outside the scale"),
    ("P001", lambda t: "\n".join(t.splitlines()[:-2]) + "\n", "missing steps"),
    ("P001", lambda t: "not,a,study\n1,2,3\n", "missing column"),
    ("../../evil", lambda t: t, "is not valid"),
    ("", lambda t: t, "is not valid"),
    ("P002", lambda t: t, "participant P001 in the submission of P002"),
])
def test_a_malformed_submission_is_refused_with_400_and_nothing_is_stored(server, study, participant, edit,
                                                                           message):
    status, reply = post(f"{server}/submit?participant={participant}",
                         edit(answers_csv(study, "P001", 1)).encode())
    assert status == 400 and message in reply["error"]
    assert list((study / "data").iterdir()) == []


def test_the_study_is_served_and_the_data_folder_is_not(server, study):
    (study / "data" / "P009.csv").write_text("secret")
    status, body = get(f"{server}/index.html")
    assert status == 200 and b"plugin-video-steps.js" in body
    status, body = get(f"{server}/lib/jspsych/jspsych.js")
    assert status == 200 and b"initJsPsych" in body
    for spelling in ("data/P009.csv", "data/", "data", "%64ata/P009.csv", "/data/P009.csv",
                     "videos/../data/P009.csv", "data/./P009.csv"):
        status, body = get(f"{server}/{spelling}")
        assert status == 403 and b"secret" not in body, spelling
