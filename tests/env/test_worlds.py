"""The World interface: PettingZoo's checkers on both worlds, rewards, one loop, policies, robot kinds."""

import os
import warnings

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from pettingzoo.test import parallel_api_test, parallel_seed_test  # noqa: E402

from socialmdp.env import GridWorld, MujocoWorld, Recorder, run_episode  # noqa: E402
from socialmdp.env.grid_world import run_discrete  # noqa: E402
from socialmdp.env.robots import ROBOT_KINDS, RobotKind, register_robot_kind  # noqa: E402
from socialmdp.planning.agent import make_agents  # noqa: E402
from socialmdp.planning.nested import PlannerConfig  # noqa: E402
from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal, physical_reward  # noqa: E402
from socialmdp.scenarios import Scenario  # noqa: E402
from socialmdp.settings import PhysicsSettings, RobotSpec, Settings  # noqa: E402
from socialmdp.world.grid import NOOP, RIGHT, UP  # noqa: E402
from socialmdp.world.layout import parse_layout  # noqa: E402
from socialmdp.world.transition import step  # noqa: E402

PUSH_MAP = """
.....
YA.T.
....R
C....
"""
FAST = Settings(planner=PlannerConfig(horizon=3), physics=PhysicsSettings(frames=False, step_time_limit=6.0))


def scenario(steps: int = 3, social: SocialGoal = SocialGoal.NONE, levels=(0, 0)) -> Scenario:
    layout = parse_layout(PUSH_MAP, name="push")
    return Scenario(0, "push", layout, AgentType(PhysicalGoal("tree", "axe"), social),
                    AgentType(PhysicalGoal("construction_site", "axe")), levels=levels, steps=steps)


@pytest.mark.parametrize("world", [GridWorld, MujocoWorld])
def test_pettingzoo_checkers_pass(world):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the API test reports a broken contract as a warning
        parallel_api_test(world(scenario(steps=3), FAST), num_cycles=10)
    parallel_seed_test(lambda: world(scenario(steps=3), FAST), num_cycles=10)


def test_grid_world_steps_the_joint_transition_and_truncates_at_the_step_count():
    sc = scenario(steps=2)
    env = GridWorld(sc, FAST)
    obs, infos = env.reset(seed=1)
    start = sc.layout.initial_cells()
    assert env.agents == ["yellow", "red"] and tuple(obs["red"]) == start
    obs, rewards, terms, truncs, _ = env.step({"yellow": RIGHT, "red": UP})
    assert tuple(obs["yellow"]) == step(sc.layout, start, (RIGHT, UP))
    assert not any(terms.values()) and not any(truncs.values())
    _, _, _, truncs, _ = env.step({"yellow": NOOP, "red": NOOP})
    assert all(truncs.values()) and env.agents == []


def test_rewards_are_each_robots_own_level_reward():
    """Level 0: r(g_i) - c(a_i). Cooperation at level 1: + r(g_j) of the other's true goal."""
    sc = scenario(steps=2)
    env = GridWorld(sc, FAST)
    env.reset()
    nxt = step(sc.layout, env.cells, (RIGHT, NOOP))
    _, rewards, _, _, _ = env.step({"yellow": RIGHT, "red": NOOP})
    state = np.array([nxt])
    r_y = physical_reward(sc.layout, sc.yellow.goal, 0, state)[0]
    r_r = physical_reward(sc.layout, sc.red.goal, 1, state)[0]
    assert rewards == pytest.approx({"yellow": r_y - 1.0, "red": r_r - 0.1})
    helper = GridWorld(scenario(social=SocialGoal.COOPERATION, levels=(1, 0)), FAST)
    helper.reset()
    _, rewards, _, _, _ = helper.step({"yellow": RIGHT, "red": NOOP})
    assert rewards["yellow"] == pytest.approx(r_y + r_r - 1.0)


class PushRight:
    """A hand-written policy: always right (a `socialmdp.env.Policy`)."""

    belief = None

    def __init__(self, name):
        self.name = name
        self.seen = []

    def act(self, situation):
        return RIGHT

    def observe(self, other_action):
        self.seen.append(other_action)


class Counter(Recorder):
    def __init__(self):
        self.calls = []

    def start(self, episode):
        self.calls.append(("start", episode.steps))

    def on_frame(self, frame):
        self.calls.append(("frame", frame.step))

    def on_step(self, record):
        self.calls.append(("step", record.t))

    def finish(self, end):
        self.calls.append(("finish", end.ended))


@pytest.mark.parametrize("world", [GridWorld, MujocoWorld])
def test_one_loop_drives_both_worlds_with_any_policy(world):
    sc = scenario(steps=2)
    settings = Settings(planner=FAST.planner, physics=PhysicsSettings(step_time_limit=6.0))
    yellow = PushRight("yellow")
    red = make_agents(sc.layout, sc.yellow, sc.red, sc.levels, settings.planner)[1]
    counter = Counter()
    result = run_episode(sc, (yellow, red), world(sc, settings), (counter,))
    assert [r.actions[0] for r in result.records] == [RIGHT, RIGHT]
    assert yellow.seen == [r.actions[1] for r in result.records]
    kinds = [c[0] for c in counter.calls]
    assert kinds[0] == "start" and kinds[-1] == "finish" and kinds.count("step") == 2
    assert ("frame" in kinds) == (world is MujocoWorld)  # frames only where there is time
    assert kinds.index("frame" if world is MujocoWorld else "step") == 1  # frame 0 before the first step
    assert result.records[0].graph_states > 0  # red planned on the step's shared graph


def test_grid_world_and_run_discrete_agree():
    sc = scenario(steps=3, levels=(1, 0))
    traj = run_discrete(sc, FAST)
    agents = make_agents(sc.layout, sc.yellow, sc.red, sc.levels, FAST.planner, FAST.seed)
    result = run_episode(sc, agents, GridWorld(sc, FAST))
    assert [r.actions for r in result.records] == [s.actions for s in traj.steps]
    assert result.final_cells == traj.final_cells


def test_a_new_robot_kind_plugs_in_without_touching_the_loop():
    default = ROBOT_KINDS["diffdrive"]
    built = []

    def scene(layout, physics):
        built.append(layout.name)
        return default.build_scene(layout, physics)

    register_robot_kind(RobotKind("probe", scene, "push", default.tasks_for_step))
    try:
        settings = Settings(planner=FAST.planner,
                            physics=PhysicsSettings(frames=False, robot=RobotSpec(kind="probe")))
        world = MujocoWorld(scenario(steps=1), settings)
        assert built == ["push"] and world.physical_record()["controller"] == "push"
        with pytest.raises(ValueError, match="robot kind 'nope' is not one of"):
            MujocoWorld(scenario(), Settings(physics=PhysicsSettings(robot=RobotSpec(kind="nope"))))
        with pytest.raises(ValueError, match="controller kind"):
            MujocoWorld(scenario(), Settings(physics=PhysicsSettings(robot=RobotSpec(controller="nope"))))
    finally:
        del ROBOT_KINDS["probe"]


def test_mujoco_world_reports_poses_and_typed_steps():
    env = MujocoWorld(scenario(steps=1), FAST)
    _, infos = env.reset()
    assert set(infos["yellow"]["poses"]) == set(env.layout.entity_names)
    obs, _, _, truncs, infos = env.step({"yellow": RIGHT, "red": NOOP})
    p = env.last_physical
    assert p.task("yellow").kind == "push" and p.observed == tuple(obs["yellow"]) and p.matches
    assert all(truncs.values()) and infos["red"]["poses"]["axe"][0] > -0.25  # pushed from x = -0.5 to 0
