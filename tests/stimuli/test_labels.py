"""Does each rendered stimulus show its label: the check reads the video's own trajectory."""

import json
import os
import shutil

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from socialmdp.inference.experiments.signature_runs import paper_cases, run_all  # noqa: E402
from socialmdp.inference.experiments.signatures import runs_needed, verdicts  # noqa: E402
from socialmdp.planning.nested import PlannerConfig  # noqa: E402
from socialmdp.scenarios import paper_scenario  # noqa: E402
from socialmdp.settings import RenderSettings, ScenarioChoice  # noqa: E402
from socialmdp.stimuli import labels  # noqa: E402
from socialmdp.stimuli.batch import run_batch, sha256_file  # noqa: E402
from socialmdp.stimuli.stimulus import scenario_jobs, stimulus_settings  # noqa: E402
from tests.stimuli.test_render_cli import parser  # noqa: E402

pytestmark = pytest.mark.render

CONFIG = PlannerConfig(horizon=2)  # cheap decisions: these tests are about what is judged, not how well
STEPS = 3
SETTINGS = stimulus_settings(RenderSettings(camera="top", width=160, height=128, preset="fast"),
                             planner=CONFIG, steps=STEPS)
NUMBER = 35  # both robots exchange: two social robots to judge, each with its own counterpart
MEASURES = ("robot", "holds", "identical", "d_own", "d_partner", "helps", "hinders")


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    out = tmp_path_factory.mktemp("set")
    jobs = scenario_jobs([ScenarioChoice(number=NUMBER)], SETTINGS)
    summary = run_batch(jobs, out, workers=0, progress=False, check_backend=False)
    assert summary.ok, summary.failed
    return out


def discrete_verdicts(folder):
    cases = paper_cases([paper_scenario(NUMBER)])
    episodes = run_all(runs_needed(k for _, k in cases), CONFIG, seed=0, steps=STEPS, out=folder)
    return cases, episodes, verdicts(cases, episodes)


def copy_set(rendered, tmp_path):
    out = tmp_path / "set"
    shutil.copytree(rendered, out, ignore=shutil.ignore_patterns(labels.CHECK_DIR))
    return out


def test_a_stimulus_is_judged_as_socialmdp_signatures_judges_the_same_scenario(rendered, tmp_path):
    (check,) = labels.check_stimuli(copy_set(rendered, tmp_path))
    cases, episodes, expected = discrete_verdicts(tmp_path / "discrete")
    (stem,) = json.loads((rendered / "manifest.json").read_text())["jobs"]
    stimulus = labels.sidecar_episode(json.loads((rendered / stem["sidecar"]).read_text()))
    # The physics carried out every step as planned, so the video's episode is the discrete one ...
    assert (stimulus.cells == episodes[cases[0][1]].cells).all()
    # ... and both robots get the verdicts `socialmdp signatures` gives.
    assert [[getattr(v, m) for m in MEASURES] for v in check.verdicts] == \
        [[getattr(v, m) for m in MEASURES] for v in expected]
    assert check.label == "yellow exchange, red exchange" and check.shows == all(v.holds for v in expected)


def test_the_check_reads_the_videos_trajectory_not_a_rerun(rendered, tmp_path):
    """A sidecar whose steps are yellow's neutral counterpart's must be judged as acting as neutral."""
    out = copy_set(rendered, tmp_path)
    (entry,) = json.loads((out / "manifest.json").read_text())["jobs"]
    labels.check_stimuli(out)  # runs both counterparts into the run store
    sidecar_path = out / entry["sidecar"]
    sidecar = json.loads(sidecar_path.read_text())
    runs = out / labels.CHECK_DIR / "runs"
    stored = [json.loads(p.read_text())["trajectory"] for p in runs.glob("*.json")]  # the run store's entries
    (document,) = [d for d in stored if d["scenario"]["yellow"]["social"] == "neutral"]
    sidecar["steps"] = [{**mine, "cells": theirs["cells"], "actions": theirs["actions"]}
                        for mine, theirs in zip(sidecar["steps"], document["steps"], strict=True)]
    sidecar["final_cells"] = document["final_cells"]
    sidecar_path.write_text(json.dumps(sidecar))
    manifest = json.loads((out / "manifest.json").read_text())  # as if rendered so: the manifest agrees
    manifest["jobs"][0]["sidecar_sha256"] = sha256_file(sidecar_path)
    (out / "manifest.json").write_text(json.dumps(manifest))
    (check,) = labels.check_stimuli(out)
    yellow = next(v for v in check.verdicts if v.robot == "yellow")
    assert yellow.identical and not yellow.holds and not check.shows
    assert "yellow exchange does NOT show (acts as when neutral)" in check.line()


def test_the_report_has_a_line_per_stimulus_and_a_row_per_robot(rendered, tmp_path):
    out = copy_set(rendered, tmp_path)
    checks = labels.check_stimuli(out)
    md = (out / labels.CHECK_DIR / "stimuli.md").read_text()
    rows = (out / labels.CHECK_DIR / "stimuli.csv").read_text().splitlines()
    assert f"{sum(c.shows for c in checks)} of 1 stimuli" in md and checks[0].stem in md
    assert len(rows) == 1 + 2  # header, yellow, red


