"""A lone robot among several objects (`world.pushing.lone_reach`)."""

from socialmdp.world import parse_layout
from socialmdp.world.pushing import lone_reach

# Yellow stands at the mouth of a one-cell corridor with the bucket in it; its target is the corridor's
# third cell. Open at the far end, the bucket can be pushed through and out; closed, it ends on the
# target for good.
OPEN = parse_layout("""
#####..
Y.B....
#####..
C..A..T
......R
""", name="corridor-open")
CLOSED = parse_layout("""
#####..
Y.B.#..
#####..
C..A..T
......R
""", name="corridor-closed")


def test_an_object_in_the_way_is_pushed_through():
    target = OPEN.cell(1, 3)
    assert lone_reach(OPEN, OPEN.agent_cells[0], tuple(OPEN.object_cells), None, target) is True


def test_an_object_that_can_only_end_on_the_target_makes_it_unreachable():
    target = CLOSED.cell(1, 3)
    y, objects = CLOSED.agent_cells[0], tuple(CLOSED.object_cells)
    assert lone_reach(CLOSED, y, objects, None, target) is False
    # the bucket itself can be delivered there, and the axe along its row to the site
    assert lone_reach(CLOSED, y, objects, CLOSED.object_index("bucket"), target) is True
    assert lone_reach(CLOSED, CLOSED.cell(3, 4), objects, CLOSED.object_index("axe"),
                      CLOSED.landmark_cell("construction_site")) is True


def test_the_search_says_when_its_budget_leaves_the_question_open():
    target = OPEN.cell(1, 3)
    assert lone_reach(OPEN, OPEN.agent_cells[0], tuple(OPEN.object_cells), None, target, budget=1) is None


def test_delivery_steps_count_every_move_and_push():
    from socialmdp.world.grid import UNREACHABLE, distance_to_adjacent
    from socialmdp.world.pushing import delivery_steps

    layout = parse_layout("""
T.....
......
..A..Y
......
C....R
""", name="deliver")
    tree = layout.landmark_cell("tree")
    steps = delivery_steps(layout, tree)
    y, axe = layout.agent_cells[0], layout.object_cells[0]
    # 2 steps to stand right of the axe, 2 pushes left, 2 steps round below it, 1 push up: beside the
    # tree, which is never entered
    assert steps[y, axe] == 7
    # never below the free estimate (steps to its side plus its way beside the tree), equal on a straight run
    free = distance_to_adjacent(layout) + distance_to_adjacent(layout)[None, :, tree]
    ok = steps < UNREACHABLE
    assert (steps[ok] >= free[ok]).all()
    on_row = layout.cell(0, 3)
    assert steps[layout.cell(0, 4), on_row] == free[layout.cell(0, 4), on_row] == 2
    # delivered (beside the tree) with the robot beside it: 0; a corner object never leaves its corner
    assert steps[layout.cell(0, 2), layout.cell(0, 1)] == 0
    assert steps[layout.cell(1, 5), layout.cell(0, 5)] == UNREACHABLE


def test_reachable_states_is_the_breadth_first_closure_of_the_push_transitions():
    """`reachable_states` (its frontier marked in a mask) against a plain breadth-first search of
    `push_transitions`, from each robot's cell with the bucket, on both corridors."""
    from collections import deque

    from socialmdp.world.pushing import push_transitions, reachable_states

    for layout in (OPEN, CLOSED):
        nc, trans = layout.n_cells, push_transitions(layout)
        for robot in layout.agent_cells:
            start = robot * nc + layout.object_cells[layout.object_index("bucket")]
            seen, queue = {start}, deque([start])
            while queue:
                for nxt in trans[queue.popleft()]:
                    if int(nxt) not in seen:
                        seen.add(int(nxt))
                        queue.append(int(nxt))
            got = reachable_states(layout, [start])
            assert set(map(int, got.ravel().nonzero()[0])) == seen
            assert 1 < len(seen) < nc * nc
