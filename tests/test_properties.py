"""Property-based tests of every input: generated scenario files, layouts, ratings CSVs and command lines are
each accepted (and run to completion within a bound) or refused with exit status 2 and one line naming the
input: never a traceback, never a file left behind (docs/RELIABILITY.md)."""

import contextlib
import io
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from socialmdp.cli import main
from socialmdp.inference.experiments.evaluation import read_human_ratings
from socialmdp.world.layout import MAX_CELLS, Layout, parse_layout

# Bounded examples, no per-example deadline (a loaded 2-core machine must not flake), the same examples on
# every run (derandomize): a failure is reproducible, and the suite takes the same time each time.
BOUNDED = settings(max_examples=25, deadline=None, derandomize=True,
                   suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
#: Seconds an accepted run of a generated input may take (2 steps on the 5x5 map take about one).
RUN_BOUND = 60.0


def outcome(argv: list[str], folder: Path) -> tuple[int, list[str]]:
    """Runs ``socialmdp ARGV`` in-process: the exit status and the lines on stderr.

    argparse's own refusals (a bad flag value) are its usage line and one error line, status 2.
    """
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            status = main(argv)
        except SystemExit as exit_:
            status = exit_.code
    return status, err.getvalue().strip().splitlines()


def assert_accepted_or_refused(argv: list[str], folder: Path, inputs: set[str]) -> int:
    """Accepted (status 0, within `RUN_BOUND`) or refused (2, one error line naming it); no traceback; a
    refusal leaves no file in ``folder`` but the ``inputs``."""
    start = time.monotonic()
    status, err = outcome(argv, folder)
    assert not any("Traceback" in line for line in err), err
    if status == 0:
        assert time.monotonic() - start < RUN_BOUND
    else:
        assert status == 2, (status, err)
        errors = [line for line in err if "error:" in line]
        assert len(errors) == 1 and errors[0] == err[-1], err
        assert not [line for line in err if line not in errors and not line.startswith(("usage:", " "))], err
        assert {p.name for p in folder.rglob("*")} <= inputs, sorted(p.name for p in folder.rglob("*"))
    return status


# --- scenario files ---------------------------------------------------------------------------------

VALID_FIELDS = {
    "layout": st.sampled_from(["small5", "corridor6", "m.txt"]),
    "steps": st.integers(1, 2),
    "goal": st.sampled_from(["axe->tree", "axe->construction_site", "reach->tree",
                             "reach->construction_site"]),
    "social": st.sampled_from(["neutral", "cooperation", "conflict", "competition", "coercion", "exchange"]),
    "level": st.integers(0, 2),
}
BAD_FIELDS = {
    "layout": st.sampled_from(["nowhere", "missing.txt", "", "big.txt", "spaced.txt"]),
    "steps": st.sampled_from([0, -3, 501, 10**12, "2", 1.5]),
    "goal": st.sampled_from(["axe", "axe->moon", "", "log->tree", "bucket->tree", "reach->", 3]),
    "social": st.sampled_from(["friendship", "Cooperation", "", 1]),
    "level": st.sampled_from([-1, 99, "two", 1.5, float("nan")]),
}


def toml_value(value) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float) and value != value:
        return "nan"
    return repr(value)


@st.composite
def scenario_texts(draw) -> str:
    """A scenario file: valid half the time, else with one field wrong, a key misspelled, a robot's table
    left out, or the text cut short."""
    fault = draw(st.sampled_from([None, None, None, None, None, "field", "field", "field", "key", "table",
                                  "cut"]))
    broken = draw(st.sampled_from(sorted(VALID_FIELDS))) if fault == "field" else None
    broken_robot = draw(st.sampled_from(["yellow", "red"]))

    def value(name, robot=None):
        wrong = name == broken and (robot is None or robot == broken_robot)
        return toml_value(draw((BAD_FIELDS if wrong else VALID_FIELDS)[name]))

    lines = [f"layout = {value('layout')}", f"steps = {value('steps')}"]
    if fault == "key":
        lines.append(f"{draw(st.sampled_from(['stpes', 'level', 'seed', 'Layout']))} = 1")
    for robot in ("yellow", "red"):
        if fault == "table" and robot == broken_robot:
            continue
        lines += [f"[{robot}]", f"goal = {value('goal', robot)}"]
        if draw(st.booleans()) or broken == "social":
            lines.append(f"social = {value('social', robot)}")
        if draw(st.booleans()) or broken == "level":
            lines.append(f"level = {value('level', robot)}")
    text = "\n".join(lines) + "\n"
    return text[: draw(st.integers(1, len(text) - 1))] if fault == "cut" else text