def test_check_command_exit_status_says_whether_every_video_shows(rendered, tmp_path, capsys):
    out = copy_set(rendered, tmp_path)
    args = parser().parse_args(["check", str(out), "--workers", "1"])
    status = args.func(args)
    shows = all(c.shows for c in labels.check_stimuli(out))
    assert status == (0 if shows else 1)
    assert "stimuli show the interaction of every social robot" in capsys.readouterr().out


def test_check_refuses_a_folder_without_stimuli(tmp_path):
    args = parser().parse_args(["check", str(tmp_path)])
    with pytest.raises(ValueError, match="manifest.json"):
        args.func(args)
    args = parser().parse_args(["check", str(tmp_path / "nowhere")])
    with pytest.raises(ValueError, match="not a folder"):
        args.func(args)


def test_a_sidecar_without_a_scenario_is_refused():
    with pytest.raises(ValueError, match="'scenario'"):
        labels.sidecar_episode({"steps": []})


def test_stimuli_that_are_the_same_video_under_two_labels_are_named(rendered, tmp_path):
    out = copy_set(rendered, tmp_path)
    manifest = json.loads((out / "manifest.json").read_text())
    (entry,) = manifest["jobs"]
    twin = {**entry, "id": "twin", "sidecar": "twin.json"}
    shutil.copy(out / entry["sidecar"], out / "twin.json")
    manifest["jobs"].append(twin)
    (out / "manifest.json").write_text(json.dumps(manifest))
    first, second = labels.check_stimuli(out)
    assert first.same_as == ("twin",) and second.same_as == (entry["id"],)
    assert "the same trajectory as twin" in first.line()


def test_an_exchanger_that_never_pushes_the_others_object_does_not_show_an_exchange():
    """Its signature may hold by the partner's distance alone (random-0-12, scenario 35); a viewer sees no
    exchange, so the stimulus check says it does not show, and why."""
    from socialmdp.inference.experiments.signatures import Verdict, expectation
    from socialmdp.rewards import SocialGoal as S
    from socialmdp.stimuli.labels import StimulusCheck

    def verdict(robot, helps):
        return Verdict(label="35", robot=robot, social=S.EXCHANGE, partner=S.EXCHANGE, level=2,
                       same_goal=False, expected=expectation(S.EXCHANGE, S.EXCHANGE, False, 2), d_own=-2,
                       d_partner=-4, helps=helps, hinders=0, helps_neutral=0, hinders_neutral=0,
                       identical=False, holds=True)

    check = StimulusCheck("s35", "yellow exchange, red exchange", (verdict("yellow", 0), verdict("red", 2)))
    assert not check.shows
    assert check.line() == ("s35: yellow exchange does NOT show (its signature holds, but it never pushes "
                            "an object of the other's goal toward the other's landmark); red exchange shows")
    assert StimulusCheck("s35", "", (verdict("yellow", 1), verdict("red", 2))).shows


def test_a_sidecar_copied_from_another_stimulus_is_refused_not_judged(rendered, tmp_path, capsys):
    """Scenario 7's sidecar over scenario 35's must not be judged as 35's: the manifest's sha256 says so."""
    from socialmdp.cli import main

    out = copy_set(rendered, tmp_path)
    (entry,) = json.loads((out / "manifest.json").read_text())["jobs"]
    sidecar = json.loads((out / entry["sidecar"]).read_text())
    sidecar["scenario"]["yellow"]["social"] = "cooperation"  # another stimulus's label, a valid sidecar
    (out / entry["sidecar"]).write_text(json.dumps(sidecar))
    capsys.readouterr()
    assert main(["check", str(out), "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and entry["id"] in err[0] and "sha256 differs from the manifest" in err[0], err
    assert not (out / labels.CHECK_DIR).exists()


@pytest.mark.parametrize("missing", ["file", "sidecar"])
def test_a_missing_video_or_sidecar_is_one_line(rendered, tmp_path, capsys, missing):
    from socialmdp.cli import main

    out = copy_set(rendered, tmp_path)
    (entry,) = json.loads((out / "manifest.json").read_text())["jobs"]
    (out / entry[missing]).unlink()
    capsys.readouterr()
    assert main(["check", str(out), "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{entry[missing]!r} is missing" in err[0], err


def test_only_the_stimuli_asked_for_are_judged(rendered, tmp_path):
    """A command judges the videos it made, not others an earlier selection left in the same folder."""
    out = copy_set(rendered, tmp_path)
    manifest = json.loads((out / "manifest.json").read_text())
    (entry,) = manifest["jobs"]
    manifest["jobs"].append({**entry, "id": "earlier", "sidecar": "earlier.json"})
    shutil.copy(out / entry["sidecar"], out / "earlier.json")
    (out / "manifest.json").write_text(json.dumps(manifest))
    assert [c.stem for c in labels.check_stimuli(out)] == [entry["id"], "earlier"]
    assert [c.stem for c in labels.check_stimuli(out, stems=[entry["id"], "failed"])] == [entry["id"]]
