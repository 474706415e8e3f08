"""The examples run: a hand-written red against a level-2 yellow, rendered."""

import importlib.util
import json
import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_walk_to_takes_the_shortest_path_and_then_waits():
    from socialmdp.env import Situation
    from socialmdp.scenarios import paper_scenario
    from socialmdp.world.grid import NOOP
    from socialmdp.world.transition import step

    example = load("scripted_red")
    layout = paper_scenario(7).layout
    policy = example.WalkTo("red", "tree")
    cells, goal = layout.initial_cells(), layout.landmark_cell("tree")
    from socialmdp.world.grid import distance_to_adjacent

    start = distance_to_adjacent(layout)[cells[1], goal]          # the tree is never entered: beside it
    assert start > 0
    for t in range(int(start)):
        cells = step(layout, cells, (NOOP, policy.act(Situation(layout, cells, t))))
    assert layout.landmark_beside(cells[1]) == "tree"
    assert policy.act(Situation(layout, cells, 99)) == NOOP


@pytest.mark.render
def test_scripted_red_plays_against_a_level_2_yellow_and_renders(tmp_path, capsys):
    example = load("scripted_red")
    assert example.main(["--out", str(tmp_path), "--steps", "2", "--size", "160x128"]) == 0
    sidecar = json.loads((tmp_path / "scripted_red.json").read_text())
    assert (tmp_path / "scripted_red.mp4").stat().st_size > 0
    assert sidecar["agents"]["yellow"]["level"] == 2 and len(sidecar["steps"]) == 2
    assert sidecar["steps"][0]["beliefs"]["red"] is None  # the hand-written red keeps no belief
    assert "yellow thinks red is" in capsys.readouterr().out
