"""Hand-made episodes in small worlds, shared by the observer tests."""

from __future__ import annotations

import numpy as np
import pytest

from socialmdp.inference.observers.observer import Episode
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal, RewardParams, SocialGoal
from socialmdp.world.grid import action_index
from socialmdp.world.layout import parse_layout
from socialmdp.world.transition import step

# Red (R) wants the log (L) beside the tree (T); yellow (Y) wants the axe (A) beside the construction site
# (C). Landmark cells are never entered: an object is delivered on a free cell next to its landmark.
HELP_MAP = """
.........
.R.L....T
.........
C...A.Y..
.........
"""
# Red waits a step, pushes the log twice toward the tree and steps aside (revealing its goal); yellow
# delivers its axe beside the construction site (steps 0-3, the axe left where it can still be pushed),
# walks to the log (4-7) and pushes it beside the tree (8-9).
HELP_YELLOW = "left left left left up up right right right right".split()
HELP_RED = "noop right right right up noop noop noop noop noop".split()
HELP_START = 4          # the step at which yellow, its axe delivered, turns toward the log

FAST = PlannerConfig(horizon=3, params=RewardParams(distance="agent"))
"""The observers' planner here. The hand-made episodes were drawn for the agent-centric d, under which a
robot's walk toward an object already says what it wants (red waiting beside the tree for its log, yellow
turning to the log); under the object-centric default a walk earns nothing until the push, so these few
steps say less and the posteriors turn later (cooperation first from step 8 of the help episode, when yellow
stands beside the log, not 7; tested on the default in test_model_observers.py)."""


def make_episode(text: str, yellow: list[str], red: list[str], truth=None) -> Episode:
    """An episode from a map and both robots' action names (the transition fills in the cells)."""
    layout = parse_layout(text, "hand")
    actions = np.array([[action_index(a), action_index(b)] for a, b in zip(yellow, red, strict=True)])
    cells = [layout.initial_cells()]
    for a in actions:
        cells.append(step(layout, cells[-1], (int(a[0]), int(a[1]))))
    return Episode(layout, np.array(cells), actions, truth)


@pytest.fixture(scope="session")
def help_episode() -> Episode:
    truth = (AgentType(PhysicalGoal("construction_site", "axe"), SocialGoal.COOPERATION),
             AgentType(PhysicalGoal("tree", "log"), SocialGoal.NONE))
    return make_episode(HELP_MAP, HELP_YELLOW, HELP_RED, truth)


@pytest.fixture(scope="session")
def help_posteriors(help_episode):
    """Social MDP and inverse-planning posteriors on the helping episode (one shared planner cache).

    The watched robot's choice is Eq. 7's softmax at the planner's tau (``action_tau=None``): the
    hand-made actions are plain to a person but not each the model's best, and the evaluation's
    near-greedy default (10) punishes every such step hard (docs/EVALUATION.md).
    """
    from socialmdp.inference import InverseObserver, PlannerCache, SocialMDPObserver, observe_all

    cache = PlannerCache(FAST)
    return observe_all([SocialMDPObserver(cache=cache, action_tau=None),
                        InverseObserver(cache=cache, action_tau=None)], help_episode)
