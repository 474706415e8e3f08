"""Rewards: the physical reward r(s, a, g), action costs, and Table I's social substitution.

Every reward in the model is a linear combination of physical rewards of the two robots
and of their action costs (Table I substitutes, at level > 1, the other's whole level l-1
reward, which is itself such a combination). `LinearReward` holds the coefficients:

    R(s, a_y, a_r, s') = sum_k w_k * r(s', g_k, agent_k)  +  kappa_y * c(a_y)  +  kappa_r * c(a_r)

(an agent's own cost enters its reward with kappa = -1)

    r(s', g, k) = sum_{o in g} max(rho * (1 - d_k(s', o, L) / delta), 0)

a goal g being a landmark L and its objects (the tree: the water bucket; the construction site: the
axe and the log), each delivered on a free cell beside L (landmarks are never entered). d is a
geodesic distance after the action (`RewardParams.distance`): the object's way to beside L, plus, read
agent-centrically, the steps robot k needs to stand next to it (or, ``"agent-next"``, next to the nearest
object of the goal still to deliver); for "reach landmark L", k's way to beside L.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

# The shared types live below the world and the rewards (socialmdp.goals); imported from here too.
from socialmdp.goals import LANDMARK_OBJECTS
from socialmdp.goals import SOCIAL_GOALS as SOCIAL_GOALS
from socialmdp.goals import AgentType as AgentType
from socialmdp.goals import PhysicalGoal as PhysicalGoal
from socialmdp.goals import SocialGoal as SocialGoal
from socialmdp.world.grid import N_ACTIONS, NOOP, distance_to_adjacent
from socialmdp.world.layout import AGENTS, Layout
from socialmdp.world.pushing import delivery_steps

MAX_LEVEL = 4
"""The deepest reasoning level accepted anywhere (scenario files, the CLI, `SocialAgent`). Each level adds a
nested solve per hypothesis, and a level far beyond what the paper studies (2) is more likely a typo than a
question; docs/PERFORMANCE.md gives the seconds per decision by level."""


def check_level(level: int, where: str = "level") -> int:
    """``level`` if it lies in 0..MAX_LEVEL; otherwise ValueError naming ``where`` and the value."""
    if isinstance(level, bool) or not isinstance(level, int | np.integer) or not 0 <= level <= MAX_LEVEL:
        raise ValueError(f"{where} must be an integer from 0 to {MAX_LEVEL}, got {level!r}")
    return int(level)


def default_goals(layout: Layout) -> tuple[PhysicalGoal, ...]:
    """The paper's goal set: each landmark's goal whose objects are all in ``layout`` (2 in the paper's
    world: the tree, the construction site)."""
    return tuple(PhysicalGoal.of_landmark(lm) for lm in layout.landmarks
                 if all(o in layout.objects for o in LANDMARK_OBJECTS[lm]))


def object_goals(layout: Layout) -> tuple[PhysicalGoal, ...]:
    """Every object to every landmark (3 x 2 = 6 with the paper's objects and landmarks)."""
    return tuple(PhysicalGoal(landmark=lm, objects=(o,)) for o in layout.objects for lm in layout.landmarks)


def goal_space(layout: Layout, goals: tuple[PhysicalGoal, ...] = ()) -> tuple[PhysicalGoal, ...]:
    """The goals a robot entertains for the other: the paper's landmark goals when every goal in play
    (``goals``, the robots' own) is one of them, else every object goal and the goals in play."""
    landmark = default_goals(layout)
    if all(g in landmark for g in goals):
        return landmark
    return tuple(dict.fromkeys(object_goals(layout) + tuple(goals)))


_CHOICES: dict[str, tuple[str, ...]] = {
    "level1_exchange": ("abort", "weak"),
    "object_distance": ("free", "pushed"),
    "delivered": ("beside", "anywhere"),
    "distance": ("agent", "object", "agent-next"),
    "no_social_goal": ("level1", "none"),
    "goal_distance": ("parts", "joint"),
    "competition": ("table", "shared-goal"),
    "exchange_reading": ("table", "text"),
    "estimate_costs": ("included", "excluded"),
}
"""The choices of each `RewardParams` field that names a reading."""


@dataclass(frozen=True)
class RewardParams:
    """Constants of the paper (Section IV) and the two free parameters of Table I and Eq. 7.

    Attributes:
        rho: Scale of the physical reward (paper: 1.25).
        delta: Distance at which the physical reward reaches zero (paper: 5). None takes the layout's
            height plus width (20 in the paper's 10x10 world), so that r(g) > 0 wherever a robot and its
            object are within about one crossing of the grid from the goal; measured against 5 in
            docs/MODEL.md ("Interactions that show"), where 5 stays the default.
        move_cost: Cost of a grid move, pushes included (paper: 1).
        noop_cost: Cost of staying in place (paper: 0.1).
        gamma: Discount factor (paper: 0.99).
        exchange_n: The small positive n of the exchange row (the text: "a positive, but small, scalar n",
            its value unstated). 0.5, decided on the paper's published trajectories against 0.25 (the
            earlier default) and 0.1 (docs/research/2026-12-23-paper-world-exchange-costs.md).
        exchange_reading: ``"table"`` for Table I's ``n r(g~_j) + R~_j^{l-1}``, ``"text"`` for the
            text's "a small positive copy of the other's goal", ``n r(g~_j)``.
        level1_exchange: What a level-1 exchanger substitutes: ``"abort"`` for Table I's N/A (xi = 0), or
            ``"weak"`` for the text's "a copy of the other agent's goal with a positive, but small,
            scalar n", ``n r(g~_j)`` (a level-1 robot cannot see whether its partner exchanges).
            Default ``"weak"``: with ``"abort"`` a level-1 exchanger is a neutral robot, so no level-2
            robot can ever tell an exchanger from a neutral partner and exchange never happens
            (docs/MODEL.md, "Interactions that show").
        delivered: What a delivered object pays its owner. ``"beside"``: r(g) comes from the
            agent-centric d alone, so the owner earns rho only while it stands next to the object on
            its landmark. ``"anywhere"``: d = 0 once the goal is met (the object on its landmark),
            wherever the owner stands: the paper's goal is the object on the landmark, and a partner
            who delivers it has reached it for the owner. Measured in docs/MODEL.md.
        object_distance: How d measures an object goal. ``"free"``: the robot's steps to stand beside
            the object plus the object's geodesic distance to the landmark through floor cells, as if
            it could be pushed any way. ``"pushed"``: the lone robot's fewest steps to push it there
            and stand beside it (`world.pushing.delivery_steps`): it counts the walks round to push
            another way, and an object no lone robot can deliver (in a corner) is at no finite d.
            Measured in docs/MODEL.md.
        social_weight: The coefficient k of the social term, ``R_i^l = r(g_i) + k xi_ij^l - c(a_i)``, at
            every level and in every nested estimate of the other's reward (paper: 1, Table I as
            written). The original Social MDP the paper extends had such a coefficient, which
            "determined the strength of that interaction"; measured at 2 in docs/MODEL.md, where 1
            stays the default.
        distance: What d measures for an object (the paper: "that agent's geodesic distance from the
            goal"). ``"agent"``: the robot's steps to stand beside the object plus the object's way to
            beside the landmark (agent-centric: two robots with one goal are rivals). ``"object"``: the
            object's way alone, whoever pushes it (what the authors' released code measures): the default,
            decided on the paper's world by its published trajectories
            (docs/research/2026-12-23-paper-world-distance.md). ``"agent-next"``: the objects' ways plus the
            robot's walk to stand beside the nearest object still to deliver, none once the goal's objects
            are all delivered (`next_work_distance`; docs/research/2026-12-24-paper-world-agent-next.md).
        no_social_goal: Table I's level > 1 gap, a partner with no social goal, for the rows that depend on
            the partner's social goal (competition, coercion). ``"none"``: no interaction to
            substitute, xi = 0, the default, decided on the paper's published trajectories
            (docs/research/2026-12-23-paper-world-competition.md); ``"level1"``: their level-1 entry
            (the design's first reading).
        goal_distance: How r(g) measures a goal of several objects (the construction site's axe and
            log). ``"joint"``: one r whose d is the sum of the objects' d, the pushes the goal still needs
            (the paper's one distance(s, a, g_i) per goal; the default, decided on the paper's published
            trajectories, docs/research/2026-12-23-paper-world-competition.md); ``"parts"``: the sum of one
            r per object, each with its own d.
        competition: ``"table"``: Table I's competition entries as written; ``"shared-goal"``: competition
            is a contest over one goal, xi = 0 whenever g_i != g~_j (departs from the table; measured in
            docs/research/2026-12-23-paper-world-competition.md).
        estimate_costs: What Table I's R~_j^{l-1} (i's estimate of j's reward) holds: ``"included"``, j's
            whole Eq. 2 reward, r(g~_j) + xi~_j - c(a_j), costs nested inside it included; ``"excluded"``,
            the caption's form r(g~_j) + xi~_j without any cost (measured in the seventh round on the
            paper's world, docs/research/). The robot's own cost -c(a_i) is charged either way.
    """

    rho: float = 1.25
    delta: float | None = 5.0
    move_cost: float = 1.0
    noop_cost: float = 0.1
    gamma: float = 0.99
    exchange_n: float = 0.5
    exchange_reading: str = "table"
    level1_exchange: str = "weak"
    delivered: str = "beside"
    object_distance: str = "free"
    social_weight: float = 1.0
    distance: str = "object"
    no_social_goal: str = "none"
    competition: str = "table"
    goal_distance: str = "joint"
    estimate_costs: str = "included"

    @property
    def whole_goals(self) -> bool:
        """One d for all of a goal's objects (``goal_distance`` ``"joint"``): r(g) sees the goal as a whole,
        so a goal with an object out of reach pays nothing, whatever its other object does."""
        return self.goal_distance == "joint"

    def same_for_both(self, goal: PhysicalGoal) -> bool:
        """r(goal; k) is one function of the state for both robots k: a goal of objects measured by their own
        way (``distance="object"``, ``object_distance="free"``), whoever pushes them."""
        return bool(goal.objects) and self.distance == "object" and self.object_distance == "free"

    def delta_for(self, layout: Layout) -> float:
        """The delta in force on ``layout``: ``delta``, or the layout's height + width when it is None."""
        return float(layout.height + layout.width) if self.delta is None else float(self.delta)

    def __post_init__(self) -> None:
        for name, allowed in _CHOICES.items():
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be {' or '.join(map(repr, allowed))}, "
                                 f"got {getattr(self, name)!r}")
        if self.distance == "agent-next" and (self.object_distance, self.delivered) != ("free", "beside"):
            raise ValueError(f"distance 'agent-next' measures the objects' free ways beside their landmark; "
                             f"object_distance must be 'free' and delivered 'beside', got "
                             f"{self.object_distance!r} and {self.delivered!r}")
        if not (np.isfinite(self.social_weight) and self.social_weight >= 0.0):
            raise ValueError(f"social_weight must be a finite number >= 0, got {self.social_weight}")
        if not 0.0 < self.gamma < 1.0:
            raise ValueError(f"gamma must lie in (0, 1), got {self.gamma}")
        if self.delta is not None and not self.delta > 0:
            raise ValueError(f"delta must be positive (or None: height + width), got {self.delta}")


