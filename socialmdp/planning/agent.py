"""The acting social robot: plans from the current state and keeps a posterior over the other's type.

Algorithm 1 and Eq. 5-6. The belief is a joint distribution over hypotheses
``(g~_j, xi~_j)`` (physical goal x social goal of the other robot), uniform at t = 0. After
each step it is multiplied by the likelihood of the other's observed action under each
hypothesis' predicted level-(l-1) policy at the previous state (the deterministic transition
term T is the same for every hypothesis and cancels). A small lapse rate keeps a surprising
action from zeroing a hypothesis; hypotheses the planner pruned (belief below
``PlannerConfig.prune_below``) get only the lapse likelihood. A level-0 robot keeps no belief.
`FactorisedBelief` is Eq. 4-6 read literally (``--reading factorised-belief``, not adopted).
"""

from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from socialmdp.planning.experimental.tracked import TrackedPartners
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.planning.shared import planner_at
from socialmdp.rewards import (
    SOCIAL_GOALS,
    AgentType,
    PhysicalGoal,
    SocialGoal,
    check_level,
    goal_space,
)
from socialmdp.world.freezes import goal_reachable
from socialmdp.world.grid import N_ACTIONS, NOOP
from socialmdp.world.layout import AGENTS, Layout


def hypothesis_space(goals: tuple[PhysicalGoal, ...],
                     socials: tuple[SocialGoal, ...] = SOCIAL_GOALS) -> list[AgentType]:
    """Every (physical goal, social goal) pair, physical goal major."""
    return [AgentType(g, x) for g in goals for x in socials]


