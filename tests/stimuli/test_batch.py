"""Tests of the batch runner: manifest, resume after Ctrl-C and after SIGKILL, hashes, stale partial files."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import mujoco  # noqa: E402

import socialmdp  # noqa: E402
from socialmdp.stimuli import batch  # noqa: E402
from socialmdp.video import mp4 as video  # noqa: E402
from socialmdp.video.render import FrameRenderer  # noqa: E402

PACKAGE_PARENT = Path(socialmdp.__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent

SCENE_XML = """
<mujoco model="batch_test">
  <option gravity="0 0 0"/>
  <visual><global offwidth="1280" offheight="720"/></visual>
  <worldbody>
    <light name="sun" pos="0 0 3"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba=".5 .5 .5 1"/>
    <camera name="top" pos="0 0 4" xyaxes="1 0 0 0 1 0"/>
    <camera name="stage" pos="0 -3 2" xyaxes="1 0 0 0 0.55 0.83"/>
    <body name="yellow" pos="-1 0 0.2">
      <joint name="yellow_x" type="slide" axis="1 0 0"/>
      <geom name="yellow_box" type="box" size="0.2 0.2 0.2" rgba="1 0.85 0 1" contype="0" conaffinity="0"/>
    </body>
    <body name="red" pos="1 0 0.2">
      <joint name="red_y" type="slide" axis="0 1 0"/>
      <geom name="red_box" type="box" size="0.2 0.2 0.2" rgba="0.9 0.1 0.1 1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
"""


def render_clip(
    video_path: Path,
    sidecar_path: Path,
    *,
    speed: float,
    frames: int = 8,
    hold: str | None = None,
    gate: str | None = None,
) -> int:
    """A batch job: a short clip of the boxes gliding at ``speed``, then its sidecar.

    With ``hold`` and ``gate``, the job writes half its frames, writes its pid to ``hold`` and waits until the
    file ``gate`` exists: a test can then interrupt it mid-video.
    """
    model = mujoco.MjModel.from_xml_string(SCENE_XML)
    data = mujoco.MjData(model)
    data.qvel[:] = speed
    with FrameRenderer(model, width=160, height=128, camera="top", preset="fast") as renderer:
        with video.VideoWriter(video_path, encoder_preset="ultrafast") as writer:
            for i in range(frames):
                writer.append(renderer.render(data), {"time": data.time})
                mujoco.mj_step(model, data, nstep=10)
                if hold and i == frames // 2:
                    Path(hold).write_text(str(os.getpid()))
                    while not Path(gate).exists():
                        time.sleep(0.02)
    video.write_sidecar(sidecar_path, {"speed": speed, "frames": writer.records})
    return writer.frame_count


def tiny_jobs(folder: Path) -> list[batch.Job]:
    """Four jobs; the third holds mid-video until ``folder/gate`` exists."""
    held = {"hold": str(folder / "held"), "gate": str(folder / "gate")}
    return [
        batch.Job("a", render_clip, {"speed": 0.5}),
        batch.Job("b", render_clip, {"speed": 1.0}),
        batch.Job("c", render_clip, {"speed": 1.5, **held}),
        batch.Job("d", render_clip, {"speed": 2.0}),
    ]


def start_batch(folder: Path, out: Path, workers: int = 1, more: int = 0) -> subprocess.Popen[str]:
    """Runs ``tiny_jobs`` (and ``more`` quick ones) in a separate Python, as a user's batch would run.

    The runner leads its own process group with the default SIGINT handler, as a command typed in a
    terminal does, so that a test can send Ctrl-C to the whole group.
    """
    script = (
        "import sys\n"
        f"sys.path.insert(0, {str(HERE)!r})\n"
        "from pathlib import Path\n"
        "from test_batch import tiny_jobs, render_clip\n"
        "from socialmdp.stimuli.batch import Job, run_batch\n"
        f"jobs = tiny_jobs(Path({str(folder)!r}))\n"
        f"jobs += [Job(f'e{{i}}', render_clip, {{'speed': 3.0 + i}}) for i in range({more})]\n"
        "if __name__ == '__main__':\n"
        f"  summary = run_batch(jobs, {str(out)!r}, workers={workers})\n"
        "  print('done', *summary.done)\n"
        "  print('skipped', *summary.skipped)\n"
        "  sys.exit(0 if summary.ok else 1)\n"
    )
    environ = dict(os.environ, PYTHONPATH=str(PACKAGE_PARENT))
    return subprocess.Popen(
        [sys.executable, "-c", script],
        cwd=folder,
        env=environ,
        text=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # a background shell ignores it
    )


def wait_for(path: Path, proc: subprocess.Popen[str], timeout: float = 240.0) -> int:
    """Waits until the held job has written its pid to ``path``; returns that pid."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists() and path.read_text():
            return int(path.read_text())
        if proc.poll() is not None:
            pytest.fail(f"batch ended early ({proc.returncode}): {proc.stderr.read()}")
        time.sleep(0.05)
    proc.kill()
    pytest.fail("the held job never started")


