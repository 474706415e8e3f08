"""Values beyond the search: each robot's lone pursuit of its goal (`LoneValues`, `LoneLeaf`)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from socialmdp.planning.single_agent import goal_values
from socialmdp.rewards import LinearReward, RewardParams
from socialmdp.world.grid import NOOP
from socialmdp.world.layout import Layout


class LeafModel(NamedTuple):
    """The model whose values beyond the search are wanted: a level-``level`` model of robot ``agent``
    pursuing ``own`` (a `PhysicalGoal`), its partner pursuing ``other`` (None: the partner stays). The lone
    estimate does not need it; a joint estimate (`experimental.rollout`) does."""

    level: int
    agent: int
    own: object
    other: object | None


class LoneValues:
    """``(Vr, Vc)`` of a robot's lone pursuit of a goal at any joint states, cached per graph.

    Args:
        layout: The world.
        params: Reward constants.
        root: Cells ``[E]`` of the graph's root: the other objects (with ``leaf_obstacles``) and, with
            ``robot_obstacle``, the other robot are obstacles in the states where they still stand there.
        leaf_obstacles: `PlannerConfig.leaf_obstacles`.
        pair_obstacles: `PlannerConfig.pair_obstacles`: for a goal of two objects, the other objects that
            stand beside a landmark at the root (at rest: delivered), where they still stand.
    """

    def __init__(self, layout: Layout, params: RewardParams, root: np.ndarray, leaf_obstacles: bool,
                 pair_obstacles: bool = False):
        self.layout, self.params, self.root, self.leaf_obstacles = layout, params, root, leaf_obstacles
        self.pair_obstacles = pair_obstacles
        self._cache: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}

    def on_graph(self, agent: int, goal, robot_obstacle: bool, cells: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
        """`at` the graph's states ``cells`` ``[N, E]``, cached by ``(agent, goal, robot_obstacle)``."""
        key = (agent, goal, robot_obstacle)
        if key not in self._cache:
            self._cache[key] = self.at(agent, goal, robot_obstacle, cells)
        return self._cache[key]

    def at(self, agent: int, goal, robot_obstacle: bool, cells: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(Vr [n], Vc [n])`` at any states ``cells [n, E]`` (the obstacles are read at the root)."""
        Vr, Vc = np.empty(cells.shape[0]), np.empty(cells.shape[0])
        for rows, gv, idx in self.tables(agent, goal, robot_obstacle, cells):
            Vr[rows], Vc[rows] = gv.Vr[idx], gv.Vc[idx]
        return Vr, Vc

    def _obstacles(self, agent: int, goal, robot_obstacle: bool) -> list[int]:
        """The state columns of the entities a lone solve of ``goal`` treats as obstacles where they stood
        at the root: the other objects (``leaf_obstacles``), the other robot (``robot_obstacle``); for a
        goal of two objects none (see `tables`), or with ``pair_obstacles`` the other objects at rest beside a
        landmark."""
        others = [2 + o for o, name in enumerate(self.layout.objects) if name not in goal.objects]
        if len(goal.objects) > 1:
            return [c for c in others if self.layout.landmark_beside(int(self.root[c])) is not None] \
                if self.pair_obstacles and self.leaf_obstacles else []
        columns = others if self.leaf_obstacles else []
        return columns + [1 - agent] if robot_obstacle else columns

    def tables(self, agent: int, goal, robot_obstacle: bool, cells: np.ndarray) -> list[tuple]:
        """``[(rows, GoalValues, lone-state index of those rows)]``: the states ``cells [n, E]`` grouped by
        the obstacles still in their root cells, each group with its lone solve (at most 2^k solves for k
        such entities, cached across decisions by `goal_values`). A goal of two objects under one d
        (`RewardParams.goal_distance` ``"joint"``) is solved without obstacles: each of its solves holds 1.8
        million states, too many to repeat for every cell the other entities stand in."""
        columns = self._obstacles(agent, goal, robot_obstacle)
        if not columns:
            gv = goal_values(self.layout, goal, self.params)
            return [(slice(None), gv, gv.index(self.layout, goal, agent, cells))]
        home = self.root[columns]
        still = cells[:, columns] == home[None, :]                        # [n, K] unmoved
        code = still @ (1 << np.arange(len(columns)))                     # [n] subset id
        groups = []
        for subset in np.flatnonzero(np.bincount(code, minlength=1)):     # the subsets present
            rows = np.flatnonzero(code == subset)
            blocked = frozenset(int(c) for j, c in enumerate(home) if subset >> j & 1)
            gv = goal_values(self.layout, goal, self.params, blocked)
            groups.append((rows, gv, gv.index(self.layout, goal, agent, cells[rows])))
        return groups


def goal_of(reward: LinearReward) -> dict[int, object]:
    """``{robot: the goal it pursues beyond the search}``: its first goal term in ``reward``."""
    goals: dict[int, object] = {}
    for k, goal, _ in reward.goal_terms:
        goals.setdefault(k, goal)
    return goals


class LoneLeaf:
    """The default values beyond the search: each robot pursues its goal in the reward alone.

    ``V(s) = sum_k w_k Vr_{g_k}(s) + sum_k kappa_k Vc_{g_k}(s)`` (`NestedPlanner.lone_values`; a robot with
    no goal term contributes no cost estimate). A robot whose terms name several objects (a landmark's goal
    of two, `PhysicalGoal.parts`) pursues one of them, the one its own lone value ranks first at that state,
    while the others stay where they are, so that its reward and cost estimates come from one pursuit:

        V_k(s) = sum_p w_p (Vr_p(s) if p = p*(s) else r_p(s) / (1 - gamma)) + kappa_k Vc_p*(s)(s)
        p*(s)  = argmax_p  Vr_p(s) - Vc_p(s) + sum_{q != p} r_q(s) / (1 - gamma)

    With ``still`` = k, robot k instead stays where it is for ever (the inert hypothesis,
    `PlannerConfig.inert_hazard`): its terms are ``r(g; k)(s) / (1 - gamma)`` and ``c(no-op) / (1 - gamma)``,
    and the other robot's lone pursuit treats it as an obstacle where the search left it in its root cell.
    """

    def __init__(self, planner):
        self.planner = planner

    def values(self, reward: LinearReward, still: int | None = None, model: LeafModel | None = None
               ) -> np.ndarray:
        """``[N]`` at every graph state (``model`` is not needed here)."""
        p = self.planner
        if p.config.leaf_net_terms:
            reward = reward.netted(p.config.params.same_for_both)
        out = np.zeros(p.graph.n_states)
        around = None if still is None else True
        for k in (0, 1):
            terms = [(goal, w) for j, goal, w in reward.goal_terms if j == k]
            kappa = reward.cost_weights[k]
            if k == still:
                out += sum((w * p.stationary(k, goal) for goal, w in terms), np.zeros(out.size))
                out += kappa * p.costs[NOOP] / (1.0 - p.config.params.gamma)
            elif terms:
                out += self._pursuit(k, terms, kappa, around)
        return out

    def _pursuit(self, k: int, terms: list[tuple], kappa: float, around: bool | None) -> np.ndarray:
        """Robot k's part of `values`: its terms ``[(goal, w)]`` and cost weight, one object pursued."""
        p = self.planner
        parts = list(dict.fromkeys(goal for goal, _ in terms))
        if len(parts) == 1:  # one object to pursue: p* is that one (the same sums without the choice)
            Vr1, Vc1 = p.lone_values(k, parts[0], around)
            return sum((w * Vr1 for _, w in terms), np.zeros(Vr1.size)) + kappa * Vc1
        Vr, Vc = (np.stack(v) for v in zip(*(p.lone_values(k, g, around) for g in parts)))    # [P, N]
        stay = np.stack([p.stationary(k, g) for g in parts])                                  # [P, N]
        chosen = (Vr - Vc + stay.sum(0) - stay).argmax(0)                                     # [N]
        values = np.where(chosen[None, :] == np.arange(len(parts))[:, None], Vr, stay)        # [P, N]
        out = sum((w * values[parts.index(goal)] for goal, w in terms), np.zeros(Vr.shape[1]))
        return out + kappa * np.take_along_axis(Vc, chosen[None, :], 0)[0]
