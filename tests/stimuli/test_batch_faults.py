"""The batch runner under faults: a damaged manifest, a worker killed mid-video, a second runner on the same
folder. Jobs are flat-colour clips (ffmpeg only, no OpenGL), so every test here takes seconds."""

import contextlib
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import socialmdp
from socialmdp.stimuli import batch
from socialmdp.video import mp4 as video

PACKAGE_PARENT = Path(socialmdp.__file__).resolve().parents[1]


def clip(video_path: Path, sidecar_path: Path, *, shade: int, frames: int = 8, die_in: str | None = None,
         hang_in: str | None = None, die_always: bool = False, frame_seconds: float = 0.0) -> int:
    """A batch job: ``frames`` flat frames and a sidecar.

    With ``die_in`` (a folder), the first attempt of this job kills its own worker outright (SIGKILL, as the
    OOM killer does) halfway through, leaving its marker there; ``hang_in`` makes it wait, mid-video, until
    the file ``hang_in/go`` exists, having written its pid to ``hang_in/<stem>.pid``; ``die_always`` kills
    the worker on every attempt (a job that always runs out of memory); ``frame_seconds`` makes each frame
    take that long (a job long enough to be killed in).
    """
    stem = video_path.stem
    with video.VideoWriter(video_path, encoder_preset="ultrafast") as writer:
        for i in range(frames):
            writer.append(np.full((32, 48, 3), (shade + 10 * i) % 256, dtype=np.uint8))
            time.sleep(frame_seconds)
            if i == frames // 2 and die_in and not (marker := Path(die_in) / f"{stem}.died").exists():
                marker.write_text(str(os.getpid()))
                os.kill(os.getpid(), signal.SIGKILL)
            if i == frames // 2 and die_always:
                os.kill(os.getpid(), signal.SIGKILL)
            if i == frames // 2 and hang_in:
                (Path(hang_in) / f"{stem}.pid").write_text(str(os.getpid()))
                while not (Path(hang_in) / "go").exists():
                    time.sleep(0.02)
    video.write_sidecar(sidecar_path, {"shade": shade, "frames": writer.records})
    return writer.frame_count


def jobs_of(n: int, **params) -> list[batch.Job]:
    return [batch.Job(f"v{i}", clip, {"shade": 30 * i, **params}) for i in range(n)]


def assert_complete(out: Path, stems) -> None:
    """Every stem is listed with the sha256 of its files, its video whole; nothing partial is left."""
    entries = batch.load_manifest(out)
    assert set(entries) == set(stems)
    for stem in stems:
        entry = entries[stem]
        assert entry["sha256"] == batch.sha256_file(out / f"{stem}.mp4")
        assert entry["sidecar_sha256"] == batch.sha256_file(out / f"{stem}.json")
        assert video.read_video_info(out / f"{stem}.mp4").frames == entry["frames"]
    assert not [p.name for p in out.iterdir() if video.is_partial(p) or p.name.endswith(".tmp")]
    assert not (out / batch.LOCK_NAME).exists()


# --- 4. a damaged manifest ---------------------------------------------------------------------------


