"""Layouts from ASCII maps: the default world, and errors that name row, column and symbol."""

import pytest

from socialmdp.world import builtin_layout, default_layout, load_layout, parse_layout


def test_default_layout_has_the_paper_entities():
    layout = default_layout()
    assert (layout.height, layout.width) == (10, 10)
    assert layout.objects == ("axe", "log", "bucket")
    assert layout.landmarks == ("construction_site", "tree")
    cells = layout.initial_cells()
    assert len(set(cells)) == len(cells)


def test_default_layout_makes_exchange_pay():
    """Red starts nearer yellow's object (axe) and yellow nearer red's (log)."""
    from socialmdp.world.grid import distance_matrix

    layout = default_layout()
    D = distance_matrix(layout)
    y, r = layout.agent_cells
    axe, log = (layout.object_cells[layout.object_index(o)] for o in ("axe", "log"))
    assert D[r, axe] < D[y, axe]
    assert D[y, log] < D[r, log]


def test_render_round_trips():
    layout = builtin_layout("corridor6")
    again = parse_layout(layout.render().upper().replace("T", "T"), name="again")
    assert again.initial_cells() == layout.initial_cells()
    assert again.walls == layout.walls


@pytest.mark.parametrize("text, words", [
    ("Y.R\n.X.\nA.T", ["'X'", "row 1", "column 1"]),
    ("Y.R\nA.A\n..T", ["'A'", "row 1", "column 2", "appears again"]),
    ("Y..\nA.T", ["red"]),
    ("Y.R\n...", ["no object"]),
    ("YR.\nA..", ["no landmark"]),
    ("Y.R\nA..\n..", ["row 2", "columns"]),
])
def test_bad_maps_name_the_problem(text, words):
    with pytest.raises(ValueError) as err:
        parse_layout(text)
    for w in words:
        assert w in str(err.value)


def test_landmark_no_object_can_reach_is_rejected():
    text = "Y.R#.\nA..#.\n...#T"
    with pytest.raises(ValueError, match=r"'T' \(tree\) at row 2, column 4 cannot be reached"):
        parse_layout(text)


def test_object_in_a_corner_cannot_reach_a_landmark():
    # The axe sits in a corner: no robot can get behind it, so it can never move.
    text = "A.Y\n...\nR.T"
    with pytest.raises(ValueError, match="cannot be reached"):
        parse_layout(text)


def test_missing_file_and_unknown_builtin(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        load_layout("/nonexistent/map.txt")
    with pytest.raises(ValueError, match=f"layout file '{tmp_path}' is not a file"):
        load_layout(tmp_path)
    with pytest.raises(ValueError, match="no built-in layout 'nope'"):
        builtin_layout("nope")
