"""Tests of stimulus videos: a short rendered episode, its MP4, its sidecar, and the batch job's resume."""

import json
import os
from dataclasses import replace

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import mujoco  # noqa: E402

from socialmdp.planning.nested import PlannerConfig  # noqa: E402
from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal  # noqa: E402
from socialmdp.scenarios import Scenario  # noqa: E402
from socialmdp.settings import RenderSettings  # noqa: E402
from socialmdp.stimuli import stimulus  # noqa: E402
from socialmdp.stimuli.batch import Job, run_batch  # noqa: E402
from socialmdp.stimuli.stimulus import render_stimulus, stimulus_settings  # noqa: E402
from socialmdp.video.mp4 import iter_frames, read_sidecar, read_video_info  # noqa: E402
from socialmdp.world.layout import builtin_layout  # noqa: E402

pytestmark = pytest.mark.render

#: A cheap planner: these tests are about frames, not decisions.
CONFIG = PlannerConfig(horizon=2)
SMALL_LOOK = RenderSettings(camera="top", width=160, height=128, preset="fast")
SMALL = stimulus_settings(SMALL_LOOK, planner=CONFIG)


def small_scenario(steps: int = 2) -> Scenario:
    """Both robots want the axe of the 5x5 world: they move at once, so frames must change."""
    layout = builtin_layout("small5")
    yellow = AgentType(PhysicalGoal("tree", "axe"), SocialGoal.NONE)
    red = AgentType(PhysicalGoal("construction_site", "axe"), SocialGoal.NONE)
    return Scenario(0, "small test", layout, yellow, red, levels=(1, 0), steps=steps)


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """One short episode rendered at 160x128 with the fast preset: (result, sidecar)."""
    folder = tmp_path_factory.mktemp("stimulus")
    result = render_stimulus(small_scenario(), folder / "clip.mp4", settings=SMALL)
    return result, read_sidecar(result.sidecar)


def test_video_reads_back_with_the_frames_size_and_codec_it_was_given(rendered):
    result, sidecar = rendered
    info = read_video_info(result.video)
    assert info.frames == result.frames == len(sidecar["frames"]) > 2
    assert (info.width, info.height) == (160, 128)
    assert info.codec == "h264"
    assert info.pix_fmt.startswith("yuv420p")
    assert info.fps == pytest.approx(30.0)
    assert not list(result.video.parent.glob("*.partial*"))


def test_frames_change_as_the_robots_move(rendered):
    result, _ = rendered
    frames = [f.astype(np.int16) for f in iter_frames(result.video)]
    first, last = frames[0], frames[-1]
    changed = np.abs(first - last).max(axis=2) > 40  # pixels whose colour really changed, not codec noise
    assert changed.mean() > 0.002, "the first and last frames look the same: nothing moved on screen"
    assert any(np.abs(a - b).max() > 40 for a, b in zip(frames, frames[1:], strict=False))


def test_the_previews_pictures_are_the_videos_first_frame_and_each_steps_first(rendered):
    from socialmdp.stimuli.previews import step_frames

    result, sidecar = rendered
    wanted = {0, *step_frames(sidecar)}
    assert set(result.openings) == wanted
    decoded = [f.astype(int) for f in iter_frames(result.video)]
    for index in wanted:       # each is the frame encoded there: among the nearest decoded, up to the loss
        distance = [np.abs(result.openings[index].astype(int) - frame).mean() for frame in decoded]
        assert distance[index] <= min(distance) + 0.5 and distance[index] < 6.0, index


