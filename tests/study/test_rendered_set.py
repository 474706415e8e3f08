"""A study from a set `socialmdp render` really made (its sidecars and manifest as written today): the reader
finds each step's question time and the swap's roles, and the study builds."""

import json
import os
import subprocess
import sys

import pytest

from socialmdp.study.build import StudyOptions, build_study
from socialmdp.study.stimulus_set import read_stimulus_set
from tests.study.conftest import NO_JSPSYCH, jspsych_installed

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    out = tmp_path_factory.mktemp("rendered")
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    done = subprocess.run([sys.executable, "-m", "socialmdp.cli", "render", "--scenario", "6", "--steps", "2",
                           "--variants", "swap", "--encoding", "web", "--size", "160x128", "--workers", "0",
                           "--lead-seconds", "0.5", "--out", str(out)],
                          capture_output=True, text=True, timeout=300, env=env)
    if done.returncode != 0 and "OpenGL" in done.stderr + done.stdout:
        pytest.skip(f"no off-screen OpenGL: {done.stderr.strip().splitlines()[-1]}")
    assert done.returncode == 0, done.stderr[-2000:]
    return out


def test_the_question_times_are_the_sidecars_step_ends(rendered):
    videos = {v.id: v for v in read_stimulus_set(rendered)}
    assert set(videos) == {"s06_y2_r2_stage", "s06_y2_r2_stage_swap"}
    for v in videos.values():
        side = json.loads((rendered / f"{v.id}.json").read_text())
        assert v.steps == len(side["steps"]) == 2
        for k, step in enumerate(side["steps"]):
            assert v.pauses[k] == pytest.approx((step["last_frame"] + 0.5) / side["video"]["fps"], abs=1e-6)
            assert v.pauses[k] > step["onset"]
        assert v.pauses[0] < side["steps"][1]["onset"]
        assert v.pauses[0] > 0.5  # after the lead
        assert v.scenario == 6 and v.goals == ("construction_site", "tree")   # the paper's landmark goals
    assert videos["s06_y2_r2_stage_swap"].roles == ("red", "yellow")


@pytest.mark.skipif(not jspsych_installed(), reason=NO_JSPSYCH)
def test_a_study_builds_from_the_rendered_set(rendered, tmp_path):
    out = build_study(rendered, tmp_path / "study", StudyOptions(lists=2))
    study = json.loads((out / "study.json").read_text())
    assert sorted(sum(study["lists"], [])) == ["s06_y2_r2_stage", "s06_y2_r2_stage_swap"]