@pytest.mark.parametrize("damage", ["garbage", "cut"])  # [] and no 'jobs': the check test below
def test_a_damaged_manifest_is_set_aside_and_the_set_completed(tmp_path, capsys, damage):
    jobs = jobs_of(2)
    assert batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False).ok
    manifest = tmp_path / batch.MANIFEST_NAME
    text = manifest.read_text()
    manifest.write_text(text[: len(text) // 2] if damage == "cut" else damage)
    damaged = manifest.read_text()
    capsys.readouterr()
    summary = batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("socialmdp: warning: ") and str(manifest) in err[0], err
    assert sorted(summary.done) == ["v0", "v1"] and summary.ok
    assert (tmp_path / "manifest.json.damaged").read_text() == damaged
    assert_complete(tmp_path, ["v0", "v1"])


@pytest.mark.parametrize("damage", ["garbage", "[]", '{"schema_version": 1}'])
def test_check_of_a_damaged_manifest_is_one_line_naming_it(tmp_path, capsys, damage):
    from socialmdp.cli import main

    (tmp_path / batch.MANIFEST_NAME).write_text(damage)
    capsys.readouterr()
    assert main(["check", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(tmp_path / batch.MANIFEST_NAME) in err[0], err


# --- 3. a dead worker fails no job but its own -------------------------------------------------------


def test_a_dead_worker_costs_only_the_job_that_kills_it(tmp_path):
    """v1 kills its worker once (then works); v0 kills it every time (always out of memory). Both die in the
    first round together; run again alone, v1 succeeds and v0 dies twice: only v0 fails, v2 and v3 (not yet
    started when the workers died) are rendered."""
    out, marks = tmp_path / "set", tmp_path / "marks"
    marks.mkdir()
    jobs = jobs_of(4)
    jobs[0] = batch.Job("v0", clip, {"shade": 0, "die_always": True})
    jobs[1] = batch.Job("v1", clip, {"shade": 30, "die_in": str(marks)})
    summary = batch.run_batch(jobs, out, workers=2, progress=False, check_backend=False)
    assert (marks / "v1.died").exists(), "v1's first attempt should have killed its worker"
    assert list(summary.failed) == ["v0"] and "died 2 times while it ran alone" in summary.failed["v0"]
    assert sorted(summary.done) == ["v1", "v2", "v3"]
    assert_complete(out, ["v1", "v2", "v3"])
    assert not (out / "v0.mp4").exists()


# --- 10. an interrupt between two renames, a set re-rendered with other settings ----------------------


def clip_then_interrupt(video_path: Path, sidecar_path: Path, *, shade: int, after: str) -> int:
    """Writes its video (and with ``after="sidecar"`` its sidecar), then gets Ctrl-C."""
    clip(video_path, sidecar_path, shade=shade)
    if after == "video":
        sidecar_path.unlink()
    raise KeyboardInterrupt


@pytest.mark.parametrize("after", ["video", "sidecar"])
def test_an_interrupt_just_after_a_rename_leaves_nothing_unlisted(tmp_path, after):
    jobs = [*jobs_of(2), batch.Job("late", clip_then_interrupt, {"shade": 99, "after": after})]
    with pytest.raises(KeyboardInterrupt):
        batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    assert_complete(tmp_path, ["v0", "v1"])
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith("late")]


def test_an_interrupt_while_the_poster_is_written_leaves_no_poster(tmp_path, monkeypatch):
    from socialmdp.stimuli import previews

    real = previews.write_previews

    def poster_then_interrupt(video_path, sidecar_path, **options):
        real(video_path, sidecar_path, **options)
        if video_path.stem == "v1":
            raise KeyboardInterrupt
        return real(video_path, sidecar_path, **options)

    monkeypatch.setattr(previews, "write_previews", poster_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        batch.run_batch(jobs_of(2), tmp_path, workers=0, progress=False, check_backend=False)
    assert_complete(tmp_path, ["v0"])
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith("v1")]


def test_rendering_other_settings_into_a_set_says_what_it_replaces(tmp_path, capsys):
    assert batch.run_batch(jobs_of(2), tmp_path, workers=0, progress=False, check_backend=False).ok
    capsys.readouterr()
    changed = [jobs_of(2)[0], batch.Job("v1", clip, {"shade": 200})]
    summary = batch.run_batch(changed, tmp_path, workers=0, progress=False, check_backend=False)
    assert summary.done == ("v1",) and summary.skipped == ("v0",)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "1 video(s)" in err[0] and "other settings" in err[0] and "v1" in err[0], err


class _SwallowsCtrlC:
    """Gets Ctrl-C in its finaliser, where Python prints "Exception ignored in" and goes on.

    The SIGINT handler in force is called here, as Python calls it between two bytecodes when the signal
    arrives: a signal raised at the process instead may be handled only after the finaliser has returned, or
    stay pending (blocked in this thread), and the test would not say what it means to."""

    def __del__(self):
        signal.getsignal(signal.SIGINT)(signal.SIGINT, None)


def clip_swallowing_ctrl_c(video_path: Path, sidecar_path: Path, *, shade: int) -> int:
    _SwallowsCtrlC()  # dropped at once: its __del__ runs now
    return clip(video_path, sidecar_path, shade=shade)


@pytest.fixture
def python_sigint():
    """Python's own SIGINT handler for the test: a shell without job control starts background commands
    with SIGINT ignored, and the batch runner then rightly leaves Ctrl-C alone (`_sigint_latch`)."""
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


def test_a_ctrl_c_that_python_swallowed_still_stops_the_run(tmp_path, monkeypatch, python_sigint):
    swallowed = []
    monkeypatch.setattr(sys, "unraisablehook", lambda report: swallowed.append(report.exc_type))
    jobs = [*jobs_of(1), batch.Job("swallowed", clip_swallowing_ctrl_c, {"shade": 50}), *jobs_of(3)[2:]]
    with pytest.raises(KeyboardInterrupt):
        batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    assert swallowed == [KeyboardInterrupt]  # "Exception ignored in ...": the job went on
    assert_complete(tmp_path, ["v0", "swallowed"])  # the job it landed in finished and is kept
    assert not (tmp_path / "v2.mp4").exists()  # ... and the run stopped there
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# --- the fault-injection test: workers killed at random moments, the manifest cut short, a second runner ----

HERE = Path(__file__).resolve().parent
SLOW_JOBS = {"frames": 10, "frame_seconds": 0.06}  # most of a second a video


def start_runner(out: Path, n: int) -> subprocess.Popen[str]:
    """``run_batch`` of ``n`` slow clips on 2 workers in another Python, as `socialmdp render` runs it."""
    script = (
        "import sys\n"
        f"sys.path.insert(0, {str(HERE)!r})\n"
        "from test_batch_faults import SLOW_JOBS, jobs_of\n"
        "from socialmdp.stimuli.batch import run_batch\n"
        "if __name__ == '__main__':\n"
        f"    summary = run_batch(jobs_of({n}, **SLOW_JOBS), {str(out)!r}, workers=2, progress=False,\n"
        "                        check_backend=False)\n"
        "    print('failed', *summary.failed)\n"
    )
    return subprocess.Popen([sys.executable, "-c", script], text=True, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=dict(os.environ, PYTHONPATH=str(PACKAGE_PARENT)))


def worker_pids(runner: int) -> list[int]:
    """The runner's pool workers (its children started by multiprocessing's spawn; not its ffmpegs, not the
    resource tracker)."""
    pids = []
    for task in Path(f"/proc/{runner}/task").glob("*"):
        with contextlib.suppress(OSError):
            for pid in (task / "children").read_text().split():
                with contextlib.suppress(OSError):
                    if b"spawn_main" in Path(f"/proc/{pid}/cmdline").read_bytes():
                        pids.append(int(pid))
    return pids


def inject_faults(runner: subprocess.Popen[str], out: Path, second_runner, seed: int = 31,
                  kills: int = 3, timeout: float = 240) -> int:
    """While ``runner`` runs: SIGKILL one of its workers at seeded random moments (up to ``kills`` times),
    and once, with the runner and its workers stopped, run ``second_runner()`` against the same folder,
    which must be refused, touching nothing. Returns the number of workers killed."""
    rng = random.Random(seed)
    killed, second_done = 0, False
    deadline = time.monotonic() + timeout
    while runner.poll() is None and time.monotonic() < deadline:
        time.sleep(rng.uniform(0.2, 0.9))
        if not second_done and (out / batch.LOCK_NAME).exists():
            paused = [runner.pid, *worker_pids(runner.pid)]  # the folder holds still while the second tries
            for pid in paused:
                os.kill(pid, signal.SIGSTOP)
            try:
                before = sorted(p.name for p in out.iterdir())
                second_runner()
                assert sorted(p.name for p in out.iterdir()) == before
            finally:
                for pid in paused:
                    os.kill(pid, signal.SIGCONT)
            second_done = True
        workers = worker_pids(runner.pid) if runner.poll() is None else []
        if workers and killed < kills:
            with contextlib.suppress(ProcessLookupError):
                os.kill(rng.choice(workers), signal.SIGKILL)
                killed += 1
    assert second_done, "the runner ended before a second one could be tried"
    return killed


def assert_listed_complete(out: Path) -> None:
    """Whatever the manifest lists is whole and hashed right; nothing half-written is anywhere."""
    entries = batch.load_manifest(out)
    for stem, entry in entries.items():
        assert entry["sha256"] == batch.sha256_file(out / f"{stem}.mp4"), stem
    assert not [p.name for p in out.iterdir() if video.is_partial(p) or p.name.endswith(".tmp")]


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="reads the runner's workers from /proc")
def test_a_set_survives_killed_workers_a_cut_manifest_and_a_second_runner(tmp_path):
    n, out = 6, tmp_path / "set"
    runner = start_runner(out, n)

    def second_runner():
        with pytest.raises(batch.FolderBusy):
            batch.run_batch(jobs_of(n, **SLOW_JOBS), out, workers=0, progress=False, check_backend=False)

    killed = inject_faults(runner, out, second_runner)
    stdout, err = runner.communicate(timeout=60)
    assert runner.returncode == 0 and killed >= 1, err
    assert_listed_complete(out)

    # The manifest cut short (a crash while something else rewrote it): the next run sets it aside.
    manifest = out / batch.MANIFEST_NAME
    manifest.write_text(manifest.read_text()[:100])
    summary = batch.run_batch(jobs_of(n, **SLOW_JOBS), out, workers=2, progress=False, check_backend=False)
    assert summary.ok, summary.failed
    assert_complete(out, [f"v{i}" for i in range(n)])
    assert (out / "manifest.json.damaged").exists()


RENDER_SIX = ["render", "--scenarios", "1-6", "--steps", "2", "--size", "160x128", "--preset", "fast",
              "--horizon", "2", "--workers", "2"]


def socialmdp(*argv: str, out: Path) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, "-m", "socialmdp.cli", *argv, "--out", str(out)], text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=dict(os.environ, PYTHONPATH=str(PACKAGE_PARENT), MUJOCO_GL="egl"))


