"""The near-tie rule: a robot with an open goal does not choose no-op over a move by a hair."""

from dataclasses import dataclass

import numpy as np

from socialmdp.planning.agent import SocialAgent
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal
from socialmdp.world import parse_layout
from socialmdp.world.grid import NOOP, RIGHT

WORLD = parse_layout("""
.....T
Y.A...
R....C
......
""", name="ties")
GOAL = AgentType(PhysicalGoal("tree", "axe"))


@dataclass
class Graph:
    cells: np.ndarray


class FixedQ:
    """A stand-in planner whose level-0 Q at the root is given (the rule reads only Q and the state)."""

    def __init__(self, q, cells=None, margin=0.05):
        self.layout = WORLD
        self.config = PlannerConfig(noop_margin=margin)
        self.graph = Graph(np.array([WORLD.initial_cells() if cells is None else cells]))
        self.q = np.array([q], dtype=float)

    def level0_q(self, agent, own):
        return self.q


def robot():
    return SocialAgent(0, GOAL, 0, (GOAL.goal,))


def test_noop_winning_by_a_hair_gives_way_to_the_best_move():
    q = [100.81, 100.0, 100.0, 100.0, 100.80]
    assert robot().act(FixedQ(q)) == RIGHT
    assert robot().act(FixedQ(q, margin=0.0)) == NOOP


def test_noop_winning_clearly_is_kept():
    assert robot().act(FixedQ([101.0, 100.0, 100.0, 100.0, 100.80])) == NOOP


def test_a_finished_goal_may_wait():
    y, r, axe = WORLD.initial_cells()
    done = (WORLD.cell(0, 4), r, WORLD.landmark_cell("tree"))      # axe on the tree, yellow beside it
    assert robot().act(FixedQ([100.81, 100.0, 100.0, 100.0, 100.80], cells=done)) == NOOP
