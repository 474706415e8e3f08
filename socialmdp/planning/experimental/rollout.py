"""Values beyond the search from a joint rollout: both robots at once (`--reading rollout`, not adopted).

docs/research/2026-issue10-rollout.md has the record; docs/READINGS.md the verdict.
"""

from __future__ import annotations

import numpy as np

from socialmdp.planning.graph import encode
from socialmdp.planning.leaves import LeafModel, LoneLeaf, goal_of
from socialmdp.rewards import LinearReward, physical_reward
from socialmdp.world.grid import NOOP, neighbour_table
from socialmdp.world.transition import step_batch


class RolloutLeaf:
    """`PlannerConfig.leaf_rollout` = T joint steps beyond the search before the lone values.

    ``V(s) = sum_{t<T} gamma^t (sum_k w_k r(g_k; k)(s_{t+1}) + sum_k kappa_k c(a_k^t)) + gamma^T L(s_T)``

    along the path on which both robots act at once under the joint transition: each robot follows the
    greedy policy of its lone values for the goal the model gives it, robot ``still`` no-ops, and a robot
    with neither is absent. ``L`` is the lone estimate at the state reached. Only models of level
    ``from_level`` and up roll out (2 as first measured; 1 reaches every model with a goal-directed partner,
    a level-1 model's partner being a level-0 robot, a plain MDP: only a level-0 model's partner is
    uniformly random); with ``contested`` only those whose two goals cannot both hold
    (`PhysicalGoal.contends`). The others keep the lone values (`LoneLeaf`).
    """

    def __init__(self, planner, steps: int, contested: bool = False, from_level: int = 2):
        self.planner, self.steps, self.contested, self.from_level = planner, steps, contested, from_level
        self.lone = LoneLeaf(planner)
        self._neighbours = neighbour_table(planner.layout)
        self._chains: dict[tuple, tuple[np.ndarray, ...]] = {}
        self._terms: dict[tuple, np.ndarray] = {}

    def values(self, reward: LinearReward, still: int | None = None, model: LeafModel | None = None
               ) -> np.ndarray:
        """``[N]`` at every graph state, for the MDP of ``model`` (None: the lone values)."""
        return self.rollout_values(reward, still, None if model is None else self.acting(model))

    def acting(self, model: LeafModel) -> tuple | None:
        """``(yellow's goal, red's goal)`` the robots pursue in ``model``'s rollout, or None below
        ``from_level``, or, with ``contested``, where the two goals can both hold (or the other stays). A goal
        of several objects is rolled out toward its first (this reading was measured on goals of one object
        only)."""
        if model.level < self.from_level:
            return None
        if self.contested and (model.other is None or not model.own.contends(model.other)):
            return None
        own, other = (None if g is None else g.parts[0] for g in (model.own, model.other))
        return (own, other) if model.agent == 0 else (other, own)

    def rollout_values(self, reward: LinearReward, still: int | None = None, goals: tuple | None = None
                       ) -> np.ndarray:
        """The values of the rollout in which robot k pursues ``goals[k]`` (None: its first goal term in
        ``reward``); ``goals`` None, or a robot with no plan, keeps the lone values."""
        if goals is None:
            return self.lone.values(reward, still)
        pursued = goal_of(reward)
        plan = tuple("stay" if k == still else goals[k] if goals[k] is not None else pursued.get(k)
                     for k in (0, 1))
        if None in plan:              # one robot alone: its rollout is its lone pursuit (tested)
            return self.lone.values(reward, still)
        around = self.planner.config.leaf_robot_obstacle if still is None else True
        out = np.zeros(self.planner.graph.n_states)
        for k, goal, w in reward.goal_terms:
            out += w * self.term(plan, around, k, goal)
        for k, kappa in enumerate(reward.cost_weights):
            if kappa:
                out += kappa * self.term(plan, around, k, None)
        return out

    def term(self, plan: tuple, around: bool, k: int, goal) -> np.ndarray:
        """``[N]`` r(goal; k) summed along the rollout of ``plan`` and continued at its end, or (``goal``
        None) robot k's action cost; cached per decision.

        A rollout that comes to rest (the joint action leaves the state as it is: a standoff, or both done)
        stays there for ever, the robots no-opping: from its first resting step t* on the term is
        ``gamma^t* x(s_t*) / (1 - gamma)``. Where it has not come to rest by step T the lone values go on."""
        key = (plan, around, k, goal)
        if key not in self._terms:
            self._terms[key] = self._term(plan, around, k, goal)
        return self._terms[key]

    def _term(self, plan: tuple, around: bool, k: int, goal) -> np.ndarray:
        p = self.planner
        states, nxt, actions, start = self.chain(plan, around)
        gamma = p.config.params.gamma
        expanded = nxt >= 0
        if goal is None:
            step_x = p.costs[actions[:, k]]                               # [U] c(a_k) of each state's step
            rest_x = np.full(states.shape[0], p.costs[NOOP])
            lone = None if plan[k] == "stay" else p.lone.at(k, plan[k], around, states)[1]
        else:
            r = physical_reward(p.layout, goal, k, states, p.config.params)
            step_x, rest_x = np.where(expanded, r[np.maximum(nxt, 0)], 0.0), r
            lone = None if plan[k] == "stay" else p.lone.at(k, goal, around, states)[0]
        resting = nxt == np.arange(states.shape[0])
        stationary = rest_x / (1.0 - gamma)
        tail = stationary if lone is None else np.where(resting, stationary, lone)
        value, alive, pos = np.zeros(start.size), np.ones(start.size, dtype=bool), start
        for t in range(self.steps):
            stop = alive & resting[pos]
            value[stop] += gamma ** t * stationary[pos[stop]]
            alive &= ~stop
            value[alive] += gamma ** t * step_x[pos[alive]]
            pos = np.where(alive, nxt[pos], pos)
        value[alive] += gamma ** self.steps * tail[pos[alive]]
        return value

    def chain(self, plan: tuple, around: bool) -> tuple[np.ndarray, ...]:
        """The joint rollout of ``plan`` from every graph state, as a chain over the distinct states it
        visits (paths from different states soon merge): ``(states [U, E], nxt [U], actions [U, 2],
        start [N])``, ``nxt`` -1 where a state is first reached at step T (not expanded), ``start`` each
        graph state's row. ``plan[k]`` is robot k's goal (greedy on its lone Q, a move into the other
        robot's cell left out), ``"stay"`` (no-op) or None (absent: its cell is -1, which no move meets).
        A state whose joint action leaves it unchanged (``nxt[u] == u``) rests there for ever."""
        key = (plan, around)
        if key not in self._chains:
            self._chains[key] = self._chain(plan, around)
        return self._chains[key]

    def _chain(self, plan: tuple, around: bool) -> tuple[np.ndarray, ...]:
        layout = self.planner.layout
        cells = self.planner.graph.cells.copy()
        for k, what in enumerate(plan):
            if what is None:
                cells[:, k] = -1
        known_keys, first, start = np.unique(encode(layout, cells), return_index=True, return_inverse=True)
        known_index = np.arange(known_keys.size)                  # row of each (sorted) known key
        blocks = [cells[first]]                                   # block t: states first reached at step t
        nxt_blocks, act_blocks = [], []
        total = known_keys.size
        for _ in range(self.steps):
            here = blocks[-1]
            a = self._joint_action(plan, around, here)
            there = step_batch(layout, here, a)
            there_keys = encode(layout, there)
            pos = np.minimum(np.searchsorted(known_keys, there_keys), known_keys.size - 1)
            hit = known_keys[pos] == there_keys
            fresh, fresh_first, fresh_row = np.unique(there_keys[~hit], return_index=True,
                                                      return_inverse=True)
            row = np.empty(there_keys.size, dtype=np.int64)
            row[hit] = known_index[pos[hit]]
            row[~hit] = total + fresh_row
            nxt_blocks.append(row)
            act_blocks.append(a)
            if fresh.size == 0:
                break
            blocks.append(there[~hit][fresh_first])
            known_keys = np.concatenate([known_keys, fresh])
            known_index = np.concatenate([known_index, total + np.arange(fresh.size)])
            order = np.argsort(known_keys, kind="stable")
            known_keys, known_index = known_keys[order], known_index[order]
            total += fresh.size
        states = np.concatenate(blocks)
        nxt = np.full(total, -1, dtype=np.int64)
        actions = np.full((total, 2), NOOP)
        done = sum(block.shape[0] for block in blocks[:len(nxt_blocks)])
        nxt[:done] = np.concatenate(nxt_blocks)
        actions[:done] = np.concatenate(act_blocks)
        return states, nxt, actions, start

    def _joint_action(self, plan: tuple, around: bool, cells: np.ndarray) -> np.ndarray:
        """``[n, 2]`` the rollout's joint action at ``cells``: each robot's greedy lone action for its goal
        in ``plan``, never into the other robot's cell, or no-op."""
        a = np.full((cells.shape[0], 2), NOOP)
        for agent, what in enumerate(plan):
            if what is None or what == "stay":
                continue
            other = cells[:, 1 - agent]
            into_other = (self._neighbours[cells[:, agent]] == other[:, None]) & (other[:, None] >= 0)
            for rows, gv, idx in self.planner.lone.tables(agent, what, around, cells):
                q = np.where(into_other[rows], -np.inf, gv.Q[idx])
                a[rows, agent] = q.argmax(axis=1)
        return a
