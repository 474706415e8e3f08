"""Exact values of one robot pursuing one physical goal alone: the planner's values beyond its horizon.

For "object o to landmark L" the state is (robot cell, object cell), ``n_cells**2`` states
(`socialmdp.world.pushing`); for "reach landmark L" it is the robot cell. The robot follows
the optimal policy of ``r(g) - c(a)``; we keep the discounted sums of the physical reward
(``Vr``) and of the action cost (``Vc``) under that policy separately, so that any linear
reward that weights them differently can be estimated beyond the horizon.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from socialmdp.planning.bellman import exact_q, policy_evaluation
from socialmdp.rewards import PhysicalGoal, RewardParams, action_costs, physical_reward
from socialmdp.world.grid import neighbour_table
from socialmdp.world.layout import Layout
from socialmdp.world.pushing import push_transitions


@dataclass(frozen=True)
class GoalValues:
    """Discounted reward and cost sums of the optimal lone pursuit of one goal.

    Attributes:
        Vr: ``[n_states]`` discounted sum of r(g) under the optimal policy.
        Vc: ``[n_states]`` discounted sum of c(a) under the same policy.
        pushing: True when the state is (robot, object), False when it is the robot's cell.
    """

    Vr: np.ndarray
    Vc: np.ndarray
    pushing: bool

    def index(self, layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray) -> np.ndarray:
        """State indices ``[N]`` of robot ``agent`` in joint states ``cells [N, E]``."""
        a = cells[:, agent]
        if not self.pushing:
            return a
        return a * layout.n_cells + cells[:, 2 + layout.object_index(goal.obj)]


@lru_cache(maxsize=256)
def goal_values(layout: Layout, goal: PhysicalGoal, params: RewardParams = RewardParams()) -> GoalValues:
    """Solve the lone robot's MDP for ``goal`` exactly (policy iteration) and split its value."""
    goal.validate(layout)
    # The lone robot's states as joint states (robot in yellow's slot, the goal's object in its
    # own), so that r(g) comes from the one definition in `socialmdp.rewards`.
    if goal.obj is None:
        succ = np.where(neighbour_table(layout) >= 0, neighbour_table(layout),
                        np.arange(layout.n_cells)[:, None])
        robot, obj = np.arange(layout.n_cells), None
    else:
        succ = push_transitions(layout)
        robot, obj = np.divmod(np.arange(layout.n_cells ** 2), layout.n_cells)
    cells = np.zeros((robot.size, layout.n_entities), dtype=np.int64)
    cells[:, 0] = robot
    if obj is not None:
        cells[:, 2 + layout.object_index(goal.obj)] = obj
    r = physical_reward(layout, goal, 0, cells, params)                   # [n_states]
    c = action_costs(params)                                             # [A]
    n, n_a = succ.shape
    # Own-first shapes with a dummy "other" axis of size 1 that always acts deterministically.
    succ3 = succ[:, :, None]
    r_after = r[succ]                                                    # [n, A]
    one = np.ones((n, 1))
    Q = exact_q(succ3, r_after - c[None, :], one, params.gamma)
    policy = Q.argmax(axis=1)
    Vr = policy_evaluation(succ3, r_after, one, policy, params.gamma)
    Vc = policy_evaluation(succ3, np.broadcast_to(c, (n, n_a)).copy(), one, policy, params.gamma)
    return GoalValues(Vr=Vr, Vc=Vc, pushing=goal.obj is not None)