def test_sidecar_frames_are_the_video_frames_one_to_one(rendered):
    result, sidecar = rendered
    frames = sidecar["frames"]
    assert [f["frame"] for f in frames] == list(range(result.frames))
    assert sidecar["video"]["frames"] == result.frames == 2 * 30  # two steps of 1 s at 30 fps
    times = [f["time"] for f in frames]
    assert times == sorted(times)
    for k, record in enumerate(sidecar["steps"]):
        assert (record["first_frame"], record["last_frame"], record["onset"]) == (30 * k, 30 * k + 29, k)
        in_step = frames[30 * k:30 * k + 30]
        assert {f["step"] for f in in_step} == {k} and {f["phase"] for f in in_step} == {"step"}
        # Time-lapsed, never cut: the step's first and last frames show its first and last recorded states.
        assert in_step[0]["time"] == pytest.approx(record["sim_start"], abs=1e-6)
        assert in_step[-1]["time"] == pytest.approx(record["sim_end"], abs=1e-6)
    assert sidecar["timing"]["frames_per_step"] == 30


def test_sidecar_says_what_a_lab_needs(rendered):
    _, sidecar = rendered
    assert sidecar["kind"] == stimulus.SIDECAR_KIND
    assert sidecar["agents"]["yellow"] == {"goal": "axe->tree", "social": "neutral", "level": 1}
    assert sidecar["agents"]["red"] == {"goal": "axe->construction_site", "social": "neutral", "level": 0}
    assert sidecar["seed"] == 0
    assert sidecar["render"]["camera"] == "top"
    assert sidecar["render"]["resolution"] == [160, 128]
    assert sidecar["render"]["preset"]["name"] == "fast"
    software = sidecar["software"]
    assert software["mujoco"] == mujoco.__version__ and software["numpy"] == np.__version__
    assert software["python"] and software["socialmdp"]
    assert software["gl_backend"].startswith(os.environ["MUJOCO_GL"])
    assert len(sidecar["steps"]) == 2
    for record in sidecar["steps"]:
        assert set(record["actions"]) == {"yellow", "red"}
        assert record["beliefs"]["red"] is None  # level 0 keeps no beliefs
        assert sum(record["beliefs"]["yellow"]["social"].values()) == pytest.approx(1.0)
    assert set(sidecar["frames"][0]["poses"]) == {"yellow", "red", "axe"}
    assert set(sidecar["landmarks"]) == {"tree", "construction_site"}
    json.dumps(sidecar, allow_nan=False)


def test_sidecar_poses_are_the_physical_trajectory(rendered):
    result, sidecar = rendered
    recorded = {round(f["t"], 6): f for f in result.trajectory.frames}  # the episode's own per-frame poses
    for ours in sidecar["frames"]:
        theirs = recorded[round(ours["time"], 6)]  # every video frame shows a recorded state
        assert ours["step"] == theirs["step"]
        for name, pose in theirs["poses"].items():  # theirs lag one physics step (xpos before mj_step)
            np.testing.assert_allclose(ours["poses"][name], pose, atol=0.01, err_msg=name)
    # Each step's end pose (after its last frame, at most a frame period later) is near that last frame.
    for record in sidecar["steps"]:
        last = sidecar["frames"][record["last_frame"]]["poses"]
        for name, pose in record["physical"]["poses"].items():
            assert np.hypot(last[name][0] - pose[0], last[name][1] - pose[1]) < 0.05, name


def test_step_k_starts_at_lead_plus_k_steps_and_physical_timing_is_real_time(tmp_path):
    look = replace(SMALL_LOOK, step_seconds=0.5, lead_seconds=1.0, tail_seconds=0.5)
    result = render_stimulus(small_scenario(), tmp_path / "locked.mp4",
                             settings=stimulus_settings(look, planner=CONFIG))
    sidecar = read_sidecar(result.sidecar)
    frames = sidecar["frames"]
    lead, fps, per_step = 1.0, 30, 15
    assert [f["phase"] for f in frames[:30]] == ["lead"] * 30 and frames[0]["step"] is None
    for k, record in enumerate(sidecar["steps"]):
        assert record["first_frame"] == lead * fps + k * 0.5 * fps
        assert frames[record["first_frame"]]["step"] == k and frames[record["first_frame"] - 1]["step"] != k
    assert len(frames) == 30 + 2 * per_step + 15 == read_video_info(result.video).frames
    real = render_stimulus(small_scenario(), tmp_path / "real.mp4",
                           settings=stimulus_settings(replace(SMALL_LOOK, step_seconds=None), planner=CONFIG))
    real_sidecar = read_sidecar(real.sidecar)
    times = np.array([f["time"] for f in real_sidecar["frames"]])
    # Physical timing: frame k is the physics step nearest k / fps, within half a physics step of it.
    step = real_sidecar["physics"]["timestep"]
    np.testing.assert_allclose(times, np.arange(len(times)) / 30, atol=step / 2 + 1e-9)
    assert len(real.trajectory.frames) == len(times)


