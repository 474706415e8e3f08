"""Two kept runs of the stimulus set, compared video by video."""

import json

from benchmarks.stimulus_set_bench import compare


def kept_run(folder, cpu: dict[str, float], actions: dict[str, str]):
    """A batch folder as `run_batch` leaves it: a manifest and one sidecar per video."""
    folder.mkdir()
    jobs = []
    for stem, seconds in cpu.items():
        step = {"t": 0, "actions": {"yellow": actions[stem]}, "physical": {"sim_time": seconds},
                "sim_end": seconds}
        sidecar = {"steps": [step]}
        (folder / f"{stem}.json").write_text(json.dumps(sidecar))
        jobs.append({"id": stem, "file": f"{stem}.mp4", "sidecar": f"{stem}.json", "sha256": stem,
                     "cpu_seconds": seconds})
    (folder / "manifest.json").write_text(json.dumps({"schema_version": 1, "jobs": jobs}))
    return str(folder)


def test_wins_losses_and_changed_steps_are_counted_video_by_video(tmp_path):
    old = kept_run(tmp_path / "old", {"a": 10.0, "b": 10.0, "c": 10.0}, {"a": "up", "b": "up", "c": "up"})
    new = kept_run(tmp_path / "new", {"a": 8.0, "b": 7.0, "c": 12.0}, {"a": "up", "b": "left", "c": "up"})
    result = compare(new, old)
    assert (result["videos"], result["wins"], result["losses"]) == (3, 2, 1)
    assert (result["cpu_new"], result["cpu_old"]) == (27.0, 30.0)
    assert result["steps_differ"] == ["b"]            # what the physics recorded is not a step's content
    assert 0 < result["p"] <= 1
