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
from socialmdp.planning.graph import StateGraph, build_graph
from socialmdp.planning.single_agent import goal_values
from socialmdp.rewards import (
    AgentType,
    LinearReward,
    RewardParams,
    action_costs,
    level_reward,
    physical_reward,
)
from socialmdp.world.grid import N_ACTIONS, NOOP
from socialmdp.world.layout import Layout

SOLVERS = ("fast", "exact")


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

    def __post_init__(self) -> None:
        if self.solver not in SOLVERS:
            raise ValueError(f"solver must be one of {SOLVERS}, got {self.solver!r}")
        if self.horizon < 1:
            raise ValueError(f"horizon must be >= 1, got {self.horizon}")
        if self.tau <= 0:
            raise ValueError(f"tau must be positive, got {self.tau}")
        if self.sweeps is not None and self.sweeps < 1:
            raise ValueError(f"sweeps must be >= 1, got {self.sweeps}")
        if not 0.0 <= self.prune_below < 1.0:
            raise ValueError(f"prune_below must lie in [0, 1), got {self.prune_below}")
        if self.noop_margin < 0:
            raise ValueError(f"noop_margin must be >= 0, got {self.noop_margin}")
        if not 0.0 <= self.inert_hazard < 1.0:
            raise ValueError(f"inert_hazard must lie in [0, 1), got {self.inert_hazard}")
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

    def reward_array(self, reward: LinearReward, agent: int) -> np.ndarray:
        """``R[s, a_agent, a_other]`` ``[M, A, A]`` of a linear reward (own-first axes)."""
        R = np.zeros((self.n_interior, N_ACTIONS, N_ACTIONS))
        for k, goal, w in reward.goal_terms:
            R += w * self._feature(k, goal)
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
        if key in self._lone:
            return self._lone[key]
        cells = self.graph.cells
        params = self.config.params
        columns = [2 + o for o, name in enumerate(self.layout.objects) if name != goal.obj] \
            if self.config.leaf_obstacles else []
        if robot_obstacle:
            columns.append(1 - agent)
        if not columns:
            gv = goal_values(self.layout, goal, params)
            idx = gv.index(self.layout, goal, agent, cells)
            self._lone[key] = (gv.Vr[idx], gv.Vc[idx])
            return self._lone[key]
        here = cells[:, columns]                                          # [N, K]
        home = here[0]
        still = here == home[None, :]                                     # [N, K] unmoved
        code = still @ (1 << np.arange(len(columns)))                     # [N] subset id
        Vr, Vc = np.empty(cells.shape[0]), np.empty(cells.shape[0])
        for subset in np.flatnonzero(np.bincount(code, minlength=1)):     # the subsets present
            rows = np.flatnonzero(code == subset)
            blocked = frozenset(int(c) for j, c in enumerate(home) if subset >> j & 1)
            gv = goal_values(self.layout, goal, params, blocked)
            idx = gv.index(self.layout, goal, agent, cells[rows])
            Vr[rows], Vc[rows] = gv.Vr[idx], gv.Vc[idx]
        self._lone[key] = (Vr, Vc)
        return self._lone[key]

    def leaf_values(self, reward: LinearReward, still: int | None = None) -> np.ndarray:
        """Estimated value ``[N]`` beyond the horizon: each robot pursues its goal in ``reward`` alone.

        ``sum_k w_k Vr_{g_k}(s) + sum_k kappa_k Vc_{g_k}(s)``, with each robot's lone-pursuit
        values (`lone_values`; a robot with no goal term contributes no cost estimate). With
        ``still`` = k, robot k instead stays where it is for ever (the inert hypothesis,
        `PlannerConfig.inert_hazard`): its terms are ``r(g; k)(s) / (1 - gamma)`` and
        ``c(no-op) / (1 - gamma)``, and the other robot's lone pursuit treats it as an obstacle
        where the search left it in its root cell.
        """
        out = np.zeros(self.graph.n_states)
        goal_of: dict[int, object] = {}
        around = None if still is None else True
        for k, goal, w in reward.goal_terms:
            out += w * (self._stationary(k, goal) if k == still else self.lone_values(k, goal, around)[0])
            goal_of.setdefault(k, goal)
        for k, kappa in enumerate(reward.cost_weights):
            if kappa and k == still:
                out += kappa * self._costs[NOOP] / (1.0 - self.config.params.gamma)
            elif kappa and k in goal_of:
                out += kappa * self.lone_values(k, goal_of[k], around)[1]
        return out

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
            self._q_cache[key] = self._solve(agent, Rbar, pi_other, self.leaf_values(reward))
        return self._q_cache[key]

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
                  belief: np.ndarray, state: int = 0, inert: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Q of the acting robot under its belief over the other's type (Eq. 4).

        ``Q[s, a_i] = sum_h b_h sum_j psi_h[s, a_j] (R_h[s, a_i, a_j] + gamma V[succ[s, a_i, a_j]])``
        with one V for the mixture: the belief is held fixed while planning. With ``inert`` = w > 0
        (`PlannerConfig.inert_hazard`) the other is, with probability w, a robot that stays: every
        hypothesis' ``psi_h`` becomes ``(1 - w) psi_h + w [no-op]``, its reward ``(1 - w) Rbar_h + w
        R_h[:, :, no-op]`` and its value beyond the search ``(1 - w) leaf_h + w leaf_h(the other stays)``.

        Args:
            level: The acting robot's level (>= 1; level 0 has no belief).
            agent: Its index.
            own: Its type.
            hypotheses: Candidate types of the other robot.
            belief: ``[len(hypotheses)]`` probabilities.
            state: The graph state the predictions are read at (default: the root); an interior one.
            inert: The acting robot's posterior that the other has stopped for good (0: the model).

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
            pi_h = self.other_policy(level, agent, own, hyp)
            root_pi[h] = pi_h[state]
            reward = model_key(level, agent, own, hyp, self.config.params)[1]
            pkey = model_key(level - 1, 1 - agent, hyp, own, self.config.params)
            _, acc = grouped.get(pkey, (pi_h, LinearReward()))
            grouped[pkey] = (pi_h, acc + b * reward)
            pi_bar += b * pi_h
            leaf += b * self.leaf_values(reward)
        for pi_h, weighted in grouped.values():
            Rbar += expected_reward(self.reward_array(weighted, agent), pi_h)
        if inert > 0:
            Rbar, pi_bar, leaf = self._with_inert(agent, inert, Rbar, pi_bar, leaf, grouped)
        check_policy(pi_bar, "mixture policy of the other")
        return self._solve(agent, Rbar, pi_bar, leaf, warm=("mixture", level, agent, own)), root_pi

    def _with_inert(self, agent: int, w: float, Rbar: np.ndarray, pi_bar: np.ndarray, leaf: np.ndarray,
                    grouped: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The mixture's ``(Rbar, pi_bar, leaf)`` with weight ``w`` moved to "the other stays": the
        belief-weighted reward's column of its no-op, a no-op policy, and values beyond the search in
        which it stays (`leaf_values` with ``still``)."""
        total = LinearReward()
        for _, weighted in grouped.values():
            total = total + weighted
        stay = np.zeros_like(pi_bar)
        stay[:, NOOP] = 1.0
        leaf_stay = self.leaf_values(total, still=1 - agent)
        R_stay = self.reward_array(total, agent)[:, :, NOOP]
        return ((1 - w) * Rbar + w * R_stay, (1 - w) * pi_bar + w * stay, (1 - w) * leaf + w * leaf_stay)

    def level0_q(self, agent: int, own: AgentType) -> np.ndarray:
        """Q ``[M, A]`` of a level-0 robot (plain MDP, the other uniformly random)."""
        return self.q_values(0, agent, own, own)
