"""Validation in one place: each bad input exits 2 with one line naming it, no traceback, nothing written."""

import os
from pathlib import Path

import pytest

from socialmdp.cli import main
from socialmdp.scenarios import paper_scenario, unreachable_goals
from socialmdp.world.layout import parse_layout

SCENARIO = """layout = "small5"
steps = 2
[yellow]
goal = "axe->tree"
{yellow}
[red]
goal = "axe->construction_site"
level = 0
"""


def refused(argv: list[str], capsys, folder: Path, *words: str) -> str:
    """Runs ``socialmdp ARGV``; checks exit 2, one stderr line with ``words``, no file made in ``folder``."""
    before = sorted(folder.rglob("*"))
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("socialmdp: error: "), err
    assert "Traceback" not in err[0]
    for word in words:
        assert word in err[0], err[0]
    assert sorted(folder.rglob("*")) == before
    return err[0]


def scenario_file(tmp_path: Path, yellow: str) -> Path:
    path = tmp_path / "s.toml"
    path.write_text(SCENARIO.format(yellow=yellow))
    return path


def test_a_misspelled_key_in_a_robot_table_is_refused(tmp_path, capsys):
    path = scenario_file(tmp_path, 'socail = "cooperation"\nlevel = 1')
    line = refused(["run", "--file", str(path), "--out", str(tmp_path / "t.json")], capsys, tmp_path,
                   "[yellow]", "'socail'", "did you mean 'social'")
    assert str(path) in line


def test_a_level_above_the_maximum_in_a_file_is_refused(tmp_path, capsys):
    path = scenario_file(tmp_path, "level = 99")
    refused(["run", "--file", str(path), "--out", str(tmp_path / "t.json")], capsys, tmp_path, "level", "99")


def test_an_out_that_is_a_folder_is_refused_before_the_run(tmp_path, capsys):
    refused(["run", "--scenario", "1", "--out", str(tmp_path)], capsys, tmp_path, "--out", "is a folder")


def test_an_out_inside_a_file_is_refused(tmp_path, capsys):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    refused(["run", "--scenario", "1", "--out", str(blocker / "t.json")], capsys, tmp_path, "which is a file")
    refused(["render", "--scenario", "1", "--out", str(blocker)], capsys, tmp_path, "is a file, not a folder")
    refused(["demo", "--out", str(blocker / "videos")], capsys, tmp_path, "which is a file")
    refused(["evaluate", "--out", str(blocker)], capsys, tmp_path, "is a file")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_out_is_refused(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        refused(["run", "--scenario", "1", "--out", str(locked / "t.json")], capsys, tmp_path, "read-only")
    finally:
        locked.chmod(0o700)


def test_a_read_only_folder_is_seen_as_such(tmp_path, monkeypatch):
    """The same check as above, where the tests run as root: os.access says the folder is read-only."""
    from socialmdp.atomic import check_output_dir, check_output_file

    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == tmp_path else real(p, mode))
    with pytest.raises(ValueError, match="read-only"):
        check_output_file(tmp_path / "t.json")
    with pytest.raises(ValueError, match="read-only"):
        check_output_dir(tmp_path)


def test_a_missing_ratings_file_is_refused(tmp_path, capsys):
    out = tmp_path / "evaluation"
    missing = str(tmp_path / "none.csv")
    refused(["evaluate", "--scenarios", "1", "--out", str(out), "--human-ratings", missing],
            capsys, tmp_path, "--human-ratings", "does not exist")


@pytest.fixture(scope="module")
def one_trajectory(tmp_path_factory):
    folder = tmp_path_factory.mktemp("trajectories")
    assert main(["run", "--scenario", "1", "--steps", "2", "--horizon", "2", "--no-timings",
                 "--out", str(folder / "s01.json")]) == 0
    return folder


HEADER = "scenario,step,robot,neutral,cooperation,conflict,competition,coercion,exchange\n"


@pytest.mark.parametrize("row, words", [
    ("1,-1,yellow,1,0,0,0,0,0", ("line 3", "step -1", "outside its episode (0-2)")),
    ("1,3,red,1,0,0,0,0,0", ("step 3", "outside")),
    ("1,nan,red,1,0,0,0,0,0", ("not a number",)),
    ("1,0,red,nan,0,0,0,0,0", ("not a finite number",)),
])
def test_bad_steps_or_ratings_in_a_ratings_csv_are_refused(tmp_path, capsys, one_trajectory, row, words):
    ratings = tmp_path / "ratings.csv"
    ratings.write_text(HEADER + "1,0,yellow,1,0,0,0,0,0\n" + row + "\n")
    capsys.readouterr()
    refused(["evaluate", "--scenarios", "1", "--trajectories", str(one_trajectory), "--horizon", "2",
             "--human-ratings", str(ratings), "--out", str(tmp_path / "evaluation")],
            capsys, tmp_path, *words)


# The axe is walled into the top-left corner; the log can reach both landmarks.
UNREACHABLE_MAP = """
A#...
##...
.Y.L.
..T..
R...C
"""


def test_an_unreachable_goal_is_warned_about_at_the_start(tmp_path, capsys):
    layout = tmp_path / "cornered.txt"
    layout.write_text(UNREACHABLE_MAP)
    assert unreachable_goals(paper_scenario(1)) == []
    from socialmdp.scenarios import load_scenario_file

    path = tmp_path / "s.toml"
    path.write_text('layout = "cornered.txt"\nsteps = 1\n[yellow]\ngoal = "axe->tree"\nlevel = 0\n'
                    '[red]\ngoal = "axe->construction_site"\nlevel = 0\n')
    assert parse_layout(UNREACHABLE_MAP, name="c").objects == ("axe", "log")
    (line,) = unreachable_goals(load_scenario_file(path))[:1]
    assert "yellow's goal 'axe->tree' cannot be reached" in line
    assert main(["run", "--file", str(path), "--horizon", "2"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err and all(e.startswith("socialmdp: warning: ") for e in err)
    assert "yellow's goal" in err[0]