@dataclass(frozen=True)
class LinearReward:
    """``sum_k w_k r(g_k, agent_k) + kappa_y c(a_y) + kappa_r c(a_r)`` as hashable coefficients.

    Attributes:
        goal_terms: Sorted ``(agent_index, goal, weight)`` triples, one per (agent, goal), no zeros.
        cost_weights: ``(kappa_yellow, kappa_red)``, the coefficients on each robot's action cost.
    """

    goal_terms: tuple[tuple[int, PhysicalGoal, float], ...] = ()
    cost_weights: tuple[float, float] = (0.0, 0.0)

    @staticmethod
    def physical(agent: int, goal: PhysicalGoal, weight: float = 1.0, whole: bool = False) -> LinearReward:
        """``weight * r(goal; agent)``, one term per part of the goal (`PhysicalGoal.parts`): a goal of
        several objects rewards each object's way to the landmark; ``whole``: one term, the goal's own
        (`RewardParams.goal_distance` ``"joint"``)."""
        parts = (goal,) if whole else goal.parts
        return LinearReward(tuple(sorted((agent, part, float(weight)) for part in parts)))

    @staticmethod
    def goal(agent: int, goal: PhysicalGoal, params: RewardParams) -> LinearReward:
        """``r(goal; agent)`` as ``params`` measures a goal of several objects."""
        return LinearReward.physical(agent, goal, whole=params.whole_goals)

    @staticmethod
    def cost(agent: int, weight: float = 1.0) -> LinearReward:
        """``weight * c(a_agent)``; subtract it to charge the cost."""
        kappa = [0.0, 0.0]
        kappa[agent] = float(weight)
        return LinearReward((), (kappa[0], kappa[1]))

    def __add__(self, other: LinearReward) -> LinearReward:
        acc: dict[tuple[int, PhysicalGoal], float] = defaultdict(float)
        for k, g, w in self.goal_terms + other.goal_terms:
            acc[(k, g)] += w
        terms = tuple(sorted((k, g, round(w, 12)) for (k, g), w in acc.items() if abs(w) > 1e-12))
        kappa = (self.cost_weights[0] + other.cost_weights[0], self.cost_weights[1] + other.cost_weights[1])
        return LinearReward(terms, (round(kappa[0], 12), round(kappa[1], 12)))

    def __mul__(self, scale: float) -> LinearReward:
        return LinearReward(tuple((k, g, w * scale) for k, g, w in self.goal_terms),
                            (self.cost_weights[0] * scale, self.cost_weights[1] * scale)) + LinearReward()

    __rmul__ = __mul__

    def __neg__(self) -> LinearReward:
        return self * -1.0

    def __sub__(self, other: LinearReward) -> LinearReward:
        return self + (-other)

    def without_costs(self) -> LinearReward:
        """The goal terms alone, every cost coefficient 0 (`RewardParams.estimate_costs` ``"excluded"``)."""
        return LinearReward(self.goal_terms)

    def weight(self, agent: int, goal: PhysicalGoal) -> float:
        return sum(w for k, g, w in self.goal_terms if k == agent and g == goal)

    def netted(self, shared: Callable[[PhysicalGoal], bool]) -> LinearReward:
        """The same reward with the two robots' terms of one goal netted where they pull opposite ways:
        for a goal whose r is the same function of the state for both robots (``shared(goal)``), ``w_y
        r(g; yellow) + w_r r(g; red)`` is ``(w_y + w_r) r(g)``, kept on the robot of the larger weight (gone
        when they cancel). The value is unchanged at every state; what changes is whose pursuit a lone
        estimate of it follows (`planning.leaves.LoneLeaf`). Terms of one sign are left as they are."""
        by_goal: dict[PhysicalGoal, dict[int, float]] = defaultdict(dict)
        for k, g, w in self.goal_terms:
            by_goal[g][k] = w
        terms = []
        for g, weights in by_goal.items():
            if shared(g) and len(weights) == 2 and weights[0] * weights[1] < 0:
                net = weights[0] + weights[1]
                if abs(net) > 1e-12:
                    terms.append((0 if abs(weights[0]) > abs(weights[1]) else 1, g, round(net, 12)))
            else:
                terms += [(k, g, w) for k, w in weights.items()]
        return LinearReward(tuple(sorted(terms)), self.cost_weights)

    def describe(self) -> str:
        parts = [f"{w:+g} r({g.label}; {AGENTS[k]})" for k, g, w in self.goal_terms]
        parts += [f"{w:+g} c({AGENTS[k]})" for k, w in enumerate(self.cost_weights) if w]
        return " ".join(parts) or "0"


