"""Reading a rendered set: question times from the sidecars' steps, robot roles of a swap, and every bad set
refused with one line."""

import json
import shutil

import pytest

from socialmdp.study.stimulus_set import read_stimulus_set
from tests.study.conftest import FPS, FRAMES_PER_STEP, write_set


def test_the_set_gives_each_video_its_pauses_roles_and_goals(stimulus_set):
    videos = {v.id: v for v in read_stimulus_set(stimulus_set)}
    assert len(videos) == 6
    v = videos["s01_y2_r2_stage"]
    # after step k the middle of its last frame: frames 5 and 11 at 30 fps
    expected = ((FRAMES_PER_STEP - 0.5) / FPS, (2 * FRAMES_PER_STEP - 0.5) / FPS)
    assert v.pauses == pytest.approx(expected, abs=1e-6)
    assert v.steps == 2 and v.scenario == 1 and v.variant == "original" and v.original == v.id
    assert v.roles == ("yellow", "red")
    assert v.goals == ("construction_site", "tree")
    swap = videos["s01_y2_r2_stage_swap"]
    assert swap.variant == "swap" and swap.original == "s01_y2_r2_stage"
    assert swap.roles == ("red", "yellow") and swap.role_of("yellow") == "red"
    assert videos["s01_y2_r2_stage_mirror"].roles == ("yellow", "red")


def test_a_swap_reads_the_levels_of_the_original_robots(tmp_path):
    folder = write_set(tmp_path / "set", scenarios=(3,), steps=1, variants=("swap",))
    side = json.loads((folder / "s03_y2_r2_stage_swap.json").read_text())
    side["agents"]["red"]["level"] = 1  # shown red = the original yellow
    (folder / "s03_y2_r2_stage_swap.json").write_text(json.dumps(side))
    _rehash(folder)
    swap = {v.id: v for v in read_stimulus_set(folder)}["s03_y2_r2_stage_swap"]
    assert swap.levels == (1, 2)


def _rehash(folder):
    import hashlib
    manifest = json.loads((folder / "manifest.json").read_text())
    for job in manifest["jobs"]:
        job["sidecar_sha256"] = hashlib.sha256((folder / job["sidecar"]).read_bytes()).hexdigest()
    (folder / "manifest.json").write_text(json.dumps(manifest))


@pytest.fixture
def copy(stimulus_set, tmp_path):
    out = tmp_path / "set"
    shutil.copytree(stimulus_set, out)
    return out


def test_no_manifest_is_refused(copy):
    (copy / "manifest.json").unlink()
    with pytest.raises(ValueError, match="has no manifest.json: not a rendered stimulus set"):
        read_stimulus_set(copy)


def test_a_missing_sidecar_is_refused(copy):
    (copy / "s02_y2_r2_stage_mirror.json").unlink()
    with pytest.raises(ValueError, match="lists sidecar 's02_y2_r2_stage_mirror.json', which is missing"):
        read_stimulus_set(copy)


def test_a_sidecar_that_does_not_match_its_manifest_hash_is_refused(copy):
    path = copy / "s01_y2_r2_stage.json"
    path.write_text(path.read_text().replace('"number": 1', '"number": 5'))
    with pytest.raises(ValueError, match="sidecar .*s01_y2_r2_stage.json does not match its sha256"):
        read_stimulus_set(copy)


def test_a_video_that_does_not_match_its_manifest_hash_is_refused(copy):
    with open(copy / "s02_y2_r2_stage_swap.mp4", "ab") as f:
        f.write(b"\0")
    with pytest.raises(ValueError, match="video .*s02_y2_r2_stage_swap.mp4 does not match its sha256"):
        read_stimulus_set(copy)


def test_an_archive_encoding_is_refused(copy):
    path = copy / "s01_y2_r2_stage.json"
    side = json.loads(path.read_text())
    side["video"]["encoding"]["name"] = "archive"
    path.write_text(json.dumps(side))
    _rehash(copy)
    with pytest.raises(ValueError, match="encoded 'archive', not for the web"):
        read_stimulus_set(copy)


def test_a_sidecar_without_step_onsets_is_refused(copy):
    path = copy / "s01_y2_r2_stage.json"
    side = json.loads(path.read_text())
    for s in side["steps"]:
        del s["onset"]
    path.write_text(json.dumps(side))
    _rehash(copy)
    with pytest.raises(ValueError, match="has no step onsets"):
        read_stimulus_set(copy)
