"""`PlannerConfig.pair_obstacles`: the lone solve of a goal of two objects (the construction site's axe and
log) treats the other objects at rest beside a landmark (a delivered bucket) as obstacles where they still
stand, and sees through them once they have moved."""

import numpy as np
import pytest

from socialmdp.goals import PhysicalGoal
from socialmdp.planning.leaves import LoneValues
from socialmdp.rewards import RewardParams
from socialmdp.world import parse_layout

# The bucket stands delivered beside the tree, in the lane between the objects and the construction site.
WORLD = parse_layout("""
C......
.......
.B.AL..
.T...YR
""", name="lane")
SITE = PhysicalGoal.of_landmark("construction_site")
BUCKET = 2 + WORLD.object_index("bucket")


def lone(pair_obstacles: bool, root: np.ndarray) -> LoneValues:
    return LoneValues(WORLD, RewardParams(), root, leaf_obstacles=True, pair_obstacles=pair_obstacles)


def states(bucket_cell: int, n: int = 400) -> np.ndarray:
    """``n`` joint states with distinct cells, the bucket in ``bucket_cell``."""
    rng = np.random.default_rng(0)
    free = [c for c in np.flatnonzero(~WORLD.blocked_mask) if c != bucket_cell]
    picks = np.array([rng.choice(free, size=4, replace=False) for _ in range(n)])
    cells = np.empty((n, 5), dtype=int)
    cells[:, [0, 1, 2, 3]] = picks
    cells[:, BUCKET] = bucket_cell
    return cells


def test_only_an_object_at_rest_beside_a_landmark_becomes_an_obstacle():
    root = np.array(WORLD.initial_cells())
    assert WORLD.landmark_beside(int(root[BUCKET])) == "tree"
    assert lone(True, root)._obstacles(0, SITE, False) == [BUCKET]
    assert lone(False, root)._obstacles(0, SITE, False) == []
    away = root.copy()
    away[BUCKET] = WORLD.cell(0, 6)                       # in the open, beside no landmark
    assert lone(True, away)._obstacles(0, SITE, False) == []


@pytest.mark.parametrize("agent", [0, 1])
def test_the_bucket_where_it_rests_costs_value_and_once_moved_costs_none(agent):
    root = np.array(WORLD.initial_cells())
    home = int(root[BUCKET])
    on, off = lone(True, root), lone(False, root)
    there = states(home)
    v_on = np.subtract(*on.at(agent, SITE, False, there))
    v_off = np.subtract(*off.at(agent, SITE, False, there))
    assert np.all(v_on <= v_off + 1e-9)                  # a wall can only lengthen a plan
    assert np.any(v_on < v_off - 1e-6)                   # and here it does
    moved = states(WORLD.cell(0, 6))
    np.testing.assert_array_equal(np.subtract(*on.at(agent, SITE, False, moved)),
                                  np.subtract(*off.at(agent, SITE, False, moved)))
