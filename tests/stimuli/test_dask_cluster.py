"""The batch on a Dask LocalCluster of two processes: a killed worker's job is retried, nothing is half
written, the manifest is complete, and another machine (another path to the folder) resumes it."""

import os
from pathlib import Path

import numpy as np
import pytest

from socialmdp.stimuli import batch
from socialmdp.video import mp4 as video

pytest.importorskip("distributed")


def clip(video_path: Path, sidecar_path: Path, *, shade: int, die_once: str | None = None,
         always_fail: bool = False) -> int:
    """A batch job: 12 flat frames. With ``die_once`` (a path), the first attempt kills its worker process
    outright halfway through the video; with ``always_fail`` every attempt raises."""
    if always_fail:
        raise RuntimeError("this job never works")
    with video.VideoWriter(video_path, encoder_preset="ultrafast") as writer:
        for i in range(12):
            writer.append(np.full((32, 48, 3), (shade + 10 * i) % 256, dtype=np.uint8))
            if i == 6 and die_once and not Path(die_once).exists():
                Path(die_once).write_text(str(os.getpid()))
                os._exit(1)  # as a crash or the OOM killer would: no clean-up, a partial file stays
    video.write_sidecar(sidecar_path, {"shade": shade, "frames": writer.records})
    return writer.frame_count


def test_local_cluster_retries_a_killed_worker_and_completes_the_manifest(tmp_path):
    out = tmp_path / "renders"
    marker = tmp_path / "died"
    jobs = [batch.Job(f"v{i}", clip, {"shade": 40 * i}) for i in range(4)]
    jobs[1] = batch.Job("v1", clip, {"shade": 40, "die_once": str(marker)})
    jobs.append(batch.Job("bad", clip, {"shade": 0, "always_fail": True}))
    summary = batch.run_batch(jobs, out, scheduler="local", workers=2, progress=False, check_backend=False,
                              retries=1)

    assert marker.exists(), "the first attempt of v1 should have killed its worker"
    assert set(summary.done) == {"v0", "v1", "v2", "v3"}
    assert list(summary.failed) == ["bad"] and "never works" in summary.failed["bad"]
    entries = batch.load_manifest(out)
    assert set(entries) == {"v0", "v1", "v2", "v3"}
    for stem, entry in entries.items():
        assert entry["sha256"] == batch.sha256_file(out / f"{stem}.mp4")
        assert entry["frames"] == video.read_video_info(out / f"{stem}.mp4").frames == 12
        assert entry["pid"] != os.getpid()  # rendered in a worker process
    assert entries["v1"]["pid"] != int(marker.read_text())  # by the worker that replaced the dead one
    assert not [p.name for p in out.iterdir() if video.is_partial(p)]
    assert not (out / "bad.mp4").exists()

    # Another machine mounts the folder elsewhere: its runner finds every video finished.
    elsewhere = tmp_path / "mounted_elsewhere"
    elsewhere.symlink_to(out, target_is_directory=True)
    again = batch.run_batch(jobs[:4], elsewhere, workers=0, progress=False, check_backend=False)
    assert (again.done, set(again.skipped)) == ((), {"v0", "v1", "v2", "v3"})


def test_a_scheduler_address_must_look_like_one(tmp_path):
    with pytest.raises(ValueError, match="tcp://HOST:8786"):
        batch.run_batch([batch.Job("x", clip, {"shade": 1})], tmp_path, scheduler="myhost", progress=False,
                        check_backend=False)


def test_an_unreachable_scheduler_is_one_error_that_names_it_and_leaves_nothing(tmp_path, monkeypatch):
    from socialmdp.stimuli import dask_cluster

    monkeypatch.setattr(dask_cluster, "CONNECT_TIMEOUT", "1s")
    with pytest.raises(ValueError, match=r"tcp://127.0.0.1:9: cannot reach it within 1s"):
        batch.run_batch([batch.Job("x", clip, {"shade": 1})], tmp_path / "renders" / "set",
                        scheduler="tcp://127.0.0.1:9", progress=False, check_backend=False)
    assert list(tmp_path.iterdir()) == []  # the folders made for the run are gone, no lock left
