"""The joint transition: pushes, blocked pushes, contested cells, and batch/scalar agreement."""

import numpy as np
import pytest

from socialmdp.world import parse_layout, step, step_batch
from socialmdp.world.grid import DOWN, LEFT, NOOP, RIGHT, UP
from socialmdp.world.transition import step_all

# Row 1 of this map: yellow at (1,0), axe at (1,1); red at (1,4).
MAP = """
.....
YA..R
.....
...#.
..T..
"""
L = parse_layout(MAP)
Y, R, AXE = L.initial_cells()


def cells(y, r, a):
    return (L.cell(*y), L.cell(*r), L.cell(*a))


def test_move_and_noop():
    assert step(L, cells((0, 0), (1, 4), (1, 1)), (DOWN, NOOP)) == cells((1, 0), (1, 4), (1, 1))
    assert step(L, L.initial_cells(), (NOOP, UP)) == cells((1, 0), (0, 4), (1, 1))


def test_push_moves_the_object_one_cell():
    assert step(L, L.initial_cells(), (RIGHT, NOOP)) == cells((1, 1), (1, 4), (1, 2))


def test_off_grid_and_wall_moves_fail():
    assert step(L, L.initial_cells(), (LEFT, RIGHT)) == L.initial_cells()
    s = cells((2, 3), (1, 4), (1, 1))
    assert step(L, s, (DOWN, NOOP)) == s                       # wall at (3, 3)


def test_push_into_wall_object_or_robot_fails():
    s = cells((1, 0), (1, 2), (1, 1))                         # red right behind the axe
    assert step(L, s, (RIGHT, NOOP)) == s
    s = cells((2, 1), (0, 0), (3, 1))                          # free cell beyond: the push goes through
    assert step(L, s, (DOWN, NOOP)) == cells((3, 1), (0, 0), (4, 1))
    s = cells((2, 2), (0, 0), (3, 2))
    assert step(L, s, (DOWN, NOOP)) == s                       # beyond is the tree, never entered
    s = cells((3, 1), (0, 0), (3, 2))
    assert step(L, s, (RIGHT, NOOP)) == s                      # beyond (3, 3) is a wall


def test_contested_cell_goes_to_yellow():
    s = cells((1, 2), (1, 4), (0, 0))
    assert step(L, s, (RIGHT, LEFT)) == cells((1, 3), (1, 4), (0, 0))


def test_no_swaps_and_no_following():
    s = cells((1, 2), (1, 3), (0, 0))
    assert step(L, s, (RIGHT, LEFT)) == s                      # swap fails for both
    # Yellow may not step into the cell red is leaving.
    assert step(L, s, (RIGHT, RIGHT)) == cells((1, 2), (1, 4), (0, 0))


def test_both_pushing_one_object_yellow_wins():
    s = cells((1, 0), (0, 1), (1, 1))
    assert step(L, s, (RIGHT, DOWN)) == cells((1, 1), (0, 1), (1, 2))


def test_push_into_the_cell_the_other_enters_gives_yellow_priority():
    s = cells((1, 0), (0, 2), (1, 1))                          # axe would go to (1,2); red wants (1,2)
    assert step(L, s, (RIGHT, DOWN)) == cells((1, 1), (0, 2), (1, 2))
    s = cells((0, 2), (1, 0), (1, 1))                          # roles swapped: yellow enters, red pushes
    assert step(L, s, (DOWN, RIGHT)) == cells((1, 2), (1, 0), (1, 1))


def test_random_batch_keeps_the_world_consistent():
    """No two entities share a cell, nothing enters a wall, scalar and batch agree."""
    rng = np.random.default_rng(0)
    free = np.flatnonzero(~L.wall_mask)
    states = np.array([rng.choice(free, 3, replace=False) for _ in range(2000)])
    actions = rng.integers(0, 5, size=(2000, 2))
    nxt = step_batch(L, states, actions)
    assert all(len(set(row)) == 3 for row in nxt.tolist())
    assert not L.wall_mask[nxt].any()
    moved = np.abs(nxt - states)
    assert np.all((moved == 0) | (moved == 1) | (moved == L.width))
    for i in range(0, 2000, 97):
        assert step(L, tuple(states[i]), tuple(actions[i])) == tuple(nxt[i])


def test_every_joint_action_at_once_is_step_batch():
    """`step_all` (rule 2 once per own action) gives what `step_batch` gives for each joint action,
    on a crowded map where pushes, blocked pushes and contested cells are common."""
    crowded = parse_layout("""
Y.A.
.#B.
LCR.
T...
""")
    for layout in (L, crowded):
        rng = np.random.default_rng(1)
        free = np.flatnonzero(~layout.wall_mask)
        states = np.array([rng.choice(free, layout.n_entities, replace=False) for _ in range(400)])
        out = step_all(layout, states)
        assert out.shape == (400, 5, 5, layout.n_entities)
        for a_y in range(5):
            for a_r in range(5):
                actions = np.tile([a_y, a_r], (400, 1))
                np.testing.assert_array_equal(out[:, a_y, a_r], step_batch(layout, states, actions))
    with pytest.raises(ValueError, match="cells must have shape"):
        step_all(L, np.zeros((2, 5), dtype=int))


def test_shapes_are_checked():
    with pytest.raises(ValueError, match="cells must have shape"):
        step_batch(L, np.zeros((2, 5), dtype=int), np.zeros((2, 2), dtype=int))