def gone(pid: int, timeout: float = 15.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def manifest_entries(out: Path) -> dict:
    return {e["id"]: e for e in json.loads((out / "manifest.json").read_text())["jobs"]}


def listing(out: Path) -> list[str]:
    return sorted(p.name for p in out.iterdir() if not p.name.startswith("."))


def outputs(*stems: str) -> list[str]:
    """What finished jobs leave in the folder (an interrupted run writes no contact sheet)."""
    suffixes = (".json", ".mp4", ".poster.png", ".steps.png")
    return sorted([f"{stem}{suffix}" for stem in stems for suffix in suffixes] + ["manifest.json"])


@pytest.mark.slow  # fast cover: signals with workers, the killed Dask worker, redo-only-changed
@pytest.mark.render
def test_interrupt_kill_and_resume(tmp_path):
    folder, out = tmp_path, tmp_path / "renders"
    held = folder / "held"

    # 1. Ctrl-C while "c" is mid-video: a and b are kept, c leaves nothing under any name.
    run = start_batch(folder, out)
    worker = wait_for(held, run)
    run.send_signal(signal.SIGINT)
    _, err = run.communicate(timeout=60)
    assert run.returncode != 0
    assert "KeyboardInterrupt" in err
    assert gone(worker, timeout=1.0), "the runner exited before its worker"
    assert set(manifest_entries(out)) == {"a", "b"}
    assert listing(out) == outputs("a", "b")
    a_mtime = (out / "a.mp4").stat().st_mtime_ns

    # 2. SIGKILL of the runner while "c" is mid-video again: its worker must not outlive it.
    held.unlink()
    run = start_batch(folder, out)
    worker = wait_for(held, run)
    run.kill()
    run.wait(timeout=30)
    assert gone(worker), "the worker outlived its killed runner"
    assert set(manifest_entries(out)) == {"a", "b"}
    assert not (out / "c.mp4").exists()

    # What a killed run can leave: stale partial files, and a video that no longer matches the manifest.
    (out / "a.partial.mp4").write_bytes(b"half a video")  # a is skipped: only the clean-up removes it
    (out / "c.partial.json").write_text("{")
    with open(out / "b.mp4", "r+b") as handle:
        handle.seek(100)
        handle.write(b"\x00\x01\x02\x03")

    # 3. Re-run with the gate open: a is skipped, b (corrupt) and c (interrupted) redone, d done.
    (folder / "gate").touch()
    run = start_batch(folder, out)
    stdout, err = run.communicate(timeout=120)
    assert run.returncode == 0, err
    assert "skipped a\n" in stdout
    assert sorted(stdout.split("\n")[0].split()[1:]) == ["b", "c", "d"]
    assert "[" + "#" * 30 + "] 3/3" in err  # the progress bar reached the end
    assert (out / "a.mp4").stat().st_mtime_ns == a_mtime
    assert not [p.name for p in out.iterdir() if video.is_partial(p)]

    entries = manifest_entries(out)
    assert set(entries) == {"a", "b", "c", "d"}
    for stem, entry in entries.items():
        assert entry["file"] == f"{stem}.mp4"
        assert entry["sha256"] == batch.sha256_file(out / entry["file"])
        assert entry["seconds"] > 0
        info = video.read_video_info(out / entry["file"])
        records = video.read_sidecar(out / f"{stem}.json")["frames"]
        assert entry["frames"] == info.frames == len(records) == 8

    # 4. Nothing left to do (same driver: a job's fingerprint includes its function's module name).
    run = start_batch(folder, out)
    stdout, err = run.communicate(timeout=60)
    assert run.returncode == 0, err
    assert stdout.splitlines() == ["done", "skipped a b c d"]


@pytest.mark.render
def test_changed_parameters_redo_only_that_job_in_process(tmp_path):
    jobs = [batch.Job("x", render_clip, {"speed": 0.5}), batch.Job("y", render_clip, {"speed": 1.0})]
    first = batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    assert first.done == ("x", "y") and first.ok
    jobs[1] = batch.Job("y", render_clip, {"speed": 1.2})
    second = batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    assert (second.done, second.skipped) == (("y",), ("x",))


def broken_job(video_path: Path, sidecar_path: Path) -> int:
    raise RuntimeError("no scene today")


def test_a_failing_job_is_reported_and_kept_out_of_the_manifest(tmp_path):
    summary = batch.run_batch([batch.Job("z", broken_job)], tmp_path, workers=0, progress=False)
    assert not summary.ok
    assert "no scene today" in summary.failed["z"]
    assert batch.load_manifest(tmp_path) == {}


@pytest.mark.parametrize("stems", [("a", "a"), ("a/b",), ("manifest",), ("x.partial",), ("",)])
def test_unusable_stems_are_refused(tmp_path, stems):
    with pytest.raises(ValueError, match="stem"):
        batch.run_batch([batch.Job(s, broken_job) for s in stems], tmp_path, workers=0, progress=False)


def test_fingerprint_follows_function_and_parameters():
    base = batch.Job("a", render_clip, {"speed": 1.0})
    assert base.fingerprint() == batch.Job("b", render_clip, {"speed": 1.0}).fingerprint()
    assert base.fingerprint() != batch.Job("a", render_clip, {"speed": 1.5}).fingerprint()
    assert base.fingerprint() != batch.Job("a", broken_job, {"speed": 1.0}).fingerprint()


def test_progress_bar_counts_and_estimates(capsys):
    bar = batch.ProgressBar(4, width=8)
    bar.advance("a")
    bar.advance("b", ok=False)
    lines = capsys.readouterr().err.splitlines()  # not a terminal: one line per job
    assert lines[0].startswith("[##------] 1/4") and "ETA" in lines[0] and lines[0].endswith("a")
    assert lines[1].startswith("[####----] 2/4") and "1 failed" in lines[1] and lines[1].endswith("b FAILED")




@pytest.mark.render
def test_sigterm_in_process_cleans_up_like_ctrl_c(tmp_path):
    # `timeout -s TERM 25 socialmdp render --scenario N` renders in the runner's own process (workers=0).
    folder, out = tmp_path, tmp_path / "renders"
    run = start_batch(folder, out, workers=0)
    wait_for(folder / "held", run)
    assert (out / "c.partial.mp4").exists()  # mid-video
    os.killpg(run.pid, signal.SIGTERM)
    _, err = run.communicate(timeout=60)
    assert run.returncode == 143, err
    assert "Traceback" not in err
    assert listing(out) == outputs("a", "b")
    assert set(manifest_entries(out)) == {"a", "b"}


@pytest.mark.render
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_to_the_group_with_workers_stops_cleanly(tmp_path, sig):
    # Ctrl-C in a terminal reaches runner and workers; jobs still queued behind the busy workers made the
    # executor's manager thread print an InvalidStateError traceback when their futures had been cancelled.
    folder, out = tmp_path, tmp_path / "renders"
    run = start_batch(folder, out, workers=2, more=4)
    worker = wait_for(folder / "held", run)
    os.killpg(run.pid, sig)
    _, err = run.communicate(timeout=60)
    assert run.returncode != 0
    assert "InvalidStateError" not in err and "Exception in thread" not in err, err
    assert gone(worker, timeout=5.0)
    assert not [p.name for p in out.iterdir() if video.is_partial(p)]
    for stem, entry in manifest_entries(out).items():  # whatever finished is whole and listed
        assert entry["sha256"] == batch.sha256_file(out / f"{stem}.mp4")


def test_a_stopped_worker_takes_its_stray_children_with_it():
    # A SIGTERM landing while a writer starts ffmpeg leaves that ffmpeg unknown to the writer; the worker
    # kills its children before it exits, so none writes a partial file after the runner's clean-up.
    script = (
        "import subprocess, sys\n"
        "from socialmdp.stimuli import batch\n"
        "child = subprocess.Popen(['sleep', '60'])\n"
        "batch._kill_children()\n"
        "print(child.poll() is not None or child.wait(timeout=5) is not None)\n"
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60,
                         env=dict(os.environ, PYTHONPATH=str(PACKAGE_PARENT)))
    assert out.stdout.strip() == "True", out.stderr


def busy_clip(video_path: Path, sidecar_path: Path, *, seconds: float) -> int:
    """A clip whose job also keeps a child process busy for ``seconds`` of CPU (as an encoder is)."""
    subprocess.run([sys.executable, "-c", f"import time\nt = time.process_time()\n"
                    f"while time.process_time() - t < {seconds}: pass"], check=True)
    return render_clip(video_path, sidecar_path, speed=0.5)


def test_each_entry_carries_its_jobs_cpu_seconds_children_included(tmp_path):
    jobs = [batch.Job("idle", render_clip, {"speed": 0.5}), batch.Job("busy", busy_clip, {"seconds": 0.6})]
    batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    manifest = batch.load_manifest(tmp_path)
    assert manifest["busy"]["cpu_seconds"] >= 0.6 > manifest["idle"]["cpu_seconds"] > 0
