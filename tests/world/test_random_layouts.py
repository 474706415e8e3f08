"""Seeded random layouts: valid, reproducible, varied, every goal reachable; the ``layouts`` command."""

import pytest

from socialmdp.cli import main
from socialmdp.world import parse_layout
from socialmdp.world.random_layouts import (
    WallSpec,
    every_goal_reachable,
    layout_map,
    random_layout,
    random_layouts,
)


@pytest.fixture(scope="module")
def family():
    return random_layouts(8, seed=5)


def test_layouts_have_every_entity_on_a_10x10_grid(family):
    for layout in family:
        assert (layout.height, layout.width) == (10, 10)
        assert layout.objects == ("axe", "log", "bucket")
        assert layout.landmarks == ("construction_site", "tree")
        cells = layout.initial_cells() + layout.landmark_cells
        assert len(set(cells)) == len(cells)
        assert not layout.wall_mask[list(cells)].any()
        assert layout.wall_mask.any()


def test_every_goal_is_reachable_by_each_robot(family):
    assert all(every_goal_reachable(layout) for layout in family)


def test_an_unreachable_goal_is_detected():
    open_map = parse_layout("""
..T..
.....
..A..
C....
Y...R
""")
    assert every_goal_reachable(open_map)
    walled = parse_layout("""
.#T..
.#...
.#A..
.#...
Y#C.R
""")
    assert not every_goal_reachable(walled)       # yellow is cut off from everything
    corner = parse_layout("""
L.T..
.....
..A..
C....
Y...R
""")
    assert not every_goal_reachable(corner)       # the log, in a corner, cannot leave it


def test_same_seed_same_layouts_and_prefixes_agree(family):
    again = random_layouts(3, seed=5)
    assert [layout_map(a) for a in again] == [layout_map(b) for b in family[:3]]
    assert random_layout(5, 2) == family[2]
    other = random_layouts(3, seed=6)
    assert [layout_map(a) for a in other] != [layout_map(b) for b in again]
    assert len({layout_map(x) for x in family}) == len(family)


def test_map_round_trips(family):
    for layout in family:
        back = parse_layout(layout_map(layout), name=layout.name)
        assert back == layout


def test_wall_spec_without_walls_gives_open_grids():
    layout = random_layout(1, 0, WallSpec(segments=(0, 0)))
    assert not layout.wall_mask.any()
    with pytest.raises(ValueError, match="segments"):
        WallSpec(segments=(3, 1))
    with pytest.raises(ValueError, match="seed"):
        random_layout(-1)


def test_layouts_command_prints_parsable_maps(capsys):
    assert main(["layouts", "--random", "2", "--seed", "7"]) == 0
    out = capsys.readouterr().out
    maps = [chunk for chunk in out.strip().split("\n\n")]
    assert len(maps) == 2
    parsed = [parse_layout(m) for m in maps]
    assert [layout_map(p) for p in parsed] == [layout_map(x) for x in random_layouts(2, 7)]


def test_layouts_command_writes_files(tmp_path):
    assert main(["layouts", "--random", "2", "--seed", "7", "--out", str(tmp_path)]) == 0
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == ["random-7-0.txt", "random-7-1.txt"]


def test_layouts_command_refuses_a_bad_count():
    with pytest.raises(SystemExit) as e:
        main(["layouts", "--random", "0"])
    assert e.value.code == 2


def test_builtin_listing(capsys):
    assert main(["layouts"]) == 0
    out = capsys.readouterr().out
    assert "; default" in out and "; small5" in out


def test_an_object_wedged_by_another_fails_the_check():
    # The axe and the log fill a one-cell-wide pocket: neither can ever move, though either alone could.
    wedged = parse_layout("""
......
T.#A#.
..#L#.
Y.#.#.
C..B..
.....R
""")
    assert not every_goal_reachable(wedged)