ZERO = LinearReward()


@dataclass(frozen=True)
class Substitution:
    """A cell of Table I's level > 1 column: ``xi = other R~_j^{l-1} + own r(g_i) + copy n r(g~_j)``."""

    other: int
    own: int = 0
    copy: int = 0


def _both(sub: Substitution) -> tuple[Substitution, Substitution]:
    return sub, sub


PLUS, MINUS = Substitution(+1), Substitution(-1)
# Table I, level > 1: (xi_ij, xi~_ji) -> (substitution if g_i = g~_j, substitution if g_i != g~_j).
# Cooperation and conflict hold against any partner (None); a pair missing here is the level-1 entry
# (partner with no social goal, gap 1 of docs/MODEL.md) or, for exchange, N/A = abort (xi = 0).
TABLE_I_LEVEL2: dict[tuple[SocialGoal, SocialGoal | None], tuple[Substitution, Substitution]] = {
    (SocialGoal.COOPERATION, None): _both(PLUS),
    (SocialGoal.CONFLICT, None): _both(MINUS),
    (SocialGoal.COMPETITION, SocialGoal.COOPERATION): _both(PLUS),
    (SocialGoal.COMPETITION, SocialGoal.CONFLICT): _both(MINUS),
    (SocialGoal.COMPETITION, SocialGoal.COMPETITION): _both(MINUS),
    (SocialGoal.COMPETITION, SocialGoal.COERCION): (PLUS, MINUS),
    (SocialGoal.COMPETITION, SocialGoal.EXCHANGE): _both(PLUS),
    (SocialGoal.COERCION, SocialGoal.COOPERATION): _both(Substitution(+1, own=1)),
    (SocialGoal.COERCION, SocialGoal.CONFLICT): _both(Substitution(-1, own=1)),
    (SocialGoal.COERCION, SocialGoal.COMPETITION): (PLUS, Substitution(-1, own=1)),
    (SocialGoal.COERCION, SocialGoal.COERCION): _both(Substitution(-1, own=1)),
    (SocialGoal.COERCION, SocialGoal.EXCHANGE): _both(Substitution(+1, own=1)),
    (SocialGoal.EXCHANGE, SocialGoal.EXCHANGE): _both(Substitution(+1, copy=1)),
}


