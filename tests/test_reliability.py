"""Bad inputs and faults, tried as a new user would: one line and exit 2 for a mistake, nothing written,
nothing replaced that is not a regular file the user named (docs/RELIABILITY.md)."""

import errno
import os
import stat
from pathlib import Path

import pytest

from socialmdp.cli import main

SCENARIO = """layout = "small5"
steps = 2
[yellow]
goal = "axe->tree"
social = "cooperation"
level = 1
[red]
goal = "axe->construction_site"
level = 0
"""


def refused(argv: list[str], capsys, folder: Path, *words: str) -> str:
    """Runs ``socialmdp ARGV``; checks exit 2, one stderr line with ``words``, nothing made in ``folder``."""
    before = sorted(folder.rglob("*"))
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("socialmdp: error: "), err
    for word in words:
        assert word in err[0], err[0]
    assert sorted(folder.rglob("*")) == before
    return err[0]


@pytest.fixture
def tiny(tmp_path) -> list[str]:
    """``run`` of a 2-step scenario on the 5x5 map: a second of planning."""
    path = tmp_path / "tiny.toml"
    path.write_text(SCENARIO)
    return ["run", "--file", str(path), "--horizon", "2", "--no-timings"]


# --- 1. --out replaces only a regular file ------------------------------------------------------------


def test_run_out_refuses_a_fifo_and_leaves_it(tmp_path, capsys, tiny):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    refused([*tiny, "--out", str(fifo)], capsys, tmp_path, str(fifo), "FIFO", "not a regular file")
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


@pytest.mark.skipif(os.geteuid() != 0, reason="making a device node needs root")
def test_run_out_refuses_a_device_node(tmp_path, capsys, tiny):
    node = tmp_path / "null"
    os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    refused([*tiny, "--out", str(node)], capsys, tmp_path, "character device")
    assert stat.S_ISCHR(os.stat(node).st_mode)


def test_run_out_through_a_symlink_writes_its_target_and_keeps_the_link(tmp_path, tiny):
    target = tmp_path / "data" / "run.json"
    target.parent.mkdir()
    target.write_text("old")
    target.chmod(0o600)
    link = tmp_path / "run.json"
    link.symlink_to(target)
    assert main([*tiny, "--out", str(link)]) == 0
    assert link.is_symlink() and target.read_text().startswith("{")
    assert stat.S_IMODE(target.stat().st_mode) == 0o600
    assert sorted(p.name for p in target.parent.iterdir()) == ["run.json"]


def test_run_out_under_proc_is_refused_at_once(tmp_path, capsys, tiny):
    if not Path("/proc/self").is_dir():
        pytest.skip("no /proc")
    refused([*tiny, "--out", "/proc/socialmdp-test.json"], capsys, tmp_path, "/proc", "cannot create a file")


