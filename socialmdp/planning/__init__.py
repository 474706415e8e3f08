"""Planning: the joint state graph, Bellman backups, nested level-0..L solvers and the acting agent."""

from socialmdp.planning.agent import Belief, SocialAgent, hypothesis_space, make_agents
from socialmdp.planning.nested import NestedPlanner, PlannerConfig

__all__ = ["Belief", "NestedPlanner", "PlannerConfig", "SocialAgent", "hypothesis_space", "make_agents"]