@pytest.mark.slow  # about a minute; the test above is the same with flat clips
@pytest.mark.render
@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="reads the runner's workers from /proc")
def test_socialmdp_render_survives_killed_workers_a_cut_manifest_and_a_second_render(tmp_path):
    out = tmp_path / "set"
    runner = socialmdp(*RENDER_SIX, out=out)

    def second_render():
        other = socialmdp(*RENDER_SIX, out=out)
        _, err = other.communicate(timeout=120)
        assert other.returncode == 2 and err.strip().count("\n") == 0 and "another render" in err, err

    inject_faults(runner, out, second_render, kills=2)
    _, err = runner.communicate(timeout=300)
    assert "Traceback" not in err, err
    assert_listed_complete(out)
    manifest = out / batch.MANIFEST_NAME
    manifest.write_text(manifest.read_text()[:100])
    again = socialmdp(*RENDER_SIX, out=out)
    _, err = again.communicate(timeout=600)
    assert again.returncode == 0, err
    entries = batch.load_manifest(out)
    assert len(entries) == 6
    assert_complete(out, list(entries))


def test_an_encoder_left_by_a_dead_worker_is_stopped_before_its_job_runs_again(tmp_path, monkeypatch):
    """A worker killed outright leaves its ffmpeg writing the partial video (under an absolute path, whatever
    the folder was called); the runner stops it, and nothing else."""
    monkeypatch.chdir(tmp_path)
    out = Path("set")  # a relative folder, as `--out set` gives
    out.mkdir()
    job = jobs_of(1)[0]
    partial = video.partial_path((out / "v0.mp4").absolute())
    sleeper = [sys.executable, "-c", "import time; time.sleep(60)"]
    stray = subprocess.Popen([*sleeper, str(partial)])
    bystander = subprocess.Popen([*sleeper, str(tmp_path / "other.partial.mp4")])
    try:
        batch._stop_stray_writers(out, job)
        assert stray.wait(timeout=10) == -signal.SIGKILL
        assert bystander.poll() is None
    finally:
        for proc in (stray, bystander):
            proc.kill()
            proc.wait()