def test_a_full_disk_is_one_line_and_leaves_nothing(tmp_path, capsys, tiny, monkeypatch):
    from socialmdp import trajectory

    def full(path, data, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(trajectory, "write_json_atomic", full)
    out = tmp_path / "t.json"
    capsys.readouterr()
    assert main([*tiny, "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "No space left on device" in err[0] and str(out) in err[0], err
    assert not out.exists()


# --- 5. one line and exit 2, not a traceback ----------------------------------------------------------


@pytest.mark.parametrize("argv, words", [
    (["run", "--scenario", "7", "--fps", "0"], ("fps=0",)),
    (["run", "--scenario", "7", "--fps", "-1"], ("fps=-1",)),
    (["signatures", "--scenarios", "3-1"], ("'3-1' is empty", "1-3")),
    (["select", "--scenarios", "3-1"], ("'3-1' is empty",)),
    (["evaluate", "--scenarios", "3-1"], ("'3-1' is empty",)),
    (["render", "--scenarios", "3-1"], ("'3-1' is empty",)),
    (["render", "--scenario", "7", "--scheduler", "garbage"], ("--scheduler 'garbage'", "tcp://HOST:8786")),
    (["render", "--scenario", "7", "--scheduler", "tcp://host"], ("names no port",)),
])
def test_a_bad_value_is_one_line(tmp_path, capsys, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    refused(argv, capsys, tmp_path, *words)


@pytest.mark.parametrize("argv, words", [
    (["signatures", "--random", "1", "--per-layout", "0"], ("--per-layout", "must be >= 1")),
    (["select", "--per-label", "0"], ("--per-label", "must be >= 1")),
])
def test_a_count_below_its_minimum_is_refused_by_argparse(tmp_path, capsys, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert all(w in err[-1] for w in words) and "Traceback" not in "".join(err)
    assert list(tmp_path.iterdir()) == []


def test_layouts_out_an_existing_file_is_refused(tmp_path, capsys):
    blocker = tmp_path / "maps"
    blocker.write_text("mine")
    refused(["layouts", "--random", "2", "--out", str(blocker)], capsys, tmp_path, "is a file, not a folder")
    assert blocker.read_text() == "mine"


def test_a_second_render_into_a_held_folder_is_one_line(tmp_path, capsys):
    import fcntl

    from socialmdp.stimuli.batch import LOCK_NAME

    out = tmp_path / "set"
    out.mkdir()
    with open(out / LOCK_NAME, "a") as held:  # as a running render holds it
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        refused(["render", "--scenario", "7", "--steps", "1", "--horizon", "2", "--size", "160x128",
                 "--workers", "0", "--out", str(out)], capsys, tmp_path, "another render is writing to",
                str(out))


# --- 6 and 8. refused at once: before any work, any folder or any file -------------------------------

RENDER = ["render", "--scenario", "7", "--steps", "2"]


@pytest.mark.parametrize("flags, words", [
    (["--size", "4096x4096"], ("4096x4096", "1920x1080")),
    (["--robot", "tank"], ("'tank'", "diffdrive")),
    (["--controller", "foo"], ("'foo'", "push")),
    (["--step-seconds", "1e9"], ("step_seconds", "limit")),
    (["--lead-seconds", "1e9"], ("lead_seconds", "limit")),
    (["--tail-seconds", "1e9"], ("tail_seconds", "limit")),
    (["--tau", "nan"], ("tau", "nan")),
    (["--fps", "-1"], ("fps=-1",)),
    (["--steps", "1000000000"], ("steps=1000000000", "limit of 500")),
    (["--steps", "100", "--step-seconds", "60"], ("6000 s", "3600 s")),
    (["--total-seconds", "1"], ("total_seconds=1", "shorter than the video of 2 steps")),
])
def test_render_refuses_before_making_its_folder(tmp_path, capsys, flags, words):
    refused([*RENDER, *flags, "--out", str(tmp_path / "set")], capsys, tmp_path, *words)


@pytest.mark.parametrize("flags, words", [
    (["--robot", "tank"], ("'tank'",)),
    (["--steps", "1000000000"], ("limit of 500",)),
    (["--tau", "nan"], ("tau",)),
])
def test_a_discrete_run_refuses_what_it_would_ignore_or_never_finish(tmp_path, capsys, tiny, flags, words):
    refused([*tiny, *flags, "--out", str(tmp_path / "t.json")], capsys, tmp_path, *words)


def test_a_total_seconds_shorter_than_the_scenarios_own_length_is_refused(tmp_path, capsys):
    """Without --steps, the length is the scenario's (a paper scenario runs until done, at most 75 steps,
    75 s): known only once it is loaded."""
    refused(["render", "--scenario", "7", "--total-seconds", "10", "--out", str(tmp_path / "set")], capsys,
            tmp_path, "total_seconds=10", "75 steps")


# --- 7. ratings ---------------------------------------------------------------------------------------


def test_a_folder_given_as_ratings_is_called_a_folder(tmp_path, capsys):
    folder = tmp_path / "ratings"
    folder.mkdir()
    refused(["evaluate", "--scenarios", "1", "--out", str(tmp_path / "evaluation"), "--human-ratings",
             str(folder)], capsys, tmp_path, str(folder), "is a folder")


# --- 6 and 10. maps: bounded, and a map with spaces told so --------------------------------------------


def open_map(n: int) -> str:
    grid = [["."] * n for _ in range(n)]
    for (r, c), ch in {(1, 1): "Y", (n - 2, n - 2): "R", (2, n // 2): "A", (n // 2, 2): "L",
                       (n // 2, n - 3): "B", (0, n - 1): "T", (n - 1, 0): "C"}.items():
        grid[r][c] = ch
    return "\n".join("".join(row) for row in grid) + "\n"


def test_a_map_larger_than_the_limit_is_refused_at_once(tmp_path, capsys):
    from socialmdp.world.layout import MAX_CELLS, parse_layout

    big = tmp_path / "big.txt"
    big.write_text(open_map(60))
    refused(["run", "--scenario", "1", "--layout", str(big), "--steps", "1"], capsys, tmp_path, "'big'",
            "60x60", str(MAX_CELLS))
    assert parse_layout(open_map(11)).width == 11 and parse_layout(open_map(20)).height == 20


def test_a_map_with_spaces_between_symbols_says_so(tmp_path, capsys):
    spaced = tmp_path / "spaced.txt"
    spaced.write_text("\n".join(" ".join(row) for row in open_map(5).splitlines()) + "\n")
    refused(["run", "--scenario", "1", "--layout", str(spaced)], capsys, tmp_path, "row 0", "no spaces",
            "'....T'")


def test_sigterm_says_so_on_the_way_out(capsys):
    import argparse

    from socialmdp.command import run_command
    from socialmdp.stimuli.batch import Terminated

    def terminated(args):
        raise Terminated(143)

    parser = argparse.ArgumentParser(prog="socialmdp")
    parser.set_defaults(func=terminated)
    with pytest.raises(SystemExit) as exit_:
        run_command(parser, [])
    assert exit_.value.code == 143
    assert capsys.readouterr().err.strip() == "socialmdp: terminated"


def test_a_long_planning_is_estimated_and_warned_about_before_it_starts(tmp_path, capsys):
    from socialmdp import command
    from socialmdp.scenarios import paper_scenario
    from socialmdp.world.layout import load_layout

    # The paper's 10x10 world is never warned about; a 20x20 map for 30 steps is (about 6 minutes).
    estimate = command.planning_estimate
    assert estimate(100, 30) < command.WARN_PLANNING_SECONDS < estimate(400, 30)
    big = tmp_path / "big.txt"
    big.write_text(open_map(20))
    capsys.readouterr()
    command.warn_slow(paper_scenario(1), 30)
    command.warn_slow(paper_scenario(1, load_layout(big)), 30)
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("socialmdp: warning: a 20x20 map for 30 steps: about 6 minute(s)"), line


def test_run_out_dev_stdout_redirected_to_a_file_keeps_that_file(tmp_path):
    """``--out /dev/stdout > log`` would have replaced log with the trajectory (and lost what was printed)."""
    import subprocess
    import sys

    if not Path("/dev/stdout").is_symlink():
        pytest.skip("/dev/stdout is not a symlink here")
    scenario = tmp_path / "tiny.toml"
    scenario.write_text(SCENARIO)
    log = tmp_path / "log.txt"
    with open(log, "w") as handle:
        done = subprocess.run([sys.executable, "-m", "socialmdp.cli", "run", "--file", str(scenario),
                               "--horizon", "2", "--out", "/dev/stdout"], stdout=handle,
                              stderr=subprocess.PIPE, text=True, cwd=Path(__file__).resolve().parents[1],
                              timeout=120)
    assert done.returncode == 2 and "process's open file" in done.stderr, done.stderr
    assert done.stderr.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.txt", "tiny.toml"]