def social_term(level: int, agent: int, own: AgentType, estimate: AgentType,
                params: RewardParams = RewardParams()) -> LinearReward:
    """Table I: the social term xi_ij^l of agent ``agent`` (i), given its estimate of j's type.

    At level 1 the other is assumed to have no social goal (the table's right column, which
    depends on g~_j only). At level > 1 the substitutions use R~_j^{l-1}, i's estimate of j's
    whole level-(l-1) reward (`TABLE_I_LEVEL2`); inside that estimate j's own estimate of i is
    i's true type (the nested model's point belief, see docs/MODEL.md). Two gaps of the table
    are settled as the design says: a partner with no social goal at level > 1 gets the level-1
    substitution for the rows that depend on the partner's social goal (xi = 0 with
    ``params.no_social_goal="none"``); "N/A" (exchange with
    anyone but an exchanger) means abort: xi = 0. At level 1 exchange is N/A too, unless
    ``params.level1_exchange`` is ``"weak"`` (the text's small copy of the other's goal).

    Args:
        level: The reasoning level l of agent i (>= 0).
        agent: Index of i (0 yellow, 1 red).
        own: i's own type (g_i, xi_ij).
        estimate: i's hypothesis of j's type (g~_j, xi~_ji).
        params: Constants; ``exchange_n``, ``exchange_reading``, ``level1_exchange``, ``no_social_goal``,
            ``competition`` and ``estimate_costs`` matter here.

    Returns:
        The social term as a `LinearReward`.
    """
    if level < 0:
        raise ValueError(f"level must be >= 0, got {level}")
    other = 1 - agent
    xi, xi_j = own.social, estimate.social
    S = SocialGoal
    if level == 0 or xi is S.NONE:
        return ZERO
    if xi is S.COMPETITION and params.competition == "shared-goal" and own.goal != estimate.goal:
        return ZERO
    r_own = LinearReward.goal(agent, own.goal, params)
    r_other = LinearReward.goal(other, estimate.goal, params)
    level1 = {
        S.COOPERATION: r_other,
        S.CONFLICT: -r_other,
        S.COMPETITION: -r_other,
        S.COERCION: r_own,
        # Table I's N/A ("abort"), or the text's weak copy of the other's goal (docs/MODEL.md).
        S.EXCHANGE: ZERO if params.level1_exchange == "abort" else params.exchange_n * r_other,
    }
    if level == 1:
        return level1[xi]
    row = TABLE_I_LEVEL2.get((xi, None)) or TABLE_I_LEVEL2.get((xi, xi_j))
    if row is None:              # exchange's N/A, or gap 1: a partner with no social goal
        return ZERO if xi is S.EXCHANGE or params.no_social_goal == "none" else level1[xi]
    sub = row[0] if own.goal == estimate.goal else row[1]
    R_j = level_reward(level - 1, other, estimate, own, params)
    if params.estimate_costs == "excluded":
        R_j = R_j.without_costs()
    if sub.copy and params.exchange_reading == "text":
        R_j = ZERO
    return sub.other * R_j + sub.own * r_own + sub.copy * params.exchange_n * r_other


