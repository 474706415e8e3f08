"""The replay observer: it recomputes the generator's own beliefs, and so recognises the generator's types."""

from __future__ import annotations

import json

import numpy as np
import pytest

from socialmdp.inference.observers.observer import SOCIALS, Episode
from socialmdp.inference.observers.replay import ReplayObserver
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal
from socialmdp.rewards import SocialGoal as S
from socialmdp.scenarios import Scenario
from socialmdp.simulate import run_discrete
from socialmdp.world.layout import parse_layout

SWAP = parse_layout("""
........
.YL....C
T....AR.
........
""", name="swap")
CONFIG = PlannerConfig(horizon=3, leaf_robot_obstacle=True)     # yellow helps: pushes the log 5 times
TYPES = (AgentType(PhysicalGoal("tree", "axe"), S.COOPERATION),
         AgentType(PhysicalGoal("construction_site", "log"), S.NONE))


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """A level-2 cooperator and a level-1 neutral robot, 8 steps, as the trajectory file records them."""
    scenario = Scenario(0, "swap", SWAP, TYPES[0], TYPES[1], (2, 1), 8)
    path = tmp_path_factory.mktemp("replay") / "swap.json"
    run_discrete(scenario, CONFIG).write(path, timings=False)
    data = json.loads(path.read_text())
    return data, Episode.from_json(data)


def test_replayed_true_types_hold_the_generators_beliefs(generated):
    """The agent replayed for each robot's true type ends every step with the belief the robot itself
    recorded (a step's record holds the belief after that step): the observer recomputes the
    generator, not an approximation of it."""
    data, ep = generated
    obs = ReplayObserver(config=CONFIG)
    obs.reset(ep)
    true = [obs.hypotheses.index(t) for t in TYPES]
    for t in range(ep.n_steps):
        obs.update(t)
        for k, name in enumerate(("yellow", "red")):
            recorded = np.asarray(data["steps"][t]["beliefs"][name]["joint"])
            np.testing.assert_allclose(obs.agents[k][true[k]].belief.probs, recorded, atol=1e-9)


def test_replay_ranks_the_cooperator_first(generated):
    _, ep = generated
    post = ReplayObserver(config=CONFIG).observe(ep)
    yellow = post.social[-1, 0]
    assert SOCIALS[int(np.argmax(yellow))] is S.COOPERATION, dict(zip([s.value for s in SOCIALS], yellow))
    np.testing.assert_allclose(post.social.sum(axis=2), 1.0, atol=1e-9)


def test_replay_needs_levels():
    with pytest.raises(ValueError, match="level >= 1"):
        ReplayObserver(levels=(0, 2))
    with pytest.raises(ValueError, match="red's level"):
        ReplayObserver(levels=(2, 9))


def test_the_replay_observer_refuses_robots_told_each_others_type():
    with pytest.raises(ValueError, match="known_types"):
        ReplayObserver(config=PlannerConfig(known_types=True))