@dataclass
class Belief:
    """A joint posterior over the other robot's type.

    Attributes:
        hypotheses: The candidate types, length H.
        probs: ``[H]`` probabilities.
        inert: The posterior that the other has stopped for good (`PlannerConfig.inert_hazard`), None
            when that is not entertained.
    """

    hypotheses: list[AgentType]
    probs: np.ndarray
    inert: float | None = None

    @classmethod
    def uniform(cls, hypotheses: list[AgentType]) -> Belief:
        return cls(list(hypotheses), np.full(len(hypotheses), 1.0 / len(hypotheses)))

    def update(self, likelihood: np.ndarray) -> None:
        """Bayes' rule with per-hypothesis likelihoods ``[H]``."""
        post = self.probs * likelihood
        total = post.sum()
        if not np.isfinite(total) or total <= 0:
            raise ValueError("belief update produced no probability mass")
        self.probs = post / total

    def social_marginal(self) -> dict[str, float]:
        out = {x.value: 0.0 for x in SOCIAL_GOALS}
        for h, p in zip(self.hypotheses, self.probs):
            out[h.social.value] += float(p)
        return out

    def goal_marginal(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for h, p in zip(self.hypotheses, self.probs):
            out[h.goal.label] = out.get(h.goal.label, 0.0) + float(p)
        return out

    def most_likely(self) -> tuple[str, str]:
        """(physical goal label, social goal) with the highest marginal probability each."""
        g, s = self.goal_marginal(), self.social_marginal()
        return max(g, key=g.get), max(s, key=s.get)


@dataclass
class FactorisedBelief(Belief):
    """The belief as Eq. 4-6 write it (`PlannerConfig.belief_form` ``"factorised"``): ``probs`` is the
    product of the physical goal's distribution and the social goal's, each hypothesis ``(g, xi)``
    weighted ``P(g) P(xi)``.

    - ``P(g)``, Eq. 6: the likelihood of the whole history, integrated over the social goal with uniform
      priors, i.e. the physical-goal marginal of the joint posterior ``joint`` (which `update` keeps).
    - ``P(xi)``, Eq. 5: ``P_t(xi) ∝ P_{t-1}(xi) sum_g P(a_j | s, xi, g)``, the step's likelihood summed
      over the physical goals, unweighted (``social``).

    Attributes:
        joint: ``[H]`` the joint posterior, for Eq. 6.
        social: ``[X]`` Eq. 5's distribution over the social goals, in the order of ``socials``.
    """

    joint: np.ndarray | None = None
    social: np.ndarray | None = None

    def __post_init__(self) -> None:
        goals = list(dict.fromkeys(h.goal for h in self.hypotheses))
        socials = list(dict.fromkeys(h.social for h in self.hypotheses))
        self._goal = np.array([goals.index(h.goal) for h in self.hypotheses])
        self._social = np.array([socials.index(h.social) for h in self.hypotheses])
        if len(goals) * len(socials) != len(self.hypotheses):
            raise ValueError("a factorised belief needs every (goal, social goal) pair as a hypothesis")
        if self.joint is None:
            self.joint = np.asarray(self.probs, dtype=float).copy()
        if self.social is None:
            self.social = np.bincount(self._social, weights=self.joint, minlength=len(socials))
        self.probs = self._product()

    def _product(self) -> np.ndarray:
        goal = np.bincount(self._goal, weights=self.joint)                          # Eq. 6: P(g)
        return goal[self._goal] * self.social[self._social]

    def update(self, likelihood: np.ndarray) -> None:
        """Eq. 6's joint by Bayes' rule, Eq. 5's social distribution by the likelihood summed over the
        goals, then their product."""
        joint = self.joint * likelihood
        social = self.social * np.bincount(self._social, weights=likelihood, minlength=self.social.size)
        if not (np.isfinite(joint.sum()) and joint.sum() > 0 and np.isfinite(social.sum())
                and social.sum() > 0):
            raise ValueError("belief update produced no probability mass")
        self.joint, self.social = joint / joint.sum(), social / social.sum()
        self.probs = self._product()


#: The belief each `PlannerConfig.belief_form` keeps.
BELIEF_FORMS = {"joint": Belief, "factorised": FactorisedBelief}


@dataclass
class SocialAgent:
    """One robot of the extended Social MDP.

    Attributes:
        index: 0 for yellow, 1 for red.
        agent_type: Its own physical and social goal.
        level: Its reasoning level (0 = plain MDP).
        goals: The physical goals it considers the other may have.
        config: Planner settings.
        lapse: Probability that an observed action is a random lapse (belief robustness).
        seed: Seed of its random generator (tie-breaking among equally good actions).
        socials: The social goals it considers the other may have.
        shadow: A robot modelled inside another's mind (`shadows`): it tracks no partner itself.
        partner_space: ``(goals, socials)`` the other robot entertains about this one, for the shadows
            (default: the same as this one's about the other).

    With ``config.partner_belief == "tracked"`` a robot of level >= 3 models its partners as
    `experimental.tracked.TrackedPartners` (``partners``: one shadow per hypothesis, holding the belief
    such a partner would hold); otherwise as Eq. 7 does, sure of this robot's true type.
    """

    index: int
    agent_type: AgentType
    level: int
    goals: tuple[PhysicalGoal, ...]
    config: PlannerConfig = PlannerConfig()
    lapse: float = 0.01
    seed: int = 0
    socials: tuple[SocialGoal, ...] = SOCIAL_GOALS
    shadow: bool = False
    partner_space: tuple[tuple[PhysicalGoal, ...], tuple[SocialGoal, ...]] | None = None
    belief: Belief | None = field(init=False, default=None)
    partners: TrackedPartners | None = field(init=False, default=None, repr=False)
    _predicted: np.ndarray | None = field(init=False, default=None, repr=False)
    _chosen: int | None = field(init=False, default=None, repr=False)

    def __post_init__(self) -> None:
        if self.index not in (0, 1):
            raise ValueError(f"index must be 0 (yellow) or 1 (red), got {self.index}")
        check_level(self.level)
        self.rng = np.random.default_rng(self.seed)
        if self.level >= 1:
            self.belief = BELIEF_FORMS[self.config.belief_form].uniform(hypothesis_space(self.goals,
                                                                                      self.socials))
            if self.config.inert_hazard > 0:
                self.belief.inert = self.config.inert_hazard
        if self.config.partner_belief == "tracked" and self.level >= 3 and not self.shadow:
            self.partners = TrackedPartners(self)

    @property
    def shadows(self) -> list[SocialAgent | None] | None:
        """The tracked partners' shadows, one per hypothesis (None once pruned), or None."""
        return None if self.partners is None else self.partners.shadows

    @property
    def name(self) -> str:
        return AGENTS[self.index]

    def evaluate(self, planner: NestedPlanner, state: int = 0) -> tuple[np.ndarray, np.ndarray | None]:
        """Q values ``[A]`` of its own actions at graph state ``state`` (default: the root), and the
        predicted policy ``[H, A]`` of the other under each hypothesis there (None at level 0).
        Changes nothing."""
        q, predicted, _ = self._evaluate(planner, state)
        return q, predicted

    def _evaluate(self, planner: NestedPlanner, state: int) -> tuple[np.ndarray, np.ndarray | None, dict]:
        """`evaluate`, with the shadows' predictions of this robot's action (``{h: [A]}``, "tracked")."""
        if self.level == 0:
            return planner.level0_q(self.index, self.agent_type)[state], None, {}
        policies, shadow_predicted = (None, {}) if self.partners is None else self.partners.models(planner)
        Q, predicted = planner.mixture_q(self.level, self.index, self.agent_type,
                                         self.belief.hypotheses, self.belief.probs, state,
                                         self.belief.inert or 0.0, policies)
        return Q[state], predicted, shadow_predicted

    def consider(self, planner: NestedPlanner) -> np.ndarray:
        """Q values ``[A]`` at the planner's root, keeping the predictions of the other's action (and the
        shadows' of this robot's) for the next `observe` (what `act` does before it chooses; an observer
        replaying this robot calls it without acting)."""
        q, self._predicted, shadow_predicted = self._evaluate(planner, 0)
        if self.partners is not None:
            self.partners.predicted = shadow_predicted
        return q

    def act(self, planner: NestedPlanner) -> int:
        """Choose an action at the planner's root: argmax Q, ties broken by its generator.

        The near-tie rule (`PlannerConfig.noop_margin`): when no-op wins by no more than the
        margin over the best move, and the robot's own goal is unfinished (d > 0) and reachable
        alone from here, the robot takes the best move instead. Keeps the predictions of the
        other's action for the next `observe`.
        """
        q = self.consider(planner)
        best = np.flatnonzero(q >= q.max() - 1e-9)
        margin = planner.config.noop_margin
        if margin > 0 and NOOP in best and q[NOOP] - np.delete(q, NOOP).max() <= margin \
                and self._goal_open(planner):
            moves = np.delete(np.arange(q.size), NOOP)
            best = moves[q[moves] >= q[moves].max() - 1e-9]
        self._chosen = int(best[0] if best.size == 1 else self.rng.choice(best))
        return self._chosen

    def _goal_open(self, planner: NestedPlanner) -> bool:
        """Is a part of the robot's own goal (`PhysicalGoal.parts`) unmet and reachable alone from the
        planner's root?"""
        cells = planner.graph.cells[:1]
        return any(not part.met(planner.layout, cells, self.index)[0]
                   and goal_reachable(planner.layout, part, int(cells[0, self.index]), tuple(cells[0]))
                   for part in self.agent_type.goal.parts)

    def observe(self, other_action: int, own_action: int | None = None) -> None:
        """Eq. 5-6: update the belief with the other's action at the state it last planned from.

        The shadows ("tracked") update theirs with this robot's own action: ``own_action``, or the one
        `act` chose."""
        if self.belief is None:
            return
        if self._predicted is None:
            raise RuntimeError("observe() called before act(): no prediction to score the action")
        if not 0 <= other_action < N_ACTIONS:
            raise ValueError(f"other_action must be in 0..{N_ACTIONS - 1}, got {other_action}")
        like = self._likelihood(self._predicted[:, other_action])
        if self.belief.inert is not None:
            self._update_inert(float(self.belief.probs @ like), other_action)
        belief_tau = self.config.belief_tau
        if belief_tau is not None and belief_tau != self.config.tau:
            like = self._likelihood(retemper(self._predicted, belief_tau / self.config.tau)[:, other_action])
        self.belief.update(like)
        if self.partners is not None:
            self.partners.observe(self._chosen if own_action is None else own_action)

    def _likelihood(self, predicted: np.ndarray) -> np.ndarray:
        """Each hypothesis' probability of the observed move with the lapse rate mixed in; a pruned
        hypothesis (NaN) gets the lapse's share only."""
        floor = self.lapse / N_ACTIONS
        return np.where(np.isnan(predicted), floor, (1 - self.lapse) * predicted + floor)

    def _update_inert(self, like_model: float, other_action: int) -> None:
        """The posterior that the other has stopped for good, a two-state hidden Markov filter: Bayes
        with the likelihood of its action as modelled (``like_model``, under the belief before this
        update) against ``1[no-op]`` (a robot that has stopped never moves: one move refutes it), then
        the switch's hazard for the next step."""
        w = self.belief.inert
        # a move refutes it outright (also when w has rounded to 1, where Bayes' rule would be 0 / 0)
        w = w / (w + (1 - w) * like_model) if other_action == NOOP else 0.0
        self.belief.inert = w + (1 - w) * self.config.inert_hazard


def retemper(policy: np.ndarray, ratio: float) -> np.ndarray:
    """Softmax(tau Q) rows as Softmax(ratio tau Q): ``policy ** ratio``, renormalised (NaN rows stay NaN).

    Exact, since ``exp(tau Q) ** ratio = exp(ratio tau Q)``; rows of a uniformly random other (level 0)
    stay uniform."""
    with np.errstate(divide="ignore", invalid="ignore"):
        powered = np.power(policy, ratio)
        return powered / powered.sum(axis=-1, keepdims=True)


def make_agents(layout: Layout, yellow: AgentType, red: AgentType, levels: tuple[int, int],
                config: PlannerConfig = PlannerConfig(), seed: int = 0,
                goals: tuple[PhysicalGoal, ...] | None = None,
                socials: tuple[SocialGoal, ...] = SOCIAL_GOALS) -> tuple[SocialAgent, SocialAgent]:
    """The two robots of a scenario, with seeds derived from one seed.

    ``goals`` and ``socials`` restrict the hypotheses each robot entertains about the other
    (default: `goal_space` of the robots' goals, the paper's landmark goals; every social goal).
    ``config.known_types`` instead tells each robot the other's true type (its belief ranges over that one
    type).
    """
    goals = goal_space(layout, (yellow.goal, red.goal)) if goals is None else goals
    for t in (yellow, red):
        t.goal.validate(layout)
    seeds = np.random.SeedSequence(seed).generate_state(2)
    hyps = [((red.goal,), (red.social,)), ((yellow.goal,), (yellow.social,))] if config.known_types \
        else [(goals, socials)] * 2
    return tuple(SocialAgent(k, (yellow, red)[k], levels[k], hyps[k][0], config, seed=int(seeds[k]),
                             socials=hyps[k][1], partner_space=hyps[1 - k]) for k in (0, 1))


RECENT_PLANNERS = 2
"""Planners an episode keeps from its last states (`StatePlanners`): enough for a robot that waits (the
same state again) and for two that pace (the state of two steps before)."""


class StatePlanners:
    """The `NestedPlanner`s of one state, one per config, shared by every robot that plans there.

    Attributes:
        graph_seconds: Seconds spent building the shared state graph (0 if no robot asked for a planner,
            or the planner was reused).
        graph_states: That graph's size.

    Args:
        layout: The world.
        cells: The state ``(yellow, red, *objects)``.
        recent: The episode's planners of its last states, by ``(config, cells)`` (kept across steps by
            the episode loop); a fast planner found there is reused, with its graph and every solve on it,
            and this state's planner is added. None builds every planner afresh.
    """

    def __init__(self, layout: Layout, cells: tuple[int, ...],
                 recent: OrderedDict[tuple, NestedPlanner] | None = None) -> None:
        self.layout = layout
        self.cells = tuple(int(c) for c in cells)
        self.graph_seconds = 0.0
        self.graph_states = 0
        self._planners: dict[PlannerConfig, NestedPlanner] = {}
        self._recent = recent

    def planner(self, config: PlannerConfig) -> NestedPlanner:
        """The state's `NestedPlanner` with ``config``, built on first use.

        A fast planner of the same state from a recent step is the same planner: its graph and its
        cached solves depend only on the state (the beliefs enter only its mixture solves, which are
        not cached). The exact solver warm-starts each mixture from its last one, so it is rebuilt.
        """
        if config not in self._planners:
            key = (config, self.cells)
            planner = self._recent.get(key) if self._recent is not None and config.solver == "fast" else None
            if planner is None:
                t0 = time.perf_counter()
                planner = planner_at(self.layout, self.cells, config)   # shared across runs if asked
                self.graph_seconds += time.perf_counter() - t0
            self.graph_states += planner.graph.n_states
            self._planners[config] = planner
            if self._recent is not None:
                self._recent[key] = planner
                self._recent.move_to_end(key)
                while len(self._recent) > RECENT_PLANNERS:
                    self._recent.popitem(last=False)
        return self._planners[config]
