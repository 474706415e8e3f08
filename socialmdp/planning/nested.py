"""The nested Social MDP solver: level-0..L policies of both robots on one shared state graph.

A level-0 robot solves a plain MDP with the other robot acting uniformly at random. A
level-l robot models the other as Softmax(tau Q^{l-1}) (Eq. 7) under a hypothesis of the
other's type; inside that model the other believes the modeller's true type (a point belief:
see docs/MODEL.md). Rewards come from Table I (`socialmdp.rewards.level_reward`).

Two solvers share everything but the Bellman loop:
- ``"fast"``: the graph holds the states within H joint steps of the current state; H
  backups with exact lone-pursuit values (`single_agent`) at the leaves.
- ``"exact"``: the graph is the whole reachable state space; infinite-horizon policy iteration.

Every distinct MDP (reward coefficients, model of the other) is solved once per graph and
cached, so hypotheses that induce the same reward share one solve. Rewards, Q values and
policies live on the graph's interior states (``[M, ...]``, rows ``0 .. M-1``, the states the
search expands); the leaves (rows ``M .. N-1``) carry only the values beyond the search. The
exact solver's graph has no leaves (M = N).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from socialmdp.planning.bellman import (
    check_policy,
    exact_q,
    expected_reward,
    finite_horizon_q,
    row_max,
    softmax_policy,
)
from socialmdp.planning.graph import StateGraph, build_graph, encode
from socialmdp.planning.single_agent import goal_values
from socialmdp.rewards import (
    AgentType,
    LinearReward,
    RewardParams,
    action_costs,
    level_reward,
    physical_reward,
)
from socialmdp.world.grid import N_ACTIONS, NOOP, neighbour_table
from socialmdp.world.layout import Layout
from socialmdp.world.transition import step_batch

SOLVERS = ("fast", "exact")
PARTNER_BELIEFS = ("point", "tracked")
MIXTURES = ("shared", "qmdp", "lookahead", "lookahead_shared")


@dataclass(frozen=True)
class PlannerConfig:
    """Planner settings.

    Attributes:
        solver: ``"fast"`` (horizon search) or ``"exact"`` (full joint value iteration).
        horizon: Joint steps the fast solver searches before exact lone-pursuit values.
        tau: Softmax temperature of modelled policies (Eq. 7).
        params: Reward constants.
        state_budget: The fast solver stops deepening its graph before it would exceed
            this many joint states (next to objects, pushes multiply them), so the horizon
            reached may be shorter than ``horizon``.
        prune_below: Hypotheses about the other whose belief is below this are not solved:
            they add nothing to the mixture and, in the belief update, get only the lapse
            likelihood, so a dead hypothesis stays dead. 0 solves every hypothesis.
        sweeps: Backups the fast solver runs on its graph (default: the depth reached). More
            sweeps than the depth let values circulate through cycles inside the graph
            (e.g. two robots waiting for each other) instead of trusting the leaves.
        leaf_obstacles: Values beyond the search treat the other objects as obstacles (where
            they stood at the root); False ignores them (the lone robot walks through them).
        leaf_robot_obstacle: ... and the other robot too, in the leaves where the search left it
            in its root cell: a robot that stands still blocks the cell it stands on beyond the
            search as well. False lets the lone robot walk and push through it (before issue 10's
            second round: two robots waited at each other for ever, each valuing its path as free).
        noop_margin: The near-tie rule of the acting robot: while its own goal is unfinished and
            reachable, it chooses no-op only if no-op beats its best move by more than this
            (half a no-op's cost by default; the values beyond the search are estimates, and a
            no-op that wins by less is a freeze waiting to happen). 0 is the plain argmax.
        inert_hazard: The acting robot also entertains that the other robot has stopped for good
            ("inert"): a hidden switch it may make at any step with this probability, under which
            the other no-ops for ever. Its posterior (`Belief.inert`) rises when the other no-ops
            where the model of it predicted a move, and falls back to the hazard at any move of it;
            the acting robot's mixture (Eq. 4) gives that posterior to "the other stays" (its no-op
            policy, and beyond the search the other standing where it is). Default 0.01, the lapse
            rate's size (docs/MODEL.md, "Waiting"); 0 leaves it out (the paper's model: the other is
            always as modelled).
        closed_loops: The fast solver solves each state's self-loop (both robots leaving the state
            as it is, e.g. waiting) in closed form in every backup (`bellman.close_loops`): waiting
            is valued as waiting for as long as the modelled robots keep the state, instead of by
            a lookahead one step shallower than moving's. The Bellman fixed point is the same.
        leaf_rollout: Joint steps the fast solver plays beyond its search before the lone values
            (`NestedPlanner.rollout_values`): both robots pursue their goals at once, so a contested
            object or a robot in the way counts there. 0 (default) uses the lone values directly.
        rollout_contested: ... only in models whose two goals cannot both hold (`PhysicalGoal.contends`:
            one object to two landmarks, two objects to one landmark), where the lone values, each robot
            getting its way, are furthest off.
        belief_tau: The temperature of the other's modelled policy when the acting robot scores the
            other's observed move in its belief over types (Eq. 5-6): ``Softmax(belief_tau Q)`` of each
            hypothesis' model. None (default) is ``tau``, the paper's one temperature for planning and
            inference. Planning and the inert filter always use ``tau`` (docs/MODEL.md, "A softer belief
            only").
        partner_belief: How a robot of level >= 3 models the other robot under each hypothesis h:
            ``"point"`` (default), as the level-(l-1) robot of type h sure of the modeller's true type
            (the nesting of Eq. 7 as the paper writes it); ``"tracked"``, as the level-(l-1) robot of type
            h holding the belief such a robot would hold after the history, which the modeller tracks
            (`SocialAgent.shadows`). Below level 3 the modelled other holds no belief and both are the
            same (docs/MODEL.md, "A partner model that tracks the partner's belief").
        known_types: Each robot is told the other's true type (`make_agents`: its belief ranges over that
            one type), as when the robots' goals are common knowledge: nothing is inferred. Not the paper's
            model; a diagnostic that separates what the robots make of Table I from what they infer, and a
            stimulus setting for interactions the inference does not reach (docs/SIGNATURES.md, the demo's
            exchange).
        mixture: How the acting robot's Q mixes its hypotheses about the other (Eq. 4). ``"shared"``
            (default, the paper's Eq. 4): one value function, the expectation over the other's type
            inside the max at every future state, as if the other's type were drawn anew at each step.
            ``"qmdp"``: each hypothesis solved as if sure of it, ``Q = sum_h b_h Q_h`` (and the inert
            hypothesis' Q with weight w): the other keeps its type, the standard QMDP approximation of
            a POMDP over types (docs/MODEL.md, "One value function or one per type"). ``"lookahead"``:
            the same values one step further on, with the belief updated on the way: at the root the robot
            looks two joint steps ahead in belief space, Bayes-updating its belief on each predicted move
            of the other, and values the states two steps on by QMDP under the belief it would then hold,
            so a move that makes the other's next move telling is worth what knowing it is worth;
            ``"lookahead_shared"``: the same search, ending instead with one more decision at those states
            and then the shared mixture's values, which expect to learn nothing (`NestedPlanner.lookahead_q`;
            docs/MODEL.md, "A planner that values finding out"). The models of the other and the belief
            update are the same under all four.
    """

    solver: str = "fast"
    horizon: int = 6
    tau: float = 2.0
    params: RewardParams = RewardParams()
    state_budget: int = 20_000
    prune_below: float = 1e-4
    sweeps: int | None = None
    leaf_obstacles: bool = True
    leaf_robot_obstacle: bool = False
    noop_margin: float = 0.05
    inert_hazard: float = 0.01
    closed_loops: bool = False
    leaf_rollout: int = 0
    rollout_contested: bool = False
    belief_tau: float | None = None
    partner_belief: str = "point"
    known_types: bool = False
    mixture: str = "shared"

    def __post_init__(self) -> None:
        if self.solver not in SOLVERS:
            raise ValueError(f"solver must be one of {SOLVERS}, got {self.solver!r}")
        if self.horizon < 1:
            raise ValueError(f"horizon must be >= 1, got {self.horizon}")
        if not (math.isfinite(self.tau) and self.tau > 0):  # NaN would pass a plain `<= 0`
            raise ValueError(f"tau must be a finite positive number, got {self.tau}")
        if self.belief_tau is not None and not (math.isfinite(self.belief_tau) and self.belief_tau > 0):
            raise ValueError(f"belief_tau must be a finite positive number (or None: tau), "
                             f"got {self.belief_tau}")
        if self.sweeps is not None and self.sweeps < 1:
            raise ValueError(f"sweeps must be >= 1, got {self.sweeps}")
        if not 0.0 <= self.prune_below < 1.0:
            raise ValueError(f"prune_below must lie in [0, 1), got {self.prune_below}")
        if self.noop_margin < 0:
            raise ValueError(f"noop_margin must be >= 0, got {self.noop_margin}")
        if not 0.0 <= self.inert_hazard < 1.0:
            raise ValueError(f"inert_hazard must lie in [0, 1), got {self.inert_hazard}")
        if self.leaf_rollout < 0:
            raise ValueError(f"leaf_rollout must be >= 0, got {self.leaf_rollout}")
        if self.partner_belief not in PARTNER_BELIEFS:
            raise ValueError(f"partner_belief must be one of {PARTNER_BELIEFS}, got {self.partner_belief!r}")
        if self.mixture not in MIXTURES:
            raise ValueError(f"mixture must be one of {MIXTURES}, got {self.mixture!r}")
        if self.state_budget < 1:
            raise ValueError(f"state_budget must be >= 1, got {self.state_budget}")

    def n_sweeps(self, depth: int) -> int:
        """Backups for a graph expanded to ``depth``."""
        return depth if self.sweeps is None else self.sweeps


UNIFORM = "uniform"


@lru_cache(maxsize=1 << 16)
def model_key(level: int, agent: int, own: AgentType, other: AgentType, params: RewardParams) -> tuple:
    """A key naming the MDP behind robot ``agent``'s level-``level`` Q, equal for MDPs that coincide:
    ``(agent, reward, key of the modelled other)``, down to level 0's uniform other.

    A pure function of its arguments (the rewards of Table I), so it is cached across decisions."""
    reward = level_reward(level, agent, own, other, params)
    if level == 0:
        return (agent, reward, UNIFORM)
    return (agent, reward, model_key(level - 1, 1 - agent, other, own, params))


class NestedPlanner:
    """All nested policies needed for decisions at one state (the graph's root).

    Args:
        layout: The world.
        root: Cells ``(yellow, red, *objects)`` of the current state.
        config: Planner settings.
        graph: A prebuilt graph to reuse (its root must be ``root``).
    """

    def __init__(self, layout: Layout, root: tuple[int, ...], config: PlannerConfig = PlannerConfig(),
                 graph: StateGraph | None = None):
        self.layout = layout
        self.config = config
        if graph is None:
            if config.solver == "exact":
                graph = build_graph(layout, tuple(root), None)
            else:
                graph = build_graph(layout, tuple(root), config.horizon, state_budget=config.state_budget)
        self.graph = graph
        g = self.graph
        self.n_interior = g.n_interior
        inner = g.succ[:self.n_interior]
        self._succ = (inner, inner.transpose(0, 2, 1))            # own-first, per agent
        self._costs = action_costs(config.params)
        self._goal_rewards: dict[tuple[int, object], np.ndarray] = {}
        self._features: dict[tuple[int, object], np.ndarray] = {}
        self._q_cache: dict[tuple, np.ndarray] = {}
        self._pi_cache: dict[tuple, np.ndarray] = {}
        self._warm: dict[tuple, np.ndarray] = {}
        self._lone: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        self._rollouts: dict[tuple, tuple[np.ndarray, ...]] = {}
        self._rollout_terms: dict[tuple, np.ndarray] = {}
        self._neighbours = neighbour_table(layout)
        self.n_solves = 0

    # ----- rewards on the graph -------------------------------------------------------------
    def _goal_reward(self, agent: int, goal) -> np.ndarray:
        """r(g; agent) at every graph state: ``[N]``."""
        key = (agent, goal)
        if key not in self._goal_rewards:
            self._goal_rewards[key] = physical_reward(self.layout, goal, agent, self.graph.cells,
                                                      self.config.params)
        return self._goal_rewards[key]

    def _feature(self, agent: int, goal) -> np.ndarray:
        """r(g; agent) after each joint action from the interior states: ``[M, A_y, A_r]``."""
        key = (agent, goal)
        if key not in self._features:
            self._features[key] = self._goal_reward(agent, goal)[self._succ[0]]
        return self._features[key]

    def reward_array(self, reward: LinearReward, agent: int, rows: np.ndarray | None = None) -> np.ndarray:
        """``R[s, a_agent, a_other]`` ``[M, A, A]`` of a linear reward (own-first axes); only at the interior
        states ``rows`` if given (``[len(rows), A, A]``)."""
        R = np.zeros((self.n_interior if rows is None else len(rows), N_ACTIONS, N_ACTIONS))
        for k, goal, w in reward.goal_terms:
            feature = self._feature(k, goal)
            R += w * (feature if rows is None else feature[rows])
        ky, kr = reward.cost_weights
        R += ky * self._costs[None, :, None] + kr * self._costs[None, None, :]
        return R if agent == 0 else R.transpose(0, 2, 1)

    def lone_values(self, agent: int, goal, robot_obstacle: bool | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
        """``(Vr [N], Vc [N])``: robot ``agent``'s lone pursuit of ``goal`` from every graph state.

        With ``config.leaf_obstacles`` the other objects that stand where they stood at the root
        are obstacles (`single_agent`), and with ``robot_obstacle`` (default
        ``config.leaf_robot_obstacle``) so is the other robot where it still stands in its root
        cell: an entity the search left in place stays there. An entity moved within the search is
        left out, so there are at most 2^k lone solves per goal and decision for k such entities,
        cached across decisions.
        """
        robot_obstacle = self.config.leaf_robot_obstacle if robot_obstacle is None else robot_obstacle
        key = (agent, goal, robot_obstacle)
        if key not in self._lone:
            self._lone[key] = self._lone_at(agent, goal, robot_obstacle, self.graph.cells)
        return self._lone[key]

    def _lone_at(self, agent: int, goal, robot_obstacle: bool, cells: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
        """`lone_values` at any states ``cells [n, E]`` (the obstacles are still read at the root)."""
        Vr, Vc = np.empty(cells.shape[0]), np.empty(cells.shape[0])
        for rows, gv, idx in self._lone_tables(agent, goal, robot_obstacle, cells):
            Vr[rows], Vc[rows] = gv.Vr[idx], gv.Vc[idx]
        return Vr, Vc

    def _lone_tables(self, agent: int, goal, robot_obstacle: bool, cells: np.ndarray) -> list[tuple]:
        """``[(rows, GoalValues, lone-state index of those rows)]``: the states ``cells [n, E]`` grouped by
        the obstacles (`lone_values`) still in their root cells, each group with its lone solve."""
        params = self.config.params
        columns = [2 + o for o, name in enumerate(self.layout.objects) if name != goal.obj] \
            if self.config.leaf_obstacles else []
        if robot_obstacle:
            columns.append(1 - agent)
        if not columns:
            gv = goal_values(self.layout, goal, params)
            return [(slice(None), gv, gv.index(self.layout, goal, agent, cells))]
        home = self.graph.cells[0, columns]
        still = cells[:, columns] == home[None, :]                        # [n, K] unmoved
        code = still @ (1 << np.arange(len(columns)))                     # [n] subset id
        groups = []
        for subset in np.flatnonzero(np.bincount(code, minlength=1)):     # the subsets present
            rows = np.flatnonzero(code == subset)
            blocked = frozenset(int(c) for j, c in enumerate(home) if subset >> j & 1)
            gv = goal_values(self.layout, goal, params, blocked)
            groups.append((rows, gv, gv.index(self.layout, goal, agent, cells[rows])))
        return groups

    def leaf_values(self, reward: LinearReward, still: int | None = None,
                    goals: tuple | None = None) -> np.ndarray:
        """Estimated value ``[N]`` beyond the horizon: each robot pursues its goal in ``reward`` alone.

        ``sum_k w_k Vr_{g_k}(s) + sum_k kappa_k Vc_{g_k}(s)``, with each robot's lone-pursuit
        values (`lone_values`; a robot with no goal term contributes no cost estimate). With
        ``still`` = k, robot k instead stays where it is for ever (the inert hypothesis,
        `PlannerConfig.inert_hazard`): its terms are ``r(g; k)(s) / (1 - gamma)`` and
        ``c(no-op) / (1 - gamma)``, and the other robot's lone pursuit treats it as an obstacle
        where the search left it in its root cell. With ``config.leaf_rollout`` = T the fast solver
        first plays T steps of both robots at once (`rollout_values`, ``goals`` the goals the model
        gives each robot), then these values.
        """
        if self.config.leaf_rollout and self.config.solver == "fast":
            return self.rollout_values(reward, still, goals)
        return self._lone_leaf(reward, still)

    def _lone_leaf(self, reward: LinearReward, still: int | None) -> np.ndarray:
        """`leaf_values` from the lone values alone."""
        out = np.zeros(self.graph.n_states)
        goal_of = self._goal_of(reward)
        around = None if still is None else True
        for k, goal, w in reward.goal_terms:
            out += w * (self._stationary(k, goal) if k == still else self.lone_values(k, goal, around)[0])
        for k, kappa in enumerate(reward.cost_weights):
            if kappa and k == still:
                out += kappa * self._costs[NOOP] / (1.0 - self.config.params.gamma)
            elif kappa and k in goal_of:
                out += kappa * self.lone_values(k, goal_of[k], around)[1]
        return out

    @staticmethod
    def _goal_of(reward: LinearReward) -> dict[int, object]:
        """``{robot: the goal it pursues beyond the search}``: its first goal term in ``reward``."""
        goal_of: dict[int, object] = {}
        for k, goal, _ in reward.goal_terms:
            goal_of.setdefault(k, goal)
        return goal_of

    def _acting(self, level: int, agent: int, own_goal, other_goal) -> tuple | None:
        """``(yellow's goal, red's goal)`` the robots pursue in a level-``level`` model's rollout beyond the
        search, None where the model has no goal-directed other (below level 2 the modelled other is
        level 0, uniformly random), or, with ``config.rollout_contested``, where the two goals can both
        hold (or the other stays): those models keep the lone values."""
        if level < 2:
            return None
        if self.config.rollout_contested and (other_goal is None or not own_goal.contends(other_goal)):
            return None
        return (own_goal, other_goal) if agent == 0 else (other_goal, own_goal)

    # ----- the joint rollout beyond the search ----------------------------------------------
    def rollout_values(self, reward: LinearReward, still: int | None = None,
                       goals: tuple | None = None) -> np.ndarray:
        """`leaf_values` after a joint rollout of ``T = config.leaf_rollout`` steps from every graph state.

        ``V(s) = sum_{t<T} gamma^t (sum_k w_k r(g_k; k)(s_{t+1}) + sum_k kappa_k c(a_k^t)) + gamma^T L(s_T)``

        along the path on which both robots act at once under the joint transition: each robot follows
        the greedy policy of its lone values (`_rollout`) for its goal in ``goals`` (the modelled robots'
        physical goals, `_acting`; an entry None: its first goal term in ``reward``), robot ``still``
        no-ops, and a robot with neither is absent (as the lone values leave it out). ``goals`` None (a
        model whose other robot is not goal-directed) keeps the lone values. ``L`` is the lone estimate
        of `leaf_values` at the state reached. Within the T steps the robots meet: a contested object
        goes to the robot that wins the pushing, a robot stands in the other's way.
        """
        if goals is None:
            return self._lone_leaf(reward, still)
        goal_of = self._goal_of(reward)
        plan = tuple("stay" if k == still else goals[k] if goals[k] is not None else goal_of.get(k)
                     for k in (0, 1))
        if None in plan:              # one robot alone: its rollout is its lone pursuit (tested)
            return self._lone_leaf(reward, still)
        around = self.config.leaf_robot_obstacle if still is None else True
        out = np.zeros(self.graph.n_states)
        for k, goal, w in reward.goal_terms:
            out += w * self._rollout_term(plan, around, k, goal)
        for k, kappa in enumerate(reward.cost_weights):
            if kappa:
                out += kappa * self._rollout_term(plan, around, k, None)
        return out

    def _rollout_term(self, plan: tuple, around: bool, k: int, goal) -> np.ndarray:
        """``[N]`` one term of `rollout_values`: r(goal; k) summed along the rollout of ``plan`` and
        continued at its end, or (``goal`` None) robot k's action cost; cached per decision.

        A rollout that comes to rest (both robots' actions leave the state as it is: a standoff, or
        both done) stays there for ever, the robots no-opping: from its first resting step t* on the
        term is ``gamma^t* x(s_t*) / (1 - gamma)`` with x = r(goal; k), or c(no-op). Where it has not
        come to rest by step T the lone values continue."""
        key = (plan, around, k, goal)
        if key in self._rollout_terms:
            return self._rollout_terms[key]
        states, nxt, actions, start = self._rollout(plan, around)
        gamma = self.config.params.gamma
        expanded = nxt >= 0
        if goal is None:
            step_x = self._costs[actions[:, k]]                           # [U] c(a_k) of each state's step
            rest_x = np.full(states.shape[0], self._costs[NOOP])
            lone = None if plan[k] == "stay" else self._lone_at(k, plan[k], around, states)[1]
        else:
            r = physical_reward(self.layout, goal, k, states, self.config.params)
            step_x, rest_x = np.where(expanded, r[np.maximum(nxt, 0)], 0.0), r
            lone = None if plan[k] == "stay" else self._lone_at(k, goal, around, states)[0]
        resting = nxt == np.arange(states.shape[0])
        stationary = rest_x / (1.0 - gamma)
        tail = stationary if lone is None else np.where(resting, stationary, lone)
        value, alive, pos = np.zeros(start.size), np.ones(start.size, dtype=bool), start
        for t in range(self.config.leaf_rollout):
            stop = alive & resting[pos]
            value[stop] += gamma ** t * stationary[pos[stop]]
            alive &= ~stop
            value[alive] += gamma ** t * step_x[pos[alive]]
            pos = np.where(alive, nxt[pos], pos)
        value[alive] += gamma ** self.config.leaf_rollout * tail[pos[alive]]
        self._rollout_terms[key] = value
        return value

    def _rollout(self, plan: tuple, around: bool) -> tuple[np.ndarray, ...]:
        """The joint rollout of ``plan`` from every graph state, as a chain over the distinct states it
        visits (paths from different states soon merge): ``(states [U, E], nxt [U], actions [U, 2],
        start [N])``, ``nxt`` -1 where a state is first reached at step T (not expanded), ``start`` each
        graph state's row. ``plan[k]`` is robot k's goal (greedy on its lone Q, a move into the other
        robot's cell left out), ``"stay"`` (no-op) or None (absent: its cell is -1, which no move
        meets). A state whose joint action leaves it unchanged (``nxt[u] == u``) rests there for ever.
        """
        key = (plan, around)
        if key in self._rollouts:
            return self._rollouts[key]
        cells = self.graph.cells.copy()
        for k, what in enumerate(plan):
            if what is None:
                cells[:, k] = -1
        known_keys, first, start = np.unique(encode(self.layout, cells), return_index=True,
                                             return_inverse=True)
        known_index = np.arange(known_keys.size)                  # row of each (sorted) known key
        blocks = [cells[first]]                                   # block t: states first reached at step t
        nxt_blocks, act_blocks = [], []
        total = known_keys.size
        for _ in range(self.config.leaf_rollout):
            here = blocks[-1]
            a = np.full((here.shape[0], 2), NOOP)
            for k, what in enumerate(plan):
                if what is not None and what != "stay":
                    a[:, k] = self._lone_action(k, what, around, here)
            there = step_batch(self.layout, here, a)
            there_keys = encode(self.layout, there)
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
        self._rollouts[key] = (states, nxt, actions, start)
        return self._rollouts[key]

    def _lone_action(self, agent: int, goal, around: bool, cells: np.ndarray) -> np.ndarray:
        """``[n]`` robot ``agent``'s greedy lone action for ``goal`` at ``cells``, never into the other
        robot's cell."""
        nb = self._neighbours
        other = cells[:, 1 - agent]
        into_other = (nb[cells[:, agent]] == other[:, None]) & (other[:, None] >= 0)     # [n, A]
        action = np.empty(cells.shape[0], dtype=np.int64)
        for rows, gv, idx in self._lone_tables(agent, goal, around, cells):
            q = np.where(into_other[rows], -np.inf, gv.Q[idx])
            action[rows] = q.argmax(axis=1)
        return action

    def _stationary(self, agent: int, goal) -> np.ndarray:
        """``[N]``: r(g; agent) at every graph state, received for ever, ``r / (1 - gamma)``."""
        return self._goal_reward(agent, goal) / (1.0 - self.config.params.gamma)

    # ----- solving ---------------------------------------------------------------------------
    def _solve(self, agent: int, Rbar: np.ndarray, pi_other: np.ndarray, leaf: np.ndarray,
               warm: tuple | None = None) -> np.ndarray:
        """Q ``[M, A]`` of one MDP on the graph (``Rbar``, ``pi_other`` ``[M, A]``, ``leaf`` ``[N]``).

        The exact solver starts policy iteration from the values of the last solve named ``warm``
        (a mixture re-solved under an updated belief converges in a few iterations from there),
        else from the leaf estimate."""
        self.n_solves += 1
        succ = self._succ[agent]
        gamma = self.config.params.gamma
        if self.config.solver == "exact":
            Q = exact_q(succ, Rbar, pi_other, gamma, init_values=self._warm.get(warm, leaf))
            if warm is not None:
                self._warm[warm] = row_max(Q)
            return Q
        sweeps = self.config.n_sweeps(self.graph.horizon or self.config.horizon)
        return finite_horizon_q(succ, Rbar, pi_other, leaf, gamma, sweeps, self.config.closed_loops)

    def q_values(self, level: int, agent: int, own: AgentType, other: AgentType) -> np.ndarray:
        """``Q [M, A]`` of robot ``agent`` at ``level``, type ``own``, sure the other is ``other``."""
        key = model_key(level, agent, own, other, self.config.params)
        if key not in self._q_cache:
            reward = key[1]
            pi_other = self.other_policy(level, agent, own, other)
            Rbar = expected_reward(self.reward_array(reward, agent), pi_other)
            leaf = self.model_leaf(level, agent, own, other, reward)
            self._q_cache[key] = self._solve(agent, Rbar, pi_other, leaf)
        return self._q_cache[key]

    def model_leaf(self, level: int, agent: int, own: AgentType, other: AgentType,
                   reward: LinearReward) -> np.ndarray:
        """The values ``[N]`` beyond the search of `q_values`' MDP (``reward``, its model's goals)."""
        return self.leaf_values(reward, goals=self._acting(level, agent, own.goal, other.goal))

    def mixture_leaf(self, level: int, agent: int, own: AgentType, hypotheses: list[AgentType],
                     belief: np.ndarray, state: int, inert: float, leaf: np.ndarray) -> np.ndarray:
        """The values ``[N]`` beyond the search of `mixture_q`'s solve: ``leaf``, the belief-weighted
        estimate it built (a diagnostic may substitute another, `benchmarks.agreement_sources`)."""
        return leaf

    def other_policy(self, level: int, agent: int, own: AgentType, other: AgentType) -> np.ndarray:
        """The policy ``[M, A]`` that a level-``level`` robot attributes to the other robot."""
        if level == 0:
            return np.full((self.n_interior, N_ACTIONS), 1.0 / N_ACTIONS)
        return self.policy(level - 1, 1 - agent, other, own)

    def policy(self, level: int, agent: int, own: AgentType, other: AgentType) -> np.ndarray:
        """Eq. 7: the softmax policy ``[M, A]`` of a modelled robot."""
        key = model_key(level, agent, own, other, self.config.params)
        if key not in self._pi_cache:
            self._pi_cache[key] = softmax_policy(self.q_values(level, agent, own, other), self.config.tau)
        return self._pi_cache[key]

    def mixture_q(self, level: int, agent: int, own: AgentType, hypotheses: list[AgentType],
                  belief: np.ndarray, state: int = 0, inert: float = 0.0,
                  partner_policies: dict[int, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Q of the acting robot under its belief over the other's type (Eq. 4).

        ``Q[s, a_i] = sum_h b_h sum_j psi_h[s, a_j] (R_h[s, a_i, a_j] + gamma V[succ[s, a_i, a_j]])``
        with one V for the mixture: the belief is held fixed while planning. With ``inert`` = w > 0
        (`PlannerConfig.inert_hazard`) the other is, with probability w, a robot that stays: every
        hypothesis' ``psi_h`` becomes ``(1 - w) psi_h + w [no-op]``, its reward ``(1 - w) Rbar_h + w
        R_h[:, :, no-op]`` and its value beyond the search ``(1 - w) leaf_h + w leaf_h(the other stays)``.
        With ``config.mixture == "qmdp"``, one V per type instead: ``Q = (1 - w) sum_h b_h Q_h + w Q_stay``,
        ``Q_h`` the robot's Q sure the other is h (`q_values`; a tracked policy is solved the same way).

        Args:
            level: The acting robot's level (>= 1; level 0 has no belief).
            agent: Its index.
            own: Its type.
            hypotheses: Candidate types of the other robot.
            belief: ``[len(hypotheses)]`` probabilities.
            state: The graph state the predictions are read at (default: the root); an interior one.
            inert: The acting robot's posterior that the other has stopped for good (0: the model).
            partner_policies: ``{h: psi_h [M, A]}``, policies of the other that replace the nested model's
                for those hypotheses (`PlannerConfig.partner_belief` "tracked": the other's own belief
                about the acting robot, tracked by it).

        Returns:
            ``(Q [M, A], psi [H, A])``: the mixture Q and each hypothesis' predicted policy of
            the other at ``state``, for the next belief update; NaN rows for hypotheses pruned
            (belief below ``config.prune_below``).
        """
        if level < 1:
            raise ValueError(f"mixture_q needs level >= 1, got {level}")
        belief = np.asarray(belief, dtype=float)
        if belief.shape != (len(hypotheses),) or abs(belief.sum() - 1) > 1e-6:
            raise ValueError(f"belief must be a distribution over {len(hypotheses)} hypotheses")
        if not 0 <= state < self.n_interior:
            raise ValueError(f"state must be an interior graph state (0..{self.n_interior - 1}), got {state}")
        m = self.n_interior
        Rbar = np.zeros((m, N_ACTIONS))
        pi_bar = np.zeros((m, N_ACTIONS))
        leaf = np.zeros(self.graph.n_states)
        q_types = np.zeros((m, N_ACTIONS)) if self.config.mixture in ("qmdp", "lookahead") else None
        types: list[tuple[float, np.ndarray, np.ndarray | None, LinearReward]] = []   # for the lookaheads
        root_pi = np.full((len(hypotheses), N_ACTIONS), np.nan)
        live = belief >= self.config.prune_below
        if not live.any():
            live = belief >= belief.max()
        belief = np.where(live, belief, 0.0)
        belief = belief / belief.sum()
        grouped: dict[tuple, tuple[np.ndarray, LinearReward]] = {}
        for h, (hyp, b) in enumerate(zip(hypotheses, belief)):
            if not live[h]:
                continue
            reward = model_key(level, agent, own, hyp, self.config.params)[1]
            tracked = partner_policies is not None and h in partner_policies
            if tracked:
                pi_h, pkey = partner_policies[h], ("tracked", h)
            else:
                pi_h = self.other_policy(level, agent, own, hyp)
                pkey = model_key(level - 1, 1 - agent, hyp, own, self.config.params)
            root_pi[h] = pi_h[state]
            _, acc = grouped.get(pkey, (pi_h, LinearReward()))
            grouped[pkey] = (pi_h, acc + b * reward)
            goals = self._acting(level, agent, own.goal, hyp.goal)
            if q_types is not None:           # one solve per type: q_values has its own leaves
                tracked_leaf = self.leaf_values(reward, goals=goals) if tracked else None
                q_h = self._type_q(level, agent, own, hyp, pi_h if tracked else None, tracked_leaf)
                q_types += b * q_h
                types.append((b, pi_h, q_h, reward))
                continue
            pi_bar += b * pi_h
            leaf += b * self.leaf_values(reward, goals=goals)
            if self.config.mixture == "lookahead_shared":
                types.append((b, pi_h, None, reward))
        stay = None
        if inert > 0:
            stay = self._stay_terms(agent, self._acting(level, agent, own.goal, None), grouped)
        if q_types is not None:
            if stay is not None:
                q_stay = self._solve(agent, *stay)
                q_types = (1 - inert) * q_types + inert * q_stay
                types = self._with_stay(types, inert, stay[1], q_stay)
            if self.config.mixture == "lookahead":
                row = self.lookahead_q(agent, state, types)
                if row is not None:
                    q_types[state] = row
            return q_types, root_pi
        for pi_h, weighted in grouped.values():
            Rbar += expected_reward(self.reward_array(weighted, agent), pi_h)
        if stay is not None:
            R_stay, pi_stay, leaf_stay = stay
            Rbar = (1 - inert) * Rbar + inert * R_stay
            pi_bar = (1 - inert) * pi_bar + inert * pi_stay
            leaf = (1 - inert) * leaf + inert * leaf_stay
        check_policy(pi_bar, "mixture policy of the other")
        leaf = self.mixture_leaf(level, agent, own, hypotheses, belief, state, inert, leaf)
        Q = self._solve(agent, Rbar, pi_bar, leaf, warm=("mixture", level, agent, own))
        if self.config.mixture == "lookahead_shared":
            values = leaf.copy()
            values[:m] = row_max(Q)
            if stay is not None:
                types = self._with_stay(types, inert, stay[1], None)
            row = self.lookahead_q(agent, state, types, values)
            if row is not None:
                Q[state] = row
        return Q, root_pi

    @staticmethod
    def _with_stay(types: list[tuple], inert: float, pi_stay: np.ndarray, q_stay: np.ndarray | None
                   ) -> list[tuple]:
        """`lookahead_q`'s types with "the other stays" among them: the hypotheses' weights times
        ``1 - inert``, and the inert hypothesis with weight ``inert``, its no-op policy, its Q (or None) and
        the belief-weighted reward it keeps."""
        believed = sum((b * r for b, _, _, r in types), LinearReward())
        return [((1 - inert) * b, pi_h, q_h, r) for b, pi_h, q_h, r in types] + \
            [(inert, pi_stay, q_stay, believed)]

    def lookahead_q(self, agent: int, state: int, types: list[tuple[float, np.ndarray, np.ndarray | None,
                                                                    LinearReward]],
                    values: np.ndarray | None = None) -> np.ndarray | None:
        """Q ``[A]`` at ``state`` of a search in belief space (``mixture`` "lookahead", "lookahead_shared").

        ``types``: ``(p_k, psi_k [M, A], Q_k [M, A] or None, R_k)`` per type k of the other (the live
        hypotheses and "the other stays"): its probability, its modelled policy, the acting robot's Q sure
        of it, and the acting robot's reward under it. With s1 = succ(s, a, a_j), s2 = succ(s1, a', a_j')
        and s3 = succ(s2, a'', a_j''):

            p1_k(a_j)  ∝ p_k psi_k(a_j | s)                       (Bayes on the other's first move)
            p2_k(a_j') ∝ p1_k psi_k(a_j' | s1)                    (and on its second)
            U(s2)      = max_a'' sum_k p2_k Q_k(s2, a'')                                   (values None)
                       = max_a'' sum_k p2_k sum_j'' psi_k(a_j''|s2) [R_k(s2, a'', a_j'') + gamma V(s3)]
            W(s1)      = max_a' sum_k p1_k sum_j' psi_k(a_j' | s1) [R_k(s1, a', a_j') + gamma U(s2)]
            Q(s, a)    = sum_k p_k sum_j psi_k(a_j | s) [R_k(s, a, a_j) + gamma W(s1)]

        The first form ends on QMDP (the type known from s2 on), the second, given ``values`` = V ``[N]``
        of the shared mixture (the belief held fixed, Eq. 4), decides once more at s2 and then expects to
        learn nothing. Moves are simultaneous, so the other's first move says nothing the robot's own
        action chose; its second is made at s1, which the robot's first action shaped, and the belief it
        leaves is acted on at s2: that is where finding out is worth something. None when s2 is not an
        interior state of the graph (searches shallower than 3 steps): the caller keeps its own row.
        """
        succ = self._succ[agent]
        s1 = succ[state]                                                 # [A, Aj]
        if s1.max() >= self.n_interior or succ[s1].max() >= self.n_interior:
            return None
        s2 = succ[s1]                                                    # [A, Aj, A', Aj']
        gamma = self.config.params.gamma
        p = np.array([t[0] for t in types])                              # [K]
        psi = np.stack([t[1] for t in types])                            # [K, M, Aj]
        psi0, psi1 = psi[:, state], psi[:, s1]                           # [K, Aj], [K, A, Aj, Aj']
        joint0 = p[:, None] * psi0                                       # [K, Aj]
        P0 = joint0.sum(0)
        p1 = joint0 / np.maximum(P0, 1e-300)                             # [K, Aj]
        joint1 = p1[:, None, :, None] * psi1                             # [K, A, Aj, Aj']
        P1 = joint1.sum(0)                                               # [A, Aj, Aj']
        p2 = joint1 / np.maximum(P1, 1e-300)
        if values is None:
            Q2 = np.stack([t[2][s2] for t in types])                     # [K, A, Aj, A', Aj', A'']
            U = np.einsum("kaij,kaibjc->aibjc", p2, Q2).max(-1)          # [A, Aj, A', Aj']
        else:
            U = self._decide_at(agent, s2, types, p2, psi[:, s2], values)
        inner = (np.einsum("kaij,kaibj->aib", joint1, self._rewards_at(agent, s1, types))
                 + gamma * np.einsum("aij,aibj->aib", P1, U))            # [A, Aj, A']
        W = inner.max(-1)                                                # [A, Aj]
        R0 = self._rewards_at(agent, np.array([state]), types)[:, 0]     # [K, A, Aj]
        return np.einsum("kj,kaj->a", joint0, R0) + gamma * (P0[None, :] * W).sum(-1)

    def _rewards_at(self, agent: int, rows: np.ndarray, types: list[tuple]) -> np.ndarray:
        """Each type's reward at the interior states ``rows``: ``[K, *rows.shape, A, Aj]``."""
        return np.stack([self.reward_array(t[3], agent, rows.ravel()).reshape(rows.shape + (N_ACTIONS,) * 2)
                         for t in types])

    def _decide_at(self, agent: int, s2: np.ndarray, types: list[tuple], p2: np.ndarray, psi2: np.ndarray,
                   values: np.ndarray) -> np.ndarray:
        """`lookahead_q`'s U(s2) = max_a'' sum_k p2_k sum_j'' psi_k(a_j''|s2) [R_k + gamma V(s3)], as
        ``[A, Aj, A', Aj']`` (``p2`` ``[K, A, Aj, Aj']``, ``psi2`` ``[K, A, Aj, A', Aj', Aj'']``,
        V = ``values`` ``[N]``)."""
        w2 = p2[:, :, :, None, :, None] * psi2                           # [K, A, Aj, A', Aj', Aj'']
        R2 = self._rewards_at(agent, s2, types)                          # [K, A, Aj, A', Aj', A'', Aj'']
        V3 = values[self._succ[agent][s2]]                               # [A, Aj, A', Aj', A'', Aj'']
        q2 = (np.einsum("kaibjl,kaibjcl->aibjc", w2, R2)
              + self.config.params.gamma * np.einsum("aibjl,aibjcl->aibjc", w2.sum(0), V3))
        return q2.max(-1)

    def _type_q(self, level: int, agent: int, own: AgentType, other: AgentType, tracked: np.ndarray | None,
                leaf: np.ndarray | None) -> np.ndarray:
        """Q ``[M, A]`` of the acting robot sure the other is ``other`` (`q_values`), or, given the other's
        ``tracked`` policy ``[M, A]``, that MDP solved against it (``leaf``: beyond the search)."""
        if tracked is None:
            return self.q_values(level, agent, own, other)
        reward = model_key(level, agent, own, other, self.config.params)[1]
        return self._solve(agent, expected_reward(self.reward_array(reward, agent), tracked), tracked, leaf)

    def _stay_terms(self, agent: int, goals: tuple | None, grouped: dict
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Rbar, pi, leaf)`` of "the other stays" (the inert hypothesis): the belief-weighted reward's
        column of the other's no-op, a no-op policy, and values beyond the search in which it stays
        (`leaf_values` with ``still``)."""
        total = LinearReward()
        for _, weighted in grouped.values():
            total = total + weighted
        stay = np.zeros((self.n_interior, N_ACTIONS))
        stay[:, NOOP] = 1.0
        leaf_stay = self.leaf_values(total, still=1 - agent, goals=goals)
        R_stay = self.reward_array(total, agent)[:, :, NOOP]
        return R_stay, stay, leaf_stay

    def level0_q(self, agent: int, own: AgentType) -> np.ndarray:
        """Q ``[M, A]`` of a level-0 robot (plain MDP, the other uniformly random)."""
        return self.q_values(0, agent, own, own)
