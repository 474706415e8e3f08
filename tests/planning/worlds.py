"""Tiny worlds whose right behaviour is obvious, shared by the planning tests."""

from socialmdp.env.grid_world import run_discrete
from socialmdp.planning.agent import SocialAgent
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal, SocialGoal
from socialmdp.scenarios import Scenario
from socialmdp.world import parse_layout

# Red (the owner) waits at the tree; its axe lies next to yellow, whose own goal is simply
# to stay by the construction site. Only a social yellow has a reason to touch the axe.
HELP_MAP = """
C.....
YA..TR
......
"""
HELP = parse_layout(HELP_MAP, name="help")
AXE_TO_TREE = PhysicalGoal("tree", "axe")
STAY_AT_SITE = PhysicalGoal("construction_site", None)

# Each robot starts next to the other's object, pushing toward the other's landmark.
SWAP_MAP = """
........
.YL....C
T....AR.
........
"""
SWAP = parse_layout(SWAP_MAP, name="swap")
YELLOW_SWAP = PhysicalGoal("tree", "axe")
RED_SWAP = PhysicalGoal("construction_site", "log")

# Two robots, one object between them, one landmark: a race.
RACE_MAP = """
...T...
.......
Y..A..R
.......
"""
RACE = parse_layout(RACE_MAP, name="race")
RACE_GOAL = PhysicalGoal("tree", "axe")

CONFIG = PlannerConfig(horizon=6)


def run(layout, yellow: AgentType, red: AgentType, levels, steps, yellow_hyp, red_hyp,
        socials=tuple(SocialGoal), config=CONFIG):
    """Run an episode where each robot entertains the given physical-goal hypotheses of the other."""
    agents = (SocialAgent(0, yellow, levels[0], tuple(yellow_hyp), config, socials=tuple(socials)),
              SocialAgent(1, red, levels[1], tuple(red_hyp), config, socials=tuple(socials)))
    scenario = Scenario(0, layout.name, layout, yellow, red, tuple(levels), steps)
    return run_discrete(scenario, config, agents=agents), agents


def pushes(layout, traj, robot: int, obj: str):
    """Steps at which ``robot``'s action moved object ``obj``."""
    from socialmdp.world.transition import step

    k = 2 + layout.object_index(obj)
    out = []
    for rec in traj.steps:
        alone = list(rec.actions)
        alone[1 - robot] = 0
        nxt = step(layout, rec.cells, tuple(alone))
        if nxt[k] != rec.cells[k] and nxt[robot] == rec.cells[k]:
            out.append(rec.t)
    return out
