"""A hand-written policy plays red against a level-2 Social MDP yellow, in MuJoCo, rendered to an MP4.

Red ignores everything social: it walks the shortest path to the tree and waits there (a "blocker" at
yellow's landmark). Yellow is the paper's level-2 robot of scenario 7 (cooperation, bring the axe to the
tree) and keeps a belief about red from what red does. Any object with ``name``, ``belief``,
``act(situation) -> action`` and ``observe(other_action)`` can play a robot (`socialmdp.env.Policy`); an
outside RL policy can instead drive ``socialmdp.env.GridWorld`` or ``MujocoWorld`` directly through the
PettingZoo API.

    MUJOCO_GL=egl python examples/scripted_red.py --out renders/examples --steps 6
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from socialmdp.env import Situation
from socialmdp.planning.agent import make_agents
from socialmdp.scenarios import paper_scenario
from socialmdp.settings import PhysicsSettings, RenderSettings, Settings
from socialmdp.stimuli.stimulus import render_stimulus
from socialmdp.world.grid import ACTIONS, NOOP, distance_to_adjacent, neighbour_table


class WalkTo:
    """Takes the move that shortens its geodesic distance to ``landmark`` most; no-op once there.

    Args:
        name: The robot it plays ("red").
        landmark: Where it goes.
    """

    belief = None  # keeps no belief about the other robot

    def __init__(self, name: str, landmark: str) -> None:
        self.name = name
        self.landmark = landmark
        self.index = ("yellow", "red").index(name)

    def act(self, situation: Situation) -> int:
        layout = situation.layout
        here = situation.cells[self.index]
        goal = layout.landmark_cell(self.landmark)                              # never entered: go beside it
        way = distance_to_adjacent(layout)[:, goal]
        nxt = neighbour_table(layout)[here]                                     # [A] cells, -1 blocked
        dist = np.where(nxt >= 0, way[np.maximum(nxt, 0)], np.iinfo(np.int64).max)
        dist[NOOP] = way[here] if way[here] else -1                             # stay once there
        return int(np.argmin(dist))

    def observe(self, other_action: int) -> None:
        pass


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("renders/examples"))
    parser.add_argument("--steps", type=int, default=6)
    parser.add_argument("--size", default="640x480")
    args = parser.parse_args(argv)
    width, height = (int(v) for v in args.size.split("x"))
    scenario = paper_scenario(7).with_levels(2, 0)  # yellow level 2; red's level is not used by WalkTo
    settings = Settings(render=RenderSettings(camera="stage", width=width, height=height, preset="fast"),
                        physics=PhysicsSettings(compare_discrete=False), steps=args.steps)
    yellow = make_agents(scenario.layout, scenario.yellow, scenario.red, scenario.levels, settings.planner)[0]
    red = WalkTo("red", "tree")
    result = render_stimulus(scenario, args.out / "scripted_red.mp4", settings=settings, agents=(yellow, red))
    for step in result.trajectory.steps:
        social = step.beliefs["yellow"]["social"]
        print(f"step {step.t}: yellow {ACTIONS[step.actions[0]]:<5} red {ACTIONS[step.actions[1]]:<5} "
              f"yellow thinks red is {max(social, key=social.get)}")
    print(f"{result.video} ({result.frames} frames) and {result.sidecar}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
