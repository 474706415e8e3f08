"""The freeze recorder plugs into the episode loop and finds a freeze the detector would."""

from socialmdp.env.episode import run_episode
from socialmdp.env.freeze_recorder import FreezeRecorder
from socialmdp.env.grid_world import GridWorld
from socialmdp.rewards import AgentType, PhysicalGoal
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


class Waiter:
    """A policy that always no-ops."""

    belief = None

    def __init__(self, name: str) -> None:
        self.name = name

    def act(self, situation) -> int:
        return 0

    def observe(self, other_action: int) -> None:
        pass


def test_two_waiting_robots_are_recorded_as_frozen():
    goal = AgentType(PhysicalGoal("tree", "axe"))
    red = AgentType(PhysicalGoal("construction_site", None))
    scenario = Scenario(0, "wait", WORLD, goal, red, (0, 0), 6)
    recorder = FreezeRecorder(k=5)
    world = GridWorld(scenario, Settings(steps=6))
    run_episode(scenario, (Waiter("yellow"), Waiter("red")), world, (recorder,))
    assert [(f.robot, f.start, f.length) for f in recorder.freezes] == [(0, 0, 6), (1, 0, 6)]
    assert recorder.to_dict()[0] == {"robot": "yellow", "start": 0, "length": 6}