def test_variants_are_written_beside_the_video_without_replanning(tmp_path, rendered):
    look = replace(SMALL_LOOK, variants=("mirror", "swap", "stage"))
    result = render_stimulus(small_scenario(), tmp_path / "clip.mp4",
                             settings=stimulus_settings(look, planner=CONFIG))
    assert set(result.variants) == {"clip_mirror", "clip_swap", "clip_stage"}
    stage = read_sidecar(tmp_path / "clip_stage.json")
    assert stage["render"]["camera"] == "stage" and stage["frames"] == read_sidecar(result.sidecar)["frames"]
    first_top, first_stage = next(iter_frames(result.video)), next(iter_frames(tmp_path / "clip_stage.mp4"))
    assert np.abs(first_top.astype(int) - first_stage).mean() > 10  # another view of the same state
    original = read_sidecar(result.sidecar)
    mirror, swap = read_sidecar(tmp_path / "clip_mirror.json"), read_sidecar(tmp_path / "clip_swap.json")
    assert mirror["variant"]["of"] == swap["variant"]["of"] == "clip"
    x, y, _ = original["frames"][10]["poses"]["yellow"]
    assert mirror["frames"][10]["poses"]["yellow"][:2] == [pytest.approx(-x), y]
    assert swap["agents"]["red"] == original["agents"]["yellow"]
    assert swap["frames"][10]["poses"]["red"] == original["frames"][10]["poses"]["yellow"]
    width = len(original["scenario"]["layout"]["map"][0])
    row, col = original["steps"][1]["cells"]["axe"]
    assert mirror["steps"][1]["cells"]["axe"] == [row, width - 1 - col]
    for a, b in zip(iter_frames(result.video), iter_frames(tmp_path / "clip_mirror.mp4"), strict=True):
        assert np.abs(a[:, ::-1].astype(int) - b).mean() < 3  # the mirror's frames are the flipped originals
    assert read_video_info(tmp_path / "clip_swap.mp4").frames == result.frames


def test_same_seed_gives_the_same_frames_and_sidecar(rendered, tmp_path):
    result, sidecar = rendered
    again = render_stimulus(small_scenario(), tmp_path / "again.mp4", settings=SMALL)
    assert again.frames == result.frames
    redo = read_sidecar(again.sidecar)
    assert redo["frames"] == sidecar["frames"] and redo["steps"] == sidecar["steps"]
    for a, b in zip(iter_frames(again.video), iter_frames(result.video), strict=True):
        np.testing.assert_array_equal(a, b)


def test_caption_is_burnt_in_only_when_asked(tmp_path, rendered):
    result, _ = rendered
    captioned = render_stimulus(small_scenario(steps=1), tmp_path / "cap.mp4",
                                settings=stimulus_settings(replace(SMALL_LOOK, caption=True), planner=CONFIG))
    plain = next(iter_frames(result.video)).astype(np.int16)
    marked = next(iter_frames(captioned.video)).astype(np.int16)
    corner = np.abs(plain[:8, :80] - marked[:8, :80]).max()
    rest = np.abs(plain[40:, :] - marked[40:, :]).mean()  # codec noise only (sharp edges differ a little)
    assert corner > 80 and rest < 2


