"""``socialmdp study`` and ``evaluate --human-ratings STUDY/data``: what they write, and bad input as one
line, exit status 2, nothing half-written."""

import json
import shutil

import pytest

from socialmdp.cli import main
from tests.study.conftest import NO_JSPSYCH, answers_csv, jspsych_installed

pytestmark = pytest.mark.skipif(not jspsych_installed(), reason=NO_JSPSYCH)


def test_the_study_folder_is_self_contained(stimulus_set, tmp_path, capsys):
    out = tmp_path / "study"
    assert main(["study", "--stimuli", str(stimulus_set), "--out", str(out), "--lists", "3"]) == 0
    printed = capsys.readouterr().out
    assert "6 videos (2 originals), 3 lists of 2 videos, 4 questions per participant" in printed
    assert {p.name for p in (out / "lib" / "jspsych").iterdir()} == {
        "jspsych.js", "jspsych.css", "plugin-html-button-response.js", "plugin-instructions.js",
        "plugin-preload.js", "plugin-call-function.js"}
    assert len(list((out / "videos").glob("*.mp4"))) == 6
    page = (out / "index.html").read_text()
    assert "http" not in page.replace("http-equiv", "")  # no CDN: every script is a file of the study
    for name in ("consent.html", "instructions.html", "config.js", "lists/list_03.json"):
        assert (out / name).is_file()
    study = json.loads((out / "study.json").read_text())
    assert study["software"]["jspsych"] == "8.3.0"
    assert json.loads((out / "lists" / "list_02.json").read_text()) == study["lists"][1]
    assert [p for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_own_consent_and_instructions_pages_replace_the_templates(stimulus_set, tmp_path):
    consent = tmp_path / "mine.html"
    consent.write_text("<p>Our ethics board says yes.</p>")
    out = tmp_path / "study"
    assert main(["study", "--stimuli", str(stimulus_set), "--out", str(out), "--consent", str(consent),
                 "--save", "jatos"]) == 0
    assert (out / "consent.html").read_text() == consent.read_text()
    assert '<script src="jatos.js"></script>' in (out / "index.html").read_text()


def _broken(stimulus_set, tmp_path, how):
    bad = tmp_path / "bad"
    shutil.copytree(stimulus_set, bad)
    if how == "manifest":
        (bad / "manifest.json").unlink()
    elif how == "sidecars":
        for p in bad.glob("*.json"):
            if p.name != "manifest.json":
                p.unlink()
    elif how == "hash":
        side = bad / "s02_y2_r2_stage.json"
        side.write_text(side.read_text() + " ")
    return bad


@pytest.mark.parametrize("how, message", [
    ("manifest", "has no manifest.json: not a rendered stimulus set"),
    ("sidecars", "lists sidecar 's01_y2_r2_stage.json', which is missing"),
    ("hash", "s02_y2_r2_stage.json does not match its sha256 in manifest.json"),
])
def test_a_bad_set_is_one_line_exit_2_and_nothing_written(stimulus_set, tmp_path, capsys, how, message):
    bad = _broken(stimulus_set, tmp_path, how)
    out = tmp_path / "study"
    assert main(["study", "--stimuli", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists() and [p for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_a_study_is_never_written_over_another(stimulus_set, tmp_path, capsys):
    out = tmp_path / "study"
    out.mkdir()
    (out / "data.csv").write_text("keep me")
    assert main(["study", "--stimuli", str(stimulus_set), "--out", str(out)]) == 2
    assert "exists and is not an empty folder" in capsys.readouterr().err
    assert [p.name for p in out.iterdir()] == ["data.csv"]


EVALUATE = ["evaluate", "--scenarios", "1,2", "--steps", "2", "--observers", "social_mdp", "--no-targets",
            "--curves", "1,2"]


def test_a_bad_submission_in_the_data_folder_stops_evaluate_with_one_line(study, tmp_path, capsys):
    (study / "data" / "P001.csv").write_text(answers_csv(study, "P001", 1).replace(",92,", ",170,", 1))
    assert main([*EVALUATE, "--human-ratings", str(study / "data"), "--out", str(tmp_path / "ev")]) == 2
    err = capsys.readouterr().err
    assert "P001.csv line" in err and "outside the scale 0-100" in err and err.count("\n") == 1
    assert not (tmp_path / "ev" / "human_ratings_discrete.csv").exists()


def test_a_study_of_longer_videos_than_the_evaluated_episodes_is_refused(study, tmp_path, capsys):
    (study / "data" / "P001.csv").write_text(answers_csv(study, "P001", 1))
    args = [a if a != "2" else "1" for a in EVALUATE]  # --steps 1
    assert main([*args, "--human-ratings", str(study / "data"), "--out", str(tmp_path / "ev")]) == 2
    assert "is rated at step 2, beyond its evaluated episode of 1 steps" in capsys.readouterr().err


def test_status_says_who_has_finished_and_refuses_a_bad_file(study, capsys):
    (study / "data" / "P001.csv").write_text(answers_csv(study, "P001", 2))
    assert main(["study", "status", str(study)]) == 0
    assert "1 finished (list 1: 0, list 2: 1, list 3: 0): P001" in capsys.readouterr().out
    (study / "data" / "P002.csv").write_text(answers_csv(study, "P002", 1, drop=3))
    assert main(["study", "status", str(study)]) == 2
    assert "P002.csv: missing steps" in capsys.readouterr().err