@BOUNDED
@given(text=scenario_texts(), latin1=st.integers(0, 9))
def test_a_generated_scenario_file_runs_or_is_refused_in_one_line(text, latin1):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "s.toml"
        path.write_bytes(text.encode() + (b"# \xe9t\xe9\n" if latin1 == 0 else b""))  # Latin-1: not UTF-8
        maps = {"m.txt": ".T...\n.....\nY.A.R\n.....\n...C.\n", "big.txt": open_map(30),
                "spaced.txt": ". T . . .\n. . . . .\nY . A . R\n. . . . .\n. . . C .\n"}
        for name, layout in maps.items():
            (folder / name).write_text(layout)
        out = folder / "t.json"
        status = assert_accepted_or_refused(["run", "--file", str(path), "--horizon", "2", "--out", str(out)],
                                            folder, {"s.toml", *maps})
        event(f"status {status}")
        assert (status == 0) == out.is_file()


def open_map(n: int) -> str:
    rows = [["."] * n for _ in range(n)]
    rows[0][0], rows[n - 1][n - 1], rows[n // 2][n // 2], rows[0][n - 1] = "Y", "R", "A", "T"
    return "\n".join("".join(r) for r in rows) + "\n"


# --- layouts ----------------------------------------------------------------------------------------


@st.composite
def layout_texts(draw) -> str:
    """A map: its entities on distinct cells of a floor with some walls, then, one time in two, a fault (a
    symbol unknown, doubled or missing, spaces between symbols, a ragged row, no rows, too many cells)."""
    height, width = draw(st.integers(2, 8)), draw(st.integers(2, 8))
    entities = ["Y", "R", *draw(st.lists(st.sampled_from("ALB"), min_size=1, max_size=3, unique=True)),
                "T", *draw(st.sampled_from([[], ["C"]]))]
    assume(len(entities) <= height * width)
    cells = draw(st.permutations(range(height * width)))[: len(entities)]
    grid = [[draw(st.sampled_from("......#")) for _ in range(width)] for _ in range(height)]
    for cell, symbol in zip(cells, entities):
        grid[cell // width][cell % width] = symbol
    rows = ["".join(r) for r in grid]
    fault = draw(st.sampled_from([None] * 7 + ["unknown", "double", "missing", "spaces", "ragged", "empty",
                                               "huge"]))
    r = draw(st.integers(0, height - 1))
    if fault == "unknown":
        rows[r] = rows[r][:-1] + draw(st.sampled_from("x?Z~"))
    elif fault == "double":
        rows[r] = rows[r][:-1] + draw(st.sampled_from(entities))
    elif fault == "missing":
        rows = [row.replace(draw(st.sampled_from(["Y", "R"])), ".") for row in rows]
    elif fault == "spaces":
        rows[r] = " ".join(rows[r])
    elif fault == "ragged":
        rows[r] += "."
    elif fault == "empty":
        rows = ["; nothing but a comment"]
    elif fault == "huge":
        rows = [row * 25 for row in rows] * 25
    return "\n".join(rows) + "\n"


@settings(max_examples=150, deadline=None, derandomize=True)
@given(text=layout_texts())
def test_a_generated_layout_parses_or_is_refused_by_name(text):
    try:
        layout = parse_layout(text, name="generated")
    except ValueError as err:
        event("refused")
        assert "'generated'" in str(err)
        return
    event("parsed")
    assert isinstance(layout, Layout) and layout.height * layout.width <= MAX_CELLS
    assert len(set(layout.object_cells) | set(layout.agent_cells)) == len(layout.objects) + 2


@BOUNDED
@given(text=layout_texts())
def test_a_generated_layout_file_runs_or_is_refused_in_one_line(text):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "map.txt").write_text(text)
        scenario = folder / "s.toml"
        scenario.write_text('layout = "map.txt"\nsteps = 1\n[yellow]\ngoal = "reach->tree"\nlevel = 0\n'
                            '[red]\ngoal = "reach->tree"\nlevel = 0\n')
        status = assert_accepted_or_refused(["run", "--file", str(scenario), "--horizon", "2"], folder,
                                            {"map.txt", "s.toml"})
        event(f"status {status}")


# --- ratings CSVs -----------------------------------------------------------------------------------

COLUMNS = ["scenario", "step", "robot", "neutral", "cooperation", "conflict", "competition", "coercion",
           "exchange"]
VALID_CELLS = {"scenario": st.sampled_from(["1", "2"]), "step": st.sampled_from(["0", "1", "2"]),
               "robot": st.sampled_from(["yellow", "red", "Red"])}
BAD_CELLS = {"scenario": st.sampled_from(["73", "x", "", "1.5"]),
             "step": st.sampled_from(["-1", "3", "nan", ""]), "robot": st.sampled_from(["blue", ""])}
VALID_RATING = st.one_of(st.floats(min_value=0, max_value=1e308).map(repr), st.sampled_from(["0", "1", "7"]))
BAD_RATING = st.sampled_from(["-1", "-0.5", "nan", "inf", "1e309", "", "high"])


@st.composite
def ratings_files(draw) -> bytes:
    """A ratings CSV (columns in any order and case, a Latin-1 or UTF-16 or BOM-marked encoding), valid half
    the time, else with a column missing or one cell wrong."""
    header = draw(st.permutations(COLUMNS))
    header = [h.upper() if draw(st.integers(0, 4)) == 0 else h for h in header]
    rows = [[draw(VALID_CELLS.get(h.lower(), VALID_RATING)) for h in header]
            for _ in range(draw(st.integers(1, 4)))]
    fault = draw(st.sampled_from([None, None, None, "column", "cell", "cell", "encoding"]))
    if fault == "column":
        gone = draw(st.integers(0, len(header) - 1))
        header, rows = header[:gone] + header[gone + 1:], [r[:gone] + r[gone + 1:] for r in rows]
    elif fault == "cell":
        r, c = draw(st.integers(0, len(rows) - 1)), draw(st.integers(0, len(header) - 1))
        rows[r][c] = draw(BAD_CELLS.get(header[c].lower(), BAD_RATING))
    text = "\n".join(",".join(r) for r in [header, *rows]) + "\n"
    if fault == "encoding":
        return text.encode("latin-1") + ",,,,,,,,,é\n".encode("latin-1")
    return text.encode(draw(st.sampled_from(["utf-8", "utf-8-sig", "utf-16"])))


@settings(max_examples=150, deadline=None, derandomize=True)
@given(data=ratings_files())
def test_a_generated_ratings_csv_is_read_or_refused_naming_the_file(data, tmp_path_factory):
    import numpy as np

    from socialmdp.inference.experiments.evaluation import check_rating_steps

    path = tmp_path_factory.getbasetemp() / "generated_ratings.csv"
    path.write_bytes(data)
    try:
        ratings = read_human_ratings(path, [1, 2])
        check_rating_steps(ratings, {1: 2, 2: 2}, path)
    except ValueError as err:
        event("refused")
        assert str(path) in str(err)
        return
    event("read")
    assert ratings.social.shape == (len(ratings.scenario), 6)
    assert np.isfinite(ratings.social).all() and (ratings.social >= 0).all()
    assert set(ratings.scenario.tolist()) <= {1, 2} and ((0 <= ratings.step) & (ratings.step <= 2)).all()


# --- command lines ----------------------------------------------------------------------------------

TINY = ('layout = "small5"\nsteps = 2\n[yellow]\ngoal = "axe->tree"\nlevel = 1\n'
        '[red]\ngoal = "axe->tree"\nlevel = 0\n')
FLAG_VALUES = {
    "--steps": ["1", "2", "0", "-1", "501", "1000000000", "two"],
    "--seed": ["0", "3", "-1", "x"],
    "--tau": ["0.5", "1", "0", "-1", "nan", "inf", "x"],
    "--horizon": ["1", "2", "0"],
    "--fps": ["30", "0", "-1", "1e9", "nan"],
    "--size": ["160x128", "4096x4096", "0x0", "161x128", "big"],
    "--step-seconds": ["1", "0.5", "physical", "0", "1e9", "nan"],
    "--lead-seconds": ["0", "1", "-1", "1e9"],
    "--total-seconds": ["1", "100", "-1"],
    "--robot": ["diffdrive", "arm", "tank"],
    "--controller": ["push", "foo"],
    "--prune-below": ["0", "0.5", "1", "nan"],
    "--inert-hazard": ["0", "0.5", "1"],
    "--crf": ["18", "60", "-1"],
    "--camera": ["top", "stage", "side"],
}


@st.composite
def run_command_lines(draw) -> list[str]:
    flags = draw(st.lists(st.sampled_from(sorted(FLAG_VALUES)), max_size=4, unique=True))
    argv = []
    for flag in flags:
        argv += [flag, draw(st.sampled_from(FLAG_VALUES[flag]))]
    if "--horizon" not in flags:
        argv += ["--horizon", "2"]
    return argv


@BOUNDED
@given(flags=run_command_lines(), out=st.sampled_from(["t.json", "sub/t.json", "s.toml/x.json", "sub"]))
def test_a_generated_command_line_runs_or_is_refused_in_one_line(flags, out):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "s.toml").write_text(TINY)
        if out == "sub":
            (folder / "sub").mkdir()
        inputs = {"s.toml", "sub"} if out == "sub" else {"s.toml"}
        status = assert_accepted_or_refused(["run", "--file", str(folder / "s.toml"), *flags, "--out",
                                             str(folder / out)], folder, inputs)
        event(f"status {status}")
        assert (status == 0) == (folder / out).is_file()