@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt])
def test_a_failing_or_interrupted_episode_leaves_no_file(tmp_path, monkeypatch, error):
    def explode(model, data, record):
        if record["time"] > 0.1:
            raise error("blew up mid-episode")

    with pytest.raises(error, match="blew up"):
        render_stimulus(small_scenario(steps=1), tmp_path / "x.mp4", settings=SMALL, after_frame=explode)
    assert list(tmp_path.iterdir()) == []


def test_after_frame_sees_every_frame_and_its_time_is_kept_apart(tmp_path):
    seen = []
    result = render_stimulus(small_scenario(steps=1), tmp_path / "hook.mp4", settings=SMALL,
                             after_frame=lambda model, data, record: seen.append((record, data.time)))
    frames = [r["frame"] for r, _ in seen]  # every newly rendered frame (held ones repeat an image)
    assert frames == sorted(set(frames)) and frames[0] == 0 and len(frames) > result.frames // 2
    assert all(abs(r["time"] - t) < 1e-6 for r, t in seen)  # called on the state just rendered
    t = result.timings
    stages = (t.planning, t.simulating, t.rendering, t.encoding, t.after_frame)
    assert all(s >= 0 for s in stages) and t.rendering > 0 and t.after_frame > 0
    assert sum(stages) <= t.total


@pytest.mark.parametrize(
    "kwargs, match",
    [({"camera": "side"}, "camera"), ({"preset": "pretty"}, "preset"), ({"width": 100}, "multiples of 16")],
)
def test_bad_settings_are_refused_by_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        RenderSettings(**kwargs)


def test_paper_jobs_name_and_parametrise_each_video():
    jobs = stimulus.paper_jobs([1, 35], [1, 2], settings=stimulus_settings(RenderSettings(camera="top")))
    assert [j.stem for j in jobs] == ["s01_y1_r2_top", "s35_y1_r2_top", "s01_y2_r2_top", "s35_y2_r2_top"]
    assert jobs[3].params["choice"]["number"] == 35 and jobs[3].params["choice"]["yellow_level"] == 2
    assert jobs[3].params["settings"]["render"]["camera"] == "top"
    assert len({j.fingerprint() for j in jobs}) == 4
    with pytest.raises(ValueError, match="72"):
        stimulus.paper_jobs([73], [1])


def small_job(video_path, sidecar_path, *, steps):
    """A batch job like ``render_paper_job`` on the small world (module level, as run_batch requires)."""
    result = render_stimulus(small_scenario(steps), video_path, sidecar_path, settings=SMALL)
    return result.frames


def test_a_stimulus_job_is_resumable_through_run_batch(tmp_path):
    jobs = [Job("tiny", small_job, {"steps": 1})]
    first = run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    assert first.done == ("tiny",) and first.ok
    video = tmp_path / "tiny.mp4"
    stamp = video.stat().st_mtime_ns
    second = run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    assert second.skipped == ("tiny",) and second.done == ()
    assert video.stat().st_mtime_ns == stamp
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    (entry,) = manifest["jobs"]
    assert entry["frames"] == read_video_info(video).frames


def test_a_camera_variant_must_be_another_camera():
    with pytest.raises(ValueError, match="'top' is the video's own camera"):
        RenderSettings(camera="top", variants=("top",))


def test_web_encoding_is_refused_above_720p_and_archive_keeps_its_crf():
    with pytest.raises(ValueError, match="1280x720"):
        RenderSettings(encoding="web", width=1920, height=1088)
    with pytest.raises(ValueError, match="known encodings"):
        RenderSettings(encoding="dvd")
    assert RenderSettings(crf=20).video_encoding.crf == 20
    web = RenderSettings(encoding="web", width=1280, height=720).video_encoding
    assert (web.profile, web.maxrate_kbps) == ("high", 2000)
