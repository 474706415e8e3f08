"""The freeze recorder plugs into the episode loop and finds a freeze the detector would."""

from socialmdp.env.episode import run_episode
from socialmdp.env.freeze_recorder import FreezeRecorder
from socialmdp.env.grid_world import GridWorld, run_discrete
from socialmdp.env.recorders import TrajectoryRecorder
from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal
from socialmdp.scenarios import Scenario
from socialmdp.settings import Settings
from socialmdp.world import parse_layout

WORLD = parse_layout("""
T.....
......
.YA..R
......
C.....
""", name="freeze-world")


def six_steps() -> Scenario:
    """Six steps of the freeze world: yellow wants its axe on the tree, red to reach the site."""
    return Scenario(0, "wait", WORLD, AgentType(PhysicalGoal("tree", "axe")),
                    AgentType(PhysicalGoal("construction_site", None)), (0, 0), 6)


class Waiter:
    """A policy that always no-ops."""

    belief = None

    def __init__(self, name: str) -> None:
        self.name = name

    def act(self, situation) -> int:
        return 0

    def observe(self, other_action: int) -> None:
        pass


class Walker(Waiter):
    """A policy that walks left: the state changes while it can, and a bump is no wait."""

    def act(self, situation) -> int:
        return 3


class Pacer(Waiter):
    """A policy that steps up and down in turn: it moves, but gets nowhere."""

    def act(self, situation) -> int:
        return 1 + situation.t % 2


def test_two_waiting_robots_are_recorded_as_frozen():
    scenario = six_steps()
    recorder = FreezeRecorder(k=5)
    world = GridWorld(scenario, Settings(steps=6))
    run_episode(scenario, (Waiter("yellow"), Waiter("red")), world, (recorder,))
    assert [(f.robot, f.start, f.length) for f in recorder.freezes] == [(0, 0, 6), (1, 0, 6)]
    assert recorder.to_dict()[0] == {"robot": "yellow", "start": 0, "length": 6, "kind": "wait",
                                     "blocked": False, "category": "freeze"}


def test_the_trajectory_record_carries_the_freezes():
    scenario = six_steps()
    trajectory = run_discrete(scenario, Settings(steps=6), agents=(Waiter("yellow"), Waiter("red")))
    assert [(f.robot, f.start, f.length) for f in trajectory.freezes] == [(0, 0, 6), (1, 0, 6)]
    record = trajectory.to_dict()["freezes"]
    assert record["k"] == 5
    assert record["runs"][1] == {"robot": "red", "start": 0, "length": 6, "kind": "wait",
                                  "blocked": False, "category": "freeze"}


def test_a_robot_that_moves_is_not_frozen_in_the_record():
    scenario = six_steps()
    trajectory = run_discrete(scenario, Settings(steps=6), agents=(Waiter("yellow"), Walker("red")))
    assert trajectory.to_dict()["freezes"]["runs"] == []


def test_a_robot_pacing_back_and_forth_is_recorded_as_frozen():
    scenario = six_steps()
    trajectory = run_discrete(scenario, Settings(steps=6), agents=(Waiter("yellow"), Pacer("red")))
    runs = trajectory.to_dict()["freezes"]["runs"]
    assert runs == [{"robot": "red", "start": 0, "length": 6, "kind": "pace", "blocked": False,
                     "category": "freeze"}]


def test_a_wait_for_a_hindering_partner_is_recorded_as_blocking():
    # The same two waiters, red a competitor: yellow's wait is red's standoff (blocking), red's a freeze.
    base = six_steps()
    scenario = Scenario(0, "wait", WORLD, base.yellow, AgentType(base.red.goal, SocialGoal.COMPETITION),
                        (0, 0), 6)
    for recorder in (FreezeRecorder(k=5), TrajectoryRecorder()):
        run_episode(scenario, (Waiter("yellow"), Waiter("red")), GridWorld(scenario, Settings(steps=6)),
                    (recorder,))
        freezes = recorder.freezes if isinstance(recorder, FreezeRecorder) else recorder.trajectory.freezes
        assert [(f.robot, f.category) for f in freezes] == [(0, "blocking"), (1, "freeze")]


def test_the_record_uses_the_recorders_k():
    scenario = six_steps()
    recorder = TrajectoryRecorder(freeze_k=7)
    world = GridWorld(scenario, Settings(steps=6))
    run_episode(scenario, (Waiter("yellow"), Waiter("red")), world, (recorder,))
    assert recorder.trajectory.freezes == [] and recorder.trajectory.to_dict()["freezes"]["k"] == 7