@pytest.mark.parametrize("argv", [["render", "--scenarios", "3-1"], ["evaluate", "--scenarios", "9-2"]])
def test_an_empty_selection_is_refused_not_reported_as_done(argv, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert_accepted_or_refused(argv, tmp_path, set())


RENDER_FLAG_VALUES = {
    **FLAG_VALUES,
    "--scenarios": ["1,2", "3-1", "70-73", "x", "7"],
    "--levels": ["1,2", "2", "0,0", "-1", "a"],
    "--variants": ["mirror", "mirror,swap", "top", "stage", "upside"],
    "--encoding": ["archive", "web"],
    "--workers": ["0", "2", "-1"],
    "--scheduler": ["garbage", "tcp://host", "tcp://host:8786"],
    "--dask": ["local", "remote"],
}


@st.composite
def render_command_lines(draw) -> list[str]:
    flags = draw(st.lists(st.sampled_from(sorted(RENDER_FLAG_VALUES)), max_size=4, unique=True))
    argv = []
    for flag in flags:
        argv += [flag, draw(st.sampled_from(RENDER_FLAG_VALUES[flag]))]
    return argv if "--scenarios" in flags else ["--scenario", "7", *argv]


@settings(max_examples=60, deadline=None, derandomize=True)
@given(flags=render_command_lines())
def test_a_generated_render_command_line_is_started_or_refused_in_one_line(flags):
    """Every check `render` makes before its first video: a command line either reaches the batch runner
    (stubbed here: nothing is rendered) or is refused with one line, before any folder is made."""
    from unittest import mock

    from socialmdp.stimuli import render_cli

    with tempfile.TemporaryDirectory() as tmp, \
            mock.patch.object(render_cli, "_check_backend", return_value="a stub backend"), \
            mock.patch.object(render_cli, "_run", return_value=0) as run:
        folder = Path(tmp)
        status = assert_accepted_or_refused(["render", *flags, "--out", str(folder / "set")], folder, set())
        event(f"status {status}")
        assert (status == 0) == run.called
