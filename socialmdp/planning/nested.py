"""The nested Social MDP solver: level-0..L policies of both robots on one shared state graph.

A level-0 robot solves a plain MDP with the other robot acting uniformly at random. A level-l robot
models the other as Softmax(tau Q^{l-1}) (Eq. 7) under a hypothesis of the other's type; inside that
model the other believes the modeller's true type (a point belief: see docs/MODEL.md). Rewards come from
Table I (`socialmdp.rewards.level_reward`). The acting robot mixes its hypotheses by its belief (Eq. 4,
`socialmdp.planning.mixtures`).

Two solvers share everything but the Bellman loop:
- ``"fast"``: the graph holds the states within H joint steps of the current state; H backups from
  the values beyond the search (`socialmdp.planning.leaves`: each robot's exact lone pursuit).
- ``"exact"``: the graph is the whole reachable state space; infinite-horizon policy iteration.

Shapes: rewards, Q values and policies live on the graph's interior states (``[M, ...]``, rows
``0 .. M-1``, the states the search expands); the leaves (rows ``M .. N-1``) carry only the values beyond
the search. The exact solver's graph has no leaves (M = N). Every distinct MDP (reward coefficients, model
of the other) is solved once per graph and cached (`model_key`).

The mixture and the values beyond the search are strategy objects the config chooses (`MIXTURES`,
`leaf_estimate`); the readings measured and not adopted live in `socialmdp.planning.experimental`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from socialmdp.planning.bellman import exact_q, expected_reward, finite_horizon_q, row_max, softmax_policy
from socialmdp.planning.experimental.qmdp import LookaheadMixture, LookaheadSharedMixture, QmdpMixture
from socialmdp.planning.experimental.rollout import RolloutLeaf
from socialmdp.planning.graph import StateGraph, build_graph
from socialmdp.planning.leaves import LeafModel, LoneLeaf, LoneValues
from socialmdp.planning.mixtures import Hypothesis, Mixture, SharedMixture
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
PARTNER_BELIEFS = ("point", "tracked")
#: How a robot holds its belief over the other's type (`planning.agent.BELIEF_FORMS`).
BELIEF_FORM_NAMES = ("joint", "factorised")


MIXTURES = {"shared": SharedMixture, "qmdp": QmdpMixture, "lookahead": LookaheadMixture,
            "lookahead_shared": LookaheadSharedMixture}
"""The mixture strategies by `PlannerConfig.mixture`: the paper's shared one (Eq. 4) and three readings not
adopted (`socialmdp.planning.experimental.qmdp`)."""


def leaf_estimate(planner: NestedPlanner):
    """The values beyond the search ``planner.config`` chooses: the lone pursuit (`LoneLeaf`), or, with
    ``leaf_rollout`` > 0 on the fast solver, a joint rollout first (`experimental.rollout.RolloutLeaf`)."""
    config = planner.config
    if config.leaf_rollout and config.solver == "fast":
        return RolloutLeaf(planner, config.leaf_rollout, config.rollout_contested, config.rollout_from_level)
    return LoneLeaf(planner)


def setting(default: Any, help: str, *, shown: bool = False, **flag: Any) -> Any:
    """A `PlannerConfig` field with its documentation as metadata, from which `socialmdp.settings` makes
    its command-line flag: ``help`` (one line), ``shown`` (listed in ``--help``; the others are reached
    through ``--reading``, docs/READINGS.md, and still parsed), and argparse's ``choices``, ``type`` or
    ``metavar``."""
    return field(default=default, metadata={"help": help, "shown": shown, **flag})


@dataclass(frozen=True)
class PlannerConfig:
    """Planner settings; each field's documentation is its ``help`` (`setting`), the record of how each
    was chosen is in docs/research/, the named bundles of them in docs/READINGS.md
    (`socialmdp.readings`)."""

    solver: str = setting("fast", "fast (horizon search) or exact (full joint policy iteration)", shown=True,
                          choices=SOLVERS)
    horizon: int = setting(6, "joint steps the fast solver searches before the values beyond it", shown=True)
    tau: float = setting(2.0, "softmax temperature of modelled policies (Eq. 7)", shown=True)
    params: RewardParams = RewardParams()
    state_budget: int = setting(20_000, "joint states at which the fast solver stops deepening its graph",
                                shown=True)
    prune_below: float = setting(1e-4, "hypotheses with less belief than this are not solved (0: solve all)",
                                 shown=True)
    sweeps: int | None = setting(None, "backups the fast solver runs on its graph (default: the depth "
                                 "reached)", shown=True, type=int)
    leaf_obstacles: bool = setting(True, "values beyond the search treat the other objects, where they "
                                   "stood at the root, as obstacles")
    leaf_robot_obstacle: bool = setting(False, "... and the other robot where the search left it in its "
                                        "root cell")
    pair_obstacles: bool = setting(True, "a goal of two objects too, but only the objects at rest beside a "
                                   "landmark at the root (its lone solve holds 1.8 million states)")
    leaf_net_terms: bool = setting(False, "values beyond the search net the two robots' opposite terms of a "
                                   "goal whose r is the same for both into one, pursued by one robot")
    noop_margin: float = setting(0.05, "near-tie rule: with its own goal open and reachable, a robot "
                                 "no-ops only if no-op beats its best move by more than this", shown=True)
    inert_hazard: float = setting(0.01, "per-step probability that the other robot stops for good, which "
                                  "the acting robot infers from its no-ops (0: the paper's model)",
                                  shown=True)
    closed_loops: bool = setting(False, "the fast solver values a state the robots leave unchanged in "
                                 "closed form, as staying for ever, in every backup")
    leaf_rollout: int = setting(0, "joint steps both robots play beyond the fast search before the lone "
                                "values (0: the lone values at once)", metavar="T")
    rollout_contested: bool = setting(False, "roll out only where the two goals cannot both hold")
    rollout_from_level: int = setting(2, "the lowest level of model that rolls out (1: every model whose "
                                      "partner is goal-directed; level 0's partner is uniformly random)")
    belief_tau: float | None = setting(None, "temperature of the other's model when scoring its moves in the "
                                       "belief (default: tau)", type=float, metavar="T")
    partner_belief: str = setting("point", "a level >= 3 robot models the other as sure of its true type "
                                  "(point, Eq. 7) or holding the belief it tracks for it (tracked)",
                                  choices=PARTNER_BELIEFS)
    belief_form: str = setting("joint", "the belief over the other's type: one joint posterior over (goal, "
                               "social goal), or Eq. 4-6's product of the goal's and the social goal's "
                               "distributions (factorised)", choices=BELIEF_FORM_NAMES)
    known_types: bool = setting(False, "tell each robot the other's true type (no inference; a diagnostic, "
                                "not the paper's model)", shown=True)
    mixture: str = setting("shared", "how a robot mixes its hypotheses: one value function (shared, Eq. 4), "
                           "one per type (qmdp), or two steps in belief space first (lookahead, "
                           "lookahead_shared)", choices=tuple(MIXTURES))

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
        if self.rollout_from_level < 1:
            raise ValueError(f"rollout_from_level must be >= 1 (a level-0 model's partner is uniformly "
                             f"random), got {self.rollout_from_level}")
        if self.partner_belief not in PARTNER_BELIEFS:
            raise ValueError(f"partner_belief must be one of {PARTNER_BELIEFS}, got {self.partner_belief!r}")
        if self.belief_form not in BELIEF_FORM_NAMES:
            raise ValueError(f"belief_form must be one of {BELIEF_FORM_NAMES}, got {self.belief_form!r}")
        if self.mixture not in MIXTURES:
            raise ValueError(f"mixture must be one of {tuple(MIXTURES)}, got {self.mixture!r}")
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
        share_mixtures: Keep each mixture solve by its inputs (`mixture_q`), for a planner that several
            runs share (`socialmdp.planning.shared`); the results are then read-only. Only the fast solver's
            (the exact solver's depend on the order of its solves).

    Attributes:
        mixture: The mixture strategy of `mixture_q` (`MIXTURES`, by ``config.mixture``).
        leaf: The values beyond the search (`leaf_estimate`).
    """

    n_actions = N_ACTIONS

    def __init__(self, layout: Layout, root: tuple[int, ...], config: PlannerConfig = PlannerConfig(),
                 graph: StateGraph | None = None, share_mixtures: bool = False):
        if share_mixtures and config.solver != "fast":
            raise ValueError("only the fast solver's mixture solves can be shared (the exact solver's "
                             "depend on the order of its solves)")
        self.layout = layout
        self.config = config
        if graph is None:
            if config.solver == "exact":
                graph = build_graph(layout, tuple(root), None)
            else:
                graph = build_graph(layout, tuple(root), config.horizon, state_budget=config.state_budget)
        self.graph = graph
        self.n_interior = graph.n_interior
        inner = graph.succ[:self.n_interior]
        self._succ = (inner, inner.transpose(0, 2, 1))            # own-first, per agent
        self.costs = action_costs(config.params)
        self.lone = LoneValues(layout, config.params, graph.cells[0], config.leaf_obstacles,
                               config.pair_obstacles)
        self.leaf = leaf_estimate(self)
        self.mixture = MIXTURES[config.mixture]()
        self._goal_rewards: dict[tuple[int, object], np.ndarray] = {}
        self._features: dict[tuple[int, object], np.ndarray] = {}
        self._q_cache: dict[tuple, np.ndarray] = {}
        self._pi_cache: dict[tuple, np.ndarray] = {}
        self._warm: dict[tuple, np.ndarray] = {}
        self._share_mixtures = share_mixtures
        self._mixture_cache: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        self.n_solves = 0

    def successors(self, agent: int) -> np.ndarray:
        """``succ[s, a_agent, a_other]`` ``[M, A, A]`` at the interior states, ``agent``'s action first."""
        return self._succ[agent]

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
        R += ky * self.costs[None, :, None] + kr * self.costs[None, None, :]
        return R if agent == 0 else R.transpose(0, 2, 1)

    def stationary(self, agent: int, goal) -> np.ndarray:
        """``[N]``: r(g; agent) at every graph state, received for ever, ``r / (1 - gamma)``."""
        return self._goal_reward(agent, goal) / (1.0 - self.config.params.gamma)

    # ----- values beyond the search ---------------------------------------------------------
    def lone_values(self, agent: int, goal, robot_obstacle: bool | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
        """``(Vr [N], Vc [N])``: robot ``agent``'s lone pursuit of ``goal`` from every graph state.

        With ``config.leaf_obstacles`` the other objects that stand where they stood at the root are
        obstacles (`single_agent`), and with ``robot_obstacle`` (default ``config.leaf_robot_obstacle``) so
        is the other robot where it still stands in its root cell: an entity the search left in place stays
        there. An entity moved within the search is left out (`LoneValues`)."""
        robot_obstacle = self.config.leaf_robot_obstacle if robot_obstacle is None else robot_obstacle
        return self.lone.on_graph(agent, goal, robot_obstacle, self.graph.cells)

    def leaf_values(self, reward: LinearReward, still: int | None = None, model: LeafModel | None = None
                    ) -> np.ndarray:
        """Estimated value ``[N]`` beyond the horizon of an MDP with ``reward`` (`self.leaf`); ``still`` = k:
        robot k stays where it is for ever (the inert hypothesis); ``model``: the MDP's model, for
        estimates that need the goals it gives each robot."""
        return self.leaf.values(reward, still, model)

    def model_leaf(self, level: int, agent: int, own: AgentType, other: AgentType,
                   reward: LinearReward) -> np.ndarray:
        """The values ``[N]`` beyond the search of `q_values`' MDP (``reward``, its model's goals)."""
        return self.leaf_values(reward, model=LeafModel(level, agent, own.goal, other.goal))

    def mixture_leaf(self, level: int, agent: int, own: AgentType, hypotheses: list[AgentType],
                     belief: np.ndarray, state: int, inert: float, leaf: np.ndarray) -> np.ndarray:
        """The values ``[N]`` beyond the search of the shared mixture's solve: ``leaf``, the belief-weighted
        estimate it built (a diagnostic may substitute another, `benchmarks.agreement_sources`)."""
        return leaf

    # ----- the nested models (Eq. 7) --------------------------------------------------------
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

    def q_values(self, level: int, agent: int, own: AgentType, other: AgentType) -> np.ndarray:
        """``Q [M, A]`` of robot ``agent`` at ``level``, type ``own``, sure the other is ``other``."""
        key = model_key(level, agent, own, other, self.config.params)
        if key not in self._q_cache:
            reward = key[1]
            pi_other = self.other_policy(level, agent, own, other)
            Rbar = expected_reward(self.reward_array(reward, agent), pi_other)
            leaf = self.model_leaf(level, agent, own, other, reward)
            self._q_cache[key] = self.solve_mdp(agent, Rbar, pi_other, leaf)
        return self._q_cache[key]

    def level0_q(self, agent: int, own: AgentType) -> np.ndarray:
        """Q ``[M, A]`` of a level-0 robot (plain MDP, the other uniformly random)."""
        return self.q_values(0, agent, own, own)

    # ----- the acting robot (Eq. 4) ---------------------------------------------------------
    def mixture_q(self, level: int, agent: int, own: AgentType, hypotheses: list[AgentType],
                  belief: np.ndarray, state: int = 0, inert: float = 0.0,
                  partner_policies: dict[int, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Q of the acting robot under its belief over the other's type (Eq. 4, by `self.mixture`).

        Args:
            level: The acting robot's level (>= 1; level 0 has no belief).
            agent: Its index.
            own: Its type.
            hypotheses: Candidate types of the other robot.
            belief: ``[len(hypotheses)]`` probabilities.
            state: The graph state the predictions are read at (default: the root); an interior one.
            inert: The acting robot's posterior that the other has stopped for good (0: the model;
                `PlannerConfig.inert_hazard`).
            partner_policies: ``{h: psi_h [M, A]}``, policies of the other that replace the nested model's
                for those hypotheses (`PlannerConfig.partner_belief` "tracked").

        Returns:
            ``(Q [M, A], psi [H, A])``: the mixture Q and each hypothesis' predicted policy of the other at
            ``state``, for the next belief update; NaN rows for hypotheses pruned (belief below
            ``config.prune_below``). Read-only when the planner shares its mixtures (``share_mixtures``).
        """
        key = None
        if self._share_mixtures and partner_policies is None:
            key = (level, agent, own, tuple(hypotheses), np.asarray(belief, dtype=float).tobytes(), state,
                   float(inert))
            if key in self._mixture_cache:
                return self._mixture_cache[key]
        mix = self.mixture_problem(level, agent, own, hypotheses, belief, state, inert, partner_policies)
        root_pi = np.full((len(hypotheses), N_ACTIONS), np.nan)
        for hyp in mix.live:
            root_pi[hyp.index] = hyp.policy[state]
        Q = self.mixture.q(self, mix)
        if key is not None:
            Q.setflags(write=False)
            root_pi.setflags(write=False)
            self._mixture_cache[key] = (Q, root_pi)
        return Q, root_pi

    def mixture_problem(self, level: int, agent: int, own: AgentType, hypotheses: list[AgentType],
                        belief: np.ndarray, state: int = 0, inert: float = 0.0,
                        partner_policies: dict[int, np.ndarray] | None = None) -> Mixture:
        """The `Mixture` of `mixture_q`'s arguments: the hypotheses at least ``config.prune_below`` likely
        (or the likeliest, if none is), renormalised, each with its reward and model of the other."""
        if level < 1:
            raise ValueError(f"mixture_q needs level >= 1, got {level}")
        belief = np.asarray(belief, dtype=float)
        if belief.shape != (len(hypotheses),) or abs(belief.sum() - 1) > 1e-6:
            raise ValueError(f"belief must be a distribution over {len(hypotheses)} hypotheses")
        if not 0 <= state < self.n_interior:
            raise ValueError(f"state must be an interior graph state (0..{self.n_interior - 1}), got {state}")
        live = belief >= self.config.prune_below
        if not live.any():
            live = belief >= belief.max()
        belief = np.where(live, belief, 0.0)
        belief = belief / belief.sum()
        solved, grouped = [], {}
        for h in map(int, np.flatnonzero(live)):
            hyp, b = hypotheses[h], belief[h]
            reward = model_key(level, agent, own, hyp, self.config.params)[1]
            tracked = partner_policies is not None and h in partner_policies
            if tracked:
                pi_h, pkey = partner_policies[h], ("tracked", h)
            else:
                pi_h = self.other_policy(level, agent, own, hyp)
                pkey = model_key(level - 1, 1 - agent, hyp, own, self.config.params)
            _, acc = grouped.get(pkey, (pi_h, LinearReward()))
            grouped[pkey] = (pi_h, acc + b * reward)
            solved.append(Hypothesis(h, b, hyp, reward, pi_h, tracked,
                                     LeafModel(level, agent, own.goal, hyp.goal)))
        return Mixture(level, agent, own, state, inert, tuple(solved), grouped, tuple(hypotheses), belief)

    def stay_terms(self, mix: Mixture) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Rbar [M, A], pi [M, A], leaf [N])`` of "the other stays" (the inert hypothesis): the
        belief-weighted reward's column of the other's no-op, a no-op policy, and values beyond the search
        in which it stays (`leaf_values` with ``still``)."""
        total = mix.believed_reward()
        stay = np.zeros((self.n_interior, N_ACTIONS))
        stay[:, NOOP] = 1.0
        leaf_stay = self.leaf_values(total, still=1 - mix.agent, model=mix.stay_model)
        R_stay = self.reward_array(total, mix.agent)[:, :, NOOP]
        return R_stay, stay, leaf_stay

    # ----- solving ---------------------------------------------------------------------------
    def solve_mdp(self, agent: int, Rbar: np.ndarray, pi_other: np.ndarray, leaf: np.ndarray,
                  warm: tuple | None = None) -> np.ndarray:
        """Q ``[M, A]`` of one MDP on the graph (``Rbar``, ``pi_other`` ``[M, A]``, ``leaf`` ``[N]``).

        The exact solver starts policy iteration from the values of the last solve named ``warm`` (a
        mixture re-solved under an updated belief converges in a few iterations from there), else from the
        leaf estimate."""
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