def level_reward(level: int, agent: int, own: AgentType, estimate: AgentType,
                 params: RewardParams = RewardParams()) -> LinearReward:
    """Eq. 2: R_i^l = r(g_i) + k xi_ij^l - c(a_i), as a `LinearReward` (k = ``params.social_weight``, 1 in
    the paper)."""
    xi = social_term(level, agent, own, estimate, params)
    return (LinearReward.goal(agent, own.goal, params) + params.social_weight * xi
            - LinearReward.cost(agent))


def goal_distance(layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray,
                  measured: str = "agent") -> np.ndarray:
    """Geodesic distance d of a one-object or reach goal (`PhysicalGoal.parts`) in the states ``cells``.

    A landmark's cell is never entered, so every way ends beside it (``D_adj``, `distance_to_adjacent`).
    ``measured="agent"``: robot ``agent``'s steps to stand beside the object plus the object's way to
    the landmark (agent-centric); ``"object"``: the object's way alone. A reach goal is the robot's way
    either way.

    Args:
        cells: Int array ``[N, E]`` of states.

    Returns:
        Int array ``[N]``.
    """
    if goal.obj is None:
        return distance_to_adjacent(layout)[cells[:, agent], layout.landmark_cell(goal.landmark)]
    way, walk = way_and_walk(layout, goal, agent, cells)
    return way + walk if measured == "agent" else way


