"""An episode that comes back to a state reuses that state's planner, and no decision changes."""

from collections import OrderedDict

import numpy as np

from socialmdp.env.episode import Situation, as_policy, decide, observe, run_episode
from socialmdp.env.grid_world import GridWorld
from socialmdp.planning.agent import RECENT_PLANNERS, make_agents
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal
from socialmdp.scenarios import Scenario
from socialmdp.settings import Settings
from socialmdp.world import parse_layout

WORLD = parse_layout("""
T.....
Y.....
..A..R
......
C.....
""", name="reuse-world")
CONFIG = PlannerConfig(horizon=3, inert_hazard=0.0)
"""Without the belief that the other has stopped, these robots wait and come back to states (with it they
do not); that belief enters only the acting robots' mixture solves, which are never reused."""


def test_a_state_seen_again_reuses_its_planner():
    recent: OrderedDict = OrderedDict()
    a = WORLD.initial_cells()                                          # (6, 17, 14)
    b, c = (7, 17, 14), (8, 17, 14)
    first = Situation(WORLD, a, 0, recent).planner(CONFIG)
    again = Situation(WORLD, a, 1, recent)
    assert again.planner(CONFIG) is first
    assert again.graph_seconds == 0.0 and again.graph_states == first.graph.n_states
    other = Situation(WORLD, b, 2, recent).planner(CONFIG)
    assert other is not first and Situation(WORLD, a, 3, recent).planner(CONFIG) is first
    Situation(WORLD, c, 4, recent).planner(CONFIG)                 # a, b, a, c: b is the oldest now
    assert len(recent) == RECENT_PLANNERS
    assert Situation(WORLD, b, 5, recent).planner(CONFIG) is not other
    exact = PlannerConfig(solver="exact", horizon=3)                 # warm-started: never reused
    p = Situation(WORLD, a, 6, recent).planner(exact)
    assert Situation(WORLD, a, 7, recent).planner(exact) is not p
    assert Situation(WORLD, a, 8, None).planner(CONFIG) is not first


def scenario() -> Scenario:
    """Yellow, next to the tree it wants to reach, has nothing to do; red wants the axe on the site."""
    return Scenario(0, "reuse", WORLD, AgentType(PhysicalGoal("tree", None)),
                    AgentType(PhysicalGoal("construction_site", "axe")), (2, 1), 8)


def fresh_planners_each_step(s: Scenario) -> list[tuple]:
    """The episode loop without reuse: each step's actions and both robots' beliefs after it."""
    agents = make_agents(s.layout, s.yellow, s.red, s.levels, CONFIG)
    policies = [as_policy(a) for a in agents]
    world = GridWorld(s, Settings(planner=CONFIG))
    world.reset()
    out = []
    while world.agents:
        decision = decide(policies, Situation(s.layout, world.cells, world.t))
        world.step(dict(zip(("yellow", "red"), decision.actions)))
        observe(policies, decision.actions)
        out.append((decision.actions, agents[0].belief.probs.copy(), agents[1].belief.probs.copy()))
    return out


def test_reused_planners_make_the_same_decisions_and_beliefs():
    s = scenario()
    agents = make_agents(s.layout, s.yellow, s.red, s.levels, CONFIG)
    result = run_episode(s, agents, GridWorld(s, Settings(planner=CONFIG)))
    assert sum(r.graph_seconds == 0.0 for r in result.records) >= 2      # it came back to states
    fresh = fresh_planners_each_step(s)
    assert [r.actions for r in result.records] == [f[0] for f in fresh]
    for record, (_, b_y, b_r) in zip(result.records, fresh):
        assert record.beliefs["yellow"]["joint"] == [round(float(p), 10) for p in b_y]
        assert record.beliefs["red"]["joint"] == [round(float(p), 10) for p in b_r]
    np.testing.assert_array_equal(agents[0].belief.probs, fresh[-1][1])  # to the last bit
    np.testing.assert_array_equal(agents[1].belief.probs, fresh[-1][2])
