"""Exact values of one robot pursuing one physical goal alone: the planner's values beyond its horizon.

For "object o to landmark L" the state is (robot cell, object cell), ``n_cells**2`` states
(`socialmdp.world.pushing`); for "reach landmark L" it is the robot cell. The robot follows
the optimal policy of ``r(g) - c(a)``; we keep the discounted sums of the physical reward
(``Vr``) and of the action cost (``Vc``) under that policy separately, so that any linear
reward that weights them differently can be estimated beyond the horizon.

``blocked`` cells (the other objects where they stand) are walls for this lone robot: it
walks round them and cannot push its object into them, while r(g) keeps the layout's own
distances. With the other objects as obstacles the values are exact for a lone robot that
leaves them in place; the planner's search covers pushing them out of the way.

The lone MDP is deterministic, so a policy's value is a discounted sum along one path:
`discounted_path_sum` computes it by pointer doubling (2^12 steps, gamma^4096 < 1e-17) in a
dozen vectorised gathers, and policy iteration needs no linear solve.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from socialmdp.planning.bellman import row_max
from socialmdp.rewards import PhysicalGoal, RewardParams, action_costs, physical_reward
from socialmdp.world.grid import neighbour_table
from socialmdp.world.layout import Layout
from socialmdp.world.pushing import push_transitions

DOUBLINGS = 12


@dataclass(frozen=True)
class GoalValues:
    """Discounted reward and cost sums of the optimal lone pursuit of one goal.

    Attributes:
        Vr: ``[n_states]`` discounted sum of r(g) under the optimal policy.
        Vc: ``[n_states]`` discounted sum of c(a) under the same policy.
        pushing: True when the state is (robot, object), False when it is the robot's cell.
        Q: ``[n_states, A]`` the lone robot's action values, ``r(g) - c(a) + gamma (Vr - Vc)`` of the
            successor: a joint rollout beyond the search acts on them (`NestedPlanner.leaf_values`).
    """

    Vr: np.ndarray
    Vc: np.ndarray
    pushing: bool
    Q: np.ndarray

    def index(self, layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray) -> np.ndarray:
        """State indices ``[N]`` of robot ``agent`` in joint states ``cells [N, E]``."""
        a = cells[:, agent]
        if not self.pushing:
            return a
        return a * layout.n_cells + cells[:, 2 + layout.object_index(goal.obj)]


def discounted_path_sum(nxt: np.ndarray, x: np.ndarray, gamma: float) -> np.ndarray:
    """``V[s] = sum_t gamma^t x[s_t]`` along the deterministic chain ``s_{t+1} = nxt[s_t]``, ``s_0 = s``.

    Pointer doubling: after k rounds ``acc`` sums 2^k steps and ``jump`` is the 2^k-th successor.
    """
    acc = x.astype(float).copy()
    jump = nxt.copy()
    g = gamma
    for _ in range(DOUBLINGS):
        acc = acc + g * acc[jump]
        jump = jump[jump]
        g *= g
    return acc


def deterministic_policy_iteration(succ: np.ndarray, reward: np.ndarray, gamma: float,
                                   init_values: np.ndarray | None = None, max_iter: int = 500) -> np.ndarray:
    """Optimal policy ``[n]`` of a deterministic MDP, ``succ [n, A]``, ``reward [n, A]``.

    Starts from the greedy policy of ``init_values`` (default: of the immediate reward). A state
    keeps its action unless another is better by more than 1e-10, so the loop ends.
    """
    rows = np.arange(succ.shape[0])
    start = reward if init_values is None else reward + gamma * init_values[succ]
    policy = start.argmax(axis=1)
    for _ in range(max_iter):
        V = discounted_path_sum(succ[rows, policy], reward[rows, policy], gamma)
        Q = reward + gamma * V[succ]
        better = row_max(Q) > Q[rows, policy] + 1e-10
        if not better.any():
            return policy
        policy = np.where(better, Q.argmax(axis=1), policy)
    raise RuntimeError(f"policy iteration did not converge in {max_iter} iterations")


def _lone_transitions(layout: Layout, pushing: bool, blocked: frozenset[int]) -> np.ndarray:
    """``[n_states, A]`` successors of the lone robot with ``blocked`` cells as walls."""
    if blocked:
        layout = layout.with_walls(blocked)
    if pushing:
        return push_transitions(layout)
    nb = neighbour_table(layout)
    return np.where(nb >= 0, nb, np.arange(layout.n_cells)[:, None])


def goal_values(layout: Layout, goal: PhysicalGoal, params: RewardParams = RewardParams(),
                blocked: frozenset[int] = frozenset()) -> GoalValues:
    """Solve the lone robot's MDP for ``goal`` exactly and split its value into reward and cost.

    Cached (one key however the arguments are passed).

    Args:
        layout: The world.
        goal: The robot's goal.
        params: Reward constants.
        blocked: Cells the lone robot treats as walls (the other objects).
    """
    return _goal_values(layout, goal, params, frozenset(blocked))


@lru_cache(maxsize=1024)
def _goal_values(layout: Layout, goal: PhysicalGoal, params: RewardParams,
                 blocked: frozenset[int]) -> GoalValues:
    goal.validate(layout)
    pushing = goal.obj is not None
    succ = _lone_transitions(layout, pushing, blocked)
    # The lone robot's states as joint states (robot in yellow's slot, the goal's object in its
    # own), so that r(g) comes from the one definition in `socialmdp.rewards`.
    if pushing:
        robot, obj = np.divmod(np.arange(layout.n_cells ** 2), layout.n_cells)
    else:
        robot, obj = np.arange(layout.n_cells), None
    cells = np.zeros((robot.size, layout.n_entities), dtype=np.int64)
    cells[:, 0] = robot
    if obj is not None:
        cells[:, 2 + layout.object_index(goal.obj)] = obj
    r_after = physical_reward(layout, goal, 0, cells, params)[succ]          # [n, A]
    c = action_costs(params)                                             # [A]
    # Obstacles change the values locally: start from the policy of the world without them.
    init = None
    if blocked:
        free = goal_values(layout, goal, params)
        init = free.Vr - free.Vc
    policy = deterministic_policy_iteration(succ, r_after - c[None, :], params.gamma, init)
    rows = np.arange(succ.shape[0])
    nxt = succ[rows, policy]
    Vr = discounted_path_sum(nxt, r_after[rows, policy], params.gamma)
    Vc = discounted_path_sum(nxt, c[policy], params.gamma)
    Q = r_after - c[None, :] + params.gamma * (Vr - Vc)[succ]
    return GoalValues(Vr=Vr, Vc=Vc, pushing=pushing, Q=Q)