def way_and_walk(layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """A one-object goal's two distances in the states ``cells [N, E]``: the object's way to beside its
    landmark, and robot ``agent``'s walk to stand beside the object (``D_adj``, `distance_to_adjacent`; the
    object's way on the cells objects may enter, `Layout.object_layout`). Int arrays ``([N], [N])``."""
    o = cells[:, 2 + layout.object_index(goal.obj)]
    way = distance_to_adjacent(layout.object_layout)[o, layout.landmark_cell(goal.landmark)]
    return way, distance_to_adjacent(layout)[cells[:, agent], o]


def physical_reward(layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray,
                    params: RewardParams = RewardParams()) -> np.ndarray:
    """r(s, a, g) = sum over the goal's parts of max(rho (1 - d / delta), 0), on the states ``cells``
    reached after the action (one part, one object, for the paper's tree; two for its construction site);
    with ``params.goal_distance="joint"`` one r, max(rho (1 - sum_p d_p / delta), 0).

    Args:
        cells: Int array ``[N, E]``.

    Returns:
        Float array ``[N]``.
    """
    delta = params.delta_for(layout)
    if params.distance == "agent-next" and goal.objects:
        parts = (goal,) if params.whole_goals else goal.parts
        distances = [next_work_distance(layout, part, agent, cells) for part in parts]
    else:
        distances = [reward_distance(layout, part, agent, cells, params) for part in goal.parts]
    if params.whole_goals:
        return np.maximum(params.rho * (1.0 - sum(distances) / delta), 0.0)
    total = np.zeros(np.asarray(cells).shape[0])
    for d in distances:
        total += np.maximum(params.rho * (1.0 - d / delta), 0.0)
    return total


def next_work_distance(layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray) -> np.ndarray:
    """``distance="agent-next"``'s d of a goal of objects: their ways to beside the landmark plus robot
    ``agent``'s walk to stand beside the nearest of them still to deliver (0 once all are delivered):

        d_k = sum_o way(o)  +  min_{o : way(o) > 0} walk_k(o)

    Args:
        cells: Int array ``[N, E]``.

    Returns:
        Int array ``[N]``.
    """
    ways, walks = (np.stack(d) for d in zip(*(way_and_walk(layout, part, agent, cells)
                                                for part in goal.parts)))                      # [P, N] each
    pending = ways > 0
    walk = np.where(pending, walks, np.iinfo(walks.dtype).max).min(0)
    return ways.sum(0) + np.where(pending.any(0), walk, 0)


def reward_distance(layout: Layout, goal: PhysicalGoal, agent: int, cells: np.ndarray,
                    params: RewardParams = RewardParams()) -> np.ndarray:
    """The d of r(g) for a one-object or reach goal: `goal_distance` measured as ``params.distance``
    (``params.object_distance="free"``), or the lone robot's pushing steps (``"pushed"``), and 0 where
    the goal is met under ``params.delivered="anywhere"``.

    Args:
        cells: Int array ``[N, E]``.

    Returns:
        Int array ``[N]``.
    """
    if params.object_distance == "pushed" and goal.obj is not None:
        steps = delivery_steps(layout, layout.landmark_cell(goal.landmark))
        d = steps[cells[:, agent], cells[:, 2 + layout.object_index(goal.obj)]]
    else:
        d = goal_distance(layout, goal, agent, cells, params.distance)
    if params.delivered == "anywhere" and goal.obj is not None:
        d = np.where(goal.met(layout, cells, agent), 0, d)
    return d


def action_costs(params: RewardParams = RewardParams()) -> np.ndarray:
    """Float array ``[N_ACTIONS]``: c(a), 0.1 for no-op and 1 for every move."""
    c = np.full(N_ACTIONS, params.move_cost)
    c[NOOP] = params.noop_cost
    return c
